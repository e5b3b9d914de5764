r"""Kinematic model of the aerial manipulator: ``h = fkine(q)``, ``hdot = J(q) U``.

Configuration and input (eq. 1–3 of Andaluz et al.)::

    q = [xE, yE, zE, psi, theta1, theta2, theta3]            (positions, rad)
    U = [Vx, Vy, Vz, psidot, theta1dot, theta2dot, theta3dot]

``V = [Vx, Vy, Vz]`` are *body-frame* velocities of the quadrotor (eq. 1), so the
configuration rates are ``qdot = T(q) U`` with ``T(q) = blkdiag(R_z(psi), I_4)``,
and the Jacobian is ``J(q) = dh/dq(q) T(q)``, so that ``hdot = J(q) U``.
The arm turns in the world frame by ``theta_a = theta1 + psi`` (§2.3).

Two conventions for the forward kinematics ``h``:

``"paper"``
    eq. (2) and §2.3 exactly as printed, including the height
    ``z_e = -l1 sin(theta1) - l2 sin(theta2) + l3 sin(theta2 + theta3)``.
``"geometric"``
    a consistent arm: link 1 lies on the vertical joint-1 axis (a constant
    offset ``-l1``), links 2 and 3 form a planar two-link arm in the vertical
    plane at azimuth ``theta_a``,
    ``z_e = -l1 - l2 sin(theta2) - l3 sin(theta2 + theta3)``.

Both are written once as sympy expressions; the Jacobian is *derived* from them
with sympy (never typed in), and numeric code is generated from the expressions
(common-subexpression eliminated) once per convention and cached.

Fast kernels (numba)
--------------------
:func:`compiled_kernels` returns a :class:`UAMKernels` of numba-jitted functions
with the model's link lengths baked in, callable from Python or from other
``numba.njit`` code, none of which allocate:

``fkine(q, out)``
    ``q`` float64 ``(7,)``, writes ``h`` into ``out`` ``(3,)``.
``jacobian(q, out)``
    writes ``J(q)`` into ``out`` ``(3, 7)`` (C-contiguous float64).
``pinv(J, winv, lam2, out) -> float``
    :func:`uam.ik.pinv_nb`: damped, weighted pseudoinverse
    ``out = W^-1 J^T (J W^-1 J^T + lam2 I)^-1`` of a ``3 x n`` ``J`` (``winv``
    is the diagonal of ``W^-1``; ``winv = 1``, ``lam2 = 0`` is the Moore–Penrose
    ``J^#``), by an explicit 3x3 Cholesky solve. Returns the smallest Cholesky
    pivot divided by the largest diagonal entry (a cheap conditioning figure),
    or ``-1.0`` when ``J W^-1 J^T + lam2 I`` is not positive definite.
``resolve(J, v, winv, u0, eps, lam_max, out) -> float``
    :func:`uam.ik.resolve_nb`: ``out = J^+ v + (I - J^+ J) u0`` with the
    singularity-robust damping of :func:`uam.ik.resolve` (``eps = 0`` disables
    damping); returns the smallest singular value of ``J W^-1/2``, or ``-1.0``
    when the undamped solve fails.

Examples
--------
>>> import numpy as np
>>> from uam import UAM
>>> model = UAM()
>>> k = model.compiled_kernels()
>>> J = np.empty((3, 7))
>>> k.jacobian(model.qh, J)
>>> bool(np.allclose(J, model.jacobian(model.qh)))
True
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .params import UAMParams

__all__ = [
    "CONVENTIONS",
    "INPUT_NAMES",
    "Q_NAMES",
    "UAM",
    "SymbolicUAM",
    "UAMKernels",
    "compiled_kernels",
    "generated_source",
    "symbolic_model",
]

#: the forward-kinematics conventions understood by :class:`UAM`
CONVENTIONS = ("paper", "geometric")
#: names of the configuration coordinates, in order
Q_NAMES = ("xE", "yE", "zE", "psi", "theta1", "theta2", "theta3")
#: names of the inputs (velocities), in order
INPUT_NAMES = ("Vx", "Vy", "Vz", "psidot", "theta1dot", "theta2dot", "theta3dot")

Convention = Literal["paper", "geometric"]


def _check_convention(convention: Any) -> str:
    if not isinstance(convention, str) or convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {CONVENTIONS}, got {convention!r}")
    return convention


@dataclass(frozen=True)
class SymbolicUAM:
    """Symbolic forward kinematics and Jacobian of one convention.

    Attributes
    ----------
    convention : str
        ``"paper"`` or ``"geometric"``.
    q : tuple of sympy.Symbol
        ``xE, yE, zE, psi, theta1, theta2, theta3``.
    lengths : tuple of sympy.Symbol
        ``l1, l2, l3, lc`` (positive symbols).
    h : sympy.Matrix
        End-effector position, ``3 x 1``.
    T : sympy.Matrix
        ``qdot = T U``, ``7 x 7`` (``blkdiag(R_z(psi), I_4)``).
    Jq : sympy.Matrix
        ``dh/dq``, ``3 x 7``.
    J : sympy.Matrix
        ``Jq T``, ``3 x 7``: ``hdot = J U``.

    Examples
    --------
    >>> from uam.kinematics import symbolic_model
    >>> s = symbolic_model("geometric")
    >>> s.J.shape
    (3, 7)
    >>> s.J[2, 6]
    -l3*cos(theta2 + theta3)
    """

    convention: str
    q: tuple[sp.Symbol, ...]
    lengths: tuple[sp.Symbol, ...]
    h: sp.Matrix
    T: sp.Matrix
    Jq: sp.Matrix
    J: sp.Matrix


@functools.cache
def symbolic_model(convention: Convention = "paper") -> SymbolicUAM:
    """Build the sympy forward kinematics and derive the Jacobian.

    Parameters
    ----------
    convention : {"paper", "geometric"}
        Which forward kinematics to use (see the module docstring).

    Returns
    -------
    SymbolicUAM
        ``h``, ``T``, ``dh/dq`` and ``J = dh/dq T``; cached per convention.

    Examples
    --------
    >>> from uam.kinematics import symbolic_model
    >>> s = symbolic_model("paper")
    >>> s.h[2]
    -l1*sin(theta1) - l2*sin(theta2) + l3*sin(theta2 + theta3) + lc + zE
    >>> s.J[2, 4]
    -l1*cos(theta1)
    """
    _check_convention(convention)
    q = sp.symbols(" ".join(Q_NAMES), real=True)
    x_e, y_e, z_e0, psi, th1, th2, th3 = q
    lengths = sp.symbols("l1 l2 l3 lc", positive=True)
    l1, l2, l3, lc = lengths
    th_a = th1 + psi
    reach = l2 * sp.cos(th2) + l3 * sp.cos(th2 + th3)
    if convention == "paper":
        z_arm = -l1 * sp.sin(th1) - l2 * sp.sin(th2) + l3 * sp.sin(th2 + th3)
    else:
        z_arm = -l1 - l2 * sp.sin(th2) - l3 * sp.sin(th2 + th3)
    h = sp.Matrix([x_e + sp.cos(th_a) * reach, y_e + sp.sin(th_a) * reach, z_e0 + z_arm + lc])
    rz = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
    T = sp.diag(rz, sp.eye(4))
    Jq = h.jacobian(sp.Matrix(q))
    J = Jq * T  # dh/dq[:, :3] is the identity, so no simplification is needed
    return SymbolicUAM(convention, tuple(q), tuple(lengths), h, T, Jq, J)


def _source(name: str, entries: list[tuple[str, sp.Expr]], syms: SymbolicUAM, vector: bool) -> str:
    """Python source of ``name(q, l1, l2, l3, lc, out)`` writing ``entries``."""
    printer = NumPyPrinter() if vector else PythonCodePrinter()
    index = "q[..., {}]" if vector else "q[{}]"
    subs = {s: sp.Symbol(f"_q{i}") for i, s in enumerate(syms.q)}
    exprs = [e.subs(subs) for _, e in entries]
    common, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_c"))
    lines = [f"def {name}(q, l1, l2, l3, lc, out):"]
    for i in range(len(syms.q)):
        lines.append(f"    _q{i} = {index.format(i)}")
    for sym, expr in common:
        lines.append(f"    {sym} = {printer.doprint(expr)}")
    for (target, _), expr in zip(entries, reduced, strict=True):
        lines.append(f"    out[{target}] = {printer.doprint(expr)}")
    lines.append("    return out")
    return "\n".join(lines) + "\n"


def _joint_source(name: str, syms: SymbolicUAM) -> str:
    """Python source of ``name(q, l1, l2, l3, lc, h, J)`` writing ``h`` and ``J`` at once.

    The two bodies of :func:`_source` (each with its own common subexpressions,
    so that ``h`` and ``J`` are bitwise those of the separate kernels) in one
    function: the compiler then evaluates the trigonometric terms they share
    once (the closed loop needs both at every solver stage).
    """
    fk = _source(name, [(f"{i}", syms.h[i]) for i in range(3)], syms, False)
    jac = _source(name, [(f"{i}, {j}", syms.J[i, j]) for i in range(3) for j in range(7)],
                  syms, False)
    fk_body = [line.replace("_c", "_f").replace("out[", "h[")
               for line in fk.splitlines()[1:-1]]
    jac_body = [line.replace("out[", "J[") for line in jac.splitlines()[1:-1]
                if not line.startswith("    _q")]
    lines = [f"def {name}(q, l1, l2, l3, lc, h, J):", *fk_body, *jac_body]
    return "\n".join(lines) + "\n"


@functools.cache
def _generated(convention: str, vector: bool) -> tuple[Any, Any, str]:
    """Generate and ``exec`` the fkine and jacobian functions (cached)."""
    syms = symbolic_model(convention)
    pre = "..., " if vector else ""
    fk_entries = [(f"{pre}{i}", syms.h[i]) for i in range(3)]
    jac_entries = [(f"{pre}{i}, {j}", syms.J[i, j]) for i in range(3) for j in range(7)]
    src = _source("fkine_kernel", fk_entries, syms, vector) + "\n"
    src += _source("jacobian_kernel", jac_entries, syms, vector)
    namespace: dict[str, Any] = {"math": math, "numpy": np}
    exec(compile(src, f"<uam.kinematics generated {convention}>", "exec"), namespace)
    return namespace["fkine_kernel"], namespace["jacobian_kernel"], src


#: the package module holding the generated kernels (so that numba can cache them)
_GENERATED_MODULE = "_kinematics_generated.py"


def _module_source() -> str:
    """Source of :mod:`uam._kinematics_generated`, from the sympy expressions.

    For every convention: the vectorised numpy functions ``fkine_<c>_np`` and
    ``jacobian_<c>_np`` (used by :class:`UAM`) and the scalar numba kernels
    ``fkine_<c>_nb`` / ``jacobian_<c>_nb`` / ``fkine_jacobian_<c>_nb`` (both at
    once, sharing their subexpressions) compiled with ``cache=True``; and
    ``fkine_nb(conv, q, L, out)`` / ``jacobian_nb(conv, q, L, out)`` /
    ``fkine_jacobian_nb(conv, q, L, h, J)`` that pick the convention by its index
    in :data:`CONVENTIONS` at run time (one compiled simulation loop serves both).
    Generated into a file, not ``exec``-ed, because numba caches only functions
    defined in a module file.
    """
    out = [
        '"""Kinematics kernels generated from the sympy model of :mod:`uam.kinematics`.',
        "",
        "Do not edit. Regenerate with",
        "``python -c 'import uam.kinematics as k; k._write_generated_module()'``;",
        "``tests/uam/test_kinematics.py`` checks that this file is the generator's output.",
        '"""',
        "",
        "import math",
        "",
        "import numba",
        "import numpy",
        "",
    ]
    for conv in CONVENTIONS:
        for vector, suffix in ((True, "np"), (False, "nb")):
            src = _generated(conv, vector)[2]
            src = src.replace("def fkine_kernel(", f"def fkine_{conv}_{suffix}(")
            src = src.replace("def jacobian_kernel(", f"def jacobian_{conv}_{suffix}(")
            if not vector:
                src = src.replace("def ", "@numba.njit(cache=True)\ndef ")
            out += ["", src.rstrip("\n").replace("\n\ndef", "\n\n\ndef").replace(
                "\n\n@numba", "\n\n\n@numba"), ""]
        out += ["", "@numba.njit(cache=True)",
                _joint_source(f"fkine_jacobian_{conv}_nb", symbolic_model(conv)).rstrip("\n"),
                ""]
    for name in ("fkine", "jacobian"):
        out += _dispatcher(name, "out",
                           f"``{name}`` of convention ``CONVENTIONS[conv]`` with lengths ``L``.")
    out += _dispatcher("fkine_jacobian", "h, J",
                       "``fkine`` into `h` and ``jacobian`` into `J` of ``CONVENTIONS[conv]``.")
    return "\n".join(out).replace("\n\n\n\n", "\n\n\n")


