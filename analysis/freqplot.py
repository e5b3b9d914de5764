"""Bode and Nyquist plots of the exact fractional frequency response.

Thin wrappers: each system is evaluated exactly on ``s = j omega`` (principal branch,
exact delay) into a named :class:`control.FrequencyResponseData`, and the drawing is
left to :func:`control.bode_plot` / :func:`control.nyquist_plot`. They take ``ax=``,
return python-control's :class:`control.ControlPlot` and never call ``plt.show()``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike

from fotf.config import get_default
from fotf.parse import _to_fotf

__all__ = ["exact_frequency_responses", "exact_bode_plot", "exact_nyquist_plot"]


def exact_frequency_responses(
    systems: Any, omega: ArrayLike | None = None, labels: Sequence[str] | None = None
) -> list[control.FrequencyResponseData]:
    """Exact responses of one or several systems as named FRDs.

    Parameters
    ----------
    systems : FOTF, str, control.TransferFunction or a list of them
        Systems accepted by :func:`fotf.fotf`.
    omega : array_like, optional
        Frequencies in rad/s (> 0). Default: ``freq.omega_num`` log-spaced points in
        ``freq.omega_limits``.
    labels : sequence of str, optional
        One name per system (default ``"G1"``, ``"G2"``, ...); python-control uses
        them for legends.

    Returns
    -------
    list of control.FrequencyResponseData
        One FRD per system with the values ``G(j omega)``.

    Raises
    ------
    TypeError
        If a system is not one :func:`fotf.fotf` accepts or `omega` is not numeric.
    ValueError
        If `labels` does not have one entry per system or `omega` is not positive.

    Examples
    --------
    >>> from analysis.freqplot import exact_frequency_responses
    >>> frd, = exact_frequency_responses("1/(s^0.5 + 1)", omega=[1.0], labels=["G"])
    >>> frd.name, round(complex(frd.frdata[0, 0, 0]).real, 6)
    ('G', 0.5)
    """
    if isinstance(systems, (list, tuple)):
        items = list(systems)
    else:
        items = [systems]
    if labels is None:
        labels = [f"G{i + 1}" for i in range(len(items))]
    labels = list(labels)
    if len(labels) != len(items):
        raise ValueError(
            f"labels must have one entry per system ({len(items)}), got {len(labels)}"
        )
    if omega is None:
        lo, hi = get_default("freq.omega_limits")
        omega = np.geomspace(lo, hi, get_default("freq.omega_num"))
    try:
        omega = np.asarray(omega, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"omega must be an array of frequencies, got {omega!r}") from err
    if omega.ndim != 1 or omega.size == 0 or not np.all((omega > 0) & np.isfinite(omega)):
        raise ValueError(f"omega must be a 1-D array of finite frequencies > 0, got {omega!r}")
    return [
        _to_fotf(G, f"systems[{i}]").frequency_response(omega, name=str(label))
        for i, (G, label) in enumerate(zip(items, labels, strict=True))
    ]


def exact_bode_plot(
    systems: Any,
    omega: ArrayLike | None = None,
    ax: Any = None,
    labels: Sequence[str] | None = None,
    **kwargs: Any,
) -> control.ControlPlot:
    """Bode plot of the exact response of one or several systems.

    Parameters
    ----------
    systems : FOTF, str, control.TransferFunction or a list of them
        Systems accepted by :func:`fotf.fotf`.
    omega : array_like, optional
        Frequencies in rad/s (see :func:`exact_frequency_responses`).
    ax : array of matplotlib.axes.Axes, optional
        Axes to draw on (magnitude and phase), as for :func:`control.bode_plot`.
    labels : sequence of str, optional
        Legend names, one per system.
    **kwargs
        Passed to :func:`control.bode_plot` (e.g. ``dB=True``, ``deg=True``,
        ``title=``).

    Returns
    -------
    control.ControlPlot
        python-control's plot object (lines, axes, figure, legend).

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.freqplot import exact_bode_plot
    >>> cplt = exact_bode_plot(["1/s^0.5", "1/(s^1.5 + 1)"], omega=np.logspace(-2, 2, 50))
    >>> cplt.axes.shape
    (2, 1)
    """
    frds = exact_frequency_responses(systems, omega, labels)
    return control.bode_plot(frds, ax=ax, **kwargs)


def exact_nyquist_plot(
    systems: Any,
    omega: ArrayLike | None = None,
    ax: Any = None,
    labels: Sequence[str] | None = None,
    **kwargs: Any,
) -> control.ControlPlot:
    """Nyquist plot of the exact response of one or several systems.

    The curve is drawn from the frequency samples only (no indentation around
    poles on the imaginary axis), so python-control's encirclement count is not a
    stability test here and its warning about a non-closed contour is silenced; use
    :func:`fotf.stability` (Matignon) for the closed loop. Large magnitudes are
    compressed as python-control does (``max_curve_magnitude``).

    Parameters
    ----------
    systems : FOTF, str, control.TransferFunction or a list of them
        Systems accepted by :func:`fotf.fotf`.
    omega : array_like, optional
        Frequencies in rad/s (see :func:`exact_frequency_responses`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    labels : sequence of str, optional
        Legend names, one per system.
    **kwargs
        Passed to :func:`control.nyquist_plot` (e.g. ``unit_circle=True``,
        ``max_curve_magnitude=``).

    Returns
    -------
    control.ControlPlot
        python-control's plot object.

    Examples
    --------
    >>> import numpy as np
    >>> from analysis.freqplot import exact_nyquist_plot
    >>> cplt = exact_nyquist_plot("2/(s^0.5*(s + 1))", omega=np.logspace(-2, 2, 50))
    >>> len(cplt.lines)
    1
    """
    frds = exact_frequency_responses(systems, omega, labels)
    kwargs.setdefault("warn_encirclements", False)
    with warnings.catch_warnings():
        # FRD data never form a closed contour: the count warning carries no information
        warnings.filterwarnings("ignore", message="number of encirclements")
        return control.nyquist_plot(frds, ax=ax, **kwargs)
