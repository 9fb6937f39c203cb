"""roughride.plot: matplotlib figures of roughride's results (docs/figures.md).

Every function returns a :class:`matplotlib.figure.Figure` built directly
(no pyplot, no global state: thread-safe and headless) and takes ``title=``.
The numbers all come from the bound library; this module only arranges and
draws them. :func:`save` writes a figure as .png or .svg, atomically.

    import roughride, roughride.plot as rp
    m = roughride.load_model("quarter-car")
    r = roughride.simulate(m, road="iso8608:C", length=300, speed=60)
    rp.save(rp.time_history(r, ["body.az", "susp.travel"]), "run.png")

``python -m roughride.plot INPUT... -o OUT.png --kind KIND`` draws the same
figures from the CLI's output files (``--help``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any, Optional, Sequence

import numpy as np

import roughride

__all__ = [
    "time_history", "profile_psd", "acceleration_psd", "third_octave", "frf", "densities",
    "rms_vs_speed", "impact_segments", "coherence", "mode_shapes", "road_estimate", "iri_segments",
    "response_fit", "response_fit_psd", "seat_third_octaves", "seat_psds", "tire_load_distribution",
    "worst_segment", "sweep_figures", "sweep_groups", "save", "main",
]

from ._plot_base import (  # noqa: F401  (save and unit_text are public)
    FIGURE_NAMES, FIGURE_UNITS, FONT, ISO8608_CLASSES, ISO8608_N0, ISO8608_W, KIND_NAMES, KIND_STYLES,
    TICK, WIDTH, _as_list, _axes, _fs_of, _label, _legend, _lib, _new_figure, _road,
    _Run, _squared, _title, save, unit_text,
)
from ._plot_sweep import sweep_figures, sweep_groups  # noqa: F401
from ._plot_impact import seat_psds, seat_third_octaves, tire_load_distribution, worst_segment  # noqa: F401


# ----------------------------------------------------------------------------- 1. time history

def time_history(result, channels=None, road=None, *, against: str = "t", title: Optional[str] = None):
    """Stacked time histories of `channels` (default: all) of one run, sharing
    the abscissa (``against="t"``: time in s, ``"x"``: distance in m), each
    with its unit; with `road` (a :class:`roughride.Road` or profile file) a
    bottom panel of the road's elevation (mm) under the run: the profile's
    samples between the run's first and last position, placed on the time
    axis through the run's x(t)."""
    run = _Run(result)
    chosen = run.pick(channels)
    if against not in ("t", "x"):
        raise ValueError(f"against must be 't' or 'x', not {against!r}")
    if (against == "x" or road is not None) and run.x is None:
        raise ValueError("the run has no 'x' (position) column, needed against x and for the road panel")
    abscissa = run.t if against == "t" else run.x
    n = len(chosen) + (road is not None)
    fig = _new_figure(min(1.0 + 1.25 * n, 9.5))
    axs = _axes(fig, n, 1, sharex=True)[:, 0]
    for ax, c in zip(axs, chosen):
        ax.plot(abscissa, run.values[c], lw=0.6, color="C0", gid=f"channel:{c}")
        ax.set_ylabel(_label(c, run.units.get(c)), fontsize=FONT)
    if road is not None:
        rd = _road(road)
        ax = axs[-1]
        xr = np.asarray(rd.x)
        lo, hi = float(np.min(run.x)), float(np.max(run.x))
        inside = (xr >= lo) & (xr <= hi)
        if not inside.any():
            raise ValueError(f"the road ({xr[0]:g} to {xr[-1]:g} m) does not lie under the run ({lo:g} to {hi:g} m)")
        xs = xr[inside]
        # The run's x(t) is nondecreasing: positions on the profile map onto time by interpolation.
        pos = xs if against == "x" else np.interp(xs, run.x, run.t)
        for i, name in enumerate(rd.track_names):
            z = np.asarray(rd[name])[inside] * 1e3
            ax.plot(pos, z, lw=0.6, color=f"C{i + 1}", label=name, gid=f"road:{name}")
        ax.set_ylabel("road (mm)", fontsize=FONT)
        if len(rd.track_names) > 1:
            _legend(ax, loc="upper right", ncols=len(rd.track_names))
    axs[-1].set_xlabel("time t (s)" if against == "t" else "distance x (m)", fontsize=FONT)
    axs[-1].set_xlim(float(abscissa[0]), float(abscissa[-1]))
    for ax in axs:
        ax.yaxis.set_label_coords(-0.09, 0.5)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 2. profile PSD

