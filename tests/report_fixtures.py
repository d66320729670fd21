"""Fake finished runs (the ``result.json`` of :mod:`sb3_sail.experiments.runner`) for the report's tests."""

import json
from pathlib import Path

import numpy as np

from sb3_sail.experiments.spec import RunSpec


def fake_result(method: str, seed: int, best: list[float], final: list[float], curve: list[float], **spec: object) -> dict:
    task = str(spec.pop("task", "Hopper-v4"))
    return {
        "spec": RunSpec.for_task(task, method, seed, **{"total_steps": 3000, **spec}).to_dict(),
        "env_id": task,
        "demo_pairs": 200,
        "expert": {"mean": 3000.0, "std": 10.0, "episodes": 50},
        "random": {"mean": 0.0, "std": 1.0, "returns": [0.0, 0.0]},
        "best": {"mean": float(np.mean(best)), "std": float(np.std(best)), "returns": best, "at": 1000},
        "final": {"mean": float(np.mean(final)), "std": float(np.std(final)), "returns": final},
        "curve": [[1000 * (i + 1), v, 0.0] for i, v in enumerate(curve)],
        "curve_unit": "steps",
    }


def three_runs() -> list[dict]:
    return [
        fake_result("gail", 0, [1000.0, 1200.0], [900.0, 900.0], [100.0, 500.0, 1100.0]),
        fake_result("gail", 1, [2000.0, 2400.0], [300.0, 500.0], [200.0, 700.0, 2200.0]),
        fake_result("sail-b", 0, [2900.0, 3100.0], [2800.0, 3000.0], [300.0, 900.0, 3000.0]),
    ]


def write_runs(results: list[dict], root: Path) -> Path:
    """Each result in its run folder under ``root``, as a benchmark leaves them; :return: ``root``"""
    for r in results:
        spec = RunSpec.from_dict(r["spec"])
        folder = root / f"{spec.task_label}-{spec.algo.name}" / spec.method_label / f"seed_{spec.seed}"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "result.json").write_text(json.dumps(r))
    return root
