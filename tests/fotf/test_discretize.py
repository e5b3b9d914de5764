"""Tests of fotf.discretize / fotf.discretize_ss.

References: the exact FOTF response, python-control's own Tustin (sample_system),
closed-form Grunwald-Letnikov weights (scipy.special.binom), and Taylor series of
the generating operators computed by mpmath.
"""

from __future__ import annotations

import math

import control
import mpmath
import numpy as np
import pytest
from scipy.special import binom

import fotf
from fotf import FOTF, discretize, discretize_ss

G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])  # 1 / (s^0.5 + 1)
SQRT = FOTF([1.0], [0.5], [1.0], [0.0])  # s^0.5


def _resp(H, w):
    return np.asarray(H.frequency_response(w).complex).ravel()


def _rel_err(H, Gx, w):
    return np.max(np.abs(_resp(H, w) / Gx(1j * w) - 1))


def _series(H, n):
    """First n coefficients in x = z^-1 of a discrete TF (long division)."""
    num = np.asarray(H.num[0][0], float)
    den = np.asarray(H.den[0][0], float)
    length = max(num.size, den.size)
    num = np.r_[np.zeros(length - num.size), num]  # descending in z = ascending in x
    den = np.r_[np.zeros(length - den.size), den]
    out = np.zeros(n)
    rem = np.r_[num, np.zeros(n)]
    for k in range(n):
        out[k] = rem[k] / den[0]
        rem[k : k + length] -= out[k] * den
    return out


# ------------------------------------------------------------------- tustin
def test_tustin_equals_python_control_sample_system():
    band, order, dt = (1e-1, 1e2), 2, 0.01
    Hc = fotf.approximate(G, "oustaloup", band, order)
    Hd = discretize(G, dt, "tustin", order=order, band=band)
    ref = control.sample_system(Hc, dt, method="tustin")
    w = np.geomspace(1e-1, 0.9 * math.pi / dt, 50)
    np.testing.assert_allclose(_resp(Hd, w), _resp(ref, w), rtol=1e-6)


def test_tustin_prewarp_is_exact_at_the_prewarp_frequency():
    band, order, dt, wp = (1e-1, 1e2), 2, 0.02, 40.0
    Hc = fotf.approximate(G, "oustaloup", band, order)
    Hd = discretize(G, dt, "tustin", order=order, band=band, prewarp_frequency=wp)
    assert _resp(Hd, [wp])[0] == pytest.approx(Hc(1j * wp), rel=1e-9)
    plain = discretize(G, dt, "tustin", order=order, band=band)
    assert abs(_resp(plain, [wp])[0] / Hc(1j * wp) - 1) > 1e-3


def test_tustin_coefficient_form_loss_is_detected():
    with pytest.raises(ArithmeticError, match="discretize_ss"):
        discretize(G, 1e-3, "tustin", order=5, band=(1e-3, 1e3))


def test_discretize_ss_converges_as_dt_shrinks():
    band, order = (1e-3, 1e3), 5
    Hc = fotf.approximate(G, "oustaloup", band, order)
    w = np.array([0.3, 1.0, 3.0])
    errs = []
    for dt in (0.02, 0.002):
        Sd = discretize_ss(G, dt, order=order, band=band)
        assert Sd.dt == dt
        errs.append(np.max(np.abs(_resp(Sd, w) / Hc(1j * w) - 1)))
    # O(dt^2) warping: a tenfold smaller step cuts the error about a hundredfold
    assert errs[1] < errs[0] / 50
    # and the discrete system tends to the exact one up to the continuous error
    assert _rel_err(discretize_ss(G, 2e-4, order=order, band=band), G, w) < 0.01


def test_delay_whole_samples_is_exact_shift():
    dt = 0.01
    Gd = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=3 * dt)
    w = np.geomspace(0.1, 100, 20)
    for method in ("cfe_al_alaoui", "gl"):
        H0 = discretize(G, dt, method, order=6)
        H3 = discretize(Gd, dt, method, order=6)
        np.testing.assert_allclose(_resp(H3, w), _resp(H0, w) * np.exp(-3j * w * dt), rtol=1e-10)
    S0 = discretize_ss(G, dt, order=3)
    S3 = discretize_ss(Gd, dt, order=3)
    np.testing.assert_allclose(_resp(S3, w), _resp(S0, w) * np.exp(-3j * w * dt), rtol=1e-9)


