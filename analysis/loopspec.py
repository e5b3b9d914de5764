"""Controllers written on the command line, ``family:key=value,...``, as :class:`analysis.Loop`.

A loop is a controller ``C(s)`` in unity feedback around a plant ``P(s)``,
``L = C P`` (:class:`analysis.Loop`). ``fopid-uam report|tune|sweep|margins|lyapunov
--controller SPEC --plant EXPR`` builds its loops with :func:`parse_loops`; a
controller SPEC is one of (:data:`FAMILIES`, one entry per family):

``pid:kp=3,ki=0.1,kd=1[,N=100]``
    ``C = kp + ki/s + kd s`` (``N`` adds the derivative filter ``N/(s + N)``).
``fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8[,N=100]``
    ``C = kp + ki s^-lam + kd s^mu`` (:class:`fotf.FOPID`).
``tid:kt=2,ki=0.5,kd=0.3,n=3``
    Tilt-integral-derivative ``C = kt s^(-1/n) + ki/s + kd s``.
``leadlag:K=2,a=0.5,wb=1,wh=10``
    Fractional lead-lag ``C = K ((s/wb)^a + 1)/((s/wh)^a + 1)``.
``fotf:EXPR;name=value,...``
    Any transfer function with named parameters, e.g.
    ``fotf:K*s^a/(s^a+p);K=1,a=0.5,p=2``; every name of the expression other than
    ``s`` and ``exp`` must be given.

A gain of a PID/FOPID/TID left out is 0 (``pid:kp=2`` is a proportional
controller); the orders ``lam``, ``mu`` and ``n`` and every lead-lag parameter must
be given. The plant is anything :func:`fotf.fotf` parses, with a delay if any.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import fotf
from fotf import FOPID

from .loop import Loop, one_line

__all__ = [
    "FAMILIES",
    "Family",
    "parse_controller",
    "parse_loops",
]



@dataclass(frozen=True)
class Family:
    """One controller family of the SPEC grammar.

    Parameters
    ----------
    keys : tuple of str
        The keys it accepts.
    required : tuple of str
        The keys that must be given (others default to 0).
    build : callable
        ``build(values: dict) -> controller``.
    """

    keys: tuple[str, ...]
    required: tuple[str, ...]
    build: Callable[[dict[str, float]], Any]


def _gains(v: dict[str, float]) -> dict[str, float]:
    return {k: v.get(k, 0.0) for k in ("kp", "ki", "kd")}


#: the controller families of the SPEC grammar (fotf's controller classes); adding a
#: family is one entry
FAMILIES: dict[str, Family] = {
    "pid": Family(("kp", "ki", "kd", "N"), (),
                  lambda v: fotf.PID(**_gains(v), N=v.get("N"))),
    "fopid": Family(("kp", "ki", "kd", "lam", "mu", "N"), ("lam", "mu"),
                    lambda v: FOPID(**_gains(v), lam=v["lam"], mu=v["mu"], N=v.get("N"))),
    "tid": Family(("kt", "ki", "kd", "n"), ("n",), lambda v: fotf.TID(
        v.get("kt", 0.0), v.get("ki", 0.0), v.get("kd", 0.0), v["n"])),
    "leadlag": Family(("K", "a", "wb", "wh"), ("K", "a", "wb", "wh"),
                      lambda v: fotf.FOLeadLag(v["K"], v["a"], v["wb"], v["wh"])),
}


def _number(text: str, key: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"controller {spec!r}: {key} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"controller {spec!r}: {key} must be finite, got {text!r}")
    return value


def _values(spec: str, rest: str, allowed: tuple[str, ...] | None) -> dict[str, float]:
    values: dict[str, float] = {}
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, text = (x.strip() for x in item.partition("="))
        if not eq or not key:
            raise ValueError(f"controller {spec!r}: expected key=value, got {item!r}")
        if allowed is not None and key not in allowed:
            raise ValueError(
                f"controller {spec!r}: key must be one of {', '.join(allowed)}, got {key!r}"
            )
        if key in values:
            raise ValueError(f"controller {spec!r}: {key} is given twice")
        values[key] = _number(text, key, spec)
    return values


def parse_controller(spec: str) -> Any:
    """Parse a controller SPEC (see the module docstring) into a controller object.

    Parameters
    ----------
    spec : str
        ``family:key=value,...`` with family one of :data:`FAMILIES`, or
        ``fotf:EXPR;name=value,...``.

    Returns
    -------
    controller
        :class:`fotf.PID`, :class:`fotf.FOPID`, :class:`fotf.TID`,
        :class:`fotf.FOLeadLag` or :class:`fotf.ParametricFOTF`.

    Raises
    ------
    TypeError
        If `spec` is not a string.
    ValueError
        If the family or a key is unknown, a key repeats, a required key is
        missing, a value is not a finite number in its range, or an expression is
        not a valid FOTF.

    Examples
    --------
    >>> from analysis.loopspec import parse_controller
    >>> parse_controller("fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8").mu
    0.8
    >>> parse_controller("pid:kp=2").ki
    0.0
    >>> parse_controller("tid:kt=2,ki=0.5,kd=0.3,n=3").name
    'TID(kt=2, ki=0.5, kd=0.3, n=3)'
    >>> parse_controller("pi:kp=2")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: controller 'pi:kp=2': family must be one of 'pid', 'fopid', ..., got 'pi'
    """
    if not isinstance(spec, str):
        raise TypeError(f"controller spec must be a string, got {spec!r}")
    family, _, rest = spec.strip().partition(":")
    family = family.strip().lower()
    if family == "fotf":
        expr, _, assignments = rest.partition(";")
        try:
            return fotf.ParametricFOTF(expr.strip(), _values(spec, assignments, None))
        except (TypeError, ValueError) as err:
            raise ValueError(f"controller {spec!r}: {err}") from None
    if family not in FAMILIES:
        allowed = ", ".join(repr(k) for k in (*FAMILIES, "fotf"))
        raise ValueError(f"controller {spec!r}: family must be one of {allowed}, got {family!r}")
    fam = FAMILIES[family]
    values = _values(spec, rest, fam.keys)
    missing = [k for k in fam.required if k not in values]
    if missing:
        raise ValueError(f"controller {spec!r}: {family} needs {', '.join(missing)}")
    try:
        return fam.build(values)
    except (TypeError, ValueError) as err:
        raise ValueError(f"controller {spec!r}: {err}") from None


def parse_loops(controllers: Sequence[str] | None = None, plant: Any = None) -> list[Loop]:
    """The loops of ``--controller`` and ``--plant`` (default: the paper's).

    Parameters
    ----------
    controllers : sequence of str, optional
        Controller SPECs (:func:`parse_controller`); default: the paper's PID and
        FOPID (:func:`analysis.paper_runs.paper_loops`).
    plant : optional
        The plant, anything :func:`fotf.fotf` accepts (default ``1/s``, the
        paper's axis).

    Returns
    -------
    list of Loop
        One loop per controller, named after it (``"PID kp=1, ki=0, kd=0"``, with
        ``" on P = ..."`` when the plant is not the paper's ``1/s``); repeated names
        get ``" #2"``, ``" #3"``, ...

    Examples
    --------
    >>> from analysis.loopspec import parse_loops
    >>> [loop.name for loop in parse_loops(["pid:kp=1", "pid:kp=1"])]
    ['PID(kp=1, ki=0, kd=0)', 'PID(kp=1, ki=0, kd=0) #2']
    >>> parse_loops(["pid:kp=1"], "1/(s+1)")[0].name
    'PID(kp=1, ki=0, kd=0) on P = (1)/(s + 1)'
    >>> [loop.name for loop in parse_loops()]
    ['PID', 'FOPID']
    """
    from .paper_runs import PAPER_PLANT, paper_loops

    if not controllers:
        return paper_loops(plant)
    if isinstance(controllers, str):
        raise TypeError("controllers must be a sequence of SPEC strings, not one string")
    P = fotf.fotf(PAPER_PLANT) if plant is None else Loop(plant, 1).plant
    loops: list[Loop] = []
    seen: dict[str, int] = {}
    for spec in controllers:
        C = parse_controller(spec)
        first = Loop(P, C)
        name = first.name if P != fotf.fotf(PAPER_PLANT) else first.name.rsplit(" on P = ", 1)[0]
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            name = f"{name} #{seen[name]}"
        loops.append(Loop(P, C, name=name))
    return loops


def plant_text(loops: Sequence[Loop]) -> str:
    """The plants of `loops` on one line each, for the report's settings.

    Examples
    --------
    >>> from analysis.loopspec import parse_loops, plant_text
    >>> plant_text(parse_loops())
    '(1)/(s)'
    """
    return "; ".join(dict.fromkeys(one_line(lp.plant) for lp in loops))
