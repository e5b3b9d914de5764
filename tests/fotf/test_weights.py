"""Weights of GL and Lubich BDF: compared with mpmath series at high precision."""

import math

import mpmath as mp
import numpy as np
import pytest

from fotf.weights import gl_weights, lubich_weights

#: polynomial coefficients of delta_p(z) = sum_{k=1}^p (1 - z)^k / k
DELTA = {
    1: ["1", "-1"],
    2: ["3/2", "-2", "1/2"],
    3: ["11/6", "-3", "3/2", "-1/3"],
}


def miller_power(poly, alpha, n):
    """Coefficients of P(z)^alpha by J. C. P. Miller's recurrence in mpmath."""
    p = [mp.mpf(mp.fraction(*map(int, c.split("/"))) if "/" in c else c) for c in poly]
    a = mp.mpf(alpha)
    c = [p[0] ** a]
    for m in range(1, n):
        s = mp.mpf(0)
        for k in range(1, min(m, len(p) - 1) + 1):
            s += ((a + 1) * k - m) * p[k] * c[m - k]
        c.append(s / (m * p[0]))
    return np.array([float(x) for x in c])


@pytest.mark.parametrize("alpha", [0.5, -0.5, 1.7, -2.3, 0.05])
def test_gl_weights_are_signed_binomials(alpha):
    w = gl_weights(alpha, 40)
    ref = [float((-1) ** j * mp.binomial(alpha, j)) for j in range(40)]
    assert np.allclose(w, ref, rtol=1e-13, atol=1e-300)


@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("alpha", [0.37, -1.3, 2.2, -0.5])
def test_lubich_weights_match_miller_recurrence(order, alpha):
    with mp.workdps(40):
        ref = miller_power(DELTA[order], alpha, 200)
    w = lubich_weights(alpha, 200, order)
    scale = np.maximum(np.abs(ref), 1e-3 * np.max(np.abs(ref)))
    assert np.max(np.abs(w - ref) / scale) < 1e-12


def test_lubich_weights_long_tail_matches_asymptotics():
    # omega_n ~ n^(-alpha-1) / Gamma(-alpha) for large n (singularity at z = 1)
    alpha, n = 0.6, 200_000
    w = lubich_weights(alpha, n, 3)
    k = np.array([50_000, 199_999])
    asym = k ** (-alpha - 1) / math.gamma(-alpha)
    assert np.allclose(w[k], asym, rtol=1e-4)


@pytest.mark.parametrize("order", [2, 3])
def test_bdf_quadrature_has_its_order_for_smooth_start(order):
    # I^0.5 t^4 = Gamma(5)/Gamma(5.5) t^4.5 ; plain quadrature converges with order p
    errs = []
    for n in (100, 200):
        h = 1.0 / n
        t = h * np.arange(n + 1)
        w = lubich_weights(-0.5, n + 1, order) * h**0.5
        y = np.convolve(w, t**4)[: n + 1]
        errs.append(abs(y[-1] - math.gamma(5) / math.gamma(5.5)))
    assert 0.85 * 2**order < errs[0] / errs[1] < 1.2 * 2**order


def test_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        gl_weights(float("nan"), 3)
    with pytest.raises(TypeError, match="alpha"):
        gl_weights("1", 3)
    with pytest.raises(ValueError, match="n must"):
        lubich_weights(0.5, -1)
    with pytest.raises(ValueError, match="order must be 1, 2 or 3"):
        lubich_weights(0.5, 3, order=4)
