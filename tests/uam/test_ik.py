"""Tests of uam.ik: pseudoinverse, weighted, damped least squares, null space.

References: numpy.linalg.pinv and the SVD (independent LAPACK code), the
closed-form DLS solution sum_i sigma_i / (sigma_i^2 + lambda^2) (u_i . v) v_i,
the Lagrange (KKT) system of the weighted minimum-norm problem, and
numpy.linalg.eigvalsh for the closed-form 3x3 eigenvalue.
"""

import math

import numpy as np
import pytest

from fotf.config import get_default
from uam import UAM, SingularJacobianError, UAMParams
from uam.ik import home_task, pinv_nb, resolve, resolve_nb
from uam.ik_kernels import _sym3_min_eig

PARAMS = UAMParams(l1=0.06, l2=0.21, l3=0.16, lc=0.03)


def configs(n, seed=5):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-math.pi, math.pi, size=(n, 7))
    q[:, :3] = rng.uniform(-2, 2, size=(n, 3))
    return q


@pytest.fixture(params=["paper", "geometric"])
def model(request):
    return UAM(PARAMS, convention=request.param)


def test_pinv_matches_numpy_and_decouples_axes(model):
    rng = np.random.default_rng(1)
    for q in configs(8):
        J = model.jacobian(q)
        v = rng.normal(size=3)
        r = resolve(J, v)
        np.testing.assert_allclose(r.u, np.linalg.pinv(J) @ v, rtol=1e-12, atol=1e-14)
        # J J^# = I: each task axis is commanded independently
        Jpinv = np.column_stack([resolve(J, e).u for e in np.eye(3)])
        np.testing.assert_allclose(J @ Jpinv, np.eye(3), atol=1e-13)
        sing = np.linalg.svd(J, compute_uv=False)
        assert r.sigma_min == pytest.approx(sing[-1], rel=1e-12)
        assert r.manipulability == pytest.approx(math.sqrt(np.linalg.det(J @ J.T)), rel=1e-10)
        assert not r.damped and r.residual < 1e-13 and r.method == "pinv"


def test_weighted_pinv_solves_the_kkt_system(model):
    q = configs(1)[0]
    J = model.jacobian(q)
    w = np.array([50.0, 50.0, 50.0, 2.0, 1.0, 1.0, 1.0])
    v = np.array([0.2, -0.1, 0.05])
    r = resolve(J, v, weights=w)
    # minimise u^T W u / 2 s.t. J u = v:  [W J^T; J 0] [u; mu] = [0; v]
    kkt = np.block([[np.diag(w), J.T], [J, np.zeros((3, 3))]])
    expected = np.linalg.solve(kkt, np.concatenate([np.zeros(7), v]))[:7]
    np.testing.assert_allclose(r.u, expected, rtol=1e-10, atol=1e-14)
    # expensive quadrotor motion: the weighted solution moves the quadrotor less
    plain = resolve(J, v).u
    assert np.linalg.norm(r.u[:3]) < np.linalg.norm(plain[:3])


def test_null_task_leaves_the_task_velocity_unchanged(model):
    rng = np.random.default_rng(2)
    for q in configs(5, seed=9):
        J = model.jacobian(q)
        v, u0 = rng.normal(size=3), rng.normal(size=7)
        r = resolve(J, v, null_task=u0)
        np.testing.assert_allclose(J @ r.u, v, atol=1e-13)
        P = np.linalg.pinv(J)
        np.testing.assert_allclose(r.u, P @ v + (np.eye(7) - P @ J) @ u0, atol=1e-12)


