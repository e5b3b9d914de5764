"""Per-axis loop analysis against independent references.

References: the controller formula evaluated directly with numpy, python-control's
polynomial margins for the integer PID loop, brute force on a 2e6-point grid for the
FOPID loop, and the roots of the characteristic polynomial (numpy) for Matignon.
"""

import math

import control as ct
import numpy as np
import pytest

import fotf
from analysis.freqplot import exact_bode_plot, exact_frequency_responses, exact_nyquist_plot
from analysis.loop import (
    axis_loop,
    fmt_angle,
    fmt_value,
    loop_report,
    markdown_table,
)
from analysis.sections import loop_section, stability_section
from tests.analysis.report_run import section as report_section

KP, KI, KD, LAM, MU = 3.0, 0.1, 1.0, 0.1, 0.8


def _fopid_loop_direct(w, kp=KP, ki=KI, kd=KD, lam=LAM, mu=MU):
    s = 1j * w
    return (kp + ki * s ** (-lam) + kd * s**mu) / s


def test_axis_loop_matches_controller_formula():
    w = np.logspace(-3, 3, 37)
    s = 1j * w
    pid = axis_loop("pid", kp=KP, ki=KI, kd=KD)
    assert np.allclose(pid(s), (KP + KI / s + KD * s) / s, rtol=1e-13)
    fo = axis_loop("fopid", kp=KP, ki=KI, kd=KD, lam=LAM, mu=MU)
    assert np.allclose(fo(s), _fopid_loop_direct(w), rtol=1e-13)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"controller": "pi"}, "controller"),
        ({"kp": -1.0}, "kp"),
        ({"controller": "fopid", "mu": 1.5}, "mu"),
        ({"controller": "fopid", "lam": -0.1}, "lam"),
    ],
)
def test_axis_loop_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        axis_loop(**kwargs)


@pytest.mark.parametrize(
    ("kp", "ki", "kd"), [(KP, KI, KD), (KP, KI, 0.5), (1.0, 2.0, 0.2), (2.0, 5.0, 0.05)]
)
def test_pid_margins_against_python_control(kp, ki, kd):
    rep = loop_report(axis_loop("pid", kp=kp, ki=ki, kd=kd), "PID")
    ref = ct.stability_margins(ct.tf([kd, kp, ki], [1, 0, 0]))
    ours = (
        rep.margins.gm,
        rep.margins.pm,
        rep.margins.sm,
        rep.margins.wpc,
        rep.margins.wgc,
        rep.margins.wms,
    )
    for a, b in zip(ours, ref, strict=True):
        b = float(b)
        if math.isnan(b):
            assert math.isnan(a)
        else:
            assert a == pytest.approx(b, rel=1e-9)


def test_pid_closed_loop_and_sensitivity():
    rep = loop_report(axis_loop("pid"), "PID")
    # closed loop: (1 + kd) s^2 + kp s + ki
    roots = np.roots([1 + KD, KP, KI])
    assert rep.closed_loop.stable == bool(np.all(roots.real < 0))
    assert rep.closed_loop.stable
    # S = s^2 / ((1+kd) s^2 + kp s + ki): |S|^2 = w^4/((ki - 2w^2)^2 + 9 w^2) increases
    # monotonically to 1/(1+kd)^2, so Ms = 1/(1+kd) as omega -> inf
    assert rep.ms == pytest.approx(1 / (1 + KD), rel=1e-12)
    assert rep.w_ms == math.inf
    # bandwidth of T against python-control on the same closed loop
    T = ct.tf([KD, KP, KI], [1 + KD, KP, KI])
    assert rep.bandwidth == pytest.approx(ct.bandwidth(T), rel=1e-9)
    assert rep.open_loop.stable is False


@pytest.fixture(scope="module")
def fopid_brute():
    """The FOPID loop on 2e6 log points in [1e-3, 1e4]."""
    x = np.linspace(np.log(1e-3), np.log(1e4), 2_000_000)
    w = np.exp(x)
    v = _fopid_loop_direct(w)
    return x, w, v


