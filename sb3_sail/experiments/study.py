"""
A study as data: what a report is made from, and all of a benchmark that the repository keeps.

A study folder holds

- ``results.csv``: one row per finished run, :data:`RESULTS_COLUMNS`;
- ``curves.csv``: each run's evaluations during training, :data:`CURVE_COLUMNS`;
- ``study.yaml``: the report's title, an optional introduction, and per task the settings
  the runs had, in words (written from the runs' specs when the report is made from run folders).

:func:`write_study` turns finished run folders (``result.json``) into these files;
:func:`read_study` reads them back, so a report regenerates without the run folders.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sb3_sail.collapse import COLLAPSE_KINDS
from sb3_sail.data import SHIPPED_PREFIX
from sb3_sail.experiments.checkpoint import atomic_text, read_json
from sb3_sail.experiments.spec import METHOD_LABELS as RUN_METHOD_LABELS
from sb3_sail.experiments.spec import RunSpec, run_settings, task_label

__all__ = [
    "CURVE_COLUMNS",
    "RESULTS_COLUMNS",
    "RESULTS_OPTIONAL",
    "Study",
    "algo_label",
    "curve_rows",
    "demos_variant",
    "load_results",
    "read_study",
    "results_rows",
    "row_label",
    "run_label",
    "sort_rows",
    "write_study",
]

#: the columns of ``results.csv``, one row per finished run
RESULTS_COLUMNS = (
    "task", "variant", "method", "algo", "seed", "total_steps",
    "final_mean", "final_std", "best_mean", "best_std", "expert_mean", "random_mean",
)  # fmt: skip
#: optional columns of ``results.csv`` (studies written before them lack them): what the run's
#: collapse monitor reported, ``kind@step`` joined by ``;`` (:class:`~sb3_sail.CollapseMonitor`)
RESULTS_OPTIONAL = ("collapse",)
#: the columns of ``curves.csv``, one row per evaluation during training
CURVE_COLUMNS = ("task", "variant", "method", "algo", "seed", "step", "eval_mean", "eval_std")

#: a results.csv method's name in tables and figures (``+as``: with absorbing states)
METHOD_LABELS = dict(RUN_METHOD_LABELS)
METHOD_LABELS.update({f"{m}+as": f"{label} + AS" for m, label in list(METHOD_LABELS.items()) if m != "bc"})
#: Methods in the paper's order, then with absorbing states
METHOD_ORDER = tuple(METHOD_LABELS)
#: a results.csv algorithm's name in tables and settings lines
ALGO_LABELS = {"crossq": "CrossQ", "sbx-sac": "SBX's SAC", "sbx-tqc": "SBX's TQC", "sbx-crossq": "SBX's CrossQ"}


def algo_label(algo: str) -> str:
    """:return: ``algo`` (a ``RunSpec.algo``) as tables name it: ``TRPO``, ``SAC``, ``SBX's CrossQ``"""
    return ALGO_LABELS.get(algo, algo.upper())


_INTS = ("seed", "total_steps", "step")
_FLOATS = ("final_mean", "final_std", "best_mean", "best_std", "random_mean", "eval_mean", "eval_std")


def load_results(root: str | Path) -> list[dict[str, Any]]:
    """
    :return: the results of every finished run under ``root`` (``**/result.json``), sorted by path, each with its
        ``folder``
    """
    return [{**read_json(path), "folder": str(path.parent)} for path in sorted(Path(root).glob("**/result.json"))]


def demos_variant(demos: str) -> str:
    """
    :return: what a run's ``variant`` says of its demonstrations: ``demos-b`` for a task's second shipped set
        (``shipped:Hopper-v4/b``), ``""`` for its own (``shipped:Hopper-v4``) and for a file of the user's
        (runs on two files are refused as seeds of one setting, see :func:`~sb3_sail.experiments.report.study_from_runs`)
    """
    name = demos.removeprefix(SHIPPED_PREFIX) if demos.startswith(SHIPPED_PREFIX) else ""
    return f"demos-{name.rpartition('/')[2]}" if "/" in name else ""


def _key(result: Mapping[str, Any]) -> dict[str, Any]:
    spec = RunSpec.from_dict(result["spec"], installed=False)
    bc = spec.method == "bc"
    # runs on other demonstrations are another task of the study: their own table, their own rliable task
    variant = spec.task.variant
    if other := demos_variant(spec.demos.path):
        variant = other if variant == "default" else f"{variant}-{other}"
    return {"task": spec.task.id, "variant": variant, "method": spec.method_label, "algo": "bc" if bc else spec.algo.name,
            "seed": spec.seed}  # fmt: skip


