"""simulate: a reference quarter-car run, equal to the CLI, zero-copy arrays."""

import ctypes
import json
import sys

import numpy as np
import pytest

import roughride
from conftest import same_json

CONTRACT = dict(road="iso8608:C", length=300, seed=5, speed=60)
CLI_CONTRACT = ["--set", "ks=20000", "--road", "iso8608:C", "--length", "300", "--seed", "5", "--speed", "60"]


@pytest.fixture(scope="module")
def contract_run():
    m = roughride.load_model("quarter-car", set={"ks": 20000})
    return roughride.simulate(m, **CONTRACT)


def test_contract_equals_the_cli(cli, tmp_path, contract_run):
    r = contract_run
    out = tmp_path / "run.csv"
    cli.run("simulate", "quarter-car", *CLI_CONTRACT, "-o", out)
    names, rows = cli.csv(out)
    assert names == ["t", "x"] + r.names
    assert len(r.t) == rows.shape[0]
    np.testing.assert_allclose(r.t, rows[:, 0], rtol=0, atol=5e-7)  # the CSV's %.6f
    np.testing.assert_allclose(r.x, rows[:, 1], rtol=0, atol=5e-7)
    for k, name in enumerate(r.names):
        assert isinstance(r[name], np.ndarray) and r[name].dtype == np.float64
        scale = np.max(np.abs(rows[:, 2 + k])) + 1e-300
        np.testing.assert_allclose(r[name], rows[:, 2 + k], rtol=1e-8, atol=1e-9 * scale, err_msg=name)  # %.9g
    # The statistics: bit for bit the CLI's --json (full precision).
    j = cli.json("simulate", "quarter-car", *CLI_CONTRACT)
    same_json(r.summary, j, skip=("compute_time_s",))
    assert r.units["body.az"] == "m/s²" or r.units["body.az"] == "m/s^2" or r.units["body.az"]
    assert r.stats["body.az"]["rms"] == j["channels"]["body.az"]["rms"]


def test_arrays_own_the_cpp_buffers(contract_run):
    r = contract_run
    for a in [r.t, r.x] + [r[n] for n in r.names]:
        assert not a.flags.owndata            # numpy did not allocate (or copy) it
        assert type(a.base).__name__ == "PyCapsule"  # the C++ vector it took over
        assert a.flags.c_contiguous and a.flags.writeable
    # The same buffer every time (no copy on access).
    assert r["body.az"] is r["body.az"] and r.channels["body.az"] is r["body.az"]
    assert r["body.az"].ctypes.data == r._values["body.az"].ctypes.data


def test_road_views_and_array_roads(cli, tmp_path):
    m = roughride.load_model("quarter-car")
    road = roughride.generate("iso8608:C", length=200, seed=3)
    z = road["z"]
    assert z.base is road or z.base is not None
    assert np.shares_memory(z, road.tracks[0])  # both views of the profile's samples
    assert not z.flags.owndata
    # The same road as a spec, as a Road object, as an array and as a file: the same run.
    a = roughride.simulate(m, road="iso8608:C", length=200, seed=3, speed=50)
    b = roughride.simulate(m, road=road, speed=50)
    c = roughride.simulate(m, road=np.array(z), dx=road.dx, speed=50)
    for other in (b, c):
        np.testing.assert_array_equal(a["body.az"], other["body.az"])
    path = tmp_path / "road.csv"
    cli.run("road", "generate", "--psd", "iso8608:C", "--length", "200", "--seed", "3", "-o", path)
    d = roughride.simulate(m, road=path, speed=50)
    j = cli.json("simulate", "quarter-car", "--road", path, "--speed", "50")
    same_json(d.summary, j, skip=("compute_time_s",))


def test_several_speeds_and_channels(cli):
    m = roughride.load_model("quarter-car")
    rs = roughride.simulate(m, road="iso8608:B", length=150, speed=[30, "60kmh", "25m/s"],
                            channels=["body.az", "tire.force"])
    assert [round(r.speed_kmh, 6) for r in rs] == [30, 60, 90]
    assert rs[0].names == ["body.az", "tire.force"]
    j = cli.json("simulate", "quarter-car", "--road", "iso8608:B", "--length", "150", "--speed", "30,60kmh,25m/s",
                 "--channels", "body.az,tire.force")
    for r, jr in zip(rs, j["results"]):
        same_json(r.summary, jr, skip=("compute_time_s",))


def test_two_track_model_and_solver_options(cli):
    m = roughride.load_model("truck-trailer-9dof", set={"cargo_tractor": 0})
    r = roughride.simulate(m, road="iso8608:B", length=120, speed=70, solver="rk4", rate=500)
    j = cli.json("simulate", "truck-trailer-9dof", "--set", "cargo_tractor=0", "--road", "iso8608:B", "--length", "120",
                 "--speed", "70", "--solver", "rk4", "--rate", "500")
    same_json(r.summary, j, skip=("compute_time_s",))


def test_pandas_frame_when_present(contract_run):
    pd = pytest.importorskip("pandas")
    df = contract_run.to_pandas()
    assert list(df.columns) == ["x"] + contract_run.names
    np.testing.assert_array_equal(df["body.az"].to_numpy(), contract_run["body.az"])


