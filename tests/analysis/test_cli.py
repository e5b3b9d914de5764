"""Smoke tests of the console script and its parser."""

import argparse
import shutil
import subprocess
import sys

import pytest

from analysis import cli, sections
from analysis.report import Section


@pytest.mark.slow  # a new process importing the whole package
def test_console_script_help():
    exe = shutil.which("fopid-uam") or shutil.which("fopid-uam", path=sys.prefix + "/bin")
    assert exe is not None, "the fopid-uam console script is not installed"
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    assert "report" in out


def test_report_subcommand_writes_files(tmp_path, monkeypatch):
    _only(monkeypatch, "_tiny_section")
    assert cli.main(["report", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "index.html").is_file()
    assert "Tiny" in (tmp_path / "report.md").read_text()


def _tiny_section(out, loops):
    return Section("Tiny", "body")


def test_unknown_command_exits_with_usage_error():
    with pytest.raises(SystemExit) as exc:
        cli.main(["no-such-command"])
    assert exc.value.code == 2


# --- no traceback reaches a user --------------------------------------------------
def _only(monkeypatch, *names, scope="loops"):
    monkeypatch.setattr(sections, "SECTIONS", tuple(
        sections.ReportSection(n, f"tests.analysis.test_cli:{n}", scope) for n in names))


_BUILT = []


def _recording_section(out, loops):
    _BUILT.append(out)
    return Section("Recorded", "body")


def _failing_section(out, loops):
    raise RuntimeError("the section could not be built\nsecond line of detail")


def _oom_section(out, loops):
    raise MemoryError("Unable to allocate 7.00 TiB for an array")


def _interrupted_section(out, loops):
    raise KeyboardInterrupt


def _error_lines(err: str) -> list[str]:
    assert "Traceback" not in err
    return [line for line in err.splitlines() if "error:" in line]


@pytest.mark.parametrize("out,match", [
    ("/proc/fopid-uam-x", "nothing can be created in '/proc'"),
    ("", "expected the name of a folder, got ''"),
    ("   ", "expected the name of a folder, got '   '"),
    (None, "it is an existing file, not a folder"),  # None: an existing file
])
def test_report_refuses_an_unwritable_out_before_building(out, match, tmp_path, capsys,
                                                          monkeypatch):
    if out is None:
        out = str(tmp_path / "existing")
        (tmp_path / "existing").write_text("keep")
    _only(monkeypatch, "_recording_section")
    monkeypatch.chdir(tmp_path)
    _BUILT.clear()
    with pytest.raises(SystemExit) as exc:
        cli.main(["report", "--out", out])
    assert exc.value.code == 2
    lines = _error_lines(capsys.readouterr().err)
    assert len(lines) == 1 and lines[0].startswith("fopid-uam report: error: argument --out: ")
    assert match in lines[0]
    assert _BUILT == []  # refused before any section ran
    assert sorted(p.name for p in tmp_path.iterdir()) == (["existing"] if "existing" in out
                                                         else [])


def test_runtime_failure_is_one_line_and_exit_1(capsys, monkeypatch):
    _only(monkeypatch, "_failing_section")
    assert cli.main(["report", "--out", "unused"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    # the report's per-stage progress lines ("[i/n] ...") precede the one error line
    lines = [line for line in err.splitlines() if not line.startswith("[")]
    assert lines == [
        "fopid-uam report: error: RuntimeError: the section could not be built | second line "
        "of detail (--debug shows the traceback)"
    ]
    _only(monkeypatch, "_oom_section")
    assert cli.main(["report", "--out", "unused"]) == 1
    assert "error: out of memory: Unable to allocate 7.00 TiB" in capsys.readouterr().err
    _only(monkeypatch, "_interrupted_section")
    assert cli.main(["report", "--out", "unused"]) == 130
    assert capsys.readouterr().err.splitlines()[-1] == "fopid-uam report: interrupted"


@pytest.mark.parametrize("argv", [
    ["--debug", "report", "--out", "unused"],
    ["report", "--debug", "--out", "unused"],
])
def test_debug_shows_the_exception(argv, monkeypatch):
    _only(monkeypatch, "_failing_section")
    with pytest.raises(RuntimeError, match="could not be built"):
        cli.main(argv)


def test_every_subcommand_accepts_debug():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name in sub.choices:
        args = parser.parse_args([name, "--debug"])
        assert args.debug is True and args.command == name
    assert parser.parse_args(["table1"]).debug is False


@pytest.mark.slow  # a new process importing the whole package
def test_console_script_prints_no_traceback(tmp_path):
    exe = shutil.which("fopid-uam") or shutil.which("fopid-uam", path=sys.prefix + "/bin")
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    run = subprocess.run([exe, "report", "--out", str(blocker)], capture_output=True,
                         text=True, cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == ""
    assert _error_lines(run.stderr) == [
        f"fopid-uam report: error: argument --out: cannot write into {str(blocker)!r}: "
        "it is an existing file, not a folder"
    ]


def test_sweep_and_tune_subcommands(tmp_path, capsys):
    out = tmp_path / "grid.csv"
    assert cli.main(["sweep", "--grid", "lam=0.1,0.5", "--no-progress", "--out", str(out)]) == 0
    import pandas as pd

    from analysis import objective

    df = pd.read_csv(out)
    assert df["ise"].tolist() == pytest.approx([objective("fopid", {"lam": v}) for v in
                                                (0.1, 0.5)])
    assert cli.main(["tune", "--controller", "pid", "--bounds", "kp=1:4", "--bounds", "ki=0.1",
                     "--bounds", "kd=1", "--maxiter", "2", "--popsize", "3",
                     "--no-progress"]) == 0
    assert "kp = 4" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [
    ["tune", "--bounds", "kp=3:1"],
    ["tune", "--constraint", "phase=45"],
    ["sweep", "--grid", "foo=1"],
    ["sweep", "--grid", "lam=0.1,2.5"],
    ["sweep"],
])
def test_tune_and_sweep_errors_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "error:" in err and "Traceback" not in err


def test_report_studies_flag_adds_the_section(tmp_path, monkeypatch):
    monkeypatch.setattr(sections, "SECTIONS", (
        sections.ReportSection("tiny", "tests.analysis.test_cli:_tiny_section", "loops"),
        sections.ReportSection("st", "tests.analysis.test_cli:_study_section", "studies")))
    assert cli.main(["report", "--out", str(tmp_path)]) == 0
    assert "Studies" not in (tmp_path / "report.md").read_text()
    assert cli.main(["report", "--studies", "--out", str(tmp_path)]) == 0
    assert "Studies" in (tmp_path / "report.md").read_text()


def _study_section(out, loops):
    return Section("Studies", "body")


def test_a_computation_error_is_one_line_without_usage(capsys, monkeypatch):
    import analysis.tuning

    def fails_after_optimising(*args, **kwargs):
        raise ValueError("commensurate order q=4.13e-07 needs a polynomial of degree 2447805")

    monkeypatch.setattr(analysis.tuning, "tune", fails_after_optimising)
    assert cli.main(["tune", "--controller", "fopid", "--strategy", "joint",
                     "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "usage:" not in err and "Traceback" not in err
    assert err.splitlines() == [
        "fopid-uam tune: error: commensurate order q=4.13e-07 needs a polynomial of degree "
        "2447805 (--debug shows the traceback)"]


@pytest.mark.parametrize("argv,match", [
    (["tune", "--controller", "lqr"], "family must be one of"),
    (["report", "--plant", "1/(s+"], "argument --plant"),
    (["report", "--plant", "0"], "is zero"),
    (["report", "--controller", "fotf:K/(s+1);K=1,q=1"], "params q do not appear"),
])
def test_bad_loop_input_is_a_usage_error(argv, match, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "usage:" in err and match in err and "Traceback" not in err


def test_report_of_a_users_loop_has_only_the_loop_sections(tmp_path, capsys):
    assert cli.main(["report", "--out", str(tmp_path), "--plant", "1/(s^1.5 + 1)",
                     "--controller", "pid:kp=2,ki=1"]) == 0
    text = (tmp_path / "report.md").read_text()
    name = "PID(kp=2, ki=1, kd=0) on P = (1)/(s^1.5 + 1)"
    headings = [ln for ln in text.splitlines() if ln.startswith("## ")]
    assert [h.split(" {#")[0] for h in headings[2:]] == [
        f"## Loop {name}: exact frequency analysis",
        f"## Loop {name}: closed-loop time responses",
        f"## Loop {name}: stability in the w-plane",
    ]
    assert "Per-axis" not in text and "(paper)" not in text and "Table 1" not in text
    summary = text.split("## Contents")[0]
    assert "stable (PM" in summary and "certified (lmi)" in summary


def test_tune_a_users_plant_under_a_phase_margin(capsys):
    assert cli.main(["tune", "--plant", "1/(s^0.5 + 1)", "--controller", "pid",
                     "--constraint", "pm=60", "--maxiter", "3", "--popsize", "4",
                     "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "paper:" not in out  # not the paper's loop
    pm = out.split("constraints: pm = ")[1].split()[0]
    assert float(pm) >= 60


@pytest.mark.parametrize("argv,match", [
    (["tune", "--plant", "1/(s+1)", "--controller", "pid:kp=1", "--bounds", "kq=1:2"],
     "kq not a parameter"),
    (["tune", "--plant", "1/(s+1)", "--controller", "pid:kp=1", "--evaluate", "simulation"],
     "the paper's UAM"),
    (["tune", "--controller", "tid"], "give the tid parameters as a SPEC"),
    (["sweep", "--controller", "fopid:kp=1,lam=0.5,mu=0.5", "--plant", "1/(s+1)",
      "--grid", "mu=3"], "mu"),
])
def test_tune_and_sweep_bad_loop_input_is_a_usage_error(argv, match, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "usage:" in err and match in err


def test_margins_of_a_high_degree_system_is_bounded_and_warns_in_one_line(capsys):
    # issue 21: `fopid-uam margins` on this system grew past 17 GB; the exact route is now
    # refused up front (lyapunov.max_degree) and the floating-point verdict given
    import time

    t0 = time.monotonic()
    assert cli.main(["margins", "--plant", "1/(s^0.99+s^0.01+1)"]) == 0
    assert time.monotonic() - t0 < 60
    out, err = capsys.readouterr()
    assert "exact route not applicable" in out and "lyapunov.max_degree" in out
    assert "stable" in out
    # the margin search's UserWarning reaches the user as one line, no source line
    lines = err.strip().splitlines()
    assert lines and all(line.startswith("fopid-uam margins: warning: ") for line in lines)
    assert "UserWarning" not in err and ".py" not in err
