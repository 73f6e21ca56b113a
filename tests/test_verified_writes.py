"""Issue 36 item 4: every store write is verified before it is recorded.

gslrun's own files (a run's results, done.json, bed.json, every report) go
through workspace.atomic_write_bytes: written to a temporary sibling, synced
(fsync), read back and compared, then renamed into place. Files the solver
wrote are synced before their checksums are recorded. A full or failing
disk (ENOSPC, EIO, bytes that read back differently) is an error naming the
path, nothing is recorded as good and no temporary file is left behind.
The faults are injected at the write call; a real size-limited tmpfs is used
where this process may mount one (root). No solver.
"""

from __future__ import annotations

import errno
import io
import os
import subprocess
from pathlib import Path

import pytest

from gslrun.batch import bedcache
from gslrun.io import workspace
from gslrun.store import integrity
from gslrun.store.cases import CaseStore, StoreError


def _raise(code: int):
    def fail(*args, **kwargs):
        raise OSError(code, os.strerror(code))

    return fail


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EIO, errno.EDQUOT])
def test_a_write_that_fails_at_fsync_names_the_path_and_leaves_the_old_file(tmp_path, monkeypatch, code):
    target = tmp_path / "report.md"
    target.write_text("old\n")
    monkeypatch.setattr(workspace.os, "fsync", _raise(code))
    with pytest.raises(OSError) as err:
        workspace.atomic_write_text(target, "new\n")
    assert err.value.errno == code and err.value.filename == str(target)
    assert target.read_text() == "old\n" and _leftovers(tmp_path) == []


def test_a_write_that_fails_mid_way_names_the_path(tmp_path, monkeypatch):
    class Failing(io.BytesIO):
        def __init__(self, fd, mode):
            os.close(fd)
            super().__init__()

        def write(self, data):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(workspace.os, "fdopen", Failing)
    target = tmp_path / "meta.json"
    with pytest.raises(OSError) as err:
        workspace.atomic_write_json(target, {"a": 1})
    assert err.value.errno == errno.ENOSPC and err.value.filename == str(target)
    assert not target.exists() and _leftovers(tmp_path) == []


@pytest.mark.parametrize("back", [b"", b"torn", b"x" * 9 + b"!"])
def test_bytes_that_read_back_differently_are_not_renamed_into_place(tmp_path, monkeypatch, back):
    """A disk that takes the write but returns other bytes (short, torn, flipped): EIO naming the path."""
    real_open = open
    monkeypatch.setattr(
        workspace,
        "open",
        lambda path, mode="r", *a, **k: io.BytesIO(back) if "b" in mode else real_open(path, mode, *a, **k),
        raising=False,
    )
    target = tmp_path / "series.csv"
    with pytest.raises(OSError) as err:
        workspace.atomic_write_bytes(target, b"x" * 10)
    assert err.value.errno == errno.EIO and err.value.filename == str(target)
    assert not target.exists() and _leftovers(tmp_path) == []


def test_a_good_write_reads_back_what_was_written(tmp_path):
    target = tmp_path / "deep" / "a.bin"
    workspace.atomic_write_bytes(target, bytes(range(256)) * 100)
    assert target.read_bytes() == bytes(range(256)) * 100 and _leftovers(target.parent) == []


def test_done_json_that_cannot_be_written_is_not_recorded_and_names_it(tmp_path, monkeypatch):
    store = CaseStore(tmp_path / "out")
    folder = store.begin("k", {"label": "x"})
    (folder / "series.csv").write_text("t,s\n0,0.1\n")
    real = workspace.os.fsync
    calls = []

    def fsync(fd):  # the solver's files sync; done.json's own write meets a full disk
        calls.append(fd)
        if any(p.name.startswith(".done.json.") for p in folder.iterdir()):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(fd)

    monkeypatch.setattr(workspace.os, "fsync", fsync)
    with pytest.raises(StoreError) as err:
        store.finish("k", ("series.csv", "spec.json"), {})
    assert err.value.disk_full and str(folder / "done.json") in str(err.value)
    assert not store.check("k").reusable and not (folder / "done.json").exists()
    assert _leftovers(folder) == []


