"""Tests of analysis.loopspec: controller specs and plants of the report."""

import numpy as np
import pytest

import fotf
from analysis.loopspec import make_loops, one_line, paper_loops, parse_controller, parse_plant


@pytest.mark.parametrize("s", [0.3j, 2j, 40j, 1 + 1j])
def test_fopid_spec_is_the_closed_form(s):
    loop = parse_controller("fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8")
    want = (3 + 0.1 * s**-0.1 + s**0.8) / s
    assert abs(complex(loop.L(s)) - want) <= 1e-13 * abs(want)


def test_pid_spec_with_filter_and_plant():
    loop = parse_controller("pid:kp=2,kd=0.5,N=20", plant="1/(s^1.5 + 1)")
    s = 3j
    want = (2 + 0.5 * s * 20 / (s + 20)) / (s**1.5 + 1)
    assert abs(complex(loop.L(s)) - want) <= 1e-13 * abs(want)
    assert loop.controller.ki == 0.0


def test_paper_loops_match_the_paper_gains():
    pid, fop = paper_loops()
    s = 0.7j
    assert abs(complex(pid.L(s)) - (3 + 0.1 / s + s) / s) < 1e-13
    assert abs(complex(fop.L(s)) - (3 + 0.1 * s**-0.1 + s**0.8) / s) < 1e-13


@pytest.mark.parametrize(
    ("spec", "match"),
    [
        ("pi:kp=1", "kind must be one of 'pid', 'fopid', got 'pi'"),
        ("pid:kp=1,lam=0.5", "key must be one of kp, ki, kd, N for pid, got 'lam'"),
        ("pid:kp=1,kp=2", "kp is given twice"),
        ("pid:kp", "expected key=value, got 'kp'"),
        ("pid:kp=abc", "kp must be a number, got 'abc'"),
        ("pid:kp=inf", "kp must be finite"),
        ("pid:kp=-1", "kp must be a finite number >= 0, got -1"),
        ("fopid:kp=1,mu=0.5", "fopid needs lam"),
        ("fopid:kp=1,lam=0.5,mu=3", "mu must be in"),
    ],
)
def test_bad_specs_are_refused_with_the_reason(spec, match):
    with pytest.raises(ValueError, match=match.replace("(", r"\(").replace(")", r"\)")):
        parse_controller(spec)


def test_non_string_spec_is_a_type_error():
    with pytest.raises(TypeError, match="controller spec must be a string"):
        parse_controller(3)


def test_plant_with_delay_or_zero_is_refused():
    with pytest.raises(ValueError, match="plant must not have a delay"):
        parse_plant("exp(-0.1*s)/s")
    with pytest.raises(ValueError, match="plant must not be zero"):
        parse_plant("0")


def test_make_loops_names_repeats_and_shares_the_plant():
    loops = make_loops(["pid:kp=1", "pid:kp=1", "fopid:kp=1,lam=0.5,mu=0.5"], "2/(s+1)")
    assert [lp.name for lp in loops][:2] == ["PID kp=1, ki=0, kd=0", "PID kp=1, ki=0, kd=0 #2"]
    for lp in loops:
        assert lp.plant.isclose(fotf.fotf("2/(s+1)"))
    assert one_line(loops[0].plant) == "(2)/(s + 1)"
    assert [lp.name for lp in make_loops(None)] == ["PID", "FOPID"]
    assert np.isclose(complex(make_loops([], "1/s")[1].L(1j)), complex(paper_loops()[1].L(1j)))


def test_paper_row_labels_put_paper_only_cells_on_the_paper_loops_or_own_rows():
    from analysis.loopspec import make_loops, paper_row_labels

    # the default report: the paper's loops carry the paper-only cells
    assert paper_row_labels(make_loops()) == {"pid": "PID", "fopid": "FOPID"}
    # a user's controller that is the paper's FOPID lends its row; the PID gets its own
    loops = make_loops(["fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8", "pid:kp=2"])
    labels = paper_row_labels(loops)
    assert labels == {"pid": "PID (paper)", "fopid": loops[0].name}
    # the paper's gains around another plant are not the paper's loops
    assert paper_row_labels(make_loops(plant="1/(s+1)")) == {
        "pid": "PID (paper)", "fopid": "FOPID (paper)"}
    # a derivative filter makes another controller
    assert paper_row_labels(make_loops(["pid:kp=3,ki=0.1,kd=1,N=100"]))["pid"] == "PID (paper)"


def test_table1_cells_of_a_user_report_sit_on_rows_labelled_paper():
    from analysis.loopspec import make_loops, paper_row_labels
    from analysis.report import Section, summary_table
    from analysis.sections.uam_section import _table1_status
    from uam import paper

    loops = make_loops(["pid:kp=2"])
    T = paper.TABLE1
    tables = {"x": paper.Table1Result("x", T.pid, T.fopid)}
    cells = _table1_status(T, tables, paper_row_labels(loops))
    assert set(cells) == {"PID (paper)", "FOPID (paper)"}
    table = summary_table([Section("Loop", "", summary={loops[0].name: {"PM": "60"}}),
                           Section("Table", "", summary=cells)])
    rows = [line.split(" | ")[0] for line in table.splitlines()[2:]]
    assert rows == ["| [PID kp=2, ki=0, kd=0](#loop)", "| [PID (paper)](#table)",
                    "| [FOPID (paper)](#table)"]
    assert "reproduced: closest variant `x` is off by 0 %" in table
