"""analysis.lyapunov.paper_pid: eq. (13), LaSalle, the symbolic Lyapunov P."""

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from analysis.lyapunov import paper_pid, routh_conditions
from uam.paper import GAINS


@pytest.fixture(scope="module")
def pid():
    return paper_pid()


def test_vdot_is_eq13(pid):
    e, z = sp.symbols("e z")
    kp, ki, kd = sp.symbols("k_p k_i k_d")
    edot = -(kp * e + ki * z) / (1 + kd)
    direct = sp.diff(pid.V, e) * edot + sp.diff(pid.V, z) * e  # computed here, not by check()
    assert sp.simplify(direct + kp * e**2 / (1 + kd)) == 0
    assert sp.simplify(pid.Vdot - direct) == 0 and pid.vdot_matches_paper
    assert pid.check.vdot_negative_semidefinite is True
    assert pid.check.vdot_negative_definite is False
    e1, e2, e3 = sp.symbols("e1:4")
    assert sp.simplify(pid.vector_check.Vdot + kp * (e1**2 + e2**2 + e3**2) / (1 + kd)) == 0
    assert pid.vector_check.positive_definite is True


def test_lasalle_set_is_the_origin(pid):
    e, z = sp.symbols("e z")
    assert pid.invariant_set == [{e: 0, z: 0}]


def test_P_solves_the_lyapunov_equation_symbolically(pid):
    assert sp.simplify(pid.A.T * pid.P + pid.P * pid.A + pid.Q) == sp.zeros(2)


def test_P_at_paper_gains_against_scipy(pid):
    kp, ki, kd = GAINS["kp"], GAINS["ki"], GAINS["kd"]
    A = np.array([[-kp / (1 + kd), -ki / (1 + kd)], [1.0, 0.0]])
    ref = scipy.linalg.solve_continuous_lyapunov(A.T, -np.eye(2))
    got = np.array(pid.P_paper.evalf(30), dtype=float)
    np.testing.assert_allclose(got, ref, rtol=1e-12)
    assert all(isinstance(v, sp.Rational) for v in pid.P_paper)


def test_P_conditions_coincide_with_routh_numerically(pid):
    kp, ki, kd = sp.symbols("k_p k_i k_d")
    rng = np.random.default_rng(1)
    for kpv, kiv, kdv in rng.uniform([-3, -3, -0.9], [3, 3, 3], size=(60, 3)):
        Pn = np.array(pid.P.subs({kp: kpv, ki: kiv, kd: kdv}).evalf(), dtype=float)
        assert (np.linalg.eigvalsh(Pn).min() > 0) == (kpv > 0 and kiv > 0)
    assert pid.conditions_coincide
    assert [str(c) for c in pid.p_conditions_reduced] == ["k_i > 0", "k_p > 0"]


def test_routh_third_order_known_condition():
    a, b, c = sp.symbols("a b c")
    conds = routh_conditions([1, a, b, c])
    assert [sp.simplify(r.lhs) for r in conds] == [a, sp.simplify((a * b - c) / a), c]


def test_unknown_gain_key():
    with pytest.raises(ValueError, match="gains keys"):
        paper_pid({"kx": 1.0})


# --- issue 21: P_paper exact at any gains, refusals where no P exists ---


def _exact_residual(P, kp, ki, kd):
    c = 1 + kd
    A = sp.Matrix([[-kp / c, -ki / c], [1, 0]])
    return sp.simplify(A.T * P + P * A + sp.eye(2))


def test_huge_kp_keeps_P_exact():
    res = paper_pid({"kp": 1e40})
    P = res.P_paper
    g = {k: sp.Rational(str(v)) for k, v in GAINS.items() if k in ("ki", "kd")}
    assert P[0, 0] != 0 and P.det() != 0
    assert _exact_residual(P, sp.Integer(10) ** 40, g["ki"], g["kd"]) == sp.zeros(2)


@pytest.mark.parametrize("gains, word", [({"kd": -1}, "kd"), ({"kp": 0}, "kp"),
                                         ({"ki": 0}, "ki"), ({"kp": float("nan")}, "kp")])
def test_refuses_where_no_P_exists(gains, word):
    with pytest.raises(ValueError, match=word):
        paper_pid(gains)


def test_rejects_non_numeric_gain():
    with pytest.raises(TypeError, match="kp"):
        paper_pid({"kp": "1"})
