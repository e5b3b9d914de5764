"""Tests of the sympy conversion (to_sympy / from_sympy)."""

import numpy as np
import pytest
import sympy
from hypothesis import given, settings

import fotf
from fotf import FOTF

from .test_core import small_fotf

s = sympy.Symbol("s")
PTS = [0.3j, 1.0 + 2.0j, 4.0j, 0.5 - 0.7j]


def _sympy_values(expr, pts):
    """Evaluate with sympy/mpmath (principal branch), independent of fotf."""
    return np.array([complex(expr.subs(s, sympy.Float(p.real) + sympy.I * p.imag).evalf(30))
                     for p in pts])


def test_exact_rationals_and_delay():
    expr = fotf.fotf("exp(-0.5*s) * (0.25 s^1.5 + 2)/(s^0.1 + 3 s^-0.2 + 1)").to_sympy()
    assert expr.has(sympy.exp(-s / 2))
    exponents = {p.exp for p in expr.atoms(sympy.Pow) if p.base == s}
    assert sympy.Rational(1, 10) + sympy.Rational(1, 5) in exponents  # 0.1 + 0.2 shift
    assert all(isinstance(e, sympy.Rational) for e in exponents)
    coefs = {c for c in expr.atoms(sympy.Number)}
    assert sympy.Rational(1, 4) in coefs


def test_simple_closed_form():
    assert sympy.simplify(fotf.fotf("1/(s^0.5 + 1)").to_sympy() - 1 / (sympy.sqrt(s) + 1)) == 0
    assert fotf.fotf("0").to_sympy() == 0


def test_custom_symbol_and_bad_symbol():
    x = sympy.Symbol("x")
    assert fotf.fotf("s^0.5").to_sympy(x) == sympy.sqrt(x)
    with pytest.raises(TypeError, match="s must be a sympy.Symbol"):
        fotf.to_sympy(fotf.fotf("s"), "s")
    with pytest.raises(TypeError, match="s must be a sympy.Symbol"):
        fotf.from_sympy(s, "s")


def test_irrational_order_stays_float():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [np.sqrt(2), 0.0])
    expr = G.to_sympy()
    exps = [p.exp for p in expr.atoms(sympy.Pow) if p.base == s]
    assert any(isinstance(e, sympy.Float) and abs(float(e) - np.sqrt(2)) < 1e-15 for e in exps)


@settings(max_examples=25, deadline=None)
@given(small_fotf(with_delay=True))
def test_values_agree_with_sympy_evaluation(G):
    expr = G.to_sympy()
    pts = np.array(PTS)
    assert np.allclose(_sympy_values(expr, pts), G(pts), rtol=1e-9, atol=0)


@settings(max_examples=25, deadline=None)
@given(small_fotf(with_delay=True))
def test_round_trip(G):
    assert fotf.from_sympy(G.to_sympy(), s).isclose(G, rtol=1e-12)


def test_product_matches_sympy_algebra():
    G = fotf.fotf("(s^0.5 + 2)/(s^1.5 + 0.5 s^0.5 + 1)")
    H = fotf.fotf("exp(-s) * 3 s^0.25/(s + 4)")
    for op in ("*", "+", "/"):
        if op == "+":
            H0 = fotf.fotf("3 s^0.25/(s + 4)")  # sum needs equal delays
            lhs, rhs = (G + H0).to_sympy(), G.to_sympy() + H0.to_sympy()
        elif op == "*":
            lhs, rhs = (G * H).to_sympy(), G.to_sympy() * H.to_sympy()
        else:
            lhs, rhs = (H / G).to_sympy(), H.to_sympy() / G.to_sympy()
        assert sympy.simplify(sympy.together(lhs - rhs)) == 0, op


def test_from_sympy_forms():
    expr = 2 * sympy.exp(-sympy.Rational(3, 10) * s) / (s**sympy.Rational(7, 10) + 1) + 0
    G = fotf.from_sympy(expr, s)
    assert G == fotf.fotf("exp(-0.3*s) * 2/(s^0.7 + 1)")
    assert fotf.from_sympy((4 * s) ** sympy.Rational(1, 2), s) == fotf.fotf("2 s^0.5")
    assert fotf.from_sympy(s ** 1.5 * (s + 1) ** 2, s) == fotf.fotf("s^1.5 (s+1)^2")
    assert fotf.from_sympy(sympy.Integer(3), s) == 3


@pytest.mark.parametrize(
    "expr, words",
    [
        (sympy.Symbol("x") + s, "is not"),
        (sympy.sin(s), "is not"),
        (sympy.exp(2 * s), "delay"),
        (sympy.exp(-(s**2)), "delay"),
        (s ** s, "real constant exponents"),
        ((s + 1) ** sympy.Rational(1, 2), "only defined for monomials"),
        (sympy.I * s, "complex"),
    ],
)
def test_from_sympy_errors(expr, words):
    with pytest.raises(ValueError, match=words):
        fotf.from_sympy(expr, s)


def test_arithmetic_orders_give_simple_rationals():
    # 0.8 + 0.1 from arithmetic must read as 9/10, not a 17-digit rational
    x = fotf.fotf("s")
    L = (3 + 0.1 * x**-0.1 + x**0.8) / x
    expr = sympy.together(L.to_sympy(s))
    exponents = {p.exp for p in expr.atoms(sympy.Pow) if p.base == s}
    assert exponents == {sympy.Rational(9, 10), sympy.Rational(1, 10), sympy.Rational(-11, 10)}
    ref = (3 + sympy.Rational(1, 10) * s ** sympy.Rational(-1, 10)
           + s ** sympy.Rational(4, 5)) / s
    pts = [0.3j, 2.0j]
    assert np.allclose(_sympy_values(expr, pts), _sympy_values(ref, pts), rtol=1e-12)
    assert fotf.from_sympy(expr, s) == L
