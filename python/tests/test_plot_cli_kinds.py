"""The plot verb's new kinds and options, from the CLI's own files: a sweep
against what was swept, r.m.s. against speed with the measured runs as
markers (at the measured r.m.s.), the impact report's distributions, several
CSVs overlaid with named legends, axis limits; bad options exit 2 writing
nothing."""

import json

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import roughride.plot as rp  # noqa: E402


@pytest.fixture(scope="module")
def files(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("kinds")
    (d / "sweep.json").write_text(cli.run("sweep", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed",
                                          50, "--speeds", "30,70", "--vary", "ks=-30%,+30%", "--quiet",
                                          "--json").stdout)
    for v in (40, 60):
        cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 120, "--speed", v, "--set", "cs=1300",
                "-o", d / f"run-{v}kmh.csv")
    (d / "speeds.json").write_text(cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 120,
                                           "--speed", "20,40,60", "--channels", "body.az,susp.travel", "--measured",
                                           f"40:{d / 'run-40kmh.csv'}", "--measured", f"60:{d / 'run-60kmh.csv'}",
                                           "--json").stdout)
    (d / "impact.json").write_text(cli.run("impact", "truck-trailer-9dof", "--road", "iso8608:C", "--length", 600,
                                           "--speed", 70, "--quiet", "--json", "--distributions").stdout)
    return d


def test_every_new_kind_writes_its_figure(cli, files, tmp_path):
    cases = [(["sweep.json"], []), (["sweep.json"], ["--by", "ks"]), (["speeds.json"], []),
             (["impact.json"], ["--kind", "seat-octaves"]), (["impact.json"], ["--kind", "seat-psd"]),
             (["impact.json"], ["--kind", "tire-loads"]), (["impact.json"], ["--kind", "worst-segment"]),
             (["impact.json"], ["--kind", "road-psd"]),
             (["run-40kmh.csv", "run-60kmh.csv"], ["--kind", "psd", "--channels", "body.az", "--band", "0.5:20"]),
             (["run-40kmh.csv", "run-60kmh.csv"], ["--kind", "time", "--channels", "body.az", "--xlim", "1:3"]),
             (["run-40kmh.csv", "run-60kmh.csv"], ["--kind", "third-octave", "--channels", "body.az"])]
    for i, (inputs, extra) in enumerate(cases):
        out = tmp_path / f"f{i}.png"
        p = cli.run("plot", *[files / f for f in inputs], "-o", out, *extra, check=False)
        assert p.returncode == 0, (inputs, extra, p.stderr)
        assert out.stat().st_size > 5000, (inputs, extra)


def test_measured_points_are_the_measured_rms(files):
    d = json.loads((files / "speeds.json").read_text())
    fig = rp.channel_rms_vs_speed(d, ["body.az"])
    (m,) = [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == "measured:body.az"]
    want = {r["speed_kmh"]: r["measured"][0]["channels"]["body.az"]["rms"] for r in d["results"] if "measured" in r}
    assert dict(zip(m.get_xdata(), m.get_ydata())) == pytest.approx(want)
    (s,) = [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == "simulated:body.az"]
    assert list(s.get_xdata()) == pytest.approx([20, 40, 60])
    assert "(m/s²)" in fig.axes[0].get_ylabel() and "(km/h)" in fig.axes[-1].get_xlabel()


def test_legends_name_what_differs(files):
    from roughride._plot_cli import _input_labels

    assert _input_labels([str(files / "run-40kmh.csv"), str(files / "run-60kmh.csv")], None) == ["40kmh", "60kmh"]
    assert _input_labels(["a.csv", "b.csv"], "empty,loaded") == ["empty", "loaded"]


def test_bad_options_exit_2_writing_nothing(cli, files, tmp_path):
    out = tmp_path / "x.png"
    for extra in (["--labels", "one"], ["--xlim", "5:1"]):
        p = cli.run("plot", files / "run-40kmh.csv", files / "run-60kmh.csv", "--kind", "psd", "-o", out, *extra,
                    check=False)
        assert p.returncode == 2 and not out.exists(), p.stderr
    p = cli.run("plot", files / "sweep.json", "--kind", "sweep", "--by", "nothing", "-o", out, check=False)
    assert p.returncode == 2 and "no group 'nothing'" in p.stderr
    h = cli.run("plot", "--help")
    assert h.stdout.startswith("usage: roughride plot") and "--labels" in h.stdout
