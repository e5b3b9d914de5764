"""Fuzz suite of the uam public API: a finite, validated result or a clean refusal.

Every call goes through :func:`tests.fuzz.harness.assert_clean`: it returns finite
numbers or raises ``ValueError``/``TypeError`` (or a documented subclass:
``SingularJacobianError`` is a ``LinAlgError``, hence a ``ValueError``; a
``SimulationDivergedError`` is the simulator's documented report of a run that blew
up) naming the argument, within a time limit. Hand-picked cases first (each class of
failure found so far), then Hypothesis over the argument space.

Simulations are few and short (``t_final`` <= 0.05 s): the compiled kernel costs
10-30 s per process once (compiled before the timed calls), a step microseconds.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import uam
from tests.fuzz.harness import assert_clean
from tests.fuzz.strategies import ANY_FLOAT, ANY_SCALAR
from tests.fuzz.strategies import vectors as _vectors
from uam import ik, paper, plots
from uam.metrics import compute_metrics

MODEL = uam.UAM()


def _zero3(t):
    return np.zeros(3)


TRAJ = uam.Trajectory(_zero3, _zero3, steps=[(1.0, [1.0, 0.0, 0.0])])
T11 = np.linspace(0.0, 1.0, 11)
E11 = np.zeros((11, 3))
J_HOME = MODEL.jacobian(MODEL.qh)
SIM = (ValueError, TypeError, uam.SimulationDivergedError)


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    """Compile the simulator once (10-30 s), outside the per-call time limits."""
    uam.simulate(MODEL, paper.pid_controller("exact"), TRAJ, 0.02, 0.01)


# --- hand-picked: each class of failure found, and the refusals they sit beside -----
CASES = [
    # found by this suite (were an ambiguous-truth-value / 'int is not iterable' /
    # 'could not convert string' / AttributeError / an overflow warned about)
    ("convention-array", uam.UAM, (), dict(convention=np.zeros(7)), ("convention",)),
    ("steps-not-iterable", uam.Trajectory, (_zero3, _zero3), dict(steps=5), ("steps",)),
    ("position-returns-text", uam.Trajectory, (lambda t: "abc", _zero3), {}, ("position",)),
    ("velocity-returns-none", uam.Trajectory, (_zero3, lambda t: None), {}, ("velocity",)),
    ("impulses-text", TRAJ.impulses, ("x", 1.0), {}, ("t_start",)),
    ("impulses-nan", TRAJ.impulses, (0.0, float("nan")), {}, ("t_end",)),
    ("metrics-result-text", compute_metrics, ("x",), {}, ("result",)),
    ("metrics-t-text", compute_metrics, (), dict(t="abc", e=E11), ("t",)),
    ("metrics-t-nan", compute_metrics, (), dict(t=np.full(11, np.nan), e=E11), ("t",)),
    ("metrics-ise-overflow", compute_metrics, (), dict(t=T11, e=np.full((11, 3), 1e200)),
     ("e",)),
    ("metrics-overshoot-overflow", compute_metrics, (),
     dict(t=np.linspace(0, 1, 4), e=np.array([[0, 0, 0], [0, 0, 1.8e8], [0, 0, 0],
                                               [0, 0, 1e-300]])), ("e",)),
    ("metrics-effort-overflow", compute_metrics, (),
     dict(t=T11, e=E11, U=np.full((11, 7), 1e200)), ("U",)),
    ("fkine-overflow", MODEL.fkine, (np.full(7, 9e307),), {}, ("q",)),
    ("rate-overflow", MODEL.input_to_rate, (np.full(7, 0.7), np.full(7, 1.7e308)), {}, ("u",)),
    ("steps-amplitude-text", uam.Trajectory, (_zero3, _zero3), dict(steps=[(0.0, "")]),
     ("steps",)),
    ("steps-amplitude-complex", uam.Trajectory, (_zero3, _zero3), dict(steps=[(0.0, 1j)]),
     ("steps",)),
    ("ik-dls-damping-too-small", ik.resolve, (np.full((3, 7), 2241950.0), np.zeros(3)),
     dict(method="dls"), ("damping",)),
    ("ik-J-overflow", ik.resolve, (np.full((3, 7), 1e300), np.ones(3)), {}, ("J",)),
    ("ik-dls-J-overflow", ik.resolve, (np.full((3, 7), 1e300), np.ones(3)),
     dict(method="dls"), ("J",)),
    ("start-error-text", paper.start_configuration, (MODEL, "x"), {}, ("initial_error",)),
    ("start-model-text", paper.start_configuration, ("x", [0, 0, 0]), {}, ("model",)),
    ("run-model-text", paper.run, ("exact",), dict(t_final=0.05, model="x"), ("model",)),
    ("home-joints-int", ik.home_task, (MODEL, MODEL.qh), dict(joints=5), ("joints",)),
    ("fit-rtol-text", paper.fit_initial_errors, ("simulink",), dict(rtol="x"), ("rtol",)),
    ("fit-max-iter-text", paper.fit_initial_errors, ("simulink",), dict(max_iter="x"),
     ("max_iter",)),
    ("fit-max-iter-negative", paper.fit_initial_errors, ("simulink",), dict(max_iter=-1),
     ("max_iter",)),
    # refusals that were already clean (kept so)
    ("params-nan", uam.UAMParams, (), dict(l1=float("nan")), ("l1",)),
    ("params-negative", uam.UAMParams, (), dict(l3=-1.0), ("l3",)),
    ("params-text", uam.UAMParams, (), dict(lc="1"), ("lc",)),
    ("model-params-text", uam.UAM, ("x",), {}, ("params",)),
    ("fkine-short", MODEL.fkine, (np.zeros(6),), {}, ("q",)),
    ("jacobian-nan", MODEL.jacobian, (np.full(7, np.nan),), {}, ("q",)),
    ("pid-gain-nan", uam.PIDController, (float("nan"), 1.0, 1.0), {}, ("kp",)),
    ("pid-N-negative", uam.PIDController, (1.0, 1.0, 1.0), dict(derivative="filtered", N=-1),
     ("N",)),
    ("fopid-lam-2", uam.FOPIDController, (1.0, 1.0, 1.0, 2.0, 0.5), {}, ("lam",)),
    ("fopid-order-negative", uam.FOPIDController, (1.0, 1.0, 1.0, 0.5, 0.5),
     dict(realisation="oustaloup", order=-1), ("order",)),
    ("fopid-band-reversed", uam.FOPIDController, (1.0, 1.0, 1.0, 0.5, 0.5),
     dict(realisation="oustaloup", band=(10.0, 0.1)), ("band",)),
    ("steps-time-nan", uam.Trajectory, (_zero3, _zero3), dict(steps=[(np.nan, 1.0)]),
     ("steps",)),
    ("hd-nan", TRAJ.hd, (float("nan"),), {}, ("t",)),
    ("variant-unknown", paper.pid_controller, ("matlab",), {}, ("variant",)),
    ("gains-unknown", paper.fopid_controller, ("exact", {"kq": 1.0}), {}, ("gains",)),
]


@pytest.mark.parametrize("call,args,kwargs,names", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_hand_picked(call, args, kwargs, names):
    out = assert_clean(call, *args, names=names, seconds=5, **kwargs)
    assert out.raised, f"{call.__qualname__} accepted bad input {args} {kwargs}"


def test_huge_task_velocity_is_resolved_finitely():
    # v = 1e300 is representable and so is U; the residual is computed without overflow
    out = assert_clean(ik.resolve, J_HOME, np.full(3, 1e300), names=("v",))
    assert not out.raised
    np.testing.assert_allclose(J_HOME @ out.value.u, np.full(3, 1e300), rtol=1e-12)
    assert out.value.residual < 1e300 * 1e-12


# --- Hypothesis ---------------------------------------------------------------------
@settings(max_examples=60)
@given(st.sampled_from(["l1", "l2", "l3", "lc"]), ANY_SCALAR)
def test_params(name, value):
    out = assert_clean(uam.UAMParams, names=(name,), **{name: value})
    if not out.raised:
        assert getattr(out.value, name) == value and np.isfinite(out.value.reach)


@settings(max_examples=60)
@given(_vectors(7), st.sampled_from(["paper", "geometric"]))
def test_kinematics(q, convention):
    model = uam.UAM(convention=convention)
    for call, shape in ((model.fkine, (3,)), (model.jacobian, (3, 7))):
        out = assert_clean(call, q, names=("q",))
        if out.raised and np.all(np.isfinite(q)):  # only an overflow refuses finite q
            assert "overflows" in str(out.error) and np.max(np.abs(q)) > 1e300
        if not out.raised:
            assert np.all(np.isfinite(q)) and out.value.shape == shape


@settings(max_examples=60)
@given(st.sampled_from(["kp", "ki", "kd"]),
       st.one_of(ANY_SCALAR, _vectors(3), _vectors(2), _vectors(7)),
       st.booleans())
def test_controller_gains(name, value, fractional):
    gains = {"kp": 3.0, "ki": 0.1, "kd": 1.0, name: value}
    if fractional:
        out = assert_clean(uam.FOPIDController, lam=0.1, mu=0.8, names=(name,), **gains)
    else:
        out = assert_clean(uam.PIDController, names=(name,), **gains)
    if not out.raised:
        assert np.all(np.isfinite(getattr(out.value, name)))


@settings(max_examples=40)
@given(st.sampled_from(["lam", "mu"]), ANY_SCALAR,
       st.sampled_from(["exact", "oustaloup", "simulink"]))
def test_fopid_orders(name, value, realisation):
    orders = {"lam": 0.1, "mu": 0.8, name: value}
    assert_clean(uam.FOPIDController, 3.0, 0.1, 1.0, realisation=realisation,
                 names=(name,), **orders)


@settings(max_examples=60)
@given(st.integers(2, 12).flatmap(lambda n: st.tuples(
    st.just(n), hnp.arrays(np.float64, (n, 3), elements=ANY_FLOAT),
    st.one_of(st.none(), hnp.arrays(np.float64, (n, 7), elements=ANY_FLOAT)))))
def test_metrics(data):
    n, e, U = data
    t = np.linspace(0.0, 1.0, n)
    out = assert_clean(compute_metrics, t=t, e=e, U=U, names=("e", "U"))
    if not out.raised:
        assert out.value.ise.shape == (3,) and np.all(out.value.ise >= 0)


@settings(max_examples=60)
@given(hnp.arrays(np.float64, (3, 7), elements=ANY_FLOAT), _vectors(3),
       st.sampled_from(["pinv", "dls"]))
def test_resolve(J, v, method):
    out = assert_clean(ik.resolve, J, v, method=method, names=("J", "v", "sigma_min"))
    if not out.raised and out.value.sigma_min > 1e-3 * np.max(np.abs(J)):
        # a well-conditioned J is resolved: J U = v to round-off of the largest term
        scale = np.max(np.abs(J)) * np.max(np.abs(out.value.u)) + np.max(np.abs(v))
        # (plus 1e-300: products of entries near the bottom of the double range underflow)
        tol = 1e-9 * scale + out.value.damping * scale + 1e-300
        assert np.max(np.abs(J @ out.value.u - v)) <= tol


@settings(max_examples=40)
@given(st.lists(st.tuples(ANY_SCALAR, st.one_of(ANY_SCALAR, _vectors(3), _vectors(2))),
                max_size=3))
def test_trajectory_steps(steps):
    out = assert_clean(uam.Trajectory, _zero3, _zero3, steps=steps, names=("steps",))
    if not out.raised:
        assert len(out.value.steps) == len(steps)


# --- the simulator (few, short runs) ------------------------------------------------
def _run(controller, **options):
    return uam.simulate(MODEL, controller, TRAJ, options.pop("t_final", 0.02),
                        options.pop("dt", 0.01), **options)


@pytest.mark.parametrize("option,value", [
    ("t_final", float("nan")), ("t_final", -1.0), ("dt", 0.0), ("dt", float("inf")),
    ("dt", 0.03), ("solver", "ode45"), ("q0", np.zeros(6)), ("q0", np.full(7, np.nan)),
    ("saturation", -1.0), ("velocity_lag", np.zeros(6)), ("joint_limits", "x"),
])
def test_simulate_refuses_bad_options(option, value):
    out = assert_clean(_run, paper.pid_controller("exact"), names=(option,), seconds=20,
                       **{option: value})
    assert out.raised


@settings(max_examples=4)
@given(gains=st.fixed_dictionaries({k: st.floats(0.0, 50.0) for k in ("kp", "ki", "kd")}),
       fractional=st.booleans(),
       solver=st.sampled_from(["euler", "heun", "bogacki-shampine", "rk4"]),
       offset=_vectors(3).filter(lambda a: np.all(np.isfinite(a))).map(
           lambda a: np.clip(a, -1.0, 1.0)))
def test_simulate_short_runs(gains, fractional, solver, offset):
    make = paper.fopid_controller if fractional else paper.pid_controller
    q0 = paper.start_configuration(MODEL, offset)
    out = assert_clean(_run, make("exact", gains), solver=solver, q0=q0, t_final=0.05,
                       dt=0.01, seconds=20, accept=SIM, names=("diverged", "failed"))
    if not out.raised:
        res = out.value
        assert res.t[-1] == pytest.approx(0.05) and res.q.shape == (res.t.size, 7)
        np.testing.assert_allclose(res.e, res.hd - res.h, atol=1e-12)


@pytest.mark.parametrize("option,value", [("dpi", "x"), ("dpi", -1), ("prefix", 5),
                                          ("prefix", "../../x")])
def test_paper_figures_refuse_bad_options(option, value, tmp_path):
    result = _run(paper.pid_controller("exact"))
    out = assert_clean(plots.save_paper_figures, {"PID": result}, tmp_path, names=(option,),
                       seconds=20, **{option: value})
    assert out.raised and list(tmp_path.iterdir()) == []


# --- documented behaviour that lands with branch w8-9 (uam.simulate's own checks) ----
@pytest.mark.parametrize("t_final,dt", [(1e9, 0.01), (0.05, 1e-12)])
def test_simulate_refuses_grids_beyond_memory(t_final, dt):
    # needs w8-9: today np.arange raises MemoryError ("Unable to allocate 745 GiB")
    out = assert_clean(_run, paper.pid_controller("exact"), t_final=t_final, dt=dt,
                       names=("t_final", "dt"), seconds=10)
    assert out.raised and isinstance(out.error, ValueError)


@pytest.mark.parametrize("make,change", [
    (paper.pid_controller, dict(kp=1e300)),
    (paper.fopid_controller, dict(kp=1e300)),
    (paper.fopid_controller, dict(ki=1e300)),
])
def test_simulate_names_a_state_overflow(make, change):
    # needs w8-9: today "J J^T + damping^2 I is not positive definite"
    out = assert_clean(_run, make("exact", change), accept=SIM, names=("overflow",),
                       seconds=20)
    assert out.raised


def test_simulate_names_a_state_overflow_from_link_lengths():
    # needs w8-9: l1 = 1e300 ends like kp = 1e300
    model = uam.UAM(uam.UAMParams(l1=1e300))
    out = assert_clean(uam.simulate, model, paper.pid_controller("exact"), TRAJ, 0.02, 0.01,
                       accept=SIM, names=("overflow",), seconds=20)
    assert out.raised
