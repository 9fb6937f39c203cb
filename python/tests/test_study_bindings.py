"""sweep, one-third-octave bands, the 1978 boundaries, track coherence and the
model's drawing geometry, each against the CLI or a closed form."""

import numpy as np
import pytest

import roughride
from conftest import same_json


def test_sweep_equals_the_cli(cli):
    args = dict(length=200, speeds=[60], seeds=[2])
    py = roughride.sweep("quarter-car", "iso8608:C", 40, set={"ks": 18000}, **args)
    cl = cli.json("sweep", "quarter-car", "--road", "iso8608:C", "--length", 200, "--speed", 40, "--speeds", 60,
                  "--seeds", 2, "--set", "ks=18000", "--quiet")
    same_json(py, cl)
    assert [r["case"] for r in py["results"]] == ["nominal", "speed=60kmh", "seed=2"]


def test_sweep_refuses_a_model_with_overrides():
    m = roughride.load_model("quarter-car", set={"ks": 10000})
    with pytest.raises(roughride.InputError) as e:
        roughride.sweep(m, "iso8608:C", 40, length=100)
    assert e.value.field == "model"
    # Without overrides a Model stands for its name: the same figures.
    a = roughride.sweep(roughride.load_model("quarter-car"), "iso8608:C", 40, length=100)
    b = roughride.sweep("quarter-car", "iso8608:C", 40, length=100)
    assert a["results"][0]["figures"] == b["results"][0]["figures"]


def test_third_octave_of_a_flat_psd_is_the_root_of_the_bandwidth():
    f = np.linspace(0.05, 120.0, 4000)
    bands = roughride.third_octave(f, np.full_like(f, 0.04), 1.0, 80.0)
    assert bands["nominal_hz"][0] == 1.0 and bands["nominal_hz"][-1] == 80.0
    assert len(bands["rms"]) == 20
    np.testing.assert_allclose(bands["rms"], np.sqrt(0.04 * (bands["upper_hz"] - bands["lower_hz"])), rtol=1e-12)
    np.testing.assert_allclose(bands["upper_hz"] / bands["lower_hz"], 10 ** 0.1, rtol=1e-12)
    with pytest.raises(roughride.InputError):
        roughride.third_octave(f, f[:-1])


def test_the_1978_boundaries_are_the_specs_table():
    fdp = roughride.iso2631_1978(8.0)
    table = {1: 0.63, 2: 0.45, 4: 0.315, 8: 0.315, 16: 0.63, 80: 3.15}
    for f, v in table.items():
        assert fdp["rms"][list(fdp["nominal_hz"]).index(f)] == pytest.approx(v, rel=1e-12)
    one_hour = roughride.iso2631_1978(1.0)
    np.testing.assert_allclose(one_hour["rms"], fdp["rms"] * 1.18 / 0.315, rtol=1e-12)
    np.testing.assert_allclose(roughride.iso2631_1978(8.0, "reduced_comfort")["rms"], fdp["rms"] / 3.15, rtol=1e-12)
    np.testing.assert_allclose(roughride.iso2631_1978(8.0, "exposure_limit")["rms"], fdp["rms"] * 2, rtol=1e-12)
    hours = roughride.iso2631_1978_durations()
    assert hours[0] == pytest.approx(1 / 60) and hours[-1] == 24 and 8.0 in hours
    with pytest.raises(roughride.InputError):
        roughride.iso2631_1978(30.0)


def test_track_coherence_equals_the_cli(cli, tmp_path):
    road = roughride.generate("iso8608:C", length=400, tracks=2, coherence="paper-fit", seed=3)
    path = tmp_path / "two.csv"
    road.write(str(path))
    c = roughride.track_coherence(road, target="paper-fit")
    cli.run("road", "coherence", path, "--target", "paper-fit", "-o", tmp_path / "c.csv")
    names, rows = cli.csv(tmp_path / "c.csv")
    assert names == ["n", "coherence", "target"]
    # The CLI's table leaves out n = 0; the file's precision is 10 digits.
    k = len(c["n"]) - rows.shape[0]
    np.testing.assert_allclose(c["n"][k:], rows[:, 0], rtol=1e-9)
    np.testing.assert_allclose(c["coherence"][k:], rows[:, 1], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(c["target"][k:], rows[:, 2], rtol=1e-9)
    with pytest.raises(roughride.InputError):
        roughride.track_coherence(roughride.generate("iso8608:C", length=100))


def test_sketch_rows_give_a_modes_wheel_motion():
    m = roughride.load_model("quarter-car")
    s = m.sketch
    assert s["points"][:2] == ["body.cg", "wheel.cg"] and "tire:tire" in s["points"]
    wheel_hop = max(roughride.modes(m), key=lambda mode: mode.undamped_hz)
    i = s["points"].index("tire:tire")
    j = list(m.dof_names).index("wheel.z")
    # The wheel point's vertical motion is the wheel's coordinate.
    assert s["vertical"][i] @ wheel_hop.shape == pytest.approx(wheel_hop.shape[j], rel=1e-12)
    assert s["position"].shape == (len(s["points"]), 3)
