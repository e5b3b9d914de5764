r"""``certify``: one stability certificate for any closed-loop FOTF.

The characteristic pseudo-polynomial of ``T`` (its denominator, as in
:func:`fotf.stability`) is read exactly
(:func:`analysis.lyapunov.pseudo_polynomial_exact`) and realised as the
pseudo-state system ``D^q x = A x``, ``A`` the companion matrix of ``P(w)``,
``w = s^q``. The order is the largest multiple of the commensurate order that
still divides every exponent and stays below 2, so the state is as small as
possible (``1/(s^1.5 + 1)``: ``q = 1.5``, one state). Then:

* **integer order** (``q = 1``): the Lyapunov equation ``A^T P + P A = -I``
  solved numerically (Bartels-Stewart), the candidate ``P`` made rational and
  then verified exactly: ``Q = -(A^T P + P A)`` computed over the rationals and
  ``P > 0``, ``Q > 0`` checked by exact LDL^T (``Q = I`` when the rational ``P`` is
  the exact solution); with exact Matignon (here: the Hurwitz test) on ``P(w)``;
* **commensurate fractional order**: exact Matignon
  (:func:`analysis.lyapunov.exact_matignon`) and the LMI certificate
  (:func:`analysis.lyapunov.lmi_certificate`), plus the eigenvector obstruction
  to quadratic functions (:func:`analysis.lyapunov.quadratic_obstruction`) when
  ``A`` has an eigenvalue with ``Re >= 0``.

An unstable or boundary system is refused with the reason, never certified.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.linalg
import sympy as sp
from numpy.typing import NDArray

from .budget import check_coefficients, check_degree
from .exact import dyadic_round, is_positive_definite
from .matignon import (
    MatignonProof,
    _bibo,
    _prove,
    pseudo_polynomial_exact,
    refuse_delay_loop,
)

__all__ = ["Certificate", "certify", "pseudo_state"]


@dataclass(frozen=True)
class Certificate:
    """Outcome of :func:`certify`.

    Parameters
    ----------
    system : FOTF
        The closed loop certified.
    route : str
        ``"lyapunov"`` (integer order) or ``"lmi"`` (commensurate fractional).
    q : float
        Order of the pseudo-state equation ``D^q x = A x``.
    A : ndarray
        The state matrix (companion matrix of the characteristic polynomial).
    certified : bool
        ``True`` only when stability is proved and the certificate verified
        exactly.
    matignon : MatignonProof
        Exact Matignon verdict (min angular margin in ``.min_margin``).
    P : sympy.Matrix or None
        Integer route: the verified rational ``P > 0``.
    Q : sympy.Matrix or None
        Integer route: ``Q = -(A^T P + P A) > 0``, exact (``I`` when ``P`` is the
        exact solution of ``A^T P + P A = -I``).
    lmi : LMICertificate or None
        Fractional route: the LMI certificate.
    obstruction : QuadraticObstruction or None
        Fractional route: the eigenvector argument when ``A`` has an eigenvalue
        with ``Re >= 0`` (no quadratic pseudo-state function exists).
    reason : str
        Plain-language explanation.

    Examples
    --------
    >>> from analysis.lyapunov import certify
    >>> cert = certify("1/(s^2 + 3*s + 2)")
    >>> cert.certified, cert.route, cert.P
    (True, 'lyapunov', Matrix([
    [1/4, 1/4],
    [1/4, 5/4]]))
    """

    system: Any = field(repr=False)
    route: str
    q: float
    A: NDArray[np.float64] = field(repr=False)
    certified: bool
    matignon: MatignonProof = field(repr=False)
    P: Any = field(default=None, repr=False)
    Q: Any = field(default=None, repr=False)
    lmi: Any = field(default=None, repr=False)
    obstruction: Any = field(default=None, repr=False)
    reason: str = ""

    def __bool__(self) -> bool:
        return self.certified

    def __str__(self) -> str:
        head = "CERTIFIED" if self.certified else "NOT certified"
        lines = [f"{head}: D^{self.q:g} x = A x, n = {self.A.shape[0]} ({self.route} route)",
                 f"  {self.matignon}", f"  {self.reason}"]
        if self.P is not None:
            lines.append(f"  P = {self.P.tolist()}")
        if self.lmi is not None and self.lmi.X is not None:
            lines.append(f"  LMI: min eig X = {self.lmi.min_eig_X:.4g}, max eig L = "
                         f"{self.lmi.max_eig_L:.4g}")
        if self.obstruction is not None and self.obstruction.obstructed:
            lines.append(f"  quadratic functions: {self.obstruction.reason}")
        return "\n".join(lines)


def _largest_order(q: Fraction, coef: tuple[Fraction, ...]) -> tuple[Fraction, list[Fraction]]:
    """Largest q d < 2, d | every exponent; the polynomial in w' = w^d."""
    exps = [k for k, c in enumerate(coef) if c]
    g = math.gcd(*exps) if any(exps) else 1
    best = 1
    for d in range(1, g + 1):
        if g % d == 0 and q * d < 2:
            best = d
    return q * best, [coef[k] for k in range(0, len(coef), best)]


