"""Parameter sweeps: a function over a grid, serially or on any executor.

:func:`sweep` calls ``function(**point)`` for every point of a grid and
collects the results in a :class:`pandas.DataFrame` in grid order, one column
per parameter and per metric. The points run in this process, or on any
:class:`concurrent.futures.Executor`: a ``ProcessPoolExecutor`` on one machine,
or a Dask cluster through ``distributed.Client(...).get_executor()``, which is
the documented way to spread a sweep over many machines (see :doc:`/tuning`).

Worker processes are long-lived in both cases, so the simulator's numba kernels
are compiled once per worker (on its first task) and stay warm for the others;
the function must be picklable (a module-level function or a
:func:`functools.partial` of one; Dask also ships closures).

A point that raises stops the sweep: :class:`SweepError` names the point and
carries the rows already computed (``error.partial``), so nothing is lost.
"""

from __future__ import annotations

import inspect
import itertools
import math
import numbers
import pickle
import sys
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from fotf.config import get_default, register_default

__all__ = ["SweepError", "grid_points", "sweep", "write_table"]

#: largest Cartesian grid (each point becomes a dict, a task and a table row)
register_default("sweep.max_points", 1_000_000)


class SweepError(RuntimeError):
    """A point of a sweep failed.

    Parameters
    ----------
    message : str
        What failed, naming the point.
    point : dict
        The failing parameter set.
    index : int
        Its position in the grid.
    partial : pandas.DataFrame
        The rows computed before the failure (grid order, an ``index`` column).

    Examples
    --------
    >>> import pandas as pd
    >>> from analysis.sweeps import SweepError
    >>> SweepError("failed", {"a": 1}, 3, pd.DataFrame()).index
    3
    """

    def __init__(self, message: str, point: dict[str, Any], index: int, partial: Any) -> None:
        super().__init__(message)
        self.point = point
        self.index = index
        self.partial = partial


def grid_points(grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]]) -> list[dict]:
    """The points of a grid, in order.

    Parameters
    ----------
    grid : mapping or sequence of mappings
        ``{name: values}`` (the Cartesian product, the last name varying
        fastest) or explicit points ``[{name: value, ...}, ...]`` (all with the
        same names).

    Returns
    -------
    list of dict
        The points.

    Raises
    ------
    ValueError
        For an empty grid, a name with no values, points with different names, or a
        product of more than ``sweep.max_points`` points (default 1 000 000, a
        fotf.config knob), refused before any point is built.
    TypeError
        For anything else.

    Examples
    --------
    >>> from analysis.sweeps import grid_points
    >>> grid_points({"a": [1, 2], "b": [0.5]})
    [{'a': 1, 'b': 0.5}, {'a': 2, 'b': 0.5}]
    >>> grid_points({})
    Traceback (most recent call last):
    ...
    ValueError: grid must hold at least one parameter with values, got {}
    """
    if isinstance(grid, Mapping):
        if not grid:
            raise ValueError(f"grid must hold at least one parameter with values, got {grid!r}")
        values = {}
        for name, vals in grid.items():
            if not isinstance(name, str):
                raise TypeError(f"grid names must be strings, got {name!r}")
            if isinstance(vals, str | bytes) or not hasattr(vals, "__iter__"):
                raise TypeError(f"grid[{name!r}] must be a sequence of values, got {vals!r}")
            vals = list(vals)
            if not vals:
                raise ValueError(f"grid[{name!r}] has no values")
            values[name] = vals
        names = list(values)
        total = math.prod(len(v) for v in values.values())
        top = int(get_default("sweep.max_points"))
        if total > top:
            sizes = " x ".join(f"{len(v)} {n}" for n, v in values.items())
            raise ValueError(
                f"grid has {sizes} = {total} points, above the limit {top} (the knob "
                "fotf.config 'sweep.max_points'; each point is a dict and a table row): "
                "split the sweep or raise the limit")
        combos = itertools.product(*values.values())
        return [dict(zip(names, combo, strict=True)) for combo in combos]
    if isinstance(grid, str | bytes) or not isinstance(grid, Sequence):
        raise TypeError(
            f"grid must be a mapping of names to values or a list of points, got {grid!r}"
        )
    points = [dict(p) if isinstance(p, Mapping) else None for p in grid]
    if not points:
        raise ValueError("grid must hold at least one point, got an empty list")
    if any(p is None for p in points):
        raise TypeError("every point of a list grid must be a mapping of names to values")
    keys = set(points[0])
    for i, p in enumerate(points):
        if set(p) != keys:
            raise ValueError(
                f"every point must have the same names; point 0 has {sorted(keys)}, "
                f"point {i} has {sorted(p)}"
            )
    return points


