"""Loops with a delay, kept exact (issue 18): fotf.FeedbackSystem.

Independent references: the method of steps for the delay differential equation of
a first-order-plus-dead-time loop (scipy's solve_ivp, interval by interval, with the
delayed signal from the previous interval's dense output); the closed-form critical
gain pi/2 of K e^{-s}/s; a Nyquist count computed here on a dense grid (open-loop
right-half-plane poles + encirclements of -1); mpmath's de Hoog inversion at 30
digits for the fractional delayed loop.
"""

import math

import mpmath
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import fotf

# first order plus dead time with a PI: K e^{-theta s}/(tau s + 1), kp + ki/s
K, THETA, TAU, KP, KI = 1.0, 0.5, 1.0, 0.8, 0.6


def _fopdt_loop():
    G = fotf.fotf(f"{K}*exp(-{THETA}*s)/({TAU}*s+1)")
    C = fotf.fotf(f"{KP} + {KI}/s")
    return fotf.feedback(C * G)


def _method_of_steps(t_end, reference):
    """y of x' = (K u(t - theta) - x)/tau, z' = r - x, u = kp (r - x) + ki z, y = x."""
    pieces = []

    def u_delayed(t):
        s = t - THETA
        if s < 0 or not pieces:  # before the input reaches the plant (first interval)
            return 0.0
        for lo, hi, sol in pieces:
            if lo - 1e-12 <= s <= hi + 1e-12:  # t1 = t0 + theta carries round-off
                x, z = sol(min(max(s, lo), hi))
                return KP * (reference(s) - x) + KI * z
        raise AssertionError("delayed time outside the computed intervals")

    state = np.zeros(2)
    t0 = 0.0
    while t0 < t_end:
        t1 = min(t0 + THETA, t_end)

        def rhs(t, v):
            x, _ = v
            return [(K * u_delayed(t) - x) / TAU, reference(t) - x]

        sol = solve_ivp(rhs, (t0, t1), state, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=True)
        pieces.append((t0, t1, sol.sol))
        state = sol.y[:, -1]
        t0 = t1

    def y(t):
        for lo, hi, s in pieces:
            if lo <= t <= hi:
                return s(t)[0]
        raise AssertionError(t)

    return y


def test_feedback_returns_the_structure_only_for_delayed_loops():
    G = fotf.fotf("1/(s+1)")
    assert isinstance(fotf.feedback(G), fotf.FOTF)
    T = _fopdt_loop()
    assert isinstance(T, fotf.FeedbackSystem)
    assert isinstance(fotf.fotf("exp(-s)/(s+1)").feedback(2), fotf.FeedbackSystem)
    s = np.array([0.1 + 1j, 3j, 2.0, -0.5 + 4j])
    L = fotf.fotf(f"{KP} + {KI}/s")(s) * K * np.exp(-THETA * s) / (TAU * s + 1)
    assert np.allclose(T(s), L / (1 + L), rtol=1e-14, atol=0)
    assert T.dcgain() == 1.0  # integral action
    assert "FeedbackSystem" in str(T) and repr(T).startswith("FeedbackSystem(FOTF(")
    w = np.logspace(-2, 2, 7)
    assert np.allclose(T.frequency_response(w).frdata[0, 0], T(1j * w), rtol=0, atol=0)


def test_fopdt_pi_step_response_against_the_method_of_steps():
    T = _fopdt_loop()
    assert T.is_stable()
    t = np.concatenate([[0.0, 0.25, 0.5], np.linspace(0.6, 20.0, 60)])
    y = T.step_response(t).outputs
    ref_fn = _method_of_steps(20.0, lambda _t: 1.0)
    ref = np.array([ref_fn(tt) for tt in t])
    assert np.all(y[t <= THETA] == 0.0)
    # de Hoog's documented tolerance is 1e-6; reached here: 2e-11 (median 1e-12)
    assert np.max(np.abs(y - ref)) < 2e-10
    assert np.median(np.abs(y - ref)) < 1e-11


