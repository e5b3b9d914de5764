"""Time responses against closed forms, mpmath inverse Laplace and python-control."""

import math

import control
import mpmath as mp
import numpy as np
import pytest
import scipy.linalg as sl
from scipy.special import erfc, erfcx

import fotf
from fotf import FOTF, forced_response, impulse_response, step_response
from fotf.timeresp import _series_reciprocal

HALF = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])  # 1 / (s^0.5 + 1)
THREE = FOTF([1.0], [0.0], [0.8, 0.5, 1.0], [2.2, 0.9, 0.0])  # 1 / (0.8 s^2.2 + 0.5 s^0.9 + 1)


def half_step(t):
    return 1.0 - erfcx(np.sqrt(t))


def talbot(F, times, dps=50):
    """Reference values by mpmath's Talbot inversion at `dps` digits."""
    with mp.workdps(dps):
        return np.array([float(mp.invertlaplace(F, mp.mpf(x), method="talbot")) for x in times])


def grid(T, h):
    return h * np.arange(int(round(T / h)) + 1)


def test_flmm_step_half_order_system_to_1e_8():
    t = grid(60.0, 1e-3)
    r = step_response(HALF, t, method="flmm")
    assert isinstance(r, control.TimeResponseData)
    assert np.max(np.abs(r.outputs - half_step(t))) < 1e-8
    assert np.array_equal(r.time, t)


def test_flmm_step_three_term_system_to_1e_7():
    # reference: mpmath Talbot inversion of G(s)/s at 50 digits (independent of us)
    t = grid(60.0, 1e-3)
    r = step_response(THREE, t, method="flmm")
    pts = [0.3, 1.0, 2.5, 7.0, 15.0, 33.0, 60.0]

    def F(s):
        a, b = mp.mpf("2.2"), mp.mpf("0.9")
        return 1 / (s * (mp.mpf("0.8") * s**a + mp.mpf("0.5") * s**b + 1))

    ref = talbot(F, pts)
    idx = np.round(np.array(pts) / 1e-3).astype(int)
    assert np.max(np.abs(r.outputs[idx] - ref)) < 1e-7


@pytest.mark.parametrize("method,order,p", [("gl", None, 1), ("flmm", 2, 2), ("flmm", 3, 3)])
def test_convergence_order(method, order, p):
    errs = []
    for h in (4e-3, 2e-3):
        t = grid(20.0, h)
        y = step_response(HALF, t, method=method, order=order).outputs
        sel = t >= 1.0
        errs.append(np.max(np.abs(y - half_step(t))[sel]))
    assert 0.85 * 2**p < errs[0] / errs[1] < 1.2 * 2**p


def test_impulse_response_half_order():
    t = grid(10.0, 1e-3)
    y = impulse_response(HALF, t, method="flmm").outputs
    exact = 1.0 / np.sqrt(np.pi * t[1:]) - erfcx(np.sqrt(t[1:]))
    assert y[0] == np.inf  # the exact value: t^-0.5 singularity
    assert np.max(np.abs(y[1:] - exact)) < 1e-9


def test_forced_response_against_inverse_laplace():
    t = grid(10.0, 1e-3)
    u = np.cos(2 * t) + 0.5
    y = forced_response(HALF, t, u, method="flmm").outputs  # the smooth-input solver
    def F(s):
        return (s / (s**2 + 4) + 0.5 / s) / (mp.sqrt(s) + 1)

    pts = [0.2, 1.0, 4.0, 10.0]
    ref = talbot(F, pts, dps=30)
    idx = np.round(np.array(pts) / 1e-3).astype(int)
    assert np.max(np.abs(y[idx] - ref)) < 1e-8


def test_integer_order_systems_match_python_control():
    t = grid(10.0, 1e-3)
    G = FOTF([2.0, 1.0], [1.0, 0.0], [1.0, 0.6, 2.0], [2.0, 1.0, 0.0])
    H = control.tf([2.0, 1.0], [1.0, 0.6, 2.0])
    ys = step_response(G, t, method="flmm").outputs
    yi = impulse_response(G, t, method="flmm").outputs
    u = np.sin(t) ** 2
    yf = forced_response(G, t, u, method="flmm").outputs
    assert np.max(np.abs(ys - control.step_response(H, t).outputs)) < 1e-8
    assert np.max(np.abs(yi - control.impulse_response(H, t).outputs)) < 1e-8
    assert np.max(np.abs(yf - control.forced_response(H, t, u).outputs)) < 1e-6