def _check_names(function: Callable, names: list[str]) -> None:
    try:
        sig = inspect.signature(function)
    except (TypeError, ValueError):  # builtins without a signature: let the call decide
        return
    params = sig.parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    accepted = [n for n, p in params.items() if p.kind in (
        inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)]
    for name in names:
        if name not in accepted:
            raise ValueError(
                f"the function {getattr(function, '__name__', function)!r} takes no "
                f"parameter {name!r} (it takes {accepted})"
            )


def _row(point: dict[str, Any], out: Any) -> dict[str, Any]:
    row = dict(point)
    if isinstance(out, Mapping):
        for key, value in out.items():
            if key in point:
                raise ValueError(f"the metric {key!r} has the name of a parameter")
            row[str(key)] = value
    elif isinstance(out, numbers.Number):
        row["value"] = out
    else:
        raise TypeError(
            f"the function must return a mapping of metric names to values or a number, "
            f"got {type(out).__name__} at {point}"
        )
    return row


def _frame(rows: dict[int, dict[str, Any]]) -> Any:
    import pandas as pd

    order = sorted(rows)
    return pd.DataFrame([rows[i] for i in order], index=pd.Index(order, name="index"))


def _call_chunk(function: Callable, points: list[dict[str, Any]]) -> tuple[list, Any]:
    """Run consecutive points in one task; stop at the first failure and return it."""
    out = []
    for point in points:
        try:
            out.append(function(**point))
        except Exception as exc:  # noqa: BLE001 - handed back to sweep, which raises
            return out, exc
    return out, None


