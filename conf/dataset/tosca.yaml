# TOSCA high-resolution, 76 meshes (the paper's set: gorillas excluded).
name: tosca
params:
  root: ${paths.data}      # the unpacked folder, or a folder holding tosca_hires.tar.xz
  include_gorilla: false
  classes: null            # keep only these classes, e.g. dataset.params.classes=[cat,dog]
