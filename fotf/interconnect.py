"""Block-diagram connections of fractional transfer functions.

Each function accepts :class:`~fotf.FOTF`, real numbers and SISO continuous-time
``control.TransferFunction`` objects and returns an :class:`~fotf.FOTF` with like
terms combined and common factors cancelled (:func:`feedback` of a loop with a
delay returns a :class:`~fotf.FeedbackSystem`).
"""

from __future__ import annotations

from functools import reduce
from typing import Any

from .convert import as_fotf
from .core import FOTF
from .feedback_system import FeedbackSystem

__all__ = ["feedback", "parallel", "series"]


def feedback(G: Any, H: Any = 1, sign: int = -1) -> FOTF | FeedbackSystem:
    """Feedback connection ``G / (1 - sign G H)``.

    Parameters
    ----------
    G : FOTF, control.TransferFunction or float
        Forward path.
    H : FOTF, control.TransferFunction or float, optional
        Feedback path (default 1, unity feedback).
    sign : {-1, 1}, optional
        -1 (default) for negative feedback, +1 for positive feedback.

    Returns
    -------
    FOTF or FeedbackSystem
        Without a delay in the loop ``G H``: the closed loop as an FOTF, numerator
        ``n_G d_H`` and denominator ``d_G d_H - sign n_G n_H``. With a delay: a
        :class:`fotf.FeedbackSystem`, the exact closed loop kept as a structure
        (pointwise evaluation, argument-principle stability, time responses by
        numerical Laplace inversion).

    Raises
    ------
    ValueError
        If ``1 - sign G H`` is identically zero or `sign` is not +-1.

    See Also
    --------
    FOTF.feedback

    Examples
    --------
    >>> import fotf
    >>> G = fotf.fotf("1/(s^1.5 + 1)")
    >>> print(fotf.feedback(G, 2))
        1
    ---------
    s^1.5 + 3
    >>> T = fotf.feedback(G * fotf.fotf("exp(-0.2*s)"))
    >>> type(T).__name__, T.is_stable()
    ('FeedbackSystem', True)
    """
    return as_fotf(G, "G").feedback(as_fotf(H, "H"), sign=sign)


def series(*sys: Any) -> FOTF:
    """Series connection: the product ``sys[0] * sys[1] * ...``.

    Parameters
    ----------
    *sys : FOTF, control.TransferFunction or float
        One or more systems; delays add up.

    Returns
    -------
    FOTF
        The product.

    Examples
    --------
    >>> import fotf
    >>> print(fotf.series(fotf.fotf("1/s^0.5"), fotf.fotf("s^0.5/(s + 1)")))
      1
    -----
    s + 1
    """
    if not sys:
        raise ValueError("series needs at least one system, got none")
    systems = [as_fotf(x, f"sys[{i}]") for i, x in enumerate(sys)]
    return reduce(lambda a, b: a * b, systems)


def parallel(*sys: Any) -> FOTF:
    """Parallel connection: the sum ``sys[0] + sys[1] + ...``.

    Parameters
    ----------
    *sys : FOTF, control.TransferFunction or float
        One or more systems; their delays must be equal (or the system zero).

    Returns
    -------
    FOTF
        The sum.

    Raises
    ------
    ValueError
        If two non-zero systems have different delays.

    Examples
    --------
    >>> import fotf
    >>> print(fotf.parallel(fotf.fotf("1/s^0.5"), 1))
    s^0.5 + 1
    ---------
      s^0.5
    """
    if not sys:
        raise ValueError("parallel needs at least one system, got none")
    systems = [as_fotf(x, f"sys[{i}]") for i, x in enumerate(sys)]
    return reduce(lambda a, b: a + b, systems)
