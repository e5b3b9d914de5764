"""analysis.tuning and analysis.constraints."""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

import fotf
from analysis import Loop, objective, tune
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
    # the same horizon (the scenario's 60 s) for the search and for the response
    assert res.horizon == 60.0 and res.run.horizon == 60.0
    assert res.run.values["ise"] == pytest.approx(res.value, rel=1e-9)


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
    with pytest.raises(TypeError, match="executor must be map-like"):
        tune("pid", executor=4)
    with pytest.raises(TypeError, match="scenario must be an analysis.Scenario"):
        tune("pid", scenario=FOTF([1.0], [0.0], [1.0], [1.0]))
    with pytest.raises(ValueError, match="loop must be one of"):
        tune("pi")
    with pytest.raises(TypeError, match="loop must be an analysis.Loop"):
        tune(3.0)
    with pytest.raises(ValueError, match=r"bounds\['mu'\] = \(0, 2.5\) is outside what"):
        tune("fopid", bounds={"mu": (0.0, 2.5)})
    with pytest.raises(ValueError, match=r"bounds\['kp'\] = \(-1, 2\) is outside"):
        tune("pid", plant="1/(s + 1)", bounds={"kp": (-1, 2)})
    with pytest.raises(ValueError, match="plant must be proper"):
        tune("pid", plant="s^2/(s + 1)", maxiter=1, popsize=1, progress=False)
    with pytest.raises(ValueError, match="plant: "):
        tune("pid", plant="1/(s +")
    with pytest.raises(ValueError, match="fixed controller"):
        tune(Loop("1/(s + 1)", "2"))

    class Odd(fotf.FOPID):
        family = "sliding-mode"

    with pytest.raises(ValueError, match="family must be one of"):
        tune(Loop("1/(s + 1)", Odd(1.0, 1.0, 0.0, 0.5, 0.5)))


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


# ------------------------------------------------------------------ any loop
#: plants from outside the paper: label, plant, family, bounds of the search
OUTSIDE_PLANTS = [
    # Podlubny's heating-furnace model, FOMCON's classic identification example
    ("furnace", "1/(14994*s^1.31 + 6009.5*s^0.97 + 1.69)", "pid",
     {"kp": (0.0, 2000.0), "ki": (0.0, 50.0), "kd": (0.0, 5000.0)}),
    # fractional heat conduction (semi-infinite rod): 1/(s^0.5 + a)
    ("heat", "1/(s^0.5 + 1)", "pid", None),
    # unstable: any kp > 1 stabilises it
    ("unstable", "1/(s - 1)", "pid", None),
    # the issue's own plant
    ("issue", "1/(s^1.5 + 0.5*s^0.5 + 1)", "pid", None),
]


@pytest.mark.parametrize(("label", "plant", "family", "bounds"), OUTSIDE_PLANTS,
                         ids=[c[0] for c in OUTSIDE_PLANTS])
def test_outside_plants_tuned_under_a_phase_margin(label, plant, family, bounds):
    res = tune(family, plant=plant, constraints={"pm": 45.0}, bounds=bounds, maxiter=3,
               popsize=4, polish=False, progress=False)
    loop = res.loop
    w = 1j * np.array([0.1, 1.0, 10.0])
    assert np.allclose(loop.plant(w), fotf.fotf(plant)(w), rtol=1e-14)
    # the constraint, checked again on the result by the exact margins
    pm = float(fotf.stability_margins(loop.L)[1])
    assert pm >= 45.0 and pm == pytest.approx(res.constraints["pm"])
    # the tuned closed loop is stable: fotf's exact test on the characteristic function,
    # and for the rational loop the Lyapunov certificate (a proof; for the fractional
    # plants its pseudo-state has hundreds of states at q = 0.01, beyond a test's time)
    res_st = fotf.stability(loop.T)
    assert res_st.stable is True, res_st.reason
    assert loop.is_stable()
    if label == "unstable":
        assert loop.certificate().certified
    # the value is the objective of the tuned loop, and no feasible point is better
    assert res.value == pytest.approx(objective(loop), rel=1e-9)
    h = res.history
    assert res.value == pytest.approx(h.loc[h["feasible"], "value"].min())
    assert np.all(h.loc[~h["feasible"], "reason"].str.len() > 0)


