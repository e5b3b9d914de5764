r"""Commensurate order, poles, zeros and Matignon's stability test.

A fractional transfer function whose orders are all integer multiples of one
*commensurate order* ``q`` becomes a rational function of ``w = s^q``: the
denominator ``D(s) = sum_k a_k s^{n_k q}`` is the ordinary polynomial
``P(w) = sum_k a_k w^{n_k}``. For ``0 < q <= 1`` the principal Riemann sheet of
``s`` (``-pi < arg s <= pi``) maps one to one onto the sector ``|arg w| <= q pi``
of the ``w`` plane, so

* the poles of ``G`` on the principal sheet are ``s = w^{1/q}`` for the roots
  ``w`` of ``P`` with ``|arg w| < q pi`` (roots outside that sector lie on other
  sheets and are not poles of the function evaluated with the principal branch);
* ``G`` is (BIBO) stable iff every root satisfies ``|arg w| > q pi / 2``
  (Matignon 1996), the image of the open left half plane.

Orders that are not exact multiples of a short rational (``sqrt(2)``) are
approximated by rationals within ``stability.commensurate_tol``; the result says
so in its ``reason``. Polynomials of degree above 64 in ``w`` (few terms, high
degree) are solved by Aberth's simultaneous iteration started from the Newton
polygon, with numpy's companion-matrix roots as the fallback if it does not
converge.
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._orders import _snap_orders
from .config import get_default, register_default
from .convert import as_fotf
from .core import FOTF

__all__ = ["StabilityResult", "commensurate_order", "poles", "stability", "zeros"]

register_default("stability.boundary_tol", 1e-9)


def _rational(x: float, tol: float) -> Fraction:
    """Simplest continued-fraction convergent within `tol` of `x`."""
    x_frac = Fraction(x)
    sign = -1 if x_frac < 0 else 1
    rem = abs(x_frac)
    # convergents h_k / k_k of the continued fraction of |x|
    h_prev, h = 0, 1
    k_prev, k = 1, 0
    while True:
        a = math.floor(rem)
        h_prev, h = h, a * h + h_prev
        k_prev, k = k, a * k + k_prev
        approx = Fraction(h, k)
        frac = rem - a
        if abs(approx - abs(x_frac)) <= tol or frac == 0:
            return sign * approx
        rem = 1 / frac


@dataclass(frozen=True)
class _Commensurate:
    q: float
    approximated: bool
    max_error: float


class _DegreeError(ValueError):
    """The commensurate order gives a polynomial above ``stability.max_degree``."""


def _commensurate(orders: NDArray, tol: float | None, max_degree: int | None) -> _Commensurate:
    tol = float(get_default("stability.commensurate_tol", tol))
    if not tol > 0 or not math.isfinite(tol):
        raise ValueError(f"tol must be a finite number > 0, got {tol}")
    max_degree = int(get_default("stability.max_degree", max_degree))
    nonzero = [float(o) for o in orders if o != 0.0]
    if not nonzero:
        return _Commensurate(1.0, False, 0.0)
    # ratios to the smallest order: a single order (or exact multiples) needs no
    # approximation at all; |o - r p/d| <= tol  <=>  |o/r - p/d| <= tol/r
    ref = min(abs(o) for o in nonzero)
    fracs = [_rational(o / ref, tol / ref) for o in nonzero]
    lcm_den = math.lcm(*(f.denominator for f in fracs))
    gcd_num = math.gcd(*(abs(f.numerator) for f in fracs))
    q = ref * gcd_num / lcm_den
    if q > 1.0:  # Matignon's theorem needs 0 < q <= 1: use the largest divisor <= 1
        q = q / math.ceil(q)
    q = float(_snap_orders(np.array([q]))[0])  # 2.1/3 is 0.7, not 0.7000000000000001
    degree = max(abs(o) for o in nonzero) / q
    if degree > max_degree + 0.5:
        raise _DegreeError(
            f"the commensurate order q={q:.6g} of the orders {nonzero} (tol={tol}) gives a "
            f"polynomial of degree {round(degree)} in w = s^q, more than "
            f"stability.max_degree={max_degree}; raise tol or max_degree"
        )
    errors = [abs(o - ref * float(f)) for o, f in zip(nonzero, fracs, strict=True)]
    approximated = any(
        err > 1e-12 * max(1.0, abs(o)) for o, err in zip(nonzero, errors, strict=True)
    )
    return _Commensurate(q, approximated, max(errors))


def commensurate_order(G: Any, tol: float | None = None) -> float:
    """Commensurate order: largest ``q <= 1`` dividing every order.

    The non-zero orders are divided by the smallest one, ``r``; each ratio is
    replaced by the first convergent of its continued fraction within ``tol / r``
    (the simplest rational approximation at that accuracy; A. Ya. Khinchin,
    *Continued Fractions*, 1964), so every order is matched within `tol`. Then
    ``q = r gcd(numerators) / lcm(denominators)``, divided by ``ceil(q)`` when it
    exceeds 1 (Matignon's theorem and the pole mapping need ``q <= 1``). A single
    order, or orders that are exact rational multiples of each other, need no
    approximation.

    Parameters
    ----------
    G : FOTF, control.TransferFunction or float
        The system.
    tol : float, optional
        Largest allowed distance between an order and its rational approximation
        (default ``stability.commensurate_tol``).

    Returns
    -------
    float
        The commensurate order (1 for a static gain).

    Raises
    ------
    ValueError
        If the degree ``max|order| / q`` exceeds ``stability.max_degree``.

    Examples
    --------
    >>> from fotf import fotf, commensurate_order
    >>> commensurate_order(fotf("1/(s + 3 + 0.1*s^-0.1 + s^0.8)"))
    0.1
    >>> commensurate_order(fotf("1/(s^2 + 1)"))
    1.0
    """
    G = as_fotf(G, "G")
    return _commensurate(G.orders(), tol, None).q


def _sparse_poly(
    coef: NDArray, orders: NDArray, shift: float, q: float
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Terms ``c_k w^{n_k}`` with ``n_k = (o_k + shift)/q`` (distinct, >= 0)."""
    powers = np.array([round((o + shift) / q) for o in orders], dtype=np.int64)
    if powers.min() < 0:
        raise ValueError(f"internal: negative power in w for orders {orders} (shift {shift})")
    uniq, inv = np.unique(powers, return_inverse=True)
    merged = np.zeros(uniq.size)
    np.add.at(merged, inv, coef)
    keep = merged != 0.0
    return merged[keep], uniq[keep]


#: above this degree the roots come from Aberth's iteration instead of np.roots
_DENSE_MAX_DEGREE = 64


class _RootRangeError(ValueError, ArithmeticError):
    """Roots of G that double precision cannot hold (a ValueError naming G)."""


#: the last polynomials solved and their roots: a loop's stability verdict and its
#: time response (the Laplace inversion's poles) solve the same denominator, and a
#: tuner asks for both at every point
_SOLVED: OrderedDict[tuple[bytes, bytes], NDArray[np.complex128]] = OrderedDict()
_SOLVED_SIZE = 32
_SOLVED_LOCK = threading.Lock()


def _roots(coef: NDArray, powers: NDArray, what: str) -> NDArray[np.complex128]:
    """All roots of ``sum c_k w^{n_k}`` (with multiplicity), robustly (remembered for
    the last :data:`_SOLVED_SIZE` polynomials; a copy is returned)."""
    coef = np.asarray(coef, dtype=np.float64)
    powers = np.asarray(powers, dtype=np.int64)
    key = (coef.tobytes(), powers.tobytes())
    with _SOLVED_LOCK:
        known = _SOLVED.get(key)
        if known is not None:
            _SOLVED.move_to_end(key)
            return known.copy()
    roots = _solve(coef, powers, what)
    with _SOLVED_LOCK:
        _SOLVED[key] = roots.copy()
        while len(_SOLVED) > _SOLVED_SIZE:
            _SOLVED.popitem(last=False)
    return roots


def _solve(coef: NDArray, powers: NDArray, what: str) -> NDArray[np.complex128]:
    with np.errstate(over="ignore", under="ignore"):
        scaled = coef / np.max(np.abs(coef))
    if np.any(np.abs(scaled[coef != 0]) < np.finfo(float).tiny):
        raise _RootRangeError(
            f"G: the coefficients of its {what} span more than the range of doubles "
            f"({np.abs(coef).min():g} to {np.abs(coef).max():g}); its roots are not "
            "representable"
        )
    low = int(powers.min())
    powers = powers - low
    origin = np.zeros(low, dtype=complex)
    deg = int(powers.max())
    if deg == 0:
        return origin
    if deg <= _DENSE_MAX_DEGREE:
        dense = np.zeros(deg + 1)
        dense[deg - powers] = coef
        roots = np.roots(dense).astype(complex)
    else:
        roots = _aberth(coef, powers)
        if roots is None:  # did not converge: the O(n^3) companion eigenvalues
            dense = np.zeros(deg + 1)
            dense[deg - powers] = coef
            roots = np.roots(dense).astype(complex)
    if not np.all(np.isfinite(roots)):
        raise _RootRangeError(f"G: root finding for the {what} failed (non-finite roots)")
    return np.concatenate([roots, origin])


def _newton_polygon_start(coef: NDArray, powers: NDArray) -> NDArray[np.complex128]:
    """Starting points on circles whose radii come from the Newton polygon."""
    logs = np.log(np.abs(coef))
    # upper convex hull of (n_k, log|c_k|), n increasing (monotone chain)
    hull: list[int] = []
    for k in range(powers.size):
        while len(hull) >= 2:
            i, j = hull[-2], hull[-1]
            cross = (powers[j] - powers[i]) * (logs[k] - logs[i]) - (logs[j] - logs[i]) * (
                powers[k] - powers[i]
            )
            if cross >= 0:
                hull.pop()
            else:
                break
        hull.append(k)
    starts = []
    for edge, (i, j) in enumerate(zip(hull[:-1], hull[1:], strict=True)):
        m = int(powers[j] - powers[i])
        radius = np.exp((logs[i] - logs[j]) / m)
        angles = 2 * np.pi * np.arange(m) / m + 0.7 + 0.37 * edge
        starts.append(radius * np.exp(1j * angles))
    return np.concatenate(starts)


def _aberth(
    coef: NDArray, powers: NDArray, max_iter: int = 400
) -> NDArray[np.complex128] | None:
    """Roots of a sparse polynomial by the Aberth-Ehrlich iteration.

    Starting points from the Newton polygon and the simultaneous Aberth update
    follow D. A. Bini, "Numerical computation of polynomial zeros by means of
    Aberth's method", Numerical Algorithms 13, 1996. The polynomial is evaluated
    term by term with its largest term factored out, so high degrees do not
    overflow. Returns ``None`` if the iteration does not converge.
    """
    order = np.argsort(powers)
    coef, powers = coef[order], powers[order].astype(float)
    log_c = np.log(coef.astype(complex))
    z = _newton_polygon_start(coef, powers.astype(np.int64))
    n = z.size
    active = np.ones(n, dtype=bool)
    eps = np.finfo(float).eps
    for _it in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            return z
        za = z[idx]
        with np.errstate(all="ignore"):
            t = log_c[None, :] + powers[None, :] * np.log(za)[:, None]
            e = np.exp(t - t.real.max(axis=1, keepdims=True))
            p = e.sum(axis=1)
            # backward-error stop: |P(z)| at the rounding level of its terms (z^n via
            # exp(n log z) carries a relative error of about n eps)
            noise = 4 * eps * (np.abs(e) * (1.0 + powers[None, :])).sum(axis=1)
            at_noise = np.abs(p) <= noise
            # the Aberth correction 1/(P'/P - sum 1/(z_i - z_j)), written with P'/P
            # (not its inverse) so that a point where P' vanishes relative to P
            # (far inside the roots' rings, where one term dominates) moves by
            # -1/sum(...), towards the other approximations, instead of by inf
            inv = (e * powers[None, :]).sum(axis=1) / (za * p)
            diff = za[:, None] - z[None, :]
            diff[np.arange(idx.size), idx] = np.inf
            s = (1.0 / diff).sum(axis=1)
            step = 1.0 / (inv - s)
            step[p == 0] = 0.0
        # two coinciding approximations: kick the point off by a small deterministic
        # rotation instead of producing NaN
        bad = ~np.isfinite(step) | ~np.isfinite(za - step) | (za - step == 0) & (step != 0)
        if np.any(bad):
            at_noise = at_noise & ~bad
            step[bad] = za[bad] * 1e-3 * np.exp(1j * (0.5 + idx[bad]))
        z[idx] = za - step
        done = at_noise | (np.abs(step) <= 16 * eps * np.abs(z[idx]))
        active[idx[done]] = False
    return None


def _w_roots(G: FOTF, which: str, tol: float | None) -> tuple[NDArray, _Commensurate]:
    info = _commensurate(G.orders(), tol, None)
    # multiply through by s^shift so that no order is negative (a pole at s = 0)
    shift = -min(0.0, float(G.num_orders.min())) if G.num.size else 0.0
    if which == "den":
        coef, powers = _sparse_poly(G.den, G.den_orders, shift, info.q)
    else:
        if G.is_zero():
            return np.zeros(0, dtype=complex), info
        coef, powers = _sparse_poly(G.num, G.num_orders, shift, info.q)
    return _roots(coef, powers, "denominator" if which == "den" else "numerator"), info


#: roots with ``| |arg w| - q pi | <=`` this lie on the branch cut (negative real s)
_CUT_TOL = 1e-9


def _map_to_s(roots_w: NDArray, q: float) -> NDArray[np.complex128]:
    """Roots ``w`` on the principal sheet (``-q pi < arg w <= q pi``) -> ``s = w^(1/q)``."""
    if q == 1.0:
        return np.sort_complex(roots_w)
    arg = np.angle(roots_w)
    inside = np.abs(arg) < q * np.pi - _CUT_TOL
    # arg w = +q pi is s on the negative real axis (arg s = pi, principal); the
    # conjugate root at -q pi would need arg s = -pi, which is not on the sheet
    on_cut = (np.abs(np.abs(arg) - q * np.pi) <= _CUT_TOL) & (roots_w.imag >= 0)
    with np.errstate(over="ignore"):
        mag_in = np.abs(roots_w[inside]) ** (1.0 / q)
        mag_cut = np.abs(roots_w[on_cut]) ** (1.0 / q)
    if not (np.all(np.isfinite(mag_in)) and np.all(np.isfinite(mag_cut))):
        raise _RootRangeError(
            f"G: a pole or zero lies beyond the floating-point range: |s| = |w|^(1/q) "
            f"with q={q:.6g} overflows"
        )
    s = mag_in * np.exp(1j * arg[inside] / q)
    return np.sort_complex(np.concatenate([s, -mag_cut + 0j]))


#: looser commensurate tolerances tried for Newton starting points, loosest first
_START_TOLS = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5)
#: largest polynomial degree used for starting points
_START_MAX_DEGREE = 400
#: a located root's last Newton correction is at most this times ``max(1, |s|)``
LOCATED_RTOL = 1e-10


