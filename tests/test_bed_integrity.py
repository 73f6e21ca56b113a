"""A damaged bed is detected and settled again, a failed settle names a folder that exists.

Issue 12: a bed.data cut at a line boundary (600 of 1093 grains) gave exit 0
with a sinkage of -24.5 mm instead of 4.6 mm; a truncated bed.restart was
blamed on the run and stayed cached; a torn bed.data gave a traceback; a
failed settle named a temp folder already deleted, with an empty log tail.
The real-solver tests settle tiny beds at Earth gravity (about 6 s each).
"""

import json
import shutil
from pathlib import Path

import pytest
from conftest import EARTH_OMEGA

from gslrun.batch import bedcache
from gslrun.errors import ParseError, SolverError
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run.bed import DATA, META, RESTART, SURFACE, read_data_atoms
from gslrun.run.engine import LaunchProfile
from gslrun.run.wheel_run import WheelRunSpec, bed_spec_for

ROOT = Path(__file__).resolve().parent.parent
PROFILE = LaunchProfile(ranks=1, timeout_s=300)


def _bed_spec(seed=1):
    fid = get_fidelity("tiny")
    run = RunSpec(
        gravity=9.81,
        theta_deg=0.0,
        omega=EARTH_OMEGA,
        wheel=WheelGeometry(),
        sink_time=0.25,
        drive_time=0.6,
        output_interval=fid.output_interval,
        seed=seed,
    )
    return bed_spec_for(WheelRunSpec(run, load_material(ROOT / "studies" / "materials" / "fjs1.yaml"), fid))


def cut_at_line(path: Path, keep: float = 0.55):
    lines = path.read_bytes().splitlines(keepends=True)
    path.write_bytes(b"".join(lines[: int(len(lines) * keep)]))


def tear(path: Path):
    data = path.read_bytes()
    mid = len(data) // 2
    path.write_bytes(data[:mid] + b"#@!" + data[mid + 3 :])


def truncate(path: Path, keep: float = 0.5):
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


DAMAGES = {
    "bed.data cut at a line boundary": (DATA, cut_at_line),
    "bed.data torn": (DATA, tear),
    "bed.restart truncated": (RESTART, truncate),
    "surface.csv deleted": (SURFACE, lambda p: p.unlink()),
}


# ---- the parser on its own ------------------------------------------------------

DATA_TEXT = """LIGGGHTS data file

3 atoms
3 atom types

Atoms

1 1 0.01 2890 0.1 0.0 0.01 0 0 0
2 1 0.01 2890 0.2 0.0 0.01 0 0 0
3 3 0.005 1000 0.3 0.0 0.20 0 0 0

Velocities

1 0 0 0 0 0 0
"""


def test_data_reader_reads_whole_files():
    atoms = read_data_atoms(DATA_TEXT)
    assert list(atoms["id"]) == [1, 2, 3]


def test_data_reader_refuses_a_file_cut_at_a_line_boundary():
    cut = DATA_TEXT.replace("3 3 0.005 1000 0.3 0.0 0.20 0 0 0\n", "")
    with pytest.raises(ParseError, match="2 atoms listed, the header says 3"):
        read_data_atoms(cut, source="bed.data")


def test_data_reader_refuses_a_torn_line_without_a_traceback():
    torn = DATA_TEXT.replace("2 1 0.01 2890 0.2 0.0 0.01", "2 1 0.01 28#@!")
    with pytest.raises(ParseError, match=r"bed.data: line 9 \(in Atoms\) is torn"):
        read_data_atoms(torn, source="bed.data")


# ---- the cache, with a stand-in for the settle -----------------------------------


@pytest.fixture
def fake_settle(monkeypatch):
    calls = []

    def settle(spec, folder, profile):
        calls.append(folder)
        (folder / RESTART).write_bytes(b"restart" * 1000)
        (folder / DATA).write_text(DATA_TEXT)
        (folder / SURFACE).write_text("x,z\n0.1,0.02\n0.2,0.02\n")
        (folder / "stdout.txt").write_text("settled\n")
        return {"key": spec.key(), "inputs": spec.key_dict(), "n_grains": 2, "settle_wall_time_s": 0.0}

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    return calls


