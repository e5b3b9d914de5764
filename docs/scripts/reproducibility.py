"""Figures and tables for docs/reproducibility.rst: Fig. 6-8, Table 1 and the findings.

Every number of the page's tables and of its section "What matches and what does
not" is formatted here from :func:`analysis.sections.uam_section.evidence`, the
computation behind the report's section, so that page and report cannot disagree.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

from analysis.sections import uam_section  # noqa: E402
from uam import paper, plots  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"


def _list_table(head, rows) -> str:
    lines = [".. list-table::", "   :header-rows: 1", ""]
    for row in [head, *rows]:
        lines.append(f"   * - {row[0]}")
        lines += [f"     - {c}" for c in row[1:]]
    return "\n".join(lines) + "\n"


def _table_rst(results) -> str:
    T = paper.TABLE1
    rows = []
    for name, res in results.items():
        for i, ax in enumerate("xyz"):
            rows.append([
                f"``{name}``" if i == 0 else "",
                ax,
                f"{T.pid[i]:.4f}",
                f"{res.pid[i]:.4f}",
                f"{T.fopid[i]:.4f}",
                f"{res.fopid[i]:.4f}",
                f"{T.improvement[i]:.2f}",
                f"{res.improvement[i]:.2f}",
            ])
    head = ["variant", "axis", "PID paper", "PID ours", "FOPID paper", "FOPID ours",
            "% paper", "% ours"]
    return _list_table(head, rows)


def _f(values, digits=4) -> str:
    return ", ".join(f"{v:.{digits}f}" for v in np.atleast_1d(np.asarray(values, float)))


def _p(values) -> str:
    return ", ".join(f"{v:+.1f}%" for v in np.atleast_1d(np.asarray(values, float)))


def _sensitivity_rst(ev) -> str:
    T = paper.TABLE1
    names = {"bogacki-shampine": "ode3", "rk4": "ode4"}
    rows = [["paper", _f(T.pid), _f(T.fopid), _f(T.improvement, 2), f"{T.average:.2f}"]]
    for (dt, solver), r in ev.sensitivity.items():
        rows.append([f"{dt:g} s, {names[solver]}", _f(r.pid), _f(r.fopid),
                     _f(r.improvement, 2), f"{r.average:.2f}"])
    return _list_table(["dt, solver", "PID x, y, z", "FOPID x, y, z", "% impr. x, y, z",
                        "average"], rows)


def _findings_rst(ev) -> str:
    T = paper.TABLE1
    tb = ev.tables
    sk, ex, filt, held = tb["simulink"], tb["exact"], tb["simulink-filtered"], tb["simulink-held"]
    cm = ev.column_match("simulink")
    tol = 100 * uam_section.MATCH_RTOL
    r4 = ev.sensitivity[(1e-2, "rk4")]
    fine = ev.sensitivity[(1e-3, "bogacki-shampine")]
    fe, fs = ev.fits["exact"], ev.fits["simulink"]
    a, b, c = fe.pid_coefficients
    rel = fs.fopid / T.fopid - 1.0
    sk_spread = max(np.ptp(getattr(sk, k)) / getattr(sk, k).mean() for k in ("pid", "fopid"))
    zx = 100 * (T.pid[2] / T.pid[0] - 1.0)
    spread = max(np.ptp(r.pid) / r.pid.mean() for r in (ex, tb["oustaloup"]))
    nf = ev.no_feedforward["simulink"]
    out = f"""
**Column by column** (variant ``simulink``: ode3 at :math:`\\Delta t = 0.01` s,
Derivative blocks evaluated at every solver stage). Ours relative to the paper, x,
y, z: PID {_p(100 * cm['pid'])} (within {tol:.0f}%: {cm['pid_match']}); FOPID
{_p(100 * cm['fopid'])} (within {tol:.0f}%: {cm['fopid_match']}); improvement
{_f(sk.improvement, 2)}% against {_f(T.improvement, 2)}%; average {sk.average:.2f}%
against {T.average:.2f}%. The x column of both controllers and the average
improvement are reproduced to a few per cent; the y and z columns are not, because
ours are nearly the same on every axis and the paper's grow from x to z.

**The three axes are identical.** The closed loop is three identical, decoupled
loops whatever the arm does (:math:`J J^\\# = I`, :math:`J` is never singular), and
the pulse is the same on each axis. Starting on the trajectory the per-axis ISE
values are equal (to {spread:.0e} in the continuous-time variants,
{100 * sk_spread:.1f}% in the discrete ``simulink`` one). The paper's
:math:`\\tilde x < \\tilde y < \\tilde z` (PID {_f(T.pid, 2)}, z {zx:.0f}% above x)
can only come from something it does not state.

