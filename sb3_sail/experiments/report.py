"""
A study's report: the paper's tables, training curves and aggregate statistics, written from
a study's data (:mod:`~sb3_sail.experiments.study`), which it first writes from the finished
run folders when it is given those.

``sb3-sail report RUNS --out DIR`` writes ``DIR/results.csv``, ``DIR/curves.csv`` and
``DIR/study.yaml`` from the runs, then ``DIR/README.md`` and its figures from them;
``sb3-sail report DIR`` regenerates the report from the data alone. The figures that need
more than the data (return histograms, training-episode lengths, the learned reward at
LunarLander's goal states) are drawn only from run folders.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sb3_sail.experiments.aggregate import (
    METRICS,
    REPS,
    Interval,
    Scores,
    episode_error,
    import_rliable,
    interval_estimates,
    plot_intervals,
    score_sets,
)
from sb3_sail.experiments.checkpoint import atomic_text, read_json
from sb3_sail.experiments.compare import compare, method_pairs
from sb3_sail.experiments.figures import plot_curves, plot_episode_lengths, plot_histograms, training_episodes
from sb3_sail.experiments.hyperparams import OFF_POLICY
from sb3_sail.experiments.lunar_lander_report import (
    goal_rewards,
    goal_section,
    read_goal_rewards,
    variant_section,
    write_goal_rewards,
)
from sb3_sail.experiments.spec import RunSpec, run_settings, uses_discriminator
from sb3_sail.experiments.study import (
    Study,
    algo_label,
    curve_rows,
    load_results,
    read_study,
    results_rows,
    row_label,
    run_label,
    sort_rows,
    write_study,
)
from sb3_sail.experiments.tables import (
    METHOD_LABELS,
    METHOD_ORDER,
    MethodSummary,
    group_key,
    markdown_table,
    seed_table,
    summarize,
)

__all__ = ["describe_setup", "merge_studies", "study_from_runs", "write_report"]


def _schedule(spec: Mapping[str, Any]) -> str:
    """:return: the discriminator schedule and the cloning settings the run had"""
    disc_kwargs = dict((spec.get("reward_kwargs") or {}).get("disc_kwargs") or {})
    # the runner gives the recipe's penalty under the run's disc_kwargs
    penalty = disc_kwargs.get("grad_penalty", spec["grad_penalty"]) if uses_discriminator(spec["method"]) else None
    off_policy = spec.get("algo") in OFF_POLICY
    penalised = f", gradient penalty {penalty:g}" if penalty else ""
    if off_policy:
        every = spec.get("train_freq", 1)
        steps = (
            "one gradient step per environment step (DAC's schedule)"
            if every == 1
            else f"one gradient step every {every} environment steps"
        )
        return f"; discriminator: {steps}{penalised}, no cloned start"
    rollouts = spec.get("rollouts", 1)
    steps = "one gradient step (the paper's)" if rollouts == 1 else f"{rollouts} gradient steps"
    cloned = f"; policy cloned first ({spec['clone_steps']} steps)" if spec.get("clone_steps") else "; no cloned start"
    fading = f" (fading to none at {spec['pull_fade']:,} steps)" if spec.get("pull_fade") else ""
    pulled = f", {spec['pull_steps']} cloning steps after each policy update{fading}" if spec.get("pull_steps") else ""
    return f"; discriminator: {steps} every {spec['train_freq']} iterations{penalised}" + cloned + pulled


def _actions(spec: Mapping[str, Any]) -> str:
    expert = "as recorded" if spec.get("expert_actions", "recorded") == "recorded" else "clipped, as executed"
    return f"; the reward sees the agent's sampled actions, unclipped, and the expert's {expert}"


def _kwargs_text(kwargs: Mapping[str, Any]) -> str:
    return ", ".join(f"{key}={value!r}" for key, value in sorted(kwargs.items()))


def describe_setup(result: Mapping[str, Any]) -> str:
    """:return: the settings of one run in words, for its task's section of the report"""
    spec = run_settings(result["spec"])  # a run made under earlier names or before the groups reads as it ran
    return (
        f"{algo_label(spec['algo'])}"
        + (f" on {spec['task']} with {_kwargs_text(spec['env_kwargs'])}" if spec.get("env_kwargs") else "")
        + f", {spec['n_trajectories'] or 'all'} expert trajectories"
        + (f" subsampled every {spec['subsample']}" if spec["subsample"] > 1 else " (full)")
        + f" ({result['demo_pairs']} pairs)"
        + ("; crash flag in the observation (the paper's numbers are without it)" if spec.get("crash_flag") else "")
        + (_actions(spec) if spec.get("sampled_actions") else "")
        + _schedule(spec)
        + "; environment return, deterministic policies"
    )


