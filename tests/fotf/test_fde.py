"""Caputo FDE solvers against Mittag-Leffler solutions, exact solutions and mpmath."""

import mpmath as mp
import numpy as np
import pytest
from scipy.special import gamma

from fotf import FDEResult, mittag_leffler, solve_fde


def observed_order(errors):
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


@pytest.mark.parametrize("method", ["pece", "trapezoidal"])
@pytest.mark.parametrize("alpha", [0.3, 0.7, 1.0, 1.5])
def test_relaxation_against_mittag_leffler(method, alpha):
    # D^a y = -y, y(0) = 1 (y'(0) = 0): y = E_a(-t^a); expected order min(2, 1 + a)
    # at a fixed time away from the initial layer
    y0 = 1.0 if alpha <= 1 else [[1.0], [0.0]]
    errors = []
    for n in (200, 400, 800):
        t = np.linspace(0.0, 2.0, n + 1)
        res = solve_fde(lambda t, y: -y, alpha, y0, t, method)
        errors.append(abs(res.y[0, -1] - mittag_leffler(-(2.0**alpha), alpha)))
        # over the whole grid (initial layer included) the error is still small
        assert np.max(np.abs(res.y[0] - mittag_leffler(-(t**alpha), alpha))) < 1e-2
    assert errors[-1] < 2e-5
    expected = min(2.0, 1.0 + alpha)
    assert np.all(np.abs(observed_order(errors) - expected) < 0.35), errors


def dff_benchmark(alpha):
    """Diethelm-Ford-Freed (2002) test problem, exact y = t^8 - 3 t^(4+a/2) + 9/4 t^a."""

    def f(t, y):
        return (40320 / gamma(9 - alpha) * t ** (8 - alpha)
                - 3 * gamma(5 + alpha / 2) / gamma(5 - alpha / 2) * t ** (4 - alpha / 2)
                + 9 / 4 * gamma(alpha + 1) + (1.5 * t ** (alpha / 2) - t**4) ** 3
                - np.abs(y) ** 1.5)

    return f


@pytest.mark.parametrize("alpha", [1.25, 1.7])
def test_nonlinear_benchmark_second_order(alpha):
    errors = []
    for n in (80, 160, 320):
        t = np.linspace(0.0, 1.0, n + 1)
        res = solve_fde(dff_benchmark(alpha), alpha, [[0.0], [0.0]], t)
        exact = t**8 - 3 * t ** (4 + alpha / 2) + 9 / 4 * t**alpha
        errors.append(np.max(np.abs(res.y[0] - exact)))
    assert errors[-1] < 1e-4
    assert np.all(np.abs(observed_order(errors) - 2.0) < 0.15), errors


def test_nonlinear_benchmark_fractional_order_below_one():
    t = np.linspace(0.0, 1.0, 641)
    res = solve_fde(dff_benchmark(0.5), 0.5, 0.0, t)
    exact = t**8 - 3 * t**4.25 + 9 / 4 * t**0.5
    assert np.max(np.abs(res.y[0] - exact)) < 2e-4
    assert abs(res.y[0, -1] - 0.25) < 2e-5


def test_mixed_order_system_against_mpmath_laplace():
    # D^0.6 y1 = -y1 + 0.5 y2, D^1.4 y2 = -y1 - 0.2 y2, y1(0)=1, y2(0)=0, y2'(0)=1
    A = np.array([[-1.0, 0.5], [-1.0, -0.2]])
    times = [1.0, 2.5, 4.0]

    def transforms(s):
        b1, b2 = s ** mp.mpf(-0.4), s ** mp.mpf(-0.6)
        p1, p2 = s ** mp.mpf(0.6) + 1, s ** mp.mpf(1.4) + mp.mpf(0.2)
        det = p1 * p2 + mp.mpf(0.5)
        return (b1 * p2 + mp.mpf(0.5) * b2) / det, (p1 * b2 - b1) / det

    with mp.workdps(50):
        ref = np.array([[float(mp.invertlaplace(lambda s, i=i: transforms(s)[i], tt,
                                                method="talbot")) for i in (0, 1)]
                        for tt in times])
    for method in ("pece", "trapezoidal"):
        errors = []
        for n in (1000, 2000):
            t = np.linspace(0.0, 4.0, n + 1)
            res = solve_fde(lambda t, y: A @ y, [0.6, 1.4], [[1.0, 0.0], [0.0, 1.0]], t,
                            method, jac=lambda t, y: A)
            idx = [int(round(tt / 4.0 * n)) for tt in times]
            errors.append(np.max(np.abs(res.y[:, idx].T - ref)))
        assert errors[-1] < 1e-5
        assert abs(observed_order(errors)[0] - 1.6) < 0.2, errors