def test_bed_json_records_checksums_and_the_grain_count(fake_settle, tmp_path):
    bed = bedcache.get_bed(_bed_spec(), tmp_path)
    meta = json.loads((bed.folder / META).read_text())
    assert set(meta["files"]) == {RESTART, DATA, SURFACE} and meta["n_grains"] == 2
    assert bedcache.check(bed.folder, bed.spec_key) is None
    assert bedcache.get_bed(_bed_spec(), tmp_path).reused and len(fake_settle) == 1


@pytest.mark.parametrize("name", list(DAMAGES))
def test_a_damaged_bed_is_named_and_settled_again(fake_settle, tmp_path, caplog, name):
    filename, how = DAMAGES[name]
    bed = bedcache.get_bed(_bed_spec(), tmp_path)
    how(bed.folder / filename)
    assert filename in bedcache.check(bed.folder, bed.spec_key)
    again = bedcache.get_bed(_bed_spec(), tmp_path)
    assert not again.reused and len(fake_settle) == 2
    assert bedcache.check(again.folder, again.spec_key) is None
    assert any("damaged" in r.getMessage() and filename in r.getMessage() for r in caplog.records)


def test_a_bed_json_without_checksums_is_settled_again(fake_settle, tmp_path):
    bed = bedcache.get_bed(_bed_spec(), tmp_path)
    meta = json.loads((bed.folder / META).read_text())
    del meta["files"]
    (bed.folder / META).write_text(json.dumps(meta))
    assert not bedcache.get_bed(_bed_spec(), tmp_path).reused


def test_a_failed_settle_names_a_folder_that_exists_with_its_log(monkeypatch, tmp_path):
    def settle(spec, folder, profile):
        (folder / "stdout.txt").write_text("inserting grains\nERROR: something went wrong (fix_insert.cpp:1)\n")
        raise SolverError("ERROR: something went wrong", folder=folder, returncode=1, log_tail="")

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    with pytest.raises(SolverError) as info:
        bedcache.get_bed(_bed_spec(), tmp_path)
    err = info.value
    assert err.folder.is_dir() and (err.folder / "stdout.txt").is_file()
    assert "something went wrong" in err.log_tail
    assert str(err.folder) in str(err) and "bed settle failed" in str(err)
    assert not list(tmp_path.glob(".bed-*.tmp"))


def test_a_settle_that_leaves_an_unreadable_log_is_named_too(monkeypatch, tmp_path):
    def settle(spec, folder, profile):
        (folder / "stdout.txt").write_text("half a log\n")
        raise ParseError("settle log has no GSLRUN_SETTLED line (run truncated?)")

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    with pytest.raises(SolverError) as info:
        bedcache.get_bed(_bed_spec(), tmp_path)
    assert info.value.folder.is_dir() and "half a log" in info.value.log_tail


def test_stale_temp_folders_are_removed_and_live_ones_kept(tmp_path):
    import fcntl

    stale = tmp_path / ".bed-aaaa.1234.xyz.tmp"
    live = tmp_path / ".bed-bbbb.5678.xyz.tmp"
    for folder in (stale, live):
        folder.mkdir()
        (folder / "log.liggghts").write_text("x")
    with open(tmp_path / ".bed-bbbb.lock", "a+") as held:  # a settle under way holds its key's lock
        fcntl.flock(held.fileno(), fcntl.LOCK_EX)
        import subprocess
        import sys

        # another process looks: the lock is held by us, so live stays
        code = "import sys; from gslrun.batch import bedcache; print([p.name for p in bedcache.remove_stale_temps(sys.argv[1])])"
        out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['.bed-aaaa.1234.xyz.tmp']"
    assert not stale.exists() and live.is_dir()


# ---- real beds -----------------------------------------------------------------


@pytest.fixture(scope="module")
def settled(tmp_path_factory):
    cache = tmp_path_factory.mktemp("beds")
    bed = bedcache.get_bed(_bed_spec(), cache, PROFILE)
    assert not bed.reused
    return bed


