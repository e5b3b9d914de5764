"""``fotf.disk_margins``: python-control's SISO disk margins on the exact response."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .margins import _as_fotf, hinf_norm

__all__ = ["disk_margins"]


def _gain_phase(alpha: NDArray[np.float64], skew: float) -> tuple[NDArray, NDArray]:
    """Disk-based gain (dB) and phase (deg) margins of disk margins `alpha`."""
    with np.errstate(divide="ignore", invalid="ignore"):
        g_min = (1 - 0.5 * alpha * (1 - skew)) / (1 + 0.5 * alpha * (1 + skew))
        g_max = (1 + 0.5 * alpha * (1 - skew)) / (1 - 0.5 * alpha * (1 + skew))
        dgm = 20 * np.log10(np.minimum(1 / g_min, g_max))
        dgm = np.where(np.isnan(dgm), np.inf, dgm)
        c = (1 + g_min * g_max) / (g_min + g_max)
        dpm = np.where(np.abs(c) >= 1.0, np.inf, np.degrees(np.arccos(np.clip(c, -1, 1))))
        dpm = np.where(np.isnan(c) & ~np.isinf(g_max), np.inf, dpm)
        dpm = np.where(np.isinf(g_max), 90.0, dpm)
    return dgm, dpm


def disk_margins(
    L: Any, omega: ArrayLike | None = None, skew: float = 0.0, returnall: bool = False
) -> tuple[Any, Any, Any]:
    """Disk-based stability margins of a SISO loop, as :func:`control.disk_margins`.

    With ``S = 1/(1 + L)`` the disk margin at ``omega`` is
    ``alpha = 1 / |S + (skew - 1)/2|`` (J. Seiler, A. Packard, P. Gahinet, "An
    introduction to disk margins", IEEE Control Systems Magazine 40(5), 78-95,
    2020); the gain (dB) and phase (deg) margins follow from the real-axis
    intercepts of the disk, with python-control's formulas. The worst case over all
    frequencies (``returnall=False``, `omega` not given) is the exact supremum,
    ``1 / ||S + (skew - 1)/2||_inf`` by :func:`fotf.hinf_norm`, not a grid minimum.

    Parameters
    ----------
    L : FOTF, control.TransferFunction, control.StateSpace or float
        SISO loop transfer function (a delay included).
    omega : array_like, optional
        Frequencies (rad/s); required for ``returnall=True``. With
        ``returnall=False`` the worst case on these points (python-control's
        rule) instead of the exact supremum.
    skew : float, optional
        ``0`` balanced (``S - T``), ``1`` the ``S``-based disk (the distance to
        ``-1``), ``-1`` the ``T``-based one.
    returnall : bool, optional
        Return the margins at every frequency of `omega`.

    Returns
    -------
    DM, DGM, DPM : float or ndarray
        Disk margin, disk-based gain margin (dB) and phase margin (deg).

    Raises
    ------
    ValueError
        If ``returnall`` is set without `omega`, or `omega` holds non-positive or
        non-finite values.

    Examples
    --------
    >>> import fotf
    >>> DM, DGM, DPM = fotf.disk_margins(fotf.fotf("25/(s^3 + 10*s^2 + 10*s + 10)"))
    >>> round(DM, 4), round(DGM, 3), round(DPM, 2)
    (0.4581, 4.051, 25.8)
    """
    G = _as_fotf(L, "L")
    skew = float(skew)
    if not math.isfinite(skew):
        raise ValueError(f"skew must be a finite number, got {skew!r}")
    ST = 1 / (1 + G) + 0.5 * (skew - 1)
    if omega is not None:
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must hold finite frequencies > 0, got {omega!r}")
        with np.errstate(divide="ignore"):
            alpha = 1.0 / np.abs(np.asarray(ST(1j * w), dtype=complex))
        dgm, dpm = _gain_phase(alpha, skew)
        if returnall:
            return alpha, dgm, dpm
        return float(np.min(alpha)), float(np.min(dgm)), float(np.min(dpm))
    if returnall:
        raise ValueError("returnall=True needs omega, the frequencies to report")
    peak, _ = hinf_norm(ST)
    alpha = np.array([0.0 if math.isinf(peak) else 1.0 / peak])
    dgm, dpm = _gain_phase(alpha, skew)
    return float(alpha[0]), float(dgm[0]), float(dpm[0])
