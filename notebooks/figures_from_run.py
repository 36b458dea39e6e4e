# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Figures from a saved run
#
# Loads the outputs of one `python run.py ...` run (`features.npz`, `metrics.json`) and draws
# figures from them. Nothing here solves an eigenproblem: the descriptors were computed by the run.
#
# Set `RUN_DIR` (environment variable) to the run's folder; by default the newest run under
# `outputs/runs`.

# %%
import json
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

run_dir = os.environ.get("RUN_DIR")
if run_dir is None:
    runs = sorted(Path("../outputs/runs").glob("*/*")) + sorted(Path("outputs/runs").glob("*/*"))
    run_dir = runs[-1]
run_dir = Path(run_dir)
metrics = json.loads((run_dir / "metrics.json").read_text())
with np.load(run_dir / "features.npz", allow_pickle=False) as z:
    X, names, labels, descriptor = z["X"], z["names"], z["labels"], str(z["descriptor"])
print(f"{descriptor} on {metrics['dataset']}: {X.shape[0]} shapes, {X.shape[1]} values each")
print({k: round(v, 4) for k, v in metrics.items() if k in ("NN", "FT", "ST", "E", "DCG")})

# %% [markdown]
# ## The descriptors, class by class
#
# Each line is one shape's descriptor; colour is the class. Within-class spread against
# between-class separation is what the retrieval metrics summarize.

# %%
classes = list(dict.fromkeys(labels))
cmap = plt.get_cmap("tab10")
fig, ax = plt.subplots(figsize=(8, 4.5))
for i, c in enumerate(classes):
    for j, x in enumerate(X[labels == c]):
        ax.plot(np.arange(1, len(x) + 1), x, color=cmap(i % 10), lw=0.8, alpha=0.7, label=c if j == 0 else None)
ax.set_xlabel("descriptor entry i")
ax.set_ylabel("value")
ax.set_title(f"{descriptor} descriptors on {metrics['dataset']}")
ax.legend(title="class", fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
fig.tight_layout()

# %% [markdown]
# ## Nearest-neighbour accuracy per class
#
# Recomputed from the saved features with the library's distance and the PSB ranking (ties by index).

# %%
from specdesc.evaluation import pairwise_distances  # noqa: E402

D = pairwise_distances(X)
np.fill_diagonal(D, np.inf)
nn = labels[np.argmin(D, axis=1)] == labels
per_class = {c: float(nn[labels == c].mean()) for c in classes}
fig2, ax2 = plt.subplots(figsize=(6, 3.5))
ax2.bar(range(len(classes)), [per_class[c] for c in classes], color=[cmap(i % 10) for i in range(len(classes))])
ax2.set_xticks(range(len(classes)), classes, rotation=45, ha="right")
ax2.set_ylim(0, 1)
ax2.set_ylabel("nearest neighbour is of the same class")
multi = np.array([np.sum(labels == c) > 1 for c in labels])  # shapes alone in their class retrieve nothing
ax2.set_title(f"NN by class (overall {nn[multi].mean():.4f})")
fig2.tight_layout()
assert abs(nn[multi].mean() - metrics["NN"]) < 1e-12, "the saved metrics and the saved features disagree"

# %%
out = Path(os.environ.get("FIGURE_DIR", run_dir))
fig.savefig(out / "notebook_descriptors.png", dpi=110)
fig2.savefig(out / "notebook_nn_by_class.png", dpi=110)
print("saved", out / "notebook_descriptors.png", out / "notebook_nn_by_class.png")
