"""Peer cases from python-control control/tests/xferfcn_test.py: minreal."""

import numpy as np
import pytest

import fotf

S = fotf.fotf("s")


def _polys(G):
    """Numerator and denominator coefficients (descending powers of s), den monic."""
    def poly(coef, orders):
        deg = np.round(orders).astype(int)
        out = np.zeros(deg.max() + 1)
        out[deg.max() - deg] = coef
        return out

    num, den = poly(G.num, G.num_orders), poly(G.den, G.den_orders)
    return num / den[0], den / den[0]


def test_minreal():
    # xferfcn_test.py::TestXferFcn::test_minreal (assert_array_almost_equal)
    h = (S + 1) * (S + 2.00000000001) / (S + 2) / (S**2 + S + 1)
    hm = fotf.minreal(h, verbose=False)
    num, den = _polys(hm)
    np.testing.assert_array_almost_equal(num, [1.0, 1.0])
    np.testing.assert_array_almost_equal(den, [1.0, 1.0, 1.0])
    assert hm.delay == h.delay


def test_minreal_2():
    # xferfcn_test.py::TestXferFcn::test_minreal_2
    G = 6205 / (S * (S**2 + 13 * S + 1281))
    H2a = fotf.feedback(G, 1) / (1 / (S + 5))
    num, den = _polys(fotf.minreal(H2a, verbose=False))
    np.testing.assert_array_almost_equal(num, [6205.0])
    np.testing.assert_array_almost_equal(den, [1.0, 8.0, 1241.0])


def test_minreal_fractional(capsys):
    # beyond python-control: the same rule in lambda = s^0.5; the response is unchanged
    G = fotf.FOTF([1.0, 1.0 + 1e-12], [0.5, 0.0], [1.0, 3.0, 2.0], [1.0, 0.5, 0.0])
    Gm = fotf.minreal(G)
    assert "1 states have been removed" in capsys.readouterr().out
    assert np.array_equal(Gm.den_orders, [0.5, 0.0])
    w = 1j * np.geomspace(1e-2, 1e2, 9)
    np.testing.assert_allclose(Gm(w), G(w), rtol=1e-10)
    np.testing.assert_allclose(Gm(w), 1 / (np.sqrt(w) + 2), rtol=1e-10)
    # nothing to cancel: the same system back
    H = fotf.fotf("1/(s^0.5 + 3)")
    assert fotf.minreal(H, verbose=False) is H
    with pytest.raises(ValueError, match="tol"):
        fotf.minreal(H, tol=-1.0)
