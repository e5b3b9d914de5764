"""Which loops the report analyses: controllers and plant from the command line.

A loop is a controller ``C(s)`` in unity feedback around a plant ``P(s)``,
``L = C P``. By default the report analyses the paper's per-axis loops: its PID and
FOPID (``uam.paper.GAINS``) around the kinematic axis ``P = 1/s`` (see
:mod:`analysis.loop`). ``fopid-uam report --controller SPEC --plant EXPR`` replaces
them; a controller is written ``kind:key=value,...``:

``pid:kp=3,ki=0.1,kd=1``
    ``C = kp + ki/s + kd s`` (``N=`` adds the derivative filter ``N/(s + N)``).
``fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8``
    ``C = kp + ki s^-lam + kd s^mu`` (:class:`fotf.FOPID`, ``N=`` as above).

A gain left out is 0 (``pid:kp=2`` is a proportional controller); the orders
``lam`` and ``mu`` of a FOPID must be given. The plant is anything :func:`fotf.fotf`
parses, without a delay (the closed loop must be a fractional transfer function for
Matignon's test).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import fotf
from fotf import FOPID, FOTF

from .loop import one_line

__all__ = [
    "AxisLoop",
    "one_line",
    "parse_controller",
    "parse_plant",
    "paper_loops",
    "make_loops",
    "paper_row_labels",
]

#: keys each controller kind accepts, and those it requires
_KEYS = {
    "pid": (("kp", "ki", "kd", "N"), ()),
    "fopid": (("kp", "ki", "kd", "lam", "mu", "N"), ("lam", "mu")),
}

_DEFAULT_PLANT = "1/s"


@dataclass(frozen=True)
class AxisLoop:
    """A controller in unity feedback around a plant.

    Parameters
    ----------
    name : str
        Label used in tables and legends.
    kind : {"pid", "fopid"}
        Controller family.
    controller : fotf.FOPID
        The controller.
    plant : FOTF
        The plant.

    Examples
    --------
    >>> from analysis.loopspec import paper_loops
    >>> pid, fopid = paper_loops()
    >>> print(fopid.L)
    s^0.9 + 3 s^0.1 + 0.1
    ---------------------
            s^1.1
    """

    name: str
    kind: str
    controller: FOPID
    plant: FOTF

    @property
    def L(self) -> FOTF:
        """Loop transfer function ``C P``."""
        return self.controller.to_fotf() * self.plant

    @property
    def description(self) -> str:
        """``C(s) = ...`` with the gains, for captions and the report's settings."""
        return f"{self.kind.upper()} ({_gains_text(self.kind, self.controller)})"


def _gains_text(kind: str, c: FOPID) -> str:
    text = f"kp={c.kp:g}, ki={c.ki:g}, kd={c.kd:g}"
    if kind == "fopid":
        text += f", λ={c.lam:g}, μ={c.mu:g}"
    if c.N is not None:
        text += f", N={c.N:g}"
    return text


