"""The benchmark harness's verdicts (benchmarks/run.py): a slow-down is never a PASS."""

import importlib.util
import json
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "run.py"
_SPEC = importlib.util.spec_from_file_location("bench_run", _PATH)
run = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(run)


@pytest.mark.parametrize(("row", "expected"), [
    (("faster", 0.5, 1.0, 2.0, 1e-10, "ratio >= 1.5, error <= 1e-9"), "PASS"),
    (("below its target", 0.5, 0.6, 1.2, None, "ratio >= 1.5"), "MISS"),
    # a measured slow-down, whether or not the target mentions the ratio
    (("0.9x, error target only", 1.0, 0.9, 0.9, 0.0, "error <= 1e-12"), "MISS"),
    (("0.9x, no target", 1.0, 0.9, 0.9, None, ""), "MISS"),
    # a target that would accept a slow-down is itself a MISS, even when met
    (("target below 1", 1.0, 2.0, 2.0, None, "ratio >= 0.8"), "MISS"),
    (("upper bound on the ratio", 1.0, 2.0, 2.0, None, "ratio <= 3"), "MISS"),
    (("nan ratio", 1.0, 1.0, float("nan"), None, ""), "MISS"),
    (("missing value", None, None, None, None, "seconds <= 1"), "MISS"),
    (("too slow", 1.5, None, None, None, "seconds <= 1"), "MISS"),
    (("in time", 0.5, None, None, None, "seconds <= 1"), "PASS"),
    (("informational", 0.5, 0.2, None, None, ""), "INFO"),
])
def test_status(row, expected):
    assert run.status(row) == expected


def test_bad_target_is_refused():
    with pytest.raises(ValueError, match="target field must be one of"):
        run.status(("x", 1.0, None, None, None, "speed >= 1"))
    with pytest.raises(ValueError, match="cannot parse target condition"):
        run.status(("x", 1.0, None, None, None, "seconds = 1"))


def test_json_records_the_status(tmp_path):
    rows = [("bench_x", "a", 1.0, 0.9, 0.9, None, "error <= 1"),
            ("bench_x", "b", 0.5, None, None, None, "seconds <= 1")]
    out = tmp_path / "r.json"
    run._write_json(out, rows, load=1.0)
    data = json.loads(out.read_text())
    assert [r["status"] for r in data["rows"]] == ["MISS", "PASS"]
