"""Every compiled function of uam is cached on disk and takes at most ten parameters."""

import importlib
import inspect
import pkgutil

import numba
from numba.core.caching import NullCache

import uam


def _dispatchers():
    names = [m.name for m in pkgutil.walk_packages(uam.__path__, "uam.")]
    found = {}
    for name in names:
        module = importlib.import_module(name)
        for attr, obj in vars(module).items():
            if isinstance(obj, numba.core.registry.CPUDispatcher) and obj.__module__ == name:
                found[f"{name}.{attr}"] = obj
    return found


def test_the_simulation_core_is_found():
    found = _dispatchers()
    for name in ("uam.closed_loop.run_block", "uam.solvers.rk_step", "uam.control_law.rhs",
                 "uam.fractional_memory.implicit_step", "uam.realisations.stage_value",
                 "uam._kinematics_generated.fkine_jacobian_nb"):
        assert name in found


def test_every_compiled_function_is_cached():
    # cache=True everywhere: a new process loads the kernels instead of compiling them
    uncached = [name for name, d in _dispatchers().items() if isinstance(d._cache, NullCache)]
    assert uncached == []


def test_no_compiled_function_takes_more_than_ten_parameters():
    wide = {name: len(inspect.signature(d.py_func).parameters)
            for name, d in _dispatchers().items()}
    assert {name: n for name, n in wide.items() if n > 10} == {}
