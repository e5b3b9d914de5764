"""Mittag-Leffler functions against mpmath, closed forms and identities."""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.special import erfcx

from fotf import mittag_leffler, mittag_leffler_derivative


def ml_series(z, alpha, beta=1.0, gamma=1.0):
    """Reference: the power series summed in enough digits to beat cancellation."""
    zc = complex(z)
    big = abs(zc) ** (1 / alpha)
    with mp.workdps(int(big / 2.3) + 50):
        zz = mp.mpc(zc.real, zc.imag)
        a, b, g = mp.mpf(alpha), mp.mpf(beta), mp.mpf(gamma)
        total, coef, power, k = mp.mpf(0), mp.mpf(1), mp.mpf(1), 0
        tiny = mp.mpf(10) ** (-40)
        while True:
            term = coef * power * mp.rgamma(a * k + b)
            total += term
            if k > max(30, 3 * big / alpha) and abs(term) < tiny:
                return complex(total)
            coef *= (g + k) / (k + 1)
            power *= zz
            k += 1


def relerr(value, ref):
    return abs(value - ref) / max(1.0, abs(ref))


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.8, 1.0, 1.5, 1.9, 2.5])
@pytest.mark.parametrize("beta", [1.0, 0.5, 2.0, -0.7])
def test_two_parameter_against_series(alpha, beta):
    worst = 0.0
    for r in [0.1, 0.7, 3.0, 20.0]:
        if r ** (1 / alpha) > 150:
            continue
        for theta in np.linspace(-np.pi, np.pi, 9):
            z = r * np.exp(1j * theta)
            worst = max(worst, relerr(complex(mittag_leffler(z, alpha, beta)),
                                      ml_series(z, alpha, beta)))
    assert worst < 2e-13


@pytest.mark.parametrize(
    ("z", "alpha", "beta"),
    [(-1e3, 1.7, 1.0), (-3e3, 1.3, 1.0), (200j, 0.9, 1.0), (500 + 500j, 1.5, 1.0),
     (-1e3, 2.2, 1.0), (-400.0, 1.2, 0.6), (-200 + 50j, 1.8, 1.8)],
)
def test_large_arguments_against_series(z, alpha, beta):
    value = complex(mittag_leffler(complex(z), alpha, beta))
    ref = ml_series(z, alpha, beta)
    assert abs(value - ref) <= 1e-13 * abs(ref)


@pytest.mark.parametrize("alpha", [0.3, 0.8])
@pytest.mark.parametrize("lam", [1e3, 1e4])
def test_large_negative_against_invertlaplace(alpha, lam):
    # E_alpha(-lam) = y(t) at t = lam^(1/alpha) with Y(s) = s^(alpha-1)/(s^alpha + 1);
    # for alpha < 1 the transform has no poles on the principal sheet
    with mp.workdps(30):
        t = mp.mpf(lam) ** (1 / mp.mpf(alpha))
        ref = float(mp.invertlaplace(lambda s: s ** (alpha - 1) / (s**alpha + 1), t,
                                     method="talbot"))
    assert abs(mittag_leffler(-lam, alpha) - ref) <= 1e-13 * abs(ref)


def test_special_cases():
    # exponentially small values are accurate in the absolute sense only
    x = np.linspace(-30, 30, 121)
    assert np.allclose(mittag_leffler(x, 1.0), np.exp(x), rtol=1e-13, atol=1e-15)
    w = np.linspace(0, 40, 81)
    assert np.allclose(mittag_leffler(-(w**2), 2.0), np.cos(w), rtol=0, atol=1e-13)
    # E_{1/2}(-z) = erfcx(z) up to z = 1e6
    zs = np.concatenate([np.linspace(0, 10, 41), [1e2, 1e3, 1e4, 1e6]])
    assert np.allclose(mittag_leffler(-zs, 0.5), erfcx(zs), rtol=1e-13, atol=0)
    # E_{1,2}(z) = (e^z - 1)/z, also complex
    zc = np.array([0.3, -2.0, 5.0, 3 + 4j, -10 - 1j, 20j])
    assert np.allclose(mittag_leffler(zc, 1.0, 2.0), np.expm1(zc) / zc, rtol=1e-13, atol=0)


