"""The architecture (docs/architecture.md): the import graph of rolldesign/ has no cycle, imports go down
the layers only, modules stay the size of an idea, and no submodule shadows a public name.

The graph is read with `ast`: every import counts, also inside functions; imports under
``if TYPE_CHECKING:`` do not (they never run).
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "rolldesign"

#: Largest module, in lines (a module is the size of one idea).
MAX_LINES = 400

DOC = ROOT / "docs" / "architecture.md"


def _layer_table() -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The layer table of docs/architecture.md (its one source): the rows of the table under "## The
    layers", lowest first; the second column lists the modules as backticked names relative to the
    package, ``x.*`` for everything below package ``x``."""
    text = DOC.read_text(encoding="utf-8")
    section = text.split("\n## The layers", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|")][2:]  # past the header and rule
    layers = []
    for row in rows:
        cells = [cell.strip() for cell in row.strip("|").split("|")]
        layers.append((cells[0], tuple(re.findall(r"`([^`]+)`", cells[1]))))
    return tuple(layers)


#: The layers, lowest first. A module may import from its own layer and the ones below, never above.
#: Exact names before patterns, so e.g. ``car.tir`` (tyre data) sits below the rest of ``car.*`` (inputs).
#: A module not matched here (a new one) is held to the cycle rule and the explicit rules below only;
#: give it its layer in docs/architecture.md.
LAYERS = _layer_table()


def test_the_layer_table_is_read_from_the_architecture_page():
    names = [name for name, _ in LAYERS]
    assert names[0] == "base" and names[-1] == "command line" and len(names) == len(set(names)) >= 8
    assert all(modules for _, modules in LAYERS)
    named = {m for _, ms in LAYERS for m in ms}
    unplaced = [m for m in modules() if m and layer_of(m) is None]
    assert unplaced == []  # every module of the package has its row
    assert {"params", "car.*", "compute.*", "cli.*", "model.*"} <= named


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)  # "" for rolldesign/__init__.py


@cache
def modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for n in ast.walk(node))
    return skip


def _known(name: str) -> str | None:
    """The module of rolldesign that ``name`` (relative to the package) is, or lies in."""
    while name not in modules():
        if "." not in name:
            return "" if name == "" else None
        name = name.rpartition(".")[0]
    return name


@cache
def graph() -> dict[str, set[str]]:
    """Module -> the modules of rolldesign it imports (names relative to the package, "" = the package)."""
    edges: dict[str, set[str]] = {}
    for name, path in modules().items():
        tree = ast.parse(path.read_text(), str(path))
        skip = _type_checking_nodes(tree)
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        targets: set[str] = set()
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.Import):
                found = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".") if package else []
                    base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                    module = ".".join([*base, *([node.module] if node.module else [])])
                    found = [module, *(f"{module}.{a.name}".lstrip(".") for a in node.names)]
                    found = [f"rolldesign.{m}" if m else "rolldesign" for m in found]
                else:
                    module = node.module or ""
                    found = [module, *(f"{module}.{a.name}" for a in node.names)]
            else:
                continue
            for full in found:
                if full != "rolldesign" and not full.startswith("rolldesign."):
                    continue
                target = _known(full.removeprefix("rolldesign").removeprefix("."))
                # a module's own package (or an ancestor) is not an edge: Python runs it first anyway
                if target is None or target == name or name.startswith(f"{target}.") or target == "":
                    continue
                targets.add(target)
        edges[name] = targets
    return edges


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def layer_of(module: str) -> int | None:
    """Index in `LAYERS` (exact names before patterns), None for a module no layer names."""
    for i, (_, names) in enumerate(LAYERS):
        if module in names:
            return i
    for i, (_, names) in enumerate(LAYERS):
        if any(n.endswith(".*") and module.startswith(n[:-1]) for n in names):
            return i
    return None


