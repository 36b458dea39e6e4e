"""
A descriptor plugin in one file
===============================

A descriptor is a class with annotated parameters, the operator it reads and ``compute``. Once
registered it is checked by :func:`specdesc.testing.check_descriptor` and runs everywhere a built-in
does: here on the synthetic set, scored beside Shape-DNA, with both distance matrices drawn. (Saved as a
module, ``python run.py plugins=[my_module] descriptor=spectral_gaps`` runs it from the command line.)
"""

import matplotlib.pyplot as plt
import numpy as np

from specdesc import Descriptor, register_descriptor
from specdesc.datasets import build_dataset
from specdesc.evaluation import retrieve
from specdesc.pipeline import compute_features
from specdesc.testing import check_descriptor


@register_descriptor("spectral_gaps")
class SpectralGaps(Descriptor):
    """Successive gaps of the area-normalized cotangent spectrum, over the first one."""

    default_operator = "cotangent"
    needs_area_mass = True
    search_space = {"n_eigs": [20, 40]}
    n_eigs: int = 30

    def n_features(self):
        return self.n_eigs - 1

    def compute(self, spectrum):
        lam = spectrum.nonzero(self.n_eigs) * spectrum.area
        gaps = np.diff(lam)
        return gaps / lam[0]


check_descriptor(SpectralGaps, operators=["cotangent"], pointcloud=False)
ds = build_dataset("synthetic")
feats = compute_features(ds, ["spectral_gaps", "shapedna"], progress=False)
fig, axes = plt.subplots(1, 2, figsize=(8, 3.8), layout="constrained")
for ax, (name, fs) in zip(axes, feats.items()):
    m, D = retrieve(fs)
    print(f"{name}: mAP {m['mAP']:.3f}, FT {m['FT']:.3f}")
    order = np.argsort(fs.labels, kind="stable")  # shapes by class: a good descriptor shows dark diagonal blocks
    im = ax.imshow(D[np.ix_(order, order)], cmap="viridis")
    fig.colorbar(im, ax=ax, shrink=0.8, label="distance")
    ax.set_title(f"{name}: mAP {m['mAP']:.3f}")
    ax.set_xlabel("shape")
    ax.set_ylabel("shape")
fig.suptitle("Retrieval distances on the synthetic set (6 classes of 10)")
plt.show()
