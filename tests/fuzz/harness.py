"""The contract every fuzzed public call must meet, checked by :func:`assert_clean`.

A call is *clean* when, within a time limit, it either

- returns a result whose numbers are all finite (NaN never; ``inf`` only where the
  caller allows it, e.g. an infinite gain margin), or
- raises one of the accepted exceptions (``ValueError``/``TypeError`` and their
  subclasses by default) whose message names the offending argument (one of
  `names`, a substring match).

Anything else fails with an ``AssertionError`` that says which call, with which
arguments, broke which rule: another exception type (``OverflowError``,
``RecursionError``, ``ZeroDivisionError``, ``MemoryError``, ...), a message that
names none of the arguments, a ``RuntimeWarning``/``ComplexWarning`` during a
call that returned (an overflow that was only warned about), a non-finite result, or a call that
runs past the limit.

The time limit is portable: in the main thread of a POSIX process it interrupts
the call with ``SIGALRM`` (``signal.setitimer``); elsewhere (Windows, a worker
thread) the call runs to completion and fails afterwards if it took too long.

Usage (from any test module; ``tests`` is a package)::

    from tests.fuzz.harness import assert_clean

    out = assert_clean(fotf.carlson, 1e6, names=("order",), seconds=5)
    assert out.raised                     # or: out.value, out.error

``assert_clean`` returns an :class:`Outcome`; its ``value`` can be checked further.
"""

from __future__ import annotations

import contextlib
import math
import numbers
import signal
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, fields, is_dataclass
from typing import Any

import numpy as np

__all__ = ["CallTimeout", "Outcome", "assert_clean", "check_finite", "time_limit"]

#: exceptions a public function may raise for bad input, unless a test says otherwise
ACCEPTED: tuple[type[BaseException], ...] = (ValueError, TypeError)

#: warnings that mean "numerical trouble was not detected": a call that emits one fails
_BAD_WARNINGS: tuple[type[Warning], ...] = (RuntimeWarning, np.exceptions.ComplexWarning)


class CallTimeout(BaseException):
    """Raised inside a call that ran past its time limit.

    A ``BaseException`` so that the code under test cannot swallow it with
    ``except Exception``.
    """