def test_home_task_moves_arm_toward_home_without_moving_end_effector():
    model = UAM(PARAMS, convention="geometric")
    q = np.array([0.5, -0.2, 1.0, 0.4, 0.9, -0.3, 1.2])
    u0 = home_task(model, q, gain=2.0)
    np.testing.assert_allclose(u0[4:], 2.0 * (model.qh[4:] - q[4:]))
    np.testing.assert_array_equal(u0[:4], 0.0)
    J = model.jacobian(q)
    r = resolve(J, np.zeros(3), null_task=u0)
    np.testing.assert_allclose(J @ r.u, 0.0, atol=1e-14)
    # d/dt 1/2 |q_arm - q_home|^2 = -(1/gain) u0^T N u0 < 0 (N an orthogonal projector)
    qdot = model.input_to_rate(q, r.u)
    rate = (q[4:] - model.qh[4:]) @ qdot[4:]
    N = np.eye(7) - np.linalg.pinv(J) @ J
    assert rate == pytest.approx(-(u0 @ N @ u0) / 2.0, rel=1e-10)
    assert rate < 0


def test_home_task_maps_world_rates_to_body_inputs():
    model = UAM(PARAMS)
    q = np.array([1.0, 2.0, 0.5, math.pi / 2, 0.0, 0.0, 0.0])
    qh = np.zeros(7)
    u0 = home_task(model, q, q_home=qh, joints=(0, 1))
    # world rate (-1, -2) in a frame yawed by 90 degrees: body (Vx, Vy) = (-2, 1)
    np.testing.assert_allclose(u0[:2], [-2.0, 1.0], atol=1e-15)


def dls_reference(J, v, lam):
    """sum_i sigma_i / (sigma_i^2 + lambda^2) (u_i . v) v_i from the SVD."""
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    return Vt.T @ (s / (s**2 + lam**2) * (U.T @ v))


def test_dls_near_an_arm_singularity_matches_svd_formula():
    model = UAM(PARAMS, convention="geometric")
    Ja = model.jacobian([0, 0, 0, 0.2, 0.1, 0.3, 0.02])[:, 4:]  # nearly stretched arm
    v = np.array([0.01, 0.0, -0.05])
    sigma = np.linalg.svd(Ja, compute_uv=False)[-1]
    eps, lam_max = 0.05, 0.04
    assert sigma < eps
    r = resolve(Ja, v, method="dls", threshold=eps, damping=lam_max)
    lam = lam_max * math.sqrt(1 - (sigma / eps) ** 2)
    assert r.damped and r.damping == pytest.approx(lam, rel=1e-12)
    np.testing.assert_allclose(r.u, dls_reference(Ja, v, lam), rtol=1e-10, atol=1e-14)
    assert r.residual == pytest.approx(np.linalg.norm(Ja @ r.u - v), rel=1e-12)
    # bounded: |u| <= |v| / (2 lambda) for DLS
    assert np.linalg.norm(r.u) <= np.linalg.norm(v) / (2 * lam) * (1 + 1e-12)
    # the undamped pseudoinverse asks for far larger joint rates here
    assert np.linalg.norm(resolve(Ja, v).u) > 10 * np.linalg.norm(r.u)


def test_dls_equals_pinv_away_from_singularities(model):
    J = model.jacobian(model.qh)
    v = np.array([0.1, 0.2, -0.3])
    r = resolve(J, v, method="dls")
    assert not r.damped
    np.testing.assert_allclose(r.u, resolve(J, v).u, rtol=1e-14)


def test_pinv_raises_at_singularity_and_dls_keeps_working():
    model = UAM(PARAMS, convention="geometric")
    Ja = model.jacobian(model.qz)[:, 4:]  # stretched arm: theta3 = 0
    with pytest.raises(SingularJacobianError, match="smallest singular value") as info:
        resolve(Ja, [0.0, 0.0, 0.1])
    assert info.value.sigma_min < 1e-12
    assert info.value.tol == get_default("uam.ik.sigma_tol")
    assert isinstance(info.value, np.linalg.LinAlgError)
    r = resolve(Ja, [0.0, 0.0, 0.1], method="dls")
    lam_max = get_default("uam.ik.dls_lambda_max")
    assert r.damping == pytest.approx(lam_max, rel=1e-9)
    np.testing.assert_allclose(r.u, dls_reference(Ja, np.array([0, 0, 0.1]), r.damping))


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        ({"method": "svd"}, ValueError, r"method must be one of \('pinv', 'dls'\)"),
        ({"weights": np.zeros(7)}, ValueError, "weights must all be positive"),
        ({"weights": np.ones(6)}, ValueError, r"weights must have shape \(7,\)"),
        ({"null_task": np.ones(3)}, ValueError, r"null_task must have shape \(7,\)"),
        ({"method": "dls", "threshold": -1.0}, ValueError, "threshold must be a positive"),
        ({"method": "dls", "damping": math.nan}, ValueError, "damping must be a positive"),
        ({"tol": "1e-6"}, TypeError, "tol must be a real number, got '1e-6'"),
        ({"method": "dls", "damping": "0.1"}, TypeError, "damping must be a real number"),
    ],
)
def test_resolve_rejects_bad_options(kwargs, exc, match):
    J = UAM().jacobian(UAM().qh)
    with pytest.raises(exc, match=match):
        resolve(J, [0.0, 0.0, 0.0], **kwargs)