@pytest.mark.solver
@pytest.mark.parametrize("name", ["bed.data cut at a line boundary", "bed.data torn", "bed.restart truncated"])
def test_a_damaged_real_bed_is_settled_again_to_the_same_bed(settled, tmp_path, name):
    filename, how = DAMAGES[name]
    cache = tmp_path / "beds"
    shutil.copytree(settled.folder.parent, cache, ignore=shutil.ignore_patterns(".*"))
    folder = cache / settled.folder.name
    how(folder / filename)
    again = bedcache.get_bed(_bed_spec(), cache, PROFILE)
    assert not again.reused
    assert again.n_grains == settled.n_grains
    # the DEM is deterministic: the bed settled again is the one that was damaged
    for name in (RESTART, DATA, SURFACE):
        assert (folder / name).read_bytes() == (settled.folder / name).read_bytes(), name
    assert len(again.track_surface(0.04)) > 0


# ---- the bed cache is a case store ---------------------------------------------------


def test_a_bed_settled_by_an_earlier_gslrun_is_reused_as_it_is(fake_settle, tmp_path):
    """A bed folder of the cache before the store (bed.json with its checksums, no spec.json) is read as it is."""
    from gslrun.store.integrity import manifest

    spec = _bed_spec()
    folder = tmp_path / f"bed-{spec.key()}"
    folder.mkdir()
    (folder / RESTART).write_bytes(b"restart" * 100)
    (folder / DATA).write_text(DATA_TEXT)
    (folder / SURFACE).write_text("x,z\n0.1,0.02\n")
    record = {"key": spec.key(), "inputs": spec.key_dict(), "n_grains": 2, "files": manifest(folder, bedcache.FILES)}
    (folder / META).write_text(json.dumps(record))
    bed = bedcache.get_bed(spec, tmp_path)
    assert bed.reused and fake_settle == [] and bed.n_grains == 2
    assert not (folder / "spec.json").exists()  # read, not rewritten
    assert [b.key for b in bedcache.finished_beds(tmp_path)] == [spec.key()]


def test_a_failed_settle_stays_in_the_bed_s_place_and_is_settled_again(monkeypatch, fake_settle, tmp_path):
    def failing(spec, folder, profile):
        (folder / "stdout.txt").write_text("ERROR: Lost atoms\n")
        raise SolverError("ERROR: Lost atoms", folder=folder, returncode=1)

    spec = _bed_spec()
    with monkeypatch.context() as m:
        m.setattr(bedcache, "settle_bed", failing)
        with pytest.raises(SolverError) as info:
            bedcache.get_bed(spec, tmp_path)
    folder = tmp_path / f"bed-{spec.key()}"
    assert info.value.folder == folder and "Lost atoms" in info.value.log_tail
    failed = json.loads((folder / "failed.json").read_text())
    assert failed["key"] == spec.key() and "Lost atoms" in failed["error"]
    assert bedcache.store_of(tmp_path).check(spec.key()).state.value == "failed"
    bed = bedcache.get_bed(spec, tmp_path)  # the store's rule: a failed case runs again
    assert not bed.reused and len(fake_settle) == 1 and not (folder / "failed.json").exists()
    assert json.loads((folder / "spec.json").read_text())["key"] == spec.key()


def test_threads_that_need_one_bed_settle_it_once(monkeypatch, tmp_path):
    import threading
    import time

    calls = []

    def slow(spec, folder, profile):
        calls.append(folder)
        time.sleep(0.3)
        for name in (RESTART, DATA, SURFACE):
            (folder / name).write_text(DATA_TEXT if name == DATA else "x,z\n0.1,0.02\n")
        return {"key": spec.key(), "inputs": spec.key_dict(), "n_grains": 2}

    monkeypatch.setattr(bedcache, "settle_bed", slow)
    beds = []
    threads = [threading.Thread(target=lambda: beds.append(bedcache.get_bed(_bed_spec(), tmp_path))) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(calls) == 1 and sorted(b.reused for b in beds) == [False, True, True]


def test_open_bed_names_a_damaged_bed(fake_settle, tmp_path):
    from gslrun.store.integrity import DamagedFile

    bed = bedcache.get_bed(_bed_spec(), tmp_path)
    assert bedcache.open_bed(bed.folder).read(DATA) == DATA_TEXT.encode()
    (bed.folder / DATA).write_text("changed")
    with pytest.raises(DamagedFile, match=DATA):
        bedcache.open_bed(bed.folder)
