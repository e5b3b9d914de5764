"""Peer cases from python-control control/tests/timeresp_test.py (continuous SISO).

siso_ss1: A = [[1, -2], [3, -4]], B = [5, 7], C = [6, 8], D = 9 (as a FOTF below);
siso_ss2: the same with D = 0. Tables and ``decimal=4`` are python-control's.
"""

import control
import numpy as np
import pytest

import fotf
from fotf import FOTF, forced_response, impulse_response, step_response

SS1 = control.ss([[1.0, -2.0], [3.0, -4.0]], [[5.0], [7.0]], [[6.0, 8.0]], [[9.0]])
SS2 = control.ss(SS1.A, SS1.B, SS1.C, 0)
T = np.linspace(0, 1, 10)
YSTEP = np.array([9., 17.6457, 24.7072, 30.4855, 35.2234,
                  39.1165, 42.3227, 44.9694, 47.1599, 48.9776])
YIMPULSE = np.array([86., 70.1808, 57.3753, 46.9975, 38.5766,
                     31.7344, 26.1668, 21.6292, 17.9245, 14.8945])


@pytest.fixture(params=["ss", "tf", "fotf"])
def siso_ss1(request):
    """siso_ss1 as python-control's StateSpace, its TransferFunction, or a FOTF."""
    if request.param == "ss":
        return SS1
    tf = control.ss2tf(SS1)
    if request.param == "tf":
        return tf
    return fotf.FOTF(np.trim_zeros(tf.num[0][0], "f"), [2.0, 1.0, 0.0],
                     tf.den[0][0], [2.0, 1.0, 0.0])


def _fotf(sys):
    if isinstance(sys, FOTF):
        return sys
    tf = control.tf(sys)
    num = np.trim_zeros(np.asarray(tf.num[0][0], float), "f")
    den = np.asarray(tf.den[0][0], float)
    return FOTF(num, np.arange(num.size)[::-1].astype(float), den,
                np.arange(den.size)[::-1].astype(float))


def test_step_response_siso(siso_ss1):
    # timeresp_test.py::TestTimeresp::test_step_response_siso
    r = step_response(_fotf(siso_ss1), T)
    np.testing.assert_array_almost_equal(r.time, T)
    np.testing.assert_array_almost_equal(r.outputs, YSTEP, decimal=4)


def test_forced_response_step(siso_ss1):
    # timeresp_test.py::TestTimeresp::test_forced_response_step (siso_ss1, siso_tf2)
    r = forced_response(_fotf(siso_ss1), T, np.ones_like(T))
    np.testing.assert_array_almost_equal(r.time, T)
    np.testing.assert_array_almost_equal(r.outputs, YSTEP, decimal=4)


def test_impulse_response_siso():
    # timeresp_test.py::TestTimeresp::test_impulse_response_siso (siso_ss2)
    r = impulse_response(_fotf(SS2), T)
    np.testing.assert_array_almost_equal(r.outputs, YIMPULSE, decimal=4)


def test_impulse_response_warnD():
    # timeresp_test.py::TestTimeresp::test_impulse_response_warnD: siso_ss1 has D = 9
    with pytest.warns(UserWarning, match="direct feedthrough"):
        r = impulse_response(_fotf(SS1), T)
    # the Dirac part is dropped: what remains is siso_ss2's response
    np.testing.assert_array_almost_equal(r.outputs, YIMPULSE, decimal=4)


@pytest.mark.parametrize(
    "u, ytrue",
    [(np.ones(10), 0.5 * T**2), (T.copy(), T**3 / 6.0)],
    ids=["ones", "linear"],
)
def test_lsim_double_integrator(u, ytrue):
    # timeresp_test.py::TestTimeresp::test_lsim_double_integrator (x0 = 0 cases,
    # decimal=6): 1/s^2 driven by a constant and by a ramp
    r = forced_response(fotf.fotf("1/s^2"), T, u)
    np.testing.assert_array_almost_equal(r.outputs, ytrue, decimal=6)


def test_step_nostates():
    # timeresp_test.py::TestTimeresp::test_step_nostates (continuous): G = 1
    r = step_response(fotf.fotf("1"), T)
    np.testing.assert_array_equal(r.outputs, np.ones(T.size))


def test_step_pole_cancellation():
    # timeresp_test.py::TestTimeresp::test_step_pole_cancellation: the responses of
    # pole_cancellation and no_pole_cancellation agree (python-control compares
    # their step_info; here the step responses themselves, atol 1e-3 of 1)
    G = fotf.fotf("(1.067e5*s + 5.791e4)/(10.67*s^2 + 1.067e5*s + 5.791e4)")
    H = fotf.fotf("1.881e6/(188.1*s + 1.881e6)")
    t = np.linspace(0, 1e-3, 201)
    np.testing.assert_allclose(step_response(G, t).outputs, step_response(H, t).outputs,
                               atol=1e-3)


@pytest.mark.parametrize("tfsys, tfinal", [(control.tf(1, [1, .5]), 13.81551),
                                           (control.tf(1, [1, .5, 0]), 25)])
def test_auto_generated_time_vector_tfinal(tfsys, tfinal):
    # timeresp_test.py::TestTimeresp::test_auto_generated_time_vector_tfinal
    # (continuous cases): a pole at 0.5 simulates for 13.81551 s, with a pole at 0
    # as well for 25 s (rtol 1e-4)
    G = fotf.FOTF([1.0], [0.0], np.asarray(tfsys.den[0][0], float),
                  np.arange(len(tfsys.den[0][0]))[::-1].astype(float))
    t = step_response(G).time
    np.testing.assert_allclose(t[-1], tfinal, rtol=1e-4)
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)


@pytest.mark.parametrize("fun", [step_response, impulse_response])
def test_default_timevector_functions_c(fun):
    # timeresp_test.py::TestTimeresp::test_default_timevector_functions_c
    G = fotf.fotf("1/(s^2 + 0.5*s)")
    assert len(fun(G, T_num=10).time) == 10  # the legacy names T_num, T
    assert len(fun(G, timepts_num=10).time) == 10
    t = fun(G, T=100.0).time
    np.testing.assert_allclose(t[-1], 100.0, atol=0.5 * np.diff(t).max())
    # python-control's own grid, point for point
    ref = (control.step_response if fun is step_response else control.impulse_response)(
        control.tf(1, [1, 0.5, 0]))
    np.testing.assert_allclose(fun(G).time, ref.time, rtol=1e-12)
