"""Margins and norms on the exact response, against independent references.

References: python-control's polynomial margins (integer systems), closed forms
(``k/s^alpha``, ``k e^{-tau s}/s``, second-order resonance, ``1/(s^alpha + 1)``),
brute force on a 2e6-point grid, and mpmath quadrature at 30 digits.
"""

import math
import warnings

import control as ct
import mpmath
import numpy as np
import pytest

import fotf
from fotf import FOTF, bandwidth, h2_norm, hinf_norm, margin, stability_margins

# integer-order loops with one or several crossovers, type 0/1/2, improper
INTEGER_LOOPS = [
    ct.tf([2], [1, 1, 0]),
    ct.tf([10], [1, 1, 1, 0]),
    ct.tf([1], [1, 2, 3, 4]),
    ct.tf([-2], [1, 1]),
    ct.tf([1, 3, 0.1], [1, 0, 0]),  # the ideal-PID loop (improper-limit |L| -> 1)
    ct.tf([2, 3, 0.1], [1, 0, 0]),  # improper: |L| -> 2
    ct.tf([20, 20], [1, 0.2, 4, 0]),  # lightly damped, several crossovers
    ct.tf([50, 5], [1, 11, 10, 0, 0]),  # conditionally stable shape
    ct.tf([4], [1, 2, 2, 1]),
    ct.tf([1, 0], [1, 2, 1]),  # zero at the origin: python-control's crossing at 0
    ct.tf([2], [1]),  # static gains, and the zero system
    ct.tf([0], [1]),
]


def _same(a, b, rtol):
    a, b = float(a), float(b)
    if math.isnan(b):
        return math.isnan(a)
    if math.isinf(b):
        return a == b
    return abs(a - b) <= rtol * max(1.0, abs(b))


@pytest.mark.parametrize("L", INTEGER_LOOPS, ids=lambda L: str(L.den[0][0]))
def test_against_python_control(L):
    ours = stability_margins(L)
    ref = ct.stability_margins(L)
    for name, a, b in zip(("gm", "pm", "sm", "wpc", "wgc", "wms"), ours, ref, strict=True):
        assert _same(a, b, 1e-9), (name, a, b)
    ours_all = stability_margins(L, returnall=True)
    ref_all = ct.stability_margins(L, returnall=True)
    for a, b in zip(ours_all, ref_all, strict=True):
        assert a.shape == b.shape
        for x, y in zip(a, b, strict=True):
            assert _same(x, y, 1e-9)
    assert margin(L) == pytest.approx(ct.margin(L), rel=1e-9, nan_ok=True)


def test_state_space_and_fotf_input_agree():
    G = ct.tf([10], [1, 1, 1, 0])
    a = stability_margins(ct.ss(G))
    b = stability_margins(fotf.fotf(G))
    assert np.allclose(a, b, rtol=1e-9)


@pytest.mark.parametrize("k", [0.5, 2.0, 10.0])
@pytest.mark.parametrize("alpha", [0.4, 1.2, 1.7])
def test_fractional_integrator_closed_form(k, alpha):
    gm, pm, sm, wpc, wgc, wms = stability_margins(FOTF([k], [0.0], [1.0], [alpha]))
    assert wgc == pytest.approx(k ** (1 / alpha), rel=1e-10)
    assert pm == pytest.approx(180 - 90 * alpha, abs=1e-9)
    # the phase -90 alpha never reaches -180
    assert gm == math.inf and math.isnan(wpc)
    # |1 + rho e^{-j theta}|^2 = 1 + 2 rho cos(theta) + rho^2, theta = alpha pi/2: a
    # stationary minimum sin(theta) at rho = -cos(theta) only when alpha > 1
    theta = alpha * math.pi / 2
    if alpha > 1:
        assert sm == pytest.approx(math.sin(theta), rel=1e-12)
        assert wms == pytest.approx((k / -math.cos(theta)) ** (1 / alpha), rel=1e-9)
    else:
        assert sm == math.inf and math.isnan(wms)


