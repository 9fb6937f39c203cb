"""The HTML reports (roughride.report; `impact/sweep/compare --html`): the
tables carry the verbs' numbers, the verdicts follow the results, the file
is self-contained and written atomically. The browser test is
test_report_browser.py."""

import copy
import html.parser
import json
import os

import pytest

pytest.importorskip("matplotlib")

import roughride  # noqa: E402
import roughride.report as report  # noqa: E402


class _Scan(html.parser.HTMLParser):
    """Tags, external references and the text of a page."""

    def __init__(self):
        super().__init__()
        self.tags, self.external, self.text = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for k, v in attrs:
            if k in ("src", "href", "xlink:href", "data") and v and (v.startswith(("http:", "https:", "//", "file:"))):
                self.external.append((tag, k, v))
        if tag in ("script", "link", "img", "iframe", "object", "embed"):
            self.external.append((tag, "", ""))

    def handle_data(self, data):
        self.text.append(data)


def scan(text):
    s = _Scan()
    s.feed(text)
    return s


@pytest.fixture(scope="module")
def impact_result():
    m = roughride.load_model("quarter-car")
    return roughride.impact(m, "iso8608:C", 60, length=300, seed=4)


def test_impact_report_has_the_tables_figures_and_inputs(impact_result):
    text = report.impact_html(impact_result, inputs={"model": "quarter-car", "command": "roughride impact quarter-car"})
    s = scan(text)
    assert not s.external, s.external
    assert s.tags.count("svg") >= 1 and "table" in s.tags
    words = " ".join(s.text)
    # The summary table shows the report's numbers as printed (4 significant digits).
    assert f"{impact_result['total']['seat']['aw']:.4g}" in words
    assert f"{impact_result['total']['iri']['z']:.4g}" in words
    # One row per segment.
    for seg in impact_result["segments"]:
        assert f"{seg['start_m']:.0f}–{seg['end_m']:.0f}" in words
    assert "roughride impact quarter-car" in words and roughride.__version__ in words


def test_impact_verdicts_follow_the_results(impact_result):
    r = copy.deepcopy(impact_result)
    r["total"]["seat"]["eu_directive"].update(action_exceeded=False, limit_exceeded=False)
    assert "stays below the exposure action value" in report.impact_html(r)
    r["total"]["seat"]["eu_directive"].update(action_exceeded=True)
    assert "exceeds the exposure action value" in report.impact_html(r)
    r["total"]["seat"]["eu_directive"].update(limit_exceeded=True)
    assert "exceeds the exposure limit value" in report.impact_html(r)
    r["total"]["safety"]["lift_off_share"] = 0.0123
    assert "left the road 1.23 % of the time" in report.impact_html(r)
    r["total"]["safety"]["lift_off_share"] = 0.0
    assert "never left the road" in report.impact_html(r)


def test_sweep_report_has_every_case():
    sw = roughride.sweep("quarter-car", "iso8608:C", 40, speeds=[60, 80], vary="ks=-50%,+50%", length=200)
    text = report.sweep_html(sw)
    s = scan(text)
    assert not s.external
    words = " ".join(s.text)
    for r in sw["results"]:
        assert r["case"] in words
    # Figures against speed and the bar chart of changes.
    assert s.tags.count("svg") == 2
    worst = max(sw["results"][1:], key=lambda r: r["change"]["aw_z"])
    assert f"raises aw_z most is {worst['case']}" in words.replace("  ", " ")


def test_cli_writes_the_report_and_nothing_on_failure(cli, tmp_path):
    out = tmp_path / "impact.html"
    cli.run("impact", "quarter-car", "--road", "iso8608:C", "--length", 200, "--speed", 50, "--html", out)
    text = out.read_text()
    assert "<svg" in text and "--html" not in text.split("To repeat this run")[1].split("</pre>")[0]
    assert "roughride impact quarter-car --road iso8608:C --length 200 --speed 50" in text
    # An output folder that does not exist: exit 2, the message names it, no file, no temporary.
    bad = tmp_path / "missing" / "r.html"
    p = cli.run("impact", "quarter-car", "--road", "iso8608:C", "--length", 100, "--speed", 50, "--html", bad,
                check=False)
    assert p.returncode == 2 and str(bad) in p.stderr
    assert not bad.parent.exists()
    assert sorted(os.listdir(tmp_path)) == ["impact.html"]


