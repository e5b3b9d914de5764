r"""Tuning objectives of any loop: ISE, IAE, ITAE, ITSE.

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

Any :class:`analysis.Loop` (plant ``P``, controller ``C``, unity feedback) is
evaluated the same way: the error after a unit reference jump is the step response
of ``S = 1/(1 + C P)`` (:func:`loop_system`: ``G = S/s``), and the loop must be
asymptotically stable on its characteristic pseudo-polynomial ``N_C N_P + D_C D_P``
(unreduced, so a cancelled unstable pole is seen).

**Horizon.** The integrals run over the scenario's horizon ``[0, t_final]``
(``horizon="scenario"``, the default): the paper's ISE is over its 60 s and the
``"simulation"`` objective over the run, so tuning on the loop and on the simulation
optimise the same number. ``horizon="infinite"`` (ISE of the loop only) is the
energy over ``[0, inf)``: the scenario's value plus ``x(T)' P x(T)`` (the Lyapunov
equation's observability Gramian) for a rational loop, Parseval's
:math:`\frac{2A^2}{\pi}\int_0^\infty |G(j\omega)|^2 (1 - \cos\omega(t_2 - t_1))
\,d\omega` by QUADPACK's QAGI/QAWF (R. Piessens et al., *QUADPACK*, Springer 1983)
with its error estimate checked for a fractional one. (Until issue 18 the default
was that infinite-horizon Parseval value, with fixed Gauss–Legendre panels that
missed narrow resonance peaks: ``{"kp": 0.1, "ki": 0.5, "kd": 5}`` gave -20.65 where
the 60 s value is 39.822 and the infinite-horizon one 60.030.)

**Accuracy.** ``e(t)`` is the exact response (modes or matrix exponentials of the
state space for a rational ``G``; :func:`fotf.inverse_laplace_response`, to about
``1e-14``, for a fractional one) at the nodes of a global adaptive Gauss–Kronrod
(G7-K15) quadrature on panels graded towards each step; for ``|e|`` (IAE, ITAE)
the panels end at the zeros of ``e``, located by regula falsi, where the Kronrod
error estimate would otherwise be unreliable. Panels are bisected until the
estimate is below ``rtol`` (``objective.rtol``, ``1e-9``) relative (or ``1e-14``
of the index's natural size). If ``objective.max_panels`` or
``objective.max_rounds`` is spent first, a rational loop is recomputed point by
point by QUADPACK's QAGS with its estimate checked; a fractional loop (each point a
Laplace inversion) is refused with ``FloatingPointError``. No value whose estimate
exceeds the tolerance is returned. A horizon needing more than
``objective.max_panels`` initial panels is refused before the work (``ValueError``).
``tests/analysis/test_objectives.py`` checks the values against closed forms of
sums of exponentials (mpmath), an ODE solution and, for fractional loops, a fixed
fine rule on the response checked against the Fourier cosine integral.

**Loops with a delay** (``L = L_0 e^{-tau s}``, ``L_0`` strictly proper) are evaluated
the same way on the exact error of :class:`analysis.delay_response.DelayedStep`:
exact on ``[0, 2 tau)`` (the first echo is the step response of the fractional
``L_0``), a de Hoog inversion of the remainder after, each value with an error
estimate that is carried through the index and added to the Kronrod estimate; the
panels are graded at the kinks ``k tau``. Their tolerance is ``objective.delay_rtol``
(``1e-6``, a bound on the error; ``tests/analysis/test_delay_response.py`` finds
``1e-10`` against exact
rational values and a method-of-steps ODE). When the inverted values alone miss the
tolerance the value is refused (``FloatingPointError``). Their stability is the
argument principle on the unreduced quasi-polynomial ``D_C D_P + N_C N_P e^{-tau s}``
(:meth:`fotf.FeedbackSystem.stability`); ``horizon="infinite"`` is refused for them.

The stability test is :func:`fotf.stability`: Matignon's theorem for commensurate
orders, otherwise the certified argument principle on the exact orders (the
frequency-domain test of C. Hwang and Y.-C. Cheng, "A numerical algorithm for
stability testing of fractional delay systems", Automatica 42, 2006): no
commensurate order is needed, and a pole at ``1e-13`` or ``1e9`` rad/s is seen.
A verdict that cannot be decided is a ``FloatingPointError``; a loop that is not
asymptotically stable (a pole at the origin included) is an
:class:`UnstableLoopError`, never a number.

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
from scipy import integrate, signal

import fotf
from fotf import FOTF
from fotf.config import get_default, register_default
from uam import paper

from .delay_response import DelayedStep

#: the orders' range the FOPID class accepts
ORDER_RANGE = fotf.FOPID.ORDER_RANGE

__all__ = [
    "OBJECTIVES",
    "LOOP_VARIANTS",
    "Scenario",
    "PAPER_SCENARIO",
    "AxisSystem",
    "HORIZONS",
    "LoopResponse",
    "LoopSystem",
    "controller_family",
    "loop_system",
    "check_plant",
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
_METHODS = ("auto", "time", "parseval")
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
        ``kp, ki, kd`` (``>= 0``) and for ``"fopid"`` ``lam, mu`` (in ``[0, 2]``, as
        :class:`fotf.FOPID` accepts).

    Returns
    -------
    dict
        All the controller's parameters, as floats.

    Raises
    ------
    ValueError
        For an unknown kind or name, a negative gain or an order outside ``[0, 2]``.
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
            lo, hi = ORDER_RANGE
            if not lo <= v <= hi:
                raise ValueError(f"params[{key!r}] must be in [{lo:g}, {hi:g}], got {v}")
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


# ------------------------------------------------------------------ budgets
#: relative accuracy of every loop objective (the adaptive quadrature's target)
register_default("objective.rtol", 1e-9)
#: relative accuracy of the objective of a loop with a delay (its error is a checked
#: de Hoog inversion, :mod:`analysis.delay_response`, good to about 1e-9 near the kinks)
register_default("objective.delay_rtol", 1e-6)
#: most Gauss-Kronrod panels one loop objective may use (decided before the work)
register_default("objective.max_panels", 20_000)
#: most refinement rounds of the adaptive quadrature (each evaluates the response once)
register_default("objective.max_rounds", 60)

#: the horizons of the loop objective
HORIZONS = ("scenario", "infinite")


# ------------------------------------------------------------------ stability
def _cancel_origin(G: FOTF) -> FOTF:
    """`G` with the power of ``s`` common to numerator and denominator cancelled (the
    ``s^lam`` the FOPID loop carries when ``ki = 0`` is no pole at the origin)."""
    shift = float(min(np.min(G.den_orders), np.min(G.num_orders)))
    if shift == 0:
        return G
    return FOTF(G.num, G.num_orders - shift, G.den, G.den_orders - shift)


def _stability(G: Any) -> fotf.StabilityResult:
    """:func:`fotf.stability` of `G` (Matignon's test for commensurate orders, the
    certified argument principle otherwise: no commensurate order needed); for a
    :class:`fotf.FeedbackSystem` (a loop with a delay) the argument principle on its
    quasi-polynomial (:meth:`fotf.FeedbackSystem.stability`)."""
    if isinstance(G, fotf.FeedbackSystem):
        return G.stability()
    return fotf.stability(_cancel_origin(G))


def _is_stable(G: FOTF) -> bool:
    """Whether `G` is asymptotically stable; ``FloatingPointError`` if undecided."""
    res = _stability(G)
    if res.stable is None:
        raise FloatingPointError(res.reason)
    return bool(res.stable)


def _require_stable(sysm: AxisSystem) -> None:
    res = _stability(sysm.G)
    if res.stable is None:
        raise FloatingPointError(
            f"the stability of the {sysm.kind} loop with {sysm.params} is undecided: "
            f"{res.reason}"
        )
    if not res.stable:
        raise UnstableLoopError(
            f"the closed loop of the {sysm.kind} with {sysm.params} (variant "
            f"{sysm.variant!r}) is not asymptotically stable ({res.reason})",
            dict(sysm.params),
        )


# ------------------------------------------------------------------ time response
def _rational_ss(G: FOTF) -> tuple[NDArray, NDArray, NDArray] | None:
    """``(A, B, C)`` of `G` when all its orders are integers, else ``None``."""
    if isinstance(G, DelayedStep):
        return None
    orders = np.r_[G.num_orders, G.den_orders]
    if not np.all(np.mod(orders, 1.0) == 0):
        return None
    shift = int(min(G.num_orders.min(), G.den_orders.min()))
    num = np.zeros(int(G.num_orders.max()) - shift + 1)
    den = np.zeros(int(G.den_orders.max()) - shift + 1)
    num[(num.size - 1 - (G.num_orders - shift)).astype(int)] = G.num
    den[(den.size - 1 - (G.den_orders - shift)).astype(int)] = G.den
    # the controller canonical form, as control.ss(control.tf(num, den)) builds it when
    # slycot is absent (a tuner asks for it at every candidate: the TransferFunction
    # and StateSpace objects cost ten times the realisation)
    A, B, C, _ = signal.tf2ss(num, den)
    return A, B, C


def _impulse(G: FOTF, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Impulse response of `G` at increasing times `t` (``>= 0``), exact.

    Rational `G`: the sum of its modes when the eigenvectors are well conditioned,
    else matrix exponentials of the state space (Oustaloup poles cluster too tightly
    for the Laplace inversion's pole polishing); fractional `G`:
    :func:`fotf.inverse_laplace_response`, which needs the poles on the principal
    sheet (:func:`fotf.poles`, any orders); ``ValueError`` when they cannot be located.
    """
    t = np.asarray(t, dtype=float)
    if isinstance(G, DelayedStep):
        return G(t)
    ss = _rational_ss(G)
    if ss is None:
        try:
            return fotf.inverse_laplace_response(G, t, kind="impulse")
        except ValueError as exc:
            raise ValueError(f"no exact time response of the loop's error: {exc}") from None
    A, B, Cm = ss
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
        h = round(float(ti - prev), 13)
        if h not in cache:
            cache[h] = expm(A * h)
        x = cache[h] @ x
        prev = ti
        y[i] = (Cm @ x)[0]
    return y