@pytest.mark.parametrize(("k", "tau"), [(1.0, 1.0), (2.0, 0.3), (0.5, 2.0)])
def test_integrator_with_delay_closed_form(k, tau):
    L = FOTF([k], [0.0], [1.0], [1.0], delay=tau)
    gm, pm, sm, wpc, wgc, wms = stability_margins(L)
    assert wgc == pytest.approx(k, rel=1e-10)
    assert pm == pytest.approx(90 - math.degrees(k * tau), abs=1e-8)
    # phase -90 - omega tau (deg) = -180 at omega = pi/(2 tau); gm = omega/k
    assert wpc == pytest.approx(math.pi / (2 * tau), rel=1e-10)
    assert gm == pytest.approx(math.pi / (2 * tau * k), rel=1e-10)
    # every crossing -180 - 360 m with |L| >= the documented floor is listed
    floor = fotf.get_default("margins.delay_gain_floor")
    wpc_all = stability_margins(L, returnall=True)[3]
    m = np.arange(0, 100000)
    expected = (math.pi / 2 + 2 * math.pi * m) / tau
    expected = expected[k / expected >= floor]
    assert wpc_all.shape == expected.shape
    assert np.allclose(wpc_all, expected, rtol=1e-10)


def _brute_force(L, lo, hi, n=2_000_000):
    """Crossovers by linear interpolation of sign changes on a dense log grid."""
    x = np.linspace(np.log(lo), np.log(hi), n)
    w = np.exp(x)
    v = L(1j * w)
    g = np.log(np.abs(v))
    i = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    wgc = np.exp(x[i] - g[i] * (x[i + 1] - x[i]) / (g[i + 1] - g[i]))
    f = v.imag / np.abs(v)
    j = np.nonzero((np.sign(f[:-1]) != np.sign(f[1:])) & (v.real[:-1] < 0))[0]
    wpc = np.exp(x[j] - f[j] * (x[j + 1] - x[j]) / (f[j + 1] - f[j]))
    d = np.abs(1 + v)
    k = int(np.argmin(d))
    return wgc, wpc, d[k], w[k]


def test_fractional_loop_against_brute_force():
    # several gain and phase crossovers: a lightly damped fractional resonance
    L = fotf.fotf("0.2/(s^0.7*(s^2 + 0.1*s + 1))")
    gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True)
    bwgc, bwpc, bsm, bwms = _brute_force(L, 1e-4, 1e4)
    assert wgc.size == bwgc.size == 3
    assert wpc.size == bwpc.size == 1
    assert np.allclose(wgc, bwgc, rtol=1e-6)
    assert np.allclose(wpc, bwpc, rtol=1e-6)
    assert sm.min() == pytest.approx(bsm, rel=1e-8)
    assert wms[np.argmin(sm)] == pytest.approx(bwms, rel=1e-4)
    # the root-found crossovers are far more precise than the grid (|L| = 1, Im L = 0)
    assert np.all(np.abs(np.abs(L(1j * wgc)) - 1) < 1e-12)
    v = L(1j * wpc)
    assert np.all(np.abs(v.imag) < 1e-12 * np.abs(v))
    assert np.all(v.real < 0)


def test_omega_limits_restrict_search():
    L = ct.tf([2, 2], [1, 0.2, 4, 0])
    wgc_all = stability_margins(L, returnall=True)[4]
    cut = 0.5 * (wgc_all[0] + wgc_all[1])
    wgc = stability_margins(L, returnall=True, omega_limits=(cut, 1e3))[4]
    assert np.allclose(wgc, wgc_all[1:], rtol=1e-10)
    with pytest.raises(ValueError, match="omega_limits"):
        stability_margins(L, omega_limits=(1.0, 0.5))


def test_close_orders_need_no_cut():
    # orders 0.1 apart push the low-frequency asymptote below 1e-20 rad/s; the range
    # is extended (no warning) and the result agrees with a direct evaluation
    L = fotf.fotf("(s^0.9 + 3*s^0.1 + 0.1)/s^1.1")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gm, pm, sm, wpc, wgc, wms = stability_margins(L)
    assert abs(abs(L(1j * wgc)) - 1) < 1e-12
    assert pm == pytest.approx(180 + math.degrees(np.angle(L(1j * wgc))), abs=1e-12)


