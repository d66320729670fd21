"""
Record, in the run folders of a benchmark made before ``RunSpec.disc_rollouts`` existed, the
discriminator schedule those runs used: every rollout since the previous update
(``disc_rollouts = n_g``). Without it, their specs would read as the new default, the paper's
one rollout, which they did not use.

    python benchmarks/record_old_disc_schedule.py runs/bench-hopper

Rewrites ``spec.json``, the spec in ``result.json`` and ``grid.json`` (atomically) where the
setting is missing; a folder that has it is left as it is.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from sb3_sail.experiments.checkpoint import atomic_json


def _record(spec: dict[str, Any]) -> bool:
    if "disc_rollouts" in spec:
        return False
    spec["disc_rollouts"] = spec["n_g"]
    return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("roots", type=Path, nargs="+", help="benchmark folders")
    args = parser.parse_args()
    changed = 0
    for root in args.roots:
        for path in sorted(root.glob("**/*.json")):
            if path.name not in ("spec.json", "result.json", "grid.json"):
                continue
            data = json.loads(path.read_text())
            specs = data if path.name == "grid.json" else [data["spec"] if path.name == "result.json" else data]
            if any([_record(spec) for spec in specs]):
                atomic_json(path, data)
                changed += 1
    print(f"{changed} files now record disc_rollouts")


if __name__ == "__main__":
    main()
