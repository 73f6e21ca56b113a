"""The benchmark's points and the calibration's cases live in the case store
(gslrun.store.cases) like a sweep's runs: a damaged result is rerun and named,
never believed; a failed or killed case runs again; one writer per folder.

The solver is a stand-in here (these tests check the bookkeeping, not
physics); tests/test_bench.py runs the quick benchmark on the real binary.
"""

import json
import logging
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import FJS1
from test_integrity import damage
from typer.testing import CliRunner

from gslrun.analysis import bench
from gslrun.batch import bedcache
from gslrun.calibration import runner as calib
from gslrun.errors import ParseError, SolverBlowUp, SolverError
from gslrun.model.materials import load_material
from gslrun.run import wheel_run
from gslrun.store import folderlock
from gslrun.store.cases import CaseState

HOWS = ["deleted", "emptied", "halved", "torn"]


# ---- the benchmark ------------------------------------------------------------------


def fake_run_wheel(calls, fail=()):
    """Stands in for wheel_run.run_wheel (and for the bed it is handed): a time step of 3 t_R blows up,
    as the real one does."""

    def run(spec, folder, bed, profile, bed_wall_s=0.0):
        label = f"dt={spec.fidelity.rayleigh_fraction:g} g={spec.run.gravity:.4g} shift={spec.start_shift:g}"
        calls.append(label)
        if spec.fidelity.rayleigh_fraction in fail:
            raise SolverError("ERROR: deliberately broken", folder=folder, returncode=1)
        if spec.fidelity.rayleigh_fraction >= 3:
            raise SolverBlowUp("energy", "soil kinetic energy above 1 J while driving", folder=folder)
        t = np.linspace(0, 0.4, 41)
        s = 0.2 + 0.05 * spec.fidelity.rayleigh_fraction
        series = pd.DataFrame(
            {
                "t": t,
                "x": 0.1 * t,
                "z": 0.1 + 0 * t,
                "V": 0.1 + 0 * t,
                "s": s + 0 * t,
                "h": 0.01 + 0 * t,
                "T": 0.5 + 0 * t,
                "P": 1.0 + 0 * t,
                "Fx": 0 * t,
                "Fz": 5.0 + 0 * t,
            }
        )
        series.to_csv(folder / wheel_run.SERIES_CSV, index=False)
        (folder / "surface.csv").write_text("x,z\n0,0.05\n1,0.05\n")
        meta = {
            "inputs": spec.inputs(),
            "particle_count": 1000,
            "wall_time_s": {"wheel_deck": 1.0},
            "solver_cpu_time_s": 1.0,
            "steady": {"s_mean": s, "h_mean": 0.01, "P_mean": 1.0, "Fz_mean": 5.0},
        }
        (folder / wheel_run.META_JSON).write_text(json.dumps(meta))
        return types.SimpleNamespace(metadata=meta)

    return run


def _bench(tmp_path, sections=("stability",), run=True):
    out = tmp_path / "bench"
    bench.run_bench(load_material(FJS1), out, bench.quick_plan(), sections=sections, run=run)
    return out, pd.read_csv(out / f"{sections[0]}.csv")


