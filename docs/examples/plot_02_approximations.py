"""
Comparing rational approximations of a fractional power
=======================================================

Oustaloup, the refined Oustaloup filter, CRONE, Matsuda and Carlson approximate
:math:`s^{0.5}` by rational transfer functions (python-control objects) on a band,
here :math:`[10^{-2}, 10^{2}]` rad/s. :func:`fotf.approximation_error` measures each
against the exact :math:`(j\\omega)^{0.5}` over the band.
"""

import matplotlib.pyplot as plt
import numpy as np

import fotf

band = (1e-2, 1e2)
omega = np.logspace(-3, 3, 600)
exact = (1j * omega) ** 0.5
methods = {
    "oustaloup": fotf.oustaloup(0.5, band, 4),
    "refined_oustaloup": fotf.refined_oustaloup(0.5, band, 4),
    "crone": fotf.crone(0.5, band, 4),
    "matsuda": fotf.matsuda(0.5, band, 4),
    "carlson": fotf.carlson(0.5, 2),
}

fig, (ax_mag, ax_err) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
ax_mag.semilogx(omega, 20 * np.log10(np.abs(exact)), "k", lw=3, label="exact")
for name, H in methods.items():
    resp = np.asarray(H(1j * omega)).ravel()
    ax_mag.semilogx(omega, 20 * np.log10(np.abs(resp)), label=name)
    ax_err.loglog(omega, np.abs(resp / exact - 1), label=name)
    err = fotf.approximation_error(fotf.fotf("s^0.5"), H, band=band)
    print(f"{name:18s} order {len(H.poles()):2d}: max in-band error "
          f"{err.max_mag_error_db:.3f} dB, {err.max_phase_error_deg:.3f} deg")
for ax in (ax_mag, ax_err):
    ax.axvspan(*band, color="0.9", zorder=0)
    ax.grid(True, which="both", alpha=0.3)
ax_mag.set_ylabel("|H(jω)| (dB)")
ax_err.set_ylabel("|H/s^0.5 - 1|")
ax_err.set_xlabel("ω (rad/s)")
ax_mag.legend(fontsize=8)
ax_mag.set_title("s^0.5 and its approximations (band shaded)")
fig.tight_layout()
