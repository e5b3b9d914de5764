"""fotf.bode_plot / nyquist_plot / nichols_plot / frequency_response.

The plotted data are read back from python-control's ControlPlot and compared with
the exact response, ``G(1j*omega)`` and closed forms written here with numpy; the
default grid is checked against the dominance bound worked out by hand.
"""

import math

import control
import matplotlib.pyplot as plt
import numpy as np
import pytest

import fotf

OMEGA = np.logspace(-2, 2, 41)


def _l(s):
    s = np.asarray(s, dtype=complex)
    return 2 / (s**0.5 * (s + 1))


@pytest.fixture
def G():
    return fotf.fotf("1/(s^0.5 + 1)", name="G")


@pytest.fixture
def L():
    return fotf.fotf("2/(s^0.5*(s + 1))", name="L")


@pytest.fixture
def P():
    return control.tf([1.0], [1.0, 1.0], name="P")


def _same_phase(phase_deg, values):
    """Plotted (shifted, unwrapped) phase in degrees agrees with arg(values)."""
    return np.allclose(
        np.exp(1j * np.radians(phase_deg)), values / np.abs(values), rtol=0, atol=1e-12
    )


# -------------------------------------------------------------- default grid
@pytest.mark.parametrize(
    ("system", "limits"),
    [
        # W_hi = (1/eps)^(1/alpha), W_lo = eps^(1/alpha) with eps = 0.1, out to decades
        ("1/(s^0.5 + 1)", (1e-2, 1e2)),
        ("1/(s^2 + 1)", (1e-1, 1e1)),  # 10^(+-1/2) -> one decade: python-control's
        ("1/(s + 10)", (1e0, 1e2)),  # python-control's [a/10, 10 a]
        ("1/(s^0.3 + 1)", (1e-4, 1e4)),  # 10^(+-10/3), clipped to freq.omega_limits
        ("1/s^0.5", (1e-1, 1e1)),  # no corner: the feature 1
        ("exp(-2*s)/s^0.5", (1e-2, 1e1)),  # the delay feature 1/tau = 0.5, +-1 decade
    ],
)
def test_default_frequency_range(system, limits):
    w = fotf.default_frequency_range(fotf.fotf(system))
    assert (w[0], w[-1]) == pytest.approx(limits, rel=1e-12)
    assert w.size == control.config.defaults["freqplot.number_of_samples"]
    assert np.allclose(np.diff(np.log10(w)), np.log10(w[1] / w[0]), rtol=1e-9)


def test_default_frequency_range_options(G, P):
    # two periphery decades: eps = 0.01 -> (1/eps)^(1/0.5) = 1e4
    w = fotf.default_frequency_range(G, feature_periphery_decades=2, omega_num=11)
    assert (w[0], w[-1], w.size) == pytest.approx((1e-4, 1e4, 11), rel=1e-12)
    # a list: the union; an FRD: its own frequencies, as they are
    frd = control.frd(np.ones(3), [0.5, 1.0, 300.0])
    w = fotf.default_frequency_range([P, frd])
    assert (w[0], w[-1]) == pytest.approx((0.1, 300.0), rel=1e-12)
    # a discrete-time system: python-control's own default
    Pd = control.tf([1.0], [1.0, -0.5], dt=0.1)
    ref = control.frequency_response(Pd).omega
    w = fotf.default_frequency_range([Pd])
    assert (w[0], w[-1]) == pytest.approx((ref[0], ref[-1]), rel=1e-12)
    resp = fotf.frequency_response([G, Pd])
    assert resp[1].omega[-1] < np.pi / 0.1 <= resp[0].omega[-1]
    z = np.exp(1j * resp[1].omega * 0.1)
    assert np.allclose(resp[1].frdata[0, 0], 1 / (z - 0.5), rtol=1e-13)
    # Hz: whole decades in Hz
    w = fotf.default_frequency_range(G, Hz=True)
    assert (w[0] / (2 * np.pi), w[-1] / (2 * np.pi)) == pytest.approx((1e-3, 1e2), rel=1e-12)
    # the clip follows freq.omega_limits
    fotf.set_defaults(freq__omega_limits=(1e-1, 1e1))
    try:
        w = fotf.default_frequency_range(G)
    finally:
        fotf.reset_defaults()
    assert (w[0], w[-1]) == pytest.approx((0.1, 10.0), rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "exc", "words"),
    [
        ({"feature_periphery_decades": 0}, ValueError, "feature_periphery_decades"),
        ({"omega_num": 1}, ValueError, "omega_num must be an integer >= 2, got 1"),
        ({"omega_num": 2.5}, TypeError, "omega_num must be an integer >= 2, got 2.5"),
    ],
)
def test_default_frequency_range_bad_input(kwargs, exc, words, G):
    with pytest.raises(exc, match=words):
        fotf.default_frequency_range(G, **kwargs)


