"""The controller protocol (fotf.Controller) and its families against closed forms.

The references are the controllers' formulas evaluated in this file with numpy's
principal-branch powers, never the classes' own evaluation.
"""

from __future__ import annotations

import inspect
import math

import control
import numpy as np
import pytest

import fotf
from fotf import FOPID, PID, TID, Controller, FOLeadLag, ParametricFOTF

S = 1j * np.geomspace(1e-2, 1e2, 9)

#: each family: an instance and its transfer function written out here
CASES = {
    "pid": (PID(2.0, 0.5, 0.3), lambda s: 2.0 + 0.5 / s + 0.3 * s),
    "pid-filtered": (PID(2.0, 0.5, 0.3, N=20.0), lambda s: 2 + 0.5 / s + 0.3 * s * 20 / (s + 20)),
    "fopid": (FOPID(3.0, 0.1, 1.0, 0.1, 0.8), lambda s: 3 + 0.1 * s**-0.1 + s**0.8),
    "tid": (TID(2.0, 0.5, 0.1, 3.0), lambda s: 2 * s ** (-1 / 3) + 0.5 / s + 0.1 * s),
    "fo-lead-lag": (
        FOLeadLag(2.0, 0.6, 1.0, 10.0),
        lambda s: 2 * ((s / 1.0) ** 0.6 + 1) / ((s / 10.0) ** 0.6 + 1),
    ),
    "parametric": (
        ParametricFOTF("K*s^a/(s^a + p)", {"K": 1.5, "a": 0.5, "p": 2.0}),
        lambda s: 1.5 * s**0.5 / (s**0.5 + 2.0),
    ),
    "parametric-delay": (
        ParametricFOTF("k*exp(-T*s)/(s^q + 1)", {"k": 2.0, "T": 0.25, "q": 1.3}),
        lambda s: 2.0 * np.exp(-0.25 * s) / (s**1.3 + 1),
    ),
}
FAMILY = {
    "pid": "pid",
    "pid-filtered": "pid",
    "fopid": "fopid",
    "tid": "tid",
    "fo-lead-lag": "fo-lead-lag",
    "parametric": "parametric",
    "parametric-delay": "parametric",
}
#: 1/(s^1.5 + 0.5 s^0.5 + 1), a plant from outside the paper
PLANT = "1/(s^1.5 + 0.5*s^0.5 + 1)"


def plant(s):
    return 1 / (s**1.5 + 0.5 * s**0.5 + 1)


@pytest.fixture(params=list(CASES))
def case(request):
    return CASES[request.param] + (request.param,)


def test_value_and_fotf_match_the_closed_form(case):
    C, ref, _ = case
    np.testing.assert_allclose(C(S), ref(S), rtol=1e-12)
    np.testing.assert_allclose(C.to_fotf()(S), ref(S), rtol=1e-11)
    fr = C.frequency_response(S.imag)
    np.testing.assert_allclose(fr.complex.ravel(), ref(S), rtol=1e-12)
    assert isinstance(C(2j), complex)


def test_protocol(case):
    C, _, label = case
    assert isinstance(C, Controller)
    assert C.family == FAMILY[label]
    assert list(C.bounds) == list(C.params)
    for name, value in C.params.items():
        lo, hi = C.bounds[name]
        assert lo <= value <= hi
        assert isinstance(value, float)
    if not isinstance(C, ParametricFOTF):  # params are the constructor's arguments, in order
        sig = [p for p in inspect.signature(type(C)).parameters if p != "N"]
        assert list(C.params) == sig
    # repr is eval-able and gives an equal controller; name is readable
    namespace = {k: getattr(fotf, k) for k in ("PID", "FOPID", "TID", "FOLeadLag")}
    namespace["ParametricFOTF"] = ParametricFOTF
    again = eval(repr(C), namespace)
    assert again == C and hash(again) == hash(C) and type(again) is type(C)
    assert C.name.startswith(type(C).__name__ + "(")
    assert str(C) == C.name


def test_with_params_changes_one_and_validates(case):
    C, _, _ = case
    first = next(iter(C.params))
    D = C.with_params(**{first: C.params[first] + 0.25})
    assert type(D) is type(C)
    assert D.params == {**C.params, first: C.params[first] + 0.25}
    assert C.params[first] != D.params[first]  # the original is unchanged
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) bogus.*" + ", ".join(C.params)):
        C.with_params(bogus=1.0)


