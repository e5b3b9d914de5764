r"""Inverse velocity kinematics: ``U`` from a task-space velocity ``v``.

Solve ``J(q) U = v`` for the 3 x 7 UAM Jacobian (or any ``m x n`` Jacobian with
``m <= n``):

``method="pinv"`` (the paper's ``J^#``, default)
    ``U = J^# v``, ``J^# = W^-1 J^T (J W^-1 J^T)^-1`` (Moore–Penrose when
    ``W = I``). Raises :class:`SingularJacobianError` when the smallest singular
    value of ``J W^-1/2`` is below ``tol``.
``method="dls"``
    damped least squares, ``J^+ = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1`` with
    ``lambda^2 = lambda_max^2 (1 - (sigma_min / eps)^2)`` when
    ``sigma_min < eps`` and zero otherwise: exact away from singularities,
    bounded velocities at and near them. It never raises on singularity.

An optional secondary task ``u0`` (for example :func:`home_task`) is projected
into the null space: ``U = J^+ v + (I - J^+ J) u0``.

For the full UAM Jacobian the quadrotor block is ``R_z(psi)``, so
``J J^T = I + J_a J_a^T`` (``J_a`` the yaw and arm columns) and
``sigma_min(J) >= 1`` at *every* configuration: the full ``J`` is never
singular. The arm-only sub-Jacobian ``J[:, 4:]`` (or a ``J`` with the
quadrotor heavily weighted) is what becomes singular; see
:doc:`/uam_model`.

The numba kernels :func:`pinv_nb` and :func:`resolve_nb` do the same for
``m = 3`` with an explicit 3x3 Cholesky solve, for use inside jitted simulation
loops (see :mod:`uam.kinematics`); they live in :mod:`uam.ik_kernels`, which
needs nothing of the model, and are re-exported here.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fotf.config import get_default, register_default

from .ik_kernels import pinv_nb, resolve_nb
from .kinematics import UAM, _as_config

__all__ = [
    "IKResult",
    "SingularJacobianError",
    "home_task",
    "pinv_nb",
    "resolve",
    "resolve_nb",
]

register_default("uam.ik.sigma_tol", 1e-6)
register_default("uam.ik.dls_threshold", 0.05)
register_default("uam.ik.dls_lambda_max", 0.05)

METHODS = ("pinv", "dls")


class SingularJacobianError(np.linalg.LinAlgError):
    """``J W^-1/2`` has a singular value below the tolerance.

    Parameters
    ----------
    sigma_min : float
        Smallest singular value found.
    tol : float
        Tolerance it fell below.

    Examples
    --------
    >>> import numpy as np
    >>> from uam.ik import resolve, SingularJacobianError
    >>> try:
    ...     resolve(np.array([[1.0, 0.0], [2.0, 0.0]]), [1.0, 2.0])
    ... except SingularJacobianError as err:
    ...     print(err.sigma_min)
    0.0
    """

    def __init__(self, sigma_min: float, tol: float) -> None:
        self.sigma_min = float(sigma_min)
        self.tol = float(tol)
        super().__init__(
            f"Jacobian is singular: smallest singular value {self.sigma_min:.3g} < tol "
            f"{self.tol:.3g}; use method='dls' or a different configuration"
        )


@dataclass(frozen=True)
class IKResult:
    """Solution of the inverse velocity kinematics and its diagnostics.

    Attributes
    ----------
    u : numpy.ndarray
        The inputs ``U`` (length ``n``).
    sigma_min : float
        Smallest singular value of ``J W^-1/2``.
    manipulability : float
        Yoshikawa's measure ``sqrt(det(J W^-1 J^T))``.
    damping : float
        ``lambda`` used (0 for an undamped solution).
    residual : float
        ``||J u - v||`` (non-zero only when damping was active).
    method : str
        ``"pinv"`` or ``"dls"``.

    Examples
    --------
    >>> from uam.ik import resolve
    >>> r = resolve([[1.0, 0.0, 1.0]], [2.0])
    >>> r.u
    array([1., 0., 1.])
    >>> r.damped
    False
    """

    u: NDArray[np.float64]
    sigma_min: float
    manipulability: float
    damping: float
    residual: float
    method: str

    @property
    def damped(self) -> bool:
        """Whether damping was active (``damping > 0``)."""
        return self.damping > 0.0


def _as_matrix(J: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(J)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"J must hold real numbers, got dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[0] > arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"J must be an m x n matrix with 1 <= m <= n, got shape {arr.shape}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError("J must be finite, got non-finite entries")
    return arr


def _as_vector(x: ArrayLike, name: str, size: int) -> NDArray[np.float64]:
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    arr = arr.astype(float).reshape(-1) if arr.ndim <= 1 else arr
    if arr.shape != (size,):
        raise ValueError(f"{name} must have shape ({size},), got shape {np.shape(x)}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _positive(value: float, name: str, allow_zero: bool = False) -> float:
    if isinstance(value, str | bytes | bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    ok = value >= 0.0 if allow_zero else value > 0.0
    if not (math.isfinite(value) and ok):
        kind = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} must be a {kind} finite number, got {value!r}")
    return value


def _solve(A: NDArray, rhs: NDArray, sigma_min: float, lam: float) -> NDArray:
    try:
        return np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError as err:  # J J^T + lam^2 I singular to working precision
        raise ValueError(
            f"J W^-1 J^T + damping^2 I is singular to working precision (sigma_min of J "
            f"{sigma_min:.3g}, damping {lam:.3g}): the damping is too small for the scale "
            "of J; raise damping/threshold or rescale J"
        ) from err


def resolve(
    J: ArrayLike,
    v: ArrayLike,
    *,
    method: Literal["pinv", "dls"] = "pinv",
    weights: ArrayLike | None = None,
    null_task: ArrayLike | None = None,
    tol: float | None = None,
    threshold: float | None = None,
    damping: float | None = None,
) -> IKResult:
    r"""Resolve a task velocity ``v`` into inputs ``U`` with ``J U = v``.

    Parameters
    ----------
    J : array_like
        Jacobian, shape ``(m, n)`` with ``m <= n`` (the UAM's is ``3 x 7``).
    v : array_like
        Task-space velocity, shape ``(m,)``.
    method : {"pinv", "dls"}, default "pinv"
        Moore–Penrose (weighted) pseudoinverse, or singularity-robust damped
        least squares.
    weights : array_like, optional
        Positive diagonal of the weighting matrix ``W`` (length ``n``); a large
        weight makes that input expensive (Whitney's weighted pseudoinverse).
        Default: all ones.
    null_task : array_like, optional
        Secondary input ``u0`` (length ``n``) projected onto the null space of
        ``J``: ``U = J^+ v + (I - J^+ J) u0``. See :func:`home_task`.
    tol : float, optional
        ``"pinv"`` raises when ``sigma_min < tol``; default
        ``get_default("uam.ik.sigma_tol")`` (1e-6).
    threshold : float, optional
        ``"dls"``: damping starts when ``sigma_min < threshold`` (``eps`` of
        Chiaverini); default ``"uam.ik.dls_threshold"`` (0.05).
    damping : float, optional
        ``"dls"``: the largest damping ``lambda_max``, reached at
        ``sigma_min = 0``; default ``"uam.ik.dls_lambda_max"`` (0.05).

    Returns
    -------
    IKResult
        ``u`` and the diagnostics ``sigma_min``, ``manipulability``,
        ``damping`` (``damped``) and ``residual``.

    Raises
    ------
    SingularJacobianError
        ``method="pinv"`` and ``sigma_min(J W^-1/2) < tol``.
    ValueError
        For arrays of the wrong shape or with non-finite entries, or `J` and
        `v` so large that the manipulability or the inputs overflow a float.

    Notes
    -----
    Weighted pseudoinverse ``J^#_W = W^-1 J^T (J W^-1 J^T)^-1`` (Whitney,
    "Resolved motion rate control of manipulators and human prostheses",
    IEEE Trans. Man-Machine Systems, 1969); it minimises ``U^T W U`` subject
    to ``J U = v``. Damped least squares with the singular-value-dependent
    damping ``lambda^2 = (1 - (sigma_min/eps)^2) lambda_max^2`` below ``eps``
    (Nakamura and Hanafusa, "Inverse kinematic solutions with singularity
    robustness for robot manipulator control", ASME J. Dyn. Syst. Meas.
    Control, 1986; Chiaverini, "Singularity-robust task-priority redundancy
    resolution for real-time kinematic control of robot manipulators", IEEE
    Trans. Robot. Autom., 1997). Null-space projection of a secondary task
    (Liégeois, "Automatic supervisory control of the configuration and
    behavior of multibody mechanisms", IEEE Trans. SMC, 1977).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM
    >>> from uam.ik import resolve
    >>> model = UAM()
    >>> J = model.jacobian(model.qh)
    >>> r = resolve(J, [0.1, 0.0, 0.0])
    >>> bool(np.allclose(J @ r.u, [0.1, 0.0, 0.0]))
    True
    >>> r.sigma_min >= 1.0   # the full UAM Jacobian is never singular
    True

    Near an arm singularity (arm-only sub-Jacobian, stretched arm), DLS keeps
    the velocities bounded:

    >>> Ja = UAM(convention="geometric").jacobian(np.zeros(7))[:, 4:]
    >>> r = resolve(Ja, [0.0, 0.0, 0.1], method="dls")
    >>> r.damped, bool(np.all(np.abs(r.u) < 10))
    (True, True)
    """
    Ja = _as_matrix(J)
    m, n = Ja.shape
    va = _as_vector(v, "v", m)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if weights is None:
        winv = np.ones(n)
    else:
        w = _as_vector(weights, "weights", n)
        if np.any(w <= 0):
            raise ValueError(f"weights must all be positive, got {w.tolist()}")
        winv = 1.0 / w
    u0 = None if null_task is None else _as_vector(null_task, "null_task", n)

    Jw = Ja * np.sqrt(winv)  # J W^-1/2
    sing = np.linalg.svd(Jw, compute_uv=False)
    sigma_min = float(sing[-1])
    with np.errstate(over="ignore"):
        manip = float(np.prod(sing))
    if not math.isfinite(manip):
        raise ValueError(
            f"J is too large: its manipulability (product of singular values, largest "
            f"{sing[0]:.3g}) overflows a float; rescale the task"
        )
    lam = 0.0
    if method == "pinv":
        tol = _positive(get_default("uam.ik.sigma_tol", tol), "tol", allow_zero=True)
        if sigma_min < tol or sigma_min == 0.0:
            raise SingularJacobianError(sigma_min, tol)
    else:
        eps = _positive(get_default("uam.ik.dls_threshold", threshold), "threshold")
        lam_max = _positive(get_default("uam.ik.dls_lambda_max", damping), "damping")
        if sigma_min < eps:
            lam = lam_max * math.sqrt(1.0 - (sigma_min / eps) ** 2)
    with np.errstate(over="ignore", invalid="ignore"):  # overflow refused below
        A = (Ja * winv) @ Ja.T + lam**2 * np.eye(m)
        rhs = va if u0 is None else va - Ja @ u0
        y = _solve(A, rhs, sigma_min, lam) if np.all(np.isfinite(A)) else np.full(m, np.nan)
        u = winv * (Ja.T @ y)
        if u0 is not None:
            u = u + u0
        r = Ja @ u - va
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(r))):
        raise ValueError(
            f"J and v are too large: the resolved inputs overflow a float (max |J| = "
            f"{np.max(np.abs(Ja)):.3g}, max |v| = {np.max(np.abs(va)):.3g}); rescale the task"
        )
    scale = float(np.max(np.abs(r)))  # an overflow-safe 2-norm
    residual = scale * float(np.linalg.norm(r / scale)) if scale > 0 else 0.0
    return IKResult(u, sigma_min, manip, lam, residual, method)


def home_task(
    model: UAM,
    q: ArrayLike,
    *,
    gain: float = 1.0,
    q_home: ArrayLike | None = None,
    joints: Sequence[int] = (4, 5, 6),
) -> NDArray[np.float64]:
    r"""Secondary input that pulls chosen joints toward a home pose.

    ``qdot0_k = gain (q_home_k - q_k)`` for ``k`` in ``joints`` (zero
    otherwise), mapped to inputs with ``U0 = T(q)^-1 qdot0``
    (:meth:`UAM.rate_to_input`). Passed as ``null_task`` to :func:`resolve`,
    it moves the arm toward ``q_home`` without disturbing the end effector;
    it is the negative gradient of ``gain/2 ||q - q_home||^2`` over the chosen
    joints (Liégeois, IEEE Trans. SMC, 1977). Angles are not wrapped.

    Parameters
    ----------
    model : UAM
        The model (for ``T(q)`` and the default home pose ``model.qh``).
    q : array_like
        Current configuration, shape ``(7,)``.
    gain : float, default 1.0
        Positive gain ``k0`` (1/s).
    q_home : array_like, optional
        Target configuration; default ``model.qh``.
    joints : sequence of int, default (4, 5, 6)
        Indices of ``q`` to pull (default: the arm joints ``theta1..theta3``).

    Returns
    -------
    numpy.ndarray
        ``U0``, shape ``(7,)``.

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM
    >>> from uam.ik import home_task
    >>> model = UAM()
    >>> home_task(model, model.qz, gain=2.0)
    array([0.        , 0.        , 0.        , 0.        , 0.        ,
           1.57079633, 1.57079633])
    """
    if not isinstance(model, UAM):
        raise TypeError(f"model must be a UAM, got {type(model).__name__}")
    qa = _as_config(q)
    if qa.ndim != 1:
        raise ValueError(f"q must have shape (7,), got shape {qa.shape}")
    qh = model.qh if q_home is None else _as_config(q_home, "q_home")
    if qh.ndim != 1:
        raise ValueError(f"q_home must have shape (7,), got shape {qh.shape}")
    gain = _positive(gain, "gain")
    idx = list(joints) if isinstance(joints, Iterable) and not isinstance(joints, str) else []
    if not idx or any(
        isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < 7 for k in idx
    ):
        raise ValueError(f"joints must be a non-empty sequence of indices in 0..6, got {joints!r}")
    qdot = np.zeros(7)
    qdot[idx] = gain * (qh[idx] - qa[idx])
    return model.rate_to_input(qa, qdot)
