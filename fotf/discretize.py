r"""Discrete-time approximations of fractional systems.

Three families, selected by ``method`` in :func:`discretize`:

``"tustin"``
    A continuous rational approximation (:func:`fotf.approximate`) mapped by the
    bilinear transform, pole by pole (optional prewarping).
``"pse_tustin"``, ``"pse_al_alaoui"``, ``"cfe_tustin"``, ``"cfe_al_alaoui"``
    Direct discretisation: ``s^r`` is replaced by ``w(z^{-1})^r`` for a generating
    operator ``w`` (Tustin or Al-Alaoui) and expanded in ``z^{-1}``: truncated power
    series (FIR) or the ``[n/n]`` Pade approximant of that series (the even
    convergents of the continued fraction expansion, IIR).
``"gl"``
    Grunwald-Letnikov: the power series of the backward difference
    ``((1 - z^{-1})/T)^alpha`` truncated to a FIR of given length (for
    ``alpha <= -1`` the integer part is an exact accumulator).
``"tustin_ss"`` (the default)
    :func:`discretize_ss`: the Tustin map of an Oustaloup approximation realised as
    a discrete StateSpace cascade, with a band and order chosen for accuracy over
    the *accuracy band* ``(omega_low, min(omega_high, 0.1 omega_N))`` of the default
    ``"approx.band"`` (``omega_N = pi/dt``): the approximation band reaches two
    decades beyond it on both sides and has about two pole/zero pairs per decade.
    The measured error over the accuracy band is reported in ``.fotf_info``
    (:class:`DiscretizationInfo`) and must stay below ``"discretize.band_rtol"``
    (2 %), else ``ValueError``.

Every result carries ``.fotf_info``, a :class:`DiscretizationInfo` with the largest
relative error ``|H(e^{j omega dt}) / G(j omega) - 1|`` over its accuracy band,
measured against the exact ``G(j omega)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
from numpy.typing import NDArray
from scipy.signal import fftconvolve

from ._validate import _check_int, _check_positive
from .approx_realize import _zpk_to_ss
from .approx_system import _fotf_zpk, _prepare
from .approx_zpk import _split_trunc, _symmetrise, _Zpk
from .config import get_default, register_default
from .convert import as_fotf
from .core import _undelayed
from .weights import _binomial_series

__all__ = ["DiscretizationInfo", "discretize", "discretize_ss"]

register_default("discretize.method", "tustin_ss")
register_default("discretize.cfe_order", 5)
register_default("discretize.series_order", 200)
#: largest delay in samples (each sample is one state of a dense shift register)
register_default("discretize.max_delay_steps", 2000)
#: largest series / Pade order of the direct methods (the FIR has order + 1 taps)
register_default("discretize.max_order", 100_000)
register_default("discretize.rtol", 1e-4)
#: the default discretisation must be this accurate (relative) over its accuracy band
register_default("discretize.band_rtol", 2e-2)

#: top of the default accuracy band as a fraction of Nyquist (Tustin's warp costs a
#: relative frequency error (omega dt)^2/12, 0.8 % there)
_BAND_TOP = 0.1
#: the default approximation band extends the accuracy band by this factor each side
_BAND_MARGIN = 100.0
#: frequencies on which the achieved error is measured
_ERROR_POINTS = 200


@dataclass(frozen=True)
class DiscretizationInfo:
    """How a discretisation was made and how accurate it is (``H.fotf_info``).

    Parameters
    ----------
    method : str
        The method of :func:`discretize` (``"tustin_ss"`` for :func:`discretize_ss`).
    dt : float
        Sampling period (s).
    band : (float, float)
        Accuracy band (rad/s) over which `error` was measured.
    error : float
        Largest relative error ``|H(exp(j omega dt)) / G(j omega) - 1|`` on
        200 log-spaced frequencies of `band`, against the exact ``G(j omega)``.
    approx_band : (float, float) or None
        Band of the continuous approximation (Tustin methods), else ``None``.
    order : int
        Order of the continuous approximation, Pade order or series length.

    Examples
    --------
    >>> import fotf
    >>> Hd = fotf.discretize(fotf.fotf("s^0.5"), 1e-3)
    >>> Hd.fotf_info.band
    (0.001, 314.1592653589793)
    >>> bool(Hd.fotf_info.error < 0.02)
    True
    """

    method: str
    dt: float
    band: tuple[float, float]
    error: float
    approx_band: tuple[float, float] | None
    order: int


def _accuracy_band(dt: float) -> tuple[float, float]:
    """The default approximation band clipped to ``0.1 omega_N``, or ValueError."""
    lo, hi = get_default("approx.band")
    top = min(float(hi), _BAND_TOP * math.pi / dt)
    if not top > lo:
        raise ValueError(
            f"dt={dt:g} puts 0.1 x Nyquist ({top:g} rad/s) below the default approximation "
            f"band's lower edge {lo:g} rad/s: no default accuracy band; pass band= or a "
            "smaller dt"
        )
    return float(lo), top


def _measured_error(H: Any, G: Any, band: tuple[float, float]) -> float:
    """Largest ``|H(e^{j w dt}) / G(j w) - 1|`` on log-spaced points of `band`."""
    w = np.geomspace(band[0], band[1], _ERROR_POINTS)
    exact = G(1j * w)
    got = np.asarray(H.frequency_response(w).complex, dtype=complex).ravel()
    ok = np.isfinite(exact) & (np.abs(exact) > 0)
    if not np.any(ok):
        return 0.0
    with np.errstate(all="ignore"):
        err = np.abs(got[ok] / exact[ok] - 1.0)
    return float(np.max(err)) if np.all(np.isfinite(err)) else math.inf

_DIRECT = {
    # name: (operator, expansion); operator w = gain (1 - x)/(1 + a x), x = z^-1
    "pse_tustin": ("tustin", "pse"),
    "pse_al_alaoui": ("al_alaoui", "pse"),
    "cfe_tustin": ("tustin", "cfe"),
    "cfe_al_alaoui": ("al_alaoui", "cfe"),
    "gl": ("backward", "pse"),
}
METHODS = ("tustin_ss", "tustin", *_DIRECT)


def _operator(kind: str, dt: float) -> tuple[float, float]:
    """``(gain, a)`` of ``w(x) = gain (1 - x) / (1 + a x)``."""
    if kind == "tustin":
        return 2.0 / dt, 1.0
    if kind == "al_alaoui":
        return 8.0 / (7.0 * dt), 1.0 / 7.0
    return 1.0 / dt, 0.0


def _operator_series(r: float, a: float, n: int) -> NDArray[np.float64]:
    """First ``n`` coefficients of ``((1 - x)/(1 + a x))^r``."""
    s = _binomial_series(r, n)  # the Grunwald-Letnikov weights
    if a != 0.0:
        t = _binomial_series(-r, n, -a)
        s = (np.convolve(s, t) if n <= 512 else fftconvolve(s, t))[:n]
    return s


def _pade(c: NDArray[np.float64], m: int) -> tuple[NDArray, NDArray]:
    """``[m/m]`` Pade approximant ``p/q`` (ascending powers) of the series ``c``."""
    # sum_j q_j c_{k-j} = 0 for k = m+1..2m, q_0 = 1
    mat = np.array([[c[k - j] for j in range(1, m + 1)] for k in range(m + 1, 2 * m + 1)])
    rhs = -c[m + 1 : 2 * m + 1]
    if np.linalg.cond(mat) > 1e12:
        raise ArithmeticError(
            f"cfe: the Pade system of order {m} is singular to working precision; lower order"
        )
    q = np.r_[1.0, np.linalg.solve(mat, rhs)]
    p = np.array([sum(q[j] * c[k - j] for j in range(min(k, m) + 1)) for k in range(m + 1)])
    return p, q


class _Rational:
    """``num(x) / prod(factor_k(x)^mult_k)``: ascending polynomials in ``x = z^-1``."""

    def __init__(self, num: NDArray, den: dict[Any, int]) -> None:
        self.num = np.asarray(num, dtype=float)
        self.den = den


def _side_sum(terms: list[_Rational], factors: dict[Any, NDArray]) -> _Rational:
    lcm: dict[Any, int] = {}
    for t in terms:
        for key, mult in t.den.items():
            lcm[key] = max(lcm.get(key, 0), mult)
    total = np.zeros(1)
    for t in terms:
        poly = t.num
        for key, mult in lcm.items():
            for _ in range(mult - t.den.get(key, 0)):
                poly = np.convolve(poly, factors[key])
        total = np.polynomial.polynomial.polyadd(total, poly)
    return _Rational(total, lcm)


def _expand(den: dict[Any, int], factors: dict[Any, NDArray]) -> NDArray:
    out = np.ones(1)
    for key, mult in den.items():
        for _ in range(mult):
            out = np.convolve(out, factors[key])
    return out


def _direct(G, dt: float, method: str, order: int, delay_steps: int) -> control.TransferFunction:
    kind, expansion = _DIRECT[method]
    gain, a = _operator(kind, dt)
    one_minus = np.array([1.0, -1.0])
    one_plus = np.array([1.0, a])
    factors: dict[Any, NDArray] = {"1-x": one_minus, "1+ax": one_plus}
    cache: dict[float, tuple[NDArray, Any]] = {}

    def fractional(r: float) -> tuple[NDArray, Any]:
        if r not in cache:
            if expansion == "pse":
                cache[r] = (_operator_series(r, a, order + 1), None)
            else:
                p, q = _pade(_operator_series(r, a, 2 * order + 1), order)
                roots = np.polynomial.polynomial.polyroots(q)
                if np.any(np.abs(roots) <= 1.0 + 1e-12):
                    raise ArithmeticError(
                        f"{method}: the [{order}/{order}] expansion of s^{r:g} has a pole "
                        "on or outside the unit circle"
                    )
                factors[("cfe", r)] = q
                cache[r] = (p, ("cfe", r))
        return cache[r]

    def term(c: float, alpha: float) -> _Rational:
        n, r = _split_trunc(alpha)
        if method == "gl" and alpha > -1.0:
            n, r = 0, alpha  # the Grunwald-Letnikov FIR of the whole order
        elif method == "pse_tustin" and r > 0:
            # r in (-1, 0]: the Nyquist singularity of (1 + x)^(-r) becomes a zero
            n, r = n + 1, r - 1.0
        elif method == "pse_al_alaoui" and r < 0:
            # r in [0, 1): the series coefficients decay as k^(-1 - r), at least 1/k
            n, r = n - 1, r + 1.0
        num = np.array([c * gain**alpha])
        den: dict[Any, int] = {}
        if n > 0:
            for _ in range(n):
                num = np.convolve(num, one_minus)
            if a != 0.0:
                den["1+ax"] = n
        elif n < 0:
            den["1-x"] = -n
            if a != 0.0:
                for _ in range(-n):
                    num = np.convolve(num, one_plus)
        if r != 0.0:
            p, key = fractional(r)
            num = np.convolve(num, p)
            if key is not None:
                den[key] = 1
        return _Rational(num, den)

    side_n = _side_sum([term(c, o) for c, o in zip(G.num, G.num_orders, strict=True)], factors)
    side_d = _side_sum([term(c, o) for c, o in zip(G.den, G.den_orders, strict=True)], factors)
    common = {k: min(side_n.den[k], side_d.den[k]) for k in side_n.den if k in side_d.den}
    rest_n = {k: m - common.get(k, 0) for k, m in side_n.den.items()}
    rest_d = {k: m - common.get(k, 0) for k, m in side_d.den.items()}
    num_x = np.convolve(side_n.num, _expand(rest_d, factors))
    den_x = np.convolve(side_d.num, _expand(rest_n, factors))
    if delay_steps:
        num_x = np.r_[np.zeros(delay_steps), num_x]
    return _x_to_tf(num_x, den_x, dt, method)


def _x_to_tf(num_x: NDArray, den_x: NDArray, dt: float, method: str) -> control.TransferFunction:
    scale = np.max(np.abs(den_x))
    if not np.all(np.isfinite(num_x)) or not np.all(np.isfinite(den_x)) or scale == 0:
        raise ArithmeticError(f"{method}: non-finite or vanishing coefficients")
    if abs(den_x[0]) <= 1e-14 * scale:
        raise ValueError(
            f"{method}: the discretisation is not causal (the denominator vanishes at "
            "z = infinity); the system has more zeros than poles at high frequency"
        )
    num_x, den_x = num_x / den_x[0], den_x / den_x[0]
    length = max(num_x.size, den_x.size)
    num_z = np.r_[num_x, np.zeros(length - num_x.size)]
    den_z = np.r_[den_x, np.zeros(length - den_x.size)]
    return control.tf(num_z, den_z, dt)


def _tustin_map(z: _Zpk, dt: float, prewarp: float | None) -> _Zpk:
    """Bilinear map of each pole and zero: ``z = (c + s)/(c - s)``."""
    c = _tustin_constant(dt, prewarp)
    for roots, what in ((z.zeros, "zero"), (z.poles, "pole")):
        if np.any(np.abs(roots - c) <= 1e-12 * c):
            raise ArithmeticError(f"tustin: a {what} at s = {c:g} maps to z = infinity")
    zd = (c + z.zeros) / (c - z.zeros)
    pd = (c + z.poles) / (c - z.poles)
    # prod(c - zeros) / prod(c - poles) in log form: each product alone overflows
    # for wide bands (dozens of factors of size up to 1e8)
    log_gain = np.sum(np.log(c - z.zeros + 0j)) - np.sum(np.log(c - z.poles + 0j))
    gain = complex(z.gain * np.exp(log_gain))
    if abs(gain.imag) > 1e-9 * abs(gain):
        raise ArithmeticError("tustin: complex gain (unpaired complex roots)")
    extra = z.poles.size - z.zeros.size
    if extra > 0:
        zd = np.r_[zd, -np.ones(extra)]
    elif extra < 0:
        pd = np.r_[pd, -np.ones(-extra)]
    return _Zpk(_symmetrise(zd), _symmetrise(pd), gain.real)


def _check_coefficient_form(
    H: control.TransferFunction, zd: _Zpk, dt: float, band: tuple[float, float], rtol: float
) -> None:
    """Raise if the polynomial (coefficient) form lost the product form's accuracy."""
    nyquist = math.pi / dt
    lo = min(band[0], 1e-3 * nyquist)
    w = np.geomspace(lo, 0.999 * nyquist, 200)
    zz = np.exp(1j * w * dt)
    exact = zd(zz)
    got = H.frequency_response(w).complex.ravel()
    ok = np.isfinite(exact) & (np.abs(exact) > 0)
    err = np.max(np.abs(got[ok] / exact[ok] - 1)) if np.any(ok) else 0.0
    if not err <= rtol:
        near = np.abs(1.0 - zd.poles)
        slowest = f"; the slowest pole is at z = 1 - {near.min():.2g}" if near.size else ""
        raise ArithmeticError(
            f"tustin: multiplying out {zd.poles.size} poles and {zd.zeros.size} zeros "
            f"into TransferFunction coefficients lost the accuracy of the product form "
            f"(relative error {err:.2g} > rtol={rtol:g}, up to Nyquist){slowest}. Use "
            "fotf.discretize_ss(G, dt, ...) for the same Tustin discretisation as a "
            "StateSpace cascade (method='tustin_ss', the default); or "
            "method='pse_al_alaoui' or 'cfe_al_alaoui' for a TransferFunction; or a band "
            "whose lower edge is "
            f"closer to Nyquist pi/dt = {nyquist:g} rad/s (got band={band}), a lower "
            "order or a larger dt"
        )


