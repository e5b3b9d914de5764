"""Report section "Approximations of the paper's FOPID loop".

The loop ``L(s) = C(s)/s`` with the paper's FOPID (``kp = 3, ki = 0.1, kd = 1,
lambda = 0.1, mu = 0.8``) is approximated by Oustaloup's and the refined Oustaloup
filters (order 5, bands ``[1e-3, 1e3]`` and ``[1e-2, 1e2]``). The section saves a
Bode overlay (``approx_bode.png``) and tabulates the margins of each approximation
(python-control on the rational loop) against the exact margins (fotf on the exact
response) and the largest in-band error.
"""

from __future__ import annotations

import math
from pathlib import Path

import control
import matplotlib.pyplot as plt
import numpy as np

import fotf
from analysis.loop import fmt_value
from analysis.report import Section, save_figure
from uam.paper import GAINS

__all__ = ["build", "TITLE", "CASES"]

#: section heading
TITLE = "Approximations of the paper's FOPID loop"

#: (method, band, order) of each approximation shown
CASES: tuple[tuple[str, tuple[float, float], int], ...] = (
    ("oustaloup", (1e-3, 1e3), 5),
    ("oustaloup", (1e-2, 1e2), 5),
    ("refined_oustaloup", (1e-3, 1e3), 5),
    ("refined_oustaloup", (1e-2, 1e2), 5),
)

def _loop() -> fotf.FOTF:
    C = fotf.FOPID(**GAINS).to_fotf()
    return fotf.FOTF(C.num, C.num_orders - 1.0, C.den, C.den_orders)


def _label(method: str, band: tuple[float, float], order: int) -> str:
    name = "Oustaloup" if method == "oustaloup" else "refined Oustaloup"
    return f"{name} [{band[0]:g}, {band[1]:g}], N={order}"


def _bode(L: fotf.FOTF, approx: dict, path: Path) -> None:
    omega = np.geomspace(1e-4, 1e4, 1200)
    fig, (ax_mag, ax_ph) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    exact = L(1j * omega)
    ax_mag.semilogx(omega, 20 * np.log10(np.abs(exact)), "k", lw=2.5, label="exact")
    ax_ph.semilogx(omega, np.degrees(np.angle(exact)), "k", lw=2.5, label="exact")
    for label, H in approx.items():
        resp = np.asarray(H(1j * omega)).ravel()
        ax_mag.semilogx(omega, 20 * np.log10(np.abs(resp)), lw=1.2, label=label)
        ax_ph.semilogx(omega, np.degrees(np.unwrap(np.angle(resp))), lw=1.2, label=label)
    for ax in (ax_mag, ax_ph):
        for edge in (1e-3, 1e-2, 1e2, 1e3):
            ax.axvline(edge, color="0.7", lw=0.8, ls="--")
        ax.grid(True, which="both", alpha=0.3)
    ax_mag.set_ylabel("|L(jω)| (dB)")
    ax_ph.set_ylabel("arg L(jω) (deg)")
    ax_ph.set_xlabel("ω (rad/s)")
    ax_mag.set_title("L(s) = C(s)/s, paper's FOPID: exact and approximations")
    ax_mag.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=90)


def build(outdir: Path, loops=None) -> Section:
    """Build the section: Bode overlay and the margins/error table.

    Parameters
    ----------
    outdir : pathlib.Path
        Folder where ``approx_bode.png`` is saved.
    loops : sequence of analysis.Loop, optional
        The report's loops (unused: the section is about the paper's FOPID; the
        argument gives every section one signature).

    Returns
    -------
    Section
        Title, Markdown body and the figure.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from analysis.sections.approx_section import build
    >>> with tempfile.TemporaryDirectory() as d:
    ...     sec = build(Path(d))
    ...     sec.figures[0].name
    'approx_bode.png'
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    L = _loop()
    gm, pm, _, _, wgc, _ = fotf.stability_margins(L)
    rows = [
        "| loop | gain margin | phase margin (deg) | ω_gc (rad/s) "
        "| max in-band mag. error (dB) | max in-band phase error (deg) |",
        "|---|---|---|---|---|---|",
        f"| exact | {fmt_value(gm)} | {fmt_value(pm)} | {fmt_value(wgc)} | – | – |",
    ]
    approx = {}
    gms = [gm]
    dpm: dict[str, float] = {}
    for method, band, order in CASES:
        label = _label(method, band, order)
        # the realisation as a cascade of sections: the degree-27 polynomial form is
        # ill-conditioned (fotf.PolynomialFormWarning), its poles and zeros are not
        H = fotf.to_ss(L, method, band, order)
        approx[label] = H
        agm, apm, _, _, awgc, _ = control.stability_margins(H)
        err = fotf.approximation_error(L, H, band=band)
        dpm[method] = max(dpm.get(method, 0.0), abs(apm - pm))
        gms.append(agm)
        rows.append(
            f"| {label} | {fmt_value(agm)} | {fmt_value(apm)} | {fmt_value(awgc)} "
            f"| {err.max_mag_error_db:.3g} | {err.max_phase_error_deg:.3g} |"
        )
    path = outdir / "approx_bode.png"
    _bode(L, approx, path)
    inside = all(b[0] * 10 <= wgc <= b[1] / 10 for _, b, _ in CASES)
    where = "lies at least a decade inside" if inside else "is not a decade inside"
    if all(math.isinf(g) for g in gms):
        gm_text = (
            "There is no phase crossover, exact or approximated, so the gain margin "
            "is infinite."
        )
    else:
        gm_text = (
            "The gain margins are compared in the table (finite where a phase "
            "crossover exists)."
        )
    text = f"""
The open loop of one error axis with the paper's FOPID,
L(s) = (s^0.8 + 3 + 0.1 s^-0.1)/s, replaced by rational approximations of each
fractional power (`fotf.to_ss`: the poles and zeros of `fotf.approximate` realised
as a cascade of sections; order N = 5, i.e. 11 pole/zero pairs per power for
Oustaloup and 13 for the refined filter). Exact margins are computed on
the exact frequency response (`fotf.stability_margins`); the approximations' margins
by `control.stability_margins` on the rational loop. The in-band errors are the
largest over each approximation's own band (`fotf.approximation_error`).

{chr(10).join(rows)}

The gain crossover (about {wgc:.3g} rad/s) {where} every band. The
Oustaloup loops reproduce the exact phase margin within {dpm["oustaloup"]:.2g} degrees.
The refined filter carries a constant magnitude bias of 20·r·log10(d/b) dB for each
power (b = 10, d = 9, as published), which moves the crossover and changes the phase
margin by up to {dpm["refined_oustaloup"]:.2g} degrees, in exchange for a flatter phase
near the band edges. The in-band maxima occur at the band edges; outside its band each
approximation tends to integer-order behaviour (dashed lines: band edges).
{gm_text}

![Bode plot: exact loop and its approximations]({path.name})
"""
    return Section(TITLE, text.strip(), [path])
