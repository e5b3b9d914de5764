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
def stage_value(ch, b, e, y, base, dy, F, dblk, dstage, out):  # pragma: no cover
    """Values of a channel of member `b` at a stage, 3 axes, into `out` (3,).

    `e` holds the three errors. Writes the derivatives of the channel's solver
    states (from ``y[base:]``, axis after axis) into `dy`; `F` holds the
    channel's exact fractional terms (3,), `dblk` the Derivative-block memory
    (2, 3) and `dstage` the stage's ``1 / (t - T_prev)``. The three axes are one
    call so that the channel's arrays are taken out of their structure once per
    stage (each binding of an array costs a reference count).
    """
    kind = ch.kind
    if kind == LTI:
        lti.stage(ch, b, e, y, base, dy, out)
    elif kind == DERIVATIVE_BLOCK:
        derivative_block.stage(ch, b, e, y, base, dy, dblk, dstage, out)
    elif kind == HELD_QUOTIENT:
        held_quotient.stage(ch, b, e, y, base, dy, dblk, out)
    else:
        exact_operator.stage(F, out)


@numba.njit(cache=True, inline="always")
def major_update(ch, b, e, y, base, dt_prev, work):  # pragma: no cover - compiled
    """Update of a channel's memory at a major step, 3 axes (``dt_prev = 0`` at the start)."""
    kind = ch.kind
    if kind == DERIVATIVE_BLOCK or kind == HELD_QUOTIENT:
        derivative_block.major(ch, b, e, y, base, dt_prev, work.dblk, work.chv[0])


def has_memory(kind: int) -> bool:
    """Whether channels of `kind` need :func:`major_update`."""
    return kind in (DERIVATIVE_BLOCK, HELD_QUOTIENT)
