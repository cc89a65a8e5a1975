"""The package's layers import downward only (ARCHITECTURE.md, "Layers"): the import graph
between the subpackages has no cycle and no import from a lower layer into a higher one;
nor has the graph between the modules (files), also within one subpackage.

Every `import` / `from ... import` of a `drake_launch` module is counted, also those inside
functions (a cycle hidden in a function is still a cycle).
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "drake_launch"

#: Layer of each top-level module or subpackage, lowest first (ARCHITECTURE.md).
LAYERS = {
    "errors": 0, "cache": 0,
    "scenario": 1, "forces": 1, "occupants": 1,
    "geometry": 2,
    "waves": 3,
    "model": 4,
    "hydro": 5, "contact": 5, "ship": 5, "wind": 5,
    "diagram": 6,
    "sim": 7,
    "output": 8, "stability": 8, "viz": 8, "sweep": 8,
    "cli": 9, "__init__": 9,
}
#: Imports allowed to run back up, with the reason (at most two).
ALLOWED_UPWARD: dict[tuple[str, str], str] = {}


def _unit(module: str) -> str:
    """'drake_launch.hydro.drag' -> 'hydro'; 'drake_launch' -> '__init__'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def imports():
    """(importing unit, imported unit, file, line) of every package-internal import."""
    out = []
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        module = ".".join(rel.parts)
        if module.endswith(".__init__"):
            module = module[: -len(".__init__")]
        src = _unit(module)
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            for t in targets:
                if t.startswith("drake_launch.") and _unit(t) in LAYERS:
                    dst = _unit(t)
                    if dst != src:
                        out.append((src, dst, path.name, node.lineno))
                    break
    return out


def _modules(package: Path) -> dict[str, Path]:
    """Dotted name → file of every module of the package (a package is its __init__.py)."""
    out = {}
    for path in package.rglob("*.py"):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def module_imports():
    """(importing module, imported module, file, line) of every package-internal import,
    each resolved to the module (file) it names: ``from a.b import c`` to ``a.b.c`` when
    that is a module, else to ``a.b``; relative imports resolved against the importer."""
    modules = _modules(PACKAGE)
    out = []
    for module, path in modules.items():
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base
                           for a in node.names]
            for target in targets:
                while target not in modules and "." in target:
                    target = target.rpartition(".")[0]
                if target in modules and target != module:
                    out.append((module, target, str(path.relative_to(PACKAGE.parent)),
                                node.lineno))
    return out


def test_every_unit_has_a_layer():
    units = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
             if (p.is_dir() and (p / "__init__.py").exists()) or p.suffix == ".py"}
    assert units <= set(LAYERS), f"give these a layer: {sorted(units - set(LAYERS))}"


def test_no_import_runs_back_up():
    upward = [(s, d, f, n) for s, d, f, n in imports()
              if LAYERS[d] > LAYERS[s] and (s, d) not in ALLOWED_UPWARD]
    assert not upward, "imports from a lower into a higher layer:\n" + "\n".join(
        f"  {f}:{n}: {s} (layer {LAYERS[s]}) imports {d} (layer {LAYERS[d]})"
        for s, d, f, n in upward)
    assert len(ALLOWED_UPWARD) <= 2


def test_no_cycle_between_subpackages():
    g = nx.DiGraph()
    g.add_edges_from((s, d) for s, d, _, _ in imports())
    cycles = list(nx.simple_cycles(g))
    assert not cycles, f"import cycles: {cycles}"


def test_no_cycle_between_modules():
    g = nx.DiGraph()
    where = {}
    for s, d, f, n in module_imports():
        g.add_edge(s, d)
        where.setdefault((s, d), f"{f}:{n}")
    cycles = list(nx.simple_cycles(g))
    assert not cycles, "import cycles between modules:\n" + "\n".join(
        "  " + " -> ".join(c + [c[0]]) + "  (" + ", ".join(
            where[(a, b)] for a, b in zip(c, c[1:] + c[:1], strict=True)) + ")"
        for c in cycles)


def test_the_check_can_fail(tmp_path, monkeypatch):
    """A planted upward import is found (the test is not vacuous)."""
    fake = tmp_path / "drake_launch"
    (fake / "geometry").mkdir(parents=True)
    (fake / "geometry" / "__init__.py").write_text("")
    (fake / "geometry" / "bad.py").write_text(
        "def f():\n    from drake_launch.diagram.launch_diagram import make_launch_diagram\n")
    monkeypatch.setattr(f"{__name__}.PACKAGE", fake)
    assert ("geometry", "diagram", "bad.py", 2) in imports()


def test_the_module_check_can_fail(tmp_path, monkeypatch):
    """A cycle between two modules of one subpackage, one import inside a function, is
    found (the test is not vacuous)."""
    fake = tmp_path / "drake_launch"
    (fake / "hydro").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "hydro" / "__init__.py").write_text("")
    (fake / "hydro" / "a.py").write_text("from drake_launch.hydro.b import f\n")
    (fake / "hydro" / "b.py").write_text("def f():\n    from drake_launch.hydro import a\n")
    monkeypatch.setattr(f"{__name__}.PACKAGE", fake)
    found = {(s, d) for s, d, _, _ in module_imports()}
    assert found == {("drake_launch.hydro.a", "drake_launch.hydro.b"),
                     ("drake_launch.hydro.b", "drake_launch.hydro.a")}
    with pytest.raises(AssertionError, match="drake_launch.hydro.a"):
        test_no_cycle_between_modules()
