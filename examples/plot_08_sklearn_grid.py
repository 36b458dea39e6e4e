"""
A scikit-learn pipeline with a grid search
==========================================

:class:`specdesc.sklearn.DescriptorTransformer` maps shapes to a descriptor matrix, so a descriptor's
parameters are hyperparameters of an ordinary scikit-learn pipeline. Here ``GridSearchCV`` searches
LESI's eigenvalue count and the SVM's C together; the nested score (outer folds that took no part in
the search) is the honest estimate. The figure is the search's inner accuracy over the grid.
"""

import matplotlib.pyplot as plt
import numpy as np
from sklearn.model_selection import GridSearchCV, StratifiedKFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from specdesc.datasets import build_dataset
from specdesc.sklearn import DescriptorTransformer

ds = build_dataset("synthetic")
shapes = [ds.load(r) for r in ds.records()]
y = np.array([r.label for r in ds.records()])
pipe = make_pipeline(DescriptorTransformer("lesi"), StandardScaler(), SVC(kernel="linear"))
grid = {"descriptortransformer__n_eigs": [10, 33], "svc__C": [0.1, 1.0, 10.0]}
search = GridSearchCV(pipe, grid, cv=StratifiedKFold(3, shuffle=True, random_state=0))
search.fit(shapes, y)
print("chosen:", search.best_params_, f"inner accuracy {search.best_score_:.3f}")
outer = cross_val_score(search, shapes, y, cv=StratifiedKFold(3, shuffle=True, random_state=1))
print(f"nested accuracy {outer.mean():.3f} +- {outer.std():.3f}")

scores = search.cv_results_["mean_test_score"].reshape(len(grid["descriptortransformer__n_eigs"]), len(grid["svc__C"]))
fig, ax = plt.subplots(figsize=(4.8, 3.2), layout="constrained")
im = ax.imshow(scores, cmap="viridis", vmin=0, vmax=1)
ax.set_xticks(range(len(grid["svc__C"])), [f"C={c:g}" for c in grid["svc__C"]])
ax.set_yticks(range(len(grid["descriptortransformer__n_eigs"])), [f"n_eigs={k}" for k in grid["descriptortransformer__n_eigs"]])
for (i, j), v in np.ndenumerate(scores):
    ax.text(j, i, f"{v:.2f}", ha="center", va="center", color="w" if v < 0.6 else "k")
fig.colorbar(im, label="inner accuracy")
ax.set_title("LESI + linear SVM: the grid search")
plt.show()
