r"""The paper's PID Lyapunov argument (its eqs. 8-15), checked and made strict.

Per axis, under perfect velocity tracking and ``J J^# = I``, the PID loop is
(the paper's eq. 9, ``z' = e``)

.. math:: \dot e = -\frac{k_p e + k_i z}{1 + k_d}, \qquad \dot z = e ,

the same for each of the three axes, so ``|e|^2`` below is the sum over axes of
the per-axis ``e^2``. :func:`paper_pid` checks with :func:`analysis.lyapunov.check`
that the paper's ``V = e^2/2 + k_i z^2 / (2(1 + k_d))`` gives
``Vdot = -k_p e^2 / (1 + k_d)`` (negative semidefinite only), computes the
largest invariant set in ``{Vdot = 0}`` for LaSalle's principle by
differentiating the constraint ``e = 0`` along the flow until the set stops
shrinking, and then gives a strict certificate: the symbolic solution ``P`` of
``A^T P + P A = -I``, Sylvester's conditions for ``P > 0`` reduced to signs of
the gains, shown identical to the Routh conditions of
``(1 + k_d) s^2 + k_p s + k_i`` (with ``1 + k_d > 0``), and ``P`` exactly at the
paper's gains (:data:`uam.paper.GAINS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .exact import decimal_rational
from .symbolic import LyapunovCheck, check, quadratic_form_verdict

__all__ = ["PIDArgument", "paper_pid", "routh_conditions"]


@dataclass(frozen=True)
class PIDArgument:
    """Outcome of :func:`paper_pid`.

    Parameters
    ----------
    check : LyapunovCheck
        :func:`check` of the paper's ``V`` on the per-axis loop.
    vector_check : LyapunovCheck
        The same for the three axes at once (``e, z`` in R^3, six states).
    V, Vdot : sympy.Expr
        The paper's candidate and its derivative.
    vdot_matches_paper : bool
        Whether ``Vdot`` equals the paper's eq. (13) ``-k_p |e|^2/(1 + k_d)``, per
        axis and for the three axes at once.
    invariant_set : list of dict
        Solutions of the LaSalle constraints: the largest invariant set in
        ``{Vdot = 0}`` (``[{e: 0, z: 0}]``: the origin).
    lasalle_constraints : list of sympy.Expr
        ``e`` and its derivatives along the flow, all set to zero.
    A : sympy.Matrix
        State matrix on ``(e, z)``.
    Q : sympy.Matrix
        Right-hand side (identity) of ``A^T P + P A = -Q``.
    P : sympy.Matrix
        Its symbolic solution in ``k_p, k_i, k_d``.
    p_conditions : list of sympy relations
        Sylvester's conditions for ``P > 0``.
    p_conditions_reduced : list of sympy relations
        The same reduced to gain signs (with ``1 + k_d > 0``): the Routh
        conditions when they coincide.
    routh : list of sympy relations
        Routh conditions of ``(1 + k_d) s^2 + k_p s + k_i``.
    conditions_coincide : bool
        Whether ``P > 0`` and the Routh conditions agree in every sign case.
    sign_cases : list of tuple
        ``((sign k_p, sign k_i), P > 0, Routh)`` for the four sign cases, decided
        by sympy with ``1 + k_d > 0`` (the proof that the conditions coincide).
    P_paper : sympy.Matrix
        ``P`` at the paper's gains, exact rationals.
    gains : dict
        The paper's gains as rationals.

    Examples
    --------
    >>> from analysis.lyapunov import paper_pid
    >>> res = paper_pid()
    >>> res.Vdot, res.conditions_coincide
    (-e**2*k_p/(k_d + 1), True)
    """

    check: LyapunovCheck = field(repr=False)
    vector_check: LyapunovCheck = field(repr=False)
    V: sp.Expr
    Vdot: sp.Expr
    vdot_matches_paper: bool
    invariant_set: list
    lasalle_constraints: list = field(repr=False)
    A: sp.Matrix = field(repr=False)
    Q: sp.Matrix = field(repr=False)
    P: sp.Matrix = field(repr=False)
    p_conditions: list = field(repr=False)
    p_conditions_reduced: list = field(repr=False)
    routh: list = field(repr=False)
    conditions_coincide: bool
    sign_cases: list = field(repr=False)
    P_paper: sp.Matrix = field(repr=False)
    gains: dict = field(repr=False)

    def __str__(self) -> str:
        return "\n".join([
            f"V = {self.V}",
            f"Vdot = {self.Vdot} (matches eq. 13: {self.vdot_matches_paper})",
            f"largest invariant set in {{Vdot = 0}}: {self.invariant_set}",
            f"P (A^T P + P A = -I) = {self.P.tolist()}",
            f"P > 0 <=> {self.p_conditions_reduced}; Routh: {self.routh}; "
            f"coincide: {self.conditions_coincide}",
            f"P at the paper's gains = {self.P_paper.tolist()}",
        ])


def routh_conditions(coefficients: list[sp.Expr]) -> list[sp.core.relational.Relational]:
    """First column of the Routh array, each required ``> 0``.

    Parameters
    ----------
    coefficients : list of sympy expressions
        Polynomial coefficients, highest power first (leading one assumed > 0).

    Returns
    -------
    list of sympy relations
        ``entry > 0`` for the first-column entries after the leading one.

    Examples
    --------
    >>> import sympy as sp
    >>> from analysis.lyapunov import routh_conditions
    >>> a, b = sp.symbols("a b")
    >>> routh_conditions([1, a, b])
    [a > 0, b > 0]
    """
    c = [sp.sympify(x) for x in coefficients]
    n = len(c) - 1
    rows = [c[0::2], c[1::2]]
    width = len(rows[0])
    rows = [r + [sp.Integer(0)] * (width - len(r)) for r in rows]
    for _ in range(n - 1):
        a, b = rows[-2], rows[-1]
        new = [sp.factor((b[0] * a[j + 1] - a[0] * b[j + 1]) / b[0]) for j in range(width - 1)]
        rows.append(new + [sp.Integer(0)])
    return [sp.StrictGreaterThan(sp.factor(r[0]), 0) for r in rows[1 : n + 1]]


def _complete_squares(f: sp.Expr, gens: list) -> sp.Expr:
    """Lagrange's completion of squares: an expression equal to `f`, sums of squares shown."""
    f = sp.expand(f)
    for v in gens:
        if not f.has(v):
            continue
        p = sp.Poly(f, v)
        if p.degree() != 2:
            continue
        a, b, c0 = p.all_coeffs()
        if not a.is_positive:
            continue
        rest = _complete_squares(sp.expand(c0 - b**2 / (4 * a)), [g for g in gens if g != v])
        return a * (v + sp.factor(b / (2 * a))) ** 2 + rest
    return f


