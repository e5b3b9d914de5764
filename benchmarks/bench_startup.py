"""Start-up cost of a simulation in a new process, with and without numba's cache.

For each variant of :data:`uam.paper.VARIANTS`, in fresh subprocesses: the time of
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


def run():
    """Rows ``(name, seconds, baseline_seconds, ratio, error, target)``."""
    import uam

    rows = []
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