def test_delay_on_biproper_loop_warns():
    L = fotf.fotf("0.5*(s + 2)/(s + 1)*exp(-0.1*s)")
    with pytest.warns(UserWarning, match="accumulate at infinity"):
        gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True)
    # |L| in [0.5, 1]: phase crossings at 180 deg of delay + rational phase
    w = wpc[wpc > 0]
    v = L(1j * w)
    assert w.size > 100 and np.all(v.real < 0)
    # relative frequency error = phase residual / (w dphi/dw), dphi/dw ~ -tau far out
    dphi = 1 / (1 + (w / 2) ** 2) / 2 - 1 / (1 + w**2) - 0.1
    assert np.all(np.abs(v.imag / np.abs(v)) / np.abs(w * dphi) < 1e-10)
    # consecutive crossings are one turn (2 pi) of phase apart
    phase = np.arctan(w / 2) - np.arctan(w) - 0.1 * w
    assert np.allclose(np.diff(phase), -2 * np.pi, atol=1e-8)


def test_unreachable_asymptote_warns():
    # orders 0.01 apart with a 1e6 coefficient: the low-frequency regime is beyond
    # 1e-60 rad/s, so the search is cut and says so
    with pytest.warns(UserWarning, match="outside"):
        gm, pm, *_ = stability_margins(fotf.fotf("1e-8/(s^0.01 + 1e6)"))
    assert gm == math.inf and pm == math.inf  # |L| < 1e-14 everywhere


def test_bad_system_type():
    with pytest.raises(TypeError, match="L must be"):
        stability_margins([1, 2, 3])


# ----------------------------------------------------------------- bandwidth
@pytest.mark.parametrize(
    "G",
    [
        ct.tf([1], [1, 1]),
        ct.tf(0.1, [1, 0.1]) * ct.tf(1, [1, 0.002, 1]),
        ct.tf([1, 2], [1, 3, 5, 1]),
        ct.tf([1], [1, 0]),  # infinite DC gain -> nan
        ct.tf([1, 0], [1, 1]),  # zero DC gain -> inf
        ct.tf([2, 1], [1, 1]),  # gain rises -> inf
    ],
)
@pytest.mark.parametrize("dbdrop", [-3, -1, -20])
def test_bandwidth_against_python_control(G, dbdrop):
    assert _same(bandwidth(G, dbdrop), ct.bandwidth(G, dbdrop), 1e-9)


@pytest.mark.parametrize("alpha", [0.3, 0.8, 1.5])
def test_bandwidth_fractional_closed_form(alpha):
    # |1/(s^a + 1)|^2 = 1/2  <=>  u^2 + 2 cos(a pi/2) u - 1 = 0 with u = omega^a
    c = math.cos(alpha * math.pi / 2)
    u = -c + math.sqrt(c * c + 1)
    drop = -10 * math.log10(2)
    G = FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    assert bandwidth(G, dbdrop=drop) == pytest.approx(u ** (1 / alpha), rel=1e-10)


@pytest.mark.parametrize("dbdrop", [0, 3, "x", float("nan"), [1.0]])
def test_bandwidth_rejects_bad_dbdrop(dbdrop):
    with pytest.raises(ValueError, match="dbdrop"):
        bandwidth(ct.tf([1], [1, 1]), dbdrop)


# --------------------------------------------------------------------- norms
@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.5])
def test_hinf_resonance_closed_form(zeta):
    G = FOTF([1.0], [0.0], [1.0, 2 * zeta, 1.0], [2.0, 1.0, 0.0])
    peak, w = hinf_norm(G)
    assert peak == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-12)
    assert w == pytest.approx(math.sqrt(1 - 2 * zeta**2), rel=1e-7)


def test_hinf_limits_and_infinite_cases():
    assert hinf_norm(fotf.fotf("1/(s^2 + 1.6*s + 1)")) == (pytest.approx(1.0), 0.0)
    assert hinf_norm(fotf.fotf("(2*s + 1)/(s + 1)")) == (pytest.approx(2.0), math.inf)
    assert hinf_norm(fotf.fotf("(s^2 + 1)/(s + 1)")) == (math.inf, math.inf)
    assert hinf_norm(fotf.fotf("1/(s^0.5*(s + 1))")) == (math.inf, 0.0)
    value, w = hinf_norm(fotf.fotf("1/(s^2 + 4)"))
    assert value == math.inf and w == pytest.approx(2.0, rel=1e-8)


