"""
The FOPID controller, discretised
=================================

The paper's FOPID :math:`C(s) = 3 + 0.1 s^{-0.1} + s^{0.8}`, with a derivative
filter :math:`N = 100` rad/s so that it has a finite high-frequency gain, turned
into a discrete-time python-control system at :math:`dt = 0.01` s by
:func:`fotf.discretize_ss` (Oustaloup approximation, then Tustin). The discrete
response follows the exact one up to a fraction of the Nyquist frequency.
"""

import matplotlib.pyplot as plt
import numpy as np

import fotf

C = fotf.FOPID(kp=3.0, ki=0.1, kd=1.0, lam=0.1, mu=0.8, N=100.0)
dt = 0.01
Cd = fotf.discretize_ss(C, dt)
print(f"discrete state space: {Cd.nstates} states, dt = {Cd.dt}")

omega = np.logspace(-2, np.log10(np.pi / dt), 400)
exact = C(1j * omega)
disc = np.asarray(Cd(np.exp(1j * omega * dt))).ravel()
fig, (ax_mag, ax_ph) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
ax_mag.semilogx(omega, 20 * np.log10(np.abs(exact)), "k", lw=2.5, label="exact C(jω)")
ax_mag.semilogx(omega, 20 * np.log10(np.abs(disc)), "--", label="discretised")
ax_ph.semilogx(omega, np.degrees(np.angle(exact)), "k", lw=2.5)
ax_ph.semilogx(omega, np.degrees(np.angle(disc)), "--")
for ax in (ax_mag, ax_ph):
    ax.axvline(np.pi / dt, color="0.5", ls=":")
    ax.grid(True, which="both", alpha=0.3)
ax_mag.set_ylabel("|C| (dB)")
ax_ph.set_ylabel("arg C (deg)")
ax_ph.set_xlabel("ω (rad/s); dotted: Nyquist")
ax_mag.legend()
ax_mag.set_title(f"FOPID with N = 100, discretised at dt = {dt} s")
fig.tight_layout()
inside = omega <= 0.1 * np.pi / dt
print(f"largest relative error below a tenth of Nyquist: "
      f"{np.max(np.abs(disc[inside] / exact[inside] - 1)):.2e}")
