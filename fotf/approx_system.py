"""Rational approximation of a whole :class:`~fotf.FOTF`.

The system is composed in the scaled variable ``x = s / omega_c`` (``omega_c`` the
geometric centre of the band): every distinct fractional power gets its own
pole/zero set (:mod:`fotf.approx_methods`), the numerator and the denominator sums
are put over the common denominator of their powers, and only those two sums are
handed to a polynomial root finder. The poles of the fractional powers are never
found by root finding; they are known in closed form.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import control
import numpy as np
from numpy.typing import NDArray

from .approx_methods import (
    _METHODS,
    ApproximationInfo,
    _check_degree,
    _check_method,
    _check_options,
    _default_order,
)
from .approx_zpk import (
    _cancel_origin,
    _check_band,
    _check_int,
    _check_positive,
    _check_stable_minphase,
    _real_poly_roots,
    _to_tf,
    _Zpk,
    _zpk,
)
from .config import get_default
from .core import FOTF

__all__ = ["approximate"]


def _as_fotf(G: Any, name: str = "G") -> FOTF:
    if isinstance(G, FOTF):
        return G
    to_fotf = getattr(G, "to_fotf", None)
    if callable(to_fotf):
        return to_fotf()
    raise TypeError(f"{name} must be a FOTF (or have a to_fotf() method), got {type(G)}")


def _side(
    coef: NDArray, orders: NDArray, kernel: Callable[[float], _Zpk], split, wc: float
) -> tuple[int, NDArray, dict[float, NDArray]]:
    """One side (numerator or denominator) of G in x = s/wc.

    Returns ``(e, P, D)`` such that the side equals ``x^e P(x) / prod_r D[r](x)``
    where ``D[r]`` are the monic pole polynomials' roots (in x) of each distinct
    fractional power.
    """
    terms = []
    dens: dict[float, NDArray] = {}
    fracs: dict[float, _Zpk] = {}
    for c, o in zip(coef, orders, strict=True):
        n, r = split(float(o))
        if r != 0.0 and r not in fracs:
            f = kernel(r)
            fracs[r] = f
        terms.append((float(c), n, r))
    # scaled forms of the fractional powers: gain_x * prod(x - z/wc) / prod(x - p/wc)
    scaled = {}
    for r, f in fracs.items():
        z0 = f.zeros[f.zeros == 0].size - f.poles[f.poles == 0].size
        zz = f.zeros[f.zeros != 0] / wc
        pp = f.poles[f.poles != 0] / wc
        gain_x = f.gain * wc ** (f.zeros.size - f.poles.size)
        scaled[r] = (gain_x, zz, pp, z0)
        dens[r] = pp
    shifts = [n + (scaled[r][3] if r != 0.0 else 0) for _, n, r in terms]
    e = min(shifts)
    total = np.zeros(1)
    for (c, _n, r), shift in zip(terms, shifts, strict=True):
        poly = np.array([c * (wc**_n)])
        if r != 0.0:
            gain_x, zz, _pp, _ = scaled[r]
            poly = poly * gain_x
            poly = np.polymul(poly, np.real(np.poly(zz)) if zz.size else [1.0])
        for r2, pp2 in dens.items():
            if r2 != r:
                poly = np.polymul(poly, np.real(np.poly(pp2)))
        poly = np.polymul(poly, np.r_[1.0, np.zeros(shift - e)])
        total = np.polyadd(total, poly)
    return e, total, dens


def _fotf_zpk(
    G: FOTF, method: str, band: tuple[float, float], order: int, pade_order: int, options: dict
) -> _Zpk:
    """ZPK of the approximation of a whole FOTF (delay by Pade)."""
    spec = _METHODS[method]
    wc = options.get("omega_c") or math.sqrt(band[0] * band[1])
    cache: dict[float, _Zpk] = {}

    def kernel(r: float) -> _Zpk:
        if r not in cache:
            f = spec.frac(r, band, order, **options)
            _check_stable_minphase(f, f"{method}(alpha={r})")
            cache[r] = f
        return cache[r]

    if G.is_zero():
        return _zpk((), (), 0.0)
    en, pn, dn = _side(G.num, G.num_orders, kernel, spec.split, wc)
    ed, pd, dd = _side(G.den, G.den_orders, kernel, spec.split, wc)
    pn, pd = np.trim_zeros(pn, "f"), np.trim_zeros(pd, "f")
    if pd.size == 0:
        raise ArithmeticError("approximate: the approximated denominator vanished")
    if pn.size == 0:
        return _zpk((), (), 0.0)
    zeros_x = [_real_poly_roots(pn, "approximate numerator")]
    poles_x = [_real_poly_roots(pd, "approximate denominator")]
    for r, pp in dd.items():  # denominator powers' poles become zeros of G ...
        if r not in dn:
            zeros_x.append(pp)
    for r, pp in dn.items():  # ... and numerator powers' poles become poles of G
        if r not in dd:
            poles_x.append(pp)
    m = en - ed
    zx = np.concatenate(zeros_x + [np.zeros(max(m, 0))])
    px = np.concatenate(poles_x + [np.zeros(max(-m, 0))])
    # k_x prod(x - zx)/prod(x - px) with x = s/wc
    k = pn[0] / pd[0] * wc ** (px.size - zx.size)
    out = _cancel_origin(_zpk(zx * wc, px * wc, k))
    if G.delay > 0 and pade_order > 0:
        out = out * _pade_zpk(G.delay, pade_order)
    return out


def _pade_zpk(delay: float, pade_order: int) -> _Zpk:
    num, den = control.pade(delay, pade_order)
    num, den = np.asarray(num, float), np.asarray(den, float)
    return _zpk(
        _real_poly_roots(num, "pade numerator"),
        _real_poly_roots(den, "pade denominator"),
        num[0] / den[0],
    )


def _prepare(
    G: Any, method: Any, band: Any, order: Any, pade_order: Any, options: dict
) -> tuple[FOTF, str, tuple[float, float], int, int, dict]:
    G = _as_fotf(G)
    method = _check_method(method)
    if method == "carlson" and "omega_c" in options and options["omega_c"] is not None:
        wc = _check_positive(options["omega_c"], "omega_c")
        band = (wc, 4 * wc) if band is None else band
    band = _check_band(band)
    order = _default_order(method, order)
    pade_order = _check_int(get_default("approx.pade_order", pade_order), "pade_order", 0)
    options = _check_options(method, options)
    _check_degree(
        method,
        order,
        np.concatenate([G.num_orders, G.den_orders]),
        f"approximate({method})",
        "G",
    )
    return G, method, band, order, pade_order, options


def approximate(
    G: Any,
    method: str | None = None,
    band: tuple[float, float] | None = None,
    order: int | None = None,
    pade_order: int | None = None,
    **options: Any,
) -> control.TransferFunction:
    r"""Replace every fractional power of `G` by a rational approximation.

    Each distinct fractional power ``s^r`` of `G` is approximated once (see the
    method functions); the integer parts stay exact. With ``x = s / omega_c``
    (``omega_c = sqrt(omega_b omega_h)``) the numerator and the denominator are
    sums ``sum_k c_k x^{n_k} F_{r_k}(x)``; each is put over the product of the
    pole polynomials of its distinct powers, and only the two resulting sums are
    solved for roots. Poles of the powers are known in closed form and are never
    recomputed; a power present on both sides cancels exactly. A delay is replaced
    by a Pade approximation of order `pade_order` (python-control's
    TransferFunction cannot carry a delay).

    Conditioning: the root finder sees polynomials of degree up to the sum of the
    degrees of the distinct powers (``2N + 1`` each for Oustaloup) whose roots span
    the band, symmetric about 1 in the scaled variable. The result matches the
    composition of the power approximations to about ``1e-12`` relative up to
    degree 79 (seven distinct powers, six decades; tested to ``1e-9``); extremely
    wide bands or many more powers eventually lose digits. Approximating on a
    commensurate base would not help: the sums have the same degree.

    Parameters
    ----------
    G : FOTF or FOPID
        The system (anything with ``to_fotf()`` is converted first).
    method : {"oustaloup", "refined_oustaloup", "crone", "matsuda", "carlson"}, optional
        Default ``"approx.method"``.
    band : (float, float), optional
        Approximation band in rad/s; default ``"approx.band"``. For ``"carlson"``
        the centre frequency defaults to the band's geometric centre.
    order : int, optional
        Order parameter of the method (see each function); default from
        ``fotf.config``.
    pade_order : int, optional
        Order of the Pade approximation of the delay; default ``"approx.pade_order"``
        (5). ``0`` drops the delay.
    **options
        Method options: ``b``, ``d`` (refined Oustaloup), ``gain_at`` (CRONE),
        ``omega_c``, ``max_denominator`` (Carlson).

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import FOTF, approximate
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0])      # 1 / (s^1.5 + 1)
    >>> H = approximate(G, band=(1e-3, 1e3), order=5)
    >>> bool(abs(H(1j) / G(1j) - 1) < 1e-2)
    True
    """
    G, method, band, order, pade_order, options = _prepare(
        G, method, band, order, pade_order, options
    )
    H = _to_tf(_fotf_zpk(G, method, band, order, pade_order, options))
    H.fotf_info = ApproximationInfo(
        method, band, order, pade_order if G.delay > 0 else None, options
    )
    return H
