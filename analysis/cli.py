"""The ``fopid-uam`` command line: ``report`` and the subcommands of the uam package.

Examples
--------
>>> from analysis.cli import build_parser
>>> build_parser().parse_args(["report", "--out", "out"]).out
'out'
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

__all__ = ["build_parser", "main", "REPORT_SECTIONS"]

#: Report sections in order, as ``module:function`` names; each function takes the
#: output folder and returns an :class:`analysis.report.Section`.
REPORT_SECTIONS: tuple[str, ...] = (
    "analysis.sections.loop_section:build",
    "analysis.sections.approx_section:build",
    "analysis.sections.uam_section:build",
)


def _load(spec: str) -> Callable:
    module, func = spec.split(":")
    return getattr(importlib.import_module(module), func)


#: sections added by ``fopid-uam report --studies``
STUDY_SECTIONS: tuple[str, ...] = ("analysis.sections.studies_section:build",)


def _run_report(args: argparse.Namespace) -> int:
    from .report import write_report

    specs = REPORT_SECTIONS + (STUDY_SECTIONS if getattr(args, "studies", False) else ())
    builders = [_load(spec) for spec in specs]
    result = write_report(Path(args.out), builders)
    print(f"wrote {result.html} and {result.markdown}")
    return 0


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
    rep.add_argument("--out", default="report", help="output folder (default: report)")
    rep.set_defaults(func=_run_report)
    from uam.cli import add_subcommands

    add_subcommands(sub)
    # tuning, sweeps and the studies (issue #12)
    rep.add_argument("--studies", action="store_true",
                     help="add the tuning and robustness studies (slower)")
    from .tuning_cli import add_subcommands as add_tuning_subcommands

    add_tuning_subcommands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``fopid-uam`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status.

    Examples
    --------
    >>> from analysis.cli import main
    >>> try:
    ...     main(["--help"])
    ... except SystemExit as exc:
    ...     exc.code
    usage: fopid-uam ...
    0
    """
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
