"""A sweep on Slurm: one job per bed to settle, one per run, submitted through submitit.

:class:`SlurmExecutor` is the :class:`gslrun.batch.sweep.Executor` for
``gslrun sweep --executor slurm``. What it does, in order:

1. For every pending run, the bed it drives on: a bed the cache does not
   hold gets a job of its own (one per bed, however many runs share it).
2. Every run gets a job; one whose bed is being settled waits for that job
   (``--dependency=afterok:<bed job>``, ``--kill-on-invalid-dep=yes``: if
   the bed fails, Slurm drops the run's job and the sweep reports why).
3. It follows the jobs with ``squeue`` (:mod:`gslrun.batch.slurm_queue`) every
   ``poll_s``: a run is *queued*, then *running*, then its outcome is read
   from the case store, where the job wrote it (:mod:`gslrun.batch.slurm_jobs`).
   A job that ended without writing one (killed, out of time or memory, a
   node lost, cancelled by hand) is recorded failed with Slurm's state and
   the tails of its logs; the others go on.
4. Ctrl-C or SIGTERM cancels every job it follows that has not ended, says
   so, marks their runs interrupted and re-raises KeyboardInterrupt.

The submitted jobs are listed in ``<job folder>/jobs.json``. A sweep that
died without cancelling them (SIGKILL, a lost login session) leaves them
queued or running; the next sweep follows those jobs instead of submitting
their runs twice.

Each job runs gslrun's Python (this one, unless the settings name another)
on its node, so the installation and the output folder must be on a
filesystem every node sees.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ConfigError, LaunchError
from ..io.workspace import atomic_write_json
from ..run import engine
from ..store.cases import CaseState, StoreError
from . import bedcache, caseloop, slurm_jobs, slurm_queue, sweep
from .cluster import SlurmSettings, check_job_folder, time_for_estimate, time_text
from .sweep import RunState, Status, SweepSummary

log = logging.getLogger(__name__)

JOURNAL = "jobs.json"
#: Variables that change what a job computes; passed to it explicitly, since
#: a site's sbatch may not export the submitting shell's environment.
PASSED_ENV = ("GSLRUN_BED_CACHE", "GSLRUN_TEMPLATES", "GSLRUN_ACCEPT_BUILD")
#: After cancelling, how long to wait for the jobs to end before marking their runs interrupted.
CANCEL_WAIT_S = 60.0
#: How long a job Slurm calls ended may take to write its run's marker (after
#: SIGTERM it writes interrupted.json and exits) before the sweep writes its own.
LAST_WORD_S = 15.0
#: How long squeue may keep failing before the sweep gives up (its jobs are left alone).
QUEUE_PATIENCE_S = 600.0


@dataclass
class PlannedJob:
    """One job a sweep submits (or follows): a bed to settle or a run."""

    kind: str  # "bed" or "run"
    name: str  # the Slurm job name
    key: str  # the bed's key, or the run's
    runs: list[RunState]  # the run (kind "run"), or the runs that need the bed
    bed: PlannedJob | None = None  # the bed job a run waits for
    bed_spec: object = None
    time_min: int | None = None  # its time limit: the one given, or from its estimate
    estimate_h: float | None = None  # its estimated wall time [h] (the bed's: the most chunks)
    memory_mb_per_rank: float | None = None  # its estimated peak memory per rank [MB]
    job_id: str | None = None
    adopted: bool = False  # submitted by an earlier sweep, still alive
    ended: bool = False
    ended_seen: float | None = None  # when squeue first called it ended

    @property
    def dependency(self) -> str | None:
        if self.bed is None:
            return None
        return f"afterok:{self.bed.job_id or '<' + self.bed.name + '>'}"


def _bed_job(study, cache: Path, beds: dict[str, PlannedJob], bspec) -> PlannedJob | None:
    """The job that settles ``bspec`` (planned once per key), or None when the cache holds it."""
    key = bspec.key()
    if bedcache.check(cache / f"bed-{key}", key) is None:
        return None
    if key not in beds:
        beds[key] = PlannedJob(
            "bed", _job_name(study, "bed", f"g={bspec.gravity:.4g} s{bspec.seed} {key[:6]}"), key, [], bed_spec=bspec
        )
    return beds[key]


def mem_megabytes(text: str) -> float:
    """An sbatch memory size (``8G``, ``512M``, ``4000``: megabytes without a unit) in MB."""
    factor = {"K": 1 / 1024, "M": 1.0, "G": 1024.0, "T": 1024.0**2}
    unit = text[-1].upper()
    return float(text[:-1]) * factor[unit] if unit in factor else float(text)


def limits_message(problems: list[str], accepted: bool = False, shown: int = 10) -> str:
    """The lines of :meth:`SlurmExecutor.limit_problems`, the first ``shown`` of them, and what to do."""
    more = [f"  ... and {len(problems) - shown} more"] if len(problems) > shown else []
    advice = (
        "Submitted anyway (--accept-limits)."
        if accepted
        else "Raise --time (or leave it out: each job then asks for 3 x its estimate) and the profile's mem, "
        "or submit anyway with --accept-limits (the estimate is this machine's solver speed; "
        "a faster cluster needs less time)."
    )
    return "\n".join(
        [f"{len(problems)} job limit(s) below the estimate:", *(f"  {p}" for p in problems[:shown]), *more, advice]
    )


@dataclass
class SlurmExecutor:
    settings: SlurmSettings
    timeout_s: float | None = None  # per solver call, as for local runs
    accept_limits: bool = False  # submit jobs whose time limit or memory is below their estimate
    folder: Path | None = None  # submitit's job folder; default <output>/slurm
    cancelled: list[str] = field(default_factory=list)  # the jobs a stop cancelled

    # ---- the plan -------------------------------------------------------

    def job_folder(self, study) -> Path:
        folder = Path(self.folder or Path(study.output_dir) / "slurm").resolve()
        return check_job_folder(folder, "output")

    def launch_profile(self) -> engine.LaunchProfile:
        s = self.settings
        args = tuple(s.launcher_args)
        if s.launcher == "srun":  # srun in a batch job does not take sbatch's --cpus-per-task
            args = (f"--cpus-per-task={s.cpus_per_rank}", *args)
        return engine.LaunchProfile(ranks=s.ranks, timeout_s=self.timeout_s, launcher=s.launcher, launcher_args=args)

    def plan_jobs(self, study, states: list[RunState]) -> list[PlannedJob]:
        """The jobs that run the pending ``states``: beds first, then runs."""
        from ..run import wheel_run

        cache = sweep.bed_cache_dir(study)
        beds: dict[str, PlannedJob] = {}
        runs: list[PlannedJob] = []
        for state in states:
            if state.status != Status.PENDING:
                continue
            bspec = wheel_run.bed_spec_for(sweep.wheel_spec(study, state))
            bed = _bed_job(study, cache, beds, bspec)
            if bed is not None:
                bed.runs.append(state)
            runs.append(PlannedJob("run", _job_name(study, "run", state.label), state.key, [state], bed=bed))
        jobs = [*beds.values(), *runs]
        self._time_limits(study, jobs)
        return jobs

    def _time_limits(self, study, jobs: list[PlannedJob]) -> None:
        """Each job's time limit: the one given, or from its estimated wall time (gslrun/batch/estimate.py)
        at the settings' ranks: a run's sink-in and drive, a bed's most settling chunks."""
        from . import estimate

        ranks = self.settings.ranks
        runs = [j for j in jobs if j.kind == "run"]
        costs = estimate.estimate_runs(study, [(j.runs[0].label, j.runs[0].spec) for j in runs], ranks=ranks)
        by_run = {j.key: c for j, c in zip(runs, costs)}
        for job in jobs:
            if job.kind == "run":
                job.estimate_h = by_run[job.key].wall_hours
                job.memory_mb_per_rank = by_run[job.key].memory_mb_per_rank
            else:
                bed = estimate.estimate_bed(job.bed_spec, ranks)
                job.estimate_h = bed.core_hours_max / max(1, ranks)
                job.memory_mb_per_rank = estimate.memory_per_rank(bed.grains, ranks)
            job.time_min = self.settings.time_min or time_for_estimate(job.estimate_h)

    def limit_problems(self, jobs: list[PlannedJob]) -> list[str]:
        """A line for each job whose time limit is below its estimated wall time, or whose memory
        per node is below its ranks on a node times the estimated memory per rank (gslrun/batch/estimate.py)."""
        s = self.settings
        mem_mb = mem_megabytes(s.mem) if s.mem else None
        per_node = max(1, s.ranks // max(1, s.nodes))
        found = []
        for job in jobs:
            if job.time_min is not None and job.estimate_h is not None and job.time_min < 60 * job.estimate_h:
                what = "its most settling chunks" if job.kind == "bed" else "its sink-in and drive"
                found.append(
                    f"{job.name}: time limit {time_text(job.time_min)} ({job.time_min / 60:.3g} h) is below its "
                    f"estimated wall time of {job.estimate_h:.3g} h ({what}, at {s.ranks} rank(s))"
                )
            if mem_mb is not None and job.memory_mb_per_rank is not None:
                need = per_node * job.memory_mb_per_rank
                if mem_mb < need:
                    found.append(
                        f"{job.name}: --mem={s.mem} ({mem_mb:,.0f} MB per node) is below its {per_node} rank(s) "
                        f"per node x {job.memory_mb_per_rank:,.0f} MB per rank = {need:,.0f} MB estimated"
                    )
        return found

    def sbatch_options(self, job: PlannedJob) -> dict[str, str | bool]:
        """The sbatch options of ``job`` (besides the log files submitit names)."""
        options = {"job-name": job.name, **self.settings.sbatch_options()}
        if "time" not in options and job.time_min is not None:
            options["time"] = time_text(job.time_min)
        if job.dependency:
            options["dependency"] = job.dependency
            options["kill-on-invalid-dep"] = "yes"
        return options

    def solver_command(self) -> str:
        """How each job starts LIGGGHTS, for the dry run."""
        cmd = self.launch_profile()
        ranks = cmd.ranks
        if ranks == 1:
            return "liggghts (1 rank)"
        if cmd.launcher == "srun":
            return " ".join(["srun", "--ntasks", str(ranks), "--kill-on-bad-exit=1", *cmd.launcher_args, "liggghts"])
        return " ".join(["mpirun", "-np", str(ranks), *cmd.launcher_args, "liggghts"])

    # ---- running --------------------------------------------------------

    def run(self, study, store, states, on_change, write_vtk, start) -> SweepSummary:
        notify = on_change or (lambda state, all_states: None)
        study = _absolute(study)
        jobs = self.plan_jobs(study, states)
        if not jobs:
            return SweepSummary(states, time.perf_counter() - start)
        problems = self.limit_problems(jobs)
        if problems and not self.accept_limits:
            raise ConfigError("nothing submitted: " + limits_message(problems))
        if problems:
            log.warning("%s", limits_message(problems, accepted=True))
        for name in ("sbatch", "squeue", "scancel"):
            slurm_queue.command(name)
        folder = self.job_folder(study)
        folder.mkdir(parents=True, exist_ok=True)
        previous = caseloop.sigterm_as_interrupt()
        tracker = _Tracker(self, study, store, states, notify, folder)
        try:
            tracker.adopt(jobs)
            for job in jobs:  # a run whose job an earlier sweep left running is not run again
                if job.kind == "run" and not job.adopted and job.runs[0].warning:
                    log.warning("%s", job.runs[0].warning)
            tracker.submit(jobs, write_vtk)
            tracker.follow()
        except BaseException:
            tracker.stop()
            raise
        finally:
            import signal
            import threading

            if threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGTERM, previous)
        summary = SweepSummary(states, time.perf_counter() - start, tracker.solver_s)
        ran = sum(s.wall_s or 0.0 for s in states if s.status == Status.DONE)
        summary.overhead_s = max(0.0, ran - tracker.solver_s)
        return summary


