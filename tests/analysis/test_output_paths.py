"""analysis.output_paths: output paths refused before any work, nothing created."""

from __future__ import annotations

import argparse
import os
import re
from pathlib import Path

import pytest

from analysis.output_paths import check_output_path, output_path

needs_proc = pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")


@pytest.mark.parametrize("text", ["", "   ", "\t"])
@pytest.mark.parametrize("kind", ["folder", "file"])
def test_empty_names_are_refused(text, kind):
    with pytest.raises(ValueError, match=re.escape(f"the name of a {kind}, got {text!r}")):
        check_output_path(text, kind)


def test_kind_of_an_existing_path(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("keep")
    with pytest.raises(ValueError, match="it is an existing file, not a folder"):
        check_output_path(a_file, "folder")
    with pytest.raises(ValueError, match="it is an existing folder, not a file"):
        check_output_path(tmp_path, "file")
    # a path below a file cannot be created, however deep
    for below in (a_file / "x.npz", a_file / "sub" / "x.npz"):
        with pytest.raises(ValueError, match="is a file, not a folder"):
            check_output_path(below, "file")
    with pytest.raises(ValueError, match="is a file, not a folder"):
        check_output_path(a_file / "dir", "folder")
    # an existing file is accepted as a file and left as it was
    assert check_output_path(a_file, "file") == a_file
    assert a_file.read_text() == "keep"


def test_writable_paths_are_accepted_and_nothing_is_left_behind(tmp_path):
    new = tmp_path / "a" / "b"
    assert check_output_path(new, "folder") == new
    assert check_output_path(str(new / "run.csv"), "file", (".npz", ".csv")) == new / "run.csv"
    assert check_output_path(tmp_path, "folder") == tmp_path
    assert not (tmp_path / "a").exists() and list(tmp_path.iterdir()) == []


@needs_proc
@pytest.mark.parametrize("kind,name", [("folder", "x"), ("file", "x.npz"), ("folder", "a/b")])
def test_places_where_nothing_can_be_created(kind, name):
    # os.access says yes for root here: the probe must actually create a file
    with pytest.raises(ValueError, match=r"nothing can be created in '/proc'"):
        check_output_path(f"/proc/{name}", kind)


def test_suffix_nul_type_and_kind():
    with pytest.raises(ValueError, match=r"must end in \.npz or \.csv, got 'run\.mat'"):
        check_output_path("run.mat", "file", (".npz", ".csv"))
    with pytest.raises(ValueError, match=r"must end in \.npz or \.csv, got '\.npz'"):
        check_output_path(".npz", "file", (".npz", ".csv"))  # a hidden name, no suffix
    with pytest.raises(ValueError, match="NUL character"):
        check_output_path("a\0b", "folder")
    with pytest.raises(TypeError, match="expected a path, got int"):
        check_output_path(3, "folder")
    with pytest.raises(ValueError, match="kind must be 'folder' or 'file', got 'dir'"):
        check_output_path("x", "dir")


def test_argparse_type_is_a_usage_error(tmp_path, capsys):
    parser = argparse.ArgumentParser(prog="demo")
    parser.add_argument("--out", type=output_path("file", (".npz",)))
    assert parser.parse_args(["--out", str(tmp_path / "r.npz")]).out == str(tmp_path / "r.npz")
    folder = tmp_path / "d.npz"
    folder.mkdir()
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(["--out", os.fspath(folder)])
    assert exc.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last == f"demo: error: argument --out: cannot write {str(folder)!r}: it is an " \
        "existing folder, not a file"
