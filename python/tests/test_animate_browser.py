"""The animated pages in a real browser: headless Chromium opens the pages
`modes --html` and `simulate --html` write, with no console message, the
canvases drawn (not blank), and two frames at different times (a run's t,
a mode's phase, set by the page's #t= and #phase=) differ. Skipped, with the
reason, where Chromium is absent."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")
import matplotlib.image  # noqa: E402

from test_report_browser import browser, inked_share, open_page  # noqa: E402,F401  (the fixture and helpers)


@pytest.fixture(scope="module")
def pages(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("animate")
    cli.run("modes", "mini-baja", "--html", d / "modes.html")
    cli.run("simulate", "truck-trailer-9dof", "--road", "iso8608:C", "--length", 120, "--speed", 60, "--add",
            "bump:at=60,height=0.03,length=1", "--html", d / "run.html", "--frames", 800)
    return d


def shot(browser, page, fragment, tmp_path, name):
    """A screenshot of `page` opened at `fragment` (the page starts paused there)."""
    target = tmp_path / f"{name}.html"
    target.write_text(page.read_text())
    png = tmp_path / f"{name}.png"
    # open_page takes a file; the fragment goes on its URL.
    console, _ = open_page(browser, target, tmp_path, screenshot=png, size=(1000, 1400), fragment=fragment,
                           dom=False)
    assert console == [], console
    return png


@pytest.mark.parametrize("page,early,late", [("modes.html", "phase=60", "phase=240"),
                                             ("run.html", "t=1.5", "t=3.6")])
def test_two_frames_differ(browser, pages, tmp_path, page, early, late):
    a = shot(browser, pages / page, early, tmp_path, "early")
    b = shot(browser, pages / page, late, tmp_path, "late")
    ia, ib = (matplotlib.image.imread(str(p))[..., :3] for p in (a, b))
    # Drawn: the canvases put lines on the page, not only its text.
    assert inked_share(a) > 0.03 and inked_share(b) > 0.03
    changed = np.mean(np.abs(ia - ib).max(axis=2) > 0.2)
    assert changed > 0.001, f"the frames at {early} and {late} look the same ({changed:.5f} of the pixels differ)"
    # The same frame twice is the same picture: the difference above is the motion.
    c = shot(browser, pages / page, early, tmp_path, "again")
    assert np.mean(np.abs(ia - matplotlib.image.imread(str(c))[..., :3]).max(axis=2) > 0.2) < changed / 10