def test_three_parameter_against_series():
    # gamma != 1 where the contour can leave all singularities to its left
    cases = [(-5.0, 0.5, 1.0, 0.7), (-20.0, 0.8, 1.3, 2.0), (-3 - 4j, 0.6, 1.0, 1.5),
             (0.9, 1.2, 1.0, 0.5), (-50.0, 0.9, 2.0, 0.7), (-2.0, 1.9, 2.0, 0.7),
             (1.0j, 2.5, 0.5, 2.0)]
    for z, a, b, g in cases:
        value = complex(mittag_leffler(complex(z), a, b, g))
        assert relerr(value, ml_series(z, a, b, g)) < 2e-12, (z, a, b, g)


@pytest.mark.parametrize(
    ("z", "alpha", "beta", "gamma"),
    [(5.0, 0.8, 1.0, 2.0), (20j, 1.5, 1.0, 2.0), (-30.0, 1.7, 0.5, 2.0),
     (3.0, 0.5, 1.0, 3.0), (-8 + 8j, 1.2, 1.3, 2.0)],
)
def test_integer_gamma_poles_against_series(z, alpha, beta, gamma):
    # singularities on the principal sheet are poles of order gamma (residues on circles)
    value = complex(mittag_leffler(complex(z), alpha, beta, gamma))
    assert relerr(value, ml_series(z, alpha, beta, gamma)) < 1e-11


def test_three_parameter_identity():
    # E^2_{1,1}(z) = (1 + z) e^z (series: (2)_k/k! = k + 1)
    z = np.array([-3.0, -0.2, 0.1, 0.4])
    assert np.allclose(mittag_leffler(z, 1.0, 1.0, 2.0), (1 + z) * np.exp(z), rtol=1e-13)


def test_three_parameter_unsupported_region_raises():
    with pytest.raises(ValueError, match="non-integer gamma"):
        mittag_leffler(50.0, 0.5, 1.0, 0.7)


def test_derivative_against_finite_difference_of_reference():
    for z, a, b in [(-2.0, 0.7, 1.0), (1.5, 1.3, 0.8), (-0.3, 0.5, 1.0)]:
        h = 1e-6
        fd = (ml_series(z + h, a, b) - ml_series(z - h, a, b)) / (2 * h)
        assert abs(mittag_leffler_derivative(z, a, b) - fd.real) < 1e-8
    x = np.array([-2.0, -0.3, 0.0, 0.2, 1.0, 4.0])
    assert np.allclose(mittag_leffler_derivative(x, 1.0, order=2), np.exp(x), rtol=1e-11)
    # d/dz E_0.8(z) at z = 3, where the pole s = 3^(1/0.8) is on the principal sheet
    h = 1e-6
    fd = (ml_series(3 + h, 0.8) - ml_series(3 - h, 0.8)).real / (2 * h)
    assert mittag_leffler_derivative(3.0, 0.8) == pytest.approx(fd, rel=1e-8)


def test_types_and_shapes():
    assert isinstance(mittag_leffler(2.0, 0.5), np.floating)
    assert isinstance(mittag_leffler(2, 0.5), np.floating)
    assert isinstance(mittag_leffler(2.0 + 0j, 0.5), np.complexfloating)
    out = mittag_leffler(np.zeros((2, 3)), 0.5, 2.0)
    assert out.shape == (2, 3) and out.dtype == float
    assert np.allclose(out, 1.0)          # E_{a,2}(0) = 1/Gamma(2)
    # real input gives the real value of the (real) function, not a cut-off complex
    assert mittag_leffler(-3.0, 0.5) == pytest.approx(erfcx(3.0), rel=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"alpha": 0.0}, "alpha"), ({"alpha": -1.0}, "alpha"), ({"alpha": np.inf}, "alpha"),
     ({"alpha": 0.5, "beta": np.nan}, "beta"), ({"alpha": 0.5, "gamma": 0.0}, "gamma")],
)
def test_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        mittag_leffler(1.0, **kwargs)


