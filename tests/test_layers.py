"""The packages' layering, read from the source with :mod:`ast` (nothing is imported).

Three rules, each with its allowed exceptions listed below with the reason:

1. Imports go one way, ``fotf <- uam <- analysis``: :mod:`fotf` imports neither
   :mod:`uam` nor :mod:`analysis`, and :mod:`uam` does not import :mod:`analysis`.
   The command-line modules (``cli.py`` and ``*_cli.py`` in any package, the
   ``fopid-uam`` command's subcommands) sit on top: they may import any package, and
   no other module imports them.
2. No module imports another package's private names: a name, or a component of the
   module path, starting with ``_`` (``from fotf.approx import _check_int`` in
   :mod:`uam`, ``import uam._numba_cache`` in :mod:`analysis`). Private imports inside
   one package are fine.
3. No import cycles inside a package. Rule "cycle" counts the imports that run when
   the module is imported (module level, including ``try``/``if`` blocks but not
   ``if TYPE_CHECKING:``); imports inside functions do not count. Rule "deferred
   cycle" also counts the imports inside plain functions: an import hidden in a
   function makes a cycle importable, not gone (the two modules still need each
   other). Imports inside *methods* are not counted: a class written with its
   methods (``FOTF.step_response``, ``FOTF.approx``, ``FOPID.approx``) delegates each
   to the module that implements it, which needs the class; issue 19 asks for exactly
   that pattern (methods in the class, local imports where needed), as python-control
   writes ``LTI.frequency_response`` and friends.
   Every cycle found is reported, as the shortest cycle through each module of a
   strongly connected component.

Rules 1 and 2 count every import, wherever it is written (a function-level import of
``analysis`` from :mod:`uam` is still a wrong-direction import).

The checker is exercised on synthetic module sources first, so that each rule is
shown to fail when it should.
"""

from __future__ import annotations

import ast
import functools
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: the layers, lowest first: a package may import only those before it
LAYERS = ("fotf", "uam", "analysis")

#: allowed exceptions as (rule, description) -> reason. The description is the text
#: the checker reports for the violation (see ``Violation.key``); an exception that no
#: longer occurs fails ``test_exceptions_are_still_needed``, so the list only shrinks.
EXCEPTIONS: dict[tuple[str, str], str] = {}


# --------------------------------------------------------------------------------------
# the checker


@dataclass(frozen=True)
class Import:
    """One imported thing: ``target`` is a module (``fotf.core``) and ``name`` the
    name taken from it (``None`` for ``import target``); ``when`` it is executed."""

    source: str
    target: str
    name: str | None
    lineno: int
    #: "module" (runs on import), "function", "method" (in a function defined in a class
    #: body) or "type-checking" (never runs)
    when: str


@dataclass(frozen=True)
class Violation:
    rule: str  # "direction", "private", "cycle" or "deferred cycle"
    key: str  # stable text, used to match EXCEPTIONS
    where: str  # module:line (or the modules of a cycle)

    def __str__(self) -> str:
        return f"[{self.rule}] {self.key} ({self.where})"


