# Shapes as the dataset gives them: meshes (a folder of point-cloud files gives point clouds).
name: mesh
surface_operator: cotangent   # what the cotangent descriptors (Shape-DNA, cShape-DNA, GPS) read here