@pytest.mark.parametrize(
    "G", [ct.tf([1], [1, 2, 1]), ct.tf([3, 1], [1, 1.4, 2, 1]), ct.tf([1, -1], [1, 3, 3, 1])]
)
def test_norms_against_python_control(G):
    assert hinf_norm(G)[0] == pytest.approx(ct.norm(G, "inf", tol=1e-10), rel=1e-8)
    assert h2_norm(G) == pytest.approx(ct.norm(G, 2), rel=1e-10)


def test_h2_first_order():
    assert h2_norm(ct.tf([1], [1, 1])) == pytest.approx(1 / math.sqrt(2), rel=1e-12)


def _h2_mpmath(G):
    mpmath.mp.dps = 30

    def terms(coef, orders, s):
        return mpmath.fsum(
            mpmath.mpf(c) * mpmath.power(s, mpmath.mpf(o))
            for c, o in zip(coef, orders, strict=True)
        )

    def f(w):
        s = mpmath.mpc(0, w)
        return abs(terms(G.num, G.num_orders, s) / terms(G.den, G.den_orders, s)) ** 2

    val = mpmath.quad(f, [0, 0.1, 1, 10, mpmath.inf])
    return float(mpmath.sqrt(val / mpmath.pi))


@pytest.mark.parametrize(
    "expr",
    [
        "1/(s^1.5 + 0.5*s^0.5 + 1)",
        "(s^0.3 + 2)/(s^1.8 + 2*s^0.9 + 3)",
        "1/(s^0.3*(s + 1))",  # pole at the origin of order 0.3 < 1/2: finite
    ],
)
def test_h2_fractional_against_mpmath(expr):
    G = fotf.fotf(expr)
    assert h2_norm(G) == pytest.approx(_h2_mpmath(G), rel=1e-9)


@pytest.mark.parametrize("alpha", [0.55, 0.6, 0.8, 1.5, 1.9])
def test_h2_fractional_closed_form(alpha):
    # (1/pi) int_0^inf dw/(w^2a + 2 cos(phi) w^a + 1), u = w^a, mu = 1/a, phi = a pi/2:
    # int_0^inf u^(mu-1)/(u^2 + 2u cos(phi) + 1) du = pi sin((1-mu) phi)/(sin(mu pi) sin(phi))
    # (Gradshteyn & Ryzhik 3.252.12), finite iff the relative order a > 1/2
    mu, phi = 1 / alpha, alpha * math.pi / 2
    integral = math.pi * math.sin((1 - mu) * phi) / (math.sin(mu * math.pi) * math.sin(phi))
    expected = math.sqrt(integral / (math.pi * alpha))
    G = FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    assert h2_norm(G) == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize(
    "expr", ["1/(s^0.5 + 1)", "(s + 1)/(s + 2)", "1/(s^0.5*(s + 1))", "1/(s*(s + 1))"]
)
def test_h2_divergent_is_inf(expr):
    assert h2_norm(fotf.fotf(expr)) == math.inf


def test_h2_unstable_raises():
    with pytest.raises(ValueError, match="stable"):
        h2_norm(ct.tf([1], [1, -1]))


# ------------------------------------------- robustness on a varied family
_s = fotf.fotf("s")


def _fopid_loop(kp, ki, kd, lam, mu):
    """The paper's per-axis loop ``(kp + ki s^-lam + kd s^mu)/s``."""
    return (kp + ki * _s**-lam + kd * _s**mu) / _s


_PAPER_LOOP = _fopid_loop(3, 0.1, 1, 0.1, 0.8)


def _mp_response(G, w):
    """``G(j w)`` in mpmath at 40 digits from the normalised terms."""
    s = mpmath.mpc(0, w)

    def terms(coef, orders):
        return mpmath.fsum(
            mpmath.mpf(c) * mpmath.power(s, mpmath.mpf(o))
            for c, o in zip(coef, orders, strict=True)
        )

    return terms(G.num, G.num_orders) / terms(G.den, G.den_orders) * mpmath.exp(-G.delay * s)


