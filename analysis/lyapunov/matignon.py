r"""Matignon's theorem decided exactly: rational polynomial, rigorous root discs.

For a commensurate-order system with ``w = s^q`` the characteristic
pseudo-polynomial is an ordinary polynomial ``P(w)``; the system is stable iff
every root satisfies ``|arg w| > phi``, ``phi = q pi / 2`` (D. Matignon,
"Stability results for fractional differential equations with applications to
control processing", IMACS-SMC 1996). :func:`fotf.stability` compares floating-
point angles; here the verdict is a proof:

1. ``P`` is built from the orders and coefficients read as the decimals they
   print as (:func:`analysis.lyapunov.exact.decimal_rational`; ``0.1 -> 1/10``),
   so it is the polynomial the user wrote, with rational coefficients. A root
   ``w = 0`` is detected exactly (vanishing constant coefficient).
2. Approximate roots ``z_i`` (mpmath, 50 digits, then up to the default
   ``lyapunov.max_digits`` = 400 while a root stays undecided) become rational
   points and the exact Weierstrass corrections
   ``W_i = P(z_i) / (a_n prod_{j != i} (z_i - z_j))`` give discs
   ``|w - z_i| <= n |W_i|``. By the inclusion theorem of Braess and Hadeler
   ("Simultaneous inclusion of the zeros of a polynomial", Numer. Math. 21,
   1973) the union of the discs contains all roots and, when the discs are
   pairwise disjoint, each holds exactly one. Disjointness is checked exactly
   with the sufficient test ``|z_i - z_j|^2 > 2 (r_i^2 + r_j^2)``.
3. For a root ``w = |w| e^{j alpha}``, ``0 <= alpha <= pi``:
   ``alpha > phi  <=>  g(w) = |Im w| cos(phi) - Re(w) sin(phi) > 0`` (this is
   ``|w| sin(alpha - phi)``, and ``alpha - phi`` lies in ``(-pi, pi)``). ``g`` is
   1-Lipschitz, so over a disc of radius ``r`` it keeps the sign of ``g(z_i)``
   when ``|g(z_i)| > r``. ``cos(phi)`` and ``sin(phi)`` enter as rigorous rational
   intervals (:func:`analysis.lyapunov.exact.cos_sin_interval`): this is the
   rigorous bound for ``tan(q pi / 2) = sin/cos``, without dividing.

A root exactly on the boundary ray cannot be separated from it at any
precision. It is then proved to lie on the ray: with ``q pi/2 = m pi/N``,
``w^N`` is a real root of sign ``(-1)^m`` of the exact polynomial
``det(u I - C^N)`` (``C`` the companion matrix), shown by an inclusion disc
centred on the real axis (see :func:`_on_boundary`), or, for ``q = 1``, by the
gcd of the real and imaginary parts of ``P(jy)``. If neither proof succeeds the
verdict is ``None`` ("undecided") with the root named, never a guess.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import sympy as sp

from fotf.config import get_default, register_default

from .budget import Deadline, check_coefficients, check_degree
from .exact import cos_sin_interval, decimal_rational

__all__ = ["MatignonProof", "RootDisc", "exact_matignon", "pseudo_polynomial_exact"]

#: largest working precision (decimal digits) of the root discs; 50 and 150 come first
register_default("lyapunov.max_digits", 400)


def _precisions() -> tuple[int, ...]:
    top = int(get_default("lyapunov.max_digits", None))
    if top < 20:
        raise ValueError(f"lyapunov.max_digits must be >= 20, got {top}")
    return tuple(d for d in (50, 150) if d < top) + (top,)


@dataclass(frozen=True)
class RootDisc:
    """One root of ``P(w)`` enclosed in a disc with rational centre.

    Parameters
    ----------
    center : complex
        Centre of the disc (the rational centre rounded to complex).
    radius : float
        Upper bound of the radius (the exact bound is rational).
    arg : float
        ``|arg w|`` at the centre, radians.
    margin : float
        ``|arg w| - q pi / 2`` at the centre, radians (accurate to about the
        radius divided by ``|w|``).
    stable : bool or None
        ``True`` if the whole disc lies in ``|arg w| > q pi/2``, ``False`` if it
        lies in ``|arg w| < q pi/2``, ``None`` if it meets the boundary.

    Examples
    --------
    >>> from analysis.lyapunov import exact_matignon
    >>> exact_matignon("1/(s^0.5 + 1)").roots[0].stable
    True
    """

    center: complex
    radius: float
    arg: float
    margin: float
    stable: bool | None


@dataclass(frozen=True)
class MatignonProof:
    """Outcome of :func:`exact_matignon`.

    Parameters
    ----------
    stable : bool or None
        ``True``: proved stable; ``False``: proved not asymptotically stable;
        ``None``: a root could not be separated from the boundary.
    q : fractions.Fraction
        Commensurate order used (``w = s^q``).
    coefficients : tuple of Fraction
        ``P(w) = sum_k coefficients[k] w^k`` (ascending powers), exact.
    roots : tuple of RootDisc
        One disc per root (none for the roots at ``w = 0``).
    zero_roots : int
        Multiplicity of the root ``w = 0`` (a pole at ``s = 0``).
    critical_angle : float
        ``q pi / 2``.
    cos_interval, sin_interval : tuple of Fraction
        Rigorous enclosures of ``cos(q pi/2)`` and ``sin(q pi/2)``.
    min_margin : float
        Smallest ``|arg w| - q pi/2`` over the roots (``inf`` without roots).
    digits : int
        Working precision (decimal digits) at which the discs decided.
    reason : str
        Plain-language explanation.

    Examples
    --------
    >>> from analysis.lyapunov import exact_matignon
    >>> p = exact_matignon("1/(s^1.5 + 1)")
    >>> p.stable, p.q, round(p.min_margin, 6)
    (True, Fraction(3, 4), 0.392699)
    """

    stable: bool | None
    q: Fraction
    coefficients: tuple[Fraction, ...] = field(repr=False)
    roots: tuple[RootDisc, ...] = field(repr=False)
    zero_roots: int
    critical_angle: float
    cos_interval: tuple[Fraction, Fraction] = field(repr=False)
    sin_interval: tuple[Fraction, Fraction] = field(repr=False)
    min_margin: float
    digits: int
    reason: str

    def polynomial(self, w: Any = None) -> sp.Expr:
        """``P(w)`` as a sympy expression.

        Parameters
        ----------
        w : sympy.Symbol, optional
            Variable (default ``Symbol('w')``).

        Returns
        -------
        sympy.Expr
            The polynomial with exact rational coefficients.

        Examples
        --------
        >>> from analysis.lyapunov import exact_matignon
        >>> exact_matignon("1/(s^0.2 + 0.5)").polynomial()
        w + 1/2
        """
        w = sp.Symbol("w") if w is None else w
        return sum(
            (sp.Rational(c.numerator, c.denominator) * w**k
             for k, c in enumerate(self.coefficients) if c),
            sp.Integer(0),
        )

    def __bool__(self) -> bool:
        return self.stable is True

    def __str__(self) -> str:
        verdict = {True: "stable (proved)", False: "not stable (proved)", None: "undecided"}
        head = verdict[self.stable]
        # the reasons of the proofs open with their own verdict; do not say it twice
        proved = self.reason.startswith(("stable", "unstable", "not "))
        body = self.reason if proved else f"{head} - {self.reason}"
        return f"exact Matignon, q = {self.q}: {body}"


def _short_rational(x: float, tol: float) -> Fraction:
    """The best rational with the smallest power-of-two bound on its denominator that is
    within `tol` of `x` (``Fraction.limit_denominator``, denominators up to 2**40)."""
    exact = Fraction(x)
    for bits in range(41):
        candidate = exact.limit_denominator(2**bits)
        if abs(candidate - exact) <= tol:
            return candidate
    raise ValueError(f"no rational with a denominator <= 2**40 is within {tol:g} of {x!r}")


def _rational_orders(orders: Sequence[float], q_float: float) -> tuple[Fraction, list[int]]:
    """Exact exponents of `orders` (read as decimals) for fotf's commensurate order."""
    q = _short_rational(q_float, 1e-12)  # 0.8333333333333334 -> 5/6
    exps = [decimal_rational(o) / q for o in orders]
    bad = [float(o) for o, e in zip(orders, exps, strict=True) if e.denominator != 1]
    if bad:
        raise ValueError(
            f"orders {bad} are not exact multiples of the commensurate order q = {q_float:g} "
            "(fotf.commensurate_order approximated them): the exact route needs rational "
            "orders; for such orders use fotf.stability (floating-point Matignon with the "
            "orders approximated by a short rational multiple)"
        )
    return q, [int(e) for e in exps]


