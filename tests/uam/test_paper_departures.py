"""Checks behind docs/paper_departures.rst: the PID and FOPID stability proofs.

Everything here is re-derived with sympy (algebra), mpmath (fractional
integrals and derivatives by quadrature of their definitions) and numpy
(polynomial roots for Matignon's theorem); the equations "as printed" are
transcribed from the paper. The gains kp, ki, kd act per axis, so each vector
identity is checked for one component (the inner products are sums of such).
"""

import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

kp, ki, kd = sp.symbols("k_p k_i k_d", positive=True)
e, z, zi, zd, edot = sp.symbols("e z z_i z_d edot", real=True)

#: the closed loop (18): edot = -kp e - ki z_i - kd z_d
EDOT_18 = -kp * e - ki * zi - kd * zd
#: eq. (23) as printed
VDOT_23 = -kp * e**2 - kd**2 * zd**2 - kd * (1 + kp) * zd * e - ki * kd * zd * zi
PAPER_GAINS = {kp: 3, ki: sp.Rational(1, 10), kd: 1}


# --------------------------------------------------------------------------- PID (5)-(15)


def test_pid_closed_loop_eq9_has_the_one_plus_kd_factor():
    # (6) into (7) with J J^# = I gives (8); solving (8) for edot gives (9)
    sol = sp.solve(sp.Eq(edot, -kp * e - ki * z - kd * edot), edot)
    assert sp.simplify(sol[0] + (kp * e + ki * z) / (1 + kd)) == 0


def test_pid_lyapunov_eq13_is_right():
    ed = -(kp * e + ki * z) / (1 + kd)  # (9), with zdot = e
    vdot = e * ed + ki / (1 + kd) * z * e  # (11)
    assert sp.simplify(vdot + kp / (1 + kd) * e**2) == 0  # (13)
    # LaSalle: on {e = 0} invariance needs edot = 0, i.e. z = 0 (not "z = const")
    assert sp.solve(ed.subs(e, 0), z) == [0]


# --------------------------------------------------------------------------- FOPID (19)-(27)


def test_eq21_first_term_must_be_h_dot():
    # (22) as printed: h~^T h~ + k_i z_i^T h~ + k_d z_d^T h~dot
    printed_22 = e**2 + ki * zi * e + kd * zd * EDOT_18
    corrected_22 = e * EDOT_18 + ki * zi * e + kd * zd * EDOT_18
    # with h~^T h~dot the paper's identifications give (23) exactly...
    assert sp.expand(corrected_22 - VDOT_23) == 0
    # ...with h~^T h~ as printed they do not:
    assert sp.expand(printed_22 - VDOT_23) != 0
    stated = e**2 + ki * e * zi - kp * kd * e * zd - ki * kd * zi * zd - kd**2 * zd**2
    assert sp.expand(printed_22 - stated) == 0
    # the cross terms of the corrected expansion: -kd(1+kp) e zd and -ki kd zi zd;
    # the +/- ki e zi pair cancels
    poly = sp.Poly(sp.expand(corrected_22), e, zi, zd)
    assert sp.expand(poly.coeff_monomial(e * zd) + kd * (1 + kp)) == 0
    assert sp.expand(poly.coeff_monomial(zi * zd) + ki * kd) == 0
    assert poly.coeff_monomial(e * zi) == 0


def test_eq26_young_bound_has_the_wrong_sign():
    rhs_26 = (
        -kp * e**2
        - kd**2 * zd**2
        - kd / 2 * (1 + kp) * (zd**2 + e**2)
        - ki * kd / 2 * (zd**2 + zi**2)
    )
    point = {e: 1, zd: -1, zi: 0}
    lhs = VDOT_23.subs(point).subs(PAPER_GAINS)
    rhs = rhs_26.subs(point).subs(PAPER_GAINS)
    assert lhs == 0 and rhs < 0 and lhs > rhs  # (26) is violated
    # the valid bound, -c a <= (c/2)(|zd|^2 + |e|^2), leaves +ki kd/2 |zi|^2
    valid = (
        -kp * e**2
        - kd**2 * zd**2
        + kd / 2 * (1 + kp) * (zd**2 + e**2)
        + ki * kd / 2 * (zd**2 + zi**2)
    )
    rng = np.random.default_rng(0)
    for x in rng.normal(size=(50, 3)):
        p = {e: x[0], zi: x[1], zd: x[2]} | PAPER_GAINS
        assert float(VDOT_23.subs(p)) <= float(valid.subs(p)) + 1e-12
    assert sp.Poly(valid, e, zi, zd).coeff_monomial(zi**2) == ki * kd / 2


