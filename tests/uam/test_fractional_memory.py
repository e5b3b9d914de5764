"""The exact fractional memory: product weights and the FFT far field."""

import math

import mpmath as mp
import numpy as np

from uam import fractional_memory as fm


def test_product_weights_exact_for_ramp_and_step():
    dt = 0.01
    for alpha in (-1.0, -0.3, 0.0, 0.4, 0.8):
        w, v = fm.product_weights(alpha, 200, dt)
        n = np.arange(200)
        # e(t) = t: slope 1 everywhere; interval average of D^alpha t
        ramp = np.cumsum(w)
        exact = ((n + 1.0) ** (2 - alpha) - n ** (2.0 - alpha)) * dt ** (1 - alpha) / math.gamma(
            3 - alpha)
        np.testing.assert_allclose(ramp, exact, rtol=1e-12)
        # e(t) = H(t): average of t^-alpha / Gamma(1 - alpha), by mpmath
        for k in (0, 3, 50):
            # t = (k + s^5) dt removes the endpoint singularity for mpmath
            ref = mp.quad(lambda s, a=alpha, k=k: 5 * s**4 * ((k + s**5) * dt) ** (-a)
                          / mp.gamma(1 - a), [0, 1])
            assert abs(v[k] - float(ref)) <= 1e-11 * abs(float(ref))


def test_far_field_equals_direct_convolution():
    rng = np.random.default_rng(1)
    B, N, block = 2, 8 * 16, 16
    w = {name: rng.standard_normal((B, 2 * N)) for name in ("kI", "jI", "kD", "jD")}
    sig, jI, jD = (rng.standard_normal((B, 3, N)) for _ in range(3))
    farI, farD = np.zeros((B, 3, N)), np.zeros((B, 3, N))
    mem = fm.Memory(w["kI"], w["jI"], w["kD"], w["jD"], sig, jI, jD, farI, farD,
                    np.zeros((B, 3)), np.zeros((B, 2, 3)))
    ff = fm.FarField(mem, block)
    for k in range(1, N // block):
        ff.update(k)
    for n in range(N):
        n0 = (n // block) * block
        ref = (np.einsum("bm,bim->bi", w["kI"][:, n - np.arange(n0)], sig[:, :, :n0])
               + np.einsum("bm,bim->bi", w["jI"][:, n - np.arange(n0)], jI[:, :, :n0]))
        np.testing.assert_allclose(farI[:, :, n], ref, atol=1e-11)
