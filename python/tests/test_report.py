"""The HTML reports (roughride.report; `impact/sweep/compare --html`): the
tables carry the verbs' numbers, the verdicts follow the results, the file
is self-contained and written atomically. The browser test is
test_report_browser.py."""

import copy
import html.parser
import json
import os
import re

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
    # Figures against speed, against ks, and the bar chart of changes.
    assert s.tags.count("svg") == 3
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
    c = res["channels"]["body.az"]
    # Rounded to what the data supports: R² to 2 decimals in the verdict, 3 in the table; the r.m.s.
    # difference to 0.1 %.
    assert f"R² = {c['r2']:.2f}" in words and f"{c['rms_difference_pct']:.1f} % off" in words
    # Units on the tables and the PSD in (m/s²)²/Hz, the PSD's axis within the compared band.
    assert "m/s²" in words and "(m/s²)²" in words and "measured r.m.s. m/s²" in words
    text = out.read_text()
    assert "PSD (1/Hz)" not in text and "compared band 0.5–30 Hz" in text


def test_compare_figures_respect_the_band(cli, tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "-o", a)
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "--set", "cs=1500",
            "-o", b)
    res = cli.json("compare", a, b, "-c", "susp.travel", "--band", "1:12")
    import matplotlib
    matplotlib.use("Agg")
    inputs = {"measured": str(a), "simulated": str(b), "columns": ["susp.travel"]}
    figures = report._compare_figures(res, inputs)
    assert len(figures) == 3 and "compared band 1–12 Hz" in figures[1]
    assert all("<svg" in f for f in figures)
    import roughride.plot as rp
    t, m = report._read_columns(str(a), ["susp.travel"])
    fig = rp.acceleration_psd([{"t": t, "susp.travel": m["susp.travel"], "units": {"susp.travel": "m"}}],
                              ["susp.travel"], band=(1, 12))
    assert fig.axes[0].get_xlim() == (1, 12) and "(m²/Hz)" in fig.axes[0].get_ylabel()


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


# ---- road infer ----------------------------------------------------------------

def road_infer_result(two_tracks=False, truth=True, warnings=(), coarse=False):
    """A ``road infer --json`` result with its series (made-up numbers; the
    shape the CLI writes); `coarse`: series 10 times as sparse, for tests
    that draw many pages."""
    import numpy as np

    rng = np.random.default_rng(7)
    names = ["left", "right"] if two_tracks else ["z"]
    step = 10 if coarse else 1
    x = np.arange(0.0, 1000.0 + 1e-9, 0.5 * step)
    tracks, series_tracks = {}, {}
    for k, name in enumerate(names):
        segments = []
        for i in range(10):
            v = 2.0 + 0.1 * i + 0.05 * k
            half = 0.4 if (two_tracks and i == 3) else 0.15      # one wide interval in the two-track case
            seg = {"start_m": 100.0 * i, "end_m": 100.0 * (i + 1), "iri": v, "iri_lo": v - half, "iri_hi": v + half,
                   "iri_of_profile": v - 0.05}
            if truth:
                seg["iri_true"] = v - 0.07
            segments.append(seg)
        tracks[name] = {"iri": 2.31 + 0.1 * k, "iri_lo": 2.2 + 0.1 * k, "iri_hi": 2.42 + 0.1 * k,
                        "iri_of_profile": 2.25, "segments": segments}
        z_true = sum(a * np.sin(2 * np.pi * x / w + p) for a, w, p in ((4e-3, 37.0, 0.3), (2e-3, 11.0, 1.0)))
        st = {"z_m": (z_true + rng.normal(0, 1e-3, x.size)).tolist(), "sd_m": np.full(x.size, 1e-3).tolist()}
        if truth:
            tracks[name]["iri_true"] = 2.28
            st["true_m"] = z_true.tolist()
        series_tracks[name] = st
    t = np.arange(0.0, 50.0, 0.02 * step)
    sim = 0.5 * np.sin(2 * np.pi * 1.3 * t) + 0.2 * np.sin(2 * np.pi * 11 * t)
    f = np.geomspace(0.2, 25, 80)
    result = {
        "model": "half-car" if two_tracks else "quarter-car", "speed_kmh": 72.0, "length_m": 1000.0, "dx_m": 0.2,
        "lag_m": 30.0, "highpass_m": 91.0, "prior": {"gd": 2.56e-4, "estimated": True}, "draws": 64,
        "tracks": tracks,
        "fit": {"body.az": {"r2": 0.951, "whiteness": 0.2, "innovation_variance": 1.1, "noise_sd": 0.03,
                            "noise_estimated": False}},
        "warnings": list(warnings),
        "series": {"x_m": x.tolist(), "tracks": series_tracks,
                   "channels": {"body.az": {
                       "unit": "m/s²", "t_s": t.tolist(),
                       "measured": (sim + 0.2 + rng.normal(0, 0.03, t.size)).tolist(), "resimulated": sim.tolist(),
                       "psd": {"f_hz": f.tolist(), "measured": (0.1 / (1 + (f / 1.3) ** 4) + 1e-5).tolist(),
                               "resimulated": (0.1 / (1 + (f / 1.3) ** 4)).tolist(), "unit": "(m/s²)²/Hz"}}}},
    }
    if two_tracks:
        result["mri"] = {"iri": 2.36, "iri_lo": 2.25, "iri_hi": 2.47}
    return result


