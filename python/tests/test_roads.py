"""Roads: generate, read_profile, iri, iri_file, analyze against `roughride road`."""

import numpy as np
import pytest

import roughride
from conftest import same_json


def test_generate_equals_the_cli_file(cli, tmp_path):
    out = tmp_path / "road.csv"
    cli.run("road", "generate", "--psd", "iso8608:D", "--length", "300", "--dx", "0.1", "--tracks", "2",
            "--coherence", "parametric:class=D", "--seed", "7", "-o", out)
    road = roughride.generate("iso8608:D", length=300, dx=0.1, tracks=2, coherence="parametric:class=D", seed=7)
    assert road.track_names == ["left", "right"] and road.dx == 0.1
    names, rows = cli.csv(out)
    assert names == ["x", "left", "right"]
    np.testing.assert_allclose(road.x, rows[:, 0], atol=1e-9)
    for k, name in enumerate(road.track_names):
        np.testing.assert_allclose(road[name], rows[:, 1 + k], rtol=1e-8, atol=1e-12)
    back = roughride.read_profile(out)
    assert back.samples == road.samples
    np.testing.assert_allclose(back["left"], road["left"], rtol=1e-8, atol=1e-12)


def test_analyze_and_iri_equal_the_cli(cli, tmp_path):
    out = tmp_path / "road.csv"
    cli.run("road", "generate", "--psd", "iso8608:C", "--length", "400", "--seed", "2", "-o", out)
    j = cli.json("road", "analyze", out, "--segment", "100")
    road = roughride.read_profile(out)
    a = roughride.analyze(road, segment=100)
    same_json(a, j)
    assert roughride.iri(road) == j["tracks"]["z"]["iri"]
    # An array is read in place; the same number.
    assert roughride.iri(road["z"], dx=road.dx) == j["tracks"]["z"]["iri"]
    segs = roughride.iri(road, segment=100)
    np.testing.assert_array_equal(segs["iri"], [s["iri"]["z"] for s in j["segments"]])
    # A path or a generator spec is read as the CLI reads FILE.
    same_json(roughride.analyze(out, segment=100), j)


def test_iri_file_equals_the_cli_and_the_in_memory_iri(cli, tmp_path):
    out = tmp_path / "two.csv"
    cli.run("road", "generate", "--psd", "iso8608:C", "--length", "600", "--tracks", "2", "--coherence",
            "parametric:class=C", "--seed", "4", "-o", out)
    j = cli.json("road", "iri", out, "--segment", "200")
    r = roughride.iri_file(out, segment=200)
    same_json(r, j)
    # The streamed IRI is the in-memory one of the profile as read.
    road = roughride.read_profile(out)
    for t in ("left", "right"):
        assert r["tracks"][t]["iri"] == pytest.approx(roughride.iri(road, t), rel=1e-12)
    assert [s["iri"]["left"] for s in r["segments"]] == pytest.approx(
        list(roughride.iri(road, "left", segment=200)["iri"]), rel=1e-12)
    # A damaged line is named by its number, as the CLI names it.
    bad = tmp_path / "bad.csv"
    lines = out.read_text().splitlines()
    lines[300] = lines[300].split(",")[0] + ",0.1,oops"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(roughride.InputError, match=r"bad\.csv:301.*'oops' is not a number"):
        roughride.iri_file(bad)


def test_road_from_array_roundtrip(tmp_path):
    z = np.sin(np.linspace(0, 20, 501)) * 0.01
    road = roughride.Road(z, dx=0.1)
    assert road.samples == 501 and road.length == pytest.approx(50)
    np.testing.assert_array_equal(road["z"], z)
    road.write(tmp_path / "r.csv")
    back = roughride.read_profile(tmp_path / "r.csv")
    np.testing.assert_allclose(back["z"], z, atol=1e-12)
    two = roughride.Road(np.vstack([z, -z]), dx=0.1)
    assert two.track_names == ["left", "right"]


def test_a_readers_assumption_is_a_python_warning(tmp_path):
    # The library's warnings reach Python as warnings, not as prints on stderr.
    path = tmp_path / "irregular.csv"
    path.write_text("x,z\n0,0\n0.1,0.01\n0.25,0.02\n0.3,0\n0.4,0.01\n")
    with pytest.warns(UserWarning, match="irregular spacing"):
        road = roughride.read_profile(path)
    assert road.dx == pytest.approx(0.1)
    with pytest.warns(UserWarning, match="shorter than the IRI initialisation length"):
        roughride.analyze(road)
