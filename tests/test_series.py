"""Pure parsers of the wheel deck's output, on the output of a real run (tests/data/)."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gslrun.errors import ParseError
from gslrun.io.series import RAW_COLUMNS, SERIES_COLUMNS, parse_log, parse_raw_series, steady_summary, tidy_series
from gslrun.run.bed import read_data_atoms, seed_primes, surface_profile

DATA_DIR = Path(__file__).resolve().parent / "data"
#: Output of a real tiny-preset wheel run and of one the deck stopped as a blow-up,
#: written by tests/data/make_series_logs.py (run it again when the deck's output changes).
RUN = json.loads((DATA_DIR / "wheel_run.json").read_text())
SERIES_TEXT = (DATA_DIR / "wheel_series.txt").read_text()
LOG_TEXT = (DATA_DIR / "wheel_log.txt").read_text()
BLOWUP_LOG = (DATA_DIR / "wheel_blowup_log.txt").read_text()
SURFACE = pd.read_csv(DATA_DIR / "wheel_surface.csv")
DT, OMEGA, D = RUN["timestep"], RUN["omega"], RUN["diameter"]
DRIVE_START = 3820  # GSLRUN_PHASE drive step=3820 in wheel_log.txt


def _data_lines(text):
    return [ln for ln in text.splitlines()[1:] if ln.strip()]


def _tidy(raw, **kw):
    return tidy_series(
        raw, dt=DT, omega=OMEGA, diameter=D, surface_x=SURFACE["x"].to_numpy(), surface_z=SURFACE["z"].to_numpy(), **kw
    )


def test_raw_series_reads_the_decks_table():
    raw = parse_raw_series(SERIES_TEXT)
    assert list(raw.columns) == RAW_COLUMNS
    assert len(raw) == len(_data_lines(SERIES_TEXT)) == 35
    assert raw["step"].dtype == np.int64 and raw["step"].is_monotonic_increasing
    # sinking (free 0) then driving (free 1), switching once, at the log's drive step
    assert raw["free"].isin([0, 1]).all() and (raw["free"].diff().fillna(0) >= 0).all()
    assert raw.loc[raw["free"] == 0, "step"].max() < DRIVE_START < raw.loc[raw["free"] == 1, "step"].min()
    assert (raw["n_soil"] == RUN["n_grains"]).all()


def test_raw_series_drops_the_torn_last_line_of_a_killed_run():
    last = _data_lines(SERIES_TEXT)[-1]
    torn = SERIES_TEXT + last[: len(last) // 2] + "\n"
    assert parse_raw_series(torn).equals(parse_raw_series(SERIES_TEXT))


def test_raw_series_rejects_wrong_title_and_empty():
    title, rest = SERIES_TEXT.split("\n", 1)
    with pytest.raises(ParseError, match="title"):
        parse_raw_series(title.replace(" vz ", " vy ") + "\n" + rest)
    with pytest.raises(ParseError):
        parse_raw_series("")
    with pytest.raises(ParseError, match="no data"):
        parse_raw_series(title + "\n")


def test_tidy_series_is_what_the_run_wrote():
    """The parsers on the run's own output give the series.csv that run wrote."""
    facts = parse_log(LOG_TEXT)
    tidy = _tidy(parse_raw_series(SERIES_TEXT), drive_start_step=facts.drive_start_step)
    written = pd.read_csv(DATA_DIR / "wheel_series.csv")
    assert list(written.columns) == SERIES_COLUMNS and len(written) > 10
    # (the surface file keeps 7 digits, series.csv 8: h agrees to a few nm)
    pd.testing.assert_frame_equal(tidy[SERIES_COLUMNS], written, rtol=1e-7, atol=1e-8)


def test_tidy_series_definitions():
    raw = parse_raw_series(SERIES_TEXT)
    s = _tidy(raw, drive_start_step=DRIVE_START)
    assert list(s.columns) == SERIES_COLUMNS
    drive = raw[raw["free"] == 1]
    # the first drive line (the solver's doubled mesh forces of a run's first step) is dropped
    kept = drive.iloc[1:].reset_index(drop=True)
    assert len(s) == len(kept) == len(drive) - 1
    assert s["t"].to_numpy() == pytest.approx((kept["step"] - DRIVE_START).to_numpy() * DT)
    x0 = raw.loc[raw["free"] == 0, "x"].iloc[-1]  # where the wheel stood when it started to turn
    assert s["x"].to_numpy() == pytest.approx((kept["x"] - x0).to_numpy())
    assert s["V"].to_numpy() == pytest.approx(kept["vx"].to_numpy())
    assert s["s"].to_numpy() == pytest.approx(1 - kept["vx"].to_numpy() / (OMEGA * D / 2))
    surface = np.interp(kept["x"], SURFACE["x"], SURFACE["z"])
    assert s["h"].to_numpy() == pytest.approx(surface - (kept["z"].to_numpy() - D / 2))
    assert s["T"].to_numpy() == pytest.approx(-kept["ty"].to_numpy())
    assert s["P"].to_numpy() == pytest.approx(-kept["ty"].to_numpy() * OMEGA)
    assert s["Fz"].to_numpy() == pytest.approx(kept["fz"].to_numpy())
    # a wheel that drives: it moved forward, slipped between 0 and 1 on average, and sank
    assert s["x"].iloc[-1] > 0.02 and 0 < s["s"].mean() < 1 and s["h"].mean() > 0


