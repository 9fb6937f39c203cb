"""infer_road (``roughride road infer``, docs/inverse.md) closed loop: the
quarter car simulated over a generated class-C road, its body accelerometer
recorded at 100 Hz with white noise and a bias, then the road inferred from
that record and its IRI compared with the true road's."""

import numpy as np
import pytest
from conftest import same_json

import roughride

LENGTH = 1000.0  # m driven
SPEED = 20.0     # m/s (72 km/h)
NOISE = 0.03     # m/s², the accelerometer's white noise
BIAS = 0.2       # m/s², its constant offset


@pytest.fixture(scope="module")
def drive():
    model = roughride.load_model("quarter-car")
    # The road runs on past the distance driven so that the tyre never leaves it.
    road = roughride.generate("iso8608:C", length=LENGTH + 40.0, dx=0.05, seed=11)
    run = roughride.simulate(model, road, speed=SPEED * 3.6, distance=LENGTH, rate=100.0, channels=["body.az"])
    rng = np.random.default_rng(7)
    az = run["body.az"] + BIAS + NOISE * rng.standard_normal(len(run.t))
    record = {"t": run.t.copy(), "x": run.x.copy(), "body.az": az}
    return model, road, record


@pytest.fixture(scope="module")
def inferred(drive):
    model, _, record = drive
    return roughride.infer_road(model, record, ["body.az"], noise={"body.az": NOISE})


def true_iri(road, estimate):
    # The true road on the estimate's own grid, as the C++ closed-loop test
    # compares it: the same positions, the same sample interval.
    z = np.interp(estimate.x, road.x, road["z"])
    return roughride.iri(z, dx=estimate.profile.dx)


def test_whole_record_iri_matches_the_true_road(drive, inferred):
    _, road, _ = drive
    r = inferred
    assert list(r) == ["z"] and r.track_names == ["z"]
    truth = true_iri(road, r)
    est = r.iri["z"]
    # On the default grid (0.2 m, one record sample) the road's content
    # shorter than the grid reads as a little more roughness: measured +2.3 %
    # with this noise (the C++ closed loop, another realisation: 3.7 %); 5 %
    # is the C++ test's bound on the whole record.
    assert est["iri"] == pytest.approx(truth, rel=0.05)
    assert est["iri_lo"] <= est["iri"] <= est["iri_hi"]
    assert r.summary["tracks"]["z"]["iri"] == est["iri"]
    assert r.fit["body.az"]["r2"] > 0.9
    assert r.fit["body.az"]["noise_estimated"] is False
    assert r.mri is None


def test_result_arrays_and_segments(drive, inferred):
    r = inferred
    n = r.profile.samples
    assert r.x.shape == r["z"].shape == r.sd["z"].shape == (n,)
    assert r.profile.dx == pytest.approx(SPEED / 100.0, rel=1e-6)
    assert np.all(np.diff(r.x) > 0)
    assert np.all(r.sd["z"] > 0)
    assert r.summary["speed_kmh"] == pytest.approx(SPEED * 3.6)
    segs = r.segments["z"]
    assert len(segs["iri"]) == round(r.summary["length_m"] / 100.0)
    assert np.all(segs["end_m"] > segs["start_m"])
    assert np.all((segs["iri_lo"] <= segs["iri"]) & (segs["iri"] <= segs["iri_hi"]))
    assert segs["iri"].tolist() == [s["iri"] for s in r.summary["tracks"]["z"]["segments"]]
    with pytest.raises(KeyError):
        r["left"]


def test_path_and_dict_records_give_the_same_road(drive, inferred, tmp_path):
    model, _, record = drive
    path = tmp_path / "drive.csv"
    # %.17g reads back as the same doubles: the two records are the same numbers.
    np.savetxt(path, np.column_stack([record["t"], record["x"], record["body.az"]]), fmt="%.17g", delimiter=",",
               header="t,x,body.az", comments="")
    from_file = roughride.infer_road(model, path, "body.az", noise={"body.az": NOISE})
    assert from_file.summary == inferred.summary
    np.testing.assert_array_equal(from_file["z"], inferred["z"])
    np.testing.assert_array_equal(from_file.sd["z"], inferred.sd["z"])
    np.testing.assert_array_equal(from_file.x, inferred.x)
    # A built-in model's name in place of the Model.
    by_name = roughride.infer_road("quarter-car", path, ["body.az"], noise={"body.az": NOISE})
    assert by_name.summary == inferred.summary