def _graded_edges(length: float) -> NDArray[np.float64]:
    """Panel edges on ``[0, length]``: geometric towards 0 (where the response of a
    fractional loop has its ``t^(1-mu)`` singularity), then half seconds."""
    head = min(1.0, length)
    edges = np.unique(np.r_[0.0, np.geomspace(1e-6 * head, head, 13),
                            np.linspace(head, length, max(2, int(math.ceil(2 * length)) + 1))])
    return edges[edges <= length]


def _panel_count(length: float) -> int:
    return 14 + max(1, int(math.ceil(2 * length)))


def _graded_nodes(length: float, n_panel: int = 8) -> tuple[NDArray, NDArray]:
    """Composite Gauss–Legendre nodes and weights on ``[0, length]``, graded towards 0."""
    edges = _graded_edges(length)
    x, w = np.polynomial.legendre.leggauss(n_panel)
    a, b = edges[:-1], edges[1:]
    nodes = ((b - a)[:, None] * (x + 1) / 2 + a[:, None]).ravel()
    weights = ((b - a)[:, None] * w / 2).ravel()
    return nodes, weights


# 15-point Kronrod rule and its embedded 7-point Gauss rule (QUADPACK's QK15)
_XK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                0.207784955007898467600689403773245, 0.0])
_WK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                0.381830050505118944950369775488975, 0.417959183673469387755102040816327])
_GK_X = np.r_[-_XK[:-1], _XK[::-1]]
_GK_W = np.r_[_WK[:-1], _WK[::-1]]
_GK_G = np.zeros(15)
_GK_G[1:15:2] = np.r_[_WG[:-1], _WG[::-1]]


