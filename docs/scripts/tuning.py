"""Table and figure for docs/tuning.rst: the paper's tuning question, and the (lam, mu) map."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from analysis import studies  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    tuning = studies.paper_tuning_study(progress=False)
    (OUT / "tuning_table.rst").write_text(tuning.to_rst(), encoding="utf-8")
    (OUT / "tuning_verdict.rst").write_text(f"**{tuning.verdict()}**\n", encoding="utf-8")
    lm = studies.lambda_mu_study(progress=False)
    fig, ax = plt.subplots(figsize=(7, 5))
    studies.lambda_mu_plot(lm, ax=ax)
    fig.savefig(OUT / "tuning_lambda_mu.png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    best, paper = lm.best, lm.paper
    (OUT / "tuning_lambda_mu.rst").write_text(
        f"Grid optimum: :math:`\\lambda = {best['lam']:.3g}`, :math:`\\mu = {best['mu']:.3g}`, "
        f"ISE {best['ise']:.4f}; the paper's :math:`\\lambda = {paper['lam']:g}`, "
        f":math:`\\mu = {paper['mu']:g}`: ISE {paper['ise']:.4f} ({lm.ise.size} points).\n",
        encoding="utf-8",
    )


if __name__ == "__main__":
    main()
