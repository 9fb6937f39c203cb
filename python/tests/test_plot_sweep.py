"""A sweep's figures against what was swept (roughride.plot.sweep_groups,
sweep_figures) and its report's tables: the x-axis is the speed (km/h), the
road's IRI (m/km), a parameter (% of its nominal value, read from the
sweep's own nominal values) or the seed; every figure the group changes
gets a panel (figures equal to one drawn are left out), read back equal to
the sweep's numbers; every axis names its unit; the tables carry units in
their headings."""

import re

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import roughride  # noqa: E402
import roughride.plot as rp  # noqa: E402
import roughride.report as report  # noqa: E402


@pytest.fixture(scope="module")
def sweep():
    return roughride.sweep("quarter-car", "iso8608:C", 60, speeds=[40, 80], vary=["ks=-50%,+50%"],
                           road_classes=["B", "D"], seeds=[2], length=200, longitudinal="cruise", jobs=2)


def line(fig, gid):
    (ln,) = [a for ax in fig.axes for a in ax.lines if a.get_gid() == gid]
    return np.asarray(ln.get_xdata(), dtype=float), np.asarray(ln.get_ydata(), dtype=float)


def assert_units(fig):
    for ax in fig.axes:
        if ax.get_visible():
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label:
                    assert re.search(r"\([^()]*[A-Za-z–%$²][^()]*\)", label), label


def test_groups_are_what_was_swept(sweep):
    groups = {g["by"]: g for g in rp.sweep_groups(sweep)}
    assert set(groups) == {"speed", "road", "seed", "ks"}
    assert groups["speed"]["x"] == [40.0, pytest.approx(60.0), 80.0]
    assert groups["ks"]["x"] == [pytest.approx(50.0), 100.0, pytest.approx(150.0)]
    assert "16000" in groups["ks"]["xlabel"]
    road = groups["road"]
    assert [r["road"] for r in road["cases"]] == ["iso8608:B", "iso8608:C", "iso8608:D"]
    assert road["x"] == [pytest.approx(r["figures"]["iri_z"]) for r in road["cases"]]
    assert road["ticks"] == ["class B", "class C", "class D"]


@pytest.mark.parametrize("by", ["speed", "road", "ks", "seed"])
def test_panels_read_back_the_sweep(sweep, by):
    fig = rp.sweep_figures(sweep, by)
    assert_units(fig)
    g = {g["by"]: g for g in rp.sweep_groups(sweep)}[by]
    from roughride._plot_sweep import varied_figures
    figures = varied_figures(g)
    # A one-axis seat: a_v, A(8) and a_w,z are the same numbers, drawn once.
    assert "aw_z" in figures and "av_health" not in figures and "a8" not in figures
    for key in figures:
        x, y = line(fig, f"sweep:{by}:{key}")
        assert np.allclose(x, g["x"])
        if key == "fuel_roughness_share":
            want = [100 * r["figures"]["fuel_roughness_l_per_100km"] / r["figures"]["fuel_l_per_100km"]
                    for r in g["cases"]]
        else:
            want = [r["figures"][key] for r in g["cases"]]
        assert np.allclose(y, want, equal_nan=True), key
    # The IRI does not change with speed: no panel for it.
    assert not any(k.startswith("iri") for k in figures)


def test_unknown_group_is_refused(sweep):
    with pytest.raises(ValueError, match="no group 'cs'"):
        rp.sweep_figures(sweep, "cs")


def test_tables_carry_units_and_no_exponents(sweep):
    text = report.sweep_html(sweep)
    for heading in ("a_w,z m/s²", "DLC –", "min. tyre load kN", "IRI z m/km", "fuel L/100 km", "roughness share %",
                    "energy kJ/km"):
        assert f">{heading}<" in text, heading
    cells = re.findall(r"<td>([^<]*)</td>", text)
    assert cells and not [c for c in cells if "e+" in c or "e-" in c]
    assert text.count("<svg") >= 5   # four groups and the changes per case
    assert "not drawn" not in text
