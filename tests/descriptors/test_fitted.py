"""Fitted descriptors (ShapeGoogle's BoF and SS-BoF): the contract, the arithmetic, and above all that no
evaluated shape ever reaches the vocabulary (cross-validation, nested cross-validation, the scikit-learn
transformer, retrieval)."""

import numpy as np
import pytest
from sklearn.model_selection import RepeatedStratifiedKFold, cross_val_score
from sklearn.pipeline import Pipeline
from sklearn.svm import LinearSVC

from specdesc import SpecdescError, compute_spectrum, describe, fit_descriptor
from specdesc.datasets import Dataset, ShapeRecord, Synthetic
from specdesc.descriptors import build_descriptor
from specdesc.descriptors.bof import BoF, SSBoF, soft_assign, word_spacing
from specdesc.evaluation import cross_validate, vocabulary_split
from specdesc.fitting import FoldFeatures
from specdesc.evaluation.tuning import nested_cv
from specdesc.feature_cache import feature_key
from specdesc.mesh.shapes import blob, icosphere, torus
from specdesc.pipeline import compute_features
from specdesc.sklearn import DescriptorTransformer

SMALL = {"n_words": 4, "n_samples": 40}


class Shapes(Dataset):
    """A few named meshes as a dataset; one of them can be swapped for another shape."""

    def __init__(self, meshes: dict, labels: dict):
        super().__init__()
        self.name = "shapes"
        self.meshes = dict(meshes)
        self._records = [ShapeRecord(n, labels[n], None) for n in meshes]

    def load(self, record):
        return self.meshes[record.name]

    def content_key(self, record):
        m = self.meshes[record.name]
        return f"{record.name}:{m.n_verts}:{float(np.asarray(m.verts).sum())!r}"


def shapes():
    meshes = {f"blob{i}": blob(2, seed=i) for i in range(4)}
    meshes.update({f"torus{i}": torus(R=1.0, r=0.3 + 0.05 * i) for i in range(4)})
    return Shapes(meshes, {n: n.rstrip("0123456789") for n in meshes})


@pytest.fixture(scope="module")
def spec():
    return compute_spectrum(blob(2, seed=3), BoF().request().spec, n_nonzero=15, vectors=True, cache=False)


# --- the arithmetic ---------------------------------------------------------------------------------------------------
def test_soft_assignment_by_hand():
    # x = 0.25 between words 0 and 1, sigma 0.5: weights exp(-0.0625 / 0.5) and exp(-0.5625 / 0.5), whose ratio is e
    theta = soft_assign([[0.25]], [[0.0], [1.0]], 0.5)
    np.testing.assert_allclose(theta[0], [np.e / (1 + np.e), 1 / (1 + np.e)], rtol=1e-12)
    # far from every word: still a distribution (log-sum-exp), the nearer word taking nearly all
    far = soft_assign([[1e3]], [[0.0], [1.0]], 0.01)
    np.testing.assert_allclose(far, [[0.0, 1.0]], atol=1e-300)
    assert word_spacing([[0.0], [1.0], [3.0], [7.0]]) == 1.5  # nearest: 1, 1, 2, 4


def test_the_bag_is_the_mass_weighted_mean_of_the_word_weights(spec):
    d = BoF(**SMALL).fit([BoF(**SMALL).sampler()(spec)])
    h = d.compute(spec)
    theta = d.word_weights(spec)
    np.testing.assert_allclose(h, spec.mass @ theta / spec.mass.sum(), rtol=1e-12)
    assert h.shape == (4,) and abs(h.sum() - 1) < 1e-12 and (h >= 0).all()


