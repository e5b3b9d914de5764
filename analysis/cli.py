"""The ``fopid-uam`` command line: one parser, one error path, one spelling of each option.

Subcommands: ``report``, ``tune``, ``sweep``, ``margins`` and ``lyapunov`` take the
loops as ``--plant EXPR`` (anything :func:`fotf.fotf` parses, delay included) and
``--controller SPEC`` (:mod:`analysis.loopspec`: ``pid:kp=..,ki=..,kd=..``,
``fopid:...,lam=..,mu=..``, ``tid:kt=..,ki=..,kd=..,n=..``,
``leadlag:K=..,a=..,wb=..,wh=..``, ``fotf:EXPR;name=value,...``); without them
they work on the paper's loops. ``simulate`` and ``table1`` run the paper's UAM
(:mod:`uam.paper`). ``identify DATA.csv --model EXPR`` fits a fractional model to
measurements (:func:`fotf.identify`) and prints it as a ``--plant`` expression.

Exit statuses, the same for every subcommand:

* 0: success;
* 1: a computation failed: one line on stderr naming what went wrong, no usage
  text (``--debug``, before or after the subcommand, shows the traceback);
* 2: a usage error or bad input (an option that does not parse, a plant or
  controller that is not valid, a path that cannot be written): the usage and
  one line;
* 130: interrupted.

A subcommand signals bad input by raising :class:`UsageError`; anything else it
raises is a computation error.

Examples
--------
>>> from analysis.cli import build_parser
>>> args = build_parser().parse_args(["report", "--plant", "1/(s+1)", "--controller",
...                                   "pid:kp=2"])
>>> args.plant, args.controller
('1/(s+1)', ['pid:kp=2'])
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from fotf.config import get_default, register_default

from .output_paths import output_path

__all__ = ["UsageError", "build_parser", "main", "objective_point"]

#: most time steps ``simulate`` accepts (t_final / dt); a run keeps about
#: _BYTES_PER_STEP bytes per step at its peak (measured with tracemalloc)
register_default("cli.simulate.max_steps", 2_000_000)
_BYTES_PER_STEP = 1400


class UsageError(ValueError):
    """Bad input on the command line: :func:`main` shows the usage and exits with 2."""


# ------------------------------------------------------------------ option types
def _joined(err: BaseException) -> str:
    """The message of `err` on one line (a parse error's caret lines joined by ``|``)."""
    return " | ".join(line.strip() for line in str(err).splitlines() if line.strip())


def _controller_arg(text: str) -> str:
    from .loopspec import parse_controller

    try:
        parse_controller(text)
    except (TypeError, ValueError) as exc:
        raise argparse.ArgumentTypeError(_joined(exc)) from None
    return text


def _family_or_controller_arg(text: str) -> str:
    """A SPEC, or a bare family name (``pid``, ``fopid``) for tune and sweep."""
    from .loopspec import FAMILIES

    return text if text.strip().lower() in FAMILIES else _controller_arg(text)


def _plant_arg(text: str) -> str:
    import fotf

    try:
        P = fotf.fotf(text)
    except (TypeError, ValueError) as exc:
        raise argparse.ArgumentTypeError(f"plant {text!r}: {_joined(exc)}") from None
    if P.is_zero():
        raise argparse.ArgumentTypeError(f"plant {text!r} is zero: there is no loop")
    return text


def _finite_float(text: str, ok: Callable[[float], bool], expected: str) -> float:
    """`text` as a finite float for which `ok` holds, else argparse's error naming `expected`."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or not ok(value):
        raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
    return value


def _positive_float(text: str) -> float:
    return _finite_float(text, lambda v: v > 0, "a positive number")


def _values(text: str) -> list[float]:
    """``a,b,c`` or ``start:stop:count`` (inclusive, like numpy.linspace)."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            n = int(count)
            if n < 1:
                raise ValueError
            return [float(v) for v in np.round(np.linspace(float(start), float(stop), n), 12)]
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected values a,b,c or start:stop:count, got {text!r}"
        ) from None


def _assignment(kind: str):
    def parse(text: str) -> tuple[str, Any]:
        name, sep, rest = text.partition("=")
        if not sep or not name:
            raise argparse.ArgumentTypeError(f"expected NAME={kind}, got {text!r}")
        if kind == "VALUES":
            return name, _values(rest)
        if kind == "LO:HI":
            lo, sep2, hi = rest.partition(":")
            try:
                return name, (float(lo), float(hi if sep2 else lo))
            except ValueError:
                raise argparse.ArgumentTypeError(f"expected NAME=LO:HI, got {text!r}") from None
        try:
            return name, float(rest)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected NAME=NUMBER, got {text!r}") from None

    parse.__name__ = kind
    return parse