def words_of(text):
    """The page's text as read: inline markup dropped, blocks and cells apart, spaces collapsed."""
    inline = re.sub(r"</?(b|code|sub|sup|i)>", "", text)
    return " ".join(" ".join(scan(inline).text).split())


def test_road_infer_report_of_one_track_with_its_truth():
    r = road_infer_result()
    inputs = {"record": "drive.csv", "model": "quarter-car", "channels": "body.az",
              "command": "roughride road infer drive.csv --model quarter-car --channels body.az --speed 72"}
    text = report.road_infer_html(r, inputs=inputs)
    s = scan(text)
    assert not s.external, s.external
    assert "table" in s.tags
    # IRI per segment, the road and its close-up, the channels and their close-up, their PSDs.
    assert s.tags.count("svg") == 6
    for gid in ("iri:z", "true:z", "estimate:z", "band:z", "measured:body.az", "resimulated:body.az",
                "psd:measured:body.az", "psd:resimulated:body.az"):
        assert f'id="{gid}"' in text, gid
    words = words_of(text)
    # IRI in m/km to 2 decimals, its interval and the truth; R² to 2 decimals.
    assert "IRI = 2.31 m/km, 95 % interval 2.20–2.42 m/km (±4.8 %)" in words
    assert "The true IRI is 2.28 m/km: the estimate is +1.3 % off it, inside the interval." in words
    assert "smoothed profile's own IRI is 2.25 m/km" in words
    assert "R² = 0.95 of the record's variance" in words and "0.951" not in words
    for seg in r["tracks"]["z"]["segments"]:
        row = (f"{seg['start_m']:.0f}–{seg['end_m']:.0f} {seg['iri']:.2f} {seg['iri_lo']:.2f}–{seg['iri_hi']:.2f} "
               f"{seg['iri_true']:.2f}")
        assert row in words, row
    assert "10 of 10 true values lie inside their intervals" in words
    assert "ISO 8608 class C" in words and "fitted to the record's spectrum" in words
    assert "The estimator gave no warning." in words
    assert 'class="verdict bad"' not in text and 'class="verdict warn"' not in text
    assert "roughride road infer drive.csv --model quarter-car" in words and "drive.csv" in words


def test_road_infer_report_of_two_tracks_without_truth_and_with_a_warning():
    warning = "body.az: the IRI interval is ±12 %: the channels see little of the IRI band"
    r = road_infer_result(two_tracks=True, truth=False, warnings=[warning])
    text = report.road_infer_html(r)
    s = scan(text)
    assert not s.external and s.tags.count("svg") == 6
    assert "li" in s.tags
    words = words_of(text)
    assert warning in words
    assert "The estimator gave 1 warning (listed below): read it before trusting the road." in words
    assert 'class="verdict warn"' in text
    for name, iri in (("left", "2.31"), ("right", "2.41")):
        assert f"Track {name}: IRI = {iri} m/km" in words
        assert f'id="estimate:{name}"' in text and f'id="iri:{name}"' in text
        assert f'id="true:{name}"' not in text
    assert "MRI (the mean of the two tracks' IRI) = 2.36 m/km, 95 % interval 2.25–2.47 m/km" in words
    # The segment with an interval of ±17 %: the record does not determine its IRI well.
    assert "1 of 10 segments has an interval wider than ±10 %: there the record does not determine" in words
    assert "true IRI" not in words and "no true profile was given" in words
    assert "left: IRI m/km" in words and "right: 95 % m/km" in words


def test_road_infer_verdicts_follow_the_fit_and_the_interval():
    r = road_infer_result(coarse=True)
    r["fit"]["body.az"]["r2"] = 0.31
    text = report.road_infer_html(r)
    assert 'class="verdict bad"' in text and "The model does not explain the record" in text
    assert "R² = 0.31" in words_of(text)
    r = road_infer_result(coarse=True)
    r["fit"]["body.az"].update(innovation_variance=4.2, whiteness=0.72)
    text = report.road_infer_html(r)
    assert 'class="verdict warn"' in text and "does not fit the record, and the interval is too narrow" in text
    assert "The innovations are not white" in text
    r["fit"]["body.az"].update(innovation_variance=0.28, whiteness=0.1)
    text = report.road_infer_html(r)
    assert 'class="verdict warn"' in text and "the noise σ is likely too large" in text
    r = road_infer_result(coarse=True)
    r["tracks"]["z"].update(iri=2.0, iri_lo=1.6, iri_hi=2.4, iri_true=2.5)
    words = words_of(report.road_infer_html(r))
    assert "(±20.0 %)" in words and "the record does not determine the IRI well" in words
    assert "outside the interval" in words
    r["fit"]["body.az"]["noise_estimated"] = True
    assert "estimated from the record's spectrum" in words_of(report.road_infer_html(r))


