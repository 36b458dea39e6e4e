"""
The SHREC'10 transformations at strengths 1, 3 and 5
====================================================

The robustness benchmark transforms every shape eleven ways at five strengths. A wrong transformation
is visible at a glance, so here each one is drawn on one shape at strengths 1, 3 and 5: a TOSCA wolf
when ``SPECDESC_DATA`` points at the archives, else a synthetic shape.

Some transformations change the triangulation and not the surface's look: flipped edges and small holes
hide in a shaded picture. Those panels colour what changed, yellow on purple: for ``flips`` the vertices of
edges that the clean mesh does not have, for ``holes``, ``microholes`` and ``partial`` the vertices on the
new open boundary and their neighbours (so that a small hole shows at this size). A transformation that
refuses a shape (local scaling that would turn triangles over, say) shows why in its panel, as the benchmark records it.
"""

import os
import textwrap

import numpy as np

from specdesc import SpecdescError, plotting
from specdesc.datasets import build_dataset
from specdesc.mesh.core import edge_use
from specdesc.perturbations import PERTURBATIONS, perturb

if os.environ.get("SPECDESC_DATA"):
    ds = build_dataset("tosca", classes=["wolf"])
else:
    ds = build_dataset("synthetic", n_classes=2, per_class=1)
mesh = ds.load(ds.records()[-1])
print(mesh.name and os.path.basename(mesh.name), f"{mesh.n_verts:,} vertices")


def edge_keys(m) -> set:
    e = m.edges
    return set((e[:, 0] * m.n_verts + e[:, 1]).tolist())


def new_edge_vertices(clean, out):
    """1 on the vertices of ``out``'s edges that ``clean`` lacks (same vertex numbering), else 0."""
    if out.n_verts != clean.n_verts:
        return None
    known = edge_keys(clean)
    e = out.edges
    fresh = e[[int(a * out.n_verts + b) not in known for a, b in e]]
    v = np.zeros(out.n_verts)
    v[fresh.ravel()] = 1.0
    return v


def boundary_vertices(out):
    """1 on the vertices of ``out``'s open boundary edges (used by one triangle) and their neighbours, else 0."""
    sides, inv, counts = edge_use(out.triangles, out.n_verts)
    on = np.zeros(out.n_verts, dtype=bool)
    on[sides[counts[inv] == 1].ravel()] = True
    e = out.edges
    near = on.copy()
    near[e[on[e[:, 0]], 1]] = True
    near[e[on[e[:, 1]], 0]] = True
    return near.astype(float)


HIGHLIGHT = {"flips": new_edge_vertices,
             "holes": lambda clean, out: boundary_vertices(out),
             "microholes": lambda clean, out: boundary_vertices(out),
             "partial": lambda clean, out: boundary_vertices(out)}

names = [n for n in PERTURBATIONS.names() if "strength" in PERTURBATIONS.parameters(n)]
for name in names:
    mark = HIGHLIGHT.get(name)
    panels = {"clean": (mesh, np.zeros(mesh.n_verts) if mark else None)}
    for s in (1, 3, 5):
        try:
            out = perturb(mesh, name, strength=s, seed=0)
        except SpecdescError as exc:
            print(f"{name} at strength {s} refuses the shape: {exc.fault}")
            panels[f"{name} {s}: refused"] = (None, textwrap.fill(str(exc.fault), 32))
            continue
        values = mark(mesh, out) if mark else None
        label = f"{name} {s}: {out.n_verts:,} vertices"
        if values is not None:
            label += f", {int(values.sum()):,} marked"
        panels[label] = (out, values)
    strengths = PERTURBATIONS.meta(name).get("strengths", "")
    plotting.surfaces(panels, ncols=4, share_rows=True, cmap="viridis",
                      title=textwrap.fill(f"{name}: {strengths}", 100))

# sphinx_gallery_thumbnail_number = 6
