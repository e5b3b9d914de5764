r"""The exact Caputo operators ``D^-lam e`` and ``D^mu e`` on the step grid.

The channel has no solver states: its value on ``[t_n, t_n+1]`` is the interval
average of the operator applied to the piecewise-linear error plus its jumps,
computed by :mod:`uam.fractional_memory` (product weights, near and far field, the
implicit slope iteration) and handed to the stages in ``F``. FOPID
``realisation="exact"``.
"""

from __future__ import annotations

from typing import Any

import numba

from . import lti

#: channel kind (see :mod:`uam.realisations`)
KIND = 2


def fopid(c: Any) -> dict[str, Any]:
    """FOPID ``"exact"``: both channels exact, orders ``-lam`` and ``mu``."""
    return dict(i_kind=KIND, d_kind=KIND, i_filter=lti.ZERO, d_filter=lti.ZERO)


@numba.njit(cache=True, inline="always")
def stage(F):  # pragma: no cover - compiled
    """The channel's fractional terms of the step (`F`: a tuple of 3 floats)."""
    return F
