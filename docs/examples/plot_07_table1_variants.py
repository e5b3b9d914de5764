"""
The paper's Table 1 under each variant
======================================

The paper does not say how it discretised its controllers, so
:data:`uam.paper.VARIANTS` states the choices explicitly (exact fractional
operators, a Simulink-like fixed-step run with Oustaloup filters, ...).
:func:`uam.paper.table1` simulates the scenario under each and compares the ISE
per axis with the paper's Table 1. None reproduces the paper's per-axis spread;
see the reproducibility page for why.
"""

import matplotlib.pyplot as plt
import numpy as np

from uam import paper

results = {name: paper.table1(name) for name in paper.VARIANTS}
for name, res in results.items():
    print(f"{name}: {paper.VARIANTS[name].summary}")
    print(res.to_markdown(), end="\n\n")

fig, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
labels = ["paper", *results]
x = np.arange(3)
width = 0.8 / len(labels)
for ax, key in zip(axs, ("pid", "fopid"), strict=True):
    rows = [getattr(paper.TABLE1, key)] + [getattr(r, key) for r in results.values()]
    for k, (label, values) in enumerate(zip(labels, rows, strict=True)):
        ax.bar(x + k * width, values, width, label=label)
    ax.set_xticks(x + 0.4 - width / 2, ["x", "y", "z"])
    ax.set_title(f"{key.upper()}: ISE per axis")
    ax.grid(True, axis="y", alpha=0.3)
axs[0].set_ylabel("ISE (m² s)")
axs[1].legend(fontsize=8)
fig.tight_layout()
