"""Start-up cost: importing the package, and a simulation in a new process.

The first row is ``python -c "import fotf"`` in a new process (wall-clock of the
whole process, best of 3) beside ``python -c "import control"`` (its baseline),
timed alternately in the same run: what a user of the library waits for before
their first line runs, and how much of it python-control itself costs. It has no
target (an informational row: the import of fotf includes python-control's).

Then, for each variant of :data:`uam.paper.VARIANTS`, in fresh subprocesses: the time of
``import uam`` and of the first ``uam.paper.run(variant, t_final=1.0)``, once with
an empty numba cache (``NUMBA_CACHE_DIR`` a new folder: everything is compiled and
written to the cache) and once more with that cache (nothing compiled). Rows: the
warm first run (target <= 1 s, imports not counted) against the cold one as the
baseline; the import times are in the row names.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_PROBE = """
import json, time
t0 = time.perf_counter()
import uam
t1 = time.perf_counter()
uam.paper.run({variant!r}, t_final=1.0)
t2 = time.perf_counter()
print(json.dumps({{"import": t1 - t0, "first_run": t2 - t1}}))
"""


def _probe(variant: str, cache: str) -> dict[str, float]:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, "-c", _PROBE.format(variant=variant)], env=env,
                         cwd=ROOT, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _process_seconds(code: str) -> float:
    """Wall-clock seconds of ``python -c code`` in a new process."""
    env = dict(os.environ, MPLBACKEND="Agg")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, check=True)
    return time.perf_counter() - t0


def import_row(repeat: int = 3) -> tuple:
    """The row ``python -c "import fotf"`` beside ``python -c "import control"``."""
    _process_seconds("import fotf")  # warm-up: the OS's file cache, .pyc files
    fotf_s, control_s = [], []
    for _ in range(repeat):  # alternated, so that a change in load hits both
        control_s.append(_process_seconds("import control"))
        fotf_s.append(_process_seconds("import fotf"))
    return ('python -c "import fotf" in a new process (baseline: python -c "import control")',
            min(fotf_s), min(control_s), None, None, "")


def run():
    """Rows ``(name, seconds, baseline_seconds, ratio, error, target)``."""
    import uam

    rows = [import_row()]
    for variant in uam.paper.VARIANTS:
        with tempfile.TemporaryDirectory() as cache:
            cold = _probe(variant, cache)
            warm = _probe(variant, cache)
        rows.append((
            f"first paper.run({variant!r}, t_final=1) in a new process, warm cache "
            f"(baseline: empty cache; import {warm['import']:.2f} s warm, "
            f"{cold['import']:.2f} s cold)",
            warm["first_run"], cold["first_run"], cold["first_run"] / warm["first_run"],
            None, "seconds <= 1.0",
        ))
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
