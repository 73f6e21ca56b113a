"""Issue 36: every string of a Slurm profile or option goes into a job script
(submitit writes one ``#SBATCH`` line per option), so each is held to a strict
pattern and refused with its field named; nothing is silently dropped.
No Slurm is needed here.
"""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from gslrun.batch.cluster import check_job_folder, load_settings, time_minutes
from gslrun.cli import app
from gslrun.errors import ConfigError

runner = CliRunner()

BAD_STRINGS = [
    "",
    "a b",
    "a\nb",
    "gpu\n#SBATCH --account=other",
    "a\rb",
    "a\tb",
    "'a'",
    '"a"',
    "a;b",
    "$(whoami)",
    "a#b",
    "caf\u00e9",
]


@pytest.mark.parametrize("field", ["partition", "account"])
@pytest.mark.parametrize("value", BAD_STRINGS, ids=range(len(BAD_STRINGS)))
def test_a_profile_name_that_is_not_a_slurm_name_is_refused_by_field(tmp_path, field, value):
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({field: value}))
    with pytest.raises(ConfigError) as err:
        load_settings(profile)
    assert str(profile) in str(err.value) and f"{field}:" in str(err.value)


@pytest.mark.parametrize("field", ["partition", "account"])
@pytest.mark.parametrize("value", BAD_STRINGS, ids=range(len(BAD_STRINGS)))
def test_a_command_line_name_is_held_to_the_same_pattern(field, value):
    # '' used to be taken for "not given" and dropped
    with pytest.raises(ConfigError, match=f"^--{field}: "):
        load_settings(None, **{field: value})


@pytest.mark.parametrize(
    "field, value",
    [("partition", "compute"), ("partition", "gpu,cpu-long"), ("account", "rover_team.2"), ("account", "my-project")],
)
def test_real_slurm_names_are_taken(field, value):
    assert getattr(load_settings(None, **{field: value}), field) == value


@pytest.mark.parametrize(
    "text", ["1:99", "0:60", "1:60:00", "1:00:60", "1-24", "1-23:60", "1-00:00:75", " 1:30\n#SBATCH --x"]
)
def test_a_time_limit_with_a_field_out_of_range_is_refused_not_carried_over(text):
    with pytest.raises(ValueError, match="not a Slurm time limit"):
        time_minutes(text)


def test_time_1_99_in_a_profile_is_named(tmp_path):
    profile = tmp_path / "site.yaml"
    profile.write_text("time: '1:99'\n")
    with pytest.raises(ConfigError, match=r"time: '1:99' is not a Slurm time limit"):
        load_settings(profile)


@pytest.mark.parametrize(
    "text, minutes", [("59:59", 60), ("23:59:59", 1440), ("1-23:59:59", 2880), ("120", 120), ("1-23", 2820)]
)
def test_time_limits_at_the_edges_of_their_fields(text, minutes):
    assert time_minutes(text) == minutes


@pytest.mark.parametrize(
    "content, named",
    [
        ({"sbatch": ["--qos=long\n#SBATCH --account=x"]}, "sbatch.0"),
        ({"sbatch": ["--qos=a b"]}, "sbatch.0"),
        ({"sbatch": ["--comment='x'"]}, "sbatch.0"),
        ({"sbatch": ["--qos=$(id)"]}, "sbatch.0"),
        ({"sbatch": ["--qos=long\n"]}, "sbatch.0"),
        ({"sbatch": [" --qos=long"]}, "sbatch.0"),
        ({"mem": "8G\n"}, "mem"),
        ({"launcher_args": ["--mpi=pmix --x"]}, "launcher_args.0"),
        ({"launcher_args": [""]}, "launcher_args.0"),
        ({"launcher_args": ["a\nb"]}, "launcher_args.0"),
        ({"setup": ["module load x\rrm -rf y"]}, "setup.0"),
        ({"setup": ["echo \x00"]}, "setup.0"),
        ({"python": ""}, "python"),
        ({"python": "python3\nrm -rf x"}, "python"),
    ],
)
def test_other_profile_strings_that_would_break_the_job_script_are_refused(tmp_path, content, named):
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump(content))
    with pytest.raises(ConfigError) as err:
        load_settings(profile)
    assert f"{named}:" in str(err.value), str(err.value)


