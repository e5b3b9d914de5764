"""FOTF as a control.LTI: the python-control calls a user types first.

Each call either works, with the exact response compared to ``G(1j*omega)`` and to a
closed form written here with numpy's principal-branch powers, or fails with a message
(possibly in the chained exception) that names the working call.
"""

import copy
import pickle
import re

import control
import numpy as np
import pytest

import fotf
from fotf.lti import PLOTS_NEED_RESPONSES, RATIONAL_ONLY

OMEGA = np.logspace(-3, 3, 61)


def _g(s):
    """1/(s^0.5 + 1) with numpy's principal branch."""
    return 1 / (np.asarray(s, dtype=complex) ** 0.5 + 1)


def _l(s):
    """2/(s^0.5 (s + 1))."""
    s = np.asarray(s, dtype=complex)
    return 2 / (s**0.5 * (s + 1))


@pytest.fixture
def G():
    return fotf.fotf("1/(s^0.5 + 1)", name="G")


@pytest.fixture
def L():
    return fotf.fotf("2/(s^0.5*(s + 1))", name="L")


@pytest.fixture
def H():
    return control.tf([1.0], [1.0, 2.0], name="H")


def _messages(exc: BaseException) -> str:
    """The messages of an exception and of every exception it was raised from."""
    out = []
    seen = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        out.append(str(exc))
        exc = exc.__cause__ or exc.__context__
    return "\n".join(out)


# ------------------------------------------------------------------ LTI basics
def test_fotf_is_a_siso_continuous_time_lti(G):
    assert isinstance(G, control.LTI)
    assert (G.ninputs, G.noutputs, G.dt) == (1, 1, 0)
    assert G.issiso() and G.isctime() and G.isctime(strict=True)
    assert not G.isdtime() and not control.isdtime(G, strict=True)
    assert G.input_labels == ["u[0]"] and G.output_labels == ["y[0]"]
    assert G.name == "G"
    assert G.nstates is None  # no state vector: python-control converts, and refuses


def test_names_default_and_given():
    unnamed = fotf.fotf("1/s")
    assert re.fullmatch(r"sys\[\d+\]", unnamed.name)
    named = fotf.FOTF([1.0], [0.0], [1.0], [1.0], name="P", inputs="e", outputs=["v"])
    assert (named.name, named.input_labels, named.output_labels) == ("P", ["e"], ["v"])
    # fotf.fotf(G, name=...) names a copy, the original keeps its name
    renamed = fotf.fotf(named, name="Q")
    assert renamed.name == "Q" and named.name == "P" and renamed == named


@pytest.mark.parametrize(
    ("kwargs", "exc", "words"),
    [
        ({"name": 3}, TypeError, "name"),
        ({"name": "a.b"}, ValueError, "'.' not allowed"),
        ({"inputs": ["a", "b"]}, TypeError, "inputs must be one signal name"),
        ({"outputs": 2}, TypeError, "outputs must be one signal name"),
    ],
)
def test_bad_names_rejected(kwargs, exc, words):
    with pytest.raises(exc, match=re.escape(words)):
        fotf.FOTF([1.0], [0.0], [1.0], [1.0], **kwargs)


def test_call_squeeze_convention(G):
    s = 1j * OMEGA
    assert G(1j) == pytest.approx(complex(_g(1j)), rel=1e-15)
    assert G(s).shape == s.shape
    full = G(s, squeeze=False)
    assert full.shape == (1, 1, s.size)
    assert np.array_equal(full[0, 0], G(s))
    assert np.array_equal(G(s, squeeze=True), G(s))
    assert G(1j, squeeze=False).shape == (1, 1)
    with pytest.raises(ValueError, match="squeeze must be None, True or False, got 'x'"):
        G(s, squeeze="x")
    # python-control's warn_infinite keyword is accepted; a pole at 0 is inf
    assert fotf.fotf("1/s^0.5")(0, warn_infinite=False) == complex(np.inf)