def sweep(
    function: Callable[..., Any],
    grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]],
    executor: Executor | None = None,
    progress: bool = True,
    chunksize: int | None = None,
) -> Any:
    """Evaluate `function` on every point of `grid`.

    Parameters
    ----------
    function : callable
        Called as ``function(**point)``; returns a mapping of metric names to
        values, or a number (column ``value``).
    grid : mapping or sequence of mappings
        See :func:`grid_points`.
    executor : concurrent.futures.Executor, optional
        Where to run the points (default: here, one after the other). A Dask
        ``Client.get_executor()`` spreads them over a cluster.
    progress : bool, default True
        A tqdm bar (never when stdout is not a terminal).
    chunksize : int, optional
        Consecutive points per executor task (default: the grid in about 64
        tasks), which amortises the per-task cost of short points.

    Returns
    -------
    pandas.DataFrame
        One row per point, in grid order (index ``0..n-1``), the parameter
        columns first. ``df.to_csv(path)`` / ``df.to_parquet(path)`` save it
        (or :func:`write_table`).

    Raises
    ------
    ValueError
        For an empty grid or a parameter name that `function` does not take.
    SweepError
        When a point raises: the message names the point, ``partial`` holds the
        rows computed so far and the original exception is the ``__cause__``.

    Examples
    --------
    >>> from analysis import sweep
    >>> df = sweep(lambda a, b: {"sum": a + b}, {"a": [1, 2], "b": [10, 20]}, progress=False)
    >>> df["sum"].tolist()
    [11, 21, 12, 22]
    >>> sweep(lambda a: a, {"c": [1]})
    Traceback (most recent call last):
    ...
    ValueError: the function '<lambda>' takes no parameter 'c' (it takes ['a'])
    """
    if not callable(function):
        raise TypeError(f"function must be callable, got {function!r}")
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, got {executor!r}")
    if chunksize is not None and (not isinstance(chunksize, int) or chunksize < 1):
        raise ValueError(f"chunksize must be an integer >= 1, got {chunksize!r}")
    points = grid_points(grid)
    _check_names(function, list(points[0]))
    from tqdm.auto import tqdm

    rows: dict[int, dict[str, Any]] = {}
    bar = tqdm(total=len(points), desc="sweep",
               disable=not progress or not sys.stdout.isatty())

    def fail(i: int, exc: BaseException) -> None:
        raise SweepError(
            f"sweep point {i} {points[i]} failed: {type(exc).__name__}: {exc} "
            f"({len(rows)} of {len(points)} rows computed are in .partial)",
            points[i], i, _frame(rows),
        ) from exc

    if isinstance(executor, ProcessPoolExecutor):
        try:
            pickle.dumps(function)
        except Exception as exc:  # noqa: BLE001 - any pickling failure, re-raised as SweepError
            bar.close()
            fail(0, TypeError(f"function {getattr(function, '__qualname__', function)!r} "
                              "cannot be pickled for a ProcessPoolExecutor (define it at "
                              f"module level, not as a lambda or local function): {exc}"))
    with bar:
        if executor is None:
            for i, point in enumerate(points):
                try:
                    rows[i] = _row(point, function(**point))
                except Exception as exc:  # noqa: BLE001 - re-raised as SweepError
                    fail(i, exc)
                bar.update(1)
        else:
            size = chunksize or max(1, math.ceil(len(points) / 64))
            starts = range(0, len(points), size)
            futures: dict[Future, int] = {
                executor.submit(_call_chunk, function, points[i:i + size]): i for i in starts
            }
            pending = set(futures)
            failure: tuple[int, BaseException] | None = None
            while pending and failure is None:
                done, pending = wait(pending, return_when="FIRST_COMPLETED")
                for fut in sorted(done, key=futures.get):
                    first = futures[fut]
                    try:
                        results, exc = fut.result()
                        for k, out in enumerate(results):
                            rows[first + k] = _row(points[first + k], out)
                            bar.update(1)
                        if exc is not None:
                            failure = failure or (first + len(results), exc)
                    except Exception as bad:  # noqa: BLE001 - re-raised as SweepError
                        failure = failure or (first + sum(
                            1 for j in range(first, first + size) if j in rows), bad)
            if failure is not None:
                for other in pending:
                    other.cancel()
                # keep what the chunks still running finish: nothing computed is lost
                for other in pending:
                    if other.cancelled():
                        continue
                    try:
                        results, _ = other.result()
                    except Exception:  # noqa: BLE001 - this chunk failed too; the first is reported
                        continue
                    for k, out in enumerate(results):
                        rows[futures[other] + k] = _row(points[futures[other] + k], out)
                fail(*failure)
    return _frame(rows)


def write_table(df: Any, path: str | Path) -> Path:
    """Save a sweep's DataFrame as CSV or Parquet, by the file's suffix.

    Parameters
    ----------
    df : pandas.DataFrame
        The table.
    path : str or pathlib.Path
        ``*.csv`` or ``*.parquet`` (Parquet needs ``pyarrow`` or ``fastparquet``).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        For another suffix.
    ImportError
        For Parquet without an engine.

    Examples
    --------
    >>> import tempfile, pandas as pd
    >>> from analysis.sweeps import write_table
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = write_table(pd.DataFrame({"a": [1.5]}), f"{d}/t.csv")
    ...     p.read_text().splitlines()
    ['index,a', '0,1.5']
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        out = df.copy()
        out.index.name = out.index.name or "index"
        out.to_csv(path)
    elif suffix == ".parquet":
        try:
            df.to_parquet(path)
        except ImportError as exc:
            raise ImportError(
                f"writing {path.name} needs a Parquet engine (pip install pyarrow): {exc}"
            ) from exc
    else:
        raise ValueError(f"path must end in .csv or .parquet, got {path.name!r}")
    return path
