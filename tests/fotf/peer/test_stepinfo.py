"""Peer cases from python-control control/tests/timeresp_test.py: step_info.

The expected dictionaries are python-control's (MATLAB's for siso_tf_step_matlab);
``assert_step_info_match`` below is python-control's tolerance rule: times to
``dt`` of python-control's own default grid, values to ``rtol = 5e-3``.
"""

import math

import control
import numpy as np
import pytest
from control.timeresp import _ideal_tfinal_and_dt
from scipy.linalg import expm
from scipy.optimize import brentq

import fotf

NAN, INF = math.nan, math.inf
CASES = {
    "siso_tf_type1": (
        control.tf(1, [1, 1, 0]),
        {"RiseTime": NAN, "SettlingTime": NAN, "SettlingMin": NAN, "SettlingMax": NAN,
         "Overshoot": NAN, "Undershoot": NAN, "Peak": INF, "PeakTime": INF,
         "SteadyStateValue": NAN},
    ),
    "siso_tf_kpos": (
        control.tf([-1, 1], [1, 1, 1]),
        {"RiseTime": 1.242, "SettlingTime": 9.110, "SettlingMin": 0.90, "SettlingMax": 1.208,
         "Overshoot": 20.840, "Undershoot": 28.0, "Peak": 1.208, "PeakTime": 4.282,
         "SteadyStateValue": 1.0},
    ),
    "siso_tf_kneg": (
        control.tf([1, -1], [1, 1, 1]),
        {"RiseTime": 1.242, "SettlingTime": 9.110, "SettlingMin": -1.208,
         "SettlingMax": -0.90, "Overshoot": 20.840, "Undershoot": 28.0, "Peak": 1.208,
         "PeakTime": 4.282, "SteadyStateValue": -1.0},
    ),
    "siso_tf_step_matlab": (
        control.tf([1, 5, 5], [1, 1.65, 5, 6.5, 2]),
        {"RiseTime": 3.8456, "SettlingTime": 27.9762, "SettlingMin": 2.0689,
         "SettlingMax": 2.6873, "Overshoot": 7.4915, "Undershoot": 0, "Peak": 2.6873,
         "PeakTime": 8.0530, "SteadyStateValue": 2.5},
    ),
}


def _fotf(tf):
    num = np.trim_zeros(np.asarray(tf.num[0][0], float), "f")
    den = np.asarray(tf.den[0][0], float)
    return fotf.FOTF(num, np.arange(num.size)[::-1].astype(float), den,
                     np.arange(den.size)[::-1].astype(float))


def assert_step_info_match(sys, info, info_ref):
    """timeresp_test.py::TestTimeresp::assert_step_info_match (continuous systems)."""
    _, dt = _ideal_tfinal_and_dt(sys, is_step=True)
    for k in ["RiseTime", "SettlingTime", "PeakTime"]:
        np.testing.assert_allclose(info[k], info_ref[k], atol=dt, err_msg=f"{k} does not match")
    for k in ["Overshoot", "Undershoot", "Peak", "SteadyStateValue"]:
        np.testing.assert_allclose(info[k], info_ref[k], rtol=5e-3,
                                   err_msg=f"{k} does not match")
    absrefinf = np.abs(info_ref["SteadyStateValue"])
    y_next = 0.8 * absrefinf / info_ref["RiseTime"] * dt if info_ref["RiseTime"] > 0 else 0
    for k in ["SettlingMin", "SettlingMax"]:
        if (np.abs(info_ref[k]) - 0.9 * absrefinf) > y_next:
            np.testing.assert_allclose(info[k], info_ref[k], rtol=1e-3)


@pytest.mark.parametrize("name", sorted(CASES))
def test_step_info(name):
    # timeresp_test.py::TestTimeresp::test_step_info (SISO continuous cases)
    sys, ref = CASES[name]
    info = fotf.step_info(_fotf(sys))
    assert set(info) == set(ref)
    assert_step_info_match(sys, info, ref)