def test_gl_step_response_is_first_order_quadrature():
    # GL for the integrator 1/s with a step, at rest up to t_0 (FOMCON's lsim): the
    # rectangle rule over [0, t_n] is exact, y_n = n h (was (n + 1) h, one step early)
    t = grid(1.0, 0.01)
    y = step_response(FOTF([1.0], [0.0], [1.0], [1.0]), t, method="gl").outputs
    assert np.allclose(y, t, atol=1e-13)


@pytest.mark.parametrize("alpha", [0.5, 0.8, 1.5])
def test_gl_step_response_against_mittag_leffler(alpha):
    # step response of 1/(s^a + 1): y(t) = t^a E_{a,a+1}(-t^a); GL starts at y(0) = 0
    # (was 1/(1 + h^-a)) and converges at first order everywhere, t = h included
    G = FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    errs = []
    for h in (1e-2, 5e-3):
        t = grid(5.0, h)
        y = step_response(G, t, method="gl").outputs
        assert y[0] == 0.0
        exact = t**alpha * fotf.mittag_leffler(-(t**alpha), alpha, alpha + 1)
        errs.append(np.max(np.abs(y - exact)[t >= 0.5]))
        assert abs(y[1] - exact[1]) < h**alpha  # the first step is O(h^a), not early
    assert errs[0] < 5e-3 and 1.9 < errs[0] / errs[1] < 2.1


def test_improper_system_step():
    # step response of s^0.5 is t^-0.5 / Gamma(0.5)
    t = grid(2.0, 1e-3)
    y = step_response(FOTF([1.0], [0.5], [1.0], [0.0]), t, method="flmm").outputs
    assert np.max(np.abs(y[1:] - 1 / np.sqrt(np.pi * t[1:]))) < 1e-12


def test_delay_multiple_of_step_is_exact_shift():
    Gd = FOTF(HALF.num, HALF.num_orders, HALF.den, HALF.den_orders, delay=0.5)
    t = grid(5.0, 1e-3)
    exact = np.where(t >= 0.5, half_step(np.maximum(t - 0.5, 0.0)), 0.0)
    r = step_response(Gd, t, method="flmm")
    assert np.max(np.abs(r.outputs - exact)) < 1e-9
    # the input is the unit step at t = 0 (regression: it was shown delayed by G's delay)
    assert np.array_equal(r.inputs, np.ones_like(t))
    yf = forced_response(Gd, t, np.ones_like(t), method="flmm").outputs
    assert np.max(np.abs(yf - exact)) < 1e-9


def test_delay_not_multiple_of_step():
    Gd = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0], delay=0.0105)  # e^{-0.0105 s}/(s+1)
    t = grid(5.0, 1e-2)
    with pytest.raises(ValueError, match="not a multiple of the step"):
        step_response(Gd, t, method="flmm")
    # forced: the input is interpolated linearly, so a smooth input stays accurate
    u = np.sin(t)
    y = forced_response(Gd, t, u, method="flmm").outputs
    td = np.maximum(t - 0.0105, 0.0)
    exact = np.where(t >= 0.0105, (np.sin(td) - np.cos(td) + np.exp(-td)) / 2, 0.0)
    assert np.max(np.abs(y - exact)) < 1e-4


def test_approx_method_runs_python_control_on_oustaloup():
    t = grid(10.0, 1e-2)
    y = step_response(HALF, t, method="approx",
                      approx_options={"band": (1e-4, 1e4), "order": 8}).outputs
    sel = t >= 1.0
    assert np.max(np.abs(y[sel] - half_step(t[sel]))) < 1e-2


def test_series_reciprocal_equals_triangular_solve():
    rng = np.random.default_rng(3)
    c = rng.standard_normal(700) / np.arange(1, 701) ** 1.5
    c[0] = 1.3
    g = _series_reciprocal(c, 700)
    T = sl.toeplitz(c, np.zeros(700))
    ref = sl.solve_triangular(T, np.eye(700)[:, 0], lower=True)
    assert np.max(np.abs(g - ref)) < 1e-13


def test_zero_system():
    t = grid(1.0, 0.1)
    assert np.array_equal(step_response(FOTF([0.0], [0.0], [1.0], [0.0]), t,
                                        method="flmm").outputs, np.zeros(t.size))


