"""Report section "Per-axis loop: exact frequency analysis".

Builds the paper's PID and FOPID axis loops (``kp = 3, ki = 0.1, kd = 1``,
``lambda = 0.1, mu = 0.8``), saves their exact Bode and Nyquist plots and returns the
margins table and the Matignon verdicts as Markdown.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import fotf
from analysis.loop import (
    LoopReport,
    axis_loop,
    fmt_value,
    loop_report,
    markdown_table,
    pseudo_polynomial,
)
from analysis.report import Section
from uam.paper import GAINS

__all__ = ["build", "TITLE", "PAPER_GAINS"]

#: section heading
TITLE = "Per-axis loop: exact frequency analysis"

#: the paper's gains and orders (its section 4)
PAPER_GAINS = dict(GAINS)


def _poles_text(rep: LoopReport) -> str:
    poles = rep.L.poles()
    others = poles[np.abs(poles) > 1e-12]
    text = f"s = 0 (order {rep.origin_pole_order:g})" if rep.origin_pole_order else ""
    if others.size:
        listed = ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" for p in others)
        text = f"{text}, {listed}" if text else listed
    return text or "none"


def _verdicts(rep: LoopReport) -> str:
    ol = rep.open_loop
    cl = rep.closed_loop
    k = rep.origin_pole_order
    lines = [
        f"**{rep.name}**",
        "",
        f"- loop: L(s) = ({pseudo_polynomial(rep.L.num, rep.L.num_orders + k)}) / "
        f"s^{k:g}; open-loop poles: {_poles_text(rep)}.",
        f"- open loop (Matignon on L): {'stable' if ol.stable else 'not stable'} — {ol.reason}.",
        f"- closed loop T = L/(1+L), characteristic pseudo-polynomial "
        f"{pseudo_polynomial(rep.T.den, rep.T.den_orders)}: "
        f"**{'stable' if cl.stable else 'unstable'}** — {cl.reason} "
        f"(commensurate order q = {cl.q:.4g}).",
        f"- sensitivity S = 1/(1+L): {'stable' if rep.sensitivity.stable else 'unstable'}; "
        f"Ms = {fmt_value(rep.ms)}, so the Nyquist curve stays at distance "
        f"{fmt_value(1 / rep.ms)} or more from -1.",
    ]
    lines += [f"- note: {n}." for n in rep.notes]
    return "\n".join(lines)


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


def build(outdir: Path) -> Section:
    """Save ``bode.png`` and ``nyquist.png`` and return the section.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figures (must exist or be creatable).

    Returns
    -------
    analysis.report.Section
        Title :data:`TITLE`, Markdown with the margins table and the stability
        verdicts, and the two figure paths.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from analysis.sections.loop_section import build
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sec = build(Path(d))
    ...     sorted(p.name for p in sec.figures)
    ['bode.png', 'nyquist.png']
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    g = PAPER_GAINS
    loops = {
        "PID": fotf.fotf(axis_loop("pid", kp=g["kp"], ki=g["ki"], kd=g["kd"]), name="PID"),
        "FOPID": fotf.fotf(axis_loop("fopid", **g), name="FOPID"),
    }
    reports = [loop_report(L, name) for name, L in loops.items()]
    omega = np.logspace(-3, 3, 1200)

    bode = fotf.bode_plot(list(loops.values()), omega, title="Exact Bode: L = C/s")
    bode_path = outdir / "bode.png"
    bode.figure.savefig(bode_path, dpi=110)
    plt.close(bode.figure)

    nyq = fotf.nyquist_plot(
        list(loops.values()),
        omega,
        unit_circle=True,
        title="Exact Nyquist: L = C/s (ω from 1e-3 to 1e3 rad/s)",
    )
    nyq_path = outdir / "nyquist.png"
    nyq.figure.savefig(nyq_path, dpi=110)
    plt.close(nyq.figure)

    text = f"""
Each error axis of the UAM closes, under perfect velocity tracking and J J# = I, the
loop L(s) = C(s)/s (the kinematic plant is an integrator), with the paper's gains
kp = {g["kp"]:g}, ki = {g["ki"]:g}, kd = {g["kd"]:g} and, for the FOPID, λ = {g["lam"]:g},
μ = {g["mu"]:g}. Everything below is computed on the exact response L(jω) (principal
branch), not on a rational approximation; margins follow python-control's conventions
(gain margin as a ratio, `inf` where there is no crossover).

{markdown_table(reports)}

{_biproper_remark(reports[0])}

### Stability verdicts

{_verdicts(reports[0])}

{_verdicts(reports[1])}

![Exact Bode plot of the PID and FOPID loops](bode.png)

![Exact Nyquist plot of the PID and FOPID loops](nyquist.png)
"""
    return Section(title=TITLE, markdown=text.strip() + "\n", figures=[bode_path, nyq_path])
