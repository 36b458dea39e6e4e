"""
A point cloud sampled from a mesh, and its kNN graph's eigenfunctions
=====================================================================

Point clouds are shapes too. :func:`specdesc.sample_points` samples a mesh uniformly by area or with
Poisson-disk spacing; on a cloud, the ``graph`` operator is the Laplacian Eigenmap's k-nearest-
neighbour graph (Belkin and Niyogi), so LESI runs on it unchanged. The mesh is a TOSCA wolf when
``SPECDESC_DATA`` points at the archives, else a synthetic shape.
"""

import os

import specdesc
from specdesc import plotting
from specdesc.datasets import build_dataset

if os.environ.get("SPECDESC_DATA"):  # a TOSCA wolf (4,344 vertices) when the archives are there
    ds = build_dataset("tosca", classes=["wolf"])
    mesh = ds.load(ds.records()[0])
else:
    ds = build_dataset("synthetic", n_classes=2, per_class=1)
    mesh = ds.load(ds.records()[1])
uniform = specdesc.sample_points(mesh, 2000, method="uniform", seed=0)
poisson = specdesc.sample_points(mesh, 2000, method="poisson", seed=0)
panels = {"mesh": (mesh, None), "uniform, 2,000 points": (uniform, None), "Poisson, 2,000 points": (poisson, None)}
sp = specdesc.compute_spectrum(poisson, "graph", n_nonzero=3, vectors=True, n_neighbors=10)
for i in range(3):
    panels[f"kNN graph, phi {i + 1}"] = (poisson, sp.nonzero_vectors(3)[:, i])
fig = plotting.surfaces(panels, ncols=3, cmap="RdBu_r", centred=True, colorbar=True,
                        title="A mesh, two clouds, and the kNN graph's eigenfunctions")
print("LESI of the Poisson cloud:", specdesc.describe(poisson, "lesi")[:5])
