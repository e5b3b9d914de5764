"""Subcommands ``tune`` and ``sweep`` of the ``fopid-uam`` command.

Examples
--------
>>> import argparse
>>> from analysis.tuning_cli import add_subcommands
>>> parser = argparse.ArgumentParser(prog="fopid-uam")
>>> add_subcommands(parser.add_subparsers(dest="command"))
>>> args = parser.parse_args(["sweep", "--grid", "lam=0.1,0.2", "--grid", "mu=0.5:1:3"])
>>> args.grid
[('lam', [0.1, 0.2]), ('mu', [0.5, 0.75, 1.0])]
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import sys
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

import numpy as np

from uam import paper

from .constraints import CONSTRAINTS
from .objectives import OBJECTIVES, UnstableLoopError, check_params, objective
from .output_paths import output_path
from .sweeps import SweepError, sweep, write_table
from .tuning import STRATEGIES, tune

__all__ = ["add_subcommands", "objective_point", "run_sweep", "run_tune"]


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


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--kind", choices=("pid", "fopid"), default="fopid")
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


def add_subcommands(subparsers: Any) -> None:
    """Register the ``tune`` and ``sweep`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The object returned by ``ArgumentParser.add_subparsers()``.

    Examples
    --------
    >>> import argparse
    >>> from analysis.tuning_cli import add_subcommands
    >>> parser = argparse.ArgumentParser()
    >>> add_subcommands(parser.add_subparsers())
    >>> parser.parse_args(["tune", "--constraint", "pm=45"]).constraint
    [('pm', 45.0)]
    """
    tun = subparsers.add_parser(
        "tune", help="tune the PID/FOPID for ISE, IAE, ITAE or ITSE",
        description="Tune the paper's controller (differential evolution, then Nelder-Mead) "
                    "and print the result beside the paper's parameters.",
    )
    _common(tun)
    tun.add_argument("--strategy", choices=STRATEGIES, default="sequential")
    tun.add_argument("--bounds", action="append", default=[], type=_assignment("LO:HI"),
                     help="NAME=LO:HI search box (NAME=V fixes it); repeatable")
    tun.add_argument("--constraint", action="append", default=[], type=_assignment("NUMBER"),
                     help=f"NAME=LIMIT with NAME in {list(CONSTRAINTS)}; repeatable")
    tun.add_argument("--seed", type=int, default=0)
    tun.add_argument("--maxiter", type=int, default=30)
    tun.add_argument("--popsize", type=int, default=10)
    tun.set_defaults(func=run_tune, parser=tun)

    swp = subparsers.add_parser(
        "sweep", help="sweep the objective over a grid of parameters",
        description="Evaluate the objective on the Cartesian product of --grid values "
                    "(other parameters are the paper's).",
    )
    _common(swp)
    swp.add_argument("--grid", action="append", default=[], type=_assignment("VALUES"),
                     required=False, help="NAME=a,b,c or NAME=start:stop:count; repeatable")
    swp.set_defaults(func=run_sweep, parser=swp)


@contextlib.contextmanager
def _executor(args: argparse.Namespace) -> Iterator[Executor | None]:
    if args.dask:
        try:
            from distributed import Client
        except ImportError:
            args.parser.error("--dask needs the distributed extra: pip install "
                              "'fopid-uam[distributed]'")
        with Client(args.dask) as client:
            yield client.get_executor()
        return
    if args.workers < 0:
        args.parser.error(f"--workers must be >= 0, got {args.workers}")
    if args.workers == 0:
        yield None
        return
    with ProcessPoolExecutor(args.workers) as pool:
        yield pool


def objective_point(kind: str, objective_name: str, evaluate: str, variant: str,
                    **params: float) -> dict[str, Any]:
    """One sweep point: the objective (per axis for a simulation) and stability.

    Parameters
    ----------
    kind, objective_name, evaluate, variant : str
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
    >>> from analysis.tuning_cli import objective_point
    >>> round(objective_point("fopid", "ise", "loop", "exact", lam=0.1)["ise"], 4)
    0.691
    """
    from uam import SimulationDivergedError

    try:
        value = objective(kind, params, objective_name, evaluate, variant)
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
    if args.out:  # the path was checked when parsed; a failure now is main()'s one line
        print(f"wrote {write_table(table, args.out)}")


def run_tune(args: argparse.Namespace) -> int:
    """Run ``fopid-uam tune``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        Exit status.

    Examples
    --------
    >>> from analysis.cli import main
    >>> main(["tune", "--kind", "pid", "--bounds", "ki=0.1", "--bounds", "kd=1",
    ...       "--bounds", "kp=1:3", "--maxiter", "2", "--popsize", "3", "--no-progress"])
    ... # doctest: +ELLIPSIS
    PID tuned for ISE (loop, variant 'exact', pid): kp = 3, ki = 0.1, kd = 1
    ...
    0
    """
    try:
        with _executor(args) as ex:
            res = tune(args.kind, args.objective, args.evaluate, args.variant, args.strategy,
                       bounds=dict(args.bounds), constraints=dict(args.constraint),
                       seed=args.seed, progress=not args.no_progress, executor=ex,
                       maxiter=args.maxiter, popsize=args.popsize)
    except (ValueError, TypeError) as err:
        args.parser.error(str(err))
    print(res)
    paper_p = {k: paper.GAINS[k] for k in res.params}
    print("  paper: " + ", ".join(f"{k} = {v:g}" for k, v in paper_p.items()))
    _write(args, res.history)
    return 0


def run_sweep(args: argparse.Namespace) -> int:
    """Run ``fopid-uam sweep``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        Exit status.

    Examples
    --------
    >>> from analysis.cli import main
    >>> main(["sweep", "--grid", "lam=0.1,0.5", "--no-progress"])
              lam     ise  stable
    index
    0     0.10000 0.69100    True
    1     0.50000 0.69722    True
    0
    """
    if not args.grid:
        args.parser.error("give at least one --grid NAME=VALUES")
    func = functools.partial(objective_point, args.kind, args.objective, args.evaluate,
                             args.variant)
    try:
        for name, values in args.grid:
            for value in values:
                check_params(args.kind, {name: value})
        with _executor(args) as ex:
            table = sweep(func, dict(args.grid), ex, not args.no_progress)
    except SweepError as err:
        print(f"fopid-uam: error: {err}", file=sys.stderr)
        _write(args, err.partial)
        return 1
    except (ValueError, TypeError) as err:
        args.parser.error(str(err))
    with np.printoptions(precision=6):
        print(table.to_string(float_format=lambda v: f"{v:.5f}"))
    _write(args, table)
    return 0
