r"""Performance indices of a closed-loop run: ISE, IAE, ITAE, ITSE, settling.

All integrals are trapezoidal on the simulation grid, per axis, over a window
``[t_start, t_end]``; across a reference step the trapezoid on the interval
ending at the step uses the *left* limit of the error (the sample stored at a
step time is the value after the jump), so a jump is not smeared over a step:

.. math::

    \mathrm{ISE} = \int e^2\,dt,\quad \mathrm{IAE} = \int |e|\,dt,\quad
    \mathrm{ITAE} = \int (t - t_0) |e|\,dt,\quad \mathrm{ITSE} = \int (t - t_0) e^2\,dt,

with ``t_0 = t_start``, and the control effort ``\int |U|^2 dt`` (sum over the
seven inputs; per input in ``effort_per_input``).
Alternatively (``ise_method="state"``) the ISE is read from integrator states
``z' = e^2`` that :func:`uam.simulate` advances with the solver, which is
accurate to the solver's order between the grid points.

Settling time and overshoot refer to an *event* (by default the first reference
step, or the start of the run): over ``[t_event, t_stop]`` (``t_stop`` the next
step or the end) the final value is ``e_f = e(t_stop^-)``, the band is
``settle_tol`` if given, otherwise 2% of the largest deviation
``max |e - e_f|`` in the window; the settling time is measured from ``t_event``
to the last time the error is outside the band (0 if it never leaves it). The
overshoot is the largest excursion of ``e - e_f`` of sign opposite to the
initial deviation ``e(t_event) - e_f``, as a fraction of ``|e(t_event) - e_f|``
(0 if there is none).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Metrics", "compute_metrics"]


@dataclass(frozen=True)
class Metrics:
    """Performance indices per axis (x, y, z) of one run.

    Parameters
    ----------
    ise, iae, itae, itse : numpy.ndarray
        Integral indices, shape ``(3,)``.
    settling_time : numpy.ndarray
        Settling time after the event, s, ``(3,)``.
    overshoot : numpy.ndarray
        Overshoot as a fraction of the initial deviation, ``(3,)``.
    effort : float
        ``int |U|^2 dt`` over the window.
    effort_per_input : numpy.ndarray
        ``int U_j^2 dt``, ``(7,)``.
    window : (float, float)
        Integration window.
    event : (float, float)
        The settling window ``(t_event, t_stop)``.

    Examples
    --------
    >>> import numpy as np
    >>> from uam.metrics import compute_metrics
    >>> t = np.linspace(0, 10, 10001)
    >>> e = np.exp(-t)[:, None] * np.ones(3)
    >>> m = compute_metrics(t=t, e=e)
    >>> np.round(m.ise, 4)
    array([0.5, 0.5, 0.5])
    """

    ise: NDArray[np.float64]
    iae: NDArray[np.float64]
    itae: NDArray[np.float64]
    itse: NDArray[np.float64]
    settling_time: NDArray[np.float64]
    overshoot: NDArray[np.float64]
    effort: float
    effort_per_input: NDArray[np.float64]
    window: tuple[float, float]
    event: tuple[float, float]

    def as_dict(self) -> dict[str, Any]:
        """The indices as a plain dictionary of lists and floats.

        Returns
        -------
        dict
            Keys ``"ise"``, ``"iae"``, ..., values lists (per axis) or floats.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.metrics import compute_metrics
        >>> t = np.linspace(0, 1, 11)
        >>> sorted(compute_metrics(t=t, e=np.zeros((11, 3))).as_dict())[:3]
        ['effort', 'effort_per_input', 'event']
        """
        out: dict[str, Any] = {}
        for key, value in self.__dict__.items():
            out[key] = value.tolist() if isinstance(value, np.ndarray) else value
        return out


def _trapz_left(t: NDArray, f: NDArray, f_left: NDArray) -> NDArray:
    """Trapezoid of ``f`` on the grid ``t``, right ends taken as left limits."""
    dt = np.diff(t)[:, None]
    return np.sum(0.5 * dt * (f[:-1] + f_left[1:]), axis=0)


def _time(value: Any, name: str) -> float:
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise TypeError(f"{name} must be a real number (s), got {value!r}")
    if not math.isfinite(float(value)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return float(value)


def _floats(value: Any, name: str) -> NDArray[np.float64]:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name} must be an array of real numbers, got {value!r}") from err


def _integrals(tw, ew, elw, Uw, t0, i0, i1, head, tail, ise_method, ise_state, has_u):
    """ISE, IAE, ITAE, ITSE and per-input effort over the window samples."""
    tau = (tw - t0)[:, None]
    if ise_method == "state":
        if ise_state is None:
            raise ValueError("ise_method='state' needs a SimulationResult with ise_state")
        if i1 - 1 > i0:  # grid points inside the window: states there, trapezoid pieces
            ise = np.asarray(ise_state[i1 - 1] - ise_state[i0], dtype=float)
            if head:
                ise = ise + _trapz_left(tw[:2], ew[:2] ** 2, elw[:2] ** 2)
            if tail:
                ise = ise + _trapz_left(tw[-2:], ew[-2:] ** 2, elw[-2:] ** 2)
        else:
            ise = _trapz_left(tw, ew**2, elw**2)
    else:
        ise = _trapz_left(tw, ew**2, elw**2)
    iae = _trapz_left(tw, np.abs(ew), np.abs(elw))
    itae = _trapz_left(tw, tau * np.abs(ew), tau * np.abs(elw))
    itse = _trapz_left(tw, tau * ew**2, tau * elw**2)
    if has_u:
        per_input = np.sum(0.5 * np.diff(tw)[:, None] * (Uw[:-1] ** 2 + Uw[1:] ** 2), axis=0)
    else:
        per_input = np.zeros(7)
    return ise, iae, itae, itse, per_input


def compute_metrics(
    result: Any = None,
    *,
    t: Any = None,
    e: Any = None,
    U: Any = None,
    e_left: Any = None,
    t_start: float | None = None,
    t_end: float | None = None,
    event_time: float | None = None,
    settle_tol: float | None = None,
    settle_fraction: float = 0.02,
    ise_method: str = "trapezoid",
) -> Metrics:
    """ISE, IAE, ITAE, ITSE, settling time, overshoot and effort of a run.

    Parameters
    ----------
    result : SimulationResult, optional
        A run of :func:`uam.simulate`; or give `t` and `e` (and `U`).
    t : array_like, optional
        Times ``(N,)`` (non-decreasing).
    e : array_like, optional
        Errors ``(N, 3)``.
    U : array_like, optional
        Inputs ``(N, 7)``; effort is 0 without it.
    e_left : array_like, optional
        Left limits of `e` at the grid times (default: `e`).
    t_start, t_end : float, optional
        Integration window; default the whole run.
    event_time : float, optional
        Start of the settling window; default the first reference step of the
        result in the window, else `t_start`.
    settle_tol : float, optional
        Absolute settling band (m); default `settle_fraction` of the largest
        deviation from the final value after the event.
    settle_fraction : float, default 0.02
        Relative band used when `settle_tol` is not given.
    ise_method : {"trapezoid", "state"}, default "trapezoid"
        ``"state"`` takes the ISE from the integrator states ``int e^2`` that
        :func:`uam.simulate` advances with the solver (``result.ise_state``,
        accurate to the solver's order between grid points); needs `result`.

    Returns
    -------
    Metrics
        The indices.

    Raises
    ------
    TypeError
        If `result` is not a run, or `t`, `e`, `U` are not arrays of numbers.
    ValueError
        On inconsistent shapes, non-finite values, a window outside the run, or
        errors/inputs so large that an integral overflows.

    Notes
    -----
    A window end between two samples gets a sample of its own, linearly
    interpolated (the line the trapezoid integrates), so the window is
    ``[t_start, t_end]`` exactly.

    Examples
    --------
    >>> import numpy as np
    >>> from uam.metrics import compute_metrics
    >>> t = np.linspace(0, 20, 20001)
    >>> e = np.exp(-t)[:, None] * np.ones(3)
    >>> m = compute_metrics(t=t, e=e)
    >>> np.round(m.settling_time, 2)    # exp(-T) = 0.02
    array([3.91, 3.91, 3.91])
    """
    step_times: tuple[float, ...] = ()
    if ise_method not in ("trapezoid", "state"):
        raise ValueError(f"ise_method must be 'trapezoid' or 'state', got {ise_method!r}")
    ise_state = None
    if result is not None:
        if not all(hasattr(result, name) for name in ("t", "e", "U", "step_times")):
            raise TypeError(
                f"result must be a uam.SimulationResult (or give t and e), got "
                f"{type(result).__name__}"
            )
        ise_state = getattr(result, "ise_state", None)
        if t is not None or e is not None:
            raise TypeError("give either result or t and e, not both")
        t, e, U = result.t, result.e, result.U
        e_left = getattr(result, "e_left", None)
        step_times = tuple(result.step_times)
    if t is None or e is None:
        raise TypeError("compute_metrics needs a result or both t and e")
    t = _floats(t, "t")
    e = _floats(e, "e")
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) < 0):
        raise ValueError(f"t must be a non-decreasing 1-D array of >= 2 times, got {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("t must be finite; it holds NaN or inf")
    if e.shape != (t.size, 3):
        raise ValueError(f"e must have shape ({t.size}, 3), got {e.shape}")
    e_left = e if e_left is None else _floats(e_left, "e_left")
    if e_left.shape != e.shape:
        raise ValueError(f"e_left must have shape {e.shape}, got {e_left.shape}")
    if U is not None:
        U = _floats(U, "U")
        if U.shape != (t.size, 7):
            raise ValueError(f"U must have shape ({t.size}, 7), got {U.shape}")
    t0 = t[0] if t_start is None else _time(t_start, "t_start")
    t1 = t[-1] if t_end is None else _time(t_end, "t_end")
    if not (t[0] - 1e-12 <= t0 < t1 <= t[-1] + 1e-12):
        raise ValueError(
            f"need t[0] <= t_start < t_end <= t[-1], got t_start={t0}, t_end={t1} for a run "
            f"on [{t[0]}, {t[-1]}]"
        )
    if not (isinstance(settle_fraction, numbers.Real) and 0 < settle_fraction < 1):
        raise ValueError(f"settle_fraction must be in (0, 1), got {settle_fraction!r}")
    if settle_tol is not None and not (
        isinstance(settle_tol, numbers.Real) and math.isfinite(settle_tol) and settle_tol > 0
    ):
        raise ValueError(f"settle_tol must be a positive finite number, got {settle_tol!r}")

    for name, arr in (("e", e), ("e_left", e_left), ("U", U)):
        if arr is not None and not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite; the run holds NaN or inf")

    i0 = int(np.searchsorted(t, t0 - 1e-12, side="left"))
    i1 = int(np.searchsorted(t, t1 + 1e-12, side="right"))
    Uall = np.zeros((t.size, 7)) if U is None else U
    tw, ew, elw, Uw = t[i0:i1], e[i0:i1], e_left[i0:i1], Uall[i0:i1]
    # a window end between two samples: add the sample there, on the line from e(t_k)
    # to e(t_k+1^-) that the trapezoid integrates (the error is continuous inside)
    head = bool(t[i0] > t0 + 1e-12)
    tail = bool(t[i1 - 1] < t1 - 1e-12)
    if head:
        k = i0 - 1
        f = (t0 - t[k]) / (t[i0] - t[k])
        e0 = e[k] + f * (e_left[i0] - e[k])
        tw, ew, elw = np.r_[t0, tw], np.vstack([e0, ew]), np.vstack([e0, elw])
        Uw = np.vstack([Uall[k] + f * (Uall[i0] - Uall[k]), Uw])
    if tail:
        k = i1 - 1
        f = (t1 - t[k]) / (t[k + 1] - t[k])
        e1 = e[k] + f * (e_left[k + 1] - e[k])
        tw, ew, elw = np.r_[tw, t1], np.vstack([ew, e1]), np.vstack([elw, e1])
        Uw = np.vstack([Uw, Uall[k] + f * (Uall[k + 1] - Uall[k])])
    with np.errstate(over="ignore"):  # an overflow is detected below and refused
        ise, iae, itae, itse, per_input = _integrals(
            tw, ew, elw, Uw, t0, i0, i1, head, tail, ise_method, ise_state, U is not None
        )
    for name, value in (("e", (ise, iae, itae, itse)), ("U", (per_input,))):
        if not np.all(np.isfinite(np.concatenate(value))):
            raise ValueError(
                f"{name} is too large: its integral overflows a float (max ~1.8e308); "
                f"largest |{name}| = {np.max(np.abs(ew if name == 'e' else Uw)):.3g}"
            )

    # settling window
    if event_time is None:
        inside = [s for s in step_times if t0 <= s < t1]
        tev = inside[0] if inside else t0
    else:
        tev = _time(event_time, "event_time")
        if not (t0 <= tev < t1):
            raise ValueError(f"event_time must lie in [{t0}, {t1}), got {tev}")
    later = [s for s in step_times if tev < s <= t1]
    tstop = later[0] if later else t1
    j0 = int(np.searchsorted(t, tev - 1e-12, side="left"))
    j1 = int(np.searchsorted(t, tstop - 1e-12, side="left"))  # exclusive of a step at tstop
    if tstop == t[-1] or not later:
        j1 = int(np.searchsorted(t, tstop + 1e-12, side="right"))
    te, ee = t[j0:j1], e[j0:j1]
    settling = np.zeros(3)
    overshoot = np.zeros(3)
    if te.size >= 2:
        ef = ee[-1]
        dev = ee - ef
        for i in range(3):
            peak = np.max(np.abs(dev[:, i]))
            band = settle_tol if settle_tol is not None else settle_fraction * peak
            outside = np.nonzero(np.abs(dev[:, i]) > band)[0]
            settling[i] = 0.0 if outside.size == 0 else te[min(outside[-1] + 1, te.size - 1)] - tev
            d0 = dev[0, i]
            if d0 != 0.0:
                opposite = -np.sign(d0) * dev[:, i]
                with np.errstate(over="ignore"):  # refused just below
                    overshoot[i] = max(0.0, float(np.max(opposite))) / abs(d0)
                if not math.isfinite(overshoot[i]):
                    raise ValueError(
                        f"e: the overshoot of axis {i} relative to its initial deviation "
                        f"{abs(d0):.3g} overflows a float (peak {float(np.max(opposite)):.3g})"
                    )
    return Metrics(
        ise, iae, itae, itse, settling, overshoot, float(np.sum(per_input)), per_input,
        (float(t0), float(t1)), (float(tev), float(tstop)),
    )