@dataclass
class _Panels:
    seg: NDArray  # 0: [t1, t2) after the first step, 1: [t2, T] after the second
    a: NDArray
    b: NDArray


def _indices(t: NDArray, e: NDArray) -> NDArray:
    """``e^2, |e|, t |e|, t e^2`` stacked (the order of :data:`OBJECTIVES`)."""
    return np.stack([e * e, np.abs(e), t * np.abs(e), t * e * e])


def _g_at(G: FOTF, x: NDArray) -> NDArray:
    """:func:`_impulse` at any array of times (sorted and made unique first)."""
    u, inv = np.unique(x, return_inverse=True)
    return _impulse(G, u)[inv].reshape(x.shape)


def _error_at(G: FOTF, sc: Scenario, seg: NDArray, tau: NDArray) -> NDArray:
    """The pulse error at ``tau`` after the step of `seg` (0: ``t1``, 1: ``t2``), both
    arrays of one shape."""
    gap = sc.step_times[1] - sc.step_times[0]
    second = seg == 1
    both = _g_at(G, np.r_[tau.ravel(), tau[second] + gap])
    e = both[: tau.size].reshape(tau.shape)
    e[second] = both[tau.size:] - e[second]
    return sc.amplitude * e


def _panel_values(G: FOTF, sc: Scenario, p: _Panels) -> tuple[NDArray, ...]:
    t1, t2 = sc.step_times
    tau = (p.a + p.b)[:, None] / 2 + (p.b - p.a)[:, None] / 2 * _GK_X
    e = _error_at(G, sc, np.repeat(p.seg[:, None], 15, axis=1), tau)
    t = np.where((p.seg == 1)[:, None], t2, t1) + tau
    f = _indices(t, e)  # (4, panels, 15)
    half = (p.b - p.a) / 2
    kron = half * (f @ _GK_W)
    gauss = half * (f @ _GK_G)
    err = np.abs(kron - gauss)
    if isinstance(G, DelayedStep):
        # the error estimates of the inverted values, carried through each index
        err = err + half * (_inversion_bound(G, sc, p.seg, tau, t, e) @ _GK_W)
    return t, e, half[:, None] * _GK_W, kron, err


def _inversion_bound(G: DelayedStep, sc: Scenario, seg: NDArray, tau: NDArray, t: NDArray,
                     e: NDArray) -> NDArray:
    """Bounds on the change of ``e^2, |e|, t |e|, t e^2`` by the error estimates of a
    delayed loop's inverted values (``|(e + d)^2 - e^2| <= d (2 |e| + d)``)."""
    gap = sc.step_times[1] - sc.step_times[0]
    d = G.errors(tau)
    second = np.broadcast_to((seg == 1)[:, None], tau.shape)
    d = d + np.where(second, G.errors(np.where(second, tau + gap, tau)), 0.0)
    d = abs(sc.amplitude) * d
    sq = d * (2 * np.abs(e) + d)
    return np.stack([sq, d, t * d, t * sq])


def _sign_changes(G: FOTF, sc: Scenario, p: _Panels, e: NDArray) -> _Panels:
    """`p` split at the zeros of the error (where ``|e|`` has a kink, which the
    Gauss–Kronrod estimate can miss): brackets from sign changes between neighbouring
    nodes, zeros by the Illinois variant of regula falsi to ``1e-14`` relative."""
    tau = (p.a + p.b)[:, None] / 2 + (p.b - p.a)[:, None] / 2 * _GK_X
    order = np.lexsort((tau[:, 0], p.seg))
    tau, e, seg = tau[order].ravel(), e[order].ravel(), np.repeat(p.seg[order], 15)
    k = np.flatnonzero((np.sign(e[:-1]) * np.sign(e[1:]) < 0) & (seg[:-1] == seg[1:]))
    if k.size == 0:
        return p
    lo, hi, flo, fhi, sg = tau[k], tau[k + 1], e[k], e[k + 1], seg[k]
    side = np.zeros(k.size)
    for _ in range(60):
        x = np.clip(hi - fhi * (hi - lo) / (fhi - flo), lo, hi)
        fx = _error_at(G, sc, sg, x)
        left = np.sign(fx) == np.sign(flo)
        # Illinois: halve the value kept twice on the same side
        flo_new = np.where(left, fx, np.where(side == -1, flo / 2, flo))
        fhi_new = np.where(~left, fx, np.where(side == 1, fhi / 2, fhi))
        lo, hi = np.where(left, x, lo), np.where(left, hi, x)
        side = np.where(left, 1, -1)
        flo, fhi = flo_new, fhi_new
        if np.all((hi - lo <= 1e-14 * np.maximum(1.0, hi)) | (fx == 0)):
            break
    roots = np.where(np.abs(flo) < np.abs(fhi), lo, hi)
    segs, starts, ends = [], [], []
    for s_id in np.unique(p.seg):
        mine = p.seg == s_id
        edges = np.unique(np.r_[p.a[mine], p.b[mine], roots[sg == s_id]])
        segs.append(np.full(edges.size - 1, s_id))
        starts.append(edges[:-1])
        ends.append(edges[1:])
    return _Panels(np.concatenate(segs), np.concatenate(starts), np.concatenate(ends))