@pytest.mark.parametrize("grid", ["uniform", "graded"])
def test_fopdt_pi_forced_response_against_the_method_of_steps(grid):
    T = _fopdt_loop()
    t = np.linspace(0.0, 8.0, 33) if grid == "uniform" else 8.0 * np.linspace(0, 1, 30) ** 1.5
    u = np.sin(t) + 0.5 * t  # interpolated linearly between the samples, as python-control
    y = T.forced_response(t, u).outputs
    ref_fn = _method_of_steps(8.0, lambda tt: float(np.interp(tt, t, u)))
    ref = np.array([ref_fn(tt) for tt in t])
    assert np.max(np.abs(y - ref)) < 2e-9  # reached: 2e-10


@pytest.mark.parametrize("rel", [1e-6, 1e-3])
def test_stability_switches_at_the_critical_gain(rel):
    """K e^{-s}/s in unity feedback is stable iff K < pi/2."""
    below = fotf.feedback(fotf.FOTF([math.pi / 2 * (1 - rel)], [-1.0], [1.0], [0.0], delay=1.0))
    above = fotf.feedback(fotf.FOTF([math.pi / 2 * (1 + rel)], [-1.0], [1.0], [0.0], delay=1.0))
    assert below.is_stable() is True
    res = above.stability()
    assert res.stable is False and res.rhp_zeros == 2


def test_at_the_critical_gain_is_marginal():
    T = fotf.feedback(fotf.FOTF([math.pi / 2], [-1.0], [1.0], [0.0], delay=1.0))
    res = T.stability()
    assert res.stable is False and res.rhp_zeros is None and "imaginary axis" in res.reason
    with pytest.raises(ValueError, match="asymptotically stable"):
        T.step_response([0.0, 1.0, 2.0])


def _nyquist_zeros(L, open_loop_rhp_poles):
    """Z = P + N: N the clockwise encirclements of -1 by L on an indented D-contour."""
    eps = 1e-9
    theta = np.linspace(-np.pi / 2, np.pi / 2, 4001)
    w = np.geomspace(eps, 1e7, 400_001)
    arc = 1e7 * np.exp(-1j * theta)  # from +j 1e7 back down to -j 1e7
    path = np.concatenate([-1j * w[::-1], eps * np.exp(1j * theta), 1j * w, arc])
    d = 1 + L(path)
    inc = np.angle(d[1:] / d[:-1])
    assert np.max(np.abs(inc)) < 0.5  # the grid resolves the phase
    # up the imaginary axis, back down the right arc: clockwise around the right half
    # plane, so the clockwise encirclements are minus the winding computed here
    winding_ccw = np.sum(inc) / (2 * np.pi)
    assert abs(winding_ccw - round(winding_ccw)) < 1e-6
    return open_loop_rhp_poles - round(winding_ccw)


@pytest.mark.parametrize("gain", [1.0, 2.0, 4.0, 8.0])
def test_fractional_delayed_fopid_loop_against_a_nyquist_count(gain):
    C = fotf.fotf("3 + 0.1*s^-0.1 + s^0.8") * gain
    G = fotf.fotf("exp(-0.2*s)/(s^1.5+1)")
    L = C * G
    # open-loop poles: s^1.5 = -1 (arg 2 pi/3, left half plane) and the origin (indented)
    assert fotf.FOTF(L.num, L.num_orders, L.den, L.den_orders).is_stable() is False
    open_rhp = int(np.sum(fotf.fotf("1/(s^1.5+1)").poles().real > 0))
    assert open_rhp == 0
    Z = _nyquist_zeros(L, open_rhp)
    res = fotf.feedback(L).stability()
    assert res.rhp_zeros == Z
    assert res.stable is (Z == 0)


