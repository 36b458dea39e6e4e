# Every shape of the dataset as a point cloud on its surface (specdesc.sample_points), cached like the
# perturbed meshes: python run.py descriptor=lesi dataset=tosca representation=pointcloud
name: pointcloud
n_points: 5000                # vertices: null keeps every vertex; a cloud of at most n_points is kept as it is
method: uniform               # uniform (area-weighted) | poisson (Poisson disk) | vertices (the mesh's own)
seed: 0
surface_operator: robust      # cotangent needs faces: the cotangent descriptors read robust's point-cloud
                              # Laplacian instead, unless descriptor.operator is set
