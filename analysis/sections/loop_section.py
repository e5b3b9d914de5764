"""Report section "Per-axis loop: exact frequency analysis".

By default it analyses the paper's PID and FOPID axis loops (``kp = 3, ki = 0.1,
kd = 1``, ``lambda = 0.1, mu = 0.8``, plant ``1/s``); ``build(outdir, loops=...)``
takes any :class:`analysis.Loop` list instead (``fopid-uam report
--controller ... --plant ...``). It saves the Bode plot with the crossovers and
margins marked, the Nyquist plot near -1 (unit circle, Ms circle, phase-margin
point) and in full, the Nichols chart and ``|S|``, ``|T|`` with Ms and Mt, and
returns the margins table as Markdown and the margins, Ms/Mt and bandwidth as
summary cells.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

import fotf
from analysis.loop import (
    Loop,
    LoopReport,
    controller_name,
    fmt_angle,
    fmt_value,
    markdown_table,
    one_line,
)
from analysis.loopplots import (
    critical_nyquist_plot,
    margin_bode_plot,
    nichols_chart,
    sensitivity_plot,
)
from analysis.paper_runs import has_paper_loop, loops_heading, paper_loop, paper_loops
from analysis.report import Section, save_figure

__all__ = ["build", "TITLE"]

#: section heading, after the name of the loops (:func:`analysis.paper_runs.loops_heading`)
TITLE = "exact frequency analysis"


def _biproper_remark(rep: LoopReport) -> str:
    kd = abs(rep.L.num[0] / rep.L.den[0]) if rep.L.relative_order() == 0 else 0.0
    text = (
        "The ideal-derivative PID loop is biproper: |L(jω)| → kd as ω → ∞, so its "
        "Nyquist curve ends at L(j∞) = kd instead of the origin."
    )
    if np.isinf(rep.margins.pm) and np.isinf(rep.margins.gm):
        text += (
            f" With kd = {kd:g} it neither crosses |L| = 1 nor the negative real axis at "
            "a finite ω > 0, so python-control's gain and phase margins are both `inf`; "
            f"the informative robustness figure is the sensitivity peak Ms = "
            f"{fmt_value(rep.ms)}"
        )
        if np.isinf(rep.w_ms):
            text += f", the limit 1/(1 + kd) = {fmt_value(1 / (1 + kd))} of |S| as ω → ∞"
        text += "."
    return text


def _table_note(reports: Sequence[LoopReport]) -> str:
    """What an infinite "stability margin" next to a finite Ms means (python-control's
    ``sm`` is a stationary minimum of ``|1 + L|``; without one it is ``inf``)."""
    unbounded = [r for r in reports if np.isinf(r.margins.sm) and np.isfinite(r.ms)]
    if not unbounded:
        return ""
    cases = "; ".join(
        f"{r.name}: Ms = {fmt_value(r.ms)}"
        + (" (at ∞)" if np.isinf(r.w_ms) else f" (at {fmt_value(r.w_ms)} rad/s)")
        + f", distance {fmt_value(1 / r.ms)} to -1"
        for r in unbounded
    )
    return (
        "*Reading the table:* \"stability margin\" is python-control's `sm`, the value of "
        "|1 + L(jω)| at its stationary minimum, the distance of the Nyquist curve to -1 "
        "there; it is ∞ when |1 + L(jω)| has no stationary minimum at a finite ω, which "
        "is not an infinite distance. The distance is then 1/Ms, where Ms = max |S| is a "
        "supremum; \"at ∞\" means a limit as ω → ∞, approached and not reached "
        f"({cases})."
    )


def summary_cells(rep: LoopReport) -> dict[str, str]:
    """Summary-table cells of one loop: margins, Ms/Mt and bandwidth.

    Parameters
    ----------
    rep : LoopReport
        The loop's analysis.

    Returns
    -------
    dict of str to str
        Cells keyed by column name.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.sections.loop_section import summary_cells
    >>> summary_cells(paper_loop("fopid").report())["PM (deg) at ω_gc"]
    '131.77 at 5.832'
    """
    m = rep.margins
    pm = fmt_angle(m.pm) + (f" at {fmt_value(m.wgc)}" if np.isfinite(m.wgc) else "")
    gm = fmt_value(m.gm) + (f" at {fmt_value(m.wpc)}" if np.isfinite(m.wpc) else "")
    return {
        "GM at ω_pc": gm,
        "PM (deg) at ω_gc": pm,
        "Ms / Mt": f"{fmt_value(rep.ms)} / {fmt_value(rep.mt)}",
        "bandwidth (rad/s)": fmt_value(rep.bandwidth),
    }


def _is_paper(loops: Sequence[Loop]) -> bool:
    return [(lp.name, lp.plant, lp.C) for lp in loops] == [
        (lp.name, lp.plant, lp.C) for lp in paper_loops()]


def build(outdir: Path, loops: Sequence[Loop] | None = None) -> Section:
    """Save the frequency views of the loops and return the section.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figures (must exist or be creatable).
    loops : sequence of Loop, optional
        Loops to analyse (default: the paper's PID and FOPID around ``1/s``).

    Returns
    -------
    analysis.report.Section
        Title :data:`TITLE`, Markdown with the margins table and the figures
        ``bode.png``, ``nyquist_critical.png``, ``nyquist.png``, ``nichols.png``,
        ``sensitivity.png``, and the summary cells of every loop.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from analysis.sections.loop_section import build
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sec = build(Path(d))
    ...     sorted(p.name for p in sec.figures), sorted(sec.summary)
    (['bode.png', 'nichols.png', 'nyquist.png', 'nyquist_critical.png', 'sensitivity.png'], \
['FOPID', 'PID'])
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    loops = list(paper_loops() if loops is None else loops)
    if not loops or not all(isinstance(lp, Loop) for lp in loops):
        raise TypeError(f"loops must be a non-empty sequence of analysis.Loop, got {loops!r}")
    reports = [lp.report() for lp in loops]
    omega = np.logspace(-3, 3, 1200)
    figs = {
        "bode.png": margin_bode_plot(reports, omega).figure,
        "nyquist_critical.png": critical_nyquist_plot(reports, omega).figure,
        "nichols.png": nichols_chart(reports, omega).figure,
        "sensitivity.png": sensitivity_plot(reports, omega).figure,
    }
    # python-control refuses '.' in system names: draw with plain names, then label
    nyq = fotf.nyquist_plot(
        [fotf.fotf(r.L, name=f"L{i}") for i, r in enumerate(reports)],
        omega,
        unit_circle=True,
        title="Exact Nyquist: L = C P (ω from 1e-3 to 1e3 rad/s), full view",
    )
    for rep, lines in zip(reports, nyq.lines, strict=True):
        lines[0][0].set_label(rep.name)
    nyq.axes[0, 0].legend(fontsize=8)
    figs = {
        "bode.png": figs["bode.png"],
        "nyquist_critical.png": figs["nyquist_critical.png"],
        "nyquist.png": nyq.figure,
        "nichols.png": figs["nichols.png"],
        "sensitivity.png": figs["sensitivity.png"],
    }  # in the order of the text
    paths = {name: save_figure(fig, outdir / name) for name, fig in figs.items()}

    g = paper_loop("fopid").params if has_paper_loop(loops) else {}
    if _is_paper(loops):
        intro = f"""
Each error axis of the UAM closes, under perfect velocity tracking and J J# = I, the
loop L(s) = C(s)/s (the kinematic plant is an integrator), with the paper's gains
kp = {g["kp"]:g}, ki = {g["ki"]:g}, kd = {g["kd"]:g} and, for the FOPID, λ = {g["lam"]:g},
μ = {g["mu"]:g}. Everything below is computed on the exact response L(jω) (principal
branch), not on a rational approximation; margins follow python-control's conventions
(gain margin as a ratio, `inf` where there is no crossover).
"""
        remark = _biproper_remark(reports[0]) if reports[0].L.relative_order() == 0 else ""
    else:
        listed = "\n".join(f"- {lp.name}: {controller_name(lp.controller)}" for lp in loops)
        intro = f"""
The loops L = C P of the controllers below around the plant P(s) = {one_line(loops[0].plant)}
(unity feedback), computed on the exact response L(jω) (principal branch); margins
follow python-control's conventions (gain margin as a ratio, `inf` where there is no
crossover).

{listed}
"""
        remark = ""
    notes = "\n".join(f"- {r.name}: {n}." for r in reports for n in r.notes)
    text = f"""
{intro.strip()}

{markdown_table(reports)}

{_table_note(reports)}

{remark}

{notes}

### Bode plot with margins

Gain crossover ω_gc (circle on 0 dB, dotted line), phase margin (arrow from -180°),
phase crossover ω_pc and gain margin where they exist (squares, dash-dotted).

![Exact Bode plot of the loops with gain crossover and phase margin marked](bode.png)

### Nyquist plot

Near the critical point: the unit circle, each loop's Ms circle (centre -1, radius
1/Ms: the curve does not enter it) and the phase-margin point L(jω_gc).

![Nyquist plot near -1 with unit circle, Ms circle and phase-margin point](nyquist_critical.png)

The full view (python-control's compression of large magnitudes):

![Full exact Nyquist plot of the loops](nyquist.png)

### Nichols chart

![Nichols chart of the loops with closed-loop contours](nichols.png)

### Sensitivity and complementary sensitivity

![Magnitudes of S and T with Ms and Mt marked](sensitivity.png)
"""
    summary = {r.name: summary_cells(r) for r in reports}
    return Section(
        title=f"{loops_heading(loops)}: {TITLE}",
        markdown=text.strip() + "\n",
        figures=list(paths.values()),
        summary=summary,
    )