def test_speed_is_in_metres_per_second_and_matches_the_cli(drive, cli, tmp_path):
    model, _, record = drive
    t = record["t"][:2000]  # 400 m: enough for the comparison
    az = record["body.az"][:2000]
    py = roughride.infer_road(model, {"t": t, "body.az": az}, ["body.az"], speed=72 / 3.6, draws=8)
    assert py.summary["speed_kmh"] == pytest.approx(72.0)
    path = tmp_path / "drive.csv"
    np.savetxt(path, np.column_stack([t, az]), fmt="%.17g", delimiter=",", header="t,body.az", comments="")
    j = cli.json("road", "infer", path, "--model", "quarter-car", "--channels", "body.az", "--speed", "72",
                 "--draws", "8")
    same_json(py.summary, j)


def test_input_in_g_and_the_prior(drive, inferred):
    model, _, record = drive
    g0 = 9.80665
    in_g = dict(record, **{"body.az": record["body.az"] / g0})
    r = roughride.infer_road(model, in_g, ["body.az"], input_units="g", noise={"body.az": NOISE / g0},
                             prior="iso8608:C", draws=8)
    assert r.summary["prior"]["estimated"] is False
    assert r.iri["z"]["iri"] == pytest.approx(inferred.iri["z"]["iri"], rel=0.1)


def short_record(n=400, **change):
    t = np.arange(n) * 0.01
    rec = {"t": t, "body.az": np.zeros(n)}
    rec.update(change)
    return rec


def test_bad_records_raise_naming_the_field(drive):
    model = drive[0]
    t = np.arange(400) * 0.01
    t[100] = t[99]
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(t=t), ["body.az"], speed=20.0)
    assert info.value.field == "t" and "does not increase" in info.value.detail

    # A channel the model lacks.
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(**{"body.nope": np.zeros(400)}), ["body.nope"], speed=20.0)
    assert info.value.field == "body.nope" and "no channel" in info.value.detail and "body.az" in str(info.value)
    # A channel the record lacks.
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(), ["wheel.az"], speed=20.0)
    assert info.value.field == "wheel.az" and "no column" in info.value.detail

    for speed in (0.0, -5.0):
        with pytest.raises(roughride.InputError) as info:
            roughride.infer_road(model, short_record(), ["body.az"], speed=speed)
        assert info.value.field == "speed" and "> 0" in info.value.detail
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(), ["body.az"])
    assert info.value.field == "speed"
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(v=np.full(400, -1.0)), ["body.az"])
    assert info.value.field == "v"

    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(**{"body.az": np.zeros(399)}), ["body.az"], speed=20.0)
    assert info.value.field == "body.az" and "399" in info.value.detail
    az = np.zeros(400)
    az[7] = np.nan
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, short_record(**{"body.az": az}), ["body.az"], speed=20.0)
    assert info.value.field == "body.az" and "finite" in info.value.detail


def test_bad_arguments_raise_naming_the_keyword(drive):
    model = drive[0]
    rec = short_record()
    cases = [
        (dict(input_units="mg"), "input_units"),
        (dict(noise={"wheel.az": 0.1}), "noise"),
        (dict(noise={"body.az": -0.1}), "noise"),
        (dict(prior="iso8608:C,w=2.5"), "prior"),
        (dict(segment=-1.0), "segment"),
        (dict(draws=-1), "draws"),
        (dict(speed="72kmh"), "speed"),
    ]
    for kwargs, field in cases:
        kwargs.setdefault("speed", 20.0)
        with pytest.raises(roughride.InputError) as info:
            roughride.infer_road(model, rec, ["body.az"], **kwargs)
        assert info.value.field == field, (kwargs, info.value)
    # A class the PSD parser refuses: the error names the parser's own key (class).
    with pytest.raises(roughride.InputError, match="'Q'"):
        roughride.infer_road(model, rec, ["body.az"], speed=20.0, prior="iso8608:Q")
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, rec, [], speed=20.0)
    assert info.value.field == "channels"
    with pytest.raises(roughride.InputError) as info:
        roughride.infer_road(model, 42, ["body.az"], speed=20.0)
    assert info.value.field == "record"


