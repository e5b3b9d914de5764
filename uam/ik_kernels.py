"""Numba kernels of the inverse velocity kinematics, for use inside jitted loops.

:func:`pinv_nb` and :func:`resolve_nb` do what :func:`uam.ik.resolve` does for a
``3 x n`` Jacobian, with an explicit 3x3 Cholesky solve and no allocation. They
need nothing of the model, so :mod:`uam.kinematics` (which bakes them into its
:class:`~uam.kinematics.UAMKernels`) and :mod:`uam.ik` (which re-exports them)
both import them from here without importing each other.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["pinv_nb", "resolve_nb"]


@numba.njit(cache=True)
def _weighted_gram(J, winv, lam2):  # pragma: no cover - compiled
    a00 = a01 = a02 = a11 = a12 = a22 = 0.0
    for j in range(J.shape[1]):
        w = winv[j]
        j0, j1, j2 = J[0, j], J[1, j], J[2, j]
        a00 += w * j0 * j0
        a01 += w * j0 * j1
        a02 += w * j0 * j2
        a11 += w * j1 * j1
        a12 += w * j1 * j2
        a22 += w * j2 * j2
    return a00 + lam2, a01, a02, a11 + lam2, a12, a22 + lam2


@numba.njit(cache=True)
def _chol3(a00, a01, a02, a11, a12, a22):  # pragma: no cover - compiled
    """Cholesky factor of a symmetric 3x3; ``ok`` False if not positive definite."""
    d0 = a00
    if not d0 > 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    l00 = math.sqrt(d0)
    l10 = a01 / l00
    l20 = a02 / l00
    d1 = a11 - l10 * l10
    if not d1 > 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    l11 = math.sqrt(d1)
    l21 = (a12 - l20 * l10) / l11
    d2 = a22 - l20 * l20 - l21 * l21
    if not d2 > 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    l22 = math.sqrt(d2)
    ratio = min(d0, d1, d2) / max(a00, a11, a22)
    return True, l00, l10, l20, l11, l21, l22, ratio


@numba.njit(cache=True)
def _chol3_solve(l00, l10, l20, l11, l21, l22, b0, b1, b2):  # pragma: no cover - compiled
    y0 = b0 / l00
    y1 = (b1 - l10 * y0) / l11
    y2 = (b2 - l20 * y0 - l21 * y1) / l22
    x2 = y2 / l22
    x1 = (y1 - l21 * x2) / l11
    x0 = (y0 - l10 * x1 - l20 * x2) / l00
    return x0, x1, x2


@numba.njit(cache=True)
def _sym3_min_eig(a00, a01, a02, a11, a12, a22):  # pragma: no cover - compiled
    """Smallest eigenvalue of a symmetric 3x3 (Smith, Comm. ACM, 1961)."""
    p1 = a01 * a01 + a02 * a02 + a12 * a12
    qm = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - qm, a11 - qm, a22 - qm
    p2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * p1
    if p2 <= 0.0:
        return qm
    p = math.sqrt(p2 / 6.0)
    det = (
        b00 * (b11 * b22 - a12 * a12)
        - a01 * (a01 * b22 - a12 * a02)
        + a02 * (a01 * a12 - b11 * a02)
    )
    r = det / (2.0 * p * p * p)
    r = min(1.0, max(-1.0, r))
    phi = math.acos(r) / 3.0
    return qm + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)


@numba.njit(cache=True)
def pinv_nb(
    J: NDArray[np.float64], winv: NDArray[np.float64], lam2: float, out: NDArray[np.float64]
) -> float:  # pragma: no cover - compiled
    """Damped weighted pseudoinverse of a 3 x n matrix (numba kernel).

    Writes ``out = W^-1 J^T (J W^-1 J^T + lam2 I)^-1`` (shape ``(n, 3)``),
    with ``winv`` the diagonal of ``W^-1``; ``winv = 1``, ``lam2 = 0`` gives the
    Moore–Penrose ``J^#`` of a full-row-rank ``J``. The 3x3 system is solved by
    an explicit Cholesky factorisation.

    Parameters
    ----------
    J : numpy.ndarray
        float64 ``(3, n)``.
    winv : numpy.ndarray
        float64 ``(n,)``, positive.
    lam2 : float
        Damping ``lambda^2 >= 0``.
    out : numpy.ndarray
        float64 ``(n, 3)``, overwritten.

    Returns
    -------
    float
        Smallest Cholesky pivot over the largest diagonal entry of
        ``J W^-1 J^T + lam2 I`` (a conditioning figure in ``(0, 1]``), or
        ``-1.0`` if that matrix is not positive definite (``out`` is then
        zero).

    Examples
    --------
    >>> import numpy as np
    >>> from uam.ik import pinv_nb
    >>> J = np.array([[1.0, 0, 0, 1], [0, 1.0, 0, 0], [0, 0, 1.0, 0]])
    >>> P = np.empty((4, 3))
    >>> pinv_nb(J, np.ones(4), 0.0, P) > 0
    True
    >>> bool(np.allclose(P, np.linalg.pinv(J)))
    True
    """
    a00, a01, a02, a11, a12, a22 = _weighted_gram(J, winv, lam2)
    ok, l00, l10, l20, l11, l21, l22, ratio = _chol3(a00, a01, a02, a11, a12, a22)
    if not ok:
        out[:, :] = 0.0
        return -1.0
    # columns of A^-1
    c00, c10, c20 = _chol3_solve(l00, l10, l20, l11, l21, l22, 1.0, 0.0, 0.0)
    c01, c11, c21 = _chol3_solve(l00, l10, l20, l11, l21, l22, 0.0, 1.0, 0.0)
    c02, c12, c22 = _chol3_solve(l00, l10, l20, l11, l21, l22, 0.0, 0.0, 1.0)
    for j in range(J.shape[1]):
        j0, j1, j2 = J[0, j], J[1, j], J[2, j]
        w = winv[j]
        out[j, 0] = w * (j0 * c00 + j1 * c10 + j2 * c20)
        out[j, 1] = w * (j0 * c01 + j1 * c11 + j2 * c21)
        out[j, 2] = w * (j0 * c02 + j1 * c12 + j2 * c22)
    return ratio


@numba.njit(cache=True)
def resolve_nb(
    J: NDArray[np.float64],
    v: NDArray[np.float64],
    winv: NDArray[np.float64],
    u0: NDArray[np.float64],
    eps: float,
    lam_max: float,
    out: NDArray[np.float64],
) -> float:  # pragma: no cover - compiled
    """Singularity-robust ``U = J^+ v + (I - J^+ J) u0`` (numba kernel).

    Same mathematics as :func:`uam.ik.resolve` for a ``3 x n`` ``J``, computed as
    ``U = u0 + W^-1 J^T A^-1 (v - J u0)`` with
    ``A = J W^-1 J^T + lambda^2 I`` and the damping
    ``lambda^2 = lam_max^2 (1 - (sigma_min/eps)^2)`` when
    ``sigma_min < eps`` (Chiaverini, IEEE Trans. Robot. Autom., 1997);
    ``eps = 0`` gives the undamped (weighted) pseudoinverse. ``sigma_min`` is
    obtained from the closed-form smallest eigenvalue of ``J W^-1 J^T``. No
    allocation.

    Parameters
    ----------
    J : numpy.ndarray
        float64 ``(3, n)``.
    v : numpy.ndarray
        float64 ``(3,)``.
    winv : numpy.ndarray
        float64 ``(n,)``: diagonal of ``W^-1`` (ones for Moore–Penrose).
    u0 : numpy.ndarray
        float64 ``(n,)``: null-space task (zeros for none).
    eps : float
        Damping threshold on ``sigma_min`` (0 disables damping).
    lam_max : float
        Damping at ``sigma_min = 0``.
    out : numpy.ndarray
        float64 ``(n,)``, overwritten with ``U``.

    Returns
    -------
    float
        ``sigma_min`` of ``J W^-1/2``; ``-1.0`` if the solve failed (singular
        without damping; ``out`` is then zero).

    Examples
    --------
    >>> import numpy as np
    >>> from uam.ik import resolve_nb
    >>> J = np.array([[1.0, 0, 0, 1], [0, 1.0, 0, 0], [0, 0, 1.0, 0]])
    >>> u = np.empty(4)
    >>> s = resolve_nb(J, np.array([2.0, 0, 0]), np.ones(4), np.zeros(4), 0.0, 0.0, u)
    >>> u
    array([1., 0., 0., 1.])
    """
    n = J.shape[1]
    a00, a01, a02, a11, a12, a22 = _weighted_gram(J, winv, 0.0)
    smin2 = _sym3_min_eig(a00, a01, a02, a11, a12, a22)
    sigma = math.sqrt(smin2) if smin2 > 0.0 else 0.0
    lam2 = 0.0
    if eps > 0.0 and sigma < eps:
        lam2 = lam_max * lam_max * (1.0 - (sigma / eps) ** 2)
    ok, l00, l10, l20, l11, l21, l22, _ = _chol3(a00 + lam2, a01, a02, a11 + lam2, a12, a22 + lam2)
    if not ok:
        out[:] = 0.0
        return -1.0
    r0, r1, r2 = v[0], v[1], v[2]
    for j in range(n):
        r0 -= J[0, j] * u0[j]
        r1 -= J[1, j] * u0[j]
        r2 -= J[2, j] * u0[j]
    y0, y1, y2 = _chol3_solve(l00, l10, l20, l11, l21, l22, r0, r1, r2)
    for j in range(n):
        out[j] = u0[j] + winv[j] * (J[0, j] * y0 + J[1, j] * y1 + J[2, j] * y2)
    return sigma