# --------------------------------------------------------------- responses
def test_frequency_response_of_a_mixed_list(G, P):
    frd = control.frd(G(1j * OMEGA[:5]), OMEGA[:5], name="D")
    resp = fotf.frequency_response([G, P, frd])
    assert isinstance(resp, control.FrequencyResponseList)
    assert [r.sysname for r in resp] == ["G", "P", "D"]
    w = resp[0].omega
    assert (w[0], w[-1]) == pytest.approx((1e-2, 1e2), rel=1e-12)
    assert np.array_equal(resp[0].frdata[0, 0], G(1j * w))
    assert np.allclose(resp[0].frdata[0, 0], 1 / ((1j * w) ** 0.5 + 1), rtol=1e-15, atol=0)
    assert np.allclose(resp[1].frdata[0, 0], 1 / (1j * w + 1), rtol=1e-14, atol=0)
    assert resp[2] is frd  # response data keep their own frequencies


def test_frequency_response_grids(G):
    resp = fotf.frequency_response(G, [0.1, 10.0])  # a list of two is a range
    assert (resp.omega[0], resp.omega[-1], resp.omega.size) == pytest.approx((0.1, 10.0, 1000))
    resp = fotf.frequency_response(G, omega_limits=(1.0, 2.0), omega_num=3)
    assert np.allclose(resp.omega, [1.0, np.sqrt(2.0), 2.0], rtol=1e-14)
    assert np.array_equal(resp.frdata[0, 0], G(1j * resp.omega))
    resp = fotf.frequency_response(G, OMEGA, squeeze=False)
    assert resp.magnitude.shape == (1, 1, OMEGA.size)


@pytest.mark.parametrize(
    ("data", "kwargs", "exc", "words"),
    [
        ("1/(s+", {}, fotf.FOTFParseError, "expected a number"),  # strings are systems
        ([], {}, ValueError, "at least one system"),
        ([fotf.fotf("1/s"), None], {}, TypeError, r"data\[1\] must be a string.*NoneType"),
        (fotf.fotf("1/s"), {"omega": [-1.0, 1.0, 2.0]}, ValueError, "omega must hold"),
        (fotf.fotf("1/s"), {"omega_limits": (2.0, 1.0)}, ValueError, "omega_limits"),
    ],
)
def test_frequency_response_bad_input(data, kwargs, exc, words):
    with pytest.raises(exc, match=words):
        fotf.frequency_response(data, **kwargs)


# ------------------------------------------------------------------- plots
def test_bode_plot_draws_the_exact_responses(G, P):
    fig, axs = plt.subplots(2, 1)
    frd = control.frd(G(1j * OMEGA[:7]), OMEGA[:7], name="D")
    cplt = fotf.bode_plot([G, P, frd], OMEGA, ax=axs)  # the FRD keeps its 7 points
    assert isinstance(cplt, control.ControlPlot)
    assert cplt.figure is fig and cplt.axes[0, 0] is axs[0]
    mag, phase = cplt.lines[0, 0], cplt.lines[1, 0]
    assert [line.get_label() for line in mag] == ["G", "P", "D"]
    refs = [G(1j * OMEGA), 1 / (1j * OMEGA + 1), G(1j * OMEGA[:7])]
    for m, p, ref in zip(mag, phase, refs, strict=True):
        assert np.allclose(m.get_ydata(), np.abs(ref), rtol=1e-14, atol=0)
        assert _same_phase(p.get_ydata(), ref)
    assert np.allclose(mag[0].get_xdata(), OMEGA, rtol=1e-15)


def test_bode_plot_default_grid_and_keywords(G):
    cplt = fotf.bode_plot(G, dB=True, label="exact")
    line = cplt.lines[0, 0][0]
    w = line.get_xdata()
    assert (w[0], w[-1]) == pytest.approx((1e-2, 1e2), rel=1e-12)
    assert np.allclose(line.get_ydata(), 20 * np.log10(np.abs(G(1j * w))), rtol=1e-13)
    assert line.get_label() == "exact"
    plt.close("all")
    cplt = fotf.bode_plot(G, Hz=True, omega_limits=(0.1, 10.0), omega_num=5)
    assert np.allclose(cplt.lines[0, 0][0].get_xdata(), np.logspace(-1, 1, 5) / (2 * np.pi))


def test_bode_display_margins_are_exact(L):
    gm, pm, sm, wpc, wgc, wms = fotf.stability_margins(L)
    w = np.logspace(-2, 2, 30)  # coarse: python-control's FRD margins are off here
    sampled_pm = control.stability_margins(L.frequency_response(w))[1]
    assert abs(sampled_pm - pm) > 1e-2
    cplt = fotf.bode_plot(L, w, display_margins=True)
    ax_phase = cplt.axes[1, 0]
    # python-control draws the phase margin as a segment [wgc, wgc] x [-180 + pm, -180]
    segments = [
        line
        for line in ax_phase.get_lines()
        if len(line.get_xdata()) == 2 and line.get_xdata()[0] == line.get_xdata()[1]
    ]
    seg = [line for line in segments if line.get_ydata()[1] == -180.0]
    assert len(seg) == 1
    assert seg[0].get_xdata()[0] == pytest.approx(wgc, rel=1e-12)
    assert seg[0].get_ydata()[0] == pytest.approx(-180.0 + pm, rel=1e-12)
    assert f"Pm = {pm:.2f} deg" in cplt.axes[0, 0].get_title()
    # python-control's own name is restored afterwards
    import control.freqplot as ct_freqplot
    import control.margins as ct_margins

    assert ct_freqplot.stability_margins is ct_margins.stability_margins