def test_step_pole_cancellation():
    # timeresp_test.py::TestTimeresp::test_step_pole_cancellation, except the peak:
    # on the exact responses the nearly cancelled slow mode gives pole_cancellation a
    # true maximum (overshoot 0.0054 % at 1.96 ms) while no_pole_cancellation rises
    # monotonically (its supremum is the limit t -> inf, so its PeakTime is the end of
    # the horizon); python-control's sampled responses both peak at their last sample
    pole_cancellation = control.tf([1.067e05, 5.791e04], [10.67, 1.067e05, 5.791e04])
    no_pole_cancellation = control.tf([1.881e06], [188.1, 1.881e06])
    a = fotf.step_info(_fotf(no_pole_cancellation))
    b = fotf.step_info(_fotf(pole_cancellation))
    a_without, b_without = dict(a), dict(b)
    for k in ("PeakTime", "Peak", "Overshoot"):
        a_without[k] = b_without[k] = 1.0
    assert_step_info_match(no_pole_cancellation, a_without, b_without)
    assert b["Peak"] > 1.0 > a["Peak"]
    assert 0 < b["Overshoot"] < 1e-2 and a["Overshoot"] == 0.0
    np.testing.assert_allclose(a["Peak"], b["Peak"], rtol=5e-3)


def test_step_info_is_exact_not_sampled():
    # beyond python-control: the exact rise time of (1 - s)/(s^2 + s + 1), by an
    # independent expm of its companion form and Brent's method
    A = np.array([[0.0, 1.0], [-1.0, -1.0]])
    M = np.zeros((3, 3))
    M[:2, :2], M[1, 2] = A, 1.0

    def y(t):
        return np.array([1.0, -1.0]) @ expm(M * t)[:2, 2]

    rise = brentq(lambda t: y(t) - 0.9, 1.0, 3.0, xtol=1e-14) - brentq(
        lambda t: y(t) - 0.1, 0.5, 2.0, xtol=1e-14)
    info = fotf.step_info(fotf.fotf("(1 - s)/(s^2 + s + 1)"), T=30.0, T_num=500)
    assert abs(info["RiseTime"] - rise) < 1e-9
    # the peak of the exact response: y'(t) = 0, at least the sampled maximum
    peak_t = brentq(lambda t: (y(t + 1e-6) - y(t - 1e-6)), 3.5, 5.0, xtol=1e-12)
    assert abs(info["PeakTime"] - peak_t) < 1e-5
    assert abs(info["Peak"] - y(peak_t)) < 1e-10


def test_step_info_fractional_and_steady_state_from_dc_gain():
    # 1/(s^0.5 + 1): monotone, y = 1 - erfcx(sqrt t); DC gain 1 though y(T) < 1 at
    # every finite T (python-control's sampled rule would take the last sample)
    from scipy.special import erfcx

    info = fotf.step_info(fotf.fotf("1/(s^0.5 + 1)"))
    assert info["SteadyStateValue"] == 1.0
    assert info["Overshoot"] == 0.0 and info["Undershoot"] == 0.0
    t10 = brentq(lambda t: 1 - erfcx(math.sqrt(t)) - 0.1, 1e-6, 10.0, xtol=1e-14)
    t90 = brentq(lambda t: 1 - erfcx(math.sqrt(t)) - 0.9, 1.0, 1e4, xtol=1e-12)
    assert info["RiseTime"] == pytest.approx(t90 - t10, rel=1e-8)
    t98 = brentq(lambda t: 1 - erfcx(math.sqrt(t)) - 0.98, 10.0, 1e6, xtol=1e-10)
    assert info["SettlingTime"] == pytest.approx(t98, rel=1e-8)


def test_step_info_arguments():
    G = fotf.fotf("1/(s+1)")
    with pytest.raises(TypeError, match="unexpected keyword"):
        fotf.step_info(G, Tfinal=3.0)
    with pytest.raises(TypeError, match="T and timepts both given"):
        fotf.step_info(G, 3.0, T=3.0)
    with pytest.raises(ValueError, match="SettlingTimeThreshold"):
        fotf.step_info(G, SettlingTimeThreshold=0.0)
    with pytest.raises(ValueError, match="RiseTimeLimits"):
        fotf.step_info(G, RiseTimeLimits=(0.9, 0.1))
    # yfinal (legacy name of final_output) replaces the DC gain
    assert fotf.step_info(G, yfinal=2.0)["SteadyStateValue"] == 2.0