def study_from_runs(results: Sequence[Mapping[str, Any]], title: str, intro: str = "") -> Study:
    """
    :return: the study of finished runs (``result.json`` contents), with each task's setup from its first run
    :raises ValueError: where runs that a table would pool as seeds of one method (same task, method,
        algorithm and budget) differ in another setting, or share a seed
    """
    specs = [RunSpec.from_dict(result["spec"], installed=False) for result in results]
    _check_poolable(results, specs)
    tasks = [run_label(result) for result in results]
    algos: dict[tuple[str, str], set[str]] = {}
    for task, spec in zip(tasks, specs, strict=True):
        algos.setdefault((task, spec.method_label), set()).add(spec.algo.name)
    by_task: dict[str, dict[str, str]] = {}
    for result, task, spec in zip(results, tasks, specs, strict=True):
        label = METHOD_LABELS.get(spec.method_label, spec.method_label)
        if len(algos[task, spec.method_label]) > 1:
            label += f" ({algo_label(spec.algo.name)})"
        by_task.setdefault(task, {}).setdefault(label, describe_setup(result))
    setup = {task: _setup_text(by_method) for task, by_method in sorted(by_task.items())}
    return Study(rows=results_rows(results), curves=curve_rows(results), title=title, intro=intro, setup=setup)


def _setup_text(by_method: Mapping[str, str]) -> str:
    """:return: one line where every method of a task had the same settings, else one line per method"""
    texts = set(by_method.values())
    return texts.pop() if len(texts) == 1 else "\n".join(f"- {m}: {t}" for m, t in by_method.items())


def _check_poolable(results: Sequence[Mapping[str, Any]], specs: Sequence[RunSpec]) -> None:
    groups: dict[tuple[str, str, str, int], list[RunSpec]] = {}
    for result, spec in zip(results, specs, strict=True):
        (row,) = results_rows([result])  # as the tables will see it (results_rows sorts its rows)
        groups.setdefault(group_key(row), []).append(spec)
    for (task, method, algo, steps), group in groups.items():
        what = f"{task} {method} ({algo}{f', {steps:,} steps' if steps else ''})"
        seeds = [spec.seed for spec in group]
        repeated = sorted({seed for seed in seeds if seeds.count(seed) > 1})
        if repeated:
            raise ValueError(f"Two runs of {what} have seed {repeated[0]}: report each set of runs from its own folder.")
        first = group[0].settings()
        ignored = ("seed", "demo_seed", "total_steps") if algo == "bc" else ("seed", "demo_seed")  # BC takes no steps
        for spec in group[1:]:
            other = spec.settings()
            differ = [f"{k} ({first[k]!r} and {other[k]!r})" for k in first if k not in ignored and first[k] != other[k]]
            if differ:
                raise ValueError(
                    f"The runs of {what} with seeds {group[0].seed} and {spec.seed} differ in {', '.join(differ)}: "
                    "a table would pool them as seeds of one setting; report each setting from its own folder."
                )


def _run_key(row: Mapping[str, Any]) -> tuple[Any, ...]:
    return row["task"], row["variant"], row["method"], row["algo"], row["seed"], row.get("total_steps")


