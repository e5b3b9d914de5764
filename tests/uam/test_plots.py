"""Figures 6-8: the lines carry the simulated data, limits as in the paper."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from uam import paper, plots


@pytest.fixture(scope="module")
def runs():
    return paper.run("simulink", t_final=45.0)


def test_trajectory_plot_is_3d_with_reference(runs, tmp_path):
    out = plots.trajectory_plot({"PID": runs.pid, "FOPID": runs.fopid})
    assert out.axes[0].name == "3d"
    assert set(out.lines) == {"reference", "PID", "FOPID"}
    x, y, z = out.lines["PID"][0].get_data_3d()
    np.testing.assert_array_equal(np.column_stack([x, y, z]), runs.pid.h)
    xr, yr, zr = out.lines["reference"][0].get_data_3d()
    np.testing.assert_array_equal(zr, runs.pid.hd[:, 2])
    path = tmp_path / "fig6.png"
    out.savefig(path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_error_plot_axes_limits_and_data(runs):
    out = plots.error_plot({"PID": runs.pid, "FOPID": runs.fopid})
    assert len(out.axes) == 3
    for i, ax in enumerate(out.axes):
        assert ax.get_ylim() == pytest.approx((-0.3, 0.3))
        t, e = out.lines["FOPID"][i].get_data()
        np.testing.assert_array_equal(t, runs.fopid.t)
        np.testing.assert_array_equal(e, runs.fopid.e[:, i])
    assert [t.get_text() for t in out.legend.get_texts()] == ["PID", "FOPID"]


def test_velocity_plot_shows_linear_velocities(runs):
    out = plots.velocity_plot([runs.pid])
    for i, ax in enumerate(out.axes):
        assert ax.get_ylim() == pytest.approx((-2.0, 2.0))
        np.testing.assert_array_equal(out.lines["0"][i].get_ydata(), runs.pid.U[:, i])


def test_plots_draw_into_given_axes(runs):
    fig, axs = plt.subplots(3, 1)
    out = plots.error_plot([runs.pid], ax=axs, ylim=None)
    assert out.figure is fig and out.axes == list(axs)
    fig3 = plt.figure()
    ax3 = fig3.add_subplot(projection="3d")
    assert plots.trajectory_plot(runs.pid, ax=ax3, reference=False).axes == [ax3]


def test_plot_bad_input(runs):
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="3-D axes"):
        plots.trajectory_plot([runs.pid], ax=ax)
    with pytest.raises(ValueError, match="three matplotlib Axes"):
        plots.error_plot([runs.pid], ax=[ax])
    with pytest.raises(ValueError, match="ylim"):
        plots.velocity_plot([runs.pid], ylim=(1.0, -1.0))
    with pytest.raises(TypeError, match="SimulationResult"):
        plots.error_plot({"bad": np.zeros(3)})
    with pytest.raises(ValueError, match="at least one"):
        plots.error_plot({})


def test_save_paper_figures_writes_three_pngs_and_closes_them(runs, tmp_path):
    import struct

    plt.close("all")
    paths = plots.save_paper_figures(
        {"PID": runs.pid, "FOPID": runs.fopid}, tmp_path, prefix="p_", dpi=50
    )
    assert [p.name for p in paths] == ["p_fig6.png", "p_fig7.png", "p_fig8.png"]
    assert plt.get_fignums() == []
    # PNG IHDR width and height: the figure sizes of the three plots at 50 dpi
    for path, inches in zip(paths, [(7.0, 6.0), (7.0, 6.5), (7.0, 6.5)], strict=True):
        head = path.read_bytes()[:24]
        assert head[:8] == b"\x89PNG\r\n\x1a\n"
        assert struct.unpack(">II", head[16:24]) == (round(50 * inches[0]), round(50 * inches[1]))
