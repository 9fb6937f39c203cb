"""Figures of signals: time histories, PSDs, one-third octaves against ISO 2631
(1978) and amplitude distributions, of one run or several overlaid. Part of
roughride.plot."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Optional, Sequence

import numpy as np

import roughride

from ._plot_base import (  # noqa: F401
    FIGURE_NAMES, FIGURE_UNITS, FONT, ISO8608_CLASSES, ISO8608_N0, ISO8608_W, KIND_NAMES, KIND_STYLES,
    TICK, WIDTH, _as_list, _axes, _fs_of, _label, _legend, _lib, _new_figure, _road,
    _Run, _squared, _title, unit_text,
)


# ----------------------------------------------------------------------------- several runs

# One colour per channel, a line style per run (source): measured solid, simulated dashed, …
LINESTYLES = ("-", "--", ":", "-.")


def _is_run(d) -> bool:
    return isinstance(d, roughride.SimulationResult) or (isinstance(d, Mapping) and "t" in d)


def _runs(data) -> Optional[list]:
    """Several runs (a list of SimulationResults or mappings with t), or None."""
    if isinstance(data, (list, tuple)) and data and all(_is_run(d) for d in data):
        return [_Run(d) for d in data]
    return None


def _describe(run: "_Run") -> dict:
    """What a run says of itself: its model and speed (a SimulationResult's summary)."""
    sm = getattr(run, "summary", None) or {}
    out = {}
    if sm.get("model"):
        out["model"] = str(sm["model"])
    if sm.get("speed_kmh") is not None:
        out["speed"] = f"{float(sm['speed_kmh']):.4g} km/h"
    return out


def run_labels(runs: Sequence, labels=None) -> list[str]:
    """Legend labels of several runs: the given `labels`, else what differs
    between the runs (their speed, their model), else "run 1", "run 2" …"""
    if labels is not None:
        labels = [str(v) for v in labels]
        if len(labels) != len(runs):
            raise ValueError(f"{len(labels)} labels for {len(runs)} runs")
        return labels
    described = [_describe(r) for r in runs]
    keys = [k for k in ("speed", "model") if len({d.get(k) for d in described}) > 1]
    if keys:
        return [", ".join(d.get(k, "?") for k in keys) for d in described]
    return [f"run {i + 1}" for i in range(len(runs))]


def default_title(run: "_Run", road=None) -> Optional[str]:
    """A title from what made the run: its model, speed and road."""
    d = _describe(run)
    if not d:
        return None
    parts = [d.get("model", "")]
    if "speed" in d:
        parts.append(f"at {d['speed']}")
    source = getattr(road, "source", None) if road is not None and not isinstance(road, str) else road
    if source:
        parts.append(f"over {source}")
    return " ".join(p for p in parts if p)


def _apply_limits(ax, xlim, xscale, yscale) -> None:
    if xscale:
        ax.set_xscale(xscale)
    if yscale:
        ax.set_yscale(yscale)
    if xlim is not None:
        lo, hi = (float(v) for v in xlim)
        if not hi > lo:
            raise ValueError(f"the axis range {lo:g}:{hi:g} is empty")
        ax.set_xlim(lo, hi)


# ----------------------------------------------------------------------------- 1. time history

def time_history(result, channels=None, road=None, *, against: str = "t", labels=None, xlim=None,
                 detrend_road: bool = True, title: Optional[str] = None):
    """Stacked time histories of `channels` (default: all) sharing the
    abscissa (``against="t"``: time in s, ``"x"``: distance in m), each with
    its unit. `result`: one run, or a list of runs overlaid (one colour per
    channel, a line style per run; `labels` name them, by default by what
    differs: "60 km/h"). With `road` (a :class:`roughride.Road` or profile
    file) a bottom panel of the road's elevation (mm) under the first run:
    the profile's samples between its first and last position, placed on
    the time axis through its x(t), about their least-squares line
    (``detrend_road=False``: as measured). `xlim`: the abscissa's range.
    The title defaults to the model, speed and road."""
    runs = _runs(result)
    several = runs is not None
    runs = runs or [_Run(result)]
    names = run_labels(runs, labels) if several else [None]
    run = runs[0]
    chosen = run.pick(channels)
    for r in runs[1:]:
        r.pick(chosen)
    if against not in ("t", "x"):
        raise ValueError(f"against must be 't' or 'x', not {against!r}")
    if (against == "x" or road is not None) and any(r.x is None for r in runs):
        raise ValueError("the run has no 'x' (position) column, needed against x and for the road panel")
    n = len(chosen) + (road is not None)
    fig = _new_figure(min(1.0 + 1.25 * n, 9.5))
    axs = _axes(fig, n, 1, sharex=True)[:, 0]
    for ci, (ax, c) in enumerate(zip(axs, chosen)):
        for si, (r, name) in enumerate(zip(runs, names)):
            abscissa = r.t if against == "t" else r.x
            ax.plot(abscissa, r.values[c], lw=0.6, color=f"C{ci % 10}" if several else "C0",
                    ls=LINESTYLES[si % len(LINESTYLES)], label=name,
                    gid=f"channel:{c}" + (f":{name}" if several else ""))
        ax.set_ylabel(_label(c, run.units.get(c)), fontsize=FONT)
        if several:
            _legend(ax, loc="upper right", ncols=min(len(runs), 4))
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
            z = np.asarray(rd[name])[inside]
            if detrend_road and z.size >= 2:
                z = z - np.polyval(np.polyfit(xs, z, 1), xs)
            ax.plot(pos, z * 1e3, lw=0.6, color=f"C{i + 1}", label=name, gid=f"road:{name}")
        ax.set_ylabel("road, detrended (mm)" if detrend_road else "road (mm)", fontsize=FONT)
        if len(rd.track_names) > 1:
            _legend(ax, loc="upper right", ncols=len(rd.track_names))
    axs[-1].set_xlabel("time t (s)" if against == "t" else "distance x (m)", fontsize=FONT)
    first = run.t if against == "t" else run.x
    axs[-1].set_xlim(float(first[0]), float(first[-1]))
    _apply_limits(axs[-1], xlim, None, None)
    for ax in axs:
        ax.yaxis.set_label_coords(-0.09, 0.5)
    _title(fig, title if title is not None else default_title(run, road))
    return fig


# ----------------------------------------------------------------------------- 3. acceleration PSD

def _spectral_list(data) -> Optional[list]:
    if isinstance(data, Mapping) and "frequency_hz" in data and "channels" in data:
        return [data]
    if isinstance(data, (list, tuple)) and data and all(
            isinstance(d, Mapping) and "frequency_hz" in d and "channels" in d for d in data):
        return list(data)
    return None


def _psd_curves(data, channels, fs, units=None, segment=None, labels=None) -> list[tuple]:
    """(label, f, psd, unit of the signal, colour index, line-style index) per
    curve; `labels` name the runs of a list of runs."""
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
                curves.append((label, np.asarray(s["frequency_hz"]), np.asarray(ch["psd"]), ch.get("unit", ""),
                               len(curves), 0))
        return curves
    if isinstance(data, Mapping) and "frequency_hz" in data and "psd" in data:   # a psd() dict
        return [("PSD", np.asarray(data["frequency_hz"]), np.asarray(data["psd"]), (units or {}).get("PSD", ""), 0, 0)]
    runs = _runs(data)
    if runs is not None or _is_run(data):
        several = runs is not None
        runs = runs or [_Run(data)]
        names = run_labels(runs, labels) if several else [None]
        chosen = runs[0].pick(channels) if channels else runs[0].acceleration_channels()
        for si, (run, name) in enumerate(zip(runs, names)):
            rate = run.rate or _fs_of(run.t)
            for ci, c in enumerate(run.pick(chosen)):
                p = roughride.psd(np.ascontiguousarray(run.values[c], dtype=float), rate, segment)
                curves.append((c if name is None else f"{c}, {name}", np.asarray(p["frequency_hz"]),
                               np.asarray(p["psd"]), (units or {}).get(c) or run.units.get(c, ""), ci, si))
        return curves
    if isinstance(data, Mapping):
        if fs is None:
            raise ValueError("signals given as a mapping need fs (Hz)")
        names = _as_list(channels) or list(data)
        for c in names:
            if c not in data:
                raise ValueError(f"no signal {c!r} (signals: {', '.join(data)})")
            rate = fs[c] if isinstance(fs, Mapping) else fs
            p = roughride.psd(np.ascontiguousarray(data[c], dtype=float), float(rate), segment)
            curves.append((c, np.asarray(p["frequency_hz"]), np.asarray(p["psd"]), (units or {}).get(c, ""),
                           len(curves), 0))
        return curves
    raise TypeError(f"cannot take PSDs of a {type(data).__name__}")


def acceleration_psd(data, channels=None, *, fs=None, units=None, labels=None, segment=None, band=None,
                     xscale: str = "log", yscale: str = "log", title: Optional[str] = None):
    """PSDs, one panel per unit: `data` a ``spectral()`` dict (or a list of
    them: one curve per speed), a SimulationResult (Welch PSDs by
    ``roughride.psd``, `segment` samples a segment; default channels: the
    accelerations), a list of runs overlaid (one colour per channel, a line
    style per run, `labels` naming the runs, by default by what differs), or
    a mapping label → signal with `fs` (Hz, or a mapping label → Hz) and
    optional `units` (label → unit). `band` (lo, hi) in Hz limits the
    frequency axis; `xscale`, `yscale`: "log" or "linear"."""
    curves = _psd_curves(data, channels, fs, units, segment, labels)
    if not curves:
        raise ValueError("no channel to draw")
    by_unit: dict[str, list] = {}
    for c in curves:
        by_unit.setdefault(c[3], []).append(c)
    fig = _new_figure(min(1.2 + 2.6 * len(by_unit), 9.5))
    axs = _axes(fig, len(by_unit), 1, sharex=True)[:, 0]
    lo, hi = (float(band[0]), float(band[1])) if band is not None else (0.0, math.inf)
    for ax, (unit, cs) in zip(axs, by_unit.items()):
        shown = []
        for label, f, p, _, ci, si in cs:
            keep = (f > 0) & (p > 0) if yscale == "log" else (f > 0)
            ax.plot(f[keep], p[keep], lw=0.9, color=f"C{ci % 10}", ls=LINESTYLES[si % len(LINESTYLES)], label=label,
                    gid=f"psd:{label}")
            inside = keep & (f >= lo) & (f <= hi)
            if inside.any():
                shown.append(p[inside])
        _apply_limits(ax, band, xscale, yscale)
        if band is not None and shown:   # the vertical range of what lies in the band
            v = np.concatenate(shown)
            top = float(np.max(v))
            ax.set_ylim(max(float(np.min(v[v > 0])) / 2, top * 1e-8) if yscale == "log" else 0, top * 1.6)
        ax.set_ylabel(f"PSD ({_squared(unit)}/Hz)", fontsize=FONT)
        _legend(ax, loc="best")
    axs[-1].set_xlabel("frequency f (Hz)", fontsize=FONT)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 4. one-third octaves

def _one_psd(data, channel, fs, segment=None):
    if isinstance(data, np.ndarray) or (isinstance(data, (list, tuple)) and data and
                                        isinstance(data[0], (int, float, np.floating))):
        if fs is None:
            raise ValueError("a signal given as an array needs fs (Hz)")
        p = roughride.psd(np.ascontiguousarray(data, dtype=float), float(fs), segment)
        return channel or "signal", np.asarray(p["frequency_hz"]), np.asarray(p["psd"]), "m/s^2"
    spectra = _spectral_list(data)
    if channel is None and spectra is not None and len(spectra) == 1:
        channel = (spectra[0].get("iso2631_1978") or {}).get("channel")
    if channel is None and _is_run(data) and not spectra:
        channel = _Run(data).acceleration_channels()[0]
    curves = _psd_curves(data, [channel] if channel else None, fs, None, segment)
    if len(curves) != 1:
        raise ValueError(f"choose one channel of {', '.join(c[0] for c in curves)}")
    return curves[0][:4]


def third_octave(data, channel=None, *, fs=None, exposures=(1, 8),
                 kinds=("reduced_comfort", "fatigue_decreased_proficiency", "exposure_limit"),
                 labels=None, direction: str = "vertical", title: Optional[str] = None):
    """One-third-octave band r.m.s. of an acceleration (from its one-sided
    PSD through ``roughride.third_octave``) against the ISO 2631 (1978)
    boundaries (``roughride.iso2631_1978``, `direction` "vertical" or
    "horizontal") of each `kinds` and `exposures` (hours), log axes.
    `data`: a ``spectral()`` dict (its seat channel by default), a
    SimulationResult (channel default: the first acceleration), a signal
    array with `fs` — drawn as bars — or a list of those overlaid as steps,
    one colour per run named by `labels` (by default by what differs)."""
    items = list(data) if isinstance(data, (list, tuple)) and data and not isinstance(data[0], (int, float)) \
        and all(_is_run(d) or _spectral_list(d) is not None for d in data) else None
    if items is not None:
        names = labels if labels is not None else (run_labels([_Run(d) for d in items]) if all(map(_is_run, items))
                                                   else [f"{float(d.get('speed_kmh', 0)):g} km/h" for d in items])
        if len(names) != len(items):
            raise ValueError(f"{len(names)} labels for {len(items)} runs")
        curves = [(str(n), *_one_psd(d, channel, fs)[1:]) for n, d in zip(names, items)]
    else:
        label, f, p, unit = _one_psd(data, channel, fs)
        curves = [(label, f, p, unit)]
    fig = _new_figure(4.3)
    ax = _axes(fig)[0, 0]
    lower = np.array([])
    for i, (label, f, p, unit) in enumerate(curves):
        bands = _lib("third_octave")(f, p)
        lower, upper, rms = (np.asarray(bands[k], dtype=float) for k in ("lower_hz", "upper_hz", "rms"))
        if len(curves) == 1:
            ax.bar(lower, rms, width=upper - lower, align="edge", color="C0", alpha=0.55, edgecolor="C0", lw=0.6,
                   label=f"{label}, band r.m.s.", gid="bands")
        else:
            ax.stairs(rms, np.append(lower, upper[-1]), color=f"C{i % 10}", lw=1.2, label=label,
                      gid=f"bands:{label}", baseline=None)
    boundary_colour = "C3" if len(curves) > 1 else None
    colours = {e: boundary_colour or f"C{i + 1}" for i, e in enumerate(exposures)}
    styles = dict(KIND_STYLES)
    for kind in kinds:
        for e in exposures:
            b = _lib("iso2631_1978")(exposure_h=float(e), kind=kind, direction=direction)
            ax.loglog(np.asarray(b["nominal_hz"]), np.asarray(b["rms"]), styles.get(kind, "-"),
                      lw=1.0 if len(exposures) == 1 or e == exposures[-1] else 0.7,
                      color=colours[e], gid=f"iso2631_1978:{kind}:{e:g}",
                      label=f"{KIND_NAMES.get(kind, kind)}, {e:g} h")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(min(0.8, float(lower[0]) / 1.1) if lower.size else 0.8, 100)
    ticks = [0.5, 1, 2, 4, 8, 16, 31.5, 63]
    ax.set_xticks([t for t in ticks if t >= ax.get_xlim()[0]])
    ax.set_xticklabels([f"{t:g}" for t in ticks if t >= ax.get_xlim()[0]])
    ax.set_xlabel(f"frequency, one-third-octave band (Hz); ISO 2631 (1978) {direction} boundaries", fontsize=FONT)
    ax.set_ylabel(f"r.m.s. acceleration ({unit_text(curves[0][3] or 'm/s^2')})", fontsize=FONT)
    _legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2)
    _title(fig, title)
    return fig


