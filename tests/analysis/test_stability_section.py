"""Tests of the report's w-plane stability section."""

import numpy as np
import pytest

import fotf
from analysis.loopspec import parse_loops
from analysis.sections import stability_section


def test_certificates_are_the_matignon_margins_of_the_roots(tmp_path):
    sec = stability_section.build(tmp_path)
    # FOPID: w^11 + w^9 + 3 w + 0.1 with w = s^0.1; PID: 2 s^2 + 3 s + 0.1
    for name, coef, q in (
        ("FOPID", [1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 3, 0.1], 0.1),
        ("PID", [2, 3, 0.1], 1.0),
    ):
        margin = np.abs(np.angle(np.roots(coef))).min() - q * np.pi / 2
        cell = sec.summary[name]["certificate"]
        assert cell.startswith(f"Matignon margin {margin:.4g} rad (q = {q:g}")
        assert sec.summary[name]["closed loop"] == "stable"


def test_unstable_loop_gets_a_negative_certificate(tmp_path):
    loops = parse_loops(["pid:kp=1"], plant="1/(s^1.5 - 2)")
    sec = stability_section.build(tmp_path, loops)
    cells = sec.summary[loops[0].name]
    assert cells["closed loop"] == "unstable"
    # s^1.5 - 2 + 1: the largest q <= 1 dividing 1.5 is 0.75, so w^2 - 1 with
    # w = s^0.75 and the root w = 1 (arg 0) inside the sector
    margin = float(cells["certificate"].split()[2])
    assert margin == pytest.approx(0.0 - 0.75 * np.pi / 2, abs=5e-4)
    assert "(q = 0.75, 2 roots in w)" in cells["certificate"]


def test_root_locus_figure_and_critical_gains_beside_the_w_plane(tmp_path):
    # the paper's loops (no finite critical gain: the gain margins are infinite) and
    # 1/(s + 1)^3 with kp = 1, whose critical gain is 8 (Routh: (1 + k) < 9)
    loops = [*stability_section.paper_loops(),
             *parse_loops(["pid:kp=1"], plant="1/(s^3 + 3*s^2 + 3*s + 1)")]
    sec = stability_section.build(tmp_path, loops)
    assert [p.name for p in sec.figures] == ["wplane.png", "rootlocus.png"]
    assert (tmp_path / "rootlocus.png").stat().st_size > 10_000
    assert "](rootlocus.png)" in sec.markdown
    for lp in loops[:2]:
        assert np.isinf(fotf.stability_margins(lp.L)[0])
        assert f"{lp.name}: none (stable for every k > 0)" in sec.markdown
    gm = fotf.stability_margins(loops[2].L)[0]
    assert gm == pytest.approx(8.0, rel=1e-9)
    assert f"{loops[2].name}: k = 8;" in sec.markdown or f"{loops[2].name}: k = 8." in sec.markdown


def test_delayed_loop_has_no_root_locus_and_says_why(tmp_path):
    loops = parse_loops(["pid:kp=1"], plant="exp(-0.2*s)/(s + 1)")
    sec = stability_section.build(tmp_path, loops)
    assert f"{loops[0].name}: no root locus (delay 0.2 s" in sec.markdown


def test_conclusion_of_a_loop_without_realisation_does_not_blame_a_delay():
    # q = 0.01: a state dimension of 223, beyond the exact routines' limit; there is no
    # delay, and the verdict is fotf.stability's (the summary said "(delay)" and
    # "the Nyquist count" for every loop without a certificate)
    from analysis import Loop
    from analysis.loop import NoCertificate

    lp = Loop("2/(3 s^1.23 + 1)", fotf.FOPID.pid(1.5, 0.3, 0.0))
    cert = lp.certificate()
    assert isinstance(cert, NoCertificate) and "max_degree" in cert.reason
    text = stability_section.conclusion(lp, cert)
    assert text.startswith("stable (PM ")
    assert "(delay)" not in text and "Nyquist" not in text and "fotf.stability" in text