# ---------------------------------------------------- python-control's calls
def test_control_frequency_response_with_omega_is_exact(G):
    resp = control.frequency_response(G, OMEGA)
    assert isinstance(resp, control.FrequencyResponseData)
    assert np.array_equal(resp.omega, OMEGA)
    assert np.array_equal(resp.frdata[0, 0], G(1j * OMEGA))
    assert np.allclose(resp.frdata[0, 0], _g(1j * OMEGA), rtol=1e-15, atol=0)
    mag, phase, omega = resp  # python-control's unpacking
    assert np.allclose(mag * np.exp(1j * phase), _g(1j * OMEGA), rtol=1e-14, atol=0)
    assert resp.sysname == "G"
    # the method keeps the order given (as before); fotf.frequency_response sorts
    back = control.frequency_response(G, OMEGA[::-1])
    assert np.array_equal(back.omega, OMEGA[::-1])
    assert np.array_equal(back.frdata[0, 0], G(1j * OMEGA[::-1]))
    assert np.array_equal(fotf.frequency_response(G, OMEGA[::-1]).omega, OMEGA)


def test_control_frequency_response_without_omega(G):
    # python-control's rule: one decade beyond the poles and zeros (G.poles(), G.zeros());
    # 1/(s^0.5 + 1) has none on the principal sheet -> python-control's [0.1, 10]
    resp = control.frequency_response(G)
    n = control.config.defaults["freqplot.number_of_samples"]
    assert resp.omega.size == n
    assert (resp.omega[0], resp.omega[-1]) == pytest.approx((0.1, 10.0), rel=1e-12)
    assert np.allclose(resp.frdata[0, 0], _g(1j * resp.omega), rtol=1e-15, atol=0)
    # 1/(s^1.5 + 1) has the poles exp(+-j pi/3): |p| = 1
    P = fotf.fotf("1/(s^1.5 + 1)")
    assert np.allclose(np.abs(P.poles()), 1.0, rtol=1e-12)
    resp = control.frequency_response(P)
    assert (resp.omega[0], resp.omega[-1]) == pytest.approx((0.1, 10.0), rel=1e-12)
    ref = 1 / ((1j * resp.omega) ** 1.5 + 1)
    assert np.allclose(resp.frdata[0, 0], ref, rtol=1e-14, atol=0)


def test_control_frequency_response_of_a_mixed_list(G, H):
    resp = control.frequency_response([G, H], OMEGA)
    assert [r.sysname for r in resp] == ["G", "H"]
    assert np.array_equal(resp[0].frdata[0, 0], G(1j * OMEGA))
    assert np.allclose(resp[1].frdata[0, 0], 1 / (1j * OMEGA + 2), rtol=1e-14, atol=0)


def test_frequency_response_method_keeps_its_frd(G):
    unnamed = fotf.fotf("1/(s^0.5 + 1)")
    frd = unnamed.frequency_response(OMEGA)
    assert frd.name == "G"  # the default name of an unnamed system, as before
    assert G.frequency_response(OMEGA).name == "G"
    assert fotf.fotf("1/s", name="I").frequency_response(OMEGA).name == "I"
    assert unnamed.frequency_response(OMEGA, name="plant").name == "plant"
    assert unnamed.frequency_response(OMEGA, squeeze=False).magnitude.shape == (1, 1, 61)


def test_evalfr_dcgain_poles_zeros(G):
    assert control.evalfr(G, 2j) == G(2j)
    assert control.dcgain(G) == 1.0
    Z = fotf.fotf("(s + 3)/(s^2 + 3*s + 2)")
    assert np.allclose(np.sort(control.poles(Z).real), [-2.0, -1.0], atol=1e-12)
    assert np.allclose(control.zeros(Z).real, [-3.0], atol=1e-12)
    wn, zeta, _ = control.damp(Z, doprint=False)
    assert np.allclose(np.sort(wn), [1.0, 2.0], atol=1e-12)


