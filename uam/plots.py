"""Figures 6-8 of the paper: trajectories, position errors, linear velocities.

Every function takes the simulation results to draw as a mapping ``label ->``
:class:`uam.SimulationResult` (or a sequence of results, labelled by position),
draws into the axes given by ``ax=`` (created when omitted), never calls
``plt.show()``, and returns a :class:`PaperPlot` with the figure, the axes and the
lines, in the manner of python-control's ``ControlPlot``.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from uam import paper, plots
>>> runs = paper.run("exact", t_final=2.0, dt=0.01)
>>> fig = plots.error_plot({"PID": runs.pid, "FOPID": runs.fopid})
>>> len(fig.axes)
3
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:  # matplotlib is imported when a figure is drawn, not with uam
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

__all__ = ["PaperPlot", "trajectory_plot", "error_plot", "velocity_plot", "save_paper_figures"]

_AXES = ("x", "y", "z")


@dataclass
class PaperPlot:
    """Figure, axes and lines drawn by a :mod:`uam.plots` function.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        The figure the axes belong to.
    axes : list of matplotlib.axes.Axes
        The axes drawn into (one for :func:`trajectory_plot`, three for the others).
    lines : dict of str to list of matplotlib.lines.Line2D
        The lines, keyed by the label of the result (and ``"reference"``).
    legend : matplotlib.legend.Legend or None
        The legend, if one was drawn.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from uam import paper, plots
    >>> res = paper.run("exact", t_final=1.0, dt=0.01).pid
    >>> out = plots.velocity_plot([res])
    >>> sorted(out.lines)
    ['0']
    >>> out.savefig  # doctest: +ELLIPSIS
    <bound method Figure.savefig of <Figure ...>>
    """

    figure: Figure
    axes: list[Axes]
    lines: dict[str, list[Line2D]] = field(default_factory=dict)
    legend: Any = None

    @property
    def savefig(self):
        """The figure's ``savefig`` (so ``plot.savefig("fig.png")`` works)."""
        return self.figure.savefig


def _labelled(results: Any) -> dict[str, Any]:
    if isinstance(results, Mapping):
        items = {str(k): v for k, v in results.items()}
    elif isinstance(results, Sequence) and not isinstance(results, str):
        items = {str(i): r for i, r in enumerate(results)}
    else:
        items = {"0": results}
    if not items:
        raise ValueError("results must hold at least one simulation result, got none")
    for label, res in items.items():
        for attr in ("t", "h", "hd", "e", "U"):
            if not hasattr(res, attr):
                raise TypeError(
                    f"results[{label!r}] must be a uam.SimulationResult (with t, h, hd, e, U),"
                    f" got {type(res).__name__}"
                )
    return items


def _series(res: Any, name: str) -> NDArray[np.float64]:
    """Return ``res.<name>`` as ``(N, k)`` with ``N = len(res.t)``."""
    t = np.asarray(res.t)
    arr = np.asarray(getattr(res, name), dtype=float)
    if arr.ndim == 2 and arr.shape[0] != t.size and arr.shape[1] == t.size:
        arr = arr.T
    if arr.ndim != 2 or arr.shape[0] != t.size:
        raise ValueError(f"result.{name} has shape {arr.shape}, expected ({t.size}, k)")
    return arr


def _three_axes(ax: Any, title: str) -> tuple[Figure, list[Axes]]:
    if ax is None:
        import matplotlib.pyplot as plt

        fig, axs = plt.subplots(3, 1, sharex=True, figsize=(7.0, 6.5), layout="constrained")
        fig.suptitle(title)
        return fig, list(axs)
    from matplotlib.axes import Axes

    axs = list(np.ravel(np.asarray(ax, dtype=object)))
    if len(axs) != 3 or not all(isinstance(a, Axes) for a in axs):
        raise ValueError(f"ax must be three matplotlib Axes (x, y, z), got {ax!r}")
    return axs[0].figure, axs