class _Tracker:
    """The jobs of one sweep: submitted, followed, judged, cancelled on a stop."""

    def __init__(self, executor: SlurmExecutor, study, store, states, notify, folder: Path) -> None:
        self.executor = executor
        self.settings = executor.settings
        self.study = study
        self.store = store
        self.states = states
        self.notify = notify
        self.folder = folder
        self.jobs: list[PlannedJob] = []
        self.solver_s = 0.0
        self.env = {name: os.environ[name] for name in PASSED_ENV if name in os.environ}
        self.env["GSLRUN_BED_CACHE"] = str(sweep.bed_cache_dir(study))

    # -- submission

    def adopt(self, jobs: list[PlannedJob]) -> None:
        """Follow the jobs an earlier sweep submitted for these beds and runs, if they are still alive."""
        journal = self._journal()
        known = {(entry.get("kind"), key): str(entry.get("job")) for key, entry in journal.items()}
        wanted = {j.job_id for j in jobs} | {known.get((j.kind, j.key)) for j in jobs}
        wanted.discard(None)
        if not wanted:
            return
        try:
            alive = {job for job, info in slurm_queue.states(sorted(wanted)).items() if info.alive}
        except LaunchError as err:
            log.warning("cannot ask Slurm about the jobs of an earlier sweep (%s); submitting anew", err)
            return
        for job in jobs:
            job_id = known.get((job.kind, job.key))
            if job_id in alive:
                job.job_id, job.adopted = job_id, True
                log.warning(
                    "following Slurm job %s (%s), submitted by an earlier sweep and still alive", job_id, job.name
                )

    def submit(self, jobs: list[PlannedJob], write_vtk: bool) -> None:
        import submitit

        try:
            executor = submitit.SlurmExecutor(folder=self.folder, python=self.settings.python)
        except RuntimeError as err:  # no srun on PATH
            raise LaunchError(f"cannot submit to Slurm: {err}") from None
        profile = self.executor.launch_profile()
        for job in jobs:  # beds come first, so a run knows its bed's job id
            self.jobs.append(job)
            if job.adopted:
                self._mark_queued(job)
                continue
            executor.update_parameters(**self._parameters(job))
            try:
                if job.kind == "bed":
                    handle = executor.submit(
                        _with_env,
                        self.env,
                        slurm_jobs.settle_bed,
                        job.bed_spec,
                        Path(self.env["GSLRUN_BED_CACHE"]),
                        profile,
                    )
                else:
                    handle = executor.submit(
                        _with_env, self.env, slurm_jobs.run_case, self.study, job.runs[0], profile, write_vtk
                    )
            except Exception as err:  # sbatch refused it: a wrong partition, account or option
                self.jobs.remove(job)
                raise LaunchError(f"sbatch refused the job {job.name}: {_first_lines(err)}") from None
            job.job_id = str(handle.job_id)
            self._record(job)
            self._mark_queued(job)
            log.info("submitted %s as Slurm job %s", job.name, job.job_id)

    def _parameters(self, job: PlannedJob) -> dict:
        s = self.settings
        extra: dict[str, str | bool] = {"ntasks": str(s.ranks)}
        for arg in s.sbatch:
            name, eq, value = arg[2:].partition("=")
            extra[name] = value if eq else True
        if job.dependency:
            extra["dependency"] = job.dependency
            extra["kill-on-invalid-dep"] = "yes"
        params = {
            "job_name": job.name,
            "time": job.time_min,
            "nodes": s.nodes,
            "cpus_per_task": s.cpus_per_rank,
            "use_srun": False,
            "stderr_to_stdout": True,
            "additional_parameters": extra,
        }
        for name in ("partition", "account", "mem"):
            if getattr(s, name):
                params[name] = getattr(s, name)
        if s.setup:
            params["setup"] = list(s.setup)
        return params

    def _mark_queued(self, job: PlannedJob) -> None:
        if job.kind != "run":
            return
        state = job.runs[0]
        state.status, state.job = Status.QUEUED, job.job_id
        self.notify(state, self.states)

    # -- following

    def follow(self) -> None:
        failing_since = None
        while True:
            open_jobs = [j for j in self.jobs if not j.ended]
            if not open_jobs:
                return
            try:
                info = slurm_queue.states([j.job_id for j in open_jobs])
                failing_since = None
            except LaunchError as err:
                failing_since = failing_since or time.monotonic()
                if time.monotonic() - failing_since > QUEUE_PATIENCE_S:
                    raise LaunchError(
                        f"{err}; squeue has not answered for {QUEUE_PATIENCE_S:.0f} s. "
                        "The jobs are left queued: run the sweep again to follow them"
                    ) from None
                log.warning("squeue failed (%s); trying again", err)
                time.sleep(self.settings.poll_s)
                continue
            # beds first: a run dropped because its bed failed is told why
            for job in sorted(open_jobs, key=lambda j: j.kind != "bed"):
                if not job.ended:
                    self._update(job, info[job.job_id])
            time.sleep(self.settings.poll_s if any(not j.ended for j in self.jobs) else 0)

    def _update(self, job: PlannedJob, info: slurm_queue.JobInfo) -> None:
        if job.kind == "bed":
            if not info.alive:
                self._bed_ended(job, info)
            return
        state = job.runs[0]
        if info.running and state.status != Status.RUNNING:
            state.status, state.started = Status.RUNNING, time.perf_counter()
            self.notify(state, self.states)
        elif info.state == "PENDING" and state.status == Status.RUNNING:  # requeued
            state.status = Status.QUEUED
            self.notify(state, self.states)
        elif not info.alive:
            check = self.store.check(state.key)
            if check.state is CaseState.STARTED:
                # Slurm calls a cancelled job ended while its processes still
                # handle the signal: give the job its last word first
                job.ended_seen = job.ended_seen or time.monotonic()
                if time.monotonic() - job.ended_seen < LAST_WORD_S:
                    return
            self._run_ended(job, info, check)

    def _run_ended(self, job: PlannedJob, info: slurm_queue.JobInfo, check) -> None:
        job.ended = True
        state = job.runs[0]
        if check.state is CaseState.DONE:
            state.status = Status.DONE
            state.wall_s = float(check.record.get("wall_s") or _since(state.started) or 0.0)
            self.solver_s += float(check.record.get("solver_wall_s") or state.wall_s)
        elif check.state is CaseState.FAILED:
            state.status = Status.FAILED
            state.error = f"{check.record.get('error') or check.detail}\n(Slurm job {job.job_id}: {info.describe()})"
            state.wall_s = _since(state.started)
        else:  # the job ended without a verdict of its own (or was signalled): Slurm says why
            state.error = self._no_verdict(job, info, check)
            state.status, state.wall_s = Status.FAILED, _since(state.started)
            self._store_failure(state, state.error)
        self.notify(state, self.states)

    def _ended(self, info: slurm_queue.JobInfo, job: PlannedJob) -> str:
        """What became of a job, in words."""
        limit = time_text(job.time_min) if job.time_min else "?"
        if self.settings.time_min is None and job.estimate_h is not None:
            limit += f", from its estimate of {60 * job.estimate_h:.3g} min"
        return {
            "CANCELLED": "was cancelled (scancel, or by the administrator)",
            "TIMEOUT": f"reached its time limit ({limit}; ask for more with --time)",
            "OUT_OF_MEMORY": "ran out of memory (ask for more with the profile's mem)",
            "NODE_FAIL": "lost its node",
            "PREEMPTED": "was preempted",
            "BOOT_FAIL": "could not boot its node",
            "DEADLINE": "reached its deadline",
            slurm_queue.GONE: "ended (Slurm no longer lists it)",
        }.get(info.state, f"ended {info.describe()}")

    def _no_verdict(self, job: PlannedJob, info: slurm_queue.JobInfo, check) -> str:
        lines = [
            f"Slurm job {job.job_id} {self._ended(info, job)} before the run finished"
            + (f" [{info.describe()}]" if info.state != slurm_queue.GONE else "")
        ]
        if check.state is not CaseState.MISSING:
            lines.append(f"the case folder says: {check.describe()}")
        lines += _log_tails(self.folder, job.job_id, job.runs[0].folder)
        return "\n".join(lines)

    def _bed_ended(self, job: PlannedJob, info: slurm_queue.JobInfo) -> None:
        job.ended = True
        cache = Path(self.env["GSLRUN_BED_CACHE"])
        problem = bedcache.check(cache / f"bed-{job.key}", job.key)
        if problem is None:
            log.info("bed %s settled by Slurm job %s", job.key, job.job_id)
            return
        error = _read(slurm_jobs.error_file(self.folder, job.job_id)).strip()
        if info.state == "FAILED" and error:  # the settle failed, and said why
            message = f"its bed could not be settled (Slurm job {job.job_id}): {error}"
        else:
            message = "\n".join(
                [
                    f"its bed could not be settled: Slurm job {job.job_id} {self._ended(info, job)} "
                    f"[{info.describe()}] and left no bed ({problem})"
                    + (f"; the job said: {error.splitlines()[0]}" if error else ""),
                    *_log_tails(self.folder, job.job_id, None),
                ]
            )
        dropped = []
        for other in self.jobs:
            if other.bed is job and not other.ended:
                other.ended = True
                state = other.runs[0]
                state.status, state.error = Status.FAILED, message
                self._store_failure(state, message)
                dropped.append(other.job_id)
                self.notify(state, self.states)
        if dropped:  # --kill-on-invalid-dep drops them already; this is for sites that keep them
            try:
                slurm_queue.cancel(dropped)
            except LaunchError as err:
                log.warning("could not cancel the jobs that waited for bed %s: %s", job.key, err)

    # -- stopping

    def stop(self) -> None:
        """Cancel every job not ended, wait for them to go, mark their runs interrupted."""
        alive = [j for j in self.jobs if not j.ended and j.job_id]
        if not alive:
            return
        ids = [j.job_id for j in alive]
        try:
            slurm_queue.cancel(ids)
        except LaunchError as err:
            log.error("could not cancel Slurm jobs %s: %s", " ".join(ids), err)
            return
        self.executor.cancelled.extend(ids)
        log.warning(
            "stopping: cancelled the %d Slurm job(s) of this sweep that had not ended: %s", len(ids), " ".join(ids)
        )
        deadline = time.monotonic() + CANCEL_WAIT_S
        while time.monotonic() < deadline:
            try:
                if not any(i.alive for i in slurm_queue.states(ids).values()):
                    break
            except LaunchError:
                break
            time.sleep(1.0)
        for job in alive:
            job.ended = True
            if job.kind != "run":
                continue
            state = job.runs[0]
            check = self.store.check(state.key)
            if check.state is CaseState.DONE:  # it finished before the cancel reached it
                state.status = Status.DONE
                state.wall_s = float(check.record.get("wall_s") or 0.0)
                continue
            state.status, state.error = Status.INTERRUPTED, "interrupted"
            if check.state is not CaseState.INTERRUPTED:
                try:
                    self.store.interrupt(state.key, f"Slurm job {job.job_id} was cancelled when the sweep was stopped")
                except StoreError as err:
                    log.error("%s", err)

    # -- records

    def _store_failure(self, state: RunState, message: str) -> None:
        try:
            self.store.fail(state.key, message)
        except StoreError as err:
            log.error("%s", err)

    def _journal(self) -> dict:
        try:
            data = json.loads((self.folder / JOURNAL).read_text())
        except (OSError, ValueError):
            return {}
        return data if isinstance(data, dict) else {}

    def _record(self, job: PlannedJob) -> None:
        journal = self._journal()
        journal[job.key] = {
            "kind": job.kind,
            "job": job.job_id,
            "name": job.name,
            "submitted": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        try:
            atomic_write_json(self.folder / JOURNAL, journal)
        except OSError as err:
            log.warning("could not record Slurm job %s in %s: %s", job.job_id, self.folder / JOURNAL, err)


def _with_env(env: dict, function, *args):
    """In the job: set gslrun's variables as the sweep had them, then call ``function``."""
    os.environ.update(env)
    return function(*args)


def _absolute(study):
    """``study`` with its paths absolute: the job runs elsewhere, maybe in another folder."""
    return dataclasses.replace(
        study,
        path=Path(study.path).resolve(),
        material_path=Path(study.material_path).resolve(),
        output_dir=Path(study.output_dir).resolve(),
    )


def _job_name(study, kind: str, label: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.=+-]+", "_", f"{study.name}.{kind}.{label}")[:100]


def _since(started: float | None) -> float | None:
    return None if started is None else time.perf_counter() - started


def _read(path: Path) -> str:
    try:
        return path.read_text(errors="replace")
    except OSError:
        return ""


def _log_tails(folder: Path, job_id: str, case: Path | None, lines: int = 15) -> list[str]:
    """The tails of a job's own log and of its LIGGGHTS output, as indented blocks."""
    import submitit

    found = []
    job_log = submitit.core.utils.JobPaths(folder, job_id=job_id).stdout
    for title, path in (("job log", job_log), ("LIGGGHTS output", case / engine.STDOUT_NAME if case else None)):
        if path is None:
            continue
        text = engine.tail(path, lines)
        if text.strip():
            found.append(f"{title} ({path}), last lines:\n" + "\n".join("    " + t for t in text.splitlines()))
    return found


def _first_lines(err: Exception, n: int = 6) -> str:
    text = str(err).strip()
    return "\n".join(text.splitlines()[:n]) or type(err).__name__