def test_joint_fopid_tuning_never_crashes_on_orders():
    """issue 18: `tune --kind fopid --strategy joint` failed after the optimisation
    ("commensurate order q=4.13e-07 ... degree 2447805")."""
    res = tune("fopid", strategy="joint", constraints={"pm": 60.0}, maxiter=2, popsize=2,
               polish=False, progress=False)
    assert res.notes == [] and res.run is not None
    h = res.history
    assert h["feasible"].any()
    assert np.all(h.loc[~h["feasible"], "reason"].str.len() > 0)
    assert res.constraints["pm"] >= 60.0
    assert res.value == pytest.approx(objective("fopid", res.params), rel=1e-9)


def test_the_issues_negative_ise_command_gives_the_true_optimum():
    """`tune --kind pid --bounds kp=0.1 --bounds ki=0.3:0.7 --bounds kd=4:5 --maxiter 5
    --popsize 4 --seed 1` reported ise = -29.42."""
    from .test_objectives import _rational_reference

    res = tune("pid", bounds={"kp": (0.1, 0.1), "ki": (0.3, 0.7), "kd": (4.0, 5.0)},
               maxiter=5, popsize=4, seed=1, progress=False)
    assert res.value > 0
    ref = _rational_reference(axis_system("pid", res.params).G)
    assert res.value == pytest.approx(ref, rel=1e-9)


def test_a_failure_after_the_optimisation_keeps_the_result(monkeypatch):
    import analysis.tuning as tuning

    def broken(*args, **kwargs):
        raise RuntimeError("the response failed")

    monkeypatch.setattr(tuning, "loop_response", broken)
    res = tune("pid", bounds={"kp": (1.0, 2.0)} | FIXED, maxiter=2, popsize=3,
               progress=False)
    assert res.run is None and "the response failed" in res.notes[0]
    assert res.params["kp"] == pytest.approx(2.0, abs=1e-6)
    assert "note: the response at the optimum" in str(res)


def test_no_feasible_point_raises_for_a_loop_too():
    with pytest.raises(ValueError, match="no feasible point"):
        tune("pid", plant="1/(s - 1)", bounds={"kp": (0.0, 0.5), "ki": (0.0, 0.0),
                                              "kd": (0.0, 0.0)},
             maxiter=2, popsize=3, progress=False)


def test_a_map_callable_is_an_executor():
    kw = dict(bounds={"kp": (1.0, 5.0), "ki": (0.0, 1.0), "kd": (1.0, 1.0)}, maxiter=3,
              popsize=3, seed=2, progress=False)
    assert tune("pid", executor=map, **kw).params == tune("pid", **kw).params


def test_sequential_fopid_on_a_loop():
    loop = Loop("1/(s^0.5 + 1)", fotf.FOPID(1.0, 0.5, 0.1, 0.5, 0.5))
    res = tune(loop, bounds={"kd": (0.1, 0.1)}, maxiter=2, popsize=2, polish=False,
               progress=False)
    assert [s["name"] for s in res.stages] == ["pid", "orders"]
    pid_rows = res.history[res.history["stage"] == "pid"]
    assert np.all(pid_rows["lam"] == 1.0) and np.all(pid_rows["mu"] == 1.0)
    assert res.loop.controller.kp == res.params["kp"]


def test_constraint_values_of_a_loop_against_brute_force():
    loop = Loop("1/(s^1.5 + 0.5*s^0.5 + 1)", fotf.FOPID.pid(2.0, 1.0, 0.0))
    from analysis.objectives import loop_system

    vals = constraint_values(loop_system(loop), ["pm", "ms", "umax"], PAPER_SCENARIO)
    w = np.geomspace(1e-4, 1e4, 400001)
    S = 1 / (1 + loop.L(1j * w))
    # the sup over all w >= 0: the grid's maximum, or the limit |S(inf)| = 1 (L -> 0)
    assert vals["ms"] == pytest.approx(max(np.abs(S).max(), 1.0), rel=1e-6)
    assert vals["pm"] == pytest.approx(loop.margins().pm)
    # PI on a proper plant: the command jumps by A kp at each step (S(inf) = 1)
    assert vals["umax"] >= 2.0 * 2.0 - 1e-9


def _rhp_zeros_by_mikhailov(coef_s2, coef_s1, kp, ki, tau, w_max=2e3, n=400001):
    """RHP zeros of Q(s) = a2 s^2 + a1 s + (kp s + ki) exp(-tau s) (a retarded
    quasi-polynomial of degree 2), written here: n = 2 - 2 Delta arg Q(jw) / pi over
    w in [0, inf), the tail beyond w_max (where a2 s^2 dominates) left out."""
    w = np.linspace(0.0, w_max, n)
    s = 1j * w
    Q = coef_s2 * s**2 + coef_s1 * s + (kp * s + ki) * np.exp(-tau * s)
    dphi = np.unwrap(np.angle(Q))[-1] - np.angle(Q[0])
    return (2 - 2 * dphi / np.pi) / 2


