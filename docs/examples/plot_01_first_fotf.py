"""
A first fractional transfer function: Bode plot and margins
===========================================================

The loop :math:`L(s) = \\dfrac{5}{s\\,(s^{0.5} + 1)(0.1 s + 1)}` has a half-order
lag between an integrator and a first-order roll-off. :func:`fotf.fotf` parses it,
:func:`fotf.stability_margins` computes the margins on the exact response
:math:`L(j\\omega)` (no rational approximation), and :func:`fotf.bode_plot` draws
them with python-control's ``display_margins``; the report's
:func:`analysis.loopplots.margin_bode_plot` labels each mark beside it.
"""

import fotf
from analysis import loop_report, margin_bode_plot

L = fotf.fotf("5/(s*(s^0.5 + 1)*(0.1*s + 1))", name="L")
print(L)

gm, pm, sm, wpc, wgc, wms = fotf.stability_margins(L)
print(f"gain margin {gm:.3f} at {wpc:.3f} rad/s, phase margin {pm:.2f} deg at {wgc:.3f} rad/s")

# %%
# The closed loop is stable by Matignon's test on the commensurate order 0.5:
print(L.feedback(1).stability().reason)

# %%
# python-control's Bode plot of the exact response, margins from fotf:
cplt = fotf.bode_plot(L, display_margins=True, dB=True)

# %%
# The Bode plot with the gain crossover, the phase margin, the phase crossover and
# the gain margin marked (all from the exact margins above):
cplt = margin_bode_plot(loop_report(L, "L"))
# sphinx_gallery_thumbnail_number = 2
