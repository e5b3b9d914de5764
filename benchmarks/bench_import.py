"""Start-up cost of ``import fotf`` against ``import control`` (issue 19), side by side.

Each is imported in fresh subprocesses, alternately, ``REPEATS`` times; the row is the
median extra time of ``import fotf`` over ``import control`` (fotf imports control,
so the difference is fotf's own cost), target at most 0.25 s. sympy, numba and
matplotlib.pyplot are imported by fotf only where they are used; the row's name says
whether ``import fotf`` loaded any of them beyond what ``import control`` loads.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5
LAZY = ("sympy", "numba", "matplotlib.pyplot")

_PROBE = """
import json, sys, time
t0 = time.perf_counter()
import {module}
t1 = time.perf_counter()
print(json.dumps({{"seconds": t1 - t0, "loaded": [m for m in {lazy!r} if m in sys.modules]}}))
"""


def _probe(module: str) -> dict:
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    code = _PROBE.format(module=module, lazy=LAZY)
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run():
    """Rows ``(name, seconds, baseline_seconds, ratio, error, target)``."""
    fotf_s, control_s, extra = [], [], set()
    for _ in range(REPEATS):
        c, f = _probe("control"), _probe("fotf")
        control_s.append(c["seconds"])
        fotf_s.append(f["seconds"])
        extra |= set(f["loaded"]) - set(c["loaded"])
    f_med, c_med = statistics.median(fotf_s), statistics.median(control_s)
    loaded = ", ".join(sorted(extra)) or "none"
    return [(
        f"import fotf minus import control, new processes (median of {REPEATS}: fotf "
        f"{f_med:.2f} s, control {c_med:.2f} s; also loaded by fotf: {loaded})",
        f_med - c_med, c_med, None, None, "seconds <= 0.25",
    )]


if __name__ == "__main__":
    for row in run():
        print(row)
