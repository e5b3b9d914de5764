"""uam/dynamics/_generated.py: the generator's output, its numba twins, and energy conservation.

All three are slow: the derivation (Kane's method, about 40 s of CPU) and the first
compilation of the numba kernels (tens of seconds, then cached on disk by numba).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from uam.dynamics import DynamicParams, DynamicUAM

pytestmark = pytest.mark.slow


def test_generated_module_is_the_generators_output():
    import uam.dynamics.derivation as derivation

    path = Path(derivation.__file__).parent / derivation.GENERATED_MODULE
    assert path.read_text(encoding="utf-8") == derivation.module_source(), (
        "regenerate with: python -c 'import uam.dynamics.derivation as d; "
        "d.write_generated_module()'"
    )


def test_numba_kernels_are_the_python_functions_compiled():
    model = DynamicUAM(DynamicParams(payload=0.15))
    k = model.compiled_kernels()
    rng = np.random.default_rng(11)
    for _ in range(5):
        q, qd = rng.uniform(-1, 1, 9), rng.normal(size=9)
        M, b, B, e, h = np.empty((9, 9)), np.empty(9), np.empty((9, 7)), np.empty(2), np.empty(3)
        k.mass_matrix(q, k.p, M)
        k.bias(q, qd, k.p, b)
        k.input_map(q, k.p, B)
        k.energy(q, qd, k.p, e)
        k.end_effector(q, k.p, h)
        # the same arithmetic, compiled: equal up to LLVM's reassociation
        np.testing.assert_allclose(M, model.mass_matrix(q), rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(b, model.bias(q, qd), rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(B, model.input_map(q), rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(e, [model.kinetic_energy(q, qd), model.potential_energy(q)],
                                   rtol=1e-13)
        np.testing.assert_allclose(h, model.end_effector(q), rtol=1e-14, atol=1e-15)


def test_kernels_parameter_vector_is_a_writable_copy():
    # the type the compiled loop passes (numba compiles a kernel once per argument
    # type: a read-only p compiled the mass matrix and the bias a second time)
    model = DynamicUAM(DynamicParams(payload=0.1))
    p = model.compiled_kernels().p
    assert p.flags.writeable and p.flags.c_contiguous
    np.testing.assert_array_equal(p, model.params.as_array())
    p[:] = 0.0
    np.testing.assert_array_equal(model.compiled_kernels().p, model.params.as_array())


def _free_flight(model: DynamicUAM, bias_scale: float, tol: float):
    """No inputs, no damping: 10 s of ballistic flight, the arm and the vehicle tumbling."""
    k = model.compiled_kernels()
    M, b = np.empty((9, 9)), np.empty(9)
    scale = np.ones(9)
    scale[6:] = bias_scale

    def rhs(t, s):
        k.mass_matrix(s[:9], k.p, M)
        k.bias(s[:9], s[9:], k.p, b)
        return np.concatenate([s[9:], np.linalg.solve(M, -b * scale)])

    q0 = model.q_home
    q0[3:6] = (0.1, -0.1, 0.3)
    # thrown up at 49 m/s: back at the start height after 10 s; joints spinning
    qd0 = np.array([0.5, -0.3, 5 * model.params.g, 0.3, -0.2, 0.5, 1.5, -2.0, 2.5])
    sol = solve_ivp(rhs, (0.0, 10.0), np.concatenate([q0, qd0]), method="DOP853",
                    rtol=tol, atol=tol, t_eval=np.linspace(0.0, 10.0, 201))
    assert sol.success, sol.message
    energy = np.array([model.energy(s[:9], s[9:]) for s in sol.y.T])
    return sol, energy - model.energy(q0, qd0)


def test_energy_is_conserved_in_free_flight():
    # Hairer, Norsett and Wanner's DOP853 (order 8) at tolerance 1e-12: the drift of
    # E = T + V over 10 s (about 8000 evaluations, E about 2076 J) was 2.7e-12 J
    model = DynamicUAM()
    sol, drift = _free_flight(model, 1.0, 1e-12)
    assert np.abs(drift).max() < 1e-10
    # the run is not trivial: the vehicle tilts by tenths of a radian, the joints turn
    assert np.abs(sol.y[3:5]).max() > 0.3
    assert np.abs(sol.y[6:9, -1] - sol.y[6:9, 0]).max() > 5.0
    # and the check can fail: a bias off by 1e-6 on the joints breaks conservation
    _, wrong = _free_flight(model, 1.0 + 1e-6, 1e-12)
    assert np.abs(wrong).max() > 1e3 * np.abs(drift).max()