def test_fopid_margins_against_brute_force(fopid_brute):
    x, w, v = fopid_brute
    rep = loop_report(axis_loop("fopid"), "FOPID")
    m = rep.margins
    g = np.log(np.abs(v))
    i = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    assert i.size == 1
    wgc = np.exp(x[i] - g[i] * (x[i + 1] - x[i]) / (g[i + 1] - g[i]))[0]
    assert m.wgc == pytest.approx(wgc, rel=1e-6)
    pm = np.degrees(np.angle(_fopid_loop_direct(np.array([wgc]))))[0] + 180
    assert m.pm == pytest.approx(pm, abs=1e-4)
    # no crossing of the negative real axis on the grid -> gm = inf
    neg_cross = (np.sign(v.imag[:-1]) != np.sign(v.imag[1:])) & (v.real[:-1] < 0)
    assert not neg_cross.any()
    assert m.gm == math.inf and math.isnan(m.wpc)
    # |1 + L| decreases towards its limit 1: no stationary minimum -> sm = inf
    d = np.abs(1 + v)
    assert np.all(np.diff(d) < 0)
    assert m.sm == math.inf
    # sensitivity peak: sup |S| = 1 as omega -> inf (|S| < 1 on the whole grid)
    assert np.max(1 / d) < 1
    assert rep.ms == pytest.approx(1.0, abs=1e-12)
    # bandwidth of T = L/(1+L): first -3 dB crossing on the grid
    t = np.abs(v / (1 + v))
    k = np.nonzero(t < 10 ** (-3 / 20))[0][0]
    assert w[k - 1] <= rep.bandwidth <= w[k]


def test_fopid_closed_loop_matignon_by_numpy_roots():
    # s^1.1 + s^0.9 + 3 s^0.1 + 0.1 = P(w) with w = s^0.1: w^11 + w^9 + 3 w + 0.1
    coef = np.zeros(12)
    coef[0], coef[2], coef[10], coef[11] = 1.0, 1.0, 3.0, 0.1
    roots = np.roots(coef)
    stable = bool(np.all(np.abs(np.angle(roots)) > 0.1 * math.pi / 2))
    rep = loop_report(axis_loop("fopid"), "FOPID")
    assert rep.closed_loop.stable == stable
    assert rep.sensitivity.stable == stable
    assert rep.closed_loop.q == pytest.approx(0.1)


def test_markdown_table_rows():
    reps = [loop_report(axis_loop("pid"), "PID"), loop_report(axis_loop("fopid"), "FOPID")]
    table = markdown_table(reps).splitlines()
    assert len(table) == 4
    assert all(line.count("|") == table[0].count("|") for line in table)
    assert table[3].startswith("| FOPID |")


def test_loop_report_rejects_delay():
    L = axis_loop("fopid")
    from fotf import FOTF

    delayed = FOTF(L.num, L.num_orders, L.den, L.den_orders, delay=0.1)
    with pytest.raises(ValueError, match="delay"):
        loop_report(delayed, "delayed")


def test_frequency_responses_are_exact():
    w = np.logspace(-2, 2, 11)
    frd = fotf.fotf(axis_loop("fopid"), name="FO").frequency_response(w)
    assert frd.name == "FO"
    assert np.allclose(frd.frdata[0, 0], _fopid_loop_direct(w), rtol=1e-13)


