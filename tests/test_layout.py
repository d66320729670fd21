"""The architecture: the plug-in grouped by role, the experiment layer above it, no import circle."""

import ast
import subprocess
import sys
from pathlib import Path

import sb3_sail

PACKAGE = Path(__file__).parent.parent / "sb3_sail"
HEAVY = ("yaml", "matplotlib", "tensorboard", "sb3_contrib", "imitation")
#: what ``import sb3_sail`` gave in version 0.9.0: the public API stays
PUBLIC_090 = {
    "ENV_REWARD_KEY", "METHODS", "PAPER_METHODS", "REWARD_METHODS", "AbsorbingIndicatorWrapper", "AbsorbingStateWrapper",
    "BCRegularizer", "Demonstrations", "Discriminator", "RewardMethod", "SAILCallback", "SAILReplayBuffer",
    "SAILReplayCallback", "SAILReward", "SAILWrapper", "SupportEstimator", "UnclippedActions", "VecSAILWrapper",
    "__version__", "load_demos", "lunar_lander_id", "pad_absorbing", "pretrain_policy", "resolve_env_id",
}  # fmt: skip
#: added since, and kept
PUBLIC_ADDED = {"CollapseMonitor", "CollapseWarning", "WatchEvaluations", "Recipe"}  # 0.12, 0.14, 0.15


def module_name(path: Path) -> str:
    return ".".join(("sb3_sail", *path.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(".__init__")


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def imports_of(path: Path) -> set[str]:
    """
    The sb3_sail modules a file imports, ``TYPE_CHECKING`` blocks included, each with the packages above it (importing
    ``sb3_sail.envs.wrapper`` runs ``sb3_sail/envs/__init__.py``); ``from package import name`` counts the module
    ``name`` where it is one.
    """
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names: list[str] = []
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sb3_sail"):
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in MODULES]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names if a.name.startswith("sb3_sail")]
        for name in names:
            parts = name.split(".")
            found |= {".".join(parts[:i]) for i in range(2, len(parts) + 1)}
    return found & set(MODULES)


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
    for name, path in MODULES.items():
        if name.startswith("sb3_sail.experiments") or name == "sb3_sail.__main__":  # __main__ is the sb3-sail command
            continue
        assert not {m for m in imports_of(path) if m.startswith("sb3_sail.experiments")}, name


def test_no_import_cycles():
    # a module's own packages are already being imported when it imports them: no edge
    graph = {name: {m for m in imports_of(p) if m != name and not name.startswith(m + ".")} for name, p in MODULES.items()}
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                raise AssertionError(" -> ".join([*trail, node, nxt]))
            if nxt not in state:
                visit(nxt, [*trail, node])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [])


def test_the_plug_in_is_grouped_by_role():
    top = {p.name for p in PACKAGE.iterdir() if not p.name.startswith("__pycache__")}
    assert {"envs", "rewards", "demos", "experiments", "callbacks.py", "buffers.py"} <= top
    assert not {"wrapper.py", "vec_wrapper.py", "reward.py", "callback.py", "replay_buffer.py", "inference.py"} & top


def test_the_public_api_is_that_of_090_and_what_was_added_since():
    assert set(sb3_sail.__all__) == PUBLIC_090 | PUBLIC_ADDED
    assert all(hasattr(sb3_sail, name) for name in PUBLIC_090 | PUBLIC_ADDED)
