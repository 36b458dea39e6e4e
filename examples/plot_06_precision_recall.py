"""
Precision-recall of every descriptor on the synthetic set
=========================================================

Every registered descriptor with its defaults on the embedded synthetic set (one pass: each shape and
operator solved once), ranked by mAP, and its precision-recall curve as the Princeton Shape Benchmark
draws it. The fitted descriptors (the bags of words) learn their vocabulary from another synthetic set,
of another seed, so that it never sees the shapes it is scored on.
"""

from specdesc import DESCRIPTORS, build_descriptor, fit_descriptor, plotting
from specdesc.datasets import build_dataset
from specdesc.evaluation import RECALL_LEVELS, retrieve
from specdesc.pipeline import compute_features

ds = build_dataset("synthetic")
vocabulary_set = build_dataset("synthetic", seed=1)
descs = {n: build_descriptor(n) for n in DESCRIPTORS.names()}
for n, d in descs.items():
    if getattr(d, "needs_fit", False):
        descs[n] = fit_descriptor(d, vocabulary_set, n_jobs=2, progress=False)
feats = compute_features(ds, descs, n_jobs=2, progress=False)
scores = {n: retrieve(fs)[0] for n, fs in feats.items()}
for n in sorted(scores, key=lambda n: -scores[n]["mAP"]):
    print(f"{DESCRIPTORS.label(n):24s} mAP {scores[n]['mAP']:.3f}  FT {scores[n]['FT']:.3f}  NN {scores[n]['NN']:.3f}")
lines = {DESCRIPTORS.label(n): (list(RECALL_LEVELS), s["pr"]) for n, s in scores.items()}
fig = plotting.curves({"synthetic": lines}, xlabel="recall", ylabel="precision", title="Precision-recall")
