"""
The Mittag-Leffler function and fractional relaxation
=====================================================

The step response of :math:`1/(s^\\alpha + 1)` is
:math:`1 - E_\\alpha(-t^\\alpha)`, with :math:`E_\\alpha` the one-parameter
Mittag-Leffler function (:func:`fotf.mittag_leffler`). For :math:`\\alpha = 1` it
is the exponential; below one the relaxation starts faster and ends with a slow
algebraic tail :math:`t^{-\\alpha}/\\Gamma(1 - \\alpha)`.
"""

import matplotlib.pyplot as plt
import numpy as np

import fotf

t = np.linspace(0.0, 10.0, 501)
fig, ax = plt.subplots(figsize=(7, 4.5))
for alpha in (0.3, 0.5, 0.8, 1.0, 1.5):
    relax = np.real(fotf.mittag_leffler(-(t**alpha), alpha))
    ax.plot(t, relax, label=f"α = {alpha:g}")
    # the same curve from the exact step response of 1/(s^alpha + 1)
    y = fotf.step_response(fotf.fotf(f"1/(s^{alpha} + 1)"), t[1:], method="laplace").outputs
    print(f"alpha = {alpha}: max |1 - E - y| = {np.abs(1 - relax[1:] - y).max():.1e}")
ax.plot(t, np.exp(-t), "k:", lw=1, label="exp(-t)")
ax.set_xlabel("t")
ax.set_ylabel("E_α(-t^α)")
ax.set_title("Fractional relaxation E_α(-t^α)")
ax.grid(True, alpha=0.3)
ax.legend()
fig.tight_layout()
