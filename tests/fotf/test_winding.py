"""Stability, poles, H2 norm and step response for orders without a usable commensurate order.

Issue 19: ``1/(s^1.4142135 + 2 s^0.5 + 1)`` has the commensurate order 0.000507614
(degree 2786 > stability.max_degree), and every call raised. Independent references:
the roots of the exact pseudo-polynomial by mpmath's ``findroot`` at 30 digits from a
grid of starting points (so the set is found without fotf), the H2 integral by mpmath
``quad``, the step response by mpmath's Talbot inversion, and closed-form root counts
for ``s + K exp(-s)`` and for polynomials (numpy's roots).
"""

import math

import mpmath
import numpy as np
import pytest

import fotf
from fotf.winding import QuasiPolynomial, sector_zero_count

A = 1.4142135
SYSTEM = f"1/(s^{A}+2*s^0.5+1)"


def _pseudo(c1, c0):
    return lambda s: s**A + c1 * s**0.5 + c0  # mpmath's principal branch


def _mp_roots(c1, c0):
    """All zeros of s^A + c1 s^0.5 + c0 on the principal sheet, by findroot from a grid."""
    mpmath.mp.dps = 30
    f = _pseudo(c1, c0)
    found = []
    for r in (0.3, 1.0, 2.0, 4.0):
        for th in np.linspace(-3.0, 3.0, 13):
            try:
                z = mpmath.findroot(f, mpmath.mpc(r * math.cos(th), r * math.sin(th)))
            except (ValueError, ZeroDivisionError):
                continue
            if abs(mpmath.arg(z)) < mpmath.pi and abs(f(z)) < mpmath.mpf(10) ** -25:
                zc = complex(z)
                if all(abs(zc - w) > 1e-8 for w in found):
                    found.append(zc)
    return np.sort_complex(np.array(found))


def test_the_issue_system_is_stable_by_the_argument_principle():
    G = fotf.fotf(SYSTEM)
    with pytest.raises(ValueError, match="max_degree"):
        G.commensurate_order()
    res = G.stability()
    assert res.stable is True and res.method == "argument principle" and res.rhp_zeros == 0
    assert G.is_stable() is True
    # the independent root set: none in the closed right half plane
    roots = _mp_roots(2.0, 1.0)
    assert roots.size == 2 and np.all(roots.real < 0)


def test_poles_match_mpmath_roots():
    G = fotf.fotf(SYSTEM)
    p = G.poles()
    ref = _mp_roots(2.0, 1.0)
    assert p.shape == ref.shape
    assert np.allclose(p, ref, rtol=1e-12, atol=0)


def test_unstable_variant_counts_and_locates_its_right_half_plane_roots():
    G = fotf.fotf(f"1/(s^{A}-2*s^0.5+1)")
    res = G.stability()
    ref = _mp_roots(-2.0, 1.0)
    assert res.stable is False and res.rhp_zeros == int(np.sum(ref.real > 0)) == 2
    assert np.allclose(G.poles(), ref, rtol=1e-12, atol=0)


def test_h2_norm_against_mpmath_quad():
    G = fotf.fotf(SYSTEM)
    mpmath.mp.dps = 20

    def power(w):
        return 1 / abs((1j * w) ** A + 2 * (1j * w) ** 0.5 + 1) ** 2

    ref = math.sqrt(float(mpmath.quad(power, [0, 1, 10, 100, mpmath.inf])) / math.pi)
    assert fotf.h2_norm(G) == pytest.approx(ref, rel=1e-10)


def test_laplace_step_response_against_talbot():
    G = fotf.fotf(SYSTEM)
    t = np.array([0.1, 0.5, 1.0, 3.0, 10.0, 30.0])
    y = fotf.step_response(G, t, method="laplace").outputs
    mpmath.mp.dps = 30

    def F(s):
        return 1 / (s * (s**A + 2 * s**0.5 + 1))

    ref = np.array([float(mpmath.invertlaplace(F, tt, method="talbot")) for tt in t])
    assert np.allclose(y, ref, rtol=0, atol=1e-12)


def test_closed_loop_of_the_issue_system():
    T = fotf.feedback(fotf.fotf(SYSTEM))
    assert isinstance(T, fotf.FOTF)
    assert T.is_stable() is True
    assert np.allclose(T.poles(), _mp_roots(2.0, 2.0), rtol=1e-12, atol=0)


def test_zero_on_the_imaginary_axis_is_marginal():
    # s^A + c1 s^0.5 + c0 with a zero at s = +-2j: solve for the real c1, c0
    w = 2.0
    jA = (1j * w) ** A
    j5 = (1j * w) ** 0.5
    c1 = -jA.imag / j5.imag
    c0 = -(jA.real + c1 * j5.real)
    G = fotf.FOTF([1.0], [0.0], [1.0, c1, c0], [A, 0.5, 0.0])
    res = G.stability()
    assert res.stable is False and res.rhp_zeros is None
    assert "imaginary axis" in res.reason and "2j" in res.reason


def test_undecided_within_the_point_budget(monkeypatch):
    G = fotf.fotf(SYSTEM)
    monkeypatch.setitem(fotf.config.defaults, "stability.winding_max_points", 10)
    res = G.stability()
    assert res.stable is None and not res.decided
    assert "winding_max_points=10" in res.reason
    with pytest.raises(ValueError, match="undecided"):
        bool(res)
    with pytest.raises(ValueError, match="undecided"):
        G.is_stable()


@pytest.mark.parametrize(
    "K, expected",
    [(1.0, 0), (1.5, 0), (1.6, 2), (5.0, 2), (7.8, 2), (8.0, 4), (14.0, 4), (14.2, 6)],
)
def test_delay_quasi_polynomial_count_closed_form(K, expected):
    """s + K e^{-s}: zeros cross the axis at s = j w, w = pi/2 + 2 n pi, at K = w."""
    crossings = [math.pi / 2 + 2 * math.pi * n for n in range(5)]
    assert expected == 2 * sum(K > c for c in crossings)
    res = sector_zero_count(
        QuasiPolynomial.from_terms(np.array([1.0, K]), np.array([1.0, 0.0]), np.array([0.0, 1.0])),
        math.pi / 2,
        boundary_tol=1e-12,
    )
    assert res.count == expected


@pytest.mark.parametrize("seed", range(12))
def test_polynomial_counts_against_numpy_roots(seed):
    rng = np.random.default_rng(seed)
    coef = rng.normal(size=rng.integers(3, 9))
    coef[0] = abs(coef[0]) + 0.1
    roots = np.roots(coef)
    if np.min(np.abs(roots.real)) < 1e-6 * max(1.0, np.max(np.abs(roots))):
        pytest.skip("a root on the imaginary axis")
    orders = np.arange(coef.size - 1, -1, -1.0)
    for theta, expected in ((math.pi / 2, np.sum(roots.real > 0)), (math.pi, None)):
        P = QuasiPolynomial.from_terms(coef, orders)
        res = sector_zero_count(P, theta, boundary_tol=1e-12)
        if expected is None:  # the whole cut plane: all roots off the negative axis
            on_cut = np.sum((roots.real < 0) & (np.abs(roots.imag) < 1e-12))
            assert res.count == (coef.size - 1 if not on_cut else None)
        else:
            assert res.count == expected


def test_zeros_without_a_commensurate_order():
    G = fotf.fotf(f"(s^{A}+2*s^0.5+2)/(s^2+3*s+2)")
    assert np.allclose(G.zeros(), _mp_roots(2.0, 2.0), rtol=1e-12, atol=0)
    assert np.allclose(np.sort(G.poles().real), [-2.0, -1.0], rtol=1e-12)