**The PID's derivative sets the PID's level.** The ideal derivative of eq. (9)
does not see the step, the error jumps by 2 m: {_f(ex.pid[:1])} (``exact``). The
PID block's filtered derivative absorbs the impulse, the error jumps by
:math:`2/(1+k_d) = 1` m: {_f(filt.pid)} (``simulink-filtered``). A Derivative block
evaluated at every stage lies in between: the pulse :math:`a/\\Delta t` of the major
step is passed on from stage to stage with the factor :math:`-k_d`, so one step
changes the error by :math:`-g` times the change before,
:math:`g = \\sum_s b_s k_d^s (-1)^{{s-1}}` = {ev.block_gain:.4f} for ode3 at
:math:`k_d = 1`; the jump left is :math:`a/(1+g)` = {1 / (1 + ev.block_gain):.2f}
:math:`a`, and the ideal PID's ISE scaled by :math:`(1+g)^{{-2}}`,
{ev.block_prediction:.3f}, is close to the simulated {_f(sk.pid)}. The quotient of
the major step held through the stages (``simulink-held``, which this page assumed
before the Derivative block was modelled as documented) leaves the loop barely
damped at the Nyquist frequency: {_f(held.pid, 2)}.

**Solver settings.** With ode4 :math:`g = 0` at :math:`k_d = 1`: the PID's ISE is
{_f(r4.pid[:1])}, that of the ideal PID. At :math:`\\Delta t = 0.001` s ode3 moves the
x entries by {_p(100 * (fine.pid[:1] / sk.pid[:1] - 1))} (PID) and
{_p(100 * (fine.fopid[:1] / sk.fopid[:1] - 1))} (FOPID). The match of the x column
needs ode3:

.. include:: /_static/generated/reproducibility_sensitivity.rst

**Initial errors.** Per axis the ISE is a quadratic in the initial error
(:func:`uam.paper.fit_initial_errors`). Under ``exact`` its minimum,
{c - b * b / (4 * a):.3f}, is above all of the paper's PID values. Under
``simulink``, initial errors of {_f(fs.initial_error, 2)} m reproduce the paper's
PID column, and the FOPID from the same starts gives {_f(fs.fopid)} against the
paper's {_f(T.fopid)} ({_p(100 * rel)}): close on x and y, not on z, so initial
errors are not a complete explanation either.

**Other assumptions.** Without the feed-forward :math:`\\dot h_d`
(``paper.run(..., feedforward=False)``) the axes separate, under ``simulink`` to PID
{_f(nf.pid, 2)} and FOPID {_f(nf.fopid, 2)}, not in the paper's order. The FOMCON
default band :math:`[10^{{-3}}, 10^{{3}}]` rad/s with ode3 at :math:`\\Delta t = 0.01` s
{ev.fomcon_band.split(' (')[0]}.

**The printed Jacobian.** Eq. (4) differs from the derivative of eq. (2) in two
entries (:doc:`paper_departures`). A controller built on it, driving a plant that
follows eq. (2), couples the axes through :math:`J J_p^\\# - I`; along the
``simulink`` run with our link lengths its largest entry is about
{ev.coupling:.3f}, a {100 * ev.coupling:.0f}% coupling, far too small for the paper's
differences between axes.

**Conclusion.** The scenario, both controllers, their stability and the qualitative
shape of Figures 6-8 (fast FOPID recovery; the PID's undershoot and slow tail) are
reproduced, and with the Simulink diagram a user of the paper most plausibly built
(``simulink``) so are the x column of Table 1 (PID {_p(100 * cm['pid'][:1])}, FOPID
{_p(100 * cm['fopid'][:1])}) and the average improvement ({sk.average:.2f}% against
{T.average:.2f}%). The y and z columns are not, under any assumption we could find,
and the x match depends on the solver (ode4 gives a PID ISE of {_f(r4.pid[:1])}). Not
tested: link lengths and a start pose of the paper's own, which it does not give.
"""
    return out.lstrip("\n")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    ev = uam_section.evidence()
    files = {
        "reproducibility_table1.rst": _table_rst(ev.tables),
        "reproducibility_sensitivity.rst": _sensitivity_rst(ev),
        "reproducibility_findings.rst": _findings_rst(ev),
    }
    for name, text in files.items():
        (OUT / name).write_text(text, encoding="utf-8")
    runs = ev.tables["exact"].run
    plots.save_paper_figures({"PID": runs.pid, "FOPID": runs.fopid}, OUT, prefix="repro_", dpi=90)


if __name__ == "__main__":
    main()
