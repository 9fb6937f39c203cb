"""roughride.plot: every figure renders (a PNG that is not blank, an SVG with
paths) and draws the library's numbers (read back from the artists); the
command line writes figures from the CLI's own output files and refuses bad
input with status 2, writing nothing."""

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.image import imread  # noqa: E402

import roughride  # noqa: E402
import roughride.plot as rp  # noqa: E402
import roughride._plot_cli as plot_cli  # noqa: E402

HAS_BANDS = hasattr(roughride, "third_octave") and hasattr(roughride, "iso2631_1978")
HAS_SWEEP = hasattr(roughride, "sweep")
HAS_COHERENCE = hasattr(roughride, "track_coherence")
HAS_SKETCH = hasattr(roughride.Model, "sketch")
needs_bands = pytest.mark.skipif(not HAS_BANDS, reason="roughride.third_octave / iso2631_1978 not bound yet")
needs_sweep = pytest.mark.skipif(not HAS_SWEEP, reason="roughride.sweep not bound yet")
needs_coherence = pytest.mark.skipif(not HAS_COHERENCE, reason="roughride.track_coherence not bound yet")
needs_sketch = pytest.mark.skipif(not HAS_SKETCH, reason="Model.sketch not bound yet")


# ----------------------------------------------------------------------------- helpers

def rendered(fig, tmp_path, name):
    """Saves fig as PNG and SVG; asserts the PNG is not blank and the SVG is XML with paths."""
    png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
    rp.save(fig, png)
    rp.save(fig, svg)
    img = imread(str(png))
    rgb = img[..., :3]
    non_white = np.mean(np.any(rgb < 0.95, axis=-1))
    assert 0.02 < non_white < 0.9, f"{name}: {non_white:.3f} of the pixels are not white"
    assert rgb.std() > 0.05
    root = ET.parse(svg).getroot()
    paths = root.findall(".//{http://www.w3.org/2000/svg}path")
    assert len(paths) > 10, f"{name}: only {len(paths)} paths in the SVG"
    assert not [p for p in os.listdir(tmp_path) if ".tmp" in p], "a temporary file was left behind"
    return img


def by_gid(fig, gid):
    out = [a for ax in fig.axes for a in [*ax.lines, *ax.patches, *ax.collections] if a.get_gid() == gid]
    assert out, f"no artist {gid!r}"
    return out


def line(fig, gid):
    (ln,) = by_gid(fig, gid)
    return np.asarray(ln.get_xdata(), dtype=float), np.asarray(ln.get_ydata(), dtype=float)


# ----------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def quarter():
    return roughride.load_model("quarter-car")


@pytest.fixture(scope="module")
def road():
    return roughride.generate("iso8608:C", length=150, seed=3)


@pytest.fixture(scope="module")
def run(quarter, road):
    return roughride.simulate(quarter, road, 60, length=120)


@pytest.fixture(scope="module")
def spectrum():
    m = roughride.load_model("truck-trailer-9dof")
    return roughride.spectral(m, "powerlaw:class=B", 70, points=400)


@pytest.fixture(scope="module")
def files(tmp_path_factory, cli):
    """CLI outputs to draw from: simulate CSV, impact and sweep JSON, a two-track road and its coherence CSV,
    FRF and spectral PSD CSVs."""
    d = tmp_path_factory.mktemp("cli")
    cli.run("road", "generate", "--psd", "iso8608:C", "--length", 200, "--seed", 4, "--tracks", 2,
            "--coherence", "paper-fit", "-o", d / "two.csv")
    cli.run("road", "generate", "--psd", "iso8608:C", "--length", 150, "--seed", 3, "-o", d / "road.csv")
    cli.run("simulate", "quarter-car", "--road", d / "road.csv", "--length", 120, "--speed", 60, "-o", d / "run.csv")
    cli.run("road", "coherence", d / "two.csv", "--target", "paper-fit", "-o", d / "coh.csv")
    cli.run("road", "analyze", d / "road.csv", "-o", d / "gd.csv")
    cli.run("frf", "quarter-car", "--input", "tire", "--channel", "body.az", "--points", 200, "-o", d / "frf.csv")
    cli.run("spectral", "truck-trailer-9dof", "--road-psd", "powerlaw:class=B", "--speed", "40,70", "--points", 200,
            "-o", d / "spec.csv")
    (d / "impact.json").write_text(cli.run("impact", "quarter-car", "--road", "iso8608:C", "--length", 400,
                                           "--speed", 60, "--segment", 100, "--json").stdout)
    (d / "sweep.json").write_text(cli.run("sweep", "quarter-car", "--road", "iso8608:C", "--length", 200,
                                          "--speed", 60, "--speeds", "80,40", "--vary", "ks=-20%", "--json").stdout)
    return d


