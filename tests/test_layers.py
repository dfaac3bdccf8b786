"""The house's layers import one way: no module imports one above it, none imports in a circle, and no beamloco
import hides inside a function (where it would dodge a circle at run time).

The layers, bottom to top (docs/layout.md): what a module may import is its own layer and those
below.  A new module must be given a layer here; the test names it otherwise.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE_DIRS = ("envs", "actuation", "laws", "references", "studies")
"""Sub-packages of ``beamloco`` (the repository root is the package itself)."""

LAYERS: list[tuple[str, ...]] = [
    # 0: constants and pure numpy, no MuJoCo: versions, progress, the executors, the actuation patterns, physical
    # laws, the references
    ("beamloco.versions", "beamloco.progress", "beamloco.executor", "beamloco.actuation*", "beamloco.laws*",
     "beamloco.references*", "beamloco.envs.constants", "beamloco.envs.rotations"),
    # 1: configuration: the modes as data
    ("beamloco.envs.modes*",),
    # 2: what the builders and the env stand on: options, the medium interface, the gait, frame drawing
    ("beamloco.envs.options", "beamloco.envs.media.base", "beamloco.envs.gait", "beamloco.envs.helix",
     "beamloco.envs.view", "beamloco.envs.registration"),
    # 3: model builders: the beam, the scene parts, the media, the whole model
    ("beamloco.envs.beam",),
    ("beamloco.envs.parts", "beamloco.envs.terrain"),
    ("beamloco.envs.media.ground", "beamloco.envs.media.water", "beamloco.envs.media.sand",
     "beamloco.envs.media.rft", "beamloco.envs.media"),
    ("beamloco.envs.model",),
    # 4: the environment
    ("beamloco.envs.beam_env", "beamloco.envs"),
    ("beamloco",),
    # 5: running, filming, reporting; the other interfaces
    ("beamloco.envs.runner", "beamloco.convergence", "beamloco.warp_vec", "beamloco.envs.render", "beamloco.dm", "beamloco.rl",
     "beamloco.report", "beamloco.gallery", "beamloco.comparison"),
    ("beamloco.reproduce",),
    # 6: the command line and the studies
    ("beamloco.studies*", "beamloco.cli", "beamloco.__main__"),
]


def _modules() -> dict[str, pathlib.Path]:
    out = {}
    for path in ROOT.glob("*.py"):
        name = "beamloco" if path.stem == "__init__" else f"beamloco.{path.stem}"
        out[name] = path
    for folder in PACKAGE_DIRS:
        for path in (ROOT / folder).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            parts = parts[:-1] if parts[-1] == "__init__" else parts
            out[".".join(("beamloco", *parts))] = path
    return out


MODULES = _modules()


def layer_of(module: str) -> int:
    for i, names in enumerate(LAYERS):
        for pattern in names:
            if module == pattern or (pattern.endswith("*") and (module == pattern[:-1] or
                                                                module.startswith(pattern[:-1] + "."))):
                return i
    raise AssertionError(f"{module} has no layer: give it one in tests/test_layers.py LAYERS")


def _imports(path: pathlib.Path, module: str) -> list[tuple[str, int, bool]]:
    """(imported beamloco module, line, inside a function) for every import statement of ``path``."""
    tree = ast.parse(path.read_text())
    package = module if path.stem == "__init__" else module.rsplit(".", 1)[0]
    out = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, in_function) for a in child.names if a.name.split(".")[0] == "beamloco")
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    base = ".".join(package.split(".")[: len(package.split(".")) - child.level + 1] + ([base] if base else []))
                if base.split(".")[0] == "beamloco":
                    for a in child.names:  # "from beamloco.envs import render" imports a module
                        target = f"{base}.{a.name}"
                        out.append((target if target in MODULES else base, child.lineno, in_function))
            visit(child, inner)

    visit(tree, False)
    return out


GRAPH = {m: _imports(p, m) for m, p in MODULES.items()}


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_go_down_only(module: str) -> None:
    mine = layer_of(module)
    for target, line, _ in GRAPH[module]:
        if target == module:
            continue
        assert target in MODULES, f"{module}:{line} imports {target}, which is not a module of the package"
        assert layer_of(target) <= mine, (
            f"{module} (layer {mine}) imports {target} (layer {layer_of(target)}) at line {line}: an import upward"
        )


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_beamloco_import_hides_in_a_function(module: str) -> None:
    hidden = [(t, line) for t, line, in_function in GRAPH[module] if in_function]
    if module == "beamloco":  # the facade's lazy attributes (PEP 562 __getattr__), documented there
        hidden = [(t, line) for t, line in hidden if t not in ("beamloco.envs.beam_env", "beamloco.envs.gait")]
    assert not hidden, f"{module} imports inside functions: {hidden}"


def test_the_import_graph_has_no_cycle() -> None:
    edges = {m: {t for t, _, _ in GRAPH[m] if t in MODULES and t != m} for m in MODULES}
    # a package imports its own modules, which import their package's __init__ implicitly: not a cycle to count
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                cycle = stack[stack.index(t):] + [t]
                raise AssertionError(f"import cycle: {' -> '.join(cycle)}")
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(MODULES):
        if m not in state:
            visit(m)


def test_the_layers_name_only_modules_that_exist() -> None:
    for names in LAYERS:
        for pattern in names:
            stem = pattern.rstrip("*")
            assert any(m == stem or m.startswith(stem + ".") for m in MODULES), pattern
