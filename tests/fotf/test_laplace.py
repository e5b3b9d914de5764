"""Inverse Laplace responses against closed forms, mpmath and Mittag-Leffler."""

import mpmath as mp
import numpy as np
import pytest
from scipy.special import erfcx

from fotf import FOTF, inverse_laplace_response, mittag_leffler

T60 = np.linspace(0.0, 60.0, 60001)


def test_half_order_step_closed_form():
    # 1/(s^0.5 + 1): y(t) = 1 - erfcx(sqrt t)
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    y = inverse_laplace_response(G, T60)
    assert np.max(np.abs(y - (1 - erfcx(np.sqrt(T60))))) < 1e-11


def test_half_order_impulse_closed_form():
    # L^-1[1/(s^0.5 + 1)] = 1/sqrt(pi t) - erfcx(sqrt t)
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    t = np.geomspace(1e-4, 100.0, 500)
    y = inverse_laplace_response(G, t, kind="impulse")
    exact = 1 / np.sqrt(np.pi * t) - erfcx(np.sqrt(t))
    assert np.max(np.abs(y - exact) / np.maximum(1.0, np.abs(exact))) < 1e-12


def test_first_order():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0])
    assert np.max(np.abs(inverse_laplace_response(G, T60) - (1 - np.exp(-T60)))) < 1e-12
    y_imp = inverse_laplace_response(G, T60, kind="impulse")
    assert np.max(np.abs(y_imp - np.exp(-T60))) < 1e-12


def test_second_order_closed_form():
    # 1/(s^2 + 0.5 s + 1): zeta = 0.25, wn = 1
    G = FOTF([1.0], [0.0], [1.0, 0.5, 1.0], [2.0, 1.0, 0.0])
    zeta = 0.25
    wd = np.sqrt(1 - zeta**2)
    exact = 1 - np.exp(-zeta * T60) * (np.cos(wd * T60) + zeta / wd * np.sin(wd * T60))
    assert np.max(np.abs(inverse_laplace_response(G, T60) - exact)) < 1e-12


def test_double_pole():
    G = FOTF([1.0], [0.0], [1.0, 2.0, 1.0], [2.0, 1.0, 0.0])    # 1/(s+1)^2
    exact = 1 - np.exp(-T60) * (1 + T60)
    assert np.max(np.abs(inverse_laplace_response(G, T60) - exact)) < 1e-12


def test_unstable_growing_mode():
    G = FOTF([1.0], [0.0], [1.0, -1.0], [1.0, 0.0])              # 1/(s - 1)
    t = np.linspace(0.0, 20.0, 2001)
    y = inverse_laplace_response(G, t)
    assert np.max(np.abs(y - np.expm1(t)) / np.maximum(1.0, np.expm1(t))) < 1e-13


@pytest.mark.parametrize("alpha", [0.7, 1.5, 1.8])
def test_fractional_poles_against_mittag_leffler(alpha):
    # 1/(s^alpha + 1): y = 1 - E_alpha(-t^alpha); for alpha > 1 poles lie on the
    # principal sheet (e^{+-i pi/alpha}), so the residue part is exercised
    G = FOTF([1.0], [0.0], [1.0, 1.0], [alpha, 0.0])
    t = np.linspace(0.0, 30.0, 301)
    ref = 1 - mittag_leffler(-(t**alpha), alpha)
    assert np.max(np.abs(inverse_laplace_response(G, t) - ref)) < 1e-12


def test_negative_numerator_order_against_mittag_leffler():
    # s^-0.5/(s^0.5 + 1): step transform s^(0.5-2)/(s^0.5+1) -> t E_{1/2,2}(-t^{1/2})
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.5])
    t = np.linspace(0.0, 40.0, 201)
    ref = t * mittag_leffler(-np.sqrt(t), 0.5, 2.0)
    assert np.max(np.abs(inverse_laplace_response(G, t) - ref) / np.maximum(1, ref)) < 1e-12


def test_biproper():
    # (s^0.5 + 2)/(s^0.5 + 1) = 1 + 1/(s^0.5 + 1): y = 2 - erfcx(sqrt t), y(0) = 1
    G = FOTF([1.0, 2.0], [0.5, 0.0], [1.0, 1.0], [0.5, 0.0])
    t = np.linspace(0.0, 10.0, 1001)
    y = inverse_laplace_response(G, t)
    assert y[0] == 1.0
    assert np.max(np.abs(y - (2 - erfcx(np.sqrt(t))))) < 1e-12


def test_incommensurate_orders_against_mpmath():
    # 1/(0.8 s^2.2 + 0.5 s^0.9 + 1), second method: mpmath Talbot at 50 digits (at 30
    # digits its fixed contour misses the poles at t = 40)
    G = FOTF([1.0], [0.0], [0.8, 0.5, 1.0], [2.2, 0.9, 0.0])
    t = np.array([0.5, 3.0, 10.0, 40.0])
    y = inverse_laplace_response(G, np.concatenate([[0.0], t]))
    assert y[0] == 0.0
    a, b = mp.mpf("2.2"), mp.mpf("0.9")
    with mp.workdps(50):
        ref = [float(mp.invertlaplace(lambda s: 1 / (s * (0.8 * s**a + 0.5 * s**b + 1)),
                                      tt, method="talbot")) for tt in t]
    assert np.max(np.abs(y[1:] - ref)) < 1e-9


