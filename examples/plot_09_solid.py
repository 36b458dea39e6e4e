"""
The solid's spectrum: eigenfunctions inside a body
==================================================

Reuter's Shape-DNA was defined for surfaces and for the solids they bound: the ``volume`` operator is the
Laplacian of the body, on a tetrahedral mesh of it. Here a shape's solid is meshed by the lattice mesher
(``tetrahedralize(mesh, mesher="lattice")``: a cut lattice of tetrahedra, inside being where the surface's
winding number exceeds 1/2, so that holes in the surface do not matter), its first nonzero Neumann
eigenfunctions are drawn on cut-aways (:func:`specdesc.plotting.cutaway`: the tetrahedra on one side of a
plane, whose boundary shows the inside), and the solid's first eigenvalues are printed beside the surface's.
The shape is a TOSCA wolf when ``SPECDESC_DATA`` points at the archives, else a synthetic one.
"""

import os

import numpy as np

import specdesc
from specdesc import plotting
from specdesc.datasets import build_dataset
from specdesc.mesh.tetrahedralize import tetrahedralize

if os.environ.get("SPECDESC_DATA"):  # a TOSCA wolf (4,344 vertices) when the archives are there
    ds = build_dataset("tosca", classes=["wolf"])
    mesh = ds.load(ds.records()[0])
else:
    ds = build_dataset("synthetic", n_classes=3, per_class=1)
    mesh = ds.load(ds.records()[2])
name = os.path.splitext(os.path.basename(mesh.name))[0]

solid = tetrahedralize(mesh, mesher="lattice", edge_length=1.5)
print(f"{name}: surface {mesh.n_verts} vertices; solid {solid.n_verts} vertices, {solid.n_tets} tetrahedra, "
      f"volume {solid.volume:.4g}")

body = specdesc.compute_spectrum(solid, "volume", n_nonzero=4, vectors=True)
skin = specdesc.compute_spectrum(mesh, "cotangent", n_nonzero=4)
print("solid   ", np.round(body.nonzero(4), 5))
print("surface ", np.round(skin.nonzero(4), 5))

# cut across the thinnest direction (a wolf: from the side), keeping half: the widest cut face shows the inside
normal = np.zeros(3)
normal[int(np.argmin(np.ptp(solid.verts, axis=0)))] = 1.0
phi = body.nonzero_vectors(4)
panels = {"the solid's surface": (solid.boundary(), None)}
for i in range(3):
    panels[f"phi {i + 1}, lambda={body.nonzero(4)[i]:.3g}"] = plotting.cutaway(solid, phi[:, i], normal=normal)
fig = plotting.surfaces(panels, ncols=4, cmap="RdBu_r", centred=True, colorbar=False,
                        title=f"{name}: Neumann eigenfunctions of the solid, cut open")
