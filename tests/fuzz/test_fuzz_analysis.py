"""Fuzz suite of the analysis public API: a finite, validated result or a clean refusal.

As in ``test_fuzz_uam``: every call through :func:`tests.fuzz.harness.assert_clean`.
A margin frequency may be NaN exactly where python-control's convention puts it (the
margin is ``inf``: no crossing), which :func:`_clean_report` checks and then hides from
the harness's finiteness rule.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fotf
from analysis import (
    Loop,
    Section,
    loop_report,
    write_report,
)
from analysis.loop import fmt_angle, fmt_value, markdown_table, pseudo_polynomial
from analysis.paper_runs import paper_loop
from fotf.parse import FOTFParseError
from tests.fuzz.harness import assert_clean
from tests.fuzz.strategies import ANY_SCALAR


def _clean_report(L, name="L"):
    """loop_report, with the NaN-where-inf convention of the margins checked."""
    rep = loop_report(L, name)
    m = rep.margins
    for margin, freq in (("gm", "wpc"), ("pm", "wgc"), ("sm", "wms")):
        value, w = getattr(m, margin), getattr(m, freq)
        assert math.isnan(w) == math.isinf(value), f"{margin}={value} with {freq}={w}"
        assert not math.isnan(value), f"{margin} is NaN"
    finite = dataclasses.replace(
        m, **{f: 0.0 for f in ("wpc", "wgc", "wms") if math.isnan(getattr(m, f))}
    )
    return dataclasses.replace(rep, margins=finite)


def _report(out, builders, title="t"):
    return write_report(out, builders, title=title)


def _report_tmp(builders, title="t"):
    """write_report into a fresh folder, for the arguments other than outdir."""
    with tempfile.TemporaryDirectory() as folder:
        return write_report(Path(folder) / "out", builders, title=title)


# --- hand-picked ----------------------------------------------------------------------
CASES = [
    # found by this suite
    ("report-none", _clean_report, (None,), ("L",)),
    ("report-zero", _clean_report, (fotf.FOTF([], [], [1.0], [0.0]),), ("L",)),
    ("report-minus-one", _clean_report, (-1,), ("L",)),
    ("fmt-text", fmt_value, ("x",), ("x",)),
    ("angle-none", fmt_angle, (None,), ("x",)),
    ("builders-none", _report_tmp, (None,), ("builders",)),
    ("builders-text", _report_tmp, ("abc",), ("builders",)),
    ("builder-not-callable", _report_tmp, ([1],), ("builders[0]",)),
    ("builder-returns-int", _report_tmp, ([lambda out: 5],), ("builders[0]",)),
    ("outdir-empty", _report, ("", []), ("outdir",)),
    ("outdir-proc", _report, ("/proc/fopid-uam-x", []), ("outdir",)),
    ("outdir-none", _report, (None, []), ("outdir",)),
    ("title-int", _report_tmp, ([], 5), ("title",)),
    ("table-text", markdown_table, ("x",), ("reports",)),
    ("table-item-int", markdown_table, ([1],), ("reports[0]",)),
    ("poly-lengths", pseudo_polynomial, (np.ones(1), np.ones(2)), ("coef", "orders")),
    ("poly-text", pseudo_polynomial, ("x", "y"), ("coef", "orders")),
    # already clean
    ("report-delay", _clean_report, ("exp(-s)/s",), ("L",)),
    ("report-name-int", _clean_report, ("1/s", 5), ("name",)),
    ("loop-controller", Loop, ("1/s", "lqr"), ("controller",)),
    ("loop-controller-object", Loop, ("1/s", object()), ("controller",)),
    ("loop-plant", Loop, ("1/(s+", 1.0), ("plant",)),
    ("loop-kp-negative", lambda: paper_loop("pid").with_params(kp=-1.0), (), ("kp",)),
]


@pytest.mark.parametrize("call,args,names", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_hand_picked(call, args, names):
    out = assert_clean(call, *args, names=names, seconds=10)
    assert out.raised


def test_report_of_an_existing_file_is_refused_before_any_section(tmp_path):
    built = []
    blocker = tmp_path / "a_file"
    blocker.write_text("keep")
    out = assert_clean(_report, blocker, [lambda o: built.append(o) or Section("A", "b")],
                       names=("outdir",))
    assert out.raised and built == [] and blocker.read_text() == "keep"


def test_parse_errors_of_a_string_loop_keep_their_caret():
    out = assert_clean(_clean_report, "1/(s+", names=("position",))
    assert isinstance(out.error, FOTFParseError) and "^" in str(out.error)


# --- Hypothesis -----------------------------------------------------------------------
@settings(max_examples=60)
@given(st.sampled_from(["kp", "ki", "kd", "lam", "mu"]), ANY_SCALAR,
       st.sampled_from(["pid", "fopid"]))
def test_loop_with_params(name, value, controller):
    out = assert_clean(lambda **kw: paper_loop(controller).with_params(**kw).L, names=(name,),
                       **{name: value})
    if not out.raised:
        assert out.value(1j) == pytest.approx(complex(out.value(1j)))  # evaluates


#: small loops C(s)/s-like: a few terms with orders in [0, 2.5] and O(1..1e3) coefficients
_COEF = st.floats(-1e3, 1e3).filter(lambda c: abs(c) > 1e-3)
_ORDER = st.floats(0.0, 2.5).map(lambda a: round(a, 2))
_POLY = st.lists(st.tuples(_COEF, _ORDER), min_size=1, max_size=3,
                 unique_by=lambda t: t[1])


def _loop(num, den):
    num, den = sorted(num, key=lambda t: -t[1]), sorted(den, key=lambda t: -t[1])
    return fotf.FOTF([c for c, _ in num], [a for _, a in num],
                     [c for c, _ in den], [a for _, a in den])


@settings(max_examples=12)
@given(_POLY, _POLY)
def test_loop_report(num, den):
    L = _loop(num, den)
    out = assert_clean(_clean_report, L, names=("L",), seconds=20, allow_inf=True)
    if not out.raised:
        rep = out.value
        assert rep.ms >= 0 and rep.L is L
        # the sensitivity peak bounds |S| at a probe frequency from below
        w = 1.0
        S = 1.0 / (1.0 + complex(L(1j * w)))
        assert rep.ms >= abs(S) * (1 - 1e-6) or not np.isfinite(abs(S))


@settings(max_examples=40)
@given(ANY_SCALAR)
def test_formatting(x):
    for call in (fmt_value, fmt_angle):
        out = assert_clean(call, x, names=("x",))
        if not out.raised:
            assert isinstance(out.value, str) and out.value