# ----------------------------------------------------------- Grunwald-Letnikov
@pytest.mark.parametrize("alpha", [0.5, -0.3, 1.4])
def test_gl_taps_are_grunwald_letnikov_weights(alpha):
    dt, L = 0.1, 30
    H = discretize(FOTF([1.0], [alpha], [1.0], [0.0]), dt, "gl", order=L)
    k = np.arange(L + 1)
    taps = (-1.0) ** k * binom(alpha, k) / dt**alpha
    num = np.asarray(H.num[0][0], float)
    den = np.asarray(H.den[0][0], float)
    np.testing.assert_allclose(num / den[0], taps, rtol=1e-12, atol=1e-14)
    assert np.all(den[1:] == 0)  # FIR


@pytest.mark.parametrize(("method", "Gx"), [("gl", SQRT), ("gl", G), ("pse_al_alaoui", G)])
def test_series_methods_converge_as_dt_shrinks(method, Gx):
    w = np.array([1.0, 3.0])
    errs = [
        _rel_err(discretize(Gx, dt, method, order=round(200 / dt)), Gx, w) for dt in (0.02, 0.002)
    ]
    # first-order accurate operators: ~tenfold smaller error for a tenfold smaller step
    assert errs[1] < errs[0] / 5
    assert errs[1] < 2e-3


# ---------------------------------------------------------- PSE / CFE expansions
@pytest.mark.parametrize(("method", "a"), [("pse_al_alaoui", 1 / 7), ("cfe_al_alaoui", 1 / 7)])
@pytest.mark.parametrize("r", [0.5, -0.4])
def test_expansions_match_operator_taylor_series(method, a, r):
    dt, n = 1.0, 4
    H = discretize(FOTF([1.0], [r], [1.0], [0.0]), dt, method, order=n)
    mpmath.mp.dps = 30
    ref = mpmath.taylor(lambda x: ((1 - x) / (1 + a * x)) ** r, 0, 2 * n)
    ref = np.array([float(c) for c in ref]) * (8 / 7) ** r
    m = n + 1 if method.startswith("pse") else 2 * n + 1  # FIR: n+1 terms; [n/n]: 2n+1
    np.testing.assert_allclose(_series(H, m), ref[:m], rtol=1e-9, atol=1e-12)


def test_pse_tustin_matches_operator_series():
    # alpha = 0.5 is split as w(z) * w(z)^(-0.5) (fractional part in (-1, 0])
    dt, n = 1.0, 6
    H = discretize(SQRT, dt, "pse_tustin", order=n)
    mpmath.mp.dps = 30
    part = mpmath.taylor(lambda x: ((1 - x) / (1 + x)) ** -0.5, 0, n)
    part = np.array([float(c) for c in part])
    # 2^0.5 (1 - x)/(1 + x) * part: the exact rational times the truncated series
    num = np.r_[np.convolve([1.0, -1.0], part) * 2**0.5, np.zeros(n)]
    expected = np.zeros(n + 1)
    for k in range(n + 1):  # divide by (1 + x)
        expected[k] = num[k] - (expected[k - 1] if k else 0.0)
    np.testing.assert_allclose(_series(H, n + 1), expected, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("method", ["cfe_tustin", "cfe_al_alaoui"])
def test_cfe_stable_minimum_phase_for_fractional_orders(method):
    for r in np.linspace(-0.95, 0.95, 13):
        H = discretize(FOTF([1.0], [float(r)], [1.0], [0.0]), 0.01, method, order=5)
        assert np.all(np.abs(H.poles()) < 1), (method, r)
        assert np.all(np.abs(H.zeros()) < 1), (method, r)


def test_cfe_accuracy_in_its_band():
    # order-5 CFE of s^0.5: within 10 % over [0.03, 0.3] of Nyquist, independent of dt
    for dt in (0.1, 0.001):
        wn = math.pi / dt
        w = np.geomspace(0.03 * wn, 0.3 * wn, 30)
        assert _rel_err(discretize(SQRT, dt, "cfe_tustin", order=5), SQRT, w) < 0.1


# --------------------------------------------------------------- validation
def test_bad_arguments():
    with pytest.raises(ValueError, match="dt must be"):
        discretize(G, -1.0)
    with pytest.raises(ValueError, match="method must be one of"):
        discretize(G, 0.1, "zoh")
    with pytest.raises(ValueError, match="applies to the methods 'tustin' and 'tustin_ss' only"):
        discretize(G, 0.1, "gl", prewarp_frequency=1.0)
    with pytest.raises(ValueError, match="below the Nyquist"):
        discretize(G, 0.1, "tustin", prewarp_frequency=100.0)
    with pytest.raises(ValueError, match="whole number of samples"):
        discretize(FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=0.015), 0.01, "gl")


