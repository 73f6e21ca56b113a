"""``python -m gslrun.cli``: the command line, as the ``gslrun`` script runs it."""

from . import app

app()
