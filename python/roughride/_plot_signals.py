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
