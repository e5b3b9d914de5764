"""uam.paper against independent computations of the paper's closed loops.

With ``J J^# = I`` each error axis is a linear SISO loop. Its ISE for the reference
pulse (+2 m at 20 s, -2 m at 40 s) is computed here without the simulator:

* PID, ideal derivative (eq. 9): ``e' = -(kp e + ki z) / (1 + kd)``, ``z' = e``; the
  derivative of a step is not seen, so ``e`` jumps by the full +-2 m. ISE by the
  Lyapunov equation and matrix exponentials, segment by segment.
* FOPID, exact operators: ``e = 2 g(t - 20) - 2 g(t - 40)`` with ``g`` the impulse
  response of ``1 / (s + C(s))``; ISE by Parseval (``g`` has decayed to 1e-5 by
  20 s, so the finite horizon and the overlap change it by < 1e-4) and by
  Gauss-Legendre quadrature of ``g`` from ``fotf.impulse_response(method="laplace")``.
* FOPID with Oustaloup filters, PID with filtered derivative: python-control state
  space built here from the Oustaloup formula, ISE by the Lyapunov equation.
"""

from __future__ import annotations

import itertools

import control
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import expm, solve_continuous_lyapunov

import fotf
from uam import UAM, paper

KP, KI, KD, LAM, MU = 3.0, 0.1, 1.0, 0.1, 0.8
PULSE = [(20.0, 2.0), (40.0, -2.0)]


# ----------------------------------------------------------------- references
def _ise_linear(A, B, C, x0, jumps, t_final=60.0):
    """int_0^T (C x)^2 dt for x' = A x, x -> x + a B at each jump (t_k, a)."""
    A = np.atleast_2d(np.asarray(A, float))
    B = np.asarray(B, float).ravel()
    C = np.asarray(C, float).ravel()
    P = solve_continuous_lyapunov(A.T, -np.outer(C, C))
    t, x, total = 0.0, np.array(x0, float), 0.0
    for tk, a in [*jumps, (t_final, 0.0)]:
        xT = expm(A * (tk - t)) @ x
        total += x @ P @ x - xT @ P @ xT
        x, t = xT + a * B, tk
    return total


_PID_A = np.array([[-KP / (1 + KD), -KI / (1 + KD)], [1.0, 0.0]])  # state (e, z)


def _pid_ideal_ise(e0=0.0):
    return _ise_linear(_PID_A, [1.0, 0.0], [1.0, 0.0], [e0, 0.0], PULSE)


def _pulse_ise_ss(sys):
    """ISE of e = 2 g(t-20) - 2 g(t-40), g the impulse response of `sys`."""
    s = control.ss(sys)
    assert np.max(np.linalg.eigvals(s.A).real) < 0
    assert np.allclose(s.D, 0)
    return _ise_linear(s.A, s.B, s.C, np.zeros(s.nstates), PULSE)


def _oustaloup_ss(alpha, band=(1e-2, 1e2), N=5):
    """Oustaloup et al., IEEE TCAS-I 2000: K prod (s + w'_k) / (s + w_k), k = -N..N."""
    wb, wh = band
    k = np.arange(-N, N + 1)
    r = wh / wb
    wz = wb * r ** ((k + N + 0.5 * (1 - alpha)) / (2 * N + 1))
    wp = wb * r ** ((k + N + 0.5 * (1 + alpha)) / (2 * N + 1))
    sys = control.ss([], [], [], [[wh**alpha]])
    for z, p in zip(wz, wp, strict=True):
        sys = control.series(sys, control.ss([[-p]], [[1.0]], [[z - p]], [[1.0]]))
    return sys


def _loop(C):
    return control.feedback(control.ss(control.tf([1.0], [1.0, 0.0])), C)


def _fopid_parseval():
    def mag2(w):
        jw = 1j * w
        return abs(1.0 / (jw + KP + KI * jw ** (-LAM) + KD * jw**MU)) ** 2

    edges = [0.0, 1.0, 10.0, 100.0, np.inf]
    P = sum(quad(mag2, a, b, limit=200)[0] for a, b in itertools.pairwise(edges)) / np.pi
    return 8.0 * P  # two pulses of height 2, each 4 int g^2


def _gauss_nodes(edges, n=20):
    x, w = np.polynomial.legendre.leggauss(n)
    ts = [(b - a) / 2 * x + (a + b) / 2 for a, b in itertools.pairwise(edges)]
    ws = [(b - a) / 2 * w for a, b in itertools.pairwise(edges)]
    return np.concatenate(ts), np.concatenate(ws)


