"""Benchmarks of fotf time responses and of the streaming fractional operator.

Rows (see ``benchmarks/run.py`` for the format), all for N = 60 001 steps (60 s at
1 ms):

* step response of ``1/(s^0.5 + 1)`` by ``"flmm"`` and ``"laplace"``, error against
  the exact ``1 - erfcx(sqrt(t))``, speed-up against a direct ``O(N^2)``
  Grünwald–Letnikov loop written plainly in numpy (timed in the same run);
* a 3-channel PI^lambda D^mu loop around ``1/s`` with two streaming operators per
  channel (block interface inside a numba loop), against the direct full-memory
  loop in numba; error = largest difference of the two outputs.
"""

from __future__ import annotations

import time

import numba
import numpy as np
from run import best_of
from scipy.special import erfcx

import fotf
from fotf.operator import FractionalOperator
from fotf.weights import gl_weights

N = 60_001
H = 1e-3


def _direct_gl_step(t):
    """Plain O(N^2) Grünwald–Letnikov for D^0.5 y + y = 1 (what old tools do)."""
    n = t.size
    w = gl_weights(0.5, n) * H**-0.5
    wr = np.ascontiguousarray(w[:0:-1])  # wr[m] = w[n - 1 - m]
    y = np.zeros(n)
    lead = w[0] + 1.0
    for k in range(n):
        # sum_{j=1}^{k} w_j y_{k-j} = sum_{i<k} w_{k-i} y_i
        hist = np.dot(wr[n - 1 - k : n - 1], y[:k])
        y[k] = (1.0 - hist) / lead
    return y


# ------------------------------------------------------------------ closed loop
KP, KI, KD, LAM, MU = 2.0, 1.0, 0.3, 0.7, 0.5
REF = np.array([1.0, 0.5, -1.0])


@numba.njit(cache=True)
def _loop_block(FI, FD, wI, wD, eb, zb, y, r, e0, out):  # pragma: no cover - compiled
    B, C = eb.shape
    for i in range(B):
        for c in range(C):
            e = r[c] - y[c]
            eb[i, c] = e
            zb[i, c] = e - e0[c]  # Caputo: D^mu acts on e - e(0)
            sI = FI[i, c]
            sD = FD[i, c]
            for j in range(i + 1):
                sI += wI[j] * eb[i - j, c]
                sD += wD[j] * zb[i - j, c]
            out[i, c] = y[c]
            y[c] += H * (KP * e + KI * sI + KD * sD)


def _fast_loop(n, block=64):
    opI = FractionalOperator(-LAM, H, shape=(3,), block=block)
    opD = FractionalOperator(MU, H, shape=(3,), block=block)
    opI.reserve(n)
    opD.reserve(n)
    B = opI.block
    wI, wD = opI.weights[:B].copy(), opD.weights[:B].copy()
    y = np.zeros(3)
    e0 = REF - y
    nb = n // B
    out = np.empty((nb * B, 3))
    eb, zb = np.empty((B, 3)), np.empty((B, 3))
    for b in range(nb):  # far field by FFT at block boundaries, near field compiled
        _loop_block(opI.far_field(), opD.far_field(), wI, wD, eb, zb, y, REF, e0,
                    out[b * B : (b + 1) * B])
        opI.commit_block(eb)
        opD.commit_block(eb)
    return out


@numba.njit(cache=True)
def _direct_loop_kernel(wI, wD, n, r):  # pragma: no cover - compiled
    C = r.size
    e = np.zeros((n, C))
    out = np.zeros((n, C))
    y = np.zeros(C)
    e0 = r - y
    for k in range(n):
        for c in range(C):
            ek = r[c] - y[c]
            e[k, c] = ek
            sI = 0.0
            sD = 0.0
            for j in range(k + 1):
                sI += wI[j] * e[k - j, c]
                sD += wD[j] * (e[k - j, c] - e0[c])
            out[k, c] = y[c]
            y[c] += H * (KP * ek + KI * sI + KD * sD)
    return out


def _direct_loop(n):
    wI = gl_weights(-LAM, n) * H**LAM
    wD = gl_weights(MU, n) * H**-MU
    return _direct_loop_kernel(wI, wD, n, REF)


def run():
    """Rows ``(name, seconds, baseline_seconds, ratio, error, target)``."""
    rows = []
    G = fotf.FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
    t = H * np.arange(N)
    exact = 1.0 - erfcx(np.sqrt(t))
    t0 = time.perf_counter()
    y_gl = _direct_gl_step(t)
    base = time.perf_counter() - t0
    rows.append((f"direct O(N^2) GL loop (numpy), N={N}", base, None, None,
                 float(np.max(np.abs(y_gl - exact))), ""))
    sec, r = best_of(lambda: fotf.step_response(G, t, method="flmm"))
    rows.append((f"step 1/(s^0.5+1) flmm (BDF3), N={N}", sec, base, base / sec,
                 float(np.max(np.abs(r.outputs - exact))), "seconds <= 0.1, error <= 1e-8"))
    sec, r = best_of(lambda: fotf.step_response(G, t, method="laplace"))
    err = float(np.max(np.abs(r.outputs - exact)))
    rows.append((f"step 1/(s^0.5+1) laplace, N={N}", sec, base, base / sec, err,
                 "seconds <= 0.2"))

    n = N - 1
    _fast_loop(640)
    _direct_loop(640)  # compile both
    sec, fast = best_of(lambda: _fast_loop(n, block=128))
    t0 = time.perf_counter()
    slow = _direct_loop(n)
    base = time.perf_counter() - t0
    diff = float(np.max(np.abs(fast - slow[: fast.shape[0]])))
    rows.append((f"PI^{LAM}D^{MU} loop, 3 ch x 2 operators, {n} steps", sec, base,
                 base / sec, diff, "seconds <= 0.15, ratio >= 10, error <= 1e-10"))
    return rows
