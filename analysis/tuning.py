r"""Tuning of any loop's controller: global search, then local refinement.

:func:`tune` minimises an :func:`analysis.objectives.objective` over box bounds
under :mod:`analysis.constraints`, for any :class:`analysis.Loop` (the controller
gives the family, the parameters and the values of those that are not searched;
``tune("fopid", plant=G)`` is the short form) or for the paper's per-axis loop
(``"pid"``/``"fopid"``, with ``evaluate="simulation"`` for the UAM). The global
stage is differential evolution (R. Storn and K. Price, "Differential evolution - a
simple and efficient heuristic for global optimization over continuous spaces", J.
Global Optim. 11, 1997; :func:`scipy.optimize.differential_evolution`,
``updating="deferred"`` so that a serial run and a run on an executor evaluate the
same points and return the same result), the local stage Nelder–Mead from the best
point (J. A. Nelder and R. Mead, Computer J. 7, 1965) within the bounds. Both are
derivative free, so a candidate that is infeasible (unstable loop, a stability that
cannot be decided, a response that cannot be computed to the stated accuracy, a
violated constraint, a diverged simulation) is simply given the value ``+inf``: it is
recorded in the history with the reason and can never be returned. If no evaluated
point is feasible, :func:`tune` raises.

The objective is over the scenario's horizon (:data:`analysis.objectives.HORIZONS`:
the paper's 60 s, the same as the simulation's), so tuning on the loop and on the
simulation optimise the same number; :attr:`TuneResult.horizon` states it.

Strategies for a FOPID: ``"sequential"`` is the paper's (§4-5): ``kp, ki, kd`` are
tuned first (as a PID, ``lam = mu = 1``), then ``lam, mu`` with those gains fixed;
``"joint"`` tunes all five at once. The stability test (:func:`fotf.stability`)
needs no commensurate order; the candidates' orders are rounded to multiples of
``tuning.order_step`` (0.01, :mod:`fotf.config`) as a time budget (the poles of a
commensurate pseudo-polynomial of degree up to ``stability.max_degree`` cost seconds
each), and the rounded values are what the history records and :func:`tune` returns.
Other families are tuned jointly.

For ``evaluate="simulation"`` the scalar objective is the sum over the three
axes (they are the same loop when the run starts on the trajectory).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize

import fotf
from fotf.config import get_default, register_default
from uam import paper

from .constraints import check_constraints, constraint_values, violations
from .objectives import (
    LOOP_VARIANTS,
    OBJECTIVES,
    Scenario,
    UnstableLoopError,
    _check_scenario,
    _choice,
    _is_loop,
    _loop_variant_for,
    _require_stable,
    _require_stable_loop,
    _simulate,
    _system_objective,
    axis_system,
    check_params,
    check_plant,
    controller_family,
    loop_response,
    loop_system,
)

__all__ = ["DEFAULT_BOUNDS", "STRATEGIES", "TuneResult", "tune"]

#: search box of each parameter when `bounds` does not give one
DEFAULT_BOUNDS = {"kp": (0.1, 10.0), "ki": (0.0, 2.0), "kd": (0.0, 5.0),
                  "lam": (0.01, 1.0), "mu": (0.01, 1.0)}
#: FOPID tuning strategies
STRATEGIES = ("sequential", "joint")
_ORDER = ("kp", "ki", "kd", "lam", "mu")
_FAMILIES = ("pid", "fopid")
#: the controller families of the controller protocol
KNOWN_FAMILIES = ("pid", "fopid", "tid", "fo-lead-lag", "parametric")
#: the tuner's resolution of the orders lam, mu (candidates are rounded to multiples of it;
#: 0 for none): the stability test needs no commensurate order, but the roots of a
#: commensurate pseudo-polynomial of degree up to stability.max_degree cost seconds each
register_default("tuning.order_step", 0.01)
#: errors that make a candidate infeasible (with the reason) instead of stopping a run
_INFEASIBLE = (UnstableLoopError, FloatingPointError, ValueError, ArithmeticError)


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
    loop: Any = None
    order: tuple[str, ...] = _ORDER

    order_step: float = 0.0

    def params(self, x: Any) -> dict[str, float]:
        p = dict(self.fixed)
        p.update({n: float(v) for n, v in zip(self.names, x, strict=True)})
        if self.order_step:
            for n in ("lam", "mu"):
                if n in self.names:
                    p[n] = round(round(p[n] / self.order_step) * self.order_step, 12)
        return {n: p[n] for n in self.order if n in p}

    def _value(self, p: dict[str, float]) -> tuple[float, dict[str, float]]:
        limits = dict(self.limits)
        if self.loop is not None:
            sysm = loop_system(self.loop.with_params(**p))
            _require_stable_loop(sysm)
            value = _system_objective(sysm, self.objective, self.scenario)
            return value, constraint_values(sysm, limits, self.scenario) if limits else {}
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
            _require_stable(sysm)
            value = _system_objective(sysm, self.objective, self.scenario)
        cons = constraint_values(sysm, limits, self.scenario, umax) if limits else {}
        return value, cons

    def __call__(self, x: Any) -> dict[str, Any]:
        p = self.params(x)
        rec: dict[str, Any] = dict(p)
        limits = dict(self.limits)
        try:
            value, cons = self._value(p)
            bad = violations(cons, limits)
            if not math.isfinite(value):
                bad.append(f"{self.objective} is {value}")
        except _INFEASIBLE as exc:
            # unstable, undecided, numerically refused, or outside what a realisation
            # accepts (the simulator's FOPID takes mu < 1): infeasible, reason on record
            value, cons = math.inf, {k: math.nan for k in limits}
            bad = [f"{type(exc).__name__}: {exc}"]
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
        The problem (`kind` is the controller's family).
    horizon : float
        End of the objective's integral, seconds (the scenario's ``t_final``).
    history : pandas.DataFrame
        Every evaluated point, in order: its parameters, ``value`` (what the
        search saw: ``inf`` if infeasible), ``objective`` (the index itself,
        ``inf`` for an unstable loop), ``feasible``, ``reason``, ``c_<name>``
        constraint values and ``stage``.
    constraints : dict
        Constraint values at `params` (those that were imposed).
    run : LoopResponse, uam.SimulationResult or None
        The response at `params` (the loop response for ``evaluate="loop"``), or
        ``None`` if it could not be computed (`notes` says why).
    stages : list of dict
        One entry per stage: ``name``, ``params``, ``value``.
    paper_value : float
        The objective at the starting parameters (the paper's, or the given
        loop's), evaluated the same way; ``nan`` if infeasible there.
    loop : analysis.Loop or None
        The tuned loop (``None`` for the paper's per-axis loop).
    notes : list of str
        What failed after the optimisation (the result is kept).

    Examples
    --------
    >>> from analysis import tune
    >>> res = tune("pid", bounds={"kp": (1, 3), "ki": (0.1, 0.1), "kd": (1, 1)},
    ...            maxiter=3, popsize=4, seed=1, progress=False)
    >>> res.params["kp"], bool(res.history["feasible"].all()), res.horizon
    (3.0, True, 60.0)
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
    horizon: float = math.nan
    loop: Any = None
    notes: list[str] = field(default_factory=list)

    def __str__(self) -> str:
        p = ", ".join(f"{k} = {v:.4g}" for k, v in self.params.items())
        what = self.loop.name if self.loop is not None else self.kind.upper()
        lines = [
            f"{what} tuned for {self.objective.upper()} ({self.evaluate}, variant "
            f"{self.variant!r}, {self.strategy}): {p}",
            f"  {self.objective} over [0, {self.horizon:g}] s = {self.value:.6g} (starting "
            f"parameters: {self.paper_value:.6g}); {len(self.history)} points evaluated",
        ]
        if self.constraints:
            lines.append("  constraints: " + ", ".join(
                f"{k} = {v:.4g}" for k, v in self.constraints.items()))
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)


def _accepted(controller: Any, names: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    """What the controller class accepts for each parameter: ``controller.bounds``
    (the controller protocol), for :class:`fotf.FOPID` (or the paper's kinds) gains
    ``>= 0`` and orders in ``fotf.FOPID.ORDER_RANGE``."""
    own = getattr(controller, "bounds", None)
    if isinstance(own, Mapping):
        return {n: tuple(float(v) for v in own[n]) if n in own else (-math.inf, math.inf)
                for n in names}
    ORDER_RANGE = fotf.FOPID.ORDER_RANGE

    return {n: ORDER_RANGE if n in ("lam", "mu") else (0.0, math.inf) for n in names}


def _bounds(names: tuple[str, ...], bounds: Mapping[str, Any] | None,
            accepted: Mapping[str, tuple[float, float]], start: Mapping[str, float],
            what: str) -> dict[str, tuple]:
    if bounds is not None and not isinstance(bounds, Mapping):
        raise TypeError(f"bounds must map parameter names to (lower, upper), got {bounds!r}")
    given = {} if bounds is None else dict(bounds)
    for name in given:
        if name not in names:
            raise ValueError(f"bounds names must be among {list(names)}, got {name!r}")
    out = {}
    for name in names:
        if name in given:
            pair = given[name]
        elif name in DEFAULT_BOUNDS:
            pair = DEFAULT_BOUNDS[name]
        else:
            pair = _default_box(start[name], accepted[name])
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
        alo, ahi = accepted[name]
        if lo < alo or hi > ahi:
            raise ValueError(
                f"bounds[{name!r}] = ({lo:g}, {hi:g}) is outside what {what} accepts: "
                f"[{alo:g}, {ahi:g}]"
            )
        out[name] = (lo, hi)
    if bounds is None and out and all(lo == hi for lo, hi in out.values()):
        raise ValueError(
            f"bounds: no parameter of {what} has a default search box (every start is "
            f"zero: {out}); give bounds=... with lower < upper for one of {list(names)}"
        )
    return out


def _default_box(value: float, accepted: tuple[float, float]) -> tuple[float, float]:
    """The search box of a parameter without an entry in DEFAULT_BOUNDS: the class's
    whole range when it is finite (an order such as a lead-lag's ``a``), else a decade
    either side of a positive starting value (a gain, a corner frequency, a TID's
    ``n``) inside that range; a zero or negative start keeps its value."""
    lo, hi = accepted
    if math.isfinite(lo) and math.isfinite(hi):
        return lo, hi
    if value > 0:
        return max(lo, value / 10), min(hi, value * 10)
    return value, value


def _mapper(executor: Any) -> Callable:
    if executor is None:
        return map
    if callable(getattr(executor, "map", None)):
        return executor.map
    if callable(executor):
        return executor
    raise TypeError(
        "executor must be map-like: a concurrent.futures.Executor (or any object with a "
        "map(func, iterable) method) or a callable like map, got "
        f"{type(executor).__name__}: {executor!r}"
    )


def _progress(total: int, desc: str, progress: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, disable=not progress or not sys.stdout.isatty())


def _stage(
    ev: Callable[[tuple[str, ...], dict[str, float]], _Evaluator],
    names: tuple[str, ...],
    fixed: dict[str, float],
    box: dict[str, tuple],
    history: list[dict[str, Any]],
    stage: str,
    seed: Any,
    maxiter: int,
    popsize: int,
    mapper: Callable,
    progress: bool,
    polish: bool = True,
) -> tuple[dict[str, float], float]:
    free = tuple(n for n in names if box[n][0] < box[n][1])
    fixed = dict(fixed) | {n: box[n][0] for n in names if n not in free}
    evaluator = ev(free, fixed)
    cache: dict[tuple, float] = {}

    def evaluate_all(xs: list) -> list[float]:
        keys = [tuple(float(v) for v in x) for x in xs]
        todo = [k for k in dict.fromkeys(keys) if k not in cache]
        for key, rec in zip(todo, mapper(evaluator, [np.array(k) for k in todo]),
                            strict=True):
            rec["stage"] = stage
            history.append(rec)
            cache[key] = rec["value"]
        return [cache[k] for k in keys]

    if not free:
        evaluate_all([np.zeros(0)])
    else:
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
        if polish and math.isfinite(de.fun):
            x0, span = de.x, hi - lo
            simplex = [x0] + [np.clip(x0 + 0.05 * span * np.eye(len(free))[i], lo, hi)
                              if x0[i] + 0.05 * span[i] <= hi[i]
                              else np.clip(x0 - 0.05 * span * np.eye(len(free))[i], lo, hi)
                              for i in range(len(free))]
            optimize.minimize(
                lambda x: evaluate_all([np.clip(x, lo, hi)])[0], x0, method="Nelder-Mead",
                bounds=list(zip(lo, hi, strict=True)),
                options={"initial_simplex": np.array(simplex), "xatol": 1e-5,
                         "fatol": 1e-10, "maxfev": 40 * len(free)},
            )
    mine = [r for r in history if r["stage"] == stage]
    best = min((r for r in mine if r["feasible"]), key=lambda r: r["value"], default=None)
    if best is None:
        reasons = sorted({r["reason"] for r in mine})[:3]
        raise ValueError(
            f"no feasible point found in stage {stage!r} ({len(mine)} evaluated); "
            f"reasons include: {reasons}"
        )
    return evaluator.params([best[n] for n in free]), float(best["value"])


def _start(loop: Any, plant: Any) -> tuple[Any, str]:
    """The loop to tune (``None`` for the paper's per-axis loop) and its family."""
    if isinstance(loop, str):
        _choice(loop, "loop", _FAMILIES)
        if plant is None:
            return None, loop
        from .loop import Loop

        g = paper.GAINS
        ctrl = (fotf.FOPID.pid(g["kp"], g["ki"], g["kd"]) if loop == "pid" else
                fotf.FOPID(g["kp"], g["ki"], g["kd"], g["lam"], g["mu"]))
        built = Loop(plant, ctrl)  # its errors name the plant
        check_plant(built.plant)  # an improper plant is refused here, by name
        return built, loop
    if not _is_loop(loop):
        raise TypeError(
            f"loop must be an analysis.Loop or one of {list(_FAMILIES)} (the paper's "
            f"per-axis loop), got {type(loop).__name__}: {loop!r}"
        )
    if plant is not None:
        raise ValueError("plant must not be given with a Loop (the Loop has its plant)")
    family = controller_family(loop.controller)
    check_plant(loop.plant)
    if family == "fixed":
        raise ValueError(
            f"loop {loop.name!r} has a fixed controller without parameters: nothing to tune"
        )
    if family not in KNOWN_FAMILIES:
        raise ValueError(
            f"loop.controller.family must be one of {list(KNOWN_FAMILIES)}, got {family!r}"
        )
    return loop, family


def tune(
    loop: Any = "fopid",
    objective: str = "ise",
    evaluate: str = "loop",
    variant: str = "exact",
    strategy: str = "sequential",
    bounds: Mapping[str, Any] | None = None,
    constraints: Mapping[str, float] | None = None,
    method: str = "de",
    seed: int | None = 0,
    progress: bool = True,
    executor: Any = None,
    *,
    plant: Any = None,
    scenario: Scenario | None = None,
    maxiter: int = 30,
    popsize: int = 10,
    polish: bool = True,
) -> TuneResult:
    """Tune a loop's controller (or the paper's PID or FOPID) for an integral index.

    Parameters
    ----------
    loop : analysis.Loop or {"pid", "fopid"}, default "fopid"
        The loop whose controller is tuned (its family, parameters and the values
        of the parameters that are not searched), or the paper's per-axis loop
        with that controller; with `plant`, that controller (from the paper's
        values) around `plant`.
    objective : {"ise", "iae", "itae", "itse"}, default "ise"
        Index to minimise over the scenario's horizon
        (:func:`analysis.objectives.objective`).
    evaluate : {"loop", "simulation"}, default "loop"
        The loop (exact), or, for the paper's kinds, the full nonlinear simulation.
    variant : str, default "exact"
        The paper's loop variant, or any :data:`uam.paper.VARIANTS` entry for a
        simulation (``"exact"`` for a Loop).
    strategy : {"sequential", "joint"}, default "sequential"
        FOPID only: the paper's PID-then-orders, or all five together.
    bounds : mapping, optional
        ``name -> (lower, upper)`` for any parameter of the controller, inside
        what its class accepts (the FOPID's orders in ``[0, 2]``, gains ``>= 0``);
        default :data:`DEFAULT_BOUNDS` (with ``mu <= 0.99`` for a simulation: the
        simulator's FOPID takes ``mu < 1``); a parameter without an entry there is
        searched over its class's range when that is finite (a lead-lag's order ``a``
        in ``[0, 2]``), else over a decade either side of a positive starting value
        (a TID's ``kt`` and ``n``, a lead-lag's ``K``, ``wb``, ``wh``); a zero start
        keeps its value (a ValueError when that leaves nothing to search). Equal
        bounds fix a parameter.
    constraints : mapping, optional
        ``name -> limit`` of :data:`analysis.constraints.CONSTRAINTS` (PM, GM, Ms,
        peak command, iso-damping).
    method : {"de"}, default "de"
        Global stage (differential evolution, then Nelder–Mead).
    seed : int, optional
        Seed of the global stage (same seed, same result).
    progress : bool, default True
        tqdm bar per stage (off when stdout is not a terminal).
    executor : map-like, optional
        Evaluates each generation's candidates: a
        :class:`concurrent.futures.Executor` (or any object with a ``map(func,
        iterable)`` method, e.g. a Dask client's executor) or a callable like
        :func:`map`.
    plant : optional
        With ``loop="pid"``/``"fopid"``: anything :func:`fotf.fotf` accepts; the
        short form of ``tune(Loop(plant, controller))``.
    scenario : Scenario, optional
        Default the paper's.
    maxiter, popsize : int, optional
        Differential-evolution generations and population multiplier.
    polish : bool, default True
        Refine the best point by Nelder–Mead (at most ``40`` evaluations per free
        parameter).

    Returns
    -------
    TuneResult
        Best parameters, value, horizon, history, constraint values and the run.

    Raises
    ------
    ValueError
        For unknown names, bounds with lower > upper or outside what the class
        accepts, or when no evaluated point is feasible.
    TypeError
        For a `loop`, `scenario` or `executor` of the wrong kind.

    Examples
    --------
    >>> from analysis import tune
    >>> tune("pid", bounds={"kp": (3, 1)})
    Traceback (most recent call last):
    ...
    ValueError: bounds['kp'] has lower > upper: 3.0 > 1.0
    >>> res = tune("pid", plant="1/(s^0.5 + 1)", constraints={"pm": 60}, maxiter=3,
    ...            popsize=4, progress=False)
    >>> bool(res.constraints["pm"] >= 60), res.loop.is_stable()
    (True, True)
    """
    objective = _choice(objective, "objective", OBJECTIVES)
    evaluate = _choice(evaluate, "evaluate", ("loop", "simulation"))
    strategy = _choice(strategy, "strategy", STRATEGIES)
    _choice(method, "method", ("de",))
    sc = _check_scenario(scenario)
    base, kind = _start(loop, plant)
    if base is not None and (evaluate != "loop" or variant != "exact"):
        raise ValueError(
            "evaluate='simulation' and the variants are the paper's UAM: pass loop='pid' "
            f"or 'fopid' without plant (got evaluate={evaluate!r}, variant={variant!r})"
        )
    if evaluate == "loop" and variant not in LOOP_VARIANTS:
        raise ValueError(
            f"variant must be one of {list(LOOP_VARIANTS)} with evaluate='loop', got {variant!r}"
        )
    _choice(variant, "variant", tuple(paper.VARIANTS))
    for name, value in (("maxiter", maxiter), ("popsize", popsize)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    mapper = _mapper(executor)
    limits = check_constraints(constraints)
    if base is not None and base.delay and "umax" in limits:
        raise ValueError(
            f"constraints: umax is not available for a loop with a delay (loop "
            f"{base.name!r}); constrain pm, gm, ms or isodamping"
        )
    if base is None:
        start = check_params(kind, None)
        what = f"the paper's {kind.upper()}"
        accepted = _accepted(None, tuple(start))
        order = _ORDER
    else:
        start = dict(base.params)
        what = f"{type(base.controller).__name__} ({base.name})"
        accepted = _accepted(base.controller, tuple(start))
        order = tuple(start)
    names = tuple(start)
    if evaluate == "simulation" and kind == "fopid" and "mu" not in (bounds or {}):
        bounds = dict(bounds or {}) | {"mu": (DEFAULT_BOUNDS["mu"][0], 0.99)}  # mu < 1 there
    box = _bounds(names, bounds, accepted, start, what)
    step = float(get_default("tuning.order_step"))
    if not (math.isfinite(step) and 0 <= step <= 0.5):
        raise ValueError(f"tuning.order_step must be in [0, 0.5], got {step}")
    common = dict(objective=objective, evaluate=evaluate, variant=variant, scenario=sc,
                  limits=tuple(limits.items()), loop=base, order=order, order_step=step)

    def evaluator(kind_: str) -> Callable[[tuple[str, ...], dict[str, float]], _Evaluator]:
        return lambda free, fixed: _Evaluator(kind_, free, tuple(fixed.items()), **common)

    history: list[dict[str, Any]] = []
    opts = dict(seed=seed, maxiter=maxiter, popsize=popsize, mapper=mapper, progress=progress,
                polish=bool(polish))
    stages = []
    gains = tuple(n for n in names if n not in ("lam", "mu"))
    sequential = kind == "fopid" and strategy == "sequential"
    if sequential:
        unit = {"lam": 1.0, "mu": 1.0}
        pid, value = _stage(evaluator("pid" if base is None else kind), gains,
                            unit if base is not None else {}, box, history, "pid", **opts)
        pid = {n: pid[n] for n in gains}
        stages.append({"name": "pid", "params": pid, "value": value})
        best, value = _stage(evaluator(kind), ("lam", "mu"), pid, box, history, "orders",
                             **opts)
        stages.append({"name": "orders", "params": best, "value": value})
    else:
        name = "pid" if kind == "pid" and base is None else "joint"
        best, value = _stage(evaluator(kind), names, {}, box, history, name, **opts)
        stages.append({"name": name, "params": best, "value": value})
    import pandas as pd

    # after the optimisation nothing may lose the result: failures become notes
    notes: list[str] = []
    cons: dict[str, float] = {k: math.nan for k in limits}
    final = _Evaluator(kind, tuple(best), (), **common)(np.array(list(best.values())))
    if final["feasible"]:
        cons = {k: final[f"c_{k}"] for k in limits}
    else:
        notes.append(f"the re-evaluation at the optimum failed: {final['reason']}")
    start_rec = _Evaluator(kind, (), tuple(start.items()), **common)(np.zeros(0))
    run, tuned = None, None
    try:
        if base is not None:
            tuned = base.with_params(**best)
            run = loop_response(tuned, None, scenario=sc)
        elif evaluate == "simulation":
            run = _simulate(kind, best, variant, sc)
        else:
            run = loop_response(kind, best, variant, sc)
    except Exception as exc:  # noqa: BLE001 - the result is kept, the failure noted
        notes.append(f"the response at the optimum could not be computed: "
                     f"{type(exc).__name__}: {exc}")
    return TuneResult(
        params=best, value=value, kind=kind, objective=objective, evaluate=evaluate,
        variant=variant,
        strategy=strategy if kind == "fopid" else ("pid" if kind == "pid" else "joint"),
        history=pd.DataFrame(history), constraints=cons, run=run, stages=stages,
        paper_value=float(start_rec["value"]) if start_rec["feasible"] else math.nan,
        horizon=float(sc.t_final), loop=tuned, notes=notes,
    )
