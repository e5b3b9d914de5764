"""analysis.lyapunov.paper_fopid_audit: the computed counterexamples, checked independently."""

import math
import re
from fractions import Fraction

import numpy as np
import pytest
import scipy.integrate
import scipy.special

from analysis.lyapunov import paper_fopid_audit
from uam.paper import GAINS


@pytest.fixture(scope="module")
def audit():
    return paper_fopid_audit()


def _step(audit, claim_start):
    return next(s for s in audit.steps if s.claim.startswith(claim_start))


def _rl_integral(f, lam, t):
    """D^-lam f at t by quadrature (independent of the power rule)."""
    val, _ = scipy.integrate.quad(f, 0, t, weight="alg", wvar=(0, lam - 1))
    return val / math.gamma(lam)


def test_dzi_dt_counterexample_against_quadrature(audit):
    step = _step(audit, "dz_i/dt = e")
    assert step.holds is False
    lam = GAINS["lam"]
    # d/dt D^-lam 1 at t = 1 by a central difference of the quadrature value
    h = 1e-4
    num = (_rl_integral(lambda s: 1.0, lam, 1 + h) - _rl_integral(lambda s: 1.0, lam, 1 - h))
    num /= 2 * h
    printed = float(re.search(r"= ([0-9.]+) at t = 1", step.counterexample).group(1))
    assert num == pytest.approx(1 / math.gamma(0.1), rel=1e-6)
    assert printed == pytest.approx(num, abs=5e-5) and abs(printed - 1) > 0.5


def test_dzd_dt_counterexample(audit):
    step = _step(audit, "dz_d/dt = de/dt")
    mu = GAINS["mu"]
    # z_d = D^mu t = t^(1-mu)/Gamma(2-mu); derivative at 1 = (1-mu)/Gamma(2-mu)
    ref = (1 - mu) / scipy.special.gamma(2 - mu)
    printed = float(re.search(r"= ([0-9.]+) at t = 1", step.counterexample).group(1))
    assert step.holds is False and printed == pytest.approx(ref, abs=5e-5)


def _forms(kp, ki, kd, e, zi, zd):
    eq23 = -kp * e**2 - kd**2 * zd**2 - kd * (1 + kp) * zd * e - ki * kd * zd * zi
    eq26 = (-kp * e**2 - kd**2 * zd**2 - kd / 2 * (1 + kp) * (zd**2 + e**2)
            - ki * kd / 2 * (zd**2 + zi**2))
    return eq23, eq26


def _point(text):
    vals = dict(re.findall(r"(e|z_i|z_d) = (-?[0-9/]+)", text))
    return [float(Fraction(vals[k])) for k in ("e", "z_i", "z_d")]


def test_young_step_counterexample_violates_26(audit):
    step = _step(audit, "(23) <= (26)")
    eq23, eq26 = _forms(GAINS["kp"], GAINS["ki"], GAINS["kd"], *_point(step.counterexample))
    assert step.holds is False and eq23 > eq26


def test_23_is_indefinite(audit):
    step = _step(audit, "dV_L/dt = (23) <= 0")
    kp, ki, kd = GAINS["kp"], GAINS["ki"], GAINS["kd"]
    eq23, _ = _forms(kp, ki, kd, *_point(step.counterexample))
    M = np.array([[-kp, 0, -kd * (1 + kp) / 2], [0, 0, -ki * kd / 2],
                  [-kd * (1 + kp) / 2, -ki * kd / 2, -kd**2]])
    w = np.linalg.eigvalsh(M)
    assert step.holds is False and eq23 > 0 and w.min() < 0 < w.max()


def test_expansion_step(audit):
    step = _step(audit, "expanding gives")
    assert step.holds is False and "difference 0" in step.reason


def test_valid_steps_hold(audit):
    for claim in ("e = D^lambda z_i", "D^(1-mu) z_d = de/dt", "dV_L/dt = e e'",
                  "|a^T b|", "collecting terms"):
        assert _step(audit, claim).holds is True, claim


def test_conclusion_fails_but_the_loop_is_stable(audit):
    step = audit.steps[-1]
    assert step.step == "conclusion" and step.holds is False
    lead = float(re.search(r"-> gamma\(1/10\)\^\(-2\) = ([0-9.]+)", step.counterexample).group(1))
    assert lead == pytest.approx(1 / math.gamma(0.1) ** 2, abs=5e-5)
    assert audit.stability.stable is True and audit.obstruction.obstructed


def test_markdown_table_has_one_row_per_step(audit):
    md = audit.to_markdown().splitlines()
    assert len(md) == 2 + len(audit.steps)


def test_markdown_table_text_is_left_aligned_in_the_report(audit):
    # the report's CSS right-aligns cells; the audit's columns are all text
    import markdown

    html = markdown.markdown(audit.to_markdown(), extensions=["tables"])
    cells = html.count("<td")
    assert cells == 5 * len(audit.steps)
    assert html.count('<td style="text-align: left;">') == cells


def test_bad_gains():
    with pytest.raises(ValueError, match="lam must be in"):
        paper_fopid_audit({"lam": 1.5})
    with pytest.raises(ValueError, match="gains keys"):
        paper_fopid_audit({"kq": 1.0})


# --- issue 21: the K's and (23) judged at the given gains, reasons that match the verdict ---


@pytest.mark.parametrize("zero", ["kd", "ki"])
def test_zero_gain_makes_a_K_vanish(zero):
    res = paper_fopid_audit({zero: 0})
    step = next(s for s in res.steps if s.step == "(26)->(27)")
    # K_zd = kd^2 + kd (1 + kp)/2 + ki kd/2 and K_zi = ki kd/2, computed here
    g = {**GAINS, zero: 0}
    k_zd = g["kd"] ** 2 + g["kd"] * (1 + g["kp"]) / 2 + g["ki"] * g["kd"] / 2
    k_zi = g["ki"] * g["kd"] / 2
    assert min(k_zd, k_zi) == 0
    assert step.holds is False and "K_zi = 0" in step.reason


def test_kd_zero_step_23_reason_matches_verdict():
    res = paper_fopid_audit({"kd": 0})
    step = next(s for s in res.steps if s.step == "(23)")
    # with kd = 0, (23) is -kp e^2 <= 0: negative semidefinite, not indefinite
    assert step.holds is True and "indefinite" not in step.reason
    concl = res.steps[-1]
    assert "(23) is indefinite" not in concl.reason


def test_large_kp_finishes(monkeypatch):
    import time

    import fotf.config

    # the LMI of a loop with kp = 1e6 is so ill-conditioned that SCS runs to its time
    # limit (10 s by default; test_lyapunov_certify checks that limit): 1 s here, the
    # audit's verdicts below do not depend on the SDP
    monkeypatch.setitem(fotf.config.defaults, "lyapunov.sdp_time_limit", 1.0)
    t0 = time.monotonic()
    res = paper_fopid_audit({"kp": 1e6})
    assert time.monotonic() - t0 < 60
    assert res.stability.stable is not None