# ----------------------------------------------------------------------------- 6. densities

def densities(samples: Mapping, *, bins=50, range=None, gaussian: bool = True, cdf: bool = True,
              xlabel: Optional[str] = None, title: Optional[str] = None):
    """Probability density histograms of several signals (`samples`: label →
    array) on shared bins (``np.histogram_bin_edges`` over all of them, or
    over `range`), each beside the Gaussian of its own mean and standard
    deviation (``roughride.stats``); with `cdf`, the empirical distribution
    functions beside them, against the Gaussian ones. `xlabel`: the
    quantity and unit."""
    if not samples:
        raise ValueError("no samples to draw")
    arrays = {k: np.asarray(v, dtype=float).ravel() for k, v in samples.items()}
    edges = np.histogram_bin_edges(np.concatenate(list(arrays.values())), bins=bins, range=range)
    fig = _new_figure(3.8)
    panels = _axes(fig, 1, 2 if cdf else 1)[0]
    ax = panels[0]
    xs = np.linspace(edges[0], edges[-1], 400)
    for i, (label, x) in enumerate(arrays.items()):
        density, _ = np.histogram(x, bins=edges, density=True)
        ax.stairs(density, edges, color=f"C{i}", lw=1.0, fill=False, label=label, gid=f"density:{label}")
        ax.stairs(density, edges, color=f"C{i}", alpha=0.12, fill=True)
        st = roughride.stats(np.ascontiguousarray(x))
        mu, sd = float(st["mean"]), float(st["std"])
        if gaussian and sd > 0:
            ax.plot(xs, np.exp(-0.5 * ((xs - mu) / sd) ** 2) / (sd * math.sqrt(2 * math.pi)), "--",
                    color=f"C{i}", lw=0.9, label=f"Gaussian, μ = {mu:.3g}, σ = {sd:.3g}",
                    gid=f"gaussian:{label}")
        if cdf:
            xsorted = np.sort(x)
            panels[1].plot(xsorted, np.arange(1, xsorted.size + 1) / xsorted.size, lw=1.0, color=f"C{i}",
                           drawstyle="steps-post", label=label, gid=f"cdf:{label}")
            if gaussian and sd > 0:
                g = np.array([0.5 * (1 + math.erf((v - mu) / (sd * math.sqrt(2)))) for v in xs])
                panels[1].plot(xs, g, "--", lw=0.9, color=f"C{i}", gid=f"gaussian_cdf:{label}")
    ax.set_xlim(edges[0], edges[-1])
    ax.set_xlabel(xlabel or "value (the signal's unit)", fontsize=FONT)
    unit = xlabel.rsplit("(", 1)[1].rstrip(")") if xlabel and "(" in xlabel else None
    if unit and unit != "–":
        ylabel = f"probability density (1/({unit}))" if "/" in unit else f"probability density (1/{unit})"
    else:
        ylabel = "probability density (1/the signal's unit)"
    ax.set_ylabel(ylabel, fontsize=FONT)
    _legend(ax, loc="upper right")
    if cdf:
        c = panels[1]
        c.set_xlim(edges[0], edges[-1])
        c.set_ylim(0, 1)
        c.set_xlabel(xlabel or "value (the signal's unit)", fontsize=FONT)
        c.set_ylabel("cumulative probability P(X ≤ x) (–)", fontsize=FONT)
    _title(fig, title)
    return fig
