# The McGill stand-in: SHREC'07's seven classes that are McGill articulated classes, 140 meshes:
# ant, glasses (McGill's spectacles), hand, human, octopus, plier, teddy. McGill's crabs, snakes and
# spiders have no SHREC'07 counterpart and are missing; the meshes are SHREC'07's, not McGill's.
name: shrec07_mcgill
params:
  root: ${paths.data}      # the unpacked folder, or a folder holding shrec07_watertight.tar.xz
  classes: null            # a further restriction among the seven