def _loop_options(p: argparse.ArgumentParser, many: bool, what: str,
                  bare: bool = False) -> None:
    p.add_argument(
        "--plant", type=_plant_arg, metavar="EXPR",
        help='plant, e.g. "1/(s^1.5 + 1)" or "exp(-0.2*s)/(s+1)" (default: 1/s, the '
        "kinematic axis of the paper's UAM)",
    )
    p.add_argument(
        "--controller", type=_family_or_controller_arg if bare else _controller_arg,
        metavar="SPEC",
        action="append" if many else "store",
        help='controller, e.g. "fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8", "pid:kp=3,ki=0.1,'
        'kd=1[,N=100]", "tid:kt=..,ki=..,kd=..,n=..", "leadlag:K=..,a=..,wb=..,wh=..", '
        '"fotf:K*s^a/(s^a+p);K=1,a=0.5,p=2"' + ("; repeatable" if many else "")
        + f" (default: {what})",
    )


def _loops(args: argparse.Namespace) -> list:
    """The loops of ``--plant`` and ``--controller``; bad input is a :class:`UsageError`."""
    from .loopspec import parse_loops

    specs = args.controller
    if isinstance(specs, str):
        specs = [specs]
    try:
        return parse_loops(specs, args.plant)
    except (TypeError, ValueError) as err:
        raise UsageError(str(err)) from None


# ------------------------------------------------------------------ report
def _run_report(args: argparse.Namespace) -> int:
    from .loop import controller_name
    from .loopspec import plant_text
    from .report import write_report
    from .sections import select

    t0 = time.perf_counter()
    loops = _loops(args)
    sections = select(loops, paper=args.paper, studies=args.studies)
    builders = [functools.partial(s.load(), loops=loops) for s in sections]
    settings = {
        "controllers": "; ".join(f"{lp.name}: {controller_name(lp.controller)}"
                                 for lp in loops),
        "plant": plant_text(loops),
        "sections": ", ".join(s.name for s in sections),
    }
    result = write_report(
        Path(args.out), builders, settings=settings,
        progress=lambda msg: print(msg, file=sys.stderr, flush=True),
    )
    print(
        f"report written to {result.html.parent.resolve()}/ (index.html, report.md) "
        f"in {time.perf_counter() - t0:.1f} s"
    )
    return 0


# ------------------------------------------------------------------ tune and sweep
@contextlib.contextmanager
def _executor(args: argparse.Namespace) -> Iterator[Executor | None]:
    if args.dask:
        try:
            from distributed import Client
        except ImportError:
            raise UsageError("--dask needs the distributed extra: pip install "
                             "'fopid-uam[distributed]'") from None
        with Client(args.dask) as client:
            yield client.get_executor()
        return
    if args.workers < 0:
        raise UsageError(f"--workers must be >= 0, got {args.workers}")
    if args.workers == 0:
        yield None
        return
    with ProcessPoolExecutor(args.workers) as pool:
        yield pool


def _tuning_target(args: argparse.Namespace) -> Any:
    """What tune and sweep work on: the paper's ``"pid"``/``"fopid"``, or a Loop.

    A bare family name without ``--plant`` is the paper's per-axis loop (variants and
    the simulation apply); a bare family with ``--plant`` is that controller from the
    paper's values around the plant; a full SPEC is that controller, its values the
    starting point (or the fixed values of a sweep).
    """
    from .loop import Loop
    from .paper_runs import paper_loop

    spec = (args.controller or "fopid").strip()
    family = spec.lower()
    if family in ("pid", "fopid") and args.plant is None:
        return family
    try:
        if family in ("pid", "fopid"):
            return paper_loop(family, plant=args.plant)
        from .loopspec import FAMILIES

        if family in FAMILIES:
            raise ValueError(f"--controller {spec!r}: give the {family} parameters as a "
                             f"SPEC ({family}:key=value,...), the starting point")
        from .loopspec import parse_controller
        from .paper_runs import PAPER_PLANT

        return Loop(PAPER_PLANT if args.plant is None else args.plant,
                    parse_controller(spec))
    except (TypeError, ValueError) as err:
        raise UsageError(str(err)) from None


