"""Launching the real binary: success, a solver error with its log tail, a timeout."""

import pytest

from gslrun.errors import LaunchError, SolverError, SolverTimeout
from gslrun.run import engine
from gslrun.scene import decks


def probe(tmp_path, **context):
    params = {"steps": 1000, "timestep": 1e-5, "atom_type": 1, **context}
    return decks.render("doctor_probe.j2", tmp_path / "probe.in", params)


@pytest.mark.solver
def test_a_good_deck_runs_and_its_log_is_kept(tmp_path):
    run = engine.run_deck(probe(tmp_path), tmp_path)
    assert run.wall_time_s > 0
    text = run.stdout_path.read_text()
    assert "Loop time" in text
    # the grain fell: z at the last thermo line is below its start of 0.05 m
    last = [line.split() for line in text.splitlines() if line.strip().startswith("1000 ")][-1]
    assert float(last[2]) < 0.05


@pytest.mark.solver
def test_a_failing_deck_raises_with_the_error_line_and_log_tail(tmp_path):
    with pytest.raises(SolverError) as info:
        engine.run_deck(probe(tmp_path, atom_type=7), tmp_path)
    err = info.value
    assert err.message.startswith("ERROR")
    assert "create_atoms" in err.log_tail or "atom type" in err.log_tail.lower()
    assert err.folder == tmp_path
    assert "log tail" in str(err)


@pytest.mark.solver
def test_a_run_over_its_time_limit_is_killed(tmp_path):
    with pytest.raises(SolverTimeout, match="time limit"):
        engine.run_deck(probe(tmp_path, steps=50_000_000), tmp_path, engine.LaunchProfile(timeout_s=1.0))
    assert engine.terminate_all() == 0  # nothing left behind


@pytest.mark.solver
def test_two_mpi_ranks_run(tmp_path):
    run = engine.run_deck(probe(tmp_path), tmp_path, engine.LaunchProfile(ranks=2))
    assert "on 2 procs" in run.stdout_path.read_text()


def test_a_missing_binary_is_a_launch_error(tmp_path):
    with pytest.raises(LaunchError, match="not found"):
        engine.run_deck(tmp_path / "x.in", tmp_path, engine.LaunchProfile(binary="no-such-liggghts"))


def test_error_line_is_found_in_solver_output():
    text = "step 0\nERROR on proc 0: Invalid atom type (create_atoms.cpp:123)\n"
    assert engine.solver_error_line(text).startswith("ERROR on proc 0: Invalid atom type")
    assert engine.solver_error_line("all fine\n") is None


def test_the_stand_in_install_passes_the_check_without_liggghts_and_starts_no_solver(
    tmp_path, monkeypatch, solver_looks_installed
):
    """What the stand-in-run tests rely on (conftest.solver_looks_installed): no LIGGGHTS on PATH, yet the check
    passes; and a deck that did get started fails instead of running."""
    import shutil

    tools = tmp_path / "bin"
    tools.mkdir()
    (tools / "stdbuf").symlink_to(shutil.which("stdbuf"))
    monkeypatch.setenv("PATH", str(tools))
    engine.check_installed(ranks=1)
    with pytest.raises(LaunchError, match="mpirun"):
        engine.check_installed(ranks=2)  # only the solver stands in: a missing MPI is still refused
    with pytest.raises(SolverError):
        engine.run_deck(probe(tmp_path), tmp_path)
    assert "Loop time" not in (tmp_path / engine.STDOUT_NAME).read_text()
