"""analysis.lyapunov.response: closed forms for E_q(A t^q) x0 and the PID's V(t)."""

import numpy as np
import pytest
import scipy.linalg
import scipy.special

from analysis.lyapunov import pid_lyapunov_values, pseudo_state_response


def test_integer_order_is_the_matrix_exponential():
    A = np.array([[0.0, 1.0], [-2.0, -0.3]])
    x0 = np.array([1.0, -0.5])
    t = np.linspace(0.0, 3.0, 7)
    r = pseudo_state_response(A, 1.0, x0, t)
    ref = np.stack([scipy.linalg.expm(A * tk) @ x0 for tk in t], axis=1)
    np.testing.assert_allclose(r.x, ref, atol=1e-12)


def test_half_order_scalar_closed_form():
    # E_1/2(-sqrt(t)) = exp(t) erfc(sqrt(t))
    t = np.array([0.0, 0.1, 1.0, 4.0])
    r = pseudo_state_response([[-1.0]], 0.5, [1.0], t)
    np.testing.assert_allclose(r.x[0], scipy.special.erfcx(np.sqrt(t)), rtol=1e-10)


def test_pid_V_nonincreasing_on_the_exact_linear_solution():
    kp, ki, kd = 3.0, 0.1, 1.0
    A = np.array([[-kp / (1 + kd), -ki / (1 + kd)], [1.0, 0.0]])  # (e, z)
    t = np.linspace(0.0, 10.0, 2001)
    X = np.stack([scipy.linalg.expm(A * tk) @ np.array([1.0, 0.0]) for tk in t])
    v = pid_lyapunov_values(t, X[:, 0], {"kp": kp, "ki": ki, "kd": kd})
    exact = 0.5 * X[:, 0] ** 2 + ki / (2 * (1 + kd)) * X[:, 1] ** 2
    np.testing.assert_allclose(v, exact, atol=1e-6)  # trapezoid z: O(dt^2)
    assert np.all(np.diff(exact) <= 1e-15)


def test_bad_input():
    with pytest.raises(ValueError, match="x0 must have 2"):
        pseudo_state_response(np.eye(2), 0.5, [1.0], [0.0])
    with pytest.raises(ValueError, match="q must be in"):
        pseudo_state_response(np.eye(2), 2.5, [1.0, 0.0], [0.0])
    with pytest.raises(ValueError, match="defective"):
        pseudo_state_response([[0.0, 1.0], [0.0, 0.0]], 0.5, [1.0, 0.0], [0.0])
    with pytest.raises(ValueError, match="must agree"):
        pid_lyapunov_values([0.0, 1.0], np.ones(3))
