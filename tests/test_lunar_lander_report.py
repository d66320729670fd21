from report_fixtures import fake_result

from sb3_sail.experiments.lunar_lander_report import variant_table
from sb3_sail.experiments.study import results_rows
from sb3_sail.experiments.tables import summarize


def test_variant_table_in_the_papers_layout():
    results = [
        fake_result(
            method,
            0,
            [best - 10.0, best + 10.0],
            [0.0, 0.0],
            [0.0, best],
            task="LunarLander",
            variant=variant,
            absorbing=absorbing,
        )
        for variant, method, absorbing, best in [
            ("default", "bc", False, 150.0),
            ("default", "sail-b", False, 240.0),
            ("no-terminal", "sail-b", False, 200.0),
            ("goal-terminal", "gail", True, 100.0),
        ]
    ]
    summaries = summarize(results_rows(results))
    assert variant_table({"LunarLander": summaries["LunarLander"]}) is None  # one variant: no such table
    table = variant_table(summaries)
    assert table is not None
    rows = {
        line.split(" | ")[0].strip("| "): line.split(" | ")[1:] for line in table.splitlines()[2:] if line.startswith("| ")
    }
    assert table.splitlines()[0] == "| method | default | goal-terminal | no-terminal |"
    assert list(rows) == ["BC", "SAIL-b", "GAIL + AS"]
    assert rows["SAIL-b"][0] == "240.0 ± 10.0 · paper 263.0 ± 18.1" and rows["SAIL-b"][1].startswith("-")
    assert rows["SAIL-b"][2].startswith("200.0 ± 10.0 · paper 256.8 ± 21.0")
    assert rows["BC"][2].startswith("150.0 ± 10.0 † · paper 100.4")  # BC's default policy, marked
    assert rows["BC"][1] == "-"  # the paper has no BC on goal-terminal
    assert rows["GAIL + AS"][1].startswith("100.0 ± 10.0 · paper 110.2 ± 119.2")
    assert "paper" not in (variant_table(summaries, "seeds_best") or "")
