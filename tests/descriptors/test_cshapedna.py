import numpy as np
import pytest

from specdesc import SpecdescError, describe
from specdesc.descriptors import CShapeDNA
from specdesc.mesh.shapes import blob
from specdesc.spectrum import Spectrum


def fake_spectrum(evals, area=2.0, n_components=1):
    evals = np.concatenate([np.zeros(n_components), evals])
    return Spectrum(evals=evals, evecs=None, mass=np.ones(4), n_components=n_components, area=area,
                    volume=float("nan"), n_verts=4, operator="cotangent")


def test_formula_by_hand():
    """s_i = A l_i - 4 pi i; the DFT of 4 values by hand: X_0 = sum s, X_1 = s0 - s2 - i(s1 - s3)..."""
    area = 2.0
    lam = np.array([1.0, 3.0, 4.0, 8.0])
    s = area * lam - 4 * np.pi * np.arange(1, 5)
    x0 = abs(s.sum())
    x1 = abs(complex(s[0] - s[2], -(s[1] - s[3])))
    x2 = abs(s[0] - s[1] + s[2] - s[3])
    got = CShapeDNA(n_eigs=4, n_coeffs=3)(fake_spectrum(lam, area))
    np.testing.assert_allclose(got, [x0, x1, x2], rtol=1e-12)


def test_zero_modes_skipped():
    lam = np.array([1.0, 3.0, 4.0, 8.0])
    np.testing.assert_allclose(CShapeDNA(n_eigs=4, n_coeffs=3)(fake_spectrum(lam, n_components=3)),
                               CShapeDNA(n_eigs=4, n_coeffs=3)(fake_spectrum(lam, n_components=1)))


def test_too_many_coefficients_rejected():
    with pytest.raises(SpecdescError, match="distinct DFT coefficients"):
        describe(blob(2), "cshapedna", n_eigs=10, n_coeffs=7, cache=False)


def test_default_dimension_is_33():
    assert describe(blob(3, seed=41), "cshapedna", cache=False).shape == (33,)
