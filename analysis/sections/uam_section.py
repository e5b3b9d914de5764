"""Report section: the paper's Table 1 and Figures 6-8, reproduced and examined.

:func:`evidence` simulates §4 of Andaluz et al. under every variant of
:data:`uam.paper.VARIANTS` and the other hypotheses examined (solver settings,
initial errors, no feed-forward, FOMCON's default band, the printed Jacobian) and
returns the numbers; :func:`build` saves Figures 6-8 (``fig6.png``, ``fig7.png``,
``fig8.png``) of the ``"exact"`` variant and writes Table 1 of the paper beside
ours for each variant and the conclusions, every number formatted from
:func:`evidence` (``docs/scripts/reproducibility.py`` formats the same numbers
for the documentation).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from analysis.paper_runs import paper_row_labels
from analysis.report import Section

__all__ = ["Evidence", "build", "derivative_block_gain", "evidence"]

#: a column of ours "matches" the paper's where it is within this relative distance
MATCH_RTOL = 0.05


def _fmt(values, digits: int = 4) -> str:
    return ", ".join(f"{v:.{digits}f}" for v in np.asarray(values, dtype=float))


def _pct(values) -> str:
    return ", ".join(f"{v:+.1f}%" for v in np.asarray(values, dtype=float))


def _tail(result) -> tuple[float, float]:
    """Last time (after the 20 s step) |e_x| > 1 cm before 40 s, and min e_x there."""
    t = np.asarray(result.t)
    e = np.asarray(result.e)[:, 0]
    w = (t >= 20.0) & (t < 40.0)
    big = np.nonzero(np.abs(e[w]) > 0.01)[0]
    last = float(t[w][big[-1]] - 20.0) if big.size else 0.0
    return last, float(e[w].min())


def _printed_jacobian_coupling(result) -> float:
    """Largest entry of ``J(q) J_p(q)^# - I`` along a run, ``J_p`` eq. (4) as printed.

    ``J_p`` differs from the derivative of eq. (2) in the two entries listed in
    docs/paper_departures.rst: ``(z, theta1dot)`` printed 0, and ``(y, theta3dot)``
    printed ``-l3 sin(theta1 + psi) cos(theta2 + theta3)``.
    """
    from uam import UAM

    model = UAM()
    worst = 0.0
    for q in np.asarray(result.q)[::20]:
        J = model.jacobian(q)
        Jp = J.copy()
        Jp[2, 4] = 0.0
        Jp[1, 6] = -model.params.l3 * np.sin(q[4] + q[3]) * np.cos(q[5] + q[6])
        worst = max(worst, float(np.abs(J @ np.linalg.pinv(Jp) - np.eye(3)).max()))
    return worst


def _diverges(variant) -> str:
    """Whether `variant`'s FOPID with FOMCON's default band 1e-3..1e3 rad/s diverges."""
    from dataclasses import replace

    from uam import UAM, paper, simulate
    from uam.simulate import SimulationDivergedError

    c = paper.fopid_controller(replace(variant, band=(1e-3, 1e3)))
    try:
        simulate(UAM(), c, paper.trajectory(), paper.T_FINAL, variant.dt,
                 solver=variant.solver, hold_steps_in_stages=variant.hold_steps_in_stages)
    except SimulationDivergedError as exc:
        return f"diverges ({exc})"
    return "does not diverge"


def derivative_block_gain(solver: str, kd: float) -> float:
    """Fraction ``g`` of a step that a Derivative block returns per major step.

    In the loop ``e' = -kd Deriv[e]`` with the Derivative block evaluated at
    every stage, ``(u(t) - u(T_prev)) / (t - T_prev)``, and a tableau whose
    only nonzero entry per row is ``A_(s, s-1) = c_s`` (ode1..ode4), stage
    ``s`` sees the slope of stage ``s - 1``, so ``k_s = -kd k_(s-1)``; one step
    changes ``e`` by ``-g`` times the change of the step before, with
    ``g = sum_s b_s kd^s (-1)^(s-1)``, and a step ``a`` leaves ``a / (1 + g)``
    in the error once the alternation has died out.

    Parameters
    ----------
    solver : str
        A solver of :func:`uam.simulate`.
    kd : float
        Derivative gain.

    Returns
    -------
    float
        ``g``.

    Examples
    --------
    >>> from analysis.sections.uam_section import derivative_block_gain
    >>> round(derivative_block_gain("bogacki-shampine", 1.0), 12)
    0.333333333333
    >>> derivative_block_gain("rk4", 1.0) == 0.0
    True
    """
    from uam.solvers import TABLEAUX

    b = TABLEAUX[solver][2]
    return float(sum(bs * kd ** (s + 1) * (-1) ** s for s, bs in enumerate(b)))


@dataclass
class Evidence:
    """The numbers behind the reproducibility section and page.

    Attributes
    ----------
    tables : dict
        Variant name -> :class:`uam.paper.Table1Result`.
    sensitivity : dict
        ``(dt, solver)`` -> Table 1 of the ``"simulink"`` variant.
    fits : dict
        Variant name (``"exact"``, ``"simulink"``) -> :class:`uam.paper.InitialErrorFit`.
    no_feedforward : dict
        Variant name -> Table 1 without the feed-forward ``hd'``.
    fomcon_band : str
        What the ``"simulink"`` FOPID does with FOMCON's default band 1e-3..1e3.
    coupling : float
        Largest entry of ``J J_p^# - I`` along the ``"simulink"`` PID run.
    block_gain : float
        :func:`derivative_block_gain` of the ``"simulink"`` variant's solver at the
        paper's ``kd``.

    Examples
    --------
    >>> from analysis.sections.uam_section import Evidence
    >>> Evidence({}, {}, {}, {}, "", 0.0, 0.0).coupling
    0.0
    """

    tables: dict[str, Any]
    sensitivity: dict[tuple[float, str], Any]
    fits: dict[str, Any]
    no_feedforward: dict[str, Any]
    fomcon_band: str
    coupling: float
    block_gain: float

    @property
    def block_prediction(self) -> float:
        """The ideal PID's ISE with the step scaled by ``1 / (1 + g)`` (ISE ~ jump^2)."""
        return float(self.tables["exact"].pid.mean() / (1.0 + self.block_gain) ** 2)

    def column_match(self, variant: str = "simulink") -> dict[str, Any]:
        """Per column, relative distance of ours from the paper's and which match.

        Parameters
        ----------
        variant : str, default "simulink"
            The variant compared.

        Returns
        -------
        dict
            ``"pid"``, ``"fopid"``: relative distance per axis (ours / paper - 1);
            ``"pid_match"``, ``"fopid_match"``: axes within :data:`MATCH_RTOL`;
            ``"improvement"``: ours minus the paper's, percentage points.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import paper
        >>> from analysis.sections.uam_section import Evidence
        >>> t = paper.Table1Result("x", paper.TABLE1.pid, paper.TABLE1.fopid)
        >>> Evidence({"x": t}, {}, {}, {}, "", 0.0, 0.0).column_match("x")["pid_match"]
        'x, y, z'
        """
        res = self.tables[variant]
        P = res.paper
        out: dict[str, Any] = {}
        for col in ("pid", "fopid"):
            rel = np.asarray(getattr(res, col)) / np.asarray(getattr(P, col)) - 1.0
            out[col] = rel
            out[col + "_match"] = ", ".join(
                ax for ax, r in zip("xyz", rel, strict=True) if abs(r) <= MATCH_RTOL
            ) or "none"
        out["improvement"] = res.improvement - P.improvement
        out["average"] = res.average - P.average
        return out


