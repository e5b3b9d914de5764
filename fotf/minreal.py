"""``fotf.minreal``: cancel coinciding poles and zeros, as :func:`control.minreal`."""

from __future__ import annotations

import math
import sys as _sys
from typing import Any

import numpy as np

from .core import FOTF
from .margins import _as_fotf
from .stability import _commensurate

__all__ = ["minreal"]


def minreal(sys: Any, tol: float | None = None, verbose: bool = True) -> FOTF:
    """Cancel pole/zero pairs of a commensurate-order FOTF (python-control's rule).

    With ``q`` the commensurate order, numerator and denominator are polynomials in
    ``lambda = s^q``; every root of the numerator closer than the tolerance to a
    root of the denominator cancels one of them, with :meth:`control.TransferFunction.minreal`'s
    tolerance ``tol`` or, by default, ``1000 max(eps, |z| sqrt(eps))`` (the rule of
    Octave's ``minreal``). For integer orders ``q = 1`` and this is python-control's
    ``minreal`` of the transfer function. Poles and zeros in ``lambda`` that are
    not on the principal sheet cancel in the same way: the cancelled factor
    ``(lambda - z)/(lambda - p)`` is the same function on every sheet.

    Parameters
    ----------
    sys : FOTF, control.TransferFunction, control.StateSpace or float
        SISO system.
    tol : float, optional
        Absolute tolerance on ``|z - p|`` in the variable ``s^q``.
    verbose : bool, optional
        Print how many states were removed, as :func:`control.minreal`.

    Returns
    -------
    FOTF
        The reduced system (the same delay); unchanged if nothing cancels.

    Raises
    ------
    ValueError
        If the orders are not commensurate within ``"stability.commensurate_tol"``
        (no polynomial form to cancel in) or the degree in ``s^q`` exceeds
        ``"stability.max_degree"``, or `tol` is not > 0.

    Examples
    --------
    >>> import fotf
    >>> G = fotf.fotf("(s^0.5 + 1)/((s^0.5 + 1)*(s^0.5 + 2))")
    >>> fotf.minreal(G, verbose=False).den_orders.tolist()
    [0.5, 0.0]
    """
    G = _as_fotf(sys, "sys")
    if tol is not None and not (isinstance(tol, int | float) and tol > 0):
        raise ValueError(f"tol must be a number > 0, got {tol!r}")
    if G.is_zero():
        return G
    low = min(float(np.min(G.num_orders)), float(np.min(G.den_orders)))
    num_o = np.asarray(G.num_orders, float) - low
    den_o = np.asarray(G.den_orders, float) - low
    c = _commensurate(np.concatenate([num_o, den_o]), None, None)
    if c.approximated:
        raise ValueError(
            f"the orders of sys are commensurate only approximately (q = {c.q:g}, error "
            f"{c.error:.2g}); minreal cancels exact polynomial factors in s^q only"
        )
    q = c.q

    def poly(coef: np.ndarray, orders: np.ndarray) -> np.ndarray:
        k = np.round(orders / q).astype(int)
        out = np.zeros(int(k.max()) + 1)
        for a, kk in zip(coef, k, strict=True):
            out[k.max() - kk] += a
        return np.trim_zeros(out, "f")

    num, den = poly(np.asarray(G.num, float), num_o), poly(np.asarray(G.den, float), den_o)
    zeros, poles = np.roots(num), np.roots(den)
    eps, sqrt_eps = _sys.float_info.epsilon, math.sqrt(_sys.float_info.epsilon)
    kept = []
    for z in zeros:
        t = tol or 1000 * max(eps, abs(z) * sqrt_eps)
        idx = np.nonzero(np.abs(z - poles) < t)[0]
        if idx.size:
            poles = np.delete(poles, idx[0])
        else:
            kept.append(z)
    removed = zeros.size - len(kept)
    if verbose and removed:
        print(f"{removed} states have been removed from the model")
    if removed == 0:
        return sys if isinstance(sys, FOTF) else G
    new_num = num[0] * np.real(np.poly(kept)) if kept else np.array([num[0]])
    new_den = den[0] * np.real(np.poly(poles)) if poles.size else np.array([den[0]])

    def terms(p: np.ndarray) -> tuple[list[float], list[float]]:
        deg = p.size - 1
        pairs = [(float(a), (deg - i) * q) for i, a in enumerate(p) if a != 0.0]
        return [a for a, _ in pairs], [o for _, o in pairs]

    (nc, no), (dc, do) = terms(new_num), terms(new_den)
    return FOTF(nc, no, dc, do, delay=G.delay)
