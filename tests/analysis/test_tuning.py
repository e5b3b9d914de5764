"""analysis.tuning and analysis.constraints."""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

from analysis import objective, tune
from analysis.constraints import _phase_slope, check_constraints, constraint_values, violations
from analysis.objectives import PAPER_SCENARIO, axis_system
from analysis.paper_runs import paper_loop
from fotf import FOTF

FIXED = {"ki": (0.1, 0.1), "kd": (1.0, 1.0)}


def test_unconstrained_ise_drives_kp_to_its_bound():
    res = tune("pid", bounds={"kp": (1.0, 5.0)} | FIXED, maxiter=5, popsize=5, seed=0,
               progress=False)
    assert res.params["kp"] == pytest.approx(5.0, abs=1e-6)
    # the history holds every evaluation, and its values are the objective there
    assert len(res.history) > 10
    for _, row in res.history.sample(3, random_state=0).iterrows():
        p = {k: row[k] for k in ("kp", "ki", "kd")}
        assert row["value"] == pytest.approx(objective("pid", p), rel=1e-12)
    assert res.value == pytest.approx(res.history["value"].min())
    assert res.paper_value == pytest.approx(objective("pid", None))
    assert res.run.values["ise"] == pytest.approx(res.value, rel=2e-3)  # horizon vs inf


def test_umax_constraint_rejects_infeasible_candidates():
    # ideal PID: the command peaks right after the step at kp A / (1 + kd) = kp
    res = tune("pid", bounds={"kp": (1.0, 6.0)} | FIXED, constraints={"umax": 3.0},
               maxiter=6, popsize=6, seed=0, progress=False)
    h = res.history
    assert np.all(h.loc[h["kp"] > 3.0 + 1e-9, "feasible"] == False)  # noqa: E712
    assert np.all(h.loc[h["kp"] < 3.0 - 1e-9, "feasible"])
    assert np.all(np.isinf(h.loc[~h["feasible"], "value"]))
    assert 2.95 <= res.params["kp"] <= 3.0
    assert res.constraints["umax"] <= 3.0


def test_same_seed_same_result_and_executor_gives_the_serial_result():
    kw = dict(bounds={"kp": (1.0, 5.0), "ki": (0.0, 1.0), "kd": (1.0, 1.0)}, maxiter=4,
              popsize=4, seed=7, progress=False)
    a = tune("pid", **kw)
    b = tune("pid", **kw)
    with ThreadPoolExecutor(2) as pool:
        c = tune("pid", executor=pool, **kw)
    assert a.params == b.params == c.params
    pd.testing.assert_frame_equal(a.history, c.history)


def test_sequential_tunes_the_pid_first_then_the_orders():
    res = tune("fopid", bounds={"kp": (2.0, 3.0)} | FIXED, maxiter=3, popsize=4,
               progress=False)
    assert [s["name"] for s in res.stages] == ["pid", "orders"]
    pid = res.stages[0]["params"]
    assert {k: res.params[k] for k in pid} == pid
    orders = res.history[res.history["stage"] == "orders"]
    assert np.all(orders["kp"] == pid["kp"])
    joint = tune("fopid", strategy="joint", bounds={"kp": (2.0, 3.0)} | FIXED, maxiter=2,
                 popsize=3, progress=False)
    assert [s["name"] for s in joint.stages] == ["joint"]


def test_no_feasible_point_raises():
    with pytest.raises(ValueError, match="no feasible point"):
        tune("pid", bounds={"kp": (4.0, 6.0)} | FIXED, constraints={"umax": 3.0},
             maxiter=2, popsize=3, progress=False)


def test_bad_input():
    with pytest.raises(ValueError, match=r"lower > upper"):
        tune("pid", bounds={"kp": (3, 1)})
    with pytest.raises(ValueError, match="bounds names must be among"):
        tune("pid", bounds={"lam": (0.1, 0.2)})
    with pytest.raises(ValueError, match="constraint names must be among"):
        tune("pid", constraints={"phase": 45})
    with pytest.raises(ValueError, match="objective must be one of"):
        tune("pid", objective="mse")
    with pytest.raises(ValueError, match="strategy must be one of"):
        tune("fopid", strategy="greedy")
    with pytest.raises(TypeError, match="concurrent.futures.Executor"):
        tune("pid", executor=map)


def test_constraint_values_against_loop_report():
    vals = constraint_values(axis_system("fopid", None), ["pm", "gm", "ms"], PAPER_SCENARIO)
    rep = paper_loop("fopid").report()
    assert vals["pm"] == pytest.approx(rep.margins.pm)
    assert vals["gm"] == rep.margins.gm
    assert vals["ms"] == pytest.approx(rep.ms)
    # the exact D^mu of a jump is unbounded: no finite command peak
    assert math.isinf(constraint_values(axis_system("fopid", None), ["umax"],
                                        PAPER_SCENARIO)["umax"])


def test_phase_slope_closed_forms():
    flat = FOTF([2.0], [0.0], [1.0], [1.5])  # 2 / s^1.5: constant phase
    assert abs(_phase_slope(flat, 0.7)) < 1e-9
    lag = FOTF([1.0], [0.0], [1.0, 1.0], [2.0, 1.0])  # 1/(s(s+1)): -pi/2 - atan w
    w = 0.8
    assert _phase_slope(lag, w) == pytest.approx(-w / (1 + w * w), rel=1e-7)


def test_violations_and_checks():
    assert violations({"pm": 50.0, "umax": 4.0}, {"pm": 45.0, "umax": 3.0}) == ["umax 4 > 3"]
    with pytest.raises(ValueError, match="must be finite"):
        check_constraints({"pm": float("inf")})