def _positive(expr: sp.Expr) -> bool | None:
    """Sign of a rational function factor by factor, squares completed where needed."""
    num, den = sp.fraction(sp.factor(expr))
    negatives = 0
    for part in (num, den):
        coeff, factors = sp.factor_list(part)
        negatives += int(bool(coeff < 0))
        for fac, mult in factors:
            pos = fac.is_positive
            if pos is None:
                gens = sorted(fac.free_symbols, key=str)
                pos = _complete_squares(fac, gens).is_positive
                if pos is None and (fac.is_negative or (-fac).is_positive):
                    pos = False
            if pos is None and mult % 2:
                return None
            if pos is False and fac.is_zero is not False:
                return None
            negatives += int(pos is False and mult % 2 == 1)
    return negatives % 2 == 0


def _truth(values: list) -> bool | None:
    if any(v is False for v in values):
        return False
    return True if all(v is True for v in values) else None


def paper_pid(gains: dict | None = None) -> PIDArgument:
    """Check the paper's PID Lyapunov argument and give a strict certificate.

    See the module description. The gains are symbols ``k_p, k_i, k_d``; the
    paper's values (:data:`uam.paper.GAINS`, read as decimals) are substituted
    only into ``P_paper``.

    Parameters
    ----------
    gains : dict, optional
        Overrides of the numeric gains for ``P_paper`` (keys ``kp, ki, kd``).

    Returns
    -------
    PIDArgument
        ``Vdot``, the LaSalle set, ``P``, its conditions and ``P_paper``.

    Raises
    ------
    TypeError
        If a gain is not a real number.
    ValueError
        If `gains` has other keys, a gain is not finite, ``kd = -1`` (``1 + kd = 0``)
        or ``kp = 0`` / ``ki = 0`` (the Lyapunov equation then has no solution).

    Examples
    --------
    >>> from analysis.lyapunov import paper_pid
    >>> res = paper_pid()
    >>> res.invariant_set, res.P_paper
    ([{e: 0, z: 0}], Matrix([
    [ 7,     10],
    [10, 307/20]]))
    """
    from uam.paper import GAINS

    vals = {k: GAINS[k] for k in ("kp", "ki", "kd")}
    for k, v in (gains or {}).items():
        if k not in vals:
            raise ValueError(f"gains keys must be among ['kd', 'ki', 'kp'], got {k!r}")
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise TypeError(f"gains[{k!r}] must be a real number, got {type(v).__name__}")
        if not math.isfinite(float(v)):
            raise ValueError(f"gains[{k!r}] must be finite, got {v}")
        vals[k] = v
    exact = {k: decimal_rational(v) for k, v in vals.items()}
    if exact["kd"] == -1:
        raise ValueError("gains['kd'] must not be -1: 1 + kd = 0 makes the loop singular "
                         "(e' = -(kp e + ki z)/(1 + kd) is undefined)")
    for k, why in (("kp", "the eigenvalues +-j sqrt(ki/(1 + kd)) sum to 0"),
                   ("ki", "A has the eigenvalue 0")):
        if exact[k] == 0:
            raise ValueError(f"gains[{k!r}] must be nonzero: with {k} = 0 the Lyapunov "
                             f"equation A^T P + P A = -I has no solution ({why}), so no "
                             "P_paper exists")
    e, z = sp.symbols("e z")
    kp, ki, kd = sp.symbols("k_p k_i k_d")
    f = [-(kp * e + ki * z) / (1 + kd), e]
    V = e**2 / 2 + ki * z**2 / (2 * (1 + kd))
    res = check(f, V, [e, z], [kp, ki, kd], [kp > 0, ki > 0, kd > 0])
    matches = sp.simplify(res.Vdot - (-kp / (1 + kd) * e**2)) == 0
    # the three axes at once: Vdot = -kp/(1 + kd) |e|^2 with e, z in R^3
    ev, zv = sp.symbols("e1:4"), sp.symbols("z1:4")
    vec = check([-(kp * a + ki * b) / (1 + kd) for a, b in zip(ev, zv, strict=True)] + list(ev),
                sum(a**2 for a in ev) / 2 + ki / (2 * (1 + kd)) * sum(b**2 for b in zv),
                list(ev) + list(zv), [kp, ki, kd], [kp > 0, ki > 0, kd > 0])
    matches = matches and sp.simplify(vec.Vdot + kp / (1 + kd) * sum(a**2 for a in ev)) == 0
    # LaSalle: differentiate the constraint along the flow until nothing new appears
    constraints = [e]
    sol = sp.solve(constraints, [e, z], dict=True)
    for _ in range(3):
        nxt = sp.expand(sum(sp.diff(constraints[-1], x) * fx for x, fx in zip([e, z], f,
                                                                               strict=True)))
        constraints.append(sp.factor(nxt))
        new = sp.solve(constraints, [e, z], dict=True)
        if new == sol:
            break
        sol = new
    A = sp.Matrix([[-kp / (1 + kd), -ki / (1 + kd)], [1, 0]])
    p11, p12, p22 = sp.symbols("p11 p12 p22")
    Pv = sp.Matrix([[p11, p12], [p12, p22]])
    Q = sp.eye(2)
    P = Pv.subs(sp.solve(list(A.T * Pv + Pv * A + Q), [p11, p12, p22], dict=True)[0])
    P = P.applyfunc(sp.factor)
    conds, minors = quadratic_form_verdict(P, strict=True)
    # P > 0 against Routh in each sign case of (k_p, k_i), with 1 + k_d = c > 0
    c = sp.Symbol("c", positive=True)
    big_p, big_i = sp.symbols("K_p K_i", positive=True)
    routh = routh_conditions([1 + kd, kp, ki])
    cases = []
    for s1, s2 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        sub = {kd: c - 1, kp: s1 * big_p, ki: s2 * big_i}
        p_ok = _truth([_positive(m.subs(sub)) for m in minors])
        r_ok = _truth([_positive(r.lhs.subs(sub)) for r in routh])
        cases.append(((s1, s2), p_ok, r_ok))
    coincide = all(p is not None and p == r for _, p, r in cases)
    reduced = routh if coincide else conds
    num = {sym: sp.Rational(exact[k].numerator, exact[k].denominator)
           for sym, k in ((kp, "kp"), (ki, "ki"), (kd, "kd"))}
    P_paper = P.subs(num).applyfunc(sp.cancel)  # exact rationals: nothing is rounded
    return PIDArgument(
        check=res, vector_check=vec, V=V, Vdot=res.Vdot, vdot_matches_paper=bool(matches),
        invariant_set=sol,
        lasalle_constraints=constraints, A=A, Q=Q, P=P, p_conditions=conds,
        p_conditions_reduced=sorted(reduced, key=str), routh=sorted(routh, key=str),
        conditions_coincide=coincide, sign_cases=cases, P_paper=P_paper,
        gains={str(k): v for k, v in num.items()},
    )