def test_fopid_is_accepted():
    C = fotf.FOPID(3.0, 0.1, 1.0, 0.1, 0.8)
    H1 = discretize(C, 0.01, "cfe_al_alaoui", order=4)
    H2 = discretize(C.to_fotf(), 0.01, "cfe_al_alaoui", order=4)
    w = np.geomspace(1.0, 100.0, 10)
    np.testing.assert_allclose(_resp(H1, w), _resp(H2, w), rtol=1e-12)


@pytest.mark.parametrize("method", ["gl", "pse_al_alaoui"])
@pytest.mark.parametrize("alpha", [0.5, -0.3])
def test_long_series_converge_to_the_operator_power(method, alpha):
    # with a long memory the truncated series sums to w(exp(-j omega T))^alpha
    dt, L = 0.01, 20000
    H = discretize(FOTF([1.0], [alpha], [1.0], [0.0]), dt, method, order=L)
    w = np.array([0.05, 0.2, 0.6]) * math.pi / dt
    x = np.exp(-1j * w * dt)
    op = (1 - x) / dt if method == "gl" else 8 / (7 * dt) * (1 - x) / (1 + x / 7)
    np.testing.assert_allclose(_resp(H, w), op**alpha, rtol=2e-3)
    if method == "gl":  # exact phase lag alpha omega T / 2
        lag = np.angle(op**alpha / (1j * w) ** alpha)
        np.testing.assert_allclose(lag, -alpha * w * dt / 2, rtol=1e-12)


# ------------------------------------------------ the paper's FOPID up to Nyquist
PAPER_FOPID = fotf.FOPID(3.0, 0.1, 1.0, 0.1, 0.8)


def _al_alaoui(w, dt):
    """Al-Alaoui operator on the unit circle, closed form."""
    x = np.exp(-1j * w * dt)
    return 8 / (7 * dt) * (1 - x) / (1 + x / 7)


@pytest.mark.parametrize("dt", [1e-3, 1e-2])
def test_al_alaoui_series_on_paper_fopid_is_the_operator_substitution_up_to_nyquist(dt):
    # "pse_al_alaoui" (the default until the default had to be accurate over a wide
    # band) returns a discrete TransferFunction whose response is, up to Nyquist,
    # C(s) evaluated at the Al-Alaoui operator s = w(exp(-j omega T)): the
    # documented operator error is then the whole error (series truncation aside)
    H = discretize(PAPER_FOPID, dt, "pse_al_alaoui")
    assert isinstance(H, control.TransferFunction) and H.dt == dt
    wn = math.pi / dt
    w = np.geomspace(0.05 * wn, 0.999 * wn, 200)
    got = _resp(H, w)
    np.testing.assert_allclose(got, PAPER_FOPID(_al_alaoui(w, dt)), rtol=1e-3)
    # against the exact response up to 0.1 omega_N: each power s^r turns by the
    # operator's lag (about 0.38 omega T rad), so C turns by at most 0.8 of it; the
    # operator's magnitude is within 0.2 % of omega there, |C| within 2 %
    ratio = got / PAPER_FOPID(1j * w)
    small = w <= 0.1 * wn
    assert np.all(np.abs(np.angle(ratio[small])) <= 0.38 * 0.8 * w[small] * dt * 1.05)
    assert np.max(np.abs(np.abs(ratio[small]) - 1)) < 0.02


@pytest.mark.parametrize("dt", [1e-3, 1e-2])
def test_tustin_of_paper_fopid_is_the_warped_continuous_approximation(dt):
    band, order = (1e-3, 1e3), 5
    Hc = fotf.approximate(PAPER_FOPID, "oustaloup", band, order)
    # the TransferFunction form cannot hold 22 poles this close to z = 1 ...
    with pytest.raises(ArithmeticError, match="discretize_ss.*tustin_ss.*pse_al_alaoui"):
        discretize(PAPER_FOPID, dt, "tustin", order=order, band=band)
    # ... the StateSpace cascade can: H(exp(j omega T)) = Hc(j (2/T) tan(omega T/2))
    Sd = discretize_ss(PAPER_FOPID, dt, order=order, band=band)
    w = np.geomspace(1e-2, 0.99 * math.pi / dt, 300)
    warped = 2 / dt * np.tan(w * dt / 2)
    np.testing.assert_allclose(_resp(Sd, w), Hc(1j * warped), rtol=1e-8)


