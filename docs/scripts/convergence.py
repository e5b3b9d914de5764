"""Figure for docs/time_domain.rst: error versus step size for each grid method.

Writes ``docs/_static/generated/convergence.png`` with four panels:

* step response of ``1/(s^0.5 + 1)`` on ``[0, 20]``, max error against the exact
  ``1 - erfcx(sqrt(t))`` over the whole grid;
* step response of ``1/(0.8 s^2.2 + 0.5 s^0.9 + 1)``, max error at seven times
  against mpmath's Talbot inversion at 50 digits;
* the streaming operator: Caputo ``D^0.6 t^3`` at ``t = 1`` against
  ``Gamma(4)/Gamma(3.4)``, with the Oustaloup filter for comparison;
* the streaming operator on a generic smooth signal, Caputo ``D^0.6 e^t`` at
  ``t = 1`` (no starting weights: BDF3 drops to order 2).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mpmath as mp  # noqa: E402
import numpy as np  # noqa: E402
from scipy.special import erfcx  # noqa: E402

import fotf  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"
STEPS = 0.04 / 2.0 ** np.arange(6)
METHODS = [("gl", None, "GL (order 1)"), ("flmm", 2, "FLMM BDF2"), ("flmm", 3, "FLMM BDF3")]


def _grid(T: float, h: float) -> np.ndarray:
    return h * np.arange(int(round(T / h)) + 1)


def half_order() -> dict[str, list[float]]:
    G = fotf.FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    errs: dict[str, list[float]] = {}
    for method, order, label in METHODS:
        for h in STEPS:
            t = _grid(20.0, h)
            y = fotf.step_response(G, t, method=method, order=order).outputs
            errs.setdefault(label, []).append(float(np.max(np.abs(y - 1 + erfcx(np.sqrt(t))))))
    return errs


def three_term() -> dict[str, list[float]]:
    G = fotf.FOTF([1.0], [0.0], [0.8, 0.5, 1.0], [2.2, 0.9, 0.0])
    pts = np.array([0.4, 1.0, 2.0, 4.0, 8.0, 12.0, 20.0])
    with mp.workdps(50):
        a, b = mp.mpf("2.2"), mp.mpf("0.9")

        def F(s):
            return 1 / (s * (mp.mpf("0.8") * s**a + mp.mpf("0.5") * s**b + 1))

        ref = np.array([float(mp.invertlaplace(F, mp.mpf(float(x)), method="talbot"))
                        for x in pts])
    errs: dict[str, list[float]] = {}
    for method, order, label in METHODS:
        for h in STEPS:
            t = _grid(20.0, h)
            y = fotf.step_response(G, t, method=method, order=order).outputs
            idx = np.round(pts / h).astype(int)
            errs.setdefault(label, []).append(float(np.max(np.abs(y[idx] - ref))))
    return errs


def operator() -> dict[str, list[float]]:
    exact = math.gamma(4) / math.gamma(3.4)
    errs: dict[str, list[float]] = {}
    cases = [(m, o, lab) for m, o, lab in METHODS] + [("oustaloup", 6, "Oustaloup N=6")]
    for method, order, label in cases:
        for h in STEPS:
            t = _grid(1.0, h)
            kw = {"band": (1e-3, 1e4)} if method == "oustaloup" else {}
            op = fotf.FractionalOperator(0.6, h, method=method, order=order, **kw)
            errs.setdefault(label, []).append(abs(float(op.process(t**3)[-1]) - exact))
    return errs


def operator_generic() -> dict[str, list[float]]:
    """Caputo D^0.6 e^t at t = 1: z = e^t - 1 = O(t), so BDF3 drops to order 2."""
    with mp.workdps(30):
        # D^a e^t = t^(1-a) E_{1,2-a}(t)
        exact = float(mp.nsum(lambda k: 1 / mp.gamma(k + 2 - mp.mpf("0.6")), [0, mp.inf]))
    errs: dict[str, list[float]] = {}
    for method, order, label in METHODS:
        for h in STEPS:
            t = _grid(1.0, h)
            op = fotf.FractionalOperator(0.6, h, method=method, order=order)
            errs.setdefault(label, []).append(abs(float(op.process(np.exp(t))[-1]) - exact))
    return errs


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    panels = [
        (half_order(), r"step of $1/(s^{0.5}+1)$, max over $[0, 20]$"),
        (three_term(), r"step of $1/(0.8s^{2.2}+0.5s^{0.9}+1)$ vs Talbot"),
        (operator(), r"operator: Caputo $D^{0.6}t^3$ at $t=1$"),
        (operator_generic(), r"operator: Caputo $D^{0.6}e^t$ at $t=1$"),
    ]
    fig, axes = plt.subplots(1, 4, figsize=(17, 4), sharex=True)
    for ax, (errs, title) in zip(axes, panels, strict=True):
        for label, e in errs.items():
            ax.loglog(STEPS, np.maximum(e, 1e-16), "o-", label=label)
        for p, style in ((1, ":"), (2, "--"), (3, "-.")):
            ref = 0.5 * np.max(errs["GL (order 1)"]) * (STEPS / STEPS[0]) ** p
            ax.loglog(STEPS, ref, "k" + style, lw=0.7, label=f"$h^{p}$")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("step $h$ [s]")
        ax.grid(True, which="both", alpha=0.3)
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[0].set_ylabel("max abs error")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "convergence.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
