"""analysis.paper_runs: the paper's runs computed once, with the numbers of uam.paper."""

import numpy as np

from analysis import paper_runs
from uam import paper


def test_cached_result_is_shared_and_equals_a_fresh_simulation():
    paper_runs.table1.cache_clear()
    first = paper_runs.table1("exact", t_final=2.0)
    assert paper_runs.table1("exact", t_final=2.0) is first
    assert paper_runs.table1.cache_info().misses == 1
    fresh = paper.table1("exact", t_final=2.0)
    np.testing.assert_array_equal(first.pid, fresh.pid)
    np.testing.assert_array_equal(first.fopid, fresh.fopid)
    np.testing.assert_array_equal(first.run.pid.e, fresh.run.pid.e)
    # other arguments are other runs
    other = paper_runs.table1("exact", t_final=2.0, feedforward=False)
    assert other is not first and not np.array_equal(other.run.pid.e, first.run.pid.e)