def _scales(sc: Scenario, T: float) -> NDArray:
    """Absolute floors of the four indices (1e-14 of their natural size)."""
    A = abs(sc.amplitude)
    return 1e-14 * np.array([A * A * T, A * T, A * T * T, A * A * T * T])


def _adaptive(G: FOTF, sc: Scenario, T: float, rtol: float, which: int | None):
    """Global adaptive Gauss–Kronrod (G7-K15) quadrature of the four indices of the
    pulse error over ``[t1, T]``; panels are bisected where the error estimate is
    above its share of the tolerance. Returns ``None`` when the panel budget is spent
    before the estimate meets ``rtol`` (the caller then takes the slower route)."""
    t1, t2 = sc.step_times
    max_panels = int(get_default("objective.max_panels"))
    lengths = [min(t2, T) - t1] + ([T - t2] if T > t2 else [])
    need = sum(_panel_count(L) for L in lengths)
    if need > max_panels:
        raise ValueError(
            f"the horizon of {T:g} s needs about {need} quadrature panels, above "
            f"objective.max_panels={max_panels} (fotf.config): shorten the scenario's "
            "t_final or raise the limit"
        )
    if isinstance(G, DelayedStep):  # the kinks at the multiples of the delay
        edges = [G.kinks(L) for L in lengths]
    else:
        edges = [_graded_edges(L) for L in lengths]
    p = _Panels(np.concatenate([np.full(e.size - 1, k) for k, e in enumerate(edges)]),
                np.concatenate([e[:-1] for e in edges]), np.concatenate([e[1:] for e in edges]))
    t, e, w, kron, err = _panel_values(G, sc, p)
    if which in (None, 1, 2):  # |e|: panels end at the zeros of e
        split_p = _sign_changes(G, sc, p, e)
        if split_p.a.size != p.a.size:
            p = split_p
            t, e, w, kron, err = _panel_values(G, sc, p)
    floor = _scales(sc, T)
    rows = slice(None) if which is None else slice(which, which + 1)
    total_len = sum(lengths)
    max_rounds = int(get_default("objective.max_rounds"))
    for _ in range(max_rounds + 1):
        value = kron.sum(axis=1)
        tol = np.maximum(rtol * np.abs(value), floor)
        if np.all(err.sum(axis=1)[rows] <= tol[rows]):
            break
        if isinstance(G, DelayedStep):
            _check_inversion(G, sc, p, tol, rows)
        share = (p.b - p.a) / total_len
        split = np.any(err[rows] > 0.5 * tol[rows, None] * share, axis=0)
        if p.a.size + np.count_nonzero(split) > max_panels:
            return None
        mid = (p.a[split] + p.b[split]) / 2
        new = _Panels(np.r_[p.seg[split], p.seg[split]], np.r_[p.a[split], mid],
                      np.r_[mid, p.b[split]])
        nt, ne, nw, nk, nerr = _panel_values(G, sc, new)
        keep = ~split
        p = _Panels(np.r_[p.seg[keep], new.seg], np.r_[p.a[keep], new.a],
                    np.r_[p.b[keep], new.b])
        t, e, w = np.r_[t[keep], nt], np.r_[e[keep], ne], np.r_[w[keep], nw]
        kron = np.c_[kron[:, keep], nk]
        err = np.c_[err[:, keep], nerr]
    else:
        return None
    order = np.argsort(t.ravel(), kind="stable")
    return (t.ravel()[order], e.ravel()[order], w.ravel()[order], kron.sum(axis=1),
            err.sum(axis=1))


def _check_inversion(G: DelayedStep, sc: Scenario, p: _Panels, tol: NDArray,
                     rows: slice) -> None:
    """Refuse when the inverted values alone miss the tolerance (refining the panels
    does not make them more accurate)."""
    tau = (p.a + p.b)[:, None] / 2 + (p.b - p.a)[:, None] / 2 * _GK_X
    t = np.where((p.seg == 1)[:, None], sc.step_times[1], sc.step_times[0]) + tau
    e = _error_at(G, sc, np.repeat(p.seg[:, None], 15, axis=1), tau)
    inv = (((p.b - p.a) / 2) * (_inversion_bound(G, sc, p.seg, tau, t, e) @ _GK_W)).sum(axis=1)
    if np.any(inv[rows] > 0.5 * tol[rows]):
        k = int(np.argmax(inv[rows] / tol[rows]))
        name = OBJECTIVES[range(4)[rows][k]].upper()
        raise FloatingPointError(
            f"the {name} of the loop with a delay: the numerical Laplace inversion of its "
            f"error (de Hoog) is accurate to {inv[rows][k]:.3g} only, above the tolerance "
            f"{tol[rows][k]:.3g} (rtol, objective.rtol); no less accurate value is returned"
        )