def pseudo_state(T: Any) -> tuple[NDArray[np.float64], float]:
    """Pseudo-state realisation ``D^q x = A x`` of `T`'s characteristic polynomial.

    Parameters
    ----------
    T : FOTF, str, control.TransferFunction or float
        The closed loop.

    Returns
    -------
    A : ndarray
        Companion matrix (first row ``-a_{n-1}/a_n, ..., -a_0/a_n``) of ``P(w)``.
    q : float
        The order (largest multiple of the commensurate order below 2 that divides
        every exponent).

    Raises
    ------
    ValueError
        If the orders are not short rationals, or `T` has a constant denominator.

    Examples
    --------
    >>> from analysis.lyapunov import pseudo_state
    >>> A, q = pseudo_state("1/(s^1.5 + 2)")
    >>> A, q
    (array([[-2.]]), 1.5)
    """
    A, q, _ = _companion(T)
    return np.array([[float(v) for v in r] for r in A]), float(q)


def _companion(T: Any):
    q0, coef = pseudo_polynomial_exact(T)
    q, c = _largest_order(q0, coef)
    n = len(c) - 1
    check_degree(n, "the characteristic polynomial (the state dimension)")
    check_coefficients(c, "coefficient of the characteristic polynomial")
    if n < 1:
        raise ValueError("T has a constant denominator: there is no state to certify")
    lead = c[-1]
    A = [[Fraction(0)] * n for _ in range(n)]
    for j in range(n):
        A[0][j] = -c[n - 1 - j] / lead
    for i in range(1, n):
        A[i][i - 1] = Fraction(1)
    return A, q, c


def _snap(v: float) -> Fraction:
    return Fraction(v).limit_denominator(10**6)


def _numerical_lyapunov(Af: NDArray[np.float64]) -> NDArray[np.float64] | None:
    with np.errstate(all="ignore"):
        try:
            P = scipy.linalg.solve_continuous_lyapunov(Af.T, -np.eye(Af.shape[0]))
        except (np.linalg.LinAlgError, ValueError):
            return None
    return (P + P.T) / 2 if np.all(np.isfinite(P)) else None


def _candidates(Af: NDArray[np.float64]):
    """Rational candidates P: the exact solution if it has short denominators, then the
    dyadic rounding of the numerical solution for the balanced matrix, mapped back."""
    n = Af.shape[0]
    P = _numerical_lyapunov(Af)
    if P is not None:
        yield [[_snap(P[min(i, j), max(i, j)]) for j in range(n)] for i in range(n)]
    # A = T B T^-1, T = diag(sc) with powers of 2: P = T^-1 P_B T^-1 exactly
    B, (sc, _) = scipy.linalg.matrix_balance(Af, permute=False, separate=True)
    PB = _numerical_lyapunov(B)
    if PB is None:
        return
    scale = float(np.abs(PB).max()) or 1.0
    t = [Fraction(float(v)) for v in sc]
    yield [[dyadic_round(PB[min(i, j), max(i, j)], scale) / (t[i] * t[j]) for j in range(n)]
           for i in range(n)]


