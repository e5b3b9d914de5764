"""The :class:`FOTF` class: a SISO fractional-order transfer function.

``G(s) = (sum_k b_k s^beta_k) / (sum_k a_k s^alpha_k) * exp(-delay s)`` with real
coefficients and real orders of any sign. Terms are kept normalised: equal orders
merged, zero coefficients dropped, orders sorted in decreasing order, and the common
monomial factor ``s^m`` of numerator and denominator cancelled so that the smallest
order of the denominator is zero.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["FOTF"]

#: two orders closer than this are treated as equal when terms are merged
ORDER_MERGE_TOL = 1e-12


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


def _normalise_terms(
    coef: NDArray[np.float64], orders: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Merge equal orders, drop zero coefficients, sort by decreasing order."""
    if coef.size == 0:
        return coef, orders
    idx = np.argsort(-orders, kind="stable")
    coef, orders = coef[idx], orders[idx]
    out_c: list[float] = []
    out_o: list[float] = []
    for c, o in zip(coef, orders, strict=True):
        if out_o and abs(out_o[-1] - o) <= ORDER_MERGE_TOL * max(1.0, abs(o)):
            out_c[-1] += c
        else:
            out_c.append(float(c))
            out_o.append(float(o))
    c_arr, o_arr = np.array(out_c), np.array(out_o)
    keep = c_arr != 0.0
    return c_arr[keep], o_arr[keep]


class FOTF:
    r"""SISO fractional-order transfer function.

    .. math::

        G(s) = \frac{\sum_k b_k s^{\beta_k}}{\sum_k a_k s^{\alpha_k}} e^{-\tau s}

    Parameters
    ----------
    num : array_like
        Numerator coefficients ``b_k``.
    num_orders : array_like
        Numerator orders ``beta_k`` (same length as `num`; any real sign).
    den : array_like
        Denominator coefficients ``a_k``; at least one must be non-zero.
    den_orders : array_like
        Denominator orders ``alpha_k`` (same length as `den`).
    delay : float, optional
        Input/output delay ``tau >= 0`` in seconds (default 0).

    Attributes
    ----------
    num, num_orders, den, den_orders : ndarray
        Normalised terms: orders strictly decreasing, no zero coefficient, and the
        smallest denominator order equal to zero (a common factor ``s^m`` is moved
        into the numerator orders).
    delay : float
        The delay ``tau``.

    Examples
    --------
    >>> from fotf import FOTF
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])   # 1/(s^0.5 + 1)
    >>> complex(G(1j)).real.round(6)
    0.5
    """

    __array_priority__ = 20  # numpy scalars defer to our reflected operators

    def __init__(
        self,
        num: ArrayLike,
        num_orders: ArrayLike,
        den: ArrayLike,
        den_orders: ArrayLike,
        delay: float = 0.0,
    ) -> None:
        b = _as_real_vector(num, "num")
        nb = _as_real_vector(num_orders, "num_orders")
        a = _as_real_vector(den, "den")
        na = _as_real_vector(den_orders, "den_orders")
        if b.size != nb.size:
            raise ValueError(
                f"num and num_orders must have the same length, got {b.size} and {nb.size}"
            )
        if a.size != na.size:
            raise ValueError(
                f"den and den_orders must have the same length, got {a.size} and {na.size}"
            )
        if not isinstance(delay, numbers.Real) or isinstance(delay, bool):
            raise TypeError(f"delay must be a real number >= 0, got {delay!r}")
        delay = float(delay)
        if not np.isfinite(delay) or delay < 0:
            raise ValueError(f"delay must be a finite number >= 0, got {delay}")
        b, nb = _normalise_terms(b, nb)
        a, na = _normalise_terms(a, na)
        if a.size == 0:
            raise ValueError("den must have at least one non-zero coefficient, got all zeros")
        shift = na[-1]
        if shift != 0.0:
            na = na - shift
            nb = nb - shift
        if b.size == 0:
            # the zero system: 0/1
            a, na = np.array([1.0]), np.array([0.0])
        self.num = b
        self.num_orders = nb
        self.den = a
        self.den_orders = na
        self.delay = delay

    # ------------------------------------------------------------------ basic
    @property
    def ninputs(self) -> int:
        """Number of inputs (always 1)."""
        return 1

    @property
    def noutputs(self) -> int:
        """Number of outputs (always 1)."""
        return 1

    def is_zero(self) -> bool:
        """Whether this is the zero transfer function.

        Examples
        --------
        >>> from fotf import FOTF
        >>> FOTF([0.0], [0.0], [1.0], [0.0]).is_zero()
        True
        """
        return self.num.size == 0

    def relative_order(self) -> float:
        """Highest denominator order minus highest numerator order.

        Returns ``inf`` for the zero system. A positive value means strictly proper.

        Examples
        --------
        >>> from fotf import FOTF
        >>> FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0]).relative_order()
        1.5
        """
        if self.is_zero():
            return float("inf")
        return float(self.den_orders[0] - self.num_orders[0])

    # ------------------------------------------------------------- evaluation
    def __call__(self, s: ArrayLike) -> Any:
        """Evaluate ``G(s)`` on the principal branch of ``s^alpha``.

        Parameters
        ----------
        s : complex or array_like of complex
            Points of the complex plane.

        Returns
        -------
        complex or ndarray of complex
            Same shape as `s`. At ``s = 0`` the value is the limit where it exists
            (``0`` or ``inf`` otherwise, as for a pole or zero at the origin).

        Examples
        --------
        >>> from fotf import FOTF
        >>> complex(FOTF([2.0], [0.0], [1.0], [1.0])(2j))    # 2/s at s = 2j
        -1j
        """
        s_arr = np.asarray(s, dtype=complex)
        scalar = s_arr.ndim == 0
        s_arr = np.atleast_1d(s_arr)
        with np.errstate(divide="ignore", invalid="ignore"):
            value = _eval_terms(self.num, self.num_orders, s_arr) / _eval_terms(
                self.den, self.den_orders, s_arr
            )
            if self.delay:
                value = value * np.exp(-self.delay * s_arr)
        origin = s_arr == 0
        if np.any(origin):
            value[origin] = self._value_at_origin()
        return complex(value[0]) if scalar else value

    def _value_at_origin(self) -> complex:
        if self.is_zero():
            return 0.0
        # denominator's lowest order is 0 after normalisation, so G(0) is set by the
        # lowest numerator order: negative -> pole at 0, positive -> zero at 0
        low = self.num_orders[-1]
        if low < 0:
            return complex(np.inf)
        if low > 0:
            return 0.0
        return complex(self.num[-1] / self.den[-1])


def _eval_terms(coef: NDArray, orders: NDArray, s: NDArray) -> NDArray:
    """sum_k coef_k s^order_k on the principal branch (s != 0)."""
    out = np.zeros(s.shape, dtype=complex)
    if coef.size == 0:
        return out
    log_s = np.log(s)  # principal branch, -pi < arg <= pi
    for c, o in zip(coef, orders, strict=True):
        if o == 0.0:
            out += c
        elif float(o).is_integer() and abs(o) <= 64:
            out += c * s ** int(o)
        else:
            out += c * np.exp(o * log_s)
    return out