@pytest.mark.parametrize("dt", [1e-4, 1e-5])
@pytest.mark.parametrize("Gx", [PAPER_FOPID, fotf.FOPID(1.0, 0.5, 0.2, 0.5, 1.3)])
def test_discretize_ss_keeps_its_accuracy_for_small_steps(dt, Gx):
    # poles at z = 1 - 1e-8 must not cost accuracy: the cascade equals the warped
    # continuous approximation (Tustin identity) at low and high frequencies alike
    band, order = (1e-3, 1e3), 5
    Hc = fotf.approximate(Gx, "oustaloup", band, order)
    Sd = discretize_ss(Gx, dt, order=order, band=band)
    w = np.geomspace(1e-3, 0.99 * math.pi / dt, 200)
    warped = 2 / dt * np.tan(w * dt / 2)
    np.testing.assert_allclose(_resp(Sd, w), Hc(1j * warped), rtol=1e-6)


def test_discretize_ss_prewarp_is_exact_at_the_prewarp_frequency():
    band, order, dt, wp = (1e-3, 1e3), 4, 1e-3, 2000.0
    C = fotf.FOPID(1.0, 0.5, 0.2, 0.5, 1.3)  # improper continuous approximation
    Hc = fotf.approximate(C, "oustaloup", band, order)
    Sd = discretize_ss(C, dt, order=order, band=band, prewarp_frequency=wp)
    assert _resp(Sd, [wp])[0] == pytest.approx(Hc(1j * wp), rel=1e-9)
    # and elsewhere it is Hc at the prewarped map s = c (z - 1)/(z + 1)
    c = wp / math.tan(wp * dt / 2)
    w = np.geomspace(1.0, 0.99 * math.pi / dt, 50)
    np.testing.assert_allclose(_resp(Sd, w), Hc(1j * c * np.tan(w * dt / 2)), rtol=1e-8)


@pytest.mark.parametrize(
    ("method", "alpha"), [("gl", -1.0), ("gl", -1.3), ("pse_al_alaoui", -0.9)]
)
def test_negative_orders_converge_to_the_operator_power(method, alpha):
    # the series of an order <= -1 does not converge on the unit circle (its
    # coefficients grow), and one of r near -1 converges as (omega L T)^-(1 + r):
    # integer parts are exact accumulators and the series part must have decaying
    # coefficients, so the error falls with the length L
    dt = 0.01
    w = np.array([0.05, 0.2, 0.6]) * math.pi / dt
    x = np.exp(-1j * w * dt)
    op = (1 - x) / dt if method == "gl" else 8 / (7 * dt) * (1 - x) / (1 + x / 7)
    Gx = FOTF([1.0], [alpha], [1.0], [0.0])
    errs = [
        np.max(np.abs(_resp(discretize(Gx, dt, method, order=L), w) / op**alpha - 1))
        for L in (200, 20000)
    ]
    assert errs[1] < errs[0] / 10 or errs[1] < 1e-12
    assert errs[1] < 2e-3


def test_al_alaoui_series_keeps_the_integral_action():
    # C(s) -> inf as s -> 0 (ki s^-0.1): the discrete controller has a pole at z = 1
    H = discretize(PAPER_FOPID, 0.01, "pse_al_alaoui")
    den = np.asarray(H.den[0][0], float)
    assert abs(np.polyval(den, 1.0)) <= 1e-12 * np.sum(np.abs(den))
    num = np.asarray(H.num[0][0], float)
    assert np.polyval(num, 1.0) > 1e-9 * np.sum(np.abs(num))  # not cancelled, sign of ki


# ------------------------------------------ the default: accurate over its band
DEFAULT_CASES = [
    fotf.fotf("s^0.5"),
    fotf.fotf("1/(s^0.5 + 1)"),
    fotf.fotf("(s^0.7 + 2)/(s^1.3 + 0.5 s^0.4 + 1)"),
    fotf.fotf("s^-0.9"),
    PAPER_FOPID,
]


