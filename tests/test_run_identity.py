"""Runs are keyed by their full identity, so none is silently dropped.

Issue 12: a label that prints omega/pi to 3 digits keyed the runs, so
``omega: [1.000, 1.001, 1.002]`` planned 4 runs instead of 6 and a 300 x 300
grid 18,600 of 180,000.
"""

import pandas as pd

from gslrun.analysis import compare
from gslrun.batch import sweep
from gslrun.plan.study import load_study


def test_close_omegas_are_all_planned(write_study, tmp_path):
    study = load_study(
        write_study({"conditions": {"grid": {"omega": [1.000, 1.001, 1.002], "theta_deg": [0]}}}),
        output_dir=tmp_path / "out",
    )
    assert len(study.runs()) == 6  # a target and a gsl test for each omega
    states = sweep.plan(study)
    assert len(states) == 6
    assert len({s.key for s in states}) == 6
    assert len({s.label for s in states}) == 6, "labels tell the runs apart too"


def test_a_300_by_300_grid_plans_every_run(write_study):
    omegas = [0.5 + 0.001 * i for i in range(300)]
    thetas = [round(-15 + 0.1 * i, 1) for i in range(300)]
    study = load_study(write_study({"conditions": {"grid": {"omega": omegas, "theta_deg": thetas}}}))
    assert len(study.cases) == 90_000
    assert len(study.runs()) == 180_000


def _series(folder):
    folder.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(
        {
            "t": [0.0, 0.5, 1.0],
            "s": [0.1, 0.2, 0.2],
            "h": [0.01, 0.01, 0.01],
            "P": [1.0, 1.0, 1.0],
            "V": [0.1, 0.1, 0.1],
        }
    ).to_csv(folder / "series.csv", index=False)


def test_compare_lists_every_run_it_cannot_find(write_study, tmp_path, monkeypatch):
    study = load_study(
        write_study({"conditions": {"grid": {"omega": [1.000, 1.001, 1.002], "theta_deg": [0]}}}),
        output_dir=tmp_path / "out",
    )

    def execute(study, state, profile, write_vtk=False):
        if abs(state.spec.omega - 1.002) < 1e-9:  # the target of the last omega
            raise sweep.GslrunError("not this one")
        _series(state.folder)
        return {"solver_wall_s": 0.0}

    monkeypatch.setattr(sweep, "execute_run", execute)
    summary = sweep.sweep(study, jobs=1)
    assert summary.count(sweep.Status.DONE) == 5
    report = compare.compare_study(study, plots=False)
    assert len(report.missing) == 1
    (missing,) = report.missing
    lost = [s for s in summary.runs if s.status == sweep.Status.FAILED][0]
    assert lost.label in missing and lost.key in missing and "failed" in missing
    assert lost.key in (report.folder / "errors.md").read_text()
    # the two conditions whose runs are all there are compared
    assert sorted(report.table["omega"].unique()) == [1.0, 1.001]
