"""
ISE tuning of the FOPID's orders at the paper's gains
=====================================================

The paper fixes the PID gains ``kp = 3``, ``ki = 0.1``, ``kd = 1`` and then picks the
fractional orders ``lam = 0.1``, ``mu = 0.8``. Here we sweep the ISE of the exact
per-axis loop over a ``(lam, mu)`` grid (Parseval, a few milliseconds per point),
then let :func:`analysis.tune` find the ISE-optimal orders with the gains fixed.
"""

# %%
# A coarse (lam, mu) map
# ----------------------
# :func:`analysis.studies.lambda_mu_study` sweeps :func:`analysis.objective` over the
# grid with :func:`analysis.sweep` and returns the table and the ISE matrix.
import matplotlib.pyplot as plt
import numpy as np

from analysis import tune
from analysis.studies import lambda_mu_plot, lambda_mu_study
from analysis.tuning import DEFAULT_BOUNDS

study = lambda_mu_study(lam=np.linspace(0.05, 1.0, 12),
                        mu=np.linspace(0.1, 1.0, 10), progress=False)
print(study.table.head())

# %%
# The orders that minimise the ISE
# --------------------------------
# The gains are fixed by equal bounds; only ``lam`` and ``mu`` are searched. The
# settings are those of the case "FOPID orders at the paper's gains, exact loop" of
# :func:`analysis.studies.paper_tuning_study`, so the orders printed here are the ones
# in the tuning table of the docs and of ``fopid-uam report --studies``.
paper_gains = {"kp": (3, 3), "ki": (0.1, 0.1), "kd": (1, 1)}
res = tune("fopid", variant="exact", bounds=paper_gains,
           maxiter=15, popsize=8, seed=0, progress=False)
print(f"tuned: lam = {res.params['lam']:.3g}, mu = {res.params['mu']:.3g}")
print(f"ISE {res.value:.4f} against {res.paper_value:.4f} at the paper's orders "
      f"({len(res.history)} points evaluated)")
box = DEFAULT_BOUNDS
on_bound = [n for n in ("lam", "mu")
            if min(abs(res.params[n] - b) for b in box[n]) < 1e-3]
print("on a bound of the search box:", ", ".join(on_bound) or "none")

# %%
# The map, the paper's choice (star), the grid optimum (dot) and the tuned orders
fig, ax = plt.subplots(figsize=(7, 5))
lambda_mu_plot(study, ax=ax)
ax.plot(res.params["lam"], res.params["mu"], "wX", ms=11, mec="k",
        label=f"tuned: ISE {res.value:.4f}")
ax.legend(loc="lower left", fontsize=8)
plt.show()
