"""The impact report's figures from its distributions (``impact(...,
distributions=True)``, ``impact --json --distributions``): the seat's
one-third octaves per axis against ISO 2631 (1978), its PSDs, the tyre
loads per axle and the worst segment's excerpt. Part of roughride.plot."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Optional

import numpy as np

from ._plot_base import (
    FONT, KIND_NAMES, KIND_STYLES, TICK, _axes, _legend, _lib, _new_figure, _squared, _title, unit_text,
)

# Translations in m/s², rotations in rad/s² (the axes the impact report judges).
AXIS_UNITS = {"x": "m/s^2", "y": "m/s^2", "z": "m/s^2", "roll": "rad/s^2", "pitch": "rad/s^2"}
AXIS_NAMES = {"x": "fore-aft (x)", "y": "lateral (y)", "z": "vertical (z)", "roll": "roll", "pitch": "pitch"}


def _distributions(report: Mapping) -> Mapping:
    d = report.get("distributions")
    if not isinstance(d, Mapping):
        raise ValueError("the impact report has no distributions: run impact with distributions=True "
                         "(the CLI: --distributions or --html)")
    return d


def seat_third_octaves(report: Mapping, *, exposure_h: Optional[float] = None,
                       kinds=("reduced_comfort", "fatigue_decreased_proficiency", "exposure_limit"),
                       title: Optional[str] = None):
    """The seat's one-third-octave band r.m.s. per translational axis (bars)
    against the ISO 2631 (1978) boundaries for the daily exposure
    (`exposure_h`, default the report's), vertical for z and horizontal for
    x and y; one panel per axis."""
    d = _distributions(report)
    axes_names = [a for a in ("z", "x", "y") if a in d["seat"]]
    if not axes_names:
        raise ValueError("the report has no translational seat axis")
    hours = float(exposure_h if exposure_h is not None else report.get("exposure_s", 28800) / 3600)
    hours = min(max(hours, 1 / 60), 24.0)
    fig = _new_figure(1.2 + 2.6 * len(axes_names))
    panels = _axes(fig, len(axes_names), 1)[:, 0]
    for ax, name in zip(panels, axes_names):
        s = d["seat"][name]
        centre = np.asarray(s["third_octave"]["nominal_hz"], dtype=float)
        rms = np.asarray(s["third_octave"]["rms"], dtype=float)
        exact = 10 ** (np.round(10 * np.log10(centre)) / 10)  # the exact centres of the nominal bands
        lower, upper = exact * 10 ** -0.05, exact * 10 ** 0.05
        ax.bar(lower, rms, width=upper - lower, align="edge", color="C0", alpha=0.55, edgecolor="C0", lw=0.6,
               label=f"{s['channel']}, band r.m.s.", gid=f"bands:{name}")
        direction = "vertical" if name == "z" else "horizontal"
        for kind in kinds:
            b = _lib("iso2631_1978")(exposure_h=hours, kind=kind, direction=direction)
            ax.loglog(np.asarray(b["nominal_hz"]), np.asarray(b["rms"]), KIND_STYLES.get(kind, "-"), lw=1.0,
                      color="C3", gid=f"iso2631_1978:{name}:{kind}",
                      label=f"{KIND_NAMES.get(kind, kind)}, {hours:g} h")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(0.4, 100)
        ticks = [0.5, 1, 2, 4, 8, 16, 31.5, 63]
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        positive = rms[rms > 0]
        if positive.size:
            ax.set_ylim(positive.min() / 3, None)
        ax.set_ylabel(f"{AXIS_NAMES[name]} r.m.s. ({unit_text('m/s^2')})", fontsize=FONT)
        ax.tick_params(labelsize=TICK)
        _legend(ax, loc="lower right", ncols=2)
    panels[-1].set_xlabel(f"frequency, one-third-octave band (Hz); ISO 2631 (1978) "
                          f"{'vertical' if axes_names == ['z'] else 'vertical (z), horizontal (x, y)'} boundaries",
                          fontsize=FONT)
    _title(fig, title)
    return fig


def seat_psds(report: Mapping, *, title: Optional[str] = None):
    """The seat's acceleration PSD per axis, unweighted and ISO 2631-1
    frequency-weighted (Wk, Wd or We), log–log; one panel per unit."""
    d = _distributions(report)
    by_unit: dict = {}
    for name, s in d["seat"].items():
        by_unit.setdefault(AXIS_UNITS.get(name, "m/s^2"), []).append((name, s))
    fig = _new_figure(1.2 + 2.8 * len(by_unit))
    panels = _axes(fig, len(by_unit), 1)[:, 0]
    for ax, (unit, items) in zip(panels, by_unit.items()):
        for i, (name, s) in enumerate(items):
            f = np.asarray(s["frequency_hz"], dtype=float)
            for values, style, what in ((s["psd"], "-", "unweighted"), (s["weighted_psd"], "--",
                                                                        f"weighted {s['weighting']}")):
                v = np.asarray(values, dtype=float)
                keep = (f > 0) & (v > 0)
                ax.loglog(f[keep], v[keep], style, lw=0.9, color=f"C{i}", gid=f"psd:{name}:{what.split()[0]}",
                          label=f"{AXIS_NAMES.get(name, name)}, {what}")
        # Six decades under the peak, to 100 Hz: the band ISO 2631-1 judges.
        peak = max(float(np.max(np.asarray(s["psd"], dtype=float))) for _, s in items)
        ax.set_xlim(0.1, 100)
        ax.set_ylim(peak * 1e-6, peak * 3)
        ax.set_ylabel(f"acceleration PSD ({_squared(unit)}/Hz)", fontsize=FONT)
        ax.tick_params(labelsize=TICK)
        _legend(ax, loc="lower left", ncols=2)
    panels[-1].set_xlabel(f"frequency (Hz); Welch, {d.get('psd_segment_s', 0):.3g} s segments, "
                          f"{d.get('psd_segments', 0)} averaged", fontsize=FONT)
    _title(fig, title)
    return fig


def _axle_groups(tires: Mapping) -> list:
    """Tyres sharing a longitudinal position (within 5 cm) form an axle."""
    groups: list = []
    for name, t in sorted(tires.items(), key=lambda kv: float(kv[1]["offset_m"])):
        if groups and abs(float(t["offset_m"]) - groups[-1][0]) < 0.05:
            groups[-1][1].append(name)
        else:
            groups.append((float(t["offset_m"]), [name]))
    return groups


def tire_load_distribution(report: Mapping, *, title: Optional[str] = None):
    """Per axle (tyres at one longitudinal position): the distribution of the
    tyre load over its static load, P/P_static (histogram density of the
    axle's tyres pooled), with each axle's highest DLC and lift-off share in
    the legend; the zero-load bin holds the lift-offs."""
    d = _distributions(report)
    tl = d["tire_loads"]
    edges = np.asarray(tl["ratio_edges"], dtype=float)
    groups = _axle_groups(tl["tires"])
    per = report.get("tires", {})
    fig = _new_figure(3.6)
    ax = _axes(fig)[0, 0]
    centres = 0.5 * (edges[1:] + edges[:-1])
    lo, hi = np.inf, 0.0
    for i, (offset, names) in enumerate(groups):
        counts = np.sum([np.asarray(tl["tires"][n]["counts"], dtype=float) for n in names], axis=0)
        total = counts.sum()
        if total <= 0:
            continue
        density = counts[:-1] / (total * np.diff(edges))
        dlc = max(float(per.get(n, {}).get("dlc", np.nan)) for n in names)
        lift = max(float(per.get(n, {}).get("lift_off_share", 0.0) or 0.0) for n in names)
        label = (f"axle at {offset:.2f} m ({', '.join(names) if len(names) <= 3 else f'{len(names)} tyres'}): "
                 f"DLC {dlc:.3f}, lift-off {100 * lift:.2g} %")
        ax.stairs(density, edges, color=f"C{i % 10}", lw=1.0, label=label, gid=f"loads:{'+'.join(names)}")
        used = np.nonzero(counts[:-1])[0]
        if used.size:
            lo, hi = min(lo, edges[used[0]]), max(hi, edges[used[-1] + 1])
    ax.axvline(1.0, color="0.4", lw=0.7, ls=":")
    if np.isfinite(lo):
        ax.set_xlim(max(0.0, lo - 0.05), hi + 0.05)
    ax.set_xlabel("tyre load over static load P/P_static (–); behind each axle: its distance behind the front "
                  "axle", fontsize=FONT)
    ax.set_ylabel("probability density (–)", fontsize=FONT)
    ax.tick_params(labelsize=TICK)
    _legend(ax, loc="upper left")
    _title(fig, title)
    return fig


def worst_segment(report: Mapping, *, title: Optional[str] = None):
    """The worst segment (highest seat a_w): its first seconds re-simulated
    from a lead-in, the seat's vertical acceleration, the load of the
    segment's worst tyre and the road under that tyre (elevation about its
    least-squares line over the excerpt, mm) against time."""
    d = _distributions(report)
    w = d.get("worst_segment")
    if not w:
        raise ValueError("the report has no worst-segment excerpt (a rig run has none)")
    seg = report["segments"][int(w["index"])]
    t = np.asarray(w["t"], dtype=float)
    road = np.asarray(w["road_z"], dtype=float)
    x = np.asarray(w["x"], dtype=float)
    if road.size >= 2:
        road = road - np.polyval(np.polyfit(x, road, 1), x)
    fig = _new_figure(5.2)
    axs = _axes(fig, 3, 1, sharex=True)[:, 0]
    axs[0].plot(t, w["seat_az"], lw=0.7, color="C0", gid="excerpt:seat_az")
    axs[0].set_ylabel(f"{report.get('seat_channel', 'seat')} ({unit_text('m/s^2')})", fontsize=FONT)
    axs[1].plot(t, np.asarray(w["tire_load_N"]) / 1000, lw=0.7, color="C1", gid="excerpt:tire_load")
    axs[1].set_ylabel(f"{w['tire']} load (kN)", fontsize=FONT)
    axs[2].plot(t, 1000 * road, lw=0.7, color="0.3", gid="excerpt:road")
    axs[2].set_ylabel("road, detrended (mm)", fontsize=FONT)
    for ax in axs:
        ax.tick_params(labelsize=TICK)
        ax.grid(alpha=0.3)
    rate = float(w.get("rate_hz", 0))
    axs[-1].set_xlabel(f"time from {float(seg['start_m']):.0f} m (s); {rate:.3g} samples/s drawn"
                       + (f", one in {int(w['decimation'])} of the run's samples"
                          if int(w.get("decimation", 1)) > 1 else ""),
                       fontsize=FONT)
    _title(fig, title)
    return fig
