"""analysis.objectives: the loop objective against independent references.

References written here, independent of the module's routes (adaptive Gauss–Kronrod
on the exact response from modes, matrix exponentials or the Laplace inversion):

* rational loops: the closed form of the integrals of sums of exponentials, from the
  poles and residues computed by mpmath at 40 digits;
* an ODE solution (``scipy.integrate.solve_ivp``) of the PID loop with the integrals
  as extra states;
* fractional loops: the impulse response as the Fourier cosine integral
  ``g(t) = 2/pi int_0^inf Re G(jw) cos(w t) dw`` by QUADPACK's QAWF, and a fixed
  fine composite Gauss–Legendre rule on it (for the infinite horizon, over a horizon
  long enough for the remaining energy to be negligible).
"""

import math
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from analysis.objectives import (
    PAPER_SCENARIO,
    Scenario,
    UnstableLoopError,
    _impulse,
    _is_stable,
    axis_system,
    check_params,
    loop_response,
    objective,
)
from analysis.tuning import DEFAULT_BOUNDS
from fotf import FOTF


# ------------------------------------------------------------------ references
def _rational_reference(G: FOTF, sc=PAPER_SCENARIO, T=None, index="ise"):
    """ISE or ITSE over [0, T] (T = inf allowed) of the pulse error of a rational G,
    in closed form: e = A sum_k r_k (exp(p_k (t - t1)) - ...), integrated exactly."""
    mp.mp.dps = 40
    T = sc.t_final if T is None else T
    shift = int(min(G.num_orders.min(), G.den_orders.min()))
    deg = int(G.den_orders.max()) - shift
    den = [mp.mpf(0)] * (deg + 1)
    for c, o in zip(G.den, G.den_orders, strict=True):
        den[deg - (int(o) - shift)] += mp.mpf(float(c))
    nd = int(G.num_orders.max()) - shift
    num = [mp.mpf(0)] * (nd + 1)
    for c, o in zip(G.num, G.num_orders, strict=True):
        num[nd - (int(o) - shift)] += mp.mpf(float(c))
    while den[-1] == 0 and num[-1] == 0:  # a common factor s (ki = 0)
        den, num = den[:-1], num[:-1]
    poles = mp.polyroots(den, maxsteps=200, extraprec=60)
    if min((abs(p - q) for i, p in enumerate(poles) for q in poles[i + 1:]),
           default=1) < 1e-12:
        # a repeated pole (kp^2 = 4 ki (1 + kd)): split it by 1e-25 relative; at 40
        # digits the residues' cancellation leaves ~1e-14
        den[-1] *= 1 + mp.mpf("1e-25")
        poles = mp.polyroots(den, maxsteps=200, extraprec=60)
    dden = [c * (len(den) - 1 - i) for i, c in enumerate(den[:-1])]
    res = [mp.polyval(num, p) / mp.polyval(dden, p) for p in poles]
    t1, t2 = (mp.mpf(v) for v in sc.step_times)
    A = mp.mpf(sc.amplitude)
    # segment 1: e = A sum r_k e^{p_k tau}, tau in [0, t2 - t1]; segment 2, tau in
    # [0, T - t2]: e = A sum r_k (e^{p_k gap} - 1) e^{p_k tau}
    segs = [(t1, min(t2, mp.mpf(T)) - t1, [A * r for r in res])]
    if T > t2:
        jump = [A * r * (mp.exp(p * (t2 - t1)) - 1) for r, p in zip(res, poles, strict=True)]
        segs.append((t2, mp.mpf(T) - t2 if T != math.inf else mp.inf, jump))
    total = mp.mpf(0)
    for start, L, amp in segs:
        for a, p in zip(amp, poles, strict=True):
            for b, q in zip(amp, poles, strict=True):
                z = p + q
                if L == mp.inf:
                    i0, i1 = -1 / z, 1 / z**2
                else:
                    i0 = mp.expm1(z * L) / z
                    i1 = (mp.exp(z * L) * (z * L - 1) + 1) / z**2
                total += a * b * (i0 if index == "ise" else start * i0 + i1)
    return float(mp.re(total))


