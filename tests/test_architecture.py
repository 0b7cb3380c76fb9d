"""The package's shape: no import cycles at any depth, and every subpackage imports only the layers below it.

Imports are read from the source (``ast``), inside functions too, and an import of ``a.b.c`` counts as
an import of the package ``a.b`` as well, whose ``__init__`` runs first (unless the importer lies inside
``a.b`` itself). (The root, ``kinematics``, whose
``__init__`` gathers the public names of every layer, runs before anything; it is not counted.)
"""

import ast
from pathlib import Path

import kinematics

ROOT = Path(kinematics.__file__).parent

LAYERS = [
    {"errors"},  # foundation: the exception types,
    {"files"},  # reading untrusted files: regular files only, bounded, never blocking,
    {"_layout"},  # the array layout of batch conversions,
    {"validation"},  # the check_* validators
    {"spatial"},  # rotations, Euler angles, quaternions, transforms, angle wrapping: pure numpy
    {"urdf"},  # URDF reading (hardened) and the one writer, knowing no robot kinds
    {"dh"},  # DH tables, their numpy FK and their URDF layout (table.to_urdf is the contract's)
    {"descriptions"},  # robots/*.toml: the one place that dispatches on kind
    # algorithms: functions of a Robot's interface, or hand-derived closed forms
    {"ik", "velocity", "jacobians", "closed_form"},
    {"robot"},  # Pinocchio: Robot (binding the algorithms as methods), load
    {"workspace", "mobile", "crosscheck"},  # built on robots
    {"viewer", "plotting"},  # meshcat scenes; matplotlib figures and ipywidgets explorers
    {"exercises"},  # teaching: exercise checkers and the student edition of the notebooks
    {"cli"},
]
LAYER = {name: rank for rank, names in enumerate(LAYERS) for name in names}


def layer_of(name: str) -> str:
    """The top-level subpackage (or module) of the module ``name``; "" for the root."""
    return name.split(".")[1] if "." in name else ""


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path) -> set[str]:
    """The package's modules that ``path`` imports, with their parent packages."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            # ``from P import x``: the submodule P.x where there is one, else a name of P (P must have run)
            targets = [f"{module}.{alias.name}" if f"{module}.{alias.name}" in MODULES else module
                       for alias in node.names]
        else:
            continue
        for target in targets:
            if target.split(".")[0] != "kinematics":
                continue
            parts = target.split(".")
            for k in range(2, len(parts) + 1):
                candidate = ".".join(parts[:k])
                # a package the importer lies in has already begun to run: passing through it costs nothing,
                # taking a name from it (``from .. import x``) needs its __init__ finished
                if candidate in MODULES and (k == len(parts) or not name.startswith(candidate + ".")):
                    found.add(candidate)
    found.discard(name)
    return found


MODULES = {module_name(path): path for path in ROOT.rglob("*.py")}
GRAPH = {name: imports(path) for name, path in MODULES.items()}


def test_there_are_no_import_cycles_at_any_depth():
    state: dict[str, int] = {}  # 1 on the current path, 2 done

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                cycle = [*path[path.index(nxt):], nxt] if nxt in path else [node, nxt]
                raise AssertionError("import cycle: " + " → ".join(cycle))
            if nxt not in state:
                visit(nxt, [*path, nxt])
        state[node] = 2

    for name in sorted(GRAPH):
        if name not in state:
            visit(name, [name])


def test_every_subpackage_imports_only_layers_below_it():
    wrong = []
    for name, targets in GRAPH.items():
        if name == "kinematics":  # the package's public names come from every layer
            continue
        top = layer_of(name)
        for target in targets:
            other = layer_of(target)
            if other != top and LAYER[other] >= LAYER[top] and not (
                LAYER[other] == LAYER[top] == LAYER["ik"] and other == "velocity"
            ):
                wrong.append(f"{name} (layer {LAYER[top]}) imports {target} (layer {LAYER[other]})")
    assert not wrong, "\n".join(wrong)


def test_every_module_belongs_to_a_layer():
    assert {layer_of(name) for name in MODULES if name != "kinematics"} == set(LAYER)


def test_the_algorithms_never_import_the_robot():
    for name, targets in GRAPH.items():
        if layer_of(name) in ("ik", "velocity", "jacobians", "closed_form"):
            assert not any(t.startswith("kinematics.robot") for t in targets), name


def test_the_spatial_maths_imports_no_pinocchio():
    for name, path in MODULES.items():
        if layer_of(name) in ("spatial", "errors", "validation", "_layout", "dh", "urdf", "descriptions"):
            assert "pinocchio" not in path.read_text(encoding="utf-8"), name
