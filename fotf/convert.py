"""The one entry rule: :func:`as_fotf` turns every accepted system form into an FOTF.

Every public ``fotf`` function that takes a system sends it through :func:`as_fotf`,
so they all accept the same forms with the same messages:

* a string in ``s`` (:func:`fotf.parse`);
* a real number (a static gain);
* an :class:`~fotf.FOTF`;
* a SISO continuous-time python-control ``TransferFunction`` or ``StateSpace``;
* a controller (any :class:`fotf.Controller`: ``PID``, ``FOPID``, ``TID``,
  ``FOLeadLag``, ``ParametricFOTF``), through its exact ``to_fotf()``.

Anything else is a ``TypeError`` naming the argument, the accepted forms and what
was given.
"""

from __future__ import annotations

import numbers
from typing import Any

import control
import numpy as np

from .controllers import Controller
from .core import FOTF
from .parse import FOTFParseError, parse

__all__ = ["as_fotf", "fotf"]

#: the accepted forms, as the error messages list them
ACCEPTED = (
    "a string in s (e.g. '1/(s^0.5+1)'), a real number, an FOTF, a SISO continuous-time "
    "control.TransferFunction or control.StateSpace, or a fotf controller (PID, FOPID, "
    "TID, FOLeadLag, ParametricFOTF)"
)


def _from_transfer_function(sys: control.TransferFunction) -> FOTF:
    """SISO continuous-time python-control TransferFunction -> FOTF."""
    num = np.asarray(sys.num_array[0, 0], dtype=float)
    den = np.asarray(sys.den_array[0, 0], dtype=float)
    return FOTF(num, np.arange(num.size - 1, -1, -1.0), den, np.arange(den.size - 1, -1, -1.0))


def _from_state_space(sys: control.StateSpace) -> FOTF:
    """SISO continuous-time StateSpace -> FOTF, with the relative degree of its Markov parameters.

    ``control.ss2tf`` leaves rounding residue (``-2.2e-16 s``) in numerator coefficients
    that are structurally zero, which turns ``1/(s^2 + ...)`` into a system with a
    finite gain margin. The relative degree is ``0`` if ``D != 0``, else the smallest
    ``k`` with ``C A^(k-1) B != 0``; the numerator terms above ``n - k`` are those zeros.
    """
    tf = control.ss2tf(sys)
    num = np.asarray(tf.num_array[0, 0], dtype=float)
    den = np.asarray(tf.den_array[0, 0], dtype=float)
    A, B, C, D = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    rel = 0
    if n and not np.any(D):
        rel, v = n + 1, B  # n + 1: every Markov parameter is zero (the zero system)
        for k in range(1, n + 1):
            if np.any(C @ v):
                rel = k
                break
            v = A @ v
    degree = den.size - 1 - rel  # of the numerator; < 0 for the zero system
    num = num[num.size - 1 - degree :] if degree >= 0 else np.zeros(1)
    return FOTF(num, np.arange(num.size - 1, -1, -1.0), den, np.arange(den.size - 1, -1, -1.0))


def _check_siso_continuous(x: control.LTI, name: str) -> None:
    kind = type(x).__name__
    if not x.issiso():
        raise ValueError(
            f"{name} must be a SISO system, got {x.noutputs} outputs and {x.ninputs} inputs "
            f"({kind})"
        )
    if control.isdtime(x, strict=True):
        raise ValueError(f"{name} must be a continuous-time {kind} (dt=0), got dt={x.dt}")


