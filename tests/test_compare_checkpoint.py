"""Finished tasks are kept on disk: an interrupted build resumes with the tasks it had not finished.

compare.checkpoint: the task files' exact round trip, what is not kept, and a make interrupted by a
failing task that, run again, computes only the missing tasks and gives the data of an
uninterrupted build; ``--force`` starts afresh.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from compare.cache import read_csv_header
from compare.checkpoint import CheckpointingExecutor, TaskStore, package_sources_digest, source_digest
from compare.cli import main
from compare.config import RunConfig, SerialExecutor, open_executor
from compare.gallery import computation_lines


def test_a_kept_result_comes_back_exactly_with_its_types(tmp_path):
    store = TaskStore(tmp_path / "tasks", "figure-key")
    result = [{"area": np.float64(0.1) / 3, "steps": np.int64(12), "ok": np.bool_(True), "nan": math.nan,
               "pair": (1.5, "dc"), "none": None, "text": "ramp up"}]
    key = store.key(abs, (1, "x"))
    assert store.store(key, result)
    found, back = store.load(key)
    row, original = back[0], result[0]
    assert found and row["area"] == original["area"] and row["steps"] == 12 and row["ok"] is True
    assert math.isnan(row["nan"]) and row["pair"] == (1.5, "dc") and isinstance(row["pair"], tuple)
    assert row["none"] is None and row["text"] == "ramp up"


def test_arrays_and_unreproducible_arguments_are_not_kept(tmp_path):
    store = TaskStore(tmp_path / "tasks", "figure-key")
    assert not store.store(store.key(abs, (1,)), [np.zeros(3)])
    assert not store.pending()  # nothing written, not even the folder
    assert store.key(abs, (object(),)) is None  # its repr holds an address
    assert store.key(abs, (1,)) != TaskStore(tmp_path / "tasks", "other-key").key(abs, (1,))


def test_a_task_kept_by_other_solver_sources_is_not_resumed(tmp_path):
    """A change to bem/ or persson/ changes the source digest, and a task kept before it is recomputed."""
    package = tmp_path / "bem"
    package.mkdir()
    (package / "solver.py").write_text("STEP = 1\n")
    (package / "_build_info.py").write_text("COMMIT = 'a'\n")
    before = package_sources_digest([package])
    (package / "_build_info.py").write_text("COMMIT = 'b'\n")  # written at install time: not the solver
    assert package_sources_digest([package]) == before
    (package / "solver.py").write_text("STEP = 2\n")
    after = package_sources_digest([package])
    assert after != before
    kept = TaskStore(tmp_path / "tasks", "figure-key", sources=before)
    kept.store(kept.key(abs, (3,)), 3)
    resumed = TaskStore(tmp_path / "tasks", "figure-key", sources=after)
    assert resumed.load(resumed.key(abs, (3,))) == (False, None)
    assert kept.load(kept.key(abs, (3,))) == (True, 3)
    assert TaskStore(tmp_path / "tasks", "figure-key").sources == source_digest()


def test_an_unreadable_task_file_is_recomputed_with_a_note(tmp_path, caplog):
    store = TaskStore(tmp_path / "tasks", "figure-key")
    key = store.key(abs, (2,))
    store.store(key, 2)
    store.path(key).write_text("{not json")
    assert store.load(key) == (False, None)
    assert "not used" in caplog.text


@dataclass(frozen=True)
class _Square:
    value: float

    def __call__(self) -> list[dict]:
        _Resumable.calls.append(self.value)
        if self.value == _Resumable.failing:
            raise RuntimeError("interrupted")
        return [{"x": self.value, "y": self.value ** 2}]


def _run(task):
    return task()


class _Resumable:
    """A contract figure whose compute maps four tasks; the task ``failing`` raises."""

    FIGURE_ID, TITLE, CAPTION = "Resume", "resumable figure", "y = x^2"
    calls: list = []
    failing: float | None = None

    def compute(self, config):
        with open_executor(config) as executor:
            rows = [row for rows in executor.map(_run, [_Square(v) for v in (1.0, 2.0, 3.0, 4.0)]) for row in rows]
        return {"points": pd.DataFrame(rows)}

    def plot(self, data, config):
        fig = Figure()
        fig.subplots().plot(data["points"].x, data["points"].y)
        return fig


def _make(out, *options):
    return main(["make", "--tiny", "--output", str(out), *options], registry={"Resume": _Resumable()})


@pytest.fixture
def figure():
    _Resumable.calls, _Resumable.failing = [], None
    yield _Resumable
    _Resumable.calls, _Resumable.failing = [], None


def test_an_interrupted_build_resumes_with_the_missing_tasks(tmp_path, figure):
    reference = tmp_path / "reference"
    assert _make(reference) == 0
    expected = pd.read_csv(reference / "data" / "Resume_points.csv", comment="#")

    out = tmp_path / "out"
    figure.calls, figure.failing = [], 3.0
    assert _make(out) == 1  # the third task fails; the serial executor runs the fourth all the same
    assert figure.calls == [1.0, 2.0, 3.0, 4.0]
    tasks = list((out / ".cache" / "Resume").glob("*.tasks/*.json"))
    assert len(tasks) == 3

    figure.calls, figure.failing = [], None
    assert _make(out) == 0
    assert figure.calls == [3.0]  # only the missing task ran
    pd.testing.assert_frame_equal(pd.read_csv(out / "data" / "Resume_points.csv", comment="#"), expected)
    assert read_csv_header(out / "data" / "Resume_points.csv")["compute_resumed_tasks"] == "3"
    assert "(resumed: 3 tasks came from an interrupted build)" in computation_lines("Resume", out / "data")[0]
    assert not list((out / ".cache" / "Resume").glob("*.tasks"))  # the data are cached: the task files are gone

    figure.calls = []
    assert _make(out) == 0 and figure.calls == []  # cached


def test_force_recomputes_every_task_and_an_interrupted_forced_build_resumes_without_it(tmp_path, figure):
    out = tmp_path / "out"
    assert _make(out) == 0
    figure.calls, figure.failing = [], 2.0
    assert _make(out, "--force") == 1
    assert figure.calls == [1.0, 2.0, 3.0, 4.0]
    figure.calls, figure.failing = [], None
    assert _make(out) == 0  # the unfinished forced build takes precedence over the older cached data
    assert figure.calls == [2.0]
    figure.calls = []
    assert _make(out, "--force") == 0 and figure.calls == [1.0, 2.0, 3.0, 4.0]


def test_outside_a_make_nothing_is_kept(tmp_path):
    with open_executor(RunConfig(mode="tiny", output_dir=tmp_path)) as executor:
        assert isinstance(executor, SerialExecutor) and not isinstance(executor, CheckpointingExecutor)
        assert list(executor.map(abs, [-1, -2])) == [1, 2]
    assert not list(tmp_path.rglob("*.json"))