def test_bad_input():
    t = grid(1.0, 0.1)
    with pytest.raises(ValueError, match="uniform"):
        step_response(HALF, np.array([0.0, 0.1, 0.3, 0.4]), method="flmm")
    with pytest.raises(ValueError, match="timepts must be >= 0"):
        step_response(HALF, np.array([-0.1, 0.0, 0.1]), method="flmm")
    with pytest.raises(ValueError, match="starting at 0"):
        step_response(HALF, np.array([0.1, 0.2, 0.3]), method="gl")
    with pytest.raises(ValueError, match="strictly increasing"):
        step_response(HALF, np.array([0.0, 0.2, 0.1]), method="flmm")
    with pytest.raises(ValueError, match="method must be one of"):
        step_response(HALF, t, method="euler")
    with pytest.raises(ValueError, match="order must be 2 or 3"):
        step_response(HALF, t, method="flmm", order=5)
    with pytest.raises(ValueError, match="U must be finite"):
        forced_response(HALF, t, np.full(t.size, np.nan))
    with pytest.raises(ValueError, match="U must have the shape"):
        forced_response(HALF, t, np.ones(3))
    with pytest.raises(ValueError, match="Dirac"):
        impulse_response(FOTF([1.0, 1.0], [0.5, 0.0], [1.0, 1.0], [0.5, 0.0]), t, method="flmm")
    with pytest.raises(ValueError, match="laplace"):
        forced_response(HALF, t, np.ones(t.size), method="laplace")
    with pytest.raises(ValueError, match="order applies"):
        step_response(HALF, t, method="laplace", order=2)
    with pytest.raises(ValueError, match="approx_options"):
        step_response(HALF, t, method="flmm", approx_options={"order": 3})
    with pytest.raises(ValueError, match="method 'lti' needs a proper rational G"):
        step_response(HALF, t, method="lti")
    with pytest.raises(ValueError, match="proper rational approximation"):
        step_response(FOTF([1.0], [1.0], [1.0, 1.0], [0.5, 0.0]), t, method="approx")
    with pytest.raises(TypeError, match="G must be"):
        step_response([1.0], t)
    # issue 19: a string is a system here as in every fotf function (fotf.as_fotf)
    first_order = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0])
    np.testing.assert_array_equal(
        step_response("1/(s+1)", t).outputs, step_response(first_order, t).outputs
    )


def test_exported_from_package():
    assert fotf.step_response is step_response


def test_gl_equals_the_classical_direct_gl_recursion():
    # differential-form GL of Xue's fotf toolbox, solved step by step in O(N^2):
    # (0.8 D^2.2 + 0.5 D^0.9 + 1) y = 1 on the grid; the FFT/Newton solver must agree
    from fotf.weights import gl_weights

    h, n = 1e-2, 800
    terms = [(0.8, 2.2), (0.5, 0.9), (1.0, 0.0)]
    w = sum(a * gl_weights(o, n) * h**-o for a, o in terms)
    y = np.zeros(n)
    for k in range(n):
        # at rest up to t_0 (FOMCON's lsim): y_0 = 0, the recursion from k = 1 on
        y[k] = (1.0 - w[1 : k + 1] @ y[k - 1 :: -1][:k]) / w[0] if k else 0.0
    r = step_response(THREE, h * np.arange(n), method="gl")
    # round-off only (the method error is ~1e-2): the recursion itself loses digits
    assert np.max(np.abs(r.outputs - y)) < 1e-9


def test_unstable_system_keeps_relative_accuracy():
    # 1/(s^0.5 - 1): step response e^t erfc(-sqrt t) - 1 grows like 2 e^t; without the
    # exponential weighting the FFT round-off of the late values swamps the early ones
    G = FOTF([1.0], [0.0], [1.0, -1.0], [0.5, 0.0])
    t = grid(30.0, 1e-3)
    y = step_response(G, t, method="flmm").outputs
    exact = np.exp(t) * erfc(-np.sqrt(t)) - 1.0
    assert np.max(np.abs(y[1:] - exact[1:]) / np.abs(exact[1:])) < 1e-7


