"""analysis.objectives: the loop objective against independent references."""

import math

import numpy as np
import pytest
from scipy.linalg import expm, solve_continuous_lyapunov

from analysis.objectives import (
    PAPER_SCENARIO,
    Scenario,
    UnstableLoopError,
    _is_stable,
    _quadpack_ise,
    axis_system,
    check_params,
    loop_response,
    objective,
)
from fotf import FOTF


def _pid_ise_lyapunov(kp, ki, kd, sc=PAPER_SCENARIO):
    """Ideal PID of eq. (9): x = (e, z), x' = A x, e jumps by +-A; exact segments."""
    A = np.array([[-kp / (1 + kd), -ki / (1 + kd)], [1.0, 0.0]])
    C = np.array([[1.0, 0.0]])
    P = solve_continuous_lyapunov(A.T, -C.T @ C)
    t1, t2 = sc.step_times

    def seg(x0, T):
        E = expm(A * T)
        return float(x0 @ (P - E.T @ P @ E) @ x0), E @ x0

    first, x = seg(np.array([sc.amplitude, 0.0]), t2 - t1)
    second, _ = seg(x - np.array([sc.amplitude, 0.0]), sc.t_final - t2)
    return first + second


@pytest.mark.parametrize("gains", [(3.0, 0.1, 1.0), (1.0, 0.5, 0.2), (8.0, 2.0, 4.0)])
def test_pid_time_method_matches_lyapunov_segments(gains):
    kp, ki, kd = gains
    ref = _pid_ise_lyapunov(kp, ki, kd)
    got = objective("pid", dict(kp=kp, ki=ki, kd=kd), method="time")
    assert got == pytest.approx(ref, rel=1e-9)


def test_paper_pid_value_of_the_reproducibility_page():
    assert loop_response("pid", None).values["ise"] == pytest.approx(2.6967, abs=5e-5)


@pytest.mark.parametrize("lam", [0.025, 0.1, 0.5, 1.0])
@pytest.mark.parametrize("mu", [0.04, 0.8, 1.0])
def test_parseval_and_exact_horizon_agree_over_the_unit_square(lam, mu):
    p = {"lam": lam, "mu": mu}
    parseval = objective("fopid", p, method="parseval")
    horizon = objective("fopid", p, method="time")
    # Parseval is the energy on [0, inf): more than the 60 s horizon by the tail only
    assert parseval >= horizon - 1e-9
    assert parseval == pytest.approx(horizon, rel=1e-3)


@pytest.mark.parametrize(
    ("kind", "params", "variant"),
    [("fopid", None, "exact"), ("fopid", {"lam": 0.37, "mu": 0.53}, "exact"),
     ("fopid", None, "oustaloup"), ("fopid", None, "simulink"), ("pid", None, "simulink"),
     ("pid", None, "simulink-filtered"), ("fopid", None, "simulink-filtered"),
     ("pid", {"kp": 0.5, "ki": 0.1, "kd": 5.0}, "exact")],
)
def test_vectorised_parseval_matches_quadpack(kind, params, variant):
    sysm = axis_system(kind, params, variant)
    ref = _quadpack_ise(sysm, PAPER_SCENARIO)
    got = objective(kind, params, variant=variant, method="parseval")
    assert got == pytest.approx(ref, rel=5e-5)


def test_paper_fopid_parseval_value():
    # docs/reproducibility.rst: 8/pi int |G|^2 = 0.6910 (no overlap); with it: 0.69100
    assert objective("fopid", None) == pytest.approx(0.69100, abs=5e-6)


def test_other_indices_on_a_closed_form():
    # kd = ki = 0, PID exact: e = A exp(-kp t) after each step (second step: e(40) ~ 0)
    kp = 2.0
    sc = Scenario(amplitude=1.0, step_times=(5.0, 25.0), t_final=45.0)
    vals = loop_response("pid", {"kp": kp, "ki": 0.0, "kd": 0.0}, scenario=sc).values
    # e = exp(-kp (t - 5)) on [5, 25), then exp(-kp(t-5)) - exp(-kp(t-25)) ~ -exp(-kp(t-25))
    assert vals["ise"] == pytest.approx(2 * 1 / (2 * kp), rel=1e-9)
    assert vals["iae"] == pytest.approx(2 / kp, rel=1e-9)
    itae = (5 / kp + 1 / kp**2) + (25 / kp + 1 / kp**2)
    assert vals["itae"] == pytest.approx(itae, rel=1e-9)
    itse = (5 / (2 * kp) + 1 / (4 * kp**2)) + (25 / (2 * kp) + 1 / (4 * kp**2))
    assert vals["itse"] == pytest.approx(itse, rel=1e-9)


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
    # s^2 + ki: zeros on the imaginary axis
    assert not _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [2.0, 0.0]))
    # s^2.3 + 1 (order > 2 allowed in the test): zeros at arg pi/2.3 < pi/2
    assert not _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [2.3, 0.0]))
    assert _is_stable(FOTF([1.0], [0.0], [1.0, 1.0], [1.9, 0.0]))


def test_unstable_loop_is_refused():
    with pytest.raises(UnstableLoopError, match="not asymptotically stable"):
        objective("fopid", {"kp": 0.0, "kd": 0.0, "ki": 1.0, "lam": 1.0})


def test_bad_input():
    with pytest.raises(ValueError, match="objective must be one of"):
        objective("pid", None, objective="ise2")
    with pytest.raises(ValueError, match="evaluate must be one of"):
        objective("pid", None, evaluate="sim")
    with pytest.raises(ValueError, match="exist only in discrete time"):
        objective("pid", None, variant="simulink-held")
    with pytest.raises(ValueError, match="ISE only"):
        objective("pid", None, objective="iae", method="parseval")
    with pytest.raises(ValueError, match=r"params\['kp'\] must be a finite gain >= 0"):
        check_params("pid", {"kp": -1})
    with pytest.raises(ValueError, match=r"params\['mu'\] must be in \[0, 1\]"):
        check_params("fopid", {"mu": 1.5})
    with pytest.raises(TypeError, match="must be a real number"):
        check_params("pid", {"kp": "3"})
    with pytest.raises(ValueError, match="kind must be one of"):
        check_params("pi", None)
    with pytest.raises(ValueError, match="t_final must be >="):
        Scenario(t_final=10.0)


def test_simulation_agrees_with_the_loop():
    """Exact variant starting on the trajectory: three identical axes, equal to the loop."""
    sc = Scenario(amplitude=2.0, step_times=(1.0, 4.0), t_final=7.0)
    sim = objective("fopid", None, evaluate="simulation", variant="exact", scenario=sc)
    loop = objective("fopid", None, method="time", scenario=sc)
    assert sim.shape == (3,)
    assert np.allclose(sim, loop, rtol=2e-3)
    sim_pid = objective("pid", None, evaluate="simulation", variant="exact", scenario=sc)
    assert np.allclose(sim_pid, objective("pid", None, method="time", scenario=sc), rtol=1e-4)
    assert math.isfinite(float(sim_pid[0]))


def test_filtered_pid_simulation_agrees_with_its_loop():
    """simulink-filtered PID: ode3 at dt = 0.01 against the continuous loop, 1%."""
    sim = objective("pid", None, evaluate="simulation", variant="simulink-filtered")
    loop = objective("pid", None, variant="simulink-filtered", method="time")
    assert np.allclose(sim, loop, rtol=1e-2)
