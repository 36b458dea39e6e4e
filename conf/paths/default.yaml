# Where data, caches and outputs live. Each defaults to its environment variable; an override wins over it,
# and a run makes it the environment of its own process and of every worker (one knob each).
data: ${oc.env:SPECDESC_DATA,null}     # folder with the benchmark archives (tosca_hires.tar.xz, ...); null: none
cache: ${oc.env:SPECDESC_CACHE,null}   # everything specdesc stores: spectra, features, kept meshes, unpacked archives; null: ~/.cache/specdesc
output: outputs                        # run and multirun directories go below this
