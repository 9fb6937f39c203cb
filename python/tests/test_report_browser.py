"""The HTML reports in a real browser: headless Chromium opens each report
(impact, sweep, compare, written by the CLI's --html), the page renders with
no console message, its figures are in the rendered DOM, and a figure drawn
alone on a page is not blank. Skipped, with the reason, where Chromium is
absent (`make test` installs Debian's chromium where it can)."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest

pytest.importorskip("matplotlib")
import matplotlib.image  # noqa: E402

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


@pytest.fixture(scope="module")
def browser():
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("Chromium is not installed (Debian: apt-get install chromium; `make test` installs it where it "
                "can): the HTML reports were not opened in a browser")


def open_page(browser, page, tmp_path, *, screenshot=None, size=(1000, 2400)):
    """Runs headless Chromium on `page`: (stderr console lines, the DOM after
    rendering). With `screenshot`, also writes a PNG of the window."""
    profile = tmp_path / "profile"
    common = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--no-first-run", "--no-default-browser-check", "--hide-scrollbars", f"--user-data-dir={profile}",
              f"--window-size={size[0]},{size[1]}", "--enable-logging=stderr", "--v=0"]
    env = dict(os.environ, HOME=str(tmp_path))
    url = page.resolve().as_uri()
    dom = subprocess.run(common + ["--dump-dom", url], capture_output=True, text=True, timeout=120, env=env)
    assert dom.returncode == 0, dom.stderr[-2000:]
    console = [line for line in dom.stderr.splitlines() if ":CONSOLE" in line]
    if screenshot is not None:
        shot = subprocess.run(common + [f"--screenshot={screenshot}", url], capture_output=True, text=True,
                              timeout=120, env=env)
        assert shot.returncode == 0 and screenshot.exists(), shot.stderr[-2000:]
        console += [line for line in shot.stderr.splitlines() if ":CONSOLE" in line]
    return console, dom.stdout


def inked_share(png):
    """Share of pixels that are not (nearly) white."""
    img = matplotlib.image.imread(str(png))[..., :3]
    return float(np.mean(img.min(axis=2) < 0.9))


def test_the_console_check_sees_an_error(browser, tmp_path):
    # The check below is real: a page that logs an error is caught.
    page = tmp_path / "control.html"
    page.write_text('<!DOCTYPE html><html><body><p>control</p><script>console.error("control-error")</script>'
                    "</body></html>")
    console, _ = open_page(browser, page, tmp_path)
    assert any("control-error" in line for line in console), console


@pytest.fixture(scope="module")
def reports(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("reports")
    cli.run("impact", "truck-trailer-9dof", "--road", "iso8608:C", "--length", 500, "--speed", 80, "--html",
            d / "impact.html")
    cli.run("sweep", "quarter-car", "--road", "iso8608:C", "--length", 200, "--speed", 40, "--speeds", 60,
            "--vary", "ks=-50%,+50%", "--quiet", "--html", d / "sweep.html")
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "-o", d / "a.csv")
    cli.run("simulate", "quarter-car", "--road", "iso8608:C", "--length", 150, "--speed", 60, "--set", "cs=1500",
            "-o", d / "b.csv")
    cli.run("compare", d / "a.csv", d / "b.csv", "-c", "body.az,wheel.az", "--html", d / "compare.html")
    return d


@pytest.mark.parametrize("kind", ["impact", "sweep", "compare"])
def test_report_renders_in_chromium(browser, reports, kind, tmp_path):
    page = reports / f"{kind}.html"
    source = page.read_text()
    shot = tmp_path / f"{kind}.png"
    console, dom = open_page(browser, page, tmp_path, screenshot=shot)
    assert console == [], console
    # Every inline figure is in the rendered document, with its drawing.
    n_svg = source.count("<svg")
    assert n_svg >= 2 if kind != "impact" else n_svg >= 1
    assert dom.count("<svg") == n_svg
    assert len(re.findall(r"<path\b", dom)) > 50 * n_svg
    assert "<table" in dom
    # The page rendered: text, tables and figures put ink on a good share of it.
    assert inked_share(shot) > 0.03


def test_a_figure_alone_is_not_blank(browser, reports, tmp_path):
    source = (reports / "impact.html").read_text()
    svg = source[source.index("<svg"):source.index("</svg>") + len("</svg>")]
    page = tmp_path / "figure.html"
    page.write_text(f"<!DOCTYPE html><html><body style='margin:0;background:#fff'>{svg}</body></html>")
    shot = tmp_path / "figure.png"
    console, _ = open_page(browser, page, tmp_path, screenshot=shot, size=(800, 1000))
    assert console == []
    img = matplotlib.image.imread(str(shot))[..., :3]
    # Lines, ticks and labels: dark pixels, and more than a frame's worth.
    assert inked_share(shot) > 0.02
    assert float(np.mean(img.min(axis=2) < 0.3)) > 0.002