def test_trapezoidal_newton_with_and_without_jacobian():
    # D^0.5 y = -y^2: finite-difference and exact Jacobians give the same solution,
    # and a fine PECE reference agrees
    t = np.linspace(0.0, 3.0, 601)
    exact_jac = solve_fde(lambda t, y: -(y**2), 0.5, 1.0, t, "trapezoidal",
                          jac=lambda t, y: np.diag(-2 * y))
    fd_jac = solve_fde(lambda t, y: -(y**2), 0.5, 1.0, t, "trapezoidal")
    assert np.max(np.abs(exact_jac.y - fd_jac.y)) < 1e-9
    t_fine = np.linspace(0.0, 3.0, 9601)
    fine = solve_fde(lambda t, y: -(y**2), 0.5, 1.0, t_fine)
    late = t >= 0.5   # past the initial layer
    assert np.max(np.abs(exact_jac.y[0, late] - fine.y[0, ::16][late])) < 5e-5
    assert exact_jac.newton_iterations >= 1 and exact_jac.njev > 0


def test_stiff_problem_implicit_versus_explicit():
    # D^0.8 y = -1000 y with h = 0.01: the explicit method blows up, the implicit
    # rule stays bounded and is accurate once the initial layer has passed
    t = np.linspace(0.0, 10.0, 1001)
    with pytest.raises(RuntimeError, match="non-finite"):
        solve_fde(lambda t, y: -1000 * y, 0.8, 1.0, t, "pece")
    res = solve_fde(lambda t, y: -1000 * y, 0.8, 1.0, t, "trapezoidal")
    assert np.all(np.abs(res.y) <= 1.0)
    exact = mittag_leffler(-1000 * t[500:] ** 0.8, 0.8)
    assert np.max(np.abs(res.y[0, 500:] - exact)) < 1e-6


def test_nonzero_start_time_and_corrector_iterations():
    # D^a y = -y on [1, 3] with y(1) = 1 is the shifted relaxation
    t = np.linspace(1.0, 3.0, 801)
    one = solve_fde(lambda t, y: -y, 0.7, 1.0, t)
    three = solve_fde(lambda t, y: -y, 0.7, 1.0, t, corrector_iterations=3)
    exact = mittag_leffler(-((t - 1.0) ** 0.7), 0.7)
    assert np.max(np.abs(one.y[0, 200:] - exact[200:])) < 1e-5
    assert np.max(np.abs(three.y[0, 200:] - exact[200:])) < 1e-5
    assert three.nfev > one.nfev


def test_fft_history_matches_direct_sum():
    # a grid longer than the direct block exercises the FFT splitting; compare with a
    # plain O(N^2) PECE written here
    alpha, n = 0.6, 300
    t = np.linspace(0.0, 3.0, n + 1)
    h = t[1]
    res = solve_fde(lambda t, y: np.sin(t) - y**3, alpha, 0.5, t)
    y = np.zeros(n + 1)
    fv = np.zeros(n + 1)
    y[0] = 0.5
    fv[0] = np.sin(0.0) - y[0] ** 3
    for k in range(1, n + 1):
        j = np.arange(k)
        b = (k - j) ** alpha - (k - j - 1) ** alpha
        yp = 0.5 + h**alpha / gamma(alpha + 1) * np.sum(b * fv[:k])
        a = (k - j + 1) ** (alpha + 1) - 2 * (k - j) ** (alpha + 1) + np.abs(k - j - 1) ** (
            alpha + 1)
        a[0] = (k - 1) ** (alpha + 1) - (k - 1 - alpha) * k**alpha
        y[k] = 0.5 + h**alpha / gamma(alpha + 2) * (
            np.sum(a * fv[:k]) + np.sin(t[k]) - yp**3)
        fv[k] = np.sin(t[k]) - y[k] ** 3
    assert np.max(np.abs(res.y[0] - y)) < 1e-13


