"""The /proc samplers read the solver of one case folder, and only it."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

from gslrun.run.engine import CpuSampler, PeakRssSampler

pytestmark = pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc (Linux)")


def _busy_solver(folder: Path, seconds: float) -> subprocess.Popen:
    """A process whose name contains 'liggghts', spinning in ``folder`` for ``seconds``."""
    folder.mkdir(parents=True, exist_ok=True)
    link = folder / "liggghts"
    link.symlink_to(sys.executable)
    spin = f"import time\nt = time.process_time()\nwhile time.process_time() - t < {seconds}: pass\n"
    return subprocess.Popen([str(link), "-c", spin], cwd=folder)


def test_cpu_and_memory_of_the_case_solver_are_read(tmp_path):
    case, other = tmp_path / "case", tmp_path / "other"
    with (
        CpuSampler(case, interval=0.1) as cpu,
        PeakRssSampler(case, interval=0.1) as rss,
        CpuSampler(other, interval=0.1) as elsewhere,
    ):
        proc = _busy_solver(case, 0.6)
        proc.wait(timeout=30)
        time.sleep(0.05)
    assert proc.returncode == 0
    # the last sample before exit may miss up to one interval of CPU
    assert 0.3 < cpu.cpu_s < 5
    assert list(rss.seen.values()) and all(1 < mb < 10_000 for mb in rss.seen.values())
    assert elsewhere.cpu_s is None  # a solver in another folder is not counted


def test_no_solver_reads_none(tmp_path):
    with CpuSampler(tmp_path, interval=0.05) as cpu:
        time.sleep(0.12)
    assert cpu.cpu_s is None  # the test process itself (python, not liggghts) is not a solver
