"""Package-wide defaults: one dictionary, read through :func:`get_default`.

Modelled on ``control.config``: every tunable default has a dotted name
(``"approx.band"``), functions take ``None`` for "use the default", and the
precedence is explicit argument > :data:`defaults` > the built-in value.
Nothing else in the package keeps global state.
"""

from __future__ import annotations

import copy
from typing import Any

_BUILTIN: dict[str, Any] = {
    # frequency analysis
    "freq.omega_limits": (1e-4, 1e4),
    "freq.omega_num": 2000,
    "freq.rtol": 1e-10,
    # stability (Matignon)
    "stability.commensurate_tol": 1e-6,
    "stability.max_degree": 2000,
    # approximations
    "approx.method": "oustaloup",
    "approx.band": (1e-3, 1e3),
    "approx.order": 5,
}

defaults: dict[str, Any] = copy.deepcopy(_BUILTIN)


def get_default(name: str, value: Any = None) -> Any:
    """Return ``value`` if it is not ``None``, else the default called ``name``.

    Parameters
    ----------
    name : str
        Dotted name of the default, e.g. ``"approx.order"``.
    value : object, optional
        An explicit value; it wins over the default.

    Returns
    -------
    object
        The value to use.

    Examples
    --------
    >>> from fotf.config import get_default
    >>> get_default("approx.order")
    5
    >>> get_default("approx.order", 7)
    7
    """
    if value is not None:
        return value
    if name not in defaults:
        raise KeyError(f"unknown default {name!r}; known: {sorted(defaults)}")
    return defaults[name]


def set_defaults(**kwargs: Any) -> None:
    """Set defaults; keyword names use ``__`` for the dot (``approx__order=7``).

    Parameters
    ----------
    **kwargs
        ``section__key=value`` pairs; unknown names raise ``KeyError``.

    Examples
    --------
    >>> from fotf.config import set_defaults, get_default, reset_defaults
    >>> set_defaults(approx__order=7)
    >>> get_default("approx.order")
    7
    >>> reset_defaults()
    """
    for key, value in kwargs.items():
        name = key.replace("__", ".")
        if name not in _BUILTIN:
            raise KeyError(f"unknown default {name!r}; known: {sorted(_BUILTIN)}")
        defaults[name] = value


def register_default(name: str, value: Any) -> None:
    """Add a default for a module of this package (called at import time).

    Parameters
    ----------
    name : str
        Dotted name, ``"module.key"``.
    value : object
        Built-in value.

    Examples
    --------
    >>> from fotf.config import register_default, get_default
    >>> register_default("example.answer", 42)
    >>> get_default("example.answer")
    42
    """
    _BUILTIN.setdefault(name, copy.deepcopy(value))
    defaults.setdefault(name, copy.deepcopy(value))


def reset_defaults() -> None:
    """Restore every default to its built-in value.

    Examples
    --------
    >>> from fotf.config import reset_defaults
    >>> reset_defaults()
    """
    defaults.clear()
    defaults.update(copy.deepcopy(_BUILTIN))
