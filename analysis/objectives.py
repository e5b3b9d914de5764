r"""Tuning objectives of the paper's controllers: ISE, IAE, ITAE, ITSE.

Two ways to evaluate a parameter set (``kp, ki, kd`` and, for the FOPID,
``lam, mu``) on the paper's scenario (:class:`Scenario`: a reference pulse of
``2`` m on every axis from 20 s to 40 s, 60 s horizon, start on the trajectory):

``evaluate="simulation"``
    the full nonlinear UAM under a :data:`uam.paper.VARIANTS` variant
    (:func:`uam.simulate`); the value is per axis, shape ``(3,)``.
``evaluate="loop"``
    the decoupled per-axis loop that the paper's laws give under perfect velocity
    tracking and ``J J^# = I`` (:mod:`analysis.loop`). The helix is cancelled by
    the feed-forward, so the error is the loop's answer to the pulse,

    .. math::

        e(t) = A\,[g(t - t_1) - g(t - t_2)],

    with ``g`` the error after a unit jump of the reference: the impulse response
    of :math:`G(s) = 1/(s + C(s))` when the controller sees the jump (the
    fractional ``D^mu`` of the FOPID, a filtered PID derivative), and of
    :math:`G(s) = (1+k_d)s/((1+k_d)s^2 + k_p s + k_i)` for the ideal PID
    derivative of eq. (9), which is computed from the smooth ``hd'`` and does not
    see the jump. The value is one float (the three axes are the same loop).

The loop objective has two methods:

``"parseval"`` (ISE only; the default for ``"ise"``)
    :math:`\int_0^\infty e^2\,dt = \frac{2A^2}{\pi}\int_0^\infty |G(j\omega)|^2
    (1 - \cos(\omega (t_2 - t_1)))\,d\omega` (Parseval's theorem for
    :math:`E(s) = A G(s)(e^{-t_1 s} - e^{-t_2 s})`), vectorised: the energy by the
    trapezoid in :math:`\ln\omega` on ``[1e-9, 1e9]`` (exponentially convergent
    for this analytic integrand; the half-step sum estimates the error, refused
    above ``1e-9`` relative), the cosine term by Gauss–Legendre on half-period
    panels up to 400 periods with the integration-by-parts tail. A few
    milliseconds per point; QUADPACK's QAGI/QAWF (R. Piessens et al., *QUADPACK*,
    Springer 1983) agree to ``1e-7`` relative at the paper's loops and to
    ``4e-5`` at slow, resonant corners of the PID box (``tests/analysis/
    test_objectives.py``). It is the error energy over :math:`[0, \infty)`: the
    overlap of the two steps is exact, the energy after the horizon is included.
    For the paper's gains it differs from the 60 s value by less than ``1e-3``
    relative over the whole ``(lam, mu)`` unit square (``tests/analysis/
    test_objectives.py`` checks corners and interior points against ``"time"``).
``"time"`` (every objective)
    the exact horizon: ``g`` at composite Gauss–Legendre nodes (8 per panel,
    panels graded geometrically towards each step, where ``g`` has its
    ``t^(1-mu)`` singularity) by :func:`fotf.inverse_laplace_response`, the
    integrals by the same rule. 5 to 250 ms per point (the inversion finds the
    poles of a commensurate pseudo-polynomial whose degree grows with the
    denominator of the orders).

Both refuse a closed loop that is not asymptotically stable
(:class:`UnstableLoopError`): the stability test is the argument principle on
the characteristic pseudo-polynomial :math:`P(s)` of ``G``, which has no zero
in :math:`\mathrm{Re}\,s \ge 0` of the principal sheet iff
:math:`\arg P(j\omega)` increases by exactly :math:`\alpha\pi/2` from
:math:`\omega = 0` to :math:`\infty` (``alpha`` the highest order) and
:math:`P(j\omega) \ne 0` (the frequency-domain test of C. Hwang and Y.-C. Cheng,
"A numerical algorithm for stability testing of fractional delay systems",
Automatica 42, 2006); unlike Matignon's test it does not need commensurate
orders.

Loop variants (the continuous-time counterparts of :data:`uam.paper.VARIANTS`):
``"exact"`` (exact operators, ideal PID derivative of eq. 9), ``"oustaloup"``
(Oustaloup filters for ``s^-lam`` and ``s^mu``, ideal PID derivative),
``"simulink-filtered"`` (the PID block's derivative ``kd N s/(s + N)``, the FOMCON
structure ``ki Oust(s^-lam) + kd s Oust(s^(mu-1))``) and ``"simulink"`` (the
continuous-time limit of its Derivative blocks: ``d/dt``, which for the PID sees
the jump). The ``"simulink"`` *simulation* at ``dt = 0.01`` is far from that limit
(a Derivative block turns a 2 m jump into a one-step pulse of 200 m/s), so the loop
and the simulation agree only for the other variants; ``"simulink-held"`` has no
continuous-time counterpart and is refused with ``evaluate="loop"``.
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
from numpy.typing import NDArray
from scipy import integrate

import fotf
from fotf import FOTF
from uam import paper

__all__ = [
    "OBJECTIVES",
    "LOOP_VARIANTS",
    "Scenario",
    "PAPER_SCENARIO",
    "AxisSystem",
    "LoopResponse",
    "UnstableLoopError",
    "axis_system",
    "check_params",
    "loop_response",
    "objective",
]

#: the integral indices, as :func:`uam.compute_metrics` defines them
OBJECTIVES = ("ise", "iae", "itae", "itse")
#: the variants :func:`objective` can evaluate with ``evaluate="loop"``
LOOP_VARIANTS = ("exact", "oustaloup", "simulink-filtered", "simulink")
#: loop variants whose PID derivative is eq. (9)'s, blind to the reference jump
_BLIND = ("exact", "oustaloup")
_EVALUATE = ("loop", "simulation")
_METHODS = ("auto", "parseval", "time")
_KINDS = ("pid", "fopid")
_PID_NAMES = ("kp", "ki", "kd")
_FOPID_NAMES = ("kp", "ki", "kd", "lam", "mu")


class UnstableLoopError(ValueError):
    """The closed loop of a parameter set is not asymptotically stable.

    Parameters
    ----------
    message : str
        What was found.
    params : dict
        The parameter set.

    Examples
    --------
    >>> from analysis.objectives import UnstableLoopError
    >>> UnstableLoopError("unstable", {"kp": -1.0}).params
    {'kp': -1.0}
    """

    def __init__(self, message: str, params: dict[str, float]) -> None:
        super().__init__(message)
        self.params = params


@dataclass(frozen=True)
class Scenario:
    """A reference pulse on every axis, as in §4 of the paper.

    Parameters
    ----------
    amplitude : float, default 2.0
        Height of the pulse, metres.
    step_times : (float, float), default (20.0, 40.0)
        Its start and end, seconds.
    t_final : float, default 60.0
        Horizon, seconds (``>= step_times[1]``).

    Examples
    --------
    >>> from analysis.objectives import Scenario
    >>> Scenario().step_times
    (20.0, 40.0)
    >>> Scenario(t_final=30.0)
    Traceback (most recent call last):
    ...
    ValueError: t_final must be >= the end of the pulse (40.0 s), got 30.0
    """

    amplitude: float = paper.STEP_AMPLITUDE
    step_times: tuple[float, float] = paper.STEP_TIMES
    t_final: float = paper.T_FINAL

    def __post_init__(self) -> None:
        t1, t2 = (float(v) for v in self.step_times)
        if not (0 <= t1 < t2) or not math.isfinite(t2):
            raise ValueError(
                f"step_times must be two finite times 0 <= t1 < t2, got {self.step_times!r}"
            )
        if not (math.isfinite(self.t_final) and self.t_final >= t2):
            raise ValueError(
                f"t_final must be >= the end of the pulse ({t2} s), got {self.t_final}"
            )
        if not math.isfinite(self.amplitude) or self.amplitude == 0:
            raise ValueError(f"amplitude must be finite and non-zero, got {self.amplitude}")


#: the paper's scenario
PAPER_SCENARIO = Scenario()


def _choice(value: Any, name: str, options: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in options:
        raise ValueError(f"{name} must be one of {list(options)}, got {value!r}")
    return value


def check_params(kind: str, params: Mapping[str, float] | None) -> dict[str, float]:
    """Validate a parameter set; missing names take the paper's values.

    Parameters
    ----------
    kind : {"pid", "fopid"}
        Controller.
    params : mapping, optional
        ``kp, ki, kd`` (``>= 0``) and for ``"fopid"`` ``lam, mu`` (in ``[0, 1]``).

    Returns
    -------
    dict
        All the controller's parameters, as floats.

    Raises
    ------
    ValueError
        For an unknown kind or name, a negative gain or an order outside ``[0, 1]``.
    TypeError
        For a value that is not a real number.

    Examples
    --------
    >>> from analysis.objectives import check_params
    >>> check_params("pid", {"kp": 2})
    {'kp': 2.0, 'ki': 0.1, 'kd': 1.0}
    >>> check_params("pid", {"lam": 0.5})
    Traceback (most recent call last):
    ...
    ValueError: params of a 'pid' must be among ['kp', 'ki', 'kd'], got 'lam'
    """
    kind = _choice(kind, "kind", _KINDS)
    names = _PID_NAMES if kind == "pid" else _FOPID_NAMES
    out = {k: float(paper.GAINS[k]) for k in names}
    if params is None:
        return out
    if not isinstance(params, Mapping):
        raise TypeError(f"params must be a mapping of names to numbers, got {params!r}")
    for key, value in params.items():
        if key not in names:
            raise ValueError(f"params of a {kind!r} must be among {list(names)}, got {key!r}")
        if not isinstance(value, numbers.Real) or isinstance(value, bool):
            raise TypeError(f"params[{key!r}] must be a real number, got {value!r}")
        v = float(value)
        if key in ("lam", "mu"):
            if not 0 <= v <= 1:
                raise ValueError(f"params[{key!r}] must be in [0, 1], got {v}")
        elif not (math.isfinite(v) and v >= 0):
            raise ValueError(f"params[{key!r}] must be a finite gain >= 0, got {v}")
        out[key] = v
    return out


@dataclass(frozen=True)
class AxisSystem:
    """The per-axis loop of one parameter set (see :func:`axis_system`).

    Attributes
    ----------
    kind, variant : str
        Controller and loop variant.
    params : dict
        The parameters.
    C : FOTF
        The controller ``C(s)`` as the loop sees it.
    G : FOTF
        Error after a unit reference jump: ``e = g * delta``, ``g`` the impulse
        response of `G`.

    Examples
    --------
    >>> from analysis.objectives import axis_system
    >>> print(axis_system("pid", None).G)
       2 s
    -----------------
    2 s^2 + 3 s + 0.1
    """

    kind: str
    variant: str
    params: dict[str, float]
    C: FOTF
    G: FOTF

    @property
    def L(self) -> FOTF:
        """Loop ``C(s)/s`` (for margins and sensitivity)."""
        return self.C * FOTF([1.0], [0.0], [1.0], [1.0])

    @property
    def V(self) -> FOTF:
        """Feedback part of the velocity command after a unit jump (impulse response).

        ``C G`` when the controller sees the jump; ``(kp + ki/s) G/(1 + kd)`` for
        the ideal PID of eq. (9), whose derivative is ``-(kp e + ki z)/(1 + kd)``.
        """
        if self.kind == "pid" and self.variant in _BLIND:
            p = self.params
            kd1 = 1.0 + p["kd"]
            return FOTF([p["kp"] / kd1, p["ki"] / kd1], [0.0, -1.0], [1.0], [0.0]) * self.G
        return self.C * self.G


def _oust(alpha: float, v: paper.Variant) -> control.TransferFunction:
    return fotf.oustaloup(alpha, band=v.band, order=v.order)


def axis_system(
    kind: str, params: Mapping[str, float] | None, variant: str = "exact"
) -> AxisSystem:
    """The per-axis loop, controller and jump response of a parameter set.

    Parameters
    ----------
    kind : {"pid", "fopid"}
        Controller.
    params : mapping, optional
        Parameters (:func:`check_params`; missing ones are the paper's).
    variant : {"exact", "oustaloup", "simulink-filtered", "simulink"}, default "exact"
        Loop variant (see the module docstring).

    Returns
    -------
    AxisSystem
        ``L``, ``C`` and ``G``.

    Raises
    ------
    ValueError
        For a bad kind, parameter or variant.

    Examples
    --------
    >>> from analysis.objectives import axis_system
    >>> sysm = axis_system("fopid", None)
    >>> print(sysm.G)
                s^0.1
    -----------------------------
    s^1.1 + s^0.9 + 3 s^0.1 + 0.1
    """
    p = check_params(kind, params)
    variant = _choice(variant, "variant", LOOP_VARIANTS)
    v = paper.VARIANTS[variant]
    kp, ki, kd = p["kp"], p["ki"], p["kd"]
    s = control.tf("s")
    if kind == "pid":
        if variant == "simulink-filtered":
            C = fotf.fotf(kp + ki / s + kd * v.N * s / (s + v.N))
        else:
            C = FOTF([kd, kp, ki], [1.0, 0.0, -1.0], [1.0], [0.0])
    elif variant == "exact":
        lam, mu = p["lam"], p["mu"]
        C = FOTF([kd, kp, ki], [mu, 0.0, -lam], [1.0], [0.0])
    else:
        lam, mu = p["lam"], p["mu"]
        der = _oust(mu, v) if variant == "oustaloup" else s * _oust(mu - 1.0, v)
        C = fotf.fotf(control.minreal(kp + ki * _oust(-lam, v) + kd * der, verbose=False))
    if kind == "pid" and variant in _BLIND:
        # ideal derivative of eq. (9): computed from the smooth hd', blind to the jump
        G = FOTF([1.0 + kd], [1.0], [1.0 + kd, kp, ki], [2.0, 1.0, 0.0])
    elif kind == "pid" and variant == "simulink":  # d/dt of the error: sees the jump
        G = FOTF([1.0], [1.0], [1.0 + kd, kp, ki], [2.0, 1.0, 0.0])
    elif variant == "exact":  # 1/(s + C) times s^lam / s^lam
        G = FOTF([1.0], [lam], [1.0, kd, kp, ki], [1.0 + lam, mu + lam, lam, 0.0])
    else:
        G = FOTF([1.0], [0.0], [1.0], [1.0]).feedback(C)
    return AxisSystem(kind, variant, p, C, G)


# ------------------------------------------------------------------ frequency tools
def _terms(coef: NDArray, orders: NDArray, shift: float) -> list[tuple[complex, float]]:
    # c (jw)^o = c e^(j pi o / 2) w^o on the principal branch: one real power per term
    return [
        (complex(c) * complex(math.cos(math.pi * (o - shift) / 2),
                              math.sin(math.pi * (o - shift) / 2)), float(o) - shift)
        for c, o in zip(coef, orders, strict=True)
        if c != 0
    ]


def _scalar_evaluator(G: FOTF) -> Callable[[float], complex]:
    """``w -> G(jw)`` in plain arithmetic (QUADPACK calls it point by point)."""
    shift = float(min(np.min(G.den_orders), np.min(G.num_orders)))
    num = _terms(G.num, G.num_orders, shift)
    den = _terms(G.den, G.den_orders, shift)

    def value(w: float) -> complex:
        w = max(w, 1e-12)
        return sum(c * w**o for c, o in num) / sum(c * w**o for c, o in den)

    return value


def _is_stable(G: FOTF) -> bool:
    """Argument principle on the denominator of `G` (module docstring)."""
    orders = G.den_orders - np.min(G.den_orders)
    coef = G.den
    if coef[-1] == 0 or orders[-1] != 0:
        return False
    if coef[-1] < 0:
        return False
    rot = coef * np.exp(0.5j * np.pi * orders)
    for n in (1201, 12001, 120001):
        w = np.geomspace(1e-9, 1e9, n)
        powers = w[:, None] ** orders[None, :]
        P = (powers * rot).sum(axis=1)
        if np.min(np.abs(P) / (powers * np.abs(coef)).sum(axis=1)) <= 1e-12:  # zero on the axis
            return False
        phase = np.unwrap(np.angle(P))
        if np.max(np.abs(np.diff(phase))) < np.pi / 3:  # fine enough to trust the unwrap
            break
    else:
        # the phase still jumps between neighbours 1e-4 decades apart: a zero on (or
        # within rounding of) the imaginary axis, at best marginally stable
        return False
    rise = phase[-1] - phase[0]
    return bool(abs(rise - orders[0] * np.pi / 2) < np.pi / 4)


def _require_stable(sysm: AxisSystem) -> None:
    if not _is_stable(sysm.G):
        raise UnstableLoopError(
            f"the closed loop of the {sysm.kind} with {sysm.params} (variant "
            f"{sysm.variant!r}) is not asymptotically stable: its characteristic "
            "pseudo-polynomial has a zero in Re s >= 0",
            dict(sysm.params),
        )


def _quad(f: Callable[[float], float], **kw: Any) -> float:
    with warnings.catch_warnings():
        warnings.simplefilter("error", integrate.IntegrationWarning)
        try:
            value, err = integrate.quad(f, 0.0, np.inf, limit=400, **kw)[:2]
        except integrate.IntegrationWarning as exc:
            raise FloatingPointError(f"Parseval integral did not converge: {exc}") from exc
    return value


def _quadpack_ise(sysm: AxisSystem, scenario: Scenario) -> float:
    """Parseval by QUADPACK (QAGI, QAWF): the reference for :func:`_parseval_ise`."""
    Gjw = _scalar_evaluator(sysm.G)

    def power(w: float) -> float:
        return abs(Gjw(w)) ** 2

    gap = scenario.step_times[1] - scenario.step_times[0]
    total = _quad(power)
    cross = _quad(power, weight="cos", wvar=gap, limlst=200)
    return float(2 * scenario.amplitude**2 / math.pi * (total - cross))


def _power_evaluator(G: FOTF) -> Callable[[NDArray], NDArray]:
    """``w -> |G(jw)|^2`` on arrays: one real power per term and frequency."""
    shift = float(min(np.min(G.den_orders), np.min(G.num_orders)))
    rows = []
    for coef, orders in ((G.num, G.num_orders), (G.den, G.den_orders)):
        t = _terms(coef, orders, shift)
        rows.append((np.array([c for c, _ in t]), np.array([o for _, o in t])))
    (cn, on), (cd, od) = rows

    def power(w: NDArray) -> NDArray:
        # elementwise sums, not a matrix product: BLAS threads cost more than they save
        lw = np.log(w)[:, None]
        num = (np.exp(lw * on) * cn).sum(axis=1)
        den = (np.exp(lw * od) * cd).sum(axis=1)
        return np.abs(num / den) ** 2

    return power


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)


def _gl(edges: NDArray) -> tuple[NDArray, NDArray]:
    a, b = edges[:-1], edges[1:]
    x = ((b - a)[:, None] * (_GL_X + 1) / 2 + a[:, None]).ravel()
    return x, ((b - a)[:, None] * _GL_W / 2).ravel()


def _parseval_ise(sysm: AxisSystem, scenario: Scenario) -> float:
    """Parseval, vectorised: trapezoid in ``ln w`` for the energy, Gauss–Legendre
    half-period panels for the cosine term, asymptotic tails; the trapezoid's
    error is estimated from the half-step sum and refused above ``1e-9``."""
    power = _power_evaluator(sysm.G)
    gap = scenario.step_times[1] - scenario.step_times[0]
    lo, hi = math.log(1e-9), math.log(1e9)
    for n in (2049, 8193, 32769):
        u = np.linspace(lo, hi, n)
        f = power(np.exp(u)) * np.exp(u)
        h = u[1] - u[0]
        total = h * (f.sum() - 0.5 * (f[0] + f[-1]))
        half = 2 * h * (f[::2].sum() - 0.5 * (f[0] + f[-1]))
        if abs(total - half) <= 1e-9 * abs(total) + 1e-14:
            break
    else:
        raise FloatingPointError(
            f"the Parseval integral of {sysm.params} did not converge (trapezoid in ln w "
            f"with {n} points: {total} vs {half} at half the points)"
        )
    total += f[-1]  # tail beyond 1e9 for |G|^2 ~ c / w^2
    # cosine term: low band [0, w_c] graded in ln w (cos barely turns), then half periods
    wc = 0.25 * math.pi / gap
    lowx, loww = _gl(np.r_[0.0, np.geomspace(1e-12, wc, 60)])
    W = 400.0 / gap * math.pi
    highx, highw = _gl(np.linspace(wc, wc + W, int(round(W / (math.pi / gap))) + 1))
    x = np.r_[lowx, highx]
    w = np.r_[loww, highw]
    fx = power(np.maximum(x, 1e-300))
    cross = float(w @ (fx * np.cos(gap * x)))
    end = wc + W
    fe = power(np.array([end]))[0]
    cross += -fe * math.sin(gap * end) / gap  # integration by parts, next term O(f/(w a^2))
    return float(2 * scenario.amplitude**2 / math.pi * (total - cross))


# ------------------------------------------------------------------ time domain
def _graded_nodes(length: float, n_panel: int = 8) -> tuple[NDArray, NDArray]:
    """Composite Gauss–Legendre nodes on ``[0, length]``, graded towards 0."""
    edges = np.unique(
        np.r_[0.0, np.geomspace(1e-6, min(1.0, length), 13), np.linspace(1.0, length,
              max(2, int(math.ceil(2 * length)) + 1))]
    )
    edges = edges[edges <= length]
    if edges[-1] < length:
        edges = np.r_[edges, length]
    x, w = np.polynomial.legendre.leggauss(n_panel)
    a, b = edges[:-1], edges[1:]
    nodes = ((b - a)[:, None] * (x + 1) / 2 + a[:, None]).ravel()
    weights = ((b - a)[:, None] * w / 2).ravel()
    return nodes, weights


def _impulse(G: FOTF, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Impulse response of `G` at `t`: matrix exponential for a rational `G`
    (Oustaloup poles cluster too tightly for the Laplace inversion's pole
    polishing), :func:`fotf.inverse_laplace_response` otherwise."""
    orders = np.r_[G.num_orders, G.den_orders]
    if np.all(np.mod(orders, 1.0) == 0):
        shift = int(min(G.num_orders.min(), G.den_orders.min()))
        num = np.zeros(int(G.num_orders.max()) - shift + 1)
        den = np.zeros(int(G.den_orders.max()) - shift + 1)
        num[(num.size - 1 - (G.num_orders - shift)).astype(int)] = G.num
        den[(den.size - 1 - (G.den_orders - shift)).astype(int)] = G.den
        sys = control.ss(control.tf(num, den))
        A, B, Cm = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C)
        lam, V = np.linalg.eig(A)
        if np.linalg.cond(V) < 1e6:  # well-conditioned modes: sum of exponentials
            modes = (Cm @ V)[0] * np.linalg.solve(V, B[:, 0])
            return (np.exp(np.outer(t, lam)) * modes).sum(axis=1).real
        from scipy.linalg import expm

        cache: dict[float, NDArray] = {}
        x = B[:, 0].astype(float)
        y = np.empty(t.size)
        prev = 0.0
        for i, ti in enumerate(t):
            h = round(float(ti - prev), 12)  # GL nodes repeat their spacings panel to panel
            if h not in cache:
                cache[h] = expm(A * h)
            x = cache[h] @ x
            prev = ti
            y[i] = (Cm @ x)[0]
        return y
    return fotf.inverse_laplace_response(G, t, kind="impulse")