# ----------------------------------------------------------------------------- 1. time history

def test_time_history_draws_the_run_and_the_road_under_it(run, road, tmp_path):
    fig = rp.time_history(run, ["body.az", "susp.travel"], road, title="quarter car")
    rendered(fig, tmp_path, "time")
    axs = fig.axes
    assert len(axs) == 3
    assert "(m/s²)" in axs[0].get_ylabel() and "(m)" in axs[1].get_ylabel()
    assert "(mm)" in axs[2].get_ylabel() and "(s)" in axs[2].get_xlabel()
    x, y = line(fig, "channel:body.az")
    np.testing.assert_array_equal(x, run.t)
    np.testing.assert_array_equal(y, run["body.az"])
    # The road panel covers the run: its abscissa spans the run's time, the elevations are the profile's (mm).
    xt, zr = line(fig, "road:z")
    step = road.dx / (run.speed_kmh / 3.6)          # s between profile samples
    assert xt[0] >= run.t[0] and xt[-1] <= run.t[-1]
    assert xt[0] - run.t[0] <= step and run.t[-1] - xt[-1] <= step
    assert axs[2].get_xlim() == pytest.approx((run.t[0], run.t[-1]))
    inside = (road.x >= run.x.min()) & (road.x <= run.x.max())
    # Detrended: the profile less its least-squares line over the stretch drawn (no mean, no slope left).
    z = road["z"][inside]
    np.testing.assert_allclose(zr, (z - np.polyval(np.polyfit(road.x[inside], z, 1), road.x[inside])) * 1e3)
    assert abs(np.mean(zr)) < 1e-9 and "detrended" in axs[2].get_ylabel()
    np.testing.assert_allclose(xt, np.interp(road.x[inside], run.x, run.t))
    # As measured, on request.
    raw = rp.time_history(run, ["body.az"], road, detrend_road=False)
    np.testing.assert_allclose(line(raw, "road:z")[1], z * 1e3)


def test_time_history_against_distance_and_a_mapping(run, road, tmp_path):
    data = {"t": run.t, "x": run.x, "a": run["body.az"], "units": {"a": "m/s^2"}}
    fig = rp.time_history(data, road=road, against="x")
    x, _ = line(fig, "channel:a")
    np.testing.assert_array_equal(x, run.x)
    xr, _ = line(fig, "road:z")
    assert xr[0] >= run.x[0] - 1e-9 and xr[-1] <= run.x[-1] + 1e-9
    assert "distance x (m)" in fig.axes[-1].get_xlabel()
    with pytest.raises(ValueError, match="no channel 'nope'"):
        rp.time_history(run, ["nope"])


# ----------------------------------------------------------------------------- 2. profile PSD

