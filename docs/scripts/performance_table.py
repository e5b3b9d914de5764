"""Table for docs/performance.rst from ``benchmarks/results.json`` (``make bench-publish``).

The documentation build does not run the benchmarks (they take minutes and their
timings need a quiet machine); it formats the last saved run. Writes
``docs/_static/generated/performance_table.rst``.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "_static" / "generated"
RESULTS = ROOT / "benchmarks" / "results.json"


def _status():
    """benchmarks/run.py's ``status``: the verdict by today's rule, not the saved one."""
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "benchmarks" / "run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.status


def _cell(value, spec: str) -> str:
    return "–" if value is None else format(value, spec)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    data = json.loads(RESULTS.read_text(encoding="utf-8"))
    lines = [
        f"Saved run: {data['cpus']} CPUs, load average {data['load']:.1f} when it ran "
        "(wall-clock, best of 3 after a warm-up).",
        "",
        ".. list-table::",
        "   :header-rows: 1",
        "",
        "   * - benchmark (module: method, size)",
        "     - time (s)",
        "     - baseline (s)",
        "     - speed-up",
        "     - error",
        "     - target: status",
    ]
    status = _status()
    for r in data["rows"]:
        verdict = status((r["name"], r["seconds"], r["baseline"], r["ratio"], r["error"],
                          r["target"]))
        cells = [
            f"{r['module'].removeprefix('bench_')}: {r['name']}",
            _cell(r["seconds"], ".4f"),
            _cell(r["baseline"], ".3f"),
            _cell(r["ratio"], ".1f"),
            _cell(r["error"], ".1e"),
            f"{r['target'] or 'none'}: {verdict}",
        ]
        lines.append("   * - " + cells[0])
        lines += [f"     - {c}" for c in cells[1:]]
    (OUT / "performance_table.rst").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