def test_bounds_are_what_the_class_accepts(case):
    C, _, _ = case
    for name, (lo, hi) in C.bounds.items():
        for edge, step in ((lo, -1.0), (hi, 1.0)):
            if not math.isfinite(edge):
                continue
            outside = edge + step * max(1e-9, 1e-9 * abs(edge))
            with pytest.raises(ValueError, match=name):
                C.with_params(**{name: outside})
            if edge != 0.0 or name not in ("wb", "wh"):  # corners must be > 0
                assert C.with_params(**{name: edge}).params[name] == edge


def test_the_bound_of_a_corner_frequency_excludes_zero():
    C = FOLeadLag(1.0, 0.5, 1.0, 10.0)
    assert C.bounds["wb"] == (0.0, math.inf)
    with pytest.raises(ValueError, match=r"wb must be a finite number > 0, got 0.0"):
        C.with_params(wb=0.0)


@pytest.mark.parametrize(
    "G",
    [PLANT, 2.0, fotf.fotf(PLANT), control.tf([1.0], [1.0, 1.0]), control.ss(-1, 1, 1, 0)],
    ids=["string", "number", "FOTF", "tf", "ss"],
)
def test_arithmetic_returns_fotf_with_the_closed_form(case, G):
    C, ref, _ = case
    c, g = ref(S), fotf.as_fotf(G)(S)  # the plant's own value (as_fotf: test_convert)
    ops = {
        "C*G": (lambda: C * G, c * g),
        "G*C": (lambda: G * C, g * c),
        "C+G": (lambda: C + G, c + g),
        "G+C": (lambda: G + C, g + c),
        "C-G": (lambda: C - G, c - g),
        "G-C": (lambda: G - C, g - c),
        "C/G": (lambda: C / G, c / g),
        "G/C": (lambda: G / C, g / c),
        "-C": (lambda: -C, -c),
    }
    if isinstance(G, control.TransferFunction):
        # python-control's TransferFunction.__truediv__ raises instead of deferring
        with pytest.raises(TypeError):
            ops.pop("G/C")[0]()
    if C.to_fotf().delay:  # a sum with a second delay is not one FOTF; 1/exp(-Ts) not causal
        for what in ("C+G", "G+C", "C-G", "G-C", "G/C"):
            if what in ops:
                with pytest.raises(ValueError, match="delay"):
                    ops.pop(what)[0]()
    for what, (op, expected) in ops.items():
        got = op()
        assert isinstance(got, fotf.FOTF), what
        np.testing.assert_allclose(got(S), expected, rtol=1e-10, err_msg=what)


def test_a_controller_times_a_controller():
    C1, r1 = CASES["tid"]
    C2, r2 = CASES["fo-lead-lag"]
    np.testing.assert_allclose((C1 * C2)(S), r1(S) * r2(S), rtol=1e-10)


def test_arithmetic_with_an_unknown_type_is_a_typeerror(case):
    C, _, _ = case
    for other in ([1.0], None, 1j):
        with pytest.raises(TypeError):
            C * other
        with pytest.raises(TypeError):
            other + C


@pytest.mark.parametrize("label", [k for k in CASES if k != "parametric-delay"])
def test_loops_with_every_controller(label):
    C, ref = CASES[label]
    L = ref(S) * plant(S)
    closed = L / (1 + L)
    np.testing.assert_allclose(fotf.feedback(C * PLANT)(S), closed, rtol=1e-9)
    np.testing.assert_allclose(fotf.feedback(C, PLANT)(S), ref(S) / (1 + L), rtol=1e-9)
    np.testing.assert_allclose(fotf.fotf(C)(S), ref(S), rtol=1e-11)
    gm, pm, sm, wpc, wgc, wms = fotf.stability_margins(C * PLANT)

    def loop(w):
        return ref(1j * w) * plant(1j * w)

    if math.isnan(wgc):  # no gain crossover: |L| < 1 everywhere
        assert pm == math.inf
        assert np.max(np.abs(loop(np.geomspace(1e-4, 1e4, 4001)))) < 1
    else:  # the phase margin against the closed form at the reported crossover
        assert abs(loop(wgc)) == pytest.approx(1.0, rel=1e-8)
        assert pm == pytest.approx(180.0 + math.degrees(np.angle(loop(wgc))), abs=1e-6)
    # sm is |1 + L| at a local minimum (python-control's stationary-point convention)
    assert sm == pytest.approx(abs(1 + loop(wms)), rel=1e-12)
    assert abs(1 + loop(wms * 1.01)) > sm and abs(1 + loop(wms / 1.01)) > sm