#: why the pseudo-state, Matignon and LMI routes refuse a loop with a delay
DELAY_REFUSAL = (
    "the Lyapunov / Matignon / LMI route needs a commensurate pseudo-polynomial, and a "
    "closed loop with a delay has the quasi-polynomial d(s) + n(s) exp(-tau s) "
    "(infinitely many poles, no finite pseudo-state D^q x = A x); decide its stability "
    "with T.stability() (the argument principle on the exact loop)"
)


def refuse_delay_loop(x: Any, name: str) -> None:
    """``ValueError`` (:data:`DELAY_REFUSAL`) if `x` is a closed loop with a delay."""
    import fotf

    if isinstance(x, fotf.FeedbackSystem):
        raise ValueError(f"{name}: {DELAY_REFUSAL}")


def pseudo_polynomial_exact(G: Any) -> tuple[Fraction, tuple[Fraction, ...]]:
    """The characteristic polynomial of `G` in ``w = s^q``, with exact coefficients.

    The denominator (and, when the numerator has negative orders, the shift that
    clears them, which puts the resulting pole at ``s = 0`` into the polynomial,
    as :func:`fotf.stability` does) is read with orders and coefficients as the
    decimals they print as.

    Parameters
    ----------
    G : FOTF, str, control.TransferFunction or float
        The system (a string is parsed by :func:`fotf.fotf`).

    Returns
    -------
    q : fractions.Fraction
        Commensurate order, ``0 < q <= 1``.
    coefficients : tuple of Fraction
        Ascending coefficients of ``P(w)``.

    Raises
    ------
    ValueError
        If the orders are not exact multiples of
        :func:`fotf.commensurate_order` (the message names :func:`fotf.stability`
        as the route that applies), or give a degree above
        ``stability.max_degree``.

    Examples
    --------
    >>> from analysis.lyapunov import pseudo_polynomial_exact
    >>> q, c = pseudo_polynomial_exact("1/(s^1.1 + s^0.9 + 3*s^0.1 + 0.1)")
    >>> q, [str(x) for x in c if x]
    (Fraction(1, 10), ['1/10', '3', '1', '1'])
    """
    import fotf

    refuse_delay_loop(G, "G")
    G = fotf.fotf(G)
    orders = list(G.den_orders) + list(G.num_orders)
    shift = max(0.0, -min(orders)) if orders else 0.0
    den_orders = [float(o) + shift for o in G.den_orders]
    q_float = fotf.commensurate_order(G)  # fotf's rule; the exponents must be exact
    q, exps = _rational_orders(den_orders + [float(o) + shift for o in G.num_orders], q_float)
    exps = exps[: len(den_orders)]
    coef = [Fraction(0)] * (max(exps) + 1 if exps else 1)
    for k, a in zip(exps, G.den, strict=True):
        coef[k] += decimal_rational(a)
    while len(coef) > 1 and coef[-1] == 0:
        coef.pop()
    return q, tuple(coef)