@dataclass
class LoopResponse:
    """The per-axis error of the decoupled loop on a scenario.

    Attributes
    ----------
    t : numpy.ndarray
        Times (the quadrature nodes, increasing), from the first step on.
    e : numpy.ndarray
        Error at `t` (zero before the first step).
    weights : numpy.ndarray
        Quadrature weights of `t` on ``[t_1, t_final]``.
    values : dict
        ``ise``, ``iae``, ``itae``, ``itse`` of `e`.
    system : AxisSystem
        The loop.

    Examples
    --------
    >>> from analysis.objectives import loop_response
    >>> r = loop_response("fopid", None)
    >>> round(r.values["ise"], 4)
    0.691
    """

    t: NDArray[np.float64]
    e: NDArray[np.float64]
    weights: NDArray[np.float64]
    values: dict[str, float]
    system: AxisSystem


def loop_response(
    kind: str,
    params: Mapping[str, float] | None,
    variant: str = "exact",
    scenario: Scenario | None = None,
) -> LoopResponse:
    """Error of the decoupled loop over the scenario, exact horizon.

    Parameters
    ----------
    kind : {"pid", "fopid"}
        Controller.
    params : mapping, optional
        Parameters (missing ones are the paper's).
    variant : {"exact", "oustaloup", "simulink-filtered", "simulink"}, default "exact"
        Loop variant.
    scenario : Scenario, optional
        Default the paper's.

    Returns
    -------
    LoopResponse
        Error at Gauss–Legendre nodes and the four integral indices.

    Raises
    ------
    UnstableLoopError
        If the closed loop is not asymptotically stable.

    Examples
    --------
    >>> from analysis.objectives import loop_response
    >>> r = loop_response("pid", None)
    >>> round(r.values["ise"], 4)            # docs/reproducibility.rst: 2.6967
    2.6967
    """
    sysm = axis_system(kind, params, variant)
    sc = PAPER_SCENARIO if scenario is None else scenario
    _require_stable(sysm)
    t1, t2 = sc.step_times
    n1, w1 = _graded_nodes(t2 - t1)
    if sc.t_final > t2:
        n2, w2 = _graded_nodes(sc.t_final - t2)
    else:
        n2, w2 = np.zeros(0), np.zeros(0)
    need = np.unique(np.r_[n1, n2, n2 + (t2 - t1)])
    g = _impulse(sysm.G, need)
    ga = np.interp(n1, need, g)
    gb = np.interp(n2 + (t2 - t1), need, g) - np.interp(n2, need, g)
    t = np.r_[n1 + t1, n2 + t2]
    e = sc.amplitude * np.r_[ga, gb]
    w = np.r_[w1, w2]
    values = {
        "ise": float(w @ e**2),
        "iae": float(w @ np.abs(e)),
        "itae": float(w @ (t * np.abs(e))),
        "itse": float(w @ (t * e**2)),
    }
    return LoopResponse(t, e, w, values, sysm)


