"""Benchmark of analysis.sweep at the scale of issue #12.

Rows (see ``benchmarks/run.py``):

* a 1000-point ``(lam, mu)`` grid of the exact FOPID loop's ISE
  (``evaluate="loop"``, Parseval), serial and on two worker processes; target
  <= 5 s; the error column is the largest difference between the two tables
  (they must be equal);
* the same grid as 1000 full nonlinear FOPID simulations (``"simulink"``
  variant, dt = 0.01, 60 s) on two worker processes against the serial run in
  this process; targets <= 30 s and a speed-up >= 1.7. The workers are warmed up
  first (one short simulation each: numba compiles per process unless its disk
  cache is populated), and that warm-up is its own informational row. The two
  long runs are timed once each, not best of 3.
"""

from __future__ import annotations

import functools
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from analysis import Scenario, objective, sweep
from analysis.studies import LAM_GRID, _ise_point

# mu < 1: the simulator's FOPID realisations take mu in [0, 1)
GRID = {"lam": list(LAM_GRID), "mu": [float(v) for v in np.round(np.linspace(0.04, 0.96, 25), 6)]}


def _orders_point(lam: float, mu: float, variant: str = "simulink") -> dict:
    """ISE per axis (mean) of the full simulation at the paper's gains (sweep task)."""
    ise = objective("fopid", {"lam": lam, "mu": mu}, evaluate="simulation", variant=variant)
    return {"ise": float(np.mean(ise))}


def _warm_simulator(variant: str = "simulink") -> None:
    """One short run: compiles the simulator in this process (a worker initializer)."""
    objective("fopid", None, evaluate="simulation", variant=variant,
              scenario=Scenario(step_times=(0.1, 0.2), t_final=0.5))


def _timed(fun):
    t0 = time.perf_counter()
    out = fun()
    return time.perf_counter() - t0, out


def run() -> list[tuple]:
    rows = []
    loop = functools.partial(_ise_point, kp=3.0, ki=0.1, kd=1.0, variant="exact")
    objective("fopid", None)  # warm-up of the imports
    t_serial, serial = _timed(lambda: sweep(loop, GRID, progress=False))
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(abs, [1, 2]))  # start the workers
        t_par, par = _timed(lambda: sweep(loop, GRID, pool, progress=False))
    diff = float(np.nanmax(np.abs(serial["ise"].to_numpy() - par["ise"].to_numpy())))
    rows.append(("1000-point (lam, mu) loop grid, serial", t_serial, None, None, None,
                 "seconds <= 5"))
    rows.append(("1000-point (lam, mu) loop grid, 2 processes", t_par, t_serial,
                 t_serial / t_par, diff, "seconds <= 5, error <= 0"))

    n_cpu = os.cpu_count() or 1
    _warm_simulator()
    t_serial, serial = _timed(lambda: sweep(_orders_point, GRID, progress=False))
    with ProcessPoolExecutor(2, initializer=_warm_simulator) as pool:
        t_warm, _ = _timed(lambda: list(pool.map(time.sleep, [0.2, 0.2])))
        t_par, par = _timed(lambda: sweep(_orders_point, GRID, pool, progress=False))
    diff = float(np.max(np.abs(serial["ise"].to_numpy() - par["ise"].to_numpy())))
    rows.append(("2 workers' warm-up (numba compile or cache load)", t_warm, None, None,
                 None, ""))
    rows.append((f"1000 FOPID simulations (simulink, dt 0.01), 2 processes on {n_cpu} CPUs",
                 t_par, t_serial, t_serial / t_par, diff,
                 "seconds <= 30, ratio >= 1.7, error <= 0"))
    return rows