def _fopid_fotf_laplace():
    """ISE = 4 int_0^40 g^2 + 4 int_0^20 g^2 - 8 int_0^20 g(s) g(s + 20) ds, exactly.

    ``g`` from fotf's numerical inverse Laplace transform at Gauss-Legendre nodes on
    a mesh graded towards ``t = 0``, where ``g = 1 - O(t^0.2)``.
    """
    # G = 1 / (s + kp + ki s^-lam + kd s^mu) = s^lam / (s^(1+lam) + kd s^(mu+lam) + kp s^lam + ki)
    G = fotf.FOTF([1.0], [LAM], [1.0, KD, KP, KI], [1 + LAM, MU + LAM, LAM, 0.0])
    ta, wa = _gauss_nodes([0, 1e-6, 1e-4, 1e-2, 0.1, 0.5, 1, 2, 5, 10, 20])
    tb, wb = _gauss_nodes([20, 25, 30, 40])
    times, inverse = np.unique(np.concatenate([ta, tb, ta + 20]), return_inverse=True)
    g = np.asarray(fotf.impulse_response(G, times, method="laplace").outputs).ravel()[inverse]
    ga, gb, gc = np.split(g, [ta.size, ta.size + tb.size])
    i20, i2040, cross = wa @ ga**2, wb @ gb**2, wa @ (ga * gc)
    return 4 * (i20 + i2040) + 4 * i20 - 8 * cross, gc


# ------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def exact():
    return paper.table1("exact")


@pytest.fixture(scope="module")
def simulink():
    return paper.table1("simulink")


@pytest.fixture(scope="module")
def simulink_filtered():
    return paper.table1("simulink-filtered")


# --------------------------------------------------------------- validation
def test_exact_pid_matches_lyapunov_closed_form(exact):
    ref = _pid_ideal_ise()
    np.testing.assert_allclose(exact.pid, ref, rtol=1e-4)
    # the second jump meets the slow tail of the first (pole -0.034 1/s): the total is
    # 1.7% more than twice the first half
    first = _ise_linear(_PID_A, [1, 0], [1, 0], [2.0, 0.0], [], t_final=20.0)
    assert 0.01 < (ref - 2 * first) / ref < 0.03


def test_exact_fopid_matches_parseval_and_fotf(exact):
    parseval = _fopid_parseval()
    laplace, g_after_20 = _fopid_fotf_laplace()
    # Parseval includes the tail beyond the horizon and ignores the overlap of the
    # two pulses; both are tiny because g has decayed to 1e-5 by 20 s
    assert np.max(np.abs(g_after_20)) < 5e-5
    assert abs(laplace - parseval) / parseval < 2e-4
    np.testing.assert_allclose(exact.fopid, laplace, rtol=2e-3)


def test_exact_axes_identical_on_trajectory(exact):
    # J J# = I: three identical decoupled loops, whatever the configuration does
    for col in (exact.pid, exact.fopid):
        assert np.ptp(col) / col.mean() < 1e-5


def test_oustaloup_variant_matches_state_space():
    res = paper.table1("oustaloup")
    C = KP + KI * _oustaloup_ss(-LAM) + KD * _oustaloup_ss(MU)
    np.testing.assert_allclose(res.fopid, _pulse_ise_ss(_loop(C)), rtol=1e-3)
    np.testing.assert_allclose(res.pid, _pid_ideal_ise(), rtol=1e-4)


def test_simulink_pid_near_continuous_filtered_pid(simulink_filtered):
    # PID block derivative kd N s / (s + N), N = 100: the derivative sees the step,
    # so e jumps by 2 / (1 + kd) only. ode3 at dt = 0.01 (|N dt| = 1) stays within 1%.
    N = 100.0
    C = control.tf([KP], [1]) + control.tf([KI], [1, 0]) + control.tf([KD * N, 0], [1, N])
    ref = _pulse_ise_ss(_loop(control.ss(C)))
    np.testing.assert_allclose(simulink_filtered.pid, ref, rtol=1e-2)
    assert ref < 0.3 * _pid_ideal_ise()


def test_initial_error_quadratic_matches_closed_form():
    fit = paper.fit_initial_errors("exact")
    a = _ise_linear(_PID_A, [1, 0], [1, 0], [1.0, 0.0], [])
    c = _pid_ideal_ise()
    b = _pid_ideal_ise(1.0) - a - c
    np.testing.assert_allclose(fit.pid_coefficients, [a, b, c], rtol=2e-3, atol=1e-5)
    # no initial error brings the ideal-PID ISE down to the paper's: the minimum of
    # a e0^2 + b e0 + c is above every PID entry of Table 1
    assert c - b * b / (4 * a) > paper.TABLE1.pid.max()
    assert np.all(np.isnan(fit.initial_error))


