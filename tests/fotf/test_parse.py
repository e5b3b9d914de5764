"""Tests of the string parser and the fotf() factory."""

import re

import control
import numpy as np
import pytest

import fotf
from fotf import FOTF, FOTFParseError

PTS = np.array([0.2j, 1.0 + 1.0j, 3.5j, 0.4 - 2.0j])


def _power(s, a):
    """Principal-branch power, written independently of fotf."""
    return np.exp(a * np.log(s))


@pytest.mark.parametrize(
    "text, func",
    [
        ("(s^0.5+1)/(2s^1.3+0.5)", lambda s: (_power(s, 0.5) + 1) / (2 * _power(s, 1.3) + 0.5)),
        (
            "1/(0.8*s**2.2 + 0.5*s**0.9 + 1)",
            lambda s: 1 / (0.8 * _power(s, 2.2) + 0.5 * _power(s, 0.9) + 1),
        ),
        ("2s", lambda s: 2 * s),
        ("2 s^0.5", lambda s: 2 * _power(s, 0.5)),
        ("-s^2", lambda s: -(s**2)),
        ("s^-0.5", lambda s: _power(s, -0.5)),
        ("s**(1/2)", lambda s: _power(s, 0.5)),
        ("(s+1)(s+2)", lambda s: (s + 1) * (s + 2)),
        ("(s+1)^2/(s^3)", lambda s: (s + 1) ** 2 / s**3),
        ("1/(s + 3 + 0.1 s^-0.1 + s^0.8)", lambda s: 1 / (s + 3 + 0.1 * _power(s, -0.1)
                                                       + _power(s, 0.8))),
        ("exp(-0.5*s)/(s^0.5 + 1)", lambda s: np.exp(-0.5 * s) / (_power(s, 0.5) + 1)),
        ("exp(-0.5 s) * 2", lambda s: 2 * np.exp(-0.5 * s)),
        ("3exp(-2*s)(s+1)", lambda s: 3 * np.exp(-2 * s) * (s + 1)),
        ("2.5e-3*s + 1e2", lambda s: 2.5e-3 * s + 100),
        ("+-+s", lambda s: -s),
        ("1/2/s", lambda s: 0.5 / s),
        ("2^0.5 * s", lambda s: np.sqrt(2) * s),
        ("s^2^0.5", lambda s: _power(s, np.sqrt(2))),  # right associative
        ("  s  ", lambda s: s),
        (".5s", lambda s: 0.5 * s),
        ("s s", lambda s: s * s),
    ],
)
def test_parse_values(text, func):
    G = fotf.fotf(text)
    assert np.allclose(G(PTS), func(PTS), rtol=1e-12, atol=0)


def test_parse_structure():
    G = fotf.fotf("(s^0.5+1)/(2s^1.3+0.5)")
    assert G.num.tolist() == [1.0, 1.0] and G.num_orders.tolist() == [0.5, 0.0]
    assert G.den.tolist() == [2.0, 0.5] and G.den_orders.tolist() == [1.3, 0.0]
    assert fotf.fotf("exp(-0.5*s)/(s+1)").delay == 0.5


@pytest.mark.parametrize(
    "text, position, words",
    [
        ("1/(s^0.5 + x)", 11, "unknown name 'x'"),
        ("s + ", 4, "expected a number"),
        ("(s + 1", 6, "expected ')'"),
        ("s + 1)", 5, "unexpected ')'"),
        ("2 $ s", 2, "unexpected character '$'"),
        ("s^s", 2, "exponent must be a real constant"),
        ("(s+1)^0.5", 5, "only defined for monomials"),
        ("1/0", 1, "division by the zero system"),
        ("exp(0.5*s)", 4, "argument of exp"),
        ("exp(-s^2)", 4, "argument of exp"),
        ("1/exp(-s)", 1, "delay"),
        ("2 3", 2, "unexpected '3'"),
        ("s*/2", 2, "expected a number"),
        ("", 0, "empty"),
    ],
)
def test_parse_errors_point_at_character(text, position, words):
    with pytest.raises(FOTFParseError, match=re.escape(words)) as info:
        fotf.fotf(text)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.position == position
    lines = str(err).splitlines()
    # the caret line puts '^' under the offending character of the echoed text
    assert lines[-1].index("^") - 2 == position
    assert lines[-2] == "  " + text
    assert f"at position {position}" in lines[0]


def test_two_line_form_round_trip():
    text = """
                s^0.5 + 1
exp(-0.5*s) * -------------
              2 s^1.3 + 0.5
"""
    G = fotf.fotf(text)
    assert G == fotf.fotf("exp(-0.5*s)*(s^0.5+1)/(2*s^1.3+0.5)")


def test_factory_from_s_variable():
    s = fotf.fotf("s")
    G = 1 / (s**0.5 + 1)
    assert G == FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])


def test_factory_from_control_systems():
    tf = control.tf([1.0, 2.0], [1.0, 0.5, 3.0])
    G = fotf.fotf(tf)
    assert np.allclose(G(PTS), tf(PTS), rtol=1e-13)
    ss = control.tf2ss(tf)
    assert np.allclose(fotf.fotf(ss)(PTS), tf(PTS), rtol=1e-10)


def test_factory_rejects_bad_input():
    with pytest.raises(ValueError, match="x must be a continuous-time"):
        fotf.fotf(control.tf([1], [1, 0.5], dt=0.1))
    with pytest.raises(ValueError, match="x must be a SISO"):
        fotf.fotf(control.tf([[[1], [1]]], [[[1, 1], [1, 2]]]))
    with pytest.raises(ValueError, match="x must be a SISO"):
        fotf.fotf(control.rss(2, 2, 1))
    with pytest.raises(TypeError, match="x must be a string"):
        fotf.fotf([1, 2])
    with pytest.raises(ValueError, match="finite"):
        fotf.fotf(float("nan"))
    with pytest.raises(TypeError, match="text must be a string"):
        fotf.parse(3)


def test_factory_numbers():
    assert fotf.fotf(2.5) == FOTF([2.5], [0.0], [1.0], [0.0])
    assert fotf.fotf(np.int64(3)).dcgain() == 3.0
    assert fotf.fotf(0).is_zero()


def test_number_overflow_points_at_the_number():
    with pytest.raises(fotf.FOTFParseError, match="overflows") as info:
        fotf.fotf("1/(s + 1e400)")
    assert info.value.position == 7


@pytest.mark.parametrize(
    "text", ["(" * 2000 + "s" + ")" * 2000, "-" * 3000 + "s", "s^" * 3000 + "2",
             "exp(" * 150 + "-s" + ")" * 150]
)
def test_deep_nesting_is_a_parse_error_not_a_recursion_error(text):
    with pytest.raises(FOTFParseError, match="nesting deeper than 100") as err:
        fotf.fotf(text)
    assert err.value.position == 100 or err.value.position > 0
    assert "^" in str(err.value).splitlines()[-1]


def test_nesting_up_to_the_limit_parses():
    assert fotf.fotf("(" * 100 + "s" + ")" * 100) == fotf.fotf("s")
    assert fotf.fotf("-" * 100 + "s") == fotf.fotf("s")


def test_coefficient_overflow_in_a_string_is_a_parse_error():
    with pytest.raises(FOTFParseError, match="not representable") as err:
        fotf.fotf("1e200*1e200*s")
    assert err.value.position == 5  # the "*" whose product overflows