def as_fotf(x: Any, name: str = "sys") -> FOTF:
    """The system `x` as an exact FOTF: the entry rule of every fotf function.

    Parameters
    ----------
    x : str, float, FOTF, control.TransferFunction, control.StateSpace or Controller
        * a string in ``s`` (see :func:`fotf.parse`), e.g. ``"1/(s^0.5+1)"``;
        * a finite real number (a static gain; ``bool`` is refused);
        * an :class:`~fotf.FOTF` (returned unchanged);
        * a SISO continuous-time python-control ``TransferFunction`` or
          ``StateSpace`` (integer orders, converted exactly);
        * a :class:`fotf.Controller` (``PID``, ``FOPID``, ``TID``, ``FOLeadLag``,
          ``ParametricFOTF``): its exact ``to_fotf()``.
    name : str, optional
        The argument's name in error messages (default ``"sys"``).

    Returns
    -------
    FOTF
        The system, normalised.

    Raises
    ------
    FOTFParseError
        For a string that does not parse (a ``ValueError`` with the position; the
        message starts with `name`).
    ValueError
        For a MIMO or discrete-time python-control system, or a non-finite number.
    TypeError
        For any other type; the message names `name`, the accepted forms and the type
        given (for an object with a ``to_fotf`` method that is not a fotf controller,
        it says to pass ``x.to_fotf()``).

    Examples
    --------
    >>> import control
    >>> import fotf
    >>> fotf.as_fotf("1/(s+1)") == fotf.as_fotf(control.tf([1], [1, 1]))
    True
    >>> print(fotf.as_fotf(fotf.FOPID(3, 0.1, 1, 0.1, 0.8)))
    s^0.9 + 3 s^0.1 + 0.1
    ---------------------
            s^0.1
    >>> fotf.as_fotf([1, 2], name="G")
    Traceback (most recent call last):
    ...
    TypeError: G must be a string in s (e.g. '1/(s^0.5+1)'), ..., got list
    """
    if isinstance(x, FOTF):
        return x
    if isinstance(x, str):
        try:
            return parse(x)
        except FOTFParseError as err:  # the same error, naming the argument
            raise FOTFParseError(f"{name}: {err.message}", err.text, err.position) from None
    if isinstance(x, (numbers.Real, np.floating, np.integer)) and not isinstance(x, bool):
        value = float(x)
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value}")
        return FOTF([value], [0.0], [1.0], [0.0])
    if isinstance(x, control.TransferFunction):
        _check_siso_continuous(x, name)
        return _from_transfer_function(x)
    if isinstance(x, control.StateSpace):
        _check_siso_continuous(x, name)
        return _from_state_space(x)
    if isinstance(x, Controller):
        return x.to_fotf()
    hint = ""
    if callable(getattr(x, "to_fotf", None)):
        hint = f"; it has a to_fotf() method: pass {name}.to_fotf()"
    raise TypeError(f"{name} must be {ACCEPTED}, got {type(x).__name__}{hint}")


def fotf(x: Any, *, name: str | None = None) -> FOTF:
    """Create an FOTF from a string, a system or a number.

    Parameters
    ----------
    x : str, float, FOTF, control.TransferFunction, control.StateSpace or Controller
        * a string in ``s`` (see :func:`fotf.parse`): ``^`` or ``**`` for powers with
          any real exponent, implicit multiplication (``2s``), parentheses, unary
          minus and a delay factor ``exp(-tau*s)``; ``"s"`` gives the Laplace
          variable so that ``s = fotf("s"); 1/(s**0.5 + 1)`` works;
        * a SISO continuous-time python-control ``TransferFunction`` or
          ``StateSpace`` (integer orders);
        * a real number (a static gain);
        * an :class:`FOTF` (returned unchanged unless `name` is given);
        * a :class:`fotf.Controller`: its exact ``to_fotf()``.

        The rule is :func:`fotf.as_fotf`'s.
    name : str, optional
        System name, as python-control's ``tf(..., name=...)``; a named copy is
        returned (default: python-control's ``"sys[k]"`` for a new system).

    Returns
    -------
    FOTF
        The normalised system.

    Raises
    ------
    FOTFParseError, ValueError, TypeError
        As :func:`as_fotf`.

    Examples
    --------
    >>> import control
    >>> from fotf import fotf
    >>> print(fotf("(s^0.5+1)/(2s^1.3+0.5)"))
      s^0.5 + 1
    -------------
    2 s^1.3 + 0.5
    >>> s = fotf("s")
    >>> print(1 / (s**0.5 + 1))
        1
    ---------
    s^0.5 + 1
    >>> print(fotf(control.tf([1], [1, 2])))
      1
    -----
    s + 2
    """
    G = parse(x) if isinstance(x, str) else as_fotf(x, "x")
    if name is None:
        return G
    return FOTF(G.num, G.num_orders, G.den, G.den_orders, G.delay, name=name)
