"""The paper's Table 1 runs, simulated once per process and shared by the report.

Several report sections need the same simulation of §4 of the paper: the Table 1
section runs every variant of :data:`uam.paper.VARIANTS`, and the Lyapunov section
evaluates ``V(t)`` along the ``"exact"`` PID run. :func:`table1` is
:func:`uam.paper.table1` behind :func:`functools.cache`: the simulation is
deterministic and depends on its arguments only, so the cached result is the one a
second call would compute, and the report's numbers do not change. The results are
shared: treat them as read-only.
"""

from __future__ import annotations

import functools

from uam import paper

__all__ = ["table1"]


@functools.cache
def table1(
    variant: str = "exact", *, t_final: float = paper.T_FINAL, feedforward: bool = True
) -> paper.Table1Result:
    """:func:`uam.paper.table1`, computed once per set of arguments.

    Parameters
    ----------
    variant : str, default "exact"
        Reproduction variant, a key of :data:`uam.paper.VARIANTS`.
    t_final : float, optional
        Length of the runs (default the paper's 60 s).
    feedforward : bool, default True
        Whether the laws use the trajectory's derivative ``hd'``.

    Returns
    -------
    uam.paper.Table1Result
        The same object for every call with the same arguments (do not modify it).

    Raises
    ------
    ValueError
        For an unknown variant or bad options (from :func:`uam.paper.table1`).

    Examples
    --------
    >>> from analysis.paper_runs import table1
    >>> a = table1("exact", t_final=1.0)
    >>> a is table1("exact", t_final=1.0), a.variant
    (True, 'exact')
    """
    return paper.table1(variant, t_final=t_final, feedforward=feedforward)
