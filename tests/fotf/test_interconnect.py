"""Tests of feedback, series and parallel connections."""

import control
import numpy as np
import pytest
from hypothesis import assume, given, settings

import fotf
from fotf import FOTF

from .test_core import OMEGA, _close, small_fotf

S = 1j * OMEGA


@settings(max_examples=50, deadline=None)
@given(small_fotf(), small_fotf())
def test_feedback_property(G, H):
    g, h = G(S), H(S)
    # skip (near) algebraic loops 1 -+ G H = 0
    assume(min(np.abs(1 + g).min(), np.abs(1 + g * h).min(), np.abs(1 - g * h).min()) > 1e-3)
    assert _close(fotf.feedback(G, 1)(S), g / (1 + g), 1e-9)
    assert _close(G.feedback(H=H)(S), g / (1 + g * h), 1e-9)
    assert _close(fotf.feedback(G, H, sign=1)(S), g / (1 - g * h), 1e-9)


def test_unity_feedback_is_small():
    G = fotf.fotf("2/(s^1.5 + 0.5*s^0.5)")
    T = fotf.feedback(G)
    # n/(d + n): no term growth
    assert T == fotf.fotf("2/(s^1.5 + 0.5*s^0.5 + 2)")


def test_feedback_matches_control_for_integer_orders():
    P = control.tf([1.0, 2.0], [1.0, 3.0, 1.0])
    C = control.tf([2.0], [1.0, 1.0])
    ref = control.feedback(P, C)
    T = fotf.feedback(P, C)
    pts = np.array([0.1j, 2j, 1 + 1j])
    assert _close(T(pts), ref(pts), 1e-12)


def test_series_and_parallel():
    A = fotf.fotf("1/(s^0.5 + 1)")
    B = fotf.fotf("s^0.3 + 2")
    C = control.tf([1.0], [1.0, 4.0])
    a, b, c = A(S), B(S), C(S)
    assert _close(fotf.series(A, B, C, 2.0)(S), a * b * c * 2.0, 1e-12)
    assert _close(fotf.parallel(A, B, C, 2.0)(S), a + b + c + 2.0, 1e-12)
    assert fotf.series(A) == A


def test_delays_in_connections():
    D = FOTF([1.0], [0.0], [1.0], [0.0], delay=0.3)
    G = fotf.fotf("1/(s^0.5+1)")
    assert fotf.series(D, G, D).delay == pytest.approx(0.6)
    # a loop with a delay is kept as a structure, evaluated exactly
    s = np.array([0.3 + 2j, 1.5j, 4.0])
    for T, g, h in ((fotf.feedback(D * G), D * G, 1.0), (fotf.feedback(G, D), G, D)):
        assert isinstance(T, fotf.FeedbackSystem)
        gv, hv = g(s), (h(s) if isinstance(h, FOTF) else h)
        assert np.allclose(T(s), gv / (1 + gv * hv), rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="different delays"):
        fotf.parallel(D * G, G)
    # a zero feedback path leaves G (and its delay) unchanged
    assert fotf.feedback(D * G, 0) == D * G


def test_bad_arguments():
    G = fotf.fotf("1/(s+1)")
    with pytest.raises(ValueError, match="sign must be -1 or 1, got 2"):
        fotf.feedback(G, 1, sign=2)
    with pytest.raises(TypeError, match="H must be"):
        fotf.feedback(G, [1.0])
    with pytest.raises(fotf.FOTFParseError, match="unknown name 'x'"):
        fotf.feedback(G, "x")  # a string is a system (fotf.as_fotf), and this one is bad
    with pytest.raises(TypeError, match=r"sys\[1\] must be"):
        fotf.series(G, None)
    with pytest.raises(ValueError, match="at least one"):
        fotf.parallel()
    with pytest.raises(ValueError, match="algebraic loop"):
        fotf.feedback(fotf.fotf(1), -1)
