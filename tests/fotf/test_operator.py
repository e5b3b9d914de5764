"""FractionalOperator: equality with the direct sum, closed forms, a closed loop."""

import math

import control
import numpy as np
import pytest
from scipy.special import erfcx

import fotf
from fotf.operator import FractionalOperator, direct_convolution


def _working(x, alpha, definition):
    return x - x[0] if (definition == "caputo" and alpha > 0) else x


@pytest.mark.parametrize(
    "method,alpha,definition,shape,block",
    [
        ("gl", 0.5, "caputo", (), 64),
        ("gl", -1.3, "caputo", (3,), 16),
        ("flmm", 0.7, "riemann-liouville", (2, 2), 32),
        ("flmm", 1.6, "riemann-liouville", (3,), 64),
        ("flmm", -0.4, "caputo", (), 8),
    ],
)
def test_process_equals_direct_full_memory_sum(method, alpha, definition, shape, block):
    n = 5000
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.standard_normal((n, *shape)), axis=0) + 3.0
    op = FractionalOperator(alpha, 1e-3, method=method, shape=shape,
                            definition=definition, block=block)
    y = op.process(x)
    ref = direct_convolution(op.weights[:n], _working(x, alpha, definition))
    assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_step_block_interface_and_process_agree_with_direct_sum():
    n, alpha = 3000, 0.5
    rng = np.random.default_rng(2)
    x = rng.standard_normal((n, 3))
    ref = direct_convolution(_weights(alpha, 1e-2, n), x - x[0])
    # 1) sample by sample
    op = FractionalOperator(alpha, 1e-2, shape=(3,))
    y1 = np.array([op.step(xk) for xk in x])
    # 2) block interface as a compiled loop would use it, then step() for the tail
    op.reset()
    B, w = op.block, op.weights
    y2 = np.empty_like(x)
    nfull = (n // B) * B
    x0 = x[0]
    for n0 in range(0, nfull, B):
        F = op.far_field()
        for i in range(B):
            z = x[n0 + i - np.arange(i + 1)] - x0
            y2[n0 + i] = F[i] + w[: i + 1] @ z
        op.commit_block(x[n0 : n0 + B])
    for k in range(nfull, n):
        y2[k] = op.step(x[k])
    # 3) mixing: a few steps, then process
    op.reset()
    y3 = np.concatenate([[op.step(x[k]) for k in range(5)], op.process(x[5:])])
    for y in (y1, y2, y3):
        assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))


def _weights(alpha, dt, n):
    op = FractionalOperator(alpha, dt)
    op.reserve(n)
    return op.weights[:n]


@pytest.mark.parametrize("method,order,p", [("gl", None, 1), ("flmm", 2, 2), ("flmm", 3, 3)])
def test_derivative_of_power_converges_with_method_order(method, order, p):
    # Caputo D^0.6 t^3 = Gamma(4)/Gamma(3.4) t^2.4, error at t = 1
    alpha, errs = 0.6, []
    for n in (200, 400):
        t = np.arange(n + 1) / n
        op = FractionalOperator(alpha, 1.0 / n, method=method, order=order)
        y = op.process(t**3)
        errs.append(abs(y[-1] - math.gamma(4) / math.gamma(3.4)))
    assert 0.8 * 2**p < errs[0] / errs[1] < 1.25 * 2**p


def _ml_1b(t, b):
    """E_{1,b}(t) = sum t^k / Gamma(k + b) by mpmath (independent of fotf)."""
    import mpmath as mp

    with mp.workdps(30):
        return float(mp.nsum(lambda k: mp.mpf(t) ** k / mp.gamma(k + b), [0, mp.inf]))


@pytest.mark.parametrize(
    "alpha,definition,order,p",
    [
        (0.6, "caputo", 2, 2),
        (0.6, "caputo", 3, 2),  # z = e^t - 1 = O(t): BDF3 stays at order 2
        (0.6, "riemann-liouville", 3, 1),  # z(0) = 1: first order
        (-0.5, "caputo", 3, 1),  # integral of a signal with x(0) != 0
    ],
)
def test_flmm_order_for_a_generic_smooth_signal(alpha, definition, order, p):
    # no starting weights: the achieved order on x = e^t is what the docstring says.
    # Closed forms at t = 1: Caputo D^a e^t = t^(1-a) E_{1,2-a}(t), RL D^a e^t =
    # t^-a E_{1,1-a}(t), I^b e^t = t^b E_{1,1+b}(t)
    if alpha < 0:
        exact = _ml_1b(1.0, 1.0 - alpha)
    else:
        exact = _ml_1b(1.0, (2.0 if definition == "caputo" else 1.0) - alpha)
    errs = []
    for n in (200, 400):
        t = np.arange(n + 1) / n
        op = FractionalOperator(alpha, 1.0 / n, method="flmm", order=order,
                                definition=definition)
        errs.append(abs(op.process(np.exp(t))[-1] - exact))
    assert 0.85 * 2**p < errs[0] / errs[1] < 1.2 * 2**p


def test_integral_of_step_is_power_first_order():
    # I^0.7 1 = t^0.7 / Gamma(1.7); GL (rectangle-like) converges with order 1
    errs = []
    for n in (500, 1000):
        op = FractionalOperator(-0.7, 1.0 / n, method="gl")
        y = op.process(np.ones(n + 1))
        errs.append(abs(y[-1] - 1.0 / math.gamma(1.7)))
    assert errs[1] < 2e-3
    assert 1.8 < errs[0] / errs[1] < 2.2