def objective_point(loop: Any, objective_name: str, evaluate: str, variant: str,
                    **params: float) -> dict[str, Any]:
    """One sweep point: the objective (per axis for a simulation) and stability.

    Parameters
    ----------
    loop : analysis.Loop or {"pid", "fopid"}
        As for :func:`analysis.objectives.objective`.
    objective_name, evaluate, variant : str
        As for :func:`analysis.objectives.objective`.
    **params : float
        Controller parameters.

    Returns
    -------
    dict
        ``{objective: value, "stable": bool}`` for the loop;
        ``{objective_x, objective_y, objective_z, "stable"}`` for a simulation.

    Examples
    --------
    >>> from analysis.cli import objective_point
    >>> round(objective_point("fopid", "ise", "loop", "exact", lam=0.1)["ise"], 4)
    0.691
    """
    from uam import SimulationDivergedError

    from .objectives import UnstableLoopError, objective

    try:
        value = objective(loop, params, objective_name, evaluate, variant)
    except (UnstableLoopError, SimulationDivergedError):
        value, stable = math.nan, False
    else:
        stable = True
    if evaluate == "simulation":
        vals = np.broadcast_to(np.asarray(value, dtype=float), (3,))
        out = {f"{objective_name}_{ax}": float(v) for ax, v in zip("xyz", vals, strict=True)}
    else:
        out = {objective_name: float(value)}
    return out | {"stable": stable}


def _write(args: argparse.Namespace, table: Any) -> None:
    from .sweeps import write_table

    if args.out:  # the path was checked when parsed; a failure now is main()'s one line
        print(f"wrote {write_table(table, args.out)}")


def _check_tuning_input(target: Any, args: argparse.Namespace) -> None:
    """Bounds, constraints and grid values refused before any work (a usage error)."""
    from .constraints import check_constraints
    from .objectives import check_params

    def check(name: str, value: float) -> None:
        if isinstance(target, str):
            check_params(target, {name: value})
        else:
            target.with_params(**{name: value})  # names and the class's ranges

    try:
        for name, (lo, hi) in getattr(args, "bounds", []):
            if lo > hi:
                raise ValueError(f"--bounds {name}={lo:g}:{hi:g}: the lower bound is above "
                                 "the upper")
            check(name, lo)
            check(name, hi)
        check_constraints(dict(getattr(args, "constraint", [])))
        for name, values in getattr(args, "grid", []):
            for value in values:
                check(name, value)
        if not isinstance(target, str) and (args.evaluate != "loop" or args.variant != "exact"):
            raise ValueError("--evaluate simulation and --variant are the paper's UAM: use "
                             "--controller pid or fopid without --plant")
    except (TypeError, ValueError) as err:
        raise UsageError(str(err)) from None


def _run_tune(args: argparse.Namespace) -> int:
    from uam import paper

    from .tuning import tune

    target = _tuning_target(args)
    _check_tuning_input(target, args)
    with _executor(args) as ex:  # from here on a failure is a computation error
        res = tune(target, args.objective, args.evaluate, args.variant, args.strategy,
                   bounds=dict(args.bounds), constraints=dict(args.constraint),
                   seed=args.seed, progress=not args.no_progress, executor=ex,
                   maxiter=args.maxiter, popsize=args.popsize)
    print(res)
    if isinstance(target, str):  # the paper's loop: its parameters beside the result
        paper_p = {k: paper.GAINS[k] for k in res.params}
        print("  paper: " + ", ".join(f"{k} = {v:g}" for k, v in paper_p.items()))
    _write(args, res.history)
    return 0


def _run_sweep(args: argparse.Namespace) -> int:
    from .sweeps import SweepError, sweep

    if not args.grid:
        raise UsageError("give at least one --grid NAME=VALUES")
    target = _tuning_target(args)
    _check_tuning_input(target, args)
    func = functools.partial(objective_point, target, args.objective, args.evaluate,
                             args.variant)
    try:
        with _executor(args) as ex:
            table = sweep(func, dict(args.grid), ex, not args.no_progress)
    except SweepError as err:
        _write(args, err.partial)
        raise
    with np.printoptions(precision=6):
        print(table.to_string(float_format=lambda v: f"{v:.5f}"))
    _write(args, table)
    return 0


