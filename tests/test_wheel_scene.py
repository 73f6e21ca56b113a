"""The wheel-on-slope scene on the real LIGGGHTS binary, tiny preset.

One bed is settled for the whole module (session-scoped cache in a tmp
folder); every case after the first reuses it.  Earth gravity keeps the
runs short (a few seconds each).
"""

import json
import math
from pathlib import Path

import pandas as pd
import pytest
from conftest import EARTH_OMEGA, run_on_cached_bed

from gslrun.errors import SolverBlowUp
from gslrun.io.series import SERIES_COLUMNS
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run.engine import LaunchProfile
from gslrun.run.wheel_run import WheelRunSpec

pytestmark = pytest.mark.solver

ROOT = Path(__file__).resolve().parent.parent
G = 9.81
OMEGA = EARTH_OMEGA  # the paper's slow Moon case, GSL-scaled to Earth
SINK, DRIVE = 0.25, 0.6
PROFILE = LaunchProfile(ranks=1, timeout_s=300)


def _spec(theta, fidelity=None, sink_time=SINK, drive_time=DRIVE, seed=1, **scene):
    """The module's wheel run on slope ``theta``; ``scene``: the WheelRunSpec's own knobs (bed_length, ...)."""
    tiny = get_fidelity("tiny")
    run = RunSpec(
        gravity=G,
        theta_deg=theta,
        omega=OMEGA,
        wheel=WheelGeometry(),
        sink_time=sink_time,
        drive_time=drive_time,
        output_interval=tiny.output_interval,
        seed=seed,
    )
    return WheelRunSpec(run, load_material(ROOT / "tests" / "data" / "fjs1-untuned.yaml"), fidelity or tiny, **scene)


@pytest.fixture(scope="session")
def bed_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("beds")


@pytest.fixture(scope="session")
def cases(tmp_path_factory, bed_cache):
    """Lazily run each slope once per session: {theta: WheelResult}."""
    root = tmp_path_factory.mktemp("cases")
    done = {}

    def get(theta):
        if theta not in done:
            done[theta] = run_on_cached_bed(_spec(theta), root / f"theta{theta:+g}", bed_cache, PROFILE)
        return done[theta]

    return get


def test_flat_run_writes_tidy_series_and_metadata(cases):
    res = cases(0)
    s = res.series
    assert list(s.columns) == SERIES_COLUMNS
    assert s["t"].iloc[0] > 0 and s["t"].iloc[0] < 0.05  # t = 0 at drive start
    assert s["t"].is_monotonic_increasing
    on_disk = pd.read_csv(res.case_dir / "series.csv")
    assert list(on_disk.columns) == SERIES_COLUMNS and len(on_disk) == len(s)
    meta = json.loads((res.case_dir / "meta.json").read_text())
    assert meta["particle_count"] > 500
    assert meta["grains_lost"] == 0
    assert meta["hub_mass"] == pytest.approx(WheelGeometry().mass, rel=1e-6)
    assert meta["particle_steps_per_s_per_core"] > 1e5
    # LIGGGHTS' own dt/t_Rayleigh agrees with the one computed in Python
    assert meta["rayleigh_fraction_liggghts"] == pytest.approx(get_fidelity("tiny").rayleigh_fraction, rel=0.02)
    assert (res.case_dir / "log.liggghts").is_file()


def test_normal_force_balances_weight_in_steady_driving(cases):
    for theta in (0, 10):
        res = cases(theta)
        weight_n = WheelGeometry().mass * G * math.cos(math.radians(theta))
        assert res.steady["Fz_mean"] == pytest.approx(weight_n, rel=0.10), theta


def test_slip_bounded_positive_power_and_sinkage_on_flat(cases):
    st = cases(0).steady
    assert -1.0 <= st["s_mean"] <= 1.0
    assert ((cases(0).series["s"] >= -1.5) & (cases(0).series["s"] <= 1.5)).mean() > 0.9
    assert st["P_mean"] > 0
    assert st["T_mean"] > 0
    assert st["h_mean"] > 0


def test_climbing_slips_more_than_descending(cases):
    up, down = cases(10).steady, cases(-10).steady
    assert up["s_mean"] > down["s_mean"] + 0.05
    # climbing also needs more power
    assert up["P_mean"] > down["P_mean"]


def test_second_case_reuses_the_cached_bed(cases, bed_cache):
    first, second = cases(0), cases(10)
    beds = [p for p in bed_cache.iterdir() if p.name.startswith("bed-")]
    assert len(beds) == 1  # one settled bed for all cases
    assert first.metadata["bed"]["key"] == second.metadata["bed"]["key"]
    reused = sorted([first.metadata["bed"]["reused"], second.metadata["bed"]["reused"]])
    assert reused == [False, True] or reused == [True, True]
    # the reused case ran no settling deck of its own
    assert not (second.case_dir / "bed_settle.in").exists()
    assert second.metadata["wall_time_s"]["bed"] == 0.0