@pytest.mark.parametrize("dt", [1e-1, 1e-3, 1e-5])
@pytest.mark.parametrize("Gx", DEFAULT_CASES, ids=range(len(DEFAULT_CASES)))
def test_default_is_accurate_over_its_accuracy_band(Gx, dt):
    # the example: s^0.5 at dt = 1e-3, 200 taps, was 80 % off at 1 rad/s
    Sd = discretize(Gx, dt)
    info = Sd.fotf_info
    assert isinstance(Sd, control.StateSpace) and Sd.dt == dt
    assert info.method == "tustin_ss" and info.band == (1e-3, min(1e3, 0.1 * math.pi / dt))
    # the error against the exact G(j omega), on points the reported error did not use
    w = np.geomspace(*info.band, 537)
    Gf = Gx.to_fotf() if hasattr(Gx, "to_fotf") else Gx
    err = np.max(np.abs(_resp(Sd, w) / Gf(1j * w) - 1))
    assert err < 0.02  # the documented discretize.band_rtol
    assert err == pytest.approx(info.error, rel=0.1)  # the report is the achieved error
    assert abs(_resp(Sd, [1.0])[0] / Gf(1j) - 1) < 0.01


def test_default_accuracy_band_needs_room_below_nyquist():
    with pytest.raises(ValueError, match="dt=1000 puts 0.1 x Nyquist"):
        discretize(SQRT, 1000.0)


def test_every_method_reports_its_error():
    w_band = (1e-3, 0.1 * math.pi / 1e-3)
    for method in ("pse_al_alaoui", "cfe_tustin", "gl"):
        H = discretize(SQRT, 1e-3, method)
        assert H.fotf_info.method == method and H.fotf_info.band == w_band
        w = np.geomspace(*w_band, 200)
        assert H.fotf_info.error == pytest.approx(
            np.max(np.abs(_resp(H, w) / SQRT(1j * w) - 1)), rel=1e-9
        )
    assert discretize(SQRT, 1e-3, "pse_al_alaoui").fotf_info.error > 0.5  # why it is no default
    H = discretize(SQRT, 0.01, "tustin", order=2, band=(1.0, 10.0))
    info = H.fotf_info
    assert info.band == (1.0, 10.0) and info.order == 2
    w = np.geomspace(1.0, 10.0, 200)  # the band edges of Oustaloup: honestly reported
    assert info.error == pytest.approx(np.max(np.abs(_resp(H, w) / SQRT(1j * w) - 1)))


def test_tustin_gain_of_a_wide_band_does_not_overflow():
    # prod(c - zeros) alone overflowed (nan gain) for bands of ten decades and more
    Sd = discretize_ss(SQRT, 1e-3, band=(1e-8, 1e6), order=14)
    w = np.geomspace(1e-2, 100, 50)
    assert np.max(np.abs(_resp(Sd, w) / SQRT(1j * w) - 1)) < 0.01


def test_long_whole_sample_delay_is_a_shift_register():
    # m samples of delay: the shift was realised through m roots and the error
    # measured on the m-state system (over 10 s for m = 2000); z^-m is exact
    Gd = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=0.3)
    Sd = discretize(Gd, 1e-3)
    S0 = discretize(G, 1e-3)
    assert Sd.nstates == S0.nstates + 300
    w = np.array([0.01, 0.5, 3.0, 30.0])
    np.testing.assert_allclose(_resp(Sd, w), _resp(S0, w) * np.exp(-0.3j * w), rtol=1e-9)
    assert Sd.fotf_info.error == S0.fotf_info.error


# --- issue 21: sizes refused up front instead of a MemoryError or a minute-long FIR ---


def _refused_fast(call, match):
    import time

    t0 = time.monotonic()
    with pytest.raises(ValueError, match=match):
        call()
    assert time.monotonic() - t0 < 1.0


def test_huge_delay_refused_before_allocating():
    G = fotf.fotf("exp(-1e6*s)")
    _refused_fast(lambda: fotf.discretize(G, 0.01), "discretize.max_delay_steps")
    _refused_fast(lambda: fotf.discretize_ss(G / fotf.fotf("s + 1"), 0.01),
                  "discretize.max_delay_steps")


def test_delay_just_past_the_limit_is_refused():
    from fotf.config import get_default

    top = get_default("discretize.max_delay_steps")
    G = fotf.fotf(f"exp(-{(top + 1) * 0.01}*s)")
    _refused_fast(lambda: fotf.discretize(G, 0.01, method="gl"), "max_delay_steps")


def test_huge_series_order_refused():
    G = fotf.fotf("s^0.5")
    _refused_fast(lambda: fotf.discretize(G, 0.01, method="gl", order=10**8),
                  "discretize.max_order")
