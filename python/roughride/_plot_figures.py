"""The figures of roughride.plot drawn here rather than in a topic module:
profile PSDs, FRFs, r.m.s. against speed, an impact report's segments,
coherence. Import them from :mod:`roughride.plot`."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any, Optional

import numpy as np

import roughride

from ._plot_base import FIGURE_NAMES, FIGURE_UNITS, FONT, ISO8608_CLASSES, ISO8608_N0, ISO8608_W, TICK, _as_list, _axes, _label, _legend, _lib, _new_figure, _road, _title, sci_text, unit_text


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
                        f"Gd(n0) = {sci_text(iso['gd_n0'])} m³")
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


# ----------------------------------------------------------------------------- 5. FRF

def frf(data, *, phase: bool = True, band=None, labels=None, title: Optional[str] = None):
    """Frequency response: magnitude (log-log) and phase (deg) panels of a
    ``frf()`` dict, a list of them, or a mapping label → frf dict; `band`
    (lo, hi) in Hz limits the frequency axis (and the magnitude's range to
    what lies in it); `labels` name the curves of a list."""
    if isinstance(data, Mapping) and "magnitude" in data:
        items = [(None, data)]
    elif isinstance(data, Mapping):
        items = list(data.items())
    else:
        items = [(None, d) for d in data]
    if labels is not None:
        if len(labels) != len(items):
            raise ValueError(f"{len(labels)} labels for {len(items)} FRFs")
        items = [(str(lab), d) for lab, (_, d) in zip(labels, items)]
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
    if band is not None:
        lo, hi = (float(v) for v in band)
        if not hi > lo:
            raise ValueError(f"the band {lo:g}:{hi:g} Hz is empty")
        axs[0].set_xlim(lo, hi)
        inside = [np.asarray(d["magnitude"], dtype=float)[(np.asarray(d["frequency_hz"]) >= lo)
                                                           & (np.asarray(d["frequency_hz"]) <= hi)] for _, d in items]
        inside = np.concatenate([v[v > 0] for v in inside]) if inside else np.array([])
        if inside.size:
            axs[0].set_ylim(inside.min() / 2, inside.max() * 2)
    _legend(axs[0], loc="best")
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