def evidence() -> Evidence:
    """Simulate every variant and hypothesis of the reproducibility study.

    Returns
    -------
    Evidence
        The tables, the solver sensitivity of ``"simulink"``, the initial-error
        fits, the runs without feed-forward, the FOMCON-band check and the
        coupling of the printed Jacobian.

    Examples
    --------
    >>> from analysis.sections.uam_section import evidence
    >>> ev = evidence()  # doctest: +SKIP
    >>> sorted(ev.fits)  # doctest: +SKIP
    ['exact', 'simulink']
    """
    from analysis import paper_runs
    from uam import paper

    tables = {name: paper_runs.table1(name) for name in paper.VARIANTS}
    sk = paper.VARIANTS["simulink"]
    sens = {}
    for dt in (1e-2, 1e-3):
        for solver in ("bogacki-shampine", "rk4"):
            if dt == sk.dt and solver == sk.solver:
                sens[(dt, solver)] = tables["simulink"]
            else:
                sens.update(paper.table1_sensitivity("simulink", dts=[dt], solvers=[solver]))
    return Evidence(
        tables=tables,
        sensitivity=sens,
        fits={name: paper.fit_initial_errors(name) for name in ("exact", "simulink")},
        no_feedforward={
            name: paper_runs.table1(name, feedforward=False) for name in ("exact", "simulink")
        },
        fomcon_band=_diverges(sk),
        coupling=_printed_jacobian_coupling(tables["simulink"].run.pid),
        block_gain=derivative_block_gain(sk.solver, paper.GAINS["kd"]),
    )


