"""The calibration search without a solver: coordinates, tolerances, the loop, packings, benchmark."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from gslrun.calibration import search, search_benchmark
from gslrun.calibration.runner import Slots
from gslrun.calibration.settings import settings_for
from gslrun.errors import ConfigError
from gslrun.model.materials import Target, load_material

ROOT = Path(__file__).resolve().parent.parent
MATERIAL = ROOT / "studies" / "materials" / "fjs1.yaml"

BOUNDS = np.array([[0.2, 1.0], [0.0, 0.6], [0.0, 2.0e6]])
TARGETS = {"min_bulk_density": 1500.0, "cohesion": 8130.0, "friction_angle": 39.4}


# ---- design and the response-surface proposal ------------------------------------


def test_design_is_inside_and_balanced():
    x = search.design_points()
    assert x.shape == (5, 3)
    assert np.all((x > 0) & (x < 1))
    assert np.allclose(x[:4].mean(axis=0), 0.5)


def test_propose_solves_a_linear_world():
    # responses linear in x: bulk falls with all three, c rises with k_c, phi with mu and mu_r
    def world(x):
        return np.array([1700 - 200 * x[0] - 100 * x[1] - 80 * x[2], 100 + 3000 * x[2], 20 + 15 * x[0] + 8 * x[1]])

    truth = np.array([0.6, 0.3, 0.4])
    t = dict(zip(search.TARGETS, world(truth)))
    scale = search.scales(t, 5000.0)
    xs = search.design_points()
    ys = np.array([world(x) for x in xs])
    x_new = search.propose(xs, ys, t, scale)
    assert np.allclose(x_new, truth, atol=0.02)
    assert search.misfit(dict(zip(search.TARGETS, world(x_new))), t, scale) < 0.01


def test_propose_stays_in_bounds_for_unreachable_targets():
    def world(x):
        return np.array([1600 - 100 * x[0], 100 + 1000 * x[2], 25 + 10 * x[0]])

    t = {"min_bulk_density": 1000.0, "cohesion": 50000.0, "friction_angle": 80.0}
    xs = search.design_points()
    ys = np.array([world(x) for x in xs])
    x_new = search.propose(xs, ys, t, search.scales(t, 5000.0))
    assert np.all((x_new >= 0) & (x_new <= 1))
    assert x_new[2] == pytest.approx(1.0)


def test_box_least_squares_matches_brute_force():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = rng.normal(size=(6, 3))
        b = rng.normal(size=6) * 3
        x = search.box_least_squares(a, b)
        assert np.all((x >= 0) & (x <= 1))
        grid = np.stack(np.meshgrid(*[np.linspace(0, 1, 41)] * 3), -1).reshape(-1, 3)
        best = np.min(np.sum((grid @ a.T - b) ** 2, axis=1))
        assert np.sum((a @ x - b) ** 2) <= best + 1e-9


def test_search_needs_bounds_and_targets():
    m = load_material(MATERIAL)
    with pytest.raises(ConfigError):
        search.bounds_of(dataclasses.replace(m, search_bounds={}))
    with pytest.raises(ConfigError):
        search.targets_of(dataclasses.replace(m, targets={}))


# ---- the k_c coordinate -------------------------------------------------------------


@pytest.mark.parametrize("transform", search.KC_TRANSFORMS)
def test_transform_round_trips_and_keeps_the_bounds(transform):
    for kc in (0.0, 1.0e3, 6.0e4, 5.0e5, 1.3e6, 2.0e6):
        p = {"sliding_friction": 0.5, "rolling_friction": 0.1, "cohesion_energy_density": kc}
        u = search.to_unit(p, BOUNDS, transform)
        assert 0.0 <= u[2] <= 1.0
        back = search.to_params(u, BOUNDS, transform)
        assert back["cohesion_energy_density"] == pytest.approx(kc, rel=1e-5, abs=1e-6)
        assert back["sliding_friction"] == pytest.approx(0.5)
    ends = [search.to_params(np.array([0.5, 0.5, u]), BOUNDS, transform)["cohesion_energy_density"] for u in (0.0, 1.0)]
    assert ends == [0.0, 2.0e6]
    us = np.linspace(0, 1, 11)
    kcs = [search.to_params(np.array([0.5, 0.5, u]), BOUNDS, transform)["cohesion_energy_density"] for u in us]
    assert np.all(np.diff(kcs) > 0)


def test_sqrt_transform_puts_the_design_in_the_lower_k_c_range():
    kc = [search.to_params(x, BOUNDS, "sqrt")["cohesion_energy_density"] for x in search.design_points()]
    assert sorted(set(kc)) == pytest.approx([1.25e5, 5.0e5, 1.125e6])
    assert search.KC_TRANSFORM == "sqrt"
    with pytest.raises(ConfigError):
        search.to_unit(
            {"sliding_friction": 0.5, "rolling_friction": 0.1, "cohesion_energy_density": 1.0}, BOUNDS, "cube"
        )


# ---- tolerances and the stop rule ------------------------------------------------------


def test_tolerances_are_the_acceptance_criteria():
    tol = search.tolerances(TARGETS)
    assert tol["min_bulk_density"] == pytest.approx(45.0)
    assert tol["friction_angle"] == 1.5
    assert tol["cohesion"] == pytest.approx(0.15 * 8130.0)
    assert search.tolerances({**TARGETS, "cohesion": 2000.0})["cohesion"] == 500.0  # the 0.5 kPa floor
    assert search.scales(TARGETS, 5000.0) == tol  # the old signature still works


def test_within_tolerance_needs_all_three():
    tol = search.tolerances(TARGETS)
    ok = {"min_bulk_density": 1540.0, "cohesion": 9300.0, "friction_angle": 38.0}
    assert search.within_tolerance(ok, TARGETS, tol)
    for key, bad in (("min_bulk_density", 1450.0), ("cohesion", 6800.0), ("friction_angle", 41.0)):
        assert not search.within_tolerance({**ok, key: bad}, TARGETS, tol)
    err = search.scaled_errors(ok, TARGETS, tol)
    assert err["friction_angle"] == pytest.approx(-1.4 / 1.5)


# ---- the loop on synthetic evaluators ---------------------------------------------------


def _linear_world(calls=None):
    """Linear in (mu, mu_r, k_c); the noise-free answer is mu 0.6, mu_r 0.2, k_c 5e5."""

    def ev(p, packing):
        mu, mur, kc = (p[k] for k in search.PARAMETERS)
        if calls is not None:
            calls.append((mu, mur, kc, packing))
        return {
            "min_bulk_density": 1750 - 200 * mu - 300 * mur - 2e-4 * kc,
            "cohesion": 130 + 0.016 * kc,
            "friction_angle": 15 + 30 * mu + 32 * mur,
        }, {"packing": packing}

    return ev


def test_loop_stops_at_tolerance_and_the_best_is_within():
    pts, rec = search.run_search(search_benchmark.SyntheticSoil.draw(1, TARGETS, noise=0.0), BOUNDS, TARGETS, budget=12)
    assert rec.stopped_because.startswith("evaluation #") and "within tolerance" in rec.stopped_because
    assert len(pts) < 12 and pts[-1].within_tolerance
    assert sum(p.within_tolerance for p in pts) == 1  # it stopped at the first one
    assert rec.best_index == pts[-1].index
    assert rec.to_dict()["within_tolerance"] is True


def test_loop_spends_the_budget_when_told_not_to_stop():
    soil = search_benchmark.SyntheticSoil.draw(1, TARGETS)
    pts, rec = search.run_search(soil, BOUNDS, TARGETS, budget=9, stop_at_tolerance=False)
    assert rec.stopped_because in ("budget spent", "the model's best point was already evaluated")
    assert 5 <= len(pts) <= 9
    if rec.stopped_because == "budget spent":
        assert len(pts) == 9
    inside = [p for p in pts if p.within_tolerance]
    best = pts[rec.best_index]
    if inside:
        assert best.within_tolerance and best.misfit == min(p.misfit for p in inside)
    else:
        assert best.misfit == min(p.misfit for p in pts)


def test_the_chosen_point_is_confirmed_on_more_packings():
    calls = []
    pts, rec = search.run_search(_linear_world(calls), BOUNDS, TARGETS, budget=6, stop_at_tolerance=False)
    best = pts[rec.best_index]
    assert len(best.packings) == search.DEFAULT_CONFIRM_PACKINGS
    assert rec.evaluations[rec.best_index]["confirmed_on_packings"] == 2
    assert [c[3] for c in calls].count(1) == 1  # only the best point saw packing 1
    assert all(len(p.packings) == 1 for p in pts if p.index != rec.best_index)
    _, rec1 = search.run_search(_linear_world(), BOUNDS, TARGETS, budget=6, stop_at_tolerance=False, confirm_packings=1)
    assert "confirmed_on_packings" not in rec1.evaluations[rec1.best_index]


def test_a_failed_point_is_recorded_and_the_search_goes_on():
    """A test that does not finish (a mould that would not fill) costs its point only."""
    from gslrun.errors import ParseError

    world = _linear_world()

    def ev(p, packing):
        if p["cohesion_energy_density"] > 0.5 * BOUNDS[2][1]:
            raise ParseError("bulk density: the mould was not full")
        return world(p, packing)

    pts, rec = search.run_search(ev, BOUNDS, TARGETS, budget=8, stop_at_tolerance=False)
    failed = [p for p in pts if p.failed]
    assert failed and all("mould was not full" in p.failed for p in failed)
    assert all(not p.settled and not p.within_tolerance for p in failed)
    assert not pts[rec.best_index].failed
    assert len(pts) > search.DESIGN_POINTS  # the loop went on after the failures
    assert rec.evaluations[failed[0].index]["failed"]


def test_a_proposal_that_failed_before_backs_off_towards_the_best_soil():
    """The models never see a failed point, so they would propose it forever."""
    from gslrun.errors import ParseError

    world = _linear_world()
    tried = []

    def ev(p, packing):
        tried.append(tuple(p[k] for k in search.PARAMETERS))
        if p["sliding_friction"] > 0.75 and p["cohesion_energy_density"] > 0.2 * BOUNDS[2][1]:
            raise ParseError("agitated")
        return world(p, packing)

    pts, rec = search.run_search(ev, BOUNDS, TARGETS, budget=9, stop_at_tolerance=False)
    seq = [tuple(p.parameters.values()) for p in pts if p.stage == "sequential"]
    assert len(set(seq)) == len(seq), "a failed point was proposed again"


def test_a_search_whose_every_point_fails_says_so():
    from gslrun.errors import GslrunError, ParseError

    def ev(p, packing):
        raise ParseError("bulk density: the mould was not full")

    with pytest.raises(GslrunError, match="every evaluation of the search failed"):
        search.run_search(ev, BOUNDS, TARGETS, budget=6)


def test_loop_stops_after_the_design_when_a_design_point_is_within():
    centre = search.to_params(search.design_points()[4], BOUNDS)

    def ev(p, packing):
        good = p == centre
        return ({"min_bulk_density": 1500.0 if good else 1000.0, "cohesion": 8130.0, "friction_angle": 39.4}, None)

    pts, rec = search.run_search(ev, BOUNDS, TARGETS, budget=12)
    assert len(pts) == 5 and rec.best_index == 4
    assert rec.stopped_because == "evaluation #4 is within tolerance on all three"


def test_loop_is_deterministic_so_a_rerun_resumes():
    soil = search_benchmark.SyntheticSoil.draw(7, TARGETS)
    a, ra = search.run_search(soil, BOUNDS, TARGETS, budget=12, packings=2)
    b, rb = search.run_search(soil, BOUNDS, TARGETS, budget=12, packings=2, workers=1)
    assert [p.parameters for p in a] == [p.parameters for p in b]
    assert ra.evaluations == rb.evaluations or all(
        {k: v for k, v in x.items() if k != "wall_time_s"} == {k: v for k, v in y.items() if k != "wall_time_s"}
        for x, y in zip(ra.evaluations, rb.evaluations)
    )


def test_packings_are_averaged_and_kept():
    calls: list = []
    base = _linear_world()

    def ev(p, packing):  # packing k adds k to phi and 10 k to the bulk density
        calls.append(packing)
        m, e = base(p, packing)
        return {
            **m,
            "friction_angle": m["friction_angle"] + packing,
            "min_bulk_density": m["min_bulk_density"] + 10 * packing,
        }, e

    pts, rec = search.run_search(ev, BOUNDS, TARGETS, budget=6, packings=3, stop_at_tolerance=False)
    assert len(calls) == 3 * len(pts) and sorted(set(calls)) == [0, 1, 2]
    for pt, r in zip(pts, rec.evaluations):
        assert [e["packing"] for e in pt.evaluations] == [0, 1, 2]
        assert pt.measured["friction_angle"] == pytest.approx(pt.packings[0]["friction_angle"] + 1.0)
        assert pt.spread()["friction_angle"] == pytest.approx(2.0)
        assert pt.spread()["min_bulk_density"] == pytest.approx(20.0)
        assert pt.std()["friction_angle"] == pytest.approx(1.0)
        assert r["packings"] == 3 and len(r["measured_packings"]) == 3
        assert r["spread"]["friction_angle"] == pytest.approx(2.0)
        # the earlier record's keys are all still there
        assert {"index", "parameters", "measured", "misfit", "wall_time_s", "reused"} <= set(r)
    assert rec.to_dict()["packings"] == 3
    with pytest.raises(ConfigError):
        search.run_search(ev, BOUNDS, TARGETS, packings=search.MAX_PACKINGS + 1)
    with pytest.raises(ConfigError):
        search.run_search(ev, BOUNDS, TARGETS, budget=4)


def test_sqrt_coordinates_beat_linear_ones_on_the_synthetic_soil():
    # why KC_TRANSFORM is sqrt (docs/explanation/calibration-search.md): the same seeds, noise-free
    def misfits(transform):
        out = []
        for seed in range(6):
            soil = search_benchmark.SyntheticSoil.draw(seed, TARGETS, noise=0.0)
            pts, rec = search.run_search(soil, BOUNDS, TARGETS, budget=12, transform=transform)
            out.append(pts[rec.best_index].misfit)
        return np.median(out)

    assert misfits("sqrt") < misfits("linear")


# ---- the LIGGGHTS evaluator: material, settings and packings -------------------------


class _FakeEval:
    def __init__(self, material, settings, values):
        self.material, self.settings = material, settings
        self._values = values
        self.wall_time_s = 1.0
        self.reused = False

    def measured(self):
        return dict(self._values)


def _material_with_targets():
    m = load_material(MATERIAL)
    targets = {
        "min_bulk_density": Target(1500.0, "kg/m3", "test"),
        "cohesion": Target(1000.0, "Pa", "test"),
        "friction_angle": Target(38.0, "deg", "test"),
    }
    return dataclasses.replace(
        m,
        targets=targets,
        search_bounds={
            "sliding_friction": (0.2, 1.0),
            "rolling_friction": (0.0, 0.6),
            "cohesion_energy_density": (0.0, 3.0e5),
        },
    )


def test_search_runs_liggghts_evaluations_per_packing_and_resumes(monkeypatch, tmp_path):
    m = _material_with_targets()
    calls = []

    # exact answer inside the bounds: mu = 0.6, mu_r = 0.2, k_c = 7e4
    def fake_evaluate(material, settings, root, slots, profile):
        mu, mur = material.soil_soil.sliding_friction, material.soil_soil.rolling_friction
        kc = material.cohesion_energy_density
        calls.append((mu, mur, kc, settings.seed_offset))
        return _FakeEval(
            material,
            settings,
            {
                "min_bulk_density": 1750 - 200 * mu - 300 * mur - 1e-3 * kc,
                "cohesion": 300 + 0.01 * kc,
                "friction_angle": 15 + 30 * mu + 25 * mur,
            },
        )

    monkeypatch.setattr(search, "evaluate", fake_evaluate)
    st = settings_for("tiny")
    best, evals, record = search.search(m, st, tmp_path, Slots(1), budget=9, packings=2)
    assert len(evals) == 2 * len(record.evaluations) and 5 <= len(record.evaluations) <= 9
    assert sorted({c[3] for c in calls}) == [0, 1]  # dataclasses.replace(settings, seed_offset=k)
    assert best.settings.seed_offset == 0  # the report gets packing 0 of the best point
    got = record.evaluations[record.best_index]
    assert got["within_tolerance"]
    assert got["measured"]["friction_angle"] == pytest.approx(38.0, abs=1.5)
    prov = search.tuned_provenance(record, best, MATERIAL, st, "gslrun calibrate --search --packings 2")
    assert prov["packings"] == 2 and len(prov["best_measured_packings"]) == 2
    assert prov["best_measured"] == got["measured"]
    # deterministic: a second search asks for exactly the same runs (so a rerun resumes)
    first = list(calls)
    calls.clear()
    search.search(m, st, tmp_path, Slots(1), budget=9, packings=2)
    assert sorted(calls) == sorted(first)


def test_seed_offset_changes_the_packings_seeds(tmp_path):
    # read-only check of settings.py / bulk_density.py: packing k gets other insertion seeds
    from gslrun.calibration import bulk_density

    m = load_material(MATERIAL)
    st = settings_for("tiny")
    fill_seeds = []
    for k in range(search.MAX_PACKINGS):
        s = dataclasses.replace(st, seed_offset=k)
        fill_seeds.append(s.deck_context(m, 10)["seed_insert"])
        assert s.identity()["seed_offset"] == k  # and so another case folder
    assert len(set(fill_seeds)) == search.MAX_PACKINGS  # offset 6 would repeat offset 0's fill
    # the mould's layer seeds (primes found by trial division: two offsets keep the test fast)
    layers = [
        set(bulk_density.context(m, dataclasses.replace(st, seed_offset=k), tmp_path)["layer_seeds"]) for k in (0, 1)
    ]
    assert not layers[0] & layers[1]


# ---- the synthetic soil and the benchmark ------------------------------------------------


def test_synthetic_soil_meets_the_targets_at_its_truth_and_is_deterministic():
    soil = search_benchmark.SyntheticSoil.draw(3, TARGETS)
    p = dict(zip(search.PARAMETERS, soil.truth))
    true = soil.true_response(p)
    for t in search.TARGETS:
        assert true[t] == pytest.approx(TARGETS[t], rel=1e-9)
    a, b = soil(p, 0)[0], soil(p, 0)[0]
    assert a == b  # a repeated deck repeats its numbers
    assert soil(p, 1)[0] != a  # another packing does not
    # c grows steeply with k_c, phi and bulk density move the documented ways
    lo = soil.true_response({**p, "cohesion_energy_density": 0.5 * soil.truth[2]})
    assert lo["cohesion"] < 0.5 * true["cohesion"]
    assert (
        soil.true_response({**p, "rolling_friction": soil.truth[1] + 0.1})["min_bulk_density"]
        < true["min_bulk_density"]
    )
    assert (
        soil.true_response({**p, "sliding_friction": soil.truth[0] + 0.05})["friction_angle"] > true["friction_angle"]
    )


def test_benchmark_runs_and_prints_a_table(capsys):
    out = search_benchmark.run_one("rs-sqrt", 0, budget=8, packings=2)
    assert 5 <= out.evaluations <= 8 and out.true_misfit >= 0
    assert search_benchmark.main(["--seeds", "2", "--methods", "rs-sqrt,rs-linear", "--budget", "8"]) == 0
    text = capsys.readouterr().out
    assert "| rs-sqrt |" in text and "| rs-linear |" in text


# ---- the command ----------------------------------------------------------------------


def _app():
    typer = pytest.importorskip("typer")
    from gslrun.cli.calibrate import calibrate_command

    app = typer.Typer()
    app.command()(calibrate_command)
    return app


def test_command_offers_packings_and_method():
    from typer.testing import CliRunner

    result = CliRunner().invoke(_app(), ["--help"], terminal_width=200)
    assert result.exit_code == 0
    for opt in ("--packings", "--method", "--spend-budget"):
        assert opt in result.output


def test_command_refuses_an_unknown_method_before_running_anything(tmp_path):
    from typer.testing import CliRunner

    result = CliRunner().invoke(
        _app(),
        [
            "--material",
            str(MATERIAL),
            "--fidelity",
            "tiny",
            "--search",
            "--method",
            "simplex",
            "--out",
            str(tmp_path / "o"),
        ],
    )
    assert isinstance(result.exception, ConfigError)
    assert not (tmp_path / "o").exists()


def test_an_agitated_point_is_never_a_match_nor_a_data_point():
    """A point whose packing jittered is kept in the record but out of the models."""
    from types import SimpleNamespace

    targets = {"min_bulk_density": 1600.0, "cohesion": 2000.0, "friction_angle": 35.0}
    bounds = np.array([[0.2, 1.0], [0.0, 0.6], [0.0, 1e6]])
    seen = []

    def evaluate_point(params, k):
        agitated = params["cohesion_energy_density"] > 4e5  # the design's upper k_c level
        seen.append(agitated)
        # an agitated soil would look like a perfect match: it must not count
        m = (
            dict(targets)
            if agitated
            else {
                "min_bulk_density": 1500.0,
                "cohesion": 500.0,
                "friction_angle": 25.0 + 10 * params["sliding_friction"],
            }
        )
        return m, SimpleNamespace(settled=not agitated, wall_time_s=1.0, reused=False)

    points, record = search.run_search(evaluate_point, bounds, targets, budget=6)
    wild = [p for p in points if not p.settled]
    assert wild and all(not p.within_tolerance for p in wild)
    assert points[record.best_index].settled
    assert all(e["settled"] == p.settled for e, p in zip(record.evaluations, points))