# ------------------------------------------------------------------ margins and lyapunov
def _run_margins(args: argparse.Namespace) -> int:
    import fotf

    from .lyapunov import certify, exact_matignon

    if args.plant is None:
        raise UsageError("margins needs --plant EXPR (the loop is C P, C = 1 without "
                         "--controller)")
    if args.controller is None and not args.closed_loop:
        G = fotf.fotf(args.plant)
        print(f"G(s) =\n{G}\n")
        target, name = G, "G"
        _print_margins(G, "G as an open loop")
    else:
        from .loop import Loop
        from .loopspec import parse_controller

        try:
            C = 1 if args.controller is None else parse_controller(args.controller)
            loop = Loop(args.plant, C)
            target = loop.T
        except (TypeError, ValueError) as err:
            raise UsageError(f"loop of --plant and --controller: {err}") from None
        print(f"L(s) = C(s) P(s) =\n{loop.L}\n")
        name = "T = L/(1+L)"
        _print_margins(loop.L, "L")
    res = fotf.stability(target)
    test = "Nyquist count" if res.method == "argument principle" and getattr(
        target, "delay", 0) else "Matignon"
    print(f"{test} on {name} (floating point): {res.reason}")
    try:
        print(f"Matignon on {name} (exact): {exact_matignon(target)}")
        print(f"certificate of {name}: {certify(target)}")
    except ValueError as exc:
        print(f"exact route not applicable: {' '.join(str(exc).split())}")
    return 0


def _print_margins(L: Any, what: str) -> None:
    import fotf

    try:
        gm, pm, sm, wpc, wgc, wms = (float(v) for v in fotf.stability_margins(L))
    except (ValueError, ArithmeticError) as exc:
        print(f"margins: not available ({exc})")
        return
    print(f"margins of {what}: gain margin {gm:.6g} (at {wpc:.6g} rad/s), "
          f"phase margin {pm:.6g} deg (at {wgc:.6g} rad/s), stability margin {sm:.6g} "
          f"(at {wms:.6g} rad/s)")


def _run_lyapunov(args: argparse.Namespace) -> int:
    loops = _loops(args)
    if args.controller is None and args.plant is None:
        from .lyapunov import paper_fopid_audit, paper_pid

        print("== The paper's PID argument (eqs. 8-15) ==")
        pid = paper_pid()
        print(pid)
        print(pid.check)
        print("\n== Audit of the FOPID proof (eqs. 16-27) ==")
        print(paper_fopid_audit())
    print("\n== Certificates ==")
    for lp in loops:
        print(f"{lp.name}:", lp.certificate())
    return 0


# ------------------------------------------------------------------ the paper's UAM
def _save(result: Any, path: Path) -> None:
    t = np.asarray(result.t, dtype=float)
    cols = {}
    for name in ("q", "U", "h", "hd", "e"):
        arr = np.asarray(getattr(result, name), dtype=float)
        if arr.ndim == 2 and arr.shape[0] != t.size:
            arr = arr.T
        cols[name] = arr
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".npz":
        np.savez(path, t=t, **cols)
    else:
        header = ["t"]
        for name, arr in cols.items():
            header += [f"{name}{i}" for i in range(arr.shape[1])]
        data = np.column_stack([t] + list(cols.values()))
        np.savetxt(path, data, delimiter=",", header=",".join(header), comments="")


def _check_steps(t_final: float, dt: float) -> None:
    """Refuse a run longer than ``cli.simulate.max_steps`` steps, before allocating it."""
    limit = int(get_default("cli.simulate.max_steps"))
    steps = t_final / dt
    if steps > limit:
        count = f"{steps:.0f}" if steps < 1e10 else f"{steps:.3g}"
        raise UsageError(
            f"--t-final {t_final:.10g} with --dt {dt:.10g} is {count} steps (about "
            f"{steps * _BYTES_PER_STEP / 2**30:.3g} GiB); the limit is {limit} steps "
            f"(about {limit * _BYTES_PER_STEP / 2**30:.2g} GiB, fotf.config default "
            "'cli.simulate.max_steps'): lower --t-final or raise --dt"
        )


def _run_simulate(args: argparse.Namespace) -> int:
    from uam import paper

    dt = paper.VARIANTS[args.variant].dt if args.dt is None else args.dt
    _check_steps(args.t_final, dt)
    try:
        runs = paper.run(args.variant, t_final=args.t_final, dt=args.dt, solver=args.solver)
    except (ValueError, TypeError) as err:  # bad option combination, e.g. --dt 0.3
        raise UsageError(str(err)) from None
    result = runs.pid if args.controller == "pid" else runs.fopid
    ise = np.asarray(result.metrics().ise, dtype=float)
    print(
        f"{args.controller.upper()}, variant {args.variant!r}, {args.t_final:g} s: "
        f"ISE x {ise[0]:.4f} y {ise[1]:.4f} z {ise[2]:.4f}"
    )
    if args.out is not None:  # checked when parsed; a failure now is a runtime error
        _save(result, Path(args.out))
        print(f"wrote {args.out}")
    if args.plot is not None:
        from uam import plots

        folder = Path(args.plot)
        folder.mkdir(parents=True, exist_ok=True)
        plots.save_paper_figures({"PID": runs.pid, "FOPID": runs.fopid}, folder, dpi=120)
        print(f"wrote fig6.png, fig7.png, fig8.png into {folder}")
    return 0