def _dispatcher(name: str, outs: str, doc: str) -> list[str]:
    """Source lines of ``<name>_nb(conv, q, L, <outs>)``: ``<name>_<c>_nb`` by index."""
    lines = ["", "@numba.njit(cache=True)", f"def {name}_nb(conv, q, L, {outs}):",
             f'    """{doc}"""']
    for k, conv in enumerate(CONVENTIONS):
        key = "if" if k == 0 else "elif" if k < len(CONVENTIONS) - 1 else "else"
        cond = f" conv == {k}" if key != "else" else ""
        lines += [f"    {key}{cond}:",
                  f"        {name}_{conv}_nb(q, L[0], L[1], L[2], L[3], {outs})"]
    lines.append("")
    return lines


def _write_generated_module() -> None:
    """Rewrite :mod:`uam._kinematics_generated` from the sympy model."""
    from pathlib import Path

    (Path(__file__).parent / _GENERATED_MODULE).write_text(_module_source(), encoding="utf-8")


def _as_config(q: ArrayLike, name: str = "q") -> NDArray[np.float64]:
    """Validate a configuration (7,) or a stack of them (N, 7)."""
    if isinstance(q, str):
        raise TypeError(f"{name} must be an array of 7 real numbers, got the string {q!r}")
    arr = np.asarray(q)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    if arr.ndim not in (1, 2) or arr.shape[-1] != 7:
        raise ValueError(f"{name} must have shape (7,) or (N, 7), got shape {arr.shape}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _rotate_xy(q: ArrayLike, x: ArrayLike, name: str, sign: float) -> NDArray[np.float64]:
    """Apply ``blkdiag(R_z(sign * psi), I_4)`` to ``x`` (shape of ``q``)."""
    qa = _as_config(q)
    xa = _as_config(x, name)
    if xa.shape != qa.shape:
        raise ValueError(f"{name} must have the shape of q {qa.shape}, got shape {xa.shape}")
    c, s = np.cos(qa[..., 3]), sign * np.sin(qa[..., 3])
    out = xa.copy()
    with np.errstate(over="ignore", invalid="ignore"):  # refused by _finite below
        out[..., 0] = c * xa[..., 0] - s * xa[..., 1]
        out[..., 1] = s * xa[..., 0] + c * xa[..., 1]
    return _finite(out, f"the rotated {name}", name)


def _finite(out: NDArray[np.float64], what: str, names: str) -> NDArray[np.float64]:
    """`out`, or a ValueError when finite inputs overflowed on the way to it."""
    if not np.all(np.isfinite(out)):
        raise ValueError(
            f"{names} too large: {what} overflows a float (max ~1.8e308)"
        )
    return out


class UAM:
    r"""Quadrotor with a 3-DOF arm: forward kinematics and Jacobian.

    Parameters
    ----------
    params : UAMParams, optional
        Link lengths; default ``UAMParams()``.
    convention : {"paper", "geometric"}, default "paper"
        ``"paper"`` uses eq. (2) of the paper as printed; ``"geometric"`` a
        consistent two-link arm (see :mod:`uam.kinematics` and
        :doc:`/uam_model`).

    Attributes
    ----------
    params : UAMParams
        The link lengths.
    convention : str
        The forward-kinematics convention.
    qz : numpy.ndarray
        The zero configuration (for ``"geometric"``: arm stretched horizontally,
        an arm singularity).
    qh : numpy.ndarray
        Home pose ``[0, 0, 0, 0, 0, pi/4, pi/4]``: arm bent, away from the arm
        singularities; the default target of :func:`uam.ik.home_task`.

    Notes
    -----
    ``h = [xE, yE, zE + lc] + p_arm(theta_a, theta1, theta2, theta3)`` with
    ``theta_a = theta1 + psi``; ``hdot = J(q) U`` with
    ``J = (dh/dq) blkdiag(R_z(psi), I_4)``, because the quadrotor velocities of
    eq. (1) are given in the body frame.

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM, UAMParams
    >>> model = UAM(UAMParams(l1=0.1, l2=0.2, l3=0.1, lc=0.0), convention="geometric")
    >>> model.fkine(model.qz)
    array([ 0.3,  0. , -0.1])
    >>> J = model.jacobian(model.qh)
    >>> J.shape
    (3, 7)
    """

    def __init__(self, params: UAMParams | None = None, convention: Convention = "paper") -> None:
        if params is None:
            params = UAMParams()
        if not isinstance(params, UAMParams):
            raise TypeError(f"params must be a UAMParams, got {type(params).__name__}")
        self._params = params
        self._convention = _check_convention(convention)
        from . import _kinematics_generated as gen

        self._fk = getattr(gen, f"fkine_{self._convention}_np")
        self._jac = getattr(gen, f"jacobian_{self._convention}_np")
        self._args = tuple(float(v) for v in params.as_array())

    n: int = 7
    """Number of inputs / configuration coordinates."""
    m: int = 3
    """Task-space dimension (end-effector position)."""

    @property
    def params(self) -> UAMParams:
        """The link lengths (:class:`UAMParams`)."""
        return self._params

    @property
    def convention(self) -> str:
        """The forward-kinematics convention, ``"paper"`` or ``"geometric"``."""
        return self._convention

    @property
    def qz(self) -> NDArray[np.float64]:
        """Zero configuration ``[0]*7``."""
        return np.zeros(7)

    @property
    def qh(self) -> NDArray[np.float64]:
        """Home pose ``[0, 0, 0, 0, 0, pi/4, pi/4]``."""
        return np.array([0.0, 0.0, 0.0, 0.0, 0.0, math.pi / 4, math.pi / 4])

    def __repr__(self) -> str:
        return f"UAM({self._params!r}, convention={self._convention!r})"

    def fkine(self, q: ArrayLike) -> NDArray[np.float64]:
        """End-effector position ``h = [x_ee, y_ee, z_ee]``.

        Parameters
        ----------
        q : array_like
            Configuration, shape ``(7,)``, or a trajectory of them ``(N, 7)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)`` or ``(N, 3)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM, UAMParams
        >>> model = UAM(UAMParams(l1=0.1, l2=0.2, l3=0.1, lc=0.05))
        >>> model.fkine([1.0, 2.0, 3.0, np.pi / 2, 0.0, 0.0, 0.0])
        array([1.  , 2.3 , 3.05])
        """
        qa = _as_config(q)
        out = np.empty(qa.shape[:-1] + (3,))
        with np.errstate(over="ignore", invalid="ignore"):  # refused by _finite
            out = self._fk(qa, *self._args, out)
        return _finite(out, "the end-effector position", "q or the link lengths")

    def jacobian(self, q: ArrayLike) -> NDArray[np.float64]:
        """Jacobian ``J(q)`` with ``hdot = J(q) U`` (body-frame ``V``).

        Parameters
        ----------
        q : array_like
            Configuration, shape ``(7,)``, or ``(N, 7)``.

        Returns
        -------
        numpy.ndarray
            Shape ``(3, 7)`` or ``(N, 3, 7)``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM
        >>> J = UAM().jacobian([0, 0, 0, np.pi / 2, 0, 0.3, 0.2])
        >>> np.round(J[:, :3], 12) + 0.0
        array([[ 0., -1.,  0.],
               [ 1.,  0.,  0.],
               [ 0.,  0.,  1.]])
        """
        qa = _as_config(q)
        out = np.empty(qa.shape[:-1] + (3, 7))
        with np.errstate(over="ignore", invalid="ignore"):  # refused by _finite
            out = self._jac(qa, *self._args, out)
        return _finite(out, "the Jacobian", "q or the link lengths")

    def input_to_rate(self, q: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """Configuration rates ``qdot = T(q) U`` from inputs ``U``.

        Parameters
        ----------
        q : array_like
            Configuration ``(7,)`` or ``(N, 7)``.
        u : array_like
            Inputs ``[Vx, Vy, Vz, psidot, theta1dot, theta2dot, theta3dot]``,
            same shape as ``q``; ``V`` in the body frame (eq. 1).

        Returns
        -------
        numpy.ndarray
            ``qdot``, same shape as ``q``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM
        >>> q = [0, 0, 0, np.pi / 2, 0, 0, 0]
        >>> np.round(UAM().input_to_rate(q, [1, 0, 0, 0, 0, 0, 0]), 12) + 0.0
        array([0., 1., 0., 0., 0., 0., 0.])
        """
        return _rotate_xy(q, u, "u", 1.0)

    def rate_to_input(self, q: ArrayLike, qdot: ArrayLike) -> NDArray[np.float64]:
        """Inputs ``U = T(q)^-1 qdot`` from configuration rates.

        Parameters
        ----------
        q : array_like
            Configuration ``(7,)`` or ``(N, 7)``.
        qdot : array_like
            Configuration rates, same shape as ``q`` (world-frame ``xE_dot``).

        Returns
        -------
        numpy.ndarray
            ``U``, same shape as ``q``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM
        >>> q = [0, 0, 0, np.pi / 2, 0, 0, 0]
        >>> np.round(UAM().rate_to_input(q, [0, 1, 0, 0, 0, 0, 0]), 12) + 0.0
        array([1., 0., 0., 0., 0., 0., 0.])
        """
        return _rotate_xy(q, qdot, "qdot", -1.0)

    def symbolic(self) -> SymbolicUAM:
        """The sympy model of this convention (see :func:`symbolic_model`).

        Returns
        -------
        SymbolicUAM
            Symbolic ``h``, ``T``, ``dh/dq`` and ``J``.

        Examples
        --------
        >>> from uam import UAM
        >>> UAM().symbolic().J[1, 6]
        -l3*sin(psi + theta1)*sin(theta2 + theta3)
        """
        return symbolic_model(self._convention)

    def compiled_kernels(self) -> UAMKernels:
        """Numba kernels of this model (see :func:`compiled_kernels`).

        Returns
        -------
        UAMKernels
            ``fkine``, ``jacobian``, ``pinv``, ``resolve``.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM
        >>> model = UAM()
        >>> h = np.empty(3)
        >>> model.compiled_kernels().fkine(model.qh, h)
        >>> bool(np.allclose(h, model.fkine(model.qh)))
        True
        """
        return compiled_kernels(self)


@dataclass(frozen=True)
class UAMKernels:
    """Numba-jitted kernels of one model (link lengths baked in).

    Attributes
    ----------
    fkine : numba dispatcher
        ``fkine(q, out)``: writes ``h`` (3,) for ``q`` (7,).
    jacobian : numba dispatcher
        ``jacobian(q, out)``: writes ``J`` (3, 7).
    pinv : numba dispatcher
        :func:`uam.ik.pinv_nb`.
    resolve : numba dispatcher
        :func:`uam.ik.resolve_nb`.
    params : UAMParams
        The lengths baked into ``fkine`` and ``jacobian``.
    convention : str
        The forward-kinematics convention.

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM
    >>> k = UAM().compiled_kernels()
    >>> J, P = np.empty((3, 7)), np.empty((7, 3))
    >>> k.jacobian(np.zeros(7), J)
    >>> k.pinv(J, np.ones(7), 0.0, P) > 0
    True
    >>> bool(np.allclose(J @ P, np.eye(3)))
    True
    """

    fkine: Any
    jacobian: Any
    pinv: Any
    resolve: Any
    params: UAMParams
    convention: str


@functools.cache
def _generic_nb(convention: str) -> tuple[Any, Any]:
    """The cached numba kernels of one convention (from :mod:`uam._kinematics_generated`)."""
    from . import _kinematics_generated as gen

    return getattr(gen, f"fkine_{convention}_nb"), getattr(gen, f"jacobian_{convention}_nb")


@functools.cache
def _kernels(params: UAMParams, convention: str) -> UAMKernels:
    import numba

    from .ik_kernels import pinv_nb, resolve_nb

    fk_g, jac_g = _generic_nb(convention)
    l1, l2, l3, lc = (float(v) for v in params.as_array())

    # closures over the lengths; numba keys its cache on the closure's values
    @numba.njit(cache=True)
    def fkine_nb(q, out):  # pragma: no cover - compiled
        fk_g(q, l1, l2, l3, lc, out)

    @numba.njit(cache=True)
    def jacobian_nb(q, out):  # pragma: no cover - compiled
        jac_g(q, l1, l2, l3, lc, out)

    return UAMKernels(fkine_nb, jacobian_nb, pinv_nb, resolve_nb, params, convention)


def compiled_kernels(model: UAM) -> UAMKernels:
    """Numba kernels ``fkine``, ``jacobian``, ``pinv``, ``resolve`` of a model.

    The forward kinematics and Jacobian are generated from the sympy
    expressions (``sympy.printing.pycode``, into ``uam/_kinematics_generated.py``) and
    jitted with ``numba.njit(cache=True)``;
    they are cached per ``(params, convention)`` (in memory) and compiled on
    first call. See the module docstring for the calling conventions.

    Parameters
    ----------
    model : UAM
        The model whose lengths and convention the kernels use.

    Returns
    -------
    UAMKernels
        The jitted functions.

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM
    >>> from uam.kinematics import compiled_kernels
    >>> model = UAM(convention="geometric")
    >>> k = compiled_kernels(model)
    >>> h = np.empty(3)
    >>> k.fkine(model.qz, h)
    >>> bool(np.allclose(h, model.fkine(model.qz)))
    True
    """
    if not isinstance(model, UAM):
        raise TypeError(f"model must be a UAM, got {type(model).__name__}")
    return _kernels(model.params, model.convention)


def generated_source(convention: Convention = "paper") -> str:
    """Python source generated for the scalar (numba) kernels.

    Parameters
    ----------
    convention : {"paper", "geometric"}
        The forward-kinematics convention.

    Returns
    -------
    str
        Source of ``fkine_kernel`` and ``jacobian_kernel``.

    Examples
    --------
    >>> from uam.kinematics import generated_source
    >>> print(generated_source("geometric").splitlines()[0])
    def fkine_kernel(q, l1, l2, l3, lc, out):
    """
    _check_convention(convention)
    return _generated(convention, False)[2]
