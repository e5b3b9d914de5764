"""Trajectory: steps, limits, derivatives and input checks."""

import numpy as np
import pytest

from uam import Trajectory


def helix(**kw):
    return Trajectory(
        lambda t: np.array([np.cos(t / 2) + 2, np.sin(t / 2) + 2, t / 2]),
        lambda t: np.array([-np.sin(t / 2) / 2, np.cos(t / 2) / 2, 0.5 + 0 * t]),
        **kw,
    )


def test_pulse_as_two_steps():
    tr = helix(steps=[(40.0, [-2, -2, -2]), (20.0, [2, 2, 2])])
    assert tr.step_times == (20.0, 40.0)
    t = np.array([19.999, 20.0, 30.0, 39.999, 40.0, 50.0])
    expected = np.array([0, 2, 2, 2, 0, 0])[:, None] * np.ones(3)
    np.testing.assert_allclose(tr.hd(t) - tr.smooth(t), expected)
    np.testing.assert_allclose(tr.hd(20.0, side="left"), tr.smooth(20.0))


def test_velocity_is_derivative_of_smooth_part():
    tr = helix(steps=[(1.0, 1.0)])
    t = np.linspace(0.1, 5, 7)
    eps = 1e-6
    fd = (tr.smooth(t + eps) - tr.smooth(t - eps)) / (2 * eps)
    np.testing.assert_allclose(tr.hd_dot(t), fd, atol=1e-8)


def test_vectorized_equals_scalar():
    a, b = helix(steps=[(1.0, 0.5)]), helix(steps=[(1.0, 0.5)], vectorized=True)
    t = np.linspace(0, 3, 31)
    np.testing.assert_array_equal(a.hd(t), b.hd(t))
    np.testing.assert_array_equal(a.hd_dot(t), b.hd_dot(t))


def test_impulses_and_full_derivative():
    tr = helix(steps=[(1.0, 0.5), (1.0, [1, 0, 0]), (3.0, -1.0)])
    (t1, a1), = tr.impulses(0.0, 2.0)
    assert t1 == 1.0
    np.testing.assert_allclose(a1, [1.5, 0.5, 0.5])
    np.testing.assert_allclose(tr.hd_dot(2.0, include_impulses=True), tr.hd_dot(2.0))
    with pytest.raises(ValueError, match="Dirac impulse"):
        tr.hd_dot([0.5, 3.0], include_impulses=True)


@pytest.mark.parametrize(
    ("position", "velocity", "match"),
    [
        (lambda t: np.zeros(2), lambda t: np.zeros(3), "position"),
        (lambda t: np.zeros(3), lambda t: np.zeros((3, 1)), "velocity"),
        (lambda t: np.full(3, np.nan), lambda t: np.zeros(3), "non-finite"),
    ],
)
def test_wrong_shape_or_value(position, velocity, match):
    with pytest.raises(ValueError, match=match):
        Trajectory(position, velocity)


def test_vectorized_shape_checked():
    with pytest.raises(ValueError, match=r"shape \(3, 1\)"):
        Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), vectorized=True)


@pytest.mark.parametrize(
    ("steps", "exc"),
    [
        ([(1.0,)], ValueError),
        ([(1.0, [1, 2])], ValueError),
        ([("a", 1.0)], TypeError),
        ([(np.inf, 1.0)], ValueError),
    ],
)
def test_bad_steps(steps, exc):
    with pytest.raises(exc, match="steps"):
        helix(steps=steps)


def test_not_callable():
    with pytest.raises(TypeError, match="position must be callable"):
        Trajectory(np.zeros(3), lambda t: np.zeros(3))
