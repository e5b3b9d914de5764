r"""Tuning of the paper's PID and FOPID: global search, then local refinement.

:func:`tune` minimises an :func:`analysis.objectives.objective` over box bounds
under :mod:`analysis.constraints`. The global stage is differential evolution
(R. Storn and K. Price, "Differential evolution - a simple and efficient
heuristic for global optimization over continuous spaces", J. Global Optim. 11,
1997; :func:`scipy.optimize.differential_evolution`, ``updating="deferred"`` so
that a serial run and a run on an executor evaluate the same points and return
the same result), the local stage Nelder–Mead from the best point (J. A. Nelder
and R. Mead, Computer J. 7, 1965) within the bounds. Both are derivative free, so
a candidate that is infeasible (unstable loop, a violated constraint, a diverged
simulation) is simply given the value ``+inf``: it is recorded in the history
with the reason and can never be returned. If no evaluated point is feasible,
:func:`tune` raises.

Strategies for the FOPID: ``"sequential"`` is the paper's (§4-5): the PID's
``kp, ki, kd`` are tuned first (as a PID), then ``lam, mu`` with those gains
fixed; ``"joint"`` tunes all five at once.

For ``evaluate="simulation"`` the scalar objective is the sum over the three
axes (they are the same loop when the run starts on the trajectory).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize

from uam import paper

from .constraints import check_constraints, constraint_values, violations
from .objectives import (
    LOOP_VARIANTS,
    OBJECTIVES,
    PAPER_SCENARIO,
    Scenario,
    UnstableLoopError,
    _choice,
    _loop_variant_for,
    _simulate,
    axis_system,
    check_params,
    loop_response,
    objective,
)

__all__ = ["DEFAULT_BOUNDS", "STRATEGIES", "TuneResult", "tune"]

#: search box of each parameter when `bounds` does not give one
DEFAULT_BOUNDS = {"kp": (0.1, 10.0), "ki": (0.0, 2.0), "kd": (0.0, 5.0),
                  "lam": (0.01, 1.0), "mu": (0.01, 1.0)}
#: FOPID tuning strategies
STRATEGIES = ("sequential", "joint")
_ORDER = ("kp", "ki", "kd", "lam", "mu")


@dataclass(frozen=True)
class _Evaluator:
    """One candidate -> its record; picklable, so it runs on any executor."""

    kind: str
    names: tuple[str, ...]
    fixed: tuple[tuple[str, float], ...]
    objective: str
    evaluate: str
    variant: str
    scenario: Scenario
    limits: tuple[tuple[str, float], ...]

    def params(self, x: Any) -> dict[str, float]:
        p = dict(self.fixed)
        p.update({n: float(v) for n, v in zip(self.names, x, strict=True)})
        return {n: p[n] for n in _ORDER if n in p}

    def __call__(self, x: Any) -> dict[str, Any]:
        p = self.params(x)
        rec: dict[str, Any] = dict(p)
        limits = dict(self.limits)
        try:
            sysm = axis_system(self.kind, p, _loop_variant_for(self.variant))
            umax = None
            if self.evaluate == "simulation":
                from uam import SimulationDivergedError

                try:
                    res = _simulate(self.kind, p, self.variant, self.scenario)
                except SimulationDivergedError as exc:
                    raise UnstableLoopError(f"the simulation diverged: {exc}", p) from exc
                value = float(np.sum(getattr(res.metrics(), self.objective)))
                umax = float(np.max(np.abs(res.U)))
            else:
                value = float(
                    objective(self.kind, p, self.objective, "loop", self.variant, self.scenario)
                )
            cons = constraint_values(sysm, limits, self.scenario, umax) if limits else {}
            bad = violations(cons, limits)
        except (UnstableLoopError, FloatingPointError, ValueError) as exc:
            # unstable, numerically refused, or outside what a realisation accepts (the
            # simulator's FOPID takes mu < 1): infeasible, with the reason on record
            value, cons, bad = math.inf, {k: math.nan for k in limits}, [str(exc)]
        # an infeasible candidate is worth +inf to the search: it can never be chosen
        rec.update({"value": value if not bad else math.inf, "objective": value,
                    "feasible": not bad, "reason": "; ".join(bad)})
        rec.update({f"c_{k}": v for k, v in cons.items()})
        return rec


@dataclass
class TuneResult:
    """What :func:`tune` found.

    Attributes
    ----------
    params : dict
        Best feasible parameters.
    value : float
        Objective at `params` (for a simulation, the sum over the axes).
    kind, objective, evaluate, variant, strategy : str
        The problem.
    history : pandas.DataFrame
        Every evaluated point, in order: its parameters, ``value`` (what the
        search saw: ``inf`` if infeasible), ``objective`` (the index itself,
        ``inf`` for an unstable loop), ``feasible``, ``reason``, ``c_<name>``
        constraint values and ``stage``.
    constraints : dict
        Constraint values at `params` (those that were imposed).
    run : LoopResponse or uam.SimulationResult
        The response at `params` (the exact-horizon loop response for
        ``evaluate="loop"``).
    stages : list of dict
        One entry per stage: ``name``, ``params``, ``value``.
    paper_value : float
        The objective at the paper's parameters, evaluated the same way.

    Examples
    --------
    >>> from analysis import tune
    >>> res = tune("pid", bounds={"kp": (1, 3), "ki": (0.1, 0.1), "kd": (1, 1)},
    ...            maxiter=3, popsize=4, seed=1, progress=False)
    >>> res.params["kp"], bool(res.history["feasible"].all())
    (3.0, True)
    """

    params: dict[str, float]
    value: float
    kind: str
    objective: str
    evaluate: str
    variant: str
    strategy: str
    history: Any
    constraints: dict[str, float]
    run: Any
    stages: list[dict[str, Any]] = field(default_factory=list)
    paper_value: float = math.nan

    def __str__(self) -> str:
        p = ", ".join(f"{k} = {v:.4g}" for k, v in self.params.items())
        lines = [
            f"{self.kind.upper()} tuned for {self.objective.upper()} ({self.evaluate}, "
            f"variant {self.variant!r}, {self.strategy}): {p}",
            f"  {self.objective} = {self.value:.6g} (paper's parameters: {self.paper_value:.6g}); "
            f"{len(self.history)} points evaluated",
        ]
        if self.constraints:
            lines.append("  constraints: " + ", ".join(
                f"{k} = {v:.4g}" for k, v in self.constraints.items()))
        return "\n".join(lines)


def _bounds(names: tuple[str, ...], bounds: Mapping[str, Any] | None) -> dict[str, tuple]:
    given = {} if bounds is None else dict(bounds)
    if bounds is not None and not isinstance(bounds, Mapping):
        raise TypeError(f"bounds must map parameter names to (lower, upper), got {bounds!r}")
    for name in given:
        if name not in names:
            raise ValueError(f"bounds names must be among {list(names)}, got {name!r}")
    out = {}
    for name in names:
        pair = given.get(name, DEFAULT_BOUNDS[name])
        try:
            lo, hi = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise TypeError(
                f"bounds[{name!r}] must be a pair of numbers (lower, upper), got {pair!r}"
            ) from None
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ValueError(f"bounds[{name!r}] must be finite, got {pair!r}")
        if lo > hi:
            raise ValueError(f"bounds[{name!r}] has lower > upper: {lo} > {hi}")
        check_params("fopid", {name: lo})
        check_params("fopid", {name: hi})
        out[name] = (lo, hi)
    return out


def _progress(total: int, desc: str, progress: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, disable=not progress or not sys.stdout.isatty())


def _stage(
    ev_kind: str,
    names: tuple[str, ...],
    fixed: dict[str, float],
    box: dict[str, tuple],
    common: dict[str, Any],
    history: list[dict[str, Any]],
    stage: str,
    seed: Any,
    maxiter: int,
    popsize: int,
    executor: Executor | None,
    progress: bool,
) -> tuple[dict[str, float], float]:
    free = tuple(n for n in names if box[n][0] < box[n][1])
    fixed = dict(fixed) | {n: box[n][0] for n in names if n not in free}
    ev = _Evaluator(ev_kind, free, tuple(fixed.items()), **common)
    cache: dict[tuple, float] = {}

    def evaluate_all(xs: list) -> list[float]:
        keys = [tuple(float(v) for v in x) for x in xs]
        todo = [k for k in dict.fromkeys(keys) if k not in cache]
        mapper: Callable = map if executor is None else executor.map
        for key, rec in zip(todo, mapper(ev, [np.array(k) for k in todo]), strict=True):
            rec["stage"] = stage
            history.append(rec)
            cache[key] = rec["value"]
        return [cache[k] for k in keys]

    if not free:
        value = evaluate_all([np.zeros(0)])[0]
        return ev.params(np.zeros(0)), value
    lo = np.array([box[n][0] for n in free])
    hi = np.array([box[n][1] for n in free])
    bar = _progress(maxiter, f"tune {stage}", progress)

    def workers(func: Any, xs: Any) -> list[float]:
        return evaluate_all(list(xs))

    with bar:
        de = optimize.differential_evolution(
            lambda x: evaluate_all([x])[0], list(zip(lo, hi, strict=True)), seed=seed,
            maxiter=maxiter, popsize=popsize, polish=False, updating="deferred",
            workers=workers, callback=lambda *a, **k: bar.update(1), tol=1e-8,
        )
    x0 = de.x
    if math.isfinite(de.fun):
        span = hi - lo
        simplex = [x0] + [np.clip(x0 + 0.05 * span * np.eye(len(free))[i], lo, hi)
                          if x0[i] + 0.05 * span[i] <= hi[i]
                          else np.clip(x0 - 0.05 * span * np.eye(len(free))[i], lo, hi)
                          for i in range(len(free))]
        nm = optimize.minimize(
            lambda x: evaluate_all([np.clip(x, lo, hi)])[0], x0, method="Nelder-Mead",
            bounds=list(zip(lo, hi, strict=True)),
            options={"initial_simplex": np.array(simplex), "xatol": 1e-5, "fatol": 1e-10,
                     "maxfev": 40 * len(free)},
        )
        if nm.fun < de.fun:
            x0 = np.clip(nm.x, lo, hi)
    best = min((r for r in history if r["stage"] == stage and r["feasible"]),
               key=lambda r: r["value"], default=None)
    if best is None:
        mine = [r for r in history if r["stage"] == stage]
        reasons = sorted({r["reason"] for r in mine})[:3]
        raise ValueError(
            f"no feasible point found in stage {stage!r} ({len(mine)} evaluated); "
            f"reasons include: {reasons}"
        )
    return {n: float(best[n]) for n in ev.params(x0)}, float(best["value"])


def tune(
    kind: str = "fopid",
    objective: str = "ise",
    evaluate: str = "loop",
    variant: str = "exact",
    strategy: str = "sequential",
    bounds: Mapping[str, Any] | None = None,
    constraints: Mapping[str, float] | None = None,
    method: str = "de",
    seed: int | None = 0,
    progress: bool = True,
    executor: Executor | None = None,
    *,
    scenario: Scenario | None = None,
    maxiter: int = 30,
    popsize: int = 10,
) -> TuneResult:
    """Tune the PID or FOPID of the paper for an integral index.

    Parameters
    ----------
    kind : {"pid", "fopid"}, default "fopid"
        Controller to tune.
    objective : {"ise", "iae", "itae", "itse"}, default "ise"
        Index to minimise (:func:`analysis.objectives.objective`).
    evaluate : {"loop", "simulation"}, default "loop"
        Decoupled loop (exact, milliseconds) or full nonlinear simulation.
    variant : str, default "exact"
        Loop variant, or any :data:`uam.paper.VARIANTS` entry for a simulation.
    strategy : {"sequential", "joint"}, default "sequential"
        FOPID only: the paper's PID-then-orders, or all five together.
    bounds : mapping, optional
        ``name -> (lower, upper)``; default :data:`DEFAULT_BOUNDS` (with
        ``mu <= 0.99`` for a simulation: the simulator's FOPID takes ``mu < 1``).
        Equal bounds fix a parameter.
    constraints : mapping, optional
        ``name -> limit`` of :data:`analysis.constraints.CONSTRAINTS`.
    method : {"de"}, default "de"
        Global stage (differential evolution, then Nelder–Mead).
    seed : int, optional
        Seed of the global stage (same seed, same result).
    progress : bool, default True
        tqdm bar per stage (off when stdout is not a terminal).
    executor : concurrent.futures.Executor, optional
        Evaluates each generation's candidates in parallel.
    scenario : Scenario, optional
        Default the paper's.
    maxiter, popsize : int, optional
        Differential-evolution generations and population multiplier.

    Returns
    -------
    TuneResult
        Best parameters, value, history, constraint values and the run there.

    Raises
    ------
    ValueError
        For unknown names, bounds with lower > upper, or when no evaluated point
        is feasible.

    Examples
    --------
    >>> from analysis import tune
    >>> tune("pid", bounds={"kp": (3, 1)})
    Traceback (most recent call last):
    ...
    ValueError: bounds['kp'] has lower > upper: 3.0 > 1.0
    """
    kind = _choice(kind, "kind", ("pid", "fopid"))
    objective = _choice(objective, "objective", OBJECTIVES)
    evaluate = _choice(evaluate, "evaluate", ("loop", "simulation"))
    strategy = _choice(strategy, "strategy", STRATEGIES)
    _choice(method, "method", ("de",))
    if evaluate == "loop" and variant not in LOOP_VARIANTS:
        raise ValueError(
            f"variant must be one of {list(LOOP_VARIANTS)} with evaluate='loop', got {variant!r}"
        )
    _choice(variant, "variant", tuple(paper.VARIANTS))
    for name, value in (("maxiter", maxiter), ("popsize", popsize)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, got {executor!r}")
    sc = PAPER_SCENARIO if scenario is None else scenario
    limits = check_constraints(constraints)
    names5 = ("kp", "ki", "kd", "lam", "mu")
    if evaluate == "simulation" and kind == "fopid" and "mu" not in (bounds or {}):
        bounds = dict(bounds or {}) | {"mu": (DEFAULT_BOUNDS["mu"][0], 0.99)}  # mu < 1 there
    box = _bounds(names5 if kind == "fopid" else names5[:3], bounds)
    common = dict(objective=objective, evaluate=evaluate, variant=variant, scenario=sc,
                  limits=tuple(limits.items()))
    history: list[dict[str, Any]] = []
    opts = dict(seed=seed, maxiter=maxiter, popsize=popsize, executor=executor,
                progress=progress)
    stages = []
    if kind == "pid" or strategy == "sequential":
        pid, value = _stage("pid", names5[:3], {}, box, common, history, "pid", **opts)
        stages.append({"name": "pid", "params": pid, "value": value})
        best = pid
    if kind == "fopid":
        if strategy == "sequential":
            best, value = _stage("fopid", ("lam", "mu"), pid, box, common, history,
                                 "orders", **opts)
            stages.append({"name": "orders", "params": best, "value": value})
        else:
            best, value = _stage("fopid", names5, {}, box, common, history, "joint", **opts)
            stages.append({"name": "joint", "params": best, "value": value})
    import pandas as pd

    table = pd.DataFrame(history)
    final = _Evaluator(kind, tuple(best), (), **common)
    rec = final(np.array(list(best.values())))
    cons = {k: rec[f"c_{k}"] for k in limits}
    paper_rec = _Evaluator(kind, (), tuple(check_params(kind, None).items()), **common)(
        np.zeros(0))
    if evaluate == "simulation":
        run = _simulate(kind, best, variant, sc)
    else:
        run = loop_response(kind, best, variant, sc)
    return TuneResult(
        params=best, value=value, kind=kind, objective=objective, evaluate=evaluate,
        variant=variant, strategy=strategy if kind == "fopid" else "pid", history=table,
        constraints=cons, run=run, stages=stages, paper_value=float(paper_rec["value"]),
    )
