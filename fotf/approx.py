"""Rational approximations of ``s^alpha`` and of whole :class:`~fotf.FOTF` systems.

Every approximation is built from its poles, zeros and gain (never by multiplying
out long polynomials in ``s``) and returned as a continuous-time
:class:`control.TransferFunction`. For any real ``alpha`` the integer part of the
order is kept exact (poles or zeros at the origin); only the fractional part is
approximated.

Whole systems (:func:`approximate`, :func:`to_ss`) are composed in the scaled
variable ``x = s / omega_c`` (``omega_c`` the geometric centre of the band): every
distinct fractional power gets its own pole/zero set, the numerator and the
denominator sums are put over the common denominator of their powers, and only
those two sums are handed to a polynomial root finder. The poles of the
fractional powers are never found by root finding; they are known in closed form.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validate import _check_band, _check_int, _check_positive, _check_real
from .config import get_default, register_default
from .convert import as_fotf
from .core import FOTF

__all__ = [
    "oustaloup",
    "refined_oustaloup",
    "crone",
    "matsuda",
    "carlson",
    "approximate",
    "to_ss",
    "approximation_error",
    "ApproximationErrorData",
    "ApproximationInfo",
]

register_default("approx.pade_order", 5)
register_default("approx.carlson_order", 2)
register_default("approx.carlson_max_denominator", 8)

#: largest degree accepted for an approximation (of one power or of a whole system):
#: beyond it the work grows without bound (``s^1e6`` has a million zeros at the
#: origin) and the polynomial coefficients carry no accuracy
register_default("approx.max_degree", 200)

#: degree of the rational approximation of one fractional part, by method and order
_FRAC_DEGREE: dict[str, Callable[[int], int]] = {
    "oustaloup": lambda n: 2 * n + 1,
    "refined_oustaloup": lambda n: 2 * n + 3,
    "crone": lambda n: n,
    "matsuda": lambda n: 2 * n,
    "carlson": lambda n: 0,  # grows like (M + 1)^order: checked while iterating
}


def _check_degree(method: str, order: int, orders: Any, what: str, arg: str) -> None:
    """Refuse, before any work, an approximation whose degree exceeds approx.max_degree.

    The degree is at most the spread of the integer parts of `orders` plus one
    rational approximation per distinct fractional part (see ``_FRAC_DEGREE``).
    """
    limit = int(get_default("approx.max_degree"))
    split = _METHODS[method].split
    parts = [split(float(o)) for o in np.atleast_1d(orders)]
    ints = [n for n, _ in parts] + [0]
    spread = max(ints) - min(ints)
    fracs = {r for _, r in parts if r != 0.0}
    frac_degree = _FRAC_DEGREE[method](order) * len(fracs)
    if spread > limit:
        raise ValueError(
            f"{what}: the integer parts of the orders of {arg} alone give degree {spread}, "
            f"above approx.max_degree={limit} (fotf.config); the orders must stay within "
            f"+-{limit}"
        )
    if spread + frac_degree > limit:
        raise ValueError(
            f"{what}: order={order} gives an approximation of degree {spread + frac_degree}, "
            f"above approx.max_degree={limit} (fotf.config); lower order (at most "
            f"{_max_order(method, limit - spread, len(fracs))} here)"
        )


def _max_order(method: str, budget: int, nfrac: int) -> int:
    """Largest order whose fractional approximations fit in `budget` degrees."""
    order = 0
    while _FRAC_DEGREE[method](order + 1) * nfrac <= budget and order < budget:
        order += 1
    return order


# --------------------------------------------------------------------------- ZPK
@dataclass(frozen=True)
class _Zpk:
    """``gain * prod(s - zeros) / prod(s - poles)`` (real rational function)."""

    zeros: NDArray[np.complex128]
    poles: NDArray[np.complex128]
    gain: float

    def __mul__(self, other: _Zpk) -> _Zpk:
        return _Zpk(
            np.concatenate([self.zeros, other.zeros]),
            np.concatenate([self.poles, other.poles]),
            self.gain * other.gain,
        )

    def inv(self) -> _Zpk:
        return _Zpk(self.poles, self.zeros, 1.0 / self.gain)

    def scale_gain(self, factor: float) -> _Zpk:
        return _Zpk(self.zeros, self.poles, self.gain * factor)

    def __call__(self, s: NDArray) -> NDArray:
        s = np.asarray(s, dtype=complex)
        out = np.full(s.shape, self.gain, dtype=complex)
        for z in self.zeros:
            out = out * (s - z)
        for p in self.poles:
            out = out / (s - p)
        return out


def _zpk(zeros: ArrayLike = (), poles: ArrayLike = (), gain: float = 1.0) -> _Zpk:
    return _Zpk(
        np.asarray(zeros, dtype=complex).ravel(),
        np.asarray(poles, dtype=complex).ravel(),
        float(gain),
    )


def _real_poly_roots(coef: NDArray[np.float64], what: str) -> NDArray[np.complex128]:
    """Roots of a real polynomial (descending coefficients), conjugate-symmetric."""
    coef = np.trim_zeros(np.asarray(coef, dtype=float), "f")
    if coef.size == 0:
        raise ArithmeticError(f"{what}: the polynomial vanished identically")
    if not np.all(np.isfinite(coef)):
        raise ArithmeticError(f"{what}: non-finite polynomial coefficients (overflow)")
    roots = np.roots(coef) if coef.size > 1 else np.zeros(0, dtype=complex)
    return _symmetrise(roots)


def _symmetrise(roots: NDArray) -> NDArray[np.complex128]:
    """Make tiny imaginary parts exactly zero and pair complex roots exactly."""
    roots = np.asarray(roots, dtype=complex)
    scale = np.maximum(np.abs(roots), np.finfo(float).tiny)
    real = np.abs(roots.imag) <= 1e-10 * scale
    out = list(roots[real].real.astype(complex))
    upper = roots[(~real) & (roots.imag > 0)]
    out += [r for u in upper for r in (u, np.conj(u))]
    return np.array(out, dtype=complex)


def _to_tf(z: _Zpk) -> control.TransferFunction:
    """A continuous-time TransferFunction from a :class:`_Zpk`."""
    if not (np.isfinite(z.gain) and np.all(np.isfinite(z.zeros)) and np.all(np.isfinite(z.poles))):
        raise ArithmeticError("approximation has non-finite poles, zeros or gain")
    return control.zpk(z.zeros, z.poles, z.gain, dt=0)


# --------------------------------------------------------------------- checking
def _check_stable_minphase(z: _Zpk, what: str) -> None:
    """Raise if a pole or zero is off the open left half-plane (origin excepted)."""
    for name, roots in (("pole", z.poles), ("zero", z.zeros)):
        bad = roots[(roots.real >= 0) & (roots != 0)]
        if bad.size:
            raise ArithmeticError(
                f"{what}: numerical failure, {name} {bad[0]:.6g} is not in the open left "
                "half-plane; lower the order or narrow the band"
            )


def _split_trunc(alpha: float) -> tuple[int, float]:
    """``alpha = n + r`` with ``n = trunc(alpha)`` and ``r`` in ``(-1, 1)``."""
    if abs(alpha - round(alpha)) < 1e-12:  # integer to rounding: exact
        return int(round(alpha)), 0.0
    n = int(math.trunc(alpha))
    return n, alpha - n


def _split_floor(alpha: float) -> tuple[int, float]:
    """``alpha = n + r`` with ``n = floor(alpha)`` and ``r`` in ``[0, 1)``."""
    if abs(alpha - round(alpha)) < 1e-12:  # integer to rounding: exact
        return int(round(alpha)), 0.0
    n = int(math.floor(alpha))
    return n, alpha - n


def _integer_power(n: int) -> _Zpk:
    return _zpk(np.zeros(n), ()) if n >= 0 else _zpk((), np.zeros(-n))


# ------------------------------------------------------- fractional-part kernels
def _oustaloup_frac(r: float, band: tuple[float, float], order: int) -> _Zpk:
    wb, wh = band
    k = np.arange(-order, order + 1)
    npairs = 2 * order + 1
    ratio = wh / wb
    zeros = wb * ratio ** ((k + order + 0.5 * (1 - r)) / npairs)
    poles = wb * ratio ** ((k + order + 0.5 * (1 + r)) / npairs)
    return _zpk(-zeros, -poles, wh**r)


def _crone_frac(r: float, band: tuple[float, float], order: int, gain_at: float) -> _Zpk:
    wl, wh = band
    alpha_ratio = (wh / wl) ** (r / order)
    eta = (wh / wl) ** ((1 - r) / order)
    zeros = np.empty(order)
    poles = np.empty(order)
    zeros[0] = wl * math.sqrt(eta)
    poles[0] = zeros[0] * alpha_ratio
    for i in range(1, order):
        zeros[i] = poles[i - 1] * eta
        poles[i] = zeros[i] * alpha_ratio
    z = _zpk(-zeros, -poles, 1.0)
    return z.scale_gain(gain_at**r / abs(z(np.array([1j * gain_at]))[0]))


def _refined_frac(r: float, band: tuple[float, float], order: int, b: float, d: float) -> _Zpk:
    # r in (0, 1): Oustaloup distribution times the Xue-Zhao-Chen correction
    #   (d s^2 + b wh s) / (d (1 - r) s^2 + b wh s + d r)
    wb, wh = band
    base = _oustaloup_frac(r, band, order)
    qa, qb, qc = d * (1 - r), b * wh, d * r
    disc = qb * qb - 4 * qa * qc
    if disc >= 0:  # two real roots, computed without cancellation
        q = -0.5 * (qb + math.sqrt(disc))
        quad_poles = [q / qa, qc / q]
    else:
        re, im = -qb / (2 * qa), math.sqrt(-disc) / (2 * qa)
        quad_poles = [complex(re, im), complex(re, -im)]
    corr = _zpk([0.0, -b * wh / d], quad_poles, d / qa)
    return _zpk(base.zeros, base.poles, (d * wh / b) ** r) * corr


def _matsuda_frac(r: float, band: tuple[float, float], order: int) -> _Zpk:
    wb, wh = band
    wc = math.sqrt(wb * wh)
    npts = 2 * order + 1
    x = np.geomspace(wb / wc, wh / wc, npts)
    # inverse differences: v_{k+1}(x_i) = (x_i - x_k) / (v_k(x_i) - v_k(x_k))
    v = x**r
    a = np.empty(npts)
    for k in range(npts):
        a[k] = v[k]
        if k + 1 < npts:
            diff = v[k + 1 :] - v[k]
            if np.any(np.abs(diff) <= 1e-14 * np.abs(v[k + 1 :]).max()):
                raise ArithmeticError("matsuda: an inverse difference is singular")
            v = np.concatenate([v[: k + 1], (x[k + 1 :] - x[k]) / diff])
    # continued fraction a0 + (x-x0)/(a1 + (x-x1)/(a2 + ...)), evaluated from the bottom
    p = np.array([a[-1]])
    q = np.array([1.0])
    for k in range(npts - 2, -1, -1):
        p, q = np.polyadd(a[k] * p, np.polymul([1.0, -x[k]], q)), p
    zeros = _real_poly_roots(p, "matsuda numerator")
    poles = _real_poly_roots(q, "matsuda denominator")
    p, q = np.trim_zeros(p, "f"), np.trim_zeros(q, "f")
    gain = p[0] / q[0] * wc ** (r - (zeros.size - poles.size))
    return _zpk(zeros * wc, poles * wc, gain)


def _carlson_frac(r: float, order: int, omega_c: float, max_denominator: int) -> _Zpk:
    frac = Fraction(abs(r)).limit_denominator(max_denominator)
    if frac.numerator == 0 or abs(float(frac) - abs(r)) > 1e-9:
        raise ValueError(
            "carlson: the fractional part of alpha must be a rational p/M with M <= "
            f"max_denominator={max_denominator}, got {r!r}"
        )
    p_exp, m = frac.numerator, frac.denominator
    # Newton-type iteration for H^M = s (Carlson & Halijak 1964), in x = s / omega_c
    num, den = np.array([1.0]), np.array([1.0])
    xpoly = np.array([1.0, 0.0])
    for _ in range(order):
        hm_num = np.array([1.0])
        hm_den = np.array([1.0])
        for _ in range(m):
            hm_num, hm_den = np.polymul(hm_num, num), np.polymul(hm_den, den)
        upper = np.polyadd((m - 1) * hm_num, (m + 1) * np.polymul(xpoly, hm_den))
        lower = np.polyadd((m + 1) * hm_num, (m - 1) * np.polymul(xpoly, hm_den))
        num, den = np.polymul(num, upper), np.polymul(den, lower)
        limit = int(get_default("approx.max_degree"))
        if (num.size - 1) * p_exp > limit:
            raise ValueError(
                f"carlson: order={order} gives degree {(num.size - 1) * p_exp} (or more) for "
                f"r = {p_exp}/{m}, above approx.max_degree={limit} (fotf.config); lower order"
            )
        num, den = num / den[0], den / den[0]
    zeros = _real_poly_roots(num, "carlson numerator")
    poles = _real_poly_roots(den, "carlson denominator")
    base = _zpk(zeros * omega_c, poles * omega_c, 1.0)
    # the iteration is exact at x = 1 (H = 1): fix the gain there
    base = base.scale_gain(1.0 / base(np.array([omega_c + 0j]))[0].real)
    out = _zpk((), (), omega_c ** (1.0 / m))
    out = out * base
    power = out
    for _ in range(p_exp - 1):
        power = power * out
    return power if r > 0 else power.inv()


# ------------------------------------------------------------ per-method drivers
@dataclass(frozen=True)
class _Method:
    split: Callable[[float], tuple[int, float]]
    frac: Callable[..., _Zpk]


def _oustaloup_kernel(r, band, order, **_):
    return _oustaloup_frac(r, band, order)


def _refined_kernel(r, band, order, b=10.0, d=9.0, **_):
    return _refined_frac(r, band, order, b, d)


def _crone_kernel(r, band, order, gain_at=1.0, **_):
    return _crone_frac(r, band, order, gain_at)


def _matsuda_kernel(r, band, order, **_):
    if r < 0:
        return _matsuda_frac(-r, band, order).inv()
    return _matsuda_frac(r, band, order)


def _carlson_kernel(r, band, order, omega_c=None, max_denominator=None, **_):
    if omega_c is None:
        omega_c = math.sqrt(band[0] * band[1])
    max_denominator = get_default("approx.carlson_max_denominator", max_denominator)
    return _carlson_frac(r, order, omega_c, max_denominator)


_METHODS: dict[str, _Method] = {
    "oustaloup": _Method(_split_trunc, _oustaloup_kernel),
    "refined_oustaloup": _Method(_split_floor, _refined_kernel),
    "crone": _Method(_split_trunc, _crone_kernel),
    "matsuda": _Method(_split_trunc, _matsuda_kernel),
    "carlson": _Method(_split_trunc, _carlson_kernel),
}

_OPTIONS = {
    "oustaloup": set(),
    "refined_oustaloup": {"b", "d"},
    "crone": {"gain_at"},
    "matsuda": set(),
    "carlson": {"omega_c", "max_denominator"},
}


def _check_method(method: Any) -> str:
    method = get_default("approx.method", method)
    if method not in _METHODS:
        raise ValueError(f"method must be one of {sorted(_METHODS)}, got {method!r}")
    return method


def _default_order(method: str, order: Any) -> int:
    if order is None:
        if method == "carlson":
            order = get_default("approx.carlson_order")
        elif method == "crone":
            order = 2 * get_default("approx.order") + 1
        else:
            order = get_default("approx.order")
    minimum = 1 if method in ("crone", "carlson", "matsuda") else 0
    return _check_int(order, "order", minimum)


def _check_options(method: str, options: dict[str, Any]) -> dict[str, Any]:
    unknown = set(options) - _OPTIONS[method]
    if unknown:
        raise TypeError(
            f"unknown option(s) {sorted(unknown)} for method {method!r}; "
            f"allowed: {sorted(_OPTIONS[method])}"
        )
    out = dict(options)
    for key in ("b", "d", "gain_at", "omega_c"):
        if key in out and out[key] is not None:
            out[key] = _check_positive(out[key], key)
    if "max_denominator" in out and out["max_denominator"] is not None:
        out["max_denominator"] = _check_int(out["max_denominator"], "max_denominator", 1)
    return out


def _power_zpk(
    method: str, alpha: float, band: tuple[float, float], order: int, options: dict
) -> _Zpk:
    """Approximation of ``s^alpha`` (integer part exact)."""
    spec = _METHODS[method]
    n, r = spec.split(alpha)
    out = _integer_power(n)
    if r != 0.0:
        frac = spec.frac(r, band, order, **options)
        _check_stable_minphase(frac, f"{method}(alpha={alpha})")
        out = _cancel_origin(out * frac)
    return out


def _cancel_origin(z: _Zpk) -> _Zpk:
    """Cancel exact zeros at the origin against exact poles at the origin."""
    nz0 = int(np.sum(z.zeros == 0))
    np0 = int(np.sum(z.poles == 0))
    common = min(nz0, np0)
    if common == 0:
        return z
    zeros = np.concatenate([z.zeros[z.zeros != 0], np.zeros(nz0 - common)])
    poles = np.concatenate([z.poles[z.poles != 0], np.zeros(np0 - common)])
    return _zpk(zeros, poles, z.gain)


def _single(method: str, alpha: Any, band: Any, order: Any, options: dict) -> Any:
    alpha = _check_real(alpha, "alpha")
    band = _check_band(band)
    order = _default_order(method, order)
    options = _check_options(method, options)
    _check_degree(method, order, [alpha], f"{method}(alpha={alpha:g})", "alpha")
    H = _to_tf(_power_zpk(method, alpha, band, order, options))
    H.fotf_info = ApproximationInfo(method, band, order, None, options)
    return H


# ---------------------------------------------------------------- public, s^alpha
def oustaloup(
    alpha: float, band: tuple[float, float] | None = None, order: int | None = None
) -> control.TransferFunction:
    r"""Oustaloup's recursive approximation of ``s^alpha``.

    With ``alpha = n + r``, ``n = trunc(alpha)``, ``r`` in ``(-1, 1)``:

    .. math::

        s^\alpha \approx s^n\, \omega_h^r \prod_{k=-N}^{N} \frac{s + \omega'_k}{s + \omega_k},
        \quad
        \omega'_k = \omega_b \left(\frac{\omega_h}{\omega_b}\right)^{\frac{k + N + (1-r)/2}{2N+1}},
        \quad
        \omega_k = \omega_b \left(\frac{\omega_h}{\omega_b}\right)^{\frac{k + N + (1+r)/2}{2N+1}}

    (the FOMCON ``oustafod`` convention: ``order = N`` gives ``2N + 1`` pole/zero
    pairs). Poles and zeros are real and interlaced in the band, so the result is
    stable and minimum phase for every ``alpha``.

    Parameters
    ----------
    alpha : float
        Order of the operator (any real number).
    band : (float, float), optional
        Approximation band ``(omega_b, omega_h)`` in rad/s; default
        ``fotf.config`` ``"approx.band"``.
    order : int, optional
        ``N >= 0``; default ``"approx.order"``.

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Notes
    -----
    A. Oustaloup, F. Levron, B. Mathieu, F. M. Nanot, "Frequency-band complex
    noninteger differentiator: characterization and synthesis", IEEE Trans. Circuits
    and Systems I, 47(1), 25-39, 2000.

    Examples
    --------
    >>> import numpy as np
    >>> import fotf
    >>> H = fotf.oustaloup(0.5, band=(1e-3, 1e3), order=5)
    >>> len(H.poles())
    11
    >>> bool(abs(abs(H(1j)) - 1.0) < 1e-2)
    True
    """
    return _single("oustaloup", alpha, band, order, {})


def refined_oustaloup(
    alpha: float,
    band: tuple[float, float] | None = None,
    order: int | None = None,
    b: float = 10.0,
    d: float = 9.0,
) -> control.TransferFunction:
    r"""Xue-Zhao-Chen refined Oustaloup approximation of ``s^alpha``.

    For a fractional part ``r`` in ``(0, 1)``:

    .. math::

        s^r \approx \left(\frac{d\,\omega_h}{b}\right)^r
        \frac{d s^2 + b \omega_h s}{d (1-r) s^2 + b \omega_h s + d r}
        \prod_{k=-N}^{N} \frac{s + \omega'_k}{s + \omega_k}

    with Oustaloup's corner frequencies (see :func:`oustaloup`), as implemented in
    FOMCON's ``new_fod``. The quadratic factor is stable only for ``r`` in
    ``(0, 1)``, so ``alpha`` is split as ``n + r`` with ``n = floor(alpha)``: for
    ``alpha`` in ``(-1, 0)`` the zero at the origin of the factor cancels the exact
    integrator ``1/s``, so the result is stable and minimum phase for every
    ``alpha``; for ``alpha > 0`` the factor's zero at ``s = 0`` remains (the
    approximation tends to 0 at DC, as ``s^alpha`` does).

    As published (and as in FOMCON's ``new_fod``), the gain ``(d omega_h/b)^r``
    leaves a mid-band bias: inside the band ``H(j omega) ~ (d/b)^r (j omega)^r``,
    i.e. ``20 r log10(d/b)`` dB (-0.46 dB for ``r = 0.5`` and the default ``b, d``);
    the phase is the part the method improves near the band edges.

    Parameters
    ----------
    alpha : float
        Order of the operator (any real number).
    band : (float, float), optional
        Band ``(omega_b, omega_h)`` in rad/s; default ``"approx.band"``.
    order : int, optional
        ``N >= 0`` (``2N + 1`` Oustaloup pairs plus the quadratic factor); default
        ``"approx.order"``.
    b, d : float, optional
        Positive weights of the method (defaults 10 and 9, as recommended by the
        authors).

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Notes
    -----
    D. Xue, C. Zhao, Y. Q. Chen, "A modified approximation method of fractional
    order system", Proc. IEEE Int. Conf. Mechatronics and Automation (ICMA),
    1043-1048, 2006.

    Examples
    --------
    >>> import fotf
    >>> import numpy as np
    >>> H = fotf.refined_oustaloup(0.5, band=(1e-3, 1e3), order=5)
    >>> round(float(np.angle(H(1j), deg=True)), 1)      # exact: 45 degrees
    45.0
    >>> round(float(abs(H(1j)) ** 2), 3)                # mid-band bias (d/b)^(2r)
    0.9
    """
    return _single("refined_oustaloup", alpha, band, order, {"b": b, "d": d})


def crone(
    alpha: float,
    band: tuple[float, float] | None = None,
    order: int | None = None,
    gain_at: float = 1.0,
) -> control.TransferFunction:
    r"""CRONE recursive approximation of ``s^alpha`` (Ninteger ``crone1``).

    With ``alpha = n + r`` (``n = trunc(alpha)``) and ``order = M`` pole/zero pairs,
    ``a = (omega_h/omega_l)^(r/M)``, ``eta = (omega_h/omega_l)^((1-r)/M)``:
    ``omega_z1 = omega_l sqrt(eta)``, ``omega_pi = a omega_zi``,
    ``omega_z(i+1) = eta omega_pi``, and the gain makes ``|H(j gain_at)|`` equal to
    ``gain_at^alpha`` exactly.

    Relation to :func:`oustaloup`: the corner frequencies are
    ``omega_l (omega_h/omega_l)^((i - 1 + (1 -+ r)/2)/M)``, so ``crone(alpha, band,
    2N + 1)`` has exactly the poles and zeros of ``oustaloup(alpha, band, N)``; the
    two differ only by a constant gain factor (Oustaloup fixes the gain
    ``omega_h^r``, CRONE matches the magnitude at `gain_at`). CRONE also allows an
    even number of pairs.

    Parameters
    ----------
    alpha : float
        Order of the operator (any real number).
    band : (float, float), optional
        Band ``(omega_l, omega_h)`` in rad/s; default ``"approx.band"``.
    order : int, optional
        Number ``M >= 1`` of pole/zero pairs; default ``2 * "approx.order" + 1``
        (the same pole/zero set as the default :func:`oustaloup`).
    gain_at : float, optional
        Frequency (rad/s) where the magnitude is made exact (default 1).

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Notes
    -----
    A. Oustaloup, "La commande CRONE", Hermes, 1991; D. Valerio, J. Sa da Costa,
    "Ninteger: a non-integer control toolbox for MatLab", Proc. 1st IFAC Workshop
    on Fractional Differentiation and its Applications, 2004.

    Examples
    --------
    >>> import fotf
    >>> H = fotf.crone(0.5, (1e-2, 1e2), 7, gain_at=3.0)
    >>> bool(abs(abs(H(3j)) - 3.0**0.5) < 1e-12)
    True
    """
    return _single("crone", alpha, band, order, {"gain_at": gain_at})


def matsuda(
    alpha: float, band: tuple[float, float] | None = None, order: int | None = None
) -> control.TransferFunction:
    r"""Matsuda-Fujii continued-fraction approximation of ``s^alpha``.

    ``|(j omega)^r| = omega^r`` is interpolated at ``2M + 1`` logarithmically spaced
    points ``omega_0 .. omega_2M`` of the band by Thiele's continued fraction

    .. math::

        H(s) = a_0 + \cfrac{s - \omega_0}{a_1 + \cfrac{s - \omega_1}{a_2 + \cdots}},
        \qquad a_k = v_k(\omega_k),\;
        v_{k+1}(\omega) = \frac{\omega - \omega_k}{v_k(\omega) - v_k(\omega_k)}

    (inverse differences, ``v_0 = omega^r``), which is an ``[M/M]`` rational
    function of ``s``. The fraction is evaluated in the scaled variable
    ``s / sqrt(omega_l omega_h)``. The integer part of ``alpha`` (``trunc``) is
    exact, and a negative fractional part is the reciprocal of the approximation
    of ``-r``.

    Parameters
    ----------
    alpha : float
        Order of the operator (any real number).
    band : (float, float), optional
        Band in rad/s; default ``"approx.band"``.
    order : int, optional
        Degree ``M >= 1`` of numerator and denominator; default ``"approx.order"``.

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Notes
    -----
    K. Matsuda, H. Fujii, "H-infinity optimized wave-absorbing control: analytical
    and experimental results", J. Guidance, Control, and Dynamics, 16(6),
    1146-1153, 1993.

    Examples
    --------
    >>> import fotf
    >>> H = fotf.matsuda(0.5, (1e-2, 1e2), 4)
    >>> bool(abs(H(1.0) - 1.0) < 1e-12)      # s = 1 is an interpolation point
    True
    """
    return _single("matsuda", alpha, band, order, {})


def carlson(
    alpha: float,
    order: int | None = None,
    omega_c: float = 1.0,
    max_denominator: int | None = None,
) -> control.TransferFunction:
    r"""Carlson's Newton-iteration approximation of ``s^alpha`` (rational alpha).

    For a fractional part ``r = 1/M`` the iteration

    .. math::

        H_{k+1} = H_k \frac{(M-1) H_k^M + (M+1) x}{(M+1) H_k^M + (M-1) x},
        \qquad H_0 = 1, \quad x = s/\omega_c

    converges to ``x^(1/M)``; ``order`` is the number of iterations (the degree
    multiplies by ``M + 1`` at each). For ``r = p/M`` (reduced, ``p > 1``) the
    result is ``(H^{(1/M)})^p`` (the root approximation raised to the power
    ``p``: stable and minimum phase, but with repeated poles and degree ``p`` times
    larger). A negative ``r`` gives the reciprocal. ``omega_c`` centres the
    approximation (it is exact at ``s = omega_c``).

    Parameters
    ----------
    alpha : float
        Order; its fractional part must be ``+-p/M`` with ``M <= max_denominator``.
    order : int, optional
        Number of iterations ``>= 1``; default ``"approx.carlson_order"`` (2).
    omega_c : float, optional
        Centre frequency in rad/s (default 1).
    max_denominator : int, optional
        Largest accepted ``M``; default ``"approx.carlson_max_denominator"`` (8).

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Raises
    ------
    ValueError
        If the fractional part of `alpha` is not (to 1e-9) a fraction ``p/M`` with
        ``M <= max_denominator`` (e.g. an irrational order), or the degree would
        exceed ``"approx.max_degree"`` (200; also for ``|alpha| > 200``).

    Notes
    -----
    G. E. Carlson, C. A. Halijak, "Approximation of fractional capacitors (1/s)^(1/n)
    by a regular Newton process", IEEE Trans. Circuit Theory, 11(2), 210-213, 1964.

    Examples
    --------
    >>> import fotf
    >>> H = fotf.carlson(0.5, order=1)      # (3 s + 1) / (s + 3)
    >>> [round(float(p.real), 12) for p in H.poles()]
    [-3.0]
    """
    omega_c = _check_positive(omega_c, "omega_c")
    band = (omega_c, omega_c * 4.0)  # unused by the method; keeps the common checks
    options = {"omega_c": omega_c, "max_denominator": max_denominator}
    H = _single("carlson", alpha, band, order, options)
    H.fotf_info = ApproximationInfo("carlson", None, H.fotf_info.order, None, options)
    return H


# ------------------------------------------------------------------ whole systems
@dataclass(frozen=True)
class ApproximationInfo:
    """How an approximation was made (attached as ``H.fotf_info``).

    Parameters
    ----------
    method : str
        Name of the method.
    band : (float, float) or None
        Approximation band in rad/s (``None`` for :func:`carlson`).
    order : int
        Order parameter of the method.
    pade_order : int or None
        Order of the Pade approximation of the delay (``None`` if no delay).
    options : dict
        Method-specific options.

    Examples
    --------
    >>> import fotf
    >>> fotf.oustaloup(0.5, (1e-2, 1e2), 3).fotf_info.band
    (0.01, 100.0)
    """

    method: str
    band: tuple[float, float] | None
    order: int
    pade_order: int | None = None
    options: dict = field(default_factory=dict)


def _side(
    coef: NDArray, orders: NDArray, kernel: Callable[[float], _Zpk], split, wc: float
) -> tuple[int, NDArray, dict[float, NDArray]]:
    """One side (numerator or denominator) of G in x = s/wc.

    Returns ``(e, P, D)`` such that the side equals ``x^e P(x) / prod_r D[r](x)``
    where ``D[r]`` are the monic pole polynomials' roots (in x) of each distinct
    fractional power.
    """
    terms = []
    dens: dict[float, NDArray] = {}
    fracs: dict[float, _Zpk] = {}
    for c, o in zip(coef, orders, strict=True):
        n, r = split(float(o))
        if r != 0.0 and r not in fracs:
            f = kernel(r)
            fracs[r] = f
        terms.append((float(c), n, r))
    # scaled forms of the fractional powers: gain_x * prod(x - z/wc) / prod(x - p/wc)
    scaled = {}
    for r, f in fracs.items():
        z0 = f.zeros[f.zeros == 0].size - f.poles[f.poles == 0].size
        zz = f.zeros[f.zeros != 0] / wc
        pp = f.poles[f.poles != 0] / wc
        gain_x = f.gain * wc ** (f.zeros.size - f.poles.size)
        scaled[r] = (gain_x, zz, pp, z0)
        dens[r] = pp
    shifts = [n + (scaled[r][3] if r != 0.0 else 0) for _, n, r in terms]
    e = min(shifts)
    total = np.zeros(1)
    for (c, _n, r), shift in zip(terms, shifts, strict=True):
        poly = np.array([c * (wc**_n)])
        if r != 0.0:
            gain_x, zz, _pp, _ = scaled[r]
            poly = poly * gain_x
            poly = np.polymul(poly, np.real(np.poly(zz)) if zz.size else [1.0])
        for r2, pp2 in dens.items():
            if r2 != r:
                poly = np.polymul(poly, np.real(np.poly(pp2)))
        poly = np.polymul(poly, np.r_[1.0, np.zeros(shift - e)])
        total = np.polyadd(total, poly)
    return e, total, dens


def _fotf_zpk(
    G: FOTF, method: str, band: tuple[float, float], order: int, pade_order: int, options: dict
) -> _Zpk:
    """ZPK of the approximation of a whole FOTF (delay by Pade)."""
    spec = _METHODS[method]
    wc = options.get("omega_c") or math.sqrt(band[0] * band[1])
    cache: dict[float, _Zpk] = {}

    def kernel(r: float) -> _Zpk:
        if r not in cache:
            f = spec.frac(r, band, order, **options)
            _check_stable_minphase(f, f"{method}(alpha={r})")
            cache[r] = f
        return cache[r]

    if G.is_zero():
        return _zpk((), (), 0.0)
    en, pn, dn = _side(G.num, G.num_orders, kernel, spec.split, wc)
    ed, pd, dd = _side(G.den, G.den_orders, kernel, spec.split, wc)
    pn, pd = np.trim_zeros(pn, "f"), np.trim_zeros(pd, "f")
    if pd.size == 0:
        raise ArithmeticError("approximate: the approximated denominator vanished")
    if pn.size == 0:
        return _zpk((), (), 0.0)
    zeros_x = [_real_poly_roots(pn, "approximate numerator")]
    poles_x = [_real_poly_roots(pd, "approximate denominator")]
    for r, pp in dd.items():  # denominator powers' poles become zeros of G ...
        if r not in dn:
            zeros_x.append(pp)
    for r, pp in dn.items():  # ... and numerator powers' poles become poles of G
        if r not in dd:
            poles_x.append(pp)
    m = en - ed
    zx = np.concatenate(zeros_x + [np.zeros(max(m, 0))])
    px = np.concatenate(poles_x + [np.zeros(max(-m, 0))])
    # k_x prod(x - zx)/prod(x - px) with x = s/wc
    k = pn[0] / pd[0] * wc ** (px.size - zx.size)
    out = _cancel_origin(_zpk(zx * wc, px * wc, k))
    if G.delay > 0 and pade_order > 0:
        out = out * _pade_zpk(G.delay, pade_order)
    return out


def _pade_zpk(delay: float, pade_order: int) -> _Zpk:
    num, den = control.pade(delay, pade_order)
    num, den = np.asarray(num, float), np.asarray(den, float)
    return _zpk(
        _real_poly_roots(num, "pade numerator"),
        _real_poly_roots(den, "pade denominator"),
        num[0] / den[0],
    )


def _prepare(
    G: Any, method: Any, band: Any, order: Any, pade_order: Any, options: dict
) -> tuple[FOTF, str, tuple[float, float], int, int, dict]:
    G = as_fotf(G, "G")
    method = _check_method(method)
    if method == "carlson" and "omega_c" in options and options["omega_c"] is not None:
        wc = _check_positive(options["omega_c"], "omega_c")
        band = (wc, 4 * wc) if band is None else band
    band = _check_band(band)
    order = _default_order(method, order)
    pade_order = _check_int(get_default("approx.pade_order", pade_order), "pade_order", 0)
    options = _check_options(method, options)
    _check_degree(
        method, order, np.concatenate([G.num_orders, G.den_orders]), f"approximate({method})",
        "G",
    )
    return G, method, band, order, pade_order, options


def approximate(
    G: Any,
    method: str | None = None,
    band: tuple[float, float] | None = None,
    order: int | None = None,
    pade_order: int | None = None,
    **options: Any,
) -> control.TransferFunction:
    r"""Replace every fractional power of `G` by a rational approximation.

    Each distinct fractional power ``s^r`` of `G` is approximated once (see the
    method functions); the integer parts stay exact. With ``x = s / omega_c``
    (``omega_c = sqrt(omega_b omega_h)``) the numerator and the denominator are
    sums ``sum_k c_k x^{n_k} F_{r_k}(x)``; each is put over the product of the
    pole polynomials of its distinct powers, and only the two resulting sums are
    solved for roots. Poles of the powers are known in closed form and are never
    recomputed; a power present on both sides cancels exactly. A delay is replaced
    by a Pade approximation of order `pade_order` (python-control's
    TransferFunction cannot carry a delay).

    Conditioning: the root finder sees polynomials of degree up to the sum of the
    degrees of the distinct powers (``2N + 1`` each for Oustaloup) whose roots span
    the band, symmetric about 1 in the scaled variable. The result matches the
    composition of the power approximations to about ``1e-12`` relative up to
    degree 79 (seven distinct powers, six decades; tested to ``1e-9``); extremely
    wide bands or many more powers eventually lose digits. Approximating on a
    commensurate base would not help: the sums have the same degree.

    Parameters
    ----------
    G : FOTF or FOPID
        The system (anything with ``to_fotf()`` is converted first).
    method : {"oustaloup", "refined_oustaloup", "crone", "matsuda", "carlson"}, optional
        Default ``"approx.method"``.
    band : (float, float), optional
        Approximation band in rad/s; default ``"approx.band"``. For ``"carlson"``
        the centre frequency defaults to the band's geometric centre.
    order : int, optional
        Order parameter of the method (see each function); default from
        ``fotf.config``.
    pade_order : int, optional
        Order of the Pade approximation of the delay; default ``"approx.pade_order"``
        (5). ``0`` drops the delay.
    **options
        Method options: ``b``, ``d`` (refined Oustaloup), ``gain_at`` (CRONE),
        ``omega_c``, ``max_denominator`` (Carlson).

    Returns
    -------
    control.TransferFunction
        Continuous-time approximation; ``.fotf_info`` holds an
        :class:`ApproximationInfo`.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import FOTF, approximate
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0])      # 1 / (s^1.5 + 1)
    >>> H = approximate(G, band=(1e-3, 1e3), order=5)
    >>> bool(abs(H(1j) / G(1j) - 1) < 1e-2)
    True
    """
    G, method, band, order, pade_order, options = _prepare(
        G, method, band, order, pade_order, options
    )
    H = _to_tf(_fotf_zpk(G, method, band, order, pade_order, options))
    H.fotf_info = ApproximationInfo(
        method, band, order, pade_order if G.delay > 0 else None, options
    )
    return H


# ------------------------------------------------------------------- state space
def _sections(z: _Zpk) -> list[tuple[NDArray, NDArray]]:
    """Group poles into first/second-order sections and assign zeros to them."""
    poles = _symmetrise(z.poles)
    zeros = _symmetrise(z.zeros)
    if zeros.size > poles.size:
        raise ValueError(
            f"to_ss: the approximation is improper ({zeros.size} zeros, {poles.size} "
            "poles); a StateSpace needs a proper system"
        )
    groups: list[list[complex]] = [[p, np.conj(p)] for p in poles[poles.imag > 0]]
    real = np.sort(poles[poles.imag == 0].real)[::-1]  # slowest first
    for i in range(0, real.size - 1, 2):
        groups.append([complex(real[i]), complex(real[i + 1])])
    if real.size % 2:
        groups.append([complex(real[-1])])
    freq = np.array([_log_freq(g) for g in groups])
    assigned: list[list[complex]] = [[] for _ in groups]

    def place(units: list[complex], size: int) -> None:
        f = _log_freq(units)
        free = [i for i, g in enumerate(groups) if len(g) - len(assigned[i]) >= size]
        best = min(free, key=lambda i: abs(freq[i] - f))
        assigned[best].extend(units)

    for zc in zeros[zeros.imag > 0]:
        place([zc, np.conj(zc)], 2)
    for zr in sorted(zeros[zeros.imag == 0].real, key=lambda v: abs(v)):
        place([complex(zr)], 1)
    order = np.argsort(freq)
    return [(np.array(groups[i]), np.array(assigned[i], dtype=complex)) for i in order]


def _log_freq(roots: Any) -> float:
    """Log of the geometric-mean magnitude of the non-zero roots (0 if none)."""
    mag = np.abs(np.asarray(roots, dtype=complex))
    mag = mag[mag > 0]
    return float(np.mean(np.log(mag))) if mag.size else 0.0


def _section_ss(poles: NDArray, zeros: NDArray, gain: float):
    """Realise ``gain * prod(s - zeros)/prod(s - poles)`` (1 or 2 poles), balanced."""
    num = gain * np.real(np.poly(zeros)) if zeros.size else np.array([gain])
    if poles.size == 1:
        p = poles[0].real
        num = np.r_[np.zeros(2 - num.size), num]  # b1 s + b0
        d = num[0]
        c = num[1] + d * p  # residue at p
        A, B, C = np.array([[p]]), np.array([[1.0]]), np.array([[c]])
    else:
        num = np.r_[np.zeros(3 - num.size), num]  # b2 s^2 + b1 s + b0
        d = num[0]
        a1 = -np.real(poles[0] + poles[1])
        a0 = np.real(poles[0] * poles[1])
        c1 = num[1] - d * a1
        c0 = num[2] - d * a0
        if poles[0].imag != 0:  # modal real form for sigma +- j omega
            sig, om = poles[0].real, abs(poles[0].imag)
            A = np.array([[sig, om], [-om, sig]])
            B = np.array([[0.0], [1.0]])
            C = np.array([[(c0 + c1 * sig) / om, c1]])
        else:  # cascade of two real first-order blocks
            p1, p2 = poles[0].real, poles[1].real
            g = math.sqrt(abs(p1 * p2)) or 1.0  # coupling that keeps both states alike
            A = np.array([[p1, 0.0], [g, p2]])
            B = np.array([[1.0], [0.0]])
            C = np.array([[c1, (c0 + c1 * p2) / g]])
    # balance the section: ||B|| = ||C||
    nb, nc = np.linalg.norm(B), np.linalg.norm(C)
    if nb > 0 and nc > 0:
        t = math.sqrt(nc / nb)
        B, C = B * t, C / t
    return A, B, C, np.array([[d]])


def _zpk_to_ss(z: _Zpk) -> control.StateSpace:
    """Cascade of first/second-order sections (block lower-triangular A)."""
    secs = _sections(z)
    if not secs:
        return control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[z.gain]], dt=0)
    # give each section unit magnitude at its natural frequency; spread the rest
    gains = []
    for poles, zeros in secs:
        w = math.exp(_log_freq(poles))
        mag = abs(_zpk(zeros, poles, 1.0)(np.array([1j * w]))[0])
        gains.append(1.0 / mag if np.isfinite(mag) and mag > 0 else 1.0)
    rest = z.gain / np.prod(gains)
    spread = abs(rest) ** (1.0 / len(secs))
    gains = [g * spread for g in gains]
    gains[0] *= math.copysign(1.0, rest)
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for (poles, zeros), g in zip(secs, gains, strict=True):
        a, b, c, d = _section_ss(poles, zeros, g)
        n, k = A.shape[0], a.shape[0]
        # series: previous output y = C x + D u feeds this section's input
        A = np.block([[A, np.zeros((n, k))], [b @ C, a]])
        B = np.vstack([B, b @ D])
        C = np.hstack([d @ C, c])
        D = d @ D
    return control.ss(A, B, C, D, dt=0)


def to_ss(
    G: Any,
    method: str | None = None,
    band: tuple[float, float] | None = None,
    order: int | None = None,
    pade_order: int | None = None,
    **options: Any,
) -> control.StateSpace:
    """Approximate `G` as a well-conditioned StateSpace (cascade of sections).

    The approximation is that of :func:`approximate`; its poles are grouped into
    first-order sections (real poles, paired into second-order blocks) and
    second-order sections (complex pairs, in real modal form ``[[sigma, omega],
    [-omega, sigma]]``), each zero is assigned to the section closest in frequency,
    each section is balanced (``|B| = |C|``) and scaled to unit gain at its natural
    frequency, and the sections are connected in series. ``A`` is block
    lower-triangular with the poles on its diagonal blocks, so its eigenvalues are
    the poles to working precision - unlike a companion form of the degree-40
    polynomial, whose eigenvalues can be wrong in the leading digits.

    Parameters
    ----------
    G : FOTF or FOPID
        The system; the approximation must be proper.
    method : str, optional
        See :func:`approximate`.
    band : (float, float), optional
        See :func:`approximate`.
    order : int, optional
        See :func:`approximate`.
    pade_order : int, optional
        See :func:`approximate`.
    **options
        See :func:`approximate`.

    Returns
    -------
    control.StateSpace
        Continuous-time realisation.

    Raises
    ------
    ValueError
        If the approximation is improper (more zeros than poles).

    Examples
    --------
    >>> from fotf import FOTF, to_ss
    >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.0])
    >>> S = to_ss(G, band=(1e-3, 1e3), order=5)
    >>> S.nstates
    12
    """
    G, method, band, order, pade_order, options = _prepare(
        G, method, band, order, pade_order, options
    )
    return _zpk_to_ss(_fotf_zpk(G, method, band, order, pade_order, options))


# ------------------------------------------------------------------------ errors
@dataclass(frozen=True)
class ApproximationErrorData:
    """Error of an approximation against the exact frequency response.

    Parameters
    ----------
    omega : ndarray
        Frequencies (rad/s) where the error was evaluated.
    mag_error_db : ndarray
        ``20 log10 |H / G|`` at `omega`.
    phase_error_deg : ndarray
        ``angle(H / G)`` in degrees, in ``(-180, 180]``.
    band : (float, float)
        The band that was checked.

    Attributes
    ----------
    max_mag_error_db : float
        Largest ``|mag_error_db|``.
    max_phase_error_deg : float
        Largest ``|phase_error_deg|``.
    omega_mag : float
        Frequency of the largest magnitude error.
    omega_phase : float
        Frequency of the largest phase error.

    Examples
    --------
    >>> import fotf
    >>> G = fotf.FOTF([1.0], [0.5], [1.0], [0.0])
    >>> err = fotf.approximation_error(G, fotf.oustaloup(0.5, (1e-3, 1e3), 5))
    >>> err.band
    (0.001, 1000.0)
    """

    omega: NDArray[np.float64]
    mag_error_db: NDArray[np.float64]
    phase_error_deg: NDArray[np.float64]
    band: tuple[float, float]

    @property
    def max_mag_error_db(self) -> float:
        """Largest absolute magnitude error in dB."""
        return float(np.max(np.abs(self.mag_error_db)))

    @property
    def max_phase_error_deg(self) -> float:
        """Largest absolute phase error in degrees."""
        return float(np.max(np.abs(self.phase_error_deg)))

    @property
    def omega_mag(self) -> float:
        """Frequency (rad/s) of the largest magnitude error."""
        return float(self.omega[np.argmax(np.abs(self.mag_error_db))])

    @property
    def omega_phase(self) -> float:
        """Frequency (rad/s) of the largest phase error."""
        return float(self.omega[np.argmax(np.abs(self.phase_error_deg))])


def approximation_error(
    G: Any,
    H: Any,
    band: tuple[float, float] | None = None,
    omega: ArrayLike | None = None,
    omega_num: int | None = None,
) -> ApproximationErrorData:
    """Magnitude (dB) and phase (deg) error of `H` against the exact `G`.

    Parameters
    ----------
    G : FOTF or FOPID or callable
        Exact system: ``G(s)`` evaluates the exact response at complex ``s``.
    H : control.LTI
        SISO approximation (continuous or discrete; discrete systems are evaluated
        on ``z = exp(j omega dt)``, at frequencies up to Nyquist ``pi / dt``).
    band : (float, float), optional
        Band to check; default the band stored in ``H.fotf_info`` (set by the
        approximation functions of this module); required otherwise.
    omega : array_like, optional
        Explicit frequencies (rad/s); overrides `band`.
    omega_num : int, optional
        Number of log-spaced points in the band; default ``"freq.omega_num"``.

    Returns
    -------
    ApproximationErrorData
        Error arrays, maxima and the worst frequencies.

    Raises
    ------
    ValueError
        If no band is given and `H` carries none, a frequency of a discrete `H`
        exceeds Nyquist, or the exact response is not finite in the band.
    TypeError
        If `H` is not a SISO python-control system.

    Examples
    --------
    >>> import fotf
    >>> G = fotf.FOTF([1.0], [0.5], [1.0], [0.0])
    >>> err = fotf.approximation_error(G, fotf.oustaloup(0.5, (1e-3, 1e3), 5),
    ...                                band=(1e-2, 1e2))
    >>> bool(err.max_mag_error_db < 0.1 and err.max_phase_error_deg < 3.0)
    True
    """
    G = as_fotf(G, "G")
    if not hasattr(H, "frequency_response"):
        raise TypeError(f"H must be a python-control LTI system, got {type(H)}")
    if (getattr(H, "ninputs", 1), getattr(H, "noutputs", 1)) != (1, 1):
        raise TypeError(
            f"H must be SISO (1 input, 1 output), got {H.ninputs} inputs and "
            f"{H.noutputs} outputs"
        )
    if omega is not None:
        w = np.asarray(omega, dtype=float).ravel()
        if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must hold finite positive frequencies, got {omega!r}")
        band = (float(w.min()), float(w.max()))
    else:
        if band is None:
            info = getattr(H, "fotf_info", None)
            band = getattr(info, "band", None)
            if band is None:
                raise ValueError("band is required: H carries no approximation band (fotf_info)")
        lo, hi = _check_band(band)
        band = (lo, hi)
        num = _check_int(get_default("freq.omega_num", omega_num), "omega_num", 2)
        w = np.geomspace(lo, hi, num)
    dt = getattr(H, "dt", 0)
    if dt not in (None, 0, True) and w.max() > math.pi / dt * (1 + 1e-12):
        raise ValueError(
            f"frequencies must not exceed the Nyquist frequency pi/dt = {math.pi / dt:g} "
            f"rad/s of the discrete H (dt={dt}), got up to {w.max():g}"
        )
    exact = np.asarray(G(1j * w), dtype=complex)
    approx = np.asarray(H.frequency_response(w).complex, dtype=complex).ravel()
    if not np.all(np.isfinite(exact)) or np.any(exact == 0):
        raise ValueError("the exact response is zero or not finite at some frequency")
    ratio = approx / exact
    with np.errstate(divide="ignore"):
        mag = 20 * np.log10(np.abs(ratio))
    return ApproximationErrorData(w, mag, np.degrees(np.angle(ratio)), band)
