"""The figures say what they show: a marker per class, the PCA axes' variance, a perceptually uniform
colour map for distances, a mark where a curve has no value (issue 22's figure findings)."""

import numpy as np

from specdesc import plotting


def _points_by_marker(fig):
    """{marker path vertices (as a key): number of points} over every scatter of every axes."""
    out = {}
    for ax in fig.axes:
        for c in ax.collections:
            key = tuple(np.round(c.get_paths()[0].vertices, 3).ravel())
            out[key] = out.get(key, 0) + len(c.get_offsets())
    return out


def test_classes_get_distinct_markers_and_the_axes_their_variance():
    labels = np.repeat(["david", "michael", "cat"], 4)
    X = np.random.default_rng(0).normal(size=(12, 5))
    X[:, 0] *= 10  # one dominant direction
    for fig in (plotting.pca_scatter(X, labels), plotting.pca_grid({"a": (X, labels), "b": (X, labels)})):
        markers = _points_by_marker(fig)
        assert len(markers) == 3  # david's points are not michael's shape: one covering the other shows
        ax = fig.axes[0]
        assert "%" in ax.get_xlabel() and "%" in ax.get_ylabel()
        first = float(ax.get_xlabel().split("(")[1].split("%")[0])
        assert first > 50  # PC 1 holds the dominant direction's variance


def test_distance_matrices_use_a_perceptually_uniform_map():
    D = np.abs(np.subtract.outer(np.arange(6.0), np.arange(6.0)))
    for fig in (plotting.distance_matrix(D, list("aabbcc")), plotting.distance_grid({"x": (D, list("aabbcc"))})):
        assert fig.axes[0].images[0].get_cmap().name == plotting.DISTANCE_CMAP == "viridis"


def test_a_failed_point_is_marked_not_left_blank(tmp_path):
    fig = plotting.curves({"sampling": {"LESI": ([1, 5], [0.6, None])}}, xlabel="strength", ylabel="mAP",
                          failed={"sampling": {"LESI": [5]}})
    crosses = [ln for ln in fig.axes[0].lines if ln.get_marker() == "x"]
    assert len(crosses) == 1 and list(crosses[0].get_xdata()) == [5]
    assert any(t.get_text() == "every shape failed" for t in fig.legends[0].get_texts())
    path = plotting.save(fig, tmp_path / "c.png")
    assert path.stat().st_size > 0


def test_a_grid_title_sits_on_its_panels(tmp_path):
    """Several figures had a blank band under the title: the grid is laid out by constrained layout."""
    X = np.random.default_rng(1).normal(size=(30, 4))
    fig = plotting.pca_grid({f"d{i}": (X, np.repeat(list("abc"), 10)) for i in range(10)}, title="ten panels")
    assert fig.get_layout_engine().__class__.__name__ == "ConstrainedLayoutEngine"
    fig.canvas.draw()
    title_bottom = fig._suptitle.get_window_extent().y0
    panels_top = max(ax.get_window_extent().y1 for ax in fig.axes if ax.get_visible() and ax.axison)
    assert 0 <= title_bottom - panels_top < 0.05 * fig.bbox.height


def test_surfaces_draw_meshes_clouds_and_say_why_a_shape_is_missing(tmp_path):
    from specdesc import sample_points
    from specdesc.mesh.shapes import icosphere

    m = icosphere(2)
    small = m.with_verts(m.verts * 0.5)
    fig = plotting.surfaces({"mesh": (m, m.verts[:, 2]), "half": (small, None), "cloud": (sample_points(m, 500), None),
                             "missing": (None, "refused: no pairs to weld")}, ncols=2, share_rows=True)
    axes = fig.axes
    assert len(axes) == 4 and axes[3].texts[0].get_text().startswith("refused")
    # one scale in a row: the half-size sphere sits in the same limits as the full one
    assert axes[0].get_xlim() == axes[1].get_xlim()
    plotting.save(fig, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 5_000