_SOLVER_NAMES = {"euler": "ode1", "heun": "ode2", "bogacki-shampine": "ode3", "rk4": "ode4"}


def _sensitivity_markdown(ev: Evidence) -> str:
    T = ev.tables["simulink"].paper
    rows = [
        "| dt, solver | PID x, y, z | FOPID x, y, z | % impr. x, y, z | average |",
        "|---|---|---|---|---|",
        f"| paper | {_fmt(T.pid)} | {_fmt(T.fopid)} | {_fmt(T.improvement, 2)} | "
        f"{T.average:.2f} |",
    ]
    for (dt, solver), r in ev.sensitivity.items():
        rows.append(
            f"| {dt:g} s, {_SOLVER_NAMES[solver]} | {_fmt(r.pid)} | {_fmt(r.fopid)} | "
            f"{_fmt(r.improvement, 2)} | {r.average:.2f} |"
        )
    return "\n".join(rows)


def build(outdir: Path, loops=None) -> Section:
    """Build the reproducibility section of the report.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figures (``fig6.png``, ``fig7.png``, ``fig8.png``).
    loops : sequence of analysis.Loop, optional
        The report's loops; they choose the summary rows of the "Table 1" cells
        (:func:`analysis.paper_runs.paper_row_labels`), nothing else.

    Returns
    -------
    analysis.report.Section
        Markdown with the tables, the figures and the discussion.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from analysis.sections.uam_section import build
    >>> with tempfile.TemporaryDirectory() as d:  # doctest: +SKIP
    ...     sec = build(pathlib.Path(d))
    >>> sec.title  # doctest: +SKIP
    "Reproducing the paper's Table 1 and Figures 6-8"
    """
    from uam import paper, plots

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    T = paper.TABLE1
    ev = evidence()
    tables = ev.tables
    exact = tables["exact"]
    figures = plots.save_paper_figures(
        {"PID": exact.run.pid, "FOPID": exact.run.fopid}, outdir, dpi=110
    )

    md: list[str] = []
    md.append(
        "The scenario of §4: ``h_d(t) = [cos(t/2) + 2, sin(t/2) + 2, t/2]`` plus 2 m on "
        "every axis for 20 s <= t < 40 s, 60 s, the task-space laws (5) and (16) with "
        "kp = 3, ki = 0.1, kd = 1 (FOPID: lambda = 0.1, mu = 0.8), perfect velocity "
        "tracking, the manipulator starting *on* the trajectory (arm at its home pose). "
        "The paper does not say how it discretised the controllers, so every number "
        "below is tied to a *variant* that states those choices "
        "(`fopid-uam table1 --variant all` prints the same tables).\n"
    )
    md.append("### Table 1, the paper's beside ours\n")
    for name, res in tables.items():
        md.append(f"**Variant `{name}`**: {paper.VARIANTS[name].summary}.\n")
        md.append(res.to_markdown() + "\n")

    md.append("### Figures 6-8 (variant `exact`)\n")
    md.append("![Fig. 6: end-effector trajectory, PID and FOPID](fig6.png)\n")
    md.append("![Fig. 7: position errors, +-0.3 m as in the paper](fig7.png)\n")
    md.append("![Fig. 8: linear velocity inputs, +-2 m/s as in the paper](fig8.png)\n")
    tail = {k: _tail(getattr(exact.run, k)) for k in ("pid", "fopid")}
    md.append(
        "After the 20 s step (x axis, `exact`): the PID's error undershoots to "
        f"{tail['pid'][1]:.3f} m and is still outside 1 cm after "
        f"{tail['pid'][0]:.1f} s; the FOPID's stays inside 1 cm from "
        f"{tail['fopid'][0]:.1f} s on, with its smallest value {tail['fopid'][1]:.1e} m "
        "(no undershoot). This is the paper's qualitative description (PID: overshoot "
        "and a slow return; FOPID: fast, no notable overshoot). The PID's closed-loop "
        "poles are -1.466 and -0.034 1/s: the slow one carries a small error of the "
        "opposite sign that decays over tens of seconds.\n"
    )

    # ------------------------------------------------------------ evidence
    md.append("### What matches, and what does not\n")
    sk = tables["simulink"]
    cm = ev.column_match("simulink")
    md.append(
        "**1. Table 1 column by column, variant `simulink`** (ode3 at dt = 0.01, "
        "Derivative blocks evaluated at every solver stage as MathWorks documents "
        "them). Ours relative to the paper, x, y, z: PID "
        f"{_pct(100 * cm['pid'])} (within {100 * MATCH_RTOL:.0f}%: {cm['pid_match']}); "
        f"FOPID {_pct(100 * cm['fopid'])} (within {100 * MATCH_RTOL:.0f}%: "
        f"{cm['fopid_match']}); improvement {_fmt(sk.improvement, 2)}% against the "
        f"paper's {_fmt(T.improvement, 2)}% ({_fmt(cm['improvement'], 1)} points); "
        f"average {sk.average:.2f}% against {T.average:.2f}%. The x column of both "
        "controllers and the average improvement are reproduced to a few per cent; the "
        "y and z columns are not, because ours are (nearly) the same on every axis and "
        "the paper's grow from x to z.\n"
    )
    spread = max(np.ptp(r.pid) / r.pid.mean() for r in (exact, tables["oustaloup"]))
    yx, zx = 100 * (T.pid[1:] / T.pid[0] - 1.0)
    sk_spread = max(np.ptp(getattr(sk, c)) / getattr(sk, c).mean() for c in ("pid", "fopid"))
    md.append(
        "**2. Every axis has the same error dynamics.** With ``J J^# = I`` the closed "
        "loop is ``e' = -C[e]`` on each axis separately, whatever the arm does, and the "
        "reference pulse is the same 2 m on each axis. Starting on the trajectory the "
        "three ISE values are therefore equal: in the continuous-time variants they "
        f"agree to {spread:.0e} (relative). The paper's x < y < z (PID {_fmt(T.pid, 2)}) "
        "can only come from something it does not state. The discrete-time `simulink` "
        f"variant differs by {100 * sk_spread:.1f}% between axes (the solver error on "
        f"the arm's nonlinear kinematics), far from the paper's {zx:.0f}%.\n"
    )
    filt, held = tables["simulink-filtered"], tables["simulink-held"]
    md.append(
        "**3. How the PID's derivative is discretised sets the PID's level.** The ideal "
        "PID of eq. (9) computes ``e'`` as ``h_d' - J U`` from the smooth trajectory, so "
        "after a step the error starts from the full 2 m: ISE "
        f"{_fmt(exact.pid[:1])} (`exact`; the Lyapunov closed form gives 2.6967). The "
        "PID block's filtered derivative (``kd N s/(s + N)``, N = 100) absorbs the "
        "impulse and the error jumps by ``2/(1 + kd)`` = 1 m only: ISE "
        f"{_fmt(filt.pid)} (`simulink-filtered`). A Derivative block evaluated at "
        "every stage sits in between: at the major step it sees the jump as a pulse "
        "``a/dt``, each later stage of the step sees the previous stage's slope, and "
        "the step changes the error by ``-g`` times the change before, "
        f"``g = sum_s b_s kd^s (-1)^(s-1)`` = {ev.block_gain:.4f} for ode3 at kd = 1, so "
        f"the jump left is ``a/(1 + g)`` = {1 / (1 + ev.block_gain):.2f} a and the ISE "
        f"about {ev.block_prediction:.3f} (the ideal PID's scaled by "
        f"``(1 + g)^-2``); simulated {_fmt(sk.pid)}. Holding the major step's quotient "
        "through the stages instead (`simulink-held`, what this study assumed before "
        "reading the block's reference page) leaves the loop barely damped at the "
        f"Nyquist frequency: ISE {_fmt(held.pid, 2)}.\n"
    )
    md.append(
        "**4. The number depends on the solver settings** (variant `simulink`, "
        "`uam.paper.table1_sensitivity`):\n"
    )
    md.append(_sensitivity_markdown(ev) + "\n")
    r4 = ev.sensitivity[(1e-2, "rk4")]
    fine = ev.sensitivity[(1e-3, "bogacki-shampine")]
    g4 = derivative_block_gain("rk4", paper.GAINS["kd"])
    pids = np.array([r.pid for r in ev.sensitivity.values()])
    fopids = np.array([r.fopid for r in ev.sensitivity.values()])
    md.append(
        f"With ode4, ``g`` = {g4:.0f} at kd = 1: the Derivative block returns nothing "
        f"of the step and the PID's ISE ({_fmt(r4.pid[:1])}) is that of the ideal PID. "
        "The match of the x column therefore needs ode3; going from dt = 0.01 to 0.001 "
        f"changes ode3's x entries by {_pct(100 * (fine.pid[:1] / sk.pid[:1] - 1))} "
        f"(PID) and {_pct(100 * (fine.fopid[:1] / sk.fopid[:1] - 1))} (FOPID). Over the "
        f"four settings the PID's ISE spans {pids.min():.3f}..{pids.max():.3f}, the "
        f"FOPID's {fopids.min():.3f}..{fopids.max():.3f}: the fractional controller's "
        "Oustaloup/Derivative-block form is far less sensitive to the discretisation "
        "(the exact FOPID gives "
        f"{_fmt(exact.fopid[:1])}, Parseval 0.6910: the Oustaloup band, not the solver, "
        "sets its level).\n"
    )

    fe, fs = ev.fits["exact"], ev.fits["simulink"]
    a, b, c = fe.pid_coefficients
    rel = fs.fopid / T.fopid - 1.0
    impr_fit = 100 * (fs.pid - fs.fopid) / fs.pid
    md.append(
        "**5. Initial errors explain part of the y and z columns at most.** Per axis "
        "the ISE is a quadratic in the initial error, ``a e0^2 + b e0 + c``, and three "
        "probes give its coefficients (`uam.paper.fit_initial_errors`). Under `exact` the "
        f"PID quadratic ({_fmt([a, b, c])}) never falls below {c - b * b / (4 * a):.3f}, "
        "above all three PID values of the paper: no start makes the ideal PID as good "
        f"as the paper's. Under `simulink` initial errors ({_fmt(fs.initial_error, 2)} m) "
        f"reproduce the paper's PID column ({_fmt(fs.pid)}); the FOPID from the same "
        f"starts then gives {_fmt(fs.fopid)} against the paper's {_fmt(T.fopid)} "
        f"({_pct(100 * rel)}), improvements {_fmt(impr_fit, 1)}% against "
        f"{_fmt(T.improvement, 1)}%. Axes within {100 * MATCH_RTOL:.0f}%: "
        + (", ".join(ax for ax, r in zip("xyz", rel, strict=True) if abs(r) <= MATCH_RTOL)
           or "none")
        + "; the paper's FOPID column is not the prediction of this hypothesis on every "
        "axis, so it is not a complete explanation.\n"
    )

    rows = [
        "| hypothesis | PID x, y, z | FOPID x, y, z | % impr. |",
        "|---|---|---|---|",
        f"| paper | {_fmt(T.pid)} | {_fmt(T.fopid)} | {_fmt(T.improvement, 1)} |",
    ]
    for name, res in ev.no_feedforward.items():
        rows.append(
            f"| no feed-forward, `{name}` | {_fmt(res.pid)} | {_fmt(res.fopid)} | "
            f"{_fmt(res.improvement, 1)} |"
        )
    md.append(
        "**6. Without the feed-forward ``h_d'``** the helix itself produces tracking "
        "errors that differ per axis (the z reference is a ramp, x and y are "
        "sinusoids), so the axes separate, but not as in the paper (with the ideal PID "
        "the derivative then acts on ``-h`` only):\n"
    )
    md.append("\n".join(rows) + "\n")
    md.append(
        "**7. FOMCON's default band.** The FOMCON default Oustaloup band "
        f"(1e-3..1e3 rad/s) with ode3 at dt = 0.01 {ev.fomcon_band}; the Simulink "
        "variants therefore use 1e-2..1e2 rad/s.\n"
    )
    md.append(
        "**8. The printed Jacobian.** A controller built on eq. (4) as printed (two "
        "entries differ from the derivative of eq. 2, see the docs page on departures "
        "from the paper) driving a plant that follows eq. (2) would couple the axes "
        "through ``J J_p^# - I``. Along the `simulink` PID run, with our link lengths "
        f"(`uam.UAMParams()`), its largest entry is {ev.coupling:.3f}: a coupling of about "
        f"{100 * ev.coupling:.0f}%, far too small for the paper's axis-to-axis "
        f"differences of {yx:.0f}-{zx:.0f}% (longer links would enlarge it; the paper "
        "gives none).\n"
    )
    md.append(
        "**Summary.** What reproduces: the scenario, the controllers, the stability "
        "of both loops, the qualitative shape of Figures 6-8 (fast FOPID recovery, the "
        "PID's slow tail), and, under the `simulink` variant (ode3 at dt = 0.01 with "
        "Derivative blocks), the x column of Table 1 (PID "
        f"{_pct(100 * cm['pid'][:1])}, FOPID {_pct(100 * cm['fopid'][:1])}) and the "
        f"average improvement ({sk.average:.2f}% against {T.average:.2f}%). What does "
        "not: the y and z columns. Different per-axis ISE values are impossible under "
        "the model and laws the paper states and a start on the trajectory; initial "
        "errors, no feed-forward and the printed Jacobian do not produce the paper's "
        "three columns together. The match of the x column rests on the solver: with "
        f"ode4 the same diagram gives a PID ISE of {_fmt(r4.pid[:1])}. Not tested: link "
        "lengths and a start pose of the paper's own, which it does not give.\n"
    )
    return Section(
        title="Reproducing the paper's Table 1 and Figures 6-8",
        markdown="\n".join(md),
        figures=figures,
        summary=_table1_status(ev, paper_row_labels(loops)),
    )



def _table1_status(ev, labels) -> dict[str, dict[str, str]]:
    """Summary cells: per controller, what of Table 1 is reproduced and what cannot be.

    As the body says: under the ``"simulink"`` variant the x column and the average
    improvement match to a few per cent; the y and z columns cannot (every axis has
    the same error dynamics under the paper's model and laws).
    """
    sk = ev.tables["simulink"]
    cm = ev.column_match("simulink")
    T = sk.paper
    cells = {}
    for key, label in labels.items():
        rel = 100 * np.asarray(cm[key])
        cells[label] = {
            "Table 1": f"x reproduced under `simulink` ({rel[0]:+.1f} %), average "
            f"improvement {sk.average:.1f} % vs {T.average:.1f} %; y, z not "
            f"({rel[1]:+.0f} %, {rel[2]:+.0f} %: same dynamics on every axis)"
        }
    return cells
