"""Runs finished by a sibling study are adopted, verified, instead of run again."""

import json
from pathlib import Path

from gslrun.batch import sibling_runs
from gslrun.batch.sweep import RunState, Status
from gslrun.store.cases import CaseState, CaseStore


def _finished(root: Path, key: str, text: str = "t,s\n0,0.1\n") -> CaseStore:
    store = CaseStore(root)
    folder = store.begin(key, {"label": "x"})
    (folder / "series.csv").write_text(text)
    store.finish(key, ["series.csv"], {})
    return store


def _state(store: CaseStore, key: str) -> RunState:
    state = RunState(key, f"run {key}", None, store.folder(key))  # type: ignore[arg-type]
    state.found = store.check(key)
    return state


def test_a_finished_sibling_run_is_copied_and_verified(tmp_path):
    _finished(tmp_path / "paper", "k1")
    own = CaseStore(tmp_path / "variant")
    (tmp_path / "variant" / "runs").mkdir(parents=True)
    states = [_state(own, "k1"), _state(own, "k2")]
    taken = sibling_runs.adopt(own, states, sibling_runs.sibling_stores(tmp_path / "variant"))
    assert [s.key for s in taken] == ["k1"]
    assert states[0].status is Status.REUSED and own.check("k1").state is CaseState.DONE
    assert own.read("k1", "series.csv") == b"t,s\n0,0.1\n"
    assert states[1].status is Status.PENDING  # nobody has it: it runs
    assert not list((tmp_path / "variant" / "runs").glob(".*adopting"))


def test_a_damaged_sibling_run_is_not_adopted(tmp_path):
    sibling = _finished(tmp_path / "paper", "k1")
    (sibling.folder("k1") / "series.csv").write_text("t,s\n0,0.9\n")  # not what done.json vouches for
    _finished(tmp_path / "other", "k1", "t,s\n0,0.2\n")  # a second sibling holds it intact
    own = CaseStore(tmp_path / "variant")
    states = [_state(own, "k1")]
    sibling_runs.adopt(own, states, sibling_runs.sibling_stores(tmp_path / "variant"))
    assert own.read("k1", "series.csv") == b"t,s\n0,0.2\n"


def test_own_folders_are_left_to_the_sweep(tmp_path):
    _finished(tmp_path / "paper", "k1")
    own = CaseStore(tmp_path / "variant")
    own.fail("k1", "LIGGGHTS stopped")  # our own failed attempt: the sweep reports and reruns it
    states = [_state(own, "k1")]
    assert sibling_runs.adopt(own, states, sibling_runs.sibling_stores(tmp_path / "variant")) == []
    assert json.loads((own.folder("k1") / "failed.json").read_text())["error"] == "LIGGGHTS stopped"
