"""Calibration pieces that need no solver: meshes, series analysis, search, report."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from gslrun.calibration import bulk_density, direct_shear, meshes, report, search
from gslrun.calibration.mohr_coulomb import fit
from gslrun.calibration.runner import Evaluation
from gslrun.calibration.settings import parse_stresses, settings_for
from gslrun.errors import ConfigError, ParseError
from gslrun.model.materials import load_material

ROOT = Path(__file__).resolve().parent.parent
MATERIAL = ROOT / "studies" / "materials" / "fjs1.yaml"


# ---- meshes -----------------------------------------------------------------


def _check_triangles(tris):
    for t in tris:
        meshes._normal(t)  # raises on a degenerate triangle


def test_box_meshes_are_clean_and_flanges_cover_the_travel(tmp_path):
    st = settings_for("tiny")
    g = direct_shear.box_geometry(st)
    _check_triangles(meshes.lower_half(g))
    _check_triangles(meshes.upper_half(g))
    _check_triangles(meshes.top_plate(g, 0.0))
    assert g.flange > st.shear_strain * g.length + st.diameter
    assert g.plate_gap < 2 * st.fidelity.min_radius
    paths = meshes.write_shear_box(tmp_path, g, 0.0)
    for p in paths.values():
        text = p.read_text()
        assert text.startswith("solid") and "endsolid" in text
        assert text.count("facet normal") == text.count("endfacet")
    assert paths["lower"].read_text().count("endfacet") == 2 + 8 + 8


def test_mould_mesh_and_volume(tmp_path):
    tris = meshes.mould_wall(0.05, 0.1, n_sides=32)
    _check_triangles(tris)
    assert len(tris) == 32 * 2 * 2
    # inscribed polygon area approaches the circle's
    assert meshes.polygon_area(1.0, 4096) == pytest.approx(math.pi, rel=1e-5)
    assert meshes.polygon_area(1.0, 48) < math.pi


def test_degenerate_triangle_is_refused():
    with pytest.raises(ValueError):
        meshes._normal(((0, 0, 0), (1, 0, 0), (2, 0, 0)))


# ---- shear series -----------------------------------------------------------


def _series_text(disp, tau, sigma, area, g=9.81, m_upper=0.5, truncate=False):
    lines = ["step " + " ".join(direct_shear.SERIES_COLUMNS[1:])]
    for i, (u, t, s) in enumerate(zip(disp, tau, sigma)):
        fz_plate = s * area - m_upper * g
        fx = t * area
        lines.append(f"{i} {u} {0.8 * fx} {0.2 * fx} {-fx} {fz_plate} 0.0 0.05 {m_upper} 500 {-s * 2e-4} {-t * 2e-4}")
    if truncate:
        lines.append("999 0.1 2.0")
    return "\n".join(lines) + "\n"


def test_analyse_finds_peak_and_residual():
    area, length = 0.01, 0.1
    disp = np.linspace(0, 0.015, 301)
    tau = 3000 * (1 - np.exp(-disp / 0.001)) + 800 * np.exp(-(((disp - 0.004) / 0.0015) ** 2))
    sigma = np.full_like(disp, 5000.0)
    text = _series_text(disp, tau, sigma, area, truncate=True)
    series = direct_shear.read_series(text)
    assert len(series) == 301  # the truncated row is dropped
    r = direct_shear.analyse(series, area, 9.81, 5000.0, length, residual_window=0.25, core_volume=2e-4)
    assert r.disp_peak == pytest.approx(0.004, abs=0.0008)
    assert r.tau_peak == pytest.approx(tau.max(), rel=0.03)
    assert r.tau_residual == pytest.approx(3000, rel=0.01)
    assert r.sigma_peak == pytest.approx(5000, rel=1e-6)
    assert r.lost_grains == 0
    assert r.core_tau_peak == pytest.approx(r.tau_peak, rel=1e-9)
    assert r.core_sigma_residual == pytest.approx(5000, rel=1e-9)


def test_short_series_is_a_parse_error():
    with pytest.raises(ParseError):
        direct_shear.read_series("step disp\n1 0.0\n")


def test_bulk_density_result_from_stdout():
    text = (
        "calib: settled pour at step 100 ke/grain 1e-12\n"
        "calib: poured grains 900 top 0.12\n"
        "calib: result grains 800 mass 2.89 top 0.10\n"
    )
    r = bulk_density.read_result(text, 0.002, 2890.0, 0.05)
    assert r.bulk_density == pytest.approx(1445.0)
    assert r.solid_fraction == pytest.approx(0.5)
    assert r.grains == 800 and r.poured_grains == 900
    with pytest.raises(ParseError):
        bulk_density.read_result("nothing here", 0.002, 2890.0, 0.05)


def _not_full(tops):
    return (
        "calib: mould not full after 42 layers\n"
        "calib: poured grains 900 top 0.10\n"
        f"calib: wall cells top {' '.join(str(t) for t in tops)} rim 0.1\n"
        "calib: result grains 800 mass 2.89 top 0.10\n"
    )


def test_a_mould_a_little_low_at_one_wall_cell_is_read_with_its_bound():
    # one cell 4 mm below full over 1e-3 m2 of a 2e-3 m3 mould: at most 0.2 % empty
    text = _not_full([0.099, 0.095, 0.099])
    r = bulk_density.read_result(text, 0.002, 2890.0, 0.05, full_height=0.099, cell_area=1e-3)
    assert r.wall_deficit == pytest.approx(0.004 * 1e-3 / 0.002)
    assert r.bulk_density == pytest.approx(1445.0)


def test_a_mould_left_low_is_refused_with_its_bound():
    text = _not_full([0.09, 0.08, 0.099])  # 2.8 cm of cells empty over 1e-3 m2: 1.4 % of the volume
    with pytest.raises(ParseError, match=r"not full.*1\.4 %"):
        bulk_density.read_result(text, 0.002, 2890.0, 0.05, full_height=0.099, cell_area=1e-3)
    with pytest.raises(ParseError, match="not full"):  # without the geometry: refused, as before
        bulk_density.read_result(_not_full([0.099, 0.095]), 0.002, 2890.0, 0.05)


# ---- settings -----------------------------------------------------------------


def test_stresses_parse_and_need_three():
    assert parse_stresses("2, 5,10") == (2000.0, 5000.0, 10000.0)
    with pytest.raises(ConfigError):
        parse_stresses("2,x")
    with pytest.raises(ConfigError):
        settings_for("tiny", (2e3, 5e3))


def test_calibration_timestep_is_capped_below_the_preset():
    m = load_material(MATERIAL)
    st = settings_for("standard")
    t_r = st.fidelity.rayleigh_time(m.grain_density, m.poisson_ratio)
    assert st.timestep(m.grain_density, m.poisson_ratio) <= st.max_rayleigh_fraction * t_r * (1 + 1e-12)


# ---- search: see tests/test_calibration_search.py ------------------------------


# ---- report -------------------------------------------------------------------


def _fake_evaluation(tmp_path):
    m = load_material(MATERIAL)
    st = settings_for("tiny")
    shears = []
    for s, t in [(2e3, 1.9e3), (5e3, 3.9e3), (1e4, 7.1e3)]:
        shears.append(
            {
                "folder": str(tmp_path / f"missing-{s:.0f}"),
                "shear": {
                    "normal_stress_nominal": s,
                    "plate_stress_mean": s,
                    "sigma_peak": s * 1.1,
                    "tau_peak": t,
                    "disp_peak": 0.005,
                    "sigma_residual": s * 1.1,
                    "tau_residual": 0.9 * t,
                    "final_displacement": 0.02,
                    "grains": 600,
                    "lost_grains": 0,
                    "rows": 400,
                    "core_sigma_peak": s * 1.2,
                    "core_tau_peak": t,
                    "core_disp_peak": 0.005,
                    "core_sigma_residual": s * 1.2,
                    "core_tau_residual": 0.9 * t,
                },
            }
        )
    bulk = {
        "bulk_density": {
            "bulk_density": 1500.0,
            "solid_fraction": 1500 / 2890,
            "mass": 3.0,
            "grains": 800,
            "mould_volume": 0.002,
            "poured_grains": 900,
            "layer_height": 0.05,
        },
        "timestep": 1e-4,
    }
    pf = fit([s["shear"]["sigma_peak"] for s in shears], [s["shear"]["tau_peak"] for s in shears])
    rf = fit([s["shear"]["sigma_residual"] for s in shears], [s["shear"]["tau_residual"] for s in shears])
    return Evaluation(
        material=m,
        settings=st,
        bulk=bulk,
        shears=shears,
        peak_fit=pf,
        residual_fit=rf,
        core_fit=pf,
        wall_time_s=10.0,
        cpu_time_s=20.0,
    )


def test_report_table_flags_assumed_targets(tmp_path):
    ev = _fake_evaluation(tmp_path)
    rep = report.build(ev, "gslrun calibrate --fidelity tiny")
    rows = {r["quantity"]: r for r in rep["comparison"]}
    assert set(rows) == {"min_bulk_density", "cohesion", "friction_angle"}
    for key, r in rows.items():
        t = ev.material.targets[key]
        assert r["assumed"] == t.assumed
    assert rows["min_bulk_density"]["error"] == pytest.approx(1500.0 - ev.material.targets["min_bulk_density"].value)
    text = report.markdown(rep)
    assert "Measured versus target" in text
    assert "grain diameters" in text
    if any(r["assumed"] for r in rows.values()):
        assert "**assumed**" in text


def test_report_writes_files_and_figures(tmp_path):
    ev = _fake_evaluation(tmp_path)
    rep = report.write(ev, tmp_path / "out", "gslrun calibrate")
    assert (tmp_path / "out" / "report.md").exists()
    assert (tmp_path / "out" / "report.json").exists()
    assert (tmp_path / "out" / "mohr_coulomb.png").stat().st_size > 1000
    assert set(rep["figures"]) == {"shear_curves", "mohr_coulomb"}


# ---- command ------------------------------------------------------------------


def _app():
    typer = pytest.importorskip("typer")
    from gslrun.cli.calibrate import calibrate_command

    app = typer.Typer()
    app.command()(calibrate_command)
    return app


def test_command_help_names_every_option():
    from typer.testing import CliRunner

    result = CliRunner().invoke(_app(), ["--help"])
    assert result.exit_code == 0
    for opt in ("--material", "--fidelity", "--search", "--jobs", "--out", "--stresses", "--budget"):
        assert opt in result.output


def test_command_refuses_too_few_stresses_before_running_anything(tmp_path):
    from typer.testing import CliRunner

    result = CliRunner().invoke(
        _app(), ["--material", str(MATERIAL), "--fidelity", "tiny", "--stresses", "2,5", "--out", str(tmp_path / "o")]
    )
    assert isinstance(result.exception, ConfigError)  # the CLI layer turns it into an exit code
    assert not (tmp_path / "o" / "cases").exists()


def test_tuned_material_is_a_new_file_with_its_record(tmp_path):
    import yaml

    from gslrun.model.materials import dump_material

    ev = _fake_evaluation(tmp_path)
    m = load_material(MATERIAL)
    best = dataclasses_replace_eval(
        ev, m.with_contact(sliding_friction=0.55, rolling_friction=0.2, cohesion_energy_density=12345.0)
    )
    record = search.SearchRecord(
        method=search.METHOD, budget=9, evaluations=[{"index": 0}], best_index=0, stopped_because="budget spent"
    )
    tuned = search.tuned_material(m, best)
    assert tuned.soil_soil.sliding_friction == 0.55
    assert tuned.cohesion_energy_density == 12345.0
    assert tuned.soil_wall == m.soil_wall and tuned.grain_density == m.grain_density
    path = tmp_path / "fjs1-tuned.yaml"
    dump_material(
        tuned, path, search.tuned_provenance(record, best, MATERIAL, ev.settings, "gslrun calibrate --search")
    )
    back = load_material(path)
    assert back.soil_soil.rolling_friction == 0.2
    assert "tuned" in back.sources["soil_soil.sliding_friction"]
    data = yaml.safe_load(path.read_text())
    assert data["provenance"]["method"] == search.METHOD
    assert data["provenance"]["budget"] == 9
    with pytest.raises(ConfigError):  # never overwritten
        dump_material(tuned, path)


def test_a_tuned_material_names_the_stiffness_its_cohesion_holds_at(tmp_path):
    import dataclasses

    ev = _fake_evaluation(tmp_path)
    m = dataclasses.replace(load_material(MATERIAL), cohesion_reference_youngs_modulus=None)
    tuned = search.tuned_material(m, dataclasses_replace_eval(ev, m), 2e7, "reference")
    assert tuned.cohesion_reference_youngs_modulus == 2e7
    assert "reference preset" in tuned.sources["cohesion.reference_youngs_modulus"]
    named = dataclasses.replace(m, cohesion_reference_youngs_modulus=1e7)
    kept = search.tuned_material(named, dataclasses_replace_eval(ev, named), 2e7, "reference")
    assert kept.cohesion_reference_youngs_modulus == 1e7  # its k_c values still mean k_c at 1e7 Pa


def dataclasses_replace_eval(ev, material):
    import dataclasses

    return dataclasses.replace(ev, material=material)


def test_report_gives_the_mean_of_packings_with_their_spread(tmp_path):
    a = _fake_evaluation(tmp_path)
    b_bulk = {**a.bulk, "bulk_density": {**a.bulk["bulk_density"], "bulk_density": 1560.0}}
    b = dataclasses.replace(a, bulk=b_bulk)
    rep = report.build(a, "gslrun calibrate", packings=[a, b])
    row = {r["quantity"]: r for r in rep["comparison"]}["min_bulk_density"]
    assert row["measured"] == pytest.approx(1530.0)
    assert row["packings"] == [1500.0, 1560.0] and row["spread"] == pytest.approx(60.0)
    assert rep["packings"] == 2
    text = report.markdown(rep)
    assert "mean of 2 independent packing" in text and "1500, 1560" in text


def test_report_of_a_search_draws_the_reachable_set(tmp_path):
    ev = _fake_evaluation(tmp_path)
    evals = [
        {
            "index": i,
            "parameters": {"sliding_friction": 0.5, "rolling_friction": 0.1 * i, "cohesion_energy_density": 1e5 * i},
            "measured": {"min_bulk_density": 1500.0 + 10 * i, "cohesion": 500.0 * i, "friction_angle": 30.0 + i},
            "misfit": 1.0,
        }
        for i in range(4)
    ]
    search = {
        "method": "test",
        "budget": 4,
        "evaluations": evals,
        "best_index": 3,
        "stopped_because": "budget spent",
        "targets": {"min_bulk_density": 1623.0, "cohesion": 2400.0, "friction_angle": 39.4},
        "tolerances": {"min_bulk_density": 48.7, "cohesion": 500.0, "friction_angle": 1.5},
    }
    rep = report.write(ev, tmp_path / "out", "gslrun calibrate --search", {"search": search})
    assert rep["figures"]["reachable"] == "reachable.png"
    assert (tmp_path / "out" / "reachable.png").stat().st_size > 1000


def _fake_evaluate_factory(tmp_path):
    """evaluate() stand-in for the command's plumbing (no solver): c and phi follow
    mu and k_c, bulk density the packing seed, so packings differ."""

    def fake(material, settings, root, slots, profile=None):
        ev = _fake_evaluation(tmp_path)
        bulk = {
            **ev.bulk,
            "bulk_density": {**ev.bulk["bulk_density"], "bulk_density": 1500.0 + 20.0 * settings.seed_offset},
        }
        return dataclasses.replace(ev, material=material, settings=settings, bulk=bulk)

    return fake


def test_calibrate_command_plain_and_search_write_reports(monkeypatch, tmp_path, solver_looks_installed):
    import typer
    from typer.testing import CliRunner

    from gslrun.calibration import search as search_mod
    from gslrun.calibration import session
    from gslrun.cli import calibrate as command

    fake = _fake_evaluate_factory(tmp_path)
    monkeypatch.setattr(session, "evaluate", fake)
    monkeypatch.setattr(search_mod, "evaluate", fake)
    app = typer.Typer()
    app.command()(command.calibrate_command)
    plain = CliRunner().invoke(
        app, ["--material", str(MATERIAL), "--fidelity", "tiny", "--out", str(tmp_path / "plain")]
    )
    assert plain.exit_code == 0, plain.output
    rep = json.loads((tmp_path / "plain" / "report.json").read_text())
    assert rep["packings"] == 2
    bulk = {r["quantity"]: r for r in rep["comparison"]}["min_bulk_density"]
    assert bulk["packings"] == [1500.0, 1520.0] and "spread 20" in plain.output
    found = CliRunner().invoke(
        app,
        [
            "--material",
            str(MATERIAL),
            "--fidelity",
            "tiny",
            "--search",
            "--budget",
            "5",
            "--out",
            str(tmp_path / "search"),
        ],
    )
    assert found.exit_code == 0, found.output
    assert list((tmp_path / "search").glob("fjs1-tuned-tiny-*.yaml"))
    assert (tmp_path / "search" / "reachable.png").exists()


def test_an_archived_case_of_an_older_gslrun_is_reused_only_with_the_files_later_cases_need(tmp_path):
    """docs/calibration/standard-search/cases holds case folders of the code before
    the store (params.json and result.json, no specimens): a search resumes from them."""
    from gslrun.calibration import runner
    from gslrun.io.workspace import atomic_write_json, stable_hash

    identity = {"test": "shear_fill", "x": 1}
    full = {**identity, "case_version": runner.CASE_VERSION, "templates": runner.deck_fingerprint()}
    folder = tmp_path / f"fill-{stable_hash(full)}"

    def archive():
        folder.mkdir(exist_ok=True)
        atomic_write_json(folder / runner.LEGACY_PARAMS, full)
        atomic_write_json(folder / runner.RESULT, {"specimen": "specimen.data", "folder": "/elsewhere"})
        (folder / "stdout.txt").write_text("LIGGGHTS\n")

    class Ran(Exception):
        pass

    def build(_folder):
        raise Ran

    archive()
    args = (tmp_path, "fill", identity, build, lambda f: {}, runner.Slots(1), None)
    with pytest.raises(Ran):  # an archived result without its specimen runs again
        runner.run_case(*args, needs=("specimen.data",))
    archive()
    (folder / "specimen.data").write_text("atoms\n")
    got = runner.run_case(*args, needs=("specimen.data",))
    assert got["reused"] and got["folder"] == str(folder)  # where it is now
    # adopted: from now on its files carry checksums like any case of the store
    done = json.loads((folder / "done.json").read_text())
    assert {"spec.json", "params.json", "result.json", "stdout.txt", "specimen.data"} <= set(done["files"])


def test_a_packing_that_stalls_far_above_its_threshold_is_agitated(tmp_path):
    from gslrun.calibration import runner

    calm, wild = tmp_path / "fill-calm", tmp_path / "fill-wild"
    for d in (calm, wild):
        d.mkdir()
    (calm / "stdout.txt").write_text("calib: stalled fill at step 100 ke/grain 5e-9\n")
    (wild / "stdout.txt").write_text("x\ncalib: stalled fill at step 19121 ke/grain 8.65e-06\n")
    got = runner.agitated_cases(
        [{"folder": str(calm)}, {"folder": str(wild)}, {"folder": str(tmp_path / "gone")}], threshold=7.4e-9
    )
    assert list(got) == ["fill-wild"] and got["fill-wild"] == pytest.approx(8.65e-6 / 7.4e-9)


# ---- a finished deck whose output was refused is read again, not run again ------------


def test_a_refused_but_finished_case_is_read_again_without_running(tmp_path):
    from gslrun.calibration import runner
    from gslrun.io.workspace import atomic_write_json, stable_hash
    from gslrun.run.engine import LaunchProfile

    identity = {"test": "x"}
    key = stable_hash({**identity, "case_version": runner.CASE_VERSION, "templates": runner.deck_fingerprint()})
    folder = tmp_path / f"bulk-{key}"
    folder.mkdir()
    atomic_write_json(
        folder / runner.PARAMS,
        {**identity, "case_version": runner.CASE_VERSION, "templates": runner.deck_fingerprint()},
    )

    def build(_f):
        raise AssertionError("the deck must not run again")

    got = runner.run_case(
        tmp_path, "bulk", identity, build, lambda f: {}, runner.Slots(1), LaunchProfile(), reread=lambda f: {"value": 7}
    )
    assert got["value"] == 7 and got["reused"] and got["reread"]
    assert (folder / runner.RESULT).is_file()
    # a reader that still refuses means the case runs again
    (folder / runner.RESULT).unlink()

    def refuse(_f):
        raise ParseError("still refused")

    with pytest.raises(AssertionError, match="must not run again"):
        runner.run_case(
            tmp_path, "bulk", identity, build, lambda f: {}, runner.Slots(1), LaunchProfile(), reread=refuse
        )


def test_the_report_names_the_k_c_the_decks_ran_with(tmp_path):
    import dataclasses

    ev = _fake_evaluation(tmp_path)  # tiny: E = 5e6 Pa, the file's k_c holds at 1e7 Pa
    rep = report.build(ev, "gslrun calibrate --fidelity tiny")
    acting = rep["cohesion_energy_density_acting"]
    assert acting == pytest.approx(ev.material.cohesion_energy_density * 0.5 ** (2 / 3))
    assert "The decks ran with k_c = " in report.markdown(rep)
    own = dataclasses.replace(ev, material=dataclasses.replace(ev.material, cohesion_reference_youngs_modulus=None))
    plain = report.build(own, "gslrun calibrate --fidelity tiny")
    assert plain["cohesion_energy_density_acting"] == own.material.cohesion_energy_density
    assert "The decks ran with" not in report.markdown(plain)


def test_report_cost_counts_every_packing(tmp_path):
    # packing 0 reused, packing 1 run now: the report must not call the invocation free
    a = dataclasses.replace(_fake_evaluation(tmp_path), reused=True, cpu_time_s=0.0, case_time_s=50.0)
    b = dataclasses.replace(a, reused=False, cpu_time_s=40.0, case_time_s=40.0, wall_time_s=25.0)
    rep = report.build(a, "gslrun calibrate", {"total_wall_time_s": 26.0}, packings=[a, b])
    assert rep["runs"] == 10 and rep["case_time_s"] == pytest.approx(90.0)
    assert rep["cpu_time_s"] == pytest.approx(40.0) and rep["reused"] is False
    text = report.markdown(rep)
    assert "The 10 LIGGGHTS runs" in text and "This invocation: 26 s wall; new runs took 40 s" in text
    assert "every run reused" not in text
