"""Several runs on one figure (roughride.plot.time_history, acceleration_psd,
third_octave with lists of runs): one colour per channel and a line style
per run, legends naming what differs ("60 km/h"), each curve read back
equal to the library's own numbers for its run; axis control (band,
linear axes); a CDF beside the PDF."""

import math

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import roughride  # noqa: E402
import roughride.plot as rp  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    m = roughride.load_model("quarter-car")
    road = roughride.generate("iso8608:C", length=200, seed=8)
    return [roughride.simulate(m, road, v, channels=["body.az", "wheel.az"]) for v in (60, 80)]


def lines(fig, prefix):
    return {ln.get_gid(): ln for ax in fig.axes for ln in ax.lines if str(ln.get_gid()).startswith(prefix)}


def test_time_overlay_names_the_speeds(runs):
    fig = rp.time_history(runs, ["body.az", "wheel.az"])
    drawn = lines(fig, "channel:")
    assert set(drawn) == {"channel:body.az:60 km/h", "channel:body.az:80 km/h", "channel:wheel.az:60 km/h",
                          "channel:wheel.az:80 km/h"}
    a, b = drawn["channel:body.az:60 km/h"], drawn["channel:body.az:80 km/h"]
    assert a.get_color() == b.get_color() and a.get_linestyle() != b.get_linestyle()
    assert drawn["channel:wheel.az:60 km/h"].get_color() != a.get_color()
    assert np.array_equal(b.get_ydata(), runs[1]["body.az"])
    assert a.get_label() == "60 km/h"


def test_a_run_gets_a_title_from_its_inputs(runs):
    fig = rp.time_history(runs[0], ["body.az"])
    assert fig._suptitle.get_text() == "quarter-car at 60 km/h"


def test_psd_overlay_is_each_runs_welch(runs):
    fig = rp.acceleration_psd(runs, ["body.az"], labels=["empty", "loaded"], band=(0.5, 20), yscale="linear",
                              segment=1024)
    drawn = lines(fig, "psd:")
    assert set(drawn) == {"psd:body.az, empty", "psd:body.az, loaded"}
    p = roughride.psd(np.ascontiguousarray(runs[1]["body.az"]), 1000.0, 1024)
    f = np.asarray(p["frequency_hz"])
    assert np.allclose(drawn["psd:body.az, loaded"].get_ydata(), np.asarray(p["psd"])[f > 0])
    ax = fig.axes[0]
    assert ax.get_xlim() == (0.5, 20) and ax.get_yscale() == "linear" and ax.get_xscale() == "log"
    assert "(m/s²)²/Hz" in ax.get_ylabel()
    with pytest.raises(ValueError, match="1 labels for 2 runs"):
        rp.acceleration_psd(runs, ["body.az"], labels=["one"])


def test_third_octave_overlay(runs):
    fig = rp.third_octave(runs, "body.az", exposures=(8,))
    for run, label in zip(runs, ("60 km/h", "80 km/h")):
        (st,) = [a for ax in fig.axes for a in ax.patches if a.get_gid() == f"bands:{label}"]
        p = roughride.psd(np.ascontiguousarray(run["body.az"]), 1000.0)
        bands = roughride.third_octave(np.asarray(p["frequency_hz"]), np.asarray(p["psd"]))
        assert np.allclose(st.get_data().values, bands["rms"])


def test_a_cdf_beside_the_pdf(runs):
    fig = rp.densities({"60 km/h": runs[0]["body.az"], "80 km/h": runs[1]["body.az"]},
                       xlabel="body acceleration (m/s²)")
    assert len(fig.axes) == 2
    cdf = lines(fig, "cdf:")["cdf:80 km/h"]
    y = np.asarray(cdf.get_ydata())
    assert y[-1] == 1.0 and np.all(np.diff(y) >= 0)
    # The empirical CDF at the median is one half.
    x = np.asarray(cdf.get_xdata())
    assert y[np.searchsorted(x, np.median(runs[1]["body.az"]))] == pytest.approx(0.5, abs=1e-3)
    g = lines(fig, "gaussian_cdf:")["gaussian_cdf:80 km/h"]
    mu = float(np.mean(runs[1]["body.az"]))
    assert np.interp(mu, g.get_xdata(), g.get_ydata()) == pytest.approx(0.5, abs=0.01)
    assert "(–)" in fig.axes[1].get_ylabel() and "(m/s²)" in fig.axes[1].get_xlabel()
    assert math.isclose(fig.axes[1].get_ylim()[1], 1.0)