def _quadpack(G: FOTF, sc: Scenario, T: float, rtol: float, which: int):
    """The slow exact route: QUADPACK's QAGS (R. Piessens et al., *QUADPACK*,
    Springer 1983) on the exact response, point by point, its error estimate checked."""
    t1, t2 = sc.step_times
    gap = t2 - t1
    A = sc.amplitude

    def g(x: float) -> float:
        return float(_impulse(G, np.array([x]))[0])

    def f(tau: float, seg: int) -> float:
        e = A * (g(tau) if seg == 0 else g(tau + gap) - g(tau))
        return float(_indices(np.array([(t1, t2)[seg] + tau]), np.array([e]))[which, 0])

    floor = _scales(sc, T)[which]
    total, error = 0.0, 0.0
    lengths = [min(t2, T) - t1] + ([T - t2] if T > t2 else [])
    with warnings.catch_warnings():
        warnings.simplefilter("error", integrate.IntegrationWarning)
        for seg, L in enumerate(lengths):
            try:
                v, err = integrate.quad(f, 0.0, L, args=(seg,), limit=2000, epsrel=rtol,
                                        epsabs=floor / 2)[:2]
            except integrate.IntegrationWarning as exc:
                raise FloatingPointError(f"QUADPACK did not converge: {exc}") from None
            total, error = total + v, error + err
    if not error <= max(rtol * abs(total), floor):
        raise FloatingPointError(
            f"QUADPACK's error estimate {error:.3g} is above the tolerance rtol={rtol:g}"
        )
    return total, error


def _lyapunov_tail(G: FOTF, sc: Scenario, T: float) -> float:
    """``int_T^inf e^2 dt`` of a rational loop: ``x(T)' P x(T)`` with
    ``A' P + P A = -C' C`` (the observability Gramian)."""
    from scipy.linalg import expm, solve_continuous_lyapunov

    A, B, Cm = _rational_ss(G)  # type: ignore[misc]
    t1, t2 = sc.step_times
    Q = Cm.T @ Cm
    with warnings.catch_warnings():
        # a pole near 0 (ki -> 0) makes the solver perturb; the residual check decides
        warnings.simplefilter("ignore", RuntimeWarning)
        P = solve_continuous_lyapunov(A.T, -Q)
    residual = np.abs(A.T @ P + P @ A + Q).max()
    if not residual <= 1e-9 * (np.abs(A).max() * np.abs(P).max() + np.abs(Q).max()):
        raise FloatingPointError(
            f"the Lyapunov equation of the tail is ill conditioned (residual {residual:.3g})"
        )
    x = sc.amplitude * (expm(A * (T - t1)) @ B[:, 0] - expm(A * (T - t2)) @ B[:, 0])
    return float(x @ P @ x)


def _parseval_tail(G: FOTF, sc: Scenario, rtol: float) -> float:
    """``int_0^inf e^2 dt`` of a fractional loop by Parseval (QUADPACK's QAGI and QAWF),
    error estimates checked."""
    Gjw = _scalar_evaluator(G)

    def power(w: float) -> float:
        return abs(Gjw(w)) ** 2

    gap = sc.step_times[1] - sc.step_times[0]
    total, e1 = _quad(power)
    cross, e2 = _quad(power, weight="cos", wvar=gap, limlst=200, epsabs=1e-12 * total)
    value = 2 * sc.amplitude**2 / math.pi * (total - cross)
    err = 2 * sc.amplitude**2 / math.pi * (e1 + e2)
    if not err <= max(1e-7 * abs(value), 1e-14):
        raise FloatingPointError(
            f"the Parseval integral's error estimate {err:.3g} is above 1e-7 relative"
        )
    return float(value)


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
        w = max(w, 1e-300)
        return sum(c * w**o for c, o in num) / sum(c * w**o for c, o in den)

    return value


def _quad(f: Callable[[float], float], **kw: Any) -> tuple[float, float]:
    with warnings.catch_warnings():
        warnings.simplefilter("error", integrate.IntegrationWarning)
        try:
            value, err = integrate.quad(f, 0.0, np.inf, limit=2000, epsrel=1e-10,
                                        **({"epsabs": 0.0} | kw))[:2]
        except integrate.IntegrationWarning as exc:
            raise FloatingPointError(f"Parseval integral did not converge: {exc}") from exc
    return value, err


# ------------------------------------------------------------------ any loop
@dataclass(frozen=True)
class LoopSystem:
    """The error and command systems of an :class:`analysis.Loop` under a reference pulse.

    Attributes
    ----------
    kind : str
        The controller's family (``"pid"``, ``"fopid"``, ... or ``"fixed"``).
    variant : str
        ``"exact"`` (the loop as given).
    params : dict
        The controller's parameters.
    C, L : FOTF
        Controller and open loop ``C P``.
    G : FOTF or analysis.delay_response.DelayedStep
        Error after a unit reference jump, ``e = g * delta``: ``S(s)/s`` with
        ``S = 1/(1 + L)`` (``g`` is the step response of ``S``); for a loop with a
        delay the :class:`~analysis.delay_response.DelayedStep` ``g`` itself.
    V : FOTF or None
        Command after a unit reference jump: ``C S / s`` (``None`` with a delay).
    chi : FOTF or fotf.FeedbackSystem
        ``1 / (N_C N_P + D_C D_P)``: the characteristic pseudo-polynomial of the
        loop from the unreduced controller and plant (an unstable pole of the plant
        cancelled by a zero of the controller is still seen); with a delay the
        :class:`fotf.FeedbackSystem` ``P/(1 + P C)``, whose characteristic function
        is the unreduced quasi-polynomial ``D_C D_P + N_C N_P e^{-tau s}``.
    loop : analysis.Loop
        The loop.

    Examples
    --------
    >>> from analysis import Loop
    >>> from analysis.objectives import loop_system
    >>> sysm = loop_system(Loop("1/(s + 1)", "2"))
    >>> complex(sysm.G(1.0))          # S/s = (s + 1)/(s (s + 3)) at s = 1
    (0.5+0j)
    """

    kind: str
    variant: str
    params: dict[str, float]
    C: FOTF
    L: FOTF
    G: Any
    V: Any
    chi: Any
    loop: Any