def profile_psd(road, *, track=None, segment=None, detrend: bool = True, title: Optional[str] = None):
    """The displacement PSD Gd(n) (m³) of a road profile against spatial
    frequency n (cycles/m), log-log, over the ISO 8608 class bands A…H (class
    bounds of ISO 8608 with w = 2), with the class the library assigns
    (``roughride.analyze``: Gd(n0) fitted with w = 2 over its band) as a
    dashed line. `road`: a Road or profile file — the Welch PSD of each track
    (or `track`) by ``roughride.psd`` with the samples per metre as the rate,
    `segment` its Welch segment, taken about the least-squares line as
    ``road analyze`` does (``detrend=False``: the raw elevations) — or the PSD
    itself, a mapping with ``n`` and ``gd`` (the CSV ``road analyze -o``
    writes)."""
    if isinstance(road, Mapping) and road and all(isinstance(v, Mapping) for v in road.values()):
        # Per track: {n, gd} with its class (the impact report's road_psd).
        spectra = []
        for tr, p in road.items():
            if "n" not in p or "gd" not in p:
                raise ValueError(f"the PSD of track {tr!r} needs 'n' (cycles/m) and 'gd' (m³)")
            iso = ({"class": p["iso8608_class"], "gd_n0": float(p["gd_n0"]), "band": (0.011, 2.83)}
                   if p.get("iso8608_class") else None)
            spectra.append((tr, np.asarray(p["n"], dtype=float), np.asarray(p["gd"], dtype=float), iso))
    elif isinstance(road, Mapping):
        if "n" not in road or "gd" not in road:
            raise ValueError("a PSD needs 'n' (cycles/m) and 'gd' (m³)")
        spectra = [("PSD", np.asarray(road["n"], dtype=float), np.asarray(road["gd"], dtype=float), None)]
    else:
        rd = _road(road)
        tracks = _as_list(track) or list(rd.track_names)
        for tr in tracks:
            if tr not in rd.track_names:
                raise ValueError(f"no track {tr!r} in the road (tracks: {', '.join(rd.track_names)})")
        analysis = roughride.analyze(rd, detrend=detrend)
        spectra = []
        for tr in tracks:
            z = np.asarray(rd[tr], dtype=float)
            if detrend:     # about the least-squares line, as the library's analysis takes it
                z = z - np.polyval(np.polyfit(np.asarray(rd.x), z, 1), np.asarray(rd.x))
            p = roughride.psd(np.ascontiguousarray(z), 1.0 / rd.dx, segment)
            spectra.append((tr, np.asarray(p["frequency_hz"]), np.asarray(p["psd"]),
                            analysis["tracks"][tr]["iso8608"]))
    fig = _new_figure(4.2)
    ax = _axes(fig)[0, 0]
    lo_n, hi_n = math.inf, 0.0
    several = len(spectra) > 1
    for i, (tr, n, g, iso) in enumerate(spectra):
        keep = (n > 0) & (g > 0)
        ax.loglog(n[keep], g[keep], lw=0.9, color=f"C{i}", gid=f"psd:{tr}",
                  label=tr if several else "profile")
        lo_n, hi_n = min(lo_n, n[keep][0]), max(hi_n, n[keep][-1])
        if iso is None:
            continue
        band = np.geomspace(iso["band"][0], iso["band"][1], 50)
        ax.loglog(band, iso["gd_n0"] * (band / ISO8608_N0) ** -ISO8608_W, "--", lw=1.0, color=f"C{i}",
                  gid=f"class:{tr}",
                  label=f"{tr + ': ' if several else ''}class {iso['class']}, "
                        f"Gd(n0) = {iso['gd_n0'] * 1e6:.3g}e-6 m³")
    nn = np.geomspace(lo_n, hi_n, 100)
    shape = (nn / ISO8608_N0) ** -ISO8608_W
    ymin = np.min(ax.get_lines()[0].get_ydata()) * 0.3
    ymax = np.max(ax.get_lines()[0].get_ydata()) * 3.0
    for k, (name, lower, upper) in enumerate(ISO8608_CLASSES):
        lo = (lower if lower is not None else ISO8608_CLASSES[0][2] / 16) * shape
        hi = (upper if upper is not None else ISO8608_CLASSES[-1][1] * 16) * shape
        ax.fill_between(nn, lo, hi, color="0.5" if k % 2 else "0.8", alpha=0.18, lw=0, zorder=0,
                        gid=f"iso8608:{name}")
        mid = math.sqrt((lower or ISO8608_CLASSES[0][2] / 4) * (upper or ISO8608_CLASSES[-1][1] * 4))
        ylab = mid * (nn[-1] / ISO8608_N0) ** -ISO8608_W
        ax.text(nn[-1] * 1.05, ylab, name, fontsize=TICK, va="center", ha="left", color="0.3", clip_on=True)
        ax.loglog(nn, (upper or np.nan) * shape, lw=0.4, color="0.6", zorder=0.5)
    ax.set_xlim(lo_n, hi_n * 1.35)
    ax.set_ylim(ymin, ymax)
    ax.set_xlabel("spatial frequency n (cycles/m)", fontsize=FONT)
    ax.set_ylabel("displacement PSD Gd (m³)", fontsize=FONT)
    _legend(ax, loc="lower left")
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 3. acceleration PSD

def _spectral_list(data) -> Optional[list]:
    if isinstance(data, Mapping) and "frequency_hz" in data and "channels" in data:
        return [data]
    if isinstance(data, (list, tuple)) and data and all(
            isinstance(d, Mapping) and "frequency_hz" in d and "channels" in d for d in data):
        return list(data)
    return None


def _psd_curves(data, channels, fs, units=None) -> list[tuple[str, np.ndarray, np.ndarray, str]]:
    """(label, f, psd, unit of the signal) per curve."""
    curves = []
    spectra = _spectral_list(data)
    if spectra is not None:
        for s in spectra:
            names = _as_list(channels) or [c for c, v in s["channels"].items() if v.get("unit") == "m/s^2"] \
                or list(s["channels"])
            for c in names:
                if c not in s["channels"]:
                    raise ValueError(f"no channel {c!r} in the spectral result (channels: {', '.join(s['channels'])})")
                ch = s["channels"][c]
                if "psd" not in ch:
                    raise ValueError(f"the spectral result has no PSD of {c!r} (keep_psd=False?)")
                label = c if len(spectra) == 1 else f"{c}, {s['speed_kmh']:g} km/h"
                curves.append((label, np.asarray(s["frequency_hz"]), np.asarray(ch["psd"]), ch.get("unit", "")))
        return curves
    if isinstance(data, Mapping) and "frequency_hz" in data and "psd" in data:   # a psd() dict
        return [("PSD", np.asarray(data["frequency_hz"]), np.asarray(data["psd"]), (units or {}).get("PSD", ""))]
    if isinstance(data, roughride.SimulationResult) or (isinstance(data, Mapping) and "t" in data):
        run = _Run(data)
        rate = run.rate or _fs_of(run.t)
        names = run.pick(channels) if channels else run.acceleration_channels()
        for c in names:
            p = roughride.psd(np.ascontiguousarray(run.values[c], dtype=float), rate)
            curves.append((c, np.asarray(p["frequency_hz"]), np.asarray(p["psd"]), run.units.get(c, "")))
        return curves
    if isinstance(data, Mapping):
        if fs is None:
            raise ValueError("signals given as a mapping need fs (Hz)")
        names = _as_list(channels) or list(data)
        for c in names:
            if c not in data:
                raise ValueError(f"no signal {c!r} (signals: {', '.join(data)})")
            rate = fs[c] if isinstance(fs, Mapping) else fs
            p = roughride.psd(np.ascontiguousarray(data[c], dtype=float), float(rate))
            curves.append((c, np.asarray(p["frequency_hz"]), np.asarray(p["psd"]), (units or {}).get(c, "")))
        return curves
    raise TypeError(f"cannot take PSDs of a {type(data).__name__}")