def discretize(
    G: Any,
    dt: float,
    method: str | None = None,
    order: int | None = None,
    prewarp_frequency: float | None = None,
    approx_method: str | None = None,
    band: tuple[float, float] | None = None,
    pade_order: int | None = None,
    rtol: float | None = None,
) -> control.TransferFunction:
    r"""Discrete-time approximation of a FOTF or FOPID.

    Methods (``x = z^{-1}``, ``T = dt``, Nyquist ``omega_N = pi / T``):

    ``"tustin"``
        :func:`fotf.approximate` with `approx_method`, `band` and `order`, then
        each pole and zero mapped by ``z = (c + s)/(c - s)``, ``c = 2/T`` (or
        ``c = omega_p / tan(omega_p T / 2)`` with `prewarp_frequency`
        ``omega_p``). Error: the continuous approximation's error at the warped
        frequency ``(2/T) tan(omega T/2)``; the warp costs a relative frequency
        error ``(omega T)^2 / 12``, i.e. ``O(T^2)`` at fixed ``omega``, exact at
        ``omega_p``, and grows without bound toward Nyquist. Keep the band's
        upper edge below ``omega_N``.
    ``"pse_tustin"``, ``"pse_al_alaoui"``
        Fractional part ``r`` of each order replaced by the power series of
        ``w(x)^r`` truncated after ``x^order`` (FIR); ``w = (2/T)(1 - x)/(1 + x)``
        (Tustin) or ``(8/(7T))(1 - x)/(1 + x/7)`` (Al-Alaoui 1993); integer parts
        ``w^n`` exact. Operator error (``theta = omega T / 2``): Tustin's
        ``w = j (2/T) tan(theta)`` has no phase error and a magnitude factor
        ``(tan(theta)/theta)^r``; Al-Alaoui's has a magnitude within 2 % of
        ``omega`` up to ``0.78 omega_N`` and a phase lag of about ``0.38 r omega T``
        rad (``6.8 r`` degrees at ``0.1 omega_N``, ``90 r`` at Nyquist). Truncation
        (finite memory ``order * T``): the coefficients of the series of ``w^r``
        decay as ``k^-(1 + r)``, so the relative truncation error at ``omega`` is
        about ``(omega order T)^-(1 + r)``. Al-Alaoui takes ``r`` in ``[0, 1)``
        (integer part ``floor``, exact: a fractional integrator keeps a pole at
        ``z = 1``, i.e. its integral action), so the error falls at least as
        ``1 / (omega order T)`` and spoils only frequencies below about
        ``1 / (order T)``. Tustin's series is singular at ``z = -1`` for ``r > 0``,
        so its ``r`` is taken in ``(-1, 0]`` and the error decays only as
        ``(omega order T)^-(1 + r)`` (ripple; slow for ``r`` near -1).
    ``"cfe_tustin"``, ``"cfe_al_alaoui"``
        The ``[order/order]`` Pade approximant of the same series, i.e. the even
        convergents of the continued fraction expansion of Chen & Moore (2002);
        IIR, stable and minimum phase, accurate over about a decade and a half
        below Nyquist for ``order = 5`` (10 % over ``[0.03, 0.3] omega_N`` for
        ``s^0.5``, Tustin), but of fixed memory, so errors grow at frequencies far
        below Nyquist (``omega T << 1``): convergence as ``T -> 0`` needs a growing
        order, unlike ``"tustin"``.
    ``"gl"``
        Grunwald-Letnikov: ``T^{-alpha} sum_{k=0}^{order} (-1)^k binom(alpha, k)
        x^k`` for the whole order ``alpha > -1`` (FIR of ``order + 1`` taps). The
        backward difference ``(1 - e^{-j omega T})/T = j omega (sin(theta)/theta)
        e^{-j theta}`` gives exactly a phase lag ``alpha omega T / 2`` rad and a
        magnitude factor ``(sin(theta)/theta)^alpha`` (first order in ``T``); plus
        the memory truncation, relative error about ``(omega order T)^-(1 +
        alpha)`` (slow for ``alpha`` near -1). For ``alpha <= -1`` the weights do
        not decay and the FIR would not converge: the integer part (``trunc``) is
        then the exact accumulator ``(T / (1 - x))^n`` and only the fractional
        part is a FIR.

    ``"tustin_ss"`` (the default)
        :func:`discretize_ss` with its default band and order: a discrete
        StateSpace accurate to ``"discretize.band_rtol"`` (2 %) over the accuracy
        band ``(omega_low, min(omega_high, 0.1 omega_N))`` of ``"approx.band"``
        (``s^0.5`` at ``dt = 1e-3``: 0.5 % at 1 rad/s, where the 200-tap
        ``"pse_al_alaoui"`` series is 80 % off). The TransferFunction methods
        cannot hold such a band: a wide-band Tustin approximation loses its
        coefficients to the poles crowding ``z = 1`` (see `rtol`), and a series
        of ``L`` taps is accurate only above about ``20 / (L dt)`` rad/s.

    A delay that is an integer number of samples is exact (``z^{-m}``); any other
    delay is Pade-approximated in continuous time for ``"tustin"`` and
    ``"tustin_ss"`` and rejected by the direct methods.

    Parameters
    ----------
    G : FOTF or FOPID
        The system (converted with ``to_fotf()`` if needed).
    dt : float
        Sampling period (s), ``> 0``.
    method : str, optional
        One of ``"tustin_ss"``, ``"tustin"``, ``"pse_tustin"``, ``"pse_al_alaoui"``,
        ``"cfe_tustin"``, ``"cfe_al_alaoui"``, ``"gl"``; default
        ``"discretize.method"`` (``"tustin_ss"``, the only one accurate over a wide
        band).
    order : int, optional
        ``"tustin_ss"``, ``"tustin"``: order of the continuous approximation
        (defaults: see :func:`discretize_ss`; ``"approx.order"`` for ``"tustin"``);
        ``"cfe_*"``: Pade order (default
        ``"discretize.cfe_order"``, 5); ``"pse_*"``, ``"gl"``: last power of the
        series (default ``"discretize.series_order"``, 200).
    prewarp_frequency : float, optional
        Tustin methods only: frequency (rad/s, below Nyquist) matched exactly.
    approx_method : str, optional
        Tustin methods only: continuous approximation method (default
        ``"approx.method"``).
    band : (float, float), optional
        Tustin methods only: continuous approximation band (default
        ``"approx.band"`` for ``"tustin"``; see :func:`discretize_ss` for
        ``"tustin_ss"``). A given band is also the band of the reported error.
    pade_order : int, optional
        Tustin methods only: Pade order for a delay that is not a whole number of
        samples.
    rtol : float, optional
        ``"tustin"`` only: largest accepted relative difference between the
        returned TransferFunction and the product form of its poles and zeros, up
        to Nyquist (default ``"discretize.rtol"``, 1e-4). Multiplying out many
        poles crowded near ``z = 1`` (band edges far below Nyquist) destroys the
        coefficient form; this is detected and raised instead of returned.

    Returns
    -------
    control.StateSpace or control.TransferFunction
        Discrete-time system with sampling time `dt`: a StateSpace for
        ``"tustin_ss"`` (the default), a TransferFunction for the other methods.
        ``.fotf_info`` is a :class:`DiscretizationInfo` with the achieved error:
        over the given `band` (Tustin methods), else over the accuracy band above.

    Raises
    ------
    ArithmeticError
        If the ``"tustin"`` TransferFunction is inaccurate (see `rtol`; use
        :func:`discretize_ss`), or a Pade expansion is singular or unstable.
    ValueError
        For invalid arguments, and if the default ``"tustin_ss"`` misses
        ``"discretize.band_rtol"`` over its accuracy band.

    Notes
    -----
    Y. Q. Chen, K. L. Moore, "Discretization schemes for fractional-order
    differentiators and integrators", IEEE Trans. Circuits and Systems I, 49(3),
    363-367, 2002. M. A. Al-Alaoui, "Novel digital integrator and differentiator",
    Electronics Letters, 29(4), 376-378, 1993. I. Podlubny, "Fractional
    Differential Equations", Academic Press, 1999 (Grunwald-Letnikov).

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import FOTF, discretize
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])        # 1 / (s^0.5 + 1)
    >>> Hd = discretize(G, 0.01, "cfe_al_alaoui", order=5)
    >>> bool(abs(Hd.frequency_response([10.0]).complex[0] / G(10j) - 1) < 0.02)
    True
    >>> Sd = discretize(G, 0.001)                            # default: "tustin_ss"
    >>> Sd.fotf_info.band, bool(Sd.fotf_info.error < 0.02)
    ((0.001, 314.1592653589793), True)
    """
    G = as_fotf(G, "G")
    dt = _check_positive(dt, "dt")
    method = get_default("discretize.method", method)
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    if method == "tustin_ss":
        if rtol is not None:
            raise ValueError(f"rtol applies to method 'tustin' only, got method={method!r}")
        return discretize_ss(G, dt, order, prewarp_frequency, approx_method, band, pade_order)
    if method != "tustin":
        for name, value in (
            ("prewarp_frequency", prewarp_frequency),
            ("approx_method", approx_method),
            ("band", band),
            ("pade_order", pade_order),
            ("rtol", rtol),
        ):
            if value is not None:
                raise ValueError(
                    f"{name} applies to the methods 'tustin' and 'tustin_ss' only, got "
                    f"method={method!r}"
                )
    steps, whole = _delay_steps(G, dt)
    if method == "tustin":
        zd, bnd, _, _ = _tustin(G, dt, order, prewarp_frequency, approx_method, band, pade_order)
        Hd = control.zpk(zd.zeros, zd.poles, zd.gain, dt)
        _check_coefficient_form(Hd, zd, dt, bnd, get_default("discretize.rtol", rtol))
        err_band = (bnd[0], min(bnd[1], 0.999 * math.pi / dt))
        Hd.fotf_info = DiscretizationInfo(
            method, dt, err_band, _measured_error(Hd, G, err_band), bnd,
            int(get_default("approx.order", order)),
        )
        return Hd
    if not whole:
        raise ValueError(
            f"delay must be a whole number of samples for method {method!r}, got "
            f"delay={G.delay} with dt={dt} ({G.delay / dt:g} samples)"
        )
    key = "discretize.cfe_order" if method.startswith("cfe") else "discretize.series_order"
    order = _check_int(get_default(key, order), "order", 1)
    top = int(get_default("discretize.max_order"))
    if order > top:
        raise ValueError(
            f"order must be at most {top} for method {method!r} (the knob fotf.config "
            f"'discretize.max_order'; the series has order + 1 terms), got {order}")
    Hd = _direct(G, dt, method, order, steps)
    try:
        err_band = _accuracy_band(dt)
    except ValueError:  # dt too large for the default band: report up to 0.1 Nyquist
        err_band = (1e-3 * _BAND_TOP * math.pi / dt, _BAND_TOP * math.pi / dt)
    Hd.fotf_info = DiscretizationInfo(
        method, dt, err_band, _measured_error(Hd, G, err_band), None, order
    )
    return Hd