def _mp_to_fraction(x: Any) -> Fraction:
    sign, man, exp, _ = mpmath.mpf(x)._mpf_
    value = Fraction(int(man)) * Fraction(2) ** int(exp)
    return -value if sign else value


def _horner(coef_desc: Sequence[Fraction], re: Fraction, im: Fraction) -> tuple[Fraction, ...]:
    pr, pi = Fraction(0), Fraction(0)
    for c in coef_desc:
        pr, pi = pr * re - pi * im + c, pr * im + pi * re
    return pr, pi


def _polished_roots(mp_coef: list, coef_desc: Sequence[Fraction], digits: int) -> list | None:
    """The companion-matrix roots in doubles, polished by Newton's iteration at
    `digits` digits; ``None`` unless every root converged and they stay distinct
    (then :func:`mpmath.polyroots` starts from scratch)."""
    with np.errstate(all="ignore"):
        start = np.roots([float(c) for c in coef_desc])
    if start.size != len(coef_desc) - 1 or not np.all(np.isfinite(start)):
        return None
    tol = mpmath.mpf(10) ** (5 - digits)
    roots = []
    for r in start:
        z = mpmath.mpc(float(r.real), float(r.imag))
        for _ in range(10 + digits // 10):  # quadratic: 16 -> 32 -> 64 -> ... digits
            p, dp = mpmath.polyval(mp_coef, z, derivative=True)
            if dp == 0:
                return None
            step = p / dp
            z -= step
            if abs(step) <= tol * max(1, abs(z)):
                break
        else:
            return None
        roots.append(z)
    for i, a in enumerate(roots):  # two starts drawn to one root: not all roots found
        if any(abs(a - b) <= 1e-8 * max(1, abs(a)) for b in roots[i + 1:]):
            return None
    return roots


def _approx_roots(coef_desc: Sequence[Fraction], digits: int) -> list[tuple[Fraction, Fraction]]:
    """Approximate roots at `digits` digits (the discs around them are then proved).

    Newton's iteration from the double-precision roots converges in a few steps for
    simple roots (the polynomial is square-free here); where it does not, or two
    roots coincide, ``mpmath.polyroots`` (Durand-Kerner) from scratch, about a
    second at degree 50.
    """
    with mpmath.workdps(digits):
        mp_coef = [mpmath.mpf(c.numerator) / c.denominator for c in coef_desc]
        roots = _polished_roots(mp_coef, coef_desc, digits)
        if roots is None:
            try:
                roots = mpmath.polyroots(mp_coef, maxsteps=50 + 4 * digits,
                                         extraprec=2 * digits)
            except mpmath.libmp.NoConvergence:
                roots = [complex(r) for r in np.roots([float(c) for c in coef_desc])]
        roots = roots if isinstance(roots, list) else [roots]
        return [(_mp_to_fraction(mpmath.re(r)), _mp_to_fraction(mpmath.im(r))) for r in roots]


def _discs(coef_desc: Sequence[Fraction], z: list[tuple[Fraction, Fraction]]) -> list | None:
    """Squared Braess-Hadeler radii, or None if the discs are not proved disjoint."""
    n = len(z)
    lead = coef_desc[0]
    r2 = []
    for i, (xr, xi) in enumerate(z):
        pr, pi = _horner(coef_desc, xr, xi)
        qr, qi = lead, Fraction(0)
        for j, (yr, yi) in enumerate(z):
            if j != i:
                dr, di = xr - yr, xi - yi
                qr, qi = qr * dr - qi * di, qr * di + qi * dr
        den = qr * qr + qi * qi
        if den == 0:
            return None
        r2.append(n * n * (pr * pr + pi * pi) / den)
    for i in range(n):
        for j in range(i + 1, n):
            d2 = (z[i][0] - z[j][0]) ** 2 + (z[i][1] - z[j][1]) ** 2
            if not d2 > 2 * (r2[i] + r2[j]):
                return None
    return r2


def _side(re: Fraction, im: Fraction, r2: Fraction, cos_i, sin_i) -> bool | None:
    """Sign of g = |Im| cos(phi) - Re sin(phi) over the disc: True > 0, False < 0."""
    aim = abs(im)
    s_for_lo, s_for_hi = (sin_i[1], sin_i[0]) if re >= 0 else (sin_i[0], sin_i[1])
    g_lo = aim * cos_i[0] - re * s_for_lo
    g_hi = aim * cos_i[1] - re * s_for_hi
    if g_lo > 0 and g_lo * g_lo > r2:
        return True
    if g_hi < 0 and g_hi * g_hi > r2:
        return False
    return None


def _squarefree(coef: list[Fraction]) -> list[Fraction]:
    """Ascending coefficients of the square-free part (same roots, all simple)."""
    w = sp.Symbol("w")
    poly = sp.Poly([sp.Rational(c.numerator, c.denominator) for c in coef[::-1]], w, domain="QQ")
    part = poly.sqf_part().monic()
    return [Fraction(int(c.p), int(c.q)) for c in part.all_coeffs()[::-1]]


def _imaginary_axis_root(coef: list[Fraction]) -> bool:
    """Whether sum c_k w^k has a root w = j y, y real (exact: gcd of real and imaginary parts)."""
    y = sp.Symbol("y", real=True)
    value = sp.expand(sum(sp.Rational(c.numerator, c.denominator) * (sp.I * y) ** k
                          for k, c in enumerate(coef)))
    re, im = sp.Poly(sp.re(value), y), sp.Poly(sp.im(value), y)
    g = sp.gcd(re, im)
    return g.degree() > 0 and g.count_roots() > 0


def _sqrt_upper(x: Fraction) -> Fraction:
    """A rational upper bound of sqrt(x), x >= 0."""
    r = Fraction(math.sqrt(float(x)) * (1 + 1e-12) + 1e-300)
    while r * r < x:
        r *= 2
    return r


def _power(z: tuple[Fraction, Fraction], k: int) -> tuple[Fraction, Fraction]:
    re, im = Fraction(1), Fraction(0)
    for _ in range(k):
        re, im = re * z[0] - im * z[1], re * z[1] + im * z[0]
    return re, im


#: largest N * degree for which the boundary proof forms det(uI - C^N) exactly
_BOUNDARY_WORK = 400


def _on_boundary(core: list[Fraction], q: Fraction, unsure: list) -> bool:
    """Prove that an undecided root lies exactly on the ray arg w = +-q pi/2.

    With ``q pi/2 = m pi / N`` (``N = 2 denominator(q)``), a root on the boundary has
    ``w^N`` real of sign ``(-1)^m``. ``Q(u) = det(u I - C^N)`` (``C`` the companion
    matrix) has the roots ``w_k^N``. The image of the root's disc under ``w -> w^N``
    must meet exactly one inclusion disc of ``Q``, centred on the real axis on the
    side ``(-1)^m``: a disc symmetric under conjugation that holds exactly one root
    of a real polynomial holds a real root. The root's disc is narrower than the
    angle ``pi/N`` between the boundary ray and the next ray with real ``w^N`` of
    that sign, so the root is on the boundary ray.
    """
    if not unsure or len(core) < 2:
        return False
    m, n = q.numerator, q.denominator
    N = 2 * n
    deg = len(core) - 1
    if N * deg > _BOUNDARY_WORK:
        return False  # det(uI - C^N) would have huge coefficients: leave it undecided
    C = [[Fraction(0)] * deg for _ in range(deg)]
    for j in range(deg):
        C[0][j] = -core[deg - 1 - j] / core[deg]
    for i in range(1, deg):
        C[i][i - 1] = Fraction(1)
    M = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in r] for r in C]) ** N
    Q = _squarefree([Fraction(int(c.p), int(c.q)) for c in M.charpoly().all_coeffs()[::-1]])
    desc = Q[::-1]
    if len(desc) < 2:
        return False
    zq = _approx_roots(desc, 80)
    tiny = Fraction(1, 10**40)
    zq = [(x, Fraction(0) if abs(y) < tiny * (1 + abs(x)) else y) for x, y in zq]
    rq = _discs(desc, zq)
    if rq is None:
        return False
    sign = -1 if m % 2 else 1
    for (zk, r2k) in unsure:
        a2 = zk[0] ** 2 + zk[1] ** 2
        if not r2k * N * N < 4 * a2:  # angular radius of the disc below pi/N
            continue
        a, r = _sqrt_upper(a2), _sqrt_upper(r2k)
        cr, ci = _power(zk, N)
        R = (a + r) ** N - a**N  # |w^N - z^N| <= (|z| + |w - z|)^N - |z|^N
        hits = []
        for j, ((x, y), rr) in enumerate(zip(zq, rq, strict=True)):
            d2 = (cr - x) ** 2 + (ci - y) ** 2
            reach = R + _sqrt_upper(rr)
            if d2 <= reach * reach:
                hits.append(j)
        if len(hits) != 1:
            continue
        (x, y), rr = zq[hits[0]], rq[hits[0]]
        if y == 0 and sign * x > 0 and x * x > rr:
            return True
    return False


