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
