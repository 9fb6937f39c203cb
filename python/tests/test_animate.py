"""The motion behind the animated pages (simulate(motion_frames=…),
roughride.animate) against the run's own channels, computed apart: the
suspension's travel is the body point's displacement less the wheel
point's, the tyre's deflection the wheel's less the road's; a mode's point
displacements are the sketch rows times its shape; the pages are
self-contained and the CLI writes them. The mode-shape figure's three
views."""

import json
import re

import numpy as np
import pytest

import roughride
import roughride.animate as ra


@pytest.fixture(scope="module")
def quarter_run():
    m = roughride.load_model("quarter-car")
    return roughride.simulate(m, "iso8608:C", 60, length=60, seed=2, motion_frames=300,
                              add=["bump:at=30,height=0.015,length=2"])


def frames(run):
    mo = run.motion["motion"]
    n = len(mo["t"])
    d = np.asarray(mo["displacement"]).reshape(n, mo["points"], 3)
    names = [c["name"] for c in mo["channels"]]
    v = np.asarray(mo["values"]).reshape(n, len(names))
    return mo, d, dict(zip(names, v.T)), np.asarray(mo["road"]).reshape(n, mo["tires"])


def test_motion_is_the_runs_own(quarter_run):
    mo, d, ch, road = frames(quarter_run)
    pts = quarter_run.motion["sketch"]["points"]
    body, wheel = pts.index("body_mount"), pts.index("wheel_centre")
    travel = d[:, body, 2] - d[:, wheel, 2]
    assert np.max(np.abs(travel - ch["susp.travel"])) < 1e-9
    deflection = d[:, wheel, 2] - road[:, 0]
    assert np.max(np.abs((deflection - deflection[0]) - (ch["tire.deflection"] - ch["tire.deflection"][0]))) < 1e-9
    # The frames are every n-th output sample of the run.
    assert len(mo["t"]) <= 300 and mo["decimation"] == int(np.ceil(3601 / 300))
    assert np.allclose(np.diff(mo["t"]), mo["decimation"] / 1000.0)
    assert np.allclose(mo["t"], quarter_run.t[::mo["decimation"]])
    assert quarter_run.motion["road"]["x"][0] <= mo["x"][0] - 5 + 1e-9


def test_mode_displacements_are_the_shapes():
    m = roughride.load_model("mini-baja")
    data = ra.modes_data(m)
    sk = m.sketch
    modes = roughride.modes(m)
    rows = np.stack([np.asarray(sk[k]) for k in ("longitudinal", "lateral", "vertical")], axis=1)  # points × 3 × n
    for mode, drawn in zip(modes, data["modes"]):
        d = np.einsum("pkn,n->pk", rows, np.real(np.asarray(mode.shape)))
        d /= np.max(np.linalg.norm(d, axis=1))
        assert np.allclose(np.asarray(drawn["displacement"]).reshape(-1, 3), d, atol=1e-12)
        assert drawn["undamped_hz"] == pytest.approx(mode.undamped_hz)
    assert data["sketch"]["points"] == list(sk["points"])
    assert np.allclose(data["sketch"]["rest"], sk["position"])


def _data_of(page):
    found = re.search(r'<script type="application/json" id="data">(.*?)</script>', page, re.S)
    return json.loads(found.group(1).replace("<\\/", "</"))


def test_pages_are_self_contained(quarter_run):
    page = ra.run_html(quarter_run.motion, {"command": "roughride simulate quarter-car …", "version": "x"})
    assert not re.search(r'(src|href)="(https?:|//)', page)
    assert _data_of(page)["motion"]["t"] == quarter_run.motion["motion"]["t"]
    assert f"one frame in {quarter_run.motion['motion']['decimation']} of its output samples" in page
    modes = ra.modes_html(ra.modes_data(roughride.load_model("quarter-car")))
    assert modes.count("<canvas") == 2 * 3 and "Mode 2:" in modes


def test_cli_writes_the_pages_and_refuses_what_it_cannot(cli, tmp_path):
    out = tmp_path / "run.html"
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 50, "--speed", 60, "--html", out,
            "--frames", 200)
    data = _data_of(out.read_text())
    assert len(data["motion"]["t"]) <= 200 and data["model"] == "quarter-car"
    modes = tmp_path / "modes.html"
    cli.run("modes", "truck-trailer-9dof", "--html", modes)
    assert len(_data_of(modes.read_text())["modes"]) == 9
    p = cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 50, "--speed", "40,60", "--html",
                tmp_path / "two.html", check=False)
    assert p.returncode == 2 and "one --speed" in p.stderr and not (tmp_path / "two.html").exists()
    p = cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 50, "--speed", 60, "--html",
                tmp_path / "one.html", "--frames", 1, check=False)
    assert p.returncode == 2 and "--frames" in p.stderr


def test_mode_shapes_in_three_views():
    pytest.importorskip("matplotlib")
    import roughride.plot as rp

    m = roughride.load_model("mini-baja")
    fig = rp.mode_shapes(m, count=3)
    gids = {a.get_gid() for ax in fig.axes for a in ax.lines}
    for view in ("front", "top"):
        assert f"mode1:body:{view}" in gids and f"rest:body:{view}" in gids
    assert "mode1:body" in gids                      # the side view as before
    # Mode 3 rolls the body: in the front view the outline's left and right ends move opposite ways.
    modes = roughride.modes(m)
    assert "roll" in modes[2].dominant
    (moved,) = [a for ax in fig.axes for a in ax.lines if a.get_gid() == "mode3:body:front"]
    rest = [a for ax in fig.axes for a in ax.lines if a.get_gid() == "rest:body:front"][0]   # every row has one
    y, z = np.asarray(moved.get_xdata()), np.asarray(moved.get_ydata())
    yr, zr = np.asarray(rest.get_xdata()), np.asarray(rest.get_ydata())
    left, right = np.argmax(y), np.argmin(y)
    assert (z[left] - zr[np.argmax(yr)]) * (z[right] - zr[np.argmin(yr)]) < 0
    legend = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert legend and [t.get_text() for t in legend[0].get_texts()] == list(m.sketch["body_names"])
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert not label or "(m)" in label
