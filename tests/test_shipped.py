"""The shipped files are found from any folder; `gslrun init` starts a study from an example."""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.io import shipped
from gslrun.scene import decks

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    """A working folder outside the checkout, with no templates/ or studies/ in it."""
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    monkeypatch.chdir(folder)
    monkeypatch.delenv("GSLRUN_TEMPLATES", raising=False)
    return folder


def test_in_a_checkout_the_shipped_files_are_the_repository_folders(elsewhere):
    assert shipped.shipped_dir("templates") == ROOT / "templates"
    assert shipped.shipped_dir("studies") == ROOT / "studies"
    assert decks.templates_dir() == ROOT / "templates"
    assert shipped.material_path() == ROOT / "studies" / "materials" / "fjs1.yaml"
    assert {"quick", "omura2025", "omura2025-seeds"} <= set(shipped.examples())
    assert "fjs1" not in shipped.examples()  # materials are not studies


def test_the_templates_override_still_wins(elsewhere, tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_TEMPLATES", str(tmp_path))
    (tmp_path / "x.j2").write_text("value {{ v | g }}\n")
    assert decks.templates_dir() == tmp_path
    assert decks.render_text("x.j2", {"v": 2.5}) == "value 2.5\n"


def test_init_writes_a_study_that_sweeps_at_once(elsewhere):
    result = runner.invoke(app, ["init", "my-study"])
    assert result.exit_code == 0, result.output
    study, material = elsewhere / "my-study" / "study.yaml", elsewhere / "my-study" / "fjs1.yaml"
    raw = yaml.safe_load(study.read_text())
    assert raw["name"] == "my-study" and raw["material"] == "fjs1.yaml"
    # the example's comments come along
    assert "reduced-weight baseline" in study.read_text()
    # the material is short, and points to the shipped file for where its values came from
    text = material.read_text()
    assert len(text.splitlines()) < 80 < len(shipped.material_path().read_text().splitlines())
    assert str(shipped.material_path()) in text and "gslrun docs reference/material-file" in text
    assert "provenance" not in yaml.safe_load(text)
    assert sorted(p.name for p in (elsewhere / "my-study").iterdir()) == ["fjs1.yaml", "study.yaml"]

    dry = runner.invoke(app, ["sweep", "my-study/study.yaml", "--dry-run"])
    assert dry.exit_code == 0, dry.output
    assert f"6 runs (0 done already); output: {Path.cwd() / 'runs' / 'my-study'}" in dry.output


def test_init_from_another_example_and_name(elsewhere):
    result = runner.invoke(app, ["init", "paper", "--from", "omura2025", "--name", "moon-2026"])
    assert result.exit_code == 0, result.output
    raw = yaml.safe_load((elsewhere / "paper" / "study.yaml").read_text())
    assert raw["name"] == "moon-2026" and raw["conditions"]["grid"]["theta_deg"] == [-10, -5, 0, 5, 10]
    assert raw["wheel"]["mass"] == 10.0  # the paper's study is at the inferred 10 kg wheel (issue 35)
    dry = runner.invoke(app, ["sweep", "paper/study.yaml", "--dry-run"])
    assert dry.exit_code == 0 and "60 runs" in dry.output, dry.output  # 10 conditions x 2 runs x 3 seeds


def test_init_offers_the_user_examples_only(elsewhere):
    listed = runner.invoke(app, ["init", "--list"])
    assert listed.exit_code == 0, listed.output
    names = [e.name for e in shipped.USER_EXAMPLES]
    assert names == [
        "quick",
        "omura2025",
        "omura2025-light-wheel",
        "omura2025-fixed-cohesion",
        "scaled-wheel",
        "predict-example",
    ]
    assert all(n in listed.output for n in names)
    internal = set(shipped.examples()) - set(names)
    assert {"omura2025-seeds", "golden", "mass-12", "grain-5mm", "mass-3kg-fixed"} <= internal
    assert not any(n in listed.output for n in internal)
    assert not any(elsewhere.iterdir())  # --list writes nothing
    # a benchmark is shipped but not offered
    refused = runner.invoke(app, ["init", "seeds", "--from", "omura2025-seeds"])
    assert refused.exit_code == 2 and "not an example to start from" in refused.output, refused.output
    assert "predict-example" in refused.output and not any(elsewhere.iterdir())


def test_init_copies_the_files_an_example_needs_and_it_runs_from_there(elsewhere):
    result = runner.invoke(app, ["init", "pred", "--from", "predict-example"])
    assert result.exit_code == 0, result.output
    folder = elsewhere / "pred"
    assert sorted(p.name for p in folder.iterdir()) == [
        "fjs1.yaml",
        "predict-example-earth.csv",
        "predict-example-moon.csv",
        "study.yaml",
    ]
    shipped_dir = shipped.shipped_dir("studies") / "examples"
    for name in ("predict-example-earth.csv", "predict-example-moon.csv"):
        assert (folder / name).read_bytes() == (shipped_dir / name).read_bytes()
    assert "then: gslrun predict pred/predict-example-earth.csv --study pred/study.yaml" in result.output
    dry = runner.invoke(app, ["sweep", "pred/study.yaml", "--dry-run"])
    assert dry.exit_code == 0 and "2 runs (0 done already)" in dry.output, dry.output
    # the measured files and the study, from their new folder: the condition the header states, the target
    predict = runner.invoke(
        app,
        [
            "predict",
            "pred/predict-example-earth.csv",
            "--study",
            "pred/study.yaml",
            "--against",
            "pred/predict-example-moon.csv",
            "--out",
            "out",
        ],
    )
    assert predict.exit_code == 0, predict.output
    assert (elsewhere / "out" / "errors.csv").is_file() and (elsewhere / "out" / "prediction.csv").is_file()


@pytest.mark.parametrize("example", [e.name for e in shipped.USER_EXAMPLES])
def test_an_initialised_study_has_the_shipped_examples_runs(elsewhere, example):
    """The short material simulates as the shipped one: the copy's runs have the example's keys."""
    from gslrun.batch import sweep
    from gslrun.plan.study import load_study
    from gslrun.run.wheel_run import bed_spec_for

    assert runner.invoke(app, ["init", "s", "--from", example]).exit_code == 0
    _, source = shipped.user_example(example)
    mine, theirs = load_study(elsewhere / "s" / "study.yaml"), load_study(source)
    keys = [sorted(sweep.run_key(study, spec) for _, spec in study.runs()) for study in (mine, theirs)]
    assert keys[0] == keys[1] and keys[0]
    beds = [
        sorted({bed_spec_for(sweep.wheel_spec_of(study, spec)).key() for _, spec in study.runs()})
        for study in (mine, theirs)
    ]
    assert beds[0] == beds[1] and beds[0]


def test_the_short_material_keeps_every_value_at_every_preset(tmp_path):
    from gslrun.model.materials import load_material
    from gslrun.model.presets import PRESETS
    from gslrun.plan.short_material import short_material

    copy = tmp_path / "fjs1.yaml"
    copy.write_text(short_material(shipped.material_path()))
    mine, theirs = load_material(copy), load_material(shipped.material_path())
    assert mine.grains == theirs.grains and mine.cohesion_measurements == theirs.cohesion_measurements
    assert mine.search_bounds == theirs.search_bounds
    assert {k: (t.value, t.state, t.assumed) for k, t in mine.targets.items()} == {
        k: (t.value, t.state, t.assumed) for k, t in theirs.targets.items()
    }
    for fidelity in PRESETS.values():
        assert mine.for_fidelity(fidelity).physics() == theirs.for_fidelity(fidelity).physics(), fidelity
    # an assumed value stays marked assumed, the others point to the shipped file
    assert mine.sources["poisson_ratio"].startswith("assumed")
    assert mine.sources["soil_soil.sliding_friction"] == "shipped FJS-1"


def test_init_writes_the_example_slurm_profile(elsewhere):
    from gslrun.batch.cluster import load_settings

    alone = runner.invoke(app, ["init", "--slurm-profile", "site.yaml"])
    assert alone.exit_code == 0, alone.output
    assert (elsewhere / "site.yaml").read_text() == shipped.slurm_profile_path().read_text()
    assert load_settings(elsewhere / "site.yaml").ranks == 4
    again = runner.invoke(app, ["init", "--slurm-profile", "site.yaml"])
    assert again.exit_code == 2 and "already exists" in again.output, again.output
    # with a study: both, or (the profile exists) neither
    assert runner.invoke(app, ["init", "s", "--slurm-profile", "s/site.yaml"]).exit_code == 0
    assert sorted(p.name for p in (elsewhere / "s").iterdir()) == ["fjs1.yaml", "site.yaml", "study.yaml"]
    both = runner.invoke(app, ["init", "t", "--slurm-profile", "site.yaml"])
    assert both.exit_code == 2 and not (elsewhere / "t").exists(), both.output


def test_a_folder_name_that_yaml_reads_as_a_number_stays_a_name(elsewhere):
    assert runner.invoke(app, ["init", "2024"]).exit_code == 0
    assert yaml.safe_load((elsewhere / "2024" / "study.yaml").read_text())["name"] == "2024"
    assert runner.invoke(app, ["sweep", "2024/study.yaml", "--dry-run"]).exit_code == 0


@pytest.mark.parametrize("existing", ["study.yaml", "fjs1.yaml"])
def test_init_never_overwrites(elsewhere, existing):
    folder = elsewhere / "s"
    folder.mkdir()
    (folder / existing).write_text("mine\n")
    result = runner.invoke(app, ["init", "s"])
    assert result.exit_code == 2 and "already exist" in result.output, result.output
    assert "Traceback" not in result.output
    assert (folder / existing).read_text() == "mine\n"
    assert sorted(p.name for p in folder.iterdir()) == [existing]  # nothing else written


@pytest.mark.parametrize(
    "args, words",
    [
        (["init", "s", "--from", "nope"], ("--from", "quick", "omura2025")),
        (["init", "s", "--name", "a b"], ("--name", "not a study name")),
        (["init", "bad name"], ("folder's name", "--name")),
        (["init"], ("FOLDER", "--slurm-profile", "--list")),
    ],
)
def test_init_refuses_cleanly(elsewhere, args, words):
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert all(w in result.output for w in words), result.output
    assert not any(elsewhere.iterdir())


def test_init_into_a_file_is_refused(elsewhere):
    (elsewhere / "f").write_text("")
    result = runner.invoke(app, ["init", "f"])
    assert result.exit_code == 2 and "Traceback" not in result.output, result.output


def test_calibrate_and_bench_default_to_the_shipped_material_from_any_folder(elsewhere, monkeypatch):
    from gslrun.calibration import options as calibrate_options
    from gslrun.model import materials

    seen = []

    def stop(path):
        seen.append(Path(path))
        raise ConfigError("stop here")

    monkeypatch.setattr(calibrate_options, "load_material", stop)
    monkeypatch.setattr(materials, "load_material", stop)
    assert runner.invoke(app, ["calibrate"]).exit_code == 2
    assert runner.invoke(app, ["bench", "--report-only"]).exit_code == 2
    assert seen == [shipped.material_path()] * 2 and seen[0].is_absolute()

    # a path the user gives stays relative to the working folder
    (elsewhere / "mine.yaml").write_text(shipped.material_path().read_text())
    seen.clear()
    assert runner.invoke(app, ["calibrate", "--material", "mine.yaml"]).exit_code == 2
    assert runner.invoke(app, ["bench", "--report-only", "--material", "mine.yaml"]).exit_code == 2
    assert [p.resolve() for p in seen] == [elsewhere / "mine.yaml"] * 2


def test_an_unknown_kind_is_a_programming_error():
    with pytest.raises(ValueError):
        shipped.shipped_dir("scripts")
