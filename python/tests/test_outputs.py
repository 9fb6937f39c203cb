"""Outputs users asked for, each checked against something computed apart:
the speed v of a coastdown or cruise run (the derivative of its distance),
a rig run's actuator inputs beside its response (the sine asked for), each
road feature's window and peaks (the run's own samples inside the window;
the impact report's seat peak against a plain simulation of the same road),
and a rig run with rigid-ring tyres refused with what to do instead."""

import numpy as np
import pytest

import roughride


def test_a_coastdown_writes_its_speed(cli, tmp_path):
    out = tmp_path / "cd.csv"
    cli.run("simulate", "tractor-semitrailer", "--road", "flat", "--length", 150, "--speed", 80, "--longitudinal",
            "coastdown", "--channels", "seat.az", "-o", out)
    names, rows = cli.csv(out)
    assert names[:4] == ["t", "x", "v", "seat.az"]
    t, x, v = rows[:, 0], rows[:, 1], rows[:, 2]
    assert v[0] == pytest.approx(80 / 3.6) and np.all(np.diff(v) <= 1e-9) and v[-1] < v[0]
    assert np.max(np.abs(np.gradient(x, t)[5:-5] - v[5:-5])) < 1e-3


def test_a_cruise_run_in_python_has_v():
    m = roughride.load_model("quarter-car")
    r = roughride.simulate(m, "iso8608:C", 60, length=100, longitudinal="cruise", channels=["body.az"])
    assert r.names[0] == "v" and r.units["v"] == "m/s"
    assert np.max(np.abs(np.gradient(r.x, r.t) - r["v"])) < 1e-3
    plain = roughride.simulate(m, "iso8608:C", 60, length=100, channels=["body.az"])
    assert "v" not in plain.names


def test_a_rig_run_writes_its_inputs(cli, tmp_path):
    out = tmp_path / "rig.csv"
    cli.run("simulate", "mini-baja", "--rig", "sine:f=2,amplitude=0.01,duration=1,tyres=tire_fl", "--channels",
            "cg.az", "-o", out)
    names, rows = cli.csv(out)
    t = rows[:, 0]
    fl = rows[:, names.index("input.tire_fl")]
    assert np.max(np.abs(fl - 0.01 * np.sin(2 * np.pi * 2 * t))) < 1e-6
    assert np.all(rows[:, names.index("input.tire_rr")] == 0)
    r = roughride.rig(roughride.load_model("mini-baja"), "sine:f=2,amplitude=0.01,duration=1", channels=["cg.az"])
    assert np.max(np.abs(r["input.tire_fl"] - 0.01 * np.sin(2 * np.pi * 2 * r.t))) < 1e-6


def test_a_rig_with_ring_tyres_says_what_to_do(cli):
    p = cli.run("simulate", "tractor-semitrailer", "--rig", "sine:f=2,amplitude=0.01,duration=1", check=False)
    assert p.returncode == 2 and "not a point tyre" in p.stderr and "drive the input as a road" in p.stderr


def test_feature_windows_and_peaks(cli, tmp_path):
    out = tmp_path / "run.csv"
    args = ["quarter-car", "--road", "iso8608:A", "--length", 120, "--speed", 36, "--add",
            "bump:at=40,height=0.03,length=2", "--add", "pothole:at=90,depth=0.02,length=0.5", "--solver", "exact"]
    res = cli.json("simulate", *args, "--channels", "body.az,tire.force", "-o", out)
    names, rows = cli.csv(out)
    x = rows[:, 1]
    bump, pothole = res["features"]
    # The window: the front tyre from the feature's start to its end + 1 s at 10 m/s (one tyre: no offset).
    assert bump["window_m"] == [40.0, pytest.approx(42.0 + 10.0)]
    assert pothole["window_m"] == [90.0, pytest.approx(90.5 + 10.0)]
    for f in (bump, pothole):
        inside = (x >= f["window_m"][0]) & (x <= f["window_m"][1])
        for ch in ("body.az", "tire.force"):
            col = rows[inside, names.index(ch)]
            # The CSV holds 9 significant digits.
            assert f["peaks"][ch]["max"] == pytest.approx(col.max(), rel=1e-8)
            assert f["peaks"][ch]["min"] == pytest.approx(col.min(), rel=1e-8)
    # The impact report's seat peaks over the same road are the plain run's.
    rep = cli.json("impact", *args, "--segment", 0, "--quiet")
    f = rep["features"][0]
    inside = (x >= 40) & (x <= 52)
    assert f["seat_az_max"] == pytest.approx(rows[inside, names.index("body.az")].max(), rel=1e-6)
    assert f["tire_load_min_N"] < 285 * 9.81 < f["tire_load_max_N"]   # about the static load (285 kg)
    assert f["window_s"] == [pytest.approx(4.0), pytest.approx(5.2)]
