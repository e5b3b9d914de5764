"""Controller objects: one base class, :class:`Controller`, and its families.

A controller is a transfer function with named free parameters. Every family
(:class:`PID`, :class:`FOPID`, ...) has the same protocol, which tuning and loop
analysis code can rely on:

* ``family`` (class attribute): ``"pid"``, ``"fopid"``, ``"tid"``,
  ``"fo-lead-lag"`` or ``"parametric"``;
* ``params``: the free parameters, ordered as the constructor's arguments;
* ``bounds``: for each parameter the closed range ``(lo, hi)`` the class accepts;
* ``with_params(**changes)``: a validated copy with some parameters changed;
* ``to_fotf()``: the exact :class:`~fotf.FOTF`; ``C(s)`` and
  ``frequency_response(omega)`` evaluate it exactly;
* ``name`` (readable) and an eval-able ``repr``;
* arithmetic with anything :func:`fotf.as_fotf` takes (``C * G``, ``G * C``,
  ``C + G``, ``C - G``, ``C / G``, ``-C``), returning an :class:`~fotf.FOTF`.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping
from typing import Any, ClassVar

import control
import numpy as np
from numpy.typing import ArrayLike

from .core import FOTF

__all__ = ["FOPID", "PID", "Controller"]

_INF = math.inf


def _real_in(value: Any, name: str, lo: float, hi: float, lo_open: bool = False) -> float:
    """`value` as a float in ``[lo, hi]`` (``(lo, hi]`` if `lo_open`), else an error naming it."""
    if math.isfinite(hi):
        allowed = f"in {'(' if lo_open else '['}{lo:g}, {hi:g}]"
    else:
        allowed = f"{'>' if lo_open else '>='} {lo:g}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number {allowed}, got {value!r}")
    value = float(value)
    inside = (lo < value if lo_open else lo <= value) and value <= hi
    if not (math.isfinite(value) and inside):
        what = "a finite number " if not math.isfinite(hi) else ""
        raise ValueError(f"{name} must be {what}{allowed}, got {value}")
    return value


def _fmt(value: float) -> str:
    """A parameter value for :attr:`Controller.name`: 6 significant digits."""
    return f"{value:.6g}"


def _on_fotf(op: str) -> Callable[[Controller, Any], Any]:
    """The binary operator `op` of ``C.to_fotf()`` (an FOTF, or NotImplemented)."""

    def method(self: Controller, other: Any) -> Any:
        return getattr(self.to_fotf(), op)(other)

    method.__name__ = op
    return method


class Controller:
    """Base class of the fotf controllers: named free parameters and an exact FOTF.

    Subclasses set the class attributes ``family`` and ``_param_names`` (the free
    parameters in constructor order), store each parameter as an attribute of that
    name, and implement :meth:`to_fotf` and :attr:`bounds`. Settings that are not
    free parameters (a derivative filter ``N``) are returned by ``_settings()`` and
    kept by :meth:`with_params`.

    Examples
    --------
    >>> import fotf
    >>> C = fotf.FOPID(3, 0.1, 1, 0.1, 0.8)
    >>> isinstance(C, fotf.Controller), C.family
    (True, 'fopid')
    >>> C.params
    {'kp': 3.0, 'ki': 0.1, 'kd': 1.0, 'lam': 0.1, 'mu': 0.8}
    """

    #: the family name: "pid", "fopid", "tid", "fo-lead-lag" or "parametric"
    family: ClassVar[str] = ""
    #: the free parameters, in constructor order
    _param_names: ClassVar[tuple[str, ...]] = ()
    #: how :attr:`name` writes each parameter (default: its own name)
    _labels: ClassVar[Mapping[str, str]] = {}

    # --------------------------------------------------------------- protocol
    @property
    def params(self) -> dict[str, float]:
        """The free parameters, ordered as the constructor's arguments."""
        return {k: getattr(self, k) for k in self._param_names}

    @property
    def bounds(self) -> dict[str, tuple[float, float]]:
        """For each parameter the closed range ``(lo, hi)`` the class accepts."""
        raise NotImplementedError

    def _settings(self) -> dict[str, Any]:
        """Constructor arguments that are not free parameters (kept by with_params)."""
        return {}

    def with_params(self, **changes: float) -> Controller:
        """A copy with some parameters changed (validated by the constructor).

        Parameters
        ----------
        **changes : float
            New values of parameters named in :attr:`params`.

        Returns
        -------
        Controller
            A controller of the same class.

        Raises
        ------
        ValueError
            For a name that is not a parameter (the message lists the names), or a
            value the class does not accept.

        Examples
        --------
        >>> import fotf
        >>> fotf.FOPID(3, 0.1, 1, 0.1, 0.8).with_params(mu=0.9).mu
        0.9
        """
        unknown = sorted(set(changes) - set(self._param_names))
        if unknown:
            raise ValueError(
                f"unknown parameter(s) {', '.join(unknown)} of {type(self).__name__}; "
                f"its parameters are {', '.join(self._param_names)}"
            )
        return type(self)(**{**self.params, **changes}, **self._settings())

    def to_fotf(self) -> FOTF:
        """The controller as an exact :class:`~fotf.FOTF` (implemented by each family)."""
        raise NotImplementedError

    @property
    def name(self) -> str:
        """Readable name, e.g. ``"FOPID(kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8)"``."""
        parts = [f"{self._labels.get(k, k)}={_fmt(v)}" for k, v in self.params.items()]
        parts += [f"{k}={_fmt(v)}" for k, v in self._settings().items() if v is not None]
        return f"{type(self).__name__}({', '.join(parts)})"

    def __repr__(self) -> str:
        args = {**self.params, **self._settings()}
        return f"{type(self).__name__}({', '.join(f'{k}={v!r}' for k, v in args.items())})"

    def __str__(self) -> str:
        return self.name

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return repr(self) == repr(other)

    def __hash__(self) -> int:
        return hash(repr(self))

    # ------------------------------------------------------------- evaluation
    def __call__(self, s: ArrayLike) -> Any:
        """Evaluate ``C(s)`` exactly (principal branch).

        Parameters
        ----------
        s : complex or array_like of complex
            Points of the complex plane.

        Returns
        -------
        complex or ndarray of complex
            Same shape as `s`.

        Examples
        --------
        >>> import fotf
        >>> abs(fotf.PID(1, 0, 1)(2j) - (1 + 2j)) < 1e-12
        True
        """
        return self.to_fotf()(s)

    def frequency_response(self, omega: ArrayLike) -> control.FrequencyResponseData:
        """Exact frequency response ``C(j omega)``.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s (finite, positive).

        Returns
        -------
        control.FrequencyResponseData
            The response at `omega`.

        Examples
        --------
        >>> import fotf
        >>> fr = fotf.FOPID(1.0, 1.0, 0.0, 0.5, 0.0).frequency_response([1.0])
        >>> complex(fr.complex[0]) == 1 + complex(1j) ** -0.5
        True
        """
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must be a 1-D array of finite frequencies > 0, got {omega!r}")
        return control.FrequencyResponseData(np.asarray(self(1j * w), dtype=complex), w)

    def approx(
        self,
        method: str | None = None,
        band: tuple[float, float] | None = None,
        order: int | None = None,
        **options: Any,
    ) -> control.TransferFunction:
        """Rational approximation of :meth:`to_fotf` (see :func:`fotf.approximate`).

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
        from .approx import approximate  # approx is the heavier layer above core

        return approximate(self.to_fotf(), method, band, order, **options)

    # ------------------------------------------------------------- arithmetic
    # python-control's pattern: the FOTF operators convert what fotf.as_fotf takes
    # and return NotImplemented otherwise.
    def __neg__(self) -> FOTF:
        return -self.to_fotf()

    def __pos__(self) -> FOTF:
        return self.to_fotf()

    __mul__ = _on_fotf("__mul__")
    __rmul__ = _on_fotf("__rmul__")
    __add__ = _on_fotf("__add__")
    __radd__ = _on_fotf("__radd__")
    __sub__ = _on_fotf("__sub__")
    __rsub__ = _on_fotf("__rsub__")
    __truediv__ = _on_fotf("__truediv__")
    __rtruediv__ = _on_fotf("__rtruediv__")


def _power(c: float, s: np.ndarray, q: float) -> np.ndarray:
    """``c s^q`` (principal branch, ``c > 0``) with its limit at ``s = 0``: 0, c or inf."""
    out = np.full(s.shape, c, dtype=complex)
    if q == 0:
        return out
    nonzero = s != 0
    out[nonzero] = c * np.exp(q * np.log(s[nonzero]))
    out[~nonzero] = 0.0 if q > 0 else np.inf
    return out


class FOPID(Controller):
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
        Derivative filter bandwidth in rad/s (finite, ``> 0``), or ``None``. A
        setting, not a free parameter: :meth:`with_params` keeps it.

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
    >>> C.name
    'FOPID(kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8)'
    >>> C.bounds["mu"]
    (0.0, 2.0)
    """

    family: ClassVar[str] = "fopid"
    _param_names: ClassVar[tuple[str, ...]] = ("kp", "ki", "kd", "lam", "mu")
    _labels: ClassVar[Mapping[str, str]] = {"lam": "λ", "mu": "μ"}
    #: allowed range of the integral and derivative orders
    ORDER_RANGE: ClassVar[tuple[float, float]] = (0.0, 2.0)

    def __init__(
        self,
        kp: float,
        ki: float,
        kd: float,
        lam: float,
        mu: float,
        N: float | None = None,
    ) -> None:
        self.kp = _real_in(kp, "kp", 0.0, _INF)
        self.ki = _real_in(ki, "ki", 0.0, _INF)
        self.kd = _real_in(kd, "kd", 0.0, _INF)
        self.lam = _real_in(lam, "lam", *self.ORDER_RANGE)
        self.mu = _real_in(mu, "mu", *self.ORDER_RANGE)
        if N is not None:
            if isinstance(N, bool) or not isinstance(N, numbers.Real):
                raise TypeError(f"N must be a positive real number or None, got {N!r}")
            N = float(N)
            if not (math.isfinite(N) and N > 0):
                raise ValueError(f"N must be a finite number > 0 or None, got {N}")
        self.N = N

    @property
    def bounds(self) -> dict[str, tuple[float, float]]:
        """Gains in ``[0, inf)``, orders ``lam`` and ``mu`` in ``[0, 2]``."""
        return {
            "kp": (0.0, _INF),
            "ki": (0.0, _INF),
            "kd": (0.0, _INF),
            "lam": self.ORDER_RANGE,
            "mu": self.ORDER_RANGE,
        }

    def _settings(self) -> dict[str, Any]:
        return {"N": self.N}

    @classmethod
    def pid(cls, kp: float, ki: float, kd: float, N: float | None = None) -> PID:
        """The integer PID ``kp + ki/s + kd s`` (filtered: ``kd s N/(s + N)``).

        Parameters
        ----------
        kp, ki, kd : float
            Gains, finite and ``>= 0``.
        N : float, optional
            Derivative filter bandwidth (rad/s), or ``None``.

        Returns
        -------
        PID
            The controller (an FOPID with ``lam = mu = 1``).

        Examples
        --------
        >>> from fotf import FOPID
        >>> C = FOPID.pid(3.0, 0.1, 1.0, N=100.0)
        >>> abs(C(2j) - (3 + 0.1 / 2j + 2j * 100 / (2j + 100))) < 1e-12
        True
        """
        return PID(kp, ki, kd, N)

    @property
    def filter_order(self) -> int:
        """Number ``n_f`` of first-order lags of the derivative filter (0 if none)."""
        if self.N is None:
            return 0
        return max(1, math.ceil(self.mu))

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
            value = value + _power(self.ki, s_arr, -self.lam)
        if self.kd:
            deriv = _power(self.kd, s_arr, self.mu)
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


