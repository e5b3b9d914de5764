"""Text and LaTeX rendering of fractional transfer functions.

Numbers are written with the shortest representation that reads back to the same
float (``repr``), so that ``fotf.fotf(str(G)) == G`` holds exactly.
"""

from __future__ import annotations

from numpy.typing import NDArray

from ._orders import _snap_orders

__all__ = ["fraction_line"]


def _num(x: float) -> str:
    """Shortest round-trip text for a float; integers without ``.0``."""
    x = float(x)
    if x.is_integer() and abs(x) < 2.0**53:
        return str(int(x))
    return repr(x)


def _latex_num(x: float) -> str:
    """:func:`_num` with an exponent written ``m \\times 10^{e}`` for LaTeX."""
    text = _num(x)
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    power = f"10^{{{int(exponent)}}}"
    return power if mantissa == "1" else f"{mantissa} \\times {power}"


def _terms(coef: NDArray, orders: NDArray, latex: bool = False) -> str:
    """``b1 s^o1 + b2 s^o2 ...`` (``0`` if there are no terms)."""
    if coef.size == 0:
        return "0"
    num = _latex_num if latex else _num
    parts: list[str] = []
    for i, (c, o) in enumerate(zip(coef, orders, strict=True)):
        mag = abs(float(c))
        if o == 0.0:
            body = num(mag)
        else:
            if o == 1.0:
                power = "s"
            elif latex:
                power = f"s^{{{num(o)}}}"
            else:
                power = f"s^{_num(o)}"
            body = power if mag == 1.0 else f"{num(mag)} {power}"
        if i == 0:
            parts.append(("-" if c < 0 else "") + body)
        else:
            parts.append((" - " if c < 0 else " + ") + body)
    return "".join(parts)


def _shifted(num_orders: NDArray, den_orders: NDArray) -> tuple[NDArray, NDArray]:
    """Multiply through by ``s^-m`` so that no order is negative when shown."""
    low = min(0.0, float(num_orders.min()) if num_orders.size else 0.0)
    if low == 0.0:
        return num_orders, den_orders
    return _snap_orders(num_orders - low), _snap_orders(den_orders - low)


def fraction_str(
    num: NDArray, num_orders: NDArray, den: NDArray, den_orders: NDArray, delay: float
) -> str:
    """Two-line fraction like python-control's ``TransferFunction.__str__``."""
    num_orders, den_orders = _shifted(num_orders, den_orders)
    top = _terms(num, num_orders)
    bottom = _terms(den, den_orders)
    width = max(len(top), len(bottom))
    prefix = f"exp(-{_num(delay)}*s) * " if delay else ""
    pad = " " * len(prefix)
    return "\n".join(
        [
            pad + top.center(width).rstrip(),
            prefix + "-" * width,
            pad + bottom.center(width).rstrip(),
        ]
    )


def fraction_latex(
    num: NDArray, num_orders: NDArray, den: NDArray, den_orders: NDArray, delay: float
) -> str:
    r"""``$$\dfrac{num}{den} e^{-tau s}$$`` for Jupyter."""
    num_orders, den_orders = _shifted(num_orders, den_orders)
    top = _terms(num, num_orders, latex=True)
    bottom = _terms(den, den_orders, latex=True)
    tail = f" e^{{-{_latex_num(delay)}\\,s}}" if delay else ""
    return f"$$\\dfrac{{{top}}}{{{bottom}}}{tail}$$"


def fraction_line(
    num: NDArray, num_orders: NDArray, den: NDArray, den_orders: NDArray
) -> str:
    """``(num)/(den)`` on one line, as :func:`fotf.fotf` reads it back (no delay).

    Parameters
    ----------
    num, den : numpy.ndarray
        Coefficients of the numerator and denominator terms.
    num_orders, den_orders : numpy.ndarray
        Their orders (an FOTF's ``num_orders`` / ``den_orders``); both are shifted
        by ``s^-m`` first if a numerator order is negative, as in ``str(G)``.

    Returns
    -------
    str
        For example ``"(2)/(s^1.5 + 1)"``.

    Examples
    --------
    >>> import fotf
    >>> from fotf.display import fraction_line
    >>> G = fotf.fotf("(s^0.5 + 2)/(s^1.5 + 1)")
    >>> fraction_line(G.num, G.num_orders, G.den, G.den_orders)
    '(s^0.5 + 2)/(s^1.5 + 1)'
    >>> fotf.fotf(fraction_line(G.num, G.num_orders, G.den, G.den_orders)) == G
    True
    """
    num_orders, den_orders = _shifted(num_orders, den_orders)
    return f"({_terms(num, num_orders)})/({_terms(den, den_orders)})"
