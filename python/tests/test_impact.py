"""impact: the report equals `roughride impact --json`."""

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