def test_fractional_delayed_step_response_against_mpmath():
    C = fotf.fotf("3 + 0.1*s^-0.1 + s^0.8")
    T = fotf.feedback(C * fotf.fotf("exp(-0.2*s)/(s^1.5+1)"))
    t = np.array([0.1, 0.2, 0.35, 0.5, 1.0, 2.0, 5.0, 20.0])
    y = T.step_response(t).outputs
    mpmath.mp.dps = 30

    def F(s):
        L = (3 + 0.1 * s ** (-0.1) + s**0.8) * mpmath.exp(-0.2 * s) / (s**1.5 + 1)
        return L / (1 + L) / s

    ref = np.array([0.0, 0.0] + [float(mpmath.invertlaplace(F, tt, method="dehoog"))
                                 for tt in t[2:]])
    assert np.allclose(y, ref, rtol=0, atol=1e-9)


def test_neutral_loop_is_undecided_and_refused():
    T = fotf.feedback(fotf.fotf("0.5*exp(-s)"))  # biproper loop with delay
    res = T.stability()
    assert res.stable is None and "neutral" in res.reason
    with pytest.raises(ValueError, match="undecided"):
        T.is_stable()
    with pytest.raises(ValueError, match="neutral"):
        T.step_response([0.0, 1.0])


def test_poles_refused_and_zeros_exact():
    T = fotf.feedback(fotf.fotf("(s+2)*exp(-s)/(s^1.5+1)"))
    with pytest.raises(ValueError, match="infinitely many poles"):
        T.poles()
    assert np.allclose(T.zeros(), [-2.0])


def test_margins_of_a_delayed_open_loop():
    """The exact margins of K e^{-s}/s: phase crossover at pi/2, gain margin pi/(2K)."""
    gm, pm, _, wpc, wgc, _ = fotf.stability_margins(fotf.fotf("exp(-s)/s"))
    assert wpc == pytest.approx(math.pi / 2, rel=1e-9)
    assert gm == pytest.approx(math.pi / 2, rel=1e-9)
    assert wgc == pytest.approx(1.0, rel=1e-9)
    assert pm == pytest.approx(90 - 180 / math.pi, rel=1e-9)


def test_bad_arguments():
    with pytest.raises(ValueError, match="sign must be -1 or 1"):
        fotf.FeedbackSystem(fotf.fotf("exp(-s)/s"), 1, sign=0)
    with pytest.raises(TypeError, match="G must be"):
        fotf.FeedbackSystem(object())
    with pytest.raises(fotf.FOTFParseError):  # a string is parsed (fotf.as_fotf)
        fotf.FeedbackSystem("not a system")
    T = fotf.feedback(fotf.fotf("exp(-s)/s"))
    with pytest.raises(ValueError, match="shape of timepts"):
        T.forced_response([0.0, 1.0], [1.0, 2.0, 3.0])


def test_fotf_stability_dispatches_to_the_loop():
    T = fotf.feedback(fotf.fotf("2*exp(-s)/s"))
    res = fotf.stability(T)
    assert res.stable is False and res.rhp_zeros == 2 and res.method == "argument principle"


def test_fotf_time_response_functions_take_the_loop():
    T = _fopdt_loop()
    t = np.linspace(0.0, 5.0, 11)
    assert np.array_equal(fotf.step_response(T, t).outputs, T.step_response(t).outputs)
    # the impulse response jumps at t = 1 (the jump at the dead time 0.5, fed back):
    # a Fourier-type inversion cannot be accurate there, and says so
    with pytest.raises(ValueError, match=r"does not reach its tolerance .* t = 0.5 after"):
        T.impulse_response(t)
    ti = np.array([0.3, 0.7, 1.3, 1.7, 2.2, 3.3])
    h = fotf.impulse_response(T, ti).outputs
    assert np.array_equal(h, T.impulse_response(ti).outputs)
    # the impulse response is the derivative of the step response (away from the jumps)
    d = 1e-4
    slope = (T.step_response(ti + d).outputs - T.step_response(ti - d).outputs) / (2 * d)
    assert np.allclose(h, slope, rtol=0, atol=1e-6)
    u = np.cos(t)
    assert np.array_equal(fotf.forced_response(T, t, u).outputs,
                          T.forced_response(t, u).outputs)
    with pytest.raises(ValueError, match="method must be 'auto' or 'laplace', got 'flmm'"):
        fotf.step_response(T, t, method="flmm")
