"""Errors: InputError (a ValueError) carries the file, line and field the CLI
names; NumericalError is an ArithmeticError."""

import numpy as np
import pytest

import roughride

BAD_MODEL = """\
name: broken
parameters:
  ms: 250
bodies:
  body: {mass: ms, position: [0, 0, 0.6], dofs: [z]}
points:
  p: {body: body, position: [0, 0, 0.6]}
elements:
  susp: {type: spring_damper, from: p, to: ground, axis: z, stiffness: not_a_parameter, damping: 1000}
tires:
  tire: {point: p, stiffness: 160000}
channels:
  body.az: {quantity: acceleration, point: p, axis: z}
"""


def test_model_file_error_carries_file_line_field(cli, tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text(BAD_MODEL)
    with pytest.raises(roughride.InputError) as info:
        roughride.load_model(str(path))
    e = info.value
    assert isinstance(e, ValueError)
    assert e.file == str(path)
    assert e.line == 9
    assert e.field.startswith("elements.susp")
    # The CLI names the same place.
    p = cli.run("model", "check", path, check=False)
    assert p.returncode == 2
    assert f"{path}:{e.line}" in p.stderr and e.field in p.stderr
    assert e.detail in p.stderr


def test_argument_errors_name_the_keyword():
    m = roughride.load_model("quarter-car")
    with pytest.raises(roughride.InputError) as info:
        roughride.simulate(m, road="iso8608:C", length=50, speed=-3)
    assert info.value.field == "speed" and "positive" in info.value.detail
    with pytest.raises(roughride.InputError) as info:
        roughride.simulate(m, road="iso8608:C", length=50, speed=60, channels=["body.nope"])
    assert info.value.field == "channels" and "body.az" in str(info.value)
    with pytest.raises(roughride.InputError) as info:
        roughride.load_model("quarter-car", set={"no_such_parameter": 1})
    assert info.value.field
    with pytest.raises(ValueError):
        roughride.spectral(m, "iso8608:Q", speed=60)


def test_profile_error_carries_the_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("x,z\n0,0\n0.05,0.001\n0.10,oops\n")
    with pytest.raises(roughride.InputError) as info:
        roughride.read_profile(path)
    assert info.value.file == str(path) and info.value.line == 4


def test_two_track_model_refuses_a_one_track_array():
    m = roughride.load_model("tatra-815")
    with pytest.raises(roughride.InputError) as info:
        roughride.simulate(m, road=np.zeros(100), dx=0.1, speed=30)
    assert info.value.field == "road"


def test_numerical_error_is_an_arithmetic_error():
    assert issubclass(roughride.NumericalError, ArithmeticError)
    m = roughride.load_model("quarter-car", set={"kt": 1e12})
    with pytest.raises(roughride.NumericalError):
        roughride.simulate(m, road="iso8608:E", length=20, speed=60, solver="rk4", step=0.01)
