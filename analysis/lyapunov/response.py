r"""Lyapunov functions along solutions: the PID's ``V(t)`` and ``x^T P x`` of a pseudo-state.

* :func:`pid_lyapunov_values` evaluates the paper's PID candidate
  ``V = |e|^2/2 + k_i |z|^2 / (2 (1 + k_d))`` on a sampled error, with
  ``z = int e dt`` by the trapezoidal rule (second order in the step).
* :func:`pseudo_state_response` solves ``D^q x = A x``, ``x(0) = x0`` (Caputo) in
  closed form, ``x(t) = E_q(A t^q) x0`` (I. Podlubny, *Fractional Differential
  Equations*, 1999, sec. 4.1), through the eigen-decomposition
  ``A = V diag(lambda) V^-1``: ``x(t) = V diag(E_q(lambda_k t^q)) V^-1 x0`` with
  :func:`fotf.mittag_leffler`. The decomposition's conditioning is returned; a
  defective (non-diagonalisable) ``A`` is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PseudoStateResponse", "pid_lyapunov_values", "pseudo_state_response"]


def pid_lyapunov_values(
    timepts: ArrayLike, e: ArrayLike, gains: dict | None = None
) -> NDArray[np.float64]:
    """The paper's PID Lyapunov function (its eq. 10) along a sampled error.

    Parameters
    ----------
    timepts : array_like
        Increasing sample times ``(N,)``.
    e : array_like
        Tracking error ``(N,)`` or ``(N, m)`` (one column per axis).
    gains : dict, optional
        ``ki``, ``kd`` (default :data:`uam.paper.GAINS`).

    Returns
    -------
    ndarray
        ``V(t)``, shape ``(N,)``.

    Raises
    ------
    ValueError
        If the shapes disagree or `timepts` is not increasing.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import pid_lyapunov_values
    >>> t = np.linspace(0.0, 1.0, 3)
    >>> pid_lyapunov_values(t, np.ones(3), {"ki": 2.0, "kd": 1.0})   # z = t, V = (1 + t^2)/2
    array([0.5  , 0.625, 1.   ])
    """
    from uam.paper import GAINS

    g = dict(GAINS)
    g.update(gains or {})
    t = np.asarray(timepts, dtype=float)
    err = np.asarray(e, dtype=float)
    err = err[:, None] if err.ndim == 1 else err
    if t.ndim != 1 or err.ndim != 2 or err.shape[0] != t.size:
        raise ValueError(f"timepts (N,) and e (N,) or (N, m) must agree, got {t.shape} "
                         f"and {np.shape(e)}")
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError("timepts must be increasing with at least 2 samples")
    dt = np.diff(t)[:, None]
    z = np.vstack([np.zeros((1, err.shape[1])), np.cumsum(0.5 * dt * (err[1:] + err[:-1]),
                                                           axis=0)])
    return 0.5 * np.sum(err**2, axis=1) + g["ki"] / (2 * (1 + g["kd"])) * np.sum(z**2, axis=1)


@dataclass(frozen=True)
class PseudoStateResponse:
    """Solution of ``D^q x = A x`` from :func:`pseudo_state_response`.

    Parameters
    ----------
    t : ndarray
        Times ``(N,)``.
    x : ndarray
        States ``(n, N)``.
    q : float
        The order.
    eig_condition : float
        Condition number of the eigenvector matrix (error amplification).

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import pseudo_state_response
    >>> r = pseudo_state_response([[-1.0]], 1.0, [1.0], [0.0, 1.0])
    >>> np.allclose(r.x[0], np.exp([0.0, -1.0]))
    True
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    q: float
    eig_condition: float

    def quadratic(self, P: ArrayLike) -> NDArray[np.float64]:
        """``x(t)^T P x(t)`` along the solution.

        Parameters
        ----------
        P : array_like
            Symmetric ``(n, n)`` matrix.

        Returns
        -------
        ndarray
            Shape ``(N,)``.

        Examples
        --------
        >>> import numpy as np
        >>> from analysis.lyapunov import pseudo_state_response
        >>> r = pseudo_state_response([[-1.0]], 1.0, [2.0], [0.0])
        >>> r.quadratic([[1.0]])
        array([4.])
        """
        P = np.asarray(P, dtype=float)
        return np.einsum("it,ij,jt->t", self.x, P, self.x)


def pseudo_state_response(
    A: ArrayLike, q: float, x0: ArrayLike, timepts: ArrayLike
) -> PseudoStateResponse:
    """Closed-form solution ``x(t) = E_q(A t^q) x0`` of ``D^q x = A x``.

    Parameters
    ----------
    A : array_like
        Real diagonalisable ``(n, n)`` matrix.
    q : float
        Order, ``0 < q < 2`` (``x'(0) = 0`` for ``q > 1``).
    x0 : array_like
        Initial state ``(n,)``.
    timepts : array_like
        Times ``>= 0``.

    Returns
    -------
    PseudoStateResponse
        ``.t``, ``.x`` and the eigenvector conditioning.

    Raises
    ------
    ValueError
        If the sizes disagree, `q` is outside ``(0, 2)``, a time is negative or
        ``A`` is numerically defective (eigenvector condition above ``1e12``).

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import pseudo_state_response
    >>> r = pseudo_state_response([[0.0, 1.0], [-1.0, 0.0]], 1.0, [1.0, 0.0], [np.pi / 2])
    >>> np.round(r.x[:, 0], 12) + 0.0
    array([ 0., -1.])
    """
    from fotf import mittag_leffler

    from .lmi import _check_matrix, _check_order

    A = _check_matrix(A)
    q = _check_order(q)
    x0 = np.asarray(x0, dtype=float).ravel()
    t = np.asarray(timepts, dtype=float).ravel()
    if x0.size != A.shape[0]:
        raise ValueError(f"x0 must have {A.shape[0]} entries, got {x0.size}")
    if np.any(t < 0) or not np.all(np.isfinite(t)):
        raise ValueError("timepts must be finite and >= 0")
    lam, V = np.linalg.eig(A)
    cond = float(np.linalg.cond(V))
    if cond > 1e12:
        raise ValueError(f"A is (numerically) defective: eigenvector condition {cond:.2g}")
    c = np.linalg.solve(V, x0.astype(complex))
    E = np.stack([mittag_leffler(lk * t**q + 0j, q) for lk in lam])  # (n, N)
    x = (V @ (c[:, None] * E)).real
    return PseudoStateResponse(t, x, q, cond)
