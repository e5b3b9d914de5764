r"""Controller realisations: how the integral and derivative actions are computed.

Every realisation is a pair of *channels* (integral, derivative), each of a
*kind* with its own module:

=====================  ======  ===================================================
module                 kind    channel
=====================  ======  ===================================================
:mod:`.lti`            0       a linear filter, states integrated by the solver
:mod:`.derivative_block` 1     a filter followed by a Simulink Derivative block
:mod:`.exact_operator` 2       the exact Caputo operator on the grid
:mod:`.held_quotient`  3       a filter followed by a held difference quotient
=====================  ======  ===================================================

A controller realisation is a builder ``f(controller) -> dict`` that picks the
kinds and filters of both channels (and may rescale the gains), named in
:data:`PID` or :data:`FOPID` below. **This module is the one place where a
realisation is registered**: add the builder to :data:`PID` / :data:`FOPID` and,
for a new channel kind, a branch to :func:`stage_value` and :func:`major_update`.
:mod:`.filtered_fractional` (the FOPID ``"filtered-oustaloup"``) is an example
that needs only its builder.
"""

from __future__ import annotations

import numba

from . import derivative_block, exact_operator, filtered_fractional, held_quotient, lti

LTI = lti.KIND
DERIVATIVE_BLOCK = derivative_block.KIND
EXACT = exact_operator.KIND
HELD_QUOTIENT = held_quotient.KIND

#: PID derivative realisations, name -> builder
PID = {
    "ideal": lti.pid_ideal,
    "filtered": lti.pid_filtered,
    "simulink": derivative_block.pid,
    "held-quotient": held_quotient.pid,
}

#: FOPID operator realisations, name -> builder
FOPID = {
    "exact": exact_operator.fopid,
    "oustaloup": lti.fopid_oustaloup,
    "simulink": derivative_block.fopid,
    "held-quotient": held_quotient.fopid,
    "filtered-oustaloup": filtered_fractional.fopid,
}


@numba.njit(cache=True, inline="always")
def stage_value(kind, S, e, y, base, dy, F, work, dstage):  # pragma: no cover
    """Values of a channel at a stage, 3 axes, as a tuple of three floats.

    `kind` and `S` (the member's system matrix ``[[A, B], [C, D]]``) describe
    the channel, `e` holds the three errors (a tuple). Writes the derivatives of
    the channel's solver states (from ``y[base:]``, axis after axis) into `dy`;
    `F` holds the channel's exact fractional terms (a tuple), ``work.dblk`` the
    Derivative-block memory (2, 3) and `dstage` the stage's ``1 / (t - T_prev)``.
    Scalars travel as tuples of floats: each array argument of a compiled call
    costs a reference count, and this runs twice per solver stage.
    """
    if kind == LTI:
        return lti.stage(S, e, y, base, dy)
    if kind == DERIVATIVE_BLOCK:
        return derivative_block.stage(S, e, y, base, dy, work.dblk, dstage)
    if kind == HELD_QUOTIENT:
        return held_quotient.stage(S, e, y, base, dy, work.dblk)
    return exact_operator.stage(F)


@numba.njit(cache=True, inline="always")
def major_update(kind, S, e, y, base, dt_prev, work):  # pragma: no cover - compiled
    """Update of a channel's memory at a major step, 3 axes (``dt_prev = 0`` at the start)."""
    if kind == DERIVATIVE_BLOCK or kind == HELD_QUOTIENT:
        derivative_block.major(S, e, y, base, dt_prev, work.dblk)
