"""Caputo fractional differential equations ``D^alpha y = f(t, y)``.

Product-integration methods on a uniform grid: the explicit predictor-corrector
(fractional Adams-Bashforth-Moulton) of Diethelm, Ford and Freed and the implicit
product trapezoidal rule solved by Newton's method. The memory term, a discrete
convolution with the whole history, is split recursively into a near part summed
directly and far parts summed with the FFT, so ``N`` steps cost ``O(N log^2 N)``.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.signal import fftconvolve
from scipy.special import gamma as gamma_fn

from ._validate import _check_timepts
from .config import get_default, register_default
from .laplace import _check_timepts

#: largest number of time steps (each calls f once or more, about 0.3 ms per step)
register_default("fde.max_steps", 100_000)

__all__ = ["FDEResult", "solve_fde"]

_METHODS = ("pece", "trapezoidal")
#: histories shorter than this are summed directly
_DIRECT_BLOCK = 32


@dataclass(frozen=True)
class FDEResult:
    """Solution of a Caputo fractional differential equation.

    Attributes
    ----------
    t : ndarray, shape (N,)
        The time grid.
    y : ndarray, shape (n, N)
        The solution, one row per component.
    alpha : ndarray, shape (n,)
        Order of each component's derivative.
    method : str
        ``"pece"`` or ``"trapezoidal"``.
    nfev : int
        Number of evaluations of ``f``.
    njev : int
        Number of Jacobian evaluations (``trapezoidal`` only; finite differences
        count as one each).
    newton_iterations : int
        Largest number of Newton iterations taken at one step (``trapezoidal``).
    message : str
        A short description of the run.

    Examples
    --------
    >>> from fotf import solve_fde
    >>> res = solve_fde(lambda t, y: -y, 0.5, 1.0, [0.0, 0.1, 0.2])
    >>> res.y.shape
    (1, 3)
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    alpha: NDArray[np.float64]
    method: str
    nfev: int
    njev: int = 0
    newton_iterations: int = 0
    message: str = field(default="")

    def to_timeresponse(self) -> Any:
        """The solution as a :class:`control.TimeResponseData`.

        Returns
        -------
        control.TimeResponseData
            ``outputs`` and ``states`` are ``y``; there are no inputs.

        Examples
        --------
        >>> from fotf import solve_fde
        >>> res = solve_fde(lambda t, y: -y, 0.5, 1.0, [0.0, 0.1, 0.2])
        >>> res.to_timeresponse().outputs.shape
        (3,)
        """
        import control

        n = self.y.shape[0]
        return control.TimeResponseData(
            self.t,
            self.y,
            states=self.y,
            issiso=(n == 1),
            output_labels=[f"y[{i}]" for i in range(n)],
            state_labels=[f"y[{i}]" for i in range(n)],
            title=f"Caputo FDE solution ({self.method})",
            message=self.message,
        )


