"""
The README's two tables, made from committed data: the results (task x method, from each
current study's ``results.csv``) and the LunarLander example's seeds (from
``benchmarks/results/lunar_lander_example.json``, which ``lunar_lander_example.py`` writes).

    python benchmarks/readme_tables.py            # print them
    python benchmarks/readme_tables.py --write    # put them into README.md, between their markers
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from sb3_sail.experiments.aggregate import score_sets
from sb3_sail.experiments.compare import compare
from sb3_sail.experiments.study import read_study
from sb3_sail.experiments.tables import summarize

ROOT = Path(__file__).parent.parent
STUDIES = ("docs/results/mujoco", "docs/results/offpolicy", "docs/results/lunar_lander")
EXAMPLE = ROOT / "benchmarks" / "results" / "lunar_lander_example.json"


def _against_gail(rows: list[dict]) -> dict[str, str]:
    """:return: per task, SAIL-b − GAIL with its interval and what it resolves, where the study has both"""
    per_task = score_sets(rows, per_task=True)
    cells = {}
    for task, sets in per_task.items():
        if "sail-b" in sets and "gail" in sets:
            result = compare(sets["sail-b"].per_task[0], sets["gail"].per_task[0])
            d = result.difference
            verdict = result.verdict if result.resolved else "none resolved"
            cells[task] = f"{d.point:+.2f} [{d.low:+.2f}, {d.high:+.2f}] {verdict}"
    return cells


def results_table(threshold: float = 0.9) -> str:
    """
    :return: per task and method of the current studies: the normalised final return over seeds, seeds near the
        expert, and on SAIL-b's row its difference from GAIL's where the study has both (``compare``)
    """
    lines = [
        "| task | method | algorithm, steps | normalised return, mean over seeds | seeds at >= 0.9 | SAIL-b − GAIL |",
        "|---|---|---|---|---|---|",
    ]
    for folder in STUDIES:
        rows = read_study(ROOT / folder).rows
        against = _against_gail(rows)
        for task, by_method in summarize(rows).items():
            for s in by_method.values():
                reached = sum(n >= threshold for n in s.normalized_seeds)
                budget = f"{s.algo.upper()}, {s.steps / 1e6:g}M"
                versus = against.get(task, "") if s.method == "sail-b" else ""
                lines.append(f"| {task} | {s.label} | {budget} | {s.normalized:.2f} | {reached}/{len(s.seeds)} | {versus} |")
    return "\n".join(lines)


def example_table() -> str:
    """:return: the LunarLander example's seeds: return, share of episodes landed, wall time"""
    done = json.loads(EXAMPLE.read_text())
    lines = ["| seed | return (50 episodes) | episodes landed (return >= 200) | wall time |", "|---|---|---|---|"]
    for seed, r in sorted(done.items()):
        lines.append(f"| {seed} | {r['mean']:.1f} ± {r['std']:.1f} | {r['landed']:.0%} | {r['wall_s'] / 60:.1f} min |")
    return "\n".join(lines)


def fill(text: str, name: str, table: str) -> str:
    """:return: ``text`` with the block between ``<!-- name -->`` and ``<!-- /name -->`` replaced by ``table``"""
    pattern = re.compile(rf"(<!-- {name} -->\n)(?:.*?\n)?(<!-- /{name} -->)", re.S)
    if not pattern.search(text):
        raise ValueError(f"README.md has no <!-- {name} --> ... <!-- /{name} --> block.")
    return pattern.sub(lambda m: m[1] + table + "\n" + m[2], text)


def readme(text: str) -> str:
    """:return: the README with both tables as the data gives them"""
    return fill(fill(text, "results", results_table()), "example", example_table())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help="update README.md in place")
    args = parser.parse_args()
    if args.write:
        path = ROOT / "README.md"
        path.write_text(readme(path.read_text()))
        print(f"{path} updated")
    else:
        print(results_table(), example_table(), sep="\n\n")


if __name__ == "__main__":
    main()
