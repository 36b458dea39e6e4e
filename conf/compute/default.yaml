# How descriptors are computed over a dataset.
n_jobs: 2                  # worker processes (each solve runs single-threaded)
backend: joblib            # joblib | serial
cache: true                # on-disk caches: spectra, features, kept transformed shapes (paths.cache or ~/.cache/specdesc)
feature_cache: true        # descriptor outputs cached per shape (false: recompute them from the cached spectra)
keep_vectors: null         # keep eigenvectors in the spectrum cache; null: not for transformed or sampled shapes
check: false               # verify eigenvalue counts by Sylvester's law of inertia
progress: null             # progress bar; null: when a dataset has more than 20 shapes
# Every solve of an operator also covers these descriptors' needs, so that a multirun over them
# solves each spectrum once (later jobs read it from the cache). [] turns it off.
prefetch: [lesi, shapedna, shapedna_normalized, cshapedna, gps]
address: null              # Dask scheduler address (backend: dask only)