def _pid_ode(kp, ki, kd, sc=PAPER_SCENARIO, T=None):
    """The ideal PID loop of eq. (9) as an ODE, the four integrals as extra states."""
    T = sc.t_final if T is None else T
    t1, t2 = sc.step_times

    def f(t, x):
        e, z = x[0], x[1]
        return [-(kp * e + ki * z) / (1 + kd), e, e * e, abs(e), t * abs(e), t * e * e]

    kw = dict(method="DOP853", rtol=1e-12, atol=1e-14)
    x = np.array([sc.amplitude, 0.0, 0, 0, 0, 0])
    x = integrate.solve_ivp(f, (t1, t2), x, **kw).y[:, -1]
    x[0] -= sc.amplitude
    x = integrate.solve_ivp(f, (t2, T), x, **kw).y[:, -1]
    return dict(zip(("ise", "iae", "itae", "itse"), x[2:], strict=True))


def _cosine_impulse(G: FOTF, t: float) -> float:
    """g(t) = 2/pi int_0^inf Re G(jw) cos(w t) dw (QUADPACK QAWF)."""
    num = [(c * np.exp(0.5j * np.pi * o), o) for c, o in zip(G.num, G.num_orders, strict=True)]
    den = [(c * np.exp(0.5j * np.pi * o), o) for c, o in zip(G.den, G.den_orders, strict=True)]

    def re_g(w):
        return (sum(c * w**o for c, o in num) / sum(c * w**o for c, o in den)).real

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        v = integrate.quad(re_g, 0, np.inf, weight="cos", wvar=t, limlst=500, limit=500,
                           epsabs=1e-14)[0]
    return 2 / math.pi * v


def _fixed_rule_ise(G: FOTF, sc=PAPER_SCENARIO):
    """ISE over the horizon by a fixed composite 20-point Gauss–Legendre rule (panels
    graded geometrically to 1e-9 s after each step, then 0.2 s) on the response g."""
    x, w = np.polynomial.legendre.leggauss(20)
    t1, t2 = sc.step_times
    gap, rest = t2 - t1, sc.t_final - t2

    def rule(L):
        edges = np.unique(np.r_[0, np.geomspace(1e-9, 1, 30), np.arange(1, L, 0.2), L])
        a, b = edges[:-1], edges[1:]
        return ((b - a)[:, None] * (x + 1) / 2 + a[:, None]).ravel(), (
            (b - a)[:, None] * w / 2).ravel()

    n1, w1 = rule(gap)
    n2, w2 = rule(rest)
    need = np.unique(np.r_[n1, n2, n2 + gap])
    g = _impulse(G, need)
    e1 = sc.amplitude * np.interp(n1, need, g)
    e2 = sc.amplitude * (np.interp(n2 + gap, need, g) - np.interp(n2, need, g))
    return float(w1 @ e1**2 + w2 @ e2**2)


# ------------------------------------------------------------------ the issue's numbers
@pytest.mark.parametrize(
    ("params", "horizon60", "infinite"),
    [({"kp": 0.1, "ki": 0.5, "kd": 5.0}, 39.822, 60.030),
     ({"kp": 0.1, "ki": 2.0, "kd": 5.0}, None, 131.27),
     ({"kp": 0.1, "ki": 2.0, "kd": 2.5}, None, 228.41),
     (None, 2.69670, 2.69878)],
)
def test_pid_values_of_issue_18(params, horizon60, infinite):
    G = axis_system("pid", params).G
    got = objective("pid", params)
    ref = _rational_reference(G)
    assert got == pytest.approx(ref, rel=1e-9)
    p = check_params("pid", params)
    assert got == pytest.approx(_pid_ode(p["kp"], p["ki"], p["kd"])["ise"], rel=1e-8)
    if horizon60 is not None:
        assert got == pytest.approx(horizon60, abs=5e-4 if horizon60 > 10 else 5e-6)
    inf = objective("pid", params, horizon="infinite")
    assert inf == pytest.approx(_rational_reference(G, T=math.inf), rel=1e-9)
    assert inf == pytest.approx(infinite, abs=5e-3 if infinite > 10 else 5e-6)
    assert inf > got  # the energy after 60 s is positive