class PID(FOPID):
    r"""Integer-order PID controller ``C(s) = kp + ki/s + kd s``.

    With the derivative filter the last term is ``kd s N/(s + N)``.

    An :class:`FOPID` with the orders fixed at ``lam = mu = 1``: its free
    parameters are the three gains.

    Parameters
    ----------
    kp, ki, kd : float
        Proportional, integral and derivative gains, finite and ``>= 0``.
    N : float, optional
        Derivative filter bandwidth in rad/s (finite, ``> 0``), or ``None``.

    Examples
    --------
    >>> import control
    >>> import fotf
    >>> C = fotf.PID(2.0, 0.5, 0.3)
    >>> C.params
    {'kp': 2.0, 'ki': 0.5, 'kd': 0.3}
    >>> s = control.tf("s")
    >>> bool(abs(C(1j) - (2 + 0.5 / s + 0.3 * s)(1j)) < 1e-12)
    True
    >>> C.name
    'PID(kp=2, ki=0.5, kd=0.3)'
    """

    family: ClassVar[str] = "pid"
    _param_names: ClassVar[tuple[str, ...]] = ("kp", "ki", "kd")

    def __init__(self, kp: float, ki: float, kd: float, N: float | None = None) -> None:
        super().__init__(kp, ki, kd, 1.0, 1.0, N)

    @property
    def bounds(self) -> dict[str, tuple[float, float]]:
        """Gains in ``[0, inf)``."""
        return {"kp": (0.0, _INF), "ki": (0.0, _INF), "kd": (0.0, _INF)}