def trajectory_plot(
    results: Any, *, reference: bool = True, ax: Axes | None = None
) -> PaperPlot:
    """Draw the end-effector paths in 3-D with the reference (Fig. 6).

    Parameters
    ----------
    results : mapping of str to SimulationResult, or sequence of them
        The runs to draw; the keys are the legend labels.
    reference : bool, default True
        Also draw the desired trajectory ``h_d`` of the first result (dashed).
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        A 3-D axes to draw into; a new figure with one is created when omitted.

    Returns
    -------
    PaperPlot
        ``axes`` holds the one 3-D axes.

    Raises
    ------
    ValueError
        If `ax` is not a 3-D axes or `results` is empty.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from uam import paper, plots
    >>> runs = paper.run("exact", t_final=2.0, dt=0.01)
    >>> out = plots.trajectory_plot({"PID": runs.pid, "FOPID": runs.fopid})
    >>> sorted(out.lines)
    ['FOPID', 'PID', 'reference']
    """
    items = _labelled(results)
    if ax is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(7.0, 6.0), layout="constrained")
        ax = fig.add_subplot(projection="3d")
    elif getattr(ax, "name", "") != "3d":
        raise ValueError(
            f"ax must be a 3-D axes (projection='3d'), got {type(ax).__name__}"
        )
    fig = ax.figure
    lines: dict[str, list[Line2D]] = {}
    if reference:
        hd = _series(next(iter(items.values())), "hd")
        lines["reference"] = ax.plot(
            hd[:, 0], hd[:, 1], hd[:, 2], "k--", lw=1.0, label="reference $h_d$"
        )
    for label, res in items.items():
        h = _series(res, "h")
        lines[label] = ax.plot(h[:, 0], h[:, 1], h[:, 2], lw=1.4, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("End-effector trajectory")
    legend = ax.legend(loc="upper left")
    return PaperPlot(figure=fig, axes=[ax], lines=lines, legend=legend)


def _per_axis_plot(
    items: dict[str, Any],
    ax: Any,
    title: str,
    getter,
    ylabels: Sequence[str],
    ylim: tuple[float, float] | None,
) -> PaperPlot:
    fig, axs = _three_axes(ax, title)
    lines: dict[str, list[Line2D]] = {}
    for label, res in items.items():
        t = np.asarray(res.t, dtype=float)
        y = getter(res)
        lines[label] = [a.plot(t, y[:, i], lw=1.3, label=label)[0] for i, a in enumerate(axs)]
    for a, yl in zip(axs, ylabels, strict=True):
        a.set_ylabel(yl)
        a.grid(True, alpha=0.4)
        if ylim is not None:
            a.set_ylim(*ylim)
    axs[-1].set_xlabel("time [s]")
    legend = axs[0].legend(loc="upper right")
    return PaperPlot(figure=fig, axes=axs, lines=lines, legend=legend)


def _check_ylim(ylim: Any) -> tuple[float, float] | None:
    if ylim is None:
        return None
    lo, hi = (float(v) for v in ylim)
    if not lo < hi:
        raise ValueError(f"ylim must be (low, high) with low < high, got {ylim!r}")
    return lo, hi


def error_plot(
    results: Any, *, ylim: tuple[float, float] | None = (-0.3, 0.3), ax: Any = None
) -> PaperPlot:
    """Draw the position errors per axis (Fig. 7, limits +-0.3 m).

    Parameters
    ----------
    results : mapping of str to SimulationResult, or sequence of them
        The runs to draw; the keys are the legend labels.
    ylim : (float, float) or None, default (-0.3, 0.3)
        Limits of the three error axes, as in the paper; ``None`` to autoscale.
    ax : sequence of three matplotlib.axes.Axes, optional
        Axes for the x, y and z errors; created when omitted.

    Returns
    -------
    PaperPlot
        Three axes, one line per result on each.

    Raises
    ------
    ValueError
        If `ax` is not three axes or `ylim` is not increasing.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from uam import paper, plots
    >>> runs = paper.run("exact", t_final=2.0, dt=0.01)
    >>> out = plots.error_plot({"PID": runs.pid})
    >>> tuple(float(v) for v in out.axes[0].get_ylim())
    (-0.3, 0.3)
    """
    ylim = _check_ylim(ylim)
    return _per_axis_plot(
        _labelled(results),
        ax,
        "Position errors",
        lambda r: _series(r, "e"),
        [rf"$\tilde{{{a}}}$ [m]" for a in _AXES],
        ylim,
    )


def velocity_plot(
    results: Any, *, ylim: tuple[float, float] | None = (-2.0, 2.0), ax: Any = None
) -> PaperPlot:
    """Draw the inputs ``Vx, Vy, Vz`` (Fig. 8, limits +-2 m/s).

    Parameters
    ----------
    results : mapping of str to SimulationResult, or sequence of them
        The runs to draw; the keys are the legend labels.
    ylim : (float, float) or None, default (-2.0, 2.0)
        Limits of the three axes, as in the paper; ``None`` to autoscale.
    ax : sequence of three matplotlib.axes.Axes, optional
        Axes for ``Vx``, ``Vy`` and ``Vz``; created when omitted.

    Returns
    -------
    PaperPlot
        Three axes, one line per result on each.

    Raises
    ------
    ValueError
        If `ax` is not three axes or `ylim` is not increasing.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from uam import paper, plots
    >>> runs = paper.run("exact", t_final=2.0, dt=0.01)
    >>> out = plots.velocity_plot({"FOPID": runs.fopid}, ylim=None)
    >>> [a.get_ylabel() for a in out.axes]
    ['$V_x$ [m/s]', '$V_y$ [m/s]', '$V_z$ [m/s]']
    """
    ylim = _check_ylim(ylim)
    return _per_axis_plot(
        _labelled(results),
        ax,
        "Linear velocity control signals",
        lambda r: _series(r, "U")[:, :3],
        [f"$V_{a}$ [m/s]" for a in _AXES],
        ylim,
    )


def save_paper_figures(
    results: Any, folder: str | Path, *, prefix: str = "", dpi: float = 110
) -> list[Path]:
    """Draw Figures 6-8 and save them as PNG files in a folder.

    Draws :func:`trajectory_plot`, :func:`error_plot` and :func:`velocity_plot`
    with their defaults, saves each as ``<prefix>fig6.png``, ``<prefix>fig7.png``
    and ``<prefix>fig8.png`` in `folder` and closes the figures.

    Parameters
    ----------
    results : mapping of str to SimulationResult, or sequence of them
        The runs to draw; the keys are the legend labels.
    folder : str or pathlib.Path
        An existing folder.
    prefix : str, default ""
        Prepended to the file names.
    dpi : float, default 110
        Resolution of the PNG files.

    Returns
    -------
    list of pathlib.Path
        The three files, in the order of the figures.

    Raises
    ------
    TypeError, ValueError
        If `prefix` is not a plain file-name prefix or `dpi` not in ``(0, 10000)``.
    OSError
        If the files cannot be written into `folder`.

    Examples
    --------
    >>> import tempfile
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from uam import paper, plots
    >>> runs = paper.run("exact", t_final=1.0, dt=0.01)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     paths = plots.save_paper_figures({"PID": runs.pid}, d, prefix="repro_")
    ...     [p.name for p in paths]
    ['repro_fig6.png', 'repro_fig7.png', 'repro_fig8.png']
    """
    import matplotlib.pyplot as plt

    if not isinstance(prefix, str):
        raise TypeError(f"prefix must be a string, got {prefix!r}")
    if "/" in prefix or "\\" in prefix:
        raise ValueError(f"prefix must be a file-name prefix (no folders), got {prefix!r}")
    if isinstance(dpi, bool) or not isinstance(dpi, numbers.Real):
        raise TypeError(f"dpi must be a real number, got {dpi!r}")
    if not 0 < dpi < 10_000:
        raise ValueError(f"dpi must be in (0, 10000), got {dpi!r}")
    folder = Path(folder)
    paths = []
    for number, draw in ((6, trajectory_plot), (7, error_plot), (8, velocity_plot)):
        out = draw(results)
        path = folder / f"{prefix}fig{number}.png"
        try:
            # no "Software" entry: the bytes do not depend on the matplotlib version
            out.figure.savefig(path, dpi=dpi, metadata={"Software": None})
        finally:
            plt.close(out.figure)
        paths.append(path)
    return paths
