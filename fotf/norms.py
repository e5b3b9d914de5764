"""``fotf.norm``: python-control's :func:`control.norm` on the exact response."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .core import FOTF, _undelayed
from .margins import _as_fotf, h2_norm, hinf_norm

__all__ = ["norm"]

_METHODS = (None, "scipy", "slycot")


def norm(
    system: Any,
    p: int | str | float = 2,
    tol: float = 1e-6,
    print_warning: bool = True,
    method: str | None = None,
) -> float:
    """H2 or L-infinity norm of `system`, with :func:`control.norm`'s conventions.

    Parameters
    ----------
    system : FOTF, control.TransferFunction, control.StateSpace or float
        SISO continuous-time system.
    p : {2, "inf"}, optional
        ``2`` for the H2 norm (:func:`fotf.h2_norm`), ``"inf"`` (or ``np.inf``) for
        the L-infinity norm (:func:`fotf.hinf_norm`, no stability check, as
        python-control).
    tol : float, optional
        Accepted for python-control's signature (must be > 0); fotf computes both
        norms on the exact response to about ``1e-12`` (relative).
    print_warning : bool, optional
        Warn (``UserWarning``, python-control's messages) when the norm is
        infinite: an unstable system's H2 norm, poles on the imaginary axis, a
        direct feedthrough (or a relative order ``<= 1/2``) for H2.
    method : {None, "scipy", "slycot"}, optional
        Accepted for python-control's signature; every method is fotf's exact one.

    Returns
    -------
    float
        The norm; ``inf`` where python-control returns ``inf``.

    Raises
    ------
    ValueError
        For another `p`, a `tol` that is not > 0 or an unknown `method`.

    Examples
    --------
    >>> import fotf
    >>> G = fotf.fotf("1/(s^2 + 2*s + 1)")
    >>> round(fotf.norm(G, 2), 12), round(fotf.norm(G, "inf"), 12)   # as control.norm
    (0.5, 1.0)
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     fotf.norm(fotf.fotf("1/(s^0.5 - 1)"), 2)
    inf
    >>> str(caught[0].message)
    'System is unstable!'
    """
    sys = _undelayed(_as_fotf(system, "system"))
    if p in ("inf", math.inf) or (isinstance(p, float) and np.isposinf(p)):
        kind = "inf"
    elif p == 2 and not isinstance(p, bool):
        kind = "2"
    else:
        raise ValueError(f"p must be 2 or 'inf' (the H2 or the L-infinity norm), got {p!r}")
    if isinstance(tol, bool) or not (isinstance(tol, int | float) and tol > 0):
        raise ValueError(f"tol must be a number > 0, got {tol!r}")
    if method not in _METHODS:
        raise ValueError(f"method must be one of {list(_METHODS)}, got {method!r}")
    if kind == "inf":
        value, _ = hinf_norm(sys)
        if math.isinf(value) and print_warning:
            _warn("Poles close to, or on, the imaginary axis. Norm value may be uncertain.")
        return value
    if sys.is_zero():
        return 0.0
    problem = _h2_infinite(sys)
    if problem is not None:
        if print_warning:
            _warn(problem)
        return math.inf
    return h2_norm(sys)


def _h2_infinite(sys: FOTF) -> str | None:
    """python-control's reason why the H2 norm of `sys` is infinite (``None``: finite)."""
    low = float(sys.num_orders[-1]) - float(sys.den_orders[-1])  # order of G at s -> 0
    if low <= -0.5:  # |G|^2 ~ omega^(2 low) is not integrable at 0 (a pole at the origin)
        return "Poles close to, or on, the imaginary axis. Norm value may be uncertain."
    # stability of the poles away from the origin (a branch point s^low is integrable)
    core = sys if low >= 0 else FOTF(sys.num, sys.num_orders - low, sys.den, sys.den_orders)
    if not core.is_stable():
        return "System is unstable!"
    r = sys.relative_order()
    if r == 0:
        return "System has a direct feedthrough term!"
    if r <= 0.5:
        return f"relative order {r:g} <= 1/2: |G(j omega)|^2 is not integrable at infinity"
    return None


def _warn(message: str) -> None:
    warnings.warn(message, UserWarning, stacklevel=3)
