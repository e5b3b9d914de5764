"""uam._numba_cache: cache files go when any source of the package changes."""

from uam import _numba_cache


def test_stale_cache_files_are_removed(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    pkg = tmp_path / "pkg"
    (pkg / "realisations" / "__pycache__").mkdir(parents=True)
    (pkg / "__pycache__").mkdir()
    (pkg / "a.py").write_text("import numba\n")
    (pkg / "realisations" / "b.py").write_text("import numba\ny = 2\n")
    (pkg / "c.py").write_text("z = 1\n")  # no kernels: its edits do not count
    cached = [pkg / "__pycache__" / "a.f-1.py311.nbi",
              pkg / "realisations" / "__pycache__" / "b.g-2.py311.nbc"]
    monkeypatch.setattr(_numba_cache, "_PACKAGE", pkg)
    for f in cached:
        f.write_bytes(b"stale")
    assert _numba_cache.invalidate_stale() is True
    assert not any(f.exists() for f in cached)
    for f in cached:
        f.write_bytes(b"fresh")
    assert _numba_cache.invalidate_stale() is False  # same sources: the cache stays
    assert all(f.exists() for f in cached)
    (pkg / "c.py").write_text("z = 2\n")
    assert _numba_cache.invalidate_stale() is False
    assert all(f.exists() for f in cached)
    (pkg / "realisations" / "b.py").write_text("import numba\ny = 3\n")  # a callee changes
    assert _numba_cache.invalidate_stale() is True
    assert not any(f.exists() for f in cached)


def test_a_user_cache_dir_is_left_alone(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(_numba_cache, "_PACKAGE", tmp_path)
    assert _numba_cache.invalidate_stale() is False
