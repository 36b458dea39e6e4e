"""
Describe a shape, and its spectrum against Weyl's law
=====================================================

A shape's Laplace-Beltrami eigenvalues grow like Weyl's law, ``lambda_i ~ 4 pi i / area``. Here one
shape (a TOSCA wolf when ``SPECDESC_DATA`` points at the archives, else a synthetic shape) is described
by Shape-DNA and LESI, and its cotangent spectrum (the first 100 nonzero eigenvalues) is drawn beside
Weyl's line.
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import specdesc
from specdesc.datasets import build_dataset

if os.environ.get("SPECDESC_DATA"):  # a TOSCA wolf (4,344 vertices) when the archives are there
    ds = build_dataset("tosca", classes=["wolf"])
    mesh = ds.load(ds.records()[0])
else:
    ds = build_dataset("synthetic", n_classes=2, per_class=1)
    mesh = ds.load(ds.records()[0])
name = os.path.splitext(os.path.basename(mesh.name))[0]  # wolf0, not the path it was read from
print(mesh)

shapedna = specdesc.describe(mesh, "shapedna", n_eigs=100, normalize="none")  # the raw spectrum
lesi = specdesc.describe(mesh, "lesi")
print("Shape-DNA, first five:", np.round(shapedna[:5], 4))
print("LESI (log-normalized), first five:", np.round(lesi[:5], 4))

i = np.arange(1, len(shapedna) + 1)
area = specdesc.compute_spectrum(mesh, "cotangent", k=10).area
fig, ax = plt.subplots(figsize=(5.5, 3.8), layout="constrained")
ax.plot(i, shapedna, "o", ms=3, label="cotangent eigenvalues")
ax.plot(i, 4 * np.pi * i / area, "-", label=r"Weyl: $4\pi i / A$")
ax.set_xlabel("i")
ax.set_ylabel(r"$\lambda_i$")
ax.set_title(f"{name}: {mesh.n_verts:,} vertices, area {area:.4g}")
ax.legend()
plt.show()
