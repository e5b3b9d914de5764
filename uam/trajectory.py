r"""Desired end-effector trajectories: a smooth part plus reference steps.

A :class:`Trajectory` is ``h_d(t) = p(t) + \sum_k a_k H(t - t_k)``: a smooth
position ``p`` with its analytic derivative, and jumps ``a_k`` (3-vectors) at
the times ``t_k`` (``H`` the right-continuous Heaviside step, so ``h_d`` takes the
new value *at* ``t_k``). The paper's reference (Andaluz et al., §4) is the helix
``p(t) = [cos(t/2) + 2, sin(t/2) + 2, t/2]`` with a +2 m pulse on each axis for
``20 <= t < 40``, i.e. two steps ``(20, [2, 2, 2])`` and ``(40, [-2, -2, -2])``.

The derivative of ``h_d`` in the sense of distributions is ``p'(t)`` plus Dirac
impulses ``a_k delta(t - t_k)``; :meth:`Trajectory.hd_dot` returns the smooth
part and :meth:`Trajectory.impulses` the impulse weights.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Trajectory"]


def _as_time(t: Any, name: str = "t") -> NDArray[np.float64]:
    if isinstance(t, str):
        raise TypeError(f"{name} must be a real number or an array of them, got {t!r}")
    arr = np.asarray(t)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    arr = arr.astype(float)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or 1-D, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def _as_floats(value: Any, name: str) -> NDArray[np.float64]:
    """What a user's ``position``/``velocity`` returned, as floats (or an error naming it)."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name}(t) must return real numbers, got {value!r}") from err


def _window_bound(value: Any, name: str) -> float:
    """A real number or +-inf (not NaN) bounding a time window."""
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    if math.isnan(value):
        raise ValueError(f"{name} must not be NaN, got {value!r}")
    return float(value)


