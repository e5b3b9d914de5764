"""The paper as one instance of the general analysis: its loops and its Table 1 runs.

The only analysis module that reads :mod:`uam.paper`'s numbers for the loop
analysis. :func:`paper_loops` are the paper's PID and FOPID (``uam.paper.GAINS``)
around the per-axis plant ``uam.paper.AXIS_PLANT = 1/s`` as :class:`analysis.Loop`
objects; :data:`PULSE` and :data:`HORIZON` are its reference pulse and run length.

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
from typing import Any

from fotf import FOPID
from uam import paper

from .loop import Loop

__all__ = [
    "HORIZON", "PAPER_PLANT", "PULSE", "fotf_plant", "has_paper_loop", "is_paper_loop",
    "loops_heading", "paper_loop", "paper_loops", "paper_row_labels", "table1",
]

#: the paper's reference pulse on each axis: (amplitude in m, start s, end s)
PULSE = (paper.STEP_AMPLITUDE, *paper.STEP_TIMES)

#: length of the paper's runs (s)
HORIZON = paper.T_FINAL

#: the per-axis plant of the paper (the kinematic integrator ``1/s``)
PAPER_PLANT = paper.AXIS_PLANT


def paper_loop(kind: str, plant: Any = None, gains: dict[str, float] | None = None) -> Loop:
    """The paper's PID or FOPID around the per-axis plant.

    Parameters
    ----------
    kind : {"pid", "fopid"}
        Which controller of the paper.
    plant : optional
        The plant (default :data:`uam.paper.AXIS_PLANT`, ``1/s``).
    gains : dict, optional
        Overrides of :data:`uam.paper.GAINS`.

    Returns
    -------
    Loop
        Named ``"PID"`` or ``"FOPID"``.

    Raises
    ------
    ValueError
        For an unknown `kind` or gain name.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loop
    >>> print(paper_loop("fopid").L)
    s^0.9 + 3 s^0.1 + 0.1
    ---------------------
            s^1.1
    """
    if kind not in ("pid", "fopid"):
        raise ValueError(f"kind must be 'pid' or 'fopid', got {kind!r}")
    g = dict(paper.GAINS)
    unknown = sorted(set(gains or {}) - set(g))
    if unknown:
        raise ValueError(f"gains: unknown names {unknown}, allowed {sorted(g)}")
    g.update(gains or {})
    if kind == "pid":
        C = FOPID.pid(g["kp"], g["ki"], g["kd"])
    else:
        C = FOPID(g["kp"], g["ki"], g["kd"], g["lam"], g["mu"])
    return Loop(paper.AXIS_PLANT if plant is None else plant, C, name=kind.upper())


def paper_loops(plant: Any = None) -> list[Loop]:
    """The paper's PID and FOPID around `plant` (default ``1/s``).

    Parameters
    ----------
    plant : optional
        The plant (default :data:`uam.paper.AXIS_PLANT`).

    Returns
    -------
    list of Loop
        ``[PID, FOPID]``.

    Examples
    --------
    >>> from analysis.paper_runs import paper_loops
    >>> [loop.name for loop in paper_loops()]
    ['PID', 'FOPID']
    """
    return [paper_loop("pid", plant), paper_loop("fopid", plant)]


def is_paper_loop(loop: Loop) -> str | None:
    """Which of the paper's loops `loop` is (same controller and plant), if any.

    Parameters
    ----------
    loop : Loop
        Any loop.

    Returns
    -------
    {"pid", "fopid"} or None
        The paper's controller it equals, ``None`` if it is not one of them.

    Examples
    --------
    >>> from fotf import FOPID
    >>> from analysis import Loop
    >>> from analysis.paper_runs import is_paper_loop
    >>> is_paper_loop(Loop("1/s", FOPID(3, 0.1, 1, 0.1, 0.8), name="mine"))
    'fopid'
    >>> print(is_paper_loop(Loop("1/(s+1)", FOPID(3, 0.1, 1, 0.1, 0.8))))
    None
    """
    if not isinstance(loop, Loop):
        raise TypeError(f"loop must be an analysis.Loop, got {type(loop).__name__}")
    for ref in paper_loops():
        if loop.plant == ref.plant and loop.C == ref.C:
            return ref.name.lower()
    return None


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


def paper_row_labels(loops: Any = None) -> dict[str, str]:
    """Summary-table rows for results about the paper's own PID and FOPID.

    Some sections are about the paper's controllers on the manipulator (Table 1,
    the tuning study). Their cells go on the row of a loop that *is* the paper's
    controller around ``1/s`` (:func:`is_paper_loop`); when `loops` has none, on a
    row of their own labelled ``"PID (paper)"`` / ``"FOPID (paper)"``.

    Parameters
    ----------
    loops : sequence of Loop, optional
        The report's loops (default :func:`paper_loops`).

    Returns
    -------
    dict
        ``{"pid": label, "fopid": label}``.

    Examples
    --------
    >>> from analysis.loopspec import parse_loops
    >>> from analysis.paper_runs import paper_row_labels
    >>> paper_row_labels()
    {'pid': 'PID', 'fopid': 'FOPID'}
    >>> paper_row_labels(parse_loops(["pid:kp=3,ki=0.1,kd=1", "pid:kp=2"]))
    {'pid': 'PID(kp=3, ki=0.1, kd=1)', 'fopid': 'FOPID (paper)'}
    """
    loops = paper_loops() if loops is None else list(loops)
    out = {}
    for kind in ("pid", "fopid"):
        same = [lp for lp in loops if is_paper_loop(lp) == kind]
        out[kind] = same[0].name if same else f"{kind.upper()} (paper)"
    return out


def has_paper_loop(loops: Any) -> bool:
    """Whether one of `loops` is the paper's PID or FOPID around ``1/s``.

    Examples
    --------
    >>> from analysis.loopspec import parse_loops
    >>> from analysis.paper_runs import has_paper_loop
    >>> has_paper_loop(parse_loops()), has_paper_loop(parse_loops(["pid:kp=1"]))
    (True, False)
    """
    return any(is_paper_loop(lp) for lp in loops)


def loops_heading(loops: Any) -> str:
    """What the report's loop sections are about, for their headings.

    ``"Per-axis loop of the UAM"`` when every loop is around the paper's axis
    ``1/s``; the loop's name for one loop; ``"Loops around P = ..."`` otherwise.

    Examples
    --------
    >>> from analysis.loopspec import parse_loops
    >>> from analysis.paper_runs import loops_heading
    >>> loops_heading(parse_loops()), loops_heading(parse_loops(["pid:kp=1"], "1/(s+1)"))
    ('Per-axis loop of the UAM', 'Loop PID(kp=1, ki=0, kd=0) on P = (1)/(s + 1)')
    """
    from .loop import one_line

    loops = list(loops)
    P = loops[0].plant
    if all(lp.plant == fotf_plant() for lp in loops):
        return "Per-axis loop of the UAM"
    if len(loops) == 1:
        return f"Loop {loops[0].name}"
    if all(lp.plant == P for lp in loops):
        return f"Loops around P = {one_line(P)}"
    return "Loops " + ", ".join(lp.name for lp in loops)


@functools.cache
def fotf_plant() -> Any:
    """:data:`PAPER_PLANT` as an FOTF."""
    import fotf

    return fotf.fotf(PAPER_PLANT)