def test_fast_growing_start_expansion_is_truncated_with_a_warning():
    # s + 5 s^0.99: the expansion at s = inf has ~300 terms with coefficients ~5^k;
    # subtracting all of them on [0, 20] would cancel every digit
    G = FOTF([1.0], [0.0], [1.0, 5.0, 1.0], [1.0, 0.99, 0.0])
    t = grid(20.0, 1e-3)
    with pytest.warns(UserWarning, match="start expansion"):
        y = step_response(G, t, method="flmm").outputs

    def F(s):
        return 1 / (s * (s + 5 * s ** mp.mpf("0.99") + 1))

    pts = [0.5, 5.0, 20.0]
    ref = talbot(F, pts, dps=30)
    idx = np.round(np.array(pts) / 1e-3).astype(int)
    assert np.max(np.abs(y[idx] - ref)) < 2e-4


def test_laplace_method_any_timepts_and_delay():
    # the other inversion path: non-uniform times and a delay that is not a grid
    # multiple; compared with the closed form
    t = np.sort(np.concatenate([[0.0], np.random.default_rng(4).uniform(0, 20, 200)]))
    Gd = FOTF(HALF.num, HALF.num_orders, HALF.den, HALF.den_orders, delay=0.3333)
    exact = np.where(t >= 0.3333, half_step(np.maximum(t - 0.3333, 0.0)), 0.0)
    r = step_response(Gd, t)  # auto: not a uniform grid -> laplace
    assert r.title.endswith("(laplace)")
    assert np.max(np.abs(r.outputs - exact)) < 1e-10


@pytest.mark.parametrize("n", [3, 11, 60001])
def test_auto_is_exact_on_any_uniform_grid(n):
    # regression: auto used flmm on every uniform grid, so a coarse grid such as
    # linspace(0, 60, 3) gave errors of 2.8 (python-control's step_response is exact
    # on any grid; so must ours be where the inversion applies)
    t = np.linspace(0.0, 60.0, n)
    r = step_response(HALF, t)
    assert r.title.endswith("(laplace)")
    assert np.max(np.abs(r.outputs - half_step(t))) < 1e-12
    ri = impulse_response(HALF, t)
    exact = 1.0 / np.sqrt(np.pi * t[1:]) - erfcx(np.sqrt(t[1:]))
    assert np.max(np.abs(ri.outputs[1:] - exact)) < 1e-12


def test_auto_falls_back_to_flmm_where_inversion_does_not_apply():
    t = grid(5.0, 1e-3)
    # incommensurate orders (no pseudo-polynomial of bounded degree): flmm
    G = FOTF([1.0], [0.0], [1.0, 0.5, 1.0], [np.sqrt(2.0), 0.5, 0.0])
    r = step_response(G, t)
    assert r.title.endswith("(flmm)")

    def F(s):
        return 1 / (s * (s ** mp.sqrt(2) + mp.mpf("0.5") * mp.sqrt(s) + 1))

    pts = [0.5, 2.0, 5.0]
    idx = np.round(np.array(pts) / 1e-3).astype(int)
    assert np.max(np.abs(r.outputs[idx] - talbot(F, pts, dps=30))) < 1e-8
    # improper system: the step response s^0.5 -> t^-0.5 / Gamma(0.5) on the grid
    r = step_response(FOTF([1.0], [0.5], [1.0], [0.0]), t)
    assert r.title.endswith("(flmm)")
    assert np.max(np.abs(r.outputs[1:] - 1 / np.sqrt(np.pi * t[1:]))) < 1e-12


def test_forced_response_on_tiny_grids():
    # regression: order 3 read u[2] and raised IndexError on a 2-point grid, and on a
    # delayed system that leaves fewer than 3 samples after the delay
    y = forced_response(HALF, [0.0, 0.05, 0.1], [1.0, 1.0, 1.0]).outputs
    y2 = forced_response(HALF, [0.0, 0.1], [1.0, 1.0]).outputs
    assert abs(y[-1] - half_step(0.1)) < 1e-5  # a single step of 0.05 / 0.1
    assert abs(y2[-1] - half_step(0.1)) < 1e-5
    Gd = FOTF(HALF.num, HALF.num_orders, HALF.den, HALF.den_orders, delay=0.2)
    yd = forced_response(Gd, [0.0, 0.1, 0.2, 0.3], np.ones(4)).outputs
    assert np.array_equal(yd[:3], np.zeros(3))
    assert abs(yd[3] - half_step(0.1)) < 1e-5


