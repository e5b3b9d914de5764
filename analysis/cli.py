"""The ``fopid-uam`` command line: ``report`` and the subcommands of the uam package.

No traceback reaches a user: :func:`main` turns a usage error into argparse's
message and exit status 2, and any failure while a subcommand runs into one line on
stderr and exit status 1 (``--debug``, before or after the subcommand, shows the
traceback instead). A subcommand added to :func:`build_parser` inherits both; one
that writes files takes its paths through :func:`analysis.output_paths.output_path`,
so that a path that cannot be written is refused before any work is done.

Examples
--------
>>> from analysis.cli import build_parser
>>> build_parser().parse_args(["report", "--out", "out"]).out
'out'
"""

from __future__ import annotations

import argparse
import functools
import importlib
import inspect
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from .output_paths import output_path

__all__ = ["build_parser", "main", "REPORT_SECTIONS"]

#: Report sections in order, as ``module:function`` names; each function takes the
#: output folder and returns an :class:`analysis.report.Section`.
#: A function with a ``loops`` parameter is given the loops of ``--controller`` and
#: ``--plant`` (:func:`analysis.loopspec.make_loops`).
REPORT_SECTIONS: tuple[str, ...] = (
    "analysis.sections.loop_section:build",
    "analysis.sections.time_section:build",
    "analysis.sections.stability_section:build",
    "analysis.sections.approx_section:build",
    "analysis.sections.uam_section:build",
    "analysis.sections.lyapunov_section:build",
)


def _load(spec: str) -> Callable:
    module, func = spec.split(":")
    return getattr(importlib.import_module(module), func)


#: sections added by ``fopid-uam report --studies``
STUDY_SECTIONS: tuple[str, ...] = ("analysis.sections.studies_section:build",)


def _run_report(args: argparse.Namespace) -> int:
    from .loopspec import make_loops, one_line
    from .report import write_report

    t0 = time.perf_counter()
    loops = make_loops(args.controller, args.plant)
    builders = []
    specs = REPORT_SECTIONS + (STUDY_SECTIONS if getattr(args, "studies", False) else ())
    for spec in specs:
        build = _load(spec)
        if "loops" in inspect.signature(build).parameters:
            build = functools.partial(build, loops=loops)
        builders.append(build)
    settings = {
        "controllers": "; ".join(lp.description for lp in loops),
        "plant": one_line(loops[0].plant),
        "sections": ", ".join(specs),
    }
    result = write_report(
        Path(args.out),
        builders,
        settings=settings,
        progress=lambda msg: print(msg, file=sys.stderr, flush=True),
    )
    print(
        f"report written to {result.html.parent.resolve()}/ (index.html, report.md) "
        f"in {time.perf_counter() - t0:.1f} s"
    )
    return 0


def _controller_arg(text: str) -> str:
    from .loopspec import parse_controller

    try:
        parse_controller(text)
    except (TypeError, ValueError) as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _plant_arg(text: str) -> str:
    from .loopspec import parse_plant

    try:
        parse_plant(text)
    except (TypeError, ValueError) as exc:
        raise argparse.ArgumentTypeError(f"plant {text!r}: {exc}") from None
    return text


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``fopid-uam`` command.

    Returns
    -------
    argparse.ArgumentParser
        Parser with one subcommand per job.

    Examples
    --------
    >>> from analysis.cli import build_parser
    >>> "report" in build_parser().format_help()
    True
    """
    parser = argparse.ArgumentParser(
        prog="fopid-uam",
        description="Fractional-order control of an unmanned aerial manipulator.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    rep = sub.add_parser("report", help="write the HTML/Markdown report")
    rep.add_argument(
        "--out", default="report", type=output_path("folder"),
        help="output folder (default: report)",
    )
    rep.add_argument(
        "--controller",
        action="append",
        type=_controller_arg,
        metavar="SPEC",
        help='controller of the analysed loops, e.g. "fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8" '
        'or "pid:kp=3,ki=0.1,kd=1" (gains left out are 0; N= adds a derivative filter); '
        "repeatable (default: the paper's PID and FOPID)",
    )
    rep.add_argument(
        "--plant",
        type=_plant_arg,
        metavar="EXPR",
        help='plant of the analysed loops, e.g. "1/(s^1.5 + 1)" (default: 1/s, the '
        "kinematic axis of the UAM)",
    )
    rep.set_defaults(func=_run_report)
    from uam.cli import add_subcommands

    add_subcommands(sub)
    from analysis.lyapunov.cli import add_subcommands as add_lyapunov_subcommands

    add_lyapunov_subcommands(sub)
    # tuning, sweeps and the studies (issue #12)
    rep.add_argument("--studies", action="store_true",
                     help="add the tuning and robustness studies (slower)")
    from .tuning_cli import add_subcommands as add_tuning_subcommands

    add_tuning_subcommands(sub)
    parser.add_argument(
        "--debug", action="store_true", help="show the full traceback of a failure"
    )
    seen = set()
    for subparser in sub.choices.values():  # also accepted after the subcommand
        if id(subparser) not in seen:
            seen.add(id(subparser))
            subparser.add_argument(
                "--debug", action="store_true", default=argparse.SUPPRESS,
                help="show the full traceback of a failure",
            )
    return parser


def _one_line(err: BaseException) -> str:
    """The exception as one line: its type (unless a plain ValueError) and message."""
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    message = " | ".join(lines)
    if type(err) is ValueError and message:
        return message
    name = "out of memory" if isinstance(err, MemoryError) else type(err).__name__
    return f"{name}: {message}" if message else name


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``fopid-uam`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 1 if the subcommand failed (one line on stderr
        naming what went wrong; with ``--debug`` the traceback), 130 if interrupted.

    Raises
    ------
    SystemExit
        With status 2 for a usage error (argparse's message), 0 for ``--help``.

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
    if args.debug:
        return int(args.func(args) or 0)
    prog = f"{parser.prog} {args.command}"
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # any failure: one line, no traceback (--debug shows it)
        print(f"{prog}: error: {_one_line(err)} (--debug shows the traceback)",
              file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