def test_fopdt_tuned_under_a_phase_margin_and_certified_by_the_argument_principle():
    """issue 18's first-order-plus-dead-time plant: a PI (a derivative would make the
    delayed loop neutral: those candidates are infeasible, with the reason)."""
    from analysis.objectives import Scenario

    sc = Scenario(amplitude=1.0, step_times=(0.0, 10.0), t_final=20.0)
    res = tune("pid", plant="exp(-0.5*s)/(2*s + 1)", constraints={"pm": 45.0},
               bounds={"kp": (0.2, 3.0), "ki": (0.05, 2.0), "kd": (0.0, 0.0)},
               scenario=sc, maxiter=1, popsize=2, polish=False, progress=False)
    loop = res.loop
    assert loop.delay == 0.5 and res.notes == []
    kp, ki = res.params["kp"], res.params["ki"]
    # the constraint on the result, by the exact margins, and by a frequency sweep here:
    # |L(j wgc)| = 1 and pm = 180 + arg L(j wgc)
    pm = float(fotf.stability_margins(loop.L)[1])
    assert pm >= 45.0 and pm == pytest.approx(res.constraints["pm"])
    w = np.geomspace(1e-3, 1e2, 200001)
    L = (kp + ki / (1j * w)) * np.exp(-0.5j * w) / (2j * w + 1)
    k = int(np.argmin(np.abs(np.abs(L) - 1)))
    assert 180 + np.degrees(np.angle(L[k])) == pytest.approx(pm, abs=0.05)
    # stability: the certified argument principle, and Mikhailov's count written here
    st = loop.stability()
    assert st.stable is True and st.rhp_zeros == 0 and st.method == "argument principle"
    assert _rhp_zeros_by_mikhailov(2.0, 1.0, kp, ki, 0.5) == pytest.approx(0, abs=0.01)
    assert _rhp_zeros_by_mikhailov(2.0, 1.0, 10 * kp, ki, 0.5) == pytest.approx(2, abs=0.01)
    # the Python path goes on to the report and the certificate of the tuned loop
    rep = loop.report()
    assert rep.closed_loop.stable is True and rep.margins.pm == pytest.approx(pm)
    # no Lyapunov route for a delay system, and the certificate says why
    cert = loop.certificate()
    assert not cert.certified and "delay" in cert.reason and "quasi-polynomial" in cert.reason
    # the value is the objective of the tuned loop; no feasible point is better
    assert res.value == pytest.approx(objective(loop, scenario=sc), rel=1e-9)
    h = res.history
    assert res.value == pytest.approx(h.loc[h["feasible"], "value"].min())
    assert np.all(h.loc[~h["feasible"], "reason"].str.len() > 0)


def test_delayed_candidates_that_are_neutral_or_unstable_are_infeasible_with_the_reason():
    from analysis.objectives import Scenario

    sc = Scenario(amplitude=1.0, step_times=(0.0, 2.0), t_final=4.0)
    # kd > 0 on a relative-order-1 plant with a delay: neutral; kp = 20: unstable
    res = tune(Loop("exp(-0.5*s)/(2*s + 1)", fotf.FOPID.pid(1.0, 0.0, 0.0)),
               bounds={"kp": (0.5, 20.0), "ki": (0.0, 0.0), "kd": (0.0, 0.0)},
               scenario=sc, maxiter=1, popsize=3, polish=False, progress=False, seed=3)
    from scipy.optimize import brentq

    # 2 s + 1 + kp exp(-0.5 s): the critical gain where arctan(2 w) + w/2 = pi
    w_u = brentq(lambda w: math.atan(2 * w) + 0.5 * w - math.pi, 1.0, 10.0)
    k_u = math.hypot(1.0, 2 * w_u)
    h = res.history
    assert np.all(h.loc[h["kp"] < k_u - 1e-6, "feasible"])
    unstable = h[h["kp"] > k_u + 1e-6]
    assert len(unstable) and not unstable["feasible"].any()
    assert unstable["reason"].str.contains("not asymptotically stable").all()
    with pytest.raises(ValueError, match="no feasible point.*neutral type"):
        tune(Loop("exp(-0.5*s)/(2*s + 1)", fotf.FOPID.pid(1.0, 0.0, 0.5)),
             bounds={"kp": (1.0, 1.0), "ki": (0.0, 0.0), "kd": (0.5, 0.5)},
             scenario=sc, maxiter=1, popsize=1, polish=False, progress=False)