def _nonnegative_float(text: str) -> float:
    return _finite_float(text, lambda v: v >= 0, "a number >= 0")


def _table1_options(args: argparse.Namespace) -> dict[str, Any]:
    """table1's keywords from the command line (the dynamic model's only with --model dynamic)."""
    dynamic = {"inner_bandwidth": args.inner_bandwidth, "payload": args.payload}
    scenario = {"rise_time": args.rise_time, "t_final": args.t_final,
                "amplitude": args.amplitude}
    if args.model == "kinematic":
        given = [f"--{k.replace('_', '-')}" for k, v in (dynamic | scenario).items()
                 if v is not None]
        if given:
            raise UsageError(f"{', '.join(given)}: only with --model dynamic")
        return {}
    return {"model": "dynamic"} | {k: v for k, v in (dynamic | scenario).items()
                                   if v is not None}


def _run_table1(args: argparse.Namespace) -> int:
    from uam import paper

    options = _table1_options(args)
    names = list(paper.VARIANTS) if args.variant == "all" else [args.variant]
    if options and names != ["exact"]:
        raise UsageError(f"--model dynamic runs the 'exact' variant only, got {args.variant!r}")
    for name in names:
        try:
            res = paper.table1(name, **options)
        except (ValueError, TypeError) as err:
            if not options:  # the paper's own table: a failure of the run, not of the user
                raise
            raise UsageError(str(err)) from None  # bad values, e.g. a payload above the rated
        if args.markdown:
            print(f"Variant `{name}`\n\n{res.to_markdown()}\n")
        else:
            print(res)
            print()
    return 0


def _run_dynamic_study(args: argparse.Namespace) -> int:
    from .dynamic_study import dynamic_study, table_rows, verdict

    options = {"bandwidths": args.bandwidths, "payloads": args.payloads,
               "payload_bandwidth": args.payload_bandwidth,
               "gust_bandwidths": [] if args.no_gust else args.gust_bandwidths,
               "amplitude": args.amplitude, "rise_time": args.rise_time,
               "t_final": args.t_final, "dt": args.dt, "tolerance": args.tolerance,
               "progress": not args.no_progress}
    with _executor(args) as ex:
        try:  # bad values are refused before anything runs (a failing run: SweepError)
            st = dynamic_study(executor=ex, **options)
        except (ValueError, TypeError) as err:
            raise UsageError(str(err)) from None
    head, rows = table_rows(st)
    if args.markdown:
        print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
        print("\n".join("| " + " | ".join(r) + " |" for r in rows))
    else:
        for r in rows:
            print("; ".join(f"{h}: {c}" for h, c in zip(head, r, strict=True) if c))
    print()
    print(verdict(st))
    return 0


# ------------------------------------------------------------------ the parser
def _tuning_options(p: argparse.ArgumentParser) -> None:
    from uam import paper

    from .objectives import OBJECTIVES

    p.add_argument("--objective", choices=OBJECTIVES, default="ise")
    p.add_argument("--evaluate", choices=("loop", "simulation"), default="loop")
    p.add_argument("--variant", choices=list(paper.VARIANTS), default="exact")
    p.add_argument("--workers", type=int, default=0,
                   help="worker processes (default 0: this process)")
    p.add_argument("--dask", default=None, metavar="ADDRESS",
                   help="run on a Dask scheduler at ADDRESS (needs fopid-uam[distributed])")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--out", default=None, type=output_path("file", (".csv", ".parquet")),
                   metavar="FILE", help="write the table to FILE.csv or FILE.parquet "
                   "(checked before any work)")


