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

import fotf
from analysis.loop import (
    Loop,
    LoopReport,
    NoCertificate,
    fmt_angle,
    fmt_value,
    pseudo_polynomial,
)
from analysis.loopplots import wplane_plot
from analysis.paper_runs import loops_heading, paper_loops
from analysis.report import CONCLUSION, Section, save_figure

__all__ = ["build", "TITLE", "certificate", "conclusion"]

#: section heading
TITLE = "stability in the w-plane"

#: section heading when a loop has a delay
DELAY_TITLE = "stability: w-plane and Nyquist count"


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
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.sections.stability_section import certificate
    >>> certificate(paper_loop("pid").report())
    'Matignon margin 1.571 rad (q = 1, 2 roots in w)'
    """
    cl = rep.closed_loop
    if cl.method == "argument principle":
        count = "undecided" if cl.rhp_zeros is None else str(cl.rhp_zeros)
        return f"Nyquist count (argument principle): {count} closed-loop poles in Re s > 0"
    approx = ", orders approximated" if cl.approximated else ""
    return (
        f"Matignon margin {cl.min_margin:.4g} rad "
        f"(q = {cl.q:g}, {len(cl.roots_w)} roots in w{approx})"
    )


def conclusion(loop: Loop, cert: object) -> str:
    """The one-line conclusion of a loop for the summary table.

    Parameters
    ----------
    loop : analysis.Loop
        The loop.
    cert : analysis.lyapunov.Certificate or analysis.loop.NoCertificate
        Its :meth:`analysis.Loop.certificate`.

    Returns
    -------
    str
        E.g. ``"stable (PM 131.77°, Ms 1), certified (lmi)"``.

    Examples
    --------
    >>> from analysis import Loop
    >>> from analysis.sections.stability_section import conclusion
    >>> lp = Loop("1/(s + 1)", 1)
    >>> conclusion(lp, lp.certificate())
    'stable (PM ∞°, Ms 1), certified (lyapunov)'
    """
    rep = loop.report()
    if rep.closed_loop.stable is None:
        return f"stability undecided ({rep.closed_loop.reason})"
    if not rep.closed_loop.stable:
        return "unstable closed loop: not usable"
    if cert.certified:
        verdict = f"certified ({cert.route})"
    elif isinstance(cert, NoCertificate) and loop.L.delay:
        verdict = "no Lyapunov route (delay): stability by the Nyquist count"
    elif isinstance(cert, NoCertificate):  # e.g. a state dimension beyond the exact routines'
        verdict = ("no Lyapunov route (no pseudo-state realisation, see the certificate): "
                   "stability by fotf.stability, in floating point")
    else:
        verdict = "stability not certified by Lyapunov"
    return f"stable (PM {fmt_angle(rep.margins.pm)}°, Ms {fmt_value(rep.ms)}), {verdict}"


def _verdict_word(stable: bool | None) -> str:
    return "undecided" if stable is None else ("stable" if stable else "unstable")


def _closed_loop_line(rep: LoopReport) -> str:
    cl = rep.closed_loop
    if cl.method == "argument principle":  # a loop with a delay: no pseudo-polynomial
        return (f"- closed loop T = L/(1+L) with the delay {rep.L.delay:g} s, characteristic "
                f"function 1 + L(s) (a quasi-polynomial, infinitely many roots): "
                f"**{_verdict_word(cl.stable)}** — {cl.reason}.")
    return (f"- closed loop T = L/(1+L), characteristic pseudo-polynomial "
            f"{pseudo_polynomial(rep.T.den, rep.T.den_orders)}: "
            f"**{_verdict_word(cl.stable)}** — {cl.reason} "
            f"(commensurate order q = {cl.q:.4g}).")


def _verdicts(rep: LoopReport) -> str:
    ol = rep.open_loop
    L = rep.L
    lines = [
        f"**{rep.name}**",
        "",
        f"- loop: L(s) = ({pseudo_polynomial(L.num, L.num_orders)}) / "
        f"({pseudo_polynomial(L.den, L.den_orders)}); open-loop poles: {_poles_text(rep)}.",
        f"- open loop (Matignon on L): {'stable' if ol.stable else 'not stable'} — {ol.reason}.",
        _closed_loop_line(rep),
        f"- sensitivity S = 1/(1+L): {_verdict_word(rep.sensitivity.stable)}; "
        f"Ms = {fmt_value(rep.ms)}, so the Nyquist curve stays at distance "
        f"{fmt_value(1 / rep.ms)} or more from -1.",
    ]
    return "\n".join(lines)


def build(outdir: Path, loops: Sequence[Loop] | None = None) -> Section:
    """Save ``wplane.png`` and ``rootlocus.png`` and return the section.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figure.
    loops : sequence of Loop, optional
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
    reports = [lp.report() for lp in loops]
    ncol = min(3, len(reports))
    nrow = math.ceil(len(reports) / ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 5 * nrow), squeeze=False)
    for a, rep in zip(axs.flat, reports, strict=False):
        if rep.closed_loop.method == "argument principle":  # delay: no w-plane
            a.axis("off")
            a.text(0.5, 0.5, f"{rep.name}\n(delay {rep.L.delay:g} s: no w-plane;\n"
                   f"{certificate(rep)})", ha="center", va="center", wrap=True, fontsize=9)
            continue
        wplane_plot(rep.closed_loop, ax=a, title=f"{rep.name}, closed loop")
    for a in list(axs.flat)[len(reports):]:
        a.set_visible(False)
    fig.tight_layout()
    path = save_figure(fig, outdir / "wplane.png")
    locus_path, locus_text = _root_locus_figure(outdir, loops, reports)
    certs = [lp.certificate() for lp in loops]
    summary = {
        rep.name: {
            "closed loop": _verdict_word(rep.closed_loop.stable),
            "certificate": certificate(rep),
            CONCLUSION: conclusion(lp, cert),
        }
        for lp, rep, cert in zip(loops, reports, certs, strict=True)
    }
    delay_note = "" if not any(lp.delay for lp in loops) else (
        " A loop with a delay has no such polynomial: 1 + L(s) is a quasi-polynomial with "
        "infinitely many roots, and its verdict is the argument principle on the exact "
        "characteristic function (the Nyquist count of closed-loop poles in Re s > 0)."
    )
    body = "\n\n".join(
        f"{_verdicts(rep)}\n- Lyapunov certificate: {' '.join(str(cert).split())}"
        for rep, cert in zip(reports, certs, strict=True))
    text = f"""
Each closed loop T = L/(1 + L) has a characteristic pseudo-polynomial whose orders are
multiples of a commensurate order q; in w = s^q it is an ordinary polynomial, and
Matignon's theorem says T is stable iff every root has |arg w| > qπ/2 (the shaded
sector is the image of the closed right half s-plane; the dashed rays |arg w| = qπ
bound the principal Riemann sheet, beyond which roots are not poles of T). The
certificate in the summary, the Matignon margin, is min |arg w| − qπ/2 over the roots:
the smallest angular distance of a root to the sector (positive: stable).{delay_note}

{body}

![Roots of the characteristic pseudo-polynomials in w, Matignon sector shaded](wplane.png)

Beside it, the root locus of each loop in w: the roots of D(w) + k N(w) = 0 for
gains k > 0 (the loop at k = 1 is the picture above), drawn with fotf.root_locus_plot,
and the critical gain (fotf.critical_gain) at which a branch first crosses the
Matignon boundary: {locus_text}

![Root loci in w = s^q, Matignon boundary dashed](rootlocus.png)
"""
    title = TITLE if not any(lp.delay for lp in loops) else DELAY_TITLE
    return Section(f"{loops_heading(loops)}: {title}", text.strip() + "\n",
                   [path, locus_path], summary=summary)