def test_compare_report_draws_both_files(cli, tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "-o", a)
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "--set", "ks=20000",
            "-o", b)
    out = tmp_path / "c.html"
    res = cli.json("compare", a, b, "-c", "body.az", "--html", out)
    s = scan(out.read_text())
    assert not s.external
    assert s.tags.count("svg") == 3  # time histories, PSDs, densities
    words = " ".join(s.text)
    assert f"{res['channels']['body.az']['r2']:.3g}" in words


def test_report_module_rejects_a_wrong_result(tmp_path):
    bad = tmp_path / "r.json"
    bad.write_text(json.dumps({"results": []}))
    out = tmp_path / "x.html"
    assert report.main(["impact", "--result", str(bad), "-o", str(out)]) == 2
    assert not out.exists()
    (tmp_path / "broken.json").write_text("{\n  nope")
    assert report.main(["impact", "--result", str(tmp_path / "broken.json"), "-o", str(out)]) == 2
    assert not out.exists()


def test_plot_verb_draws_from_another_verbs_output(cli, tmp_path):
    res = tmp_path / "impact.json"
    res.write_text(cli.run("impact", "quarter-car", "--road", "iso8608:C", "--length", 300, "--speed", 60,
                           "--json").stdout)
    out = tmp_path / "segments.svg"
    cli.run("plot", res, "-o", out)  # the kind inferred from the JSON
    assert out.read_text().lstrip().startswith("<?xml") and "<path" in out.read_text()
    png = tmp_path / "modes.png"
    cli.run("plot", "quarter-car", "--kind", "modes", "-o", png)
    assert png.stat().st_size > 1000
    # Bad input: exit 2, the file named, nothing written.
    broken = tmp_path / "broken.json"
    broken.write_text("{\n  nope")
    p = cli.run("plot", broken, "-o", tmp_path / "x.svg", check=False)
    assert p.returncode == 2 and "broken.json" in p.stderr
    assert not (tmp_path / "x.svg").exists()
    h = cli.run("plot", "--help")
    assert "--kind" in h.stdout and "third-octave" in h.stdout


def _network_result(with_geometry=True):
    """A ranked network as roughride.network.network_result gives it (made up numbers)."""
    values = {"a": 3.0, "b": 7.5, "c": 1.25, "d": 5.0}
    ranked = sorted(values, key=lambda s: -values[s])
    sections = [{"section": s, "lane": "R", "length_m": 100.0 * (i + 1), "status": "ok", "value": values[s],
                 "rank": ranked.index(s) + 1, "iri": values[s], "seat_aw": 0.1 * values[s], "a8": None, "dlc": 0.1,
                 "lift_share": 0.0, "damage": 1.0 + values[s] / 100, "energy_kj_per_km": 10 * values[s],
                 "geometry": f"LINESTRING ({i} 0, {i + 1} 1)" if with_geometry else None}
                for i, s in enumerate("abcd")]
    sections.sort(key=lambda r: r["rank"])
    sections.append({"section": "e", "lane": "L", "length_m": 50.0, "status": "failed", "value": None, "rank": None,
                     "geometry": "MULTILINESTRING ((0 2, 1 2), (1 2, 2 3))" if with_geometry else None})
    return {"by": "iri", "top": 3, "sections": sections, "units": {"iri": "m/km"},
            "failed": [{"section": "e", "vehicle": "car", "error": "InputError: e.csv:3: field 'z': 'x' is not a number"}],
            "fleet": [{"name": "car", "model": "golden-car", "speed_kmh": 80.0, "share": 1.0}],
            "weights": {"damage": 1.0}, "study": "/data/study.yaml"}


def test_network_view_shows_the_worst_sections_a_chart_and_a_map(tmp_path):
    result = _network_result()
    text = report.network_html(result)
    s = scan(text)
    assert not s.external and "table" in s.tags
    assert s.tags.count("svg") == 2            # the worst sections' chart and the map
    words = " ".join(s.text)
    # The 3 worst in rank order in the table; the fourth is left out of it.
    table = words.split("The 3 worst sections")[1]
    assert table.index(" b ") < table.index(" d ") < table.index(" a ") and " c " not in table.split("Map")[0]
    assert "The worst section is b (" in " ".join(words.split())
    assert "e.csv:3" in words and "golden-car" in words
    for sid in "abcde":
        assert f'id="section:{sid}"' in text     # every section drawn on the map, the failed one too
    # Without geometry: no map. Through the module's command line from a JSON result.
    path = tmp_path / "n.json"
    path.write_text(json.dumps(_network_result(with_geometry=False)))
    out = tmp_path / "n.html"
    assert report.main(["network", "--result", str(path), "-o", str(out)]) == 0
    assert scan(out.read_text()).tags.count("svg") == 1 and "Map" not in out.read_text()