def test_a_solver_file_the_disk_did_not_take_is_not_checksummed(tmp_path, monkeypatch):
    """fsync of a file the solver wrote reports a lost write (EIO): no done.json vouches for it."""
    store = CaseStore(tmp_path / "out")
    folder = store.begin("k", {"label": "x"})
    (folder / "series.csv").write_text("t,s\n0,0.1\n")
    real = integrity.os.fsync

    def fsync(fd):
        if os.readlink(f"/proc/self/fd/{fd}").endswith("series.csv"):
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        return real(fd)

    monkeypatch.setattr(integrity.os, "fsync", fsync)
    with pytest.raises(StoreError) as err:
        store.finish("k", ("series.csv", "spec.json"), {})
    assert str(folder / "series.csv") in str(err.value) and "Input/output error" in str(err.value)
    assert not (folder / "done.json").exists()


def test_a_bed_whose_record_cannot_be_written_is_not_cached(tmp_path, monkeypatch):
    from conftest import tiny_wheel_spec

    from gslrun.run.wheel_run import bed_spec_for

    spec = bed_spec_for(tiny_wheel_spec())

    def settle(spec, folder, profile):
        for name in bedcache.FILES:
            (folder / name).write_text("x\n")
        # the disk fails from here on: after the cache's lock was taken (its lock file is synced too)
        monkeypatch.setattr(integrity.os, "fsync", _raise(errno.EIO))
        return {"key": spec.key(), "inputs": spec.key_dict(), "n_grains": 1, "settle_wall_time_s": 0.0}

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    cache = tmp_path / "cache"
    with pytest.raises(StoreError) as err:
        bedcache.get_bed(spec, cache)
    assert any(str(name) in str(err.value) for name in bedcache.FILES)
    assert not list(cache.glob("bed-*")) and not list(cache.glob(".bed-*.tmp"))


# ---- a real full disk: a tmpfs of 64 kB -------------------------------------------------


@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 kB tmpfs at tmp_path/disk, unmounted after the test; skipped where it cannot be mounted."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a size-limited tmpfs needs root")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    try:
        yield disk
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True)


def test_a_write_onto_a_really_full_disk_names_the_path_and_leaves_nothing(tiny_disk):
    target = tiny_disk / "big.bin"
    with pytest.raises(OSError) as err:
        workspace.atomic_write_bytes(target, b"x" * (256 * 1024))
    assert err.value.errno == errno.ENOSPC and err.value.filename == str(target)
    assert list(tiny_disk.iterdir()) == []


def test_a_run_finished_on_a_really_full_disk_is_not_recorded(tiny_disk):
    store = CaseStore(tiny_disk / "out")
    folder = store.begin("k", {"label": "x"})
    with open(folder / "series.csv", "wb") as handle:  # what a solver leaves: as much as fitted
        try:
            handle.write(b"1.0,2.0\n" * 20000)
        except OSError:
            pass
    with pytest.raises(StoreError) as err:
        store.finish("k", ("series.csv", "spec.json"), {})
    assert err.value.disk_full and str(folder) in str(err.value)
    assert not store.check("k").reusable and not (folder / "done.json").exists()


def test_a_report_on_a_really_full_disk_is_a_clean_error_naming_its_file(tiny_disk, tmp_path):
    from cli_checks import invoke

    measured = tmp_path / "m.csv"
    rows = "".join(f"{i * 0.001:.3f},0.1,0.5,1,2\n" for i in range(4000))
    measured.write_text("t [s],V [m/s],s,h [mm],P [W]\n" + rows)
    out = tiny_disk / "report"
    outcome = invoke(["predict", measured, "--omega", "pi", "--no-plots", "--out", out])
    assert outcome.exit_code != 0 and not outcome.traceback, outcome.describe()
    assert ("the disk is full" in outcome.output or "No space left" in outcome.output) and str(out) in outcome.output
    assert not list(out.rglob(".*")), "a temporary file was left behind"
