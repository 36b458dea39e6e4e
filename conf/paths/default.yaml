# Where data, caches and outputs live. Environment variables win when set.
data: ${oc.env:SPECDESC_DATA,null}     # folder with the benchmark archives (tosca_hires.tar.xz, ...)
cache: ${oc.env:SPECDESC_CACHE,null}   # spectra, features and meshes; null: ~/.cache/specdesc (the unpacked archives follow SPECDESC_CACHE only)
output: outputs                        # run and multirun directories go below this
