"""Report section: the paper's Table 1 and Figures 6-8, reproduced and examined.

:func:`build` simulates §4 of Andaluz et al. under every variant of
:data:`uam.paper.VARIANTS`, saves Figures 6-8 (``fig6.png``, ``fig7.png``,
``fig8.png``) of the ``"exact"`` variant, and writes Table 1 of the paper beside
ours for each variant, what each variant assumes, and the evidence on what the
paper's numbers can and cannot come from.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from analysis.report import Section

__all__ = ["build"]


def _fmt(values, digits: int = 4) -> str:
    return ", ".join(f"{v:.{digits}f}" for v in np.asarray(values, dtype=float))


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


def build(outdir: Path) -> Section:
    """Build the reproducibility section of the report.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder for the figures (``fig6.png``, ``fig7.png``, ``fig8.png``).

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
    from uam import paper

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    T = paper.TABLE1
    tables = {name: paper.table1(name) for name in paper.VARIANTS}
    exact = tables["exact"]
    from uam import plots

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
    md.append("### What matches, and what cannot\n")
    spread = max(np.ptp(r.pid) / r.pid.mean() for r in (exact, tables["oustaloup"]))
    md.append(
        "**1. Every axis has the same error dynamics.** With ``J J^# = I`` the closed "
        "loop is ``e' = -C[e]`` on each axis separately, whatever the arm does, and the "
        "reference pulse is the same 2 m on each axis. Starting on the trajectory the "
        "three ISE values are therefore equal: in the continuous-time variants they "
        f"agree to {spread:.0e} (relative). The paper's x < y < z (PID 1.55 / 1.93 / 2.58) "
        "can only come from something it does not state. The discrete-time `simulink` "
        "variant differs by under 1% between axes (the solver error on the smooth "
        "part), far from the paper's 66%.\n"
    )
    sk = tables["simulink"]
    md.append(
        "**2. The ISE level is decided by whether the derivative sees the step.** The "
        "ideal PID of eq. (9) computes ``e'`` as ``h_d' - J U`` from the smooth "
        "trajectory, so after a step the error starts from the full 2 m: "
        f"ISE {_fmt(exact.pid[:1])} per axis (the Lyapunov closed form gives 2.6967; "
        "the second step meets the slow tail of the first, +1.7%). A derivative acting "
        "on the error signal itself (Simulink's PID block, ``kd N s/(s + N)``, N = 100) "
        "absorbs the impulse and the error jumps by only ``2/(1 + kd)`` = 1 m: ISE "
        f"{_fmt(sk.pid[:1])}. The Caputo ``D^0.8`` of the exact FOPID acts on the error "
        "signal including its jump (integrable, ``t^-0.8``), but a derivative of order "
        "below one cannot absorb an impulse: the error starts from 2 m and falls fast, "
        f"ISE {_fmt(exact.fopid[:1])} (Parseval on ``1/(s + C(s))``: 0.6910). Hence "
        f"`exact` gives a {exact.average:.0f}% improvement and `simulink` "
        f"{sk.average:.1f}%: the paper's 21.27% lies between two consistent readings "
        "and matches neither. No variant reproduces Table 1 column by column.\n"
    )

    fits = {name: paper.fit_initial_errors(name) for name in ("exact", "simulink")}
    fe, fs = fits["exact"], fits["simulink"]
    a, b, c = fe.pid_coefficients
    md.append(
        "**3. Initial errors do not explain the paper's numbers.** Per axis the ISE is "
        "a quadratic in the initial error, ``a e0^2 + b e0 + c``, and three probes give "
        "its coefficients (`uam.paper.fit_initial_errors`). Under `exact` the PID "
        f"quadratic ({_fmt([a, b, c])}) never falls below {c - b * b / (4 * a):.3f}, above "
        "all three PID values of the paper: no start makes the ideal PID as good as "
        "the paper's. Under `simulink` initial errors "
        f"({_fmt(fs.initial_error, 2)} m) reproduce the paper's PID column exactly "
        f"({_fmt(fs.pid)}); the FOPID from the same starts then gives "
        f"{_fmt(fs.fopid)}, against the paper's {_fmt(T.fopid)}: worse than the PID "
        "instead of 15-25% better.\n"
    )

    noff = {name: paper.table1(name, feedforward=False) for name in ("exact", "simulink")}
    rows = [
        "| hypothesis | PID x, y, z | FOPID x, y, z | % impr. |",
        "|---|---|---|---|",
        f"| paper | {_fmt(T.pid)} | {_fmt(T.fopid)} | {_fmt(T.improvement, 1)} |",
    ]
    for name, res in noff.items():
        rows.append(
            f"| no feed-forward, `{name}` | {_fmt(res.pid)} | {_fmt(res.fopid)} | "
            f"{_fmt(res.improvement, 1)} |"
        )
    md.append(
        "**4. Without the feed-forward ``h_d'``** the helix itself produces tracking "
        "errors that differ per axis (the z reference is a ramp, x and y are "
        "sinusoids), so the axes separate, but not as in the paper (with the ideal PID "
        "the derivative then acts on ``-h`` only):\n"
    )
    md.append("\n".join(rows) + "\n")

    sd = tables["simulink-derivative"]
    ring = float(np.abs(np.asarray(sd.run.pid.e)[-100:, 0]).max())
    md.append(
        "**5. Simulink details that rule themselves out.** A `Derivative` block (a "
        "difference quotient held over the step) for the PID's derivative with kd = 1 "
        "leaves the loop barely damped at the Nyquist frequency: the error changes sign "
        f"at every step and still rings at +-{ring:.2f} m in the last second, and the ISE is "
        f"{_fmt(sd.pid[:1], 2)}, nothing like the paper. The "
        "FOMCON default Oustaloup band (1e-3..1e3 rad/s) with ode3 at dt = 0.01 "
        f"{_diverges(paper.VARIANTS['simulink'])}; the `simulink` variant therefore "
        "uses 1e-2..1e2 rad/s.\n"
    )
    coupling = _printed_jacobian_coupling(sk.run.pid)
    md.append(
        "**6. The printed Jacobian.** A controller built on eq. (4) as printed (two "
        "entries differ from the derivative of eq. 2, see the docs page on departures "
        "from the paper) driving a plant that follows eq. (2) would couple the axes "
        "through ``J J_p^# - I``. Along the `simulink` PID run, with our link lengths "
        f"(`uam.UAMParams()`), its largest entry is {coupling:.3f}: a coupling of about "
        f"{100 * coupling:.0f}%, far too small for the paper's axis-to-axis "
        "differences of 25-66% (longer links would enlarge it; the paper gives none).\n"
    )
    md.append(
        "**Summary.** What reproduces: the scenario, the controllers, the stability "
        "of both loops, the qualitative shape of Figures 6-8 (fast FOPID recovery, the "
        "PID's slow tail), and an improvement of the FOPID over the ideal PID of "
        "eq. (9). What does not: the numbers of Table 1. Different per-axis ISE "
        "values are impossible under the model and laws the paper states and a start "
        "on the trajectory; the plausible unstated assumptions we tried (discretised "
        "derivative, Oustaloup realisations, initial errors, no feed-forward) move the "
        "level and the ratio of the ISE but none yields the paper's three columns "
        f"together, and the printed Jacobian couples the axes by about {100 * coupling:.0f}% "
        "only. Not "
        "tested: link lengths and a start pose of the paper's own, which it does not "
        "give.\n"
    )
    return Section(
        title="Reproducing the paper's Table 1 and Figures 6-8",
        markdown="\n".join(md),
        figures=figures,
        summary=_table1_status(T, tables),
    )


#: largest relative deviation from the paper's Table 1 counted as reproduced
REPRODUCED_RTOL = 0.05


def _table1_status(paper_table, tables) -> dict[str, dict[str, str]]:
    """Summary cells: per controller, the variant closest to the paper's Table 1."""
    cells = {}
    for label, key in (("PID", "pid"), ("FOPID", "fopid")):
        want = np.asarray(getattr(paper_table, key), dtype=float)
        errors = {
            name: float(np.max(np.abs(np.asarray(getattr(res, key)) - want) / np.abs(want)))
            for name, res in tables.items()
        }
        best = min(errors, key=errors.get)
        verdict = "reproduced" if errors[best] <= REPRODUCED_RTOL else "not reproduced"
        cells[label] = {
            "Table 1": f"{verdict}: closest variant `{best}` is off by "
            f"{100 * errors[best]:.0f} %"
        }
    return cells
