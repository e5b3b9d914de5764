r"""LMI stability certificates for ``D^q x = A x``, solved by cvxpy and verified exactly.

For ``0 < q < 1`` (C. Farges, M. Moze and J. Sabatier, "Pseudo-state feedback
stabilization of commensurate fractional order systems", Automatica 46(10),
1730-1734, 2010): the system is asymptotically stable iff there is a complex
Hermitian ``X > 0`` with

.. math:: A (r X + \bar r \bar X) + (r X + \bar r \bar X)^T A^T < 0,
          \qquad r = e^{j (1-q) \pi / 2}.

With ``X = X_r + j X_i`` (``X_r`` symmetric, ``X_i`` skew) and
``theta = (1 - q) pi / 2``, ``r X + conj(r X) = 2 M``, ``M = cos(theta) X_r -
sin(theta) X_i`` is real, and ``X > 0`` iff the real ``2n x 2n`` form
``[[X_r, -X_i], [X_i, X_r]]`` is positive definite.

For ``1 <= q < 2`` (M. Moze, J. Sabatier and A. Oustaloup, "LMI characterization
of fractional systems stability", in *Advances in Fractional Calculus*,
Springer 2007, pp. 419-434; also J. Sabatier, M. Moze, C. Farges, "LMI stability
conditions for fractional order systems", Comput. Math. Appl. 59, 2010): stable iff
there is a real symmetric ``P > 0`` with

.. math:: \begin{bmatrix} \sin\theta (A P + P A^T) & \cos\theta (A P - P A^T) \\
          \cos\theta (P A^T - A P) & \sin\theta (A P + P A^T) \end{bmatrix} < 0,
          \qquad \theta = \pi - q \pi / 2 .

The LMI is homogeneous; cvxpy (CLARABEL, SCS as fallback) solves it normalised
(``X >= I``, ``L <= -I``, smallest trace). The solver's answer is then **verified
without the solver**: the entries are rounded to dyadic rationals, ``X_r`` is made
exactly symmetric and ``X_i`` exactly skew, and the exact LDL^T of
:func:`analysis.lyapunov.exact.ldl_pivots` checks ``X > 0`` and ``-L > 0``. ``L``
depends on ``(cos theta, sin theta)`` linearly, so it is checked at the four
corners of their rigorous rational enclosure
(:func:`analysis.lyapunov.exact.cos_sin_interval`): negative definiteness is
convex, so it then holds at the true angle. ``A`` itself is **not** rounded: the
exact check uses the exact rational value of every given double
(``fractions.Fraction(float)``), so the certificate is a proof for the matrix as
given (or for the exact matrix passed as ``A_exact``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fotf.config import get_default

from .budget import check_lmi_states
from .exact import cos_sin_interval, dyadic_round, is_positive_definite, to_rational

__all__ = ["LMICertificate", "lmi_certificate"]


@dataclass(frozen=True)
class LMICertificate:
    """An LMI stability certificate for ``D^q x = A x`` and its exact verification.

    Parameters
    ----------
    A : ndarray
        The state matrix (as given).
    q : float
        The order, ``0 < q < 2``.
    X : ndarray of complex or None
        The certificate: complex Hermitian ``X`` for ``q < 1``, real symmetric
        ``P`` (as a complex array) for ``q >= 1``; ``None`` if none was found.
    verified : bool
        ``True`` only if the exact check passed.
    min_eig_X : float
        Smallest eigenvalue of ``X`` (of its real ``2n x 2n`` form); ``nan`` if none.
    max_eig_L : float
        Largest eigenvalue of the LMI matrix ``L`` at the angle; ``nan`` if none.
    condition : str
        The LMI that was solved.
    reason : str
        Why the certificate holds or not.
    stability : MatignonProof or None
        Exact Matignon verdict on the eigenvalues of ``A`` (its characteristic
        polynomial), which decides the systems that get no certificate.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import lmi_certificate
    >>> cert = lmi_certificate(np.array([[0.0, 1.0], [-1.0, -0.5]]), 0.5)
    >>> cert.verified, cert.min_eig_X > 0, cert.max_eig_L < 0
    (True, True, True)
    """

    A: NDArray[np.float64]
    q: float
    X: NDArray[np.complex128] | None = field(repr=False)
    verified: bool
    min_eig_X: float
    max_eig_L: float
    condition: str
    reason: str
    stability: Any = field(default=None, repr=False)

    def __bool__(self) -> bool:
        return self.verified

    def __str__(self) -> str:
        head = "verified" if self.verified else "no certificate"
        text = f"LMI certificate for D^{self.q:g} x = A x (n = {self.A.shape[0]}): {head}"
        if self.X is not None:
            text += f"; min eig X = {self.min_eig_X:.4g}, max eig L = {self.max_eig_L:.4g}"
        return f"{text}\n  {self.condition}\n  {self.reason}"


def _check_matrix(A: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(A)
    if arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
        raise TypeError(f"A must be a real numeric square matrix, got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise TypeError("A must be real, got a complex array")
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"A must be a non-empty square matrix, got shape {arr.shape}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError("A must have finite entries")
    return arr


def _check_order(q: Any) -> float:
    if isinstance(q, bool) or not isinstance(q, int | float | Fraction | np.floating | np.integer):
        raise TypeError(f"q must be a real number in (0, 2), got {type(q).__name__}")
    q = float(q)
    if not 0 < q < 2:
        raise ValueError(f"q must be in (0, 2), got {q}")
    return q


def _rational_matrix(M: NDArray) -> list[list[Fraction]]:
    """The exact rational value of every double of `M` (no rounding)."""
    return [[to_rational(v) for v in row] for row in M]


def _mat_mul(a, b):
    n, m, p = len(a), len(b), len(b[0])
    return [[sum((a[i][k] * b[k][j] for k in range(m)), Fraction(0)) for j in range(p)]
            for i in range(n)]


def _transpose(a):
    return [list(r) for r in zip(*a, strict=True)]


def _add(a, b, ca=1, cb=1):
    return [
        [ca * x + cb * y for x, y in zip(ra, rb, strict=True)]
        for ra, rb in zip(a, b, strict=True)
    ]


def _neg(a):
    return [[-x for x in r] for r in a]


def _block(a, b, c, d):
    return [ra + rb for ra, rb in zip(a, b, strict=True)] + [
        rc + rd for rc, rd in zip(c, d, strict=True)
    ]


def _lmi_matrix(Ar, Xr, Xi, cs, q: float):
    """Exact LMI matrix L(cos, sin) for rational A, X_r, X_i and one (cos, sin) pair."""
    c, s = cs
    AT = _transpose(Ar)
    if q < 1:
        M = _add(Xr, Xi, c, -s)
        AM = _mat_mul(Ar, M)
        return _add(AM, _transpose(AM), 2, 2)
    AP = _mat_mul(Ar, Xr)
    PAT = _mat_mul(Xr, AT)
    S = _add(AP, PAT)
    D = _add(AP, PAT, 1, -1)
    return _block(
        [[s * v for v in r] for r in S],
        [[c * v for v in r] for r in D],
        [[-c * v for v in r] for r in D],
        [[s * v for v in r] for r in S],
    )


def _angle(q: float) -> Fraction:
    """theta / pi as an exact rational (the order is read as the decimal it prints as)."""
    qf = Fraction(repr(float(q)))
    return (1 - qf) / 2 if qf < 1 else 1 - qf / 2


def _solve(A: NDArray, q: float) -> tuple[NDArray, NDArray] | None:
    import cvxpy as cp

    n = A.shape[0]
    th = float(_angle(q)) * math.pi
    c, s = math.cos(th), math.sin(th)
    Xr = cp.Variable((n, n), symmetric=True)
    if q < 1:
        Xi = cp.Variable((n, n))
        big = cp.bmat([[Xr, -Xi], [Xi, Xr]])
        M = c * Xr - s * Xi
        L = 2 * (A @ M + M.T @ A.T)
        cons = [Xi + Xi.T == 0, (big + big.T) / 2 >> np.eye(2 * n), (L + L.T) / 2 << -np.eye(n)]
    else:
        Xi = None
        S = A @ Xr + Xr @ A.T
        D = A @ Xr - Xr @ A.T
        L = cp.bmat([[s * S, c * D], [-c * D, s * S]])
        cons = [Xr >> np.eye(n), (L + L.T) / 2 << -np.eye(2 * n)]
    prob = cp.Problem(cp.Minimize(cp.trace(Xr)), cons)
    limit = float(get_default("lyapunov.sdp_time_limit"))
    options = {"CLARABEL": {"time_limit": limit}, "SCS": {"time_limit_secs": limit}}
    for solver in ("CLARABEL", "SCS"):
        try:
            with warnings.catch_warnings():
                # status "optimal_inaccurate" is read below; the candidate is only a
                # candidate, verified exactly afterwards (an inaccurate one fails there
                # and the certificate says why), so cvxpy's UserWarning adds nothing
                warnings.filterwarnings("ignore", "Solution may be inaccurate", UserWarning)
                prob.solve(solver=solver, **options[solver])
        except cp.error.SolverError:
            continue
        if prob.status in ("optimal", "optimal_inaccurate") and Xr.value is not None:
            xi = np.zeros((n, n)) if Xi is None else Xi.value
            return np.asarray(Xr.value), np.asarray(xi)
    return None


def lmi_certificate(
    A: ArrayLike, q: float, A_exact: Sequence[Sequence[Fraction]] | None = None
) -> LMICertificate:
    """Find and exactly verify an LMI stability certificate for ``D^q x = A x``.

    ``0 < q < 1``: the complex LMI of Farges, Moze and Sabatier (Automatica,
    2010); ``1 <= q < 2``: the real LMI of Moze, Sabatier and Oustaloup (2007);
    see the module description. The eigenvalues of ``A`` are first tested with
    :func:`analysis.lyapunov.exact_matignon`'s exact method: an unstable or
    boundary system gets ``verified=False`` with that reason and no LMI is solved.

    Parameters
    ----------
    A : array_like
        Real square state matrix.
    q : float
        Order of the pseudo-state equation, ``0 < q < 2``.
    A_exact : sequence of sequences of Fraction, optional
        The exact rational matrix the certificate is verified for (e.g. the
        companion matrix :func:`certify` builds from exact coefficients); default
        the exact rational values of the doubles of `A` (never a rounded copy).

    Returns
    -------
    LMICertificate
        ``.X``, ``.verified``, ``.min_eig_X``, ``.max_eig_L``, ``.condition``,
        ``.reason``.

    Raises
    ------
    TypeError
        If `A` is not a real numeric matrix or `q` not a real number.
    ValueError
        If `A` is not square and finite, `q` is outside ``(0, 2)``, or `A` has more
        than ``lyapunov.max_lmi_states`` rows (``analysis.lyapunov.budget``;
        checked before any work). Each solver runs at most
        ``lyapunov.sdp_time_limit`` seconds (its own time limit); past it the
        answer is "no certificate" with that reason.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import lmi_certificate
    >>> lmi_certificate(np.array([[-1.0]]), 1.5).verified          # D^1.5 x = -x
    True
    >>> print(lmi_certificate(np.array([[0.0, 1.0], [-1.0, 0.0]]), 1.2).reason)
    no certificate: unstable (proved): ...
    """
    from .matignon import _charpoly, _prove

    A = _check_matrix(A)
    q = _check_order(q)
    n = A.shape[0]
    check_lmi_states(n)
    if q < 1:
        cond = (f"X = X^* > 0 (complex {n}x{n}), A(rX + conj(rX)) + (rX + conj(rX))^T A^T < 0, "
                f"r = exp(j(1-q)pi/2), q = {q:g} (Farges, Moze & Sabatier 2010)")
    else:
        cond = (f"P = P^T > 0 ({n}x{n}), [[sin(t)(AP+PA^T), cos(t)(AP-PA^T)], "
                f"[cos(t)(PA^T-AP), sin(t)(AP+PA^T)]] < 0, t = pi - q pi/2, q = {q:g} "
                "(Moze, Sabatier & Oustaloup 2007)")
    if A_exact is None:
        Ar = _rational_matrix(A)
    else:
        Ar = [[Fraction(v) for v in row] for row in A_exact]
        if len(Ar) != n or any(len(row) != n for row in Ar):
            raise ValueError(f"A_exact must be {n}x{n} like A")
        if max(abs(float(Ar[i][j]) - A[i, j]) for i in range(n) for j in range(n)) > 1e-12 * (
                1 + float(np.abs(A).max())):
            raise ValueError("A_exact must agree with A (it is the exact form of A)")
    coef = _charpoly(Ar)
    proof = _prove(coef, Fraction(repr(q)))
    nan = float("nan")
    if proof.stable is not True:
        return LMICertificate(A, q, None, False, nan, nan, cond,
                              f"no certificate: {proof.reason}", proof)
    sol = _solve(A, q)
    if sol is None:
        return LMICertificate(
            A, q, None, False, nan, nan, cond,
            "no certificate: the solver found no feasible X within the time limit of "
            f"{get_default('lyapunov.sdp_time_limit'):g} s per solver (the knob fotf.config "
            "'lyapunov.sdp_time_limit')", proof)
    Xr_f, Xi_f = sol
    Xr_f = (Xr_f + Xr_f.T) / 2
    Xi_f = (Xi_f - Xi_f.T) / 2
    scale = float(np.abs(Xr_f).max())
    Xr = [[dyadic_round(Xr_f[min(i, j), max(i, j)], scale) for j in range(n)] for i in range(n)]
    Xi = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            Xi[i][j] = dyadic_round(Xi_f[i, j], scale)
            Xi[j][i] = -Xi[i][j]
    X_real = _block(Xr, _neg(Xi), Xi, Xr) if q < 1 else Xr
    x_ok = is_positive_definite(X_real)
    cos_i, sin_i = cos_sin_interval(_angle(q))
    corners = [(c, s) for c in cos_i for s in sin_i]
    l_ok = all(is_positive_definite(_neg(_lmi_matrix(Ar, Xr, Xi, cs, q))) for cs in corners)
    X = np.array([[float(Xr[i][j]) + 1j * float(Xi[i][j]) for j in range(n)] for i in range(n)])
    min_x = float(np.linalg.eigvalsh(np.array([[float(v) for v in r] for r in X_real])).min())
    L_mid = _lmi_matrix(Ar, Xr, Xi, (cos_i[0], sin_i[0]), q)
    max_l = float(np.linalg.eigvalsh(np.array([[float(v) for v in r] for r in L_mid])).max())
    verified = x_ok and l_ok
    if verified:
        which_a = ("the exact A given as A_exact" if A_exact is not None
                   else "A as given (the exact rational values of its doubles)")
        reason = (f"verified exactly for {which_a}: the rationalised X passes exact LDL^T "
                  "checks of X > 0 and -L > 0 at the 4 corners of rigorous enclosures of "
                  f"cos/sin of the angle; Matignon margin {proof.min_margin:.4g} rad")
    else:
        which = "X > 0" if not x_ok else "L < 0"
        reason = (f"not verified: the solver's X fails the exact check of {which} after "
                  "rationalisation (numerically marginal)")
    return LMICertificate(A, q, X, verified, min_x, max_l, cond, reason, proof)
