"""
HKS and WKS on the surface
==========================

The heat kernel signature ``HKS(x, t)`` says how much heat stays at ``x`` after time ``t``: at short
times it follows the local curvature, at long times the shape's large parts. The wave kernel signature
``WKS(x, e)`` is a band-pass in log-energy instead. :func:`specdesc.signature` gives the per-point
values the global descriptors summarize (their mass-weighted quantiles over the surface), here on a
TOSCA wolf when ``SPECDESC_DATA`` points at the archives, else on a synthetic shape.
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
    ds = build_dataset("synthetic", n_classes=4, per_class=1)
    mesh = ds.load(ds.records()[3])
name = os.path.splitext(os.path.basename(mesh.name))[0]  # wolf0, not the path it was read from

hks = specdesc.signature(mesh, "hks", n_eigs=100, n_times=3, t_min=0.003, t_max=0.3)
wks = specdesc.signature(mesh, "wks", n_eigs=100, n_energies=3, e_min=2.0, e_max=6.0)
times = np.geomspace(0.003, 0.3, 3)
energies = np.linspace(2.0, 6.0, 3)
panels = {f"log HKS, t={t:.3g}": (mesh, np.log(hks[:, j])) for j, t in enumerate(times)}
panels |= {f"WKS, e={e:.1f}": (mesh, wks[:, j]) for j, e in enumerate(energies)}
fig = plotting.surfaces(panels, ncols=3, cmap="magma", colorbar=True, title=f"{name}: HKS (top) and WKS (bottom)")
