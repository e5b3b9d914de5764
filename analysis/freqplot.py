"""Deprecated names for the exact Bode and Nyquist plots, now in :mod:`fotf`.

:func:`fotf.bode_plot`, :func:`fotf.nyquist_plot`, :func:`fotf.nichols_plot` and
:func:`fotf.frequency_response` take FOTFs, python-control systems and lists
mixing them with python-control's signatures; name a system with
``fotf.fotf(G, name="PID")`` instead of passing ``labels``. The three functions
below are kept for existing callers: each converts its arguments and calls the
:mod:`fotf` function (no second implementation), with a ``DeprecationWarning``
that names the replacement. Without `omega` they keep their old grid,
``freq.omega_num`` points in ``freq.omega_limits``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike

import fotf
from fotf import as_fotf
from fotf.config import get_default

__all__ = ["exact_frequency_responses", "exact_bode_plot", "exact_nyquist_plot"]


def _named(systems: Any, labels: Sequence[str] | None, replacement: str) -> list[fotf.FOTF]:
    warnings.warn(
        f"analysis.freqplot is deprecated; call {replacement} with systems named by "
        "fotf.fotf(G, name=...) instead",
        DeprecationWarning,
        stacklevel=3,
    )
    items = list(systems) if isinstance(systems, (list, tuple)) else [systems]
    if labels is None:
        labels = [f"G{i + 1}" for i in range(len(items))]
    labels = list(labels)
    if len(labels) != len(items):
        raise ValueError(
            f"labels must have one entry per system ({len(items)}), got {len(labels)}"
        )
    named = []
    for i, (G, label) in enumerate(zip(items, labels, strict=True)):
        G = as_fotf(G, f"systems[{i}]")
        named.append(fotf.FOTF(G.num, G.num_orders, G.den, G.den_orders, G.delay, name=label))
    return named


def _old_grid(omega: ArrayLike | None) -> dict[str, Any]:
    if omega is not None:
        return {"omega": np.asarray(omega)}  # an array: a list of two is not a range here
    return {
        "omega_limits": get_default("freq.omega_limits"),
        "omega_num": get_default("freq.omega_num"),
    }


def exact_frequency_responses(
    systems: Any, omega: ArrayLike | None = None, labels: Sequence[str] | None = None
) -> list[control.FrequencyResponseData]:
    """Deprecated: use :func:`fotf.frequency_response` on named systems.

    Parameters
    ----------
    systems : FOTF, str, control.TransferFunction or a list of them
        Systems accepted by :func:`fotf.fotf`.
    omega : array_like, optional
        Frequencies in rad/s (> 0), in the order given. Default: ``freq.omega_num``
        log-spaced points in ``freq.omega_limits``.
    labels : sequence of str, optional
        One name per system (default ``"G1"``, ``"G2"``, ...).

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
    >>> import warnings
    >>> from analysis.freqplot import exact_frequency_responses
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     frd, = exact_frequency_responses("1/(s^0.5 + 1)", omega=[1.0], labels=["G"])
    >>> frd.sysname, round(complex(frd.frdata[0, 0, 0]).real, 6)
    ('G', 0.5)
    """
    named = _named(systems, labels, "fotf.frequency_response")
    if omega is not None:
        # as before: the frequencies as given (a list of two is two frequencies)
        try:
            omega = np.asarray(omega, dtype=float)
        except (TypeError, ValueError) as err:
            raise TypeError(f"omega must be an array of frequencies, got {omega!r}") from err
        if omega.ndim != 1 or omega.size == 0 or not np.all((omega > 0) & np.isfinite(omega)):
            raise ValueError(
                f"omega must be a 1-D array of finite frequencies > 0, got {omega!r}"
            )
    return [G.frequency_response(omega) for G in named]


def exact_bode_plot(
    systems: Any,
    omega: ArrayLike | None = None,
    ax: Any = None,
    labels: Sequence[str] | None = None,
    **kwargs: Any,
) -> control.ControlPlot:
    """Deprecated: use :func:`fotf.bode_plot` on named systems.

    Parameters
    ----------
    systems : FOTF, str, control.TransferFunction or a list of them
        Systems accepted by :func:`fotf.fotf`.
    omega : array_like, optional
        Frequencies in rad/s (see :func:`exact_frequency_responses`).
    ax : array of matplotlib.axes.Axes, optional
        Axes to draw on (magnitude and phase).
    labels : sequence of str, optional
        Legend names, one per system.
    **kwargs
        Passed to :func:`fotf.bode_plot`.

    Returns
    -------
    control.ControlPlot
        python-control's plot object.

    Examples
    --------
    >>> import warnings, numpy as np
    >>> from analysis.freqplot import exact_bode_plot
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     cplt = exact_bode_plot(["1/s^0.5", "1/(s^1.5 + 1)"], omega=np.logspace(-2, 2, 50))
    >>> cplt.axes.shape
    (2, 1)
    """
    named = _named(systems, labels, "fotf.bode_plot")
    return fotf.bode_plot(named, ax=ax, **_old_grid(omega), **kwargs)


def exact_nyquist_plot(
    systems: Any,
    omega: ArrayLike | None = None,
    ax: Any = None,
    labels: Sequence[str] | None = None,
    **kwargs: Any,
) -> control.ControlPlot:
    """Deprecated: use :func:`fotf.nyquist_plot` on named systems.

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
        Passed to :func:`fotf.nyquist_plot`.

    Returns
    -------
    control.ControlPlot
        python-control's plot object.

    Examples
    --------
    >>> import warnings, numpy as np
    >>> from analysis.freqplot import exact_nyquist_plot
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     cplt = exact_nyquist_plot("2/(s^0.5*(s + 1))", omega=np.logspace(-2, 2, 50))
    >>> len(cplt.lines)
    1
    """
    named = _named(systems, labels, "fotf.nyquist_plot")
    return fotf.nyquist_plot(named, ax=ax, **_old_grid(omega), **kwargs)