# ------------------------------------------------------------------ identify
def _run_identify(args: argparse.Namespace) -> int:
    import fotf
    from fotf.display import fraction_line

    if args.data is None or args.model is None:
        raise UsageError("identify needs DATA.csv and --model EXPR")
    try:
        if args.domain == "time":
            cols = dict(zip(("time", "input", "output"), args.columns or ("t", "u", "y"),
                            strict=False))
            data = fotf.IdData.from_csv(args.data, **cols)
        else:
            names = args.columns or ("omega", "magnitude", "phase")
            data = fotf.FreqData.from_csv(
                args.data, **dict(zip(("omega", "magnitude", "phase"), names, strict=False)),
                dB=args.dB)
        try:  # a model without names is an initial FOTF: its free structure is fitted
            model: Any = fotf.fotf(args.model)
        except ValueError:
            model = args.model
        fix = args.fix[0] if args.fix in (["exponents"], ["coefficients"]) else args.fix
        res = fotf.identify(data, model, initial=dict(args.initial) or None,
                            bounds=dict(args.bounds) or None, fix=fix or None,
                            global_start=args.global_start, seed=args.seed)
    except (TypeError, ValueError) as err:  # the data or the model as given
        raise UsageError(_joined(err)) from None
    print(res.summary())
    G = res.model
    plant = fraction_line(G.num, G.num_orders, G.den, G.den_orders)
    if G.delay:
        plant = f"exp(-{G.delay!r}*s)*{plant}"
    print(f"\nplant for report, tune and margins: --plant \"{plant}\"")
    if args.plot:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(7, 4.5))
        if data.domain == "time":
            res.plot(ax=fig.add_subplot())
        else:
            res.plot(ax=fig.subplots(2, 1, sharex=True))
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        plt.close(fig)
        print(f"wrote {args.plot}")
    return 0


def _global_start_arg(text: str) -> int | str:
    if text == "de":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number of starts >= 1 or 'de', got "
                                         f"{text!r}")
    return value


