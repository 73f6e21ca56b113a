"""Blow-ups forced on the real LIGGGHTS binary, tiny preset, and their parsers.

``tests/test_wheel_scene.py`` forces ``energy`` and ``lost_grains`` with
tightened limits.  Here the wheel really leaves the bed, its state really
goes non-finite, and an absurd time step really blows a bed up, and each
must come back as a typed :class:`SolverBlowUp` with the log tail and no
``series.csv``.

One bed (Earth gravity, the shortest tiny bed: 0.45 m, about 1.1 k grains)
is settled per session in a tmp cache and shared by every wheel case here;
the runs stop within a few tenths of a second of driving.  Measured with
three other LIGGGHTS processes on the 2 cores: settling 5 s, each case 1-5 s.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import EARTH_OMEGA, run_on_cached_bed

from gslrun.batch import bedcache
from gslrun.errors import SolverBlowUp
from gslrun.io.series import RAW_COLUMNS, abort_kind
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run.bed import _settle_figures
from gslrun.run.engine import LaunchProfile
from gslrun.run.wheel_run import WheelRunSpec

ROOT = Path(__file__).resolve().parent.parent
G = 9.81
OMEGA = EARTH_OMEGA  # as in test_wheel_scene.py
BED_LENGTH = 0.45  # the tiny preset's shortest bed (3 D): every case here shares it
PROFILE = LaunchProfile(ranks=1, timeout_s=300)
MESH_LOST = "Mesh (id wheel): Mesh elements have been lost / left the domain"


def _spec(omega=OMEGA, mass=3.0, fidelity=None, drive=0.6):
    fid = fidelity or get_fidelity("tiny")
    run = RunSpec(
        gravity=G,
        theta_deg=0.0,
        omega=omega,
        wheel=WheelGeometry(mass=mass),
        sink_time=0.25,
        drive_time=drive,
        output_interval=fid.output_interval,
    )
    material = load_material(ROOT / "tests" / "data" / "fjs1-untuned.yaml")
    return WheelRunSpec(run, material, fid, bed_length=BED_LENGTH)


@pytest.fixture(scope="session")
def bed_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("blowup-beds")


def _blow_up(spec, case_dir, bed_cache) -> SolverBlowUp:
    with pytest.raises(SolverBlowUp) as err:
        run_on_cached_bed(spec, case_dir, bed_cache, PROFILE)
    e = err.value
    assert e.folder == case_dir
    assert e.log_tail.strip()
    assert not (case_dir / "series.csv").exists()
    assert not (case_dir / "meta.json").exists()
    return e


# ---- wheel_left_bed -------------------------------------------------------------


@pytest.mark.solver
def test_wheel_driven_backwards_off_the_start_is_wheel_left_bed(tmp_path, bed_cache):
    """omega < 0 drives the wheel towards x = 0: it backs off the start of the bed.

    At -omega/2 it backs at about 0.13 m/s, 7 mm per deck chunk, less than
    the 11 mm between the deck's limit (x_min) and the mesh leaving the box,
    so the deck's own check catches it (measured at x = 0.080 m, x_min 0.087 m).
    """
    e = _blow_up(_spec(omega=-OMEGA / 2), tmp_path / "back", bed_cache)
    assert e.kind == "wheel_left_bed"
    assert "GSLRUN_BLOWUP=wheel_left_bed" in e.log_tail
    assert "left the bed" in e.message


@pytest.mark.solver
def test_wheel_thrown_out_of_the_box_between_checks_is_wheel_left_bed(tmp_path, bed_cache):
    """A light wheel (0.3 kg) spun backwards at 12x omega is thrown off the start.

    It leaves at about 1.4 m/s, so the wheel mesh leaves the simulation box
    (about step 4510) before the deck's first check (step 4560), and
    LIGGGHTS aborts with its mesh-lost error; the runner must name that
    wheel_left_bed (it used to be a plain SolverError).
    """
    e = _blow_up(_spec(omega=-12 * OMEGA, mass=0.3, drive=0.3), tmp_path / "thrown", bed_cache)
    assert e.kind == "wheel_left_bed"
    assert MESH_LOST in e.log_tail
    assert "GSLRUN_BLOWUP" not in e.log_tail  # LIGGGHTS stopped first
    assert e.returncode not in (None, 0)


# ---- nan ------------------------------------------------------------------------


@pytest.mark.solver
def test_non_finite_wheel_is_nan(tmp_path, bed_cache):
    """A wheel of 1e-320 kg: 1/m overflows, so the hub's first step is inf * 0 = NaN.

    Not a physical scene: an absurd time step or stiffness never reaches
    the wheel series, because it blows the bed up while settling (next
    tests).  This is the one way found to make the wheel non-finite on the
    real binary.  The NaN never reaches series.txt: the NaN mesh makes
    LIGGGHTS abort at once with "Internal error (./src/tri_mesh_I.h:109)"
    (its sphere-triangle contact finds no barycentric sign pattern), and
    the runner must name that nan (it used to be a plain SolverError).
    """
    e = _blow_up(_spec(mass=1e-320), tmp_path / "nan", bed_cache)
    assert e.kind == "nan"
    assert "Internal error" in e.log_tail and "tri_mesh_I.h" in e.log_tail


@pytest.mark.solver
def test_absurd_time_step_blows_the_bed_up_while_settling(tmp_path):
    """dt = 5 t_R (the most Fidelity accepts): the grains leave the box in 100 steps.

    The wheel never runs: the bed settles with the run's dt, and every grain
    is gone before the deck's own insertion count, so the runner used to
    report ParseError("no grains under the wheel track") without a log
    tail.  LIGGGHTS' insertion line now gives the count: lost_grains.
    """
    fid = get_fidelity("tiny").with_changes(rayleigh_fraction=5.0)
    beds = tmp_path / "beds"
    with pytest.raises(SolverBlowUp) as err:
        run_on_cached_bed(_spec(fidelity=fid), tmp_path / "dt5", beds, PROFILE)
    assert err.value.kind == "lost_grains"
    assert "while the bed settled" in err.value.message
    assert "GSLRUN_SETTLED" in err.value.log_tail
    assert not (tmp_path / "dt5" / "series.csv").exists()
    # no bed cached: the failed settle stays in the bed's place with its failed.json, settled again next time
    kept = [p for p in beds.iterdir() if p.name.startswith("bed-")]
    assert kept and all((p / "failed.json").is_file() and bedcache.check(p, p.name[4:]) for p in kept)
    assert err.value.folder in kept


@pytest.mark.solver
def test_large_time_step_bed_explodes_under_the_sinking_wheel(tmp_path):
    """dt = 0.5 t_R: the bed settles (not quietly), then explodes as the wheel sinks in.

    The deck checks between sink-in chunks as it does while driving, so it
    stops the run itself before driving starts (measured: 7 of 1087 grains
    gone by the second chunk) and the error says it happened while sinking.
    """
    fid = get_fidelity("tiny").with_changes(rayleigh_fraction=0.5)
    e = _blow_up(_spec(fidelity=fid, drive=0.3), tmp_path / "dt05", tmp_path / "beds")
    assert e.kind in ("lost_grains", "energy")
    assert "GSLRUN_BLOWUP" in e.log_tail
    assert "while the wheel sank in" in str(e)
    assert "GSLRUN_PHASE drive" not in (tmp_path / "dt05" / "log.liggghts").read_text()


# ---- the parsers, on canned output ---------------------------------------------------


def _raw(**last):
    row = dict.fromkeys(RAW_COLUMNS, 0.0)
    row.update(step=100, free=1, x=0.1, z=0.1, ke=0.01, n_soil=1000)
    row.update(last)
    return pd.DataFrame([row])


def test_abort_kind_maps_liggghts_errors_and_names_the_cause():
    lost = f"ERROR: {MESH_LOST}. Please use 'boundary m m m' (./src/multi_node_mesh_parallel_I.h:680)\n"
    nan = "ERROR on proc 0: Internal error (./src/tri_mesh_I.h:109)\n"
    limits = dict(n_grains=1000, max_lost=5, ke_limit=1.0)
    assert abort_kind(lost, _raw(), **limits) == "wheel_left_bed"
    assert abort_kind(lost, None, **limits) == "wheel_left_bed"
    assert abort_kind(nan, None, **limits) == "nan"
    # the last output row names the cause: as the deck orders its checks
    assert abort_kind(lost, _raw(x=np.nan), **limits) == "nan"
    assert abort_kind(lost, _raw(n_soil=900, ke=5.0), **limits) == "lost_grains"
    assert abort_kind(lost, _raw(ke=5.0), **limits) == "energy"
    assert abort_kind(nan, _raw(z=np.inf), **limits) == "nan"
    # other solver errors are not blow-ups
    assert abort_kind("ERROR: Unknown command: foo\n", _raw(), **limits) is None
    assert abort_kind(f"WARNING: {MESH_LOST}\n", _raw(), **limits) is None


def test_settle_figures_count_grains_lost_before_the_deck_counts_them():
    text = (
        " - a total of 1093 particle templates (mass 3.535029e+00) inserted so far.\n"
        "GSLRUN_INSERTED n=1\n"
        "GSLRUN_SETTLED chunks=2 ke_per_grain=0 atoms=0 quiet=1\n"
    )
    figs = _settle_figures(text)
    assert figs["n_inserted"] == 1093 and figs["n_grains"] == 0
    # a deck count alone still works
    assert (
        _settle_figures("GSLRUN_INSERTED n=40\nGSLRUN_SETTLED chunks=2 ke_per_grain=0 atoms=40 quiet=1\n")["n_inserted"]
        == 40
    )
