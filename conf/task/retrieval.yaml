# Retrieval metrics as the Princeton Shape Benchmark computes them (the paper's Table 1).
name: retrieval
distance: euclidean        # euclidean | l1 | cosine
figures: true              # 2-D PCA scatter and the distance matrix