def test_fitted_initial_errors_reproduce_paper_pid():
    fit = paper.fit_initial_errors("simulink")
    assert np.all(np.isfinite(fit.initial_error))
    res = paper.table1("simulink", initial_error=fit.initial_error)
    np.testing.assert_allclose(res.pid, paper.TABLE1.pid, rtol=2e-3)
    np.testing.assert_allclose(res.fopid, fit.fopid, rtol=2e-3)
    # ... and the FOPID predicted from those starts is close to the paper's on x and
    # y but not on z (the conclusion of docs/reproducibility.rst and the report)
    rel = np.abs(res.fopid / paper.TABLE1.fopid - 1)
    assert np.all(rel[:2] < 0.05) and rel[2] > 0.1


def test_simulink_reproduces_the_x_column_only(simulink):
    # the conclusions of the report and docs/reproducibility.rst, column by column
    T = paper.TABLE1
    for ours, theirs in ((simulink.pid, T.pid), (simulink.fopid, T.fopid)):
        rel = np.abs(ours / theirs - 1)
        assert rel[0] < 0.05 and np.all(rel[1:] > 0.15)
    assert abs(simulink.average - T.average) < 1.0


def test_simulink_pid_level_follows_the_derivative_block_stage_rule(simulink):
    # ode3 with a Derivative block at kd = 1 leaves a / (1 + g), g = 2/9 - 1/3 + 4/9 =
    # 1/3, of each step in the error; after the few-step transient the loop is the
    # ideal PID's (e' = -(kp e + ki z) / (1 + kd)), so ISE ~ ideal * (1 + g)^-2
    g = 2 / 9 - 1 / 3 + 4 / 9
    np.testing.assert_allclose(simulink.pid, _pid_ideal_ise() / (1 + g) ** 2, rtol=1.5e-2)


def _van_loan(A, Q, T):
    """(W, e^{AT}) with W = int_0^T e^{A^T t} Q e^{A t} dt (Van Loan, IEEE TAC 1978)."""
    n = A.shape[0]
    F = expm(np.block([[-A.T, Q], [np.zeros((n, n)), A]]) * T)
    return F[n:, n:].T @ F[:n, n:], F[n:, n:]


def _pid_no_feedforward_ise(axis):
    """Ideal PID without hd': e' = hd'(t) - (kp e + ki z) / (1 + kd), plus the pulse.

    The helix velocity is generated by the state (sin t/2, cos t/2, 1); the ISE is
    accumulated over 0.5 s pieces (long Van Loan exponentials lose accuracy).
    """
    A = np.zeros((5, 5))  # state (e, z, sin(t/2), cos(t/2), 1)
    A[0, :2] = [-KP / (1 + KD), -KI / (1 + KD)]
    A[1, 0] = 1.0
    A[2, 3], A[3, 2] = 0.5, -0.5
    col, gain = {0: (2, -0.5), 1: (3, 0.5), 2: (4, 0.5)}[axis]  # hd' of x, y, z
    A[0, col] = gain
    Q = np.zeros((5, 5))
    Q[0, 0] = 1.0
    W, F = _van_loan(A, Q, 0.5)
    x, total = np.array([0.0, 0.0, 0.0, 1.0, 1.0]), 0.0
    for k in range(120):
        total += x @ W @ x
        x = F @ x
        if k in (39, 79):  # t = 20 s, 40 s
            x[0] += 2.0 if k == 39 else -2.0
    return total


def test_no_feedforward_pid_matches_van_loan():
    res = paper.table1("exact", feedforward=False)
    np.testing.assert_allclose(res.pid, [_pid_no_feedforward_ise(i) for i in range(3)],
                               rtol=1e-4)


# ------------------------------------------------------------- the scenario
def test_trajectory_formula_and_pulse():
    tr = paper.trajectory()
    for t in (0.0, 7.3, 19.999, 20.0, 39.999, 40.0, 55.0):
        expected = np.array([np.cos(t / 2) + 2, np.sin(t / 2) + 2, t / 2])
        if 20.0 <= t < 40.0:
            expected += 2.0
        np.testing.assert_allclose(tr.hd(t), expected, atol=1e-12)
    # velocity = derivative of the smooth part (central difference)
    t, h = 11.0, 1e-5
    fd = (tr.smooth(t + h) - tr.smooth(t - h)) / (2 * h)
    np.testing.assert_allclose(tr.hd_dot(t), fd, atol=1e-8)
    np.testing.assert_array_equal(paper.trajectory(feedforward=False).hd_dot(t), np.zeros(3))


