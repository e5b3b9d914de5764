"""Subcommands ``simulate`` and ``table1`` of the ``fopid-uam`` command.

:func:`add_subcommands` registers them on the sub-parsers of the console script
(``analysis.cli``); each sets a ``func`` default that runs it, prints the result
and returns the exit status.

Examples
--------
>>> import argparse
>>> from uam.cli import add_subcommands
>>> parser = argparse.ArgumentParser(prog="fopid-uam")
>>> add_subcommands(parser.add_subparsers(dest="command"))
>>> args = parser.parse_args(["table1", "--variant", "simulink"])
>>> args.variant, args.func.__name__
('simulink', 'run_table1')
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from analysis.output_paths import output_path
from fotf.config import get_default, register_default

from . import paper
from .simulate import SOLVERS

__all__ = ["add_subcommands", "run_simulate", "run_table1"]

#: most time steps ``simulate`` accepts (t_final / dt); a run keeps about
#: _BYTES_PER_STEP bytes per step at its peak (measured with tracemalloc)
register_default("cli.simulate.max_steps", 2_000_000)
_BYTES_PER_STEP = 1400


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from err
    if not np.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def add_subcommands(subparsers: Any) -> None:
    """Register the ``simulate`` and ``table1`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The object returned by ``ArgumentParser.add_subparsers()``.

    Examples
    --------
    >>> import argparse
    >>> from uam.cli import add_subcommands
    >>> parser = argparse.ArgumentParser()
    >>> add_subcommands(parser.add_subparsers())
    >>> parser.parse_args(["simulate", "--controller", "pid"]).controller
    'pid'
    """
    sim = subparsers.add_parser(
        "simulate",
        help="simulate the paper's scenario with the PID or the FOPID",
        description="Simulate §4 of the paper (helix with a +2 m pulse, 60 s).",
    )
    sim.add_argument("--controller", choices=("pid", "fopid"), default="fopid")
    sim.add_argument("--variant", choices=list(paper.VARIANTS), default="exact")
    sim.add_argument(
        "--t-final", type=_positive_float, default=paper.T_FINAL, help="seconds (default 60)"
    )
    sim.add_argument("--dt", type=_positive_float, default=None, help="step (default: variant's)")
    sim.add_argument("--solver", choices=SOLVERS, default=None, help="default: variant's")
    sim.add_argument(
        "--out", default=None, type=output_path("file", (".npz", ".csv")), metavar="FILE",
        help="save t, q, U, h, hd, e to FILE.npz or FILE.csv",
    )
    sim.add_argument(
        "--plot", default=None, type=output_path("folder"), metavar="DIR",
        help="save fig6-8 PNGs into DIR",
    )
    sim.set_defaults(func=run_simulate, parser=sim)

    tab = subparsers.add_parser(
        "table1",
        help="reproduce Table 1 (ISE per axis) beside the paper's",
        description="ISE of the PID and the FOPID per axis, beside the paper's Table 1.",
    )
    tab.add_argument(
        "--variant", choices=list(paper.VARIANTS) + ["all"], default="exact"
    )
    tab.add_argument("--markdown", action="store_true", help="print Markdown tables")
    tab.set_defaults(func=run_table1, parser=tab)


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
    elif path.suffix == ".csv":
        header = ["t"]
        for name, arr in cols.items():
            header += [f"{name}{i}" for i in range(arr.shape[1])]
        data = np.column_stack([t] + list(cols.values()))
        np.savetxt(path, data, delimiter=",", header=",".join(header), comments="")
    else:
        raise ValueError(f"--out must end in .npz or .csv, got {str(path)!r}")


def _fail(args: argparse.Namespace, err: Exception) -> None:
    """Report a rejected option: ``parser.error`` (exit 2) from the command line.

    Called without the sub-parser (``run_simulate`` used as a function) or with
    ``--debug``, the exception is raised as it is (with its traceback).
    """
    parser = getattr(args, "parser", None)
    if parser is None or getattr(args, "debug", False):
        raise err
    parser.error(str(err))


def _check_steps(t_final: float, dt: float) -> None:
    """Refuse a run longer than ``cli.simulate.max_steps`` steps, before allocating it."""
    limit = int(get_default("cli.simulate.max_steps"))
    steps = t_final / dt
    if steps > limit:
        count = f"{steps:.0f}" if steps < 1e10 else f"{steps:.3g}"
        raise ValueError(
            f"--t-final {t_final:.10g} with --dt {dt:.10g} is {count} steps (about "
            f"{steps * _BYTES_PER_STEP / 2**30:.3g} GiB); the limit is {limit} steps "
            f"(about {limit * _BYTES_PER_STEP / 2**30:.2g} GiB, fotf.config default "
            "'cli.simulate.max_steps'): lower --t-final or raise --dt"
        )


def run_simulate(args: argparse.Namespace) -> int:
    """Run the ``simulate`` subcommand: simulate, print the ISE, save.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (``controller``, ``variant``, ``t_final``, ``dt``,
        ``solver``, ``out``, ``plot``).

    Returns
    -------
    int
        Exit status (0).

    Raises
    ------
    ValueError
        If ``--out`` does not end in ``.npz`` or ``.csv``, the run would be longer
        than ``fotf.config`` default ``cli.simulate.max_steps`` steps (checked
        before anything is allocated), or the options are rejected by
        :func:`uam.paper.run` (for example a ``--dt`` that does not divide
        ``--t-final``). When `args` carries the sub-parser (``parser``,
        as set by :func:`add_subcommands`) the message goes through
        ``parser.error`` instead: usage and message on stderr, exit status 2.

    Examples
    --------
    >>> import argparse
    >>> from uam.cli import run_simulate
    >>> ns = argparse.Namespace(controller="pid", variant="simulink", t_final=1.0,
    ...                         dt=None, solver=None, out=None, plot=None)
    >>> run_simulate(ns)  # doctest: +ELLIPSIS
    PID, variant 'simulink', 1 s: ISE x ... y ... z ...
    0
    """
    if args.out is not None and Path(args.out).suffix not in (".npz", ".csv"):
        _fail(args, ValueError(f"--out must end in .npz or .csv, got {args.out!r}"))
    try:
        dt = paper._variant(args.variant).dt if args.dt is None else args.dt
        _check_steps(args.t_final, dt)
    except ValueError as err:
        _fail(args, err)
    try:
        runs = paper.run(args.variant, t_final=args.t_final, dt=args.dt, solver=args.solver)
    except (ValueError, TypeError) as err:  # bad option combination, e.g. --dt 0.3
        _fail(args, err)
    result = runs.pid if args.controller == "pid" else runs.fopid
    ise = paper._ise(result)
    print(
        f"{args.controller.upper()}, variant {args.variant!r}, {args.t_final:g} s: "
        f"ISE x {ise[0]:.4f} y {ise[1]:.4f} z {ise[2]:.4f}"
    )
    # the paths were checked when parsed (analysis.output_paths); what fails now
    # (a full disk, ...) is a runtime error: one line, exit 1 (analysis.cli.main)
    if args.out is not None:
        _save(result, Path(args.out))
        print(f"wrote {args.out}")
    if args.plot is not None:
        from . import plots

        folder = Path(args.plot)
        folder.mkdir(parents=True, exist_ok=True)
        plots.save_paper_figures({"PID": runs.pid, "FOPID": runs.fopid}, folder, dpi=120)
        print(f"wrote fig6.png, fig7.png, fig8.png into {folder}")
    return 0


def run_table1(args: argparse.Namespace) -> int:
    """Run ``table1``: print our Table 1 beside the paper's.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (``variant``: a variant name or ``"all"``; ``markdown``).

    Returns
    -------
    int
        Exit status (0).

    Examples
    --------
    >>> import argparse
    >>> from uam.cli import run_table1
    >>> run_table1(argparse.Namespace(variant="nope", markdown=False))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: variant must be one of ['exact', 'simulink', ...], got 'nope'
    """
    names = list(paper.VARIANTS) if args.variant == "all" else [args.variant]
    for name in names:
        res = paper.table1(name)
        if getattr(args, "markdown", False):
            print(f"Variant `{name}`\n\n{res.to_markdown()}\n")
        else:
            print(res)
            print()
    return 0