def test_calibration_against_a_reference_recovers_the_stiffness(tmp_path):
    # The car driven has ks = 20 kN/m, the model 16 kN/m; the first 400 m are
    # over a known profile (the C++ test of the same: within 3 %).
    truth = roughride.load_model("quarter-car", set={"ks": 20000.0})
    road = roughride.generate("iso8608:C", length=540.0, dx=0.05, seed=13)
    run = roughride.simulate(truth, road, speed=SPEED * 3.6, distance=500.0, rate=100.0, channels=["body.az"])
    az = run["body.az"] + NOISE * np.random.default_rng(5).standard_normal(len(run.t))
    record = {"t": run.t.copy(), "x": run.x.copy(), "body.az": az}
    known = roughride.Road(road["z"][: int(400 / 0.05) + 1], 0.05)
    r = roughride.infer_road("quarter-car", record, ["body.az"], noise={"body.az": NOISE}, draws=8,
                             calibrate={"ks": (8000.0, 40000.0)}, reference=known)
    assert r.summary["calibrated"]["ks"] == pytest.approx(20000.0, rel=0.03)
    c = r.summary["calibration"]
    assert c["objective_after"] < c["objective_before"]
    assert c["parameters"]["ks"]["before"] == 16000.0
    with pytest.raises(roughride.InputError, match="calibrate"):
        roughride.infer_road(roughride.load_model("quarter-car"), record, ["body.az"], calibrate="ks=1e4:3e4",
                             reference=known)
    with pytest.raises(roughride.InputError, match="one of the two"):
        roughride.infer_road("quarter-car", record, ["body.az"], calibrate="ks=1e4:3e4")
    # A reference alone is compared, not fitted: the true IRI per segment it
    # covers whole (the first four of 100 m), none for the whole record.
    only = roughride.infer_road(truth, record, ["body.az"], noise={"body.az": NOISE}, draws=8, reference=known)
    segs = only.summary["tracks"]["z"]["segments"]
    assert "iri_true" not in only.summary["tracks"]["z"] and "calibrated" not in only.summary
    assert [("iri_true" in s) for s in segs] == [True] * 4 + [False] * (len(segs) - 4)
    assert segs[0]["iri_true"] == pytest.approx(segs[0]["iri"], rel=0.1)


def test_merge_two_passes_and_find_a_shift(drive, inferred):
    model, road, record = drive
    # A second pass over the same road at another speed, its positions 5.1 m off.
    run = roughride.simulate(model, road, speed=54.0, distance=LENGTH, rate=100.0, channels=["body.az"])
    az = run["body.az"] + NOISE * np.random.default_rng(8).standard_normal(len(run.t))
    second = roughride.infer_road(model, {"t": run.t.copy(), "x": run.x + 5.1, "body.az": az}, ["body.az"],
                                  noise={"body.az": NOISE}, draws=8)
    m = roughride.merge_roads([inferred, second], align="correlation")
    assert m.summary["inputs"][1]["shift_m"] == pytest.approx(-5.1, abs=0.1)
    assert list(m) == ["z"] and m.x.shape == m["z"].shape == m.sd["z"].shape
    # The two cars agree on the IRI per 100 m (the published target: 5 %).
    assert m.summary["tracks"]["z"]["mean_spread"] < 0.05
    # Inverse-variance weights: the merged σ no larger than the first pass's where both cover.
    inside = (m.x > inferred.x[0] + 10) & (m.x < inferred.x[-1] - 10)
    assert np.all(m.sd["z"][inside] <= np.interp(m.x[inside], inferred.x, inferred.sd["z"]) * (1 + 1e-9))
