r"""Time responses of fractional transfer functions.

:func:`step_response`, :func:`impulse_response` and :func:`forced_response` return
:class:`control.TimeResponseData`, like their python-control namesakes. Methods:

``"flmm"``
    Lubich's fractional BDF convolution quadrature of order 2 or 3 applied to the
    integral form of the pseudo-polynomial equation ``A(D) y = B(D) u``. The
    non-smooth start is treated exactly (see :func:`step_response`, Notes), and the
    lower-triangular Toeplitz system is solved in ``O(N log N)`` by one power-series
    reciprocal (Newton iteration with FFT products) and one FFT convolution.
``"gl"``
    First-order Grünwald–Letnikov: the same solver with ``delta(z) = 1 - z`` and no
    start correction (the classical method, first order), at rest up to ``t_0``
    as in FOMCON's ``lsim`` (``y(0) = 0``; the input sample at ``t_0`` is not used).
``"laplace"``
    Numerical inverse Laplace transform of ``G(s)/s`` or ``G(s)`` by
    :func:`fotf.laplace.inverse_laplace_response` (step and impulse only, any
    time points).
``"lti"``
    Proper rational ``G`` (integer orders): exact simulation of a cascade of
    first/second-order sections realised from its poles, zeros and gain, by the
    matrix exponential, on any increasing times. The forced response takes the
    input linear between samples (first-order hold), as
    :func:`control.forced_response`; the impulse response of a biproper ``G``
    leaves out ``D delta(t)`` with a ``UserWarning``, as
    :func:`control.impulse_response`.
``"approx"``
    The rational approximation of :func:`fotf.approximate_zpk` (default
    ``"oustaloup"``), simulated like ``"lti"`` from its poles, zeros and gain -
    never from the polynomial coefficients, which python-control cannot simulate
    at high degree (see :class:`fotf.PolynomialFormWarning`).
``"auto"``
    ``"lti"`` for a proper rational ``G`` (step, impulse and forced responses).
    Otherwise, step and impulse responses: ``"laplace"`` whenever it applies
    (relative order ``>= 0`` for a step, ``> 0`` for an impulse, denominator
    orders commensurate with a pseudo-polynomial degree within
    ``"stability.max_degree"``): it is exact to about ``1e-14`` on any time
    points, coarse grids included, like python-control's responses of rational
    systems. Otherwise (and for forced responses) ``"flmm"`` (order 3) on grids
    refined internally (``h / 2, h / 4, ...``, the input linear between the
    user's samples) until two successive refinements agree to ``"timeresp.rtol"``
    (1e-6) of ``max |y|`` at the user's points; past ``"timeresp.max_points"``
    internal points it refuses (``ValueError`` naming both knobs).

Grid methods (``"flmm"``, ``"gl"``) need ``timepts`` uniform, and for step and
impulse responses starting at 0 (a forced response starts at rest at
``timepts[0]``, as in :func:`control.forced_response`). A
delay ``tau`` that is a multiple of the step ``h`` is an exact shift. Otherwise the
forced response shifts the *input* by linear interpolation (so its accuracy is that
of the interpolation, ``O(h^2)`` for smooth inputs and first order near jumps), and
step/impulse responses on a grid raise ``ValueError`` (use ``"laplace"``, which
shifts exactly).
"""

from __future__ import annotations

import math
import sys
import warnings
from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import fft as sfft
from scipy.special import gamma as gamma_fn

from .approx_system import _fotf_zpk, _prepare
from .config import get_default, register_default
from .convert import as_fotf
from .core import FOTF, _undelayed
from .laplace import _check_timepts as _check_times
from .laplace import inverse_laplace_response
from .stability import _commensurate
from .timegrid import default_timepts
from .timeresp_lti import _is_rational, _rational_zpk, check_finite, lti_forced, lti_step_impulse
from .weights import lubich_weights

__all__ = ["step_response", "impulse_response", "forced_response"]

_METHODS = ("auto", "lti", "flmm", "gl", "laplace", "approx")

#: relative accuracy (of max |y|) the default ("auto") grid solution of a fractional
#: system reaches on the user's time points, by internal refinement of the grid
register_default("timeresp.rtol", 1e-6)
#: exponents closer than this are merged in the series at s = infinity
_EXP_TOL = 1e-9
#: at most this many exponents in the start expansion
_MAX_TERMS = 5000


# ---------------------------------------------------------------- validation
def _check_timepts(timepts: Any) -> NDArray[np.float64]:
    t = _check_times(timepts)  # real, finite, >= 0, strictly increasing
    if t.size < 2:
        raise ValueError(f"timepts must hold at least 2 times, got {t.size}")
    return t


def _uniform_step(t: NDArray[np.float64]) -> float | None:
    """Step ``h`` if `t` is ``k h``, ``k = 0..n-1`` (to 1e-6 h), else ``None``."""
    if t[0] != 0:
        return None
    n = t.size
    h = t[-1] / (n - 1)
    return h if np.max(np.abs(t - h * np.arange(n))) <= 1e-6 * h else None


