"""The README and the results pages say what the committed data says."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sb3_sail.experiments.study import read_study
from sb3_sail.experiments.tables import markdown_table, seed_table, summarize

ROOT = Path(__file__).parent.parent
STUDIES = sorted(p.parent for p in (ROOT / "docs" / "results").glob("*/results.csv"))


def readme_tables():
    spec = importlib.util.spec_from_file_location("readme_tables", ROOT / "benchmarks" / "readme_tables.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_readme_tables_are_those_the_data_gives():
    text = (ROOT / "README.md").read_text()
    assert readme_tables().readme(text) == text, "run python benchmarks/readme_tables.py --write"


def test_the_readme_reads_in_minutes():
    assert len((ROOT / "README.md").read_text()) < 6000


def test_the_readme_shows_every_current_study():
    studies = {str(p.relative_to(ROOT)) for p in STUDIES}
    assert set(readme_tables().STUDIES) == studies


@pytest.mark.parametrize("folder", STUDIES, ids=lambda p: p.name)
def test_each_results_page_shows_its_datas_tables(folder):
    study = read_study(folder)
    page = (folder / "README.md").read_text()
    summaries = summarize(study.rows)
    assert page.startswith(f"# {study.title}\n") and f"`sb3-sail report docs/results/{folder.name}`" in page
    for task, by_method in summaries.items():
        section = page.split(f"\n## {task}\n")[1].split("\n## ")[0]
        for row in markdown_table(by_method).splitlines()[2:]:
            # method, final policy's mean over seeds, normalised: as the data gives them (the page adds the IQM)
            assert " | ".join(row.split(" | ")[:3]) + " |" in section, (task, row)
    assert seed_table(summaries) in page


def test_every_results_page_is_in_the_sites_table_of_contents_under_one_results_entry():
    home = (ROOT / "docs" / "index.md").read_text()
    results = (ROOT / "docs" / "results" / "index.md").read_text()
    assert all(f"\n{p.name}/README\n" in results for p in STUDIES) and "\nhistory\n" in results
    assert "results/index" in home and "results/mujoco" not in home  # one entry in the navigation
    # the home page installs and shows the shortest path
    assert "pip install sb3-sail" in home and "venv.callback()" in home


def test_the_api_page_documents_everything_the_package_exports():
    import re

    import sb3_sail

    text = (ROOT / "docs" / "api.md").read_text()
    directives = re.findall(r"^\.\. auto\w+:: (\S+)|^   :members: (.+)$", text, re.M)
    documented = {word for pair in directives for part in pair for word in re.findall(r"\w+", part)}
    missing = sorted(name for name in sb3_sail.__all__ if name not in documented)
    assert not missing, f"docs/api.md documents none of {missing}"
    for also in ("callback", "reward_model", "collect_demos", "save"):  # the wrappers' own, recording and saving
        assert also in documented, also


def _getting_started_blocks() -> list[str]:
    import re

    return re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "getting_started.md").read_text(), re.S)


def _on_a_small_budget(code: str) -> str:
    """:return: ``code`` with 600 environment steps per ``learn`` and one recorded episode (the support fit's cost)"""
    import re

    return re.sub(r"\.learn\(\d[\d_]*", ".learn(600", code).replace("n_episodes=8", "n_episodes=1")


def test_getting_started_runs_on_the_plain_installs_dependencies(tmp_path):
    """The newcomer's first block, as written but for its budgets, imports nothing beyond the plain install."""
    first = _getting_started_blocks()[0]
    code = _on_a_small_budget(first) + (
        "\nimport sys\n"
        "print(sorted(m for m in ('sb3_contrib', 'mujoco', 'Box2D', 'imitation', 'yaml') if m in sys.modules))\n"
        "print(len(demos), model.num_timesteps)\n"
    )
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    extras, counts = out.stdout.strip().splitlines()[-2:]
    assert extras == "[]" and counts == "200 600"
    assert (tmp_path / "pendulum.npz").is_file()


def test_getting_started_on_the_papers_tasks_runs(tmp_path):
    pytest.importorskip("mujoco")
    pytest.importorskip("sb3_contrib")
    code = _on_a_small_budget(_getting_started_blocks()[1]) + "\nprint(model.num_timesteps)\n"
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "1024"  # 600 steps, rounded up to TRPO's rollouts of 8 x 128
