# McGill articulated benchmark, 255 meshes in 10 classes, in its published layout
# (<class>/<class>Ply/*.ply). Not bundled: set dataset.params.root=/path/to/mcgill.
name: mcgill
params:
  root: null
  classes: null            # keep only these classes, e.g. dataset.params.classes=[ants,hands]
