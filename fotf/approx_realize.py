"""Well-conditioned state-space realisation of an approximation (cascade of sections)."""

from __future__ import annotations

import math
from typing import Any

import control
import numpy as np
from numpy.typing import NDArray

from .approx_system import _fotf_zpk, _prepare
from .approx_zpk import _symmetrise, _Zpk, _zpk

__all__ = ["to_ss"]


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
