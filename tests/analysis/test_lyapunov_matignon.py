"""analysis.lyapunov.exact_matignon against fotf.stability and closed forms."""

import mpmath
import numpy as np
import pytest

import fotf
from analysis.lyapunov import exact_matignon, pseudo_polynomial_exact
from analysis.paper_runs import paper_loop


@pytest.mark.parametrize(
    ("system", "stable"),
    [("1/(s^1.5 + 1)", True), ("1/(s^2.5 + 1)", False), ("1/(s^2 + 2*s + 1)", True),
     ("1/(s^2 + 1)", False), ("1/s^0.5", False), ("1/(s^0.3 - 1)", False)],
)
def test_verdicts(system, stable):
    assert exact_matignon(system).stable is stable


def test_paper_fopid_margin_matches_floating_point_test():
    T = paper_loop("fopid").L.feedback(1)
    proof = exact_matignon(T)
    ref = fotf.stability(T)
    assert proof.stable is True and ref.stable
    assert proof.min_margin == pytest.approx(ref.min_margin, abs=1e-9)


def test_discs_contain_numpy_roots():
    q, c = pseudo_polynomial_exact("1/(s^1.1 + s^0.9 + 3*s^0.1 + 0.1)")
    roots = np.roots([float(v) for v in c[::-1]])
    discs = exact_matignon("1/(s^1.1 + s^0.9 + 3*s^0.1 + 0.1)").roots
    for r in roots:
        d = min(discs, key=lambda d: abs(d.center - r))
        assert abs(d.center - r) < 1e-10 and d.radius < 1e-30


def test_boundary_root_of_fractional_system_is_proved_not_stable():
    # s - 2 s^0.5 + 2: w = 1 +- j, |arg w| = pi/4 = q pi/2 exactly
    proof = exact_matignon("1/(s - 2*s^0.5 + 2)")
    assert proof.stable is False and "exactly on the boundary" in proof.reason


@pytest.mark.parametrize("c0", ["2.000001", "1.999999"])
def test_near_boundary_roots_decided_like_high_precision_angles(c0):
    with mpmath.workdps(40):
        roots = mpmath.polyroots([1, -2, mpmath.mpf(c0)])
        margin = min(abs(mpmath.arg(r)) for r in roots) - mpmath.pi / 4
    proof = exact_matignon(f"1/(s - 2*s^0.5 + {c0})")
    assert abs(margin) < 1e-6 and proof.stable is bool(margin > 0)


def test_random_polynomials_agree_with_fotf():
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(25):
        c = rng.integers(1, 6, size=4)
        text = f"1/(s^1.5 + {c[0]}*s + {c[1]}*s^0.5 + {c[2]})"
        ref = fotf.stability(fotf.fotf(text))
        if abs(ref.min_margin) < 1e-3:
            continue
        assert exact_matignon(text).stable is bool(ref.stable)
        checked += 1
    assert checked >= 20


def test_irrational_orders_name_the_floating_route():
    with pytest.raises(ValueError, match="fotf.stability"):
        exact_matignon(fotf.FOTF([1.0], [0.0], [1.0, 1.0, 1.0], [2**0.5, 1.0, 0.0]))


def test_improper_is_not_stable():
    proof = exact_matignon(fotf.FOTF([1.0, 1.0], [2.0, 0.0], [1.0, 1.0], [1.0, 0.0]))
    assert proof.stable is False and "improper" in proof.reason


def test_commensurate_order_is_read_back_exactly():
    # the float of p/q (q <= 60) is read back as p/q itself: a fraction a/b != p/q with
    # b < 2q is at least 1/(2 q^2) > 1e-12 away, so the search stops at p/q
    from fractions import Fraction

    from analysis.lyapunov.matignon import _short_rational

    for den in range(1, 61):
        for num in range(1, 2 * den + 1):
            assert _short_rational(num / den, 1e-12) == Fraction(num, den)
    with pytest.raises(ValueError, match="within 1e-30"):
        _short_rational(float(mpmath.pi), 1e-30)


def test_time_budget_gives_undecided_not_a_guess():
    # issue 21: the root refinement stops at lyapunov.time_budget with the reason
    from fotf.config import reset_defaults, set_defaults

    set_defaults(lyapunov__time_budget=1e-9)
    try:
        boundary = exact_matignon("1/(s^2 + 1)")   # roots +-j: on the boundary
        clear = exact_matignon("1/(s + 1)")        # decided at the first precision
    finally:
        reset_defaults()
    assert boundary.stable is None and "lyapunov.time_budget" in boundary.reason
    assert clear.stable is True


def test_approximate_roots_are_polyroots_to_the_working_precision():
    # Newton from the double roots (the fast path) lands on the roots mpmath's
    # Durand-Kerner finds from scratch, to the working precision
    from fractions import Fraction

    from analysis.lyapunov import matignon

    rng = np.random.default_rng(4)
    coef = [Fraction(1)] + [Fraction(int(v), 7) for v in rng.integers(-20, 21, 40)]
    coef[-1] = coef[-1] or Fraction(3)
    mp_coef = [mpmath.mpf(c.numerator) / c.denominator for c in coef]
    with mpmath.workdps(50):
        fast = matignon._polished_roots(mp_coef, coef, 50)
        ref = mpmath.polyroots(mp_coef, maxsteps=300, extraprec=100)
        assert fast is not None and len(fast) == 40
        worst = max(min(abs(a - b) for b in ref) / max(1, abs(a)) for a in fast)
    assert worst < mpmath.mpf(10) ** -44
    # a double root: two starts drawn to it, so the fast path declines
    double = [Fraction(1), Fraction(-2), Fraction(1)]  # (w - 1)^2
    with mpmath.workdps(50):
        assert matignon._polished_roots([mpmath.mpf(int(c)) for c in double], double, 50) is None
    z = matignon._approx_roots(double, 50)
    assert len(z) == 2 and all(abs(float(x) - 1) < 1e-10 and abs(float(y)) < 1e-10
                               for x, y in z)
