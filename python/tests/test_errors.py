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


# ---- The command line's input checks, applied to Python's arguments ------

def test_non_finite_samples_are_refused_by_every_array_input():
    bad = np.sin(np.linspace(0, 20, 2000))
    bad[700] = np.nan
    for call in (lambda: roughride.iri(bad, dx=0.05), lambda: roughride.psd(bad, 100.0),
                 lambda: roughride.stats(bad), lambda: roughride.weighting(bad, 100.0),
                 lambda: roughride.compare(bad, np.zeros(2000), 100.0), lambda: roughride.iso2631(bad, 100.0)):
        with pytest.raises(roughride.InputError, match="element 700 is nan"):
            call()
    inf = np.zeros(100)
    inf[3] = np.inf
    with pytest.raises(roughride.InputError, match="element 3 is inf"):
        roughride.stats(inf)


def test_too_little_data_gives_no_verdict():
    with pytest.raises(roughride.InputError, match="too few for an ISO 2631-1 evaluation"):
        roughride.iso2631(np.array([0.1]), 1000.0)
    with pytest.raises(roughride.InputError, match="too low for an ISO 2631-1 evaluation"):
        roughride.iso2631(np.zeros(1000), 1e-10)
    with pytest.raises(roughride.InputError, match="too coarse for the IRI"):
        roughride.iri(np.array([0.0, 0.001, 0.0]), dx=1e8)


def test_a_length_that_is_not_one_is_refused_not_defaulted():
    model = roughride.load_model("quarter-car")
    for length in (float("nan"), -1.0):
        with pytest.raises(roughride.InputError) as e:
            roughride.simulate(model, "iso8608:C", 60, length=length)
        assert e.value.field == "length", e.value
        with pytest.raises(roughride.InputError):
            roughride.generate("iso8608:C", length=length)


def test_a_huge_lag_search_is_bounded_by_the_records():
    rng = np.random.default_rng(3)
    a = rng.standard_normal(4000)
    b = np.roll(a, 25)
    r = roughride.record_lag(a, b, max_lag=10**15)
    assert abs(r["lag"] - 25) < 0.5 and r["correlation"] > 0.9
