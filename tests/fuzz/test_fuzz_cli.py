"""Fuzz suite of the ``fopid-uam`` command line: no traceback ever reaches a user.

The command runs in-process as ``analysis.cli.main(argv)`` (``SystemExit`` caught):
the exit status is 0, 1 (a runtime failure) or 2 (a usage error); stderr holds no
``Traceback`` and, on failure, exactly one ``error:`` line, the last one, starting with
the program's name; each call ends within a time limit. Argument values mix valid
ones with every kind of bad one; valid runs stay tiny (``--t-final`` <= 0.05 s, a
one-section report), ``table1`` only meets bad values (a valid one runs 60 s of
simulation). Runtime failures are injected into the subcommands' workers. A few real
subprocess runs check the installed console script.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis import cli, sections
from analysis.report import Section
from tests.fuzz.harness import time_limit
from uam import paper

_TMP = Path(tempfile.mkdtemp(prefix="fopid-uam-fuzz-cli-"))
atexit.register(shutil.rmtree, _TMP, ignore_errors=True)
_FILE = _TMP / "a_file"
_FILE.write_text("keep")
_DIR = _TMP / "a_dir.npz"
_DIR.mkdir()

#: bad values any option may meet
_BAD = ["", " ", "nan", "inf", "-inf", "-1", "0", "1e9", "1e-12", "abc", "--", "-x",
        "\u00e9\u00e8", "1e400", "0x10", "None"]
_PATHS_BAD = ["", "/proc/fopid-uam-x", "/proc/fopid-uam-x.npz", str(_FILE),
              str(_FILE / "sub.npz"), str(_DIR), "run.mat", ".npz"]

OPTIONS = {
    "report": {"--out": _PATHS_BAD + [str(_TMP / "rep")], "--debug": None,
               "--plant": ["1/(s+1)", "1/(s+", "exp(-s)/s", "0"] + _BAD,
               "--controller": ["pid:kp=1", "pi:kp=1", "fotf:K/(s+1);K=1", "tid:n=0.5"]
               + _BAD},
    "simulate": {
        "--controller": ["pid", "fopid"] + _BAD,
        "--variant": list(paper.VARIANTS) + _BAD,
        "--t-final": ["0.02", "0.05"] + _BAD,
        "--dt": ["0.01", "0.005"] + _BAD,
        "--solver": ["euler", "rk4", "ode45"] + _BAD,
        "--out": _PATHS_BAD + [str(_TMP / "run.npz"), str(_TMP / "new" / "run.csv")],
        "--plot": _PATHS_BAD[:5],
    },
    "table1": {"--variant": ["matlab", "all ", "EXACT"] + _BAD, "--markdown": None,
               "--nope": None},
}


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    """Compile the simulator once (10-30 s), outside the per-call time limits."""
    paper.run("simulink", t_final=0.02)


def _tiny_section(out, loops):
    return Section("Tiny", "body")


def _option(command):
    table = OPTIONS[command]
    name = st.sampled_from(sorted(table))
    return name.flatmap(
        lambda n: st.just([n]) if table[n] is None
        else st.sampled_from(table[n]).map(lambda v, n=n: [n, v])
    )


@st.composite
def _argv(draw):
    command = draw(st.sampled_from(["simulate", "report", "simulate", "table1", "nosuch", ""]))
    if command not in OPTIONS:
        return [command] + draw(st.lists(st.sampled_from(_BAD), max_size=2))
    argv = [command]
    for opt in draw(st.lists(_option(command), max_size=4)):
        argv += opt
    if command == "simulate" and "--t-final" not in argv:
        argv += ["--t-final", "0.02"]  # keep valid runs tiny
    if command == "table1" and not any(a in argv for a in ("--variant", "--nope")):
        argv += ["--variant", "matlab"]
    if draw(st.booleans()):
        argv.insert(draw(st.sampled_from([0, 1])), "--debug")
    return argv


def run_main(argv, seconds=20.0):
    """``fopid-uam argv`` in-process, in a scratch folder: (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    cwd = _TMP / "cwd"
    cwd.mkdir(exist_ok=True)
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
            contextlib.chdir(cwd):
        with time_limit(seconds):
            try:
                code = cli.main(argv)
            except SystemExit as exc:
                code = exc.code
    return code, out.getvalue(), err.getvalue()


def assert_user_facing(code, out, err, argv):
    assert code in (0, 1, 2), f"fopid-uam {argv}: exit status {code!r}"
    assert "Traceback" not in err, f"fopid-uam {argv} printed a traceback:\n{err}"
    lines = err.splitlines()
    errors = [line for line in lines if "error:" in line]
    if code == 0:
        assert errors == [], f"fopid-uam {argv} succeeded with errors: {err}"
        return
    assert len(errors) == 1 and lines[-1] == errors[0], f"fopid-uam {argv}: stderr\n{err}"
    assert errors[0].startswith("fopid-uam"), errors[0]
    message = errors[0].split("error:", 1)[1].strip()
    assert message, f"fopid-uam {argv}: an empty error message"


@settings(max_examples=60)
@given(_argv())
def test_any_command_line(argv):
    tiny = (sections.ReportSection("tiny", "tests.fuzz.test_fuzz_cli:_tiny_section", "loops"),)
    with mock.patch.object(sections, "SECTIONS", tiny):
        code, out, err = run_main(argv)
    assert_user_facing(code, out, err, argv)
    if code == 0 and argv[0] == "simulate":
        assert "ISE x " in out
    if "--debug" in argv and code == 1:
        pytest.fail(f"--debug must show the traceback, got one line: {err}")


_INJECTED = [
    ValueError("bad value of something"), RuntimeError("solver gave up\nat t = 3 s"),
    OSError(28, "No space left on device"), MemoryError("Unable to allocate 7.00 TiB"),
    KeyError("gm"), ZeroDivisionError("division by zero"), FloatingPointError(""),
    RecursionError("maximum recursion depth exceeded"), AssertionError(),
]
_WORKERS = [
    (["table1", "--variant", "simulink"], paper, "table1"),
    (["simulate", "--t-final", "0.02"], paper, "run"),
    (["report", "--out", str(_TMP / "rep")], sections.ReportSection, "load"),
]


@settings(max_examples=30)
@given(st.sampled_from(_INJECTED), st.sampled_from(_WORKERS), st.booleans())
def test_runtime_failures_are_one_line(error, worker, debug):
    argv, owner, name = worker

    def fail(*args, **kwargs):
        raise error

    with mock.patch.object(owner, name, fail):
        if debug:
            with pytest.raises(type(error)), contextlib.chdir(_TMP):
                cli.main(["--debug"] + argv)
            return
        code, out, err = run_main(argv)
    # a ValueError/TypeError of the simulation's options is a usage error of simulate
    expected = 2 if (name == "run" and isinstance(error, ValueError)) else 1
    assert code == expected
    assert_user_facing(code, out, err, argv)
    if code == 1:
        assert err.count("\n") == 1
        if type(error) is not ValueError:
            kind = "out of memory" if isinstance(error, MemoryError) else type(error).__name__
            assert f"error: {kind}" in err


# --- the installed console script -------------------------------------------------------
def _script():
    exe = shutil.which("fopid-uam") or shutil.which("fopid-uam", path=sys.prefix + "/bin")
    assert exe is not None, "the fopid-uam console script is not installed"
    return exe


@pytest.mark.parametrize("argv,match", [
    (["report", "--out", "/proc/fopid-uam-x"], "argument --out: cannot write"),
    (["simulate", "--t-final", "1e9"], "--t-final 1000000000 with --dt 0.001"),
])
def test_console_script(argv, match, tmp_path):
    run = subprocess.run([_script(), *argv], capture_output=True, text=True, cwd=tmp_path,
                         timeout=60)
    assert_user_facing(run.returncode, run.stdout, run.stderr, argv)
    assert run.returncode == 2 and match in run.stderr.splitlines()[-1]
    assert run.stdout == ""  # refused before anything ran (a run prints its ISE first)
    assert list(tmp_path.iterdir()) == []