def acceleration_psd(data, channels=None, *, fs=None, units=None, title: Optional[str] = None):
    """PSDs on log-log axes, one panel per unit: `data` a ``spectral()`` dict
    (or a list of them: one curve per speed), a SimulationResult (Welch PSDs
    by ``roughride.psd``; default channels: the accelerations), or a mapping
    label → signal with `fs` (Hz, or a mapping label → Hz) and optional
    `units` (label → unit)."""
    curves = _psd_curves(data, channels, fs, units)
    if not curves:
        raise ValueError("no channel to draw")
    by_unit: dict[str, list] = {}
    for c in curves:
        by_unit.setdefault(c[3], []).append(c)
    fig = _new_figure(min(1.2 + 2.6 * len(by_unit), 9.5))
    axs = _axes(fig, len(by_unit), 1, sharex=True)[:, 0]
    k = 0
    for ax, (unit, cs) in zip(axs, by_unit.items()):
        for label, f, p, _ in cs:
            keep = (f > 0) & (p > 0)
            ax.loglog(f[keep], p[keep], lw=0.9, color=f"C{k % 10}", label=label, gid=f"psd:{label}")
            k += 1
        ax.set_ylabel(f"PSD ({_squared(unit)}/Hz)", fontsize=FONT)
        _legend(ax, loc="best")
    axs[-1].set_xlabel("frequency f (Hz)", fontsize=FONT)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 4. one-third octaves

def _one_psd(data, channel, fs):
    if isinstance(data, np.ndarray) or (isinstance(data, (list, tuple)) and data and
                                        isinstance(data[0], (int, float, np.floating))):
        if fs is None:
            raise ValueError("a signal given as an array needs fs (Hz)")
        p = roughride.psd(np.ascontiguousarray(data, dtype=float), float(fs))
        return channel or "signal", np.asarray(p["frequency_hz"]), np.asarray(p["psd"]), "m/s^2"
    spectra = _spectral_list(data)
    if channel is None and spectra is not None and len(spectra) == 1:
        channel = (spectra[0].get("iso2631_1978") or {}).get("channel")
    if channel is None and isinstance(data, (roughride.SimulationResult, Mapping)) and not spectra \
            and ("t" in data):
        channel = _Run(data).acceleration_channels()[0]
    curves = _psd_curves(data, [channel] if channel else None, fs)
    if len(curves) != 1:
        raise ValueError(f"choose one channel of {', '.join(c[0] for c in curves)}")
    return curves[0]


def third_octave(data, channel=None, *, fs=None, exposures=(1, 8),
                 kinds=("reduced_comfort", "fatigue_decreased_proficiency", "exposure_limit"),
                 title: Optional[str] = None):
    """One-third-octave band r.m.s. of a vertical acceleration (bars, from its
    one-sided PSD through ``roughride.third_octave``) against the ISO 2631
    (1978) boundaries (``roughride.iso2631_1978``) of each `kinds` and
    `exposures` (hours), log axes. `data`: a ``spectral()`` dict (its seat
    channel by default), a SimulationResult (channel default: the first
    acceleration), or a signal array with `fs`."""
    label, f, p, unit = _one_psd(data, channel, fs)
    bands = _lib("third_octave")(f, p)
    fig = _new_figure(4.3)
    ax = _axes(fig)[0, 0]
    lower, upper, rms = (np.asarray(bands[k], dtype=float) for k in ("lower_hz", "upper_hz", "rms"))
    ax.bar(lower, rms, width=upper - lower, align="edge", color="C0", alpha=0.55, edgecolor="C0", lw=0.6,
           label=f"{label}, band r.m.s.", gid="bands")
    colours = {e: f"C{i + 1}" for i, e in enumerate(exposures)}
    for kind in kinds:
        for e in exposures:
            b = _lib("iso2631_1978")(exposure_h=float(e), kind=kind)
            ax.loglog(np.asarray(b["nominal_hz"]), np.asarray(b["rms"]), KIND_STYLES.get(kind, "-"), lw=1.0,
                      color=colours[e], gid=f"iso2631_1978:{kind}:{e:g}",
                      label=f"{KIND_NAMES.get(kind, kind)}, {e:g} h")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(min(0.8, float(lower[0]) / 1.1) if lower.size else 0.8, 100)
    ticks = [0.5, 1, 2, 4, 8, 16, 31.5, 63]
    ax.set_xticks([t for t in ticks if t >= ax.get_xlim()[0]])
    ax.set_xticklabels([f"{t:g}" for t in ticks if t >= ax.get_xlim()[0]])
    ax.set_xlabel("frequency, one-third-octave band (Hz)", fontsize=FONT)
    ax.set_ylabel(f"r.m.s. acceleration ({unit_text(unit or 'm/s^2')})", fontsize=FONT)
    _legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 5. FRF