def _pseudo_values(coef: NDArray, orders: NDArray, s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """``P(s)``, ``P'(s)`` (principal branch) and ``sum |c_k s^o_k|`` at points ``s != 0``."""
    log_s = np.log(s)
    val = np.zeros(s.shape, dtype=complex)
    der = np.zeros(s.shape, dtype=complex)
    mag = np.zeros(s.shape)
    for c, o in zip(coef, orders, strict=True):
        term = c * np.exp(o * log_s) if o else np.full(s.shape, c, dtype=complex)
        val += term
        mag += np.abs(term)
        if o:
            der += o * term / s
    return val, der, mag


def _newton(coef: NDArray, orders: NDArray, s: NDArray) -> tuple[NDArray, NDArray]:
    """Newton's iteration on the principal sheet; returns (roots, converged)."""
    s = s.astype(complex).copy()
    done = np.zeros(s.shape, dtype=bool)
    for _ in range(100):
        with np.errstate(all="ignore"):
            val, der, mag = _pseudo_values(coef, orders, s)
            step = val / der
            step = np.where(np.isfinite(step), step, 0.5 * s)
            big = np.abs(step) > 0.5 * np.abs(s)
            step = np.where(big, step * 0.5 * np.abs(s) / np.abs(step), step)
        small = np.abs(step) <= 1e-3 * LOCATED_RTOL * np.maximum(1.0, np.abs(s))
        at_noise = np.abs(val) <= 64 * np.finfo(float).eps * mag
        s = s - np.where(done, 0.0, step)
        done |= small | (at_noise & (np.abs(step) <= LOCATED_RTOL * np.maximum(1.0, np.abs(s))))
        s = np.where(s == 0, 1e-300, s)
        if np.all(done):
            break
    return s, done


def _located_roots(coef: NDArray, orders: NDArray, what: str) -> NDArray[np.complex128]:
    """All zeros of ``sum c_k s^o_k`` on the principal sheet, found and certified complete.

    If these orders alone have an exact commensurate order within
    ``stability.max_degree`` (only the other polynomial of ``G`` spoiled it) the
    roots are those of the polynomial in ``w = s^q`` as in :func:`poles`. Otherwise
    the number of zeros in the cut plane ``|arg s| < pi`` is counted by the argument
    principle (:func:`fotf.winding.sector_zero_count` with ``theta = pi``); starting
    points come from the roots of polynomials in ``w = s^q`` for orders rounded to
    multiples of a coarser commensurate order, polished by Newton's iteration on the
    exact pseudo-polynomial; the result is returned only when the distinct converged
    roots are as many as the count. A factor ``s^m`` (``m > 0``) gives one root at 0.
    """
    from .winding import QuasiPolynomial, sector_zero_count

    low = float(np.min(orders))
    orders = orders - low
    origin = np.zeros(1 if low > 0 else 0, dtype=complex)
    try:  # this polynomial alone may have a commensurate order (the other one not)
        own = _commensurate(orders, None, None)
    except _DegreeError:
        own = None
    if own is not None and not own.approximated:
        c, p = _sparse_poly(coef, orders, 0.0, own.q)
        return np.sort_complex(np.concatenate([_map_to_s(_roots(c, p, what), own.q), origin]))
    terms = QuasiPolynomial.from_terms(coef, orders)
    total = sector_zero_count(terms, math.pi, boundary_tol=1e-12)
    if total.count is None:
        raise ValueError(
            f"G: the zeros of its {what} (orders {orders.tolist()}, no commensurate order "
            f"within stability.max_degree) cannot be counted: {total.reason}"
        )
    if total.count == 0:
        return origin
    for tol in _START_TOLS:
        try:
            info = _commensurate(orders, tol, _START_MAX_DEGREE)
        except _DegreeError:
            continue
        c, p = _sparse_poly(coef, orders, 0.0, info.q)
        w = _roots(c, p, what)
        w = w[w != 0]
        arg = np.clip(np.angle(w) / info.q, -np.pi + 1e-9, np.pi - 1e-9)
        starts = np.abs(w) ** (1.0 / info.q) * np.exp(1j * arg)
        roots, ok = _newton(coef, orders, starts)
        roots = roots[ok & (np.abs(np.angle(roots)) < np.pi)]
        distinct: list[complex] = []
        for r in roots[np.argsort(-np.abs(roots.imag))]:
            if all(abs(r - d) > 1e-6 * max(1.0, abs(d)) for d in distinct):
                distinct.append(complex(r))
        if len(distinct) == total.count:
            found = np.array(distinct)
            # real coefficients: snap conjugate partners' tiny imaginary parts
            found = np.where(np.abs(found.imag) <= 1e-14 * np.abs(found), found.real, found)
            return np.sort_complex(np.concatenate([found, origin]))
    raise ValueError(
        f"G: its {what} has {total.count} zeros on the principal sheet (argument "
        f"principle) but Newton's iteration from {len(_START_TOLS)} sets of starting "
        "points did not locate all of them (multiple or clustered roots?); no poles are "
        "returned rather than an incomplete list"
    )


def _fallback_roots(G: FOTF, which: str) -> NDArray[np.complex128]:
    shift = -min(0.0, float(G.num_orders.min())) if G.num.size else 0.0
    if which == "den":
        return _located_roots(G.den, G.den_orders + shift, "denominator")
    if G.is_zero():
        return np.zeros(0, dtype=complex)
    return _located_roots(G.num, G.num_orders + shift, "numerator")


def poles(G: Any, tol: float | None = None) -> NDArray[np.complex128]:
    """Poles of ``G`` on the principal Riemann sheet.

    With the commensurate order ``q`` (see :func:`commensurate_order`) the
    denominator is a polynomial ``P(w)`` in ``w = s^q`` (after multiplying through
    by ``s^m`` if the normalised numerator has negative orders, which puts the
    poles at ``s = 0`` back in). A root ``w`` with ``|arg w| < q pi`` is the image
    of exactly one ``s = |w|^{1/q} e^{j arg(w)/q}`` on the principal sheet; roots
    with ``|arg w| >= q pi`` belong to other sheets and are not poles of ``G`` as
    evaluated on the principal branch (for ``q = 1`` every root is a pole).

    Without a commensurate order within ``stability.max_degree`` (orders such as
    ``sqrt(2)`` with ``tol`` small) the poles are located on the principal sheet
    directly: the argument principle counts the zeros of the exact denominator in
    the cut plane ``|arg s| < pi`` (:func:`fotf.winding.sector_zero_count`),
    Newton's iteration on the exact pseudo-polynomial, started from the roots for
    orders rounded to a coarser commensurate order, finds them, and the list is
    returned only if it holds as many distinct roots as counted (each with a last
    Newton correction below ``1e-10 max(1, |s|)``, so about 10 correct digits for a
    simple root); otherwise, or with a zero on the negative real axis, ``ValueError``.
    A pole at ``s = 0`` then appears once.

    Parameters
    ----------
    G : FOTF, control.TransferFunction or float
        The system.
    tol : float, optional
        Tolerance of the commensurate order (see :func:`commensurate_order`).

    Returns
    -------
    ndarray of complex
        Poles sorted by real part (then imaginary part).

    Examples
    --------
    >>> from fotf import fotf, poles
    >>> poles(fotf("1/(s^0.5 + 1)"))       # w = -1: |arg w| = pi > pi/2
    array([], dtype=complex128)
    >>> poles(fotf("1/(s^0.5 - 1)"))       # w = 1 -> s = 1
    array([1.+0.j])
    >>> poles(fotf("1/(s^1.4142135 + 2*s^0.5 + 1)")).round(6)    # no commensurate order
    array([-2.275532-0.118818j, -2.275532+0.118818j])
    """
    G = as_fotf(G, "G")
    try:
        roots_w, info = _w_roots(G, "den", tol)
    except _DegreeError:
        return _fallback_roots(G, "den")
    return _map_to_s(roots_w, info.q)


def zeros(G: Any, tol: float | None = None) -> NDArray[np.complex128]:
    """Zeros of ``G`` on the principal Riemann sheet.

    Same convention as :func:`poles`, for the numerator.

    Parameters
    ----------
    G : FOTF, control.TransferFunction or float
        The system.
    tol : float, optional
        Tolerance of the commensurate order (see :func:`commensurate_order`).

    Returns
    -------
    ndarray of complex
        Zeros sorted by real part (then imaginary part); empty for the zero system.

    Examples
    --------
    >>> from fotf import fotf, zeros
    >>> zeros(fotf("(s^0.5 - 2)/(s + 1)")).real.round(9).tolist()
    [4.0]
    """
    G = as_fotf(G, "G")
    try:
        roots_w, info = _w_roots(G, "num", tol)
    except _DegreeError:
        return _fallback_roots(G, "num")
    return _map_to_s(roots_w, info.q)


@dataclass(frozen=True)
class StabilityResult:
    """Outcome of :func:`stability` and the conditions deciding it.

    Created by :func:`stability` (and :meth:`fotf.FeedbackSystem.stability`);
    ``bool(result)`` is ``result.stable``, and raises ``ValueError`` (with the
    reason) when the verdict is undecided.

    Parameters
    ----------
    stable : bool or None
        ``True`` if ``G`` is BIBO (asymptotically) stable, ``False`` if not,
        ``None`` if the test could not decide within its budget (`reason` says why).
    q : float or None
        Commensurate order used (``None`` when the argument principle decided
        without one).
    roots_w : ndarray of complex
        Roots of the denominator polynomial in ``w = s^q`` (empty without ``q``).
    critical_arg : float or None
        ``q pi / 2``; a root is stable iff ``|arg w| > critical_arg`` (``None``
        without ``q``).
    min_margin : float or None
        ``min |arg w| - q pi / 2`` over the roots (``inf`` without roots, ``None``
        without ``q``); negative means unstable.
    reason : str
        Plain-language explanation.
    approximated : bool, optional
        Whether some order had to be approximated by a multiple of ``q`` (for the
        ``roots_w``; the verdict is then the argument principle's on the exact
        orders).
    method : {"matignon", "argument principle"}, optional
        Which test decided.
    rhp_zeros : int or None, optional
        Number of zeros of the characteristic function with ``Re s > 0`` on the
        principal sheet, when the argument principle counted them (``None``
        otherwise, or when a zero lies on the imaginary axis).

    Examples
    --------
    >>> from fotf import fotf
    >>> res = fotf("1/(s^0.8 + 2)").stability()
    >>> res.roots_w, round(res.min_margin, 6)       # w = -2, margin pi - 0.4 pi
    (array([-2.+0.j]), 1.884956)
    >>> res = fotf("1/(s^1.4142135 + 2*s^0.5 + 1)").stability()
    >>> res.stable, res.method, res.rhp_zeros
    (True, 'argument principle', 0)
    """

    stable: bool | None
    q: float | None
    roots_w: NDArray[np.complex128] = field(repr=False)
    critical_arg: float | None
    min_margin: float | None
    reason: str
    approximated: bool = False
    method: str = "matignon"
    rhp_zeros: int | None = None

    @property
    def decided(self) -> bool:
        """Whether the test reached a verdict (``stable`` is not ``None``)."""
        return self.stable is not None

    def __bool__(self) -> bool:
        if self.stable is None:
            raise ValueError(f"stability undecided: {self.reason}")
        return self.stable


def _winding_verdict(
    coef: NDArray, orders: NDArray, delays: NDArray | None, boundary_tol: float
) -> tuple[bool | None, int | None, str]:
    """Stability of ``sum c_k s^o_k e^{-tau_k s}`` (orders >= 0) by the argument principle.

    Returns ``(stable, rhp_zeros, reason)``: ``stable`` is ``None`` when the count
    cannot be certified; a zero on the imaginary axis (within `boundary_tol`)
    gives ``False`` with ``rhp_zeros=None``. See :mod:`fotf.winding`.
    """
    from .winding import QuasiPolynomial, sector_zero_count

    res = sector_zero_count(QuasiPolynomial.from_terms(coef, orders, delays), math.pi / 2,
                            boundary_tol=boundary_tol)
    if res.boundary is not None:
        where = "s = 0" if res.boundary == 0 else f"s = +-{res.boundary:.6g}j"
        return False, None, (
            f"not asymptotically stable: the characteristic function has a zero on the "
            f"imaginary axis near {where} ({res.reason})"
        )
    if res.count is None:
        return None, None, f"undecided: {res.reason}"
    if res.count:
        return False, res.count, f"unstable (argument principle): {res.reason}"
    return True, 0, f"stable (argument principle): {res.reason}"


def stability(
    G: Any, tol: float | None = None, boundary_tol: float | None = None
) -> StabilityResult:
    r"""Stability of a fractional system: Matignon's test, or the argument principle.

    ``G`` is BIBO stable iff it is proper and its denominator ``D(s)`` (times
    ``s^m`` if the normalised numerator has orders ``-m < 0``) has no zero in
    ``Re s >= 0`` on the principal sheet.

    When the orders are commensurate (exact multiples of ``q`` with a polynomial
    degree within ``stability.max_degree``) this is Matignon's test: every root
    ``w`` of ``D`` written as a polynomial in ``w = s^q`` satisfies ``|arg w| > q
    pi / 2`` (D. Matignon, "Stability results for fractional differential equations
    with applications to control processing", Computational Engineering in Systems
    Applications, IMACS/IEEE-SMC, 1996). A root ``w = 0`` (a pole at ``s = 0``) or
    a root within `boundary_tol` of the boundary ``|arg w| = q pi / 2`` means the
    system is not asymptotically stable.

    Otherwise (orders that are not multiples of a short rational within `tol`, or a
    degree above ``stability.max_degree``) the zeros of ``D`` in the closed right
    half plane are counted by the argument principle on the exact orders (the
    frequency-domain test of C. Hwang and Y.-C. Cheng, Automatica 42, 2006, with a
    certified phase grid; see :mod:`fotf.winding`): ``method="argument
    principle"``, ``rhp_zeros`` the count. If the count cannot be certified within
    ``stability.winding_max_points`` the verdict is undecided (``stable=None``). A
    zero with ``|D(j w)|`` at most `boundary_tol` times the size of its terms counts
    as one on the imaginary axis (not asymptotically stable).

    An improper system (``relative_order() < 0``) is not BIBO stable either.

    Parameters
    ----------
    G : FOTF, control.TransferFunction, float or FeedbackSystem
        The system (a :class:`fotf.FeedbackSystem` is decided by its own
        :meth:`~fotf.FeedbackSystem.stability`).
    tol : float, optional
        Tolerance of the commensurate order (see :func:`commensurate_order`);
        orders that need approximation within it are decided on their exact values
        by the argument principle, and the `reason` says so.
    boundary_tol : float, optional
        Roots with ``| |arg w| - q pi/2 | <= boundary_tol`` count as on the
        boundary (default ``stability.boundary_tol``); the same relative tolerance
        applies to ``|D(j w)|`` in the argument principle.

    Returns
    -------
    StabilityResult
        ``.stable`` (``None`` if undecided), ``.q``, ``.roots_w``,
        ``.critical_arg``, ``.min_margin``, ``.reason``, ``.approximated``,
        ``.method``, ``.rhp_zeros``.

    Examples
    --------
    >>> from fotf import fotf, stability
    >>> res = stability(fotf("1/(s + 3 + 0.1*s^-0.1 + s^0.8)"))
    >>> res.stable, res.q
    (True, 0.1)
    >>> stability(fotf("1/s^0.5")).reason
    'not asymptotically stable: pole at s=0'
    >>> stability(fotf("1/(s^1.4142135 - 2*s^0.5 + 1)")).rhp_zeros
    2
    """
    from .feedback_system import FeedbackSystem

    if isinstance(G, FeedbackSystem):
        return G.stability(boundary_tol)
    G = as_fotf(G, "G")
    boundary_tol = float(get_default("stability.boundary_tol", boundary_tol))
    if not boundary_tol >= 0:
        raise ValueError(f"boundary_tol must be >= 0, got {boundary_tol}")
    try:
        roots_w, info = _w_roots(G, "den", tol)
    except _DegreeError as exc:
        return _stability_by_winding(G, boundary_tol, f"; no commensurate order ({exc})")
    q = info.q
    crit = q * np.pi / 2
    margins = np.abs(np.angle(roots_w)) - crit
    min_margin = float(margins.min()) if margins.size else float("inf")
    at_origin = roots_w == 0
    if info.approximated and not np.any(at_origin) and G.relative_order() >= 0:
        note = (
            f"; orders approximated by multiples of q={q:.6g} within {info.max_error:.2g} "
            f"(tol={get_default('stability.commensurate_tol', tol)}) for roots_w only: the "
            "verdict is the argument principle's on the exact orders"
        )
        exact = _stability_by_winding(G, boundary_tol, note)
        return StabilityResult(
            stable=exact.stable, q=q, roots_w=roots_w, critical_arg=float(crit),
            min_margin=min_margin, reason=exact.reason, approximated=True,
            method=exact.method, rhp_zeros=exact.rhp_zeros,
        )
    improper = None
    if G.relative_order() < 0:
        improper = f"not BIBO stable: improper (relative order {G.relative_order():.6g} < 0)"
    stable, reason = _matignon_verdict(roots_w, q, boundary_tol, improper)
    return StabilityResult(
        stable=stable,
        q=q,
        roots_w=roots_w,
        critical_arg=float(crit),
        min_margin=min_margin,
        reason=reason,
        approximated=info.approximated,
    )


def _matignon_verdict(
    roots_w: NDArray, q: float, boundary_tol: float, improper: str | None = None
) -> tuple[bool, str]:
    """Matignon's verdict on the roots ``w`` (of ``D(w)``, or eigenvalues of ``A``).

    Stable iff no root is 0, none lies within `boundary_tol` of ``|arg w| = q pi/2``
    and all have ``|arg w| > q pi / 2`` (valid for ``0 < q < 2``); `improper`, if
    given, is the reason a proper-ness check failed (checked after the origin).
    """
    crit = q * np.pi / 2
    margins = np.abs(np.angle(roots_w)) - crit
    min_margin = float(margins.min()) if margins.size else float("inf")
    if np.any(roots_w == 0):
        return False, "not asymptotically stable: pole at s=0"
    if improper is not None:
        return False, improper
    if margins.size and np.any(margins < -boundary_tol):
        k = int(np.argmin(margins))
        return False, (
            f"unstable: root w={roots_w[k]:.6g} has |arg w|={abs(np.angle(roots_w[k])):.6g} "
            f"< q*pi/2={crit:.6g}"
        )
    if margins.size and np.any(np.abs(margins) <= boundary_tol):
        k = int(np.argmin(np.abs(margins)))
        return False, (
            f"not asymptotically stable: root w={roots_w[k]:.6g} on the boundary "
            f"|arg w| = q*pi/2={crit:.6g} (within {boundary_tol:g})"
        )
    return True, (
        f"stable: all {roots_w.size} roots of the denominator in w=s^{q:.6g} have "
        f"|arg w| > q*pi/2={crit:.6g} (min margin {min_margin:.3g} rad)"
    )


def _stability_by_winding(G: FOTF, boundary_tol: float, note: str) -> StabilityResult:
    """The argument-principle verdict on the exact denominator of `G`."""
    empty = np.zeros(0, dtype=complex)
    shift = -min(0.0, float(G.num_orders.min())) if G.num.size else 0.0
    if shift > 0:
        stable: bool | None = False
        count = None
        reason = "not asymptotically stable: pole at s=0"
    elif G.relative_order() < 0:
        stable, count = False, None
        reason = f"not BIBO stable: improper (relative order {G.relative_order():.6g} < 0)"
    else:
        stable, count, reason = _winding_verdict(G.den, G.den_orders, None, boundary_tol)
    return StabilityResult(
        stable=stable, q=None, roots_w=empty, critical_arg=None, min_margin=None,
        reason=reason + note, method="argument principle", rhp_zeros=count,
    )
