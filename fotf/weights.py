"""Convolution weights of grid approximations of fractional operators.

On a uniform grid ``t_n = n h`` a fractional derivative (``alpha > 0``) or integral
(``alpha < 0``) of order ``alpha`` is approximated by a discrete convolution

.. math::

    (D^\\alpha x)(t_n) \\approx h^{-\\alpha} \\sum_{j=0}^{n} \\omega_j\\, x_{n-j},
    \\qquad \\sum_j \\omega_j z^j = \\delta(z)^\\alpha ,

whose weights are the power-series coefficients of a generating function
``delta(z)^alpha``: ``delta(z) = 1 - z`` gives the first-order Grünwald–Letnikov
weights, ``delta(z) = sum_{k=1}^p (1 - z)^k / k`` Lubich's fractional BDF-``p``
weights (order ``p``). All weights are computed without cancellation: the
Grünwald–Letnikov weights by their product formula, and the BDF generating
functions are factored as ``(1 - z) q(z)`` where ``q`` has its roots outside the
unit disc, so ``q(z)^alpha`` has geometrically decaying coefficients and a short
direct convolution finishes the job (no FFT round-off).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validate import _check_real

__all__ = ["gl_weights", "lubich_weights"]

#: roots of q(z) for the BDF generating functions delta(z) = (1 - z) q(z)
#: BDF2: q(z) = (3 - z) / 2; BDF3: q(z) = (11 - 7 z + 2 z^2) / 6
_BDF_Q = {
    2: (1.5, np.array([3.0 + 0.0j])),
    3: (11.0 / 6.0, (7.0 + np.array([1j, -1j]) * math.sqrt(39.0)) / 4.0),
}


def _check_n(n: Any) -> int:
    if not isinstance(n, numbers.Integral) or isinstance(n, bool):
        raise TypeError(f"n must be an integer >= 0, got {n!r}")
    if n < 0:
        raise ValueError(f"n must be an integer >= 0, got {n}")
    return int(n)


def _binomial_series(alpha: float, n: int, ratio: complex | float = 1.0) -> NDArray:
    """Coefficients of ``(1 - ratio z)^alpha`` up to ``z^(n-1)`` (product formula)."""
    if n == 0:
        return np.zeros(0, dtype=type(ratio) if isinstance(ratio, complex) else float)
    j = np.arange(1, n, dtype=float)
    factors = (1.0 - (alpha + 1.0) / j) * ratio
    out = np.empty(n, dtype=np.result_type(factors, float))
    out[0] = 1.0
    out[1:] = np.cumprod(factors)
    return out


def gl_weights(alpha: float, n: int) -> NDArray[np.float64]:
    r"""Grünwald–Letnikov weights ``(-1)^j binom(alpha, j)``.

    The coefficients of ``(1 - z)^alpha``; with the factor ``h^-alpha`` they give the
    first-order Grünwald–Letnikov approximation of ``D^alpha`` (``alpha > 0``) or of
    the integral ``I^-alpha`` (``alpha < 0``).

    Parameters
    ----------
    alpha : float
        Order of the operator.
    n : int
        Number of weights (``omega_0 .. omega_{n-1}``).

    Returns
    -------
    ndarray of float, shape (n,)
        The weights, computed by the product formula
        ``omega_j = omega_{j-1} (1 - (alpha + 1) / j)``.

    Notes
    -----
    I. Podlubny, *Fractional Differential Equations*, Academic Press, 1999, ch. 7.

    Examples
    --------
    >>> from fotf.weights import gl_weights
    >>> gl_weights(1.0, 4).tolist()
    [1.0, -1.0, 0.0, 0.0]
    >>> gl_weights(-1.0, 3).tolist()       # the rectangle rule for the integral
    [1.0, 1.0, 1.0]
    """
    alpha = _check_real(alpha, "alpha")
    n = _check_n(n)
    return _binomial_series(alpha, n).real.astype(float)


def _q_power_series(alpha: float, order: int, tol: float = 1e-22) -> NDArray[np.float64]:
    """Coefficients of ``q(z)^alpha`` for the BDF factor, truncated where negligible."""
    lead, roots = _BDF_Q[order]
    rho = float(np.min(np.abs(roots)))
    # |coefficient k| <= C k^|alpha| rho^-k; stop when far below round-off
    m = 16
    while m < 4096:
        bound = (m ** (abs(alpha) + 1.0)) * (1.0 + abs(alpha)) ** 2 * rho ** (-m)
        if bound < tol:
            break
        m += 16
    series = np.array([1.0 + 0.0j])
    for r in roots:
        series = np.convolve(series, _binomial_series(alpha, m, 1.0 / r))[:m]
    return (lead**alpha) * series.real


def lubich_weights(alpha: float, n: int, order: int = 2) -> NDArray[np.float64]:
    r"""Weights of Lubich's fractional BDF method of order 1, 2 or 3.

    Coefficients of ``delta_p(z)^alpha`` with
    ``delta_p(z) = sum_{k=1}^{p} (1 - z)^k / k`` (``p = order``). With the factor
    ``h^-alpha`` the convolution approximates ``D^alpha`` or ``I^-alpha`` with
    order ``p`` for functions that vanish at ``t = 0`` with enough derivatives
    (non-smooth starts need a correction, see :mod:`fotf.timeresp`).

    Parameters
    ----------
    alpha : float
        Order of the operator.
    n : int
        Number of weights.
    order : {1, 2, 3}, optional
        Order ``p`` of the BDF generating function (``1`` is Grünwald–Letnikov).

    Returns
    -------
    ndarray of float, shape (n,)
        The weights ``omega_0 .. omega_{n-1}``.

    Notes
    -----
    C. Lubich, "Discretized fractional calculus", SIAM J. Math. Anal. 17(3),
    704-719, 1986. Computed as ``(1 - z)^alpha q(z)^alpha`` where
    ``delta_p(z) = (1 - z) q(z)`` and the roots of ``q`` lie outside the unit disc
    (``|z| = 3`` for BDF2, ``sqrt(5.5)`` for BDF3): the series of ``q^alpha``
    decays geometrically, so a short direct convolution (about 60 terms) gives the
    weights to round-off without any FFT.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf.weights import lubich_weights
    >>> w = lubich_weights(1.0, 4, order=2)     # BDF2: 3/2 - 2 z + z^2 / 2
    >>> np.round(w, 12).tolist()
    [1.5, -2.0, 0.5, 0.0]
    """
    alpha = _check_real(alpha, "alpha")
    n = _check_n(n)
    if order not in (1, 2, 3) or isinstance(order, bool):
        raise ValueError(f"order must be 1, 2 or 3, got {order!r}")
    if order == 1:
        return gl_weights(alpha, n)
    base = gl_weights(alpha, n)
    q = _q_power_series(alpha, order)
    return np.convolve(base, q)[:n]