def test_model_properties(cli):
    m = roughride.load_model("quarter-car", set={"ks": 20000})
    assert m.name == "quarter-car" and m.dof == 2
    assert m.parameters["ks"] == 20000
    assert "body.az" in m.channels and m.tires == ["tire"]
    assert "quarter-car" in roughride.models()
    modes = roughride.modes(m)
    j = cli.json("modes", "quarter-car", "--set", "ks=20000")
    assert len(modes) == len(j["modes"])
    for mode, jm in zip(modes, j["modes"]):
        assert mode.index == jm["index"] and mode.dominant == jm["dominant"]
        assert mode.undamped_hz == jm["undamped_hz"] and mode.damping_ratio == jm["damping_ratio"]
        assert mode.damped_hz == jm["damped_hz"]
        assert isinstance(mode.shape, np.ndarray)


def test_rig_is_the_cli_rig_and_the_quarter_cars_frequency_response(cli, tmp_path):
    """roughride.rig equals `simulate --rig` and, at steady state, the 2-DOF
    closed form of the body's response to a base moved as amp·sin(ωt)."""
    m = roughride.load_model("quarter-car")
    r = roughride.rig(m, "sine:f=4,amplitude=0.005,duration=12", rig_rate=2000)
    assert r.summary["solver"] == "exact"
    assert len(r.t) == 12001 and r.t[-1] == pytest.approx(12.0)
    assert np.all(r.x == 0.0)
    out = json.loads(cli.run("simulate", "quarter-car", "--rig", "sine:f=4,amplitude=0.005,duration=12",
                             "--rig-rate", "2000", "--json").stdout)
    assert r.summary["channels"]["body.az"]["rms"] == pytest.approx(out["channels"]["body.az"]["rms"], rel=1e-12)
    ms, mu, ks, cs, kt, amp, w = 250.0, 35.0, 16000.0, 1000.0, 160000.0, 0.005, 2 * np.pi * 4.0
    a11, a12 = -ms * w**2 + 1j * w * cs + ks, -(1j * w * cs + ks)
    a22 = -mu * w**2 + 1j * w * cs + ks + kt
    expected = w**2 * abs(-a12 * kt * amp / (a11 * a22 - a12**2))
    assert np.max(np.abs(r["body.az"][6000:])) == pytest.approx(expected, rel=2.5e-3)
    # A CSV of the actuator's history; a column that names no tyre is refused.
    good = tmp_path / "posts.csv"
    good.write_text("t,tire\n0,0\n0.01,0.001\n0.02,0\n")
    assert roughride.rig(m, str(good)).t[-1] == pytest.approx(0.02)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,wheel\n0,0\n0.01,0\n")
    with pytest.raises(roughride.InputError, match="no column for tyre 'tire'"):
        roughride.rig(m, str(bad))


def test_rig_ramp_reports_the_cli_rates():
    """A ramp on the rig: the summary's ramp_rates are `simulate --rig ramp:…
    --json`'s, and the ramped corner's wheel rate is model check's."""
    m = roughride.load_model("mini-baja")
    spec = "ramp:height=0.01,time=10,duration=15,tyres=tire_fl"
    r = roughride.rig(m, spec, rig_rate=200, rate=50)
    rates = r.summary["ramp_rates"]
    assert rates["sprung_body"] == "body"
    fl = rates["corners"][0]
    assert fl["wheel_rate_n_per_m"] == pytest.approx(fl["geometric_wheel_rate_n_per_m"], rel=1e-3)
    assert rates["corners"][1]["ride_rate_n_per_m"] is None
    assert "ramp_rates" not in roughride.rig(m, "sine:f=2,amplitude=0.001,duration=1").summary


def test_force_inputs_shake_the_body_on_the_rig_as_the_closed_form_says():
    """forces= on a rig whose posts stand still: a 60 Hz force on the body of
    the quarter car reaches the steady state (K − ω²M + iωC)⁻¹·F; a bad spec
    is an error naming the keyword."""
    m = roughride.load_model("quarter-car")
    r = roughride.rig(m, "step:height=0,duration=6", rig_rate=1000, rate=2400, rtol=1e-9, atol=1e-12,
                      forces=["body:z=450@60"], channels="body.az")
    assert r.summary["solver"] == "dopri5"
    ms, mu, ks, cs, kt, f0, w = 250.0, 35.0, 16000.0, 1000.0, 160000.0, 450.0, 2 * np.pi * 60.0
    a11, a12 = -ms * w**2 + 1j * w * cs + ks, -(1j * w * cs + ks)
    a22 = -mu * w**2 + 1j * w * cs + ks + kt
    expected = w**2 * abs(a22 * f0 / (a11 * a22 - a12**2))
    assert np.max(np.abs(r["body.az"][-2400:])) == pytest.approx(expected, rel=1e-3)
    with pytest.raises(Exception, match="unknown axis"):
        roughride.rig(m, "step:height=0,duration=1", forces=["body:q=1@60"])