# ------------------------------------------------------------------ simulation
def _loop_variant_for(variant: str) -> str:
    """The loop variant of a simulation variant: a discrete-time one's continuous limit."""
    return variant if variant in LOOP_VARIANTS else "simulink"  # "simulink-held"


def _simulate(kind: str, p: dict[str, float], variant: str, sc: Scenario, **options: Any):
    from uam import UAM, simulate

    v = paper.VARIANTS[variant]
    model = options.pop("model", None) or UAM()
    build = paper.pid_controller if kind == "pid" else paper.fopid_controller
    traj = paper.trajectory(sc.amplitude, sc.step_times)
    return simulate(
        model, build(v.name, p), traj, sc.t_final, v.dt, solver=v.solver,
        q0=paper.start_configuration(model), hold_steps_in_stages=v.hold_steps_in_stages,
        **options,
    )


def objective(
    kind: str,
    params: Mapping[str, float] | None,
    objective: str = "ise",
    evaluate: str = "loop",
    variant: str = "exact",
    scenario: Scenario | None = None,
    method: str = "auto",
) -> float | NDArray[np.float64]:
    """ISE, IAE, ITAE or ITSE of a parameter set on the paper's scenario.

    Parameters
    ----------
    kind : {"pid", "fopid"}
        Controller.
    params : mapping, optional
        ``kp, ki, kd`` (and ``lam, mu``); missing names take the paper's values.
    objective : {"ise", "iae", "itae", "itse"}, default "ise"
        The index (:func:`uam.compute_metrics`'s definitions).
    evaluate : {"loop", "simulation"}, default "loop"
        Decoupled per-axis loop, or the full nonlinear simulation.
    variant : str, default "exact"
        For ``"loop"`` one of :data:`LOOP_VARIANTS`; for ``"simulation"`` any
        of :data:`uam.paper.VARIANTS`.
    scenario : Scenario, optional
        Default the paper's (:data:`PAPER_SCENARIO`).
    method : {"auto", "parseval", "time"}, default "auto"
        Loop method (module docstring); ``"auto"`` is ``"parseval"`` for the ISE
        and ``"time"`` otherwise. Ignored for ``"simulation"``.

    Returns
    -------
    float or numpy.ndarray
        One float for the loop; per axis ``(3,)`` for a simulation.

    Raises
    ------
    ValueError
        For an unknown name or bad parameter (the message lists the valid ones).
    UnstableLoopError
        ``"loop"``: the closed loop is not asymptotically stable.
    uam.SimulationDivergedError
        ``"simulation"``: the run diverged.

    Examples
    --------
    >>> from analysis import objective
    >>> round(objective("fopid", None), 4)                  # Parseval
    0.691
    >>> round(objective("fopid", None, method="time"), 4)   # exact 60 s horizon
    0.691
    >>> objective("fopid", None, objective="ise2")
    Traceback (most recent call last):
    ...
    ValueError: objective must be one of ['ise', 'iae', 'itae', 'itse'], got 'ise2'
    """
    objective = _choice(objective, "objective", OBJECTIVES)
    evaluate = _choice(evaluate, "evaluate", _EVALUATE)
    method = _choice(method, "method", _METHODS)
    sc = PAPER_SCENARIO if scenario is None else scenario
    if not isinstance(sc, Scenario):
        raise TypeError(f"scenario must be an analysis.objectives.Scenario, got {sc!r}")
    if evaluate == "simulation":
        p = check_params(kind, params)
        _choice(variant, "variant", tuple(paper.VARIANTS))
        res = _simulate(kind, p, variant, sc)
        return np.asarray(getattr(res.metrics(), objective), dtype=float)
    if variant not in LOOP_VARIANTS:
        raise ValueError(
            f"variant must be one of {list(LOOP_VARIANTS)} with evaluate='loop' (the others "
            f"exist only in discrete time: use evaluate='simulation'), got {variant!r}"
        )
    if method == "parseval" and objective != "ise":
        raise ValueError(f"method='parseval' computes the ISE only, got objective={objective!r}")
    if objective == "ise" and method in ("auto", "parseval"):
        sysm = axis_system(kind, params, variant)
        _require_stable(sysm)
        return _parseval_ise(sysm, sc)
    return loop_response(kind, params, variant, sc).values[objective]
