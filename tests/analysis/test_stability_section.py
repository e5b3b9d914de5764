"""Tests of the report's w-plane stability section."""

import numpy as np
import pytest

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