def test_control_bandwidth_is_exact():
    # |1/(j w + 1)| = 10^(-3/20)  <=>  w = sqrt(10^(3/10) - 1)
    bw = control.bandwidth(fotf.fotf("1/(s + 1)"))
    assert bw == pytest.approx(np.sqrt(10 ** (3 / 10) - 1), rel=1e-9)
    G = fotf.fotf("1/(s^0.5 + 1)")
    assert control.bandwidth(G) == fotf.bandwidth(G)


def test_block_diagram_functions_return_exact_fotfs(G, H):
    s = 1j * OMEGA
    h = 1 / (s + 2)
    series = control.series(G, H)
    assert isinstance(series, fotf.FOTF)
    assert np.allclose(series(s), _g(s) * h, rtol=1e-13)
    assert np.allclose(control.series(H, G)(s), _g(s) * h, rtol=1e-13)
    assert np.allclose(control.parallel(G, H)(s), _g(s) + h, rtol=1e-13)
    assert np.allclose(control.parallel(H, G)(s), _g(s) + h, rtol=1e-13)
    closed = control.feedback(G, H)
    assert isinstance(closed, fotf.FOTF)
    assert np.allclose(closed(s), _g(s) / (1 + _g(s) * h), rtol=1e-13)
    assert np.allclose(control.feedback(G, H, sign=1)(s), _g(s) / (1 - _g(s) * h), rtol=1e-13)
    assert np.allclose(control.negate(G)(s), -_g(s), rtol=1e-15)


def test_arithmetic_with_transfer_functions_in_both_orders(G, H):
    s = 1j * OMEGA
    g, h = _g(s), 1 / (s + 2)
    cases = {
        "G+H": (G + H, g + h),
        "H+G": (H + G, h + g),
        "G-H": (G - H, g - h),
        "H-G": (H - G, h - g),
        "G*H": (G * H, g * h),
        "H*G": (H * G, h * g),
        "G/H": (G / H, g / h),
        "2*G": (np.float64(2.0) * G, 2 * g),
    }
    for key, (sys, ref) in cases.items():
        assert isinstance(sys, fotf.FOTF), key
        assert np.allclose(sys(s), ref, rtol=1e-13), key
    with pytest.raises(TypeError) as info:
        H / G  # python-control's __truediv__ raises instead of returning NotImplemented
    assert "fotf.fotf(H)" in _messages(info.value)
    assert np.allclose((fotf.fotf(H) / G)(s), h / g, rtol=1e-13)


# ------------------------------------------------------- refusals name the call
@pytest.mark.parametrize(
    ("call", "names"),
    [
        (lambda G, L, H: control.step_response(G), "fotf.step_response"),
        (lambda G, L, H: control.step_response(G, [0.0, 1.0, 2.0]), "fotf.step_response"),
        (lambda G, L, H: control.impulse_response(G), "fotf.impulse_response"),
        (lambda G, L, H: control.initial_response(G), "G.to_ss(...)"),
        (lambda G, L, H: control.step_info(G), "fotf.step_response"),
        (lambda G, L, H: control.stability_margins(L), "fotf.stability_margins(L)"),
        (lambda G, L, H: control.margin(L), "fotf.margin(L)"),
        (lambda G, L, H: control.feedback(H, G), "fotf.feedback"),
        (lambda G, L, H: control.ss(G), "G.to_ss(...)"),
        (lambda G, L, H: G.to_tf(), "G.approx(...)"),
        (lambda G, L, H: G.initial_response(), "fotf.solve_fde"),
        (lambda G, L, H: np.asarray(G), "G.approx(...)"),
        (lambda G, L, H: float(G), "G.approx(...)"),
    ],
)
def test_rational_only_calls_name_the_exact_alternative(call, names, G, L, H, capsys):
    with pytest.raises((TypeError, ValueError)) as info:
        call(G, L, H)
    assert names in _messages(info.value)


