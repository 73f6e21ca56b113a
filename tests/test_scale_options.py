"""`gslrun scale` reads omega as predict does, and its defaults are everyone's (issue 38, item 12)."""

import json
import math

from typer.testing import CliRunner

from gslrun.analysis import predict
from gslrun.cli import app
from gslrun.model.geometry import WheelGeometry

runner = CliRunner()


def scale(*args):
    result = runner.invoke(app, ["scale", "--json", *args])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_omega_as_a_multiple_of_pi():
    two_pi = scale("--omega", "2 pi")
    assert two_pi["target"]["omega"] == 2 * math.pi
    assert two_pi == scale("--omega", repr(2 * math.pi)) == scale("--omega", "2*pi")
    assert scale()["target"]["omega"] == math.pi  # the default, pi
    bad = runner.invoke(app, ["scale", "--omega", "two"])
    assert bad.exit_code == 2 and "--omega" in bad.output and "multiple of pi" in bad.output


def test_the_default_wheel_is_the_one_default_wheel():
    target = scale()["target"]
    wheel = WheelGeometry()
    assert (target["mass"], target["diameter"], target["width"]) == (wheel.mass, wheel.diameter, wheel.width)
    assert predict.DEFAULT_WHEEL["mass"] == wheel.mass == 3.0