def test_bad_z():
    with pytest.raises(ValueError, match="z must be finite"):
        mittag_leffler([1.0, np.nan], 0.5)
    with pytest.raises(TypeError, match="z"):
        mittag_leffler("1", 0.5)
    with pytest.raises(TypeError, match="alpha"):
        mittag_leffler(1.0, "0.5")
    with pytest.raises(ValueError, match="order"):
        mittag_leffler_derivative(1.0, 0.5, order=-1)


def test_overflow_is_reported():
    with pytest.raises(ValueError, match="overflows"):
        mittag_leffler(1000.0, 0.5)          # about exp(1e6)


@pytest.mark.parametrize("z,alpha,beta", [(-5.0, 0.7, -2.5), (-10.0, 0.7, -2.5),
                                          (-60.0, 0.9, -2.0), (3.0 + 4.0j, 0.9, -1.5)])
def test_negative_beta_below_minus_one_to_the_documented_accuracy(z, alpha, beta):
    # the Notes promise about 1e-11 relative for beta < -1 (digits lost on the contour)
    assert abs(mittag_leffler(z, alpha, beta) - ml_series(z, alpha, beta)) <= 2e-11 * abs(
        ml_series(z, alpha, beta))


# ------------------------------------------------ the supported region (issue #11)
def _series_derivative(z, alpha, beta, gamma, k):
    """Reference: the k-th derivative of the series, term by term, in mpmath."""
    zc = complex(z)
    big = abs(zc) ** (1 / alpha)
    with mp.workdps(int(big / 2.3) + 50):
        zz = mp.mpc(zc.real, zc.imag)
        a, b, g = mp.mpf(alpha), mp.mpf(beta), mp.mpf(gamma)
        total, n = mp.mpf(0), k
        tiny = mp.mpf(10) ** (-40)
        while True:
            coef = mp.rf(g, n) / mp.factorial(n) * mp.ff(n, k)
            term = coef * zz ** (n - k) * mp.rgamma(a * n + b)
            total += term
            if n > max(30, 3 * big / alpha + 2 * gamma) and abs(term) < tiny:
                return complex(total)
            n += 1


# (beta, gamma) on and inside the edges of the region: beta <= 5, and beta >= -2.5,
# -1, 0.5 for gamma <= 1, 2, 3
REGION_BG = [(-2.5, 0.3), (-2.5, 1.0), (-1.0, 2.0), (5.0, 0.5), (5.0, 3.0), (0.5, 3.0),
             (1.0, 1.0), (2.5, 2.5), (0.0, 1.5)]
REGION_Z = [0.45, -0.7 + 0.2j, 0.89, 3.0, -8.0, 6j, -3 - 4j, 25.0]


@pytest.mark.parametrize("alpha", [0.1, 0.5, 1.0, 1.7, 2.5])
def test_supported_region_meets_the_documented_accuracy(alpha):
    returned = 0
    for beta, gamma in REGION_BG:
        for z in REGION_Z:
            if abs(z) ** (1 / alpha) > 60:
                continue
            try:
                value = complex(mittag_leffler(complex(z), alpha, beta, gamma))
            except ValueError as err:  # only the documented refusal far out
                assert not float(gamma).is_integer() and "non-integer gamma" in str(err) \
                    or "no accurate contour" in str(err)
                continue
            ref = ml_series(z, alpha, beta, gamma)
            assert relerr(value, ref) <= 5e-11, (z, alpha, beta, gamma)
            returned += 1
    assert returned >= 15


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"alpha": 2.5001}, r"alpha must be in \(0, 2.5\]"),
     ({"alpha": 0.5, "gamma": 3.0001}, r"gamma must be in \(0, 3.0\]"),
     ({"alpha": 0.5, "beta": -2.5001}, r"beta must be in \[-2.5, 5.0\]"),
     ({"alpha": 0.5, "beta": -1.0001, "gamma": 1.5}, r"beta must be in \[-1.0, 5.0\]"),
     ({"alpha": 0.5, "beta": 5.0001}, r"beta must be in \[-2.5, 5.0\]"),
     ({"alpha": 0.5, "beta": 0.4999, "gamma": 2.5}, r"beta must be in \[0.5, 5.0\]"),
     ({"alpha": 0.7, "beta": 15, "gamma": 21}, "gamma must be"),   # was -8.32, not 5.7e-11
     ({"alpha": 0.7, "beta": 1, "gamma": 20}, "gamma must be"),    # was off by 7e-7
     ({"alpha": 0.7, "beta": 1e6}, "beta must be")],               # was OverflowError
)
def test_outside_the_region_is_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        mittag_leffler(0.5, **kwargs)