def test_energy_blow_up_is_typed_and_carries_the_log_tail(tmp_path, bed_cache, cases):
    cases(0)  # make sure the bed exists, so this stays quick
    with pytest.raises(SolverBlowUp) as err:
        run_on_cached_bed(_spec(0, ke_blowup_factor=1e-12), tmp_path / "blowup", bed_cache, PROFILE)
    assert err.value.kind == "energy"
    assert "GSLRUN_BLOWUP=energy" in err.value.log_tail
    assert err.value.folder == tmp_path / "blowup"
    assert not (tmp_path / "blowup" / "series.csv").exists()


def test_vtk_output_only_when_asked(tmp_path, bed_cache, cases):
    plain = cases(0).case_dir
    assert not (plain / "post").exists()
    same_bed = cases(0).metadata["bed"]["dims"]["length"]
    spec = _spec(0, drive_time=0.1, write_vtk=True, bed_length=same_bed)
    res = run_on_cached_bed(spec, tmp_path / "vtk", bed_cache, PROFILE)
    post = res.case_dir / "post"
    assert any(post.glob("soil_*.vtk")) and any(post.glob("wheel_*.stl"))
    assert res.metadata["bed"]["reused"]


def test_two_mpi_ranks_agree_with_one_within_noise(tmp_path, bed_cache, cases):
    one = cases(0)
    # a shorter drive on the same bed keeps this quick; compare the same window
    spec = _spec(0, drive_time=0.3, bed_length=one.metadata["bed"]["dims"]["length"])
    two = run_on_cached_bed(spec, tmp_path / "np2", bed_cache, LaunchProfile(ranks=2, timeout_s=300))
    assert two.metadata["ranks"] == 2 and two.metadata["bed"]["reused"]

    def window(series):
        return series[(series["t"] >= 0.15) & (series["t"] <= 0.3)].mean()

    # A different rank count sums forces in another order, and DEM is chaotic:
    # the runs are two realisations.  At the tiny preset (6.5 mm grains under
    # 8.5 mm grousers) realisations of this case were seen to scatter by ~0.13
    # in mean slip, so the bounds are that wide; the weight balance is not noise.
    a, b = window(one.series), window(two.series)
    assert abs(a["s"] - b["s"]) < 0.2
    assert b["P"] == pytest.approx(a["P"], rel=0.35)
    assert b["h"] == pytest.approx(a["h"], abs=0.004)
    weight = WheelGeometry().mass * G
    assert b["Fz"] == pytest.approx(weight, rel=0.15)
    assert a["Fz"] == pytest.approx(weight, rel=0.15)


def test_lost_grains_blow_up_is_typed(tmp_path, bed_cache, cases):
    cases(0)
    # a limit below zero trips on the first check: the counting and the typed error are real
    with pytest.raises(SolverBlowUp) as err:
        run_on_cached_bed(_spec(0, max_lost_grains=-1), tmp_path / "lost", bed_cache, PROFILE)
    assert err.value.kind == "lost_grains"
    assert "GSLRUN_BLOWUP=lost_grains" in err.value.log_tail