def _check_alpha(alpha: ArrayLike) -> NDArray[np.float64]:
    if isinstance(alpha, str):
        raise TypeError(f"alpha must be a number or an array of numbers, got {alpha!r}")
    arr = np.atleast_1d(np.asarray(alpha))
    if arr.ndim != 1 or arr.dtype.kind not in "biuf":
        raise TypeError(f"alpha must be a real number or a 1-D array of them, got {alpha!r}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0) or np.any(arr >= 2):
        raise ValueError(f"alpha must lie in the open interval (0, 2), got {arr.tolist()}")
    return arr


def _check_grid(timepts: ArrayLike) -> tuple[NDArray[np.float64], float]:
    t = _check_timepts(timepts)  # real, finite, >= 0, strictly increasing
    if t.size < 2:
        raise ValueError(f"timepts must hold at least two times, got {t.size}")
    steps = np.diff(t)
    h = (t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(steps - h)) > 1e-9 * max(h, abs(t[-1]) * 1e-6):
        raise ValueError(
            "timepts must be a uniform grid (constant dt); got steps from "
            f"{steps.min():.6g} to {steps.max():.6g}"
        )
    return t, float(h)


def _check_y0(y0: ArrayLike, alpha: NDArray[np.float64]) -> NDArray[np.float64]:
    """Initial values as an array of shape (m, n), m = ceil(max alpha)."""
    if isinstance(y0, str):
        raise TypeError(f"y0 must be numbers, got the string {y0!r}")
    arr = np.asarray(y0)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"y0 must hold real numbers, got dtype {arr.dtype}")
    arr = arr.astype(float)
    n = alpha.size
    m = int(math.ceil(float(alpha.max())))
    if arr.ndim <= 1:
        arr = np.broadcast_to(np.atleast_1d(arr), (n,)) if arr.size in (1, n) else arr
        if arr.ndim != 1 or arr.size != n:
            raise ValueError(f"y0 must have {n} values (one per component), got {arr.size}")
        if m > 1:
            raise ValueError(
                f"alpha > 1 needs y(0) and y'(0): y0 must have shape (2, {n}) "
                f"(row 0 values, row 1 first derivatives), got shape {arr.shape}"
            )
        arr = arr[None, :]
    elif arr.ndim != 2 or arr.shape != (m, n):
        raise ValueError(
            f"y0 must have shape ({m}, {n}): row k holds the k-th derivatives at t0 "
            f"(m = ceil(max(alpha)) = {m}), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError("y0 must be finite, got nan or inf")
    if m > 1 and np.any(arr[1, alpha <= 1] != 0):
        raise ValueError(
            "y0[1] (first derivatives) must be 0 for components with alpha <= 1, which "
            "take only y(0)"
        )
    return np.array(arr)


def solve_fde(
    f: Callable[[float, NDArray[np.float64]], ArrayLike],
    alpha: float | ArrayLike,
    y0: float | ArrayLike,
    timepts: ArrayLike,
    method: str = "pece",
    *,
    corrector_iterations: int = 1,
    jac: Callable[[float, NDArray[np.float64]], ArrayLike] | None = None,
    tol: float = 1e-12,
    max_newton: int = 50,
) -> FDEResult:
    r"""Solve the Caputo fractional differential equation ``D^alpha y = f(t, y)``.

    .. math::

        {}^C\!D^{\alpha_i}_{t_0} y_i(t) = f_i(t, y(t)), \qquad
        y_i^{(k)}(t_0) = y_{0,k,i}, \quad k = 0, \dots, \lceil\alpha_i\rceil - 1,

    on a uniform grid, through the equivalent Volterra equation
    :math:`y(t) = T(t) + \Gamma(\alpha)^{-1}\int_{t_0}^t (t-\tau)^{\alpha-1}
    f(\tau, y(\tau))\,d\tau` with :math:`T` the Taylor polynomial of the initial
    values. ``method="pece"`` is the fractional Adams-Bashforth-Moulton
    predictor-corrector of K. Diethelm, N. J. Ford and A. D. Freed, "A
    predictor-corrector approach for the numerical solution of fractional
    differential equations", Nonlinear Dynamics 29 (2002) 3-22 (error
    :math:`O(h^{\min(2, 1+\alpha)})` for smooth ``f`` and solutions).
    ``method="trapezoidal"`` is the implicit product trapezoidal rule whose nonlinear
    equations are solved by Newton's method, suited to stiff problems. The history
    sums use the FFT-based splitting of R. Garrappa, "Numerical solution of fractional
    differential equations: a survey and a software tutorial", Mathematics 6 (2018) 16.

    Parameters
    ----------
    f : callable
        ``f(t, y) -> array_like`` of shape ``(n,)`` (or a scalar when ``n = 1``), with
        ``y`` an array of shape ``(n,)``.
    alpha : float or array_like
        Derivative order(s) in ``(0, 2)``: one for all components, or one per
        component (shape ``(n,)``).
    y0 : float or array_like
        Initial values at ``t0 = timepts[0]``. If every order is ``<= 1``: ``y(t0)``
        as a scalar or shape ``(n,)``. If some order exceeds 1: shape ``(2, n)``, row
        0 the values ``y(t0)``, row 1 the derivatives ``y'(t0)`` (which must be 0
        for components of order ``<= 1``).
    timepts : array_like
        Uniform, strictly increasing grid with ``timepts[0] >= 0``.
    method : {"pece", "trapezoidal"}, optional
        Explicit predictor-corrector (default) or implicit trapezoidal rule.
    corrector_iterations : int, optional
        Corrector passes per step for ``"pece"`` (default 1, the classical PECE).
    jac : callable, optional
        ``jac(t, y) -> (n, n)`` Jacobian of ``f`` for ``"trapezoidal"``; by default
        forward differences.
    tol : float, optional
        Newton tolerance on the relative step size (default ``1e-12``).
    max_newton : int, optional
        Newton iterations allowed per step (default 50).

    Returns
    -------
    FDEResult
        ``t``, ``y`` of shape ``(n, len(t))`` and diagnostics; ``to_timeresponse()``
        converts it to a :class:`control.TimeResponseData`.

    Raises
    ------
    TypeError
        For arguments of the wrong type (`f` or `jac` not callable, non-real `alpha`,
        `y0` or `timepts`), and when `f` or `jac` returns something other than real
        numbers (``None``, a string, complex values); the message names the function,
        what it returned and the time.
    ValueError
        For invalid argument values (each message names the argument), and for
        more than ``fde.max_steps`` steps (default 100 000, about 30 s; the
        :mod:`fotf.config` knob), refused before any step is taken.
    RuntimeError
        If the solution becomes non-finite or Newton's method fails to converge.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import solve_fde, mittag_leffler
    >>> t = np.linspace(0.0, 2.0, 2001)
    >>> res = solve_fde(lambda t, y: -y, 0.6, 1.0, t)
    >>> exact = mittag_leffler(-t**0.6, 0.6)
    >>> bool(np.max(np.abs(res.y[0] - exact)) < 1e-4)
    True
    """
    if not callable(f):
        raise TypeError(f"f must be callable as f(t, y), got {type(f).__name__}")
    if method not in _METHODS:
        raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
    if (
        isinstance(corrector_iterations, bool)
        or not isinstance(corrector_iterations, numbers.Integral)
        or corrector_iterations < 1
    ):
        raise ValueError(
            f"corrector_iterations must be an integer >= 1, got {corrector_iterations!r}"
        )
    if not (isinstance(tol, numbers.Real) and 0 < tol < 1):
        raise ValueError(f"tol must be in (0, 1), got {tol!r}")
    if isinstance(max_newton, bool) or not isinstance(max_newton, numbers.Integral) or (
        max_newton < 1
    ):
        raise ValueError(f"max_newton must be an integer >= 1, got {max_newton!r}")
    if jac is not None and not callable(jac):
        raise TypeError(f"jac must be callable as jac(t, y), got {type(jac).__name__}")
    alpha_arr = _check_alpha(alpha)
    t, h = _check_grid(timepts)
    top = int(get_default("fde.max_steps"))
    if t.size - 1 > top:
        raise ValueError(
            f"timepts has {t.size - 1} steps, above the limit {top} (the knob fotf.config "
            "'fde.max_steps'; each step calls f and costs about 0.3 ms): use fewer time "
            "points")
    y0_arr = np.asarray(y0)
    if alpha_arr.size == 1 and y0_arr.ndim >= 1 and y0_arr.shape[-1] > 1:
        alpha_arr = np.full(y0_arr.shape[-1], alpha_arr[0])
    init = _check_y0(y0, alpha_arr)
    solver = _Solver(f, alpha_arr, init, t, h, method, corrector_iterations, jac,
                     float(tol), int(max_newton))
    return solver.run()


def _real_result(value: Any, name: str, tn: float) -> NDArray[np.float64]:
    """What `name` (``f`` or ``jac``) returned, as real floats, or a TypeError naming it.

    Complex values with a zero imaginary part are accepted (their real part);
    ``None``, strings, non-numeric objects and complex values are refused.
    """
    if value is None or isinstance(value, (str, bytes)):
        raise TypeError(
            f"{name}(t, y) must return real numbers (a float or an array of floats), got "
            f"{value!r} at t = {tn:.6g}"
        )
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged sequences and the like
        raise TypeError(
            f"{name}(t, y) must return real numbers, got {type(value).__name__} at "
            f"t = {tn:.6g} ({exc})"
        ) from None
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise TypeError(
                f"{name}(t, y) must return real numbers, got complex values "
                f"{np.array2string(arr, threshold=6)} at t = {tn:.6g}"
            )
        arr = arr.real
    if arr.dtype.kind not in "biuf":
        raise TypeError(
            f"{name}(t, y) must return real numbers, got {type(value).__name__} of dtype "
            f"{arr.dtype} at t = {tn:.6g}"
        )
    return arr.astype(float)


#: below this index the weights are computed from their definition
_SERIES_FROM = 10
#: terms of the binomial series used from there on (ratio below (3/10)^2 per term)
_SERIES_TERMS = 20


def _weights(alpha: NDArray[np.float64], size: int) -> tuple[NDArray, NDArray, NDArray]:
    """Product-integration weights A_i, B_i and the first-node weight A0_n.

    ``A_i = (i+1)^p - 2 i^p + (i-1)^p`` (``p = alpha + 1``), ``B_i = i^alpha -
    (i-1)^alpha`` and ``A0_n = (n-1)^p - (n-1-alpha) n^alpha``. The definitions cancel
    catastrophically for large indices (``A_i`` loses ``i^2`` in relative accuracy), so
    from ``_SERIES_FROM`` on the binomial series in ``1/i`` is summed instead, and
    ``B_i`` uses ``expm1``/``log1p``.
    """
    k = np.arange(size, dtype=float)[None, :]
    a = alpha[:, None]
    p = a + 1
    km1 = np.maximum(k - 1, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        A = (k + 1) ** p - 2 * k**p + km1**p
        A0 = km1**p - (k - 1 - a) * k**a
        B = np.where(k > 0, -(k**a) * np.expm1(a * np.log1p(-1.0 / k)), 0.0)
    A[:, 0] = 1.0
    big = k[0] >= _SERIES_FROM
    if np.any(big):
        x = 1.0 / k[:, big]
        # (1+x)^p + (1-x)^p - 2 = 2 sum_{j>=1} C(p, 2j) x^(2j)
        # (1-x)^p - 1 + p x = sum_{j>=2} C(p, j) (-x)^j
        sum_a = np.zeros((alpha.size, x.shape[1]))
        sum_a0 = np.zeros_like(sum_a)
        coef = np.ones_like(a)  # C(p, j)
        for j in range(1, 2 * _SERIES_TERMS + 1):
            coef = coef * (p - (j - 1)) / j
            if j % 2 == 0:
                sum_a += 2 * coef * x**j
            if j >= 2:
                sum_a0 += coef * (-x) ** j
        scale = k[:, big] ** p
        A[:, big] = scale * sum_a
        A0[:, big] = scale * sum_a0
    return A, B, A0


class _Solver:
    """State of one run: weights, histories and the step loop."""

    def __init__(self, f, alpha, init, t, h, method, corrector_iterations, jac, tol,
                 max_newton) -> None:
        self.f = f
        self.alpha = alpha
        self.init = init
        self.t = t
        self.method = method
        self.corrections = corrector_iterations
        self.jac = jac
        self.tol = tol
        self.max_newton = max_newton
        n = alpha.size
        size = t.size
        self.A, self.B, self.A0 = _weights(alpha, size)
        self.cA = h**alpha / gamma_fn(alpha + 2)
        self.cB = h**alpha / gamma_fn(alpha + 1)
        self.y = np.zeros((n, size))
        self.F = np.zeros((n, size))
        self.HA = np.zeros((n, size))
        self.HB = np.zeros((n, size))
        self.nfev = 0
        self.njev = 0
        self.newton_max = 0
        # Taylor polynomial of the initial values on the grid
        dt = t - t[0]
        taylor = np.zeros((n, size))
        for order in range(init.shape[0]):
            taylor += init[order][:, None] * dt[None, :] ** order / math.factorial(order)
        self.taylor = taylor

    def rhs(self, tn: float, yn: NDArray) -> NDArray:
        value = _real_result(self.f(tn, yn.copy()), "f", tn)
        self.nfev += 1
        if value.size != yn.size:
            raise ValueError(
                f"f(t, y) must return {yn.size} values (one per component), got shape "
                f"{value.shape}"
            )
        return value.reshape(yn.shape)

    def run(self) -> FDEResult:
        size = self.t.size
        self.y[:, 0] = self.init[0]
        self.F[:, 0] = self.rhs(self.t[0], self.y[:, 0])
        # the j = 0 term of every history sum
        self.HA += self.A * self.F[:, :1]
        self.HB += self.B * self.F[:, :1]
        with np.errstate(over="ignore", invalid="ignore"):
            # overflow shows up as a non-finite step, which _step reports
            self._solve_range(1, size)
        message = (
            f"{self.method}: {size - 1} steps of h = {self.t[1] - self.t[0]:.6g}, "
            f"{self.nfev} evaluations of f"
        )
        return FDEResult(
            t=self.t.copy(),
            y=self.y,
            alpha=self.alpha.copy(),
            method=self.method,
            nfev=self.nfev,
            njev=self.njev,
            newton_iterations=self.newton_max,
            message=message,
        )

    def _solve_range(self, lo: int, hi: int) -> None:
        """Steps lo..hi-1, given the history contributions of all j < lo."""
        if hi - lo <= _DIRECT_BLOCK:
            for n in range(lo, hi):
                if n > lo:
                    seg = self.F[:, lo:n]
                    self.HA[:, n] += np.sum(self.A[:, n - lo : 0 : -1] * seg, axis=1)
                    self.HB[:, n] += np.sum(self.B[:, n - lo : 0 : -1] * seg, axis=1)
                self._step(n)
            return
        mid = (lo + hi) // 2
        self._solve_range(lo, mid)
        # contributions of j in [lo, mid) to n in [mid, hi): lags 1 .. hi-lo-1
        seg = self.F[:, lo:mid]
        for weights, hist in ((self.A, self.HA), (self.B, self.HB)):
            conv = fftconvolve(seg, weights[:, 1 : hi - lo], axes=1)
            hist[:, mid:hi] += conv[:, mid - lo - 1 : hi - lo - 1]
        self._solve_range(mid, hi)

    def _step(self, n: int) -> None:
        tn = self.t[n]
        known = self.taylor[:, n] + self.cA * (
            self.HA[:, n] + (self.A0[:, n] - self.A[:, n]) * self.F[:, 0]
        )
        y_pred = self.taylor[:, n] + self.cB * self.HB[:, n]
        if self.method == "pece":
            y_n = y_pred
            for _ in range(self.corrections):
                y_n = known + self.cA * self.rhs(tn, y_n)
        else:
            y_n = self._newton(tn, known, y_pred)
        if not np.all(np.isfinite(y_n)):
            raise RuntimeError(
                f"the solution became non-finite at t = {tn:.6g} (step {n}); the problem "
                "may blow up, or the step is too large for the explicit method (try "
                "method='trapezoidal' or a finer grid)"
            )
        self.y[:, n] = y_n
        self.F[:, n] = self.rhs(tn, y_n)

    def _newton(self, tn: float, known: NDArray, guess: NDArray) -> NDArray:
        """Solve y = known + cA f(tn, y)."""
        y_n = guess.copy()
        n = y_n.size
        eye = np.eye(n)
        for it in range(1, self.max_newton + 1):
            fy = self.rhs(tn, y_n)
            residual = y_n - known - self.cA * fy
            jac = self._jacobian(tn, y_n, fy)
            step = np.linalg.solve(eye - self.cA[:, None] * jac, residual)
            y_n = y_n - step
            if not np.all(np.isfinite(y_n)):
                break
            if np.max(np.abs(step)) <= self.tol * (1.0 + np.max(np.abs(y_n))):
                self.newton_max = max(self.newton_max, it)
                return y_n
        raise RuntimeError(
            f"Newton's method did not converge at t = {tn:.6g} within {self.max_newton} "
            "iterations; refine the grid or pass an exact jac"
        )

    def _jacobian(self, tn: float, y_n: NDArray, fy: NDArray) -> NDArray:
        self.njev += 1
        n = y_n.size
        if self.jac is not None:
            jac = _real_result(self.jac(tn, y_n.copy()), "jac", tn)
            if jac.shape != (n, n):
                jac = jac.reshape(n, n) if jac.size == n * n else None
            if jac is None:
                raise ValueError(f"jac(t, y) must return an ({n}, {n}) array")
            return jac
        jac = np.empty((n, n))
        for i in range(n):
            delta = 1e-7 * max(1.0, abs(y_n[i]))
            shifted = y_n.copy()
            shifted[i] += delta
            jac[:, i] = (self.rhs(tn, shifted) - fy) / delta
        return jac
