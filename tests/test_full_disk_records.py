"""Issue 36 item 4: nothing is recorded as good on a full disk (files there may be cut short)."""

import os
from collections import namedtuple

import pytest

from gslrun.batch import bedcache
from gslrun.store import integrity
from gslrun.store.cases import CaseStore, StoreError

Stat = namedtuple("Stat", "f_bavail f_frsize")


@pytest.fixture
def full_disk(monkeypatch):
    real = os.statvfs
    monkeypatch.setattr(integrity.os, "statvfs", lambda path: Stat(3, 4096) if "full" in str(path) else real(path))


def test_a_run_on_a_full_disk_is_not_recorded_done_and_the_error_names_its_file(tmp_path, full_disk):
    store = CaseStore(tmp_path / "full")
    folder = store.begin("k", {"label": "x"})
    (folder / "series.csv").write_text("t,s\n0,0.1\n")
    with pytest.raises(StoreError) as err:
        store.finish("k", ("series.csv", "spec.json"), {})
    assert err.value.disk_full and str(folder / "series.csv") in str(err.value)
    assert not store.check("k").reusable and not (folder / "done.json").exists()


def test_a_bed_settled_onto_a_full_disk_is_not_cached(tmp_path, full_disk, monkeypatch):
    from conftest import tiny_wheel_spec

    from gslrun.run.wheel_run import bed_spec_for

    spec = bed_spec_for(tiny_wheel_spec())

    def settle(spec, folder, profile):  # what a settle leaves, torn or not
        for name in bedcache.FILES:
            (folder / name).write_text("x\n")
        return {"key": spec.key(), "inputs": spec.key_dict(), "n_grains": 1, "settle_wall_time_s": 0.0}

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    cache = tmp_path / "full-cache"
    with pytest.raises(StoreError) as err:
        bedcache.get_bed(spec, cache)
    assert err.value.disk_full and any(name in str(err.value) for name in bedcache.FILES)
    assert not list(cache.glob("bed-*")) and not list(cache.glob(".bed-*.tmp"))


def test_an_interrupted_figure_leaves_nothing_behind(tmp_path):
    """Issue 36 item 4: a report's figure is written whole or not at all."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gslrun.io.workspace import atomic_savefig

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    atomic_savefig(fig, tmp_path / "a.png", dpi=50)
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"

    class Stopped:
        def savefig(self, buffer, **options):
            buffer.write(b"\x89PNG half")
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_savefig(Stopped(), tmp_path / "b.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]
    plt.close(fig)