def frf(data, *, phase: bool = True, title: Optional[str] = None):
    """Frequency response: magnitude (log-log) and phase (deg) panels of a
    ``frf()`` dict, a list of them, or a mapping label → frf dict."""
    if isinstance(data, Mapping) and "magnitude" in data:
        items = [(None, data)]
    elif isinstance(data, Mapping):
        items = list(data.items())
    else:
        items = [(None, d) for d in data]
    fig = _new_figure(4.6 if phase else 3.2)
    axs = _axes(fig, 2 if phase else 1, 1, sharex=True, gridspec_kw={"height_ratios": [2, 1]} if phase else None)[:, 0]
    units = set()
    for i, (label, d) in enumerate(items):
        if label is None:
            parts = [d.get("channel"), d.get("input") and f"at {d['input']}",
                     d.get("speed_kmh") is not None and f"{d['speed_kmh']:g} km/h"]
            label = " ".join(p for p in parts if p) or f"FRF {i + 1}"
        f = np.asarray(d["frequency_hz"], dtype=float)
        axs[0].loglog(f, np.asarray(d["magnitude"], dtype=float), lw=0.9, color=f"C{i}", label=label,
                      gid=f"magnitude:{label}")
        if phase:
            axs[1].semilogx(f, np.asarray(d["phase_deg"], dtype=float), lw=0.9, color=f"C{i}",
                            gid=f"phase:{label}")
        units.add(d.get("unit") or "")
    unit = units.pop() if len(units) == 1 else ""
    axs[0].set_ylabel(f"|H| ({unit_text(unit) if unit else 'channel unit/m'})", fontsize=FONT)
    if phase:
        axs[1].set_ylabel("phase (°)", fontsize=FONT)
        axs[1].set_ylim(-185, 185)
        axs[1].set_yticks([-180, -90, 0, 90, 180])
    axs[-1].set_xlabel("frequency f (Hz)", fontsize=FONT)
    _legend(axs[0], loc="best")
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 6. densities

def densities(samples: Mapping, *, bins=50, range=None, gaussian: bool = True, xlabel: Optional[str] = None,
              title: Optional[str] = None):
    """Probability density histograms of several signals (`samples`: label →
    array) on shared bins (``np.histogram_bin_edges`` over all of them, or
    over `range`), each beside the Gaussian of its own mean and standard
    deviation (``roughride.stats``). `xlabel`: the quantity and unit."""
    if not samples:
        raise ValueError("no samples to draw")
    arrays = {k: np.asarray(v, dtype=float).ravel() for k, v in samples.items()}
    edges = np.histogram_bin_edges(np.concatenate(list(arrays.values())), bins=bins, range=range)
    fig = _new_figure(3.8)
    ax = _axes(fig)[0, 0]
    xs = np.linspace(edges[0], edges[-1], 400)
    for i, (label, x) in enumerate(arrays.items()):
        density, _ = np.histogram(x, bins=edges, density=True)
        ax.stairs(density, edges, color=f"C{i}", lw=1.0, fill=False, label=label, gid=f"density:{label}")
        ax.stairs(density, edges, color=f"C{i}", alpha=0.12, fill=True)
        if gaussian:
            st = roughride.stats(np.ascontiguousarray(x))
            mu, sd = float(st["mean"]), float(st["std"])
            if sd > 0:
                ax.plot(xs, np.exp(-0.5 * ((xs - mu) / sd) ** 2) / (sd * math.sqrt(2 * math.pi)), "--",
                        color=f"C{i}", lw=0.9, label=f"Gaussian, μ = {mu:.3g}, σ = {sd:.3g}",
                        gid=f"gaussian:{label}")
    ax.set_xlim(edges[0], edges[-1])
    ax.set_xlabel(xlabel or "value", fontsize=FONT)
    unit = xlabel.rsplit("(", 1)[1].rstrip(")") if xlabel and "(" in xlabel else None
    if unit and unit != "–":
        ylabel = f"probability density (1/({unit}))" if "/" in unit else f"probability density (1/{unit})"
    else:
        ylabel = "probability density"
    ax.set_ylabel(ylabel, fontsize=FONT)
    _legend(ax, loc="upper right")
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 7. figures against speed

def speed_cases(sweep: Mapping) -> list[Mapping]:
    """The results of a sweep that differ from the nominal case only in speed
    (the nominal and its "speed=…" cases), sorted by speed."""
    results = list(sweep["results"])
    nominal_name = sweep.get("nominal", results[0]["case"] if results else None)
    nominal = next((r for r in results if r["case"] == nominal_name), None)
    if nominal is None:
        raise ValueError("the sweep has no nominal case")

    def same_but_speed(r):
        return all(r.get(k) == nominal.get(k) for k in ("parameters", "road", "seed"))

    chosen = [r for r in results if r is nominal or (str(r["case"]).startswith("speed=") and same_but_speed(r))]
    return sorted(chosen, key=lambda r: float(r["speed_kmh"]))


def rms_vs_speed(sweep: Mapping, figures=("aw_z",), *, cases=None, title: Optional[str] = None):
    """Headline figures of a ``sweep()`` result against speed: the nominal
    case and its "speed=…" cases (or the named `cases`), sorted by speed,
    one panel per figure with its unit."""
    figures = _as_list(figures) or ["aw_z"]
    if cases is None:
        rows = speed_cases(sweep)
    else:
        by_name = {r["case"]: r for r in sweep["results"]}
        missing = [c for c in cases if c not in by_name]
        if missing:
            raise ValueError(f"no case {missing[0]!r} in the sweep (cases: {', '.join(by_name)})")
        rows = sorted((by_name[c] for c in cases), key=lambda r: float(r["speed_kmh"]))
    speeds = np.array([float(r["speed_kmh"]) for r in rows])
    fig = _new_figure(min(1.0 + 2.0 * len(figures), 9.5))
    axs = _axes(fig, len(figures), 1, sharex=True)[:, 0]
    for ax, name in zip(axs, figures):
        if not all(name in r["figures"] for r in rows):
            raise ValueError(f"no figure {name!r} in the sweep (figures: {', '.join(rows[0]['figures'])})")
        y = np.array([np.nan if r["figures"][name] is None else float(r["figures"][name]) for r in rows])
        ax.plot(speeds, y, "o-", ms=4, lw=1.0, color="C0", gid=f"figure:{name}",
                label=f"{sweep.get('model', '')}, {rows[0].get('road', '')}".strip(", "))
        ax.set_ylabel(_label(FIGURE_NAMES.get(name, name), FIGURE_UNITS.get(name)), fontsize=FONT)
    _legend(axs[0], loc="best")
    axs[-1].set_xlabel("speed (km/h)", fontsize=FONT)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 8. impact segments