def test_road_infer_report_without_series_or_other_keys_degrades_to_notes():
    r = road_infer_result()
    del r["series"]
    text = report.road_infer_html(r)
    s = scan(text)
    assert s.tags.count("svg") == 1           # the IRI per segment, from the tracks
    words = words_of(text)
    assert "Note: The result has no series" in words and "2.31" in words
    assert "Sensor noise σ = 0.03 m/s², as given." in words     # the unit from the built-in model
    # Each top-level key missing in turn: a page still, with the rest of it.
    for key in road_infer_result():
        r = road_infer_result(coarse=True)
        del r[key]
        if key not in ("tracks", "fit", "speed_kmh", "highpass_m"):   # the keys the figures of the series read
            r.pop("series", None)
        assert "</html>" in report.road_infer_html(r), key
    r = road_infer_result(coarse=True)
    del r["series"]["channels"]["body.az"]["psd"]
    assert "no PSDs of the channels" in report.road_infer_html(r)
    r = road_infer_result()
    r["series"]["tracks"]["z"]["sd_m"] = [0.0]          # inconsistent lengths: a note, not a failure
    assert "not drawn (track 'z' has 1 standard deviations for 2001 positions)" in words_of(report.road_infer_html(r))
    assert "</html>" in report.road_infer_html({"model": "quarter-car"})


def test_road_infer_report_reads_older_keys_and_calibration():
    r = road_infer_result(two_tracks=True)
    r["prior"] = {"gd_n0": 1.0e-4, "estimated": False}
    r["mri"], r["mri_lo"], r["mri_hi"] = 2.36, 2.2, 2.5
    r["calibration"] = {"objective_before": 2.0, "objective_after": 1.5,
                        "parameters": {"k_s": {"before": 20000.0, "after": 15000.0, "lo": 15000.0, "hi": 40000.0}}}
    words = words_of(report.road_infer_html(r))
    assert "ISO 8608 class B), as given" in words
    assert "MRI (the mean of the two tracks' IRI) = 2.36 m/km, 95 % interval 2.20–2.50 m/km" in words
    assert "lowered the objective from 2 to 1.5 (-25.0 %)" in words
    assert "k_s ended at a bound" in words


def test_road_infer_figures_name_their_axes_and_units():
    import roughride.plot as rp

    r = road_infer_result(two_tracks=True, truth=False)
    fig = rp.road_estimate(r)
    assert [ax.get_ylabel() for ax in fig.axes] == ["left: elevation (mm)", "right: elevation (mm)"]
    assert fig.axes[-1].get_xlabel() == "distance x (m)"
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["estimate ± 2σ", "estimate, high-passed at 91 m"]
    close = rp.road_estimate(r, span=(450, 550))
    assert close.axes[0].get_xlim() == (450.0, 550.0)
    fig = rp.iri_segments(r)
    assert [ax.get_ylabel() for ax in fig.axes] == ["IRI left (m/km)", "IRI right (m/km)"]
    assert fig.axes[-1].get_xlabel() == "distance (m)"
    one = road_infer_result()
    fig = rp.iri_segments(one)
    assert fig.axes[0].get_ylabel() == "IRI (m/km)"
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "true IRI" in labels and "whole record, true: 2.28 m/km" in labels
    assert "true profile" in [t.get_text() for t in rp.road_estimate(one).axes[0].get_legend().get_texts()]
    fig = rp.response_fit(one)
    assert fig.axes[0].get_ylabel() == "body.az (m/s²)" and fig.axes[0].get_xlabel() == "time t (s)"
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "re-simulated on the estimated road, R² = 0.95" in legend
    fig = rp.response_fit_psd(one)
    assert fig.axes[0].get_ylabel() == "PSD of body.az ((m/s²)²/Hz)"
    assert fig.axes[0].get_xlabel() == "frequency f (Hz)"
    assert fig.axes[0].get_xscale() == "log" and fig.axes[0].get_yscale() == "log"
    with pytest.raises(ValueError, match="no series"):
        rp.road_estimate({"tracks": one["tracks"]})


def test_road_infer_report_through_the_module_command_line(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps(road_infer_result()))
    inputs = tmp_path / "i.json"
    inputs.write_text(json.dumps({"record": "drive.csv", "command": "roughride road infer drive.csv"}))
    out = tmp_path / "r.html"
    assert report.main(["road_infer", "--result", str(path), "--inputs", str(inputs), "-o", str(out)]) == 0
    assert "2.20–2.42" in out.read_text() and "roughride road infer drive.csv" in out.read_text()
