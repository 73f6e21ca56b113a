"""Cluster settings for a sweep on Slurm: a small profile file and CLI options.

A profile is a YAML mapping checked like a study file (an unknown key, a
wrong type or an impossible value is one message naming the field)::

    partition: compute        # sbatch --partition
    account: my-project       # sbatch --account
    time: "04:00:00"          # the time limit of each job: minutes, [D-]HH:MM[:SS] or MM:SS;
                              # default: from the job's estimate (time_for_estimate)
    ranks: 4                  # MPI ranks of each run (sbatch --ntasks)
    cpus_per_rank: 1          # sbatch --cpus-per-task
    nodes: 1                  # sbatch --nodes
    mem: 8G                   # sbatch --mem (per node); default: the site's
    launcher: mpirun          # how LIGGGHTS starts inside the allocation: mpirun or srun
    launcher_args: []         # extra arguments to it, e.g. ["--mpi=pmix"] for srun
    sbatch: ["--qos=normal"]  # any other sbatch option, as --name=value or --flag
    setup: ["module load openmpi"]   # shell lines run in the job before Python starts
    python: null              # the Python that runs a job; default: this gslrun's own
    poll_s: 15                # seconds between two looks at the queue

Options given on the command line win over the profile's; the profile's win
over these defaults.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import pydantic

from ..errors import ConfigError
from ..io import numbers
from ..io.characters import unsafe_character
from ..io.schema_errors import config_error
from ..io.schema_types import Text, count, real
from ..io.yamlio import load_yaml

#: sbatch options gslrun sets itself (from the fields above, or per job).
RESERVED = {
    "partition",
    "account",
    "time",
    "ntasks",
    "ntasks-per-node",
    "cpus-per-task",
    "nodes",
    "mem",
    "job-name",
    "output",
    "error",
    "dependency",
    "kill-on-invalid-dep",
    "array",
    "signal",
    "open-mode",
    "wrap",
}
# Every string of a profile ends up in a job script (submitit writes one
# "#SBATCH --name=value" line per option), so each is held to a strict pattern:
# a newline would end sbatch's reading of the options (or add one), a blank or a
# quote would be read by sbatch or the shell. Patterns are matched whole (fullmatch:
# '$' would let a trailing newline through).
_SBATCH_ARG = re.compile(r"--([a-z][a-z0-9-]*)(?:=([A-Za-z0-9_.,:=+@%/&|!*\[\]][A-Za-z0-9_.,:=+@%/&|!*\[\]-]*))?")
_TIME = re.compile(r"(?:([0-9]+)-)?([0-9]+)(?::([0-9]+))?(?::([0-9]+))?")
_MEM = re.compile(r"[0-9]+[KMGT]?")
#: Slurm names (partition, account): letters, digits, '_', '.', '-', not starting with '-'
#: (it would read as an option) or '.' (`.inf`, `.nan`: numbers to every YAML, not names);
#: partitions may be a comma list
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")
_NAMES = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*(?:,[A-Za-z0-9_][A-Za-z0-9_.-]*)*")
#: one argument of the launcher: no blanks (two arguments are two items) and no quotes
_ARG = re.compile(r"[A-Za-z0-9_.,:=+@%/-]+")
#: No string of a profile is longer: a job script line is short, and sbatch's own limits are lower.
MAX_STRING = 256


def time_minutes(value: Any) -> int:
    """A Slurm time limit as whole minutes (rounded up).

    Accepts a number of minutes or sbatch's forms: ``MM``, ``MM:SS``,
    ``HH:MM:SS``, ``D-HH``, ``D-HH:MM``, ``D-HH:MM:SS``.
    """
    if isinstance(value, numbers.RefusedNumber) and ":" in value:
        # unquoted 1:30 or 4:00:00: YAML 1.1 reads base 60 (90, 14400), sbatch MM:SS or HH:MM:SS
        raise ValueError(
            f"{str(value)!r} unquoted is a number in base 60 to YAML 1.1 ({numbers.base60(value)}) "
            f'and a clock time to sbatch; quote it (time: "{value}") for sbatch\'s reading, or give minutes'
        )
    if isinstance(value, (bool, float)) or (isinstance(value, numbers.RefusedNumber)):
        try:
            numbers.count_value(value)
        except numbers.NumberError as err:
            raise ValueError(f"expected a time limit in whole minutes or as text such as '04:00:00': {err}") from None
    if isinstance(value, int):
        minutes = value
    elif isinstance(value, str):
        match = _TIME.fullmatch(value.strip())
        if not match:
            raise ValueError(f"{value!r} is not a Slurm time limit (minutes, HH:MM:SS or D-HH:MM:SS)")
        days, first, second, third = match.groups()
        parts = [int(p) for p in (first, second, third) if p is not None]
        # each field after the first within its clock range: '1:99' is a typo, not 2:39
        # (MM, MM:SS and HH:MM:SS all leave their first field unbounded)
        limits = [24, 60, 60] if days is not None else [None, 60, 60]
        for part, limit in zip(parts, limits):
            if limit is not None and part >= limit:
                raise ValueError(
                    f"{value!r} is not a Slurm time limit: {part} is out of range "
                    f"(hours < 24 after a day count, minutes and seconds < 60)"
                )
        if days is not None:  # D-HH[:MM[:SS]]
            hours, mins, secs = (parts + [0, 0])[:3]
            seconds = ((int(days) * 24 + hours) * 60 + mins) * 60 + secs
        elif len(parts) == 1:  # MM
            seconds = parts[0] * 60
        elif len(parts) == 2:  # MM:SS
            seconds = parts[0] * 60 + parts[1]
        else:  # HH:MM:SS
            seconds = (parts[0] * 60 + parts[1]) * 60 + parts[2]
        minutes = -(-seconds // 60)
    else:
        raise ValueError(f"expected a time limit (minutes, or a string such as '04:00:00'), got {value!r}")
    if minutes < 1:
        raise ValueError(f"a time limit must be at least one minute, got {value!r}")
    if minutes > 365 * 24 * 60:
        raise ValueError(f"a time limit of more than a year ({value!r}) is surely a typo")
    return minutes


#: With no time limit given, each job asks for TIME_SAFETY times its estimated
#: wall time (gslrun/batch/estimate.py), rounded up to TIME_STEP_MIN minutes, and at
#: least TIME_FLOOR_MIN. The factor is a choice (assumed, not measured): the
#: estimate is this machine's solver speed, a cluster's cores differ, its
#: parallel efficiency beyond 2 ranks is assumed, and a job that reaches its
#: limit is lost while one that asks for too much only waits longer in the queue.
TIME_SAFETY = 3.0
TIME_STEP_MIN = 15
TIME_FLOOR_MIN = 30


def time_for_estimate(wall_hours: float) -> int:
    """The time limit [min] of a job estimated to take ``wall_hours``, when none is given."""
    if not math.isfinite(wall_hours) or wall_hours < 0:
        raise ValueError(f"an estimated wall time must be a finite number of hours >= 0, got {wall_hours!r}")
    steps = math.ceil(TIME_SAFETY * wall_hours * 60.0 / TIME_STEP_MIN - 1e-9)
    return max(TIME_FLOOR_MIN, TIME_STEP_MIN * steps)


def time_text(minutes: int) -> str:
    """A time limit in minutes as sbatch prints it, D-HH:MM:SS or HH:MM:SS."""
    days, rest = divmod(minutes, 24 * 60)
    hours, mins = divmod(rest, 60)
    clock = f"{hours:02d}:{mins:02d}:00"
    return f"{days}-{clock}" if days else clock


def _sbatch_arg(text: str) -> str:
    if len(text) > MAX_STRING:
        raise ValueError(f"an sbatch option of {len(text):,} characters is too long (at most {MAX_STRING})")
    match = _SBATCH_ARG.fullmatch(text)
    if not match:
        raise ValueError(
            f"{text!r} is not an sbatch option: write it as --name=value or --flag, "
            "with no blanks, quotes or '#', '$' in the value"
        )
    if match.group(1) in RESERVED:
        raise ValueError(
            f"{text!r}: --{match.group(1)} is set by gslrun (use the profile's own field, or leave it to gslrun)"
        )
    return text


def _mem(text: str) -> str:
    if len(text) > 32 or not _MEM.fullmatch(text):
        raise ValueError(f"{text!r} is not an sbatch memory size such as 4000, 8G or 512M")
    return text


def _matching(pattern: re.Pattern, what: str):
    def check(text: str) -> str:
        if len(text) > MAX_STRING:
            raise ValueError(f"{len(text):,} characters is too long for {what} (at most {MAX_STRING})")
        if not pattern.fullmatch(text):
            raise ValueError(f"{text[:60]!r}{'...' if len(text) > 60 else ''} is not {what}")
        return text

    return check


def _line(text: str) -> str:
    if "\n" in text or "\r" in text:
        raise ValueError("one shell line per item")
    if len(text) > 4 * MAX_STRING:
        raise ValueError(f"a shell line of {len(text):,} characters is too long (at most {4 * MAX_STRING})")
    unsafe = unsafe_character(text)
    if unsafe:
        raise ValueError(f"{text[:60]!r} holds {unsafe}")
    return text


def _command(text: str) -> str:
    if not text.strip():
        raise ValueError("must not be empty")
    return _line(text)


def check_job_folder(folder: Path, field: str) -> Path:
    """``folder`` if submitit may name it in a job script (#SBATCH --output=...), else a ConfigError.

    submitit quotes it for the shell, but a line break still ends the options sbatch reads.
    """
    unsafe = unsafe_character(str(folder))
    if unsafe:
        raise ConfigError(
            f"{field}: the Slurm job folder {str(folder)!r} holds {unsafe}, a line break, control or "
            "invisible character, which would break the job script or hide what it says; choose another folder"
        )
    return folder


def _once_each(args: list[str]) -> list[str]:
    """An sbatch option given twice would keep one of them silently (the last)."""
    seen: dict[str, str] = {}
    for arg in args:
        name = arg[2:].partition("=")[0]
        if name in seen:
            raise ValueError(f"--{name} is given twice ({seen[name]!r} and {arg!r}); give it once")
        seen[name] = arg
    return args


TimeLimit = Annotated[int, pydantic.BeforeValidator(time_minutes)]
SbatchArg = Annotated[Text, pydantic.AfterValidator(_sbatch_arg)]
Mem = Annotated[Text, pydantic.AfterValidator(_mem)]
Line = Annotated[Text, pydantic.AfterValidator(_line)]
Command = Annotated[Text, pydantic.AfterValidator(_command)]
Partition = Annotated[
    Text,
    pydantic.AfterValidator(
        _matching(_NAMES, "a Slurm partition name (letters, digits, '_', '.', '-'; several joined by ',')")
    ),
]
Account = Annotated[
    Text, pydantic.AfterValidator(_matching(_NAME, "a Slurm account name (letters, digits, '_', '.', '-')"))
]
LauncherArg = Annotated[
    Text,
    pydantic.AfterValidator(
        _matching(_ARG, "one launcher argument (no blanks: give two arguments as two items; no quotes, '$' or '#')")
    ),
]


class ClusterFile(pydantic.BaseModel):
    """The profile file's schema; every field may be left out."""

    model_config = pydantic.ConfigDict(extra="forbid")
    partition: Partition | None = None
    account: Account | None = None
    time: TimeLimit | None = None
    ranks: count(ge=1, le=100_000) | None = None
    cpus_per_rank: count(ge=1, le=1024) | None = None
    nodes: count(ge=1, le=10_000) | None = None
    mem: Mem | None = None
    launcher: Literal["mpirun", "srun"] | None = None
    launcher_args: list[LauncherArg] | None = None
    sbatch: Annotated[list[SbatchArg], pydantic.AfterValidator(_once_each)] | None = None
    setup: list[Line] | None = None
    python: Command | None = None
    poll_s: real(gt=0, le=3600) | None = None


@dataclass(frozen=True)
class SlurmSettings:
    """What every job of a sweep asks Slurm for, and how it starts LIGGGHTS."""

    partition: str | None = None
    account: str | None = None
    time_min: int | None = None  # None: each job's from its estimate (time_for_estimate)
    ranks: int = 1
    cpus_per_rank: int = 1
    nodes: int = 1
    mem: str | None = None
    launcher: str = "mpirun"
    launcher_args: tuple[str, ...] = ()
    sbatch: tuple[str, ...] = ()
    setup: tuple[str, ...] = ()
    python: str | None = None
    poll_s: float = 15.0

    @property
    def time_text(self) -> str | None:
        """The time limit given, as sbatch prints it; None when each job's follows its estimate."""
        return None if self.time_min is None else time_text(self.time_min)

    def sbatch_options(self) -> dict[str, str | bool]:
        """The sbatch options every job shares (without its name, logs, dependency and, when
        no limit was given, its time limit), by option name."""
        options: dict[str, str | bool] = {}
        if self.partition:
            options["partition"] = self.partition
        if self.account:
            options["account"] = self.account
        if self.time_min is not None:
            options["time"] = self.time_text
        options["nodes"] = str(self.nodes)
        options["ntasks"] = str(self.ranks)
        options["cpus-per-task"] = str(self.cpus_per_rank)
        if self.mem:
            options["mem"] = self.mem
        for arg in self.sbatch:
            name, eq, value = arg[2:].partition("=")
            options[name] = value if eq else True
        return options


def load_settings(profile: Path | None = None, **options: Any) -> SlurmSettings:
    """The settings of a profile file (if any) with the command line's ``options`` over them.

    ``options`` take the profile's field names; a None leaves the field to
    the profile or the default. Both are checked by the same schema, so an
    error names the field and where it came from.
    """
    merged: dict[str, Any] = {}
    if profile is not None:
        raw = load_yaml(Path(profile))
        merged.update(_checked(raw, str(profile)).model_dump(exclude_none=True))
    for name, value in options.items():
        if value is None or value == [] or value == ():
            continue  # not given (an empty string is given, and refused by the schema)
        flag = "--" + name.replace("_", "-")
        try:
            checked = ClusterFile.model_validate({name: list(value) if isinstance(value, tuple) else value})
        except pydantic.ValidationError as err:
            reasons = "; ".join(str(config_error(err, flag)).splitlines()[1:]).strip()
            raise ConfigError(f"{flag}: {reasons.split(': ', 1)[-1]}") from None
        merged.update(checked.model_dump(exclude_none=True))
    for name in ("launcher_args", "sbatch", "setup"):
        if name in merged:
            merged[name] = tuple(merged[name])
    if "time" in merged:
        merged["time_min"] = merged.pop("time")
    settings = SlurmSettings(**merged)
    if settings.ranks % settings.nodes:
        raise ConfigError(
            f"ranks ({settings.ranks}) must be a multiple of nodes ({settings.nodes}), so every node runs as many ranks"
        )
    return settings


def _checked(raw: dict, source: str) -> ClusterFile:
    try:
        return ClusterFile.model_validate(raw)
    except pydantic.ValidationError as err:
        raise config_error(err, source) from None
