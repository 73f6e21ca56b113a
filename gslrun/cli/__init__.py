"""The command line: a thin Typer layer over the library.

Commands parse options, call one library function, and print. They live by
concern in this package (:mod:`.study_commands`, :mod:`.tools`,
:mod:`.calibrate`; what they print in :mod:`.views`); this module is the
app, the error edge and the registration. Only here is :class:`GslrunError`
caught: its message goes to stderr and its exit code is used, without a
traceback.
"""

from __future__ import annotations

import errno
import functools
from collections.abc import Callable

import typer
from rich.markup import escape

from .. import __version__
from ..errors import GslrunError
from ..store.cases import StoreError
from . import calibrate, study_commands, tools
from .views import err, out

app = typer.Typer(
    name="gslrun",
    help=(
        "Granular-scaling-law studies of a rover wheel on loose soil, run in LIGGGHTS.\n\n"
        "calibrate the soil, sweep a study's cases, compare Earth tests with low-gravity runs.\n\n"
        "Start with `gslrun init my-study`. The documentation ships with gslrun: `gslrun docs` lists its "
        "pages, and a page a message names (docs/how-to/run-on-slurm.md) prints with "
        "`gslrun docs how-to/run-on-slurm`."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
#: Most runs (or MPI ranks) at once a command accepts.


def reports_errors(func: Callable) -> Callable:
    """Turn the project's errors into a message and an exit code."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except GslrunError as exc:
            # the message is text, not markup: a unit such as 'h [mm]' must print as written
            err.print(f"[bold red]error:[/] {escape(str(exc))}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            err.print("interrupted; finished cases are kept and a rerun resumes")
            raise typer.Exit(130) from None
        except OSError as exc:  # the file system refused (a full disk, a name too long, a folder gone)
            store_error = StoreError(os_error_text(exc), disk_full=exc.errno in (errno.ENOSPC, errno.EDQUOT))
            err.print(f"[bold red]error:[/] {escape(str(store_error))}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(store_error.exit_code if store_error.disk_full else 1) from None

    return wrapper


def os_error_text(exc: OSError) -> str:
    """An OSError as one line naming the path (and the second path of a rename)."""
    where = " -> ".join(str(name) for name in (exc.filename, exc.filename2) if name)
    reason = "the disk is full" if exc.errno in (errno.ENOSPC, errno.EDQUOT) else (exc.strerror or str(exc))
    return f"{where}: {reason}" if where else reason


def command(*args, **kwargs):
    """``app.command`` with the error handling every command shares."""

    def decorate(func):
        return app.command(*args, **kwargs)(reports_errors(func))

    return decorate


def _version(value: bool) -> None:
    if value:
        out.print(f"gslrun {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Granular-scaling-law studies of a rover wheel on loose soil, run in LIGGGHTS."""


for name, func in (
    ("scale", tools.scale),
    ("doctor", tools.doctor),
    ("presets", tools.presets_cmd),
    ("init", tools.init_cmd),
    ("docs", tools.docs_cmd),
    ("sweep", study_commands.sweep_cmd),
    ("compare", study_commands.compare_cmd),
    ("predict", study_commands.predict_cmd),
    ("export", study_commands.export_cmd),
    ("bench", tools.bench_cmd),
    ("wheel-run", tools.wheel_run_cmd),
    ("calibrate", calibrate.calibrate_command),
    ("golden", study_commands.golden_cmd),
):
    command(name)(func)

store_app = typer.Typer(help="Work on stored results: carry them over to today's keys.", no_args_is_help=True)
app.add_typer(store_app, name="store")
store_app.command("rekey")(reports_errors(study_commands.store_rekey))
