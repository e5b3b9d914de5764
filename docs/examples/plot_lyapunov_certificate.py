r"""
Verified stability certificate of the paper's FOPID loop
========================================================

The paper's FOPID closes each error axis through a commensurate-order loop of
order :math:`q = 0.1`; its characteristic polynomial in :math:`w = s^q` has degree
11, so the loop is the pseudo-state system :math:`D^q x = A x` with 11 states.
:func:`analysis.lyapunov.certify` proves it stable (exact Matignon) and returns an
LMI certificate checked with exact arithmetic. But :math:`A` has an eigenvalue with
positive real part, so no quadratic function :math:`x^\top P x` can decrease along
every solution: the figure shows :math:`x^\top P x` rising at first, for
:math:`P = I` and for the real part of the certificate :math:`X`.
"""

# %%
# Certify the closed loop
# -----------------------
# ``print`` shows the verdict, the route and each check behind it.
import matplotlib.pyplot as plt
import numpy as np
import scipy.linalg

from analysis.lyapunov import certify, pseudo_state_response
from analysis.paper_runs import paper_loop

cert = certify(loop=paper_loop("fopid").L)
print(cert)

# %%
# A quadratic function along solutions
# ------------------------------------
# Each solution starts where :math:`x^\top P x` grows fastest: the top
# generalised eigenvector of :math:`(A^\top P + P A, P)`, scaled to
# :math:`x(0)^\top P x(0) = 1`.
A, q = cert.A, cert.q
t = np.geomspace(1e-12, 1e2, 200)
fig, ax = plt.subplots(figsize=(6.4, 4.0))
for label, P in [("$P = I$", np.eye(A.shape[0])),
                 (r"$P = \mathrm{Re}\,X$ (LMI)", cert.lmi.X.real)]:
    w, V = scipy.linalg.eigh(A.T @ P + P @ A, P)
    x0 = V[:, np.argmax(w)]
    x0 /= np.sqrt(x0 @ P @ x0)
    v = pseudo_state_response(A, q, x0, t).quadratic(P)
    ax.semilogx(t, v, label=label)
ax.axhline(1.0, color="k", lw=0.6, ls=":")
ax.set_xlabel("$t$ [s]")
ax.set_ylabel(r"$x(t)^\top P\, x(t)$")
ax.set_title(rf"$D^{{{q:g}}} x = A x$: stable, yet $x^\top P x$ rises first")
ax.legend()
fig.tight_layout()
