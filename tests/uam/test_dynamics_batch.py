"""The dynamic model's batch on threads: the single runs' bits and the single run's error."""

import numpy as np
import pytest

import fotf
from tests.uam.test_batch_threads import threads
from uam import FOPIDController, PIDController, Trajectory
from uam.dynamics import (
    DynamicStopError,
    DynamicUAM,
    Gust,
    InnerLoops,
    simulate_dynamic,
    simulate_dynamic_batch,
)
from uam.dynamics.kernel import run

FIELDS = ("t", "q", "U", "h", "hd", "e", "e_left")
T_FINAL, DT = 1.0, 0.01
LOOPS = InnerLoops(5.0)


def batch_on(n, *args, **kwargs):
    """simulate_dynamic_batch on `n` threads (the knob restored after)."""
    with threads(n):
        return simulate_dynamic_batch(*args, **kwargs)


@pytest.fixture(scope="module")
def model():
    return DynamicUAM()


@pytest.fixture(scope="module")
def traj():
    # a reference step at 0.3 s: the FOPID's jump terms and a transient in every run
    return Trajectory(lambda t: np.array([0.1 * t, 0.3, -0.5]),
                      lambda t: np.array([0.1, 0.0, 0.0]), steps=[(0.3, 0.05)])


def same(a, b):
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        assert x.shape == y.shape, f
        assert np.array_equal(x, y), f  # bit for bit (no NaN in these runs)
    assert (a.controller, a.realisation, a.dt, a.step_times) == (
        b.controller, b.realisation, b.dt, b.step_times)
    assert a.options == b.options


def test_the_kernel_releases_the_gil():
    assert run.targetoptions.get("nogil") is True


def test_every_thread_count_gives_the_single_runs_bits(model, traj):
    ctrls = [PIDController(3.0, 0.5, 1.0), FOPIDController(3.0, 0.5, 1.0, 0.1, 0.8),
             PIDController(1.0, 0.0, 0.2), FOPIDController(5.0, 0.2, 2.0, 0.5, 0.6)]
    gust = Gust(0.4, 0.3, 2.0, (1.0, 0.0, 0.0))
    singles = [simulate_dynamic(model, c, traj, T_FINAL, DT, LOOPS, disturbance=gust)
               for c in ctrls]
    assert len({float(r.e[-1, 0]) for r in singles}) == len(ctrls)  # four distinct runs
    for n in (1, 2, 3):  # 3 threads: an uneven share of 4 members
        batch = batch_on(n, model, ctrls, traj, T_FINAL, DT, LOOPS, disturbance=gust)
        assert len(batch) == len(ctrls)
        for a, b in zip(batch, singles, strict=True):
            same(a, b)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_lowest_failing_member_is_reported_as_its_single_run(model, traj, n):
    # member 1 leaves the joint limits at 0.79 s, member 3 tilts past max_tilt earlier
    # (0.51 s); the batch must report member 1, exactly as its single run
    ctrls = [PIDController(3.0, 0.5, 1.0), PIDController(1000.0, 0.0, 0.0),
             FOPIDController(3.0, 0.5, 1.0, 0.1, 0.8), PIDController(200.0, 0.0, 0.0)]
    expected = {}
    for i in (1, 3):
        with pytest.raises(DynamicStopError) as info:
            simulate_dynamic(model, ctrls[i], traj, T_FINAL, DT, LOOPS)
        expected[i] = info.value
    assert expected[3].t < expected[1].t  # the later member fails first in time
    assert expected[1].reason != expected[3].reason
    with pytest.raises(DynamicStopError) as info:
        batch_on(n, model, ctrls, traj, T_FINAL, DT, LOOPS)
    got, want = info.value, expected[1]
    assert str(got) == str(want)
    assert (got.t, got.reason) == (want.t, want.reason)
    assert np.array_equal(got.state, want.state)
    same(got.result, want.result)


def test_bad_input_is_refused_as_for_a_single_run(model, traj):
    with pytest.raises(ValueError, match="at least one controller"):
        simulate_dynamic_batch(model, [], traj, T_FINAL, DT, LOOPS)
    with pytest.raises(TypeError, match="controllers must be a sequence"):
        simulate_dynamic_batch(model, PIDController(1.0, 0.0, 0.0), traj, T_FINAL, DT, LOOPS)
    bad = FOPIDController(1.0, 0.0, 0.0, 0.5, 0.5, realisation="oustaloup")
    with pytest.raises(ValueError) as single:
        simulate_dynamic(model, bad, traj, T_FINAL, DT, LOOPS)
    with pytest.raises(ValueError) as batch:
        simulate_dynamic_batch(model, [PIDController(1.0, 0.0, 0.0), bad], traj, T_FINAL, DT,
                               LOOPS)
    assert str(batch.value) == str(single.value)
    limit = fotf.get_default("uam.simulate.max_bytes")
    fotf.set_defaults(uam__simulate__max_bytes=8.0 * 50 * 101 * 3)  # 3 runs' histories
    try:
        simulate_dynamic(model, PIDController(1.0, 0.0, 0.0), traj, T_FINAL, DT, LOOPS)
        with pytest.raises(ValueError, match="x 4 runs"):  # the batch's histories together
            simulate_dynamic_batch(model, [PIDController(1.0, 0.0, 0.0)] * 4, traj, T_FINAL,
                                   DT, LOOPS)
    finally:
        fotf.set_defaults(uam__simulate__max_bytes=limit)