def test_delay_shifts_response():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=1.5)
    t = np.linspace(0.0, 10.0, 1001)
    y = inverse_laplace_response(G, t)
    shifted = np.clip(t - 1.5, 0.0, None)
    exact = np.where(t >= 1.5, 1 - erfcx(np.sqrt(shifted)), 0.0)
    assert np.max(np.abs(y - exact)) < 1e-12


def test_non_uniform_timepts_match_uniform():
    G = FOTF([1.0], [0.0], [0.8, 0.5, 1.0], [2.2, 0.9, 0.0])
    t_uniform = np.linspace(0.0, 20.0, 2001)
    t_random = np.sort(np.random.default_rng(1).uniform(0.0, 20.0, 300))
    y_u = inverse_laplace_response(G, t_uniform)
    y_r = inverse_laplace_response(G, t_random)
    assert np.max(np.abs(np.interp(t_random, t_uniform, y_u) - y_r)) < 1e-4  # interp
    # the exact same times in both grids agree to rounding
    common = t_uniform[::100]
    assert np.allclose(inverse_laplace_response(G, common), y_u[::100], rtol=0, atol=1e-14)


def test_initial_values():
    G = FOTF([2.0], [0.0], [1.0, 1.0], [1.0, 0.0])
    assert inverse_laplace_response(G, [0.0], kind="impulse")[0] == 2.0
    G_half = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    assert inverse_laplace_response(G_half, [0.0], kind="impulse")[0] == np.inf


def test_zero_system():
    G = FOTF([0.0], [0.0], [1.0], [0.0])
    assert np.all(inverse_laplace_response(G, [0.0, 1.0]) == 0.0)


@pytest.mark.parametrize(
    ("timepts", "match"),
    [([-1.0, 0.0], ">= 0"), ([0.0, 2.0, 1.0], "increasing"), ([0.0, np.nan], "finite"),
     (np.zeros((2, 2)), "one-dimensional"), ([], "empty")],
)
def test_bad_timepts(timepts, match):
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    with pytest.raises(ValueError, match=match):
        inverse_laplace_response(G, timepts)


def test_bad_arguments():
    G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    with pytest.raises(ValueError, match="kind"):
        inverse_laplace_response(G, [1.0], kind="ramp")
    with pytest.raises(TypeError, match="G must be .*FOTF.*got list"):
        inverse_laplace_response([1.0], [1.0])
    with pytest.raises(ValueError, match="tol"):
        inverse_laplace_response(G, [1.0], tol=2.0)
    improper = FOTF([1.0, 1.0], [1.5, 0.0], [1.0, 1.0], [0.5, 0.0])
    with pytest.raises(ValueError, match="improper"):
        inverse_laplace_response(improper, [1.0])
    biproper = FOTF([1.0, 2.0], [0.5, 0.0], [1.0, 1.0], [0.5, 0.0])
    with pytest.raises(ValueError, match="strictly proper"):
        inverse_laplace_response(biproper, [1.0], kind="impulse")


def test_pole_on_a_contour_node():
    # place a pole pair exactly on a quadrature node of the contour of the last block;
    # the response must still match the closed form (no inf - inf)
    from fotf.config import get_default
    from fotf.laplace import _hyperbola_parameters

    a, m, h, _ = _hyperbola_parameters(float(get_default("laplace.block_ratio")),
                                       float(get_default("laplace.tol")))
    t = np.linspace(0.0, 10.0, 1001)
    t_block = t[t > 10.0 / get_default("laplace.block_ratio")][0]
    for k in (3, 5, 9):
        p = (m / t_block) * (1 + np.sin(1j * h * k - a))
        G = FOTF([abs(p) ** 2], [0.0], [1.0, -2 * p.real, abs(p) ** 2], [2.0, 1.0, 0.0])
        exact = 1 + np.real(2 * abs(p) ** 2 / (p * (p - np.conj(p))) * np.exp(p * t))
        y = inverse_laplace_response(G, t)
        assert np.max(np.abs(y - exact) / np.maximum(1.0, np.abs(exact))) < 1e-12


def test_denominator_root_on_the_branch_cut():
    # s^-0.5/(s + 1): the root s = -1 lies on the cut of s^-0.5, so it is no pole of the
    # cut-plane function; step transform s^(1-2.5)/(s+1) -> t^1.5 E_{1,2.5}(-t)
    G = FOTF([1.0], [0.0], [1.0, 1.0], [1.5, 0.5])
    t = np.linspace(0.0, 50.0, 501)
    ref = t**1.5 * mittag_leffler(-t, 1.0, 2.5)
    y = inverse_laplace_response(G, t)
    assert np.max(np.abs(y - ref) / np.maximum(1.0, ref)) < 1e-13
    # (s^0.5 + 1)/((s + 1)(s + 2)) against mpmath
    G2 = FOTF([1.0, 1.0], [0.5, 0.0], [1.0, 3.0, 2.0], [2.0, 1.0, 0.0])
    times = [0.5, 2.0, 7.0]
    with mp.workdps(40):
        ref2 = [float(mp.invertlaplace(lambda s: (mp.sqrt(s) + 1) / (s * (s + 1) * (s + 2)),
                                       tt, method="talbot")) for tt in times]
    assert np.max(np.abs(inverse_laplace_response(G2, times) - ref2)) < 1e-13
