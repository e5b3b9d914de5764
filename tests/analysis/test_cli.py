"""Smoke tests of the console script and its parser."""

import shutil
import subprocess
import sys

import pytest

from analysis import cli
from analysis.report import Section


def test_console_script_help():
    exe = shutil.which("fopid-uam") or shutil.which("fopid-uam", path=sys.prefix + "/bin")
    assert exe is not None, "the fopid-uam console script is not installed"
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    assert "report" in out


def test_report_subcommand_writes_files(tmp_path, monkeypatch):
    monkeypatch.setattr(cli, "REPORT_SECTIONS", ("tests.analysis.test_cli:_tiny_section",))
    assert cli.main(["report", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "index.html").is_file()
    assert "Tiny" in (tmp_path / "report.md").read_text()


def _tiny_section(out):
    return Section("Tiny", "body")


def test_unknown_command_exits_with_usage_error():
    with pytest.raises(SystemExit) as exc:
        cli.main(["no-such-command"])
    assert exc.value.code == 2


def test_sweep_and_tune_subcommands(tmp_path, capsys):
    out = tmp_path / "grid.csv"
    assert cli.main(["sweep", "--grid", "lam=0.1,0.5", "--no-progress", "--out", str(out)]) == 0
    import pandas as pd

    from analysis import objective

    df = pd.read_csv(out)
    assert df["ise"].tolist() == pytest.approx([objective("fopid", {"lam": v}) for v in
                                                (0.1, 0.5)])
    assert cli.main(["tune", "--kind", "pid", "--bounds", "kp=1:4", "--bounds", "ki=0.1",
                     "--bounds", "kd=1", "--maxiter", "2", "--popsize", "3",
                     "--no-progress"]) == 0
    assert "kp = 4" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [
    ["tune", "--bounds", "kp=3:1"],
    ["tune", "--constraint", "phase=45"],
    ["sweep", "--grid", "foo=1"],
    ["sweep", "--grid", "lam=0.1,2"],
    ["sweep"],
])
def test_tune_and_sweep_errors_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "error:" in err and "Traceback" not in err


def test_report_studies_flag_adds_the_section(tmp_path, monkeypatch):
    monkeypatch.setattr(cli, "REPORT_SECTIONS", ("tests.analysis.test_cli:_tiny_section",))
    monkeypatch.setattr(cli, "STUDY_SECTIONS", ("tests.analysis.test_cli:_study_section",))
    assert cli.main(["report", "--out", str(tmp_path)]) == 0
    assert "Studies" not in (tmp_path / "report.md").read_text()
    assert cli.main(["report", "--studies", "--out", str(tmp_path)]) == 0
    assert "Studies" in (tmp_path / "report.md").read_text()


def _study_section(out):
    return Section("Studies", "body")