def test_stability_margins_take_the_controller_itself():
    C, ref = CASES["fo-lead-lag"]
    assert fotf.stability_margins(C) == fotf.stability_margins(fotf.fotf(C))


def test_fopid_pid_is_a_pid():
    C = FOPID.pid(2.0, 0.5, 0.3, N=20.0)
    assert type(C) is PID and isinstance(C, FOPID)
    assert (C.lam, C.mu, C.N) == (1.0, 1.0, 20.0)
    assert C.params == {"kp": 2.0, "ki": 0.5, "kd": 0.3}
    assert C.with_params(kd=0.4).N == 20.0  # the filter is a setting, kept
    assert repr(C) == "PID(kp=2.0, ki=0.5, kd=0.3, N=20.0)"
    with pytest.raises(TypeError):
        PID(2.0, 0.5, 0.3, 1.0, 1.0)  # no orders: they are fixed


def test_names():
    assert FOPID(3, 0.1, 1, 0.1, 0.8).name == "FOPID(kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8)"
    assert FOPID(3, 0.1, 1, 0.1, 0.8, N=100).name == (
        "FOPID(kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8, N=100)"
    )
    assert TID(1, 2, 3, 2.5).name == "TID(kt=1, ki=2, kd=3, n=2.5)"
    assert FOLeadLag(1, 0.5, 2, 20).name == "FOLeadLag(K=1, α=0.5, ωb=2, ωh=20)"
    assert ParametricFOTF("K/(s+p)", {"K": 1, "p": 2}).name == (
        "ParametricFOTF('K/(s+p)', K=1, p=2)"
    )


def test_the_paper_fopid_is_unchanged():
    C = FOPID(3.0, 0.1, 1.0, 0.1, 0.8)
    assert repr(C) == "FOPID(kp=3.0, ki=0.1, kd=1.0, lam=0.1, mu=0.8, N=None)"
    assert C.params == {"kp": 3.0, "ki": 0.1, "kd": 1.0, "lam": 0.1, "mu": 0.8}
    assert C.bounds["lam"] == C.bounds["mu"] == (0.0, 2.0)


def test_lead_and_lag_phase():
    # a lead (wb < wh) adds phase at every frequency, a lag (wb > wh) removes it;
    # the phase of ((jw/wb)^a + 1)/((jw/wh)^a + 1) written with atan2 in polar form
    a, w = 0.7, np.geomspace(1e-2, 1e3, 15)

    def phase(wb, wh):
        def arg(x):
            return np.arctan2(x * math.sin(a * math.pi / 2), x * math.cos(a * math.pi / 2) + 1)

        return arg((w / wb) ** a) - arg((w / wh) ** a)

    lead, lag = FOLeadLag(1.0, a, 1.0, 50.0), FOLeadLag(1.0, a, 50.0, 1.0)
    np.testing.assert_allclose(np.angle(lead(1j * w)), phase(1.0, 50.0), atol=1e-13)
    np.testing.assert_allclose(np.angle(lag(1j * w)), phase(50.0, 1.0), atol=1e-13)
    assert np.all(np.angle(lead(1j * w)) > 0) and np.all(np.angle(lag(1j * w)) < 0)