def _pp_mul(a: NDArray, ao: NDArray, b: NDArray, bo: NDArray) -> tuple[NDArray, NDArray]:
    """Product of two pseudo-polynomials (coefficients, orders)."""
    return np.outer(a, b).ravel(), np.add.outer(ao, bo).ravel()


def controller_family(controller: Any) -> str:
    """The family of a controller object (its ``family`` attribute, as every
    :class:`fotf.Controller` has); ``"fixed"`` for a system without parameters.

    Parameters
    ----------
    controller : controller object or fixed system
        See :class:`analysis.Loop`.

    Returns
    -------
    str

    Examples
    --------
    >>> from fotf import FOPID
    >>> from analysis.objectives import controller_family
    >>> controller_family(FOPID(3, 0.1, 1, 0.1, 0.8)), controller_family(FOPID.pid(1, 1, 1))
    ('fopid', 'pid')
    """
    family = getattr(controller, "family", None)
    return family if isinstance(family, str) else "fixed"


def check_plant(plant: FOTF) -> None:
    """Refuse a plant the objective cannot evaluate: an improper one.

    Parameters
    ----------
    plant : FOTF
        The plant (with or without a delay).

    Raises
    ------
    ValueError
        If `plant` is improper (relative order < 0).

    Examples
    --------
    >>> import fotf
    >>> from analysis.objectives import check_plant
    >>> check_plant(fotf.fotf("s^2/(s + 1)"))
    Traceback (most recent call last):
    ...
    ValueError: plant must be proper (relative order >= 0), got relative order -1 ...
    """
    from .loop import one_line

    if plant.relative_order() < 0:
        raise ValueError(
            f"plant must be proper (relative order >= 0), got relative order "
            f"{plant.relative_order():g} for {one_line(plant)}"
        )


def loop_system(loop: Any) -> LoopSystem:
    """Error, command and characteristic systems of a loop (:class:`LoopSystem`).

    Parameters
    ----------
    loop : analysis.Loop
        The loop (unity negative feedback, reference pulse at the input of ``C``'s
        error).

    Returns
    -------
    LoopSystem

    Raises
    ------
    TypeError
        If `loop` is not an :class:`analysis.Loop`.
    ValueError
        If the plant is improper, or the loop has a delay and is not retarded (its
        undelayed part is not strictly proper).
    """
    from .loop import Loop

    if not isinstance(loop, Loop):
        raise TypeError(f"loop must be an analysis.Loop, got {type(loop).__name__}")
    P, C, L = loop.plant, loop.C, loop.L
    check_plant(P)
    if L.delay:
        try:
            G_delayed = DelayedStep(L)
        except ValueError as exc:
            raise ValueError(f"loop {loop.name!r}: {exc}") from None
        return LoopSystem(controller_family(loop.controller), "exact", dict(loop.params), C,
                          L, G_delayed, None, fotf.FeedbackSystem(P, C), loop)
    N, No, D, Do = L.num, L.num_orders, L.den, L.den_orders
    G = FOTF(D, Do, np.r_[D, N], np.r_[Do + 1.0, No + 1.0])
    # numerators and denominators with orders >= 0 (FOTF keeps 1/s as s^-1 / 1)
    cs = -min(0.0, float(C.num_orders.min()), float(C.den_orders.min()))
    ps = -min(0.0, float(P.num_orders.min()), float(P.den_orders.min()))
    a, ao = _pp_mul(C.num, C.num_orders + cs, P.num, P.num_orders + ps)
    b, bo = _pp_mul(C.den, C.den_orders + cs, P.den, P.den_orders + ps)
    chi = FOTF([1.0], [0.0], np.r_[a, b], np.r_[ao, bo])
    params = dict(loop.params)
    return LoopSystem(controller_family(loop.controller), "exact", params, C, L, G, C * G,
                      chi, loop)


def _require_stable_loop(sysm: LoopSystem) -> None:
    res = _stability(sysm.chi)
    name = sysm.loop.name
    if res.stable is None:
        raise FloatingPointError(f"the stability of loop {name!r} is undecided: {res.reason}")
    if not res.stable:
        raise UnstableLoopError(
            f"loop {name!r} is not asymptotically stable (characteristic pseudo-polynomial "
            f"N_C N_P + D_C D_P: {res.reason})", dict(sysm.params))