def _root_locus_figure(outdir: Path, loops: Sequence[Loop],
                       reports: Sequence[LoopReport]) -> tuple[Path, str]:
    """Save ``rootlocus.png`` (one w-plane root locus per loop) and say the critical gains."""
    ncol = min(3, len(reports))
    nrow = math.ceil(len(reports) / ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 5 * nrow), squeeze=False)
    said = []
    for a, rep in zip(axs.flat, reports, strict=False):
        try:
            if rep.L.delay:
                raise ValueError(f"delay {rep.L.delay:g} s: 1 + k L has no polynomial in w")
            fotf.root_locus_plot(rep.L, plane="w", ax=a, label=rep.name,
                                 title=f"{rep.name}: root locus in w")
            k = fotf.critical_gain(rep.L)
        except ValueError as exc:  # a delay, or no usable commensurate order
            a.axis("off")
            a.text(0.5, 0.5, f"{rep.name}\n(no root locus: {exc})", ha="center",
                   va="center", wrap=True, fontsize=9)
            said.append(f"{rep.name}: no root locus ({exc})")
            continue
        said.append(f"{rep.name}: " + ("none (stable for every k > 0)" if math.isinf(k)
                                       else f"k = {k:.6g}"))
    for a in list(axs.flat)[len(reports):]:
        a.set_visible(False)
    fig.tight_layout()
    return save_figure(fig, outdir / "rootlocus.png"), "; ".join(said) + "."