def test_the_graph_is_read_from_the_real_imports():
    edges = graph()
    # one module-level and one function-level import of each kind the rules below rely on
    assert "model.registry" in edges["model.compiled"]
    assert "model.guards" in edges["model.three_dof"]  # imported inside state_space
    assert "analysis.transient" in edges["plots.transient"]  # `from ..analysis import transient`
    assert "optimization.result" not in edges["optimization.encoding"]  # under TYPE_CHECKING only
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycle_anywhere():
    assert _cycles(graph()) == []


#: The one kind of upward edge: a result object's ``.figure()`` convenience method calls its figure
#: function in plots/ by a function-level import (never at module level: see the test below).
FIGURE_METHODS = {
    ("analysis.diagram", "plots.handling"),  # HandlingDiagram.figure
    ("analysis.local_sensitivity", "plots.elasticities"),  # Sensitivity.figure
    ("analysis.parameter_sweep", "plots.carpet"),  # Sweep.figure
    ("optimization.pareto_front", "plots.front"),  # ParetoFront.figure
}


def test_imports_go_down_the_layers():
    wrong = []
    for module, targets in graph().items():
        mine = layer_of(module)
        for target in targets:
            theirs = layer_of(target)
            if (module, target) in FIGURE_METHODS:
                continue
            if mine is not None and theirs is not None and theirs > mine:
                wrong.append(f"{module} ({LAYERS[mine][0]}) imports {target} ({LAYERS[theirs][0]})")
    assert wrong == []


def test_explicit_layer_rules():
    edges = graph()
    above_model = ("analysis", "optimization", "plots", "report", "cli")

    def reaches(module: str, prefixes: tuple[str, ...]) -> list[str]:
        return [t for t in edges[module] if any(t == p or t.startswith(f"{p}.") for p in prefixes)]

    for module in edges:
        if module == "model" or module.startswith("model."):
            assert reaches(module, above_model) == [], module
        if module.startswith(("plots", "report")):
            assert reaches(module, ("cli",)) == [], module
        if module.startswith(("analysis", "optimization")):
            assert [t for t in reaches(module, ("plots", "cli")) if (module, t) not in FIGURE_METHODS] == [], module
    equations = [m for m in edges if m.startswith("model.") and LAYERS[layer_of(m)][0] == "equations"]
    assert {"model.handling", "model.three_dof", "model.nonlinear", "model.guards"} <= set(equations)
    # the static loads and the tyre equations sit below the car inputs, which read stiffnesses off .tir files
    assert {LAYERS[layer_of(m)][0] for m in ("model.geometry", "model.magic_formula", "car.tir")} == {"tyre data"}
    # compiled computation knows no model: the model and everything above it call it
    assert [(m, t) for m in edges if m.startswith("compute") for t in edges[m] if not t.startswith("compute")] == [
        (m, t) for m in edges if m.startswith("compute") for t in edges[m] if LAYERS[layer_of(t)][0] == "base"
    ]


