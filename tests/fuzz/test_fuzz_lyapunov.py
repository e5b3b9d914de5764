"""Fuzz suite of the verified routines: a True/verified verdict is never given to a false claim.

Each generator makes well-conditioned and ill-conditioned inputs (entries over many
decades, eigenvalues within 1e-9 of the stability boundary, tiny exact coefficients)
whose truth the test computes on its own, from the exact rationals of the input:
eigenvalues and polynomial roots with mpmath at 60 digits, never through the routine
under test. Every guard of the size budget is also probed just past its limit: the
refusal must come within a second and name the fotf.config knob.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fotf
from analysis.lyapunov import certify, check, exact_matignon, lmi_certificate
from fotf.config import get_default
from tests.fuzz.harness import assert_clean


def fuzz(examples: int) -> settings:
    """The suite's settings (derandomised by the profile of tests/conftest.py)."""
    return settings(max_examples=examples, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

ORDERS = (0.5, 0.9, 1.0, 1.2, 1.5)


@pytest.fixture(autouse=True)
def _short_sdp():
    """A short solver time limit: a verdict is still checked, only sooner "no certificate"."""
    from fotf.config import reset_defaults, set_defaults

    set_defaults(lyapunov__sdp_time_limit=2.0)
    yield
    reset_defaults()


# ------------------------------------------------------------------ independent truth
def _mp(x: float) -> mpmath.mpf:
    f = Fraction(x)  # the exact value of the double
    return mpmath.mpf(f.numerator) / f.denominator


def _eig_margin(A: np.ndarray, q: float) -> mpmath.mpf:
    """min |arg lambda| - q pi / 2 over the eigenvalues of the exact matrix (60 digits)."""
    with mpmath.workdps(60):
        M = mpmath.matrix([[_mp(v) for v in row] for row in A.tolist()])
        eig = mpmath.eig(M, left=False, right=False)
        q_exact = mpmath.mpf(Fraction(repr(q)).numerator) / Fraction(repr(q)).denominator
        return min(abs(mpmath.arg(e)) for e in eig) - q_exact * mpmath.pi / 2


def _root_margin(coef_asc: list[Fraction], q: Fraction) -> mpmath.mpf:
    """min |arg w| - q pi/2 over the roots of sum c_k w^k (exact coefficients, 60 digits)."""
    with mpmath.workdps(60):
        desc = [mpmath.mpf(c.numerator) / c.denominator for c in reversed(coef_asc)]
        roots = mpmath.polyroots(desc, maxsteps=400, extraprec=400)
        roots = roots if isinstance(roots, list) else [roots]
        return min(abs(mpmath.arg(r)) for r in roots) - mpmath.mpf(q.numerator) / q.denominator \
            * mpmath.pi / 2


def _verdicts(routine):
    """The routine's (verified, Matignon verdict): its other fields are NaN by design
    where no certificate exists, which the harness's finiteness rule would reject."""
    def call(*args):
        res = routine(*args)
        verified = res.verified if hasattr(res, "verified") else res.certified
        proof = res.stability if hasattr(res, "stability") else res.matignon
        return verified, None if proof is None else proof.stable

    call.__name__ = routine.__name__
    return call


# ------------------------------------------------------------------ generators
@st.composite
def state_matrices(draw):
    """2x2 or 3x3 matrices: random, spread over decades, or an eigenpair near the boundary."""
    q = draw(st.sampled_from(ORDERS))
    kind = draw(st.sampled_from(["random", "decades", "boundary"]))
    n = draw(st.integers(2, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    if kind == "random":
        A = rng.standard_normal((n, n)) - draw(st.floats(-1.0, 3.0)) * np.eye(n)
    elif kind == "decades":
        A = rng.standard_normal((n, n)) * 10.0 ** rng.integers(-8, 9, (n, n))
    else:
        # eigenvalues r e^{+-j theta}, theta within 1e-9 .. 1e-4 of the boundary q pi/2
        delta = draw(st.sampled_from([1e-9, 1e-7, 1e-4])) * draw(st.sampled_from([-1, 1]))
        theta = min(q * math.pi / 2 + delta, math.pi - 1e-3)
        r = 10.0 ** rng.uniform(-2, 2)
        blk = r * np.array([[math.cos(theta), -math.sin(theta)],
                            [math.sin(theta), math.cos(theta)]])
        A = np.zeros((n, n))
        A[:2, :2] = blk
        if n == 3:
            A[2, 2] = -1.0
        T = rng.standard_normal((n, n)) + 2 * np.eye(n)
        A = T @ A @ np.linalg.inv(T)
    return A, q


@st.composite
def characteristic_polynomials(draw):
    """1/P(s^q): roots of P random, clustered, or just beside the boundary ray."""
    q = draw(st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(3, 2), Fraction(1, 4)]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    k = draw(st.integers(1, 3))
    roots = []
    for _ in range(k):
        side = draw(st.sampled_from([-1, 1]))
        delta = draw(st.sampled_from([1e-6, 1e-3, 0.3]))
        theta = min(float(q) * math.pi / 2 + side * delta, math.pi - 1e-3)
        r = 10.0 ** rng.uniform(-1, 1)
        w = r * complex(math.cos(theta), math.sin(theta))
        roots += [w, w.conjugate()]
    if draw(st.booleans()):
        roots.append(-10.0 ** rng.uniform(-2, 2))
    coef_desc = np.real(np.poly(roots))
    coef_desc = [float(f"{c:.12g}") for c in coef_desc]  # what a user types
    if coef_desc[0] == 0:
        coef_desc[0] = 1.0
    n = len(coef_desc) - 1
    orders = [float(q) * (n - i) for i in range(n + 1)]
    G = fotf.FOTF([1.0], [0.0], coef_desc, orders)
    exact = [Fraction(repr(c)) for c in reversed(coef_desc)]
    return G, q, exact


# ------------------------------------------------------------------ verdicts
@fuzz(30)
@given(state_matrices())
def test_lmi_certificate_never_verifies_an_unstable_matrix(case):
    A, q = case
    out = assert_clean(_verdicts(lmi_certificate), A, q, names=("A", "q"), seconds=30)
    if out.raised:
        return
    verified, stable = out.value
    if verified:
        assert _eig_margin(A, q) > 0, f"verified an unstable D^{q} x = A x: {A.tolist()}"
    if stable is False:
        assert _eig_margin(A, q) <= 0


@fuzz(12)
@given(characteristic_polynomials())
def test_exact_matignon_and_certify_never_prove_a_false_claim(case):
    G, q, exact = case
    proof = assert_clean(lambda G: (exact_matignon(G),), G,
                         names=("order", "degree", "coefficient"), seconds=30)
    if proof.raised:
        return
    p = proof.value[0]
    truth = _root_margin([c for c in exact], p.q) if p.q == q else None
    if truth is None:  # fotf found a coarser commensurate order: recompute for it
        step = q / p.q
        assert step.denominator == 1
        truth = _root_margin(list(p.coefficients), p.q)
    if p.stable is True:
        assert truth > 0, f"proved stable: {G}"
    if p.stable is False:
        assert truth <= 0, f"proved unstable: {G}"
    cert = assert_clean(_verdicts(certify), G, names=("order", "degree", "coefficient"),
                        seconds=30)
    if not cert.raised and cert.value[0]:
        assert truth > 0, f"certified an unstable loop: {G}"


def _inertia(M: sp.Matrix) -> tuple[int, int]:
    """(positive, negative) eigenvalue counts of an exact symmetric matrix.

    Its characteristic polynomial has only real roots, so Descartes' rule of signs is
    exact: sign changes of p(t) count the positive roots, of p(-t) the negative ones.
    """
    t = sp.Symbol("t")
    coeffs = sp.Poly(M.charpoly(t).as_expr(), t).all_coeffs()

    def changes(cs):
        signs = [sp.sign(c) for c in cs if c != 0]
        return sum(1 for a, b in zip(signs, signs[1:], strict=False) if a != b)

    n = len(coeffs) - 1
    flipped = [c * (-1) ** (n - k) for k, c in enumerate(coeffs)]
    return changes(coeffs), changes(flipped)


@st.composite
def quadratic_systems(draw):
    """x' = A x, V = x^T M x with exact rationals over 30 decades (some singular)."""
    n = draw(st.integers(1, 3))
    scale = st.sampled_from([sp.Integer(1), sp.Rational(1, 10**30), sp.Rational(1, 10**12),
                             sp.Integer(10**6)])

    def entry():
        return sp.Rational(draw(st.integers(-3, 3))) * draw(scale)

    L = sp.Matrix(n, n, lambda i, j: entry() if j <= i else 0)
    M = L * L.T + sp.diag(*[entry() for _ in range(n)])
    A = sp.Matrix(n, n, lambda i, j: entry())
    return A, M


@fuzz(14)
@given(quadratic_systems())
def test_check_never_affirms_a_false_definiteness(case):
    A, M = case
    n = A.rows
    xs = sp.symbols(f"x0:{n}")
    x = sp.Matrix(xs)
    V = sp.expand((x.T * M * x)[0])
    f = list(A * x)
    out = assert_clean(check, f, V, list(xs), seconds=30)
    res = out.value
    D = A.T * M + M * A  # Vdot = x^T D x
    v_pos, _ = _inertia(M)
    d_pos, d_neg = _inertia(D)
    truth = {"V positive definite": v_pos == n, "Vdot negative definite": d_neg == n,
             "Vdot negative semidefinite": d_pos == 0}
    for claim, verdict in res.verdicts().items():
        if verdict is not None:
            assert verdict == truth[claim], f"{claim}: {verdict} for M={M}, A={A}"
    for claim, ce in res.counterexamples.items():  # every refutation checked exactly
        expr = V if claim == "V positive definite" else sp.expand((x.T * D * x)[0])
        val = expr.subs(ce.state)
        assert val == ce.value
        if claim == "V positive definite":
            assert val <= 0 or all(v == 0 for v in ce.state.values())
        elif claim == "Vdot negative definite":
            assert val >= 0
        else:
            assert val > 0


@fuzz(15)
@given(st.integers(1, 60), st.integers(-60, 60).filter(lambda k: k != 0),
       st.sampled_from([2, 4, 34]))
def test_check_non_quadratic_tiny_terms_are_not_refuted(e, k, power):
    # V = x^2 + 10^-e y^p (p even) is positive definite for every e: never False
    x, y = sp.symbols("x y")
    V = x**2 + sp.Rational(1, 10**e) * y**power
    res = check([-x, -y * sp.Rational(10) ** k], V, [x, y])
    assert res.positive_definite is not False
    assert res.vdot_negative_definite is not False


# ------------------------------------------------------------------ guards
def _past(call, *args, knob, **kwargs):
    out = assert_clean(call, *args, names=(knob,), seconds=1.0, **kwargs)
    assert out.raised and knob in str(out.error)


def test_degree_guard_just_past_the_limit():
    top = get_default("lyapunov.max_degree")
    G = fotf.FOTF([1.0], [0.0], [1.0, 1.0], [float(top + 1), 0.0])
    _past(exact_matignon, G, knob="lyapunov.max_degree")
    _past(certify, G, knob="lyapunov.max_degree")


def test_coefficient_guard_just_past_the_limit():
    bits = get_default("lyapunov.max_coefficient_bits")
    k = math.ceil(bits / math.log2(10))  # 10^k has more than `bits` bits
    assert (10**k).bit_length() > bits >= (10 ** (k - 1)).bit_length()
    _past(exact_matignon, f"1/(s + 1e-{k})", knob="lyapunov.max_coefficient_bits")
    exact_matignon(f"1/(s + 1e-{k - 1})")  # just inside: decided


def test_lmi_state_guard_just_past_the_limit():
    n = get_default("lyapunov.max_lmi_states") + 1
    _past(lmi_certificate, -np.eye(n), 0.5, knob="lyapunov.max_lmi_states")


def test_discretize_guards_just_past_the_limits():
    steps = get_default("discretize.max_delay_steps") + 1
    _past(fotf.discretize, fotf.fotf(f"exp(-{steps}*s)"), 1.0,
          knob="discretize.max_delay_steps")
    order = get_default("discretize.max_order") + 1
    _past(fotf.discretize, fotf.fotf("s^0.5"), 0.01, method="gl", order=order,
          knob="discretize.max_order")


def test_fde_guard_just_past_the_limit():
    n = get_default("fde.max_steps") + 1
    _past(fotf.solve_fde, lambda t, y: -y, 0.5, 1.0, np.linspace(0.0, 1.0, n + 1),
          knob="fde.max_steps")


@pytest.mark.parametrize("factor", [0.5, 1e-300])
def test_simulate_dt_guard_just_past_the_limit(factor):
    from uam import UAM, PIDController, paper, simulate

    dt = get_default("uam.simulate.min_dt") * factor
    _past(simulate, UAM(), PIDController(1, 0, 0), paper.trajectory(), dt * 10, dt,
          knob="uam.simulate.min_dt")


def test_sweep_grid_guard_just_past_the_limit():
    from analysis.sweeps import grid_points

    top = get_default("sweep.max_points")
    _past(grid_points, {"a": range(top + 1)}, knob="sweep.max_points")
    assert len(grid_points({"a": range(10)})) == 10