def _prove(coefficients: Sequence[Fraction], q: Fraction) -> MatignonProof:
    """Exact Matignon test of ``sum c_k w^k`` for the order ``0 < q < 2``."""
    coef = [Fraction(c) for c in coefficients]
    while len(coef) > 1 and coef[-1] == 0:
        coef.pop()
    if all(c == 0 for c in coef):
        raise ValueError("the characteristic polynomial is identically zero")
    check_degree(len(coef) - 1)
    deadline = Deadline("lyapunov.time_budget")
    zero = 0
    while coef[zero] == 0:
        zero += 1
    core = _squarefree(coef[zero:])
    phi = float(q) * math.pi / 2
    cos_i, sin_i = cos_sin_interval(q / 2)
    desc = core[::-1]
    discs: list[RootDisc] = []
    digits = 0
    sides: list[bool | None] = []
    if len(core) > 1:
        ladder = _precisions()
        for digits in ladder:
            z = _approx_roots(desc, digits)
            r2 = _discs(desc, z)
            if r2 is None:
                continue
            sides = [_side(x, y, rr, cos_i, sin_i) for (x, y), rr in zip(z, r2, strict=True)]
            if all(s is not None for s in sides) or digits == ladder[-1]:
                break
            if deadline.expired():
                return MatignonProof(
                    None, q, tuple(coef), (), zero, phi, cos_i, sin_i, float("nan"), digits,
                    f"undecided: {deadline.reason()} at {digits} digits with a root still "
                    "not separated from the boundary")
        else:
            return MatignonProof(
                None, q, tuple(coef), (), zero, phi, cos_i, sin_i, float("nan"), digits,
                "undecided: the root inclusion discs could not be separated at "
                f"{ladder[-1]} digits (multiple or clustered roots)",
            )
        exact_unsure = [(zk, rk) for zk, rk, sk in zip(z, r2, sides, strict=True) if sk is None]
        for (x, y), rr, s in zip(z, r2, sides, strict=True):
            c = complex(float(x), float(y))
            a = abs(math.atan2(c.imag, c.real))
            discs.append(RootDisc(c, math.sqrt(float(rr)), a, a - phi, s))
        discs.sort(key=lambda d: (d.margin, d.center.imag))
    margins = [d.margin for d in discs]
    min_margin = min(margins) if margins else math.inf
    n_roots = len(discs)
    if zero:
        return MatignonProof(
            False, q, tuple(coef), tuple(discs), zero, phi, cos_i, sin_i, min_margin, digits,
            f"not asymptotically stable: w = 0 is a root of multiplicity {zero} (pole at s = 0)",
        )
    bad = [d for d in discs if d.stable is False]
    unsure = [d for d in discs if d.stable is None]
    crit = f"q*pi/2 = {phi:.6g}"
    if bad:
        d = bad[0]
        return MatignonProof(
            False, q, tuple(coef), tuple(discs), 0, phi, cos_i, sin_i, min_margin, digits,
            f"unstable (proved): the root w = {d.center:.6g} (disc radius {d.radius:.1e}) has "
            f"|arg w| = {d.arg:.6g} < {crit}",
        )
    if unsure and deadline.expired():
        return MatignonProof(
            None, q, tuple(coef), tuple(discs), 0, phi, cos_i, sin_i, min_margin, digits,
            f"undecided: {deadline.reason()} before the boundary test of w = "
            f"{unsure[0].center:.6g}")
    if unsure and (q == 1 and _imaginary_axis_root(core) or _on_boundary(core, q, exact_unsure)):
        d = unsure[0]
        return MatignonProof(
            False, q, tuple(coef), tuple(discs), 0, phi, cos_i, sin_i, min_margin, digits,
            f"not asymptotically stable (proved): the root w = {d.center:.6g} lies exactly on "
            f"the boundary |arg w| = {crit}",
        )
    if unsure:
        d = unsure[0]
        return MatignonProof(
            None, q, tuple(coef), tuple(discs), 0, phi, cos_i, sin_i, min_margin, digits,
            f"undecided: the root w = {d.center:.6g} cannot be separated from the boundary "
            f"|arg w| = {crit} at {digits} digits (it is on or within {d.radius:.1e} of it); "
            "a root on the boundary means not asymptotically stable",
        )
    return MatignonProof(
        True, q, tuple(coef), tuple(discs), 0, phi, cos_i, sin_i, min_margin, digits,
        f"stable (proved): all {n_roots} distinct roots of P(w), w = s^{q}, lie in disjoint "
        f"rational discs inside |arg w| > {crit}; smallest angular margin {min_margin:.4g} rad",
    )


