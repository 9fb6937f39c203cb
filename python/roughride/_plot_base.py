"""Shared pieces of roughride.plot: sizes and labels, the ISO 8608 class table,
reading runs, and the atomic save. No physics: every number drawn comes
from the bound library."""

from __future__ import annotations

import errno
import os
from collections.abc import Mapping
from typing import Optional, Union

import numpy as np

import roughride

WIDTH = 6.5            # in: A4 text width
FONT = 9               # pt: axis labels, legends
TICK = 8               # pt: tick labels
TITLE = 10             # pt

MATPLOTLIB_MISSING = "roughride.plot needs matplotlib: apt-get install python3-matplotlib"

# ISO 8608 road classes: the class bounds of Gd(n0) in m³ at n0 = 0.1 cycles/m,
# waviness w = 2: the table of ISO 8608
# (the one the library classifies with; docs/roads.md). None: the class is open on that side.
ISO8608_N0 = 0.1
ISO8608_W = 2.0
ISO8608_CLASSES = [
    ("A", None, 32e-6), ("B", 32e-6, 128e-6), ("C", 128e-6, 512e-6), ("D", 512e-6, 2048e-6),
    ("E", 2048e-6, 8192e-6), ("F", 8192e-6, 32768e-6), ("G", 32768e-6, 131072e-6),
    ("H", 131072e-6, None),
]

# Units of the headline figures of `sweep` and of the `impact` measures (labels only).
FIGURE_UNITS = {
    "aw": "m/s^2", "aw_z": "m/s^2", "aw_x": "m/s^2", "aw_y": "m/s^2", "a8": "m/s^2", "a8_av": "m/s^2",
    "av": "m/s^2", "av_health": "m/s^2", "av_comfort": "m/s^2", "vdv": "m/s^1.75", "dlc": "-",
    "lift_off_share": "-", "min_tire_load": "N", "min_tire_load_N": "N", "road_damage_factor": "-",
    "energy_per_km_J": "J/km", "iri": "m/km", "iri_z": "m/km", "iri_left": "m/km", "iri_right": "m/km",
    "duration_s": "s", "rms": "m/s^2",
}
FIGURE_NAMES = {
    "aw": "$a_w$", "aw_z": "$a_{w,z}$", "aw_x": "$a_{w,x}$", "aw_y": "$a_{w,y}$", "a8": "A(8)",
    "a8_av": "A(8) from $a_v$", "av": "$a_v$", "av_health": "$a_v$ (health)", "av_comfort": "$a_v$ (comfort)",
    "vdv": "VDV", "dlc": "DLC",
    "lift_off_share": "lift-off share", "min_tire_load": "min. tyre load", "min_tire_load_N": "min. tyre load",
    "road_damage_factor": "road damage factor", "energy_per_km_J": "energy dissipated", "iri": "IRI",
    "iri_z": "IRI", "iri_left": "IRI left", "iri_right": "IRI right",
}

# Units of channels by their name's last part, for a file whose columns carry no unit (axis labels only).
SUFFIX_UNITS = {
    "az": "m/s^2", "ax": "m/s^2", "ay": "m/s^2", "travel": "m", "deflection": "m", "velocity": "m/s",
    "force": "N", "load": "N", "z": "m", "pitch": "rad", "roll": "rad", "roll_deg": "deg",
    "aroll": "rad/s^2", "apitch": "rad/s^2", "v": "m/s",
}


def unit_of_name(name: str) -> str:
    """A channel's unit guessed from its name's last part ("seat.az": m/s²), "" when unknown."""
    return SUFFIX_UNITS.get(str(name).rsplit(".", 1)[-1], "")


KIND_NAMES = {
    "fatigue_decreased_proficiency": "fatigue-decreased proficiency",
    "reduced_comfort": "reduced comfort",
    "exposure_limit": "exposure limit",
}
KIND_STYLES = {"reduced_comfort": ":", "fatigue_decreased_proficiency": "-", "exposure_limit": "--"}


# ----------------------------------------------------------------------------- helpers

def _new_figure(height: float, width: float = WIDTH):
    try:
        from matplotlib.figure import Figure
    except ImportError as e:  # pragma: no cover - depends on the installation
        raise ImportError(MATPLOTLIB_MISSING) from e
    return Figure(figsize=(width, height), dpi=100, layout="constrained")


def _axes(fig, nrows: int = 1, ncols: int = 1, sharex: bool = False, **kw) -> np.ndarray:
    axs = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False, **kw)
    for ax in axs.flat:
        ax.tick_params(labelsize=TICK)
        ax.grid(True, which="major", lw=0.5, alpha=0.5)
    return axs


def unit_text(unit: Optional[str]) -> str:
    """A unit as printed on an axis: m/s^2 -> m/s², '' or None -> –."""
    if not unit or unit == "-":
        return "–"
    u = str(unit)
    for a, b in (("^-1", "⁻¹"), ("^-2", "⁻²"), ("^2", "²"), ("^3", "³")):
        u = u.replace(a, b)
    if "^" in u:
        head, _, exp = u.partition("^")
        u = f"{head}$^{{{exp}}}$"
    return u


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def sci_text(value: float, digits: int = 3) -> str:
    """A number in scientific notation as printed: 2.57·10⁻⁴ (no "e-04"), plain between 0.01 and 10⁴."""
    v = float(value)
    if v == 0 or not np.isfinite(v) or 1e-2 <= abs(v) < 1e4:
        return f"{v:.{digits}g}"
    exp = int(np.floor(np.log10(abs(v))))
    mant = v / 10 ** exp
    if round(abs(mant), digits - 1) >= 10:
        mant, exp = mant / 10, exp + 1
    return f"{mant:.{digits}g}·10{str(exp).translate(_SUPERSCRIPT)}"


