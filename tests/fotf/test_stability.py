"""Tests of the commensurate order, poles/zeros and Matignon's stability test.

Independent references: closed-form roots, python-control's poles for integer
orders, and the argument principle (winding number of D(s) along the boundary
of the right half plane on the principal sheet).
"""

import importlib
import math

import control
import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fotf
from fotf import FOTF


def _den_values(coef, orders, s):
    out = np.zeros(s.shape, dtype=complex)
    nz = s != 0  # at s = 0 only the constant term remains (orders >= 0)
    log_s = np.log(s[nz])
    for c, o in zip(coef, orders, strict=True):
        if o == 0:
            out += c
        else:
            out[nz] += c * np.exp(o * log_s)
    return out


def rhp_zero_count(coef, orders, radius):
    """Zeros of sum c_k s^o_k (o_k >= 0, nonzero constant) with Re s > 0, by winding.

    Closed contour: the right half circle of `radius` (counterclockwise), then the
    imaginary axis from +j radius down to -j radius; the path is refined until the
    phase of D changes by less than 0.2 rad between samples.
    """
    arc = radius * np.exp(1j * np.linspace(-np.pi / 2, np.pi / 2, 2001))
    w = np.logspace(-300, np.log10(radius), 4001)  # roots can sit very close to 0
    path = np.concatenate([arc, 1j * w[::-1], -1j * w, arc[:1]])
    for _ in range(40):
        d = _den_values(coef, orders, path)
        step = np.angle(d[1:] / d[:-1])
        coarse = np.abs(step) > 0.2
        if not np.any(coarse):
            break
        idx = np.flatnonzero(coarse)
        path = np.insert(path, idx + 1, 0.5 * (path[idx] + path[idx + 1]))
    else:
        raise AssertionError("winding path could not be refined (root on the contour?)")
    turns = np.sum(step) / (2 * np.pi)
    assert abs(turns - round(turns)) < 1e-6
    return round(turns)


def _radius(G):
    """Generous bound on |s| of any root on the principal sheet (Cauchy bound in w)."""
    q = G.commensurate_order()
    a = np.abs(G.den)
    return 4.0 * (1.0 + a[1:].max() / a[0]) ** (1.0 / q) if a.size > 1 else 10.0


# ------------------------------------------------------- commensurate order
@pytest.mark.parametrize(
    "orders, q",
    [
        ([0.1, 0.8, 1.0], 0.1),
        ([0.5, 1.5], 0.5),
        ([2.0, 4.0], 1.0),  # capped to q <= 1
        ([2.5], 2.5 / 3),
        ([1.2, 0.9], 0.3),
        ([0.25, -0.75], 0.25),
    ],
)
def test_commensurate_order(orders, q):
    G = FOTF([1.0], [0.0], [1.0] * len(orders) + [1.0], orders + [0.0])
    assert G.commensurate_order() == pytest.approx(q, rel=1e-12)
    for o in orders:
        assert abs(o / q - round(o / q)) < 1e-9


def test_commensurate_order_approximation_and_limits():
    # a single irrational order needs no approximation: q = sqrt(2)/2
    single = FOTF([1.0], [0.0], [1.0, 1.0], [math.sqrt(2), 0.0])
    assert single.commensurate_order() == pytest.approx(math.sqrt(2) / 2, rel=1e-15)
    G = FOTF([1.0], [0.0], [1.0, 1.0, 1.0], [math.sqrt(2), 1.0, 0.0])
    for tol in [1e-3, 1e-4, 1e-6]:
        q = G.commensurate_order(tol=tol)
        for o in [math.sqrt(2), 1.0]:
            assert abs(o - round(o / q) * q) <= tol
    with pytest.raises(ValueError, match="max_degree"):
        G.commensurate_order(tol=1e-13)
    with pytest.raises(ValueError, match="tol must be"):
        G.commensurate_order(tol=-1.0)
    assert fotf.fotf(3.0).commensurate_order() == 1.0


# ------------------------------------------------------------ known answers
@pytest.mark.parametrize(
    "text, stable, words",
    [
        ("1/(s^2.1+1)", False, "unstable"),
        ("1/(s^1.5+1)", True, "stable"),
        ("1/(s^2+1)", False, "boundary"),
        ("1/(s-1)", False, "unstable"),
        ("1/(s + 3 + 0.1 s^-0.1 + s^0.8)", True, "stable"),
        ("1/s^0.5", False, "pole at s=0"),
        ("1/(s*(s+1))", False, "pole at s=0"),
        ("(s+1)/(s^0.5+2)", False, "improper"),
        ("1/(s^1.99+1)", True, "stable"),
        ("1/(s^2.01+1)", False, "unstable"),
        ("exp(-2*s)/(s^0.7+1)", True, "stable"),
        ("3", True, "stable"),
    ],
)
def test_known_stability(text, stable, words):
    res = fotf.stability(fotf.fotf(text))
    assert res.stable is stable
    assert bool(res) is stable
    assert words in res.reason
    assert res.critical_arg == pytest.approx(res.q * math.pi / 2)
    assert fotf.fotf(text).is_stable() is stable


