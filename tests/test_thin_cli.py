"""The CLI stays thin (issue 34 item 5): each command parses options, makes one library call, prints.

Held as a size rule, because orchestration that creeps back into a command shows first as length:
a command's body (after its options and docstring) stays short, and cli/__init__.py holds only the
app, the error edge and the registration.
"""

import ast
import inspect
import textwrap
from pathlib import Path

from gslrun import cli
from gslrun.cli import calibrate, study_commands, tools

#: The longest body allowed [lines]; sweep, which passes its many options through, is the longest.
MAX_BODY_LINES = 50
COMMANDS = {
    "scale": tools.scale,
    "doctor": tools.doctor,
    "presets": tools.presets_cmd,
    "init": tools.init_cmd,
    "docs": tools.docs_cmd,
    "sweep": study_commands.sweep_cmd,
    "compare": study_commands.compare_cmd,
    "predict": study_commands.predict_cmd,
    "export": study_commands.export_cmd,
    "bench": tools.bench_cmd,
    "wheel-run": tools.wheel_run_cmd,
    "calibrate": calibrate.calibrate_command,
    "golden": study_commands.golden_cmd,
    "store rekey": study_commands.store_rekey,
}


def body_lines(func) -> int:
    """Lines from the first statement after the docstring to the function's end."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    node = tree.body[0]
    assert isinstance(node, ast.FunctionDef)
    statements = node.body
    if statements and isinstance(statements[0], ast.Expr) and isinstance(statements[0].value, ast.Constant):
        statements = statements[1:]
    if not statements:
        return 0
    return statements[-1].end_lineno - statements[0].lineno + 1


def test_every_registered_command_is_listed_here():
    registered = {c.name for c in cli.app.registered_commands}
    assert registered == {name for name in COMMANDS if " " not in name}


def test_no_command_body_orchestrates():
    long = {name: n for name, func in COMMANDS.items() if (n := body_lines(func)) > MAX_BODY_LINES}
    assert not long, f"command bodies over {MAX_BODY_LINES} lines (move the work into the library): {long}"


def test_the_cli_package_init_is_the_app_and_its_registration():
    source = Path(cli.__file__).read_text()
    assert len(source.splitlines()) <= 150
    tree = ast.parse(source)
    functions = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert set(functions) <= {"reports_errors", "os_error_text", "command", "_version", "main"}
