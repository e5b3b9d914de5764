"""Issue 19: no silent wrong time responses.

- high-order approximations are simulated from poles/zeros/gain (cascade of
  sections), and the polynomial TransferFunction warns when python-control cannot
  simulate it;
- integer-order systems are exact on any grid (state space, matrix exponential,
  input linear between samples as in control.forced_response);
- fractional systems on a coarse grid meet timeresp.rtol by internal refinement;
- near pole-zero cancellations have a step response.

References are independent of the code under test: mpmath Talbot inversion of the
Laplace transform written here, closed forms, scipy.linalg.expm on hand-written
realisations, and python-control's own tabulated values.
"""

import warnings

import control
import mpmath as mp
import numpy as np
import pytest
from scipy.linalg import expm
from scipy.special import erfcx

import fotf
from fotf import FOTF, forced_response, impulse_response, step_response

HALF = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])  # 1 / (s^0.5 + 1)


def talbot(F, times, dps=30):
    with mp.workdps(dps):
        return np.array([float(mp.invertlaplace(F, mp.mpf(x), method="talbot")) for x in times])


def _fopid(s):
    return 3 + mp.mpf("0.1") * s ** mp.mpf("-0.1") + s ** mp.mpf("0.8")


def _loop_step(plant):
    """Laplace transform of the unit step response of feedback(FOPID * plant)."""

    def F(s):
        L = _fopid(s) * plant(s)
        return L / (1 + L) / s

    return F


C_FOPID = fotf.fotf("3 + 0.1*s^-0.1 + s^0.8")
LOOPS = {
    # the paper's FOPID on 1/s: 405.49 at t = 30 before (exact 1.0000)
    "fopid/s": (fotf.feedback(C_FOPID * fotf.fotf("1/s")), _loop_step(lambda s: 1 / s)),
    # on 1/(s^1.5 + 0.5 s^0.5 + 1): -30.47 before
    "fopid/(s^1.5+0.5s^0.5+1)": (
        fotf.feedback(C_FOPID * fotf.fotf("1/(s^1.5 + 0.5*s^0.5 + 1)")),
        _loop_step(lambda s: 1 / (s ** mp.mpf("1.5") + mp.mpf("0.5") * s ** mp.mpf("0.5") + 1)),
    ),
}
PTS = [0.5, 2.0, 5.0, 10.0, 30.0]


@pytest.mark.parametrize("name", sorted(LOOPS))
def test_approx_step_of_fopid_loops_is_within_the_approximation_error(name):
    T, F = LOOPS[name]
    ref = talbot(F, PTS)
    t = np.linspace(0, 30, 3001)  # the grid on which the old path gave 405.49
    idx = [int(round(p * 100)) for p in PTS]
    approx = step_response(T, t, method="approx").outputs[idx]
    # the default Oustaloup approximation (band 1e-3..1e3, N = 5) is off by <= 1.9e-4
    assert np.max(np.abs(approx - ref)) < 3e-4
    # and fotf's exact method agrees with the independent Talbot inversion
    exact = step_response(T, t, method="laplace").outputs[idx]
    assert np.max(np.abs(exact - ref)) < 1e-12


@pytest.mark.parametrize("name", sorted(LOOPS))
def test_polynomial_form_of_fopid_loops_warns_and_zpk_form_simulates(name):
    T, F = LOOPS[name]
    with pytest.warns(fotf.PolynomialFormWarning, match="approx.max_tf_scale"):
        H = fotf.approximate(T)
    assert issubclass(fotf.PolynomialFormWarning, RuntimeWarning)
    # the warning is right: python-control's simulation of H is garbage here
    t = np.linspace(0, 30, 3001)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bad = control.step_response(H, t).outputs[-1]
    ref = talbot(F, [30.0])[0]
    assert not abs(bad - ref) < 1e-2
    # the same approximation as poles/zeros/gain, realised as sections, is not
    z = fotf.approximate_zpk(T)
    np.testing.assert_allclose(z(1j * np.geomspace(1e-2, 1e2, 9)),
                               H(1j * np.geomspace(1e-2, 1e2, 9)), rtol=1e-9)
    good = control.step_response(z.to_ss(), t).outputs[-1]
    assert abs(good - ref) < 3e-4


def test_low_order_approximation_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", fotf.PolynomialFormWarning)
        H = fotf.approximate(HALF, order=3)
    assert H.poles().size == 7