def test_s_alpha_plus_one_against_closed_form():
    """s^a = -1 has principal-sheet roots arg s = +-pi/a: stable iff a < 2."""
    for a in [0.3, 0.9, 1.2, 1.8, 1.999, 2.001, 2.4]:
        G = FOTF([1.0], [0.0], [1.0, 1.0], [a, 0.0])
        assert G.is_stable() is (a < 2), a
        # for a < 1, pi/a > pi: no root on the principal sheet
        expected = np.sort_complex(np.exp(1j * np.pi / a * np.array([-1, 1]))) if a > 1 else []
        assert np.allclose(G.poles(), expected, atol=1e-9), a


@pytest.mark.parametrize("delta, stable", [(1e-6, True), (-1e-6, False), (0.0, False)])
def test_root_just_inside_outside_boundary(delta, stable):
    """q=0.5, roots w = r e^{+-j phi}: stable iff phi > q pi/2 = pi/4."""
    r, phi = 1.7, math.pi / 4 + delta
    # (w - w1)(w - conj w1) with w = s^0.5
    G = FOTF([1.0], [0.0], [1.0, -2 * r * math.cos(phi), r * r], [1.0, 0.5, 0.0])
    res = G.stability()
    assert res.q == 0.5
    assert res.stable is stable
    assert res.min_margin == pytest.approx(delta, abs=1e-12)
    if delta == 0.0:
        assert "boundary" in res.reason
    # poles s = w^2 = r^2 e^{+-2j phi}
    expected = np.sort_complex(r * r * np.exp(2j * phi * np.array([-1, 1])))
    assert np.allclose(G.poles(), expected, rtol=1e-12)


# ------------------------------------------------------------ poles / zeros
def test_poles_principal_sheet_convention():
    assert fotf.poles(fotf.fotf("1/(s^0.5 + 1)")).size == 0
    assert np.allclose(fotf.poles(fotf.fotf("1/(s^0.5 - 1)")), [1.0])
    # s^1.5 + 1: w^3 + 1 (w = s^0.5), roots e^{+-j pi/3} on the sheet, -1 not
    p = fotf.fotf("1/(s^1.5 + 1)").poles()
    expected = np.sort_complex(np.exp(2j * np.pi / 3 * np.array([-1, 1])))
    assert np.allclose(p, expected, rtol=1e-12)
    for pole in p:
        assert abs(pole**1.5 + 1) < 1e-12  # principal-branch check by hand
    z = fotf.zeros(fotf.fotf("(s^0.5 - 2)(s^0.5 + 3)/(s^2 + 1)"))
    assert np.allclose(z, [4.0])
    assert fotf.zeros(fotf.fotf("0")).size == 0
    assert np.allclose(fotf.poles(fotf.fotf("1/(s^0.5 (s + 2))")), [-2.0, 0.0])


@pytest.mark.parametrize(
    "roots",
    [
        [-1.0, -2.0, -3.0],
        [-0.5 + 2j, -0.5 - 2j, -4.0],
        [0.3 + 1j, 0.3 - 1j, -1.0],
        [2.0, -1.0],
        [-1e-3, -10.0, -100.0],
    ],
)
def test_integer_order_poles_match_control(roots):
    den = np.real(np.poly(roots))
    tf = control.tf([1.0, 5.0], den)
    G = fotf.fotf(tf)
    assert np.allclose(np.sort_complex(G.poles()), np.sort_complex(tf.poles()), rtol=1e-9)
    assert np.allclose(G.zeros(), tf.zeros())
    assert G.is_stable() is bool(np.all(tf.poles().real < 0))


def test_single_irrational_order_exact():
    G = FOTF([1.0], [0.0], [1.0, 0.5], [math.sqrt(2), 0.0])
    res = G.stability()
    assert not res.approximated and res.stable is True
    # closed form: s^a = -0.5 -> s = 0.5^{1/a} e^{+-j pi/a}
    a = math.sqrt(2)
    expected = 0.5 ** (1 / a) * np.exp(1j * np.pi / a * np.array([-1, 1]))
    assert np.allclose(G.poles(), np.sort_complex(expected), rtol=1e-12)
    assert rhp_zero_count(G.den, G.den_orders, 20.0) == 0


