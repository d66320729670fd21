"""
How each LunarLander run's best (or final) policy ends its episodes on gymnasium's LunarLander: it lands
(comes to rest uncrashed; on the pad or not), crashes, flies out of view, or is still flying at
the time limit (hovering: the survival bias). Same episodes as the run's final evaluation of its
best policy (seed and order), so the mean return is the first ``--episodes`` of ``result.json``'s.

    python benchmarks/landing_outcomes.py benchmarks/runs/lunar_lander_study \
        --write benchmarks/results/lunar_lander_outcomes.md
    python benchmarks/landing_outcomes.py runs/lunar-as-last --which final   # the policy at the end of training
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail import RunSpec
from sb3_sail.experiments.checkpoint import atomic_text
from sb3_sail.experiments.runner import FINAL_SEED, env_maker, load_run_policy


def outcomes(run: Path, episodes: int, which: str = "best") -> list[dict[str, Any]]:
    """:return: per episode: outcome, on the pad, length, return, final height (gymnasium's ``obs[1]``)"""
    spec = RunSpec.from_dict(json.loads((run / "spec.json").read_text()))
    policy, env = load_run_policy(run, which), env_maker(spec)()
    out = []
    for episode in range(episodes):
        obs, _ = env.reset(seed=FINAL_SEED + spec.seed if episode == 0 else None)
        total, steps, terminated, truncated = 0.0, 0, False, False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total, steps = total + float(reward), steps + 1
        lander = env.unwrapped
        if lander.game_over:
            outcome = "crashed"
        elif terminated:
            outcome = "flew out" if abs(obs[0]) >= 1.0 else "landed"
        else:
            outcome = "time limit"
        on_pad = bool(lander.helipad_x1 <= lander.lander.position.x <= lander.helipad_x2)
        out.append({"outcome": outcome, "on_pad": on_pad, "steps": steps, "return": total, "height": float(obs[1])})
    env.close()
    return out


def _row(label: str, episodes: list[dict[str, Any]]) -> str:
    def count(name: str) -> list[dict[str, Any]]:
        return [e for e in episodes if e["outcome"] == name]

    landed, crashed, flying = count("landed"), count("crashed"), count("time limit")
    cells = [
        f"{len(landed)} ({sum(e['on_pad'] for e in landed)})",
        f"{len(crashed)}" + (f" (step {np.mean([e['steps'] for e in crashed]):.0f})" if crashed else ""),
        f"{len(count('flew out'))}",
        f"{len(flying)}"
        + (
            f" (height {np.mean([e['height'] for e in flying]):.2f}, {sum(e['on_pad'] for e in flying)} over the pad)"
            if flying
            else ""
        ),
        f"{np.mean([e['return'] for e in episodes]):.1f}",
    ]
    return f"| {label} | {len(episodes)} | " + " | ".join(cells) + " |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path, help="a benchmark folder with LunarLander runs")
    parser.add_argument("--episodes", type=int, default=10, help="episodes per run (the first of its final evaluation)")
    parser.add_argument("--write", type=Path, default=None, help="also write the tables to this file")
    parser.add_argument("--which", choices=("best", "final"), default="best", help="which policy (default: %(default)s)")
    args = parser.parse_args()

    per_run, per_config = [], defaultdict(list)
    for result_file in sorted(args.root.glob("LunarLander*/*/seed_*/result.json")):
        run = result_file.parent
        episodes = outcomes(run, args.episodes, args.which)
        expected = json.loads(result_file.read_text())[args.which]["returns"][: args.episodes]
        if not np.allclose([e["return"] for e in episodes], expected):
            raise RuntimeError(f"{run}: the episodes differ from the run's own evaluation; not the same policy or seeds.")
        name = run.relative_to(args.root)
        per_run.append(_row(str(name), episodes))
        per_config[str(name.parent)] += episodes
    header = [
        "| run | episodes | landed (on the pad) | crashed (mean step) | flew "
        "out | time limit (mean final height, over the pad) | mean return |",
        "|---|---|---|---|---|---|---|",
    ]
    text = (
        "\n".join(
            [
                f"How the {args.which} policies end their episodes on gymnasium's "
                f"LunarLander (`python benchmarks/landing_outcomes.py {args.root}"
                f"{' --which final' if args.which == 'final' else ''}`): "
                f"the first {args.episodes} episodes of each run's final "
                f"evaluation of its {args.which} policy. Landed: came to rest uncrashed, "
                "which ends gymnasium's episode; time limit: still flying after 1000 "
                "steps (height 0 is the pad's level, with the legs just touching).",
                "",
                "Per configuration, all seeds together:",
                "",
                *header,
                *(_row(config, episodes) for config, episodes in sorted(per_config.items())),
                "",
                "Per run:",
                "",
                *header,
                *per_run,
            ]
        )
        + "\n"
    )
    print(text)
    if args.write:
        atomic_text(args.write, text)


if __name__ == "__main__":
    main()