def test_polynomial_form_limits_are_defaults():
    fotf.set_defaults(approx__max_tf_scale=10.0)
    try:
        with pytest.warns(fotf.PolynomialFormWarning, match="max_tf_scale=10"):
            fotf.approximate(HALF, order=3)
    finally:
        fotf.reset_defaults()
    # the frequency-response check of the coefficients against the factors: the
    # polynomial form of 7 factors is exact to about 1e-15, not to 1e-300
    fotf.set_defaults(approx__tf_rtol=1e-300)
    try:
        with pytest.warns(fotf.PolynomialFormWarning, match=r"approx.tf_rtol=1e-300"):
            fotf.approximate(HALF, order=3)
    finally:
        fotf.reset_defaults()


# ------------------------------------------------------- integer order: exact
A1 = np.array([[1.0, -2.0], [3.0, -4.0]])
B1 = np.array([[5.0], [7.0]])
C1 = np.array([[6.0, 8.0]])
D1 = 9.0
SS1 = control.ss(A1, B1, C1, D1)  # python-control's siso_ss1 (timeresp_test.py)
G_SS1 = FOTF([9.0, 113.0, 118.0], [2.0, 1.0, 0.0], [1.0, 3.0, 2.0], [2.0, 1.0, 0.0])


def _ss1_step_exact(t):
    # y = C A^-1 (e^{At} - I) B + D, A invertible
    Ainv = np.linalg.inv(A1)
    return np.array([(C1 @ Ainv @ (expm(A1 * x) - np.eye(2)) @ B1).item() + D1 for x in t])


def test_ss1_is_the_python_control_system():
    np.testing.assert_allclose(G_SS1(1j * np.array([0.3, 2.0])),
                               SS1(1j * np.array([0.3, 2.0])).ravel(), rtol=1e-13)


def test_forced_step_of_ss1_on_the_coarse_grid_is_exact():
    # issue 19: fotf gave 17.6400 at t = 1/9 (exact 17.645703; python-control's
    # table in tests/fotf/peer/test_timeresp.py)
    t = np.linspace(0, 1, 10)
    y = forced_response(G_SS1, t, np.ones_like(t)).outputs
    assert np.max(np.abs(y - _ss1_step_exact(t))) < 1e-12
    assert abs(y[1] - 17.645703) < 1e-6


def test_integer_order_default_is_exact_on_nonuniform_grids():
    t = np.array([0.0, 0.013, 0.2, 0.21, 0.9, 2.5])
    r = step_response(G_SS1, t)
    assert r.title.endswith("(lti)")
    assert np.max(np.abs(r.outputs - _ss1_step_exact(t))) < 1e-12
    # a ramp u = t is linear between any samples, so the response is exact:
    # y = C [A^-2 (e^{At} - I) - A^-1 t] B + D t
    Ainv = np.linalg.inv(A1)
    ramp = np.array([(C1 @ (Ainv @ Ainv @ (expm(A1 * x) - np.eye(2)) - Ainv * x) @ B1).item()
                     + D1 * x for x in t])
    y = forced_response(G_SS1, t, t).outputs
    assert np.max(np.abs(y - ramp)) < 1e-12


# ------------------------------------------------ near pole-zero cancellation
@pytest.mark.parametrize("method", ["auto", "laplace"])
@pytest.mark.parametrize("eps", [1e-3, 1e-5, 1e-9, 0.0])
def test_step_of_near_pole_zero_cancellation(eps, method):
    # (s + 1 + eps) / ((s + 1)(s + 2)): raised "does not behave as a pole" before
    # (the residue path took the round-off of a 1e-5 residue for a Laurent series)
    G = FOTF([1.0, 1.0 + eps], [1.0, 0.0], [1.0, 3.0, 2.0], [2.0, 1.0, 0.0])
    t = np.linspace(0, 6, 13)
    r = step_response(G, t, method=method)
    assert r.title.endswith("(lti)" if method == "auto" else "(laplace)")
    y = r.outputs
    # partial fractions of (s + 1 + eps) / (s (s + 1)(s + 2)), by hand
    exact = (1 + eps) / 2 - eps * np.exp(-t) + (eps - 1) / 2 * np.exp(-2 * t)
    assert np.max(np.abs(y - exact)) < 1e-14


