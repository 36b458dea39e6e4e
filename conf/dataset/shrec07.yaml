# SHREC'07 watertight, 400 meshes in 20 classes (stands in for McGill on this machine).
name: shrec07
params:
  root: ${paths.data}      # the unpacked folder, or a folder holding shrec07_watertight.tar.xz