def test_profile_psd_over_the_iso8608_classes(road, tmp_path):
    fig = rp.profile_psd(road, title="class C")
    rendered(fig, tmp_path, "profile")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert "cycles/m" in ax.get_xlabel() and "m³" in ax.get_ylabel()
    z = road["z"] - np.polyval(np.polyfit(road.x, road["z"], 1), road.x)     # about the least-squares line
    p = roughride.psd(z, 1 / road.dx)
    n, g = line(fig, "psd:z")
    keep = p["frequency_hz"] > 0
    np.testing.assert_array_equal(n, p["frequency_hz"][keep])
    np.testing.assert_allclose(g, p["psd"][keep], rtol=1e-9)
    raw = roughride.psd(road["z"], 1 / road.dx, 512)
    _, g = line(rp.profile_psd(road, segment=512, detrend=False), "psd:z")
    np.testing.assert_array_equal(g, raw["psd"][raw["frequency_hz"] > 0])
    for c in "ABCDEFGH":
        by_gid(fig, f"iso8608:{c}")
    iso = roughride.analyze(road)["tracks"]["z"]["iso8608"]
    assert iso["class"] == "C"
    nc, gc = line(fig, "class:z")
    np.testing.assert_allclose(gc, iso["gd_n0"] * (nc / 0.1) ** -2, rtol=1e-12)
    assert nc[0] == pytest.approx(iso["band"][0]) and nc[-1] == pytest.approx(iso["band"][1])


# ----------------------------------------------------------------------------- 3. PSDs

def test_acceleration_psd_of_a_spectral_result_and_a_run(spectrum, run, tmp_path):
    fig = rp.acceleration_psd(spectrum, ["seat.az"])
    rendered(fig, tmp_path, "psd")
    f, p = line(fig, "psd:seat.az")
    np.testing.assert_array_equal(f, spectrum["frequency_hz"])
    np.testing.assert_array_equal(p, spectrum["channels"]["seat.az"]["psd"])
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert "(m/s²)²/Hz" in ax.get_ylabel() and "(Hz)" in ax.get_xlabel()

    fig = rp.acceleration_psd(run)        # default: the accelerations, Welch by roughride.psd
    w = roughride.psd(run["wheel.az"], 1000.0)
    f, p = line(fig, "psd:wheel.az")
    keep = (w["frequency_hz"] > 0) & (w["psd"] > 0)
    np.testing.assert_allclose(f, w["frequency_hz"][keep], rtol=1e-12)
    np.testing.assert_allclose(p, w["psd"][keep], rtol=1e-12)
    by_gid(fig, "psd:body.az")
    assert not [a for a in fig.axes[0].lines if a.get_gid() == "psd:susp.travel"]
    # Two units: two panels.
    fig = rp.acceleration_psd(run, ["body.az", "susp.travel"])
    assert len(fig.axes) == 2 and "m²/Hz" in fig.axes[1].get_ylabel()


# ----------------------------------------------------------------------------- 4. one-third octaves

@needs_bands
def test_third_octave_bars_and_the_1978_boundaries(spectrum, run, tmp_path):
    fig = rp.third_octave(spectrum, exposures=(1, 8))
    rendered(fig, tmp_path, "third-octave")
    f, p = spectrum["frequency_hz"], spectrum["channels"]["seat.az"]["psd"]
    bands = roughride.third_octave(f, p)
    bars = by_gid(fig, "bands")
    np.testing.assert_allclose([b.get_height() for b in bars], bands["rms"], rtol=1e-12)
    np.testing.assert_allclose([b.get_x() for b in bars], bands["lower_hz"], rtol=1e-12)
    for kind in ("reduced_comfort", "fatigue_decreased_proficiency", "exposure_limit"):
        for e in (1, 8):
            b = roughride.iso2631_1978(exposure_h=e, kind=kind)
            x, y = line(fig, f"iso2631_1978:{kind}:{e}")
            np.testing.assert_array_equal(x, b["nominal_hz"])
            np.testing.assert_array_equal(y, b["rms"])
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log" and "(m/s²)" in ax.get_ylabel()
    # From a signal: the Welch PSD of the channel.
    fig = rp.third_octave(run, "body.az", exposures=(2.5,), kinds=("exposure_limit",))
    w = roughride.psd(run["body.az"], 1000.0)
    bands = roughride.third_octave(w["frequency_hz"], w["psd"])
    np.testing.assert_allclose([b.get_height() for b in by_gid(fig, "bands")], bands["rms"], rtol=1e-12)
    line(fig, "iso2631_1978:exposure_limit:2.5")


# ----------------------------------------------------------------------------- 5. FRF