def _grid_step(t: NDArray[np.float64], method: str) -> float:
    """Step of a uniform grid starting at 0 (grid methods), else ValueError."""
    if t[0] != 0:
        raise ValueError(
            f"method {method!r} needs timepts starting at 0, got timepts[0] = {t[0]}"
        )
    h = _uniform_step(t)
    if h is None:
        raise ValueError(
            f"method {method!r} needs uniform timepts (a grid k h); use "
            "method='laplace' or resample the input"
        )
    return h


def _check_method(method: Any, kind: str, G: FOTF, t: NDArray[np.float64]) -> str:
    if method not in _METHODS:
        raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
    if method == "auto":
        if _is_rational(G) and G.relative_order() >= 0:
            return "lti"
        if kind == "forced":
            return "flmm"
        if _laplace_applies(G, kind):
            return "laplace"
        h = _uniform_step(t)
        on_grid = h is not None and (not G.delay or _delay_steps(G, h) is not None)
        return "flmm" if on_grid else "laplace"
    if method == "lti" and not (_is_rational(G) and G.relative_order() >= 0):
        raise ValueError(
            "method 'lti' needs a proper rational G (nonnegative integer orders, relative "
            f"order >= 0), got orders {list(G.num_orders)} / {list(G.den_orders)}"
        )
    if method == "laplace" and kind == "forced":
        raise ValueError("method 'laplace' supports step and impulse responses, not forced")
    return method


def _laplace_applies(G: FOTF, kind: str) -> bool:
    """Whether :func:`fotf.laplace.inverse_laplace_response` can invert `G` (auto)."""
    if G.is_zero():
        return True
    rel = G.relative_order()
    if (kind == "step" and rel < 0) or (kind == "impulse" and rel <= 0):
        return False
    orders = np.asarray(G.den_orders, dtype=float)
    if not np.any(orders):
        return True
    # the poles come from a polynomial in s^q: its degree must stay within the limit
    q = _commensurate(orders, None, sys.maxsize).q
    return bool(np.max(orders) / q <= float(get_default("stability.max_degree")) + 0.5)


def _check_order(order: Any, method: str) -> int:
    if method == "gl":
        if order not in (None, 1):
            raise ValueError(f"order must be None or 1 for method 'gl', got {order!r}")
        return 1
    if order is None:
        return 3
    if order not in (2, 3) or isinstance(order, bool):
        raise ValueError(f"order must be 2 or 3 for method 'flmm', got {order!r}")
    return int(order)


# ---------------------------------------------------------- series machinery
def _conv(a: NDArray, b: NDArray, n: int) -> NDArray:
    """First `n` coefficients of the product of two series."""
    a, b = a[:n], b[:n]
    if a.size * b.size <= 40000:
        return np.convolve(a, b)[:n]
    size = sfft.next_fast_len(a.size + b.size - 1, real=True)
    return sfft.irfft(sfft.rfft(a, size) * sfft.rfft(b, size), size)[:n]