@pytest.mark.parametrize("kind", ["step", "impulse"])
def test_approx_on_timepts_not_from_zero_and_non_uniform(kind):
    # regression: padding t = 0 in front of a uniform grid from t0 > 0 made it
    # non-uniform and python-control refused it. Reference: python-control's
    # simulation of the same rational approximation on a grid from 0
    opts = {"band": (1e-2, 1e2), "order": 3}
    H = fotf.approximate(HALF, method="oustaloup", band=(1e-2, 1e2), order=3)
    t = grid(10.0, 1e-2)
    fun = {"step": control.step_response, "impulse": control.impulse_response}[kind]
    ours = {"step": step_response, "impulse": impulse_response}[kind]
    with pytest.warns(UserWarning) if kind == "impulse" else _nothing():
        ref = fun(H, t).outputs
    idx = np.sort(np.random.default_rng(7).choice(t.size, 60, replace=False))
    for sel in (slice(250, None), idx):
        y = ours(HALF, t[sel], method="approx", approx_options=opts).outputs
        assert np.max(np.abs(y - ref[sel])) < 1e-12 * max(1.0, np.max(np.abs(ref)))


def _nothing():
    import contextlib

    return contextlib.nullcontext()


def test_flmm_agrees_with_inverse_laplace_on_the_whole_grid():
    # two independent algorithms (quadrature on the grid, contour integral)
    t = grid(60.0, 1e-3)
    a = step_response(THREE, t, method="flmm").outputs
    b = step_response(THREE, t, method="laplace").outputs
    assert np.max(np.abs(a - b)) < 1e-7


@pytest.mark.parametrize("method", ["flmm", "laplace"])
def test_poles_at_the_origin(method):
    # 1/s^1.5: step t^1.5 / Gamma(2.5) exactly (the start expansion terminates);
    # 1/(s (s^0.5 + 1)): a ramp-like response, against mpmath's Talbot inversion
    t = grid(20.0, 1e-3)
    y = step_response(FOTF([1.0], [0.0], [1.0], [1.5]), t, method=method).outputs
    assert np.max(np.abs(y - t**1.5 / math.gamma(2.5))) < 1e-12 * t[-1] ** 1.5
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 1.0])
    y = step_response(G, t, method=method).outputs
    pts = [0.5, 3.0, 20.0]
    ref = talbot(lambda s: 1 / (s * s * (mp.sqrt(s) + 1)), pts, dps=40)
    idx = np.round(np.array(pts) / 1e-3).astype(int)
    assert np.max(np.abs(y[idx] - ref) / np.maximum(1.0, np.abs(ref))) < 1e-10


@pytest.mark.parametrize("method", ["flmm", "gl", "approx"])
def test_forced_response_from_a_later_start_time(method):
    # regression: grid methods refused timepts starting after 0. As in
    # control.forced_response the system is at rest at timepts[0]; by time
    # invariance the result equals the response on the grid shifted to 0
    t0 = grid(5.0, 1e-2)
    u = np.cos(t0)
    ref = forced_response(HALF, t0, u, method=method).outputs
    r = forced_response(HALF, t0 + 2.5, u, method=method)
    assert np.array_equal(r.time, t0 + 2.5)
    assert np.max(np.abs(r.outputs - ref)) < 1e-12
    if method == "flmm":  # and the shifted response is the right one
        H = fotf.approximate(HALF, method="oustaloup", band=(1e-4, 1e4), order=8)
        sim = control.forced_response(H, t0 + 2.5, u).outputs
        assert np.max(np.abs(r.outputs - sim)[t0 >= 1.0]) < 2e-3


@pytest.mark.parametrize("n", [2_000_001, 10**7])
def test_grids_beyond_max_points_are_refused_up_front(n):
    # 1e7 points ran for a long time, 1e8 ended in MemoryError
    t = np.zeros(n)  # refused on its size, before any use of the values
    for call in (lambda: step_response(HALF, t), lambda: impulse_response(HALF, t),
                 lambda: forced_response(HALF, t, 1.0),
                 lambda: fotf.solve_fde(lambda tt, y: -y, 0.5, [1.0], t)):
        with pytest.raises(ValueError, match=r"timepts has \d+ points, above "
                           r"timeresp.max_points=2000000 \(fotf.config\).*GiB"):
            call()


def test_max_points_is_a_default():
    t = grid(1.0, 1e-2)
    fotf.set_defaults(timeresp__max_points=50)
    try:
        with pytest.raises(ValueError, match="timeresp.max_points=50"):
            step_response(HALF, t)
    finally:
        fotf.reset_defaults()
    assert step_response(HALF, t).outputs.size == t.size
