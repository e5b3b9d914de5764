"""analysis.sweeps: grid order, executors, failures, files."""

import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import pandas as pd
import pytest

from analysis import SweepError, sweep
from analysis.sweeps import grid_points, write_table
from tests.analysis.sweep_tasks import affine, fails_at_three


def test_cartesian_product_in_grid_order():
    df = sweep(affine, {"a": [1, 2, 3], "b": [0.5, 0.25]}, progress=False)
    assert list(df.columns) == ["a", "b", "s", "d"]
    assert df[["a", "b"]].values.tolist() == [[1, 0.5], [1, 0.25], [2, 0.5], [2, 0.25],
                                               [3, 0.5], [3, 0.25]]
    assert df["s"].tolist() == [a + 10 * b for a, b in df[["a", "b"]].values]
    assert df.index.tolist() == list(range(6))


def test_list_of_points_and_scalar_results():
    df = sweep(lambda x: x * 2, [{"x": 3}, {"x": 1}], progress=False)
    assert df["value"].tolist() == [6, 2]
    with pytest.raises(ValueError, match="same names"):
        grid_points([{"x": 1}, {"y": 2}])


def test_bad_grids_and_names():
    with pytest.raises(ValueError, match="at least one parameter"):
        sweep(affine, {})
    with pytest.raises(ValueError, match="at least one point"):
        sweep(affine, [])
    with pytest.raises(ValueError, match=r"grid\['a'\] has no values"):
        sweep(affine, {"a": [], "b": [1]})
    with pytest.raises(ValueError, match="takes no parameter 'c'"):
        sweep(affine, {"a": [1], "c": [2]})
    with pytest.raises(TypeError, match="must be a sequence"):
        sweep(affine, {"a": 1})
    with pytest.raises(SweepError, match="mapping of metric names") as info:
        sweep(lambda a: [a], {"a": [1]}, progress=False)
    assert isinstance(info.value.__cause__, TypeError)


def test_failure_names_the_point_and_keeps_the_rows():
    with pytest.raises(SweepError, match=r"sweep point 2 \{'a': 3\} failed: ZeroDivisionError"
                       ) as info:
        sweep(fails_at_three, {"a": [1, 2, 3, 4]}, progress=False)
    err = info.value
    assert err.point == {"a": 3} and err.index == 2
    assert err.partial["sq"].tolist() == [1, 4]
    assert isinstance(err.__cause__, ZeroDivisionError)


@pytest.mark.parametrize("pool", [ThreadPoolExecutor, ProcessPoolExecutor])
def test_executor_equals_serial_and_failure_keeps_rows(pool):
    grid = {"a": [0.5, 1.5, 2.5], "b": [1, 2, 3]}
    serial = sweep(affine, grid, progress=False)
    with pool(2) as ex:
        pd.testing.assert_frame_equal(sweep(affine, grid, ex, progress=False), serial)
        with pytest.raises(SweepError) as info:
            sweep(fails_at_three, {"a": [1, 2, 3]}, ex, progress=False)
    assert info.value.point == {"a": 3}
    assert set(info.value.partial["sq"]) <= {1, 4}
    assert info.value.partial.index.is_monotonic_increasing


def test_no_progress_bar_off_a_terminal(capsys):
    assert not sys.stdout.isatty()
    sweep(affine, {"a": [1, 2], "b": [3]}, progress=True)
    out = capsys.readouterr()
    assert out.out == "" and out.err == ""


def test_csv_round_trip_and_parquet(tmp_path):
    df = sweep(affine, {"a": [1.25, 2.5], "b": [3.0]}, progress=False)
    back = pd.read_csv(write_table(df, tmp_path / "t.csv"), index_col="index")
    pd.testing.assert_frame_equal(back, df, check_dtype=False)
    with pytest.raises(ValueError, match=r"\.csv or \.parquet"):
        write_table(df, tmp_path / "t.xlsx")
    pytest.importorskip("pyarrow")
    back = pd.read_parquet(write_table(df, tmp_path / "t.parquet"))
    pd.testing.assert_frame_equal(back, df)


def test_chunked_tasks_keep_the_rows_before_the_failure():
    with ThreadPoolExecutor(2) as ex:
        df = sweep(affine, {"a": [1, 2, 3, 4, 5], "b": [1]}, ex, progress=False, chunksize=2)
        pd.testing.assert_frame_equal(df, sweep(affine, {"a": [1, 2, 3, 4, 5], "b": [1]},
                                                progress=False))
        with pytest.raises(SweepError) as info:
            sweep(fails_at_three, {"a": [1, 2, 3, 4, 5]}, ex, progress=False, chunksize=2)
    err = info.value
    assert err.point == {"a": 3} and err.index == 2
    part = err.partial
    assert {0, 1} <= set(part.index) and 3 not in part.index  # its chunk stopped at 3
    assert part.loc[[0, 1], "sq"].tolist() == [1, 4]
    with pytest.raises(ValueError, match="chunksize must be"):
        sweep(affine, {"a": [1], "b": [1]}, ThreadPoolExecutor(1), chunksize=0)


# --- issue 21: a process pool and an unpicklable function or result: SweepError, rows kept ---


def test_lambda_on_a_process_pool_is_a_sweep_error():
    with ProcessPoolExecutor(2) as ex:
        with pytest.raises(SweepError, match="cannot be pickled") as info:
            sweep(lambda a: {"x": a}, {"a": [1, 2, 3]}, ex, progress=False)
    assert info.value.partial.empty and info.value.index == 0


def test_unpicklable_result_keeps_the_other_rows():
    from tests.analysis.sweep_tasks import unpicklable_result_at_three

    with ProcessPoolExecutor(2) as ex:
        with pytest.raises(SweepError) as info:
            sweep(unpicklable_result_at_three, {"a": [1, 2, 3, 4, 5]}, ex, progress=False,
                  chunksize=1)
    part = info.value.partial
    assert 2 not in part.index  # the point whose result could not come back
    assert len(part) >= 1 and all(part.loc[i, "sq"] == (i + 1) ** 2 for i in part.index)


def test_huge_grid_is_refused_before_building_points():
    # issue 21: a 1e8-point grid was built point by point; refused up front instead
    import time

    t0 = time.monotonic()
    msg = r"10000 a x 10000 b = 100000000 points.*sweep\.max_points"
    with pytest.raises(ValueError, match=msg):
        grid_points({"a": range(10**4), "b": range(10**4)})
    assert time.monotonic() - t0 < 1.0
