"""plotting.surfaces: colour scales."""


def test_signed_values_are_drawn_on_a_scale_centred_at_zero():
    """Issue 34: the eigenfunction panels' blue-red map was not centred at 0, so white was not zero. With
    centred=True the colour bar runs from -m to m (m the 99th percentile of |values|)."""
    import numpy as np

    from specdesc import plotting
    from specdesc.mesh.shapes import icosphere

    m = icosphere(2)
    vals = m.verts[:, 2] + 0.5  # from -0.5 to 1.5: the uncentred scale would put white at 0.5
    fig = plotting.surfaces({"z": (m, vals)}, cmap="RdBu_r", centred=True, colorbar=True)
    cbar = [a for a in fig.axes if a.get_label() == "<colorbar>"][0]
    lo, hi = cbar.get_ylim()
    assert lo == -hi and hi == np.percentile(np.abs(vals), 99)
    fig = plotting.surfaces({"z": (m, vals)}, cmap="RdBu_r", colorbar=True)
    lo, hi = [a for a in fig.axes if a.get_label() == "<colorbar>"][0].get_ylim()
    assert lo != -hi
