"""
The SHREC'10 transformations at strengths 1, 3 and 5
====================================================

The robustness benchmark transforms every shape eleven ways at five strengths. A wrong transformation
is visible at a glance, so here each one is drawn on one shape at strengths 1, 3 and 5: a TOSCA wolf
when ``SPECDESC_DATA`` points at the archives, else a synthetic shape. A transformation that refuses a
shape (local scaling that would turn triangles over, say) says why, as the benchmark records it.
"""

import os

from specdesc import SpecdescError, plotting
from specdesc.datasets import build_dataset
from specdesc.perturbations import PERTURBATIONS, perturb

if os.environ.get("SPECDESC_DATA"):
    ds = build_dataset("tosca", classes=["wolf"])
else:
    ds = build_dataset("synthetic", n_classes=2, per_class=1)
mesh = ds.load(ds.records()[-1])
print(mesh)

names = [n for n in PERTURBATIONS.names() if "strength" in PERTURBATIONS.parameters(n)]
for name in names:
    panels = {"clean": (mesh, None)}
    for s in (1, 3, 5):
        try:
            out = perturb(mesh, name, strength=s, seed=0)
        except SpecdescError as exc:
            print(f"{name} at strength {s} refuses {os.path.basename(mesh.name)}: {exc.fault}")
            continue
        panels[f"{name} {s}: {out.n_verts:,} vertices"] = (out, None)
    plotting.surfaces(panels, ncols=4, share_rows=True, title=f"{name}: {PERTURBATIONS.meta(name).get('strengths', '')}"[:110])
