"""Argument validators shared by the fotf modules (private).

Each returns the checked value in canonical form or raises ``TypeError`` (wrong
type) / ``ValueError`` (right type, value out of range) with a message naming the
argument, what is allowed and what was given.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import get_default, register_default

#: longest time grid a time response accepts (its work arrays grow with it)
register_default("timeresp.max_points", 2_000_000)

#: bytes of work arrays per time point of a response (for the refusal message)
_BYTES_PER_POINT = 16 * 8


def _check_real(value: Any, name: str) -> float:
    """A finite real number, else TypeError/ValueError naming the argument."""
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return value


def _check_int(value: Any, name: str, minimum: int) -> int:
    """An integer ``>= minimum`` (``bool`` refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value}")
    return int(value)


def _check_positive(value: Any, name: str) -> float:
    """A finite real number ``> 0``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a positive real number, got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value}")
    return value


def _check_band(band: Any) -> tuple[float, float]:
    """A frequency band ``(lo, hi)`` with ``0 < lo < hi < inf`` (default ``approx.band``)."""
    band = get_default("approx.band", band)
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"band must be a pair (omega_low, omega_high), got {band!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"band must satisfy 0 < omega_low < omega_high < inf, got {band!r}")
    return lo, hi


def _as_real_vector(x: Any, name: str) -> NDArray[np.float64]:
    """Convert ``x`` to a 1-D float array, rejecting non-real or non-finite input."""
    if isinstance(x, str):
        raise TypeError(f"{name} must be a sequence of real numbers, got the string {x!r}")
    arr = np.atleast_1d(np.asarray(x))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise ValueError(f"{name} must be real, got complex values {arr!r}")
        arr = arr.real
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _check_timepts(timepts: ArrayLike) -> NDArray[np.float64]:
    """Times: 1-D, real, finite, ``>= 0``, strictly increasing, at most ``timeresp.max_points``."""
    if isinstance(timepts, str):
        raise TypeError(f"timepts must be an array of times, got the string {timepts!r}")
    t = np.atleast_1d(np.asarray(timepts))
    if t.ndim != 1:
        raise ValueError(f"timepts must be one-dimensional, got shape {t.shape}")
    if t.dtype.kind not in "biuf":
        raise TypeError(f"timepts must hold real numbers, got dtype {t.dtype}")
    limit = int(get_default("timeresp.max_points"))
    if t.size > limit:
        raise ValueError(
            f"timepts has {t.size} points, above timeresp.max_points={limit} (fotf.config): "
            f"the response would need about {t.size * _BYTES_PER_POINT / 2**30:.2g} GiB of "
            "work arrays; use fewer points (a coarser or shorter grid) or raise the limit"
        )
    t = t.astype(float)
    if t.size == 0:
        raise ValueError("timepts must not be empty")
    if not np.all(np.isfinite(t)):
        raise ValueError("timepts must be finite, got nan or inf")
    if t[0] < 0:
        raise ValueError(f"timepts must be >= 0, got a first time of {t[0]}")
    if np.any(np.diff(t) <= 0):
        raise ValueError("timepts must be strictly increasing")
    return t