def _number(text: str, key: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(
            f"controller {spec!r}: {key} must be a number, got {text!r}"
        ) from None
    if not math.isfinite(value):
        raise ValueError(f"controller {spec!r}: {key} must be finite, got {text!r}")
    return value


def parse_controller(spec: str, plant: FOTF | str | None = None) -> AxisLoop:
    """Parse ``"kind:key=value,..."`` into an :class:`AxisLoop`.

    Parameters
    ----------
    spec : str
        ``pid:kp=..,ki=..,kd=..[,N=..]`` or
        ``fopid:kp=..,ki=..,kd=..,lam=..,mu=..[,N=..]``; gains left out are 0.
    plant : FOTF or str, optional
        The plant (default ``1/s``), see :func:`parse_plant`.

    Returns
    -------
    AxisLoop
        Named after the spec, e.g. ``"FOPID kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8"``.

    Raises
    ------
    TypeError
        If `spec` is not a string.
    ValueError
        If the kind or a key is unknown, a key repeats, a required order is missing
        or a value is not a finite number in its range.

    Examples
    --------
    >>> from analysis.loopspec import parse_controller
    >>> loop = parse_controller("fopid:kp=3,ki=0.1,kd=1,lam=0.1,mu=0.8")
    >>> loop.name
    'FOPID kp=3, ki=0.1, kd=1, λ=0.1, μ=0.8'
    >>> parse_controller("pid:kp=2").controller.ki
    0.0
    >>> parse_controller("pi:kp=2")
    Traceback (most recent call last):
    ...
    ValueError: controller 'pi:kp=2': kind must be one of 'pid', 'fopid', got 'pi'
    """
    if not isinstance(spec, str):
        raise TypeError(f"controller spec must be a string, got {spec!r}")
    kind, sep, rest = spec.strip().partition(":")
    kind = kind.strip().lower()
    if kind not in _KEYS:
        allowed = ", ".join(repr(k) for k in _KEYS)
        raise ValueError(f"controller {spec!r}: kind must be one of {allowed}, got {kind!r}")
    allowed_keys, required = _KEYS[kind]
    values: dict[str, float] = {}
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, text = (x.strip() for x in item.partition("="))
        if not eq or not key:
            raise ValueError(f"controller {spec!r}: expected key=value, got {item!r}")
        if key not in allowed_keys:
            raise ValueError(
                f"controller {spec!r}: key must be one of {', '.join(allowed_keys)} for "
                f"{kind}, got {key!r}"
            )
        if key in values:
            raise ValueError(f"controller {spec!r}: {key} is given twice")
        values[key] = _number(text, key, spec)
    missing = [k for k in required if k not in values]
    if missing:
        raise ValueError(f"controller {spec!r}: {kind} needs {', '.join(missing)}")
    gains = {k: values.get(k, 0.0) for k in ("kp", "ki", "kd")}
    try:
        if kind == "pid":
            controller = FOPID.pid(**gains, N=values.get("N"))
        else:
            controller = FOPID(**gains, lam=values["lam"], mu=values["mu"], N=values.get("N"))
    except ValueError as exc:
        raise ValueError(f"controller {spec!r}: {exc}") from None
    name = f"{kind.upper()} {_gains_text(kind, controller)}"
    return AxisLoop(name, kind, controller, parse_plant(plant))


def parse_plant(plant: FOTF | str | None = None) -> FOTF:
    """The plant of the report's loops (default ``1/s``, the kinematic axis).

    Parameters
    ----------
    plant : FOTF, str or control.TransferFunction, optional
        Anything :func:`fotf.fotf` accepts.

    Returns
    -------
    FOTF
        The plant.

    Raises
    ------
    ValueError
        If the plant has a delay or does not parse.

    Examples
    --------
    >>> from analysis.loopspec import parse_plant
    >>> print(parse_plant("2/(s^1.5 + 1)"))
        2
    ---------
    s^1.5 + 1
    """
    P = fotf.fotf(_DEFAULT_PLANT if plant is None else plant)
    if P.delay:
        raise ValueError(
            f"plant must not have a delay (the closed loop must be a fractional transfer "
            f"function for Matignon's test), got delay {P.delay:g}"
        )
    if P.is_zero():
        raise ValueError("plant must not be zero")
    return P


def paper_loops(plant: FOTF | str | None = None) -> list[AxisLoop]:
    """The paper's PID and FOPID (``uam.paper.GAINS``) around `plant`.

    Parameters
    ----------
    plant : FOTF or str, optional
        The plant (default ``1/s``).

    Returns
    -------
    list of AxisLoop
        ``[PID, FOPID]``, named ``"PID"`` and ``"FOPID"``.

    Examples
    --------
    >>> from analysis.loopspec import paper_loops
    >>> [loop.name for loop in paper_loops()]
    ['PID', 'FOPID']
    """
    from uam.paper import GAINS

    P = parse_plant(plant)
    g = GAINS
    return [
        AxisLoop("PID", "pid", FOPID.pid(g["kp"], g["ki"], g["kd"]), P),
        AxisLoop("FOPID", "fopid", FOPID(g["kp"], g["ki"], g["kd"], g["lam"], g["mu"]), P),
    ]


def make_loops(
    controllers: Sequence[str] | None = None, plant: FOTF | str | None = None
) -> list[AxisLoop]:
    """Loops of the report: the given controllers, or the paper's, around `plant`.

    Parameters
    ----------
    controllers : sequence of str, optional
        Controller specs (see :func:`parse_controller`); default: the paper's PID
        and FOPID.
    plant : FOTF or str, optional
        The plant (default ``1/s``).

    Returns
    -------
    list of AxisLoop
        One loop per controller; repeated names get ``" #2"``, ``" #3"``, ...

    Examples
    --------
    >>> from analysis.loopspec import make_loops
    >>> [loop.name for loop in make_loops(["pid:kp=1", "pid:kp=1"])]
    ['PID kp=1, ki=0, kd=0', 'PID kp=1, ki=0, kd=0 #2']
    """
    if not controllers:
        return paper_loops(plant)
    P = parse_plant(plant)
    loops: list[AxisLoop] = []
    seen: dict[str, int] = {}
    for spec in controllers:
        loop = parse_controller(spec, P)
        seen[loop.name] = seen.get(loop.name, 0) + 1
        if seen[loop.name] > 1:
            loop = AxisLoop(f"{loop.name} #{seen[loop.name]}", loop.kind, loop.controller, P)
        loops.append(loop)
    return loops


def paper_row_labels(loops: Sequence[AxisLoop] | None = None) -> dict[str, str]:
    """Summary-table rows for results about the paper's own PID and FOPID.

    Some sections are about the paper's controllers on the manipulator, whatever
    loops the report analyses: Table 1, the tuning study. Their cells go on the row
    of a loop that *is* the paper's controller (``uam.paper.GAINS``) around the
    paper's plant ``1/s``; when `loops` has none, on a row of their own labelled
    ``"PID (paper)"`` / ``"FOPID (paper)"``, so that a reader never takes them for
    results of another controller or plant.

    Parameters
    ----------
    loops : sequence of AxisLoop, optional
        The report's loops (default :func:`paper_loops`).

    Returns
    -------
    dict
        ``{"pid": label, "fopid": label}``.

    Examples
    --------
    >>> from analysis.loopspec import make_loops, paper_row_labels
    >>> paper_row_labels()
    {'pid': 'PID', 'fopid': 'FOPID'}
    >>> paper_row_labels(make_loops(["pid:kp=3,ki=0.1,kd=1", "pid:kp=2"]))
    {'pid': 'PID kp=3, ki=0.1, kd=1', 'fopid': 'FOPID (paper)'}
    >>> paper_row_labels(make_loops(plant="1/(s+1)"))
    {'pid': 'PID (paper)', 'fopid': 'FOPID (paper)'}
    """

    def key(loop: AxisLoop) -> tuple:
        c = loop.controller
        return (loop.kind, c.kp, c.ki, c.kd, c.lam, c.mu, c.N)

    loops = paper_loops() if loops is None else list(loops)
    out = {}
    for ref in paper_loops():
        same = [lp for lp in loops if key(lp) == key(ref) and lp.plant == ref.plant]
        out[ref.kind] = same[0].name if same else f"{ref.name} (paper)"
    return out
