r"""``certify``: one stability certificate for any closed-loop FOTF.

The characteristic pseudo-polynomial of ``T`` (its denominator, as in
:func:`fotf.stability`) is read exactly
(:func:`analysis.lyapunov.pseudo_polynomial_exact`) and realised as the
pseudo-state system ``D^q x = A x``, ``A`` the companion matrix of ``P(w)``,
``w = s^q``. The order is the largest multiple of the commensurate order that
still divides every exponent and stays below 2, so the state is as small as
possible (``1/(s^1.5 + 1)``: ``q = 1.5``, one state). Then:

* **integer order** (``q = 1``): the Lyapunov equation ``A^T P + P A = -Q``,
  ``Q = I``, solved exactly over the rationals (sympy) and ``P > 0`` checked by
  exact LDL^T; with exact Matignon (here: the Hurwitz test) on ``P(w)``;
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
import sympy as sp
from numpy.typing import NDArray

from .exact import is_positive_definite
from .matignon import MatignonProof, _bibo, _prove, pseudo_polynomial_exact, refuse_delay_loop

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
        Integer route: exact solution of ``A^T P + P A = -Q``.
    Q : sympy.Matrix or None
        Integer route: ``Q = I``.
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
    if n < 1:
        raise ValueError("T has a constant denominator: there is no state to certify")
    lead = c[-1]
    A = [[Fraction(0)] * n for _ in range(n)]
    for j in range(n):
        A[0][j] = -c[n - 1 - j] / lead
    for i in range(1, n):
        A[i][i - 1] = Fraction(1)
    return A, q, c


def _lyapunov_exact(A: list[list[Fraction]]) -> sp.Matrix:
    n = len(A)
    As = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in r] for r in A])
    syms = sp.symbols(f"p0:{n * (n + 1) // 2}")
    P = sp.zeros(n)
    k = 0
    for i in range(n):
        for j in range(i, n):
            P[i, j] = P[j, i] = syms[k]
            k += 1
    eqs = As.T * P + P * As + sp.eye(n)
    sol = sp.solve([eqs[i, j] for i in range(n) for j in range(i, n)], syms, dict=True)
    if not sol:
        raise ValueError("the Lyapunov equation has no unique solution")
    return P.subs(sol[0])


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
        If the orders are not short rationals (use :func:`fotf.stability`).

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
        P = _lyapunov_exact(A)
        ok = is_positive_definite([[Fraction(int(sp.fraction(v)[0]), int(sp.fraction(v)[1]))
                                    for v in P.row(i)] for i in range(P.rows)])
        reason = ("A^T P + P A = -I solved exactly; P > 0 by exact LDL^T" if ok else
                  "the exact Lyapunov solution P is not positive definite")
        return Certificate(T, "lyapunov", 1.0, Af, bool(ok), proof, P=P, Q=sp.eye(len(A)),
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