def _measure(block: Mapping, name: str):
    """A measure of an impact segment (or its total): a top-level key, one of
    seat or safety, or a dotted path; a dict of numbers (IRI per track) as is."""
    if "." in name:
        v: Any = block
        for part in name.split("."):
            if not isinstance(v, Mapping) or part not in v:
                raise KeyError(name)
            v = v[part]
        return v
    for where in (block, block.get("seat", {}), block.get("safety", {})):
        if name in where:
            return where[name]
    raise KeyError(name)


def impact_segments(report: Mapping, measures=("iri", "aw", "dlc", "road_damage_factor", "energy_per_km_J"),
                    *, title: Optional[str] = None):
    """Each measure of an ``impact()`` report per segment along the road (a
    step per segment, from its start_m to end_m; km when the road is 2 km or
    longer), one panel per measure, the whole road's value dashed."""
    segs = list(report["segments"])
    if not segs:
        raise ValueError("the impact report has no segments")
    measures = _as_list(measures)
    km = float(segs[-1]["end_m"]) - float(segs[0]["start_m"]) >= 2000
    scale = 1e-3 if km else 1.0
    starts = np.array([float(s["start_m"]) for s in segs]) * scale
    ends = np.array([float(s["end_m"]) for s in segs]) * scale
    contiguous = np.allclose(starts[1:], ends[:-1])
    fig = _new_figure(min(0.9 + 1.45 * len(measures), 9.5))
    axs = _axes(fig, len(measures), 1, sharex=True)[:, 0]
    for ax, name in zip(axs, measures):
        try:
            values = [_measure(s, name) for s in segs]
            total = _measure(report["total"], name) if "total" in report else None
        except KeyError:
            raise ValueError(f"no measure {name!r} in the impact report's segments") from None
        series = ({k: [v[k] for v in values] for k in values[0]} if isinstance(values[0], Mapping)
                  else {None: values})
        totals = total if isinstance(total, Mapping) else {None: total}
        several = len(series) > 1
        drawn = []
        for i, (track, vals) in enumerate(series.items()):
            y = np.array([np.nan if v is None else float(v) for v in vals])
            drawn.append(y)
            label = track if several else None
            gid = f"segments:{name}" + (f":{track}" if track else "")
            if contiguous:
                ax.stairs(y, np.append(starts, ends[-1]), color=f"C{i}", lw=1.1, label=label, gid=gid,
                          baseline=None)
            else:
                ax.hlines(y, starts, ends, color=f"C{i}", lw=1.1, label=label, gid=gid)
            t = totals.get(track) if totals else None
            if t is not None:
                drawn.append(np.array([float(t)]))
                ax.axhline(float(t), ls="--", lw=0.9, color=f"C{i}",
                           gid=f"total:{name}" + (f":{track}" if track else ""),
                           label=f"whole road{' ' + track if several else ''}")
        allv = np.concatenate(drawn)
        allv = allv[np.isfinite(allv)]
        if allv.size:
            lo, hi = float(allv.min()), float(allv.max())
            pad = 0.12 * (hi - lo) if hi > lo else 0.05 * abs(hi) or 0.05
            ax.set_ylim(lo - pad, hi + 1.8 * pad)
        ax.set_ylabel(_label(FIGURE_NAMES.get(name, name), FIGURE_UNITS.get(name.split(".")[-1])), fontsize=FONT)
        _legend(ax, loc="upper right", ncols=3)
    axs[-1].set_xlabel("distance (km)" if km else "distance (m)", fontsize=FONT)
    axs[-1].set_xlim(starts[0], ends[-1])
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 9. coherence

def coherence(data, target=None, *, segment: int = 0, track_width: float = 0.0, title: Optional[str] = None):
    """Magnitude-squared coherence of the left and right tracks against
    spatial frequency (log n): a ``track_coherence()`` dict, or a two-track
    Road (computed by ``roughride.track_coherence(road, segment, target,
    track_width)``: `segment` its Welch segment in samples, 0 the library's);
    the model's target coherence dashed when present."""
    if isinstance(data, (roughride.Road, str, os.PathLike)):
        data = _lib("track_coherence")(_road(data), segment=segment, target=target,
                                       track_width=track_width)
    n = np.asarray(data["n"], dtype=float)
    g = np.asarray(data["coherence"], dtype=float)
    keep = n > 0
    fig = _new_figure(3.6)
    ax = _axes(fig)[0, 0]
    ax.semilogx(n[keep], g[keep], lw=0.9, color="C0", label="estimate (left, right)", gid="coherence")
    tg = data.get("target")
    if tg is not None:
        ax.semilogx(n[keep], np.asarray(tg, dtype=float)[keep], "--", lw=1.2, color="C3",
                    label=f"target{': ' + target if isinstance(target, str) else ''}", gid="target")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("spatial frequency n (cycles/m)", fontsize=FONT)
    ax.set_ylabel("coherence γ² (–)", fontsize=FONT)
    _legend(ax, loc="upper right")
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 10. mode shapes

