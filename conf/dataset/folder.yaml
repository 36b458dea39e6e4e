# Any folder of meshes: labels.csv (file,class) or one subfolder per class.
name: folder
params:
  root: null               # required: dataset.params.root=/path/to/meshes
  labels: labels.csv
  classes: null            # keep only these classes, e.g. dataset.params.classes=[a,b]
