"""impact: the report equals `roughride impact --json`."""

import pytest

import roughride
from conftest import same_json


def test_impact_equals_the_cli(cli):
    m = roughride.load_model("quarter-car", set={"ks": 20000})
    r = roughride.impact(m, road="iso8608:C", length=300, seed=5, speed=60, segment=100, exposure="4h")
    j = cli.json("impact", "quarter-car", "--set", "ks=20000", "--road", "iso8608:C", "--length", "300", "--seed",
                 "5", "--speed", "60", "--segment", "100", "--exposure", "4h")
    same_json(r, j)
    assert len(r["segments"]) == 3


def test_impact_two_track_cruise(cli):
    m = roughride.load_model("tatra-815")
    r = roughride.impact(m, road="iso8608:D", length=200, speed=40, segment=0, longitudinal="cruise")
    j = cli.json("impact", "tatra-815", "--road", "iso8608:D", "--length", "200", "--speed", "40", "--segment", "0",
                 "--longitudinal", "cruise")
    same_json(r, j)


def test_impact_shocks_equal_the_cli(cli):
    # ISO 2631-5 per segment and in total, the working life passed through.
    m = roughride.load_model("mini-baja")
    r = roughride.impact(m, road="iso8608:E", length=120, seed=2, speed=30, segment=60, exposure="2h", shocks=True,
                         days_per_year=200)
    j = cli.json("impact", "mini-baja", "--road", "iso8608:E", "--length", "120", "--seed", "2", "--speed", "30",
                 "--segment", "60", "--exposure", "2h", "--shocks", "--days-per-year", "200")
    same_json(r, j)
    assert r["iso2631_5_exposure"]["days_per_year"] == 200
    total = r["total"]["iso2631_5"]
    assert total["2018"]["peaks"] == sum(s["iso2631_5"]["2018"]["peaks"] for s in r["segments"])
    # Σ A⁶ adds over the segments: D_z⁶ of the whole is the segments' sum.
    assert total["2018"]["dz"] ** 6 == pytest.approx(sum(s["iso2631_5"]["2018"]["dz"] ** 6 for s in r["segments"]),
                                                     rel=1e-9)
    assert "z" in total["2004"] and "x" not in total["2004"]  # the model has no seat.ax, seat.ay


def test_impact_gives_the_librarys_warnings_as_python_warnings(tmp_path, capfd):
    # A 705 m road in 100 m segments: the last IRI segment (5 m) is shorter
    # than the golden car's 11 m start, which the library warns about. A
    # network task records it in its row; nothing goes to stderr.
    path = tmp_path / "short.csv"
    roughride.generate("iso8608:C", length=705, seed=3).write(path)
    with pytest.warns(UserWarning, match=r"last IRI segment \(700\.\.705 m\) is shorter"):
        roughride.impact(roughride.load_model("golden-car"), path, 90, segment=100)
    assert "IRI segment" not in capfd.readouterr().err