def mode_shapes(model, modes=None, *, count: int = 6, scale: Optional[float] = None,
                title: Optional[str] = None):
    """Side views (x-z) of the model's first `count` modes (or `modes`: Mode
    objects or 1-based indices): each body a line through its points (sorted
    by x) at rest (grey) and displaced by the mode shape (coloured; the
    points' vertical and longitudinal displacements ``sketch["vertical"] @
    shape``, ``sketch["longitudinal"] @ shape`` from ``model.sketch``),
    largest displacement `scale` m (default 8 % of the vehicle's length),
    tyres as marks at their wheel points with a line to the ground."""
    if not hasattr(model, "sketch"):
        raise NotImplementedError("Model.sketch is missing from this roughride build (rebuild the package)")
    sketch = model.sketch
    all_modes = None
    if modes is None:
        all_modes = roughride.modes(model)
        chosen = list(all_modes)[:count]
    else:
        chosen = []
        for m in modes:
            if isinstance(m, (int, np.integer)):
                all_modes = all_modes if all_modes is not None else roughride.modes(model)
                chosen.append(all_modes[int(m) - 1])
            else:
                chosen.append(m)
    if not chosen:
        raise ValueError("no mode to draw")
    pos = np.asarray(sketch["position"], dtype=float)
    body = np.asarray(sketch["body"], dtype=int)
    names = list(sketch["points"])
    vertical = np.asarray(sketch["vertical"], dtype=float)
    longitudinal = np.asarray(sketch["longitudinal"], dtype=float)
    body_names = list(sketch["body_names"])
    tyre_pts = [i for i, p in enumerate(names) if p.startswith("tire:")]
    x, z = pos[:, 0], pos[:, 2]
    length = max(float(np.ptp(x)), 1e-3)
    height = max(float(np.ptp(z)), 1e-3)
    ground = min(0.0, float(z.min())) - (0.08 * height if tyre_pts and z[tyre_pts].min() <= 0 else 0.0)
    amp = scale if scale is not None else 0.08 * max(length, height)
    ncols = 2 if len(chosen) > 1 else 1
    nrows = math.ceil(len(chosen) / ncols)
    panel_h = max(1.2, min(2.4, WIDTH / ncols * (height + 2 * amp + abs(ground)) / (length + 2 * amp) + 0.7))
    fig = _new_figure(min(0.6 + panel_h * nrows, 9.8))
    axs = _axes(fig, nrows, ncols)
    xs_all, zs_all = [x, np.array([x.min(), x.max()])], [z, np.array([ground])]
    for k, ax in enumerate(axs.flat):
        if k >= len(chosen):
            ax.set_visible(False)
            continue
        m = chosen[k]
        shape = np.real(np.asarray(m.shape))
        dz, dxl = vertical @ shape, longitudinal @ shape
        peak = float(np.max(np.abs(np.concatenate([dz, dxl])))) or 1.0
        s = amp / peak
        xd, zd = x + s * dxl, z + s * dz
        xs_all.append(xd)
        zs_all.append(zd)
        ax.axhline(ground, color="0.4", lw=0.8)
        for b in sorted(set(body.tolist()) - {-1}):
            idx = np.where(body == b)[0]
            idx = idx[np.argsort(x[idx], kind="stable")]
            ax.plot(x[idx], z[idx], "-", color="0.7", lw=1.6, marker=".", ms=3,
                    gid=f"rest:{body_names[b] if b < len(body_names) else b}")
            one_point = np.ptp(x[idx]) < 1e-9      # a body drawn as a point (a seat, an axle): a square
            ax.plot(xd[idx], zd[idx], "-", color=f"C{b % 10}", lw=1.6, marker="s" if one_point else ".",
                    ms=5 if one_point else 3,
                    gid=f"mode{m.index}:{body_names[b] if b < len(body_names) else b}")
        for i in tyre_pts:
            ax.plot([xd[i], x[i]], [zd[i], ground], "-", color="k", lw=0.7)
            ax.plot(xd[i], zd[i], "o", mfc="none", mec="k", ms=6, gid=f"tyre:{names[i][5:]}")
        ax.set_title(f"mode {m.index}: {m.undamped_hz:.2f} Hz, ζ = {m.damping_ratio:.2f}, {m.dominant}",
                     fontsize=FONT)
    # the same limits in every panel, equal scales on x and z
    xa, za = np.concatenate(xs_all), np.concatenate(zs_all)
    pad = 0.05 * max(np.ptp(xa), np.ptp(za))
    for ax in axs.flat:
        ax.set_xlim(xa.min() - pad, xa.max() + pad)
        ax.set_ylim(za.min() - pad, za.max() + pad)
        ax.set_aspect("equal", adjustable="datalim")
    for ax in axs[-1, :]:
        ax.set_xlabel("x (m)", fontsize=FONT)
    for ax in axs[:, 0]:
        ax.set_ylabel("z (m)", fontsize=FONT)
    _title(fig, title if title is not None else f"{model.name}: mode shapes (largest displacement {amp:.2g} m)")
    return fig


# ----------------------------------------------------------------------------- 11. the road inferred from the ride

def _infer_series(result: Mapping) -> Mapping:
    """The "series" block of a ``road infer`` result (or that block itself)."""
    if not isinstance(result, Mapping):
        raise TypeError(f"expected a road infer result (a mapping), not {type(result).__name__}")
    if "series" in result:
        return result["series"]
    if "x_m" in result or "channels" in result:
        return result
    raise ValueError("the result has no series (positions, profiles and channels)")


def _along(x: np.ndarray) -> tuple[np.ndarray, str]:
    """Positions in m, or in km for 2 km and longer, with the axis label."""
    km = x.size > 1 and float(x[-1] - x[0]) >= 2000
    return (x * 1e-3, "distance x (km)") if km else (x, "distance x (m)")


def _finite(values) -> np.ndarray:
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


def _headroom(ax, values: Sequence[np.ndarray], share: float = 0.35) -> None:
    """Y limits about the drawn values with room above them for the legend."""
    allv = np.concatenate([np.ravel(v) for v in values]) if values else np.array([])
    allv = allv[np.isfinite(allv)]
    if not allv.size:
        return
    lo, hi = float(allv.min()), float(allv.max())
    rng = hi - lo if hi > lo else (abs(hi) or 1.0)
    ax.set_ylim(lo - 0.05 * rng, hi + share * rng)


def _within(x: np.ndarray, span) -> np.ndarray:
    """The points of x inside `span` (lo, hi), all of them without one."""
    if span is None:
        return np.ones(x.shape, dtype=bool)
    lo, hi = (float(v) for v in span)
    keep = (x >= lo) & (x <= hi)
    if keep.sum() < 2:
        raise ValueError(f"fewer than two points between {lo:g} and {hi:g}")
    return keep


