# SHREC'07 watertight, 400 meshes in 20 classes, half of them rigid objects (cups, chairs, tables, ...).
name: shrec07
params:
  root: ${paths.data}      # the unpacked folder, or a folder holding shrec07_watertight.tar.xz
  classes: null            # keep only these classes, e.g. dataset.params.classes=[ant,hand]