@pytest.mark.parametrize(
    ("make", "exc", "words"),
    [
        (lambda: TID(1, 1, 1, 0), ValueError, r"n must be a finite number >= 1, got 0.0"),
        (lambda: TID(1, 1, 1, -2), ValueError, r"n must be .*>= 1"),
        (lambda: TID(1, 1, 1, 0.5), ValueError, r"n must be .*>= 1, got 0.5"),
        (lambda: TID(-1, 1, 1, 2), ValueError, r"kt must be a finite number >= 0"),
        (lambda: TID("1", 1, 1, 2), TypeError, r"kt must be a real number"),
        (lambda: FOLeadLag(1, 2.5, 1, 10), ValueError, r"a must be in \[0, 2\], got 2.5"),
        (lambda: FOLeadLag(1, 0.5, -1, 10), ValueError, r"wb must be a finite number > 0"),
        (lambda: FOLeadLag(1, 0.5, 1, math.inf), ValueError, r"wh must be a finite number"),
        (lambda: FOLeadLag(True, 0.5, 1, 10), TypeError, r"K must be a real number"),
        (lambda: FOPID(1, 1, 1, 2.5, 1), ValueError, r"lam must be in \[0, 2\]"),
    ],
)
def test_validation(make, exc, words):
    with pytest.raises(exc, match=words):
        make()


@pytest.mark.parametrize(
    ("expr", "params", "bounds", "exc", "words"),
    [
        ("K*s^a/(s^a+p)", {"K": 1, "a": 0.5}, None, ValueError, r"name\(s\) p without a value"),
        ("K/(s+x+y)", {"K": 1}, None, ValueError, r"name\(s\) x, y without"),
        ("K/(s+1)", {"K": 1, "z": 2}, None, ValueError, r"params z do not appear"),
        ("K/(s+1)", {"K": 1}, {"q": (0, 1)}, ValueError, r"bounds name 'q' is not a parameter"),
        ("K/(s+1)", {"K": 5}, {"K": (0, 1)}, ValueError, r"K must be in \[0, 1\].*got 5"),
        ("K/(s+1)", {"K": 1}, {"K": (2, 1)}, ValueError, r"lo <= hi"),
        ("K/(s+1)", {"K": 1}, {"K": 3}, TypeError, r"bounds\['K'\] must be a pair"),
        ("exp(-T*s)/(s+1)", {"T": -1}, None, fotf.FOTFParseError, r"tau >= 0 \(at T=-1\)"),
        ("1/(s^a - 1)*0", {"a": 1}, None, None, None),  # the zero system is a system
        ("K/(s+1)", {"K": math.nan}, None, ValueError, r"params\['K'\] must be finite"),
        ("K/(s+1)", {"K": "1"}, None, TypeError, r"params\['K'\] must be a real number"),
        ("s/(s+1)", {"s": 1}, None, ValueError, r"'s' is not a parameter name"),
        ("K/(s+1)", [("K", 1)], None, TypeError, r"params must be a mapping"),
        (3, {"K": 1}, None, TypeError, r"expr must be a string"),
        ("K/(s+", {"K": 1}, None, fotf.FOTFParseError, r"expected"),
    ],
)
def test_parametric_validation(expr, params, bounds, exc, words):
    if exc is None:
        assert ParametricFOTF(expr, params, bounds).to_fotf().is_zero()
        return
    with pytest.raises(exc, match=words):
        ParametricFOTF(expr, params, bounds)


def test_parametric_bounds_and_with_params():
    C = ParametricFOTF("K*s^a/(s^a+p)", {"K": 1, "a": 0.5, "p": 1}, bounds={"a": (0, 2)})
    assert C.bounds == {"K": (-math.inf, math.inf), "a": (0.0, 2.0), "p": (-math.inf, math.inf)}
    with pytest.raises(ValueError, match=r"a must be in \[0, 2\]"):
        C.with_params(a=2.5)
    D = C.with_params(a=1.0, p=4.0)
    assert D.bounds == C.bounds and D.expr == C.expr
    np.testing.assert_allclose(D(S), S / (S + 4), rtol=1e-13)
    assert eval(repr(C), {"ParametricFOTF": ParametricFOTF}) == C


def test_parse_with_params_substitutes_anywhere():
    G = fotf.parse("K*exp(-T*s)*s^-a/(b*s^(2*a) + 1)", params={"K": 3, "T": 0.5, "a": 0.4, "b": 2})
    np.testing.assert_allclose(
        G(S), 3 * np.exp(-0.5 * S) * S**-0.4 / (2 * S**0.8 + 1), rtol=1e-12
    )
    with pytest.raises(fotf.FOTFParseError, match=r"unknown name 'c'.*parameters K"):
        fotf.parse("K/(s+c)", params={"K": 1})
