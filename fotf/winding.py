r"""Zeros of a fractional (delay) characteristic function by the argument principle.

The characteristic functions here are *quasi pseudo-polynomials*

.. math:: P(s) = \sum_k c_k\, s^{o_k} e^{-\tau_k s}, \qquad o_k \ge 0,\ \tau_k \ge 0,

evaluated on the principal sheet (``-pi < arg s <= pi``), with one delay-free term
``c_0 s^{o_0}`` of the highest order (retarded type). The number of zeros in the
sector ``|arg s| < theta`` (``theta = pi/2``: the open right half plane; ``theta =
pi``: the whole cut plane, for delay-free ``P``) is the winding number of ``P``
along the boundary of the sector cut off at a radius ``R`` beyond every zero:

* by the conjugate symmetry of ``P`` (real ``c_k``) the two rays contribute twice
  the phase increase ``Delta`` of ``P(r e^{j theta})`` for ``r`` from 0 to ``R``;
* on the arc, ``R`` is chosen so that ``|c_0| R^{o_0} >= 2 sum_{k>0} |c_k| R^{o_k}``
  (``|e^{-tau s}| <= 1`` for ``Re s >= 0``): the arc carries no zero and ``P =
  c_0 s^{o_0} (1 + eps)`` with ``|eps| <= 1/2``, so its phase change is exactly
  ``2 theta o_0 + 2 arg(1 + eps(R e^{j theta}))`` (the high-frequency asymptote in
  closed form);

hence ``N = (theta o_0 + arg(1 + eps) - Delta) / pi``. This is the frequency-domain
test of C. Hwang and Y.-C. Cheng, "A numerical algorithm for stability testing of
fractional delay systems", Automatica 42 (2006) 825-831, made error-bounded:
``Delta`` is the sum of the principal increments ``arg(P(b)/P(a))`` between grid
points, and each interval ``[a, b]`` is refined until the variation bound

.. math:: \sup_{r \in [a, b]} |P(r e^{j\theta}) - P(a e^{j\theta})| \le
          \sum_k |c_k| \Big[(b^{o_k} - a^{o_k}) + \tau_k \frac{b^{o_k+1} - a^{o_k+1}}{o_k + 1}\Big]

(the integral of ``|dP/dr|``) plus the rounding error of the computed ``P(a)`` is
below ``|P(a)|``: then ``P`` cannot reach 0 on the interval, and the principal
increment is the true one. The intermediate rounding errors cancel in the sum, so the
count is exact up to the rounding of the two end values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import get_default, register_default

__all__ = ["QuasiPolynomial", "SectorCount", "sector_zero_count"]

register_default("stability.winding_max_points", 400_000)

_EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class QuasiPolynomial:
    """``P(s) = sum_k c_k s^{o_k} exp(-tau_k s)``, highest order first.

    Build it with :meth:`from_terms` (which merges equal ``(o_k, tau_k)`` pairs,
    drops zero coefficients and sorts).

    Parameters
    ----------
    coef : ndarray
        Real coefficients ``c_k``.
    orders : ndarray
        Orders ``o_k >= 0``.
    delays : ndarray
        Delays ``tau_k >= 0``.

    Examples
    --------
    >>> from fotf.winding import QuasiPolynomial
    >>> P = QuasiPolynomial.from_terms([1.0, 2.0, 1.0], [1.5, 0.0, 0.0], [0.0, 1.0, 1.0])
    >>> P.coef.tolist(), P.orders.tolist(), P.delays.tolist()
    ([1.0, 3.0], [1.5, 0.0], [0.0, 1.0])
    """

    coef: NDArray[np.float64]
    orders: NDArray[np.float64]
    delays: NDArray[np.float64]

    @classmethod
    def from_terms(
        cls, coef: ArrayLike, orders: ArrayLike, delays: ArrayLike | None = None
    ) -> QuasiPolynomial:
        """The normalised quasi-polynomial of the given terms.

        Parameters
        ----------
        coef, orders : array_like
            Coefficients and orders (``>= 0``), same length.
        delays : array_like, optional
            Delays (``>= 0``; default all zero).

        Returns
        -------
        QuasiPolynomial
            Terms with equal order and delay merged, zeros dropped, sorted by
            decreasing order (then increasing delay).

        Examples
        --------
        >>> from fotf.winding import QuasiPolynomial
        >>> QuasiPolynomial.from_terms([1.0, -1.0, 2.0], [1.0, 1.0, 0.0]).orders.tolist()
        [0.0]
        """
        c = np.asarray(coef, dtype=float).ravel()
        o = np.asarray(orders, dtype=float).ravel()
        d = np.zeros(c.shape) if delays is None else np.asarray(delays, dtype=float).ravel()
        if not (c.shape == o.shape == d.shape):
            raise ValueError(
                f"coef, orders and delays must have the same length, got {c.size}, "
                f"{o.size} and {d.size}"
            )
        if not (np.all(np.isfinite(c)) and np.all(o >= 0) and np.all(d >= 0)):
            raise ValueError(
                "coef must be finite and orders and delays finite and >= 0, got "
                f"coef={c.tolist()}, orders={o.tolist()}, delays={d.tolist()}"
            )
        merged: dict[tuple[float, float], float] = {}
        for ck, ok, dk in zip(c, o, d, strict=True):
            key = (round(float(ok), 12), round(float(dk), 12))
            merged[key] = merged.get(key, 0.0) + float(ck)
        keys = sorted((k for k, v in merged.items() if v != 0.0), key=lambda k: (-k[0], k[1]))
        return cls(
            np.array([merged[k] for k in keys]),
            np.array([k[0] for k in keys]),
            np.array([k[1] for k in keys]),
        )

    def _on_ray(self, r: NDArray, theta: float) -> tuple[NDArray, NDArray, NDArray]:
        """``P(r e^{j theta})``, the magnitude sum ``sum |c_k| r^o_k`` and the error bound."""
        out = np.zeros(r.shape, dtype=complex)
        mag = np.zeros(r.shape)
        err = np.zeros(r.shape)
        pos = r > 0
        log_r = np.log(np.where(pos, r, 1.0))
        z = 1j if theta == math.pi / 2 else complex(math.cos(theta), math.sin(theta))
        for c, o, tau in zip(self.coef, self.orders, self.delays, strict=True):
            size = np.where(pos, np.exp(o * log_r), 1.0) if o else np.ones(r.shape)
            if o:
                size = np.where(pos, size, 0.0)
            phase = o * theta - (tau * r * z.imag if tau else 0.0)
            decay = np.exp(-tau * r * z.real) if tau else 1.0
            term = c * size * decay * np.exp(1j * phase)
            out += term
            mag += abs(c) * size
            # exp(o log r) and the phase o theta - tau r sin(theta): relative errors
            # of a few eps times the size of their arguments
            err += abs(c) * size * (4.0 + o * np.abs(log_r) + tau * r + o)
        return out, mag, 16 * _EPS * err + 16 * _EPS * mag

    def _variation(self, a: NDArray, b: NDArray) -> NDArray:
        """Bound on ``|P(r e^{j theta}) - P(a e^{j theta})|`` for ``r`` in ``[a, b]``."""
        out = np.zeros(a.shape)
        pos = a > 0
        ratio = np.log(np.where(pos, b / np.where(pos, a, 1.0), 1.0))
        for c, o, tau in zip(self.coef, self.orders, self.delays, strict=True):
            if o:
                # b^o - a^o without cancellation: a^o expm1(o log(b/a)); a = 0: b^o
                grow = np.where(pos, a**o * np.expm1(o * ratio), b**o)
                out += abs(c) * grow
            if tau:
                p = o + 1
                grow1 = np.where(pos, a**p * np.expm1(p * ratio), b**p)
                out += abs(c) * tau * grow1 / p
        return out * (1 + 1e-9)


@dataclass(frozen=True)
class SectorCount:
    """Zeros of a characteristic function in a sector, by the argument principle.

    Parameters
    ----------
    count : int or None
        Number of zeros with ``|arg s| < theta`` (with multiplicity), or ``None``
        when a zero lies on the boundary or the count could not be certified.
    boundary : float or None
        ``|s|`` of a zero found on (within the tolerance of) the ray ``arg s =
        theta``, or ``None``.
    radius : float
        The radius beyond which no zero lies.
    points : int
        Grid points used on the ray.
    reason : str
        Why the count is what it is (or why it is undecided).

    Examples
    --------
    >>> import math
    >>> from fotf.winding import QuasiPolynomial, sector_zero_count
    >>> res = sector_zero_count(QuasiPolynomial.from_terms([1.0, 0.0, 4.0], [2.0, 1.0, 0.0]),
    ...                         math.pi / 2, boundary_tol=1e-9)     # s^2 + 4: zeros +-2j
    >>> res.count, round(res.boundary, 6)
    (None, 2.0)
    """

    count: int | None
    boundary: float | None
    radius: float
    points: int
    reason: str


def _root_radius(terms: QuasiPolynomial) -> float:
    """Smallest ``R`` with ``|c_0| R^{o_0} >= 2 sum_{k>0} |c_k| R^{o_k}`` (bisection in log R)."""
    c0, o0 = abs(terms.coef[0]), terms.orders[0]
    rest_c, rest_o = np.abs(terms.coef[1:]), terms.orders[1:]
    if rest_c.size == 0:
        return 1.0

    def f(log_r: float) -> float:
        # log of lead/(2 rest) in a form that does not overflow
        logs = np.log(rest_c) + rest_o * log_r
        m = float(np.max(logs))
        return math.log(c0) + o0 * log_r - math.log(2.0) - m - math.log(np.sum(np.exp(logs - m)))

    lo, hi = -50.0, 50.0
    while f(hi) < 0:
        hi *= 2
        if hi > 700:  # exp(700) ~ 1e304: no double-precision radius encloses the zeros
            return math.inf
    if f(lo) >= 0:
        return math.exp(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) >= 0:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-12:
            break
    return math.exp(hi) * (1 + 1e-9)


def sector_zero_count(
    terms: QuasiPolynomial,
    theta: float,
    *,
    boundary_tol: float,
    max_points: int | None = None,
) -> SectorCount:
    """Certified number of zeros of ``P`` in ``|arg s| < theta`` (module docstring).

    C. Hwang and Y.-C. Cheng, "A numerical algorithm for stability testing of
    fractional delay systems", Automatica 42 (2006) 825-831: the winding of the
    exact value along the ray with the high-frequency asymptote in closed form;
    here each phase step is certified by a variation bound.

    The grid on the ray starts at 64 log-spaced points per decade up to the root
    radius and is refined (bisection of every interval whose variation bound is not
    below ``|P(a)|`` minus its rounding error) until every interval passes. A grid
    value with ``|P| <= boundary_tol * sum |c_k| r^{o_k}`` is a zero on the ray (to
    that tolerance); a grid that needs more than `max_points` points (default
    ``stability.winding_max_points``) or intervals narrower than rounding leaves the
    count undecided.

    Parameters
    ----------
    terms : QuasiPolynomial
        The characteristic function (empty terms are refused).
    theta : float
        Half-angle of the sector, in ``(0, pi]``; ``theta > pi/2`` needs
        delay-free terms.
    boundary_tol : float
        Relative size of ``|P|`` below which a grid value is a zero on the ray.
    max_points : int, optional
        Budget of grid points (default ``stability.winding_max_points``).

    Returns
    -------
    SectorCount
        The count (``None`` if undecided) and the reason.

    Examples
    --------
    >>> import math
    >>> from fotf.winding import QuasiPolynomial, sector_zero_count
    >>> P = QuasiPolynomial.from_terms([1.0, 2.0], [1.0, 0.0], [0.0, 1.0])  # s + 2 e^-s
    >>> sector_zero_count(P, math.pi / 2, boundary_tol=1e-12).count    # 2 > pi/2
    2
    """
    max_points = int(get_default("stability.winding_max_points", max_points))
    if terms.coef.size == 0:
        raise ValueError("terms must hold at least one non-zero term (P is identically 0)")
    if not 0 < theta <= math.pi:
        raise ValueError(f"theta must be in (0, pi], got {theta}")
    if terms.delays[0] != 0 or (terms.orders.size > 1 and terms.orders[1] >= terms.orders[0]):
        return SectorCount(
            None, None, math.nan, 0,
            "the highest-order term of the characteristic function is not unique and "
            "delay-free (a neutral-type or improper loop): its zeros are not confined to "
            "a bounded region and this test does not decide it",
        )
    if theta > math.pi / 2 and np.any(terms.delays):
        raise ValueError("internal: a delay term is only bounded in the right half plane")
    # the count does not change with a common factor: scale the largest |c_k| to one
    with np.errstate(under="ignore"):
        scaled = terms.coef / np.max(np.abs(terms.coef))
    if np.any(np.abs(scaled) < np.finfo(float).tiny):
        return SectorCount(
            None, None, math.nan, 0,
            "the coefficients of the characteristic function span more than the range "
            f"of doubles ({np.min(np.abs(terms.coef)):g} to {np.max(np.abs(terms.coef)):g})",
        )
    terms = QuasiPolynomial(scaled, terms.orders, terms.delays)
    radius = _root_radius(terms)
    if not math.isfinite(radius):
        return SectorCount(
            None, None, radius, 0,
            "the zeros of the characteristic function may lie beyond |s| = 1e304 (its "
            "coefficients span too many decades for a double-precision contour)",
        )
    p0, mag0, err0 = terms._on_ray(np.array([0.0]), theta)
    if abs(p0[0]) <= max(err0[0], boundary_tol * mag0[0]):
        return SectorCount(None, 0.0, radius, 1, "a zero at s = 0")
    decades = max(1.0, math.log10(radius) + 12)
    r = np.concatenate([[0.0], np.geomspace(radius * 1e-12, radius, int(64 * decades) + 1)])
    for _round in range(400):
        if r.size > max_points:
            return SectorCount(
                None, None, radius, r.size,
                f"certifying the winding needs more than stability.winding_max_points="
                f"{max_points} grid points (fotf.config); raise the limit",
            )
        val, mag, err = terms._on_ray(r, theta)
        near = np.abs(val) <= np.maximum(err, boundary_tol * mag)
        if np.any(near):
            k = int(np.argmin(np.abs(val) / np.where(mag > 0, mag, 1.0)))
            return SectorCount(
                None, float(r[k]), radius, r.size,
                f"a zero on the ray arg s = {theta:.6g} near |s| = {r[k]:.6g} "
                f"(|P| = {abs(val[k]):.3g}, at most boundary_tol={boundary_tol:g} of the "
                "size of its terms)",
            )
        bound = terms._variation(r[:-1], r[1:])
        bad = bound >= np.abs(val[:-1]) - err[:-1]
        if not np.any(bad):
            inc = np.angle(val[1:] / val[:-1])
            delta = float(np.sum(inc))
            lead = terms.coef[0] * np.exp(1j * terms.orders[0] * theta) * radius ** terms.orders[0]
            one_eps = val[-1] / lead
            n_float = (theta * terms.orders[0] + float(np.angle(one_eps)) - delta) / math.pi
            if not math.isfinite(n_float):
                return SectorCount(
                    None, None, radius, r.size, "the winding number is not finite (overflow)"
                )
            n = round(n_float)
            # the rounding errors of the two end values and of arg(1 + eps)
            slack = 4 * (err[0] / abs(val[0]) + err[-1] / abs(val[-1])) / math.pi + 1e-9
            if abs(n_float - n) > max(slack, 1e-6) or slack > 0.1:
                return SectorCount(
                    None, None, radius, r.size,
                    f"the winding number {n_float:.6g} is not an integer within its error "
                    f"bound {slack:.2g} (loss of precision)",
                )
            return SectorCount(
                int(n), None, radius, r.size,
                f"{n} zero(s) with |arg s| < {theta:.6g}: winding on {r.size} points, "
                f"every step certified, no zero beyond |s| = {radius:.6g}",
            )
        a, b = r[:-1][bad], r[1:][bad]
        if np.any((b - a) <= 8 * _EPS * b):
            k = int(np.flatnonzero((b - a) <= 8 * _EPS * b)[0])
            return SectorCount(
                None, None, radius, r.size,
                f"the phase step near |s| = {a[k]:.6g} cannot be certified at double "
                "precision (a zero within rounding of the ray?)",
            )
        mids = np.where(a == 0, b / 16, np.where(b > 1.5 * a, np.sqrt(a * b), 0.5 * (a + b)))
        r = np.sort(np.concatenate([r, mids]))
    return SectorCount(None, None, radius, r.size, "refinement did not finish in 400 rounds")
