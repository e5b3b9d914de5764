"""Figure for docs/getting_started.rst: Bode plot of 1/(s^0.5+1), with and without delay."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fotf  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    omega = np.logspace(-2, 2, 400)
    G = fotf.fotf("1/(s^0.5 + 1)", name="G")
    Gd = fotf.fotf("exp(-0.2*s)/(s^0.5 + 1)", name="G_delay")
    fig, axs = plt.subplots(2, 1, figsize=(6.4, 4.8), squeeze=False)
    fotf.bode_plot([G, Gd], omega, ax=axs)
    fig.savefig(OUT / "getting_started_bode.png", dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    main()