def test_the_analyses_and_the_optimiser_load_without_the_figures():
    """The figure methods import plots/ when called, so the analyses and the optimiser (and the model)
    load without matplotlib."""
    code = (
        "import sys, rolldesign.analysis.diagram, rolldesign.analysis.local_sensitivity, "
        "rolldesign.analysis.parameter_sweep, rolldesign.analysis.transient, rolldesign.optimization.pareto_front\n"
        "print(sorted(m for m in sys.modules if m.startswith(('matplotlib', 'rolldesign.plots', 'rolldesign.cli'))))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_every_figure_function_lives_in_plots():
    outside = []
    for name, path in modules().items():
        if name.startswith("plots"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            # save_figure (output.py) writes any figure; .figure() methods delegate to plots/
            if isinstance(node, ast.FunctionDef) and node.name.endswith("_figure") and node.name != "save_figure":
                outside.append(f"{name}.{node.name}")
            if isinstance(node, (ast.Import, ast.ImportFrom)) and "matplotlib" in ast.unparse(node):
                if name != "output":  # save_figure closes the figure it wrote
                    outside.append(f"{name}: {ast.unparse(node)}")
    assert outside == []


def test_modules_are_the_size_of_an_idea():
    sizes = {name: len(path.read_text().splitlines()) for name, path in modules().items()}
    assert {name: n for name, n in sizes.items() if n > MAX_LINES} == {}


#: Public functions of the top level, and names reserved for them (no module may take these names).
PUBLIC_FUNCTIONS = ("optimize", "optimize_many", "load_study", "sensitivity", "sweep", "pareto", "evaluate", "load")
RESERVED = ("check", "save")


def _bound_names(path: Path) -> set[str]:
    """Names a package's __init__ binds: its imports and definitions, and the keys of a PEP 562 `_LAZY`."""
    tree = ast.parse(path.read_text())
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.ImportFrom):
            names.update(a.asname or a.name for a in node.names)
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
    import rolldesign

    if path == PACKAGE / "__init__.py":
        names.update(rolldesign._LAZY)
    return names


def test_no_submodule_shadows_a_public_name():
    """``import rolldesign.x.y`` sets attribute ``y`` of ``rolldesign.x``: no submodule may be named like a
    name its package exports (issue 18: ``rd.optimize`` was sometimes the subpackage)."""
    clashes = []
    for name, path in modules().items():
        if path.name != "__init__.py":
            continue
        prefix = f"{name}." if name else ""
        children = {m[len(prefix) :] for m in modules() if m.startswith(prefix) and "." not in m[len(prefix) :] and m}
        for child in children & _bound_names(path):
            clashes.append(f"rolldesign.{prefix}{child}")
    leaves = {m.rpartition(".")[2] for m in modules()}
    assert clashes == []
    assert leaves & {*PUBLIC_FUNCTIONS, *RESERVED} == set()


_ORDERS = {
    "subpackages first": """
import rolldesign.optimization, rolldesign.optimization.solve, rolldesign.optimization.pareto_front
import rolldesign.analysis.local_sensitivity, rolldesign.analysis.parameter_sweep, rolldesign.model.evaluation
import rolldesign as rd
""",
    "functions first": """
import rolldesign as rd
fns = (rd.optimize, rd.load_study, rd.sensitivity, rd.sweep, rd.pareto, rd.evaluate, rd.optimize_many)
import rolldesign.optimization, rolldesign.analysis.local_sensitivity, rolldesign.analysis.parameter_sweep
import rolldesign.optimization.pareto_front, rolldesign.model
""",
    "interleaved": """
import rolldesign as rd
study = rd.load_study(EXAMPLES / "default_study.toml")
from rolldesign.optimization import study as study_module, problem, solve
from rolldesign.analysis import local_sensitivity, parameter_sweep, transient, diagram
""",
}


@pytest.mark.parametrize("order", sorted(_ORDERS))
def test_top_level_functions_stay_functions_in_any_import_order(order):
    """In a fresh interpreter per order; the interleaved one also calls them (the others only import)."""
    code = f"""
from pathlib import Path
EXAMPLES = Path({str(PACKAGE / "examples")!r})
CALL = {order == "interleaved"}
{_ORDERS[order]}
import types
for name in {PUBLIC_FUNCTIONS!r}:
    value = getattr(rd, name)
    assert isinstance(value, types.FunctionType), (name, value)
if CALL:
    vehicle, design = rd.load(EXAMPLES / "sedan.toml")
    result = rd.optimize(rd.load_study(EXAMPLES / "default_study.toml"))
    assert result.success, result.message
    s = rd.sensitivity(vehicle, design, 27.0, metrics=["understeer_gradient"])
    w = rd.sweep(vehicle, design, 27.0, {{"roll_stiffness_front": [30e3, 40e3]}}, metrics=["understeer_gradient"])
    assert type(s).__name__ == "Sensitivity" and type(w).__name__ == "Sweep"
print("ok")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["ok"]
