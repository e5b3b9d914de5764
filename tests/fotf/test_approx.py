"""Tests of fotf.approx: rational approximations of s^alpha and of whole FOTFs.

References are independent of the code under test: closed-form pole/zero formulas,
the exact value (j omega)^alpha from numpy, python-control (pade, stability_margins,
tf2ss), and root finding on the exact FOTF for margins.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

import fotf
from fotf import FOTF

BAND = (1e-3, 1e3)
ALPHAS = np.round(np.linspace(-2.5, 2.5, 21), 10)


#: these tests check the frequency response (and the cascade realisation) of
#: high-degree approximations, whose polynomial TransferFunction form approximate()
#: rightly flags as unfit for simulation (fotf.PolynomialFormWarning, asserted in
#: tests/fotf/test_timeresp_exact.py)
POLY_FORM_EXPECTED = pytest.mark.filterwarnings("ignore::fotf.PolynomialFormWarning")


def _gain(H):
    """Leading-coefficient ratio of a TransferFunction."""
    num = np.trim_zeros(H.num[0][0], "f")
    den = np.trim_zeros(H.den[0][0], "f")
    return num[0] / den[0]


def _err(H, alpha, w):
    ratio = H(1j * w) / np.power(1j * w, alpha)
    return np.max(np.abs(20 * np.log10(np.abs(ratio)))), np.max(np.abs(np.angle(ratio, deg=True)))


# ---------------------------------------------------------------- Oustaloup
@pytest.mark.parametrize("alpha", [0.5, 0.3, -0.7, 1.5, -1.25, 2.9])
@pytest.mark.parametrize("N", [0, 2, 5])
def test_oustaloup_matches_formula(alpha, N):
    wb, wh = 1e-2, 1e3
    n = int(math.trunc(alpha))
    r = alpha - n
    k = np.arange(-N, N + 1)
    zeros = -wb * (wh / wb) ** ((k + N + (1 - r) / 2) / (2 * N + 1))
    poles = -wb * (wh / wb) ** ((k + N + (1 + r) / 2) / (2 * N + 1))
    zeros = np.r_[zeros, np.zeros(max(n, 0))]
    poles = np.r_[poles, np.zeros(max(-n, 0))]
    H = fotf.oustaloup(alpha, (wb, wh), N)
    np.testing.assert_allclose(np.sort(H.zeros().real), np.sort(zeros), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.sort(H.poles().real), np.sort(poles), rtol=1e-9, atol=1e-12)
    assert np.all(H.zeros().imag == 0) and np.all(H.poles().imag == 0)
    assert _gain(H) == pytest.approx(wh**r, rel=1e-12)


def test_oustaloup_inner_band_error_small_and_shrinks_with_order():
    inner = np.geomspace(1e-1, 1e1, 200)
    mag, ph = _err(fotf.oustaloup(0.5, BAND, 5), 0.5, inner)
    assert mag < 0.01 and ph < 0.3
    errors = [_err(fotf.oustaloup(0.5, BAND, N), 0.5, inner) for N in (1, 2, 3, 5, 7)]
    mags, phases = zip(*errors, strict=True)
    assert all(a > b for a, b in zip(mags, mags[1:], strict=False))
    assert all(a > b for a, b in zip(phases[:4], phases[1:4], strict=False))
    # the remaining phase error comes from the band edges: a wider band removes it
    assert _err(fotf.oustaloup(0.5, (1e-5, 1e5), 9), 0.5, inner)[1] < 0.15 * phases[-1]


# -------------------------------------------------------------------- CRONE
@pytest.mark.parametrize("alpha", [0.5, -0.3, 1.7])
def test_crone_with_2n_plus_1_pairs_is_oustaloup_up_to_gain(alpha):
    band, N, gain_at = (1e-2, 1e2), 4, 2.0
    Hc = fotf.crone(alpha, band, 2 * N + 1, gain_at=gain_at)
    Ho = fotf.oustaloup(alpha, band, N)
    np.testing.assert_allclose(np.sort(Hc.poles().real), np.sort(Ho.poles().real), rtol=1e-10)
    np.testing.assert_allclose(np.sort(Hc.zeros().real), np.sort(Ho.zeros().real), rtol=1e-10)
    w = np.geomspace(1e-4, 1e4, 50)
    ratio = Hc(1j * w) / Ho(1j * w)
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-9)  # a constant ...
    assert abs(ratio[0].imag) < 1e-9 * abs(ratio[0])  # ... real, positive factor
    assert ratio[0].real > 0
    assert abs(Hc(1j * gain_at)) == pytest.approx(gain_at**alpha, rel=1e-12)


def test_crone_even_number_of_pairs_follows_recursion():
    wl, wh, M, r = 1e-2, 1e2, 4, 0.4
    a, eta = (wh / wl) ** (r / M), (wh / wl) ** ((1 - r) / M)
    z = [wl * math.sqrt(eta)]
    p = [z[0] * a]
    for _ in range(M - 1):
        z.append(p[-1] * eta)
        p.append(z[-1] * a)
    H = fotf.crone(r, (wl, wh), M)
    np.testing.assert_allclose(np.sort(-H.zeros().real), np.sort(z), rtol=1e-10)
    np.testing.assert_allclose(np.sort(-H.poles().real), np.sort(p), rtol=1e-10)


# ---------------------------------------------------------- refined Oustaloup
def test_refined_oustaloup_structure_and_bias():
    r, N, b, d = 0.6, 3, 10.0, 9.0
    wb, wh = 1e-2, 1e2
    H = fotf.refined_oustaloup(r, (wb, wh), N, b=b, d=d)
    # extra factor (d s^2 + b wh s) / (d (1-r) s^2 + b wh s + d r): zero at 0 and -b wh/d
    assert np.sum(H.zeros() == 0) == 1
    assert np.min(np.abs(H.zeros() + b * wh / d)) < 1e-9 * b * wh / d
    quad = np.roots([d * (1 - r), b * wh, d * r])
    for q in quad:
        assert np.min(np.abs(H.poles() - q)) < 1e-9 * abs(q)
    # mid-band: (d/b)^r (j w)^r
    w = np.geomspace(1e-1, 1e1, 20)
    ratio = H(1j * w) / (1j * w) ** r
    np.testing.assert_allclose(np.abs(ratio), (d / b) ** r, rtol=5e-3)
    assert np.max(np.abs(np.angle(ratio, deg=True))) < 0.3


# ----------------------------------------------------------------- Matsuda
@pytest.mark.parametrize("alpha", [0.5, 0.25, -0.6])
def test_matsuda_interpolates_at_log_spaced_points(alpha):
    band, M = (1e-2, 1e2), 4
    H = fotf.matsuda(alpha, band, M)
    pts = np.geomspace(*band, 2 * M + 1)
    np.testing.assert_allclose(H(pts).real, pts**alpha, rtol=1e-9)
    assert len(H.poles()) == M


def test_matsuda_error_shrinks_with_order():
    w = np.geomspace(1e-1, 1e1, 200)
    mags = [_err(fotf.matsuda(0.5, BAND, M), 0.5, w)[0] for M in (2, 4, 6, 8)]
    assert all(a > b for a, b in zip(mags, mags[1:], strict=False))


# ------------------------------------------------------------------ Carlson
def test_carlson_first_iteration_closed_form():
    H = fotf.carlson(0.5, order=1)  # (3 s + 1)/(s + 3)
    np.testing.assert_allclose(H.zeros().real, [-1 / 3], rtol=1e-12)
    np.testing.assert_allclose(H.poles().real, [-3.0], rtol=1e-12)
    assert _gain(H) == pytest.approx(3.0, rel=1e-12)


@pytest.mark.parametrize("alpha", [0.5, 1 / 3, 2 / 3, -0.25, 1.5])
def test_carlson_converges_with_iterations(alpha):
    w = np.geomspace(0.3, 3.0, 50)
    errs = [_err(fotf.carlson(alpha, order=k, omega_c=1.0), alpha, w)[0] for k in (1, 2, 3)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-3


def test_carlson_centre_frequency_scales():
    H = fotf.carlson(0.5, order=2, omega_c=100.0)
    assert H(100.0).real == pytest.approx(10.0, rel=1e-12)


@pytest.mark.parametrize("alpha", [math.sqrt(2) - 1, 0.123456789, 1 / 11])
def test_carlson_rejects_non_rational(alpha):
    with pytest.raises(ValueError, match="rational p/M"):
        fotf.carlson(alpha)


# -------------------------------------------------- stability, minimum phase
def _origin_counts(method, alpha):
    if method == "refined_oustaloup":
        n = math.floor(alpha + 1e-12)
        r = alpha - n
        if abs(r) < 1e-9:
            return max(n, 0), max(-n, 0)
        net = n + 1  # the refined factor has one zero at the origin
        return max(net, 0), max(-net, 0)
    n = int(math.trunc(alpha))
    return max(n, 0), max(-n, 0)


@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup", "crone", "matsuda"])
def test_stable_minimum_phase_sweep(method):
    for alpha in ALPHAS:
        H = getattr(fotf, method)(float(alpha), (1e-2, 1e2), 4)
        p, z = H.poles(), H.zeros()
        assert np.all((p.real < 0) | (p == 0)), (method, alpha, p)
        assert np.all((z.real < 0) | (z == 0)), (method, alpha, z)
        nz0, np0 = _origin_counts(method, float(alpha))
        assert np.sum(z == 0) == nz0 and np.sum(p == 0) == np0, (method, alpha)


def test_carlson_stable_minimum_phase_sweep():
    alphas = sorted({k / 4 for k in range(-10, 11)} | {k / 3 for k in range(-7, 8)})
    for alpha in alphas:
        H = fotf.carlson(alpha, order=2)
        assert np.all((H.poles().real < 0) | (H.poles() == 0)), alpha
        assert np.all((H.zeros().real < 0) | (H.zeros() == 0)), alpha


# ------------------------------------------------------------- whole systems
@POLY_FORM_EXPECTED
@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup", "crone", "matsuda"])
def test_approximate_equals_composition_of_power_approximations(method):
    G = FOTF([2.0, 1.0], [0.7, 0.0], [1.0, 0.5, 1.0], [1.6, 0.9, 0.0])
    f = getattr(fotf, method)
    band, order = (1e-3, 1e3), 5 if method != "crone" else 11
    H = fotf.approximate(G, method, band, order)
    s = 1j * np.geomspace(1e-2, 1e2, 300)
    ref = (2 * f(0.7, band, order)(s) + 1) / (
        f(1.6, band, order)(s) + 0.5 * f(0.9, band, order)(s) + 1
    )
    np.testing.assert_allclose(H(s), ref, rtol=1e-9)
    assert H.fotf_info.band == band and H.fotf_info.method == method


@POLY_FORM_EXPECTED
def test_approximate_many_distinct_powers_stays_accurate():
    orders = np.linspace(0.15, 2.85, 7)
    coefs = np.linspace(1.0, 2.0, 7)
    G = FOTF([1.0], [0.0], [*coefs, 1.0], [*orders, 0.0])
    H = fotf.approximate(G, "oustaloup", BAND, 5)
    assert len(H.poles()) == 79
    s = 1j * np.geomspace(*BAND, 400)
    terms = [c * fotf.oustaloup(o, BAND, 5)(s) for c, o in zip(coefs, orders, strict=True)]
    ref = 1 / (sum(terms) + 1)
    np.testing.assert_allclose(H(s), ref, rtol=1e-9)


def test_approximate_close_to_exact_in_band():
    C = fotf.FOPID(3.0, 0.1, 1.0, 0.1, 0.8).to_fotf()
    err = fotf.approximation_error(C, fotf.approximate(C, "oustaloup", BAND, 5), (1e-1, 1e1))
    assert err.max_mag_error_db < 0.05 and err.max_phase_error_deg < 0.5


def test_approximate_delay_is_pade():
    tau = 0.3
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0], delay=tau)
    G0 = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0])
    H = fotf.approximate(G, band=BAND, order=4, pade_order=6)
    ref = fotf.approximate(G0, band=BAND, order=4) * control.tf(*control.pade(tau, 6))
    w = np.geomspace(1e-2, 1e2, 100)
    np.testing.assert_allclose(H(1j * w), ref(1j * w), rtol=1e-8)
    assert H.fotf_info.pade_order == 6


def test_fotf_methods_attached():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    w = 1j * np.geomspace(1e-2, 1e2, 20)
    np.testing.assert_allclose(G.approx(order=3)(w), fotf.approximate(G, order=3)(w), rtol=1e-12)
    np.testing.assert_allclose(G.to_ss(order=3)(w).ravel(), fotf.to_ss(G, order=3)(w).ravel())


def test_integer_system_is_exact():
    G = FOTF([1.0, 2.0], [1.0, 0.0], [1.0, 3.0, 2.0], [2.0, 1.0, 0.0])
    H = fotf.approximate(G)
    ref = control.tf([1.0, 2.0], [1.0, 3.0, 2.0])
    w = 1j * np.geomspace(1e-3, 1e3, 30)
    np.testing.assert_allclose(H(w), ref(w), rtol=1e-12)


# ---------------------------------------------------------------- state space
@POLY_FORM_EXPECTED
@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup", "matsuda"])
def test_to_ss_response_and_conditioning(method):
    G = FOTF([1.0, 0.5], [0.3, 0.0], [1.0, 0.5, 1.0], [1.5, 0.7, 0.0])
    H = fotf.approximate(G, method, BAND, 5)
    S = fotf.to_ss(G, method, BAND, 5)
    w = 1j * np.geomspace(1e-4, 1e4, 300)
    np.testing.assert_allclose(S(w).ravel(), H(w), rtol=1e-9)
    poles = np.sort_complex(H.poles())
    eig = np.sort_complex(np.linalg.eigvals(S.A))
    np.testing.assert_allclose(eig, poles, rtol=1e-8)
    spread = np.max(np.abs(poles)) / np.min(np.abs(poles))
    assert np.linalg.cond(S.A) < 10 * spread
    # the companion form of the same TF is far worse conditioned
    assert np.linalg.cond(control.tf2ss(H).A) > 1e6 * np.linalg.cond(S.A)


def test_to_ss_rejects_improper():
    with pytest.raises(ValueError, match="improper"):
        fotf.to_ss(FOTF([1.0], [1.5], [1.0], [0.0]))


# ------------------------------------------------------------------- margins
def _exact_margins(L):
    f = lambda w: abs(L(1j * w)) - 1.0  # noqa: E731
    wc = brentq(f, 1e-2, 1e2, xtol=1e-14)
    return wc, 180.0 + np.angle(L(1j * wc), deg=True)


@POLY_FORM_EXPECTED
def test_margins_converge_as_band_widens():
    # L(s) = C(s)/s with the paper's FOPID
    C = fotf.FOPID(3.0, 0.1, 1.0, 0.1, 0.8).to_fotf()
    L = FOTF(C.num, C.num_orders - 1.0, [1.0], [0.0])
    wc, pm = _exact_margins(L)
    errs = []
    for decades in (1, 2, 3, 4):
        H = fotf.approximate(L, "oustaloup", (10.0**-decades, 10.0**decades), 2 * decades)
        margins = control.stability_margins(H)
        pm_h, wc_h = margins[1], margins[4]
        errs.append((abs(pm_h - pm), abs(wc_h - wc) / wc))
    pm_err, wc_err = zip(*errs, strict=True)
    assert all(a > b for a, b in zip(pm_err, pm_err[1:], strict=False))
    assert pm_err[-1] < 0.05 and wc_err[-1] < 1e-3


# -------------------------------------------------------------------- errors
def test_approximation_error_known_offsets():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0])
    H = control.tf([2.0], [1.0, 1.0])
    err = fotf.approximation_error(G, H, band=(1e-2, 1e2), omega_num=50)
    np.testing.assert_allclose(err.mag_error_db, 20 * np.log10(2), rtol=1e-12)
    assert err.max_phase_error_deg < 1e-10
    # (s + 2)/(s + 1): magnitude ratio largest at the low end, phase at sqrt(2)
    H2 = control.tf([1.0], [1.0, 1.0]) * control.tf([1.0, 2.0], [1.0, 1.0])
    err2 = fotf.approximation_error(G, H2, omega=np.geomspace(1e-3, 1e3, 2001))
    assert err2.omega_mag == pytest.approx(1e-3)
    assert err2.omega_phase == pytest.approx(math.sqrt(2), rel=1e-2)
    assert err2.max_phase_error_deg == pytest.approx(
        math.degrees(math.atan(math.sqrt(2)) - math.atan(math.sqrt(2) / 2)), rel=1e-5
    )


def test_approximation_error_band_default_and_required():
    G = FOTF([1.0], [0.5], [1.0], [0.0])
    H = fotf.oustaloup(0.5, (1e-2, 1e2), 3)
    assert fotf.approximation_error(G, H).band == (1e-2, 1e2)
    with pytest.raises(ValueError, match="band is required"):
        fotf.approximation_error(G, control.tf([1.0], [1.0, 1.0]))


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"alpha": float("nan")}, ValueError, "alpha must be finite"),
        ({"alpha": "0.5"}, TypeError, "alpha must be a real"),
        ({"band": (10.0, 1.0)}, ValueError, "band must satisfy"),
        ({"band": 3.0}, TypeError, "band must be a pair"),
        ({"order": -1}, ValueError, "order must be an integer >= 0"),
        ({"order": 2.5}, TypeError, "order must be an integer"),
    ],
)
def test_bad_arguments(kwargs, exc, match):
    args = {"alpha": 0.5, "band": (1e-2, 1e2), "order": 3} | kwargs
    with pytest.raises(exc, match=match):
        fotf.oustaloup(**args)


def test_bad_method_and_option():
    G = FOTF([1.0], [0.5], [1.0], [0.0])
    with pytest.raises(ValueError, match="method must be one of"):
        fotf.approximate(G, method="nope")
    with pytest.raises(TypeError, match="unknown option"):
        fotf.approximate(G, method="oustaloup", b=3.0)
    with pytest.raises(ValueError, match="b must be"):
        fotf.refined_oustaloup(0.5, b=-1.0)


def test_zero_system_and_timebase():
    Z = FOTF([0.0], [0.0], [1.0], [0.0])
    H = fotf.approximate(Z)
    assert H(1j) == 0 and H.isctime(strict=True)
    assert fotf.to_ss(Z).D[0, 0] == 0 and fotf.to_ss(Z).isctime(strict=True)
    assert fotf.oustaloup(0.5).isctime(strict=True)


@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup", "crone", "matsuda"])
@pytest.mark.parametrize("alpha", [1 - 1e-14, -2 + 1e-14])
def test_orders_integer_to_rounding_are_exact(method, alpha):
    H = getattr(fotf, method)(alpha, (1e-3, 1e3), 7)
    n = round(alpha)
    w = 1j * np.geomspace(1e-2, 1e2, 20)
    np.testing.assert_allclose(H(w), w**n, rtol=1e-12)


def test_approximation_error_rejects_mimo_and_frequencies_above_nyquist():
    G = FOTF([1.0], [0.5], [1.0], [0.0])
    with pytest.raises(TypeError, match="SISO"):
        fotf.approximation_error(G, control.rss(2, 2, 2), band=(1.0, 10.0))
    Hd = control.tf([1.0], [1.0, -0.5], 0.1)  # Nyquist pi / 0.1 = 31.4 rad/s
    with pytest.raises(ValueError, match="Nyquist"):
        fotf.approximation_error(G, Hd, band=(0.1, 100.0))
    # up to Nyquist it is the response on z = exp(j omega dt)
    w = np.geomspace(0.1, 31.0, 20)
    err = fotf.approximation_error(G, Hd, omega=w)
    ref = 1.0 / (np.exp(1j * w * 0.1) - 0.5) / np.sqrt(1j * w)
    np.testing.assert_allclose(err.mag_error_db, 20 * np.log10(np.abs(ref)), rtol=1e-12)
    np.testing.assert_allclose(err.phase_error_deg, np.angle(ref, deg=True), rtol=1e-12)


def test_numerical_failure_is_raised_with_a_remedy():
    # Thiele's fraction of order 30 over six decades loses its digits: a pole lands
    # in the right half-plane; that must be raised, not returned
    with pytest.raises(ArithmeticError, match="lower the order"):
        fotf.matsuda(0.5, (1e-3, 1e3), 30)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: fotf.carlson(1e6), "alpha"),
        (lambda: fotf.carlson(1e5), "alpha"),
        (lambda: fotf.oustaloup(1e5, band=(1e-2, 1e2), order=3), "alpha"),
        (lambda: fotf.oustaloup(0.5, order=100_000), "order=100000"),
        (lambda: fotf.refined_oustaloup(0.5, order=99), "order=99"),
        (lambda: fotf.matsuda(0.5, order=101), "order=101"),
        (lambda: fotf.crone(0.5, order=201), "order=201"),
        (lambda: fotf.carlson(0.5, order=100_000), "order=100000"),
        (lambda: fotf.approximate(fotf.fotf("1/(s^300.5 + 1)")), "orders of G"),
        (lambda: fotf.approximate(fotf.fotf("1/(s^0.5 + 1)"), order=150), "order=150"),
    ],
)
def test_degree_beyond_the_limit_is_refused(call, match):
    # these ran for minutes (s^1e6 has a million zeros at the origin)
    with pytest.raises(ValueError, match=f"{match}.*approx.max_degree=200"):
        call()


def test_degree_at_the_limit_is_built():
    H = fotf.oustaloup(0.5, order=99)  # 2*99 + 1 = 199 pole/zero pairs
    assert len(H.poles()) == 199
    assert len(fotf.oustaloup(200.0).zeros()) == 200
