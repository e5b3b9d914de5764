"""Per-axis loop of the paper's UAM controller, analysed on the exact response.

Under perfect velocity tracking and with ``J J^# = I`` the paper's control laws (its
eqs. 5 and 16) make every Cartesian error axis obey ``s E = -C(s) E`` plus the
reference feed-forward, i.e. a unity feedback loop with the kinematic plant ``1/s``:

.. math::

    L(s) = \\frac{C(s)}{s}, \\qquad
    C_{PID} = k_p + \\frac{k_i}{s} + k_d s, \\qquad
    C_{FOPID} = k_p + k_i s^{-\\lambda} + k_d s^{\\mu}.

The closed loop ``T = L/(1+L)`` has the characteristic pseudo-polynomial
``s + C(s)`` (times ``s^lambda``): ``(1 + k_d) s^2 + k_p s + k_i`` for the PID (the
paper's eq. 9) and ``s^(1+lambda) + k_d s^(mu+lambda) + k_p s^lambda + k_i`` for the
FOPID. With the ideal derivative the PID loop is biproper: ``|L(j omega)| -> k_d`` as
``omega -> inf``; see :func:`loop_report` for what that does to the margins.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

import fotf
from fotf import FOTF, StabilityResult, as_fotf

__all__ = [
    "Margins",
    "LoopReport",
    "axis_loop",
    "loop_report",
    "markdown_table",
    "fmt_value",
    "fmt_angle",
    "pseudo_polynomial",
]


@dataclass(frozen=True)
class Margins:
    """The six values of :func:`fotf.stability_margins`.

    Parameters
    ----------
    gm : float
        Gain margin (ratio), ``inf`` without a phase crossover.
    pm : float
        Phase margin in degrees, ``inf`` without a gain crossover.
    sm : float
        Stability margin (stationary minimum of ``|1 + L|``), ``inf`` if none.
    wpc, wgc, wms : float
        Phase crossover, gain crossover and stability-margin frequencies (rad/s),
        ``nan`` where the margin is ``inf``.

    Examples
    --------
    >>> from analysis.loop import Margins
    >>> Margins(2.0, 45.0, 0.5, 1.0, 0.5, 0.8).pm
    45.0
    """

    gm: float
    pm: float
    sm: float
    wpc: float
    wgc: float
    wms: float


@dataclass
class LoopReport:
    """Frequency and stability analysis of one loop (see :func:`loop_report`).

    Parameters
    ----------
    name : str
        Label of the loop.
    L : FOTF
        Loop transfer function.
    margins : Margins
        Margins of `L` on the exact response.
    open_loop : fotf.StabilityResult
        Matignon verdict on `L` itself (the plant ``1/s`` puts a pole at the origin).
    origin_pole_order : float
        Order of the pole of `L` at ``s = 0`` (0 if none).
    T : FOTF
        Complementary sensitivity ``L / (1 + L)``.
    S : FOTF
        Sensitivity ``1 / (1 + L)``.
    closed_loop : fotf.StabilityResult
        Matignon verdict on `T`.
    sensitivity : fotf.StabilityResult
        Matignon verdict on `S`.
    ms : float
        Sensitivity peak ``sup |S(j omega)|`` (:func:`fotf.hinf_norm`).
    w_ms : float
        Frequency of `ms` (``inf`` when it is the limit ``omega -> inf``).
    bandwidth : float
        -3 dB bandwidth of `T` (:func:`fotf.bandwidth`).
    notes : list of str
        Plain-language remarks on margins that python-control's conventions report
        as ``inf``.
    mt : float
        Complementary sensitivity peak ``sup |T(j omega)|``.
    w_mt : float
        Frequency of `mt` (``0`` when the peak is ``|T(0)|``, ``inf`` for the limit
        ``omega -> inf``).

    Examples
    --------
    >>> from analysis.loop import axis_loop, loop_report
    >>> rep = loop_report(axis_loop("fopid"), "FOPID")
    >>> round(rep.margins.pm, 2), rep.closed_loop.stable
    (131.77, True)
    """

    name: str
    L: FOTF
    margins: Margins
    open_loop: StabilityResult
    origin_pole_order: float
    T: FOTF
    S: FOTF
    closed_loop: StabilityResult
    sensitivity: StabilityResult
    ms: float
    w_ms: float
    bandwidth: float
    notes: list[str] = field(default_factory=list)
    mt: float = math.nan
    w_mt: float = math.nan

    def to_markdown_row(self) -> str:
        """One row of the table of :func:`markdown_table`.

        Returns
        -------
        str
            ``| name | gm | pm | wgc | wpc | sm | Ms | bandwidth | closed loop |``.

        Examples
        --------
        >>> from analysis.loop import axis_loop, loop_report
        >>> loop_report(axis_loop("fopid"), "FOPID").to_markdown_row()[:9]
        '| FOPID |'
        """
        m = self.margins
        verdict = "stable" if self.closed_loop.stable else "unstable"
        cells = [
            self.name,
            fmt_value(m.gm),
            fmt_angle(m.pm),
            fmt_value(m.wgc),
            fmt_value(m.wpc),
            fmt_value(m.sm),
            fmt_value(self.ms) + (f" (at {fmt_value(self.w_ms)})"),
            fmt_value(self.bandwidth),
            verdict,
        ]
        return "| " + " | ".join(cells) + " |"


_HEADER = (
    "| loop | gain margin | phase margin (deg) | ω_gc (rad/s) | ω_pc (rad/s) "
    "| stability margin | Ms = max abs S (at ω, rad/s) | bandwidth of T (rad/s) "
    "| closed loop |\n"
    "|---|---|---|---|---|---|---|---|---|"
)


def fmt_value(x: float) -> str:
    """Format a gain or frequency: 4 significant digits, ``∞``, ``none`` for nan.

    Parameters
    ----------
    x : float
        Value.

    Returns
    -------
    str
        The formatted value.

    Examples
    --------
    >>> from analysis.loop import fmt_value
    >>> fmt_value(0.123456), fmt_value(float("inf"))
    ('0.1235', '∞')
    """
    if not isinstance(x, numbers.Real) or isinstance(x, bool):
        raise TypeError(f"x must be a real number, got {x!r}")
    if math.isnan(x):
        return "none"
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    return f"{x:.4g}"


def fmt_angle(x: float) -> str:
    """Format an angle in degrees with two decimals (``∞`` for ``inf``).

    Parameters
    ----------
    x : float
        Angle in degrees.

    Returns
    -------
    str
        The formatted value.

    Examples
    --------
    >>> from analysis.loop import fmt_angle
    >>> fmt_angle(131.77186)
    '131.77'
    """
    if not isinstance(x, numbers.Real) or isinstance(x, bool):
        raise TypeError(f"x must be a real number, got {x!r}")
    if math.isnan(x) or math.isinf(x):
        return fmt_value(x)
    return f"{x:.2f}"


def _check_gain(value: float, name: str) -> float:
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise TypeError(f"{name} must be a real number >= 0, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a finite number >= 0, got {value}")
    return value


def axis_loop(
    controller: str = "pid",
    kp: float = 3.0,
    ki: float = 0.1,
    kd: float = 1.0,
    lam: float = 0.1,
    mu: float = 0.8,
) -> FOTF:
    """Loop transfer function ``C(s)/s`` of one error axis.

    Parameters
    ----------
    controller : {"pid", "fopid"}, optional
        ``"pid"``: ``C = kp + ki/s + kd s``; ``"fopid"``:
        ``C = kp + ki s^-lam + kd s^mu``.
    kp, ki, kd : float, optional
        Gains ``>= 0`` (paper: 3, 0.1, 1).
    lam, mu : float, optional
        Fractional orders in ``[0, 1]`` of the integral and derivative actions
        (paper: 0.1, 0.8); ignored for ``"pid"``.

    Returns
    -------
    FOTF
        ``L = (kd s^2 + kp s + ki)/s^2`` or
        ``(kd s^(mu+lam) + kp s^lam + ki) / s^(1+lam)``.

    Raises
    ------
    ValueError
        If `controller` is unknown, a gain is negative or an order is outside
        ``[0, 1]``.

    Examples
    --------
    >>> from analysis.loop import axis_loop
    >>> print(axis_loop("pid"))
    s^2 + 3 s + 0.1
    ---------------
          s^2
    >>> L = axis_loop("fopid")
    >>> bool(abs(L(2j) - (3 + 0.1 * (2j) ** -0.1 + (2j) ** 0.8) / 2j) < 1e-12)
    True
    """
    if controller not in ("pid", "fopid"):
        raise ValueError(f"controller must be 'pid' or 'fopid', got {controller!r}")
    kp = _check_gain(kp, "kp")
    ki = _check_gain(ki, "ki")
    kd = _check_gain(kd, "kd")
    if controller == "pid":
        return FOTF([kd, kp, ki], [2.0, 1.0, 0.0], [1.0], [2.0])
    for value, name in ((lam, "lam"), (mu, "mu")):
        if not isinstance(value, numbers.Real) or isinstance(value, bool):
            raise TypeError(f"{name} must be a real number in [0, 1], got {value!r}")
        if not 0 <= value <= 1:
            raise ValueError(f"{name} must be in [0, 1], got {value}")
    lam, mu = float(lam), float(mu)
    return FOTF([kd, kp, ki], [mu + lam, lam, 0.0], [1.0], [1.0 + lam])


def _notes(L: FOTF, m: Margins, ms: float, w_ms: float) -> list[str]:
    notes = []
    r = L.relative_order()
    c_hi = abs(L.num[0] / L.den[0])
    if math.isinf(m.pm):
        side = "above" if abs(complex(L(1j))) > 1 else "below"
        if r == 0:
            notes.append(
                f"no gain crossover at a finite frequency: |L(jω)| stays {side} 1 and "
                f"tends to {c_hi:.4g} as ω → ∞ (biproper loop); python-control's "
                "convention gives pm = inf"
            )
        else:
            notes.append(f"|L(jω)| stays {side} 1 at every frequency (pm = inf)")
    if math.isinf(m.gm):
        notes.append("no crossing of the negative real axis at any ω > 0 (gm = inf)")
    if math.isinf(m.sm):
        where = "approached as ω → ∞" if math.isinf(w_ms) else f"at ω = {fmt_value(w_ms)} rad/s"
        notes.append(
            "|1 + L(jω)| has no stationary minimum (sm = inf by python-control's "
            f"convention); its infimum 1/Ms = {fmt_value(1 / ms)} is {where}"
        )
    return notes


def loop_report(L: FOTF, name: str) -> LoopReport:
    """Margins, sensitivity peak, bandwidth and Matignon verdicts of a loop.

    Parameters
    ----------
    L : FOTF, str or control.TransferFunction
        Loop transfer function, anything :func:`fotf.fotf` accepts (no delay: the
        closed loop must be a fractional transfer function for Matignon's test).
    name : str
        Label used in tables.

    Returns
    -------
    LoopReport
        The analysis. Margins follow python-control's conventions exactly (see
        :func:`fotf.stability_margins`); where they give ``inf`` the report's
        `notes` say why, and the sensitivity peak ``Ms = sup |S|`` (a supremum that
        may be a limit at ``omega -> inf``) gives the distance ``1/Ms`` of the
        Nyquist curve to ``-1`` in every case.

    Raises
    ------
    TypeError
        If `L` is not something :func:`fotf.fotf` accepts or `name` is not a string.
    ValueError
        If `L` has a delay, is zero, or ``1 + L`` is identically zero.

    Examples
    --------
    >>> from analysis.loop import axis_loop, loop_report
    >>> rep = loop_report(axis_loop("pid"), "PID")
    >>> rep.closed_loop.stable, rep.ms, rep.w_ms       # Ms = 1/(1 + kd) as omega -> inf
    (True, 0.5, inf)
    """
    L = as_fotf(L, "L")
    if not isinstance(name, str):
        raise TypeError(f"name must be a string, got {name!r}")
    if L.delay:
        raise ValueError(f"L must not have a delay for the closed-loop test, got {L.delay}")
    if not np.any(L.num):
        raise ValueError("L must not be the zero system (there is no loop to analyse)")
    try:
        T = L.feedback(1)
        S = FOTF([1.0], [0.0], [1.0], [0.0]).feedback(L)
    except ValueError as err:  # 1 + L identically zero, e.g. L = -1
        raise ValueError(f"L = {L!r} has no closed loop: {err}") from err
    margins = Margins(*(float(v) for v in fotf.stability_margins(L)))
    ms, w_ms = fotf.hinf_norm(S)
    mt, w_mt = fotf.hinf_norm(T)
    low = float(L.num_orders[-1])
    return LoopReport(
        name=name,
        L=L,
        margins=margins,
        open_loop=L.stability(),
        origin_pole_order=-low if low < 0 else 0.0,
        T=T,
        S=S,
        closed_loop=T.stability(),
        sensitivity=S.stability(),
        ms=ms,
        w_ms=w_ms,
        bandwidth=float(fotf.bandwidth(T)),
        notes=_notes(L, margins, ms, w_ms),
        mt=float(mt),
        w_mt=float(w_mt),
    )


def markdown_table(reports: Sequence[LoopReport]) -> str:
    """Markdown table of several :class:`LoopReport`.

    Parameters
    ----------
    reports : sequence of LoopReport
        One row each.

    Returns
    -------
    str
        Header, separator and one row per report.

    Raises
    ------
    TypeError
        If `reports` is not a sequence of :class:`LoopReport`.

    Examples
    --------
    >>> from analysis.loop import axis_loop, loop_report, markdown_table
    >>> table = markdown_table([loop_report(axis_loop("fopid"), "FOPID")])
    >>> table.count("\\n")
    2
    """
    if isinstance(reports, str) or not isinstance(reports, Sequence):
        raise TypeError(f"reports must be a sequence of LoopReport, got {reports!r}")
    for i, r in enumerate(reports):
        if not isinstance(r, LoopReport):
            raise TypeError(f"reports[{i}] must be a LoopReport, got {type(r).__name__}")
    return "\n".join([_HEADER] + [r.to_markdown_row() for r in reports])


def pseudo_polynomial(coef: NDArray[np.float64], orders: NDArray[np.float64]) -> str:
    """Readable ``sum c_k s^o_k`` with orders rounded to 10 digits.

    Parameters
    ----------
    coef, orders : ndarray
        Coefficients and orders.

    Returns
    -------
    str
        E.g. ``"s^1.1 + s^0.9 + 3 s^0.1 + 0.1"``.

    Raises
    ------
    TypeError, ValueError
        If `coef` and `orders` are not 1-D real arrays of one length.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.loop import pseudo_polynomial
    >>> pseudo_polynomial(np.array([2.0, 3.0, 0.1]), np.array([2.0, 0.10000000000000009, 0]))
    '2 s^2 + 3 s^0.1 + 0.1'
    """
    try:
        coef, orders = np.asarray(coef, dtype=float), np.asarray(orders, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"coef and orders must be arrays of real numbers: {err}") from err
    if coef.ndim != 1 or coef.shape != orders.shape:
        raise ValueError(
            f"coef and orders must be 1-D of one length, got shapes {coef.shape} and "
            f"{orders.shape}"
        )
    parts = []
    for c, o in zip(coef, orders, strict=True):
        o = round(float(o), 10)
        power = "" if o == 0 else ("s" if o == 1 else f"s^{o:g}")
        if power and c == 1:
            term = power
        else:
            term = f"{c:g}" + (f" {power}" if power else "")
        parts.append(term)
    return " + ".join(parts).replace("+ -", "- ")
