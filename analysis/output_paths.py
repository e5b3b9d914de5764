"""Output paths of the command line, checked before any work is done.

A subcommand that writes files takes its path through :func:`output_path` (an
``argparse`` type), so that a path that cannot be written is a usage error at parse
time, before a report is built or a simulation run: an empty name, an existing file
where a folder is wanted (or a folder where a file is wanted), a path under a file, a
file name with the wrong suffix, or a place where nothing can be created (``/proc``, a
read-only or missing mount). :func:`check_output_path` is the check itself, for callers
outside ``argparse``.

Writability is probed, not inferred from permission bits: a temporary file is created
(and removed) in the nearest existing folder, because ``os.access`` answers "yes" for
root in places such as ``/proc`` where nothing can be created.

Examples
--------
>>> import tempfile
>>> from analysis.output_paths import check_output_path
>>> with tempfile.TemporaryDirectory() as d:
...     check_output_path(f"{d}/new/run.npz", "file", suffixes=(".npz",)).name
'run.npz'
>>> check_output_path("", "folder")
Traceback (most recent call last):
...
ValueError: expected the name of a folder, got ''
"""

from __future__ import annotations

import argparse
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Literal

__all__ = ["check_output_path", "output_path"]


def _nearest_existing(path: Path) -> Path:
    path = Path(os.path.abspath(path))
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _probe(folder: Path) -> None:
    """Create and remove a temporary file in `folder` (raises OSError if impossible)."""
    with tempfile.NamedTemporaryFile(dir=folder, prefix=".fopid-uam-probe-"):
        pass


def check_output_path(
    value: str | os.PathLike[str],
    kind: Literal["folder", "file"],
    suffixes: Sequence[str] = (),
) -> Path:
    """Check that `value` can be written as an output folder or file.

    Nothing is created except a short-lived probe file (see the module notes); the
    folder or the file's parent folders are made by the writer later.

    Parameters
    ----------
    value : str or os.PathLike
        The path given by the user.
    kind : {"folder", "file"}
        Whether a folder (files are written into it) or a file is wanted.
    suffixes : sequence of str, optional
        Allowed file suffixes such as ``(".npz", ".csv")`` (only for ``"file"``);
        empty means any.

    Returns
    -------
    pathlib.Path
        The path, unchanged.

    Raises
    ------
    TypeError
        If `value` is not a string or path.
    ValueError
        If the path is empty, has the wrong kind or suffix, or cannot be written; the
        message names the path and the reason.

    Examples
    --------
    >>> import tempfile
    >>> from analysis.output_paths import check_output_path
    >>> with tempfile.NamedTemporaryFile() as f:
    ...     check_output_path(f.name, "folder")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: cannot write into '...': it is an existing file, not a folder
    >>> check_output_path("run.mat", "file", suffixes=(".npz", ".csv"))
    Traceback (most recent call last):
    ...
    ValueError: the file name must end in .npz or .csv, got 'run.mat'
    """
    if kind not in ("folder", "file"):
        raise ValueError(f"kind must be 'folder' or 'file', got {kind!r}")
    if not isinstance(value, str | os.PathLike):
        raise TypeError(f"expected a path, got {type(value).__name__}")
    text = os.fspath(value)
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"expected the name of a {kind}, got {text!r}")
    if "\0" in text:
        raise ValueError(f"a path cannot contain a NUL character, got {text!r}")
    path = Path(text)
    if kind == "file" and suffixes and path.suffix not in suffixes:
        allowed = " or ".join(suffixes)
        raise ValueError(f"the file name must end in {allowed}, got {text!r}")
    if kind == "folder" and path.exists() and not path.is_dir():
        raise ValueError(f"cannot write into {text!r}: it is an existing file, not a folder")
    if kind == "file" and path.is_dir():
        raise ValueError(f"cannot write {text!r}: it is an existing folder, not a file")
    folder = path if kind == "folder" else path.parent
    base = _nearest_existing(folder)
    if not base.is_dir():
        raise ValueError(f"cannot write {text!r}: {str(base)!r} is a file, not a folder")
    try:
        if kind == "file" and path.exists():
            with open(path, "ab"):
                pass
        else:
            _probe(base)
    except OSError as err:
        reason = err.strerror or type(err).__name__
        if kind == "file" and path.exists():
            raise ValueError(f"cannot write {text!r}: {reason}") from err
        raise ValueError(
            f"cannot write {text!r}: nothing can be created in {str(base)!r} ({reason})"
        ) from err
    return path


def output_path(
    kind: Literal["folder", "file"], suffixes: Sequence[str] = ()
) -> Callable[[str], str]:
    """An ``argparse`` type that runs :func:`check_output_path` at parse time.

    Parameters
    ----------
    kind : {"folder", "file"}
        Whether the option names a folder or a file.
    suffixes : sequence of str, optional
        Allowed file suffixes (only for ``"file"``).

    Returns
    -------
    callable
        Takes the option's text, returns it unchanged or raises
        ``argparse.ArgumentTypeError`` (a usage error: exit status 2, one line).

    Examples
    --------
    >>> import argparse
    >>> from analysis.output_paths import output_path
    >>> parser = argparse.ArgumentParser(prog="demo", usage="demo [--out DIR]")
    >>> _ = parser.add_argument("--out", type=output_path("folder"))
    >>> try:
    ...     parser.parse_args(["--out", ""])
    ... except SystemExit as exc:
    ...     exc.code
    2
    """

    def check(text: str) -> str:
        try:
            check_output_path(text, kind, suffixes)
        except (TypeError, ValueError) as err:
            raise argparse.ArgumentTypeError(str(err)) from err
        return text

    check.__name__ = f"output_{kind}"
    return check