@pytest.mark.parametrize("c1, c0", [(0.5, 1.0), (-2.5, 2.0), (-0.3, 1.0)])
def test_non_commensurate_orders_are_approximated_and_said_so(c1, c0):
    """s^sqrt(2) + c1 s + c0: Matignon on approximated orders vs exact winding."""
    G = FOTF([1.0], [0.0], [1.0, c1, c0], [math.sqrt(2), 1.0, 0.0])
    res = G.stability(tol=1e-4)  # degree 99 in w; the default 1e-6 gives degree 1393
    assert res.approximated and "approximated" in res.reason
    n_rhp = rhp_zero_count(G.den, G.den_orders, 50.0)
    assert res.stable is (n_rhp == 0)
    # the poles found are roots of the exact denominator up to the approximation
    for p in G.poles(tol=1e-4):
        d = p ** math.sqrt(2) + c1 * p + c0
        assert abs(d) < 1e-3 * (abs(p) ** math.sqrt(2) + abs(c1 * p) + abs(c0))


def test_fopid_closed_loop_argument_principle():
    G = fotf.fotf("1/(s + 3 + 0.1 s^-0.1 + s^0.8)")
    # normalised: den s^1.1 + s^0.9 + 3 s^0.1 + 0.1 (multiplied through by s^0.1)
    assert np.allclose(G.den_orders, [1.1, 0.9, 0.1, 0.0])
    assert G.is_stable()
    assert rhp_zero_count(G.den, G.den_orders, _radius(G)) == 0


_orders = st.lists(st.integers(1, 12), min_size=1, max_size=3, unique=True)


@settings(max_examples=30, deadline=None)
@given(
    _orders,
    st.lists(st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.05), min_size=3, max_size=3),
    st.floats(0.1, 3.0),
)
def test_matignon_agrees_with_argument_principle(multiples, coefs, const):
    """Random commensurate (q = 0.2) denominators: two independent methods agree."""
    orders = [0.2 * m for m in multiples] + [0.0]
    G = FOTF([1.0], [0.0], coefs[: len(multiples)] + [const], orders)
    res = G.stability()
    assume(abs(res.min_margin) >= 1e-6)  # a root on the imaginary axis: no winding number
    n_rhp = rhp_zero_count(G.den, G.den_orders, _radius(G))
    assert res.stable is (n_rhp == 0)
    assert int(np.sum(G.poles().real > 0)) == n_rhp


def test_result_fields():
    res = fotf.stability(fotf.fotf("1/(s^0.8 + 2)"))
    assert res.q == pytest.approx(0.8)
    # w + 2 = 0 -> w = -2, |arg w| = pi
    assert np.allclose(res.roots_w, [-2.0])
    assert res.min_margin == pytest.approx(math.pi - 0.4 * math.pi)
    assert fotf.fotf("1/(s^0.8 + 2)").poles().size == 0  # |arg w| = pi > q pi
    with pytest.raises(ValueError, match="boundary_tol"):
        fotf.stability(fotf.fotf("1/(s+1)"), boundary_tol=-1)


# ------------------------------------------------- high degrees (Aberth's method)
@pytest.mark.parametrize("seed, degree", [(0, 201), (1, 201), (2, 201), (3, 201), (4, 65),
                                          (5, 80), (6, 100)])
def test_sparse_high_degree_roots_match_companion_eigenvalues(seed, degree):
    """Aberth iteration (degree > 64) against numpy's companion-matrix roots."""
    stab = importlib.import_module("fotf.stability")
    rng = np.random.default_rng(seed)
    powers = np.r_[0, np.sort(rng.choice(np.arange(1, degree - 1), 3, replace=False)), degree]
    coef = rng.uniform(-3, 3, powers.size) * 10 ** rng.uniform(-1, 1, powers.size)
    roots = stab._aberth(coef, powers)
    assert roots is not None  # converged (no fallback to np.roots)
    dense = np.zeros(powers.max() + 1)
    dense[powers.max() - powers] = coef
    ref = np.roots(dense)
    assert roots.size == ref.size == degree
    # every reference root has a computed root next to it, and vice versa
    d1 = np.min(np.abs(ref[:, None] - roots[None, :]), axis=1) / np.abs(ref)
    d2 = np.min(np.abs(roots[:, None] - ref[None, :]), axis=1) / np.abs(roots)
    assert max(d1.max(), d2.max()) < 1e-9


