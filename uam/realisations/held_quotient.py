r"""A difference quotient of the last major step, held through the solver stages.

``(u_n - u_n-1) / (t_n - t_n-1)`` of a linear filter's output, computed at the major
step and used unchanged by every stage of the step. Not what Simulink's
``Derivative`` block does (:mod:`uam.realisations.derivative_block`); kept to show how
much the block's stage rule matters. PID ``derivative="held-quotient"``, FOPID
``realisation="held-quotient"``. It shares the block's major-step update.
"""

from __future__ import annotations

from typing import Any

import numba

from . import derivative_block, lti

#: channel kind (see :mod:`uam.realisations`)
KIND = 3


def pid(c: Any) -> dict[str, Any]:
    """PID ``"held-quotient"``: the held quotient of ``e``."""
    return dict(derivative_block.pid(c), d_kind=KIND)


def fopid(c: Any) -> dict[str, Any]:
    """FOPID ``"held-quotient"``: the held quotient of ``Oust(s^(mu-1)) e``."""
    return dict(derivative_block.fopid(c), d_kind=KIND)


major = derivative_block.major


@numba.njit(cache=True, inline="always")
def stage(S, e, y, base, dy, memory):  # pragma: no cover - compiled
    """The major step's quotients, 3 axes (the filters' states still advance)."""
    lti.stage(S, e, y, base, dy)
    return memory[0, 0], memory[0, 1], memory[0, 2]