def test_sbatch_options_that_sites_use_are_taken():
    settings = load_settings(
        None, sbatch=("--qos=normal", "--exclusive", "--constraint=a&b|c", "--gres=gpu:2", "--mail-user=me@example.org")
    )
    assert settings.sbatch_options()["constraint"] == "a&b|c"


def test_a_job_folder_with_a_line_break_is_refused():
    with pytest.raises(ConfigError, match="^output: .*line break"):
        check_job_folder(Path("/tmp/a\nb/slurm"), "output")
    assert check_job_folder(Path("/tmp/a b caf\u00e9/slurm"), "output")  # submitit quotes it


@pytest.mark.parametrize(
    "args, named",
    [
        (["--partition", ""], "--partition"),
        (["--partition", "a b"], "--partition"),
        (["--account", "x\ny"], "--account"),
        (["--time", "1:99"], "--time"),
    ],
)
def test_the_sweep_command_refuses_them_before_planning(write_study, tmp_path, args, named):
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["sweep", str(write_study()), "--executor", "slurm", *args, "--dry-run", "--output", str(out)]
    )
    assert result.exit_code == 2, result.output
    assert named in result.output and "Traceback" not in result.output
    assert not out.exists()


# Fresh cases of the same classes (issue 36's kept-back check): characters that break or hide a
# line to some reader, a leading dash, a very long name. One rule (cluster.unsafe_character, the
# name patterns, MAX_STRING) refuses each wherever a profile string goes.
INVISIBLE_OR_BREAKING = ["a\u2028b", "a\u2029b", "a\u0085b", "a\u202eb", "a\u200bb", "a\x1b[31mb", "a\x7fb", "a\x0bb"]


@pytest.mark.parametrize("value", INVISIBLE_OR_BREAKING, ids=range(len(INVISIBLE_OR_BREAKING)))
@pytest.mark.parametrize("field", ["setup", "python"])
def test_a_shell_line_with_an_invisible_or_line_breaking_character_is_refused(tmp_path, field, value):
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({field: [f"echo {value}"] if field == "setup" else f"python3{value}"}))
    with pytest.raises(ConfigError, match=rf"{field}.*U\+"):
        load_settings(profile)


@pytest.mark.parametrize("value", INVISIBLE_OR_BREAKING, ids=range(len(INVISIBLE_OR_BREAKING)))
def test_a_job_folder_with_an_invisible_or_line_breaking_character_is_refused(value):
    with pytest.raises(ConfigError, match=r"^output: .*U\+"):
        check_job_folder(Path(f"/tmp/{value}/slurm"), "output")


@pytest.mark.parametrize("field", ["partition", "account"])
@pytest.mark.parametrize("value", ["-x", "--wrap=id", "x" * 5000, ".inf", ".nan"])
def test_a_name_that_reads_as_an_option_or_is_very_long_is_refused(tmp_path, field, value):
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({field: value}))
    with pytest.raises(ConfigError, match=f"{field}:"):
        load_settings(profile)
    with pytest.raises(ConfigError, match=f"^--{field}: "):
        load_settings(None, **{field: value})


@pytest.mark.parametrize("value", ["--qos=--wrap=id", "--qos=-x", "--qos=" + "x" * 5000])
def test_an_sbatch_value_that_reads_as_an_option_or_is_very_long_is_refused(value):
    with pytest.raises(ConfigError, match="^--sbatch: "):
        load_settings(None, sbatch=(value,))


def test_the_sweep_command_refuses_a_hidden_character_in_its_job_folder(write_study, tmp_path):
    out = tmp_path / "out\u2028x"
    result = runner.invoke(app, ["sweep", str(write_study()), "--executor", "slurm", "--dry-run", "--output", str(out)])
    assert result.exit_code == 2 and "U+2028" in result.output and "Traceback" not in result.output, result.output
    assert not out.exists()