def _is_loop(x: Any) -> bool:
    from .loop import Loop

    return isinstance(x, Loop)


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
        Quadrature weights of `t` on ``[t_1, horizon]``.
    values : dict
        ``ise``, ``iae``, ``itae``, ``itse`` of `e` over ``[0, horizon]``.
    errors : dict
        Error estimates of `values` (each below ``rtol`` relative or its absolute
        floor for the index that was asked for; the others are by-products).
    horizon : float
        The end of the integrals, seconds (the scenario's ``t_final``).
    system : AxisSystem or LoopSystem
        The loop.

    Examples
    --------
    >>> from analysis.objectives import loop_response
    >>> r = loop_response("fopid", None)
    >>> round(r.values["ise"], 4), r.horizon
    (0.691, 60.0)
    """

    t: NDArray[np.float64]
    e: NDArray[np.float64]
    weights: NDArray[np.float64]
    values: dict[str, float]
    errors: dict[str, float]
    horizon: float
    system: Any


def _check_rtol(rtol: Any, delayed: bool = False) -> float:
    value = get_default("objective.delay_rtol" if delayed else "objective.rtol", rtol)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
            1e-13 <= float(value) < 1e-2):
        raise ValueError(f"rtol must be a real number in [1e-13, 1e-2), got {value!r}")
    return float(value)


def _response(G: FOTF, sc: Scenario, rtol: float, which: int | None):
    T = sc.t_final
    out = _adaptive(G, sc, T, rtol, which)
    if out is not None:
        t, e, w, values, errors = out
        return t, e, w, dict(zip(OBJECTIVES, values.tolist(), strict=True)), dict(
            zip(OBJECTIVES, errors.tolist(), strict=True))
    # the panel or round budget was spent before the error estimate met rtol: the slow
    # route, point by point, for a rational loop (exact modes, cheap); for a fractional
    # loop each point is a Laplace inversion, beyond any time budget: refused
    idx = 0 if which is None else which
    if _rational_ss(G) is None:
        raise FloatingPointError(
            f"the {OBJECTIVES[idx].upper()} did not reach rtol={rtol:g} within "
            f"objective.max_panels={get_default('objective.max_panels')} and "
            f"objective.max_rounds={get_default('objective.max_rounds')} (fotf.config); "
            "no less accurate value is returned"
        )
    v, err = _quadpack(G, sc, T, rtol, idx)
    return (np.zeros(0), np.zeros(0), np.zeros(0), {OBJECTIVES[idx]: v},
            {OBJECTIVES[idx]: err})


def loop_response(
    loop: Any,
    params: Mapping[str, float] | None = None,
    variant: str = "exact",
    scenario: Scenario | None = None,
    *,
    rtol: float | None = None,
) -> LoopResponse:
    """Error of the decoupled loop over the scenario's horizon, and its four indices.

    Parameters
    ----------
    loop : analysis.Loop or {"pid", "fopid"}
        Any loop, or the paper's per-axis loop with that controller.
    params : mapping, optional
        Parameter changes (for the paper's kinds, missing ones are the paper's).
    variant : {"exact", "oustaloup", "simulink-filtered", "simulink"}, default "exact"
        The paper's loop variant (``"exact"`` for a Loop).
    scenario : Scenario, optional
        Default the paper's; the integrals run over ``[0, scenario.t_final]``.
    rtol : float, optional
        Relative accuracy of the indices (default ``objective.rtol``, ``1e-9``).

    Returns
    -------
    LoopResponse
        Error at the quadrature nodes and the four integral indices.

    Raises
    ------
    UnstableLoopError
        If the closed loop is not asymptotically stable.
    FloatingPointError
        If the stated accuracy cannot be reached (never a less accurate value).
    ValueError
        If the horizon needs more than ``objective.max_panels`` panels.

    Examples
    --------
    >>> from analysis.objectives import loop_response
    >>> r = loop_response("pid", None)
    >>> round(r.values["ise"], 4)            # docs/reproducibility.rst: 2.6967
    2.6967
    """
    sc = _check_scenario(scenario)
    tol = _check_rtol(rtol)
    if _is_loop(loop):
        if variant != "exact":
            raise ValueError(f"the variants are the paper's loop's, got {variant!r}")
        sysm = loop_system(loop.with_params(**params) if params else loop)
        _require_stable_loop(sysm)
        tol = _check_rtol(rtol, isinstance(sysm.G, DelayedStep))
    else:
        sysm = axis_system(loop, params, variant)
        _require_stable(sysm)
    out = _adaptive(sysm.G, sc, sc.t_final, tol, None)
    if out is None:
        raise FloatingPointError(
            f"the loop response of {sysm.params} needs more than objective.max_panels "
            "panels for all four indices; ask objective() for one index"
        )
    t, e, w, values, errors = out
    return LoopResponse(t, e, w, dict(zip(OBJECTIVES, values.tolist(), strict=True)),
                        dict(zip(OBJECTIVES, errors.tolist(), strict=True)),
                        float(sc.t_final), sysm)


def _check_scenario(scenario: Any) -> Scenario:
    sc = PAPER_SCENARIO if scenario is None else scenario
    if not isinstance(sc, Scenario):
        raise TypeError(
            f"scenario must be an analysis.Scenario (a reference pulse), got "
            f"{type(sc).__name__}: {sc!r}"
        )
    return sc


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
    loop: Any,
    params: Mapping[str, float] | None = None,
    objective: str = "ise",
    evaluate: str = "loop",
    variant: str = "exact",
    scenario: Scenario | None = None,
    method: str = "auto",
    *,
    horizon: str = "scenario",
    rtol: float | None = None,
) -> float | NDArray[np.float64]:
    """ISE, IAE, ITAE or ITSE of a loop on a scenario (a reference pulse).

    Parameters
    ----------
    loop : analysis.Loop or {"pid", "fopid"}
        Any loop (its controller's parameters, changed by `params`), or the paper's
        per-axis loop with that controller (``evaluate="simulation"``: the UAM).
    params : mapping, optional
        Parameter changes. For ``"pid"``/``"fopid"``: ``kp, ki, kd`` (and ``lam,
        mu``), missing names take the paper's values; for a Loop: names of
        ``loop.params`` (:meth:`analysis.Loop.with_params`).
    objective : {"ise", "iae", "itae", "itse"}, default "ise"
        The index (:func:`uam.compute_metrics`'s definitions).
    evaluate : {"loop", "simulation"}, default "loop"
        Decoupled per-axis loop, or the full nonlinear simulation.
    variant : str, default "exact"
        For ``"loop"`` one of :data:`LOOP_VARIANTS`; for ``"simulation"`` any
        of :data:`uam.paper.VARIANTS`.
    scenario : Scenario, optional
        Default the paper's (:data:`PAPER_SCENARIO`).
    method : {"auto", "time", "parseval"}, default "auto"
        Loop route (module docstring): ``"time"`` is the adaptive quadrature of the
        exact response; ``"parseval"`` (ISE, ``horizon="infinite"``, fractional loops)
        the frequency-domain energy; ``"auto"`` picks ``"time"`` for the scenario's
        horizon. Ignored for ``"simulation"``.
    horizon : {"scenario", "infinite"}, default "scenario"
        ``"scenario"``: the integral over ``[0, scenario.t_final]``, the horizon of
        the paper's ISE and of the simulation; ``"infinite"`` (ISE of the loop only):
        over ``[0, inf)``.
    rtol : float, optional
        Relative accuracy of the loop value (default ``objective.rtol``, ``1e-9``).

    Returns
    -------
    float or numpy.ndarray
        One float for the loop; per axis ``(3,)`` for a simulation.

    Raises
    ------
    ValueError
        For an unknown name or bad parameter (the message lists the valid ones), or a
        horizon beyond ``objective.max_panels``.
    UnstableLoopError
        ``"loop"``: the closed loop is not asymptotically stable.
    FloatingPointError
        ``"loop"``: the stated accuracy could not be reached (no value is returned).
    uam.SimulationDivergedError
        ``"simulation"``: the run diverged.

    Examples
    --------
    >>> from analysis import objective
    >>> round(objective("fopid", None), 4)                          # over the 60 s
    0.691
    >>> round(objective("pid", {"kp": 0.1, "ki": 0.5, "kd": 5}), 3)
    39.822
    >>> round(objective("pid", {"kp": 0.1, "ki": 0.5, "kd": 5}, horizon="infinite"), 3)
    60.03
    >>> from analysis import Loop
    >>> from fotf import FOPID
    >>> round(objective(Loop("1/(s^0.5 + 1)", FOPID.pid(1, 1, 0.1))), 4)
    4.2313
    >>> objective("fopid", None, objective="ise2")
    Traceback (most recent call last):
    ...
    ValueError: objective must be one of ['ise', 'iae', 'itae', 'itse'], got 'ise2'
    """
    objective = _choice(objective, "objective", OBJECTIVES)
    evaluate = _choice(evaluate, "evaluate", _EVALUATE)
    method = _choice(method, "method", _METHODS)
    horizon = _choice(horizon, "horizon", HORIZONS)
    sc = _check_scenario(scenario)
    generic = _is_loop(loop)
    if generic and (evaluate != "loop" or variant != "exact"):
        raise ValueError(
            "evaluate='simulation' and the variants are the paper's UAM: pass 'pid' or "
            f"'fopid' as loop, not an analysis.Loop (got evaluate={evaluate!r}, "
            f"variant={variant!r})"
        )
    kind = loop
    if evaluate == "simulation":
        if horizon != "scenario":
            raise ValueError("horizon='infinite' needs evaluate='loop' (a run ends)")
        p = check_params(kind, params)
        _choice(variant, "variant", tuple(paper.VARIANTS))
        res = _simulate(kind, p, variant, sc)
        return np.asarray(getattr(res.metrics(), objective), dtype=float)
    if variant not in LOOP_VARIANTS:
        raise ValueError(
            f"variant must be one of {list(LOOP_VARIANTS)} with evaluate='loop' (the others "
            f"exist only in discrete time: use evaluate='simulation'), got {variant!r}"
        )
    if horizon == "infinite" and objective != "ise":
        raise ValueError(
            f"horizon='infinite' is available for the ISE only, got objective={objective!r}"
        )
    if method == "parseval" and horizon != "infinite":
        raise ValueError(
            "method='parseval' is the ISE over [0, inf): it needs horizon='infinite'"
        )
    _check_rtol(rtol)
    if generic:
        sysm = loop_system(loop.with_params(**params) if params else loop)
        _require_stable_loop(sysm)
    else:
        sysm = axis_system(kind, params, variant)
        _require_stable(sysm)
    return _system_objective(sysm, objective, sc, rtol, horizon, method)


def _system_objective(sysm: Any, objective: str, sc: Scenario, rtol: float | None = None,
                      horizon: str = "scenario", method: str = "auto") -> float:
    """:func:`objective` of a loop already built (:func:`axis_system` or
    :func:`loop_system`) and found stable, its arguments checked: the tuner's route,
    which builds and checks each candidate's loop once for the objective and the
    constraints."""
    tol = _check_rtol(rtol, isinstance(sysm.G, DelayedStep))
    if horizon == "infinite" and isinstance(sysm.G, DelayedStep):
        raise ValueError(
            "horizon='infinite' is not available for a loop with a delay (Parseval's "
            "integral of its oscillating |S(j w)|^2 does not meet its tolerance); use "
            "horizon='scenario' with a longer scenario.t_final"
        )
    rational = _rational_ss(sysm.G) is not None
    if horizon == "infinite" and (method == "parseval" or not rational):
        if rational:
            raise ValueError("method='parseval' is for fractional loops; use method='auto'")
        return _parseval_tail(sysm.G, sc, tol)
    which = OBJECTIVES.index(objective)
    value = _response(sysm.G, sc, tol, which)[3][objective]
    if horizon == "infinite":
        value += _lyapunov_tail(sysm.G, sc, sc.t_final)
    return float(value)
