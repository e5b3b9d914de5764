"""Benchmark harness run by ``make bench``.

Discovers every ``benchmarks/bench_*.py`` module, calls its ``run()`` and prints one
table. ``run()`` returns a list of rows ``(name, seconds, baseline_seconds, ratio,
error, target)``:

``name``
    What was timed (say the problem size).
``seconds``
    Wall-clock time of the timed code, after a warm-up run (numba compilation and
    caches excluded).
``baseline_seconds``
    Time of the reference implementation measured in the same run, or ``None``.
``ratio``
    ``baseline_seconds / seconds`` (speed-up), or ``None``.
``error``
    Maximum error against the exact answer or the reference, or ``None``.
``target``
    Comma-separated conditions on the fields ``seconds``, ``ratio`` and ``error``,
    e.g. ``"seconds <= 0.1, error <= 1e-8"`` (``""`` for an informational row).

Each row is marked PASS, MISS or INFO:

* MISS when a condition fails, when a condition is on a missing value, when the row
  measured a ratio below 1 (a slow-down is never a pass, whatever the target says),
  or when the target accepts a slow-down (a condition ``ratio >= b`` or ``ratio > b``
  with ``b < 1``, or any upper bound on the ratio);
* INFO for a row without a target (and no slow-down);
* PASS otherwise.

The exit status is 0 whenever every module ran, so that a slow shared machine does not
break the build; a benchmark that raises is reported and the exit status is 1.
Usage: ``python benchmarks/run.py [--json PATH] [substring ...]`` runs the modules
whose name contains one of the substrings (all by default); ``--json PATH`` also
writes the table (with the machine's CPU count and load) as JSON. ``make bench``
writes it to the untracked ``benchmarks/latest.json`` (or ``BENCH_OUT=path``);
``make bench-publish`` copies that run to the committed ``benchmarks/results.json``
that the documentation's performance page reads.
"""

from __future__ import annotations

import importlib.util
import json
import operator
import os
import sys
import time
import traceback
from pathlib import Path

_OPS = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt}
_FIELDS = ("seconds", "ratio", "error")


def best_of(fun, repeat: int = 3) -> tuple[float, object]:
    """``(best wall-clock seconds of `repeat` calls, last result)`` after a warm-up call.

    Benchmark modules can use it with ``from run import best_of`` (the harness's
    folder is on ``sys.path`` when it runs).
    """
    fun()  # warm-up: numba compilation, caches
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _conditions(target: str) -> list[tuple[str, str, float]]:
    """``[(field, operator, bound)]`` of a target string such as ``"ratio >= 1"``."""
    out = []
    for cond in filter(None, (c.strip() for c in (target or "").split(","))):
        for sym in ("<=", ">=", "<", ">"):
            if sym in cond:
                field, bound = (p.strip() for p in cond.split(sym, 1))
                break
        else:
            raise ValueError(f"cannot parse target condition {cond!r}")
        if field not in _FIELDS:
            raise ValueError(f"target field must be one of {_FIELDS}, got {field!r}")
        out.append((field, sym, float(bound)))
    return out


def status(row: tuple) -> str:
    """``"PASS"``, ``"MISS"`` or ``"INFO"`` for a row (rules in the module docstring).

    ``row`` is ``(name, seconds, baseline, ratio, error, target)``.

    >>> status(("a", 1.0, 0.9, 0.9, None, "error <= 1"))  # a slow-down: never a pass
    'MISS'
    >>> status(("a", 1.0, 2.0, 2.0, None, "ratio >= 0.8"))  # the target accepts one
    'MISS'
    >>> status(("a", 1.0, 2.0, 2.0, None, "ratio >= 1.5")), status(("a", 1.0, None, None,
    ...        None, ""))
    ('PASS', 'INFO')
    """
    values = dict(zip(("name", "seconds", "baseline", "ratio", "error"), row[:5], strict=True))
    conditions = _conditions(row[5])
    ratio = values["ratio"]
    if ratio is not None and not ratio >= 1:  # a measured slow-down (or NaN)
        return "MISS"
    for field, sym, bound in conditions:
        if field == "ratio" and (sym in ("<", "<=") or bound < 1):
            return "MISS"  # the target itself accepts a slow-down
        value = values[field]
        if value is None or value != value or not _OPS[sym](value, bound):
            return "MISS"
    return "PASS" if conditions else "INFO"


def _fmt(x: float | None, spec: str) -> str:
    width = int(spec.split(".")[0])
    return f"{'-':>{width}}" if x is None else format(x, spec)


def _write_json(path: Path, rows: list[tuple], load: float) -> None:
    """The table as ``{"cpus", "load", "rows": [{field: value}]}``."""
    keys = ("module", "name", "seconds", "baseline", "ratio", "error", "target")
    records = [dict(zip(keys, r, strict=True)) for r in rows]
    for rec, row in zip(records, rows, strict=True):
        rec["status"] = status(tuple(row[1:]))
    data = {"cpus": os.cpu_count(), "load": round(load, 2), "rows": records}
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def main(argv: list[str]) -> int:
    json_path = None
    if "--json" in argv:
        i = argv.index("--json")
        if i + 1 >= len(argv):
            print("--json needs a file name", file=sys.stderr)
            return 2
        json_path = Path(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    here = Path(__file__).resolve().parent
    modules = sorted(here.glob("bench_*.py"))
    if argv:
        modules = [m for m in modules if any(a in m.stem for a in argv)]
    rows, failed = [], False
    for path in modules:
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        try:
            spec.loader.exec_module(mod)
            rows.extend((path.stem, *r) for r in mod.run())
        except Exception:  # report and go on with the other modules
            failed = True
            print(f"benchmark {path.name} failed:\n{traceback.format_exc()}", file=sys.stderr)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{os.cpu_count()} CPUs, load average {load:.1f} (timings are wall-clock, best of 3)")
    wmod = max([len("module")] + [len(r[0]) for r in rows])
    wname = max([len("benchmark")] + [len(r[1]) for r in rows])
    header = (f"{'module':<{wmod}} {'benchmark':<{wname}} {'seconds':>9} {'baseline':>9} "
              f"{'speed-up':>9} {'error':>9}  status  target")
    print(header)
    print("-" * len(header))
    for mod_name, *row in rows:
        name, sec, base, ratio, err, target = row
        print(f"{mod_name:<{wmod}} {name:<{wname}} {_fmt(sec, '9.4f')} {_fmt(base, '9.3f')} "
              f"{_fmt(ratio, '9.2f')} {_fmt(err, '9.1e')}  {status(tuple(row)):<6}  {target}")
    if json_path is not None:
        _write_json(json_path, rows, load)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
