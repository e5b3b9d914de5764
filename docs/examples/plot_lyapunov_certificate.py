"""
Verified stability certificate of the paper's FOPID loop
========================================================

The paper's FOPID closes each error axis through a commensurate-order loop of
order ``q = 0.1``; its characteristic polynomial in ``w = s^q`` has degree 11, so
the loop is the pseudo-state system ``D^q x = A x`` with 11 states.
:func:`analysis.lyapunov.certify` proves it stable (exact Matignon) and returns an
LMI certificate checked with exact arithmetic. But ``A`` has an eigenvalue with
positive real part, so no quadratic function ``x^T P x`` can decrease along every
solution: the figure shows ``x^T P x`` rising at first, for ``P = I`` and for
the real part of the certificate ``X``.
"""

# %%
# Certify the closed loop
# -----------------------
import matplotlib.pyplot as plt
import numpy as np
import scipy.linalg

from analysis import axis_loop
from analysis.lyapunov import certify, pseudo_state_response

cert = certify(loop=axis_loop("fopid"))
print(cert)

# %%
# ``x^T P x`` along solutions that start where it grows fastest
# -------------------------------------------------------------
A, q = cert.A, cert.q
t = np.geomspace(1e-12, 1e2, 200)
fig, ax = plt.subplots(figsize=(6.4, 4.0))
for label, P in [("P = I", np.eye(A.shape[0])), ("P = Re X", cert.lmi.X.real)]:
    w, V = scipy.linalg.eigh(A.T @ P + P @ A, P)
    x0 = V[:, np.argmax(w)]
    x0 /= np.sqrt(x0 @ P @ x0)
    ax.semilogx(t, pseudo_state_response(A, q, x0, t).quadratic(P), label=label)
ax.axhline(1.0, color="k", lw=0.6, ls=":")
ax.set_xlabel("t [s]")
ax.set_ylabel("x(t)^T P x(t)")
ax.set_title(f"D^{q:g} x = A x: stable, yet x^T P x rises first")
ax.legend()
fig.tight_layout()