def _by_method(text: str, rows: Sequence[Mapping[str, Any]], task: str) -> dict[str, str]:
    """:return: the settings ``text`` of ``task``, per method label (of its ``rows`` where ``text`` names none)"""
    if text.startswith("- "):  # one line per method already: "- LABEL: settings"
        return dict(line[2:].split(": ", 1) for line in text.splitlines())
    methods = sorted({r["method"] for r in rows if row_label(r) == task})
    return {METHOD_LABELS.get(m, m): text for m in methods}


def merge_studies(kept: Study, new: Study) -> Study:
    """:return: ``kept`` with ``new``'s runs; of a run in both (same task, variant, method, algo, seed, steps): ``new``'s"""
    runs = {_run_key(r) for r in new.rows}
    still = [r for r in kept.rows if _run_key(r) not in runs]
    rows = still + new.rows
    # a curve row has no budget: match it on the rest of its run's key
    curve_runs = {k[:5] for k in runs}
    curves = [c for c in kept.curves if _run_key(c)[:5] not in curve_runs] + new.curves
    setup = dict(kept.setup)
    for task, text in new.setup.items():
        if setup.get(task, text) == text:
            setup[task] = text
        else:  # a method's new settings replace its old ones
            setup[task] = _setup_text(_by_method(setup[task], still, task) | _by_method(text, new.rows, task))
    return Study(rows=sort_rows(rows), curves=curves, title=kept.title, intro=kept.intro, setup=dict(sorted(setup.items())))


def write_study_of_runs(results: Sequence[Mapping[str, Any]], out: Path, title: str | None = None, add: bool = False) -> Study:
    """
    Write the study of finished runs to ``out``, keeping the title and introduction of one already there.

    :param results: the runs' ``result.json`` contents
    :param out: the study folder
    :param title: the study's heading; default: the one in ``out``, else ``Benchmark``
    :param add: add the runs to the study already in ``out`` (a run in both is replaced) instead of writing it anew
    :return: the study written
    """
    kept = read_study(out) if (out / "study.yaml").is_file() else None
    study = study_from_runs(results, title or (kept.title if kept else "Benchmark"), kept.intro if kept else "")
    if add and kept is not None:
        study = merge_studies(kept, study)
    write_study(study, out)
    return study