def _delay_steps(G: Any, dt: float) -> tuple[int, bool]:
    """Delay in whole samples and whether it is (to 1e-9) a whole number of samples."""
    steps = G.delay / dt
    top = int(get_default("discretize.max_delay_steps"))
    if not steps <= top:
        raise ValueError(
            f"delay / dt = {G.delay:g} / {dt:g} = {steps:.6g} samples exceeds the limit {top} "
            "(each sample is one state or tap; the knob fotf.config "
            "'discretize.max_delay_steps'); use a larger dt or a Pade model of the delay")
    whole = abs(steps - round(steps)) <= 1e-9 * max(1.0, steps)
    return round(steps), whole


def _tustin(
    G: Any,
    dt: float,
    order: int | None,
    prewarp_frequency: float | None,
    approx_method: str | None,
    band: tuple[float, float] | None,
    pade_order: int | None,
) -> tuple[_Zpk, tuple[float, float]]:
    """Discrete ZPK of the ``"tustin"`` method (a whole-sample delay as z^-m)."""
    if prewarp_frequency is not None:
        prewarp_frequency = _check_positive(prewarp_frequency, "prewarp_frequency")
        if prewarp_frequency >= math.pi / dt:
            raise ValueError(
                f"prewarp_frequency must be below the Nyquist frequency {math.pi / dt:g}, "
                f"got {prewarp_frequency}"
            )
    steps, whole = _delay_steps(G, dt)
    Gc = G
    if whole and G.delay > 0:
        Gc = type(G)(G.num, G.num_orders, G.den, G.den_orders)
    Gc, am, bnd, ordr, pade, opts = _prepare(Gc, approx_method, band, order, pade_order, {})
    zc = _fotf_zpk(Gc, am, bnd, ordr, pade, opts)
    zd = _tustin_map(zc, dt, prewarp_frequency)
    shift = steps if whole else 0
    if shift:
        zd = zd * _Zpk(np.zeros(0, complex), np.zeros(shift, complex), 1.0)
    return zd, bnd, zc, shift


