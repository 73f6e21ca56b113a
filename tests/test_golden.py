"""The result regression guard (gslrun/batch/golden.py): the golden study reruns to its record."""

import json

import pytest

from gslrun.batch import golden
from gslrun.store import keys


def _record(**runs):
    return {"scene_version": keys.SCENE_VERSION, "runs": runs}


FIG = {"s_mean": 0.05, "h_mean": 0.002, "P_mean": 3.0, "Fz_mean": 29.0}


def test_a_figure_moved_beyond_its_tolerance_is_named():
    now = {"a": {**FIG, "s_mean": 0.05 + 0.004}, "b": {**FIG, "P_mean": 3.0 * 1.06}}
    lines = golden.differences(now, _record(a=FIG, b=FIG))
    assert len(lines) == 1 and lines[0].startswith("b P_mean")


def test_missing_runs_nan_and_another_version_are_named():
    lines = golden.differences(
        {"a": {**FIG, "h_mean": float("nan")}, "new": FIG},
        {"scene_version": keys.SCENE_VERSION + 1, "runs": {"a": FIG, "old": FIG}},
    )
    text = "\n".join(lines)
    assert "SCENE_VERSION" in text and "a h_mean" in text
    assert "new: not in the record" in text and "old: not run" in text


def test_the_record_is_of_todays_version_and_says_why():
    record = json.loads(golden.record_path().read_text())
    assert record["scene_version"] == keys.SCENE_VERSION, "record the golden study again: make golden-record"
    assert record["reason"].strip() and len(record["runs"]) == 8


@pytest.mark.solver
def test_the_golden_study_reruns_to_its_record(tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))  # its own beds: bed code is guarded too
    figures = golden.check(tmp_path / "out", jobs=2)
    assert set(figures) == set(golden.recorded_runs())