def test_eq23_is_indefinite():
    # e = 0, z_i = 1, z_d = -eps: Vdot = -kd^2 eps^2 + ki kd eps > 0 for small eps
    eps = sp.Rational(1, 100)
    value = VDOT_23.subs({e: 0, zi: 1, zd: -eps}).subs(PAPER_GAINS)
    assert value > 0


def _rl_integral(f, order, t):
    """Riemann-Liouville integral of ``order`` at ``t`` by quadrature.

    ``1/Gamma(a) int_0^t (t - tau)^(a-1) f(tau) dtau`` with ``u = (t - tau)^a``,
    which removes the endpoint singularity.
    """
    return mp.quad(lambda u: f(t - u ** (1 / order)), [0, t**order]) / mp.gamma(order + 1)


def _caputo(fprime, order, t):
    """Caputo derivative of ``order`` in (0, 1): the RL integral of order 1 - order of f'."""
    return _rl_integral(fprime, 1 - order, t)


def test_fractional_states_are_not_integer_integral_and_derivative():
    lam, mu, t = mp.mpf("0.1"), mp.mpf("0.8"), mp.mpf(2)
    with mp.workdps(30):
        h = lambda tau: tau  # noqa: E731  (tracking error h~(t) = t)
        # z_i = D^-lam h~; dz_i/dt = D^(1-lam) h~ = t^lam / Gamma(1+lam), not h~ = t
        zi_dot = mp.diff(lambda s: _rl_integral(h, lam, s), t)
        assert zi_dot == pytest.approx(float(t**lam / mp.gamma(1 + lam)), rel=1e-12)
        assert abs(zi_dot - t) > 0.5
        # z_d = D^mu h~ = t^(1-mu)/Gamma(2-mu); dz_d/dt = t^-mu/Gamma(1-mu), not h~dot = 1
        zd_fun = lambda s: _caputo(lambda tau: 1, mu, s)  # noqa: E731
        assert zd_fun(t) == pytest.approx(float(t ** (1 - mu) / mp.gamma(2 - mu)), rel=1e-12)
        zd_dot = mp.diff(zd_fun, t)
        assert zd_dot == pytest.approx(float(t ** (-mu) / mp.gamma(1 - mu)), rel=1e-10)
        assert abs(zd_dot - 1) > 0.5
        # D^(1-mu) z_d = h~dot (= 1), not h~ (= t = 2) as stated after (16)
        zd_prime = lambda tau: (1 - mu) * tau ** (-mu) / mp.gamma(2 - mu)  # noqa: E731
        # (integrand singular at tau = 0: quadrature good to ~1e-6 here)
        assert _caputo(zd_prime, 1 - mu, t) == pytest.approx(1.0, rel=1e-5)


def test_fopid_closed_loop_stable_by_matignon_for_paper_gains():
    # s^lam (s + kp + ki s^-lam + kd s^mu) = s^1.1 + kd s^0.9 + kp s^0.1 + ki,
    # commensurate order 0.1: w^11 + kd w^9 + kp w + ki with w = s^0.1
    gains = {"kp": 3.0, "ki": 0.1, "kd": 1.0}
    coeffs = np.zeros(12)
    coeffs[0], coeffs[2], coeffs[10], coeffs[11] = 1.0, gains["kd"], gains["kp"], gains["ki"]
    roots = np.roots(coeffs)
    margin = np.min(np.abs(np.angle(roots))) - 0.1 * math.pi / 2
    assert margin > 0  # Matignon: stable iff all |arg w| > q pi / 2
    assert margin == pytest.approx(0.19, abs=5e-3)  # the margin quoted in the docs
    # the same check flags an unstable loop (kp = -1: a root w on the positive real axis)
    coeffs_bad = coeffs.copy()
    coeffs_bad[10] = -1.0
    bad = np.min(np.abs(np.angle(np.roots(coeffs_bad)))) - 0.1 * math.pi / 2
    assert bad < 0
