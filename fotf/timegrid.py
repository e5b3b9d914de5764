"""Default time grids of the time responses (python-control's rule, extended).

For a proper rational system the grid is python-control's own
(:func:`control.step_response` without ``T``: from the slowest and fastest relevant
modes), asked of the cascade-of-sections realisation. A fractional system settles
algebraically, not exponentially, so its horizon comes from the exact step
response: the smallest ``T = 1e-6 * 2^k`` after whose half the response stays within
``"timeresp.settle_band"`` (0.5 %) of its DC gain.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import control
import numpy as np
from numpy.typing import NDArray

from .approx_realize import _zpk_to_ss
from .config import get_default, register_default
from .core import FOTF, _undelayed
from .timeresp_lti import _is_rational, _rational_zpk

__all__: list[str] = []

#: band around the DC gain inside which a fractional response counts as settled
#: for its default horizon
register_default("timeresp.settle_band", 0.005)
#: points of the default grid of a fractional system (python-control's own
#: default for rational ones)
register_default("timeresp.default_num", 1000)
#: most doublings of the horizon from 1e-6 s while looking for the settled response
_MAX_DOUBLINGS = 80


def settled_horizon(
    y: Callable[[NDArray[np.float64]], NDArray[np.float64]], yfinal: float, band: float,
    npts: int = 200,
) -> float:
    """Smallest ``T = 1e-6 * 2^k`` with ``|y/yfinal - 1| < band`` on ``[T/2, T]``."""
    T = 1e-6
    for _ in range(_MAX_DOUBLINGS):
        t = np.linspace(0.0, T, 2 * npts + 1)  # uniform from 0: any method applies
        if np.all(np.abs(y(t)[npts:] / yfinal - 1) < band):
            return T
        T *= 2
    raise ValueError(
        f"the step response does not settle within {T / 2:g} s (to {band:g} of the DC "
        f"gain {yfinal:g}); give timepts"
    )


def _num(timepts_num: Any, default: int) -> int:
    if timepts_num is None:
        return default
    if isinstance(timepts_num, bool) or not isinstance(timepts_num, int | np.integer):
        raise TypeError(f"timepts_num (T_num) must be an integer >= 2, got {timepts_num!r}")
    if timepts_num < 2:
        raise ValueError(f"timepts_num (T_num) must be an integer >= 2, got {timepts_num}")
    return int(timepts_num)


def default_timepts(
    G: FOTF, kind: str, tfinal: float | None, timepts_num: Any,
    exact_step: Callable[[FOTF, NDArray[np.float64]], NDArray[np.float64]],
) -> NDArray[np.float64]:
    """The default grid of a step or impulse response (`tfinal`: given final time)."""
    if tfinal is not None and not (math.isfinite(tfinal) and tfinal > 0):
        raise ValueError(f"the final time T must be a finite number > 0, got {tfinal!r}")
    sys = _undelayed(G)
    if _is_rational(sys) and sys.relative_order() >= 0:
        S = _zpk_to_ss(_rational_zpk(sys))
        fun = control.step_response if kind == "step" else control.impulse_response
        kwargs: dict[str, Any] = {}
        if timepts_num is not None:
            kwargs["T_num"] = _num(timepts_num, 0)
        if tfinal is not None:
            kwargs["T"] = tfinal
        with warnings.catch_warnings():  # only the grid is used, not the response
            warnings.simplefilter("ignore")
            t = np.asarray(fun(S, **kwargs).time, dtype=float)
        return t + 0.0 if G.delay == 0 else np.linspace(0, t[-1] + G.delay, t.size)
    num = _num(timepts_num, int(get_default("timeresp.default_num")))
    if tfinal is None:
        dc = float(sys.dcgain())
        if not (math.isfinite(dc) and dc != 0):
            raise ValueError(
                f"no default time grid for this G: its DC gain is {dc:g}, so its step "
                "response has no settling time to size the horizon; give timepts"
            )
        band = float(get_default("timeresp.settle_band"))
        tfinal = settled_horizon(lambda t: exact_step(sys, t), dc, band) + G.delay
    return np.linspace(0.0, tfinal, num)