def _label(name: str, unit: Optional[str]) -> str:
    return f"{name} ({unit_text(unit)})"


def _squared(unit: Optional[str]) -> str:
    u = unit_text(unit)
    if u == "–":
        return "1"
    return f"({u})²" if "/" in u or " " in u else f"{u}²"


def _title(fig, title: Optional[str]) -> None:
    if title:
        fig.suptitle(title, fontsize=TITLE)


def _legend(ax, **kw) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=TICK, **kw)


def _as_list(x) -> list:
    if x is None:
        return []
    if isinstance(x, str):
        return [s for s in x.split(",") if s]
    return list(x)


def _lib(name: str):
    """roughride.NAME, or NotImplementedError when this build of the package predates it."""
    f = getattr(roughride, name, None)
    if f is None:
        raise NotImplementedError(f"roughride.{name} is missing from this roughride build (rebuild the package)")
    return f


def _road(road) -> "roughride.Road":
    if isinstance(road, roughride.Road):
        return road
    if isinstance(road, (str, os.PathLike)):
        return roughride.load_road(os.fspath(road))
    raise TypeError(f"road must be a roughride.Road or a profile file, not {type(road).__name__}")


def _fs_of(t: np.ndarray) -> float:
    t = np.asarray(t, dtype=float)
    if t.size < 2 or not t[-1] > t[0]:
        raise ValueError("the time column needs at least two increasing samples")
    return (t.size - 1) / (t[-1] - t[0])


class _Run:
    """A SimulationResult, or a Mapping with t (x, units) and channel arrays, read the same way."""

    def __init__(self, result):
        if isinstance(result, roughride.SimulationResult):
            self.t = np.asarray(result.t)
            self.x = np.asarray(result.x)
            self.names = list(result.names)
            self.units = dict(result.units)
            self.values = result.channels
            sm = result.summary
            self.summary = dict(sm)
            # the rate the run was sampled at, exactly: samples over its duration
            self.rate = (sm["samples"] - 1) / sm["duration_s"] if sm.get("duration_s") else None
        elif isinstance(result, Mapping):
            if "t" not in result:
                raise ValueError("the run has no 't' (time) column")
            self.t = np.asarray(result["t"], dtype=float)
            self.x = np.asarray(result["x"], dtype=float) if "x" in result else None
            self.units = dict(result.get("units") or {})
            self.names = [k for k in result if k not in ("t", "x", "units")]
            self.values = {k: np.asarray(result[k], dtype=float) for k in self.names}
            self.rate = None
            self.summary = {}
        else:
            raise TypeError(f"expected a SimulationResult or a mapping of arrays, not {type(result).__name__}")

    def pick(self, channels) -> list[str]:
        chosen = _as_list(channels) or list(self.names)
        for c in chosen:
            if c not in self.values:
                raise ValueError(f"no channel {c!r} in this run (channels: {', '.join(self.names)})")
        return chosen

    def acceleration_channels(self) -> list[str]:
        acc = [c for c in self.names if self.units.get(c) == "m/s^2"]
        return acc or list(self.names)


# ----------------------------------------------------------------------------- saving

def save(fig, path: Union[str, "os.PathLike[str]"], dpi: int = 100) -> str:
    """Writes `fig` as .png or .svg (from the suffix) atomically: to a
    temporary file in the same folder, then renamed over `path`. Returns the
    path; ValueError for another suffix."""
    path = os.fspath(path)
    fmt = os.path.splitext(path)[1].lower().lstrip(".")
    if fmt not in ("png", "svg"):
        raise ValueError(f"{path}: unknown figure format {('.' + fmt) if fmt else '(no suffix)'}: use .png or .svg")
    _atomic_write(path, "wb", lambda f: fig.savefig(f, format=fmt, dpi=dpi,
                                                     metadata={"Date": None} if fmt == "svg" else None))
    return path


def _atomic_write(path: str, mode: str, write) -> None:
    """Calls write(file) on an in-memory file, then writes its bytes to
    `path` by the command line's own output rule (roughride._core.write_file,
    the C++ writer): a regular file or a new name through a temporary renamed
    over it, its permission bits kept; a symbolic link followed, the link
    kept; a FIFO or a device written straight through, never replaced;
    nothing left behind on an error or a terminating signal. OSError when
    the place cannot be written (a folder, a missing folder, no space)."""
    import io
    buffer = io.BytesIO() if "b" in mode else io.StringIO()
    write(buffer)
    data = buffer.getvalue()
    try:
        roughride._core.write_file(path, data if isinstance(data, bytes) else data.encode("utf-8"))
    except roughride.InputError as e:
        # A place that cannot be written is an OSError to Python's callers,
        # as open() would raise; the message is the writer's.
        raise OSError(errno.EIO, e.detail, path) from e


def atomic_write_text(path: Union[str, "os.PathLike[str]"], text: str) -> None:
    """Writes UTF-8 text to `path` atomically (the HTML reports)."""
    _atomic_write(os.fspath(path), "w", lambda f: f.write(text))