def test_resolve_rejects_bad_shapes():
    with pytest.raises(ValueError, match="J must be an m x n matrix"):
        resolve(np.ones((4, 3)), np.ones(4))
    with pytest.raises(ValueError, match=r"v must have shape \(3,\)"):
        resolve(np.ones((3, 7)), np.ones(2))
    with pytest.raises(ValueError, match="J must be finite"):
        resolve(np.full((3, 7), np.inf), np.ones(3))
    with pytest.raises(ValueError, match="joints must be a non-empty"):
        home_task(UAM(), np.zeros(7), joints=(7,))
    with pytest.raises(ValueError, match="gain must be a positive"):
        home_task(UAM(), np.zeros(7), gain=0.0)


# --------------------------------------------------------------------------- numba kernels


def test_pinv_nb_matches_numpy_weighted_and_damped(model):
    rng = np.random.default_rng(4)
    out = np.empty((7, 3))
    for q in configs(4, seed=3):
        J = model.jacobian(q)
        winv = rng.uniform(0.1, 3.0, size=7)
        lam2 = 0.01
        assert pinv_nb(J, winv, lam2, out) > 0
        W1 = np.diag(winv)
        expected = W1 @ J.T @ np.linalg.inv(J @ W1 @ J.T + lam2 * np.eye(3))
        np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-15)
    assert pinv_nb(np.zeros((3, 7)), np.ones(7), 0.0, out) == -1.0
    assert not out.any()


def test_resolve_nb_matches_resolve():
    model = UAM(PARAMS, convention="geometric")
    rng = np.random.default_rng(8)
    out = np.empty(4)
    for th3 in (0.9, 0.02, 0.0):
        Ja = model.jacobian([0, 0, 0, 0.2, 0.1, 0.3, th3])[:, 3:]  # yaw + arm columns
        v, u0 = rng.normal(size=3) * 0.1, rng.normal(size=4)
        w = np.array([4.0, 1.0, 1.0, 1.0])
        ref = resolve(Ja, v, method="dls", weights=w, null_task=u0, threshold=0.1, damping=0.05)
        sigma = resolve_nb(Ja, v, 1.0 / w, u0, 0.1, 0.05, out)
        assert sigma == pytest.approx(ref.sigma_min, abs=1e-7)
        np.testing.assert_allclose(out, ref.u, rtol=1e-7, atol=1e-9)
    # undamped at an exact singularity: reported, not NaN
    Js = model.jacobian(model.qz)[:, 4:]
    out3 = np.empty(3)
    assert resolve_nb(Js, np.ones(3), np.ones(3), np.zeros(3), 0.0, 0.0, out3) == -1.0
    assert not out3.any()


def test_closed_form_min_eigenvalue():
    rng = np.random.default_rng(12)
    for _ in range(50):
        B = rng.normal(size=(3, 5))
        A = B @ B.T
        lam = _sym3_min_eig(A[0, 0], A[0, 1], A[0, 2], A[1, 1], A[1, 2], A[2, 2])
        assert lam == pytest.approx(np.linalg.eigvalsh(A)[0], abs=1e-12 * np.trace(A))
    assert _sym3_min_eig(2.0, 0.0, 0.0, 2.0, 0.0, 2.0) == 2.0
