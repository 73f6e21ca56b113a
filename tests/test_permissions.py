"""Files and folders gslrun makes have the modes the umask gives, as a plain open and mkdir would.

Issue 38: with umask 022, series.csv, meta.json, errors.csv, exported CSVs
were 0600 and bed folders 0700 (tempfile's owner-only modes, never
changed), so a shared project folder or GSLRUN_BED_CACHE did not work.
"""

import os
import stat

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from conftest import tiny_wheel_spec  # noqa: E402

from gslrun.batch import bedcache  # noqa: E402
from gslrun.io.workspace import (  # noqa: E402
    atomic_dir,
    atomic_savefig,
    atomic_write_json,
    atomic_write_text,
    temp_dir,
)
from gslrun.run.bed import DATA, META, RESTART, SURFACE  # noqa: E402
from gslrun.run.wheel_run import bed_spec_for  # noqa: E402
from gslrun.store import folderlock
from gslrun.store.cases import CaseStore  # noqa: E402


@pytest.fixture(params=[0o022, 0o027, 0o002])
def umask(request):
    before = os.umask(request.param)
    try:
        yield request.param
    finally:
        os.umask(before)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_atomic_files_and_folders_follow_the_umask(umask, tmp_path):
    file_mode, dir_mode = 0o666 & ~umask, 0o777 & ~umask
    atomic_write_text(tmp_path / "errors.csv", "a,b\n1,2\n")
    atomic_write_json(tmp_path / "meta.json", {"a": 1})
    fig = plt.figure()
    atomic_savefig(fig, tmp_path / "figure.png")
    plt.close(fig)
    for name in ("errors.csv", "meta.json", "figure.png"):
        assert mode(tmp_path / name) == file_mode, name
    with atomic_dir(tmp_path / "built") as tmp:
        (tmp / "x").write_text("x")
    assert mode(tmp_path / "built") == dir_mode
    assert mode(temp_dir(tmp_path, ".t.")) == dir_mode
    assert not list(tmp_path.glob(".*.tmp"))[1:]  # only the temp_dir made on purpose


def test_a_run_folder_and_its_records_follow_the_umask(umask, tmp_path):
    store = CaseStore(tmp_path / "out")
    with store.lock():
        folder = store.begin("k", {"label": "x"})
        atomic_write_text(folder / "series.csv", "t,s\n0,0.1\n")
        store.finish("k", ["series.csv"], {"label": "x"})
    assert mode(folder) == 0o777 & ~umask
    for name in ("spec.json", "series.csv", "done.json"):
        assert mode(folder / name) == 0o666 & ~umask, name
    # the folder lock is opened read-write by whoever sweeps next: group-writable under umask 002
    assert mode(tmp_path / "out" / folderlock.LOCK_NAME) == 0o666 & ~umask


def test_a_settled_bed_follows_the_umask(umask, tmp_path, monkeypatch):
    spec = bed_spec_for(tiny_wheel_spec())

    def settle(bspec, folder, profile):  # the solver's files, as LIGGGHTS (umask-following) writes them
        for name in (RESTART, DATA):
            (folder / name).write_text(name)
        (folder / SURFACE).write_text("x,z\n0,0.04\n1,0.04\n")
        return {"key": bspec.key(), "n_grains": 10, "settle_wall_time_s": 0.0}

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    cache = tmp_path / "beds"
    bed = bedcache.get_bed(spec, cache)
    assert not bed.reused
    assert mode(bed.folder) == 0o777 & ~umask
    assert mode(bed.folder / META) == 0o666 & ~umask
