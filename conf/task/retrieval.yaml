# Retrieval metrics as the Princeton Shape Benchmark computes them (the paper's Table 1).
name: retrieval
distance: euclidean        # euclidean | l1 | cosine | chi2 (histograms: gps) | wesd | nwesd (eigenvalues: shapedna)
figures: true              # 2-D PCA scatter and the distance matrix
# Cross representation: the shapes in this representation (conf/representation) as queries against the
# run's representation as the database, e.g. task.query_representation=pointcloud: does a descriptor
# mean the same thing on a point cloud as on the mesh it was sampled from?
query_representation: null
query: {n_points: null, method: null, seed: null}   # over that representation's settings (null: its own)