def test_frf_magnitude_and_phase(quarter, tmp_path):
    h = roughride.frf(quarter, "body.az", "tire", points=300)
    fig = rp.frf(h, title="body per metre of road")
    rendered(fig, tmp_path, "frf")
    assert len(fig.axes) == 2
    f, mag = line(fig, "magnitude:body.az at tire")
    np.testing.assert_array_equal(f, h["frequency_hz"])
    np.testing.assert_array_equal(mag, h["magnitude"])
    _, ph = line(fig, "phase:body.az at tire")
    np.testing.assert_array_equal(ph, h["phase_deg"])
    assert "m/s²/m" in fig.axes[0].get_ylabel() and "(°)" in fig.axes[1].get_ylabel()
    assert fig.axes[0].get_yscale() == "log" and fig.axes[1].get_xscale() == "log"
    g = roughride.frf(quarter, "susp.travel", "tire", points=100)
    fig = rp.frf({"body": h, "travel": g}, phase=False)
    assert len(fig.axes) == 1 and len(fig.axes[0].lines) == 2


# ----------------------------------------------------------------------------- 6. densities

def test_densities_share_their_bins_and_integrate_to_one(run, tmp_path):
    a, b = run["body.az"], 0.3 * run["wheel.az"] + 1
    fig = rp.densities({"body": a, "wheel": b}, bins=40, xlabel="acceleration (m/s²)")
    rendered(fig, tmp_path, "densities")
    steps = {g: by_gid(fig, f"density:{g}")[0].get_data() for g in ("body", "wheel")}
    edges = np.histogram_bin_edges(np.concatenate([a, b]), bins=40)
    for g, (values, e, _) in steps.items():
        np.testing.assert_array_equal(e, edges)
        assert np.sum(values * np.diff(e)) == pytest.approx(1.0, rel=1e-12)
    st = roughride.stats(a)
    x, y = line(fig, "gaussian:body")
    assert y.max() == pytest.approx(1 / (st["std"] * np.sqrt(2 * np.pi)), rel=1e-3)
    assert x[np.argmax(y)] == pytest.approx(st["mean"], abs=np.ptp(edges) / 300)
    assert "1/(m/s²)" in fig.axes[0].get_ylabel()
    fig = rp.densities({"body": a, "wheel": b}, bins=20, range=(-2, 2), gaussian=False)
    for g in ("body", "wheel"):
        values, e, _ = by_gid(fig, f"density:{g}")[0].get_data()
        np.testing.assert_allclose(e, np.linspace(-2, 2, 21))
        assert np.sum(values * np.diff(e)) == pytest.approx(1.0, rel=1e-12)
    assert not [ln for ln in fig.axes[0].lines if str(ln.get_gid()).startswith("gaussian")]


# ----------------------------------------------------------------------------- 7. against speed

def test_rms_vs_speed_of_a_sweep(files, tmp_path):
    sweep = json.loads((files / "sweep.json").read_text())
    fig = rp.rms_vs_speed(sweep, ("aw_z", "dlc", "energy_per_km_J"))
    rendered(fig, tmp_path, "speed")
    speed_only = sorted((r for r in sweep["results"] if r["case"] == "nominal" or r["case"].startswith("speed=")),
                        key=lambda r: r["speed_kmh"])
    assert len(speed_only) == 3 and len(sweep["results"]) == 4
    for name in ("aw_z", "dlc", "energy_per_km_J"):
        x, y = line(fig, f"figure:{name}")
        np.testing.assert_allclose(x, [40, 60, 80])
        np.testing.assert_array_equal(y, [r["figures"][name] for r in speed_only])
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "(m/s²)" in labels[0] and "(–)" in labels[1] and "(J/km)" in labels[2]
    assert "km/h" in fig.axes[-1].get_xlabel()
    with pytest.raises(ValueError, match="no figure 'nope'"):
        rp.rms_vs_speed(sweep, ("nope",))


@needs_sweep
def test_rms_vs_speed_of_the_python_sweep(quarter, tmp_path):
    s = roughride.sweep(quarter, "iso8608:C", 50, speeds=(30, 70), length=150)
    fig = rp.rms_vs_speed(s, ("aw_z",))
    x, y = line(fig, "figure:aw_z")
    np.testing.assert_allclose(x, [30, 50, 70])
    rendered(fig, tmp_path, "py-speed")