def test_tidy_series_anchors_t_at_the_last_sinking_line_without_the_logs_drive_step():
    raw = parse_raw_series(SERIES_TEXT)
    last_sink = int(raw.loc[raw["free"] == 0, "step"].iloc[-1])
    second_drive = int(raw.loc[raw["free"] == 1, "step"].iloc[1])
    assert _tidy(raw)["t"].iloc[0] == pytest.approx((second_drive - last_sink) * DT)


def test_tidy_series_without_drive_is_a_parse_error():
    sinking = "\n".join(ln for ln in SERIES_TEXT.splitlines() if ln.split()[1] != "1")
    with pytest.raises(ParseError, match="driving"):
        _tidy(parse_raw_series(sinking))


def test_steady_summary_uses_the_late_window():
    t = np.linspace(0, 1, 101)
    df = pd.DataFrame(
        {
            "t": t,
            "x": 0.1 * t,
            "z": 0.1,
            "V": np.where(t < 0.5, 0.0, 0.1),
            "s": np.where(t < 0.5, 1.0, 0.2),
            "h": 0.01,
            "T": 1.0,
            "P": 2.0,
            "Fx": 0.0,
            "Fz": 30.0,
        }
    )
    out = steady_summary(df)
    assert out["t_from"] == pytest.approx(0.5)
    assert out["s_mean"] == pytest.approx(0.2)
    assert out["V_mean"] == pytest.approx(0.1)
    assert out["V_travel"] == pytest.approx(0.1)
    assert steady_summary(df, t_from=0.0)["s_mean"] > 0.5


def test_parse_log_markers_phases_and_speed():
    f = parse_log(LOG_TEXT)
    assert f.complete and f.blowup is None and f.stop == "end_of_bed"
    assert f.hub_mass == pytest.approx(RUN["hub_mass"]) and f.hub_mass == pytest.approx(3.0)
    assert f.drive_start_step == DRIVE_START
    assert f.done["lost"] == 0 and f.done["step"] == 5120
    assert f.sunk["step"] == DRIVE_START and f.sunk["z"] == pytest.approx(0.110334041448928)
    # the deck runs in chunks; each "Loop time" line is one, counted in the phase it ran in
    sink, drive = f.phase_totals("sink"), f.phase_totals("drive")
    assert sink["steps"] == DRIVE_START - 3300 and drive["steps"] == 5120 - DRIVE_START
    drive_loops = [r for r in f.runs if r[0] == "drive"]
    assert drive["particle_steps_per_s_per_core"] == pytest.approx(
        sum(r[3] * r[4] for r in drive_loops) / sum(r[1] for r in drive_loops)
    )
    assert f.rayleigh_measured == pytest.approx(RUN["rayleigh_fraction"])
    assert f.skin_ratio_max == pytest.approx(0.128495315101045)  # the largest GSLRUN_TS skin


def test_parse_log_blowup_and_truncation():
    f = parse_log(BLOWUP_LOG)
    assert f.blowup == RUN["blowup_kind"] == "energy" and f.blowup_phase == "sink"
    assert f.drive_start_step is None
    truncated = parse_log(LOG_TEXT.split("GSLRUN_DONE")[0])  # a run killed before its end
    assert not truncated.complete and truncated.stop == "end_of_bed"


def test_seed_primes_are_distinct_primes_and_seed_dependent():
    a, b = seed_primes(1), seed_primes(2)
    for p in a + b:
        assert p > 10000 and all(p % k for k in range(2, int(p**0.5) + 1))
    assert len(set(a)) == 5 and set(a).isdisjoint(b)
    assert seed_primes(1) == a


DATA = """LIGGGHTS data file

4 atoms
3 atom types

Atoms # granular

1 1 0.01 2890 0.01 0.0 0.020 0 0 0
2 1 0.01 2890 0.03 0.0 0.030 0 0 0
3 1 0.01 2890 0.05 0.0 0.040 0 0 0
4 3 0.005 1e6 0.05 0.0 0.200 0 0 0

Velocities

1 0 0 0 0 0 0
"""


def test_read_data_and_surface_profile():
    atoms = read_data_atoms(DATA)
    assert len(atoms) == 4 and atoms["type"].tolist() == [1, 1, 1, 3]
    surf = surface_profile(atoms, length=0.06, track_halfwidth=0.02, radius=0.005)
    # bins of 2 cm: tops at 25, 35, 45 mm; the hub (type 3) is ignored
    assert surf["z"].tolist() == pytest.approx([0.025, 0.035, 0.045])
    assert surf["x"].tolist() == pytest.approx([0.01, 0.03, 0.05])


def test_surface_profile_is_a_local_mean_not_the_highest_grain():
    rng = np.random.default_rng(0)
    n = 4000
    atoms = pd.DataFrame(
        {
            "id": range(n),
            "type": 1,
            "diameter": 0.01,
            "density": 2890.0,
            "x": rng.uniform(0, 1, n),
            "y": rng.uniform(-0.05, 0.05, n),
            "z": rng.uniform(0, 0.05, n),
        }
    )
    atoms.loc[0, ["x", "y", "z"]] = [0.5, 0.0, 0.5]  # one stray grain high up
    surf = surface_profile(atoms, length=1.0, track_halfwidth=0.05, radius=0.005)
    assert surf["z"].median() == pytest.approx(0.055, abs=0.003)
    assert surf["z"].max() < 0.5


def test_bed_lock_serialises_threads(tmp_path):
    import threading
    import time as _time

    from gslrun.batch.bedcache import key_lock

    inside, overlaps = [], []

    def worker():
        with key_lock(tmp_path, "k"):
            if inside:
                overlaps.append(1)
            inside.append(1)
            _time.sleep(0.05)
            inside.pop()

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert overlaps == []