def test_fopid_value_of_issue_18():
    p = {"kp": 0.1, "ki": 2.0, "kd": 5.0, "lam": 0.99, "mu": 0.99}
    G = axis_system("fopid", p).G
    inf = objective("fopid", p, horizon="infinite")  # Parseval (frequency domain)
    # time domain over 1500 s (the energy after it is below 1e-9)
    long = _fixed_rule_ise(G, Scenario(t_final=1500.0))
    assert long == pytest.approx(_fixed_rule_ise(G, Scenario(t_final=1000.0)), rel=1e-9)
    assert inf == pytest.approx(long, rel=1e-7)
    assert inf == pytest.approx(2.1663, abs=5e-5)
    got = objective("fopid", p)
    assert got == pytest.approx(_fixed_rule_ise(G), rel=1e-9)
    for t in (0.3, 7.0, 33.0):  # the response the quadrature integrates
        assert _impulse(G, np.array([t]))[0] == pytest.approx(_cosine_impulse(G, t),
                                                               abs=1e-12)
    assert 1.43 < got < inf


def test_paper_values_of_the_reproducibility_page():
    # docs/reproducibility.rst: 2.6967 (Lyapunov closed form, 60 s), 0.6910 (FOPID)
    assert loop_response("pid", None).values["ise"] == pytest.approx(2.6967, abs=5e-5)
    fopid = objective("fopid", None)
    assert fopid == pytest.approx(0.69100, abs=5e-6)
    assert fopid == pytest.approx(_fixed_rule_ise(axis_system("fopid", None).G), rel=1e-9)


def test_coarse_grid_of_the_default_pid_box():
    """The 64 points of a 4 x 4 x 4 grid of the default box (14 were off by more than
    4e-5 with the fixed-panel Parseval rule), against the closed form."""
    axes = [np.linspace(*DEFAULT_BOUNDS[n], 4) for n in ("kp", "ki", "kd")]
    for kp in axes[0]:
        for ki in axes[1]:
            for kd in axes[2]:
                p = {"kp": kp, "ki": ki, "kd": kd}
                ref = _rational_reference(axis_system("pid", p).G)
                assert objective("pid", p) == pytest.approx(ref, rel=1e-9), p


#: ki in the default box, 0 or above 1e-6 (tiny ki: test_stable_loops_with_poles_far...)
_KI = st.one_of(st.just(0.0), st.floats(1e-6, DEFAULT_BOUNDS["ki"][1]))


@settings(max_examples=150)
@given(kp=st.floats(*DEFAULT_BOUNDS["kp"]), ki=_KI,
       kd=st.floats(*DEFAULT_BOUNDS["kd"]),
       variant=st.sampled_from(["exact", "simulink", "simulink-filtered"]))
def test_property_rational_loops_against_the_closed_form(kp, ki, kd, variant):
    p = {"kp": kp, "ki": ki, "kd": kd}
    G = axis_system("pid", p, variant).G
    for index in ("ise", "itse")[: 1 if variant == "simulink-filtered" else 2]:
        ref = _rational_reference(G, index=index)
        assert objective("pid", p, index, variant=variant) == pytest.approx(ref, rel=1e-9)


@settings(max_examples=12)
@given(kp=st.floats(*DEFAULT_BOUNDS["kp"]), ki=st.floats(*DEFAULT_BOUNDS["ki"]),
       kd=st.floats(*DEFAULT_BOUNDS["kd"]), lam=st.floats(*DEFAULT_BOUNDS["lam"]),
       mu=st.floats(*DEFAULT_BOUNDS["mu"]))
def test_property_fractional_loops_against_a_fixed_rule(kp, ki, kd, lam, mu):
    """Any orders (no commensurate order needed): the adaptive quadrature against a
    fixed fine rule, and the response it integrates against the cosine integral."""
    p = {"kp": kp, "ki": ki, "kd": kd, "lam": lam, "mu": mu}
    G = axis_system("fopid", p).G
    try:
        got = objective("fopid", p)
    except ValueError as exc:
        # a refusal, never a wrong number: the exact response needs the poles, and
        # fotf.poles could not locate them all for these orders
        assert "did not locate all of them" in str(exc)
        with pytest.raises(ValueError, match="did not locate"):
            G.poles()
        return
    assert got == pytest.approx(_fixed_rule_ise(G), rel=1e-8)
    t = 0.5 + 39 * (lam * 7919 % 1)  # a time that moves with the sample
    assert _impulse(G, np.array([t]))[0] == pytest.approx(_cosine_impulse(G, t), abs=1e-9)


