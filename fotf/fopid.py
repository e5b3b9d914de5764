"""The fractional-order PID controller ``C(s) = kp + ki s^-lam + kd s^mu``."""

from __future__ import annotations

import math
import numbers
from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike

from .approx_system import approximate
from .core import FOTF

__all__ = ["FOPID"]

#: allowed range of the integral and derivative orders
ORDER_RANGE = (0.0, 2.0)


def _gain(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number >= 0, got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{name} must be a finite number >= 0, got {value}")
    return value


def _order(value: Any, name: str) -> float:
    lo, hi = ORDER_RANGE
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number in [{lo:g}, {hi:g}], got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and lo <= value <= hi):
        raise ValueError(f"{name} must be in [{lo:g}, {hi:g}], got {value}")
    return value


def _term(c: float, s: np.ndarray, q: float) -> np.ndarray:
    """``c s^q`` (principal branch, ``c > 0``) with its limit at ``s = 0``: 0, c or inf."""
    out = np.full(s.shape, c, dtype=complex)
    if q == 0:
        return out
    nonzero = s != 0
    out[nonzero] = c * np.exp(q * np.log(s[nonzero]))
    out[~nonzero] = 0.0 if q > 0 else np.inf
    return out


class FOPID:
    r"""Fractional-order PID controller.

    .. math::

        C(s) = k_p + k_i s^{-\lambda} + k_d s^{\mu} F(s),
        \qquad F(s) = \left(\frac{N}{s + N}\right)^{n_f},\;
        n_f = \max(1, \lceil \mu \rceil)

    with ``F = 1`` when ``N`` is ``None`` (no derivative filter).

    The derivative filter generalises the PID's ``kd s N / (s + N)``: the
    fractional derivative acts on the error low-pass filtered by ``n_f`` first-order
    lags. This reduces to the PID filter at ``mu = 1``, keeps the high-frequency
    gain of the derivative term bounded (``kd N^mu`` for ``mu`` = 1 or 2; it rolls
    off as ``omega^(mu - n_f)`` otherwise), and keeps ``C`` a ratio of sums of
    powers of ``s``, so :meth:`to_fotf` is exact and all FOTF tools (stability,
    margins, approximations) apply to the filtered controller too. (The
    alternative ``kd (s N / (s + N))^mu`` is not a sum of powers and is not
    representable as a FOTF.)

    Parameters
    ----------
    kp, ki, kd : float
        Proportional, integral and derivative gains, finite and ``>= 0``.
    lam, mu : float
        Integral and derivative orders in ``[0, 2]`` (``lam = mu = 1`` is the PID).
    N : float, optional
        Derivative filter bandwidth in rad/s (finite, ``> 0``), or ``None``.

    Attributes
    ----------
    kp, ki, kd, lam, mu : float
        The parameters.
    N : float or None
        The derivative filter bandwidth.

    Examples
    --------
    >>> from fotf import FOPID
    >>> C = FOPID(3.0, 0.1, 1.0, 0.1, 0.8)       # the paper's controller
    >>> abs(C(1j) - (3 + 0.1 * (1j) ** -0.1 + (1j) ** 0.8)) < 1e-12
    True
    """

    def __init__(
        self,
        kp: float,
        ki: float,
        kd: float,
        lam: float,
        mu: float,
        N: float | None = None,
    ) -> None:
        self.kp = _gain(kp, "kp")
        self.ki = _gain(ki, "ki")
        self.kd = _gain(kd, "kd")
        self.lam = _order(lam, "lam")
        self.mu = _order(mu, "mu")
        if N is not None:
            if isinstance(N, bool) or not isinstance(N, numbers.Real):
                raise TypeError(f"N must be a positive real number or None, got {N!r}")
            N = float(N)
            if not (math.isfinite(N) and N > 0):
                raise ValueError(f"N must be a finite number > 0 or None, got {N}")
        self.N = N

    @classmethod
    def pid(cls, kp: float, ki: float, kd: float, N: float | None = None) -> FOPID:
        """The integer PID ``kp + ki/s + kd s`` (filtered: ``kd s N/(s + N)``).

        Parameters
        ----------
        kp, ki, kd : float
            Gains, finite and ``>= 0``.
        N : float, optional
            Derivative filter bandwidth (rad/s), or ``None``.

        Returns
        -------
        FOPID
            The controller with ``lam = mu = 1``.

        Examples
        --------
        >>> from fotf import FOPID
        >>> C = FOPID.pid(3.0, 0.1, 1.0, N=100.0)
        >>> abs(C(2j) - (3 + 0.1 / 2j + 2j * 100 / (2j + 100))) < 1e-12
        True
        """
        return cls(kp, ki, kd, 1.0, 1.0, N)

    @property
    def filter_order(self) -> int:
        """Number ``n_f`` of first-order lags of the derivative filter (0 if none)."""
        if self.N is None:
            return 0
        return max(1, math.ceil(self.mu))

    def __repr__(self) -> str:
        return (
            f"FOPID(kp={self.kp!r}, ki={self.ki!r}, kd={self.kd!r}, lam={self.lam!r}, "
            f"mu={self.mu!r}, N={self.N!r})"
        )

    def __call__(self, s: ArrayLike) -> Any:
        """Evaluate ``C(s)`` exactly (principal branch).

        Parameters
        ----------
        s : complex or array_like of complex
            Points of the complex plane; at ``s = 0`` the integral term is
            infinite (``ki > 0``, ``lam > 0``) and the result is ``inf``.

        Returns
        -------
        complex or ndarray of complex
            Same shape as `s`.

        Examples
        --------
        >>> from fotf import FOPID
        >>> abs(FOPID(1.0, 0.0, 1.0, 0.0, 1.0)(2j) - (1 + 2j)) < 1e-12
        True
        """
        s_arr = np.asarray(s, dtype=complex)
        scalar = s_arr.ndim == 0
        s_arr = np.atleast_1d(s_arr)
        value = np.full(s_arr.shape, self.kp, dtype=complex)
        if self.ki:
            value = value + _term(self.ki, s_arr, -self.lam)
        if self.kd:
            deriv = _term(self.kd, s_arr, self.mu)
            if self.N is not None:
                with np.errstate(divide="ignore", invalid="ignore"):
                    deriv = deriv * (self.N / (s_arr + self.N)) ** self.filter_order
            value = value + deriv
        return complex(value[0]) if scalar else value

    def to_fotf(self) -> FOTF:
        """The controller as an exact :class:`~fotf.FOTF`.

        Returns
        -------
        FOTF
            ``(kd s^mu + kp + ki s^-lam) / 1`` without filter; with the filter
            ``((kp + ki s^-lam)(s + N)^n_f + kd N^n_f s^mu) / (s + N)^n_f``.

        Examples
        --------
        >>> from fotf import FOPID
        >>> G = FOPID(3.0, 0.1, 1.0, 0.1, 0.8).to_fotf()
        >>> [float(o) for o in G.num_orders]
        [0.8, 0.0, -0.1]
        """
        nf = self.filter_order
        if nf == 0:
            return FOTF([self.kd, self.kp, self.ki], [self.mu, 0.0, -self.lam], [1.0], [0.0])
        # (s + N)^nf = sum_j binom(nf, j) N^(nf - j) s^j
        binom = [math.comb(nf, j) * self.N ** (nf - j) for j in range(nf + 1)]
        num = [self.kd * self.N**nf]
        orders = [self.mu]
        for j, c in enumerate(binom):
            num += [self.kp * c, self.ki * c]
            orders += [float(j), j - self.lam]
        return FOTF(num, orders, binom, [float(j) for j in range(nf + 1)])

    def frequency_response(self, omega: ArrayLike) -> control.FrequencyResponseData:
        """Exact frequency response ``C(j omega)``.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s (positive).

        Returns
        -------
        control.FrequencyResponseData
            The response at `omega`.

        Examples
        --------
        >>> import numpy as np
        >>> from fotf import FOPID
        >>> fr = FOPID(1.0, 1.0, 0.0, 0.5, 0.0).frequency_response([1.0])
        >>> complex(fr.complex[0]) == 1 + complex(1j) ** -0.5
        True
        """
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must be a 1-D array of finite frequencies > 0, got {omega!r}")
        return control.FrequencyResponseData(self(1j * w), w)

    def approx(
        self,
        method: str | None = None,
        band: tuple[float, float] | None = None,
        order: int | None = None,
        **options: Any,
    ) -> control.TransferFunction:
        """Rational approximation (see :func:`fotf.approximate`).

        Parameters
        ----------
        method : str, optional
            Approximation method; default ``"approx.method"``.
        band : (float, float), optional
            Band in rad/s; default ``"approx.band"``.
        order : int, optional
            Order of the method; default from ``fotf.config``.
        **options
            Method options (see :func:`fotf.approximate`).

        Returns
        -------
        control.TransferFunction
            The approximated controller.

        Examples
        --------
        >>> from fotf import FOPID
        >>> C = FOPID(3.0, 0.1, 1.0, 0.1, 0.8)
        >>> H = C.approx(band=(1e-3, 1e3), order=5)
        >>> bool(abs(H(1j) / C(1j) - 1) < 1e-2)
        True
        """
        return approximate(self.to_fotf(), method, band, order, **options)