def exact_matignon(G: Any) -> MatignonProof:
    """Prove or refute Matignon's stability condition with exact arithmetic.

    See the module description for the method: exact rational polynomial in
    ``w = s^q``, rigorous root discs (Braess and Hadeler, Numer. Math. 1973), the
    sector test with rigorous enclosures of ``cos`` and ``sin`` of ``q pi/2``
    (Matignon, IMACS-SMC 1996). An improper `G` is not BIBO stable.

    Parameters
    ----------
    G : FOTF, str, control.TransferFunction or float
        The system; its denominator (characteristic pseudo-polynomial) is tested.

    Returns
    -------
    MatignonProof
        ``.stable`` (True / False / None), ``.q``, the discs, ``.min_margin``,
        ``.reason``.

    Raises
    ------
    ValueError
        If the orders are not short rationals (use :func:`fotf.stability`), or the
        degree of ``P(w)`` or the length of its exact coefficients exceeds the
        budget (``lyapunov.max_degree``, ``lyapunov.max_coefficient_bits``; see
        ``analysis.lyapunov.budget``), checked before any work. The root
        refinement stops after ``lyapunov.time_budget`` seconds with an undecided
        verdict.

    Examples
    --------
    >>> from analysis.lyapunov import exact_matignon
    >>> exact_matignon("1/(s^1.5 + 1)").stable, exact_matignon("1/(s^2.5 + 1)").stable
    (True, False)
    >>> print(exact_matignon("1/(s^1.1 + s^0.9 + 3*s^0.1 + 0.1)"))   # the paper's FOPID
    exact Matignon, q = 1/10: stable (proved): all 11 distinct roots ... margin 0.1... rad
    """
    import fotf

    refuse_delay_loop(G, "G")
    G = fotf.fotf(G)
    q, coef = pseudo_polynomial_exact(G)
    check_coefficients(coef, "coefficient of P(w)")
    return _bibo(_prove(coef, q), G)


def _bibo(proof: MatignonProof, G: Any) -> MatignonProof:
    """An improper `G` is not BIBO stable, whatever its roots."""
    from dataclasses import replace

    if G.relative_order() < 0 and proof.stable is not False:
        return replace(proof, stable=False, reason="not BIBO stable: improper (relative "
                       f"order {G.relative_order():.6g} < 0)")
    return proof


def _charpoly(rows: Sequence[Sequence[Fraction]]) -> list[Fraction]:
    """Ascending coefficients of det(w I - M) for a rational matrix, exactly."""
    M = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in r] for r in rows])
    return [Fraction(int(c.p), int(c.q)) for c in M.charpoly().all_coeffs()[::-1]]
