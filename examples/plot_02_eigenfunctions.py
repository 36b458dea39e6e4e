"""
Eigenfunctions of three operators on one shape
==============================================

The operator is a free axis of specdesc: every descriptor reads the spectrum of any registered
Laplacian. Here the first four nonzero eigenfunctions of the cotangent Laplace-Beltrami operator, of
LESI's heat-kernel graph Laplacian (``graph``) and of Sharp and Crane's robust Laplacian are drawn on
one shape: a TOSCA wolf when ``SPECDESC_DATA`` points at the archives, else a synthetic shape. The
cotangent and robust ones agree (both discretize the Laplace-Beltrami operator, up to sign); the graph's
follow the mesh's edge lengths and degrees, so they differ where the sampling is uneven.
"""

import os

import numpy as np

import specdesc
from specdesc import plotting
from specdesc.datasets import build_dataset

if os.environ.get("SPECDESC_DATA"):  # a TOSCA wolf (4,344 vertices) when the archives are there
    ds = build_dataset("tosca", classes=["wolf"])
    mesh = ds.load(ds.records()[0])
else:
    ds = build_dataset("synthetic", n_classes=3, per_class=1)
    mesh = ds.load(ds.records()[2])
name = os.path.splitext(os.path.basename(mesh.name))[0]  # wolf0, not the path it was read from

panels = {}
for op in ("cotangent", "graph", "robust"):
    sp = specdesc.compute_spectrum(mesh, op, n_nonzero=4, vectors=True)
    phi = sp.nonzero_vectors(4)
    for i in range(4):
        panels[f"{op}, phi {i + 1}, lambda={sp.nonzero(4)[i]:.3g}"] = (mesh, phi[:, i])
    print(op, np.round(sp.nonzero(4), 4))

# a diverging map centred at 0 (white is zero: the nodal lines), one colour bar a panel
fig = plotting.surfaces(panels, ncols=4, cmap="RdBu_r", centred=True, colorbar=True,
                        title=f"{name}: first nonzero eigenfunctions")
