"""The impact report's figures (roughride.plot.seat_third_octaves, seat_psds,
tire_load_distribution, worst_segment, profile_psd of its road) draw the
library's distributions, read back from the artists and checked against
the report's own figures computed apart (the bands' powers sum to the seat's
variance, the weighted PSD's area is a_w², the load densities integrate to
one about P/P_static = 1), and every axis names its quantity and unit."""

import re

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import roughride  # noqa: E402
import roughride.plot as rp  # noqa: E402
import roughride.report as report  # noqa: E402


def by_gid(fig, gid):
    out = [a for ax in fig.axes for a in [*ax.lines, *ax.patches, *ax.collections] if a.get_gid() == gid]
    assert out, f"no artist {gid!r}"
    return out


def assert_units(fig):
    """Every labelled axis names a unit in parentheses (– for a ratio)."""
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            if label:
                assert re.search(r"\([^()]*[A-Za-z–%$²][^()]*\)", label), label


@pytest.fixture(scope="module")
def truck():
    m = roughride.load_model("truck-trailer-9dof")
    return roughride.impact(m, "iso8608:C", 70, length=1500, seed=2, distributions=True)


@pytest.fixture(scope="module")
def skidder():
    # Three seat axes: z against the vertical boundaries, x and y against the horizontal ones.
    m = roughride.load_model("skidder")
    return roughride.impact(m, "iso8608:D", 7, length=120, seed=3, segment=40, distributions=True)


def test_third_octave_bars_are_the_reports_bands(truck):
    fig = rp.seat_third_octaves(truck)
    assert_units(fig)
    z = truck["distributions"]["seat"]["z"]
    bars = by_gid(fig, "bands:z")
    heights = np.array([b.get_height() for b in bars])
    assert np.allclose(heights, z["third_octave"]["rms"], rtol=1e-12)
    # The bands hold the seat's variance (computed apart, from the samples).
    assert np.sqrt(np.sum(heights ** 2)) == pytest.approx(truck["total"]["seat_axes"]["z"]["rms"], rel=0.05)
    # The bars span their bands: from centre·10^-0.05 to centre·10^0.05.
    left = np.array([b.get_x() for b in bars])
    assert np.allclose(left * 10 ** 0.05, [10 ** (round(10 * np.log10(c)) / 10) for c in z["third_octave"]["nominal_hz"]])
    (fdp,) = by_gid(fig, "iso2631_1978:z:fatigue_decreased_proficiency")
    b = roughride.iso2631_1978(exposure_h=8, kind="fatigue_decreased_proficiency")
    assert np.allclose(fdp.get_ydata(), b["rms"])


def test_horizontal_axes_meet_the_horizontal_boundaries(skidder):
    fig = rp.seat_third_octaves(skidder)
    assert_units(fig)
    for axis in ("x", "y"):
        assert axis in skidder["distributions"]["seat"]
        (fdp,) = by_gid(fig, f"iso2631_1978:{axis}:fatigue_decreased_proficiency")
        ref = roughride.iso2631_1978(exposure_h=8, kind="fatigue_decreased_proficiency", direction="horizontal")
        assert np.allclose(fdp.get_ydata(), ref["rms"])
        assert ref["rms"][0] == pytest.approx(0.224)
    (vertical,) = by_gid(fig, "iso2631_1978:z:fatigue_decreased_proficiency")
    assert vertical.get_ydata()[0] == pytest.approx(0.63)


def test_weighted_psd_area_is_aw_squared(truck):
    fig = rp.seat_psds(truck)
    assert_units(fig)
    (w,) = by_gid(fig, "psd:z:weighted")
    f, p = np.asarray(w.get_xdata()), np.asarray(w.get_ydata())
    area = np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(f))
    assert np.sqrt(area) == pytest.approx(truck["total"]["seat"]["aw"], rel=0.06)
    assert "(m/s²)²/Hz" in fig.axes[0].get_ylabel()


def test_load_distribution_per_axle(truck):
    fig = rp.tire_load_distribution(truck)
    assert_units(fig)
    tires = truck["distributions"]["tire_loads"]["tires"]
    edges = np.asarray(truck["distributions"]["tire_loads"]["ratio_edges"])
    assert len(tires) == 4   # one tyre per axle on this one-track model: four axles
    for name in tires:
        (st,) = by_gid(fig, f"loads:{name}")
        density, e = st.get_data().values, st.get_data().edges
        assert np.allclose(e, edges)
        mid = 0.5 * (e[1:] + e[:-1])
        assert np.sum(density * np.diff(e)) == pytest.approx(1.0, abs=1e-9)
        mean = np.sum(density * np.diff(e) * mid)
        sd = np.sqrt(np.sum(density * np.diff(e) * (mid - mean) ** 2) - 0.02 ** 2 / 12)
        assert mean == pytest.approx(1.0, abs=0.01)
        assert sd == pytest.approx(truck["tires"][name]["dlc"], rel=0.04)
        assert f"DLC {truck['tires'][name]['dlc']:.3f}" in st.get_label()


def test_axles_group_tyres_at_one_position():
    from roughride._plot_impact import _axle_groups

    groups = _axle_groups({"fl": {"offset_m": 0}, "fr": {"offset_m": 0.0}, "r": {"offset_m": 3.1}})
    assert groups == [(0.0, ["fl", "fr"]), (3.1, ["r"])]


def test_worst_segment_excerpt(truck):
    fig = rp.worst_segment(truck)
    assert_units(fig)
    w = truck["distributions"]["worst_segment"]
    (seat,) = by_gid(fig, "excerpt:seat_az")
    assert np.allclose(seat.get_ydata(), w["seat_az"])
    (road,) = by_gid(fig, "excerpt:road")
    z = np.asarray(road.get_ydata()) / 1000
    x = np.asarray(w["x"])
    # Detrended: no mean and no slope left, and the same wiggles as the road drawn.
    assert abs(np.mean(z)) < 1e-9 and abs(np.polyfit(x, z, 1)[0]) < 1e-9
    assert np.allclose(z, np.asarray(w["road_z"]) - np.polyval(np.polyfit(x, w["road_z"], 1), x))
    seg = truck["segments"][w["index"]]
    assert seg["seat"]["aw"] == max(s["seat"]["aw"] for s in truck["segments"])


def test_the_road_psd_and_its_class(truck):
    fig = rp.profile_psd(truck["distributions"]["road_psd"])
    assert_units(fig)
    (cls,) = by_gid(fig, "class:z")
    assert "class C" in cls.get_label()


def test_the_page_holds_every_figure(truck):
    text = report.impact_html(truck)
    for heading in ("The seat", "Tyre loads", "The worst segment", "The road", "Wear: where the energy goes"):
        assert f"<h2>{heading}</h2>" in text
    assert text.count("<svg") == 6
    assert "not drawn" not in text


def test_a_cruise_page_has_its_fuel():
    m = roughride.load_model("quarter-car")
    r = roughride.impact(m, "iso8608:C", 60, length=300, seed=4, longitudinal="cruise")
    text = report.impact_html(r, {"bsfc_g_per_kwh": 210})
    assert "<h2>Fuel</h2>" in text and "210 g/kWh" in text
    fuel = r["total"]["fuel"]
    assert f"{fuel['l_per_100km']:.3f}" in text
    # No stretch burns a negative amount of fuel.
    assert all(s["fuel"]["smooth_l_per_100km"] >= 0 and s["fuel"]["l_per_100km"] >= 0 for s in r["segments"])