def test_bode_display_margins_of_a_transfer_function_are_exact(P):
    L = control.tf([4.0], [1.0, 2.0, 1.0], name="T")  # 4/(s+1)^2: |L| = 1 at w = sqrt(3)
    cplt = fotf.bode_plot(L, np.logspace(-1, 1, 20), display_margins=True)
    wgc = math.sqrt(3.0)
    pm = 180.0 - 2 * math.degrees(math.atan(wgc))
    assert f"Pm = {pm:.2f} deg (at {wgc:.2f} rad/s)" in cplt.axes[0, 0].get_title()


def test_nyquist_plot_draws_the_exact_response(L, P):
    fig, ax = plt.subplots()
    cplt = fotf.nyquist_plot([L, P], OMEGA, ax=ax, max_curve_magnitude=1e6)
    assert cplt.figure is fig and len(cplt.lines) == 2
    primary, mirror = cplt.lines[0][0][0], cplt.lines[0][2][0]  # [primary, scaled, mirror, ..]
    xy = primary.get_xydata()
    assert np.allclose(xy[:, 0] + 1j * xy[:, 1], _l(1j * OMEGA), rtol=1e-12, atol=0)
    xy = mirror.get_xydata()
    assert np.allclose(xy[:, 0] + 1j * xy[:, 1], np.conj(_l(1j * OMEGA)), rtol=1e-12, atol=0)
    xy = cplt.lines[1][0][0].get_xydata()
    assert np.allclose(xy[:, 0] + 1j * xy[:, 1], 1 / (1j * OMEGA + 1), rtol=1e-12, atol=1e-15)
    assert primary.get_label() == "L"


def test_nyquist_plot_default_grid_uses_two_decades(G):
    cplt = fotf.nyquist_plot(G, omega_num=50)
    xy = cplt.lines[0][0][0].get_xydata()
    w = np.logspace(-4, 4, 50)  # eps = 0.01 -> (1/eps)^(1/0.5)
    assert np.allclose(xy[:, 0] + 1j * xy[:, 1], G(1j * w), rtol=1e-12, atol=0)


def test_nichols_plot_draws_the_exact_response(G, P):
    cplt = fotf.nichols_plot([G, P], OMEGA)
    assert len(cplt.lines) == 2
    for lines, ref in zip(cplt.lines, [G(1j * OMEGA), 1 / (1j * OMEGA + 1)], strict=True):
        xy = lines[0].get_xydata()
        assert np.allclose(xy[:, 1], 20 * np.log10(np.abs(ref)), rtol=1e-13)
        assert _same_phase(xy[:, 0], ref)


def test_fopid_and_lti_methods_route_to_the_fotf_plots(G):
    C = fotf.FOPID(3.0, 0.1, 1.0, 0.1, 0.8)
    cplt = fotf.bode_plot(C, OMEGA)
    assert np.allclose(cplt.lines[0, 0][0].get_ydata(), np.abs(C(1j * OMEGA)), rtol=1e-13)
    plt.close("all")
    for method in ("bode_plot", "nyquist_plot", "nichols_plot"):
        via_method = getattr(G, method)(OMEGA)
        via_function = getattr(fotf, method)(G, OMEGA)
        assert np.array_equal(
            np.ravel(via_method.lines)[0][0].get_xydata(),
            np.ravel(via_function.lines)[0][0].get_xydata(),
        )
        plt.close("all")


@pytest.mark.parametrize("plot", [fotf.bode_plot, fotf.nyquist_plot])
def test_plot_keywords_follow_python_control(plot, G):
    # unknown keywords reach matplotlib as in control.bode_plot/nyquist_plot, whose own
    # kwargs tests expect AttributeError ("unexpected keyword argument 'nonsense'")
    with pytest.raises(AttributeError, match="nonsense"):
        plot(G, OMEGA, nonsense=1)
    plt.close("all")


# --- issue 21: an unnamed FRD plots; absurd ranges are refused before matplotlib overflows ---


def test_bode_plot_of_an_unnamed_frd():
    frd = control.frd([1, 0.5], [1.0, 10.0])
    cplt = fotf.bode_plot(frd)
    mag = cplt.lines[0, 0][0].get_ydata()
    assert np.allclose(mag, [1.0, 0.5])
    assert cplt.lines[0, 0][0].get_label() == frd.name
    plt.close("all")


@pytest.mark.parametrize("plot", [fotf.bode_plot, fotf.nichols_plot, fotf.nyquist_plot])
def test_plot_refuses_a_range_matplotlib_cannot_draw(plot):
    G = fotf.fotf("1/(s^0.5 + 1)")
    with pytest.raises(ValueError, match="omega"):
        plot(G, omega_limits=(1e-300, 1e300))
    plt.close("all")
