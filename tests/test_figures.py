import json

import pytest
from report_fixtures import three_runs

from sb3_sail.experiments.figures import plot_curves, training_episodes
from sb3_sail.experiments.report import write_report
from sb3_sail.experiments.study import curve_rows, results_rows
from sb3_sail.experiments.tables import summarize


def test_curves_are_drawn_from_curve_rows(tmp_path):
    runs = three_runs()
    path = plot_curves(summarize(results_rows(runs)), curve_rows(runs), tmp_path / "curves.png")
    assert path.stat().st_size > 10_000


def test_training_episodes_over_the_last_quarter(cartpole_demos, tmp_path):
    demos = tmp_path / "demos.npz"
    cartpole_demos.save(demos)  # 500-step episodes
    results = three_runs()
    for result, lengths in zip(results, ([100, 200, 300, 400], [100, 200, 500, 600], None), strict=True):
        result["spec"]["demos"]["path"] = str(demos)
        if lengths is not None:
            result["train_episodes"] = [[1000 * (i + 1), length, 2.0 * length] for i, length in enumerate(lengths)]
    # the last quarter of 4000 steps: rows at 3000 and 4000 steps; seeds 350 and 550
    assert training_episodes(results) == {
        "Hopper-v4": {"gail": (pytest.approx(450.0), pytest.approx(100.0), pytest.approx(900.0))}
    }
    for r in results:
        folder = tmp_path / "bench" / r["spec"]["task"]["id"] / r["spec"]["method"] / f"seed_{r['spec']['seed']}"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(r))
    text = write_report(tmp_path / "bench", tmp_path / "out", reps=200).read_text()
    assert (
        "| Hopper-v4 | GAIL | 450 ± 100 | 900.0 | 500 |" in text and "SAIL-b | " not in text.split("## Training episodes")[1]
    )
    assert (tmp_path / "out" / "episode_lengths.png").stat().st_size > 10_000
