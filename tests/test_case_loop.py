"""One run loop (gslrun.batch.caseloop) for sweeps, benchmarks and calibrations: one failure rule.

A failed LIGGGHTS run is recorded in its folder with the tail of its log, the
other cases of the batch go on and finish, and the failure is raised once
they are done; the next call reuses what finished and runs the failed case
again. Real solver on the one-grain probe deck (about a second a case).
"""

import json

import pytest

from gslrun.calibration import runner
from gslrun.errors import SolverError
from gslrun.run.engine import LaunchProfile
from gslrun.scene import decks


def probe_case(name: str, atom_type: int, ran: list) -> runner.Case:
    def build(folder):
        ran.append(name)
        return decks.render(
            "doctor_probe.j2", folder / "probe.in", {"steps": 100, "timestep": 1e-5, "atom_type": atom_type}
        )

    def read(folder):
        return {"log_lines": len((folder / "stdout.txt").read_text().splitlines())}

    return runner.Case("probe", {"test": name, "atom_type": atom_type}, build, read)


@pytest.mark.solver
def test_a_failed_case_is_recorded_with_its_log_tail_and_the_others_finish(tmp_path):
    ran: list = []
    cases = [probe_case("a", 1, ran), probe_case("bad", 7, ran), probe_case("b", 1, ran)]
    with pytest.raises(SolverError) as info:
        runner.run_cases(tmp_path, cases, runner.Slots(2), LaunchProfile(timeout_s=120))
    assert "log tail" in str(info.value) and sorted(ran) == ["a", "b", "bad"]
    store = runner.store_of(tmp_path)
    good, bad = [store.check(c.key) for c in cases if c.identity["atom_type"] == 1], store.check(cases[1].key)
    assert all(check.reusable for check in good)  # the others went on and finished
    failed = json.loads((store.folder(cases[1].key) / "failed.json").read_text())
    assert failed["error"].startswith("ERROR") and "log tail" in failed["error"]
    assert bad.state.value == "failed"
    # again: the finished cases are reused, only the failed one runs again
    ran.clear()
    with pytest.raises(SolverError):
        runner.run_cases(tmp_path, cases, runner.Slots(2), LaunchProfile(timeout_s=120))
    assert ran == ["bad"]
    ok = runner.run_cases(tmp_path, [cases[0], cases[2]], runner.Slots(1), LaunchProfile(timeout_s=120))
    assert [r["reused"] for r in ok] == [True, True] and ok[0]["log_lines"] > 0