def test_region_edges_are_accepted():
    for kwargs in ({"alpha": 2.5}, {"alpha": 0.5, "gamma": 3.0, "beta": 0.5},
                   {"alpha": 0.5, "beta": -2.5}, {"alpha": 0.5, "beta": 5.0, "gamma": 2.0},
                   {"alpha": 0.5, "beta": -1.0, "gamma": 2.0}):
        value = complex(mittag_leffler(0.3 + 0j, **kwargs))
        ref = ml_series(0.3, kwargs["alpha"], kwargs.get("beta", 1.0), kwargs.get("gamma", 1.0))
        assert relerr(value, ref) <= 1e-14


@pytest.mark.parametrize("order", [10, 20, 3])
def test_high_derivatives_are_refused(order):
    # k = 10 was off by 6e-5, k = 20 returned -2.0e19 (true 1.39e8)
    with pytest.raises(ValueError, match=rf"gamma must be .*order={order} needs"):
        mittag_leffler_derivative(0.5, 0.7, order=order)


@pytest.mark.parametrize(("z", "alpha", "beta"), [(0.5, 0.7, 1.0), (-3.0, 1.3, 0.5),
                                                  (2j, 0.5, 1.0), (-20.0, 1.9, 1.0)])
def test_second_derivative_against_the_differentiated_series(z, alpha, beta):
    value = complex(mittag_leffler_derivative(complex(z), alpha, beta, order=2))
    assert relerr(value, _series_derivative(z, alpha, beta, 1.0, 2)) <= 2e-11


def test_series_does_not_stop_at_a_pole_of_gamma():
    # alpha k + beta = 0 at k = 10 made a term vanish and the sum stop (error 1e-3)
    value = mittag_leffler(0.49, 0.1, -1.0, 1.0)
    assert relerr(value, ml_series(0.49, 0.1, -1.0, 1.0)) <= 1e-14


# --- issue 21: the 5e-11 promise for large |z| (the residues' phase in extended precision) ---


def _cos_sqrt(x):
    with mp.workdps(40 + int(math.log10(x))):
        return float(mp.cos(mp.sqrt(mp.mpf(x))))


@pytest.mark.parametrize("x", [1e12, 1e16, 1e20, 3.7e13, 1e300])
def test_alpha_two_large_negative_argument(x):
    # E_2(-x) = cos(sqrt(x)) at the exact double x
    assert abs(float(mittag_leffler(-x, 2.0)) - _cos_sqrt(x)) < 5e-11


def test_alpha_two_random_large_arguments():
    rng = np.random.default_rng(21)
    for x in 10.0 ** rng.uniform(6, 22, 25):
        with mp.workdps(60):
            sq = mp.sqrt(mp.mpf(x))
            sinc = float(mp.sin(sq) / sq)
        assert abs(float(mittag_leffler(-x, 2.0)) - _cos_sqrt(x)) < 5e-11
        # E_{2,2}(-x) = sin(sqrt x)/sqrt x
        assert abs(float(mittag_leffler(-x, 2.0, 2.0)) - sinc) < 5e-11


@pytest.mark.parametrize("y", [1e8, 1e12, 1e15])
def test_exponential_on_the_imaginary_axis(y):
    with mp.workdps(40):
        ref = complex(mp.exp(mp.mpc(0, y)))
    assert abs(complex(mittag_leffler(1j * y, 1.0)) - ref) < 5e-11