def test_hinf_closed_loop_of_paper_loop_against_mpmath():
    # regression: brentq "f(a) and f(b) must have different signs" on the derivative
    # noise where T -> 1 at low frequency
    T = fotf.feedback(_PAPER_LOOP)
    peak, w = hinf_norm(T)
    mpmath.mp.dps = 40

    def mag(x):
        return abs(_mp_response(T, mpmath.exp(x)))

    x = mpmath.findroot(lambda x: mpmath.diff(mag, x), mpmath.log(w))
    assert peak == pytest.approx(float(mag(x)), rel=1e-14)
    assert w == pytest.approx(float(mpmath.exp(x)), rel=1e-9)
    assert peak > 1.0  # a real (small) resonance, not the limit 1 at omega -> 0


def _brute_hinf(G):
    """Dense grid on [1e-9, 1e9] plus a bounded golden-section refinement of the best point."""
    from scipy import optimize

    w = np.logspace(-9, 9, 180001)
    mag = np.abs(G(1j * w))
    i = int(np.argmax(mag))
    best = float(mag[i])
    if 0 < i < w.size - 1:
        res = optimize.minimize_scalar(
            lambda x: -abs(G(1j * math.exp(x))),
            bounds=(math.log(w[i - 1]), math.log(w[i + 1])),
            method="bounded",
            options={"xatol": 1e-12},
        )
        best = max(best, -float(res.fun))
    return best


_FAMILY_LOOPS = {
    "paper": _PAPER_LOOP,
    "pid": _fopid_loop(3, 0.1, 1, 1, 1),
    "alt": _fopid_loop(1, 2, 0.5, 0.5, 0.5),
    "k/s^1.5": 2 * _s**-1.5,
    "k/s^1.9": 2 * _s**-1.9,
    "k/s^0.3": 2 * _s**-0.3,
    "P2": fotf.fotf("5/(s^0.5*(s^1.2 + 0.3*s^0.6 + 1))"),
}
_FAMILY = {}
for _name, _L in _FAMILY_LOOPS.items():
    _FAMILY["T " + _name] = fotf.feedback(_L)
    _FAMILY["S " + _name] = 1 / (1 + _L)
_FAMILY.update(
    {
        "delay": fotf.fotf("2*exp(-0.2*s)/(s^0.7 + 1)"),
        "biproper": fotf.fotf("(s^0.5 + 0.2)/(s^0.5 + 1)"),
        "resonance": fotf.fotf("1/(s^1.8 + 0.1*s^0.9 + 1)"),
        "notch": fotf.fotf("(s^2 + 0.01*s + 1)/(s^2 + s + 1)"),
    }
)


@pytest.mark.parametrize("name", list(_FAMILY))
def test_hinf_family_against_brute_force(name):
    G = _FAMILY[name]
    peak, w = hinf_norm(G)
    ref = _brute_hinf(G)
    # the grid stops at 1e-9..1e9, ours also sees the limits at 0 and infinity
    assert ref * (1 - 1e-12) <= peak
    limits = [abs(G.dcgain()), abs(G.num[0] / G.den[0]) if G.relative_order() == 0 else 0.0]
    if peak > max(limits) * (1 + 1e-9):
        assert peak == pytest.approx(ref, rel=1e-10)
        assert abs(G(1j * w)) == pytest.approx(peak, rel=1e-14)
    else:
        assert peak == pytest.approx(max(limits), rel=1e-14)


@pytest.mark.parametrize("name", list(_FAMILY))
def test_bandwidth_family_against_brute_force(name):
    G = _FAMILY[name]
    bw = bandwidth(G)
    dc = abs(G.dcgain())
    if not np.isfinite(dc):
        assert math.isnan(bw)
        return
    level = dc * 10 ** (-3 / 20)
    w = np.logspace(-9, 9, 180001)
    below = np.nonzero(np.abs(G(1j * w)) < level)[0]
    if below.size == 0:
        assert bw == math.inf
        return
    i = int(below[0])
    assert w[i - 1] <= bw <= w[i]
    assert abs(G(1j * bw)) == pytest.approx(level, rel=1e-12)


