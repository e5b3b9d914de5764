"""Figures and tables for docs/reproducibility.rst: Fig. 6-8 and Table 1 per variant."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
from uam import paper, plots  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "generated"


def _table_rst(results) -> str:
    lines = [
        ".. list-table::",
        "   :header-rows: 1",
        "",
        "   * - variant",
        "     - axis",
        "     - PID paper",
        "     - PID ours",
        "     - FOPID paper",
        "     - FOPID ours",
        "     - % paper",
        "     - % ours",
    ]
    T = paper.TABLE1
    for name, res in results.items():
        for i, ax in enumerate("xyz"):
            cells = [
                f"``{name}``" if i == 0 else "",
                ax,
                f"{T.pid[i]:.4f}",
                f"{res.pid[i]:.4f}",
                f"{T.fopid[i]:.4f}",
                f"{res.fopid[i]:.4f}",
                f"{T.improvement[i]:.2f}",
                f"{res.improvement[i]:.2f}",
            ]
            lines.append(f"   * - {cells[0]}")
            lines += [f"     - {c}" for c in cells[1:]]
    return "\n".join(lines) + "\n"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    results = {name: paper.table1(name) for name in paper.VARIANTS}
    (OUT / "reproducibility_table1.rst").write_text(_table_rst(results), encoding="utf-8")
    runs = results["exact"].run
    plots.save_paper_figures({"PID": runs.pid, "FOPID": runs.fopid}, OUT, prefix="repro_", dpi=90)


if __name__ == "__main__":
    main()