def test_closed_loop_matches_exact_step_response():
    # D^0.5 y = -y + 1 (zero initial state) solved in a loop with the operator;
    # exact: step response of 1/(s^0.5 + 1) = 1 - erfcx(sqrt(t))
    dt, n = 2e-3, 5000
    op = FractionalOperator(0.5, dt, method="gl", definition="riemann-liouville")
    B, w = op.block, op.weights
    y = np.zeros(n - n % B)
    for n0 in range(0, y.size, B):
        F = op.far_field()
        for i in range(B):
            k = n0 + i
            rest = F[i] + w[1 : i + 1] @ y[k - np.arange(1, i + 1)]
            u = 1.0 if k else 0.0  # at rest up to t_0, as FOMCON's GL (y_0 = 0)
            y[k] = (u - rest) / (1.0 + w[0])  # implicit in y_k
        op.commit_block(y[n0 : n0 + B])
    t = dt * np.arange(y.size)
    err = np.abs(y - (1 - erfcx(np.sqrt(t))))
    assert np.max(err[t >= 1]) < 2e-3 * 1.0  # first order: about h / 2 * |y'|
    # and it is the first-order GL answer: halving h halves the error
    ref = fotf.step_response(fotf.FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0]), t, method="gl")
    assert np.max(np.abs(ref.outputs - y)) < 1e-12


def test_oustaloup_filter_matches_continuous_simulation():
    # the discrete filter is exact for a piecewise-linear input: same as python-control's
    # simulation of Oustaloup's approximation (which interpolates the input linearly)
    dt, n, alpha = 1e-3, 4001, 0.5
    t = dt * np.arange(n)
    x = np.sin(3 * t) + t
    op = FractionalOperator(alpha, dt, method="oustaloup", band=(1e-2, 1e3), order=4,
                            definition="riemann-liouville")
    y = op.process(x)
    H = fotf.oustaloup(alpha, band=(1e-2, 1e3), order=4)
    ref = control.forced_response(H, t, x).outputs
    assert np.max(np.abs(y - ref)) < 1e-6 * np.max(np.abs(ref))


def test_oustaloup_approximates_the_operator_in_band():
    dt, n = 1e-3, 5001
    t = dt * np.arange(n)
    op = FractionalOperator(0.5, dt, method="oustaloup", band=(1e-3, 1e4), order=8)
    y = op.process(t**2)
    exact = math.gamma(3) / math.gamma(2.5) * t**1.5
    sel = t >= 1
    assert np.max(np.abs(y[sel] - exact[sel]) / exact[sel]) < 2e-2


@pytest.mark.parametrize("method", ["gl", "flmm", "oustaloup"])
def test_alpha_zero_is_identity(method):
    # regression: method='oustaloup' rejected alpha = 0 instead of the identity
    op = FractionalOperator(0.0, 0.1, method=method, shape=(2,))
    x = np.array([[1.0, 2.0], [3.0, -4.0], [0.5, 7.0]])
    assert np.array_equal(op.process(x), x)
    op = FractionalOperator(0.0, 0.1, method=method)
    assert [op.step(v) for v in (2.0, -1.0)] == [2.0, -1.0]


def test_reset_restarts_memory():
    op = FractionalOperator(-0.5, 0.01, method="flmm")
    a = op.process(np.ones(300))
    op.reset()
    assert np.array_equal(op.process(np.ones(300)), a)


def test_bad_input():
    with pytest.raises(ValueError, match="dt must be > 0"):
        FractionalOperator(0.5, 0.0)
    with pytest.raises(ValueError, match="alpha must be finite"):
        FractionalOperator(float("nan"), 0.1)
    with pytest.raises(ValueError, match="method must be one of"):
        FractionalOperator(0.5, 0.1, method="euler")
    with pytest.raises(ValueError, match="definition"):
        FractionalOperator(0.5, 0.1, definition="gl")
    with pytest.raises(ValueError, match="caputo"):
        FractionalOperator(1.5, 0.1)
    with pytest.raises(ValueError, match=r"needs \|alpha\| < 1"):
        FractionalOperator(1.2, 0.1, method="oustaloup", definition="riemann-liouville")
    with pytest.raises(ValueError, match="order must be 2 or 3"):
        FractionalOperator(0.5, 0.1, method="flmm", order=4)
    op = FractionalOperator(0.5, 0.1, shape=(3,))
    with pytest.raises(ValueError, match="x must be finite"):
        op.step([1.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="shape"):
        op.step([1.0, 2.0])
    op.step([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="block boundary"):
        op.far_field()
    with pytest.raises(ValueError, match="oustaloup"):
        FractionalOperator(0.5, 0.1, method="oustaloup").weights


@pytest.mark.parametrize("definition", ["caputo", "riemann-liouville"])
def test_scalar_step_equals_direct_sum(definition):
    n, alpha = 2000, 0.8
    x = np.random.default_rng(5).standard_normal(n) + 2.0
    op = FractionalOperator(alpha, 1e-3, method="flmm", definition=definition, block=16)
    y = np.array([op.step(float(v)) for v in x])
    ref = direct_convolution(_weights_flmm(alpha, 1e-3, n), _working(x, alpha, definition))
    assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))


def _weights_flmm(alpha, dt, n):
    op = FractionalOperator(alpha, dt, method="flmm")
    op.reserve(n)
    return op.weights[:n]