@pytest.mark.parametrize("name", list(_FAMILY_LOOPS))
def test_margins_family_against_brute_force(name):
    L = _FAMILY_LOOPS[name]
    gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True)
    w = np.logspace(-8, 8, 800001)
    Lw = L(1j * w)
    # gain crossovers: each grid sign change of |L| - 1 holds exactly one of ours
    idx = np.nonzero(np.diff(np.sign(np.abs(Lw) - 1)) != 0)[0]
    assert wgc.size == idx.size
    for i, om in zip(idx, wgc, strict=True):
        assert w[i] <= om <= w[i + 1]
        assert abs(L(1j * om)) == pytest.approx(1.0, rel=1e-12)
    assert pm == pytest.approx(np.remainder(np.angle(L(1j * wgc), deg=True), 360) - 180)
    # phase crossovers at omega > 0: Im L changes sign with Re L < 0
    pc = np.nonzero((np.diff(np.sign(Lw.imag)) != 0) & (Lw.real[:-1] < 0))[0]
    assert wpc[wpc > 0].size == pc.size
    # stationary minima of |1 + L| on a coarser grid (400 per decade), where a true
    # minimum dips by ~1e-5 relative and rounding noise (1e-16) cannot fake one
    w = np.logspace(-8, 8, 6401)
    d = np.abs(1 + L(1j * w))
    dip = 1 - d[1:-1] / np.minimum(d[:-2], d[2:])
    inner = np.nonzero(dip > 1e-11)[0] + 1
    assert sm.size == inner.size
    for i, value, om in zip(inner, sm, wms, strict=True):
        assert w[i - 1] <= om <= w[i + 1]
        assert value <= d[i] * (1 + 1e-12)
        assert value == pytest.approx(d[i], rel=1e-3)


@pytest.mark.parametrize(
    ("num", "den"), [([1, -1], [1, 1]), ([1, -2, 2], [1, 2, 2]), ([-1, 3], [1, 3])]
)
def test_all_pass_has_no_gain_crossover(num, den):
    # regression: |L| = 1 to rounding gave one "gain crossover" per noise sign flip
    L = ct.tf(num, den)
    ours = stability_margins(L, returnall=True)
    ref = ct.stability_margins(L, returnall=True)
    for a, b in zip(ours, ref, strict=True):
        assert a.shape == b.shape
        assert np.allclose(a, b, rtol=1e-9)


