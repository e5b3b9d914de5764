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
from analysis import Loop
from analysis.loop import (
    fmt_angle,
    fmt_value,
    loop_report,
    markdown_table,
)
from analysis.paper_runs import paper_loop
from analysis.sections import loop_section, stability_section
from fotf import FOPID
from tests.analysis.report_run import section as report_section

KP, KI, KD, LAM, MU = 3.0, 0.1, 1.0, 0.1, 0.8


def _fopid_loop_direct(w, kp=KP, ki=KI, kd=KD, lam=LAM, mu=MU):
    s = 1j * w
    return (kp + ki * s ** (-lam) + kd * s**mu) / s


def test_paper_loops_match_controller_formula():
    w = np.logspace(-3, 3, 37)
    s = 1j * w
    pid = Loop("1/s", FOPID.pid(KP, KI, KD)).L
    assert np.allclose(pid(s), (KP + KI / s + KD * s) / s, rtol=1e-13)
    fo = Loop("1/s", FOPID(KP, KI, KD, LAM, MU)).L
    assert np.allclose(fo(s), _fopid_loop_direct(w), rtol=1e-13)


@pytest.mark.parametrize(
    ("kp", "ki", "kd"), [(KP, KI, KD), (KP, KI, 0.5), (1.0, 2.0, 0.2), (2.0, 5.0, 0.05)]
)
def test_pid_margins_against_python_control(kp, ki, kd):
    rep = Loop("1/s", FOPID.pid(kp, ki, kd), name="PID").report()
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
    rep = paper_loop("pid").report()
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
    rep = paper_loop("fopid").report()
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
    rep = paper_loop("fopid").report()
    assert rep.closed_loop.stable == stable
    assert rep.sensitivity.stable == stable
    assert rep.closed_loop.q == pytest.approx(0.1)


def test_markdown_table_rows():
    reps = [paper_loop("pid").report(), paper_loop("fopid").report()]
    table = markdown_table(reps).splitlines()
    assert len(table) == 4
    assert all(line.count("|") == table[0].count("|") for line in table)
    assert table[3].startswith("| FOPID |")


def test_loop_report_rejects_delay():
    L = paper_loop("fopid").L
    from fotf import FOTF

    delayed = FOTF(L.num, L.num_orders, L.den, L.den_orders, delay=0.1)
    with pytest.raises(ValueError, match="delay"):
        loop_report(delayed, "delayed")


def test_frequency_responses_are_exact():
    w = np.logspace(-2, 2, 11)
    frd = fotf.fotf(paper_loop("fopid").L, name="FO").frequency_response(w)
    assert frd.name == "FO"
    assert np.allclose(frd.frdata[0, 0], _fopid_loop_direct(w), rtol=1e-13)


def test_plots_draw_on_given_axes():
    import matplotlib.pyplot as plt

    w = np.logspace(-2, 2, 50)
    fig, axs = plt.subplots(2, 1)
    loops = [fotf.fotf(paper_loop(kind).L, name=f"G{i}")
             for i, kind in ((1, "pid"), (2, "fopid"))]
    cplt = fotf.bode_plot(loops, omega=w, ax=axs)
    assert cplt.figure is fig
    # magnitude lines carry the exact values
    ydata = cplt.lines[0, 0][1].get_ydata()
    assert np.allclose(ydata, np.abs(_fopid_loop_direct(w)), rtol=1e-12)
    assert [line.get_label() for line in cplt.lines[0, 0]] == ["G1", "G2"]
    fig2, ax2 = plt.subplots()
    nyq = fotf.nyquist_plot(paper_loop("fopid").L, omega=w, ax=ax2)
    assert nyq.figure is fig2


def test_section_builder(full_report, fopid_brute):
    # the sections as the report of the whole suite built them (tests/conftest.py)
    sec = report_section(full_report, "Per-axis loop of the UAM: " + loop_section.TITLE)
    assert sec.title == "Per-axis loop of the UAM: exact frequency analysis"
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
    # the table's note: the PID's "stability margin inf" is no infinite distance to -1,
    # |1 + L(jω)| tends to 1 + kd as ω → ∞
    note = sec.markdown.split("*Reading the table:*")[1].split("\n\n")[0]
    assert f"PID: Ms = {fmt_value(1 / (1 + KD))} (at ∞), distance {fmt_value(1 + KD)} to -1" \
        in note
    # the verdicts are in the stability section
    stab = report_section(full_report,
                          "Per-axis loop of the UAM: " + stability_section.TITLE).markdown
    assert "s^1.1 + s^0.9 + 3 s^0.1 + 0.1" in stab
    assert "2 s^2 + 3 s + 0.1" in stab
    assert stab.count("**stable**") == 2
    # open loop: L = C/s has its only poles at the origin, of order 2 (PID), 1 + lam
    assert "open-loop poles: s = 0 (order 2)." in stab
    assert f"open-loop poles: s = 0 (order {1 + LAM:g})." in stab
