"""Peer cases from python-control control/tests/margin_test.py (continuous SISO)."""

import warnings

import numpy as np
import pytest
from numpy import inf
from numpy.testing import assert_allclose

import fotf


def _fotf(num, den):
    num = np.trim_zeros(np.asarray(num, float), "f")
    den = np.asarray(den, float)
    return fotf.FOTF(num, np.arange(num.size)[::-1].astype(float), den,
                     np.arange(den.size)[::-1].astype(float))


@pytest.mark.parametrize(
    "tfargs, omega_ref, gain_ref",
    [(([1], [1, 2, 3, 4]), [1.7325, 0.], [-0.5, 0.25]),
     (([1], [1, 1]), [0.], [1.]),
     (([2], [1, 3, 3, 1]), [1.732, 0.], [-0.25, 2.]),
     (([200.0], [1.0, 21.0, 20.0, 0.0]), [4.47213595, 0], [-0.47619048, inf])],
)
def test_phase_crossover_frequencies(tfargs, omega_ref, gain_ref):
    # margin_test.py::test_phase_crossover_frequencies (continuous cases, atol 1.5e-3,
    # no warning allowed)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        omega, gain = fotf.phase_crossover_frequencies(_fotf(*tfargs))
    assert_allclose(omega, omega_ref, atol=1.5e-3)
    assert_allclose(gain, gain_ref, atol=1.5e-3)


def test_phase_crossover_frequencies_exact_and_fractional():
    # beyond python-control: the crossings are exact roots, and fractional G work.
    # 1/(s^3 + 2 s^2 + 3 s + 4): Im = 0 at omega^2 = 3 exactly, G = 1/(4 - 2*3) = -0.5
    omega, gain = fotf.phase_crossover_frequencies(fotf.fotf("1/(s^3+2*s^2+3*s+4)"))
    assert abs(omega[0] - np.sqrt(3)) < 1e-12 and abs(gain[0] + 0.5) < 1e-12
    # a fractional G: every crossing returned is a root of Im G(j w)
    G = fotf.fotf("1/(s^2.5 + s^1.2 + 1)")
    omega, gain = fotf.phase_crossover_frequencies(G)
    assert omega.size == 2  # one crossing near 1.256 rad/s, and omega = 0
    for w in omega[:-1]:
        assert abs(complex(G(1j * w)).imag) < 1e-12 * abs(complex(G(1j * w)))
    assert omega[-1] == 0.0 and gain[-1] == 1.0
    with pytest.raises(ValueError, match="delay"):
        fotf.phase_crossover_frequencies(fotf.FOTF([1.0], [0.0], [1.0, 1.0], [1.0, 0.0],
                                                   delay=0.5))


def test_siso_disk_margin():
    # margin_test.py::test_siso_disk_margin (atol 0.1; the S-based one atol 0.01)
    omega = np.logspace(-1, 2, 1001)
    L = fotf.fotf("25/(s^3 + 10*s^2 + 10*s + 10)")
    DM, DGM, DPM = fotf.disk_margins(L, omega, skew=0.0)
    assert_allclose([DM], [0.46], atol=0.1)
    assert_allclose([DGM], [4.05], atol=0.1)
    assert_allclose([DPM], [25.8], atol=0.1)
    _, _, SM = fotf.stability_margins(L)[:3]
    DM = fotf.disk_margins(L, omega, skew=1.0)[0]
    assert_allclose([DM], [SM], atol=0.01)


def test_disk_margin_exact_supremum():
    # beyond python-control: without omega the worst case is the exact supremum of
    # |S - 1/2|; independent reference: numpy polynomials and a bounded minimiser
    from scipy.optimize import minimize_scalar

    den = np.array([1.0, 10.0, 10.0, 10.0])
    cl = den + np.array([0.0, 0.0, 0.0, 25.0])

    def inv_mag(x):  # 1 / |S(jw) - 1/2| at w = 10^x
        s = 1j * 10.0**x
        return 1.0 / abs(np.polyval(den, s) / np.polyval(cl, s) - 0.5)

    ref = minimize_scalar(inv_mag, bounds=(-1, 2), method="bounded",
                          options={"xatol": 1e-12}).fun
    DM, DGM, DPM = fotf.disk_margins(fotf.fotf("25/(s^3 + 10*s^2 + 10*s + 10)"))
    assert abs(DM - ref) < 1e-9
    # the grid value of python-control's rule is above the supremum's
    assert fotf.disk_margins(fotf.fotf("25/(s^3 + 10*s^2 + 10*s + 10)"),
                             np.logspace(-1, 2, 1001))[0] >= DM
    # the disk formulas at alpha: balanced disk, gamma = (1 -+ a/2)/(1 +- a/2)
    g_max = (1 + DM / 2) / (1 - DM / 2)
    assert abs(DGM - 20 * np.log10(g_max)) < 1e-12
    assert abs(DPM - np.degrees(np.arccos((1 + 1.0) / ((1 - DM / 2) / (1 + DM / 2)
                                                         + g_max)))) < 1e-9
    with pytest.raises(ValueError, match="returnall=True needs omega"):
        fotf.disk_margins(fotf.fotf("1/(s+1)"), returnall=True)
