"""Report section "closed-loop time responses" of the report's loops.

The closed loop ``T = L/(1 + L)`` of each loop, from the exact fractional time
response (:func:`fotf.step_response` with ``method="laplace"``, the numerical
inverse Laplace transform, exact to about 1e-14 on any time points): the unit step
and the paper's reference pulse (:data:`analysis.paper_runs.PULSE`, by linearity
``A (y_step(t - t_1) - y_step(t - t_2))``, :meth:`analysis.Loop.pulse_response`).
Overshoot and the 2 % settling time are read off the step response
(:func:`step_metrics`, with the exact final value ``T(0)``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import NDArray

import fotf
from analysis.loop import Loop, fmt_value
from analysis.paper_runs import HORIZON, PULSE, loops_heading, paper_loops
from analysis.report import Section, save_figure

__all__ = ["build", "TITLE", "StepMetrics", "step_metrics"]

#: section heading
TITLE = "closed-loop time responses"


_N_POINTS = 3001


@dataclass(frozen=True)
class StepMetrics:
    """Overshoot and settling time of a closed-loop step response.

    Parameters
    ----------
    overshoot : float
        Percent above the final value (0 if the response never exceeds it).
    settling_time : float
        First time after which the response stays within 2 % of the final value
        (``inf`` if it has not settled within the window).
    final_value : float
        ``T(0)``.
    peak : float
        Largest value of the response.

    Examples
    --------
    >>> from analysis.sections.time_section import StepMetrics
    >>> StepMetrics(5.0, 2.0, 1.0, 1.05).overshoot
    5.0
    """

    overshoot: float
    settling_time: float
    final_value: float
    peak: float


def step_metrics(
    t: NDArray[np.float64], y: NDArray[np.float64], final_value: float
) -> StepMetrics:
    """Overshoot and 2 % settling time of a step response.

    The settling time is the first sample time from which the response stays
    within 2 % of `final_value` (``inf`` if it is still outside at the end of the
    window); the overshoot is the excess of the extreme value over `final_value`
    in percent, in the direction of `final_value` (0 if it never exceeds it).
    (:func:`control.step_info` computes the same from data, but fails on a response
    that never reaches 90 % of its final value.)

    Parameters
    ----------
    t, y : ndarray
        Times and response.
    final_value : float
        Exact final value (non-zero).

    Returns
    -------
    StepMetrics
        The metrics.

    Raises
    ------
    ValueError
        If `final_value` is zero or not finite, or `t` and `y` differ in shape.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.sections.time_section import step_metrics
    >>> t = np.linspace(0, 20, 20001)
    >>> m = step_metrics(t, 1 - np.exp(-t), 1.0)     # settles at ln(50) = 3.912
    >>> round(m.settling_time, 3), m.overshoot
    (3.912, 0.0)
    """
    if not (math.isfinite(final_value) and final_value != 0):
        raise ValueError(f"final_value must be finite and non-zero, got {final_value}")
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1 or t.size == 0:
        raise ValueError(f"t and y must be 1-D of the same length, got {t.shape} and {y.shape}")
    outside = np.nonzero(np.abs(y - final_value) > 0.02 * abs(final_value))[0]
    if outside.size == 0:
        settling = float(t[0])
    elif outside[-1] == t.size - 1:
        settling = math.inf
    else:
        settling = float(t[outside[-1] + 1])
    sign = 1.0 if final_value > 0 else -1.0
    excess = float(np.max(sign * (y - final_value))) / abs(final_value)
    return StepMetrics(
        overshoot=100.0 * max(0.0, excess),
        settling_time=settling,
        final_value=float(final_value),
        peak=float(np.max(y)),
    )


def build(outdir: Path, loops: Sequence[Loop] | None = None) -> Section:
    """Save ``step.png`` and ``pulse.png`` and return the section.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figures.
    loops : sequence of Loop, optional
        Loops (default: the paper's PID and FOPID around ``1/s``).

    Returns
    -------
    analysis.report.Section
        Title :data:`TITLE`, the metrics table, the two figures and the summary
        cells (overshoot, settling time) of every loop.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from analysis.sections.time_section import build
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sec = build(Path(d))
    ...     [p.name for p in sec.figures], sec.summary["FOPID"]["settling time (2 %)"]
    (['step.png', 'pulse.png'], '2.04 s')
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    loops = list(paper_loops() if loops is None else loops)
    t = np.linspace(0.0, HORIZON, _N_POINTS)
    fig_s, ax_s = plt.subplots(figsize=(8, 4.5))
    fig_p, (ax_p, ax_e) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    amp, t_on, t_off = PULSE
    r = np.where((t >= t_on) & (t < t_off), amp, 0.0)
    ax_p.plot(t, r, color="0.5", ls="--", lw=1, label="reference")
    rows = [
        "| loop | closed loop | final value T(0) | overshoot (%) | settling time, 2 % (s) "
        "| peak |",
        "|---|---|---|---|---|---|",
    ]
    summary: dict[str, dict[str, str]] = {}
    settle_max = 0.0
    unstable = []
    for k, lp in enumerate(loops):
        c = f"C{k}"
        T = lp.T
        if lp.stability().stable is not True:  # unstable or undecided: not drawn
            unstable.append(lp.name)
            rows.append(f"| {lp.name} | unstable | – | – | – | – |")
            summary[lp.name] = {"overshoot": "unstable", "settling time (2 %)": "unstable"}
            continue
        y = lp.step_response(t).outputs
        m = step_metrics(t, y, T.dcgain())
        settle = "not settled" if math.isinf(m.settling_time) else f"{m.settling_time:.3g}"
        rows.append(
            f"| {lp.name} | stable | {fmt_value(m.final_value)} | {m.overshoot:.3g} "
            f"| {settle} | {m.peak:.4g} |"
        )
        summary[lp.name] = {
            "overshoot": f"{m.overshoot:.3g} %",
            "settling time (2 %)": (
                f"> {HORIZON:g} s" if math.isinf(m.settling_time) else f"{m.settling_time:.3g} s"
            ),
        }
        ax_s.plot(t, y, color=c, label=f"{lp.name}: overshoot {m.overshoot:.3g} %, "
                  f"settling {settle} s")
        if math.isfinite(m.settling_time):
            settle_max = max(settle_max, m.settling_time)
            ax_s.axvline(m.settling_time, color=c, ls=":", lw=1)
        i_peak = int(np.argmax(y))
        ax_s.plot([t[i_peak]], [y[i_peak]], "v", color=c)
        yp = lp.pulse_response(t, *PULSE)
        ax_p.plot(t, yp, color=c, label=lp.name)
        ax_e.plot(t, r - yp, color=c, label=lp.name)
        for band in (0.98, 1.02):
            ax_s.axhline(band * m.final_value, color="0.6", lw=0.7, ls="--")
    ax_s.set_xlim(0, min(HORIZON, max(5.0, 3 * settle_max)))
    ax_s.set_xlabel("t (s)")
    ax_s.set_ylabel("y(t)")
    ax_s.set_title("Closed-loop unit step response (exact), 2 % band dashed")
    ax_s.grid(True, alpha=0.3)
    if ax_s.get_legend_handles_labels()[0]:
        ax_s.legend(fontsize=8, loc="lower right")
    ax_p.set_ylabel("y(t) (m)")
    ax_p.set_title(f"Reference pulse {amp:g} m for {t_on:g} s <= t < {t_off:g} s (exact)")
    ax_e.set_ylabel("e(t) = r - y (m)")
    ax_e.set_xlabel("t (s)")
    for a in (ax_p, ax_e):
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8, loc="upper right")
    fig_s.tight_layout()
    fig_p.tight_layout()
    step_path = save_figure(fig_s, outdir / "step.png")
    pulse_path = save_figure(fig_p, outdir / "pulse.png")
    skipped = (
        f"\n\nNot drawn (closed loop unstable): {', '.join(unstable)}." if unstable else ""
    )
    jumps = []
    for lp in loops:
        T = lp.T
        if lp.name not in unstable and isinstance(T, fotf.FOTF) and T.relative_order() == 0:
            jumps.append(f"{lp.name} (T(∞) = {fmt_value(abs(T.num[0] / T.den[0]))})")
    if jumps:
        skipped += (
            "\n\nBiproper closed loops jump at once by T(∞) times the step: "
            f"{', '.join(jumps)}. In this unity-feedback loop an ideal derivative acts "
            "on the error signal, step included; the paper's law (9) differentiates the "
            "smooth trajectory instead, which is why the Table 1 section finds a larger "
            "PID error after a step than this loop shows."
        )
    reports = {lp.name: lp.report() for lp in loops if lp.name not in unstable}
    bw = ", ".join(f"{n} {fmt_value(r.bandwidth)} rad/s" for n, r in reports.items())
    text = f"""
The closed loops T = L/(1 + L) from the exact fractional time response
(`Loop.step_response`: the numerical inverse Laplace transform, a checked de Hoog
inversion for a loop with a delay; {_N_POINTS} points on 0..{HORIZON:g} s).
Overshoot and settling time (2 % band around the exact final value T(0)) are read off
the step response; "not settled" means still outside the
band at {HORIZON:g} s. For comparison, the -3 dB bandwidths of T: {bw or "–"}.{skipped}

{chr(10).join(rows)}

![Closed-loop step responses with settling times and peaks marked](step.png)

The paper's reference pulse on one axis ({amp:g} m for {t_on:g} s <= t < {t_off:g} s, by
linearity {amp:g} (y_step(t - {t_on:g}) - y_step(t - {t_off:g}))) and the tracking error:

![Closed-loop response to the reference pulse and its error](pulse.png)
"""
    return Section(f"{loops_heading(loops)}: {TITLE}", text.strip() + "\n",
                   [step_path, pulse_path], summary=summary)