def write_report(
    source: str | Path,
    out: str | Path | None = None,
    title: str | None = None,
    reps: int = REPS,
    add: bool = False,
    baseline: str | None = None,
) -> Path:
    """
    Write ``out/README.md`` (one table per task, the seeds' normalised scores, the aggregate
    statistics with the ``stats`` extra, the figures) from a study.

    :param source: a folder of finished runs (``**/result.json``), whose study is written to ``out`` first,
        or a study folder (``results.csv``, ``curves.csv``, ``study.yaml``)
    :param out: where the report goes; default: ``source``
    :param title: the report's heading; default: the study's (kept when the study is written again)
    :param reps: bootstrap replications of the confidence intervals
    :param add: add the runs under ``source`` to the study already in ``out`` (a run in both is replaced) instead
        of writing the study anew
    :param baseline: the method the comparisons compare every other with (:func:`comparison_section`); ``None``:
        every pair
    :return: the Markdown file
    """
    source = Path(source)
    out = Path(out) if out is not None else source
    results = load_results(source)
    if results:
        study = write_study_of_runs(results, out, title, add)
    elif (source / "results.csv").is_file():
        study = read_study(source)
        if title:
            study.title = title
        if out != source:
            write_study(study, out)
            write_goal_rewards(read_goal_rewards(source), out)
    else:
        raise FileNotFoundError(f"No finished runs (result.json) and no results.csv under {source}.")
    if not study.rows:
        raise FileNotFoundError(f"{source}: no finished runs to report.")
    summaries = summarize(study.rows)
    command = f"sb3-sail report {out}" + (
        "" if not results else f" (written from the runs: sb3-sail report {source} --out {out})"
    )
    parts = [f"# {study.title}", ""]
    if study.intro:
        parts += [study.intro.strip(), ""]
    expected = _expected_runs(source) if results and not add else None
    parts.append(
        f"Made by `{command}` from `results.csv` ({len(study.rows)} finished runs"
        + (f" of {expected}" if expected else "")
        + ") and `curves.csv`. Every number is the environment's own return."
    )
    stats = _statistics(study.rows, reps)
    parts += _task_sections(study, summaries, stats[0] if stats else None)
    parts += ["", "## Seeds", "", "Expert-normalised final return of each seed.", "", seed_table(summaries)]
    parts += _aggregate_section(stats[1] if stats else None, out / "aggregate.png", reps)
    parts += comparison_section(study.rows, baseline, reps)
    parts += variant_section(summaries)
    if study.curves:
        plot_curves(summaries, study.curves, out / "curves.png")
        parts += ["", "## Training curves", "", "![training curves](curves.png)"]
    if results:  # the figures that need run folders: of the runs at hand (with add, not the study's others)
        at_hand = summarize(results_rows(results))
        plot_histograms(at_hand, results, out / "histograms.png")
        parts += ["", "![return histograms](histograms.png)"]
        parts += _episodes_section(results, out / "episode_lengths.png")
        at_goal = goal_rewards(at_hand, results)
        if at_goal:
            write_goal_rewards(at_goal, out)  # kept as data, so that the study's report draws it again
    parts += goal_section(read_goal_rewards(out), out / "goal_rewards.png")
    path = out / "README.md"
    atomic_text(path, "\n".join(parts) + "\n")
    return path


Statistics = tuple[dict[str, dict[str, Interval]], dict[str, Scores]]


def _statistics(rows: Sequence[Mapping[str, Any]], reps: int) -> Statistics | None:
    """:return: per task the IQM of each method, and each method's scores over all tasks; ``None`` without rliable"""
    try:
        import_rliable()
    except ImportError:
        return None
    per_task = {
        task: {method: est["IQM"] for method, est in interval_estimates(sets, reps, names=("IQM",)).items()}
        for task, sets in score_sets(rows, per_task=True).items()
    }
    return per_task, score_sets(rows).get("all tasks", {})


def _iqm_by_label(by_method: Mapping[str, MethodSummary], iqm: Mapping[str, Interval]) -> dict[str, Interval]:
    """rliable's sets are keyed by method (and algorithm where there are several); the tables by label."""
    out = {}
    for label, s in by_method.items():
        for key in (s.method, f"{s.method} ({s.algo})"):
            for keyed in (key, f"{key} ({s.steps:,} steps)"):
                if keyed in iqm:
                    out[label] = iqm[keyed]
    return out


def _task_sections(
    study: Study, summaries: Mapping[str, Mapping[str, MethodSummary]], iqm: Mapping[str, Mapping[str, Interval]] | None
) -> list[str]:
    parts: list[str] = []
    for task, by_method in summaries.items():
        budgets = sorted({s.steps for s in by_method.values() if s.algo != "bc"} or {0})
        setup = study.setup.get(task)
        parts += [
            "",
            f"## {task}",
            "",
            (
                f"{budgets[0]:,} environment steps per run"
                if len(budgets) == 1
                else "Runs of " + ", ".join(f"{b:,}" for b in budgets[:-1]) + f" and {budgets[-1]:,} environment steps"
            )
            + (":\n\n" + setup if setup and setup.startswith("- ") else f"; {setup}." if setup else "."),
            "",
            markdown_table(by_method, None if iqm is None else _iqm_by_label(by_method, iqm.get(task, {}))),
        ]
    return parts


