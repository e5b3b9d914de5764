"""The ``fopid-uam lyapunov`` and ``fopid-uam margins`` subcommands.

``lyapunov`` prints the paper's PID argument, the audit of its FOPID proof and the
certificates of both closed loops. ``margins "<transfer function>"`` prints, for
any FOTF typed on the command line, its margins as an open loop, Matignon's
verdict (floating point and exact) and the stability certificate (of the system
itself, or of ``L/(1+L)`` with ``--closed-loop``). Bad input prints one line to
stderr and exits with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["add_subcommands"]


def _fail(command: str, message: str) -> int:
    first = " ".join(part.strip() for part in str(message).splitlines() if part.strip())
    print(f"fopid-uam {command}: error: {first}", file=sys.stderr)
    return 2


def _run_lyapunov(args: argparse.Namespace) -> int:
    from analysis.loop import axis_loop
    from uam.paper import GAINS

    from . import certify, paper_fopid_audit, paper_pid

    print("== The paper's PID argument (eqs. 8-15) ==")
    pid = paper_pid()
    print(pid)
    print(pid.check)
    print("\n== Audit of the FOPID proof (eqs. 16-27) ==")
    print(paper_fopid_audit())
    g = dict(GAINS)
    print("\n== Certificates ==")
    print("PID:", certify(loop=axis_loop("pid", g["kp"], g["ki"], g["kd"])))
    print("FOPID:", certify(loop=axis_loop("fopid", **g)))
    return 0


def _run_margins(args: argparse.Namespace) -> int:
    import fotf

    from . import certify, exact_matignon

    try:
        G = fotf.fotf(args.system)
    except (ValueError, TypeError) as exc:
        return _fail("margins", exc)
    print(f"G(s) =\n{G}\n")
    try:
        gm, pm, sm, wpc, wgc, wms = (float(v) for v in fotf.stability_margins(G))
        print(f"margins of G as an open loop: gain margin {gm:.6g} (at {wpc:.6g} rad/s), "
              f"phase margin {pm:.6g} deg (at {wgc:.6g} rad/s), stability margin {sm:.6g} "
              f"(at {wms:.6g} rad/s)")
    except (ValueError, ArithmeticError) as exc:
        print(f"margins: not available ({exc})")
    target = G.feedback(1) if args.closed_loop else G
    name = "T = G/(1+G)" if args.closed_loop else "G"
    try:
        print(f"Matignon on {name} (floating point): {target.stability().reason}")
    except ValueError as exc:
        return _fail("margins", exc)
    try:
        print(f"Matignon on {name} (exact): {exact_matignon(target)}")
        print(f"certificate of {name}: {certify(target)}")
    except ValueError as exc:
        print(f"exact route not applicable: {' '.join(str(exc).split())}")
    return 0


def add_subcommands(subparsers: Any) -> None:
    """Register the ``lyapunov`` and ``margins`` subcommands.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The object returned by ``ArgumentParser.add_subparsers()``.

    Examples
    --------
    >>> import argparse
    >>> from analysis.lyapunov.cli import add_subcommands
    >>> parser = argparse.ArgumentParser()
    >>> add_subcommands(parser.add_subparsers())
    >>> parser.parse_args(["margins", "1/(s^1.5 + 1)"]).system
    '1/(s^1.5 + 1)'
    """
    lya = subparsers.add_parser(
        "lyapunov", help="the paper's Lyapunov arguments checked, and verified certificates")
    lya.set_defaults(func=_run_lyapunov)
    mar = subparsers.add_parser(
        "margins", help="margins, Matignon verdict and stability certificate of an FOTF")
    mar.add_argument("system", help='transfer function, e.g. "1/(s^1.5 + 1)"')
    mar.add_argument("--closed-loop", action="store_true",
                     help="certify the unity-feedback loop G/(1+G) instead of G")
    mar.set_defaults(func=_run_margins)