def test_start_configuration_sets_initial_error():
    model = UAM()
    e0 = np.array([0.3, -0.2, 0.1])
    q0 = paper.start_configuration(model, e0)
    np.testing.assert_allclose(paper.trajectory().hd(0.0) - model.fkine(q0), e0, atol=1e-12)
    run = paper.run("simulink", initial_error=e0, t_final=0.1)
    np.testing.assert_allclose(run.pid.e[0], e0, atol=1e-12)


def test_gains_and_table_constants():
    assert dict(paper.GAINS) == {"kp": 3.0, "ki": 0.1, "kd": 1.0, "lam": 0.1, "mu": 0.8}
    assert paper.T_FINAL == 60.0
    T = paper.TABLE1
    # the paper's printed improvements follow from its own columns
    np.testing.assert_allclose(100 * (T.pid - T.fopid) / T.pid, T.improvement, atol=6e-3)
    assert abs(T.improvement.mean() - T.average) < 5e-3
    with pytest.raises(ValueError):
        T.pid[0] = 1.0


def test_table1_result_display(simulink):
    text = str(simulink)
    for value in ("1.5526", "2.1846", "21.27%", f"{simulink.pid[0]:.4f}"):
        assert value in text
    md = simulink.to_markdown().splitlines()
    assert len(md) == 6 and md[1].startswith("|---")
    np.testing.assert_allclose(
        simulink.improvement, 100 * (simulink.pid - simulink.fopid) / simulink.pid
    )


# --------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "call",
    [
        lambda: paper.table1("matlab"),
        lambda: paper.run("ode45"),
        lambda: paper.pid_controller("nope"),
        lambda: paper.fopid_controller(3),
        lambda: paper.fit_initial_errors("x"),
    ],
)
def test_unknown_variant_lists_valid_ones(call):
    with pytest.raises(ValueError, match=r"variant must be one of \['exact', 'simulink'"):
        call()


def test_bad_input_surfaces():
    with pytest.raises(ValueError, match="q0 must have 7 entries"):
        paper.run("simulink", q0=np.zeros(6), t_final=0.1)
    with pytest.raises(ValueError, match="q0 or initial_error"):
        paper.run("simulink", q0=np.zeros(7), initial_error=[0, 0, 0])
    with pytest.raises(ValueError, match="initial_error must be three"):
        paper.run("simulink", initial_error=[0.0, 0.0])
    with pytest.raises(ValueError, match="gains keys"):
        paper.pid_controller("exact", gains={"kq": 1.0})
    with pytest.raises(ValueError, match="kp"):
        paper.pid_controller("exact", gains={"kp": [1.0, 2.0]})
    with pytest.raises(ValueError, match="mu"):
        paper.fopid_controller("exact", gains={"mu": 1.5})
    with pytest.raises(ValueError, match="step_times"):
        paper.trajectory(step_times=(40.0, 20.0))
    with pytest.raises(TypeError, match="step_times must be two real numbers"):
        paper.trajectory(step_times="ab")
    with pytest.raises(TypeError, match="amplitude must be a real number"):
        paper.trajectory(amplitude=[1, 2, 3])
    with pytest.raises(TypeError, match="amplitude must be a real number"):
        paper.trajectory(amplitude="2")
    with pytest.raises(ValueError, match="amplitude must be finite"):
        paper.trajectory(amplitude=np.nan)
    with pytest.raises(ValueError, match="q0 or initial_error"):
        paper.fit_initial_errors("simulink", q0=np.zeros(7))


# ----------------------------------------------------------- report section
def test_report_section_builds(full_report, simulink):
    from tests.analysis.report_run import section as report_section

    res = full_report  # the report of the whole suite (tests/conftest.py)
    section = report_section(res, "Reproducing the paper's Table 1")
    assert [p.name for p in section.figures] == ["fig6.png", "fig7.png", "fig8.png"]
    for p in section.figures:
        assert p.read_bytes()[:4] == b"\x89PNG" and f"]({p.name})" in section.markdown
    for name in paper.VARIANTS:
        assert f"Variant `{name}`" in section.markdown
    assert simulink.to_markdown() in section.markdown
    assert "nan" not in section.markdown.lower().replace("nanoseconds", "")
    assert "data:image/png;base64," in res.html.read_text()
