"""Benchmarks of the Matignon stability test at high degree in ``w = s^q``.

Rows (see ``benchmarks/run.py`` for the format):

* the roots of the sparse polynomial ``w^n + 0.5 w^m + 1`` from orders ``sqrt(2)``
  and ``1`` approximated within ``1e-6`` (``n = 1393``, ``m = 985``) by Aberth's
  iteration (``fotf.stability`` above degree 64), against numpy's companion-matrix
  eigenvalues (``np.roots``) timed in the same run; error = largest distance from a
  companion root to the nearest Aberth root, relative to its modulus;
* the whole ``FOTF.stability()`` call for that system (informational).
"""

from __future__ import annotations

import importlib
import math

import numpy as np
from run import best_of

from fotf import FOTF

_stab = importlib.import_module("fotf.stability")


def run() -> list[tuple]:
    """Time Aberth against np.roots at degree 1393; the stability call."""
    coef = np.array([1.0, 0.5, 1.0])
    powers = np.array([0, 985, 1393])
    t_aberth, roots = best_of(lambda: _stab._roots(coef, powers, "bench"))
    dense = np.zeros(1394)
    dense[1393 - powers] = coef
    t_dense, ref = best_of(lambda: np.roots(dense), repeat=1)
    err = float(np.max(np.min(np.abs(ref[:, None] - roots[None, :]), axis=1) / np.abs(ref)))
    G = FOTF([1.0], [0.0], [1.0, 0.5, 1.0], [math.sqrt(2), 1.0, 0.0])
    t_stab, _ = best_of(G.stability, repeat=1)
    return [
        (
            "roots, degree 1393 (Aberth vs np.roots)",
            t_aberth,
            t_dense,
            t_dense / t_aberth,
            err,
            "ratio >= 5, error <= 1e-9",
        ),
        ("FOTF.stability(), orders sqrt(2), 1, 0", t_stab, None, None, None, ""),
    ]


if __name__ == "__main__":
    for row in run():
        print(row)