def _aggregate_section(sets: dict[str, Scores] | None, figure: Path, reps: int) -> list[str]:
    if sets is None:
        return ["", '(IQM and bootstrap confidence intervals need rliable: `pip install "sb3-sail[stats]"`.)']
    if not sets:
        return []
    estimates = interval_estimates(sets, reps)
    plot_intervals(estimates, figure, METHOD_ORDER, METHOD_LABELS)
    profile = plot_performance_profile(sets, figure.with_name("performance_profile.png"), METHOD_LABELS)
    parts = [
        "",
        "## Across tasks",
        "",
        "Expert-normalised final return, `(final - random) / (expert - random)` per run; point estimates and 95% "
        f"stratified bootstrap confidence intervals over seeds within each task ({reps:,} replications), as rliable "
        "computes them (Agarwal et al., 2021). Optimality gap: how far below the expert, lower is better.",
        "",
        "| method | tasks | runs | " + " | ".join(METRICS) + " |",
        "|---|---|---|" + "---|" * len(METRICS),
    ]
    for method in sorted(estimates, key=lambda m: METHOD_ORDER.index(m) if m in METHOD_ORDER else len(METHOD_ORDER)):
        scores = sets[method]
        cells = " | ".join(str(estimates[method][k]) for k in METRICS)
        runs = sum(len(s) for s in scores.seeds)
        parts.append(f"| {METHOD_LABELS.get(method, method)} | {len(scores.tasks)} | {runs} | {cells} |")
    if any(not s.rectangular for s in sets.values()):
        parts += [
            "",
            "Tasks with different numbers of seeds: the IQM pools every run; the median, mean and optimality gap "
            "are over the tasks' means, so a task with more seeds does not weigh more.",
        ]
    return [*parts, "", f"![aggregate metrics]({figure.name})", "", f"![performance profile]({profile.name})"]


def comparison_section(
    rows: Sequence[Mapping[str, Any]], baseline: str | None = None, reps: int = REPS, delta: float = 0.05
) -> list[str]:
    """
    The comparisons of methods (:func:`~sb3_sail.experiments.compare.compare`): per pair, on
    each task both have runs on and across those tasks, the difference of their normalised scores
    and the probability of improvement with their intervals, the verdict, the part of the
    interval from the evaluation episodes and the seeds that would tell a difference of ``delta``.

    :param rows: a study's rows
    :param baseline: compare every method with this one (a ``results.csv`` method); ``None``: every pair
    :return: Markdown lines (none where the study has fewer than two methods)
    """
    per_task = score_sets(rows, per_task=True)
    errors = score_sets(rows, per_task=True, value=episode_error)
    methods = sorted({m for sets in per_task.values() for m in sets})
    if len(methods) < 2:
        if baseline is not None:
            raise ValueError(f"--baseline {baseline!r}: the study has {len(methods)} method, nothing to compare it with.")
        return []
    parts = [
        "",
        "## Comparisons",
        "",
        "Each method against another on the tasks both ran: the difference of their mean expert-normalised final "
        "returns and the probability that a run of the first scores above one of the second, "
        f"P(first > second), with 95% stratified bootstrap intervals ({reps:,} replications, the runs of each method "
        "resampled within each task). Across tasks: the mean over tasks of the differences, and of the probabilities. "
        "A method is *ahead* or *behind* only where the difference's interval excludes 0. *Episodes*: the part of "
        "the difference's variance that comes from the final evaluation's episodes rather than from the seeds; "
        f"*seeds for {delta}*: the seeds per method at which a true difference of {delta} would be resolved 80% of "
        "the time, from the spread measured here.",
    ]
    for first, second in method_pairs(methods, baseline, METHOD_ORDER):
        tasks = [t for t in per_task if first in per_task[t] and second in per_task[t]]
        if not tasks:
            continue
        name = {m: _method_label(m) for m in (first, second)}
        parts += [
            "",
            f"### {name[first]} against {name[second]}",
            "",
            f"| task | {name[first]} − {name[second]} [95% CI] | P({name[first]} > {name[second]}) [95% CI] | verdict "
            f"| seeds | episodes | seeds for {delta} |",
            "|---|---|---|---|---|---|---|",
        ]
        cells = [(t, [t]) for t in tasks] + ([("all tasks", tasks)] if len(tasks) > 1 else [])
        for label, group in cells:
            result = compare(
                [per_task[t][first].per_task[0] for t in group],
                [per_task[t][second].per_task[0] for t in group],
                reps=reps,
                errors_first=[errors[t][first].per_task[0] for t in group],
                errors_second=[errors[t][second].per_task[0] for t in group],
            )
            seeds = ", ".join(f"{a}/{b}" for a, b in result.seeds) if len(group) == 1 else f"{len(group)} tasks"
            share = "-" if np.isnan(result.episode_share) else f"{result.episode_share:.0%}"
            parts.append(
                f"| {label} | {result} | {result.improvement} | {result.verdict} | {seeds} | {share} "
                f"| {result.seeds_needed(delta) if result.enough_seeds else '-'} |"
            )
    return parts