def test_constraints_of_a_delayed_loop_against_brute_force():
    from analysis.objectives import loop_system

    loop = Loop("exp(-0.5*s)/(2*s + 1)", fotf.FOPID.pid(1.5, 0.8, 0.0))
    vals = constraint_values(loop_system(loop), ["pm", "gm", "ms"], PAPER_SCENARIO)
    w = np.geomspace(1e-2, 1e2, 400_001)  # |S| -> 1 outside, far below its peak
    L = (1.5 + 0.8 / (1j * w)) * np.exp(-0.5j * w) / (2j * w + 1)
    assert vals["ms"] == pytest.approx(np.abs(1 / (1 + L)).max(), rel=1e-7)
    k = int(np.argmin(np.abs(np.abs(L) - 1)))  # one gain crossover
    assert vals["pm"] == pytest.approx(180 + np.degrees(np.angle(L[k])), abs=1e-3)
    # gm: 1/|L| where the phase first crosses -180 (the smallest over the crossovers)
    phase = np.unwrap(np.angle(L))
    j = int(np.flatnonzero(phase < -np.pi)[0])
    assert vals["gm"] == pytest.approx(1 / abs(L[j]), rel=1e-4)
    with pytest.raises(ValueError, match="umax is not available for a loop with a delay"):
        tune(loop, constraints={"umax": 3.0})


@pytest.mark.parametrize("controller, names", [
    (fotf.TID(1.0, 0.5, 0.1, 3.0), ("kt", "ki", "kd", "n")),
    (fotf.FOLeadLag(1.0, 0.5, 0.5, 5.0), ("K", "a", "wb", "wh")),
])
def test_every_family_is_searched_without_bounds(controller, names):
    # no entry of DEFAULT_BOUNDS for kt, n, K, a, wb, wh: their boxes come from the
    # class's range or a decade around the start (a lead-lag was tuned in 1 point)
    loop = Loop("1/(s + 1)", controller, name="C")
    res = tune(loop, maxiter=1, popsize=1, polish=False, seed=1, progress=False)
    assert len(res.history) > 3
    start = controller.params
    assert any(res.params[n] != start[n] for n in names if n not in ("ki", "kd"))
    assert res.value < objective(loop)
    assert res.strategy == "joint"


def test_a_controller_with_nothing_to_search_is_refused():
    # K starts at 0 with no finite range: no default box, so nothing would be searched
    loop = Loop("1/(s + 1)", fotf.ParametricFOTF("1 + K/s", {"K": 0.0}), name="C")
    with pytest.raises(ValueError, match="no parameter of .* has a default search box"):
        tune(loop, progress=False)


@pytest.mark.parametrize("loop", ["fopid", "loop"])
def test_each_candidate_loop_is_built_once(loop, monkeypatch):
    # the objective and the constraints of a candidate read one built loop (they built
    # it twice, and checked its stability twice, before); the values are objective()'s
    import analysis.objectives as objectives
    import analysis.tuning as tuning

    name = "loop_system" if loop == "loop" else "axis_system"
    built = []
    real = getattr(objectives, name)

    def counting(*args, **kwargs):
        built.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(tuning, name, counting)
    monkeypatch.setattr(objectives, name, counting)
    target = Loop("1/(s + 1)", fotf.FOPID.pid(1.0, 0.5, 0.1)) if loop == "loop" else "fopid"
    res = tune(target, constraints={"ms": 2.0}, maxiter=1, popsize=2, polish=False, seed=3,
               progress=False)
    # one build per evaluated point, and a few after the search (the best point and
    # the start evaluated again, the tuned loop's response): twice as many before
    assert len(res.history) >= 10
    assert len(res.history) < len(built) <= len(res.history) + 3
    best = res.history.loc[res.history["value"].idxmin()]
    names = [n for n in ("kp", "ki", "kd", "lam", "mu") if n in res.history]
    params = {n: float(best[n]) for n in names}
    monkeypatch.undo()
    expect = objective(target, params) if loop != "loop" else objective(
        target.with_params(**params))
    assert best["objective"] == pytest.approx(expect, rel=1e-12)