def test_deprecated_freqplot_names_delegate_to_fotf():
    w = np.logspace(-2, 2, 11)
    with pytest.warns(DeprecationWarning, match="fotf.frequency_response"):
        (frd,) = exact_frequency_responses(axis_loop("fopid"), omega=w, labels=["FO"])
    assert frd.name == "FO"
    assert np.allclose(frd.frdata[0, 0], _fopid_loop_direct(w), rtol=1e-13)
    with pytest.warns(DeprecationWarning), pytest.raises(ValueError, match="labels"):
        exact_frequency_responses([axis_loop("pid")], labels=["a", "b"])
    with pytest.warns(DeprecationWarning), pytest.raises(TypeError, match=r"systems\[1\]"):
        exact_frequency_responses(["1/s", None])
    with pytest.warns(DeprecationWarning), pytest.raises(TypeError, match="omega"):
        exact_frequency_responses("1/s", "x")
    # frequencies as given, in their order (a list of two is two frequencies)
    with pytest.warns(DeprecationWarning):
        (frd,) = exact_frequency_responses(axis_loop("fopid"), omega=[2.0, 1.0])
    assert np.allclose(frd.frdata[0, 0], _fopid_loop_direct(np.array([2.0, 1.0])), rtol=1e-13)
    # without omega the old grid: freq.omega_num points in freq.omega_limits
    with pytest.warns(DeprecationWarning):
        (frd,) = exact_frequency_responses(axis_loop("pid"))
    lo, hi = fotf.get_default("freq.omega_limits")
    assert frd.omega.size == fotf.get_default("freq.omega_num")
    assert frd.omega[0] == pytest.approx(lo, rel=1e-12)
    assert frd.omega[-1] == pytest.approx(hi, rel=1e-12)
    with pytest.warns(DeprecationWarning, match="fotf.nyquist_plot"):
        nyq = exact_nyquist_plot(axis_loop("fopid"), omega=w, max_curve_magnitude=1e6)
    xy = nyq.lines[0][0][0].get_xydata()
    assert np.allclose(xy[:, 0] + 1j * xy[:, 1], _fopid_loop_direct(w), rtol=1e-12)


def test_plots_draw_on_given_axes():
    import matplotlib.pyplot as plt

    w = np.logspace(-2, 2, 50)
    fig, axs = plt.subplots(2, 1)
    with pytest.warns(DeprecationWarning, match="fotf.bode_plot"):
        cplt = exact_bode_plot([axis_loop("pid"), axis_loop("fopid")], omega=w, ax=axs)
    assert cplt.figure is fig
    # magnitude lines carry the exact values
    ydata = cplt.lines[0, 0][1].get_ydata()
    assert np.allclose(ydata, np.abs(_fopid_loop_direct(w)), rtol=1e-12)
    assert [line.get_label() for line in cplt.lines[0, 0]] == ["G1", "G2"]
    fig2, ax2 = plt.subplots()
    nyq = fotf.nyquist_plot(axis_loop("fopid"), omega=w, ax=ax2)
    assert nyq.figure is fig2


def test_section_builder(full_report, fopid_brute):
    # the sections as the report of the whole suite built them (tests/conftest.py)
    sec = report_section(full_report, loop_section.TITLE)
    assert sec.title == "Per-axis loop: exact frequency analysis"
    for name in ("bode.png", "nyquist.png"):
        path = full_report.markdown.parent / name
        assert path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({name})" in sec.markdown
    # numbers computed independently (brute force / closed form) appear in the text
    x, w, v = fopid_brute
    g = np.log(np.abs(v))
    i = np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    wgc = float(np.exp(x[i] - g[i] * (x[i + 1] - x[i]) / (g[i + 1] - g[i]))[0])
    pm = float(np.degrees(np.angle(_fopid_loop_direct(np.array([wgc]))))[0] + 180)
    assert f"| {fmt_angle(pm)} | {fmt_value(wgc)} |" in sec.markdown
    assert f"| {fmt_value(1 / (1 + KD))} (at ∞) |" in sec.markdown  # PID Ms
    # the verdicts are in the stability section
    stab = report_section(full_report, stability_section.TITLE).markdown
    assert "s^1.1 + s^0.9 + 3 s^0.1 + 0.1" in stab
    assert "2 s^2 + 3 s + 0.1" in stab
    assert stab.count("**stable**") == 2
    # open loop: L = C/s has its only poles at the origin, of order 2 (PID), 1 + lam
    assert "open-loop poles: s = 0 (order 2)." in stab
    assert f"open-loop poles: s = 0 (order {1 + LAM:g})." in stab