def test_concurrent_cases_settle_a_bed_once(tmp_path):
    import threading

    from gslrun.batch.bedcache import get_bed
    from gslrun.run.wheel_run import bed_spec_for

    bspec = bed_spec_for(_spec(0, seed=7))
    cache = tmp_path / "beds"
    results, errors = [], []

    def want():
        try:
            results.append(get_bed(bspec, cache, PROFILE))
        except Exception as err:  # noqa: BLE001 - reported below
            errors.append(err)

    threads = [threading.Thread(target=want) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert sorted(r.reused for r in results) == [False, True]
    assert len({r.folder for r in results}) == 1
    assert [p.name for p in cache.iterdir() if p.name.startswith("bed-")] == [results[0].folder.name]
    assert not [p for p in cache.iterdir() if p.name.endswith(".tmp")]
    # a different seed is a different, independently packed bed
    other = get_bed(bed_spec_for(_spec(0, seed=8)), cache, PROFILE)
    assert other.folder != results[0].folder
    assert other.surface["z"].to_numpy().tolist() != results[0].surface["z"].to_numpy().tolist()


def test_frozen_far_field_follows_the_wheel_and_keeps_the_weight_balance(tmp_path, bed_cache, cases):
    """With the far field frozen, fewer grains move, the window advances with
    the axle, and the run still balances the weight and drives forward."""
    import dataclasses

    flat = cases(0)
    fid = dataclasses.replace(get_fidelity("tiny"), freeze_beyond=0.3)
    spec = _spec(0, fidelity=fid, bed_length=flat.metadata["bed"]["dims"]["length"])
    res = run_on_cached_bed(spec, tmp_path / "frozen", bed_cache, PROFILE)
    meta = res.metadata
    assert meta["bed"]["reused"], "a drive-only knob must not settle a new bed"
    window = meta["frozen_far_field"]
    assert window["updates"] >= 3
    assert 0.2 < window["mean_active_fraction"] < 0.95
    log = (res.case_dir / "log.liggghts").read_text()
    los = [float(line.split("lo=")[1].split()[0]) for line in log.splitlines() if line.startswith("GSLRUN_WINDOW")]
    assert los[-1] > los[0], "the window must move with the wheel"
    assert meta["grains_lost"] == 0
    assert res.steady["Fz_mean"] == pytest.approx(WheelGeometry().mass * G, rel=0.10)
    assert res.steady["V_mean"] > 0 and -1 <= res.steady["s_mean"] <= 1
    # parked far field (the default): only the window and its shells are in
    # the scene; slabs come back ahead, soil behind is deleted, none is lost
    assert window["parked"]
    assert window["mean_active_fraction"] < window["mean_resident_fraction"] < 1.0
    residents = [
        int(line.split("resident=")[1].split()[0]) for line in log.splitlines() if line.startswith("GSLRUN_WINDOW")
    ]
    assert max(residents) < meta["particle_count"]
    assert "atoms added" in log, "the wheel must have reached a parked slab"
    assert any(b < a for a, b in zip(residents, residents[1:])), "soil behind the wheel must be deleted"
    assert not list(res.case_dir.glob("park*.dump")), "the slab files are scratch"
    # every grain read back has the soil's density (a grain left at the default
    # density of 1 would show as a Rayleigh time 54x shorter)
    assert meta["rayleigh_fraction_liggghts"] == pytest.approx(fid.rayleigh_fraction, rel=0.02)


def test_a_frozen_far_field_on_two_ranks_is_cut_across_the_width_and_both_ranks_work(tmp_path, bed_cache, cases):
    """The window travels along x, so slabs along x would leave one rank all its grains
    (a 3.5 mm run cut so held every grain on one rank for half its drive); cut across
    the width, both ranks own about half the scene at every chunk."""
    import dataclasses

    flat = cases(0)
    fid = dataclasses.replace(get_fidelity("tiny"), freeze_beyond=0.3)
    spec = _spec(0, fidelity=fid, drive_time=0.3, bed_length=flat.metadata["bed"]["dims"]["length"])
    res = run_on_cached_bed(spec, tmp_path / "frozen-np2", bed_cache, LaunchProfile(ranks=2, timeout_s=300))
    log = (res.case_dir / "log.liggghts").read_text()
    assert "1 by 2 by 1 MPI processor grid" in log
    shares = [
        (float(line.split()[1]), float(line.split()[5]))
        for line in log.splitlines()
        if line.startswith("Nlocal:") and " ave " in line
    ]  # "Nlocal: AVE ave MAX max MIN min"
    chunks = [(ave, low) for ave, low in shares if ave > 0]
    assert len(chunks) >= 3
    assert min(low / ave for ave, low in chunks) > 0.8, chunks
    assert res.metadata["grains_lost"] == 0
    assert res.steady["Fz_mean"] == pytest.approx(WheelGeometry().mass * G, rel=0.15)


def test_the_sink_in_ends_at_the_cap_or_when_settled(cases, tmp_path, bed_cache):
    """Default tolerances: settled or capped, recorded either way. Loose ones on a long cap:
    the deck stops sinking early, with the weight carried."""
    sink = json.loads((cases(0).case_dir / "meta.json").read_text())["sink"]
    assert sink["cap"] == SINK and sink["criterion"]["checks"] == 2 and isinstance(sink["settled"], bool)
    assert 0 < sink["end_time"] <= SINK + 1e-3
    assert sink["settled"] or sink["end_time"] >= SINK - 1e-3  # unsettled: it ran to the cap

    loose = get_fidelity("tiny").with_changes(sink_settle_speed=0.05, sink_settle_force=0.2)
    res = run_on_cached_bed(_spec(0, fidelity=loose, sink_time=1.0), tmp_path / "loose", bed_cache, PROFILE)
    sink = res.metadata["sink"]
    assert sink["settled"] and sink["end_time"] < 0.6  # settles in about 0.2 s at Earth gravity
    assert sink["end_time_scaled"] == pytest.approx(sink["end_time"] / math.sqrt(0.15 / G))
    checks = (res.case_dir / "stdout.txt").read_text().count("GSLRUN_SETTLE")
    assert checks == round(sink["steps"] / sink["criterion"]["check_steps"] + 0.49)
