"""Report section "Per-axis loop: stability in the w-plane".

For each loop the closed loop ``T = L/(1 + L)`` is a fractional transfer function
whose denominator, with the commensurate order ``q``, is a polynomial in
``w = s^q`` (:func:`fotf.stability`). Matignon's theorem (1996): ``T`` is stable iff
every root has ``|arg w| > q pi / 2``. The section draws the roots with that sector
shaded (:func:`analysis.loopplots.wplane_plot`), states the verdicts of the open
loop, the closed loop and ``S``, and gives the certificate (the smallest angular
distance of a root to the sector) as a summary cell.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analysis.loop import LoopReport, fmt_value, loop_report, pseudo_polynomial
from analysis.loopplots import wplane_plot
from analysis.loopspec import AxisLoop, paper_loops
from analysis.report import Section, save_figure

__all__ = ["build", "TITLE", "certificate"]

#: section heading
TITLE = "Per-axis loop: stability in the w-plane"


def _poles_text(rep: LoopReport) -> str:
    poles = rep.L.poles()
    others = poles[np.abs(poles) > 1e-12]
    text = f"s = 0 (order {rep.origin_pole_order:g})" if rep.origin_pole_order else ""
    if others.size:
        listed = ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" for p in others)
        text = f"{text}, {listed}" if text else listed
    return text or "none"


def certificate(rep: LoopReport) -> str:
    """Matignon certificate of the closed loop, as one table cell.

    Parameters
    ----------
    rep : LoopReport
        The loop's analysis.

    Returns
    -------
    str
        ``"Matignon margin ... rad (q = ..., n roots in w)"``, the margin being
        ``min |arg w| - q pi / 2`` over the roots (positive: stable).

    Examples
    --------
    >>> from analysis.loop import axis_loop, loop_report
    >>> from analysis.sections.stability_section import certificate
    >>> certificate(loop_report(axis_loop("pid"), "PID"))
    'Matignon margin 1.571 rad (q = 1, 2 roots in w)'
    """
    cl = rep.closed_loop
    approx = ", orders approximated" if cl.approximated else ""
    return (
        f"Matignon margin {cl.min_margin:.4g} rad "
        f"(q = {cl.q:g}, {len(cl.roots_w)} roots in w{approx})"
    )


def _verdicts(rep: LoopReport) -> str:
    ol = rep.open_loop
    cl = rep.closed_loop
    L = rep.L
    lines = [
        f"**{rep.name}**",
        "",
        f"- loop: L(s) = ({pseudo_polynomial(L.num, L.num_orders)}) / "
        f"({pseudo_polynomial(L.den, L.den_orders)}); open-loop poles: {_poles_text(rep)}.",
        f"- open loop (Matignon on L): {'stable' if ol.stable else 'not stable'} — {ol.reason}.",
        f"- closed loop T = L/(1+L), characteristic pseudo-polynomial "
        f"{pseudo_polynomial(rep.T.den, rep.T.den_orders)}: "
        f"**{'stable' if cl.stable else 'unstable'}** — {cl.reason} "
        f"(commensurate order q = {cl.q:.4g}).",
        f"- sensitivity S = 1/(1+L): {'stable' if rep.sensitivity.stable else 'unstable'}; "
        f"Ms = {fmt_value(rep.ms)}, so the Nyquist curve stays at distance "
        f"{fmt_value(1 / rep.ms)} or more from -1.",
    ]
    return "\n".join(lines)


def build(outdir: Path, loops: Sequence[AxisLoop] | None = None) -> Section:
    """Save ``wplane.png`` and return the section.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figure.
    loops : sequence of AxisLoop, optional
        Loops (default: the paper's PID and FOPID around ``1/s``).

    Returns
    -------
    analysis.report.Section
        Title :data:`TITLE`, the verdicts, the figure and the summary cells
        (closed-loop verdict and certificate) of every loop.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from analysis.sections.stability_section import build
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sec = build(Path(d))
    ...     sec.figures[0].name, sec.summary["FOPID"]["closed loop"]
    ('wplane.png', 'stable')
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    loops = list(paper_loops() if loops is None else loops)
    reports = [loop_report(lp.L, lp.name) for lp in loops]
    ncol = min(3, len(reports))
    nrow = math.ceil(len(reports) / ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 5 * nrow), squeeze=False)
    for a, rep in zip(axs.flat, reports, strict=False):
        wplane_plot(rep.closed_loop, ax=a, title=f"{rep.name}, closed loop")
    for a in list(axs.flat)[len(reports):]:
        a.set_visible(False)
    fig.tight_layout()
    path = save_figure(fig, outdir / "wplane.png")
    summary = {
        rep.name: {
            "closed loop": "stable" if rep.closed_loop.stable else "unstable",
            "certificate": certificate(rep),
        }
        for rep in reports
    }
    body = "\n\n".join(_verdicts(rep) for rep in reports)
    text = f"""
Each closed loop T = L/(1 + L) has a characteristic pseudo-polynomial whose orders are
multiples of a commensurate order q; in w = s^q it is an ordinary polynomial, and
Matignon's theorem says T is stable iff every root has |arg w| > qπ/2 (the shaded
sector is the image of the closed right half s-plane; the dashed rays |arg w| = qπ
bound the principal Riemann sheet, beyond which roots are not poles of T). The
certificate in the summary, the Matignon margin, is min |arg w| − qπ/2 over the roots:
the smallest angular distance of a root to the sector (positive: stable).

{body}

![Roots of the characteristic pseudo-polynomials in w, Matignon sector shaded](wplane.png)
"""
    return Section(TITLE, text.strip() + "\n", [path], summary=summary)
