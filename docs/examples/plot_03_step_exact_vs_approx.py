"""
Exact and approximated step responses
=====================================

The step response of :math:`G(s) = 1/(s^{1.5} + 0.5 s^{0.5} + 1)` computed three
ways: the numerical inverse Laplace transform (``method="laplace"``, exact to
about 1e-14), Lubich's fractional BDF convolution (``method="flmm"``) and an
Oustaloup approximation simulated by python-control (``method="approx"``). The
approximation is accurate only while the response's time scale lies inside its
band.
"""

import matplotlib.pyplot as plt
import numpy as np

import fotf

G = fotf.fotf("1/(s^1.5 + 0.5*s^0.5 + 1)")
t = np.linspace(0, 30, 1501)
exact = fotf.step_response(G, t, method="laplace").outputs
flmm = fotf.step_response(G, t, method="flmm").outputs
fig, (ax, ax_err) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
ax.plot(t, exact, "k", lw=2.5, label="exact (laplace)")
ax.plot(t, flmm, "--", label="flmm, h = 0.02")
ax_err.semilogy(t[1:], np.abs(flmm - exact)[1:], "--", label="flmm")
for band in ((1e-2, 1e2), (1e-1, 1e1)):
    opts = {"method": "oustaloup", "band": band, "order": 5}
    y = fotf.step_response(G, t, method="approx", approx_options=opts).outputs
    ax.plot(t, y, label=f"Oustaloup {band}")
    ax_err.semilogy(t[1:], np.abs(y - exact)[1:] + 1e-17, label=f"Oustaloup {band}")
    print(f"Oustaloup {band}: max error {np.abs(y - exact).max():.2e}")
print(f"flmm: max error {np.abs(flmm - exact).max():.2e}")
ax.set_ylabel("y(t)")
ax_err.set_ylabel("|error|")
ax_err.set_xlabel("t (s)")
for a in (ax, ax_err):
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
ax.set_title("Step response of 1/(s^1.5 + 0.5 s^0.5 + 1)")
fig.tight_layout()
