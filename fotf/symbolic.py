"""Conversion between :class:`~fotf.FOTF` and sympy expressions.

Orders and coefficients that are short decimals (``0.5``, ``0.1``, ``2.25``) or
simple fractions within round-off (``0.1 + 0.2 -> 3/10``, ``1/3``) become exact
sympy ``Rational`` numbers, so ``s**0.5`` is ``sqrt(s)`` and the expression can be
manipulated exactly; other floats (``sqrt(2)`` as a double) stay ``Float`` with
full precision.

sympy is imported when a function here is first called (it costs about 0.3 s, and
``import fotf`` should not).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .convert import as_fotf
from .core import FOTF
from .stability import _rational

if TYPE_CHECKING:  # pragma: no cover
    import sympy

__all__ = ["from_sympy", "to_sympy"]

_MAX_DIGITS = 12
_MAX_DENOMINATOR = 10**6


def _number(x: float) -> sympy.Expr:
    """Exact Rational for short decimals and simple fractions, else a 17-digit Float.

    ``x`` becomes ``p/q`` if a continued-fraction convergent with ``q <= 10^6``
    matches it within 4 ulp (so ``0.1 + 0.2`` gives ``3/10`` and
    ``1/3.`` gives ``1/3``), or if its shortest decimal has at most 12 digits.
    """
    import sympy

    x = float(x)
    if x.is_integer() and abs(x) < 2.0**53:
        return sympy.Integer(int(x))
    frac = _rational(x, 4 * np.finfo(float).eps * abs(x))
    if frac.denominator <= _MAX_DENOMINATOR:
        return sympy.Rational(frac.numerator, frac.denominator)
    text = repr(x)
    mantissa = text.lower().split("e")[0].lstrip("-").replace(".", "").strip("0")
    if len(mantissa) <= _MAX_DIGITS:
        return sympy.Rational(text)
    return sympy.Float(x, 17)


def _pseudo_poly(coef: Any, orders: Any, s: sympy.Symbol) -> sympy.Expr:
    import sympy

    return sympy.Add(
        *(_number(c) * s ** _number(o) for c, o in zip(coef, orders, strict=True))
    )


def to_sympy(G: Any, s: sympy.Symbol | None = None) -> sympy.Expr:
    """The transfer function ``G`` as a sympy expression in `s`.

    Parameters
    ----------
    G : FOTF, control.TransferFunction or float
        The system.
    s : sympy.Symbol, optional
        The Laplace variable (default ``sympy.Symbol("s")``).

    Returns
    -------
    sympy.Expr
        ``num / den * exp(-delay*s)``; orders and coefficients that are short
        decimals become exact rationals (``0.5 -> 1/2``).

    Examples
    --------
    >>> from fotf import fotf, to_sympy
    >>> to_sympy(fotf("exp(-0.5*s)*2/(s^0.1 + 1)"))
    2*exp(-s/2)/(s**(1/10) + 1)
    """
    import sympy

    G = as_fotf(G, "G")
    if s is None:
        s = sympy.Symbol("s")
    if not isinstance(s, sympy.Symbol):
        raise TypeError(f"s must be a sympy.Symbol, got {type(s).__name__}")
    # show without negative orders: multiply through by s^-m
    low = min(0.0, float(G.num_orders.min()) if G.num.size else 0.0)
    num = _pseudo_poly(G.num, G.num_orders - low, s)
    den = _pseudo_poly(G.den, G.den_orders - low, s)
    expr = num / den
    if G.delay:
        expr = expr * sympy.exp(-_number(G.delay) * s)
    return expr


def from_sympy(expr: Any, s: sympy.Symbol) -> FOTF:
    """Build an :class:`~fotf.FOTF` from a sympy expression in `s`.

    Parameters
    ----------
    expr : sympy.Expr
        Sums, products and powers of `s` with real exponents, real numbers, and
        delay factors ``exp(-tau*s)`` with ``tau >= 0``. Non-integer powers are
        allowed only of monomials (``(2*s)**0.5``), as for :class:`FOTF` itself.
    s : sympy.Symbol
        The Laplace variable.

    Returns
    -------
    FOTF
        The normalised system.

    Raises
    ------
    ValueError
        If `expr` contains another symbol, a function other than ``exp`` or a
        delay that is not ``exp(-tau*s)`` with ``tau >= 0``.

    Examples
    --------
    >>> import sympy
    >>> from fotf import from_sympy
    >>> s = sympy.Symbol("s")
    >>> print(from_sympy(1 / (s**sympy.Rational(1, 2) + 1), s))
        1
    ---------
    s^0.5 + 1
    """
    import sympy

    if not isinstance(s, sympy.Symbol):
        raise TypeError(f"s must be a sympy.Symbol, got {type(s).__name__}")
    expr = sympy.sympify(expr)
    return _build(expr, s, expr)


def _build(e: sympy.Expr, s: sympy.Symbol, whole: sympy.Expr) -> FOTF:
    import sympy

    if e == s:
        return FOTF([1.0], [1.0], [1.0], [0.0])
    if e.is_number:
        value = complex(sympy.N(e, 17))
        if value.imag != 0:
            raise ValueError(f"expr must be real; the term {e} of {whole} is complex")
        return as_fotf(value.real, "expr")
    if isinstance(e, sympy.Add):
        terms = [_build(a, s, whole) for a in e.args]
        out = terms[0]
        for t in terms[1:]:
            out = out + t
        return out
    if isinstance(e, sympy.Mul):
        out = _build(e.args[0], s, whole)
        for a in e.args[1:]:
            out = out * _build(a, s, whole)
        return out
    if isinstance(e, sympy.Pow):
        base, exponent = e.args
        if not exponent.is_number or not exponent.is_real:
            raise ValueError(
                f"expr must have real constant exponents; {e} in {whole} has exponent {exponent}"
            )
        alpha = sympy.Rational(exponent) if exponent.is_Rational else float(exponent)
        if isinstance(alpha, sympy.Rational) and alpha.q == 1:
            return _build(base, s, whole) ** int(alpha)
        return _build(base, s, whole) ** float(alpha)
    if isinstance(e, sympy.exp):
        arg = sympy.expand(e.args[0])
        tau = -arg.coeff(s, 1)
        if sympy.simplify(arg + tau * s) != 0 or not tau.is_number or not tau >= 0:
            raise ValueError(
                f"expr may contain exp only as a delay exp(-tau*s) with tau >= 0; got {e} "
                f"in {whole}"
            )
        return FOTF([1.0], [0.0], [1.0], [0.0], delay=float(tau))
    raise ValueError(
        f"expr must be built from {s}, real numbers, +, *, real powers and exp(-tau*{s}); "
        f"{e} in {whole} is not"
    )