def module_sources(root: Path, packages: Iterable[str] = LAYERS) -> dict[str, str]:
    """Map each module's dotted name to its source text (``pkg/__init__.py`` is ``pkg``)."""
    sources = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            sources[".".join(parts)] = path.read_text(encoding="utf-8")
    return sources


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    parts = module.split(".")
    if not is_package:
        parts = parts[:-1]
    parts = parts[: len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def imports_of(module: str, source: str, modules: Iterable[str]) -> Iterator[Import]:
    """Every import statement of ``module`` (``source`` is its text).

    ``from pkg import name`` is an import of the module ``pkg.name`` when that is a
    module (one of ``modules``), else of the name ``name`` from ``pkg``.
    """
    known = set(modules)
    is_package = any(m.startswith(module + ".") for m in known)

    def walk(body: list[ast.stmt], when: str) -> Iterator[Import]:
        runs = "module" if when == "class" else when  # a class body runs on import
        for node in body:
            if isinstance(node, ast.Import):
                for alias in node.names:
                    yield Import(module, alias.name, None, node.lineno, runs)
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(module, is_package, node)
                for alias in node.names:
                    if f"{base}.{alias.name}" in known:
                        yield Import(module, f"{base}.{alias.name}", None, node.lineno, runs)
                    else:
                        yield Import(module, base, alias.name, node.lineno, runs)
            if isinstance(node, ast.If) and _is_type_checking(node.test):
                yield from walk(node.body, "type-checking")
                yield from walk(node.orelse, when)
                continue
            inner = when
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                inner = {"module": "function", "class": "method"}.get(when, when)
            elif isinstance(node, ast.ClassDef) and when == "module":
                inner = "class"
            for field in ("body", "orelse", "finalbody", "handlers", "cases"):
                children = getattr(node, field, None)
                if isinstance(children, list):
                    stmts = [c for c in children if isinstance(c, ast.stmt)]
                    for child in children:  # except handlers and match cases
                        if isinstance(child, (ast.ExceptHandler, ast.match_case)):
                            stmts.extend(child.body)
                    yield from walk(stmts, inner)

    yield from walk(ast.parse(source, filename=module).body, "module")


def is_cli(module: str) -> bool:
    """Whether ``module`` is a command-line module (``cli`` or ``*_cli``)."""
    last = module.rsplit(".", 1)[-1]
    return last == "cli" or last.endswith("_cli")


def _package(module: str) -> str:
    return module.split(".", 1)[0]


def direction_violations(imports: Iterable[Import]) -> Iterator[Violation]:
    for imp in imports:
        source, target = _package(imp.source), _package(imp.target)
        if target not in LAYERS:
            continue
        where = f"{imp.source}:{imp.lineno}"
        if is_cli(imp.target) and not is_cli(imp.source):
            yield Violation("direction", f"{imp.source} imports the CLI {imp.target}", where)
        elif (
            source != target
            and not is_cli(imp.source)
            and LAYERS.index(target) > LAYERS.index(source)
        ):
            yield Violation("direction", f"{imp.source} imports {imp.target}", where)


def private_violations(imports: Iterable[Import]) -> Iterator[Violation]:
    for imp in imports:
        if _package(imp.target) not in LAYERS or _package(imp.source) == _package(imp.target):
            continue
        parts = imp.target.split(".") + ([imp.name] if imp.name else [])
        private = [p for p in parts if p.startswith("_") and not p.startswith("__")]
        if private:
            what = f"{imp.target}.{imp.name}" if imp.name else imp.target
            yield Violation("private", f"{imp.source} imports {what}",
                            f"{imp.source}:{imp.lineno}")


def import_graph(imports: Iterable[Import], module_level_only: bool) -> dict[str, set[str]]:
    """Edges between modules of the same package: the imports that run on import, or
    those and the ones inside plain functions (``if TYPE_CHECKING:`` imports never run;
    the imports inside methods are a class delegating to the modules that implement
    its methods, see rule 3)."""
    graph: dict[str, set[str]] = {}
    for imp in imports:
        if imp.when in ("type-checking", "method") or (
            module_level_only and imp.when != "module"
        ):
            continue
        if _package(imp.source) == _package(imp.target) and imp.target != imp.source:
            graph.setdefault(imp.source, set()).add(imp.target)
    return graph


def _strongly_connected(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components (R. Tarjan, SIAM J. Comput., 1972)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []
    counter = 0
    nodes = sorted(set(graph) | {t for targets in graph.values() for t in targets})

    def visit(node: str) -> None:  # the graphs are small: recursion is fine
        nonlocal counter
        index[node] = low[node] = counter
        counter += 1
        stack.append(node)
        on_stack.add(node)
        for succ in sorted(graph.get(node, ())):
            if succ not in index:
                visit(succ)
                low[node] = min(low[node], low[succ])
            elif succ in on_stack:
                low[node] = min(low[node], index[succ])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            components.append(sorted(component))

    for node in nodes:
        if node not in index:
            visit(node)
    return [c for c in components if len(c) > 1]


def _shortest_cycle_through(graph: Mapping[str, set[str]], start: str,
                            members: set[str]) -> list[str]:
    """The shortest path start -> ... -> start inside ``members`` (breadth first)."""
    previous: dict[str, str] = {}
    frontier = [start]
    while frontier:
        following = []
        for node in frontier:
            for succ in sorted(graph.get(node, ())):
                if succ not in members:
                    continue
                if succ == start:
                    path = [node]
                    while path[-1] != start:
                        path.append(previous[path[-1]])
                    return path[::-1]
                if succ not in previous:
                    previous[succ] = node
                    following.append(succ)
        frontier = following
    raise AssertionError(f"{start} is not on a cycle")  # pragma: no cover


def _cycles(graph: Mapping[str, set[str]]) -> Iterator[tuple[str, ...]]:
    """The cycles of each strongly connected component: for each of its modules the
    shortest cycle through it, each distinct cycle once, written from its least module."""
    for component in _strongly_connected(graph):
        members = set(component)
        reported = set()
        for node in component:
            cycle = _shortest_cycle_through(graph, node, members)
            first = cycle.index(min(cycle))
            canonical = tuple(cycle[first:] + cycle[:first])
            if canonical not in reported:
                reported.add(canonical)
                yield canonical


def cycle_violations(imports: Iterable[Import]) -> Iterator[Violation]:
    """Rule "cycle": cycles of module-level imports (they run when a module is imported);
    rule "deferred cycle": the further cycles closed only by imports inside functions
    (two modules that need each other, one import hidden in a function)."""
    imports = list(imports)
    import_time = set(_cycles(import_graph(imports, module_level_only=True)))
    for rule, cycles in (("cycle", import_time),
                         ("deferred cycle",
                          set(_cycles(import_graph(imports, module_level_only=False)))
                          - import_time)):
        for cycle in sorted(cycles):
            text = " -> ".join(cycle + (cycle[0],))
            yield Violation(rule, text, ", ".join(sorted(cycle)))


def check(sources: Mapping[str, str]) -> list[Violation]:
    """All the violations of the three rules in ``sources`` (module name -> text)."""
    imports = [imp for module, text in sources.items()
               for imp in imports_of(module, text, sources)]
    return [*direction_violations(imports), *private_violations(imports),
            *cycle_violations(imports)]


# --------------------------------------------------------------------------------------
# the checker on synthetic sources: each rule fails when it should


def _keys(violations: Iterable[Violation]) -> set[tuple[str, str]]:
    return {(v.rule, v.key) for v in violations}


def test_checker_finds_a_wrong_direction_import():
    sources = {
        "fotf": "",
        "fotf.core": "def f():\n    import analysis.loop\n",  # inside a function: still wrong
        "uam": "",
        "uam.paper": "from analysis import loop_report\nfrom fotf.core import FOTF\n",
        "uam.cli": "from analysis.loop import x\n",  # the CLI is on top: allowed
        "analysis": "",
        "analysis.loop": "from uam.paper import run\nfrom fotf import core\n",
        "analysis.report": "from analysis.cli import main\n",  # nothing imports the CLI
        "analysis.cli": "",
    }
    assert _keys(check(sources)) == {
        ("direction", "fotf.core imports analysis.loop"),
        ("direction", "uam.paper imports analysis"),
        ("direction", "analysis.report imports the CLI analysis.cli"),
    }


def test_checker_finds_a_private_import_across_packages():
    sources = {
        "fotf": "",
        "fotf.approx": "from ._helpers import _check\n",  # same package: fine
        "fotf._helpers": "",
        "uam": "",
        "uam.paper": "from fotf.approx import _check_int, oustaloup\n",
        "uam.ik": "import fotf._helpers\n",
        "analysis": "",
        "analysis.loop": "def f():\n    from fotf.approx import _x as y\n",
        "analysis.other": "from fotf import __version__\n",  # dunder: public
    }
    assert _keys(check(sources)) == {
        ("private", "uam.paper imports fotf.approx._check_int"),
        ("private", "uam.ik imports fotf._helpers"),
        ("private", "analysis.loop imports fotf.approx._x"),
    }


def test_checker_finds_each_cycle_and_tells_deferred_ones_apart():
    sources = {
        "fotf": "from .core import FOTF\n",
        "fotf.core": (
            "from . import display\nfrom .parse import parse\n"
            "from .lti import to_lti\nfrom .margins import margin\n"
        ),
        "fotf.display": "from .core import FOTF\n",
        "fotf.parse": "import fotf.core\n",
        "fotf.lti": "def to_lti():\n    from .core import FOTF\n",  # inside a function
        "fotf.margins": (
            "from typing import TYPE_CHECKING\n"
            "if TYPE_CHECKING:\n    from .core import FOTF\n"  # not run at import
        ),
        "fotf.fine": "from .display import show\n",  # imports into a cycle, not on it
        "uam": "",
        "uam.ik": "try:\n    from .kinematics import fk\nexcept ImportError:\n    pass\n",
        "uam.kinematics": "from . import ik\n",
    }
    assert _keys(check(sources)) == {
        ("cycle", "fotf.core -> fotf.display -> fotf.core"),
        ("cycle", "fotf.core -> fotf.parse -> fotf.core"),
        ("cycle", "uam.ik -> uam.kinematics -> uam.ik"),
        # closed by the function-level import only; the TYPE_CHECKING one never runs
        ("deferred cycle", "fotf.core -> fotf.lti -> fotf.core"),
    }
    # moving the imports of one side into functions turns the cycles into deferred ones
    deferred = {**sources, "fotf.display": "def f():\n    from .core import FOTF\n",
                "uam.kinematics": "def f():\n    from . import ik\n"}
    assert {key for key in _keys(check(deferred)) if "cycle" in key[0]} == {
        ("cycle", "fotf.core -> fotf.parse -> fotf.core"),
        ("deferred cycle", "fotf.core -> fotf.display -> fotf.core"),
        ("deferred cycle", "fotf.core -> fotf.lti -> fotf.core"),
        ("deferred cycle", "uam.ik -> uam.kinematics -> uam.ik"),
    }


def test_imports_in_methods_are_the_class_delegating_not_a_cycle():
    # fotf.core's class imports the module implementing a method inside the method;
    # that module imports fotf.core: allowed. The same import in a plain function of
    # fotf.core closes a deferred cycle.
    impl = "from .core import FOTF\n"
    method = "class FOTF:\n    def approx(self):\n        from .approx import approximate\n"
    plain = "def approx(G):\n    from .approx import approximate\n"
    assert not check({"fotf.core": method, "fotf.approx": impl})
    assert _keys(check({"fotf.core": plain, "fotf.approx": impl})) == {
        ("deferred cycle", "fotf.approx -> fotf.core -> fotf.approx")}
    # an import in a class body runs on import: a cycle, not a method's import
    body = "class FOTF:\n    from .approx import approximate\n"
    assert _keys(check({"fotf.core": body, "fotf.approx": impl})) == {
        ("cycle", "fotf.approx -> fotf.core -> fotf.approx")}


def test_checker_resolves_relative_imports():
    text = "from . import b\nfrom .. import c\nfrom ..d import e\nfrom .f import g\n"
    modules = ["p", "p.q", "p.q.a", "p.q.b", "p.c", "p.d", "p.q.f"]
    found = {(i.target, i.name) for i in imports_of("p.q.a", text, modules)}
    assert found == {("p.q.b", None), ("p.c", None), ("p.d", "e"), ("p.q.f", "g")}
    # in a package's __init__, "." is the package itself
    found = {(i.target, i.name) for i in imports_of("p.q", "from .a import x\n", modules)}
    assert found == {("p.q.a", "x")}


# --------------------------------------------------------------------------------------
# the project


@functools.cache
def _project_violations() -> tuple[Violation, ...]:
    return tuple(check(module_sources(ROOT)))


def test_project_modules_are_found():
    sources = module_sources(ROOT)
    assert {"fotf", "fotf.core", "uam", "uam.ik", "analysis", "analysis.cli"} <= set(sources)
    assert all(not m.endswith("__init__") for m in sources)


def test_exceptions_are_few_and_give_a_reason():
    assert len(EXCEPTIONS) < 10
    rules = {"direction", "private", "cycle", "deferred cycle"}
    assert all(rule in rules for rule, _ in EXCEPTIONS)
    assert all(reason.strip() for reason in EXCEPTIONS.values())


def test_exceptions_are_still_needed():
    found = _keys(_project_violations())
    stale = [key for key in EXCEPTIONS if key not in found]
    assert not stale, f"exceptions that no longer occur (remove them): {stale}"


def _unexpected(rule: str) -> list[str]:
    return [str(v) for v in _project_violations()
            if v.rule == rule and (v.rule, v.key) not in EXCEPTIONS]


def test_imports_go_one_way():
    assert not _unexpected("direction"), "\n".join(_unexpected("direction"))


def test_no_private_imports_across_packages():
    assert not _unexpected("private"), "\n".join(_unexpected("private"))


def test_no_import_cycles_inside_a_package():
    assert not _unexpected("cycle"), "\n".join(_unexpected("cycle"))


def test_no_deferred_import_cycles_inside_a_package():
    found = _unexpected("deferred cycle")
    assert not found, "\n".join(found)