def test_other_indices_against_the_ode():
    for p in ({"kp": 3.0, "ki": 0.1, "kd": 1.0}, {"kp": 0.1, "ki": 0.5, "kd": 5.0},
              {"kp": 1.0, "ki": 2.0, "kd": 0.0}):
        ref = _pid_ode(p["kp"], p["ki"], p["kd"])
        for index in ("iae", "itae", "itse"):
            assert objective("pid", p, index) == pytest.approx(ref[index], rel=1e-8), index
        r = loop_response("pid", p)
        assert r.horizon == 60.0
        assert r.values["ise"] == pytest.approx(ref["ise"], rel=1e-8)


def test_other_indices_on_a_closed_form():
    # kd = ki = 0, PID exact: e = A exp(-kp t) after each step (second step: e(40) ~ 0)
    kp = 2.0
    sc = Scenario(amplitude=1.0, step_times=(5.0, 25.0), t_final=45.0)
    vals = loop_response("pid", {"kp": kp, "ki": 0.0, "kd": 0.0}, scenario=sc).values
    assert vals["ise"] == pytest.approx(2 * 1 / (2 * kp), rel=1e-9)
    assert vals["iae"] == pytest.approx(2 / kp, rel=1e-9)
    itae = (5 / kp + 1 / kp**2) + (25 / kp + 1 / kp**2)
    assert vals["itae"] == pytest.approx(itae, rel=1e-9)
    itse = (5 / (2 * kp) + 1 / (4 * kp**2)) + (25 / (2 * kp) + 1 / (4 * kp**2))
    assert vals["itse"] == pytest.approx(itse, rel=1e-9)


# ------------------------------------------------------------------ stability
def test_stable_loops_with_poles_far_outside_any_fixed_band():
    for p in ({"ki": 1e-12}, {"kp": 1e9}):
        G = axis_system("pid", p).G
        assert objective("pid", p) == pytest.approx(_rational_reference(G), rel=1e-9)
    # kp = 1e9: e falls from A to 0 within 2/kp s after each step: ISE = 2 A^2 (1+kd)/(2 kp)
    assert objective("pid", {"kp": 1e9}) == pytest.approx(4 * 2 / 1e9, rel=1e-6)


def test_loops_that_are_not_asymptotically_stable_are_never_a_number():
    for method in ("auto", "time"):
        with pytest.raises(UnstableLoopError, match="pole at s=0"):
            objective("pid", {"kp": 0, "ki": 0, "kd": 0}, method=method)
    with pytest.raises(UnstableLoopError, match="not asymptotically stable"):
        objective("fopid", {"kp": 0.0, "kd": 0.0, "ki": 1.0, "lam": 1.0})
    with pytest.raises(UnstableLoopError):
        loop_response("pid", {"kp": 0, "ki": 0, "kd": 0})
    # ki = 0 is no pole at the origin (the FOPID loop's s^lam cancels): a number
    assert math.isfinite(objective("fopid", {"ki": 0.0}))


def test_stability_test_against_matignon():
    rng = np.random.default_rng(3)
    verdicts = set()
    for _ in range(12):
        lam, mu = rng.choice(np.arange(0.1, 1.01, 0.1), 2)
        kp, ki, kd = rng.uniform(0, 3, 3) * rng.integers(0, 2, 3)
        G = FOTF([1.0], [lam], [1.0, kd, kp, ki + 0.05], [1 + lam, mu + lam, lam, 0.0])
        mine = _is_stable(G)
        assert mine == G.stability().stable
        verdicts.add(mine)
    assert verdicts == {True, False}
    assert not _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [2.0, 0.0]))  # s^2 + 1
    assert not _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [2.3, 0.0]))
    assert _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [1.9, 0.0]))


# ------------------------------------------------------------------ horizon, budget, input
def test_horizon_is_the_scenarios_and_named():
    sc = Scenario(t_final=45.0)
    p = {"kp": 0.1, "ki": 0.5, "kd": 5.0}
    assert objective("pid", p, scenario=sc) == pytest.approx(
        _rational_reference(axis_system("pid", p).G, sc), rel=1e-9)
    assert loop_response("pid", p, scenario=sc).horizon == 45.0
    with pytest.raises(ValueError, match="ISE only"):
        objective("pid", None, "iae", horizon="infinite")
    with pytest.raises(ValueError, match="horizon must be one of"):
        objective("pid", None, horizon="60")
    with pytest.raises(ValueError, match="needs horizon='infinite'"):
        objective("fopid", None, method="parseval")