def test_the_spatially_sensitive_bag_is_the_heat_kernel_cooccurrence(spec):
    d = SSBoF(n_words=3, n_samples=40).fit([SSBoF(n_words=3, n_samples=40).sampler()(spec)])
    F = d.cooccurrence(spec)
    # against the dense kernel of the area-normalized shape: K = 1 + sum_i exp(-t l_i A) phi_i phi_i^T (phi_i scaled to a
    # unit mean square), and F = Theta^T a K a Theta with a the masses over the total
    m = spec.mass / spec.mass.sum()
    lam = spec.nonzero(15) * spec.area
    phi = spec.nonzero_vectors(15) * np.sqrt(spec.mass.sum())
    K = 1.0 + (phi * np.exp(-d.time * lam)) @ phi.T
    theta = d.word_weights(spec)
    np.testing.assert_allclose(F, theta.T @ (m[:, None] * K * m[None, :]) @ theta, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(F.sum(axis=1), BoF.encode(d, spec), rtol=1e-10)  # rows sum to the bag
    x = d.compute(spec)
    assert x.shape == (6,) and abs(x.sum() - 1) < 1e-10
    np.testing.assert_allclose(x, [F[0, 0], 2 * F[0, 1], 2 * F[0, 2], F[1, 1], 2 * F[1, 2], F[2, 2]], rtol=1e-12)


def test_a_bag_is_unchanged_by_a_scaling():
    train = Synthetic(n_classes=2, per_class=2)
    d = fit_descriptor(BoF(**SMALL), train, cache=False)
    m = blob(2, seed=5)
    big = m.__class__(np.asarray(m.verts) * 3.0, m.faces, name="big")
    np.testing.assert_allclose(describe(big, d, cache=False), describe(m, d, cache=False), rtol=1e-6, atol=1e-9)


# --- the contract ------------------------------------------------------------------------------------------------------
def test_a_bag_refuses_before_its_fit_and_in_the_pipeline(spec):
    with pytest.raises(SpecdescError, match="has not been"):
        BoF().compute(spec)
    with pytest.raises(SpecdescError, match="fit it on shapes that are not evaluated"):
        compute_features(Synthetic(n_classes=2, per_class=1), ["bof"], cache=False)
    with pytest.raises(SpecdescError, match="not a fitted descriptor"):
        fit_descriptor("shapedna", Synthetic(n_classes=2, per_class=1), cache=False)
    with pytest.raises(SpecdescError, match="cannot make 4 words"):
        BoF(n_words=4, n_samples=1).fit([np.zeros(8), np.zeros(8)])
    with pytest.raises(SpecdescError, match="whole number"):
        BoF().fit([np.zeros(7)])


def test_the_fit_is_seeded_and_ignores_the_training_order():
    ds = shapes()
    a = fit_descriptor(BoF(**SMALL), ds, cache=False)
    b = fit_descriptor(BoF(**SMALL), ds.select(list(reversed([r.name for r in ds.records()]))), cache=False)
    assert a.state_digest() == b.state_digest()
    samples = compute_features(ds, {"s": BoF(**SMALL).sampler()}, cache=False)["s"]
    rev = samples.subset(list(samples.names[::-1]))
    assert BoF(**SMALL).fit(rev).state_digest() == a.state_digest()
    # the seed is read (it draws the samples)
    assert fit_descriptor(BoF(**SMALL, seed=1), ds, cache=False).state_digest() != a.state_digest()


def test_the_state_is_saved_loaded_and_keys_the_feature_cache(tmp_path):
    ds = shapes()
    a = fit_descriptor(BoF(**SMALL), ds, names=["blob0", "torus0"], cache=False)
    b = fit_descriptor(BoF(**SMALL), ds, names=["blob1", "torus1"], cache=False)
    assert a.fitted_on_ == ["blob0", "torus0"]
    assert feature_key("x", a) != feature_key("x", b)  # two vocabularies never share a feature
    assert a == a.unfitted().load_state(a.save_state(tmp_path / "v")) and a != b
    with pytest.raises(SpecdescError, match="not by this"):
        BoF(n_words=5, n_samples=40).load_state(tmp_path / "v.npz")
    # the samples are shared by settings that differ only in what the fit makes of them
    assert BoF(n_words=4).sampler().get_params() == BoF(n_words=9, width=2.0).sampler().get_params()


# --- no evaluated shape reaches the vocabulary -------------------------------------------------------------------------
def folds(y, n_splits, n_repeats, seed=0):
    return list(RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
                .split(np.zeros((len(y), 1)), y))


def test_cross_validation_fits_each_training_fold_and_nothing_else():
    ds = shapes()
    F = FoldFeatures("bof", ds, cache=False, feature_cache=False, **SMALL)
    r = cross_validate(F, F.labels, n_splits=2, n_repeats=2)
    made = F.fits
    expected = [sorted(F.names[tr]) for tr, _ in folds(F.labels, 2, 2)]
    assert made == expected and len(r["fold_accuracies"]) == 4
    for fit, (_, te) in zip(made, folds(F.labels, 2, 2)):
        assert not set(fit) & set(F.names[te])


def test_the_vocabulary_does_not_move_when_a_test_shape_changes():
    ds = shapes()
    F = FoldFeatures("bof", ds, cache=False, feature_cache=False, **SMALL)
    tr, te = folds(F.labels, 2, 1)[0]
    marked = str(F.names[te[0]])
    other = shapes()
    other.meshes[marked] = icosphere(2)  # the marked test shape, altered
    G = FoldFeatures("bof", other, cache=False, feature_cache=False, **SMALL)
    assert F.fitted(tr).state_digest() == G.fitted(tr).state_digest()
    assert not np.allclose(F(tr)[te[0]], G(tr)[te[0]])  # the altered shape is described anew...
    np.testing.assert_array_equal(F(tr)[tr], G(tr)[tr])  # ...and the others exactly as before
    moved = shapes()
    moved.meshes[str(F.names[tr[0]])] = icosphere(2)  # a training shape altered: the vocabulary moves (the test can fail)
    H = FoldFeatures("bof", moved, cache=False, feature_cache=False, **SMALL)
    assert H.fitted(tr).state_digest() != F.fitted(tr).state_digest()


def test_nested_cross_validation_fits_on_the_outer_training_folds_only():
    ds = shapes()
    F = FoldFeatures("bof", ds, cache=False, feature_cache=False, **SMALL)
    X = compute_features(ds, ["shapedna"], cache=False)["shapedna"].subset(list(F.names)).X
    r = nested_cv([X, F], F.labels, Cs=(1.0,), n_splits=2, n_repeats=1, inner_splits=2)
    outer = folds(F.labels, 2, 1)
    assert F.fits == [sorted(F.names[tr]) for tr, _ in outer]
    assert all(not set(fit) & set(F.names[te]) for fit, (_, te) in zip(F.fits, outer))
    assert len(r["fold_accuracies"]) == 2


class Spy(DescriptorTransformer):
    seen: list = []

    def fit(self, X=None, y=None):
        Spy.seen.append(sorted(s.name for s in X))
        return super().fit(X, y)


def test_the_transformer_is_fitted_on_the_training_fold_alone():
    ds = shapes()
    X = [ds.load(r) for r in ds.records()]
    y = [r.label for r in ds.records()]
    for m, r in zip(X, ds.records()):
        m.name = r.name
    Spy.seen = []
    pipe = Pipeline([("d", Spy("bof", cache=False, **SMALL)), ("svm", LinearSVC())])
    cross_val_score(pipe, X, y, cv=2)
    from sklearn.model_selection import StratifiedKFold

    expected = [sorted(X[i].name for i in tr) for tr, _ in StratifiedKFold(2).split(np.zeros(len(y)), y)]
    assert Spy.seen == expected
    t = DescriptorTransformer("bof", cache=False, **SMALL).fit(X[:2] + X[4:6])
    before = t.descriptor_.state_digest()
    X[3] = icosphere(2)  # a shape it was not fitted on, altered
    assert t.fit(X[:2] + X[4:6]).descriptor_.state_digest() == before
    with pytest.raises(SpecdescError, match="call fit"):
        DescriptorTransformer("bof", cache=False).transform(X[:1])


def test_retrieval_vocabularies_leave_the_database_out():
    from omegaconf import OmegaConf

    from experiments.config import compute, vocabulary_of

    ds = shapes()
    cfg = OmegaConf.create({"compute": {"n_jobs": 1, "cache": False, "check": False, "progress": False,
                                        "backend": "serial", "feature_cache": False},
                            "paths": {"cache": None}, "vocabulary": {"source": "split", "fraction": 0.5, "seed": 0}})
    vocab = vocabulary_of(cfg, ds, "shapes")
    assert not set(vocab.names) & set(vocab.database) and len(vocab.database) == 4
    fs = compute(cfg, {"bof": BoF(**SMALL)}, dataset=ds, vocabulary=vocab)["bof"]
    assert sorted(fs.names) == sorted(vocab.database)  # retrieval among the shapes the vocabulary never saw
    # the vocabulary does not move when a database shape changes
    d1 = fit_descriptor(BoF(**SMALL), ds, names=vocab.names, cache=False)
    other = shapes()
    other.meshes[vocab.database[0]] = icosphere(2)
    assert fit_descriptor(BoF(**SMALL), other, names=vocab.names, cache=False).state_digest() == d1.state_digest()
    with pytest.raises(SpecdescError, match="cannot be shapes itself"):
        vocabulary_of(cfg, ds, "shapes", {"source": "shapes"})


def test_a_vocabulary_split_is_stratified_and_disjoint():
    names = [f"a{i}" for i in range(5)] + [f"b{i}" for i in range(3)] + ["c0"]
    labels = [n[0] for n in names]
    vocab, db = vocabulary_split(names, labels, fraction=0.5, seed=3)
    assert not set(vocab) & set(db) and sorted(vocab + db) == sorted(names)
    assert sum(n.startswith("a") for n in vocab) == 2 and sum(n.startswith("b") for n in vocab) == 2  # round(2.5), round(1.5)
    assert "c0" in vocab  # a class of one gives its shape to the vocabulary
    assert vocabulary_split(names, labels, seed=3) == (vocab, db)
    with pytest.raises(SpecdescError, match="fraction"):
        vocabulary_split(names, labels, fraction=1.0)
