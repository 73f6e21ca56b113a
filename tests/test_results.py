"""gslrun.batch.results: the one read path for finished runs, every file verified."""

import pytest

from gslrun.batch import results
from gslrun.io.workspace import stable_hash
from gslrun.store.cases import CaseStore
from gslrun.store.integrity import DamagedFile


def _run(store: CaseStore, label: str) -> str:
    inputs = {"run": {"label": label}}
    key = stable_hash(inputs)
    folder = store.begin(key, {"label": label, **inputs})
    (folder / "series.csv").write_text("t,s\n0,0.1\n1,0.2\n")
    (folder / "meta.json").write_text('{"steady": {"s_mean": 0.15}}\n')
    store.finish(key, ("series.csv", "meta.json", "spec.json"), {"label": label})
    return key


def test_only_verified_runs_are_read_and_their_files_are_checked(tmp_path):
    store = CaseStore(tmp_path)
    good, bad, failed = _run(store, "good"), _run(store, "bad"), _run(store, "failed")
    (store.folder(bad) / "meta.json").write_text('{"steady": {"s_mean": 9}}\n')  # not what done.json says
    store.fail(failed, "boom")
    runs = list(results.finished_runs(tmp_path))
    assert [r.key for r in runs] == [good]
    assert runs[0].label == "good" and runs[0].meta["steady"]["s_mean"] == 0.15
    assert list(runs[0].series()["s"]) == [0.1, 0.2]
    (store.folder(good) / "series.csv").write_text("t,s\n0,0.9\n1,0.2\n")  # damaged after it was listed
    with pytest.raises(DamagedFile):
        runs[0].series()


def test_a_folder_without_runs_has_none(tmp_path):
    assert list(results.finished_runs(tmp_path)) == []


def test_a_sibling_run_is_copied_by_the_store_and_verified(tmp_path):
    mine, theirs = CaseStore(tmp_path / "a"), CaseStore(tmp_path / "b")
    key = _run(theirs, "x")
    assert mine.copy_from(theirs, key).reusable and mine.check(key).reusable
    (theirs.folder(key) / "series.csv").write_text("changed\n")
    other = _run(theirs, "y")
    (theirs.folder(other) / "series.csv").write_text("changed\n")
    assert not mine.copy_from(theirs, other).reusable and not mine.folder(other).exists()