def test_aberth_converges_on_two_close_rings_of_roots():
    # a TID's loop drawn by the tuner (orders 1/n): 1682 roots on two rings of radii
    # 0.9978 and 1.0006, interlaced. Aberth's step P/P' is infinite at a point kicked
    # deep inside the rings (P' ~ 0 there relative to P); it stayed there for 400
    # sweeps and np.roots (tens of seconds at this degree) took over
    stab = importlib.import_module("fotf.stability")
    coef = np.array([1.06797052, 6.05245011, 1.0, 3.41919451])
    powers = np.array([0, 781, 841, 1682])
    roots = stab._aberth(coef, powers)
    assert roots is not None and roots.size == 1682
    assert np.unique(np.round(roots, 9)).size == 1682
    # the radii the Newton polygon gives: 781 roots near 0.9978, 901 near 1.0006
    inner = np.abs(roots) < 0.99925
    assert inner.sum() == 781
    # backward error of every 12th root at 40 digits: |P(z)| / sum |c_k z^n_k|
    mp.mp.dps = 40
    worst = 0.0
    for z in roots[::12]:
        zz = mp.mpc(z.real, z.imag)
        terms = [mp.mpf(c) * zz ** int(n) for c, n in zip(coef, powers, strict=True)]
        worst = max(worst, float(abs(mp.fsum(terms)) / mp.fsum(abs(t) for t in terms)))
    assert worst < 1682 * np.finfo(float).eps


def test_high_degree_closed_form_roots():
    stab = importlib.import_module("fotf.stability")
    n = 777
    roots = stab._roots(np.array([2.0, 1.0]), np.array([0, n]), "test")  # w^n = -2
    expected = 2 ** (1 / n) * np.exp(1j * np.pi * (2 * np.arange(n) + 1) / n)
    dist = np.min(np.abs(expected[:, None] - roots[None, :]), axis=1)
    assert dist.max() < 1e-13
    assert np.unique(np.round(roots, 9)).size == n


@pytest.mark.parametrize("c1, c0", [(2.0, 1.0), (-1.5, 1.0)])
def test_high_degree_stability_against_winding(c1, c0):
    """Orders 1.37 and 0.01: q = 0.01, degree 137 in w (Aberth path)."""
    G = FOTF([1.0], [0.0], [1.0, c1, c0], [1.37, 0.01, 0.0])
    res = G.stability()
    assert res.q == pytest.approx(0.01) and res.roots_w.size == 137
    n_rhp = rhp_zero_count(G.den, G.den_orders, _radius(G))
    assert res.stable is (n_rhp == 0)
    assert int(np.sum(G.poles().real > 0)) == n_rhp
    for p in G.poles():
        scale = abs(p) ** 1.37 + abs(c1) * abs(p) ** 0.01 + abs(c0)
        assert abs(p**1.37 + c1 * p**0.01 + c0) < 1e-10 * scale


def test_pole_beyond_float_range_is_reported():
    # s^0.002 = 5 on the sheet -> s = 5^500, beyond 1e308
    G = FOTF([1.0], [0.0], [1.0, -5.0], [0.002, 0.0])
    assert G.is_stable() is False  # w = 5 has arg 0 < q pi/2
    with pytest.raises(ArithmeticError, match="floating-point range"):
        G.poles()


@pytest.mark.parametrize(("expr", "q"), [("1/(s^2.1 + 1)", 0.7), ("1/(s^2.01 + 1)", 0.67)])
def test_commensurate_order_is_a_clean_decimal(expr, q):
    # 2.1/3 = 0.7000000000000001 in floating point; the order reported is 0.7
    assert fotf.fotf(expr).commensurate_order() == q
    assert fotf.fotf(expr).stability().q == q


@pytest.mark.parametrize(
    "G", [FOTF([1e-300], [0.0], [1e-300, 1e200], [1.0, 0.0]),    # LinAlgError before
          FOTF([1.0], [0.0], [1e-300, 1e200, 1.0], [2.0, 1.0, 0.0])],
)
def test_roots_beyond_double_range_name_g(G):
    with pytest.raises(ValueError, match="G: the coefficients of its denominator span"):
        fotf.poles(G)


def test_remembered_roots_are_copies_of_a_fresh_solve():
    # stability() and poles() of one loop solve one polynomial once; the caller may
    # change the array it gets without changing what the next caller gets
    stab = importlib.import_module("fotf.stability")
    coef, powers = np.array([2.0, 3.0, 1.0]), np.array([0, 1, 3])
    first = stab._roots(coef, powers, "test")
    assert (coef.tobytes(), powers.tobytes()) in stab._SOLVED
    first[:] = 0.0
    again = stab._roots(coef, powers, "test")
    stab._SOLVED.clear()
    fresh = stab._roots(coef, powers, "test")
    assert np.array_equal(again, fresh) and not np.any(fresh == 0.0)
    assert np.allclose(np.polyval([1.0, 0.0, 3.0, 2.0], fresh), 0.0, atol=1e-13)
