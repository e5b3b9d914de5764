"""Figure and tables for docs/architecture.rst, read from the code at every docs build.

Walks the modules of ``fotf``, ``uam`` and ``analysis`` with :mod:`ast` (nothing is
imported) and writes into ``docs/_static/generated/``:

* ``import_graph.png``: the layers (the command line on top, then ``analysis``,
  ``uam``, ``fotf``), each with its modules, and one arrow per pair of layers with
  the number of import statements from one to the other (an import against the
  layering, upwards, would be drawn in red);
* ``import_layers.rst``: the same counts as a table, with the modules involved;
* ``module_roles.rst``: every module with the first line of its docstring.

Imports inside functions count (they are imports all the same); ``TYPE_CHECKING``
blocks count too.
"""

from __future__ import annotations

import ast
import csv
import io
import textwrap
from collections import Counter, defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "_static" / "generated"
PACKAGES = ("fotf", "uam", "analysis")
#: the command-line modules: the layer on top of the three packages
CLI = ("analysis.cli",)
#: top to bottom; a module may import only from the layers below its own
LAYERS = ("command line", "analysis", "uam", "fotf")
_COLOURS = {"command line": "#f2e6d9", "analysis": "#dbe9f6", "uam": "#e2f0d9",
            "fotf": "#eee2f4"}


def modules() -> dict[str, Path]:
    """``{dotted module name: file}`` of the three packages."""
    out = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            if "__pycache__" in parts:
                continue
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def layer(module: str) -> str:
    """The layer of a module (:data:`LAYERS`)."""
    return "command line" if module in CLI else module.split(".")[0]


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    """The absolute module a ``from ... import`` statement names."""
    if not node.level:
        return node.module or ""
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(mods: dict[str, Path]) -> list[tuple[str, str]]:
    """``(importer, imported)`` for every import of one project module by another."""
    edges = []
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_package = path.name == "__init__.py"
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(node, name, is_package)
                # "from pkg import sub" imports the submodule pkg.sub when there is one
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            for target in targets:
                while target and target not in mods:  # "import a.b.c" of a name: its module
                    target = target.rpartition(".")[0]
                if target and target != name:
                    edges.append((name, target))
    return edges


def first_line(path: Path) -> str:
    """First line of a module's docstring ('(no docstring)' when it has none)."""
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    return doc.strip().splitlines()[0] if doc else "(no docstring)"


def _layer_counts(edges) -> Counter:
    return Counter((layer(a), layer(b)) for a, b in edges if layer(a) != layer(b))


def _draw(mods: dict[str, Path], edges, path: Path) -> None:
    members = defaultdict(list)
    for name in mods:
        members[layer(name)].append(name)
    counts = _layer_counts(edges)
    ncol = 3
    rows = {lay: -(-len(members[lay]) // ncol) for lay in LAYERS}
    row_h, gap, width = 0.36, 0.75, 12.0
    height = sum(rows[lay] * row_h + 0.55 for lay in LAYERS) + gap * (len(LAYERS) - 1)
    right = 0.6 * len(counts) + 1.8
    fig, ax = plt.subplots(figsize=((width + right) * 0.7, (height + 0.1) * 0.7))
    ax.set_xlim(0, width + right)
    ax.set_ylim(-0.05, height + 0.05)
    ax.axis("off")
    y = height
    band = {}
    for lay in LAYERS:
        h = rows[lay] * row_h + 0.55
        y0 = y - h
        band[lay] = (y0, y)
        ax.add_patch(FancyBboxPatch((0.05, y0), width - 0.1, h, boxstyle="round,pad=0.02",
                                    fc=_COLOURS[lay], ec="0.4", lw=1))
        ax.text(0.2, y - 0.22, lay, fontsize=11, fontweight="bold", va="center")
        pkg = "" if lay == "command line" else lay + "."
        for i, name in enumerate(sorted(members[lay])):
            r, c = divmod(i, ncol)
            label = name.removeprefix(pkg) if pkg and name != lay else name
            ax.text(0.3 + c * (width - 0.4) / ncol, y - 0.62 - r * row_h, label,
                    fontsize=8, va="center", family="monospace")
        y = y0 - gap
    order = {lay: i for i, lay in enumerate(LAYERS)}
    pairs = sorted(counts, key=lambda p: (order[p[1]] - order[p[0]], order[p[0]]))
    for k, (src, dst) in enumerate(pairs):
        x = width + 0.4 + 0.6 * k
        upward = order[dst] < order[src]
        y_src = band[src][0] if not upward else band[src][1]
        y_dst = band[dst][1] if not upward else band[dst][0]
        colour = "crimson" if upward else "0.25"
        ax.add_patch(FancyArrowPatch((x, y_src), (x, y_dst), arrowstyle="-|>",
                                     mutation_scale=12, color=colour, lw=1.3))
        ax.text(x + 0.06, (y_src + y_dst) / 2, str(counts[src, dst]), fontsize=8,
                rotation=90, va="center", color=colour)
    ax.text(width + 0.3, 0.0, "arrows: import\nstatements from\none layer\nto another",
            fontsize=7.5, va="bottom")
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)


def _csv_table(head, rows) -> str:
    """An RST ``csv-table`` (every cell quoted, quotes doubled)."""
    buf = io.StringIO()
    csv.writer(buf, quoting=csv.QUOTE_ALL, lineterminator="\n").writerows(rows)
    header = ", ".join(f'"{h}"' for h in head)
    return (f".. csv-table::\n   :header: {header}\n   :widths: auto\n\n"
            + textwrap.indent(buf.getvalue(), "   "))


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    mods = modules()
    edges = imports(mods)
    _draw(mods, edges, OUT / "import_graph.png")
    counts = _layer_counts(edges)
    order = {lay: i for i, lay in enumerate(LAYERS)}
    rows = []
    for src, dst in sorted(counts, key=lambda p: (order[p[0]], order[p[1]])):
        users = sorted({a for a, b in edges if layer(a) == src and layer(b) == dst})
        direction = "down" if order[dst] > order[src] else "**up: against the layering**"
        rows.append((src, dst, str(counts[src, dst]), direction,
                     ", ".join(f"``{u}``" for u in users)))
    (OUT / "import_layers.rst").write_text(
        _csv_table(("from", "to", "imports", "direction", "importing modules"), rows),
        encoding="utf-8")
    roles = [(f"``{name}``", layer(name), first_line(path)) for name, path in mods.items()]
    (OUT / "module_roles.rst").write_text(
        _csv_table(("module", "layer", "role (first line of its docstring)"), roles),
        encoding="utf-8")


if __name__ == "__main__":
    main()
