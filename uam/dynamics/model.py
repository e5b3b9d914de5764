r"""The coupled quadrotor-arm model: ``M(q) qddot + bias(q, qdot) = B(q) w``.

Generalised coordinates (:data:`Q_NAMES`)::

    q = [x, y, z, phi, theta, psi, theta1, theta2, theta3]

the vehicle's centre of mass in the world frame (m), its roll, pitch and yaw
(body-fixed z-y-x Euler angles, ``R = R_z(psi) R_y(theta) R_x(phi)``) and the
three joint angles (rad); ``qdot`` are their time derivatives (so the rates of
the Euler angles, not the body angular velocity). Inputs (:data:`INPUT_NAMES`)::

    w = [T, tau_x, tau_y, tau_z, tau_1, tau_2, tau_3]

the total rotor thrust along the body ``z`` axis (N), the rotors' torque on the
vehicle in the body frame (N m) and the joint motor torques (N m). The
equations are derived once by :mod:`uam.dynamics.derivation` (Kane's method)
and evaluated by the numba kernels it generated.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .derivation import INPUT_NAMES, Q_NAMES
from .params import DynamicParams

__all__ = ["DynamicKernels", "DynamicUAM", "StateOutOfRangeError"]

_NQ = len(Q_NAMES)
_NW = len(INPUT_NAMES)


class StateOutOfRangeError(ValueError):
    """A state outside the model's validity (tilt past ``max_tilt``, a joint past its limit).

    Attributes
    ----------
    reason : str
        Which coordinate left its range, and the range.
    """

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def _vector(value: ArrayLike, name: str, n: int) -> NDArray[np.float64]:
    """A finite float array of shape (n,)."""
    if isinstance(value, str):
        raise TypeError(f"{name} must be an array of {n} real numbers, got the string {value!r}")
    arr = np.asarray(value)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    if arr.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got shape {arr.shape}")
    arr = np.ascontiguousarray(arr, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


@dataclass(frozen=True)
class DynamicKernels:
    """The generated numba kernels and the parameter vector they take.

    Attributes
    ----------
    mass_matrix : numba dispatcher
        ``mass_matrix(q, p, out)``: writes ``M`` ``(9, 9)``.
    bias : numba dispatcher
        ``bias(q, qd, p, out)``: writes ``bias`` ``(9,)``.
    input_map : numba dispatcher
        ``input_map(q, p, out)``: writes ``B`` ``(9, 7)``.
    energy : numba dispatcher
        ``energy(q, qd, p, out)``: writes kinetic and potential energy ``(2,)``.
    end_effector : numba dispatcher
        ``end_effector(q, p, out)``: writes the end-effector position ``(3,)``.
    p : numpy.ndarray
        :meth:`DynamicParams.as_array` of the model: a writable copy, the argument
        type the compiled loop passes too (numba compiles one version of a kernel
        per argument type; a read-only vector would compile each kernel again,
        about 10 s).
    """

    mass_matrix: Any
    bias: Any
    input_map: Any
    energy: Any
    end_effector: Any
    p: NDArray[np.float64]


@functools.cache
def _generated() -> Any:
    from . import _generated as gen

    return gen


class DynamicUAM:
    r"""Rigid-body model of a quadrotor carrying a 3-DOF arm.

    Parameters
    ----------
    params : DynamicParams, optional
        Masses, inertias, lengths and limits; default ``DynamicParams()``.

    Attributes
    ----------
    params : DynamicParams
        The parameters.
    n : int
        Number of generalised coordinates, 9.
    n_inputs : int
        Number of inputs, 7.

    Notes
    -----
    ``M(q) qddot + bias(q, qdot) = B(q) w`` with ``bias`` the Coriolis,
    centrifugal and gravity terms and ``B`` the input map (thrust along the
    body axis, body torques through the Euler-rate Jacobian, joint torques
    directly; the joint torques' reaction on the vehicle is part of ``M`` and
    ``bias``, since ``theta_i`` are relative angles). The bodies, frames and
    loads are listed in :mod:`uam.dynamics.derivation`; the equations come
    from Kane's method (Kane and Levinson, *Dynamics: Theory and
    Applications*, 1985) through ``sympy.physics.mechanics``. A linear drag on
    the vehicle (``params.drag``, zero by default) enters
    :meth:`forward_dynamics` as :meth:`drag_force`; there is no aerodynamic
    interaction between arm and rotors.

    Examples
    --------
    >>> import numpy as np
    >>> from uam.dynamics import DynamicUAM
    >>> model = DynamicUAM()
    >>> q, qdot = model.q_home, np.zeros(9)
    >>> M = model.mass_matrix(q)
    >>> bool(np.allclose(M, M.T)), round(float(M[0, 0]), 3)
    (True, 1.725)

    Hover: the thrust that cancels gravity on ``z`` is the total weight.

    >>> w = model.hover_input(q)
    >>> round(float(w[0]), 3)
    16.916
    >>> bool(np.allclose(model.forward_dynamics(q, qdot, w)[:6], 0.0, atol=1e-12))
    True
    """

    n: int = _NQ
    n_inputs: int = _NW

    def __init__(self, params: DynamicParams | None = None) -> None:
        if params is None:
            params = DynamicParams()
        if not isinstance(params, DynamicParams):
            raise TypeError(f"params must be a DynamicParams, got {type(params).__name__}")
        self._params = params
        self._p = params.as_array()
        self._p.setflags(write=False)
        self._pl = self._p.tolist()  # the generated Python code is fastest on floats
        self._gen = _generated()

    @property
    def params(self) -> DynamicParams:
        """The parameters (:class:`DynamicParams`)."""
        return self._params

    @property
    def q_home(self) -> NDArray[np.float64]:
        """Level hover at the origin, the arm bent: ``theta2 = theta3 = pi/4``."""
        q = np.zeros(_NQ)
        q[7] = q[8] = math.pi / 4
        return q

    def __repr__(self) -> str:
        return f"DynamicUAM({self._params!r})"

    def mass_matrix(self, q: ArrayLike) -> NDArray[np.float64]:
        """Mass matrix ``M(q)``, symmetric positive definite.

        Parameters
        ----------
        q : array_like
            Generalised coordinates, shape ``(9,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(9, 9)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> M = DynamicUAM().mass_matrix(np.zeros(9))
        >>> bool(np.all(np.linalg.eigvalsh(M) > 0))
        True
        """
        out = np.empty((_NQ, _NQ))
        return self._gen.mass_matrix(_vector(q, "q", _NQ).tolist(), self._pl, out)

    def bias(self, q: ArrayLike, qdot: ArrayLike) -> NDArray[np.float64]:
        """Coriolis, centrifugal and gravity terms: ``M qddot + bias = B w``.

        Parameters
        ----------
        q, qdot : array_like
            Generalised coordinates and their rates, shape ``(9,)`` each.

        Returns
        -------
        numpy.ndarray
            Shape ``(9,)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> b = model.bias(np.zeros(9), np.zeros(9))
        >>> bool(round(b[2], 4) == round(model.params.hover_thrust, 4))
        True
        """
        out = np.empty(_NQ)
        return self._gen.bias(_vector(q, "q", _NQ).tolist(),
                              _vector(qdot, "qdot", _NQ).tolist(), self._pl, out)

    def gravity(self, q: ArrayLike) -> NDArray[np.float64]:
        """Gravity terms, ``bias(q, 0)`` (the gradient of the potential energy).

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(9,)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> g = DynamicUAM().gravity(np.zeros(9))
        >>> float(g[0]), float(g[1])
        (0.0, 0.0)
        """
        return self.bias(q, np.zeros(_NQ))

    def input_map(self, q: ArrayLike) -> NDArray[np.float64]:
        r"""Input map ``B(q)``: the generalised forces of ``w`` are ``B(q) w``.

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(9, 7)``: column 0 is the body ``z`` axis in the world frame
            (rows 0-2), columns 1-3 the transposed Euler-rate Jacobian (rows
            3-5), columns 4-6 the identity (rows 6-8).

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> B = DynamicUAM().input_map(np.zeros(9))
        >>> B[:3, 0], B[6:, 4:].diagonal()
        (array([0., 0., 1.]), array([1., 1., 1.]))
        """
        out = np.empty((_NQ, _NW))
        return self._gen.input_map(_vector(q, "q", _NQ).tolist(), self._pl, out)

    def _energies(self, q: ArrayLike, qdot: ArrayLike) -> NDArray[np.float64]:
        out = np.empty(2)
        return self._gen.energy(_vector(q, "q", _NQ).tolist(),
                                _vector(qdot, "qdot", _NQ).tolist(), self._pl, out)

    def energy(self, q: ArrayLike, qdot: ArrayLike) -> float:
        """Total mechanical energy: kinetic plus gravitational (zero at ``z = 0``), J.

        Parameters
        ----------
        q, qdot : array_like
            Shape ``(9,)`` each.

        Returns
        -------
        float

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> qdot = np.zeros(9)
        >>> qdot[0] = 2.0
        >>> round(model.energy(np.zeros(9), qdot) - model.energy(np.zeros(9), np.zeros(9)), 6)
        3.45
        """
        return float(self._energies(q, qdot).sum())

    def kinetic_energy(self, q: ArrayLike, qdot: ArrayLike) -> float:
        """Kinetic energy ``qdot^T M(q) qdot / 2`` (J).

        Parameters
        ----------
        q, qdot : array_like
            Shape ``(9,)`` each.

        Returns
        -------
        float

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> DynamicUAM().kinetic_energy(np.zeros(9), np.zeros(9))
        0.0
        """
        return float(self._energies(q, qdot)[0])

    def potential_energy(self, q: ArrayLike) -> float:
        """Gravitational potential energy, zero with every centre of mass at ``z = 0`` (J).

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Returns
        -------
        float

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> q = np.zeros(9)
        >>> q[2] = 1.0
        >>> dv = model.potential_energy(q) - model.potential_energy(np.zeros(9))
        >>> round(dv, 6) == round(model.params.hover_thrust, 6)
        True
        """
        return float(self._energies(q, np.zeros(_NQ))[1])

    def drag_force(self, q: ArrayLike, qdot: ArrayLike) -> NDArray[np.float64]:
        """Generalised force of the vehicle's linear drag, ``[-R D R^T pdot, 0]``.

        Parameters
        ----------
        q, qdot : array_like
            Shape ``(9,)`` each.

        Returns
        -------
        numpy.ndarray
            Shape ``(9,)``; zero with the default ``params.drag``. Its power
            ``qdot @ drag_force`` is never positive.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicParams, DynamicUAM
        >>> model = DynamicUAM(DynamicParams(drag=(0.3, 0.3, 0.1)))
        >>> qdot = np.zeros(9)
        >>> qdot[0] = 2.0
        >>> model.drag_force(np.zeros(9), qdot)[:3]
        array([-0.6, -0. , -0. ])
        """
        q = _vector(q, "q", _NQ)
        qdot = _vector(qdot, "qdot", _NQ)
        out = np.zeros(_NQ)
        if any(self._params.drag):
            phi, theta, psi = q[3:6]
            c, s = np.cos([phi, theta, psi]), np.sin([phi, theta, psi])
            R = (np.array([[c[2], -s[2], 0.0], [s[2], c[2], 0.0], [0.0, 0.0, 1.0]])
                 @ np.array([[c[1], 0.0, s[1]], [0.0, 1.0, 0.0], [-s[1], 0.0, c[1]]])
                 @ np.array([[1.0, 0.0, 0.0], [0.0, c[0], -s[0]], [0.0, s[0], c[0]]]))
            out[:3] = -R @ (np.asarray(self._params.drag) * (R.T @ qdot[:3]))
        return out

    def forward_dynamics(self, q: ArrayLike, qdot: ArrayLike,
                         w: ArrayLike) -> NDArray[np.float64]:
        """Accelerations ``qddot = M^-1 (B w + drag_force - bias)``.

        Parameters
        ----------
        q, qdot : array_like
            Shape ``(9,)`` each.
        w : array_like
            Inputs ``[T, tau_x, tau_y, tau_z, tau_1, tau_2, tau_3]``, shape ``(7,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(9,)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> qdd = DynamicUAM().forward_dynamics(np.zeros(9), np.zeros(9), np.zeros(7))
        >>> round(float(qdd[2]), 5)
        -9.80665
        """
        w = _vector(w, "w", _NW)
        M = self.mass_matrix(q)
        rhs = self.input_map(q) @ w + self.drag_force(q, qdot) - self.bias(q, qdot)
        return np.linalg.solve(M, rhs)

    def inverse_dynamics(self, q: ArrayLike, qdot: ArrayLike,
                         qddot: ArrayLike) -> NDArray[np.float64]:
        """Generalised forces ``M(q) qddot + bias(q, qdot)`` that produce `qddot`.

        Parameters
        ----------
        q, qdot, qddot : array_like
            Shape ``(9,)`` each.

        Returns
        -------
        numpy.ndarray
            Shape ``(9,)``; equal to ``B(q) w`` for the inputs ``w`` that produce
            `qddot` (if any: the vehicle is underactuated).

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> tau = model.inverse_dynamics(np.zeros(9), np.zeros(9), np.zeros(9))
        >>> bool(np.allclose(tau, model.gravity(np.zeros(9))))
        True
        """
        return self.mass_matrix(q) @ _vector(qddot, "qddot", _NQ) + self.bias(q, qdot)

    def hover_input(self, q: ArrayLike) -> NDArray[np.float64]:
        """Inputs that hold the system still at `q` with level vehicle: thrust and joint torques.

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``, roll and pitch zero.

        Returns
        -------
        numpy.ndarray
            ``w`` of shape ``(7,)``: ``T`` the weight of the whole system, body
            torques and joint torques that cancel the arm's gravity torques.

        Raises
        ------
        ValueError
            If the roll or pitch is not zero.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> w = model.hover_input(model.q_home)
        >>> bool(np.allclose(model.input_map(model.q_home) @ w, model.gravity(model.q_home)))
        True
        """
        q = _vector(q, "q", _NQ)
        if q[3] != 0.0 or q[4] != 0.0:
            raise ValueError(f"hover_input needs zero roll and pitch, got phi={q[3]!r}, "
                             f"theta={q[4]!r}")
        # level: B has the rows [0 0 1 | 0], [0 | I] (torques) and [0 | I] (joints), and
        # gravity has no x, y or yaw component, so B w = gravity is solved exactly
        g = self.gravity(q)
        return np.concatenate([[g[2]], g[3:5], [g[5]], g[6:]])

    def end_effector(self, q: ArrayLike) -> NDArray[np.float64]:
        """Position of the end effector in the world frame (m).

        At zero roll and pitch it is the ``"geometric"`` convention of
        :class:`uam.UAM` at ``[x, y, z, psi, theta1, theta2, theta3]``.

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> q = model.q_home
        >>> bool(np.allclose(model.end_effector(q),
        ...                  UAM(convention="geometric").fkine(model.kinematic_config(q))))
        True
        """
        out = np.empty(3)
        return self._gen.end_effector(_vector(q, "q", _NQ).tolist(), self._pl, out)

    @staticmethod
    def kinematic_config(q: ArrayLike) -> NDArray[np.float64]:
        """The kinematic model's configuration ``[x, y, z, psi, theta1, theta2, theta3]``.

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(7,)`` (roll and pitch dropped).

        Examples
        --------
        >>> from uam.dynamics import DynamicUAM
        >>> DynamicUAM.kinematic_config(range(9))
        array([0., 1., 2., 5., 6., 7., 8.])
        """
        q = _vector(q, "q", _NQ)
        return q[[0, 1, 2, 5, 6, 7, 8]]

    def rotor_thrusts(self, w: ArrayLike) -> NDArray[np.float64]:
        """Rotor thrusts ``f = A^-1 [T, tau_x, tau_y, tau_z]`` (:meth:`DynamicParams.mixer`).

        Parameters
        ----------
        w : array_like
            Inputs, shape ``(7,)`` (the joint torques are not used).

        Returns
        -------
        numpy.ndarray
            Shape ``(4,)``, N; compare with ``thrust_min``/``thrust_max``
            (:meth:`input_feasible`).

        Examples
        --------
        >>> from uam.dynamics import DynamicUAM
        >>> DynamicUAM().rotor_thrusts([20.0, 0, 0, 0, 0, 0, 0])
        array([5., 5., 5., 5.])
        """
        w = _vector(w, "w", _NW)
        return np.linalg.solve(self._params.mixer(), w[:4])

    def input_feasible(self, w: ArrayLike) -> bool:
        """Whether every rotor thrust and joint torque of `w` is within its limits.

        Parameters
        ----------
        w : array_like
            Inputs, shape ``(7,)``.

        Returns
        -------
        bool

        Examples
        --------
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> model.input_feasible([20.0, 0, 0, 0, 0, 0, 0])
        True
        >>> model.input_feasible([20.0, 0, 0, 0, 2.0, 0, 0])
        False
        """
        w = _vector(w, "w", _NW)
        p = self._params
        f = self.rotor_thrusts(w)
        return bool(np.all(f >= p.thrust_min) and np.all(f <= p.thrust_max)
                    and np.all(np.abs(w[4:]) <= np.asarray(p.joint_torque_max)))

    def check_state(self, q: ArrayLike) -> None:
        """Refuse a configuration outside the model's validity.

        Parameters
        ----------
        q : array_like
            Shape ``(9,)``.

        Raises
        ------
        StateOutOfRangeError
            If ``|phi|`` or ``|theta|`` exceeds ``params.max_tilt`` (the vehicle
            flips; the Euler angles are singular at ``|theta| = pi/2``) or a
            joint is outside ``params.joint_limits``; the message names it.

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> model.check_state(model.q_home)
        >>> q = model.q_home
        >>> q[4] = 1.3
        >>> model.check_state(q)
        Traceback (most recent call last):
        ...
        uam.dynamics.model.StateOutOfRangeError: theta = 1.3 rad is past max_tilt = 1 rad
        """
        q = _vector(q, "q", _NQ)
        p = self._params
        for k in (3, 4):
            if abs(q[k]) > p.max_tilt:
                raise StateOutOfRangeError(
                    f"{Q_NAMES[k]} = {q[k]:.6g} rad is past max_tilt = {p.max_tilt:.6g} rad")
        for i, (lo, hi) in enumerate(p.joint_limits):
            if not lo <= q[6 + i] <= hi:
                raise StateOutOfRangeError(
                    f"{Q_NAMES[6 + i]} = {q[6 + i]:.6g} rad is outside its joint limits "
                    f"[{lo:.6g}, {hi:.6g}] rad")

    def compiled_kernels(self) -> DynamicKernels:
        """The numba kernels and this model's parameter vector, for compiled loops.

        Each kernel compiles on its first call (tens of seconds for the mass
        matrix and the bias) and is then cached on disk by numba.

        Returns
        -------
        DynamicKernels

        Examples
        --------
        >>> import numpy as np
        >>> from uam.dynamics import DynamicUAM
        >>> model = DynamicUAM()
        >>> k = model.compiled_kernels()
        >>> h = np.empty(3)
        >>> _ = k.end_effector(model.q_home, k.p, h)
        >>> bool(np.allclose(h, model.end_effector(model.q_home), rtol=1e-15, atol=1e-16))
        True
        """
        g = self._gen
        return DynamicKernels(g.mass_matrix_nb, g.bias_nb, g.input_map_nb, g.energy_nb,
                              g.end_effector_nb, np.array(self._p))

    def symbolic(self) -> Any:
        """The symbolic derivation (:func:`uam.dynamics.derivation.symbolic_dynamics`).

        Runs Kane's method on first call (about 40 s; cached in memory).

        Returns
        -------
        SymbolicDynamics
        """
        from .derivation import symbolic_dynamics

        return symbolic_dynamics()
