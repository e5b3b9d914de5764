"""Figures and table for docs/approximations.rst: approximation errors of s^0.5.

Writes into ``docs/_static/generated/``:

* ``approx_error.png``: error against the exact ``(j omega)^0.5`` versus the order
  (left) and versus the position in the band for order 5 (right), for each method;
* ``approx_error_table.rst``: the same maxima as a table (included by the page);
* ``approx_error_position_table.rst``: the error of order 5 by position in the band;
* ``discretize_error.png``: error of each discretisation method of ``s^0.5`` up to
  Nyquist.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fotf  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"
ALPHA = 0.5
BAND = (1e-3, 1e3)
INNER = np.geomspace(1e-2, 1e2, 801)
ORDERS = (1, 2, 3, 4, 5, 6, 7)


def _methods(N: int) -> dict:
    """Approximations with comparable pole/zero budgets for Oustaloup order N."""
    return {
        "oustaloup": fotf.oustaloup(ALPHA, BAND, N),
        "refined_oustaloup": fotf.refined_oustaloup(ALPHA, BAND, N),
        "crone": fotf.crone(ALPHA, BAND, 2 * N + 1),
        "matsuda": fotf.matsuda(ALPHA, BAND, 2 * N + 1),
    }


def _errors(H, omega):
    ratio = H(1j * omega) / (1j * omega) ** ALPHA
    return 20 * np.log10(np.abs(ratio)), np.degrees(np.angle(ratio))


def _table_rows():
    rows = []
    for N in (2, 3, 5, 7):
        for name, H in _methods(N).items():
            mag, ph = _errors(H, INNER)
            rows.append((name, f"N = {N}", len(H.poles()), np.abs(mag).max(), np.abs(ph).max()))
    for k in (1, 2, 3):
        H = fotf.carlson(ALPHA, order=k)
        mag, ph = _errors(H, INNER)
        rows.append(
            ("carlson", f"{k} iterations", len(H.poles()), np.abs(mag).max(), np.abs(ph).max())
        )
    return rows


def _write_table(path: Path) -> None:
    lines = [
        ".. list-table:: Largest error against (j omega)^0.5 over [1e-2, 1e2] rad/s "
        "(band [1e-3, 1e3]; Carlson centred at 1 rad/s)",
        "   :header-rows: 1",
        "",
        "   * - method",
        "     - order",
        "     - degree",
        "     - max mag. error (dB)",
        "     - max phase error (deg)",
    ]
    for name, order, deg, mag, ph in _table_rows():
        lines += [
            f"   * - ``{name}``",
            f"     - {order}",
            f"     - {deg}",
            f"     - {mag:.3g}",
            f"     - {ph:.3g}",
        ]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


#: positions in the band [1e-3, 1e3] (decades from the centre 1 rad/s)
POSITIONS = (
    ("centre decade [1e-0.5, 1e0.5]", -0.5, 0.5),
    ("1-2 decades from centre", 1.0, 2.0),
    ("2-2.5 decades (inner half of the edge decade)", 2.0, 2.5),
    ("2.5-3 decades (up to the band edge)", 2.5, 3.0),
)


def _write_position_table(path: Path) -> None:
    """Largest error in sub-ranges of the band, order 5 (both sides of the centre)."""
    lines = [
        ".. list-table:: Largest error against (j omega)^0.5 by position in the band "
        "[1e-3, 1e3] (Oustaloup and refined N = 5, CRONE and Matsuda 11; "
        "magnitude dB / phase deg)",
        "   :header-rows: 1",
        "",
        "   * - position",
    ]
    methods = _methods(5)
    lines += [f"     - ``{name}``" for name in methods]
    for label, lo, hi in POSITIONS:
        if lo < 0:
            omega = np.logspace(lo, hi, 201)
        else:  # the same distance from the centre on both sides
            up = np.logspace(lo, hi, 201)
            omega = np.r_[1.0 / up, up]
        lines.append(f"   * - {label}")
        for H in methods.values():
            mag, ph = _errors(H, omega)
            lines.append(f"     - {np.abs(mag).max():.2g} / {np.abs(ph).max():.2g}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _approx_figure(path: Path) -> None:
    fig, axs = plt.subplots(2, 2, figsize=(10, 6.5), sharex="col")
    per_order = {name: ([], []) for name in _methods(1)}
    for N in ORDERS:
        for name, H in _methods(N).items():
            mag, ph = _errors(H, INNER)
            per_order[name][0].append(np.abs(mag).max())
            per_order[name][1].append(np.abs(ph).max())
    for name, (mags, phs) in per_order.items():
        axs[0, 0].semilogy(ORDERS, mags, "o-", label=name)
        axs[1, 0].semilogy(ORDERS, phs, "o-", label=name)
    axs[0, 0].set_ylabel("max |mag. error| (dB)")
    axs[1, 0].set_ylabel("max |phase error| (deg)")
    axs[1, 0].set_xlabel("Oustaloup order N (CRONE, Matsuda: 2N+1)")
    axs[0, 0].set_title("error over [1e-2, 1e2] vs order")
    axs[0, 0].legend(fontsize=8)
    omega = np.geomspace(1e-4, 1e4, 1601)
    for name, H in _methods(5).items():
        mag, ph = _errors(H, omega)
        axs[0, 1].semilogx(omega, mag, label=name)
        axs[1, 1].semilogx(omega, ph, label=name)
    for ax in axs[:, 1]:
        for edge in BAND:
            ax.axvline(edge, color="0.6", lw=0.8, ls="--")
    axs[0, 1].set_ylim(-3, 3)
    axs[1, 1].set_ylim(-30, 30)
    axs[0, 1].set_title("error vs frequency, N = 5 (band dashed)")
    axs[0, 1].set_ylabel("mag. error (dB)")
    axs[1, 1].set_ylabel("phase error (deg)")
    axs[1, 1].set_xlabel("omega (rad/s)")
    for ax in axs.flat:
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _discretize_figure(path: Path) -> None:
    dt = 0.01
    wn = np.pi / dt
    G = fotf.FOTF([1.0], [ALPHA], [1.0], [0.0])
    frac = np.geomspace(1e-3, 0.99, 400)
    omega = frac * wn
    systems = {
        "tustin (Oustaloup N=5, [1e-1, 1e3])": fotf.discretize_ss(
            G, dt, order=5, band=(1e-1, 1e3)
        ),
        "cfe_tustin (order 5)": fotf.discretize(G, dt, "cfe_tustin", order=5),
        "cfe_al_alaoui (order 5)": fotf.discretize(G, dt, "cfe_al_alaoui", order=5),
        "pse_al_alaoui (order 1000)": fotf.discretize(G, dt, "pse_al_alaoui", order=1000),
        "pse_tustin (order 1000)": fotf.discretize(G, dt, "pse_tustin", order=1000),
        "gl (order 1000)": fotf.discretize(G, dt, "gl", order=1000),
    }
    exact = G(1j * omega)
    fig, axs = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for name, H in systems.items():
        resp = np.asarray(H.frequency_response(omega).complex).ravel()
        ratio = resp / exact
        axs[0].semilogx(frac, 20 * np.log10(np.abs(ratio)), label=name)
        axs[1].semilogx(frac, np.degrees(np.angle(ratio)), label=name)
    axs[0].set_ylim(-6, 6)
    axs[1].set_ylim(-45, 45)
    axs[0].set_ylabel("mag. error (dB)")
    axs[1].set_ylabel("phase error (deg)")
    axs[1].set_xlabel("omega / omega_Nyquist   (dt = 0.01 s)")
    axs[0].set_title("discretisations of s^0.5 against the exact response")
    axs[0].legend(fontsize=7)
    for ax in axs:
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    _write_table(OUT / "approx_error_table.rst")
    _write_position_table(OUT / "approx_error_position_table.rst")
    _approx_figure(OUT / "approx_error.png")
    _discretize_figure(OUT / "discretize_error.png")


if __name__ == "__main__":
    main()