def _lyapunov_verified(A: list[list[Fraction]]) -> tuple[sp.Matrix | None, sp.Matrix | None, str]:
    """``P > 0`` with ``A^T P + P A = -Q``, ``Q > 0``: solved numerically, verified exactly.

    The Lyapunov equation ``A^T P + P A = -I`` is solved in floating point by the
    Bartels-Stewart algorithm (:func:`scipy.linalg.solve_continuous_lyapunov`;
    R. H. Bartels and G. W. Stewart, Comm. ACM 15(9), 1972). The candidate is
    made rational: first with short denominators (if that is the exact solution,
    ``Q = I``), otherwise solved for ``A`` balanced by an exact diagonal similarity
    of powers of two (:func:`scipy.linalg.matrix_balance`; B. N. Parlett and
    C. Reinsch, Numer. Math. 13, 1969), rounded to a dyadic grid ``2^-48``
    relative to its largest entry and mapped back exactly. Then, exactly over the
    rationals and for the given ``A``, ``Q = -(A^T P + P A)`` is formed and
    ``P > 0`` and ``Q > 0`` are checked by exact LDL^T
    (:func:`analysis.lyapunov.exact.is_positive_definite`).
    """
    from .lmi import _add, _mat_mul, _neg, _transpose

    n = len(A)
    Af = np.array([[float(v) for v in r] for r in A])
    if not np.all(np.isfinite(Af)):
        return None, None, "undecided: A overflows floating point, no numerical candidate"
    AT = _transpose(A)
    for k, P in enumerate(_candidates(Af)):
        Q = _neg(_add(_mat_mul(AT, P), _mat_mul(P, A)))
        identity = all(Q[i][j] == (i == j) for i in range(n) for j in range(n))
        if k == 0 and not identity:
            continue  # the short-denominator guess is used only when it is exact
        if is_positive_definite(P) and (identity or is_positive_definite(Q)):
            Ps = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in r] for r in P])
            Qs = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in r] for r in Q])
            how = ("A^T P + P A = -I holds exactly" if identity else
                   "the rationalised numerical P gives Q = -(A^T P + P A) exactly")
            return Ps, Qs, (f"{how}; P > 0 and Q > 0 by exact LDL^T (numerical "
                            "Bartels-Stewart solve, verified in exact rational arithmetic)")
    return None, None, ("undecided: the rationalised numerical Lyapunov solution fails the "
                        "exact check of P > 0 and A^T P + P A < 0 (numerically marginal)")


def certify(T: Any = None, *, loop: Any = None) -> Certificate:
    """Certify the stability of a closed loop with the method that applies.

    Parameters
    ----------
    T : FOTF, str, control.TransferFunction or float, optional
        Closed-loop system; its denominator is certified.
    loop : FOTF, str or control.TransferFunction, optional
        Open loop ``L`` instead of `T`: certifies ``T = L / (1 + L)`` (unity
        negative feedback), e.g. ``paper_loop("fopid").L``
        (:func:`analysis.paper_runs.paper_loop`).

    Returns
    -------
    Certificate
        Route, ``A``, ``q``, the exact Matignon proof, ``P``/``Q`` (integer) or
        the LMI certificate (fractional), and ``certified``.

    Raises
    ------
    TypeError
        If neither or both of `T` and `loop` are given.
    ValueError
        If the orders are not short rationals (use :func:`fotf.stability`), or the
        state dimension or the exact coefficients exceed the budget
        (``lyapunov.max_degree``, ``lyapunov.max_coefficient_bits``,
        ``lyapunov.max_lmi_states``; ``analysis.lyapunov.budget``), checked
        before any work.

    Examples
    --------
    >>> from analysis.lyapunov import certify
    >>> certify("1/(s^1.5 + 1)").certified, certify("1/(s^2.5 + 1)").certified
    (True, False)
    >>> from analysis.paper_runs import paper_loop
    >>> cert = certify(loop=paper_loop("fopid").L)
    >>> cert.route, cert.q, cert.certified, cert.obstruction.obstructed
    ('lmi', 0.1, True, True)
    """
    import fotf

    if (T is None) == (loop is None):
        raise TypeError("give exactly one of T (closed loop) or loop (open loop L)")
    if loop is not None:
        L = fotf.fotf(loop)
        T = L.feedback(1)
    refuse_delay_loop(T, "T" if loop is None else "loop")
    T = fotf.fotf(T)
    A, q, c = _companion(T)
    Af = np.array([[float(v) for v in r] for r in A])
    proof = _bibo(_prove(c, q), T)
    if q == 1:
        if proof.stable is not True:
            return Certificate(T, "lyapunov", 1.0, Af, False, proof,
                               reason=f"refused: {proof.reason}")
        P, Q, reason = _lyapunov_verified(A)
        return Certificate(T, "lyapunov", 1.0, Af, P is not None, proof, P=P, Q=Q,
                           reason=reason)
    from .impossibility import quadratic_obstruction
    from .lmi import lmi_certificate

    if proof.stable is not True:
        return Certificate(T, "lmi", float(q), Af, False, proof,
                           reason=f"refused: {proof.reason}")
    cert = lmi_certificate(Af, float(q), A_exact=A)
    obstruction = quadratic_obstruction(Af)
    return Certificate(T, "lmi", float(q), Af, cert.verified, proof, lmi=cert,
                       obstruction=obstruction, reason=cert.reason)
