"""The report's loop views, drawn on the exact response with the margins marked.

Every curve is ``L(j omega)``, ``S(j omega)`` or ``T(j omega)`` of a
:class:`analysis.loop.LoopReport` evaluated exactly (principal branch); the marks
(gain and phase crossovers, phase margin, ``Ms``, ``Mt``) are the values the report
computed with :func:`fotf.stability_margins` and :func:`fotf.hinf_norm`, not read
off the sampled curve. Each function takes ``ax=``, returns a
:class:`control.ControlPlot` and never calls ``plt.show()``.

The phase is unwrapped along ``omega`` and shifted by a multiple of 360 degrees so
that it starts in ``(-360, 0]``, the branch on which the phase margin is measured
from -180 degrees.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from typing import Any

import control
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Wedge
from numpy.typing import ArrayLike, NDArray

from fotf import StabilityResult

from .loop import LoopReport, fmt_angle, fmt_value

__all__ = [
    "margin_bode_plot",
    "critical_nyquist_plot",
    "nichols_chart",
    "sensitivity_plot",
    "wplane_plot",
]

_COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]

#: the closed-loop magnitudes (dB) of python-control's Nichols grid
_NICHOLS_MAGS = (-40.0, -20.0, -12.0, -6.0, -3.0, -1.0, -0.5, 0.0, 0.25, 0.5, 1.0, 3.0, 6.0,
                 12.0)


def _omega(omega: ArrayLike | None) -> NDArray[np.float64]:
    if omega is None:
        return np.logspace(-3, 3, 1200)
    w = np.asarray(omega, dtype=float)
    if w.ndim != 1 or w.size < 2 or not np.all(np.isfinite(w) & (w > 0)):
        raise ValueError(f"omega must be a 1-D array of at least 2 frequencies > 0, got {w!r}")
    return w


def _phase_deg(resp: NDArray[np.complex128]) -> NDArray[np.float64]:
    ph = np.degrees(np.unwrap(np.angle(resp)))
    return ph - 360.0 * math.ceil(ph[0] / 360.0)


def _check_reports(reports: Any) -> list[LoopReport]:
    items = [reports] if isinstance(reports, LoopReport) else list(reports)
    if not items or not all(isinstance(r, LoopReport) for r in items):
        raise TypeError(f"reports must be LoopReport objects, got {reports!r}")
    return items


def _axes(ax: Any, shape: tuple[int, int], figsize: tuple[float, float], **kw: Any):
    if ax is not None:
        return np.asarray(ax).reshape(shape)
    _, axs = plt.subplots(*shape, figsize=figsize, squeeze=False, **kw)
    return axs


def margin_bode_plot(
    reports: LoopReport | Sequence[LoopReport],
    omega: ArrayLike | None = None,
    ax: Any = None,
) -> control.ControlPlot:
    """Bode plot of the loops with gain/phase crossovers and margins marked.

    Parameters
    ----------
    reports : LoopReport or sequence of LoopReport
        Loops to draw (:func:`analysis.loop.loop_report`).
    omega : array_like, optional
        Frequencies in rad/s (default ``logspace(-3, 3, 1200)``).
    ax : array of two matplotlib.axes.Axes, optional
        Magnitude and phase axes.

    Returns
    -------
    control.ControlPlot
        Lines ``[[mag, phase], ...]`` per loop, the axes ``(2, 1)`` and the figure.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.loopplots import margin_bode_plot
    >>> cplt = margin_bode_plot([paper_loop("fopid").report()])
    >>> cplt.axes.shape, [t.get_text()[:12] for t in cplt.axes[1, 0].texts if t.get_text()]
    ((2, 1), ['PM = 131.77°'])
    """
    reps = _check_reports(reports)
    w = _omega(omega)
    axs = _axes(ax, (2, 1), (8, 6.5), sharex=True)
    am, ap = axs[0, 0], axs[1, 0]
    lines = []
    for k, rep in enumerate(reps):
        c = _COLORS[k % len(_COLORS)]
        resp = np.asarray(rep.L(1j * w), dtype=complex)
        mag = 20 * np.log10(np.abs(resp))
        ph = _phase_deg(resp)
        m = rep.margins
        pm = fmt_angle(m.pm) + ("°" if math.isfinite(m.pm) else "")
        label = f"{rep.name}: PM {pm}, GM {fmt_value(m.gm)}"
        lm, = am.semilogx(w, mag, color=c, label=label)
        lp, = ap.semilogx(w, ph, color=c)
        lines.append([lm, lp])
        if math.isfinite(m.wgc):
            p_gc = float(np.interp(np.log(m.wgc), np.log(w), ph))
            base = p_gc - m.pm
            am.plot([m.wgc], [0.0], "o", color=c)
            for a in (am, ap):
                a.axvline(m.wgc, color=c, ls=":", lw=1)
            ap.axhline(base, color="0.5", lw=0.8, ls="--")
            ap.annotate("", xy=(m.wgc, p_gc), xytext=(m.wgc, base),
                        arrowprops=dict(arrowstyle="<->", color=c))
            # labels of neighbouring loops are staggered along the arrow
            ap.text(m.wgc * 1.15, base + (p_gc - base) * (0.5 - 0.22 * (k % 3)),
                    f"PM = {fmt_angle(m.pm)}°\nω_gc = {fmt_value(m.wgc)} rad/s",
                    color=c, fontsize=8, va="center")
        if math.isfinite(m.wpc):
            g_pc = float(np.interp(np.log(m.wpc), np.log(w), mag))
            ap.plot([m.wpc], [float(np.interp(np.log(m.wpc), np.log(w), ph))], "s", color=c)
            for a in (am, ap):
                a.axvline(m.wpc, color=c, ls="-.", lw=1)
            am.annotate("", xy=(m.wpc, g_pc), xytext=(m.wpc, 0.0),
                        arrowprops=dict(arrowstyle="<->", color=c))
            am.text(m.wpc * 1.15, g_pc * (0.5 - 0.22 * (k % 3)),
                    f"GM = {fmt_value(20 * math.log10(m.gm))} dB\nω_pc = {fmt_value(m.wpc)} rad/s",
                    color=c, fontsize=8, va="center")
    am.axhline(0.0, color="0.5", lw=0.8, ls="--")
    am.set_ylabel("|L(jω)| (dB)")
    ap.set_ylabel("arg L(jω) (deg)")
    ap.set_xlabel("ω (rad/s)")
    for a in (am, ap):
        a.grid(True, which="both", alpha=0.3)
    am.legend(fontsize=8, loc="best")
    am.set_title("Bode plot of L(jω) (exact) with crossovers and margins")
    fig = am.figure
    fig.tight_layout(h_pad=1.5)  # the end tick labels of the two axes do not touch
    return control.ControlPlot(np.array(lines, dtype=object), axs, fig)


def critical_nyquist_plot(
    reports: LoopReport | Sequence[LoopReport],
    omega: ArrayLike | None = None,
    ax: Any = None,
    radius: float = 2.0,
) -> control.ControlPlot:
    """Nyquist curve near -1: unit circle, ``Ms`` circle and phase-margin point.

    The curve ``L(j omega)`` is solid, its mirror ``L(-j omega)`` dashed. The ``Ms``
    circle (centre -1, radius ``1/Ms``) is the largest disc around -1 the curve
    does not enter; the phase-margin point is ``L(j omega_gc)`` on the unit circle.

    Parameters
    ----------
    reports : LoopReport or sequence of LoopReport
        Loops to draw.
    omega : array_like, optional
        Frequencies in rad/s (default ``logspace(-3, 3, 1200)``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    radius : float, optional
        Half-width of the window around -1 (default 2).

    Returns
    -------
    control.ControlPlot
        Lines ``[[curve, mirror], ...]`` per loop.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.loopplots import critical_nyquist_plot
    >>> cplt = critical_nyquist_plot(paper_loop("fopid").report())
    >>> tuple(float(x) for x in cplt.axes[0, 0].get_xlim())
    (-3.0, 1.5)
    """
    reps = _check_reports(reports)
    w = _omega(omega)
    if not (isinstance(radius, (int, float)) and math.isfinite(radius) and radius > 0):
        raise ValueError(f"radius must be a finite number > 0, got {radius!r}")
    axs = _axes(ax, (1, 1), (10, 6.5))
    a = axs[0, 0]
    theta = np.linspace(0, 2 * np.pi, 361)
    a.plot(np.cos(theta), np.sin(theta), color="0.5", ls="--", lw=0.8, label="unit circle")
    a.plot([-1], [0], "r+", ms=12, mew=2)
    lines = []
    for k, rep in enumerate(reps):
        c = _COLORS[k % len(_COLORS)]
        resp = np.asarray(rep.L(1j * w), dtype=complex)
        l1, = a.plot(resp.real, resp.imag, color=c, label=f"{rep.name}")
        l2, = a.plot(resp.real, -resp.imag, color=c, ls="--", lw=0.8)
        lines.append([l1, l2])
        if math.isfinite(rep.ms) and rep.ms > 0:
            r = 1.0 / rep.ms
            a.plot(-1 + r * np.cos(theta), r * np.sin(theta), color=c, ls=":", lw=1.5,
                   label=f"{rep.name}: Ms = {fmt_value(rep.ms)} (distance {fmt_value(r)} to -1)")
        m = rep.margins
        if math.isfinite(m.wgc):
            p = complex(rep.L(1j * m.wgc))
            a.plot([p.real], [p.imag], "o", color=c,
                   label=f"{rep.name}: PM = {fmt_angle(m.pm)}° at ω = {fmt_value(m.wgc)}")
            a.plot([0, p.real], [0, p.imag], color=c, lw=0.8)
            a.plot([0, -1], [0, 0], color="0.3", lw=0.8)
    a.set_xlim(-1 - radius, max(1.5, -1 + radius))
    a.set_ylim(-radius, radius)
    a.set_aspect("equal")
    a.grid(True, alpha=0.3)
    a.set_xlabel("Re L(jω)")
    a.set_ylabel("Im L(jω)")
    a.set_title("Nyquist plot near the critical point -1 (exact)")
    # below the axes, as the Nichols chart's: beside them, long loop names pushed the
    # legend past the figure's edge and the axes' tick labels off its other side
    a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    fig = a.figure
    fig.tight_layout()
    return control.ControlPlot(np.array(lines, dtype=object), axs, fig)


def nichols_chart(
    reports: LoopReport | Sequence[LoopReport],
    omega: ArrayLike | None = None,
    ax: Any = None,
) -> control.ControlPlot:
    """Nichols chart of the loops with the crossover points marked.

    Parameters
    ----------
    reports : LoopReport or sequence of LoopReport
        Loops to draw.
    omega : array_like, optional
        Frequencies in rad/s (default ``logspace(-3, 3, 1200)``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.

    Returns
    -------
    control.ControlPlot
        One line per loop.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.loopplots import nichols_chart
    >>> cplt = nichols_chart(paper_loop("fopid").report())
    >>> cplt.axes[0, 0].get_xlabel()
    'arg L(jω) (deg)'
    """
    reps = _check_reports(reports)
    w = _omega(omega)
    axs = _axes(ax, (1, 1), (8, 6))
    a = axs[0, 0]
    lines = []
    data = []
    for rep in reps:
        resp = np.asarray(rep.L(1j * w), dtype=complex)
        data.append((20 * np.log10(np.abs(resp)), _phase_deg(resp)))
    all_ph = np.concatenate([d[1] for d in data])
    all_mag = np.concatenate([d[0] for d in data])
    lo = min(-270.0, 45 * math.floor(all_ph.min() / 45))
    hi = max(0.0, 45 * math.ceil(all_ph.max() / 45))
    a.set_xlim(lo, hi)
    a.set_ylim(max(-40.0, float(all_mag.min()) - 5), min(40.0, float(all_mag.max()) + 5))
    # python-control's grid (it sets the limits; its default list repeats -40 dB). Its
    # phase labels sit on the lowest contour, as the label of that contour does at 0°:
    # they go below it, in a strip added at the bottom
    *_, phase_labels = control.nichols_grid(cl_mags=np.array(_NICHOLS_MAGS), ax=a)
    for label in phase_labels:
        label.set_verticalalignment("top")
        label.set_y(label.get_position()[1] - 1.5)  # dB: clear of the contour label
    a.set_ylim(min(_NICHOLS_MAGS) - 8.0, a.get_ylim()[1])
    for k, (rep, (mag, ph)) in enumerate(zip(reps, data, strict=True)):
        c = _COLORS[k % len(_COLORS)]
        m = rep.margins
        # the phase margin goes in the legend: next to the marks, the labels of loops
        # with nearby crossovers would overlap
        pm = f"PM = {fmt_angle(m.pm)}°" if math.isfinite(m.pm) else "no gain crossover"
        line, = a.plot(ph, mag, color=c, lw=1.8, label=f"{rep.name}: {pm}")
        lines.append(line)
        if math.isfinite(m.wgc):
            p_gc = float(np.interp(np.log(m.wgc), np.log(w), ph))
            a.plot([p_gc], [0.0], "o", color=c)
        if math.isfinite(m.wpc):
            g_pc = float(np.interp(np.log(m.wpc), np.log(w), mag))
            a.plot([-180.0], [g_pc], "s", color=c)
    a.plot([-180], [0], "r+", ms=12, mew=2)
    a.set_xlabel("arg L(jω) (deg)")
    a.set_ylabel("|L(jω)| (dB)")
    a.set_title("Nichols chart (exact), closed-loop |T| contours dotted")
    # below the axes: inside, it covers the contour labels at the right edge, and at
    # the side long names would narrow the chart until its phase labels collide
    a.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1))
    fig = a.figure
    fig.tight_layout()
    return control.ControlPlot(np.array(lines, dtype=object), axs, fig)


def sensitivity_plot(
    reports: LoopReport | Sequence[LoopReport],
    omega: ArrayLike | None = None,
    ax: Any = None,
) -> control.ControlPlot:
    """``|S(j omega)|`` and ``|T(j omega)|`` with ``Ms`` and ``Mt`` marked.

    A peak that is a limit ``omega -> inf`` (``w_ms = inf``) is drawn as a
    horizontal line at its value.

    Parameters
    ----------
    reports : LoopReport or sequence of LoopReport
        Loops to draw.
    omega : array_like, optional
        Frequencies in rad/s (default ``logspace(-3, 3, 1200)``).
    ax : array of two matplotlib.axes.Axes, optional
        Axes for ``|S|`` and ``|T|``.

    Returns
    -------
    control.ControlPlot
        Lines ``[[S, T], ...]`` per loop, axes ``(1, 2)``.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> from analysis.loopplots import sensitivity_plot
    >>> cplt = sensitivity_plot(paper_loop("fopid").report())
    >>> cplt.axes.shape
    (1, 2)
    """
    reps = _check_reports(reports)
    w = _omega(omega)
    axs = _axes(ax, (1, 2), (11, 4.5), sharey=True)
    a_s, a_t = axs[0, 0], axs[0, 1]
    lines = []
    for k, rep in enumerate(reps):
        c = _COLORS[k % len(_COLORS)]
        pair = []
        for a, sys, peak, w_peak, name in (
            (a_s, rep.S, rep.ms, rep.w_ms, "Ms"),
            (a_t, rep.T, rep.mt, rep.w_mt, "Mt"),
        ):
            mag = 20 * np.log10(np.abs(np.asarray(sys(1j * w), dtype=complex)))
            db = 20 * math.log10(peak)
            # where the peak is goes in the legend, not next to the mark: two loops'
            # peaks at the same height would put their labels on top of each other
            at = f"ω = {fmt_value(w_peak)} rad/s" if math.isfinite(w_peak) else "ω → ∞"
            label = f"{rep.name}: {name} = {fmt_value(peak)} ({fmt_value(db)} dB) at {at}"
            line, = a.semilogx(w, mag, color=c, label=label)
            pair.append(line)
            if math.isfinite(w_peak):
                a.plot([w_peak], [20 * math.log10(peak)], "o", color=c)
            elif math.isfinite(peak):
                a.axhline(20 * math.log10(peak), color=c, ls=":", lw=1)
        lines.append(pair)
    a_s.set_title("|S(jω)| = |1/(1 + L)|")
    a_t.set_title("|T(jω)| = |L/(1 + L)|")
    a_s.set_ylabel("magnitude (dB)")
    for a in (a_s, a_t):
        a.axhline(0.0, color="0.5", lw=0.8, ls="--")
        a.set_xlabel("ω (rad/s)")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7, loc="lower center")
    fig = a_s.figure
    fig.tight_layout(w_pad=2.0)  # the end tick labels of the two axes do not touch
    return control.ControlPlot(np.array(lines, dtype=object), axs, fig)


def wplane_plot(
    result: StabilityResult, ax: Any = None, title: str = "closed loop"
) -> control.ControlPlot:
    """Roots of the pseudo-polynomial in ``w = s^q`` and Matignon's sector.

    The shaded sector ``|arg w| < q pi / 2`` is the image of the closed right half
    s-plane: the system is stable iff no root lies in it (Matignon 1996). The
    dashed rays ``|arg w| = q pi`` bound the principal sheet; roots beyond them are
    not poles of the function evaluated on the principal branch.

    Parameters
    ----------
    result : fotf.StabilityResult
        From :func:`fotf.stability` (``roots_w``, ``q``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    title : str, optional
        Name of the system, used in the title.

    Returns
    -------
    control.ControlPlot
        The roots' scatter as the only line.

    Examples
    --------
    >>> import fotf
    >>> from analysis.loopplots import wplane_plot
    >>> res = fotf.fotf("1/(s^1.1 + s^0.9 + 3*s^0.1 + 0.1)").stability()
    >>> cplt = wplane_plot(res, title="FOPID")
    >>> len(cplt.lines[0].get_xdata())
    11
    """
    if not isinstance(result, StabilityResult):
        raise TypeError(f"result must be a fotf.StabilityResult, got {result!r}")
    axs = _axes(ax, (1, 1), (5.5, 5.5))
    a = axs[0, 0]
    roots = np.asarray(result.roots_w, dtype=complex)
    q = result.q
    big = float(np.abs(roots).max()) if roots.size else 1.0
    R = 1.25 * (big if big > 0 else 1.0)
    half = math.degrees(q * math.pi / 2)
    a.add_patch(Wedge((0, 0), R * 1.5, -half, half, color="tab:red", alpha=0.18,
                      label=f"unstable sector |arg w| < qπ/2 = {half:.3g}°"))
    for sign in (1, -1):
        ang = sign * q * math.pi
        a.plot([0, 1.5 * R * math.cos(ang)], [0, 1.5 * R * math.sin(ang)], color="0.4",
               ls="--", lw=0.8, label="principal sheet |arg w| = qπ" if sign > 0 else None)
    line, = a.plot(roots.real, roots.imag, "x", color="k", ms=8, mew=2, label="roots in w")
    verdict = "stable" if result.stable else "unstable"
    a.set_xlim(-R, R)
    a.set_ylim(-R, R)
    a.set_aspect("equal")
    a.axhline(0, color="0.7", lw=0.6)
    a.axvline(0, color="0.7", lw=0.6)
    a.grid(True, alpha=0.3)
    a.set_xlabel("Re w")
    a.set_ylabel("Im w")
    # the name on its own lines, wrapped to the axes' width: long controller names
    # would otherwise run into the titles of the neighbouring subplots
    width = max(20, int(a.get_window_extent().width / 6.5))  # about 6.5 px per character
    head = textwrap.wrap(title, width) or [""]
    a.set_title("\n".join([*head, f"w = s^{q:g}, {verdict} (margin {result.min_margin:.3g} rad)"]),
                fontsize=9)
    a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    fig = a.figure
    fig.tight_layout()
    return control.ControlPlot([line], axs, fig)