def road_estimate(result: Mapping, tracks=None, *, sigmas: float = 2.0, span=None, title: Optional[str] = None):
    """The road a ``road infer`` result estimated, one panel per track (or
    `tracks`): the estimated elevation (mm, high-passed as the result says)
    with its ±`sigmas` σ band from the estimate's own standard deviation, and
    the true elevation over it where the result carries one (``true_m``).
    `span`: (from, to) in m, a close-up. `result`: the result dict with
    ``series`` (``x_m``, ``tracks`` → ``z_m``, ``sd_m``, ``true_m``), or that
    series block."""
    series = _infer_series(result)
    if "x_m" not in series or not series.get("tracks"):
        raise ValueError("the series have no estimated profile (x_m and tracks)")
    x_all = np.asarray(series["x_m"], dtype=float)
    names = _as_list(tracks) or list(series["tracks"])
    for name in names:
        if name not in series["tracks"]:
            raise ValueError(f"no track {name!r} in the series (tracks: {', '.join(series['tracks'])})")
    keep = _within(x_all, span)
    x = x_all[keep]
    xs, xlabel = _along(x)
    highpass = result.get("highpass_m") if result is not series else None
    several = len(names) > 1
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    for ax, name in zip(axs, names):
        tr = series["tracks"][name]

        def column(key: str, what: str) -> np.ndarray:
            v = np.asarray(tr[key], dtype=float)
            if v.shape != x_all.shape:
                raise ValueError(f"track {name!r} has {v.size} {what} for {x_all.size} positions")
            return v[keep] * 1e3

        z = column("z_m", "elevations")
        drawn = [z]
        if tr.get("sd_m") is not None:
            sd = column("sd_m", "standard deviations")
            ax.fill_between(xs, z - sigmas * sd, z + sigmas * sd, color="C0", alpha=0.25, lw=0, zorder=1,
                            label=f"estimate ± {sigmas:g}σ", gid=f"band:{name}")
            drawn += [z - sigmas * sd, z + sigmas * sd]
        if tr.get("true_m") is not None:
            zt = column("true_m", "true elevations")
            ax.plot(xs, zt, lw=0.6, color="k", zorder=2, label="true profile", gid=f"true:{name}")
            drawn.append(zt)
        ax.plot(xs, z, lw=0.7, color="C0", zorder=3, gid=f"estimate:{name}",
                label="estimate" + (f", high-passed at {float(highpass):g} m" if highpass else ""))
        ax.set_ylabel(f"{name}: elevation (mm)" if several else "elevation (mm)", fontsize=FONT)
        _headroom(ax, drawn)
        _legend(ax, loc="upper right", ncols=3)
    axs[-1].set_xlabel(xlabel, fontsize=FONT)
    axs[-1].set_xlim(float(xs[0]), float(xs[-1]))
    _title(fig, title)
    return fig


def iri_segments(result: Mapping, tracks=None, *, title: Optional[str] = None):
    """The IRI a ``road infer`` result gives per segment, one panel per track
    (or `tracks`): each segment's estimate at its middle with its 95 %
    interval as a bar, the true IRI over the segment where the result carries
    it (``iri_true``), the whole record's estimate dashed with its interval
    shaded. `result`: the result dict (``tracks`` → ``segments``)."""
    all_tracks = result.get("tracks") if isinstance(result, Mapping) else None
    if not all_tracks:
        raise ValueError("the result has no tracks")
    names = _as_list(tracks) or list(all_tracks)
    for name in names:
        if name not in all_tracks:
            raise ValueError(f"no track {name!r} in the result (tracks: {', '.join(all_tracks)})")
        if not all_tracks[name].get("segments"):
            raise ValueError(f"track {name!r} has no segments")
    first = all_tracks[names[0]]["segments"]
    km = float(first[-1]["end_m"]) - float(first[0]["start_m"]) >= 2000
    scale = 1e-3 if km else 1.0
    several = len(names) > 1
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    lo_x, hi_x = math.inf, -math.inf
    for ax, name in zip(axs, names):
        tr = all_tracks[name]
        segs = tr["segments"]
        starts = np.array([float(s["start_m"]) for s in segs]) * scale
        ends = np.array([float(s["end_m"]) for s in segs]) * scale
        lo_x, hi_x = min(lo_x, float(starts[0])), max(hi_x, float(ends[-1]))
        iri = _finite(s.get("iri") for s in segs)
        lo = _finite(s.get("iri_lo") for s in segs)
        hi = _finite(s.get("iri_hi") for s in segs)
        drawn = [iri, lo, hi]
        if tr.get("iri") is not None:
            whole = float(tr["iri"])
            if tr.get("iri_lo") is not None and tr.get("iri_hi") is not None:
                ax.axhspan(float(tr["iri_lo"]), float(tr["iri_hi"]), color="C0", alpha=0.1, lw=0, zorder=0,
                           gid=f"whole_interval:{name}")
            ax.axhline(whole, ls="--", lw=0.9, color="C0", zorder=1, gid=f"whole:{name}",
                       label=f"whole record: {whole:.2f} m/km")
            drawn.append(np.array([whole]))
        if any(s.get("iri_true") is not None for s in segs):
            truth = _finite(s.get("iri_true") for s in segs)
            ax.hlines(truth, starts, ends, color="k", lw=1.3, zorder=2, label="true IRI", gid=f"true:{name}")
            drawn.append(truth)
        if tr.get("iri_true") is not None:
            ax.axhline(float(tr["iri_true"]), ls=":", lw=1.0, color="k", zorder=1, gid=f"whole_true:{name}",
                       label=f"whole record, true: {float(tr['iri_true']):.2f} m/km")
            drawn.append(np.array([float(tr["iri_true"])]))
        err = np.vstack([np.where(np.isfinite(lo), iri - lo, 0.0), np.where(np.isfinite(hi), hi - iri, 0.0)])
        ax.errorbar(0.5 * (starts + ends), iri, yerr=np.clip(err, 0.0, None), fmt="o", ms=3.5, color="C0",
                    elinewidth=1.1, capsize=3, zorder=3, label="estimate, 95 % interval", gid=f"iri:{name}")
        allv = np.concatenate(drawn)
        allv = allv[np.isfinite(allv)]
        if allv.size:
            vmin, vmax = float(allv.min()), float(allv.max())
            pad = 0.12 * (vmax - vmin) if vmax > vmin else 0.05 * abs(vmax) or 0.05
            ax.set_ylim(max(0.0, vmin - pad), vmax + 2.2 * pad)
        ax.set_ylabel(f"IRI {name} (m/km)" if several else "IRI (m/km)", fontsize=FONT)
        _legend(ax, loc="upper right", ncols=2)
    axs[-1].set_xlabel("distance (km)" if km else "distance (m)", fontsize=FONT)
    axs[-1].set_xlim(lo_x, hi_x)
    _title(fig, title)
    return fig


