"""Tests of uam.params and uam.kinematics.

References: eq. (2) and §2.3 of the paper transcribed here (paper convention),
a homogeneous-transform chain (geometric convention), central finite
differences of ``fkine``, sympy evaluation of the derived Jacobian, and eq. (4)
of the paper transcribed as printed (the list of entries that differ is what
docs/paper_departures.rst reports).
"""

import math

import numpy as np
import pytest
import sympy as sp

from uam import UAM, UAMParams
from uam.kinematics import CONVENTIONS, compiled_kernels, generated_source, symbolic_model

PARAMS = UAMParams(l1=0.07, l2=0.23, l3=0.17, lc=0.04)
RNG_SEED = 20240611


def random_configs(n, seed=RNG_SEED):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-math.pi, math.pi, size=(n, 7))
    q[:, :3] = rng.uniform(-3.0, 3.0, size=(n, 3))
    return q


# --------------------------------------------------------------------------- params


def test_params_defaults_and_reach():
    p = UAMParams()
    assert (p.l1, p.l2, p.l3, p.lc) == (0.05, 0.20, 0.15, 0.05)
    assert p.reach == pytest.approx(0.35)
    assert np.array_equal(p.as_array(), [0.05, 0.20, 0.15, 0.05])


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        ({"l1": 0.0}, ValueError, "l1 must be a positive"),
        ({"l2": -0.1}, ValueError, "l2 must be a positive"),
        ({"l3": math.inf}, ValueError, "l3 must be a positive"),
        ({"l2": math.nan}, ValueError, "l2 must be a positive"),
        ({"lc": -0.01}, ValueError, "lc must be a non-negative"),
        ({"l1": "0.1"}, TypeError, "l1 must be a real number"),
        ({"l3": True}, TypeError, "l3 must be a real number"),
    ],
)
def test_params_validation(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        UAMParams(**kwargs)


def test_params_frozen_and_hashable():
    p = UAMParams()
    with pytest.raises(AttributeError):
        p.l1 = 1.0
    assert hash(p) == hash(UAMParams())
    assert UAMParams(lc=0.0).lc == 0.0


# --------------------------------------------------------------------------- fkine


def fkine_paper_reference(q, p):
    """Eq. (2) with theta_a = theta1 + psi in x, y and §2.3 offsets, as printed."""
    xE, yE, zE, psi, t1, t2, t3 = q
    ta = t1 + psi
    r = p.l2 * math.cos(t2) + p.l3 * math.cos(t2 + t3)
    z_e = -p.l1 * math.sin(t1) - p.l2 * math.sin(t2) + p.l3 * math.sin(t2 + t3)
    return np.array([xE + math.cos(ta) * r, yE + math.sin(ta) * r, zE + z_e + p.lc])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def _tr(x, y, z):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def fkine_geometric_reference(q, p):
    """Transform chain: base, yaw, link 1 down the yaw axis, pitch joints 2 and 3."""
    xE, yE, zE, psi, t1, t2, t3 = q
    chain = (
        _tr(xE, yE, zE + p.lc)
        @ _rz(psi + t1)
        @ _tr(0, 0, -p.l1)
        @ _ry(t2)
        @ _tr(p.l2, 0, 0)
        @ _ry(t3)
        @ _tr(p.l3, 0, 0)
    )
    return chain[:3, 3]


@pytest.mark.parametrize(
    "convention, reference",
    [("paper", fkine_paper_reference), ("geometric", fkine_geometric_reference)],
)
def test_fkine_matches_reference(convention, reference):
    model = UAM(PARAMS, convention=convention)
    qs = random_configs(25)
    expected = np.array([reference(q, PARAMS) for q in qs])
    np.testing.assert_allclose(model.fkine(qs), expected, rtol=0, atol=1e-14)
    np.testing.assert_allclose(model.fkine(qs[3]), expected[3], rtol=0, atol=1e-14)


def test_fkine_named_configurations():
    p = UAMParams(l1=0.1, l2=0.2, l3=0.1, lc=0.05)
    geo = UAM(p, convention="geometric")
    np.testing.assert_allclose(geo.fkine(geo.qz), [0.3, 0.0, 0.05 - 0.1], atol=1e-15)
    # home pose: link 2 pitched 45 degrees down, link 3 pointing straight down
    s = math.sqrt(0.5)
    np.testing.assert_allclose(
        geo.fkine(geo.qh), [0.2 * s, 0.0, 0.05 - 0.1 - 0.2 * s - 0.1], atol=1e-15
    )
    assert np.array_equal(geo.qz, np.zeros(7))
    assert geo.qh[5] == geo.qh[6] == pytest.approx(math.pi / 4)


@pytest.mark.parametrize(
    "q, exc, match",
    [
        (np.zeros(6), ValueError, r"shape \(7,\) or \(N, 7\)"),
        (np.zeros((2, 3, 7)), ValueError, r"shape \(7,\) or \(N, 7\)"),
        ([0, 0, 0, np.nan, 0, 0, 0], ValueError, "q must be finite"),
        ("0000000", TypeError, "q must be an array"),
        (np.zeros(7, dtype=complex), TypeError, "real numbers"),
    ],
)
def test_fkine_rejects_bad_q(q, exc, match):
    with pytest.raises(exc, match=match):
        UAM().fkine(q)
    with pytest.raises(exc, match=match):
        UAM().jacobian(q)


def test_uam_rejects_bad_arguments():
    with pytest.raises(ValueError, match=r"convention must be one of \('paper', 'geometric'\)"):
        UAM(convention="dh")
    with pytest.raises(TypeError, match="params must be a UAMParams"):
        UAM(params={"l1": 0.1})
    with pytest.raises(TypeError, match="model must be a UAM"):
        compiled_kernels("not a model")
    assert "geometric" in repr(UAM(convention="geometric"))


# --------------------------------------------------------------------------- Jacobian


def numerical_jacobian(model, q, step=1e-6):
    """Central differences of fkine along qdot = T(q) e_k (body-frame V)."""
    J = np.empty((3, 7))
    for k in range(7):
        e = np.zeros(7)
        e[k] = 1.0
        qdot = model.input_to_rate(q, e)
        J[:, k] = (model.fkine(q + step * qdot) - model.fkine(q - step * qdot)) / (2 * step)
    return J


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_jacobian_matches_finite_differences(convention):
    model = UAM(PARAMS, convention=convention)
    for q in random_configs(10):
        np.testing.assert_allclose(
            model.jacobian(q), numerical_jacobian(model, q), rtol=0, atol=1e-9
        )


def test_jacobian_body_frame_mapping_differs_from_world_frame():
    # with psi != 0 the Vx column is the rotated x axis, not the world x axis
    model = UAM(PARAMS)
    q = np.array([0, 0, 0, 0.7, 0.1, 0.2, 0.3])
    np.testing.assert_allclose(model.jacobian(q)[:, 0], [math.cos(0.7), math.sin(0.7), 0])
    np.testing.assert_allclose(model.jacobian(q)[:, 1], [-math.sin(0.7), math.cos(0.7), 0])


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_jacobian_matches_sympy_evaluation(convention):
    model = UAM(PARAMS, convention=convention)
    sym = symbolic_model(convention)
    lengths = dict(zip(sym.lengths, PARAMS.as_array(), strict=True))
    for q in random_configs(3, seed=7):
        subs = dict(zip(sym.q, q, strict=True)) | lengths
        expected = np.array(sym.J.evalf(30, subs=subs), dtype=float)
        np.testing.assert_allclose(model.jacobian(q), expected, rtol=0, atol=1e-14)
        h = np.array(sym.h.evalf(30, subs=subs), dtype=float).ravel()
        np.testing.assert_allclose(model.fkine(q), h, rtol=0, atol=1e-14)


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_stacked_evaluation_matches_single(convention):
    model = UAM(PARAMS, convention=convention)
    qs = random_configs(6)
    stacked = model.jacobian(qs)
    assert stacked.shape == (6, 3, 7)
    for k, q in enumerate(qs):
        np.testing.assert_array_equal(stacked[k], model.jacobian(q))


def test_input_rate_mappings_are_inverse_and_give_hdot():
    model = UAM(PARAMS)
    rng = np.random.default_rng(3)
    for q in random_configs(5):
        u = rng.normal(size=7)
        qdot = model.input_to_rate(q, u)
        np.testing.assert_allclose(model.rate_to_input(q, qdot), u, atol=1e-15)
        # hdot = dh/dq qdot = J U
        sym = model.symbolic()
        subs = dict(zip(sym.q, q, strict=True)) | dict(
            zip(sym.lengths, PARAMS.as_array(), strict=True)
        )
        Jq = np.array(sym.Jq.evalf(20, subs=subs), dtype=float)
        np.testing.assert_allclose(Jq @ qdot, model.jacobian(q) @ u, atol=1e-13)
    with pytest.raises(ValueError, match="u must have the shape of q"):
        model.input_to_rate(np.zeros(7), np.zeros((2, 7)))


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_compiled_kernels_match_numpy(convention):
    model = UAM(PARAMS, convention=convention)
    k = compiled_kernels(model)
    assert k is model.compiled_kernels()  # cached per (params, convention)
    h, J = np.empty(3), np.empty((3, 7))
    for q in random_configs(5):
        k.fkine(q, h)
        k.jacobian(q, J)
        np.testing.assert_allclose(h, model.fkine(q), rtol=0, atol=1e-15)
        np.testing.assert_allclose(J, model.jacobian(q), rtol=0, atol=1e-15)
    assert "def jacobian_kernel(q, l1, l2, l3, lc, out):" in generated_source(convention)


# --------------------------------------------------------------------------- eq. (4)


def jacobian_eq4_as_printed():
    """Eq. (4) of the paper transcribed as printed (J^T, rows = input columns)."""
    sym = symbolic_model("paper")
    _, _, _, psi, t1, t2, t3 = sym.q
    l1, l2, l3, _ = sym.lengths
    C, S = sp.cos, sp.sin
    Ca, Sa = C(t1 + psi), S(t1 + psi)
    LC23 = l2 * C(t2) + l3 * C(t2 + t3)
    LS23 = l2 * S(t2) + l3 * S(t2 + t3)
    LpC23 = -l2 * C(t2) + l3 * C(t2 + t3)
    JT = sp.Matrix(
        [
            [C(psi), S(psi), 0],
            [-S(psi), C(psi), 0],
            [0, 0, 1],
            [-Sa * LC23, Ca * LC23, 0],
            [-Sa * LC23, Ca * LC23, 0],
            [-Ca * LS23, -Sa * LS23, LpC23],
            [-l3 * Ca * S(t2 + t3), -l3 * Sa * C(t2 + t3), l3 * C(t2 + t3)],
        ]
    )
    return JT.T


def differing_entries(derived, printed):
    out = {}
    for i in range(3):
        for j in range(7):
            diff = sp.simplify(sp.expand_trig(derived[i, j] - printed[i, j]))
            if diff != 0:
                out[(i, j)] = derived[i, j]
    return out


def test_eq4_differs_from_derived_paper_jacobian_in_exactly_two_entries():
    sym = symbolic_model("paper")
    _, _, _, psi, t1, t2, t3 = sym.q
    l1, l2, l3, _ = sym.lengths
    printed = jacobian_eq4_as_printed()
    diffs = differing_entries(sym.J, printed)
    # (z, theta1dot): eq. (4) drops the l1 term of eq. (2)
    # (y, theta3dot): eq. (4) has cos(theta2 + theta3) where sin(...) is derived
    assert set(diffs) == {(2, 4), (1, 6)}
    assert sp.simplify(diffs[(2, 4)] - (-l1 * sp.cos(t1))) == 0
    assert sp.simplify(diffs[(1, 6)] - (-l3 * sp.sin(t1 + psi) * sp.sin(t2 + t3))) == 0
    assert printed[1, 6] == -l3 * sp.sin(t1 + psi) * sp.cos(t2 + t3)
    assert printed[2, 4] == 0


def test_eq4_quadrotor_block_is_body_to_world_rotation():
    # the transpose in eq. (4) makes J[:, :3] = R_z(psi), consistent with eq. (1)
    sym = symbolic_model("paper")
    psi = sym.q[3]
    R = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
    assert jacobian_eq4_as_printed()[:, :3] == R
    assert sym.J[:, :3] == R


def test_eq4_psi_and_theta1_columns():
    # x, y parts of the psi and theta1 columns coincide (both enter through theta_a)
    for convention in CONVENTIONS:
        J = symbolic_model(convention).J
        assert J[:2, 3] == J[:2, 4]
    assert symbolic_model("paper").J[2, 3] == 0


def test_geometric_jacobian_z_row_and_departures_from_eq4():
    sym = symbolic_model("geometric")
    _, _, _, psi, t1, t2, t3 = sym.q
    l1, l2, l3, _ = sym.lengths
    diffs = differing_entries(sym.J, jacobian_eq4_as_printed())
    # the theta3 C/S swap, and the z entries of the theta2 and theta3 columns
    assert set(diffs) == {(1, 6), (2, 5), (2, 6)}
    assert sp.simplify(diffs[(2, 5)] + l2 * sp.cos(t2) + l3 * sp.cos(t2 + t3)) == 0
    assert sp.simplify(diffs[(2, 6)] + l3 * sp.cos(t2 + t3)) == 0


# --------------------------------------------------------------------------- singularities


def _numeric_identity(expr, syms, n=6, seed=11):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        point = {s: sp.Float(rng.uniform(0.1, 1.5), 30) for s in syms}
        assert abs(complex(expr.evalf(30, subs=point))) < 1e-25


@pytest.mark.parametrize(
    "convention, factor",
    [
        ("paper", lambda t2, t3: sp.sin(2 * t2 + t3)),
        ("geometric", lambda t2, t3: sp.sin(t3)),
    ],
)
def test_arm_subjacobian_determinant(convention, factor):
    sym = symbolic_model(convention)
    q = sym.q
    l1, l2, l3, _ = sym.lengths
    r = l2 * sp.cos(q[5]) + l3 * sp.cos(q[5] + q[6])
    det = sym.J[:, 4:].det() - r * l2 * l3 * factor(q[5], q[6])
    _numeric_identity(det, list(q[3:]) + [l1, l2, l3])


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_full_jacobian_never_singular(convention):
    # J J^T = I + J_a J_a^T, so sigma_min(J) >= 1 at every configuration
    sym = symbolic_model(convention)
    gram = sym.J * sym.J.T - sp.eye(3) - sym.J[:, 3:] * sym.J[:, 3:].T
    assert gram.applyfunc(sp.trigsimp) == sp.zeros(3, 3)
    model = UAM(PARAMS, convention=convention)
    sigmas = np.linalg.svd(model.jacobian(random_configs(200)), compute_uv=False)
    assert sigmas[:, -1].min() >= 1.0 - 1e-12


@pytest.mark.parametrize(
    "convention, q_singular",
    [
        ("paper", [0, 0, 0, 0.3, 0.2, 0.4, -0.8]),  # 2 theta2 + theta3 = 0
        ("geometric", [0, 0, 0, 0.3, 0.2, 0.4, 0.0]),  # stretched arm, theta3 = 0
    ],
)
def test_arm_subjacobian_singular_configuration(convention, q_singular):
    model = UAM(PARAMS, convention=convention)
    Ja = model.jacobian(np.array(q_singular, dtype=float))[:, 4:]
    assert np.linalg.svd(Ja, compute_uv=False)[-1] < 1e-15
    assert np.linalg.svd(model.jacobian(model.qh)[:, 4:], compute_uv=False)[-1] > 1e-2


def test_generated_module_is_the_generators_output():
    # uam/_kinematics_generated.py is written from the sympy model so that numba can
    # cache the kernels; it must not drift from the expressions
    from pathlib import Path

    import uam.kinematics as kin

    path = Path(kin.__file__).parent / kin._GENERATED_MODULE
    assert path.read_text(encoding="utf-8") == kin._module_source(), (
        "regenerate with: python -c 'import uam.kinematics as k; k._write_generated_module()'"
    )


@pytest.mark.parametrize("convention", ["paper", "geometric"])
def test_run_time_convention_kernels_match_the_model(convention):
    from uam._kinematics_generated import fkine_nb, jacobian_nb

    model = UAM(UAMParams(l1=0.3, l2=0.4, l3=0.2, lc=0.1), convention=convention)
    q = np.array([0.1, -0.2, 0.3, 0.4, 0.5, -0.6, 0.7])
    h, J = np.empty(3), np.empty((3, 7))
    conv = ("paper", "geometric").index(convention)
    fkine_nb(conv, q, model.params.as_array(), h)
    jacobian_nb(conv, q, model.params.as_array(), J)
    np.testing.assert_allclose(h, model.fkine(q), rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(J, model.jacobian(q), rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize("convention", ["paper", "geometric"])
def test_joint_fkine_jacobian_kernel_matches_the_model(convention):
    # the closed loop evaluates h and J in one generated kernel (one CSE over both)
    from uam._kinematics_generated import fkine_jacobian_nb

    model = UAM(UAMParams(l1=0.3, l2=0.4, l3=0.2, lc=0.1), convention=convention)
    rng = np.random.default_rng(3)
    conv = ("paper", "geometric").index(convention)
    for q in rng.uniform(-3, 3, (20, 7)):
        h, J = np.empty(3), np.empty((3, 7))
        fkine_jacobian_nb(conv, q, model.params.as_array(), h, J)
        np.testing.assert_allclose(h, model.fkine(q), rtol=1e-15, atol=4e-16)
        np.testing.assert_allclose(J, model.jacobian(q), rtol=1e-15, atol=4e-16)


@pytest.mark.parametrize("convention", ["paper", "geometric"])
def test_first_jacobian_columns_are_the_yaw_rotation(convention):
    # uam.plant.rates takes cos(psi), sin(psi) from J[0, 0], J[1, 0]: h depends on
    # xE, yE by translation, so J[:2, :2] = R_z(psi)[:2, :2] exactly and J[2, :2] = 0
    model = UAM(PARAMS, convention=convention)
    for q in np.random.default_rng(4).uniform(-4, 4, (20, 7)):
        J = model.jacobian(q)
        c, s = np.cos(q[3]), np.sin(q[3])
        assert J[0, 0] == c and J[1, 0] == s
        assert J[0, 1] == -s and J[1, 1] == c
        assert J[2, 0] == 0 and J[2, 1] == 0
