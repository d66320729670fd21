"""The architecture: the plug-in at the top of sb3_sail, the experiment layer above it."""

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).parent.parent / "sb3_sail"
HEAVY = ("yaml", "matplotlib", "tensorboard", "sb3_contrib", "imitation")


def imports_of(path: Path) -> set[str]:
    """The sb3_sail modules a file imports at run time (``TYPE_CHECKING`` blocks left out)."""
    tree = ast.parse(path.read_text())
    skipped = {
        id(node)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and isinstance(block.test, ast.Name) and block.test.id == "TYPE_CHECKING"
        for node in ast.walk(block)
    }
    found = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sb3_sail"):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.startswith("sb3_sail")}
    return found


def module_name(path: Path) -> str:
    return ".".join(("sb3_sail", *path.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(".__init__")


def test_import_sb3_sail_loads_none_of_the_experiment_layers_dependencies():
    # SB3 itself imports matplotlib and tensorboard when they are installed: only what sb3_sail adds counts
    code = (
        "import sys\n"
        "import stable_baselines3, stable_baselines3.common.callbacks, stable_baselines3.common.vec_env\n"
        "before = set(sys.modules)\n"
        "import sb3_sail\n"
        f"new = set(sys.modules) - before\n"
        f"print(sorted(m for m in new if m.split('.')[0] in {HEAVY!r} or m.startswith('sb3_sail.experiments')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]"


def test_plug_in_modules_import_nothing_from_the_experiment_layer():
    for path in PACKAGE.glob("*.py"):
        # __init__'s lazy RunSpec is inside a function (checked above); __main__ is the sb3-sail command
        if path.name in ("__init__.py", "__main__.py"):
            continue
        assert not {m for m in imports_of(path) if m.startswith("sb3_sail.experiments")}, path.name


def test_no_import_cycles():
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {name: {m for m in imports_of(path) if m in modules and m != name} for name, path in modules.items()}
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in graph[node]:
            if state.get(nxt) == 1:
                raise AssertionError(" -> ".join([*trail, node, nxt]))
            if nxt not in state:
                visit(nxt, [*trail, node])
        state[node] = 2

    for name in graph:
        if name not in state:
            visit(name, [])


def test_runspec_is_still_importable_from_the_top():
    from sb3_sail import RunSpec
    from sb3_sail.experiments.spec import RunSpec as Same

    assert RunSpec is Same
