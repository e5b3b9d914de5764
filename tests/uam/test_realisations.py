"""The realisation registry and the filtered fractional derivative ``s^mu / (1 + s/N)^mu``."""

import control
import numpy as np
import pytest

import fotf
from tests.uam.test_paper import KD, KI, KP, LAM, MU, _loop, _oustaloup_ss, _pulse_ise_ss
from uam import UAM, FOPIDController, PIDController, paper, realisations, simulate
from uam.controllers import FOPID_REALISATIONS, PID_DERIVATIVES
from uam.realisations.filtered_fractional import filtered_oustaloup

BAND, ORDER, N = (1e-2, 1e2), 5, 100.0


def _substituted_corners(mu, band, order, N):
    """Oustaloup's corners (IEEE TCAS-I 2000) of p^mu, mapped by p = N s / (s + N)."""
    wb, wh = band
    k = np.arange(-order, order + 1)
    r = wh / wb
    wz = wb * r ** ((k + order + 0.5 * (1 - mu)) / (2 * order + 1))
    wp = wb * r ** ((k + order + 0.5 * (1 + mu)) / (2 * order + 1))
    gain = wh**mu * np.prod((N + wz) / (N + wp))
    return wz * N / (N + wz), wp * N / (N + wp), gain


def _response(f, w):
    s = 1j * w
    return (f.C @ np.linalg.solve(s * np.eye(f.nx) - f.A, f.B) + f.D).item()


def test_registry_is_what_the_controllers_accept():
    assert PID_DERIVATIVES == tuple(realisations.PID)
    assert FOPID_REALISATIONS == tuple(realisations.FOPID)
    assert "filtered-oustaloup" in FOPID_REALISATIONS
    with pytest.raises(ValueError, match="filtered-oustaloup"):
        FOPIDController(1, 0, 1, 0.1, 0.5, realisation="filtered")
    with pytest.raises(ValueError, match="held-quotient"):
        PIDController(1, 0, 1, derivative="block")


@pytest.mark.parametrize("mu", [0.3, 0.8])
def test_filtered_oustaloup_is_the_mapped_oustaloup_product(mu):
    f = filtered_oustaloup(mu, N, BAND, ORDER)
    z, p, gain = _substituted_corners(mu, BAND, ORDER, N)
    for w in (1e-3, 0.05, 1.0, 30.0, 1e3, 1e5):
        s = 1j * w
        ref = gain * np.prod((s + z) / (s + p))
        assert abs(_response(f, w) - ref) <= 1e-12 * abs(ref)
    assert np.all(np.linalg.eigvals(f.A).real < 0)


@pytest.mark.parametrize("mu", [0.3, 0.8])
def test_filtered_oustaloup_at_large_N_is_fotf_oustaloup(mu):
    # N -> inf maps p = N s/(s + N) to s: the filter is then fotf's own Oustaloup filter
    # of s^mu (poles and zeros written by fotf.approx, not by uam)
    big = 1e12
    f = filtered_oustaloup(mu, big, BAND, ORDER)
    H = fotf.oustaloup(mu, band=BAND, order=ORDER)
    for w in (1e-3, 0.05, 1.0, 30.0, 1e3):
        ref = complex(H(1j * w))
        assert abs(_response(f, w) - ref) <= 1e-8 * abs(ref)


@pytest.mark.parametrize("mu", [0.3, 0.8])
def test_filtered_oustaloup_approximates_the_filtered_derivative(mu):
    # in the band it is as close to (jw N/(jw + N))^mu as the plain filter is to (jw)^mu;
    # far above N it levels off at about N^mu (a plain Oustaloup filter keeps rising to wh)
    f = filtered_oustaloup(mu, N, BAND, ORDER)
    plain = FOPIDController(1, 0, 1, 0.1, mu, realisation="oustaloup")._spec().d_filter
    for w in np.geomspace(0.1, 10.0, 7):
        target = (1j * w * N / (1j * w + N)) ** mu
        err = abs(_response(f, w) / target - 1)
        err_plain = abs(_response(plain, w) / (1j * w) ** mu - 1)
        assert err < 2 * err_plain + 1e-3
    assert abs(_response(f, 1e6)) < 1.1 * N**mu


def test_filtered_oustaloup_closed_loop_matches_state_space():
    # the "exact" set-up of the paper (ideal kinematics, rk4 at 1 ms) with the new
    # realisation, against the loop built in python-control from the formula
    z, p, gain = _substituted_corners(MU, BAND, ORDER, N)
    D = control.ss([], [], [], [[gain]])
    for zk, pk in zip(z, p, strict=True):
        D = control.series(D, control.ss([[-pk]], [[1.0]], [[zk - pk]], [[1.0]]))
    C = KP + KI * _oustaloup_ss(-LAM) + KD * D
    ref = _pulse_ise_ss(_loop(C))
    c = FOPIDController(KP, KI, KD, LAM, MU, realisation="filtered-oustaloup", N=N)
    sim = simulate(UAM(), c, paper.trajectory(), paper.T_FINAL, 1e-3, solver="rk4")
    np.testing.assert_allclose(sim.metrics().ise, ref, rtol=1e-3)
    # the roll-off changes the loop measurably (it is not the plain Oustaloup FOPID)
    plain = _pulse_ise_ss(_loop(KP + KI * _oustaloup_ss(-LAM) + KD * _oustaloup_ss(MU)))
    assert abs(ref / plain - 1) > 1e-2