def _method_label(key: str) -> str:
    """:return: a score set's method key as tables name it: ``"sail-b (sac)"`` -> ``"SAIL-b (sac)"``"""
    method, _, rest = key.partition(" ")
    return f"{METHOD_LABELS.get(method, method)} {rest}".strip()


def plot_performance_profile(sets: Mapping[str, Scores], path: Path, labels: Mapping[str, str]) -> Path:
    """
    rliable's performance profile: for each method, the share of its runs whose normalised score
    exceeds each threshold (each task weighing the same, whatever its number of seeds).

    :param sets: ``{method: scores}`` over all tasks (:func:`~sb3_sail.experiments.aggregate.score_sets`)
    :return: ``path``
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    taus = np.linspace(-0.25, 1.25, 121)
    methods = [m for m in METHOD_ORDER if m in sets] + sorted(m for m in sets if m not in METHOD_ORDER)

    def profile(scores: Scores) -> np.ndarray:
        return np.array([np.mean([(a > tau).mean() for a in scores.per_task]) for tau in taus])

    profiles = {labels.get(m, _method_label(m)): profile(sets[m]) for m in methods}
    fig, ax = plt.subplots(figsize=(6, 3.6))
    plot_utils.plot_performance_profiles(
        profiles, taus, xlabel=r"expert-normalised final return $\tau$", ylabel=r"share of runs with score > $\tau$", ax=ax
    )
    ax.legend(loc="lower left", fontsize="small")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _episodes_section(results: Sequence[Mapping[str, Any]], figure: Path) -> list[str]:
    from sb3_sail.experiments.figures import expert_episode_length

    episodes = training_episodes(results)
    if not episodes:
        return []
    plot_episode_lengths(results, figure)
    parts = [
        "",
        "## Training episodes",
        "",
        "Mean length and return of the training episodes over the last quarter of each run (SB3's `rollout/ep_len_mean`, "
        "`rollout/ep_rew_mean`: the environment the agent trains on, its own reward), mean ± std over seeds. "
        "Episodes much longer than the expert's are the mark of survival bias.",
        "",
        "| task | method | episode length | training return | expert's episode length (median) |",
        "|---|---|---|---|---|",
    ]
    for task, by_method in episodes.items():
        expert = expert_episode_length(next(r for r in results if run_label(r) == task))
        for method in (m for m in METHOD_ORDER if m in by_method):
            length, spread, ret = by_method[method]
            parts.append(
                f"| {task} | {METHOD_LABELS[method]} | {length:.0f} ± {spread:.0f} "
                f"| {ret:.1f} | {'-' if expert is None else f'{expert:.0f}'} |"
            )
    return [*parts, "", f"![training episode lengths]({figure.name})"]


def _expected_runs(root: Path) -> int | None:
    grid = root / "grid.json"
    return len(read_json(grid)) if grid.exists() else None