# ---------------------------------------------- fractional: refined on coarse grids
def test_fractional_forced_on_coarse_grid_meets_rtol():
    t = np.linspace(0, 1, 10)
    y = forced_response(HALF, t, np.ones_like(t)).outputs
    exact = 1 - erfcx(np.sqrt(t))
    err = np.max(np.abs(y - exact))
    assert err < 1e-6 * np.max(np.abs(exact))
    # the plain grid method on the same points is off by 5e-5: the refinement matters
    plain = forced_response(HALF, t, np.ones_like(t), method="flmm").outputs
    assert np.max(np.abs(plain - exact)) > 1000 * err


def test_fractional_forced_ramp_on_coarse_grid_against_talbot():
    t = np.linspace(0, 2, 6)
    y = forced_response(HALF, t, t).outputs  # a ramp: linear between samples, exactly
    ref = talbot(lambda s: 1 / (s**2 * (mp.sqrt(s) + 1)), t[1:])
    assert np.max(np.abs(y[1:] - ref)) < 1e-6 * np.max(np.abs(ref))


def test_fractional_rtol_is_a_default_and_refinement_has_a_budget():
    t = np.linspace(0, 1, 10)
    exact = 1 - erfcx(np.sqrt(t))
    fotf.set_defaults(timeresp__rtol=1e-10)
    try:
        y = forced_response(HALF, t, np.ones_like(t)).outputs
        assert np.max(np.abs(y - exact)) < 1e-10
        fotf.set_defaults(timeresp__max_points=40)
        with pytest.raises(ValueError, match=r"did not reach timeresp.rtol=1e-10 within "
                           r"timeresp.max_points=40"):
            forced_response(HALF, t, np.ones_like(t))
    finally:
        fotf.reset_defaults()


def test_impulse_of_biproper_fractional_system_drops_dirac_with_warning():
    # python-control's convention (control.impulse_response warns and leaves out
    # D delta(t)), for a fractional G: (s^0.5 + 2)/(s^0.5 + 1) = 1 + 1/(s^0.5 + 1),
    # whose regular part is 1/sqrt(pi t) - erfcx(sqrt t)
    t = np.linspace(0.25, 4, 16)
    with pytest.warns(UserWarning, match=r"direct feedthrough \(D = 1\)"):
        r = impulse_response(fotf.fotf("(s^0.5 + 2)/(s^0.5 + 1)"), t)
    exact = 1 / np.sqrt(np.pi * t) - erfcx(np.sqrt(t))
    assert np.max(np.abs(r.outputs - exact)) < 1e-12
    # the grid methods still refuse the Dirac part when asked for explicitly
    with pytest.raises(ValueError, match="Dirac"):
        impulse_response(fotf.fotf("(s^0.5 + 2)/(s^0.5 + 1)"), np.linspace(0, 1, 11),
                         method="flmm")


def test_default_grid_of_a_fractional_system_reaches_its_settling():
    # 1/(s^0.5 + 1): y = 1 - erfcx(sqrt t) settles algebraically; the default horizon
    # is the first 1e-6 * 2^k after whose half y stays within 0.5 % of the DC gain
    r = step_response(HALF)
    T = r.time[-1]
    assert r.time.size == 1000 and r.time[0] == 0.0
    settled = 1 - (1 - erfcx(np.sqrt(np.linspace(T / 2, T, 400))))
    assert np.all(settled < 0.005)
    assert not np.all(1 - (1 - erfcx(np.sqrt(np.linspace(T / 4, T / 2, 400)))) < 0.005)
    assert np.max(np.abs(r.outputs - (1 - erfcx(np.sqrt(r.time))))) < 1e-12
    with pytest.raises(TypeError, match="legacy name T both given"):
        step_response(HALF, [0.0, 1.0], T=[0.0, 1.0])
    with pytest.raises(ValueError, match="default grid only"):
        step_response(HALF, [0.0, 1.0], timepts_num=5)
    with pytest.raises(ValueError, match="DC gain is inf"):
        step_response(fotf.fotf("1/s^0.5"))


def test_final_time_argument_is_checked():
    with pytest.raises(TypeError, match="timepts must be an array of times or a final time"):
        step_response(HALF, "abc")
    with pytest.raises(ValueError, match="timepts as a final time must be finite and > 0"):
        step_response(HALF, float("nan"))
    r = step_response(fotf.fotf("1/(s+1)"), 2.0, T_num=5)
    np.testing.assert_allclose(r.time, np.linspace(0, 2.0, 5))
    np.testing.assert_allclose(r.outputs, 1 - np.exp(-r.time), atol=1e-14)