def results_rows(results: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """
    :return: one row per run: ``method`` with ``+as`` for absorbing states, ``variant`` ``default``
        outside LunarLander, or :func:`demos_variant`'s name (after LunarLander's variant) where the
        demonstrations are not the task's own, ``total_steps`` 0 for BC (it never steps the environment),
        ``expert_mean`` ``None`` where the demonstrations had no returns
    """
    rows = []
    for result in results:
        row = _key(result)
        row["total_steps"] = 0 if row["algo"] == "bc" else int(run_settings(result["spec"])["total_steps"])
        row.update(
            final_mean=result["final"]["mean"], final_std=result["final"]["std"],
            best_mean=result["best"]["mean"], best_std=result["best"]["std"],
            expert_mean=result["expert"]["mean"], random_mean=result["random"]["mean"],
            collapse=";".join(
                f"{r['kind']}@{r['at']}" for r in result.get("collapse") or [] if r["kind"] in COLLAPSE_KINDS
            ),
        )  # fmt: skip
        rows.append(row)
    return sorted(rows, key=_order)


def curve_rows(results: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """:return: one row per evaluation of each run's training curve (``result["curve"]``: step, mean, std)"""
    rows = []
    for result in results:
        key = _key(result)
        for point in result.get("curve") or []:
            rows.append({**key, "step": int(point[0]), "eval_mean": float(point[1]), "eval_std": float(point[2])})
    return sorted(rows, key=lambda r: (*_order(r), r["step"]))


def method_rank(method: str) -> int:
    """:return: the place of a ``results.csv`` method in the paper's order (unknown methods last)"""
    return METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER)


def sort_rows(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """:return: ``results.csv`` rows in the report's order: task, variant, the paper's method order, algorithm, seed"""
    return sorted(rows, key=_order)


def _order(row: Mapping[str, Any]) -> tuple[Any, ...]:
    return (row["task"], row["variant"], method_rank(str(row["method"])), row["algo"], row["seed"])


def run_label(result: Mapping[str, Any]) -> str:
    """:return: the task label of a finished run's ``results.csv`` row (:func:`row_label`), e.g. ``Hopper-v4-demos-b``"""
    return row_label(_key(result))


def row_label(row: Mapping[str, Any]) -> str:
    """:return: a row's task with its variant, e.g. ``LunarLander-no-terminal``"""
    return task_label(str(row["task"]), str(row["variant"]))


@dataclass
class Study:
    """
    A study's data.

    :param rows: ``results.csv``, typed (``expert_mean`` ``None`` where unknown)
    :param curves: ``curves.csv``, typed
    :param title: the report's heading
    :param intro: Markdown put under the heading
    :param setup: per task label, the settings of its runs in words
    """

    rows: list[dict[str, Any]]
    curves: list[dict[str, Any]]
    title: str = "Benchmark"
    intro: str = ""
    setup: dict[str, str] = field(default_factory=dict)


def _csv(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    writer.writerows({k: "" if row.get(k) is None else row[k] for k in columns} for row in rows)
    return buffer.getvalue()


def _typed(row: Mapping[str, str]) -> dict[str, Any]:
    out: dict[str, Any] = dict(row)
    for key in _INTS:
        if key in out:
            out[key] = int(out[key])
    for key in _FLOATS:
        if key in out:
            out[key] = float(out[key])
    if "expert_mean" in out:
        out["expert_mean"] = None if out["expert_mean"] == "" else float(out["expert_mean"])
    return out


def _read_csv(path: Path, columns: Sequence[str]) -> list[dict[str, Any]]:
    with path.open(newline="") as file:
        reader = csv.DictReader(file)
        missing = sorted(set(columns) - set(reader.fieldnames or ()))
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; expected {','.join(columns)}.")
        return [_typed(row) for row in reader]


def write_study(study: Study, folder: str | Path) -> Path:
    """Write ``results.csv``, ``curves.csv`` and ``study.yaml`` (atomically) into ``folder``; :return: the folder"""
    import yaml

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    atomic_text(folder / "results.csv", _csv(study.rows, RESULTS_COLUMNS + RESULTS_OPTIONAL))
    atomic_text(folder / "curves.csv", _csv(study.curves, CURVE_COLUMNS))
    meta = {"title": study.title, "intro": study.intro, "setup": study.setup}
    atomic_text(folder / "study.yaml", yaml.safe_dump(meta, sort_keys=False, allow_unicode=True, width=1000))
    return folder


def read_study(folder: str | Path) -> Study:
    """:return: the study written by :func:`write_study`; a ``FileNotFoundError`` naming what is missing"""
    import yaml

    folder = Path(folder)
    if not (folder / "results.csv").is_file():
        raise FileNotFoundError(f"{folder}: no results.csv (and no finished runs, result.json).")
    rows = [{**dict.fromkeys(RESULTS_OPTIONAL, ""), **row} for row in _read_csv(folder / "results.csv", RESULTS_COLUMNS)]
    curves = _read_csv(folder / "curves.csv", CURVE_COLUMNS) if (folder / "curves.csv").is_file() else []
    meta: dict[str, Any] = {}
    if (folder / "study.yaml").is_file():
        meta = yaml.safe_load((folder / "study.yaml").read_text()) or {}
    return Study(
        rows=sorted(rows, key=_order),
        curves=curves,
        title=str(meta.get("title") or "Benchmark"),
        intro=str(meta.get("intro") or ""),
        setup={str(k): str(v) for k, v in (meta.get("setup") or {}).items()},
    )
