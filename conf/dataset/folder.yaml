# Any folder of meshes: labels.csv (file,class) or one subfolder per class.
name: folder
params:
  root: ???                # dataset.params.root=/path/to/meshes
  labels: labels.csv
