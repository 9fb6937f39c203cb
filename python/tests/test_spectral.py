"""spectral, frf: equal to the CLI's --json."""

import numpy as np
import pytest

import roughride
from conftest import same_json


def test_spectral_speed_sweep_equals_the_cli(cli):
    m = roughride.load_model("truck-trailer-9dof", set={"cargo_trailer": 5000})
    runs = roughride.spectral(m, "powerlaw:class=B", speed=[60, 90], points=400)
    j = cli.json("spectral", "truck-trailer-9dof", "--set", "cargo_trailer=5000", "--road-psd", "powerlaw:class=B",
                 "--speed", "60,90", "--points", "400")
    assert len(runs) == 2
    for r, jr in zip(runs, j["results"]):
        same_json(r, jr)
        assert isinstance(r["frequency_hz"], np.ndarray) and len(r["frequency_hz"]) == 400
        psd = r["channels"]["seat.az"]["psd"]
        assert not psd.flags.owndata and type(psd.base).__name__ == "PyCapsule"
        # sigma is the integral of the PSD the array holds.
        f = r["frequency_hz"]
        sigma = np.sqrt(np.trapz(psd * f, np.log(f)))
        assert sigma == pytest.approx(r["channels"]["seat.az"]["rms"], rel=1e-9)


def test_spectral_psd_equals_the_cli_csv(cli, tmp_path):
    m = roughride.load_model("quarter-car")
    r = roughride.spectral(m, "iso8608:C", speed="72kmh", band=(0.5, 30), points=300, channels="body.az,tire.force")
    out = tmp_path / "psd.csv"
    j = cli.json("spectral", "quarter-car", "--road-psd", "iso8608:C", "--speed", "72kmh", "--band", "0.5:30",
                 "--points", "300", "--channels", "body.az,tire.force", "-o", out)
    same_json(r, j)
    names, rows = cli.csv(out)
    assert names == ["f", "body.az", "tire.force"]
    np.testing.assert_allclose(r["frequency_hz"], rows[:, 0], rtol=1e-8)
    np.testing.assert_allclose(r["channels"]["body.az"]["psd"], rows[:, 1], rtol=1e-8)


def test_two_track_spectral_with_coherence(cli):
    m = roughride.load_model("tatra-815")
    r = roughride.spectral(m, "iso8608:D", speed=40, coherence="parametric:class=D", points=200)
    j = cli.json("spectral", "tatra-815", "--road-psd", "iso8608:D", "--speed", "40", "--coherence",
                 "parametric:class=D", "--points", "200")
    same_json(r, j)


def test_frf_equals_the_cli(cli):
    m = roughride.load_model("quarter-car")
    r = roughride.frf(m, "body.az", "tire", points=200)
    j = cli.json("frf", "quarter-car", "--channel", "body.az", "--input", "tire", "--points", "200")
    np.testing.assert_array_equal(r["frequency_hz"], j["frequency_hz"])
    np.testing.assert_array_equal(r["magnitude"], j["magnitude"])
    np.testing.assert_array_equal(r["phase_deg"], j["phase_deg"])
    assert r["response"].dtype == np.complex128
    np.testing.assert_allclose(np.abs(r["response"]), r["magnitude"], rtol=1e-15)
    same_json(r["peak"], j["peak"])
    assert r["unit"] == j["unit"]
    t = roughride.load_model("truck-trailer-9dof")
    r = roughride.frf(t, "seat.az", "road", speed=80, band="1:20", points=100)
    j = cli.json("frf", "truck-trailer-9dof", "--channel", "seat.az", "--input", "road", "--speed", "80",
                 "--band", "1:20", "--points", "100")
    np.testing.assert_array_equal(r["magnitude"], j["magnitude"])
    assert r["speed_kmh"] == j["speed_kmh"]