def test_all_pass_with_delay():
    # L = e^{-s} (1 - s)/(1 + s): |L| = 1, so no gain crossover; the phase
    # -w - 2 atan(w) reaches -180 mod 360 at the phase crossings, each with gain margin 1
    L = fotf.fotf("exp(-s)*(1 - s)/(1 + s)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True, omega_limits=(1e-3, 50))
    assert wgc.size == 0 and pm.size == 0
    assert np.allclose(gm, 1.0, rtol=1e-12)
    phase = -wpc - 2 * np.arctan(wpc)
    k = np.arange(wpc.size)
    assert np.allclose(phase, -math.pi - 2 * math.pi * k, rtol=0, atol=1e-9)
    # the last crossing below 50 rad/s: -50 - 2 atan(50) = -53.1 rad
    assert wpc.size == int((50 + 2 * math.atan(50) - math.pi) // (2 * math.pi)) + 1


@pytest.mark.parametrize(
    "L",
    [
        ct.tf([2], [1, 1, 0]),
        ct.tf([1], [1, 2, 3, 4]),
        ct.tf([2, 2], [1, 0.6, 4, 0]),
        ct.tf([1, 3, 0.1], [1, 0, 0]),
        ct.tf([0.5], [1, 2, 2, 1]),
        ct.tf([1, 0.5], [1, 0.1, 1]),
    ],
    ids=lambda L: str(L.den[0][0]),
)
def test_hinf_of_integer_closed_loops_against_python_control(L):
    T, S = ct.feedback(L), ct.feedback(1, L)
    for ref_sys, ours_sys in ((T, fotf.feedback(L)), (S, 1 / (1 + fotf.fotf(L)))):
        assert np.all(ct.poles(ref_sys).real < 0)  # norm() needs a stable system
        assert hinf_norm(ours_sys)[0] == pytest.approx(
            ct.norm(ref_sys, "inf", tol=1e-12), rel=1e-9
        )


@pytest.mark.parametrize(("k", "a1", "a0"), [(1e6, 1e-3, 1e6), (1.0, 1e-5, 1.0), (2.0, 0.01, 4.0)])
def test_h2_sharp_resonance_closed_form(k, a1, a0):
    # regression: the quadrature missed a peak of relative width 1e-6 (RuntimeError)
    # ||k/(s^2 + a1 s + a0)||_2^2 = k^2/(2 a1 a0)
    G = FOTF([k], [0.0], [1.0, a1, a0], [2.0, 1.0, 0.0])
    assert h2_norm(G) == pytest.approx(k / math.sqrt(2 * a1 * a0), rel=1e-9)
    assert h2_norm(G) == pytest.approx(ct.norm(ct.tf([k], [1, a1, a0]), 2), rel=1e-9)


def test_norms_ignore_the_delay():
    # regression: with a delay the grid had to resolve the delay phase up to the
    # asymptotic regime (here ~1e34 rad/s, orders 1.2 and 1.15): ValueError
    G = fotf.fotf("exp(-0.5*s)/(s^1.2 + 0.05*s^1.15 + 1)")
    R = fotf.fotf("1/(s^1.2 + 0.05*s^1.15 + 1)")
    peak, w = hinf_norm(G)
    assert (peak, w) == hinf_norm(R)
    assert peak == pytest.approx(_brute_hinf(R), rel=1e-10)
    assert bandwidth(G) == bandwidth(R)
    assert abs(R(1j * bandwidth(R))) == pytest.approx(10 ** (-3 / 20), rel=1e-12)
    assert h2_norm(G) == h2_norm(R)


def test_delay_loop_with_far_asymptotic_regime_against_brute_force():
    # regression: the grid for the delay phase reached 6e9 rad/s (ValueError); the gain
    # crossover now comes from the delay-free part and the phase crossovers are
    # enumerated while |L| >= margins.delay_gain_floor
    L = FOTF([1.72], [-0.69], [0.228, 2.1], [0.45, 0.0], delay=0.3)
    gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True)
    w = np.logspace(-6, 5, 400001)
    Lw = L(1j * w)
    g = np.abs(Lw) - 1
    idx = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    assert wgc.size == idx.size == 1
    assert w[idx[0]] <= wgc[0] <= w[idx[0] + 1]
    assert abs(L(1j * wgc[0])) == pytest.approx(1.0, rel=1e-12)
    floor = fotf.get_default("margins.delay_gain_floor")
    cross = (np.sign(Lw.imag[:-1]) != np.sign(Lw.imag[1:])) & (Lw.real[:-1] < 0)
    assert wpc.size == np.count_nonzero(cross & (np.abs(Lw[:-1]) >= floor))
    assert np.allclose(np.abs(np.angle(L(1j * wpc))), math.pi, atol=1e-9)


@pytest.mark.parametrize(
    ("func", "name"), [(stability_margins, "L"), (margin, "L"), (hinf_norm, "G"), (h2_norm, "G")]
)
def test_bad_system_errors_name_the_argument(func, name):
    # regression: the messages named the factory's argument "x"
    with pytest.raises(ValueError, match=rf"^{name} must be a continuous-time .* got dt=0.1"):
        func(ct.tf([1], [1, 1], dt=0.1))
    with pytest.raises(ValueError, match=rf"^{name} must be a SISO system, got 2 outputs"):
        func(ct.ss(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2))))
    with pytest.raises(TypeError, match=rf"^{name} must be a string.*an FOTF.*got NoneType"):
        func(None)


def test_unresolvable_delay_grid_is_refused_at_once():
    # regression: the per-interval cap of 256 hid a need of ~1e30 points, so the grid
    # grew for minutes before failing; the uncapped count is checked first
    import time

    L = FOTF([1.087, 2.392], [1.97, 1.86], [4.01, 4.888, 0.453], [1.48, 0.47, 0.0], delay=0.3)
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        with pytest.raises(ValueError, match="margins.max_points"):
            stability_margins(L)
    assert time.perf_counter() - start < 5.0
    # with a range given the loop is analysed; a dense grid sees one gain crossover
    gm, pm, sm, wpc, wgc, wms = stability_margins(L, returnall=True, omega_limits=(1e-3, 1e3))
    w = np.logspace(-3, 3, 600001)
    g = np.abs(L(1j * w)) - 1
    i = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    assert wgc.size == i.size == 1 and w[i[0]] <= wgc[0] <= w[i[0] + 1]
    assert abs(L(1j * wgc[0])) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("k", [-2.0, -1.0, -0.5, 0.5, 1.0, 3.0])
