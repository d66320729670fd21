"""The demonstrations shipped in sb3_sail/data/demos: loadable, valid, documented."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from sb3_sail import load_demos, resolve_env_id
from sb3_sail.data import shipped_names

FOLDER = Path(__file__).parent.parent / "sb3_sail" / "data" / "demos"
DEMOS = sorted(FOLDER.glob("**/*.npz"))
IDS = [p.relative_to(FOLDER).with_suffix("").as_posix() for p in DEMOS]
REQUIRED = {
    "env_id",
    "expert",
    "expert_return_mean",
    "expert_return_std",
    "expert_eval_episodes",
    "n_episodes",
    "seed",
    "versions",
}


def make_env(env_id: str) -> gym.Env:
    try:
        return gym.make(resolve_env_id(env_id))
    except (gym.error.DependencyNotInstalled, ImportError) as error:
        pytest.skip(f"{env_id} needs an extra: {error}")


def test_there_are_shipped_demonstrations():
    assert any(p.stem.startswith("LunarLander") for p in DEMOS)


def test_every_file_is_a_shipped_name():
    assert shipped_names() == sorted(IDS)
    assert "Hopper-v4/unclipped" in IDS and load_demos("shipped:Hopper-v4/unclipped").metadata["env_id"] == "Hopper-v4"


@pytest.mark.parametrize("path", DEMOS, ids=IDS)
def test_loads_validates_and_has_complete_metadata(path):
    demos = load_demos(path)
    missing = REQUIRED - set(demos.metadata)
    assert not missing, f"{path.name} lacks metadata {sorted(missing)}"
    assert {"gymnasium", "sb3_sail", "numpy"} <= set(demos.metadata["versions"])
    assert demos.n_trajectories == demos.metadata["n_episodes"]
    env = make_env(demos.metadata["env_id"])
    demos.validate(env.observation_space, env.action_space)


def test_lunar_lander_heuristic_demos_land():
    demos = load_demos(next(p for p in DEMOS if p.stem.startswith("LunarLander")))
    assert demos.metadata["expert_return_mean"] > 200
    assert demos.n_trajectories >= 10


LOCOMOTION = [p for p in DEMOS if p.relative_to(FOLDER).parts[0].split("-")[0] in ("Hopper", "HalfCheetah", "Walker2d", "Ant")]


@pytest.mark.parametrize("path", LOCOMOTION, ids=[p.relative_to(FOLDER).as_posix() for p in LOCOMOTION])
def test_locomotion_experts_do_not_fall(path):
    # An expert that falls ends its episodes early; the paper's trajectories are 1000 pairs each.
    demos = load_demos(path)
    assert demos.n_trajectories >= 8 and set(demos.lengths.tolist()) == {1000}
    assert not demos.terminal.any()


def test_humanoid_demos_follow_the_protocol_and_say_that_the_expert_falls():
    path = next((p for p in DEMOS if p.stem.startswith("Humanoid")), None)
    if path is None:
        pytest.skip("no Humanoid demonstrations shipped")
    demos = load_demos(path)
    # The paper's 80 trajectories, stored as the protocol uses them: every 20th pair.
    assert demos.n_trajectories >= 80 and demos.metadata["subsample_every"] == 20
    lengths = np.asarray(demos.metadata["episode_lengths"])
    assert len(lengths) == demos.n_trajectories
    assert np.all(np.abs(demos.lengths - lengths / 20) <= 1)
    # An episode that ends before the 1000-step limit is a fall, and the file must say so.
    assert np.array_equal(demos.terminal, lengths < 1000)
    if demos.terminal.any():
        assert "falls" in demos.metadata["note"]


@pytest.mark.parametrize("path", [p for p in DEMOS if p.stem.endswith("-v4")], ids=lambda p: p.stem)
def test_v5_tasks_take_the_v4_demonstrations_or_refuse_them_clearly(path):
    pytest.importorskip("mujoco")
    v5 = path.stem.removesuffix("-v4") + "-v5"
    if v5 not in gym.registry:
        pytest.skip(f"{v5} needs gymnasium 1.x")
    env = make_env(v5)
    demos = load_demos(path)
    # measured on gymnasium 1.4: these keep the -v4 observation; Reacher, Ant and Humanoid do not
    if path.stem.removesuffix("-v4") in ("Hopper", "HalfCheetah", "Walker2d"):
        demos.validate(env.observation_space, env.action_space)
    else:
        with pytest.raises(ValueError, match="shape") as error:  # a clear refusal, not a crash
            demos.validate(env.observation_space, env.action_space)
        assert str(env.observation_space.shape) in str(error.value)


UNCLIPPED = [p for p in DEMOS if p.stem != p.parent.name and p.parent != FOLDER]


@pytest.mark.parametrize("path", UNCLIPPED, ids=[p.relative_to(FOLDER).as_posix() for p in UNCLIPPED])
def test_the_second_sets_hold_the_policys_actions_before_clipping(path):
    """The paper's code recorded the Gaussian's mean, which often lies past the bounds: these files keep it."""
    demos = load_demos(path)
    assert "unclipped" in demos.metadata["actions"]
    beyond = float(np.mean(np.abs(demos.acts) > 1.0))
    assert beyond > 0.1 and np.abs(demos.acts).max() > 2.0


FIRST_SETS = [p for p in DEMOS if p.parent == FOLDER and not p.stem.startswith("LunarLander")]


@pytest.mark.parametrize("path", FIRST_SETS, ids=[p.stem for p in FIRST_SETS])
def test_the_tasks_own_sets_hold_executed_actions_so_clipping_them_changes_nothing(path):
    """expert_actions='executed' clips the expert's actions: on these files it is the identity, so their results stand."""
    demos = load_demos(path)
    space = make_env(demos.metadata["env_id"]).action_space
    assert np.array_equal(demos.clip_actions(space).acts, demos.acts)