# ----------------------------------------------------------------------------- 8. impact segments

def test_impact_segments_steps_are_the_reports(quarter, tmp_path):
    rep = roughride.impact(quarter, "iso8608:C", 60, length=500, segment=100)
    fig = rp.impact_segments(rep)
    rendered(fig, tmp_path, "segments")
    segs = rep["segments"]
    edges = [segs[0]["start_m"]] + [s["end_m"] for s in segs]
    for gid, values, total in (
            ("segments:iri:z", [s["iri"]["z"] for s in segs], rep["total"]["iri"]["z"]),
            ("segments:aw", [s["seat"]["aw"] for s in segs], rep["total"]["seat"]["aw"]),
            ("segments:dlc", [s["safety"]["dlc"] for s in segs], rep["total"]["safety"]["dlc"]),
            ("segments:road_damage_factor", [s["road_damage_factor"] for s in segs],
             rep["total"]["road_damage_factor"]),
            ("segments:energy_per_km_J", [s["energy_per_km_J"] for s in segs], rep["total"]["energy_per_km_J"])):
        v, e, _ = by_gid(fig, gid)[0].get_data()
        np.testing.assert_array_equal(v, values)
        np.testing.assert_array_equal(e, edges)
        _, t = line(fig, gid.replace("segments:", "total:"))
        assert t[0] == total
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "(m/km)" in labels[0] and "(m/s²)" in labels[1] and "(J/km)" in labels[4]
    assert fig.axes[-1].get_xlabel() == "distance (m)"
    with pytest.raises(ValueError, match="no measure"):
        rp.impact_segments(rep, ("nope",))


# ----------------------------------------------------------------------------- 9. coherence

def test_coherence_of_the_cli_csv(files, cli, tmp_path):
    names, rows = cli.csv(files / "coh.csv")
    assert names == ["n", "coherence", "target"]
    fig = rp.coherence({"n": rows[:, 0], "coherence": rows[:, 1], "target": rows[:, 2]}, "paper-fit")
    rendered(fig, tmp_path, "coherence")
    n, g = line(fig, "coherence")
    np.testing.assert_array_equal(n, rows[:, 0])
    np.testing.assert_array_equal(g, rows[:, 1])
    _, t = line(fig, "target")
    np.testing.assert_array_equal(t, rows[:, 2])
    assert fig.axes[0].get_xscale() == "log" and "cycles/m" in fig.axes[0].get_xlabel()


@needs_coherence
def test_coherence_of_a_road():
    two = roughride.generate("iso8608:C", length=200, seed=4, tracks=2, coherence="paper-fit")
    c = roughride.track_coherence(two, target="paper-fit")
    fig = rp.coherence(two, "paper-fit")
    n, g = line(fig, "coherence")
    keep = np.asarray(c["n"]) > 0
    np.testing.assert_array_equal(g, np.asarray(c["coherence"])[keep])
    _, t = line(fig, "target")
    np.testing.assert_array_equal(t, np.asarray(c["target"])[keep])


# ----------------------------------------------------------------------------- 10. mode shapes

class _Mode:
    def __init__(self, index, hz, zeta, dominant, shape):
        self.index, self.undamped_hz, self.damped_hz = index, hz, hz
        self.damping_ratio, self.dominant, self.shape = zeta, dominant, np.asarray(shape, dtype=float)