def _tustin_constant(dt: float, prewarp: float | None) -> float:
    """``c`` of the bilinear map ``s = c (z - 1)/(z + 1)``."""
    return 2.0 / dt if prewarp is None else prewarp / math.tan(prewarp * dt / 2.0)


def _bilinear_ss(S: control.StateSpace, c: float, dt: float) -> control.StateSpace:
    """Bilinear map ``s = c (z - 1)/(z + 1)`` of a continuous StateSpace.

    ``Ad = (I - A/c)^-1 (I + A/c)`` keeps the scale of the continuous realisation
    in ``Ad - I``, so a pole at ``z = 1 - 1e-8`` costs no accuracy (a realisation
    built from the z-plane roots would have to resolve ``1 - z`` against 1).
    """
    A, B, C, D = (np.asarray(m, dtype=float) for m in (S.A, S.B, S.C, S.D))
    n = A.shape[0]
    if n == 0:
        return control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), D, dt)
    M = np.eye(n) - A / c
    Ad = np.linalg.solve(M, np.eye(n) + A / c)
    root = math.sqrt(2.0 / c)
    Bd = np.linalg.solve(M, B) * root
    Cd = np.linalg.solve(M.T, C.T).T * root
    Dd = D + C @ np.linalg.solve(M, B) / c
    return control.ss(Ad, Bd, Cd, Dd, dt)