def test_result_object():
    t = np.linspace(0.0, 1.0, 11)
    res = solve_fde(lambda t, y: -y, [0.5, 0.9], [1.0, 2.0], t)
    assert isinstance(res, FDEResult)
    assert res.y.shape == (2, 11) and np.array_equal(res.t, t)
    assert np.array_equal(res.alpha, [0.5, 0.9])
    tr = res.to_timeresponse()
    assert np.array_equal(tr.time, t) and np.array_equal(tr.outputs, res.y)


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [({"alpha": 0.0}, ValueError, "alpha"), ({"alpha": 2.0}, ValueError, "alpha"),
     ({"alpha": np.nan}, ValueError, "alpha"), ({"alpha": -0.5}, ValueError, "alpha"),
     ({"timepts": [0.0, 0.2, 0.1]}, ValueError, "increasing"),
     ({"timepts": [0.0, 0.0, 0.1]}, ValueError, "increasing"),
     ({"timepts": [-0.1, 0.0, 0.1]}, ValueError, ">= 0"),
     ({"timepts": [0.0, 0.1, 0.3]}, ValueError, "uniform"),
     ({"timepts": [0.0, np.inf]}, ValueError, "finite"),
     ({"timepts": [0.0]}, ValueError, "two"),
     ({"y0": np.nan}, ValueError, "y0"),
     ({"alpha": [0.5, 0.5], "y0": [1.0, 2.0, 3.0]}, ValueError, "y0"),
     ({"alpha": 1.5, "y0": 1.0}, ValueError, r"shape \(2, 1\)"),
     ({"alpha": [0.5, 1.5], "y0": [[1.0, 1.0], [1.0, 0.0]]}, ValueError, "y0\\[1\\]"),
     ({"method": "euler"}, ValueError, "method"),
     ({"corrector_iterations": 0}, ValueError, "corrector_iterations"),
     ({"tol": 0.0}, ValueError, "tol"), ({"f": 3.0}, TypeError, "f must be callable")],
)
def test_bad_input(kwargs, exc, match):
    args = {"f": lambda t, y: -y, "alpha": 0.5, "y0": 1.0,
            "timepts": np.linspace(0.0, 1.0, 11)}
    args.update(kwargs)
    with pytest.raises(exc, match=match):
        solve_fde(args.pop("f"), args.pop("alpha"), args.pop("y0"), args.pop("timepts"),
                  **args)


def test_wrong_rhs_size():
    with pytest.raises(ValueError, match="f\\(t, y\\) must return 2 values"):
        solve_fde(lambda t, y: 1.0, 0.5, [1.0, 1.0], [0.0, 0.1, 0.2])


def test_weights_against_mpmath():
    # the product-integration weights stay accurate for large indices, where their
    # definitions cancel catastrophically in double precision
    from fotf.fde import _weights

    alphas = np.array([0.3, 0.9, 1.5, 1.99])
    A, B, A0 = _weights(alphas, 200001)
    worst = 0.0
    with mp.workdps(50):
        for i, a in enumerate(alphas):
            am = mp.mpf(a)
            p = am + 1
            for k in (1, 2, 9, 10, 11, 100, 1000, 200000):
                kk = mp.mpf(k)
                refs = ((kk + 1) ** p - 2 * kk**p + (kk - 1) ** p, kk**am - (kk - 1) ** am,
                        (kk - 1) ** p - (kk - 1 - am) * kk**am)
                for value, ref in zip((A[i, k], B[i, k], A0[i, k]), refs, strict=True):
                    worst = max(worst, abs(float((value - ref) / ref)))
    assert worst < 1e-13


@pytest.mark.parametrize(
    ("f", "match"),
    [
        (lambda t, y: 1j * y, r"f\(t, y\) must return real numbers, got complex"),
        (lambda t, y: None, r"f\(t, y\) must return real numbers .*got None at t = 0"),
        (lambda t, y: "abc", r"f\(t, y\) must return real numbers .*'abc'"),
        (lambda t, y: [y, [1.0, 2.0]], r"f\(t, y\) must return real numbers"),
        (lambda t, y: {"y": y}, r"f\(t, y\) must return real numbers, got dict"),
    ],
)
def test_f_returning_non_real_values_names_f(f, match):
    # these gave a ComplexWarning (imaginary part dropped), a misleading RuntimeError
    # or numpy's own message
    for method in ("pece", "trapezoidal"):
        with pytest.raises(TypeError, match=match):
            solve_fde(f, 0.5, 1.0, np.linspace(0, 1, 11), method=method)


def test_f_returning_complex_with_zero_imaginary_part_is_accepted():
    t = np.linspace(0, 1, 11)
    a = solve_fde(lambda t, y: -y + 0j, 0.5, 1.0, t).y
    b = solve_fde(lambda t, y: -y, 0.5, 1.0, t).y
    assert np.array_equal(a, b)


def test_jac_returning_none_names_jac():
    with pytest.raises(TypeError, match=r"jac\(t, y\) must return real numbers"):
        solve_fde(lambda t, y: -y, 0.5, 1.0, np.linspace(0, 1, 11), method="trapezoidal",
                  jac=lambda t, y: None)


def test_step_count_past_the_limit_is_refused_up_front():
    # issue 21: a 1e6-step grid ran for minutes; it is refused before f is called
    import time

    from fotf.config import get_default

    calls = []
    n = get_default("fde.max_steps") + 1
    t0 = time.monotonic()
    with pytest.raises(ValueError, match="fde.max_steps"):
        solve_fde(lambda t, y: calls.append(t) or -y, 0.5, 1.0, np.linspace(0, 1, n + 1))
    assert time.monotonic() - t0 < 1.0 and not calls
