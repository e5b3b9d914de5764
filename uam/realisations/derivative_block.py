r"""The Simulink ``Derivative`` block behind a linear filter, as documented.

MathWorks, "Derivative" (Simulink / Continuous),
https://www.mathworks.com/help/simulink/slref/derivative.html: at every
evaluation time ``t``, major or minor, the output is
``y(t) = (u(t) - u(T_prev)) / (t - T_prev)`` with ``T_prev`` the time of the last
major step; the initial output is 0. At the major step ``t_n`` that is
``(u_n - u_n-1) / (t_n - t_n-1)``; at the stage ``t_n + c h`` of a Runge–Kutta
step ``(u_stage - u_n) / (c h)``, ``u_stage`` the block input computed from that
stage's state (a stage at ``t = T_prev`` uses the major-step value).

Used by the PID's ``"simulink"`` derivative (the block on ``e``) and the FOPID's
``"simulink"`` realisation (the block on ``Oust(s^(mu-1)) e``, the FOMCON block
diagram). State: per axis, the major step's output and ``u(T_prev)``
(``memory[0]``, ``memory[1]``). Compiled part: :func:`major` (update at a major
step) and :func:`stage` (output at a stage).
"""

from __future__ import annotations

from typing import Any

import numba

from . import lti

#: channel kind (see :mod:`uam.realisations`)
KIND = 1


def pid(c: Any) -> dict[str, Any]:
    """PID ``"simulink"``: a Derivative block on ``e``."""
    return dict(i_kind=lti.KIND, d_kind=KIND, i_filter=lti.INTEGRATOR, d_filter=lti.IDENTITY)


def fopid(c: Any) -> dict[str, Any]:
    """FOPID ``"simulink"``: ``ki Oust(s^-lam) + kd d/dt[Oust(s^(mu-1))]``."""
    return dict(i_kind=lti.KIND, d_kind=KIND,
                i_filter=lti.oustaloup_filter(-c.lam, c.band, c.order),
                d_filter=lti.oustaloup_filter(c.mu - 1.0, c.band, c.order))


@numba.njit(cache=True, inline="always")
def major(S, e, y, base, dt_prev, memory):  # pragma: no cover - compiled
    """At a major step: output ``(u_n - u(T_prev)) / dt_prev`` (0 at the start), 3 axes.

    Then ``T_prev = t_n``: ``memory[1]`` becomes ``u_n``.
    """
    u = lti.output(S, e, y, base)
    for i in range(3):
        memory[0, i] = 0.0 if dt_prev <= 0.0 else (u[i] - memory[1, i]) / dt_prev
        memory[1, i] = u[i]


@numba.njit(cache=True, inline="always")
def stage(S, e, y, base, dy, memory, dstage):  # pragma: no cover - compiled
    """Outputs at a stage (3 axes); ``dstage = 1 / (t - T_prev)``, 0 at the major step."""
    u = lti.stage(S, e, y, base, dy)
    if dstage > 0.0:
        return ((u[0] - memory[1, 0]) * dstage, (u[1] - memory[1, 1]) * dstage,
                (u[2] - memory[1, 2]) * dstage)
    return memory[0, 0], memory[0, 1], memory[0, 2]
