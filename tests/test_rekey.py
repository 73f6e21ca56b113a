"""`gslrun store rekey`: verified results move to today's keys, nothing else does."""

import json

import pytest
from conftest import tiny_wheel_spec
from typer.testing import CliRunner

from gslrun.batch import bedcache, rekey
from gslrun.cli import app
from gslrun.io.workspace import atomic_write_json, stable_hash
from gslrun.run.bed import BedSpec
from gslrun.run.wheel_run import bed_spec_for
from gslrun.store import keys
from gslrun.store.cases import CaseStore
from gslrun.store.integrity import manifest

OLD_SCENE = "0123456789abcdef"
OLD_BED_CODE = "fedcba9876543210"


@pytest.fixture
def legacy(monkeypatch):
    """A former scene and bed code that gslrun.store.keys vouches for (as 1260aca's are)."""
    monkeypatch.setitem(keys.LEGACY_WHEEL_SCENES, OLD_SCENE, (keys.SCENE_VERSION, "test"))
    monkeypatch.setitem(keys.LEGACY_BED_CODES, OLD_BED_CODE, (keys.SCENE_VERSION, "test"))


def _spec(seed=1):
    return tiny_wheel_spec(theta_deg=5.0, seed=seed)


def _stored_run(store: CaseStore, scene: str, seed=1) -> tuple[str, dict]:
    """A finished run filed under the key the former formula gave it (``scene``)."""
    inputs = keys.wheel_run_inputs(_spec(seed), scene)
    key = stable_hash(inputs)
    folder = store.begin(key, {"label": f"target s{seed}", **inputs})
    (folder / "series.csv").write_text("t,s\n0,0.1\n")
    (folder / "meta.json").write_text('{"steady": {}}\n')
    store.finish(key, ("series.csv", "meta.json", "spec.json"), {"label": f"target s{seed}", "wall_s": 3.0})
    return key, inputs


def test_a_run_of_a_vouched_scene_moves_to_the_key_a_sweep_asks_for(tmp_path, legacy):
    store = CaseStore(tmp_path)
    old, inputs = _stored_run(store, OLD_SCENE)
    report = rekey.rekey(tmp_path)
    new = keys.wheel_run_key(keys.wheel_run_inputs(_spec()))
    assert report.moved == [(old, new)] and not report.left
    assert not store.folder(old).exists()
    check = store.check(new)
    assert check.reusable and check.record["rekeyed_from"] == old and check.record["wall_s"] == 3.0
    spec = json.loads((store.folder(new) / "spec.json").read_text())
    assert spec["key"] == new and spec["scene"] == keys.wheel_scene() and spec["run"] == inputs["run"]
    assert (store.folder(new) / "series.csv").read_text() == "t,s\n0,0.1\n"
    again = rekey.rekey(tmp_path)  # a second re-key moves nothing
    assert not again.moved and again.current == [str(store.folder(new))]


def test_runs_of_unknown_scenes_damaged_or_unfinished_runs_stay(tmp_path, legacy):
    store = CaseStore(tmp_path)
    unknown, _ = _stored_run(store, "aaaaaaaaaaaaaaaa", seed=1)
    damaged, _ = _stored_run(store, OLD_SCENE, seed=2)
    (store.folder(damaged) / "series.csv").write_text("t,s\n0,0.9\n")  # not what done.json vouches for
    failed, _ = _stored_run(store, OLD_SCENE, seed=3)
    store.fail(failed, "boom")
    report = rekey.rekey(tmp_path)
    assert not report.moved
    why = dict(report.left)
    assert "does not list" in why[str(store.folder(unknown))]
    assert "not a verified run" in why[str(store.folder(damaged))]
    assert "failed" in why[str(store.folder(failed))]
    assert all(store.folder(k).is_dir() for k in (unknown, damaged, failed))


def test_a_run_whose_spec_does_not_hash_to_its_name_stays(tmp_path, legacy):
    store = CaseStore(tmp_path)
    key, inputs = _stored_run(store, OLD_SCENE)
    moved = store.folder("0000000000000000")
    store.folder(key).rename(moved)
    record = json.loads((moved / "done.json").read_text())
    atomic_write_json(moved / "done.json", {**record, "key": moved.name})
    atomic_write_json(moved / "spec.json", {"key": moved.name, "label": "x", **inputs})
    atomic_write_json(
        moved / "done.json", {**record, "key": moved.name, "files": manifest(moved, list(record["files"]))}
    )
    report = rekey.rekey(tmp_path)
    assert not report.moved and "does not hash" in dict(report.left)[str(moved)]


def _stored_bed(cache, code: str) -> tuple[str, BedSpec]:
    spec = bed_spec_for(_spec())
    inputs = {k: v for k, v in keys.bed_inputs(spec).items() if k != "scene_version"}
    inputs["code"] = code
    key = stable_hash(inputs)
    folder = cache / f"bed-{key}"
    folder.mkdir(parents=True)
    for name in bedcache.FILES:
        (folder / name).write_text(f"{name}\n")
    atomic_write_json(
        folder / "bed.json", {"key": key, "inputs": inputs, "n_grains": 10, "files": manifest(folder, bedcache.FILES)}
    )
    return key, spec


def test_a_bed_of_vouched_code_moves_to_the_key_a_run_asks_for(tmp_path, legacy):
    old, spec = _stored_bed(tmp_path, OLD_BED_CODE)
    other, _ = _stored_bed(tmp_path / "other", "1111111111111111")
    report = rekey.rekey(tmp_path)
    assert report.moved == [(old, spec.key())]
    assert bedcache.check(tmp_path / f"bed-{spec.key()}", spec.key()) is None
    assert not (tmp_path / f"bed-{old}").exists()
    left = rekey.rekey(tmp_path / "other")
    assert not left.moved and "does not list" in left.left[0][1]
    assert (tmp_path / "other" / f"bed-{other}").is_dir()


def test_the_command_reports_and_refuses_a_missing_folder(tmp_path, legacy):
    store = CaseStore(tmp_path)
    _stored_run(store, OLD_SCENE)
    result = CliRunner().invoke(app, ["store", "rekey", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "1 moved to today's keys" in result.output
    result = CliRunner().invoke(app, ["store", "rekey", str(tmp_path / "nowhere")])
    assert result.exit_code != 0 and "not a folder" in result.output


def test_a_sweep_run_and_a_bench_point_of_one_case_share_a_key():
    from gslrun.analysis import bench

    spec = _spec()
    scene = keys.wheel_scene()
    assert bench.point_key(spec, scene) == keys.wheel_run_key(keys.wheel_run_inputs(spec, scene))
    import dataclasses

    shifted = dataclasses.replace(spec, start_shift=0.002)  # a replica on the same bed: another run
    assert bench.point_key(shifted, scene) != bench.point_key(spec, scene)
    vtk = dataclasses.replace(spec, write_vtk=True)  # snapshots are extra files, not another result
    assert bench.point_key(vtk, scene) == bench.point_key(spec, scene)
