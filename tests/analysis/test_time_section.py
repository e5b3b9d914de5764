"""Tests of the report's time-response section and its step metrics."""

import math

import control
import numpy as np
import pytest

from analysis.loopspec import parse_loops
from analysis.sections import time_section
from analysis.sections.time_section import step_metrics
from tests.analysis.report_run import section as report_section


@pytest.mark.slow  # python-control's step response on 300001 points
def test_step_metrics_of_an_underdamped_second_order_system():
    zeta, wn = 0.3, 2.0
    t = np.linspace(0, 30, 300001)
    y = control.step_response(control.tf([wn**2], [1, 2 * zeta * wn, wn**2]), t).outputs
    m = step_metrics(t, y, 1.0)
    assert m.overshoot == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)),
                                        rel=1e-6)
    # settling: the last time |y - 1| > 2 %, found here by a direct scan
    outside = np.nonzero(np.abs(y - 1) > 0.02)[0]
    assert m.settling_time == pytest.approx(t[outside[-1] + 1], abs=2e-4)


def test_unsettled_response_and_bad_final_value():
    t = np.linspace(0, 1, 101)
    assert math.isinf(step_metrics(t, 1 - np.exp(-t), 1.0).settling_time)
    with pytest.raises(ValueError, match="final_value must be finite and non-zero"):
        step_metrics(t, t, 0.0)


def test_pid_step_matches_python_control_on_the_rational_loop(full_report):
    sec = report_section(full_report, "Per-axis loop of the UAM: " + time_section.TITLE)
    # T = (s^2 + 3 s + 0.1)/(2 s^2 + 3 s + 0.1), simulated by python-control
    t = np.linspace(0, time_section.HORIZON, 600001)
    y = control.step_response(control.tf([1, 3, 0.1], [2, 3, 0.1]), t).outputs
    ref = step_metrics(t, y, 1.0)
    cells = sec.summary["PID"]
    assert cells["overshoot"] == f"{ref.overshoot:.3g} %"
    got = float(cells["settling time (2 %)"].split()[0])
    assert got == pytest.approx(ref.settling_time, abs=time_section.HORIZON / 3000)


def test_unstable_loop_is_reported_not_drawn(tmp_path):
    loops = parse_loops(["pid:kp=1"], plant="1/(s^1.5 - 1)")
    sec = time_section.build(tmp_path, loops)
    assert sec.summary[loops[0].name] == {"overshoot": "unstable",
                                          "settling time (2 %)": "unstable"}
    assert "Not drawn (closed loop unstable)" in sec.markdown
