"""Poles, zeros and gain: the one representation every approximation is built in.

A :class:`_Zpk` is ``gain * prod(s - zeros) / prod(s - poles)``. The approximation
modules (:mod:`fotf.approx_methods`, :mod:`fotf.approx_system`,
:mod:`fotf.approx_realize`) compose and realise it; high-order polynomials in ``s``
are formed only where python-control's :class:`control.TransferFunction` needs them.
Also here: the argument checks shared by those modules.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numpy.typing import ArrayLike, NDArray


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