def _shift_register(m: int, dt: float) -> control.StateSpace:
    """``z^-m`` as a chain of ``m`` unit delays (built directly: no root finding)."""
    A = np.eye(m, k=-1)
    B = np.zeros((m, 1))
    B[0, 0] = 1.0
    C = np.zeros((1, m))
    C[0, -1] = 1.0
    return control.ss(A, B, C, np.zeros((1, 1)), dt)


def discretize_ss(
    G: Any,
    dt: float,
    order: int | None = None,
    prewarp_frequency: float | None = None,
    approx_method: str | None = None,
    band: tuple[float, float] | None = None,
    pade_order: int | None = None,
) -> control.StateSpace:
    """Tustin discretisation as a discrete StateSpace cascade of sections.

    The same discretisation as the ``"tustin"`` method of :func:`discretize`
    (``H(z) = Hc(c (z - 1)/(z + 1))``), realised without multiplying out any
    polynomial: the continuous approximation ``Hc`` is realised as the cascade of
    sections of :func:`fotf.to_ss` and mapped by the bilinear transform of the
    state space, ``Ad = (I - A/c)^{-1}(I + A/c)``, ``Bd = sqrt(2/c) (I - A/c)^{-1}
    B``, ``Cd = sqrt(2/c) C (I - A/c)^{-1}``, ``Dd = D + C (I - A/c)^{-1} B / c``.
    ``Ad - I`` keeps the scale of ``A``, so poles crowding ``z = 1`` (small ``dt``
    against a band reaching low frequencies) cost no accuracy (tested to ``1e-6``
    relative at ``dt = 1e-5`` for a band down to ``1e-3`` rad/s). An improper
    ``Hc`` (zero excess ``m``) is realised as ``Hc / (1 + s/c)^m`` followed by
    ``(2 z/(z + 1))^m``, the image of ``(1 + s/c)^m``. It is the
    default of :func:`discretize` (method ``"tustin_ss"``).

    Without `band`, the result is accurate over the *accuracy band*
    ``(omega_low, min(omega_high, 0.1 pi/dt))`` of the default ``"approx.band"``
    ``(omega_low, omega_high)``: the continuous approximation uses that band
    widened by a factor 100 on both sides (Oustaloup's error concentrates within
    about a decade of its band edges) and, without `order`, ``order = ceil(D)``
    for ``D`` decades (about two pole/zero pairs per decade; the ripple is then
    below 1 %). The Tustin warp costs at most 0.8 % in frequency at the top of the
    accuracy band. The error achieved over the accuracy band, against the exact
    ``G(j omega)``, is measured and returned in ``.fotf_info``; with the default
    band and order, an error above ``"discretize.band_rtol"`` (2 %) raises
    ``ValueError`` instead.

    Parameters
    ----------
    G : FOTF or FOPID
        The system; its approximation must be proper.
    dt : float
        Sampling period (s), ``> 0``.
    order : int, optional
        Order of the continuous approximation (default: see above with the default
        band, else ``"approx.order"``).
    prewarp_frequency : float, optional
        Frequency (rad/s, below Nyquist) matched exactly.
    approx_method : str, optional
        Continuous approximation method (default ``"approx.method"``).
    band : (float, float), optional
        Continuous approximation band; default: the widened accuracy band above.
        A given band is also the band of the reported error (no accuracy check).
    pade_order : int, optional
        Pade order for a delay that is not a whole number of samples.

    Returns
    -------
    control.StateSpace
        Discrete-time system with sampling time `dt`; ``.fotf_info`` is a
        :class:`DiscretizationInfo` with the achieved error.

    Raises
    ------
    ValueError
        For invalid arguments, and if with the default band and order the error
        over the accuracy band exceeds ``"discretize.band_rtol"``.

    Examples
    --------
    >>> from fotf import FOTF, discretize_ss
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    >>> Sd = discretize_ss(G, 0.001, order=5)
    >>> bool(abs(Sd.frequency_response([1.0]).complex[0] / G(1j) - 1) < 1e-2)
    True
    """
    G = as_fotf(G, "G")
    dt = _check_positive(dt, "dt")
    default_band, default_order = band is None, order is None
    if default_band:
        accuracy = _accuracy_band(dt)
        band = (accuracy[0] / _BAND_MARGIN, accuracy[1] * _BAND_MARGIN)
        if order is None:
            order = math.ceil(math.log10(band[1] / band[0]))
    _, bnd, zc, shift = _tustin(G, dt, order, prewarp_frequency, approx_method, band, pade_order)
    if not default_band:
        accuracy = (bnd[0], min(bnd[1], 0.999 * math.pi / dt))
    c = _tustin_constant(dt, prewarp_frequency)
    excess = zc.zeros.size - zc.poles.size
    if excess > 0:  # realise zc / (1 + s/c)^m (proper); (1 + s/c) maps to 2z/(z + 1)
        zc = zc * _Zpk(np.zeros(0, complex), np.full(excess, -c, dtype=complex), c**excess)
    Sd = _bilinear_ss(_zpk_to_ss(zc), c, dt)
    if excess > 0:
        lift = _zpk_to_ss(_Zpk(np.zeros(excess, complex), -np.ones(excess, complex), 2.0**excess))
        Sd = control.series(Sd, control.ss(lift.A, lift.B, lift.C, lift.D, dt))
    # the whole-sample delay z^-m is exact: measure the error without it (cheaper
    # than the response of m more states)
    error = _measured_error(Sd, G if not shift else _undelayed(G), accuracy)
    if shift:
        Sd = control.series(Sd, _shift_register(shift, dt))
    limit = float(get_default("discretize.band_rtol"))
    if default_band and default_order and not error <= limit:
        raise ValueError(
            f"the default discretisation at dt={dt:g} has a relative error {error:.2g} over "
            f"its accuracy band {accuracy} rad/s, above discretize.band_rtol={limit:g}; pass "
            "band= and order= for this system"
        )
    used_order = int(order) if order is not None else int(get_default("approx.order"))
    Sd.fotf_info = DiscretizationInfo("tustin_ss", dt, accuracy, error, bnd, used_order)
    return Sd
