# Where data, caches and outputs live. Environment variables win when set.
data: ${oc.env:SPECDESC_DATA,null}     # folder with the benchmark archives (tosca_hires.tar.xz, ...)
cache: ${oc.env:SPECDESC_CACHE,null}   # spectra and unpacked archives; null: ~/.cache/specdesc
output: outputs                        # run and multirun directories go below this