class Trajectory:
    r"""Desired end-effector position: smooth part plus steps.

    Parameters
    ----------
    position : callable
        ``position(t) -> (3,)``: the smooth part ``p(t)`` for a scalar ``t``.
        With ``vectorized=True`` it is called with a 1-D array of ``M`` times
        and must return an array of shape ``(3, M)``.
    velocity : callable
        ``velocity(t) -> (3,)``: the analytic derivative ``p'(t)``, same calling
        convention as `position`.
    steps : iterable of (float, array_like), optional
        Jumps ``(t_k, a_k)``, ``a_k`` of shape ``(3,)`` (or a scalar, applied to
        the three axes), added to the position for ``t >= t_k``.
    vectorized : bool, default False
        Whether `position` and `velocity` accept arrays of times.

    Raises
    ------
    TypeError
        If `position` or `velocity` is not callable.
    ValueError
        If a step is malformed, or `position`/`velocity` return a wrong shape
        (checked at ``t = 0``).

    Notes
    -----
    The reference is right-continuous: :meth:`hd` at a step time returns the
    new value (``side="left"`` gives the left limit). A simulation sees a step at
    its time (see :func:`uam.simulate`).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import Trajectory
    >>> traj = Trajectory(
    ...     lambda t: np.array([np.cos(t / 2) + 2, np.sin(t / 2) + 2, t / 2]),
    ...     lambda t: np.array([-np.sin(t / 2) / 2, np.cos(t / 2) / 2, 0.5 + 0 * t]),
    ...     steps=[(20.0, [2, 2, 2]), (40.0, [-2, -2, -2])],
    ...     vectorized=True,
    ... )
    >>> traj.step_times
    (20.0, 40.0)
    >>> traj.hd(30.0) - traj.hd(30.0, side="left")
    array([0., 0., 0.])
    >>> traj.hd(20.0) - traj.hd(20.0, side="left")
    array([2., 2., 2.])
    >>> traj.hd_dot(0.0)
    array([-0. ,  0.5,  0.5])
    """

    def __init__(
        self,
        position: Callable[[Any], ArrayLike],
        velocity: Callable[[Any], ArrayLike],
        steps: Iterable[tuple[float, ArrayLike]] = (),
        vectorized: bool = False,
    ) -> None:
        for name, fn in (("position", position), ("velocity", velocity)):
            if not callable(fn):
                raise TypeError(f"{name} must be callable t -> (3,), got {type(fn).__name__}")
        if not isinstance(vectorized, bool):
            raise TypeError(f"vectorized must be True or False, got {vectorized!r}")
        self._position = position
        self._velocity = velocity
        self._vectorized = vectorized
        parsed = []
        try:
            steps = list(steps)
        except TypeError as err:
            raise TypeError(
                f"steps must be an iterable of (time, amplitude) pairs, got {steps!r}"
            ) from err
        for k, step in enumerate(steps):
            try:
                time, amp = step
            except (TypeError, ValueError) as err:
                raise ValueError(
                    f"steps[{k}] must be a pair (time, amplitude), got {step!r}"
                ) from err
            if not isinstance(time, numbers.Real) or isinstance(time, bool):
                raise TypeError(f"steps[{k}] time must be a real number, got {time!r}")
            if not math.isfinite(float(time)):
                raise ValueError(f"steps[{k}] time must be finite, got {time!r}")
            try:
                a = np.asarray(amp, dtype=float)
            except (TypeError, ValueError):
                a = np.full(0, np.nan)  # refused just below
            if a.ndim == 0:
                a = np.full(3, float(a))
            if a.shape != (3,) or not np.all(np.isfinite(a)):
                raise ValueError(
                    f"steps[{k}] amplitude must be a finite scalar or shape (3,), got {amp!r}"
                )
            parsed.append((float(time), a))
        parsed.sort(key=lambda s: s[0])
        self._steps = tuple(parsed)
        self._step_t = np.array([s[0] for s in parsed], dtype=float)
        self._step_a = (
            np.array([s[1] for s in parsed], dtype=float) if parsed else np.zeros((0, 3))
        )
        # validate the shapes once, at t = 0
        self.smooth(np.zeros(1))
        self.hd_dot(np.zeros(1))

    # ------------------------------------------------------------------ access
    @property
    def steps(self) -> tuple[tuple[float, NDArray[np.float64]], ...]:
        """The steps ``(t_k, a_k)``, sorted by time."""
        return self._steps

    @property
    def step_times(self) -> tuple[float, ...]:
        """The step times ``t_k``, sorted."""
        return tuple(float(t) for t in self._step_t)

    @property
    def vectorized(self) -> bool:
        """Whether the callables accept arrays of times."""
        return self._vectorized

    def __repr__(self) -> str:
        steps = [(t, a.tolist()) for t, a in self._steps]
        return f"Trajectory(<position>, <velocity>, steps={steps!r})"

    # -------------------------------------------------------------- evaluation
    def _call(self, fn: Callable, name: str, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate ``fn`` at the 1-D times ``t``; returns ``(M, 3)``."""
        if self._vectorized:
            out = _as_floats(fn(t), name)
            if out.shape != (3, t.size):
                raise ValueError(
                    f"{name}(t) with a vector t of {t.size} times must return shape "
                    f"(3, {t.size}), got {out.shape}"
                )
            out = out.T
        else:
            out = np.empty((t.size, 3))
            for i, ti in enumerate(t):
                v = _as_floats(fn(float(ti)), name)
                if v.shape != (3,):
                    raise ValueError(f"{name}(t) must return shape (3,), got {v.shape}")
                out[i] = v
        if not np.all(np.isfinite(out)):
            bad = t[~np.all(np.isfinite(out), axis=1)][0]
            raise ValueError(f"{name}(t) returned a non-finite value at t = {bad}")
        return np.ascontiguousarray(out)

    def smooth(self, t: ArrayLike) -> NDArray[np.float64]:
        """The smooth part ``p(t)`` (no steps).

        Parameters
        ----------
        t : float or array_like
            Time(s), shape ``()`` or ``(M,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` or ``(M, 3)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import Trajectory
        >>> Trajectory(lambda t: np.array([t, 0, 0]), lambda t: np.array([1, 0, 0]),
        ...            steps=[(1.0, 5.0)]).smooth(2.0)
        array([2., 0., 0.])
        """
        ta = _as_time(t)
        out = self._call(self._position, "position", np.atleast_1d(ta))
        return out[0] if ta.ndim == 0 else out

    def step_sum(
        self, t: ArrayLike, side: Literal["right", "left"] = "right"
    ) -> NDArray[np.float64]:
        """Sum of the step amplitudes active at ``t``.

        Parameters
        ----------
        t : float or array_like
            Time(s), shape ``()`` or ``(M,)``.
        side : {"right", "left"}, default "right"
            ``"right"``: steps with ``t_k <= t`` (the value at ``t``);
            ``"left"``: steps with ``t_k < t`` (the left limit).

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` or ``(M, 3)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import Trajectory
        >>> tr = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(1.0, 2.0)])
        >>> tr.step_sum([0.5, 1.0]), tr.step_sum(1.0, side="left")
        (array([[0., 0., 0.],
               [2., 2., 2.]]), array([0., 0., 0.]))
        """
        if side not in ("right", "left"):
            raise ValueError(f"side must be 'right' or 'left', got {side!r}")
        ta = _as_time(t)
        t1 = np.atleast_1d(ta)
        count = np.searchsorted(self._step_t, t1, side=side)
        cum = np.vstack([np.zeros((1, 3)), np.cumsum(self._step_a, axis=0)])
        out = cum[count]
        return out[0] if ta.ndim == 0 else out

    def hd(self, t: ArrayLike, side: Literal["right", "left"] = "right") -> NDArray[np.float64]:
        """Desired position ``h_d(t)`` (smooth part plus active steps).

        Parameters
        ----------
        t : float or array_like
            Time(s), shape ``()`` or ``(M,)``.
        side : {"right", "left"}, default "right"
            Value at a step time: ``"right"`` the new value, ``"left"`` the limit
            from the left.

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` or ``(M, 3)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import Trajectory
        >>> tr = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(1.0, 2.0)])
        >>> tr.hd(1.0), tr.hd(1.0, side="left")
        (array([2., 2., 2.]), array([0., 0., 0.]))
        """
        return self.smooth(t) + self.step_sum(t, side)

    def hd_dot(self, t: ArrayLike, include_impulses: bool = False) -> NDArray[np.float64]:
        """Derivative of the smooth part, ``p'(t)``.

        Parameters
        ----------
        t : float or array_like
            Time(s), shape ``()`` or ``(M,)``.
        include_impulses : bool, default False
            The distributional derivative of ``h_d`` also has Dirac impulses
            ``a_k delta(t - t_k)``. With ``True`` the call states that the
            caller wants the full derivative: it is the same smooth value
            away from the step times, and a ``ValueError`` at a step time,
            where it has no finite value (use :meth:`impulses` for the weights).

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` or ``(M, 3)``.

        Raises
        ------
        ValueError
            With ``include_impulses=True`` if a requested time is a step time.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import Trajectory
        >>> tr = Trajectory(lambda t: np.array([t, 0, 0]), lambda t: np.array([1, 0, 0]),
        ...                 steps=[(1.0, 2.0)])
        >>> tr.hd_dot(1.0)
        array([1., 0., 0.])
        >>> tr.hd_dot(1.0, include_impulses=True)
        Traceback (most recent call last):
        ...
        ValueError: hd_dot has a Dirac impulse of weight [2.0, 2.0, 2.0] at t = 1.0; ...
        """
        ta = _as_time(t)
        t1 = np.atleast_1d(ta)
        if include_impulses:
            hit = np.isin(t1, self._step_t)
            if np.any(hit):
                t_hit = float(t1[hit][0])
                weight = self.impulses(t_hit, t_hit)[0][1]
                raise ValueError(
                    f"hd_dot has a Dirac impulse of weight {weight.tolist()} at t = {t_hit}; "
                    "it has no finite value there (see Trajectory.impulses)"
                )
        out = self._call(self._velocity, "velocity", t1)
        return out[0] if ta.ndim == 0 else out

    def impulses(self, t_start: float, t_end: float) -> list[tuple[float, NDArray[np.float64]]]:
        """Impulses of ``hd_dot`` with ``t_start <= t_k <= t_end``.

        Parameters
        ----------
        t_start, t_end : float
            Closed time window (``-inf``/``inf`` allowed; empty if
            ``t_start > t_end``).

        Returns
        -------
        list of (float, numpy.ndarray)
            ``(t_k, a_k)``; steps at the same time are summed.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import Trajectory
        >>> tr = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3),
        ...                 steps=[(1.0, 2.0), (3.0, -2.0)])
        >>> tr.impulses(0.0, 2.0)
        [(1.0, array([2., 2., 2.]))]
        """
        t_start, t_end = _window_bound(t_start, "t_start"), _window_bound(t_end, "t_end")
        out: dict[float, NDArray[np.float64]] = {}
        for time, amp in self._steps:
            if t_start <= time <= t_end:
                out[time] = out.get(time, np.zeros(3)) + amp
        return sorted(out.items())