def _identify_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("data", nargs="?", help="CSV file with a header line: t,u,y (time) or "
                   "omega,magnitude,phase (frequency; phase in degrees)")
    p.add_argument("--model", metavar="EXPR",
                   help='structure, e.g. "K/(T*s^a+1)" or "K*exp(-L*s)/(s^a+p)" (named '
                   'parameters), or an FOTF without names such as "1/(s^0.5+1)" (all its '
                   "coefficients and orders are fitted)")
    p.add_argument("--domain", choices=("time", "frequency"), default="time")
    p.add_argument("--columns", type=lambda t: t.split(","), metavar="A,B,C",
                   help="column names (default t,u,y or omega,magnitude,phase)")
    p.add_argument("--dB", action="store_true", help="frequency data: magnitude in dB")
    p.add_argument("--initial", action="append", default=[], type=_assignment("NUMBER"),
                   help="NAME=VALUE start value; repeatable (every parameter of EXPR)")
    p.add_argument("--bounds", action="append", default=[], type=_assignment("LO:HI"),
                   help="NAME=LO:HI; repeatable")
    p.add_argument("--fix", action="append", default=[], metavar="NAME",
                   help="hold NAME at its start value (or 'exponents', 'coefficients' for "
                   "an FOTF model); repeatable")
    p.add_argument("--global-start", type=_global_start_arg, default=None, metavar="N|de",
                   help="N random starts or differential evolution over the bounded "
                   "parameters")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plot", default=None, type=output_path("file", (".png", ".pdf", ".svg")),
                   metavar="FILE", help="save data against model to FILE")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``fopid-uam`` command.

    Returns
    -------
    argparse.ArgumentParser
        Parser with one subcommand per job; each sub-parser is its ``parser``
        default (for :func:`main`'s usage errors).

    Examples
    --------
    >>> from analysis.cli import build_parser
    >>> build_parser().parse_args(["tune", "--constraint", "pm=45"]).constraint
    [('pm', 45.0)]
    """
    from uam import paper
    from uam.simulate import SOLVERS

    from .constraints import CONSTRAINTS
    from .tuning import STRATEGIES

    parser = argparse.ArgumentParser(
        prog="fopid-uam",
        description="Fractional-order control: analysis, tuning and certificates of any "
        "loop, and the paper's unmanned aerial manipulator.",
    )
    parser.add_argument("--debug", action="store_true",
                        help="show the full traceback of a failure")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name: str, func: Any, **kw: Any) -> argparse.ArgumentParser:
        p = sub.add_parser(name, **kw)
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show the full traceback of a failure")
        p.set_defaults(func=func, parser=p)
        return p

    rep = add("report", _run_report, help="write the HTML/Markdown report of the loops")
    rep.add_argument("--out", default="report", type=output_path("folder"),
                     help="output folder (default: report)")
    _loop_options(rep, True, "the paper's PID and FOPID")
    rep.add_argument("--paper", action="store_true",
                     help="add the paper's sections (UAM, Table 1, Lyapunov audit) for "
                     "loops that are not the paper's")
    rep.add_argument("--studies", action="store_true",
                     help="add the paper's tuning and robustness studies (slower)")

    tun = add("tune", _run_tune, help="tune a PID/FOPID for ISE, IAE, ITAE or ITSE",
              description="Tune the loop's controller (differential evolution, then "
              "Nelder-Mead) for any plant; for the paper's loop, beside its parameters.")
    _loop_options(tun, False, "fopid: the paper's per-axis loop; a bare pid or fopid with "
                  "--plant starts from the paper's values", True)
    _tuning_options(tun)
    tun.add_argument("--strategy", choices=STRATEGIES, default="sequential")
    tun.add_argument("--bounds", action="append", default=[], type=_assignment("LO:HI"),
                     help="NAME=LO:HI search box (NAME=V fixes it); repeatable")
    tun.add_argument("--constraint", action="append", default=[], type=_assignment("NUMBER"),
                     help=f"NAME=LIMIT with NAME in {list(CONSTRAINTS)}; repeatable")
    tun.add_argument("--seed", type=int, default=0)
    tun.add_argument("--maxiter", type=int, default=30)
    tun.add_argument("--popsize", type=int, default=10)

    swp = add("sweep", _run_sweep, help="sweep the objective over a grid of parameters",
              description="Evaluate the objective on the Cartesian product of --grid "
              "values (other parameters: the SPEC's, or the paper's).")
    _loop_options(swp, False, "fopid: the paper's per-axis loop; a SPEC gives the values "
                  "of the parameters not swept", True)
    _tuning_options(swp)
    swp.add_argument("--grid", action="append", default=[], type=_assignment("VALUES"),
                     help="NAME=a,b,c or NAME=start:stop:count; repeatable")

    mar = add("margins", _run_margins,
              help="margins, Matignon verdict and stability certificate of a loop")
    _loop_options(mar, False, "none: G = the plant itself")
    mar.add_argument("--closed-loop", action="store_true",
                     help="certify the unity-feedback loop L/(1+L) (implied by --controller)")

    lya = add("lyapunov", _run_lyapunov,
              help="the paper's Lyapunov arguments checked, and certificates of the loops")
    _loop_options(lya, True, "the paper's PID and FOPID, with the audit of its proofs")

    sim = add("simulate", _run_simulate,
              help="simulate the paper's scenario with its PID or FOPID",
              description="Simulate §4 of the paper (helix with a +2 m pulse, 60 s).")
    sim.add_argument("--controller", choices=("pid", "fopid"), default="fopid",
                     help="the paper's controller (default fopid)")
    sim.add_argument("--variant", choices=list(paper.VARIANTS), default="exact")
    sim.add_argument("--t-final", type=_positive_float, default=paper.T_FINAL,
                     help="seconds (default 60)")
    sim.add_argument("--dt", type=_positive_float, default=None,
                     help="step (default: variant's)")
    sim.add_argument("--solver", choices=SOLVERS, default=None, help="default: variant's")
    sim.add_argument("--out", default=None, type=output_path("file", (".npz", ".csv")),
                     metavar="FILE", help="save t, q, U, h, hd, e to FILE.npz or FILE.csv")
    sim.add_argument("--plot", default=None, type=output_path("folder"), metavar="DIR",
                     help="save fig6-8 PNGs into DIR")

    ide = add("identify", _run_identify,
              help="identify a fractional model from measured data (time or frequency)",
              description="Fit a fractional transfer function to a CSV of measurements by "
              "least squares on its exact response (fotf.identify); prints the estimates "
              "with 95%% intervals, the fit, and the model as a --plant expression.")
    _identify_options(ide)

    tab = add("table1", _run_table1, help="reproduce Table 1 (ISE per axis) beside the paper's",
              description="ISE of the PID and the FOPID per axis, beside the paper's Table 1.")
    tab.add_argument("--variant", choices=list(paper.VARIANTS) + ["all"], default="exact")
    tab.add_argument("--markdown", action="store_true", help="print Markdown tables")
    tab.add_argument("--model", choices=("kinematic", "dynamic"), default="kinematic",
                     help="kinematic (the paper's set-up, default) or the coupled dynamic "
                     "model with inner loops (uam.dynamics)")
    for flag, kind, metavar, text in (
            ("--inner-bandwidth", _positive_float, "W",
             "inner velocity-loop bandwidth, rad/s (default 5)"),
            ("--payload", _nonnegative_float, "KG", "payload at the end effector, kg (default 0)"),
            ("--rise-time", _nonnegative_float, "S",
             "smooth pulse edges of S seconds instead of the paper's jumps (default 0: jumps)"),
            ("--amplitude", float, "M", "pulse height, m (default the paper's 2)"),
            ("--t-final", _positive_float, "S", "horizon, s (default 60)")):
        tab.add_argument(flag, type=kind, default=None, metavar=metavar,
                         help=f"--model dynamic: {text}")

    from .dynamic_study import AMPLITUDE, RISE_TIME

    dyn = add("dynamic-study", _run_dynamic_study,
              help="Table 1 on the dynamic model against inner-loop bandwidth, payload, gust",
              description="The paper's PID and FOPID on the coupled dynamic model "
              "(analysis.dynamic_study): every point at dt and dt/2, the table and the "
              "verdicts (where the FOPID's advantage holds, shrinks or reverses).")
    dyn.add_argument("--bandwidths", type=_values, default=[2.0, 5.0, 7.0, 10.0, 15.0, 20.0],
                     help="inner-loop bandwidths a,b,c (rad/s; default 2,5,7,10,15,20)")
    dyn.add_argument("--payloads", type=_values, default=[0.1, 0.2],
                     help="payloads a,b (kg; default 0.1,0.2)")
    dyn.add_argument("--payload-bandwidth", type=_positive_float, default=5.0,
                     help="bandwidth of the payload points (default 5)")
    dyn.add_argument("--gust-bandwidths", type=_values, default=[5.0, 10.0],
                     help="bandwidths of the gust points (default 5,10)")
    dyn.add_argument("--no-gust", action="store_true", help="no gust points")
    dyn.add_argument("--amplitude", type=float, default=AMPLITUDE,
                     help=f"pulse height, m (default {AMPLITUDE:g})")
    dyn.add_argument("--rise-time", type=_nonnegative_float, default=RISE_TIME,
                     help=f"pulse edges, s (default {RISE_TIME:g}; 0: the paper's jumps)")
    dyn.add_argument("--t-final", type=_positive_float, default=paper.T_FINAL,
                     help="horizon, s (default 60)")
    dyn.add_argument("--dt", type=_positive_float, default=None,
                     help="coarse step, s (default uam.paper.dynamic_step); also run at dt/2")
    dyn.add_argument("--tolerance", type=_positive_float, default=1.0,
                     help="convergence tolerance, percentage points (default 1)")
    dyn.add_argument("--markdown", action="store_true", help="print a Markdown table")
    dyn.add_argument("--no-progress", action="store_true", help="no progress bar")
    dyn.add_argument("--workers", type=int, default=0,
                     help="worker processes (default 0: this process)")
    dyn.add_argument("--dask", default=None, metavar="ADDRESS",
                     help="run on a Dask scheduler at ADDRESS (needs fopid-uam[distributed])")
    return parser


def _one_line(err: BaseException) -> str:
    """The exception as one line: its type (unless a plain ValueError) and message."""
    message = _joined(err)
    if type(err) in (ValueError, UsageError) and message:
        return message
    name = "out of memory" if isinstance(err, MemoryError) else type(err).__name__
    return f"{name}: {message}" if message else name


def _warning_printer(prog: str) -> Callable[..., None]:
    """A :func:`warnings.showwarning` that prints one line, without the source line."""

    def show(message: Any, category: type, filename: str, lineno: int, file: Any = None,
             line: Any = None) -> None:
        text = " ".join(str(message).split())
        print(f"{prog}: warning: {text}", file=sys.stderr if file is None else file)

    return show


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``fopid-uam`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 1 if a computation failed (one line on stderr
        naming what went wrong; with ``--debug`` the traceback), 130 if
        interrupted.

    Raises
    ------
    SystemExit
        With status 2 for a usage error or bad input (usage and one line), 0 for
        ``--help``.

    Examples
    --------
    >>> from analysis.cli import main
    >>> try:
    ...     main(["--help"])
    ... except SystemExit as exc:
    ...     exc.code
    usage: fopid-uam ...
    0
    >>> import contextlib, io
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     main(["report", "--out", "/proc/fopid-uam-report"])
    Traceback (most recent call last):
    ...
    SystemExit: 2
    >>> print(err.getvalue().splitlines()[-1])  # doctest: +ELLIPSIS
    fopid-uam report: error: argument --out: cannot write '/proc/fopid-uam-report': ...
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    prog = f"{parser.prog} {args.command}"
    try:
        with warnings.catch_warnings():
            if not args.debug:  # a warning is one line too (--debug: Python's own form)
                warnings.showwarning = _warning_printer(prog)
            return int(args.func(args) or 0)
    except UsageError as err:
        if args.debug:
            raise
        args.parser.error(_one_line(err))
    except KeyboardInterrupt:
        if args.debug:
            raise
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # any failure: one line, no traceback (--debug shows it)
        if args.debug:
            raise
        print(f"{prog}: error: {_one_line(err)} (--debug shows the traceback)",
              file=sys.stderr)
        return 1
    return 0  # pragma: no cover  (parser.error exits)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