@pytest.mark.parametrize(
    ("plot", "attribute"),
    [
        (control.bode_plot, "plot_phase"),
        (control.nyquist_plot, "response"),
        (control.nichols_plot, "magnitude"),
    ],
)
def test_control_plots_name_the_fotf_plots(plot, attribute, G):
    with pytest.raises(AttributeError, match=f"no attribute '{attribute}'") as info:
        plot(G)
    assert PLOTS_NEED_RESPONSES in str(info.value)
    assert "fotf.bode_plot(G)" in str(info.value)
    assert not hasattr(G, attribute)  # hasattr still answers False


def test_forced_response_has_no_hook_and_the_method_is_exact():
    # control.forced_response checks the class before converting: no message of ours
    # can appear (documented in the getting-started table); the LTI methods route
    G = fotf.fotf("1/(s + 1)")
    t = np.linspace(0, 2, 201)
    with pytest.raises(TypeError, match="must be a `StateSpace` or"):
        control.forced_response(G, t, np.ones_like(t))
    forced = G.forced_response(t, np.ones_like(t))
    assert np.allclose(np.ravel(forced.outputs), 1 - np.exp(-t), atol=1e-6)
    step = G.step_response(t)
    assert np.allclose(np.ravel(step.outputs), 1 - np.exp(-t), atol=1e-6)
    impulse = G.impulse_response(t[1:])
    assert np.allclose(np.ravel(impulse.outputs), np.exp(-t[1:]), atol=1e-6)


def test_rational_only_message_lists_every_alternative():
    for name in (
        "fotf.step_response",
        "fotf.impulse_response",
        "fotf.forced_response",
        "fotf.stability_margins",
        "fotf.feedback",
        "G.approx(...)",
        "G.to_ss(...)",
    ):
        assert name in RATIONAL_ONLY


# ------------------------------------------------------ behaviour kept as it was
def test_pickle_copy_and_python_control_copy(G):
    back = pickle.loads(pickle.dumps(G))
    assert back == G and back.name == "G" and back.delay == G.delay
    assert np.array_equal(back(1j * OMEGA), G(1j * OMEGA))
    assert copy.deepcopy(G) == G and copy.copy(G) == G
    dup = G.copy()
    assert isinstance(dup, fotf.FOTF) and dup == G and dup.name == "G$copy"


def test_repr_str_hash_and_equality(G):
    unnamed = fotf.fotf("1/(s^0.5 + 1)")
    assert repr(unnamed) == "FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=0.0)"
    assert repr(G) == "FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=0.0, name='G')"
    again = eval(repr(G), {"FOTF": fotf.FOTF})
    assert again == G and again.name == "G"
    assert str(G) == str(unnamed) == "    1\n---------\ns^0.5 + 1"
    assert G == unnamed  # names do not take part in ==
    with pytest.raises(TypeError, match="unhashable"):
        hash(G)


def test_sympy_round_trip_of_a_named_system(G):
    import sympy

    back = fotf.from_sympy(G.to_sympy(), sympy.Symbol("s"))
    assert back == G


def test_default_grid_without_poles_for_incommensurate_orders():
    # no commensurate order within max_degree: G.poles() locates the roots on the
    # principal sheet instead, so python-control's default grid works too
    G = fotf.fotf("1/(s^1.41421356 + s^0.3 + 1)")
    pc = control.frequency_response(G)
    assert np.allclose(pc.frdata[0, 0], G(1j * pc.omega), rtol=1e-13, atol=0)
    resp = fotf.frequency_response(G)
    w = resp.omega
    ref = 1 / ((1j * w) ** 1.41421356 + (1j * w) ** 0.3 + 1)
    assert np.allclose(resp.frdata[0, 0], ref, rtol=1e-13, atol=0)
    assert np.allclose(control.frequency_response(G, OMEGA).frdata[0, 0], G(1j * OMEGA))
