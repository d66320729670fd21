import pytest
from report_fixtures import fake_result, three_runs, write_runs

from sb3_sail.experiments.study import (
    CURVE_COLUMNS,
    RESULTS_COLUMNS,
    RESULTS_OPTIONAL,
    Study,
    curve_rows,
    demos_variant,
    load_results,
    read_study,
    results_rows,
    write_study,
)


def test_rows_of_finished_runs_in_the_results_csv_form():
    rows = results_rows(three_runs())
    assert [(r["method"], r["seed"], r["final_mean"]) for r in rows] == [
        ("gail", 0, 900.0),
        ("gail", 1, 400.0),
        ("sail-b", 0, 2900.0),
    ]
    assert rows[0]["variant"] == "default" and rows[0]["algo"] == "trpo" and rows[0]["total_steps"] == 3000
    bc = results_rows([fake_result("bc", 0, [1.0], [1.0], [])])[0]
    assert bc["algo"] == "bc" and bc["total_steps"] == 0  # BC never steps the environment


def test_runs_on_other_demonstrations_are_rows_of_their_own_variant():
    assert demos_variant("shipped:Hopper-v4") == "" and demos_variant("") == ""
    assert demos_variant("shipped:Hopper-v4/b") == "demos-b"
    assert demos_variant("shipped:Walker2d-v4/unclipped") == "demos-unclipped"
    assert demos_variant("/data/my_expert.npz") == "" and demos_variant("examples/demos/Hopper-v4.npz") == ""
    runs = [
        fake_result("sail-b", 0, [1.0], [1.0], [1.0]),
        fake_result("sail-b", 0, [2.0], [2.0], [2.0], demos="shipped:Hopper-v4/b"),
    ]
    assert [r["variant"] for r in results_rows(runs)] == ["default", "demos-b"]
    assert [r["variant"] for r in curve_rows(runs)] == ["default", "demos-b"]
    lunar = fake_result("gail", 0, [1.0], [1.0], [], task="LunarLander", variant="no-terminal", demos="shipped:LunarLander/c")
    assert results_rows([lunar])[0]["variant"] == "no-terminal-demos-c"


def test_curves_are_one_row_per_evaluation():
    rows = curve_rows(three_runs()[:1])
    assert [(r["step"], r["eval_mean"]) for r in rows] == [(1000, 100.0), (2000, 500.0), (3000, 1100.0)]
    assert rows[0]["method"] == "gail" and rows[0]["seed"] == 0


def test_a_study_written_reads_back_the_same(tmp_path):
    results = load_results(write_runs(three_runs(), tmp_path / "runs"))
    study = Study(results_rows(results), curve_rows(results), title="T", intro="Some words.", setup={"Hopper-v4": "TRPO"})
    write_study(study, tmp_path / "study")
    assert (tmp_path / "study" / "results.csv").read_text().splitlines()[0] == ",".join(RESULTS_COLUMNS + RESULTS_OPTIONAL)
    assert (tmp_path / "study" / "curves.csv").read_text().splitlines()[0] == ",".join(CURVE_COLUMNS)
    assert read_study(tmp_path / "study") == study


def test_an_unknown_expert_return_stays_unknown(tmp_path):
    result = fake_result("gail", 0, [1.0], [1.0], [1.0])
    result["expert"]["mean"] = None
    write_study(Study(results_rows([result]), []), tmp_path)
    assert read_study(tmp_path).rows[0]["expert_mean"] is None


def test_a_results_csv_without_its_columns_is_refused(tmp_path):
    (tmp_path / "results.csv").write_text("task,seed\nHopper-v4,0\n")
    with pytest.raises(ValueError, match="missing column"):
        read_study(tmp_path)
    with pytest.raises(FileNotFoundError, match=r"no results\.csv"):
        read_study(tmp_path / "nothing")