def test_a_horizon_beyond_the_budget_is_refused_before_the_work():
    with pytest.raises(ValueError, match=r"objective\.max_panels=20000"):
        objective("pid", None, "iae", scenario=Scenario(t_final=1e9))


def test_bad_input():
    with pytest.raises(ValueError, match="objective must be one of"):
        objective("pid", None, objective="ise2")
    with pytest.raises(ValueError, match="evaluate must be one of"):
        objective("pid", None, evaluate="sim")
    with pytest.raises(ValueError, match="exist only in discrete time"):
        objective("pid", None, variant="simulink-held")
    with pytest.raises(ValueError, match=r"params\['kp'\] must be a finite gain >= 0"):
        check_params("pid", {"kp": -1})
    with pytest.raises(ValueError, match=r"params\['mu'\] must be in \[0, 2\]"):
        check_params("fopid", {"mu": 2.5})
    with pytest.raises(TypeError, match="must be a real number"):
        check_params("pid", {"kp": "3"})
    with pytest.raises(ValueError, match="kind must be one of"):
        check_params("pi", None)
    with pytest.raises(ValueError, match="t_final must be >="):
        Scenario(t_final=10.0)
    with pytest.raises(TypeError, match="scenario must be an analysis.Scenario"):
        objective("pid", None, scenario=FOTF([1.0], [0.0], [1.0], [1.0]))
    with pytest.raises(ValueError, match="rtol must be"):
        objective("pid", None, rtol=0.5)


def test_simulation_agrees_with_the_loop():
    """Exact variant starting on the trajectory: three identical axes, equal to the loop
    over the same horizon."""
    sc = Scenario(amplitude=2.0, step_times=(1.0, 4.0), t_final=7.0)
    sim = objective("fopid", None, evaluate="simulation", variant="exact", scenario=sc)
    loop = objective("fopid", None, scenario=sc)
    assert sim.shape == (3,)
    assert np.allclose(sim, loop, rtol=2e-3)
    sim_pid = objective("pid", None, evaluate="simulation", variant="exact", scenario=sc)
    assert np.allclose(sim_pid, objective("pid", None, scenario=sc), rtol=1e-4)


def test_filtered_pid_simulation_agrees_with_its_loop():
    """simulink-filtered PID: ode3 at dt = 0.01 against the continuous loop, 1%."""
    sim = objective("pid", None, evaluate="simulation", variant="simulink-filtered")
    loop = objective("pid", None, variant="simulink-filtered")
    assert np.allclose(sim, loop, rtol=1e-2)


@pytest.mark.parametrize("G", [
    FOTF([1.0], [1.0], [2.0, 3.0, 0.1], [2.0, 1.0, 0.0]),            # the paper's PID error
    FOTF([1.0, -0.5], [1.0, 0.0], [1.0, 0.3, 2.0, 0.7], [3.0, 2.0, 1.0, 0.0]),
    FOTF([2.0, 1.0], [2.0, 0.0], [1.0, 1.0, 4.0], [2.0, 1.0, 0.0]),  # biproper
])
def test_rational_realisation_is_python_controls(G):
    # the controller canonical form control.ss(control.tf(...)) builds with scipy
    import control

    from analysis.objectives import _rational_ss

    num = np.zeros(int(G.num_orders.max()) + 1)
    num[(num.size - 1 - G.num_orders).astype(int)] = G.num
    den = np.zeros(int(G.den_orders.max()) + 1)
    den[(den.size - 1 - G.den_orders).astype(int)] = G.den
    ref = control.tf2ss(control.tf(num, den), method="scipy")
    A, B, C = _rational_ss(G)
    for ours, theirs in ((A, ref.A), (B, ref.B), (C, ref.C)):
        np.testing.assert_array_equal(ours, np.asarray(theirs))
    assert _rational_ss(FOTF([1.0], [0.5], [1.0, 1.0], [1.5, 0.0])) is None