def test_static_and_negative_gains_match_python_control_limit(k):
    # a static gain k has the margins of k/(eps s + 1) as eps -> 0 (python-control);
    # python-control's static tf(k, 1) itself reports no crossover (constant phase)
    gm, pm, sm, wpc, wgc, wms = fotf.stability_margins(k)
    ref = ct.stability_margins(ct.tf([k], [1e-6, 1.0]))
    if k < 0:
        assert wpc == 0.0 and gm == pytest.approx(1 / abs(k), rel=1e-12)
        assert ref[3] == 0.0 and ref[0] == pytest.approx(1 / abs(k), rel=1e-9)
    else:
        assert gm == math.inf and math.isnan(wpc)
    assert pm == math.inf and math.isnan(wgc) and sm == math.inf and math.isnan(wms)
    # a dynamic loop with L(0) < 0: identical to python-control
    L = ct.tf([k], [1.0, 1.0])
    ours = fotf.stability_margins(L)
    theirs = ct.stability_margins(L)
    for a, b in zip(ours, theirs, strict=True):
        assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, rel=1e-9, abs=1e-9)


def test_many_delay_crossovers_are_refused_not_ground_through():
    # exp(-2 s): ~3e3 phase crossovers below the search limit took 30 s one by one
    with pytest.raises(ValueError, match="margins.max_crossings=2000"):
        stability_margins(fotf.fotf("exp(-2*s)"))
    gm, pm, *_ = stability_margins(fotf.fotf("exp(-2*s)"), omega_limits=(0.1, 10.0))
    assert gm == pytest.approx(1.0, rel=1e-12)


def test_extreme_coefficients_are_scaled_or_refused():
    # 1e200/(1e300 s + 1e300) is 1e-100/(s + 1): the same margins as its scaled form
    big = FOTF([1e200], [0.0], [1e300, 1e300], [1.0, 0.0])
    tame = FOTF([1e-100], [0.0], [1.0, 1.0], [1.0, 0.0])
    assert stability_margins(big) == stability_margins(tame)
    with pytest.raises(ValueError, match="L = .*not representable"):
        stability_margins(FOTF([1e-300], [-1.0], [1e200], [0.0]))  # gain 1e-500


@pytest.mark.parametrize(
    "L", [FOTF([1e200], [1.0], [1.0, 1e-300], [0.5, 0.0]),   # low-frequency gain 1e500
          FOTF([1e200], [0.0], [1e-300, 1.0], [1.0, 0.0])],  # math domain error / overflow
)
def test_asymptotes_beyond_double_range_are_refused(L):
    for call in (stability_margins, fotf.hinf_norm):
        with pytest.raises(ValueError, match="asymptote has the gain"):
            call(L)


def test_subnormal_coefficients_are_refused_and_huge_ratios_do_not_warn():
    with pytest.raises(ValueError, match="subnormal"):
        fotf.bandwidth(FOTF([2.0], [1.0], [2.0, 5e-324], [2.0, 0.0]))  # nan before
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # overflow in the dominance ratios
        # the documented notice that the search range is cut at 1e+-60 rad/s
        with pytest.warns(UserWarning, match="asymptotic regimes of the system lie outside"):
            norm, _ = fotf.hinf_norm(FOTF([3.0], [1.0], [1.0, -1e308], [1.0, 0.0]))
    assert norm == pytest.approx(3.0, rel=1e-6)


def test_asymptote_levels_that_underflow_saturate():
    # c / level = 1e-300 / 1e200 underflowed to 0 and log(0) raised "math domain error"
    G = FOTF([1e-300, 1e200], [300.0, 0.0], [1.0], [0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # regimes beyond 1e+-60 rad/s
        bw = fotf.bandwidth(G)
    # |G| = 1e200 |1 + 1e-500 (j w)^300|: drops only when it rises, never: inf
    assert bw == math.inf
