"""The Python package writes its files (figures, HTML reports) by the
command line's output rule, through the C++ writer: a new or regular file
through a temporary renamed over it with its permission bits kept, a
symbolic link followed (the link stays), a FIFO or a device written straight
through and never replaced, a folder refused, nothing left behind."""

import os
import stat
import threading

import pytest

import roughride
from roughride._plot_base import atomic_write_text

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import roughride.plot as rp  # noqa: E402


def leftovers(folder):
    return [p for p in os.listdir(folder) if p.startswith(".") and ".tmp" in p]


def small_figure():
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("a (m/s²)")
    return fig


def test_a_new_file_gets_the_usual_permissions(tmp_path):
    old = os.umask(0o027)
    try:
        path = tmp_path / "new.html"
        atomic_write_text(path, "<p>x</p>")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o640
    assert path.read_text() == "<p>x</p>"
    assert not leftovers(tmp_path)


@pytest.mark.parametrize("mode", [0o600, 0o444, 0o751])
def test_an_existing_file_keeps_its_mode(tmp_path, mode):
    path = tmp_path / "kept.svg"
    path.write_text("old")
    os.chmod(path, mode)
    rp.save(small_figure(), path)
    assert stat.S_IMODE(os.stat(path).st_mode) == mode
    assert path.read_text().lstrip().startswith("<?xml")
    assert not leftovers(tmp_path)


def test_a_setuid_bit_is_not_carried_over(tmp_path):
    path = tmp_path / "was-setuid.html"
    path.write_text("old")
    os.chmod(path, 0o4755)
    atomic_write_text(path, "new")
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o755
    assert path.read_text() == "new"


def test_a_symbolic_link_is_followed_and_kept(tmp_path):
    target = tmp_path / "real" / "figure.svg"
    target.parent.mkdir()
    target.write_text("old")
    os.chmod(target, 0o600)
    link = tmp_path / "link.svg"
    link.symlink_to(target)
    rp.save(small_figure(), link)
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().lstrip().startswith("<?xml")
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o600
    assert not leftovers(tmp_path) and not leftovers(target.parent)


def test_a_fifo_is_written_through_and_stays_a_fifo(tmp_path):
    fifo = tmp_path / "pipe.html"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, encoding="utf-8").read()))
    reader.start()
    atomic_write_text(fifo, "<p>through the pipe</p>")
    reader.join(timeout=30)
    assert got == ["<p>through the pipe</p>"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert not leftovers(tmp_path)


def test_a_device_is_written_through_never_replaced():
    before = os.stat("/dev/null")
    atomic_write_text("/dev/null", "<p>discarded</p>")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev and after.st_ino == before.st_ino


def test_a_folder_is_refused_and_nothing_is_left(tmp_path):
    with pytest.raises(OSError, match="folder|directory"):
        atomic_write_text(tmp_path, "x")
    with pytest.raises(OSError, match="No such file"):
        atomic_write_text(tmp_path / "missing" / "x.html", "x")
    assert not leftovers(tmp_path)


def test_a_failing_figure_leaves_the_old_file(tmp_path):
    path = tmp_path / "keep.svg"
    path.write_text("old")

    class Broken:
        def savefig(self, *args, **kwargs):
            raise RuntimeError("drawing failed")

    with pytest.raises(RuntimeError):
        rp.save(Broken(), path)
    assert path.read_text() == "old"
    assert not leftovers(tmp_path)
