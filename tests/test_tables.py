import pytest
from report_fixtures import fake_result, three_runs

from sb3_sail.experiments.study import results_rows
from sb3_sail.experiments.tables import markdown_table, paper_key, seed_table, summarize


def test_summary_numbers_equal_the_fixtures():
    gail = summarize(results_rows(three_runs()))["Hopper-v4"]["GAIL"]
    assert gail.best_seed == 1 and gail.best == (2200.0, 200.0) and gail.best_seed_final == (400.0, 100.0)
    assert gail.seeds_best == (pytest.approx(1650.0), pytest.approx(550.0))  # seed means 1100 and 2200
    assert gail.seeds_final == (pytest.approx(650.0), pytest.approx(250.0))
    assert gail.normalized == pytest.approx(650.0 / 3000.0)  # of the mean over seeds of the final policy


def test_table_shows_those_numbers_with_the_papers():
    table = markdown_table(summarize(results_rows(three_runs()))["Hopper-v4"])
    rows = {line.split(" | ")[0].strip("| "): line for line in table.splitlines()[2:]}
    assert list(rows) == ["GAIL", "SAIL-b", "expert", "random"]  # the paper's order, then references
    assert rows["GAIL"] == "| GAIL | 650.0 ± 250.0 | 0.22 | 1650.0 ± 550.0 | 2200.0 ± 200.0 (seed 1) | 2 | 3826.5 ± 3.2 |"
    assert rows["SAIL-b"].startswith("| SAIL-b | 2900.0 ± 0.0 | 0.97 |") and rows["SAIL-b"].endswith("| 1 | 3811.6 ± 3.8 |")


def test_runs_of_other_algorithms_or_budgets_are_not_pooled_as_seeds():
    runs = [
        fake_result("sail-b", 0, [3000.0], [3000.0], []),
        fake_result("sail-b", 1, [0.0], [0.0], [], algo="sac"),
        fake_result("sail-b", 2, [1500.0], [1500.0], [], total_steps=6000),
    ]
    by_method = summarize(results_rows(runs))["Hopper-v4"]
    assert sorted(by_method) == ["SAIL-b (SAC)", "SAIL-b (TRPO) (3,000 steps)", "SAIL-b (TRPO) (6,000 steps)"]
    assert [len(s.seeds) for s in by_method.values()] == [1, 1, 1]
    assert "paper" not in markdown_table(by_method).splitlines()[2]  # no paper number beside a relabelled row
    assert markdown_table(by_method).splitlines()[2].endswith("| - |")


def test_seed_table_counts_the_seeds_at_the_experts_level():
    runs = [fake_result("sail-b", s, [f], [f], []) for s, f in ((0, 2900.0), (1, 2600.0), (3, 3000.0))]
    table = seed_table(summarize(results_rows(runs)))
    assert (
        table.splitlines()[0]
        == "| task | method | seed 0 | seed 1 | seed 3 | normalised, mean | seeds at >= 0.9 of the expert |"
    )
    assert table.splitlines()[2] == "| Hopper-v4 | SAIL-b | 0.97 | 0.87 | 1.00 | 0.94 | 2 of 3 |"


@pytest.mark.parametrize(
    "task, key",
    [("Hopper-v4", "Hopper"), ("LunarLander", "LunarLander"), ("LunarLander-no-terminal", "LunarLander-no-terminal")],
)
def test_a_task_label_finds_the_papers_numbers(task, key):
    assert paper_key(task) == key


def test_a_run_scores_in_the_tables_as_sb3_sail_status_scores_it():
    """Each run on its own expert and random returns: the report's seed table and status give one number."""
    from sb3_sail.experiments.benchmark import score_note

    runs = [fake_result("gail", 0, [1000.0], [1000.0], []), fake_result("gail", 1, [1000.0], [1000.0], [])]
    runs[0]["random"]["mean"], runs[1]["random"]["mean"] = -1243.0, -1000.0  # a random policy's returns vary by seed
    gail = summarize(results_rows(runs))["Hopper-v4"]["GAIL"]
    for run, score in zip(runs, gail.normalized_seeds, strict=True):
        assert f"final policy {score:.2f} of the expert" in score_note(run)
    assert gail.normalized_seeds == pytest.approx([2243 / 4243, 2000 / 4000]) and gail.normalized == pytest.approx(
        (2243 / 4243 + 0.5) / 2
    )
