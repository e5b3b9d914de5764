"""analysis.lyapunov.exact: rigorous cos/sin enclosures and the exact LDL^T."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp

from analysis.lyapunov.exact import (
    cos_sin_interval,
    decimal_rational,
    dyadic_round,
    is_positive_definite,
    ldl_pivots,
)


@pytest.mark.parametrize("c", [Fraction(1, 20), Fraction(9, 20), Fraction(1, 3),
                               Fraction(3, 4), Fraction(99, 100), Fraction(1, 7)])
def test_cos_sin_enclose_the_true_values(c):
    (clo, chi), (slo, shi) = cos_sin_interval(c)
    with mpmath.workdps(80):
        x = mpmath.pi * mpmath.mpf(c.numerator) / c.denominator
        cv, sv = mpmath.cos(x), mpmath.sin(x)
        assert mpmath.mpf(clo.numerator) / clo.denominator <= cv
        assert cv <= mpmath.mpf(chi.numerator) / chi.denominator
        assert mpmath.mpf(slo.numerator) / slo.denominator <= sv
        assert sv <= mpmath.mpf(shi.numerator) / shi.denominator
    assert chi - clo < Fraction(1, 10**45) and shi - slo < Fraction(1, 10**45)


def test_cos_sin_rejects_angles_outside_zero_pi():
    with pytest.raises(ValueError, match="c must be in"):
        cos_sin_interval(Fraction(3, 2))


def test_ldl_pivots_multiply_to_the_determinant_and_match_eigenvalues():
    rng = np.random.default_rng(3)
    for _ in range(20):
        B = rng.integers(-4, 5, size=(4, 4))
        M = B @ B.T + rng.integers(-3, 4) * np.eye(4, dtype=int)
        rows = [[Fraction(int(v)) for v in r] for r in M]
        piv = ldl_pivots(rows)
        pd_numeric = bool(np.linalg.eigvalsh(M.astype(float)).min() > 1e-9)
        assert is_positive_definite(rows) == pd_numeric
        if len(piv) == 4:
            assert np.prod(piv) == sp.Matrix(M.tolist()).det()


def test_ldl_rejects_non_symmetric():
    with pytest.raises(ValueError, match="symmetric"):
        ldl_pivots([[1, 2], [3, 4]])


def test_rationalisation_helpers():
    assert decimal_rational(0.1) == Fraction(1, 10)
    x = 0.123456789
    r = dyadic_round(x, 1.0, bits=30)
    assert abs(float(r) - x) <= 2.0 ** (1 - 30 - 1)
    assert r.denominator & (r.denominator - 1) == 0  # a power of two
