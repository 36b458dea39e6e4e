# One process, no parallelism (debugging, profiling).
n_jobs: 1
backend: serial
cache: true
check: false
progress: null
prefetch: [lesi, shapedna, shapedna_normalized, cshapedna, gps]
address: null
