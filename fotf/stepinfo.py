"""``fotf.step_info``: :func:`control.step_info` on the exact step response."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, minimize_scalar

from .config import get_default, register_default
from .core import FOTF
from .margins import _as_fotf
from .timegrid import settled_horizon
from .timeresp import step_response

__all__ = ["step_info"]

#: samples of the exact response per search interval of step_info (the crossings
#: and extrema found on them are then refined on the exact response)
register_default("stepinfo.points", 2000)


def _nan_info(peak: float = math.inf) -> dict[str, float]:
    nan = math.nan
    return {
        "RiseTime": nan, "SettlingTime": nan, "SettlingMin": nan, "SettlingMax": nan,
        "Overshoot": nan, "Undershoot": nan, "Peak": peak, "PeakTime": math.inf,
        "SteadyStateValue": nan,
    }


def _response(G: FOTF) -> Any:
    def y(t: ArrayLike) -> NDArray[np.float64]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        grid = np.union1d([0.0], t)
        if grid.size < 2:  # step_response needs two times
            grid = np.array([0.0, 1.0])
        out = np.asarray(step_response(G, grid).outputs, dtype=float).ravel()
        return out[np.searchsorted(grid, t)]

    return y


def _first_crossing(y: Any, t: NDArray, v: NDArray, level: float, sgn: float) -> float:
    """First time the exact response reaches `level` (direction `sgn`)."""
    idx = np.nonzero(sgn * (v - level) >= 0)[0]
    if idx.size == 0:
        return math.nan
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    return float(brentq(lambda x: sgn * (y([x])[0] - level), t[k - 1], t[k], xtol=1e-14,
                        rtol=4 * np.finfo(float).eps))


def _extremum(y: Any, t: NDArray, v: NDArray, k: int, sign: float) -> tuple[float, float]:
    """Refine the sampled extremum of ``sign * y`` at index `k` on the exact response."""
    if k == 0 or k == t.size - 1:
        return float(t[k]), float(v[k])
    res = minimize_scalar(lambda x: -sign * y([x])[0], bounds=(t[k - 1], t[k + 1]),
                          method="bounded", options={"xatol": 1e-12 * max(t[k], 1.0)})
    if -res.fun >= sign * v[k]:
        return float(res.x), float(sign * -res.fun)
    return float(t[k]), float(v[k])


def step_info(
    sysdata: Any,
    timepts: ArrayLike | None = None,
    timepts_num: int | None = None,
    final_output: float | None = None,
    params: Any = None,
    SettlingTimeThreshold: float = 0.02,  # noqa: N803 (python-control's name)
    RiseTimeLimits: tuple[float, float] = (0.1, 0.9),  # noqa: N803
    **kwargs: Any,
) -> dict[str, float]:
    """Step response characteristics (control.step_info) on the exact response.

    The fields and their definitions are python-control's, with the sampled
    response replaced by the exact one (``"lti"`` for rational systems,
    ``"laplace"`` or the refined grid otherwise, see :func:`fotf.step_response`):
    crossing times are roots of the exact response (Brent), the peak a maximum of it,
    and the steady-state value is the DC gain (not the last sample).

    Parameters
    ----------
    sysdata : FOTF, control.TransferFunction, control.StateSpace or float
        SISO continuous-time system.
    timepts : array_like or float, optional
        Time span: its last value is the horizon (``T=`` is accepted as in
        python-control). Default: the smallest ``1e-6 * 2^k`` seconds after whose
        half the response stays within ``SettlingTimeThreshold / 4`` of the DC gain.
    timepts_num : int, optional
        Samples on which crossings and extrema are bracketed before refinement;
        default ``"stepinfo.points"`` (2000). ``T_num=`` is accepted.
    final_output : float, optional
        Steady-state value to use instead of the DC gain (``yfinal=`` accepted).
    params : None
        Accepted for python-control's signature (linear systems have none).
    SettlingTimeThreshold : float, optional
        Relative band of the settling time (default 2 %).
    RiseTimeLimits : (float, float), optional
        Rise time levels as fractions of the steady state (default 10 % and 90 %).
    **kwargs
        The legacy names ``T``, ``T_num`` and ``yfinal`` (python-control's); any
        other keyword is a TypeError.

    Returns
    -------
    dict
        ``RiseTime``, ``SettlingTime``, ``SettlingMin``, ``SettlingMax``,
        ``Overshoot``, ``Undershoot`` (per cent), ``Peak``, ``PeakTime``,
        ``SteadyStateValue``. For an infinite or undefined DC gain, python-control's
        values: NaN except ``Peak = PeakTime = inf``.

    Raises
    ------
    ValueError
        For bad arguments, or if the default horizon search does not find a
        settled response within ``1e-6 * 2^80`` s.

    Examples
    --------
    >>> import fotf
    >>> info = fotf.step_info(fotf.fotf("(1 - s)/(s^2 + s + 1)"))
    >>> round(info["RiseTime"], 3), round(info["Overshoot"], 2), info["SteadyStateValue"]
    (1.266, 20.87, 1.0)

    (python-control's sampled response gives a rise time of 1.256 here, MATLAB's 1.242;
    1.26611254 is the exact one.)
    """
    aliases = {"T": "timepts", "T_num": "timepts_num", "yfinal": "final_output"}
    for key in list(kwargs):
        if key not in aliases:
            raise TypeError(f"step_info() got an unexpected keyword argument {key!r}")
        given = {"timepts": timepts, "timepts_num": timepts_num,
                 "final_output": final_output}[aliases[key]]
        if given is not None:
            raise TypeError(f"{key} and {aliases[key]} both given")
    timepts = kwargs.get("T", timepts)
    timepts_num = kwargs.get("T_num", timepts_num)
    final_output = kwargs.get("yfinal", final_output)
    if params is not None:
        raise ValueError(f"params must be None for a linear system, got {params!r}")
    lo, hi = (float(x) for x in RiseTimeLimits)
    if not 0 <= lo < hi:
        raise ValueError(f"RiseTimeLimits must satisfy 0 <= low < high, got {RiseTimeLimits}")
    thr = float(SettlingTimeThreshold)
    if not 0 < thr < 1:
        raise ValueError(f"SettlingTimeThreshold must be in (0, 1), got {SettlingTimeThreshold}")
    npts = int(get_default("stepinfo.points", timepts_num))
    if npts < 10:
        raise ValueError(f"timepts_num must be >= 10, got {timepts_num}")
    G = _as_fotf(sysdata, "sysdata")
    dc = float(G.dcgain())
    inf_value = float(final_output) if final_output is not None else dc
    if not math.isfinite(inf_value):
        return _nan_info()
    if inf_value == 0:
        raise ValueError("step_info needs a nonzero steady-state value, got DC gain 0")
    y = _response(G)
    if timepts is None:
        # the horizon is where the response has settled to its DC gain
        yfinal = dc if math.isfinite(dc) and dc != 0 else inf_value
        T = settled_horizon(y, yfinal, thr / 4, max(npts // 10, 50))
    else:
        T = float(np.max(np.atleast_1d(np.asarray(timepts, dtype=float))))
        if not (math.isfinite(T) and T > 0):
            raise ValueError(f"timepts must end at a finite time > 0, got {timepts!r}")
    t = np.linspace(0.0, T, npts)
    v = y(t)
    sgn = math.copysign(1.0, inf_value)
    t_lo = _first_crossing(y, t, v, lo * inf_value, sgn)
    t_hi = _first_crossing(y, t, v, hi * inf_value, sgn)
    rise = t_hi - t_lo
    outside = np.nonzero(np.abs(v / inf_value - 1) >= thr)[0]
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == t.size - 1:
        settling = math.nan
    else:
        k = int(outside[-1])
        band = thr * abs(inf_value)
        sign = math.copysign(1.0, v[k] - inf_value)
        settling = float(brentq(lambda x: sign * (y([x])[0] - inf_value) - band,
                                t[k], t[k + 1], xtol=1e-14, rtol=4 * np.finfo(float).eps))
    after = t >= t_hi if math.isfinite(t_hi) else np.ones(t.size, bool)
    i_max = int(np.flatnonzero(after)[np.argmax(v[after])])
    i_min = int(np.flatnonzero(after)[np.argmin(v[after])])
    settling_max = max(_extremum(y, t, v, i_max, 1.0)[1], inf_value)
    settling_min = min(_extremum(y, t, v, i_min, -1.0)[1], inf_value)
    _, y_os = _extremum(y, t, v, int(np.argmax(sgn * v)), sgn)  # the extreme sgn * y
    y_os = sgn * y_os
    dy_os = abs(y_os) - abs(inf_value)
    overshoot = abs(100.0 * dy_os / inf_value) if dy_os > 0 else 0.0
    _, y_us = _extremum(y, t, v, int(np.argmin(sgn * v)), -sgn)
    undershoot = -100.0 * y_us / inf_value if sgn * y_us < 0 else 0.0
    k_peak = int(np.argmax(np.abs(v)))
    sign_peak = math.copysign(1.0, v[k_peak]) if v[k_peak] != 0 else 1.0
    peak_time, peak = _extremum(y, t, v, k_peak, sign_peak)
    return {
        "RiseTime": float(rise),
        "SettlingTime": float(settling),
        "SettlingMin": float(settling_min),
        "SettlingMax": float(settling_max),
        "Overshoot": float(overshoot),
        "Undershoot": float(undershoot),
        "Peak": float(abs(peak)),
        "PeakTime": float(peak_time),
        "SteadyStateValue": float(inf_value),
    }