@pytest.fixture
def benched(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(wheel_run, "run_wheel", fake_run_wheel(calls))
    monkeypatch.setattr(bedcache, "bed_of_run", lambda *a: (None, 0.0))
    out, table = _bench(tmp_path)
    assert sorted(calls) == ["dt=0.25 g=1.635 shift=0", "dt=3 g=1.635 shift=0"]
    calls.clear()
    return out, table, calls


def _folder_of(out, rayleigh_fraction):
    for done in sorted((out / "runs").glob("*/done.json")):
        spec = json.loads((done.parent / "spec.json").read_text())
        if spec["fidelity"]["rayleigh_fraction"] == rayleigh_fraction:
            return done.parent
    raise AssertionError(rayleigh_fraction)


def test_bench_points_are_cases_of_the_store_with_checksums(benched):
    out, table, calls = benched
    statuses = dict(zip(table["rayleigh_fraction"], table["status"]))
    assert statuses == {0.25: "ok", 3.0: "blow-up: energy"}
    ok = json.loads((_folder_of(out, 0.25) / "done.json").read_text())
    assert {"series.csv", "meta.json", "surface.csv", "spec.json"} == set(ok["files"])
    blown = json.loads((_folder_of(out, 3.0) / "done.json").read_text())
    assert set(blown["files"]) == {"outcome.json", "spec.json"}  # a blow-up is the point's result
    _bench(out.parent)
    assert calls == [], "a rerun reuses every point, the blown-up one too"


@pytest.mark.parametrize("how", HOWS)
def test_a_damaged_bench_point_is_named_and_rerun(benched, how, caplog):
    out, table, calls = benched
    victim = _folder_of(out, 0.25)
    damage(victim / "series.csv", how)
    with caplog.at_level(logging.WARNING):
        _, again = _bench(out.parent)
    assert calls == ["dt=0.25 g=1.635 shift=0"], "only the damaged point reruns"
    (warning,) = [r.getMessage() for r in caplog.records if "running it again" in r.getMessage()]
    assert "damaged" in warning and str(victim / "series.csv") in warning
    assert again.equals(table)


def test_report_only_never_reads_a_damaged_point(benched):
    out, table, calls = benched
    victim = _folder_of(out, 0.25)
    damage(victim / "series.csv", "halved")
    _, report = _bench(out.parent, run=False)
    assert calls == []
    row = report[report["rayleigh_fraction"] == 0.25].iloc[0]
    assert row["status"] == "not run" and "damaged" in row["message"] and "series.csv" in row["message"]
    assert pd.isna(row["s"])
    assert "series.csv" in (out / "stability.md").read_text()


def test_a_failed_bench_point_is_recorded_and_runs_again(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(wheel_run, "run_wheel", fake_run_wheel(calls, fail=(0.25,)))
    monkeypatch.setattr(bedcache, "bed_of_run", lambda *a: (None, 0.0))
    out, table = _bench(tmp_path)
    row = table[table["rayleigh_fraction"] == 0.25].iloc[0]
    assert row["status"] == "failed" and "deliberately broken" in row["message"]
    monkeypatch.setattr(wheel_run, "run_wheel", fake_run_wheel(calls))
    monkeypatch.setattr(bedcache, "bed_of_run", lambda *a: (None, 0.0))
    calls.clear()
    _, again = _bench(tmp_path)
    assert calls == ["dt=0.25 g=1.635 shift=0"], "the failure reruns; the blow-up is a result and does not"
    assert dict(zip(again["rayleigh_fraction"], again["status"])) == {0.25: "ok", 3.0: "blow-up: energy"}


HOLD = textwrap.dedent("""
    import sys, time
    from gslrun.store import folderlock
    with folderlock.hold(sys.argv[1], what=sys.argv[2]):
        print("held", flush=True)
        time.sleep(60)
""")


@pytest.fixture
def held(tmp_path):
    """A folder whose lock another process holds."""
    procs = []

    def hold(folder, what):
        script = tmp_path / "hold.py"
        script.write_text(HOLD)
        proc = subprocess.Popen([sys.executable, str(script), str(folder), what], stdout=subprocess.PIPE, text=True)
        assert proc.stdout.readline().strip() == "held"
        procs.append(proc)
        return proc

    yield hold
    for proc in procs:
        proc.kill()
        proc.wait()


def test_a_second_benchmark_in_a_busy_folder_is_refused(tmp_path, monkeypatch, held):
    calls = []
    monkeypatch.setattr(wheel_run, "run_wheel", fake_run_wheel(calls))
    monkeypatch.setattr(bedcache, "bed_of_run", lambda *a: (None, 0.0))
    first = held(tmp_path / "bench", "benchmark")
    with pytest.raises(folderlock.FolderBusy, match=f"another benchmark .*pid {first.pid}"):
        _bench(tmp_path)
    assert calls == [] and not (tmp_path / "bench" / "runs").exists()


# ---- the calibration cases --------------------------------------------------------------


@pytest.fixture
def fake_solver(monkeypatch):
    """run_deck stands in for LIGGGHTS: it writes the case's log and a specimen."""
    ran = []

    def run_deck(deck, folder, profile=None):
        ran.append(folder.name)
        (folder / "stdout.txt").write_text("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\ncalib: done\n")
        (folder / "specimen.data").write_text("LIGGGHTS data file\n")
        return types.SimpleNamespace(wall_time_s=0.01)

    monkeypatch.setattr(calib, "run_deck", run_deck)
    return ran


def _build(folder):
    deck = folder / "deck.in"
    deck.write_text("# stand-in\n")
    return deck


def _case(tmp_path, kind="fill", value=1.0, needs=("specimen.data",), read=None, reread=None):
    read = read or (lambda folder: {"measured": value})
    return calib.run_case(
        tmp_path / "cases", kind, {"test": kind, "x": 1}, _build, read, calib.Slots(1), None, needs=needs, reread=reread
    )


def test_a_calibration_case_records_checksums_and_is_reused(tmp_path, fake_solver):
    first = _case(tmp_path)
    assert not first["reused"] and fake_solver == [Path(first["folder"]).name]
    folder = tmp_path / "cases" / fake_solver[0]
    done = json.loads((folder / "done.json").read_text())
    assert set(done["files"]) == {"spec.json", "result.json", "stdout.txt", "specimen.data"}
    assert json.loads((folder / "spec.json").read_text())["key"] == folder.name
    again = _case(tmp_path)
    assert again["reused"] and again["measured"] == 1.0 and len(fake_solver) == 1


def test_calibration_keys_are_the_ones_of_before_the_store(tmp_path, fake_solver):
    """Case folders of the running search keep their names: the key is unchanged."""
    from gslrun.io.workspace import stable_hash

    got = _case(tmp_path)
    full = {"test": "fill", "x": 1, "case_version": calib.CASE_VERSION, "templates": calib.deck_fingerprint()}
    assert got["folder"].endswith(f"fill-{stable_hash(full)}")


@pytest.mark.parametrize("name", ["result.json", "stdout.txt", "specimen.data"])
@pytest.mark.parametrize("how", HOWS)
def test_a_damaged_calibration_result_is_named_and_rerun(tmp_path, fake_solver, caplog, name, how):
    first = _case(tmp_path)
    folder = tmp_path / "cases" / fake_solver[0]
    damage(folder / name, how)
    with caplog.at_level(logging.WARNING):
        again = _case(tmp_path, value=2.0)
    assert not again["reused"] and again["measured"] == 2.0, "the damaged result is not believed"
    assert len(fake_solver) == 2
    (warning,) = [r.getMessage() for r in caplog.records if "running it again" in r.getMessage()]
    assert "damaged" in warning and str(folder / name) in warning
    assert _case(tmp_path)["reused"] and first["folder"] == again["folder"]


def test_a_failed_calibration_case_is_recorded_and_runs_again(tmp_path, fake_solver, caplog):
    def broken(folder):
        raise ParseError(f"{folder}: the fill deck wrote no specimen")

    with pytest.raises(ParseError):
        _case(tmp_path, read=broken)
    folder = tmp_path / "cases" / fake_solver[0]
    assert calib.store_of(tmp_path / "cases").check(folder.name).state == CaseState.FAILED
    with caplog.at_level(logging.WARNING):
        again = _case(tmp_path)
    assert not again["reused"] and len(fake_solver) == 2
    assert any("failed" in r.getMessage() and "no specimen" in r.getMessage() for r in caplog.records)


def test_a_finished_deck_whose_output_was_refused_is_read_again_and_then_verified(tmp_path, fake_solver):
    def broken(folder):
        raise ParseError(f"{folder}: the mould is not full")

    with pytest.raises(ParseError):
        _case(tmp_path, kind="bulk", needs=(), read=broken)
    folder = tmp_path / "cases" / fake_solver[0]
    got = _case(tmp_path, kind="bulk", needs=(), read=broken, reread=lambda f: {"measured": 5.0})
    assert got["reread"] and got["reused"] and got["measured"] == 5.0 and len(fake_solver) == 1
    assert not (folder / "failed.json").exists()
    assert {"spec.json", "result.json", "stdout.txt"} == set(json.loads((folder / "done.json").read_text())["files"])
    assert _case(tmp_path, kind="bulk", needs=())["measured"] == 5.0 and len(fake_solver) == 1
    damage(folder / "stdout.txt", "halved")  # from now on a damaged log is a damaged case
    assert _case(tmp_path, kind="bulk", needs=(), value=6.0)["measured"] == 6.0 and len(fake_solver) == 2


def test_an_evaluation_asks_the_store_whether_its_fill_is_finished(tmp_path, fake_solver):
    from gslrun.calibration.settings import settings_for

    material, settings = load_material(FJS1), settings_for("tiny", (4.0e3, 8.0e3, 16.0e3))
    root = tmp_path / "cases"
    assert calib._finished_fill(material, settings, root) is None
    fill = calib.run_case(
        root,
        "fill",
        calib._fill_identity(material, settings),
        _build,
        lambda f: {"specimen": "specimen.data"},
        calib.Slots(1),
        None,
        needs=("specimen.data",),
    )
    assert calib._finished_fill(material, settings, root) == {"folder": fill["folder"]}
    damage(Path(fill["folder"]) / "stdout.txt", "torn")  # its log tells whether it is agitated
    assert calib._finished_fill(material, settings, root) is None


def test_a_calibration_case_killed_mid_way_runs_again(tmp_path, fake_solver):
    _case(tmp_path)
    folder = tmp_path / "cases" / fake_solver[0]
    (folder / "done.json").unlink()  # what a SIGKILL between the run and its marker leaves
    assert not _case(tmp_path)["reused"] and len(fake_solver) == 2


def test_an_older_case_whose_params_do_not_hash_to_its_name_is_not_believed(tmp_path, fake_solver, caplog):
    _case(tmp_path)
    folder = tmp_path / "cases" / fake_solver[0]
    spec = json.loads((folder / "spec.json").read_text())
    spec.pop("key")
    for name in ("done.json", "spec.json"):
        (folder / name).unlink()
    (folder / "params.json").write_text(json.dumps({**spec, "x": 2}))  # another case's params
    with caplog.at_level(logging.WARNING):
        again = _case(tmp_path, value=3.0)
    assert not again["reused"] and again["measured"] == 3.0
    assert any("does not hash to its name" in r.getMessage() for r in caplog.records)


def test_the_archived_search_cases_hash_to_their_names():
    """The cases a search resumes from (docs/explanation/guarantees.md) would be adopted."""
    from conftest import ROOT

    from gslrun.io.workspace import stable_hash

    folders = sorted((ROOT / "docs" / "calibration" / "standard-search" / "cases").glob("*-*"))
    assert folders
    for folder in folders:
        params = json.loads((folder / "params.json").read_text())
        assert stable_hash(params) == folder.name.split("-", 1)[1], folder
        assert (folder / "stdout.txt").is_file() and json.loads((folder / "result.json").read_text())


def test_a_second_calibration_into_a_busy_folder_is_refused(tmp_path, monkeypatch, held, solver_looks_installed):
    from gslrun.calibration import session
    from gslrun.cli import app

    monkeypatch.setattr(session, "evaluate", lambda *a, **k: pytest.fail("no case may start"))
    out = tmp_path / "calib"
    first = held(out / "cases", "calibration")
    result = CliRunner().invoke(app, ["calibrate", "--material", str(FJS1), "--fidelity", "tiny", "--out", str(out)])
    assert result.exit_code == folderlock.FolderBusy.exit_code, result.output
    text = " ".join(result.output.split())
    assert "in use by another calibration" in text and f"pid {first.pid}" in text
    assert "Traceback" not in result.output
    assert first.poll() is None  # the first holder is untouched