def _fit_channels(result: Mapping, channels, need: str) -> tuple[Mapping, list[str], Mapping]:
    series = _infer_series(result)
    chans = series.get("channels") or {}
    if not chans:
        raise ValueError("the series have no channels")
    names = _as_list(channels) or [c for c, v in chans.items() if need in v]
    if not names:
        raise ValueError(f"no channel of the series has {need!r}")
    for c in names:
        if c not in chans:
            raise ValueError(f"no channel {c!r} in the series (channels: {', '.join(chans)})")
        if need not in chans[c]:
            raise ValueError(f"channel {c!r} has no {need!r}")
    fit = result.get("fit", {}) if result is not series else {}
    return chans, names, fit or {}


def response_fit(result: Mapping, channels=None, *, remove_mean: bool = True, span=None,
                 title: Optional[str] = None):
    """Each measured channel of a ``road infer`` result against the model
    re-simulated on the estimated road, in time, one panel per channel (or
    `channels`), with the channel's R² in the legend. ``remove_mean``: both
    signals about their own means over the whole record, as R² compares them
    (a sensor's offset then does not push the curves apart). `span`: (from,
    to) in s, a close-up. `result`: the result dict with ``series`` →
    ``channels`` → ``t_s``, ``measured``, ``resimulated``, ``unit``."""
    chans, names, fit = _fit_channels(result, channels, "measured")
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    t0, t1 = math.inf, -math.inf
    for ax, c in zip(axs, names):
        ch = chans[c]
        t = np.asarray(ch["t_s"], dtype=float)
        m = np.asarray(ch["measured"], dtype=float)
        r = np.asarray(ch["resimulated"], dtype=float)
        if not (t.shape == m.shape == r.shape) or t.size < 2:
            raise ValueError(f"channel {c!r}: {t.size} times, {m.size} measured and {r.size} re-simulated values")
        if remove_mean:
            m, r = m - np.mean(m), r - np.mean(r)
        keep = _within(t, span)
        t, m, r = t[keep], m[keep], r[keep]
        t0, t1 = min(t0, float(t[0])), max(t1, float(t[-1]))
        r2 = (fit.get(c) or {}).get("r2")
        ax.plot(t, m, lw=0.6, color="C0", label="measured", gid=f"measured:{c}")
        ax.plot(t, r, lw=0.6, color="C1", alpha=0.85, gid=f"resimulated:{c}",
                label="re-simulated on the estimated road" + (f", R² = {float(r2):.2f}" if r2 is not None else ""))
        name = c  # the caption says both are about their means
        ax.set_ylabel(_label(name, ch.get("unit")), fontsize=FONT)
        _headroom(ax, [m, r])
        _legend(ax, loc="upper right", ncols=2)
    axs[-1].set_xlabel("time t (s)", fontsize=FONT)
    axs[-1].set_xlim(t0, t1)
    _title(fig, title)
    return fig


def response_fit_psd(result: Mapping, channels=None, *, title: Optional[str] = None):
    """The PSDs a ``road infer`` result gives of each measured channel and of
    the model re-simulated on the estimated road, log-log, one panel per
    channel (or `channels`). `result`: the result dict with ``series`` →
    ``channels`` → ``psd`` (``f_hz``, ``measured``, ``resimulated``,
    ``unit``)."""
    chans, names, _ = _fit_channels(result, channels, "psd")
    fig = _new_figure(min(1.1 + 2.1 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    for ax, c in zip(axs, names):
        p = chans[c]["psd"]
        f = np.asarray(p["f_hz"], dtype=float)
        pm = np.asarray(p["measured"], dtype=float)
        pr = np.asarray(p["resimulated"], dtype=float)
        if not (f.shape == pm.shape == pr.shape):
            raise ValueError(f"channel {c!r}: {f.size} frequencies, {pm.size} measured and {pr.size} re-simulated "
                             "PSD values")
        for values, colour, label, gid in ((pm, "C0", "measured", "measured"),
                                           (pr, "C1", "re-simulated on the estimated road", "resimulated")):
            keep = (f > 0) & (values > 0)
            if not keep.any():
                raise ValueError(f"channel {c!r}: no positive {gid} PSD to draw on log axes")
            ax.loglog(f[keep], values[keep], lw=0.9, color=colour, label=label, gid=f"psd:{gid}:{c}")
        unit = p.get("unit") or f"{_squared(chans[c].get('unit'))}/Hz"
        ax.set_ylabel(f"PSD of {c} ({unit_text(unit)})", fontsize=FONT)
        _legend(ax, loc="lower left")
    axs[-1].set_xlabel("frequency f (Hz)", fontsize=FONT)
    _title(fig, title)
    return fig


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m roughride.plot``: see ``--help``."""
    from ._plot_cli import main as cli_main
    return cli_main(argv)


if __name__ == "__main__":
    import sys
    sys.exit(main())
