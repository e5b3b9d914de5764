r"""Why no quadratic pseudo-state function can prove stability when ``Re(lambda) >= 0``.

With the Caputo inequality ``D^q (x^T P x) <= 2 x^T P D^q x`` (N. Aguila-Camacho,
M. A. Duarte-Mermoud and J. A. Gallegos, "Lyapunov functions for fractional order
systems", Commun. Nonlinear Sci. Numer. Simul. 19(9), 2951-2957, 2014), a
quadratic function ``x^T P x`` proves ``D^q x = A x`` stable when
``A^T P + P A <= -Q < 0``. If ``A v = lambda v`` with ``Re lambda >= 0``, every
symmetric ``P > 0`` gives

.. math:: v^* (A^T P + P A) v = 2 \operatorname{Re}(\lambda)\, v^* P v \ge 0 ,

so ``A^T P + P A`` is not negative definite (and not even negative semidefinite
when ``Re lambda > 0``). Fractional systems can be stable with such eigenvalues
(Matignon only needs ``|arg lambda| > q pi / 2``), the paper's FOPID at
``q = 0.1`` among them: the method cannot serve there, whatever ``P``.
:func:`quadratic_obstruction` finds the eigenvalue with the largest real part,
proves the sign of that real part with the exact root discs of
:mod:`analysis.lyapunov.matignon`, and returns the eigenvector.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["QuadraticObstruction", "quadratic_obstruction"]


@dataclass(frozen=True)
class QuadraticObstruction:
    """The eigenvector argument of :func:`quadratic_obstruction`.

    Parameters
    ----------
    obstructed : bool
        ``True`` if an eigenvalue with ``Re >= 0`` was proved: no quadratic
        pseudo-state function exists.
    eigenvalue : complex
        Eigenvalue of ``A`` with the largest real part.
    re_lower : float
        Rigorous lower bound of its real part (from the exact root disc).
    eigenvector : ndarray of complex
        ``v`` with ``A v = lambda v``, ``max |v_k| = 1``.
    residual : float
        ``|A v - lambda v| / |v|`` (floating point).
    reason : str
        The argument in words.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import quadratic_obstruction
    >>> quadratic_obstruction(np.array([[0.0, 1.0], [-1.0, 0.1]])).obstructed
    True
    """

    obstructed: bool
    eigenvalue: complex
    re_lower: float
    eigenvector: NDArray[np.complex128] = field(repr=False)
    residual: float
    reason: str

    def quadratic_values(self, P: ArrayLike) -> tuple[complex, complex]:
        """Both sides of ``v^*(A^T P + P A) v = 2 Re(lambda) v^* P v`` for one ``P``.

        Parameters
        ----------
        P : array_like
            Real symmetric matrix.

        Returns
        -------
        lhs, rhs : complex
            ``v^*(A^T P + P A) v`` and ``2 Re(lambda) v^* P v`` (equal up to
            rounding; ``>= 0`` for ``P > 0``).

        Examples
        --------
        >>> import numpy as np
        >>> from analysis.lyapunov import quadratic_obstruction
        >>> ob = quadratic_obstruction(np.array([[0.0, 1.0], [-1.0, 0.1]]))
        >>> lhs, rhs = ob.quadratic_values(np.eye(2))
        >>> bool(abs(lhs - rhs) < 1e-12 and lhs.real > 0)
        True
        """
        P = np.asarray(P, dtype=float)
        v = self.eigenvector
        A = self._A
        lhs = v.conj() @ (A.T @ P + P @ A) @ v
        rhs = 2 * self.eigenvalue.real * (v.conj() @ P @ v)
        return complex(lhs), complex(rhs)

    _A: NDArray[np.float64] = field(default=None, repr=False)

    def __str__(self) -> str:
        return self.reason


def quadratic_obstruction(A: ArrayLike) -> QuadraticObstruction:
    """Prove or rule out the eigenvector obstruction to quadratic functions.

    See the module description (Aguila-Camacho, Duarte-Mermoud and Gallegos,
    2014, for the inequality that makes ``A^T P + P A < 0`` the requirement).

    Parameters
    ----------
    A : array_like
        Real square matrix of ``D^q x = A x``.

    Returns
    -------
    QuadraticObstruction
        ``.obstructed``, the eigenvalue, the rigorous bound of its real part and
        the eigenvector.

    Raises
    ------
    TypeError, ValueError
        For a matrix that :func:`lmi_certificate` would reject.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.lyapunov import quadratic_obstruction
    >>> ob = quadratic_obstruction(np.array([[-1.0, 0.0], [0.0, -2.0]]))
    >>> ob.obstructed, ob.eigenvalue
    (False, (-1+0j))
    """
    from .lmi import _check_matrix, _rational_matrix
    from .matignon import _approx_roots, _charpoly, _discs, _squarefree

    A = _check_matrix(A)
    Ar = _rational_matrix(A)
    core = _squarefree(_charpoly(Ar))
    desc = core[::-1]
    best = None
    for digits in (50, 150):
        z = _approx_roots(desc, digits) if len(desc) > 1 else []
        r2 = _discs(desc, z) if z else []
        if r2 is not None:
            k = max(range(len(z)), key=lambda i: (z[i][0], z[i][1]))
            best = (z[k], r2[k])
            break
    if best is None:
        raise ValueError("the eigenvalues of A could not be enclosed (clustered roots)")
    (re, im), rr = best
    lam = complex(float(re), float(im))
    lower = float(re) - float(rr) ** 0.5
    proved_pos = re > 0 and re * re > rr
    proved_zero = rr == 0 and re == 0
    w, V = np.linalg.eig(A)
    k = int(np.argmin(np.abs(w - lam)))
    v = V[:, k] / V[np.argmax(np.abs(V[:, k])), k]
    residual = float(np.linalg.norm(A @ v - lam * v) / np.linalg.norm(v))
    obstructed = bool(proved_pos or proved_zero)
    if proved_pos:
        reason = (f"A has the eigenvalue {lam:.6g} with Re >= {lower:.3g} > 0 (exact disc): for "
                  "every P = P^T > 0, v^*(A^T P + P A)v = 2 Re(lambda) v^*Pv > 0 at its "
                  "eigenvector v, so no quadratic pseudo-state function x^T P x with "
                  "A^T P + P A <= 0 exists (Aguila-Camacho et al. 2014 inequality)")
    elif proved_zero:
        reason = (f"A has the eigenvalue {lam:.6g} on the imaginary axis: v^*(A^T P + P A)v = 0 "
                  "for every P > 0, so A^T P + P A < 0 is impossible")
    else:
        reason = (f"no obstruction: the rightmost eigenvalue {lam:.6g} has Re < 0, so "
                  "A^T P + P A < 0 is solvable (Lyapunov equation)")
    out = QuadraticObstruction(obstructed, lam, lower, v, residual, reason)
    object.__setattr__(out, "_A", A)
    return out