def _series_reciprocal(c: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """First `n` coefficients of ``1 / c(z)`` by Newton iteration.

    ``g <- g - g (c g - 1)``, doubling the number of correct coefficients per step,
    every product by FFT: ``O(n log n)`` (H. T. Kung, "On computing reciprocals of
    power series", Numer. Math. 22, 341-348, 1974).
    """
    if c[0] == 0:
        raise ValueError("the discretised system is singular (leading coefficient 0)")
    g = np.array([1.0 / c[0]])
    m = 1
    while m < n:
        m2 = min(2 * m, n)
        e = _conv(c[:m2], g, m2)[m:m2]  # c g - 1 vanishes below z^m
        g = np.concatenate([g, -_conv(g, e, m2 - m)])
        m = m2
    return g


class _Series:
    """Finite generalised series ``sum_e coef_e s^-e`` keyed by rounded exponent."""

    def __init__(self) -> None:
        self.terms: dict[int, list[float]] = {}

    @staticmethod
    def key(e: float) -> int:
        return int(round(e / _EXP_TOL))

    def add(self, e: float, c: float) -> None:
        k = self.key(e)
        if k in self.terms:
            self.terms[k][1] += c
        else:
            self.terms[k] = [e, c]

    def items(self) -> list[tuple[float, float]]:
        return sorted((e, c) for e, c in self.terms.values())


def _start_expansion(
    c_orders: list[tuple[float, float]],
    rhs: _Series,
    e_max: float,
) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """Expansion at ``s = inf`` of ``Y = rhs / (1 + sum c_k s^-nu_k)``.

    Returns ``(kept, residual)``: the terms of ``Y`` with exponent ``< e_max`` and
    the residual ``rhs - (1 + C) Y_kept`` (exponents ``>= e_max`` only).
    """
    rhs_items = rhs.items()
    if not rhs_items:
        return [], []
    e_min = rhs_items[0][0]
    # exponents of 1 / (1 + C): nonnegative integer combinations of the nu_k
    bound = e_max - e_min
    exps = {0: 0.0}
    frontier = [0.0]
    while frontier:
        nxt = []
        for e in frontier:
            for nu, _ in c_orders:
                f = e + nu
                k = _Series.key(f)
                if f < bound - _EXP_TOL and k not in exps:
                    exps[k] = f
                    nxt.append(f)
        frontier = nxt
        if len(exps) > _MAX_TERMS:
            raise ValueError(
                f"the start expansion needs more than {_MAX_TERMS} terms (orders too "
                "small or too many); use method 'gl' or 'laplace'"
            )
    recip: dict[int, float] = {}
    for e in sorted(exps.values()):
        k = _Series.key(e)
        if k == 0:
            recip[k] = 1.0
            continue
        recip[k] = -sum(cc * recip.get(_Series.key(e - nu), 0.0) for nu, cc in c_orders)
    Y = _Series()
    for e1, c1 in rhs_items:
        for k, e2 in exps.items():
            if e1 + e2 < e_max - _EXP_TOL:
                Y.add(e1 + e2, c1 * recip[k])
    kept = [(e, c) for e, c in Y.items() if c != 0.0]
    res = _Series()
    for e, c in rhs_items:
        res.add(e, c)
    scale = max([abs(c) for _, c in rhs_items] + [1.0])
    for e, c in kept:
        res.add(e, -c)
        for nu, cc in c_orders:
            res.add(e + nu, -cc * c)
    residual = []
    for e, c in res.items():
        if e < e_max - _EXP_TOL:
            if abs(c) > 1e-8 * scale * max(1.0, max(abs(x) for _, x in kept + [(0, 1)])):
                raise RuntimeError(f"start expansion did not cancel at exponent {e} ({c})")
            continue
        residual.append((e, c))
    return kept, residual


def _power_sum(terms: list[tuple[float, float]], t: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sum_e c_e t^(e-1) / Gamma(e)`` (inverse Laplace of ``sum c_e s^-e``).

    At ``t = 0`` the value is the limit: ``+-inf`` if the smallest exponent is
    below 1 (sign of its coefficient), else the coefficient of ``e = 1``.
    """
    out = np.zeros_like(t)
    pos = t > 0
    for e, c in terms:
        out[pos] += (c / gamma_fn(e)) * np.power(t[pos], e - 1.0)
    if terms and not np.all(pos):
        e0, c0 = min(terms)
        if e0 < 1.0 - _EXP_TOL:
            out[~pos] = math.copysign(math.inf, c0)
        else:
            out[~pos] = sum(c for e, c in terms if abs(e - 1.0) <= _EXP_TOL)
    return out


# ---------------------------------------------------------------- grid solver
def _integral_form(G: FOTF) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """``y + sum c_k I^nu_k y = sum b_k I^nu'_k u`` from ``A(s) Y = B(s) U``."""
    a_top, o_top = float(G.den[0]), float(G.den_orders[0])
    c_orders = [(o_top - o, a / a_top) for a, o in zip(G.den[1:], G.den_orders[1:], strict=True)]
    b_orders = [(o_top - o, b / a_top) for b, o in zip(G.num, G.num_orders, strict=True)]
    return c_orders, b_orders


def _weights(nu: float, n: int, h: float, order: int) -> NDArray[np.float64]:
    """Weights of ``I^nu`` (``nu > 0``) or ``D^-nu`` on the grid, with ``h^nu``."""
    if nu == 0.0:
        w = np.zeros(n)
        w[0] = 1.0
        return w
    return lubich_weights(-nu, n, order) * h**nu


def _grid_solve(
    G: FOTF, h: float, n: int, kind: str, order: int, u: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """Convolution-quadrature solution on ``t_k = k h``, ``k < n``.

    ``order == 1``: plain Grünwald–Letnikov. ``order`` 2/3: Lubich BDF with the
    start expansion subtracted exactly (see :func:`step_response`).
    """
    if G.is_zero():
        return np.zeros(n)
    c_orders, b_orders = _integral_form(G)
    t = h * np.arange(n)
    symbol = np.zeros(n)
    symbol[0] = 1.0
    for nu, c in c_orders:
        symbol += c * _weights(nu, n, h, order)
    g = _series_reciprocal(symbol, n)
    # an unstable system has an exponentially growing g; FFT products would then
    # swamp the small early values. Weighting every sequence by exp(-sigma t_k)
    # commutes with the convolutions and keeps them bounded.
    weight = _exponential_weight(g, t)
    if weight is not None:
        g = _series_reciprocal(symbol * weight, n)

    # input: exact series part (Laplace sum mu_q s^-q) plus sampled remainder
    u_series: list[tuple[float, float]] = []
    u_rem = None
    if kind == "step":
        u_series = [(1.0, 1.0)]
    elif kind == "impulse":
        u_series = [(0.0, 1.0)]
    else:
        assert u is not None
        if order == 1:
            u_rem = _gl_input(u)
        else:
            # Taylor part of degree order - 2 from one-sided differences
            u_series = [(1.0, float(u[0]))]
            poly = np.full(n, float(u[0]))
            if order == 3:
                # one-sided difference of order 2 (fewer samples: lower order, exact
                # for the tiny grids where it applies)
                if n >= 3:
                    d1 = (-3.0 * u[0] + 4.0 * u[1] - u[2]) / (2.0 * h)
                else:
                    d1 = (u[1] - u[0]) / h if n == 2 else 0.0
                u_series.append((2.0, float(d1)))
                poly = poly + d1 * t
            u_rem = u - poly

    rhs_series = _Series()
    for nu_b, b in b_orders:
        for q, mu in u_series:
            if mu != 0.0:
                rhs_series.add(nu_b + q, b * mu)
    for e, c in rhs_series.items():
        if e <= 0 and c != 0.0:
            what = "impulse" if kind == "impulse" else "response"
            raise ValueError(
                f"the {what} of G contains a Dirac impulse or its derivatives at t = 0 "
                f"(term s^{-e:g} of G U is not strictly proper); grid methods cannot "
                "represent it"
            )

    if order == 1:
        # plain convolution quadrature of the exact input: for step/impulse the
        # discrete input is the sampled step (at rest at t_0) / a discrete unit
        # impulse 1/h at t=0
        if kind == "step":
            u_rem = _gl_input(np.ones(n))
        elif kind == "impulse":
            u_rem = np.zeros(n)
            u_rem[0] = 1.0 / h
    rhs_sampled = np.zeros(n)
    if u_rem is not None:
        for nu_b, b in b_orders:
            rhs_sampled += b * _conv(_weights(nu_b, n, h, order), u_rem, n)

    def solve(rhs: NDArray[np.float64]) -> NDArray[np.float64]:
        if weight is None:
            return _conv(g, rhs, n)
        with np.errstate(over="ignore"):
            return _conv(g, rhs * weight, n) / weight

    if order == 1:
        y = solve(rhs_sampled)
        if kind != "impulse":
            y[0] = 0.0  # exactly: at rest up to t_0 (FFT products leave round-off)
    else:
        # subtract the start expansion up to t^(p-1); if its terms grow so large on
        # [0, T] that the subtraction would cancel digits, keep fewer terms (warned)
        cut, truncated = float(order) + 1.0, False
        kept, residual = _start_expansion(c_orders, rhs_series, cut)
        with np.errstate(over="ignore", invalid="ignore"):
            y_start = _power_sum(kept, t)
            y = y_start + solve(rhs_sampled + _power_sum(residual, t))
        size = np.max(np.abs(y_start[1:])) if n > 1 else 0.0
        scale = np.max(np.abs(y[1:])) if n > 1 else 0.0
        if kept and not (np.isfinite(size) and size <= 1e6 * max(scale, 1e-300)):
            # the scale of y from the uncorrected quadrature, then the longest
            # prefix of the expansion whose partial sums stay below 1e6 x scale
            _, plain_res = _start_expansion(c_orders, rhs_series, -math.inf)
            scale = np.max(np.abs(solve(rhs_sampled + _power_sum(plain_res, t))[1:]))
            tc = t[1 :: max(1, n // 256)]
            with np.errstate(over="ignore", invalid="ignore"):
                terms = np.array([c / gamma_fn(e) * tc ** (e - 1.0) for e, c in kept])
                partial = np.max(np.abs(np.cumsum(terms, axis=0)), axis=1)
            ok = np.isfinite(partial) & (partial <= 1e6 * max(scale, 1e-300))
            k = int(np.argmin(ok)) if not np.all(ok) else len(kept)
            cut, truncated = kept[k][0], True
            kept, residual = _start_expansion(c_orders, rhs_series, cut)
            y = _power_sum(kept, t) + solve(rhs_sampled + _power_sum(residual, t))
        if truncated:
            warnings.warn(
                f"the start expansion of the response grows too fast on [0, {t[-1]:g}]; "
                f"only terms t^(e-1) with e < {cut:g} are subtracted, so the order is "
                f"reduced near t = 0 (a shorter time span restores it)",
                UserWarning,
                stacklevel=4,
            )
    if not np.all(np.isfinite(y[1:])):
        raise RuntimeError(
            "the response overflows double precision on this time span (unstable system)"
        )
    return y


def _gl_input(u: NDArray[np.float64]) -> NDArray[np.float64]:
    """The input as the Grünwald–Letnikov scheme sees it: at rest up to ``t_0``.

    The GL sums are backward rectangle rules: the equation at ``t_k`` integrates the
    input over ``[t_{j-1}, t_j]``, ``j <= k``, by its right-end sample. With the
    system at rest before the start the sample that stands for ``[t_{-1}, t_0]`` is
    0, so ``u_0`` is replaced by 0 and ``y_0 = 0``, as in Xue's FOTF toolbox and
    FOMCON (``lsim``: ``y(1) = 0``, the recursion from the second sample on; D. Xue,
    "Fractional-order control systems", de Gruyter 2017, Sec. 4.2). Keeping ``u_0``
    would start the response one step early (``y_k = (k + 1) h`` for ``1/s``).
    """
    out = np.array(u, dtype=float, copy=True)
    out[0] = 0.0
    return out


def _exponential_weight(g: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray | None:
    """``exp(-sigma t)`` if `g` grows exponentially (by more than 1e3 over the span)."""
    n = g.size
    if n < 16:
        return None
    head = np.max(np.abs(g[: n // 2]))
    tail = np.max(np.abs(g[n // 2 :]))
    if not tail > 1e3 * head:
        return None
    sigma = np.log(tail / head) / (t[-1] - t[n // 2 - 1])
    return np.exp(-sigma * t)


# ---------------------------------------------------------------- dispatchers
def _laplace(G: FOTF, t: NDArray[np.float64], kind: str) -> NDArray[np.float64]:
    y = np.zeros_like(t)
    mask = t >= G.delay
    if np.any(mask):
        y[mask] = np.asarray(
            inverse_laplace_response(_undelayed(G), t[mask] - G.delay, kind=kind), dtype=float
        )
    return y


def _approx_zpk(G: FOTF, options: dict[str, Any] | None):
    """Poles, zeros and gain of the rational approximation of the undelayed `G`."""
    opts = dict(options or {})
    method = opts.pop("method", "oustaloup")
    band, order = opts.pop("band", None), opts.pop("order", None)
    pade_order = opts.pop("pade_order", None)
    args = _prepare(_undelayed(G), method, band, order, pade_order, opts)
    return _fotf_zpk(*args)


def _approx(
    G: FOTF, t: NDArray[np.float64], kind: str, u: NDArray | None, options: dict | None
) -> NDArray[np.float64]:
    """Simulate the approximation as a cascade of sections (never its polynomials)."""
    z = _approx_zpk(G, options)
    if z.zeros.size > z.poles.size:
        raise ValueError(
            f"method 'approx' needs a proper rational approximation, got {z.zeros.size} "
            f"zeros and {z.poles.size} poles (G has relative order {G.relative_order():g}); "
            "use method='flmm'"
        )
    return _shifted_lti(G, z, t, kind, u, "the approximation of G")


def _shifted_lti(
    G: FOTF, z, t: NDArray[np.float64], kind: str, u: NDArray | None, what: str
) -> NDArray[np.float64]:
    """Exact simulation of the rational `z`, shifted by the delay of `G`."""
    if kind == "forced":
        assert u is not None
        return check_finite(lti_forced(z, t - t[0], u, what), what)
    y = np.zeros_like(t)
    mask = t >= G.delay
    if np.any(mask):
        # a Dirac part D delta(t) is dropped with a warning (as python-control) when G
        # has one; that of an approximation of a strictly proper G is an artefact
        y[mask] = lti_step_impulse(z, t[mask] - G.delay, kind, what, G.relative_order() <= 0)
    return check_finite(y, what)


def _delay_steps(G: FOTF, h: float) -> int | None:
    m = G.delay / h
    k = round(m)
    return int(k) if abs(m - k) <= 1e-6 * max(1.0, m) else None


def _grid_response(
    sys: FOTF, t: NDArray[np.float64], kind: str, u: NDArray | None, method: str, p: int
) -> NDArray[np.float64]:
    """Grid method (``"flmm"`` order `p`, ``"gl"``) on the user's grid `t`."""
    # a forced response starts at rest at timepts[0], as in control.forced_response
    # (time invariance: solve on t - t[0]); step and impulse start at t = 0
    h = _grid_step(t - t[0] if kind == "forced" else t, method)
    m = _delay_steps(sys, h) if sys.delay else 0
    if m is None:
        if kind != "forced":
            raise ValueError(
                f"delay {sys.delay} is not a multiple of the step {h:.6g}; grid "
                "methods shift step/impulse responses only by whole steps (use "
                "method='laplace')"
            )
        # the delayed input, linearly interpolated between the samples
        u, m = np.interp(t - sys.delay, t, u, left=0.0), 0
    y = np.zeros(t.size)
    if m < t.size:  # exact shift of the undelayed response by m steps
        y[m:] = _grid_solve(
            _undelayed(sys), h, t.size - m, kind, p, None if u is None else u[: t.size - m]
        )
    return y


def _refined_grid(
    sys: FOTF, t: NDArray[np.float64], kind: str, u: NDArray | None
) -> NDArray[np.float64]:
    """``"flmm"`` (order 3) on ever finer grids until the user's points are accurate.

    The grid step ``h`` of `t` is divided by ``m = 1, 2, 4, ...``; the input is
    linear between the user's samples (as in :func:`control.forced_response`). The
    change between two successive refinements estimates the error of the coarser
    one; the finer solution is returned once that change is at most
    ``"timeresp.rtol"`` times ``max |y|``. Past ``"timeresp.max_points"`` internal
    points the response is refused rather than returned less accurate.
    """
    rtol = float(get_default("timeresp.rtol"))
    limit = int(get_default("timeresp.max_points"))
    t0 = t - t[0] if kind == "forced" else t
    _grid_step(t0, "flmm")  # uniform from 0: the same refusal as method 'flmm'
    n = t.size

    def solve(m: int) -> NDArray[np.float64]:
        tf = np.linspace(t[0], t[-1], (n - 1) * m + 1)
        uf = None if u is None else np.interp(tf, t, u)
        return _grid_response(sys, tf, kind, uf, "flmm", 3)[::m]

    m, prev = 1, solve(1)
    while True:
        if (n - 1) * 2 * m + 1 > limit:
            raise ValueError(
                f"the default {kind} response of this fractional G did not reach "
                f"timeresp.rtol={rtol:g} within timeresp.max_points={limit} internal points "
                "(fotf.config); raise either, or pass method='flmm' for the plain grid "
                "solution on timepts"
            )
        cur = solve(2 * m)
        both = np.isfinite(prev) & np.isfinite(cur)
        scale = np.max(np.abs(cur[both]), initial=0.0)
        err = np.max(np.abs(cur[both] - prev[both]), initial=0.0)
        if err <= rtol * scale or scale == 0.0:
            return cur
        m, prev = 2 * m, cur


def _timepts(
    G: Any, kind: str, timepts: Any, timepts_num: Any, T: Any, T_num: Any
) -> NDArray[np.float64]:
    """The time points of a step/impulse response: given, or the default grid.

    ``T`` and ``T_num`` are python-control's legacy names of `timepts` and
    `timepts_num`. A scalar is the final time of the default grid.
    """
    if T is not None:
        if timepts is not None:
            raise TypeError("timepts and its legacy name T both given")
        timepts = T
    if T_num is not None:
        if timepts_num is not None:
            raise TypeError("timepts_num and its legacy name T_num both given")
        timepts_num = T_num
    if timepts is not None and np.ndim(timepts) > 0:
        if timepts_num is not None:
            raise ValueError(
                "timepts_num (T_num) applies to the default grid only (timepts None or "
                f"a final time), got {np.size(timepts)} timepts as well"
            )
        return timepts
    tfinal = None
    if timepts is not None:
        try:
            tfinal = float(timepts)
        except (TypeError, ValueError):
            raise TypeError(
                f"timepts must be an array of times or a final time > 0, got {timepts!r}"
            ) from None
        if not (math.isfinite(tfinal) and tfinal > 0):
            raise ValueError(f"timepts as a final time must be finite and > 0, got {timepts!r}")

    def exact_step(sys: FOTF, t: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.asarray(_response(sys, t, "step", None, "auto", None, None).outputs)

    return default_timepts(as_fotf(G, "G"), kind, tfinal, timepts_num, exact_step)


def _without_feedthrough(G: FOTF) -> FOTF:
    """`G` minus its direct feedthrough ``D = G(inf)`` (warned), if it is biproper.

    python-control's convention for impulse responses: ``D delta(t)`` is left out
    with a warning. ``G - D = (B - D A) / A``; the leading terms of ``B`` and
    ``D A`` cancel exactly (they are dropped, not subtracted).
    """
    if G.is_zero() or G.relative_order() != 0:
        return G
    d = float(G.num[0] / G.den[0])
    warnings.warn(
        f"G has direct feedthrough (D = {d:.6g}): its impulse response contains "
        "D delta(t), which is left out (as in control.impulse_response)",
        UserWarning,
        stacklevel=4,
    )
    terms: dict[float, float] = {}
    for c, o in zip(G.num[1:], G.num_orders[1:], strict=True):
        terms[float(o)] = terms.get(float(o), 0.0) + float(c)
    for c, o in zip(G.den[1:], G.den_orders[1:], strict=True):
        terms[float(o)] = terms.get(float(o), 0.0) - d * float(c)
    kept = sorted(((o, c) for o, c in terms.items() if c != 0.0), reverse=True)
    if not kept:
        return FOTF([0.0], [0.0], [1.0], [0.0], delay=G.delay)
    return FOTF([c for _, c in kept], [o for o, _ in kept], G.den, G.den_orders,
                delay=G.delay)


def _response(
    G: Any,
    timepts: ArrayLike,
    kind: str,
    U: ArrayLike | None,
    method: str,
    order: int | None,
    approx_options: dict[str, Any] | None,
) -> control.TimeResponseData:
    from .feedback_system import FeedbackSystem

    if isinstance(G, FeedbackSystem):  # a loop with a delay: its exact inversion
        if method not in ("auto", "laplace") or order is not None or approx_options:
            raise ValueError(
                "a FeedbackSystem (a loop with a delay) has one method, its Laplace "
                f"inversion: method must be 'auto' or 'laplace', got {method!r} (and no "
                "order or approx_options)"
            )
        if kind == "forced":
            return G.forced_response(timepts, U)
        return G.step_response(timepts) if kind == "step" else G.impulse_response(timepts)
    sys = as_fotf(G, "G")
    t = _check_timepts(timepts)
    auto_grid = False
    if kind == "impulse" and method == "auto" and not _is_rational(sys):
        sys = _without_feedthrough(sys)
    if method == "auto" and order is None:
        method = _check_method(method, kind, sys, t)
        auto_grid = method == "flmm"
    else:
        method = _check_method(method, kind, sys, t)
    if order is not None and method not in ("flmm", "gl"):
        raise ValueError(f"order applies to the grid methods only, not to {method!r}")
    if approx_options is not None and method != "approx":
        raise ValueError(f"approx_options applies to method 'approx' only, not {method!r}")
    u = None
    if kind == "forced":
        if U is None:
            raise ValueError("U must be given for a forced response")
        u = np.asarray(U, dtype=float)
        if u.ndim == 0:
            u = np.full(t.shape, float(u))
        if u.shape != t.shape:
            raise ValueError(f"U must have the shape of timepts {t.shape}, got {u.shape}")
        if not np.all(np.isfinite(u)):
            raise ValueError("U must be finite, got NaN or inf")
    if kind == "forced" and sys.delay and method in ("lti", "approx"):
        u = np.interp(t - sys.delay, t, u, left=0.0)
    if method == "laplace":
        y = _laplace(sys, t, kind)
    elif method == "approx":
        y = _approx(sys, t, kind, u, approx_options)
    elif method == "lti":
        y = _shifted_lti(sys, _rational_zpk(_undelayed(sys)), t, kind, u, "G")
    elif auto_grid:
        y = _refined_grid(sys, t, kind, u)
    else:
        y = _grid_response(sys, t, kind, u, method, _check_order(order, method))
    if np.any(np.isnan(y)):
        raise RuntimeError(f"the {method!r} {kind} response produced NaN")
    inputs = None
    if kind == "forced":
        inputs = np.asarray(U, dtype=float) * np.ones_like(t)  # as given (undelayed)
    elif kind == "step":
        inputs = np.ones_like(t)  # the unit step at t = 0 (the delay is part of G)
    return control.TimeResponseData(
        t,
        y,
        inputs=inputs,
        issiso=True,
        title=f"{kind.capitalize()} response ({method})",
        plot_inputs=kind == "forced",
    )


# ---------------------------------------------------------------- public API
def step_response(
    G: Any,
    timepts: ArrayLike | float | None = None,
    method: str = "auto",
    order: int | None = None,
    approx_options: dict[str, Any] | None = None,
    *,
    timepts_num: int | None = None,
    T: ArrayLike | float | None = None,  # noqa: N803 (python-control's legacy name)
    T_num: int | None = None,  # noqa: N803
) -> control.TimeResponseData:
    r"""Step response of a fractional transfer function.

    Parameters
    ----------
    G : FOTF
        The system (a FOPID or anything with ``to_fotf()`` is converted; a SISO
        continuous :class:`control.TransferFunction` too).
    timepts : array_like or float, optional
        Times ``>= 0``, increasing; uniform and starting at 0 for ``"flmm"`` and
        ``"gl"``; at most ``"timeresp.max_points"`` (2e6, :mod:`fotf.config`) points.
        Default (``None``) or a final time (a float): python-control's default grid
        for a rational `G`, else ``"timeresp.default_num"`` points up to where the
        exact step response has settled (see :mod:`fotf.timegrid`).
    method : {"auto", "lti", "flmm", "gl", "laplace", "approx"}, optional
        See the module docstring; ``"auto"`` is ``"lti"`` for a proper rational
        `G`, else ``"laplace"`` where the inversion applies, else ``"flmm"``
        refined to ``"timeresp.rtol"`` (uniform grid from 0).
    order : {2, 3}, optional
        Order of the ``"flmm"`` method (default 3).
    approx_options : dict, optional
        Keyword arguments for :func:`fotf.approximate` (``"approx"`` only; the
        default approximation method is ``"oustaloup"``).
    timepts_num : int, optional
        Number of points of the default grid.
    T, T_num : optional
        python-control's legacy names of `timepts` and `timepts_num`.

    Returns
    -------
    control.TimeResponseData
        ``time``, ``outputs`` (1-D), ``inputs`` (the step).

    Warns
    -----
    UserWarning
        ``"flmm"``: when the start expansion grows so fast on ``[0, T]`` that
        subtracting all of it would cancel digits; fewer terms are used and the
        order near ``t = 0`` drops (same for the other responses).

    Notes
    -----
    With ``alpha`` the highest denominator order, the integral form
    ``y + sum_k c_k I^{nu_k} y = sum_k b_k I^{nu'_k} u`` (``nu_k = alpha - alpha_k``,
    ``nu'_k = alpha - beta_k``) is discretised by Lubich's convolution quadrature
    (C. Lubich, "Discretized fractional calculus", SIAM J. Math. Anal. 17, 1986).
    Its order ``p`` needs a correction of the non-smooth start: Lubich's starting
    weights, solved from a Vandermonde-type system (R. Garrappa, "Trapezoidal
    methods for fractional differential equations: theoretical and computational
    aspects", Math. Comput. Simul. 110, 2015), are ill-conditioned and their
    right-hand sides cancel catastrophically for long grids. Instead the exact
    start expansion ``y_s(t) = sum_e Y_e t^{e-1}/Gamma(e)`` (all exponents
    ``e - 1 < p``) is computed from the expansion of ``G(s) U(s)`` at
    ``s = infinity``; ``v = y - y_s`` solves the same equation with the exact
    residual as right-hand side and is smooth enough at ``t = 0`` for plain
    quadrature of order ``p``. The Toeplitz system is solved by a series reciprocal
    (Newton iteration), ``O(N log N)``. For an unstable system every sequence is
    weighted by ``exp(-sigma t)`` (``sigma`` the observed growth rate) so that FFT
    round-off stays relative to the local size of the solution. For
    ``method="gl"`` the same solver runs with the Grünwald–Letnikov weights and no
    correction (first order), in the standard form of Xue's FOTF toolbox and
    FOMCON's ``lsim``: the system is at rest up to and including ``t_0``
    (``y(0) = 0``) and the equation at ``t_k``, ``k >= 1``, uses the input samples
    ``u(t_1) .. u(t_k)`` (so ``1/s`` gives ``y(t_k) = t_k`` exactly).

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.special import erfcx
    >>> from fotf import FOTF, step_response
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])       # 1 / (s^0.5 + 1)
    >>> t = np.linspace(0, 10, 10001)
    >>> r = step_response(G, t, method="flmm")
    >>> bool(np.max(np.abs(r.outputs - (1 - erfcx(np.sqrt(t))))) < 1e-8)
    True
    """
    timepts = _timepts(G, "step", timepts, timepts_num, T, T_num)
    return _response(G, timepts, "step", None, method, order, approx_options)


def impulse_response(
    G: Any,
    timepts: ArrayLike | float | None = None,
    method: str = "auto",
    order: int | None = None,
    approx_options: dict[str, Any] | None = None,
    *,
    timepts_num: int | None = None,
    T: ArrayLike | float | None = None,  # noqa: N803 (python-control's legacy name)
    T_num: int | None = None,  # noqa: N803
) -> control.TimeResponseData:
    r"""Impulse response of a strictly proper fractional transfer function.

    Parameters
    ----------
    G : FOTF
        The system; a relative order ``<= 0`` (a Dirac component) raises
        ``ValueError`` for the grid methods.
    timepts : array_like or float, optional
        Times ``>= 0``, increasing; uniform and starting at 0 for grid methods; at
        most ``"timeresp.max_points"`` points. Default or a final time: as for
        :func:`step_response`.
    method : {"auto", "lti", "flmm", "gl", "laplace", "approx"}, optional
        ``"auto"`` is ``"lti"`` for a proper rational `G`, else ``"laplace"``
        where the inversion applies, else ``"flmm"`` refined to
        ``"timeresp.rtol"``.
    order : {2, 3}, optional
        Order of the ``"flmm"`` method (default 3).
    approx_options : dict, optional
        Keyword arguments for :func:`fotf.approximate` (``"approx"`` only).
    timepts_num : int, optional
        Number of points of the default grid.
    T, T_num : optional
        python-control's legacy names of `timepts` and `timepts_num`.

    Returns
    -------
    control.TimeResponseData
        ``time`` and ``outputs``. For a relative order below 1 the exact impulse
        response is infinite at ``t = 0``; ``"flmm"`` returns ``inf`` there,
        ``"gl"`` a finite first-order value.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import FOTF, impulse_response
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0])       # 1 / (s + 1)
    >>> t = np.linspace(0, 5, 501)
    >>> r = impulse_response(G, t, method="flmm")
    >>> bool(np.max(np.abs(r.outputs - np.exp(-t))) < 1e-6)
    True
    """
    timepts = _timepts(G, "impulse", timepts, timepts_num, T, T_num)
    return _response(G, timepts, "impulse", None, method, order, approx_options)


def forced_response(
    G: Any,
    timepts: ArrayLike,
    U: ArrayLike,
    method: str = "auto",
    order: int | None = None,
    approx_options: dict[str, Any] | None = None,
) -> control.TimeResponseData:
    r"""Response of a fractional transfer function to a sampled input.

    Parameters
    ----------
    G : FOTF
        The system (proper or not: improper parts use derivative weights).
    timepts : array_like
        Increasing times, uniform for ``"flmm"``, ``"gl"`` and a fractional `G`
        (any spacing for ``"lti"`` and ``"approx"``); they may start after 0; at
        most ``"timeresp.max_points"`` points.
    U : array_like
        Input samples at `timepts` (a scalar is a constant input). The system is
        at rest at ``timepts[0]``, as in :func:`control.forced_response`.
    method : {"auto", "lti", "flmm", "gl", "approx"}, optional
        ``"auto"`` is ``"lti"`` (exact, input linear between samples) for a proper
        rational `G`, else ``"flmm"`` on internally refined grids, accurate to
        ``"timeresp.rtol"`` (1e-6) of ``max |y|`` at `timepts` for the input linear
        between its samples.
    order : {2, 3}, optional
        Order of ``"flmm"`` (default 3). Order ``p`` holds for inputs that are
        smooth on ``[0, T]`` (a jump at ``t = 0`` is fine: ``u(0)`` and, for
        ``p = 3``, ``u'(0)`` from one-sided differences are treated exactly).
    approx_options : dict, optional
        Keyword arguments for :func:`fotf.approximate` (``"approx"`` only).

    Returns
    -------
    control.TimeResponseData
        ``time``, ``outputs`` and ``inputs``.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import FOTF, forced_response
    >>> from scipy.integrate import cumulative_trapezoid
    >>> G = FOTF([1.0], [0.0], [1.0], [1.0])                  # integrator
    >>> t = np.linspace(0, 1, 11)
    >>> r = forced_response(G, t, np.cos(t))    # input linear between samples
    >>> trapezoid = cumulative_trapezoid(np.cos(t), t, initial=0.0)
    >>> bool(np.max(np.abs(r.outputs - trapezoid)) < 1e-14)
    True
    """
    return _response(G, timepts, "forced", U, method, order, approx_options)
