"""A precision study on the real binary, tiny preset: a loose precision stops after
min seeds; a strict one in the same folder adds a seed, reuses the first three, and stops at max.
(Three seeds: the 95 % t interval of two has t = 12.7, wider than any slip at the tiny scene.)"""

import json

import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.cli import app
from gslrun.law import steady

pytestmark = pytest.mark.solver
runner = CliRunner()


def test_seeds_stop_at_min_when_loose_and_are_added_when_strict(write_study, tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    out = tmp_path / "out"
    one = {"cases": [{"omega": "pi", "theta_deg": 0}]}
    loose = write_study({"conditions": one, "seeds": {"precision": 1.0, "min": 3, "max": 4}}, name="loose.yaml")
    result = runner.invoke(app, ["sweep", str(loose), "--output", str(out), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    assert "6 run, 0 reused, 0 failed" in result.output and "(1 round(s))" in result.output
    for meta in out.glob("runs/*/meta.json"):  # every run says whether it reached steady state
        record = json.loads(meta.read_text())["steady_state"]
        assert record["criterion"] == steady.CRITERION
        assert set(record) >= {"s", "h", "P"} and isinstance(record["s"]["steady"], bool)

    strict = write_study({"conditions": one, "seeds": {"precision": 1e-6, "min": 3, "max": 4}}, name="strict.yaml")
    result = runner.invoke(app, ["sweep", str(strict), "--output", str(out), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    assert "2 run, 6 reused, 0 failed" in result.output and "max seeds" in result.output

    result = runner.invoke(app, ["compare", str(out), "--no-plots"])
    assert result.exit_code == 0, result.output
    seeds = pd.read_csv(out / "report" / "seeds.csv")
    assert seeds["n"].tolist() == [4] and not seeds["reached"].iloc[0] and seeds["capped"].iloc[0]
    slip = pd.read_csv(out / "report" / "steady_differences.csv").query("metric == 's'").iloc[0]
    assert slip["seeds"] == 4 and slip["steady_diff_se"] > 0 and abs(slip["steady_diff"]) < 0.5