class _Sketched:
    """A two-body pitch-plane model's sketch: a body on two wheels (q = body z, body pitch, wheel1 z, wheel2 z)."""
    name = "stub"
    sketch = {
        "points": ["body.cg", "front", "rear", "wheel1.cg", "wheel2.cg", "tire:t1", "tire:t2"],
        "body": [0, 0, 0, 1, 2, 1, 2],
        "body_names": ["body", "wheel1", "wheel2"],
        "position": np.array([[0, 0, 1.0], [1.5, 0, 1.0], [-1.5, 0, 1.0], [1.5, 0, 0.3], [-1.5, 0, 0.3],
                              [1.5, 0, 0.3], [-1.5, 0, 0.3]]),
        "vertical": np.array([[1, 0, 0, 0], [1, -1.5, 0, 0], [1, 1.5, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1],
                              [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float),
        "longitudinal": np.array([[0, 1.0, 0, 0], [0, 1.0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0],
                                  [0, 0, 0, 0], [0, 0, 0, 0]]),
        "tires": ["t1", "t2"],
    }


def test_mode_shapes_draw_the_sketch_displaced(tmp_path):
    modes = [_Mode(1, 1.2, 0.3, "body.z", [1, 0, 0.1, 0.1]), _Mode(2, 1.6, 0.25, "body.pitch", [0, 0.2, 0, 0]),
             _Mode(3, 11.0, 0.1, "wheel1.z", [0, 0, 1, 0])]
    fig = rp.mode_shapes(_Sketched(), modes, scale=0.2)
    rendered(fig, tmp_path, "modes-stub")
    sk = _Sketched.sketch
    for m in modes:
        dz = sk["vertical"] @ m.shape
        dx = sk["longitudinal"] @ m.shape
        s = 0.2 / np.max(np.abs(np.concatenate([dz, dx])))
        x, z = line(fig, f"mode{m.index}:body")
        order = [2, 0, 1]                      # body points sorted by x: rear, cg, front
        np.testing.assert_allclose(x, sk["position"][order, 0] + s * dx[order])
        np.testing.assert_allclose(z, sk["position"][order, 2] + s * dz[order])
        assert max(abs(np.concatenate([s * dz, s * dx]))) == pytest.approx(0.2)
    rx, rz = by_gid(fig, "rest:body")[0].get_data()
    np.testing.assert_allclose(rx, [-1.5, 0, 1.5])
    assert fig.axes[0].get_title().startswith("mode 1: 1.20 Hz, ζ = 0.30, body.z")
    assert len(by_gid(fig, "tyre:t1")) == 3
    assert "(m)" in fig.axes[0].get_ylabel()


@needs_sketch
def test_mode_shapes_of_the_truck(tmp_path):
    m = roughride.load_model("truck-trailer-9dof")
    fig = rp.mode_shapes(m, count=4)
    rendered(fig, tmp_path, "modes")
    modes = roughride.modes(m)
    assert fig.axes[0].get_title().startswith(f"mode 1: {modes[0].undamped_hz:.2f} Hz")
    sk = m.sketch
    b = sk["body_names"][0]
    idx = [i for i, bb in enumerate(sk["body"]) if bb == 0]
    x, _ = by_gid(fig, f"rest:{b}")[0].get_data()
    np.testing.assert_allclose(np.sort(np.asarray(sk["position"])[idx, 0]), x)


# ----------------------------------------------------------------------------- save

def test_save_refuses_an_unknown_suffix(run, tmp_path):
    fig = rp.densities({"a": run["body.az"]})
    with pytest.raises(ValueError, match="unknown figure format"):
        rp.save(fig, tmp_path / "x.pdf")
    assert os.listdir(tmp_path) == []
    out = tmp_path / "x.png"
    out.write_text("old")
    rp.save(fig, out, dpi=50)
    assert imread(str(out)).shape[1] == 325       # 6.5 in at 50 dpi, replaced whole
    assert sorted(os.listdir(tmp_path)) == ["x.png"]


# ----------------------------------------------------------------------------- command line

def test_cli_writes_figures_from_cli_outputs(files, tmp_path, capsys):
    f = str(files)
    cases = [
        (["--kind", "time", f"{f}/run.csv", "--road", f"{f}/road.csv", "--channels", "body.az,susp.travel"],
         "time.png"),
        (["--kind", "psd", f"{f}/run.csv", "--model", "quarter-car"], "psd.svg"),
        (["--kind", "density", f"{f}/run.csv", f"{f}/run.csv", "--channels", "body.az", "--bins", "30",
          "--range", "-3:3"], "density.png"),
        ([f"{f}/impact.json", "--figures", "aw,dlc"], "segments.png"),          # inferred: segments
        ([f"{f}/sweep.json"], "speed.png"),                                     # inferred: speed
        ([f"{f}/coh.csv"], "coh.png"),                                          # inferred: coherence
        ([f"{f}/frf.csv"], "frf.png"),                                          # inferred: frf
        ([f"{f}/two.csv", "--title", "two tracks"], "profile.png"),            # inferred: profile-psd
        (["--kind", "psd", f"{f}/spec.csv", "--channels", "seat.az"], "spec.png"),  # spectral -o: f,CH@RUN
        ([f"{f}/gd.csv"], "gd.png"),                                            # road analyze -o: n,gd
    ]
    if HAS_BANDS:
        cases.append((["--kind", "third-octave", f"{f}/run.csv", "--exposure", "1,8h"], "third.png"))
    if HAS_COHERENCE:
        cases.append((["--kind", "coherence", f"{f}/two.csv", "--target", "paper-fit"], "coh2.png"))
    if HAS_SKETCH:
        cases.append((["truck-trailer-9dof", "--count", "2"], "modes.png"))
    for args, out in cases:
        target = tmp_path / out
        assert rp.main([*args, "-o", str(target)]) == 0, capsys.readouterr().err
        assert target.stat().st_size > 5000, out
    err = capsys.readouterr().err
    assert "wrote" in err


def test_cli_psd_of_the_spectral_csv(files, cli, tmp_path, monkeypatch):
    seen = {}
    real = rp.acceleration_psd

    def spy(data, channels=None, **kw):
        fig = real(data, channels, **kw)
        seen["fig"] = fig
        return fig

    monkeypatch.setattr(plot_cli, "acceleration_psd", spy)  # the command line draws with it
    assert rp.main(["--kind", "psd", str(files / "spec.csv"), "--channels", "seat.az",
                    "-o", str(tmp_path / "s.png")]) == 0
    names, rows = cli.csv(files / "spec.csv")
    for run in ("40kmh", "70kmh"):
        f, p = line(seen["fig"], f"psd:seat.az@{run}")
        np.testing.assert_array_equal(f, rows[:, 0])
        np.testing.assert_array_equal(p, rows[:, names.index(f"seat.az@{run}")])
    assert "(m/s²)²/Hz" in seen["fig"].axes[0].get_ylabel()


def test_profile_psd_of_the_analysis_csv(files, cli):
    names, rows = cli.csv(files / "gd.csv")
    assert names == ["n", "gd"]
    fig = rp.profile_psd({"n": rows[:, 0], "gd": rows[:, 1]})
    n, g = line(fig, "psd:PSD")
    np.testing.assert_array_equal(n, rows[:, 0])
    np.testing.assert_array_equal(g, rows[:, 1])


def test_cli_time_panel_uses_the_model_units(files, tmp_path, monkeypatch):
    seen = {}
    real = rp.time_history

    def spy(result, *a, **kw):
        seen["units"] = result["units"]
        return real(result, *a, **kw)

    monkeypatch.setattr(plot_cli, "time_history", spy)  # the command line draws with it
    assert rp.main(["--kind", "time", str(files / "run.csv"), "--model", "quarter-car", "-o",
                    str(tmp_path / "t.png")]) == 0
    assert seen["units"]["tire.force"] == "N" and seen["units"]["body.az"] == "m/s^2"


def test_cli_refuses_bad_input_and_writes_nothing(files, tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    lines = (files / "run.csv").read_text().splitlines()[:50]
    cells = lines[7].split(",")
    cells[1] = "x?"                                  # line 8: a word in field x
    lines[7] = ",".join(cells)
    bad.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.png"

    assert rp.main(["--kind", "time", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:8" in err and "field x" in err

    short = tmp_path / "short.csv"
    short.write_text("t,x,a\n0,0,1\n0.1,0.1\n")
    assert rp.main(["--kind", "psd", str(short), "-o", str(out)]) == 2
    assert f"{short}:3" in capsys.readouterr().err

    assert rp.main(["--kind", "psd", str(files / "run.csv"), "--channels", "nope", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "run.csv" in err and "no channel 'nope'" in err

    assert rp.main([str(files / "run.csv"), "-o", str(out)]) == 2             # a time series: which kind?
    err = capsys.readouterr().err
    assert "run.csv" in err and all(k in err for k in ("time", "psd", "third-octave", "density"))

    if HAS_BANDS:
        assert rp.main(["--kind", "third-octave", str(files / "run.csv"), "--exposure", "30", "-o", str(out)]) == 2
        assert "exposure" in capsys.readouterr().err

    assert rp.main([str(tmp_path / "missing.json"), "-o", str(out)]) == 2
    assert "missing.json" in capsys.readouterr().err

    broken = tmp_path / "broken.json"
    broken.write_text('{"segments": [')
    assert rp.main(["--kind", "segments", str(broken), "-o", str(out)]) == 2
    assert "broken.json:1" in capsys.readouterr().err

    assert rp.main(["--kind", "nope", str(bad), "-o", str(out)]) == 2          # argparse: invalid choice
    assert "invalid choice" in capsys.readouterr().err
    assert rp.main([str(files / "sweep.json"), "-o", str(tmp_path / "out.pdf")]) == 2
    assert "out.pdf" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["bad.csv", "broken.json", "short.csv"]


def test_cli_without_matplotlib_says_what_to_install(files, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert rp.main([str(files / "sweep.json"), "-o", str(tmp_path / "s.png")]) == 1
    assert "apt-get install python3-matplotlib" in capsys.readouterr().err
    assert not os.listdir(tmp_path)


def test_module_help():
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.run([sys.executable, "-m", "roughride.plot", "--help"], capture_output=True, text=True, env=env)
    assert p.returncode == 0
    for k in ("--kind", "third-octave", "profile-psd", "coherence", "--exposure", "--range"):
        assert k in p.stdout


def test_figures_draw_in_threads(run, tmp_path):
    """No pyplot state: figures made and saved concurrently come out whole and identical."""
    from concurrent.futures import ThreadPoolExecutor

    def draw(i):
        fig = rp.densities({"body": run["body.az"], "wheel": run["wheel.az"]}, bins=30)
        return rp.save(fig, tmp_path / f"d{i}.png")

    with ThreadPoolExecutor(4) as pool:
        paths = list(pool.map(draw, range(4)))
    images = [imread(p) for p in paths]
    for img in images[1:]:
        np.testing.assert_array_equal(img, images[0])


# ----------------------------------------------------------------------------- units on every axis

def test_every_figure_kind_names_its_units(quarter, run, road, spectrum, files):
    """Each labelled axis of each kind names its quantity and a unit in parentheses (– for a ratio)."""
    import json
    import re

    sweep = json.loads((files / "sweep.json").read_text())
    impact = json.loads((files / "impact.json").read_text())
    two = roughride.generate("iso8608:C", length=200, seed=4, tracks=2, coherence="paper-fit")
    figures = {
        "time": rp.time_history(run, ["body.az", "susp.travel"], road),
        "profile-psd": rp.profile_psd(road),
        "psd": rp.acceleration_psd(spectrum, ["seat.az"]),
        "third-octave": rp.third_octave(spectrum, "seat.az"),
        "frf": rp.frf(roughride.frf(quarter, "body.az", "tire", points=100)),
        "density": rp.densities({"60 km/h": run["body.az"]}, xlabel="body.az (m/s²)"),
        "speed": rp.rms_vs_speed(sweep, ["aw_z", "dlc"]),
        "sweep": rp.sweep_figures(sweep, "speed"),
        "segments": rp.impact_segments(impact),
        "coherence": rp.coherence(two, "paper-fit"),
        "modes": rp.mode_shapes(quarter, count=2),
    }
    for kind, fig in figures.items():
        labels = [lab for ax in fig.axes if ax.get_visible() for lab in (ax.get_xlabel(), ax.get_ylabel()) if lab]
        assert labels, kind
        for label in labels:
            assert re.search(r"\([^()]*[A-Za-z–%$²³°][^()]*\)", label), (kind, label)
