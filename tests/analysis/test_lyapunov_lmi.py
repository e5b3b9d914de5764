"""analysis.lyapunov.lmi_certificate: solved by cvxpy, re-verified here without the solver."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp

from analysis.lyapunov import lmi_certificate


def _companion(coef_desc):
    c = np.asarray(coef_desc, dtype=float) / coef_desc[0]
    n = c.size - 1
    A = np.zeros((n, n))
    A[0] = -c[1:]
    A[1:, :-1] = np.eye(n - 1)
    return A


def _sympy_check(cert):
    """Independent exact check: sympy rationals, sympy's exact cos/sin, Cholesky at 60 digits."""
    q = sp.Rational(repr(cert.q))
    n = cert.A.shape[0]
    # the float A itself (not the certificate's rounding of it); margins are ~1
    A = sp.Matrix(n, n, lambda i, j: sp.Rational(Fraction(cert.A[i, j])))
    Xr = sp.Matrix(n, n, lambda i, j: sp.Rational(Fraction(cert.X[i, j].real)))
    Xi = sp.Matrix(n, n, lambda i, j: sp.Rational(Fraction(cert.X[i, j].imag)))
    if cert.q < 1:
        th = sp.pi * (1 - q) / 2
        big = sp.BlockMatrix([[Xr, -Xi], [Xi, Xr]]).as_explicit()
        M = sp.cos(th) * Xr - sp.sin(th) * Xi
        L = 2 * (A * M + M.T * A.T)
    else:
        th = sp.pi - q * sp.pi / 2
        big = Xr
        S, D = A * Xr + Xr * A.T, A * Xr - Xr * A.T
        L = sp.BlockMatrix([[sp.sin(th) * S, sp.cos(th) * D],
                            [-sp.cos(th) * D, sp.sin(th) * S]]).as_explicit()
    x_ok = big.is_positive_definite
    with mpmath.workdps(60):
        neg = mpmath.matrix((-L).evalf(60).tolist())
        lmin = min(mpmath.eigsy(neg)[0])
    return x_ok, lmin


@pytest.mark.parametrize(
    ("A", "q"),
    [(np.array([[0.0, 1.0], [-1.0, -0.5]]), 0.5), (np.array([[-1.0]]), 1.5),
     (_companion([1, 1.9, 1.0]), 1.3), (_companion([1, 2, 3, 1]), 0.7)],
)
def test_certificate_verified_independently(A, q):
    cert = lmi_certificate(A, q)
    assert cert.verified
    x_ok, lmin = _sympy_check(cert)
    assert x_ok is True and lmin > 0
    assert cert.min_eig_X > 0 and cert.max_eig_L < 0


def test_feasible_exactly_when_matignon_stable():
    rng = np.random.default_rng(5)
    seen = {True: 0, False: 0}
    for _ in range(30):
        A = rng.normal(size=(2, 2))
        q = float(rng.choice([0.3, 0.6, 0.9, 1.2, 1.6]))
        lam = np.linalg.eigvals(A)
        margin = np.min(np.abs(np.angle(lam))) - q * np.pi / 2
        if abs(margin) < 0.05:
            continue
        cert = lmi_certificate(A, q)
        assert cert.verified is bool(margin > 0), (A, q, cert.reason)
        seen[bool(margin > 0)] += 1
    assert seen[True] >= 5 and seen[False] >= 5


def test_exact_matrix_must_match():
    from fractions import Fraction

    with pytest.raises(ValueError, match="agree with A"):
        lmi_certificate(np.array([[-1.0]]), 0.5, A_exact=[[Fraction(-2)]])
    cert = lmi_certificate(np.array([[-0.1]]), 0.5, A_exact=[[Fraction(-1, 10)]])
    assert cert.verified and "the exact A" in cert.reason


def test_unstable_and_boundary_refused_with_reason():
    unstable = lmi_certificate(np.array([[0.5, 0.0], [0.0, -1.0]]), 0.5)
    assert not unstable.verified and unstable.X is None and "unstable" in unstable.reason
    boundary = lmi_certificate(np.array([[0.0, 1.0], [-1.0, 0.0]]), 1.0)
    assert not boundary.verified and "exactly on the boundary" in boundary.reason


@pytest.mark.parametrize(
    ("A", "q", "exc", "match"),
    [(np.eye(2), 0.0, ValueError, "q must be in \\(0, 2\\)"),
     (np.eye(2), 2.0, ValueError, "q must be in \\(0, 2\\)"),
     (np.eye(2), True, TypeError, "q must be a real number"),
     (np.ones((2, 3)), 0.5, ValueError, "square"),
     (np.eye(2) * 1j, 0.5, TypeError, "real"),
     ([["a", "b"], ["c", "d"]], 0.5, TypeError, "numeric")],
)
def test_bad_input(A, q, exc, match):
    with pytest.raises(exc, match=match):
        lmi_certificate(A, q)


def test_lmi_itself_is_infeasible_for_unstable_systems():
    """Necessity of both LMIs: without the Matignon pre-check the solver finds no X."""
    from analysis.lyapunov.lmi import _solve

    rng = np.random.default_rng(11)
    counts = {True: 0, False: 0}
    for _ in range(60):
        A = rng.normal(size=(2, 2))
        q = float(rng.choice([0.3, 0.6, 0.9, 1.2, 1.6]))
        margin = np.min(np.abs(np.angle(np.linalg.eigvals(A)))) - q * np.pi / 2
        if abs(margin) < 0.05:
            continue
        assert (_solve(A, q) is not None) is bool(margin > 0), (A, q)
        counts[bool(margin > 0)] += 1
    assert min(counts.values()) >= 5


@pytest.mark.parametrize("q", [0.9, 1.0, 1.2, 1.5])
def test_tiny_entry_is_not_rounded_away(q):
    # issue 21: det = -1e8 * 2e-7 + 19 = -1 exactly in the doubles given: an eigenvalue
    # near +1e-8; rounding 2e-7 to 0 used to certify the (stable) rounded copy
    A = np.array([[-1e8, 1.0], [-19.0, 2e-7]])
    exact = sp.Matrix([[sp.Rational(Fraction(v)) for v in row] for row in A.tolist()])
    with mpmath.workdps(60):
        eig = mpmath.eig(mpmath.matrix([[mpmath.mpf(Fraction(v).numerator) / Fraction(v)
                                         .denominator for v in row] for row in A.tolist()]))[0]
    assert max(mpmath.re(e) for e in eig) > 0 and exact.det() < 0
    cert = lmi_certificate(A, q)
    assert cert.verified is False and "unstable" in cert.reason


def test_dense_doubles_are_certified_exactly_not_refused():
    # the exact rationals of 12 x 12 random doubles give long characteristic coefficients;
    # the certificate must still be decided (only user-typed coefficients have a bit limit)
    rng = np.random.default_rng(3)
    A = rng.standard_normal((12, 12))
    A -= (np.linalg.eigvals(A).real.max() + 1.0) * np.eye(12)
    cert = lmi_certificate(A, 0.7)
    margin = np.min(np.abs(np.angle(np.linalg.eigvals(A)))) - 0.7 * np.pi / 2
    assert margin > 0.1 and cert.verified
