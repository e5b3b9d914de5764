"""analysis.lyapunov.certify, pseudo_state and quadratic_obstruction."""

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from analysis.lyapunov import certify, pseudo_state, quadratic_obstruction
from analysis.paper_runs import paper_loop


def test_fractional_examples():
    ok = certify("1/(s^1.5 + 1)")
    assert ok.certified and ok.route == "lmi" and ok.q == 1.5 and ok.A.shape == (1, 1)
    bad = certify("1/(s^2.5 + 1)")
    assert not bad.certified and bad.lmi is None and "unstable" in bad.reason


def test_integer_loop_P_against_scipy():
    cert = certify(loop=paper_loop("pid").L)
    assert cert.certified and cert.route == "lyapunov"
    A = cert.A
    ref = scipy.linalg.solve_continuous_lyapunov(A.T, -np.eye(A.shape[0]))
    np.testing.assert_allclose(np.array(cert.P.evalf(30), dtype=float), ref, rtol=1e-12)
    As = sp.Matrix(A.shape[0], A.shape[1], lambda i, j: sp.nsimplify(A[i, j], rational=True))
    assert As.T * cert.P + cert.P * As == -cert.Q


def test_unstable_loop_refused_a_certificate():
    cert = certify(loop="10/(s^3 + 2*s^2 + s)")  # T den s^3 + 2 s^2 + s + 10: Routh fails
    assert not cert.certified and cert.P is None
    assert cert.matignon.stable is False
    assert np.max(np.linalg.eigvals(cert.A).real) > 0


def test_paper_fopid_loop_certified_but_not_by_a_quadratic_function():
    cert = certify(loop=paper_loop("fopid").L)
    assert cert.certified and cert.q == pytest.approx(0.1) and cert.A.shape == (11, 11)
    assert "for the exact A" in cert.reason  # verified for 1/10, not its float
    ob = cert.obstruction
    assert ob.obstructed and ob.re_lower > 0
    v, lam = ob.eigenvector, ob.eigenvalue
    np.testing.assert_allclose(cert.A @ v, lam * v, atol=1e-12)
    rng = np.random.default_rng(2)
    for _ in range(5):
        B = rng.normal(size=(11, 11))
        P = B @ B.T + 0.1 * np.eye(11)
        lhs, rhs = ob.quadratic_values(P)
        assert lhs.real > 0 and lhs == pytest.approx(rhs, rel=1e-9)


def test_obstruction_absent_for_hurwitz_matrix():
    ob = quadratic_obstruction(np.array([[-1.0, 5.0], [0.0, -2.0]]))
    assert not ob.obstructed and ob.eigenvalue.real < 0


def test_pseudo_state_companion():
    A, q = pseudo_state("1/(2*s^1.2 + 4*s^0.6 + 6)")
    assert q == pytest.approx(0.6)
    np.testing.assert_array_equal(A, [[-2.0, -3.0], [1.0, 0.0]])


def test_bad_arguments():
    with pytest.raises(TypeError, match="exactly one"):
        certify()
    with pytest.raises(TypeError, match="exactly one"):
        certify("1/(s+1)", loop="1/s")
    with pytest.raises(ValueError, match="constant denominator"):
        certify("s + 1")


def test_irrational_orders_refused_with_the_route_that_applies():
    import fotf

    G = fotf.FOTF([1.0], [0.0], [1.0, 1.0, 1.0], [2**0.5, 1.0, 0.0])
    with pytest.raises(ValueError, match="use fotf.stability"):
        certify(G)
    assert fotf.stability(G).stable  # the floating-point route does apply


def test_a_loop_with_a_delay_is_refused_with_the_reason():
    """No pseudo-state for d(s) + n(s) exp(-tau s): every route says why (issue 18)."""
    import fotf
    from analysis.lyapunov import exact_matignon, pseudo_polynomial_exact, pseudo_state

    L = fotf.fotf("(3 + 0.1*s^-0.1 + s^0.8)*exp(-0.2*s)/(s^1.5+1)")
    T = fotf.feedback(L)
    assert isinstance(T, fotf.FeedbackSystem) and T.is_stable()
    for call in (lambda: certify(T), lambda: certify(loop=L), lambda: exact_matignon(T),
                 lambda: pseudo_polynomial_exact(T), lambda: pseudo_state(T)):
        with pytest.raises(ValueError, match="closed loop with a delay .* T.stability()"):
            call()


# --- issue 21: size guards before the work, large reasonable cases in seconds ---


def _refused_fast(fn, arg, knob):
    import time

    t0 = time.monotonic()
    with pytest.raises(ValueError, match=knob):
        fn(arg)
    assert time.monotonic() - t0 < 1.0


@pytest.mark.parametrize("system", ["1/(s^1000+1)", "1/(s^100.5+1)", "1/(s^0.99+s^0.01+1)"])
def test_degree_guard_refuses_up_front(system):
    from analysis.lyapunov import exact_matignon

    _refused_fast(certify, system, "lyapunov.max_degree")
    _refused_fast(exact_matignon, system, "lyapunov.max_degree")


def test_coefficient_guard():
    _refused_fast(certify, "1/(s + 1e-200)", "lyapunov.max_coefficient_bits")


def test_twenty_state_integer_loop_in_seconds():
    import time
    from fractions import Fraction
    from math import comb

    from analysis.lyapunov.exact import is_positive_definite

    t0 = time.monotonic()
    cert = certify("1/(s+1)^20")
    assert time.monotonic() - t0 < 10
    assert cert.certified and cert.route == "lyapunov"
    # independent exact re-check of the reported P and Q on the companion matrix
    n = 20
    A = sp.zeros(n)
    for j in range(n):
        A[0, j] = -comb(n, j + 1)
    for i in range(1, n):
        A[i, i - 1] = 1
    P = cert.P
    assert sp.expand(A.T * P + P * A + cert.Q) == sp.zeros(n)

    def frac(M):
        return [[Fraction(int(v.p), int(v.q)) for v in M.row(i)] for i in range(n)]

    assert is_positive_definite(frac(P)) and is_positive_definite(frac(cert.Q))


def test_sdp_has_a_time_limit():
    import time

    from fotf.config import reset_defaults, set_defaults

    set_defaults(lyapunov__sdp_time_limit=0.5)
    try:
        t0 = time.monotonic()
        cert = certify("1/(s^0.5+1)^20")
        took = time.monotonic() - t0
    finally:
        reset_defaults()
    assert took < 15
    assert cert.matignon.stable is True
    assert cert.certified is False or cert.lmi.verified