@dataclass
class Outcome:
    """What a clean call did: returned `value` or raised `error` (an accepted one)."""

    value: Any = None
    error: BaseException | None = None
    seconds: float = 0.0

    @property
    def raised(self) -> bool:
        """Whether the call raised an accepted exception."""
        return self.error is not None


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`CallTimeout` in the body after `seconds` (POSIX main thread only).

    Elsewhere this is a no-op; :func:`assert_clean` then checks the elapsed time after
    the call.
    """
    usable = (
        hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
        and seconds > 0
    )
    if not usable:
        yield
        return

    def _on_alarm(signum: int, frame: Any) -> None:
        raise CallTimeout(f"call exceeded {seconds} s")

    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def check_finite(
    value: Any,
    *,
    allow_inf: bool = False,
    allow_nan: bool = False,
    _path: str = "result",
    _depth: int = 0,
):
    """Return ``None`` if every number reachable in `value` is finite, else a description.

    Walks numbers, numpy arrays, sequences, dicts, dataclasses and the public numeric
    attributes of plain objects (``vars(obj)``, e.g. an FOTF's coefficient arrays,
    python-control's ``num``/``den``/``A``.. matrices) up to a small depth.
    """
    if _depth > 4 or value is None or isinstance(value, (str, bytes, bool)):
        return None
    if isinstance(value, numbers.Number):
        z = complex(value)
        parts = (z.real, z.imag)
        if not allow_nan and any(math.isnan(p) for p in parts):
            return f"{_path} is NaN ({value!r})"
        if not allow_inf and any(math.isinf(p) for p in parts):
            return f"{_path} is infinite ({value!r})"
        return None
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            if not allow_nan and np.isnan(value).any():
                return f"{_path} holds NaN"
            if not allow_inf and np.isinf(value).any():
                return f"{_path} holds inf"
            return None
        if value.dtype.kind == "O":
            value = value.ravel().tolist()
        else:
            return None
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, (list, tuple)):
        items = enumerate(value)
    elif is_dataclass(value) and not isinstance(value, type):
        items = ((f.name, getattr(value, f.name)) for f in fields(value))
    elif hasattr(value, "__dict__") and not callable(value) and not isinstance(value, type):
        items = ((k, v) for k, v in vars(value).items() if not k.startswith("_"))
    else:
        return None
    for key, item in items:
        problem = check_finite(
            item,
            allow_inf=allow_inf,
            allow_nan=allow_nan,
            _path=f"{_path}[{key!r}]",
            _depth=_depth + 1,
        )
        if problem:
            return problem
    return None


def _describe(call: Callable, args: Sequence, kwargs: dict) -> str:
    name = getattr(call, "__qualname__", None) or repr(call)
    parts = [_short(a) for a in args] + [f"{k}={_short(v)}" for k, v in kwargs.items()]
    return f"{name}({', '.join(parts)})"


def _short(x: Any) -> str:
    text = repr(x)
    return text if len(text) <= 120 else text[:117] + "..."


def assert_clean(
    call: Callable[..., Any],
    *args: Any,
    names: Sequence[str] = (),
    seconds: float = 5.0,
    accept: tuple[type[BaseException], ...] = ACCEPTED,
    allow_inf: bool = False,
    allow_nan: bool = False,
    check: Callable[[Any], Any] | None = None,
    allow_warnings: tuple[type[Warning], ...] = (),
    **kwargs: Any,
) -> Outcome:
    """Call ``call(*args, **kwargs)`` and assert that it behaves cleanly.

    Parameters
    ----------
    call : callable
        The public function or method under test.
    *args, **kwargs
        Its arguments (keywords other than the ones below are passed through).
    names : sequence of str
        Argument names an error message may mention; if given, a raised accepted
        exception must name at least one (case-sensitive substring). Empty: any message.
    seconds : float
        Time limit of the call (default 5 s).
    accept : tuple of exception types
        Exceptions counted as a clean refusal (default ``(ValueError, TypeError)``).
    allow_inf : bool
        Whether an infinite number in the result is legitimate (default ``False``).
    allow_nan : bool
        Whether NaN is a documented sentinel in the result (python-control's "no
        crossover frequency"); default ``False``. Validate its use with `check`.
    check : callable, optional
        Called with the returned value; may assert more (shape, type, ...).
    allow_warnings : tuple of warning types
        Warnings that are the call's documented answer (e.g.
        :class:`fotf.PolynomialFormWarning`: the result is accurate, one use of it is
        not), not numerical trouble left unreported; default none.

    Returns
    -------
    Outcome
        The returned value or the accepted exception, and the elapsed time.

    Raises
    ------
    AssertionError
        If the call broke a rule; the message names the call, its arguments and the rule.
    """
    where = _describe(call, args, kwargs)
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            with time_limit(seconds):
                value = call(*args, **kwargs)
        except CallTimeout:
            raise AssertionError(f"{where} ran longer than the {seconds} s limit") from None
        except accept as exc:
            elapsed = time.perf_counter() - start
            message = str(exc)
            if names and not any(n in message for n in names):
                raise AssertionError(
                    f"{where} raised {type(exc).__name__}({message!r}), which names none "
                    f"of {list(names)}"
                ) from exc
            if not message.strip():
                raise AssertionError(
                    f"{where} raised {type(exc).__name__} without a message"
                ) from exc
            outcome = Outcome(error=exc, seconds=elapsed)
        except Exception as exc:  # the point of the harness: report any other failure
            raise AssertionError(
                f"{where} raised {type(exc).__name__}({exc}), not one of "
                f"{[t.__name__ for t in accept]}"
            ) from exc
        else:
            elapsed = time.perf_counter() - start
            outcome = Outcome(value=value, seconds=elapsed)
    if elapsed > seconds:
        raise AssertionError(f"{where} took {elapsed:.2f} s, over the {seconds} s limit")
    bad = [w for w in caught if issubclass(w.category, _BAD_WARNINGS)
           and not issubclass(w.category, allow_warnings)]
    if bad and not outcome.raised:
        w = bad[0]
        raise AssertionError(
            f"{where} emitted {w.category.__name__}: {w.message} ({w.filename}:{w.lineno}); "
            "numerical trouble must be detected and raised, not only warned about"
        )
    if not outcome.raised:
        problem = check_finite(outcome.value, allow_inf=allow_inf, allow_nan=allow_nan)
        if problem:
            raise AssertionError(f"{where} returned a non-finite value: {problem}")
        if check is not None:
            check(outcome.value)
    return outcome
