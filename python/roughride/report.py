"""roughride.report: self-contained HTML reports of impact, sweep, compare and road infer.

One file per report: the summary and per-segment (or per-case, per-channel)
tables, the figures of :mod:`roughride.plot` inline as SVG (text drawn as
paths, so nothing is fetched when the file is opened: no network, no fonts,
no script), the inputs that repeat the run, and each verdict explained in a
sentence. No physics here: the numbers are the verbs' JSON results (the
dicts :func:`roughride.impact` and :func:`roughride.sweep` return are the
same objects), the figures roughride.plot's.

From Python::

    rep = roughride.impact(m, "iso8608:C", 80, length=2000)
    html = roughride.report.impact_html(rep, inputs={"model": "truck-trailer-9dof"})
    roughride.report.write(html, "impact.html")

From the CLI: ``roughride impact … --html report.html`` (also ``sweep``,
``compare`` and ``road infer``, whose kind is ``road_infer``), which runs
``python -m roughride.report KIND --result R.json --inputs I.json -o
OUT.html``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Mapping
from typing import Any, Optional, Sequence

import numpy as np

import roughride

from ._plot_base import _squared, atomic_write_text, unit_text

__all__ = ["impact_html", "sweep_html", "compare_html", "road_infer_html", "network_html", "write", "main"]

# EU Directive 2002/44/EC daily exposure values (the library's
# VibrationReport::kActionA8 …, quoted in the sentences only).
_EU_A8 = (0.5, 1.15)     # m/s², action, limit
_EU_VDV = (9.1, 21.0)    # m/s^1.75

from ._html_base import _e, _figure_or_note, _inputs_section, _num, _page, _Shown, _table, _verdict


def write(text: str, path: str) -> None:
    """Writes a report atomically (a temporary name in the same folder, then renamed)."""
    atomic_write_text(path, text)


# ---- impact --------------------------------------------------------------------

def _impact_verdicts(rep: Mapping) -> list[str]:
    t = rep["total"]
    seat, safety = t["seat"], t["safety"]
    hours = rep.get("exposure_s", 28800) / 3600
    out = []
    av = seat.get("av_comfort", seat.get("av"))
    out.append(_verdict(
        "ok" if seat.get("comfort") == "not uncomfortable" else "warn",
        f"Comfort: the seat's vibration total value a<sub>v</sub> = {_num(av, 3)} m/s² reads "
        f"<b>{_e(seat.get('comfort', '?'))}</b> on the ISO 2631-1 Annex C scale (below 0.315 m/s² not "
        "uncomfortable, 0.8–1.6 uncomfortable, above 2 extremely uncomfortable)."))
    eu = seat.get("eu_directive", {})
    a8 = eu.get("a8", seat.get("a8"))
    if eu.get("limit_exceeded"):
        css, word = "bad", "exceeds the exposure limit value"
    elif eu.get("action_exceeded"):
        css, word = "warn", "exceeds the exposure action value"
    else:
        css, word = "ok", "stays below the exposure action value"
    out.append(_verdict(
        css, f"Health: driving this road for {hours:g} h a day gives a daily exposure A(8) = {_num(a8, 3)} m/s², "
        f"which {word} of EU Directive 2002/44/EC (action {_EU_A8[0]} m/s², limit {_EU_A8[1]} m/s²)."))
    if seat.get("vdv") is not None:
        out.append(_verdict(
            "ok" if seat["vdv"] < _EU_VDV[0] else "warn",
            f"Shocks: the seat's vibration dose value over the road is VDV = {_num(seat['vdv'], 3)} m/s^1.75 (the "
            f"directive's daily action value is {_EU_VDV[0]} m/s^1.75 and its limit {_EU_VDV[1]}; ISO 2631-1's "
            "health guidance caution zone is 8.5–17 m/s^1.75)."))
    lift = safety.get("lift_off_share", 0) or 0
    out.append(_verdict(
        "bad" if lift > 0 else "ok",
        f"Road holding: the worst tyre ({_e(safety.get('worst_tire', '?'))}) has a dynamic load coefficient "
        f"DLC = {_num(safety.get('dlc'), 3)} (the standard deviation of its load over its static load; "
        f"the lowest load was {_num(safety.get('min_tire_load'), 4)} N), and the tyres "
        + ("left the road " + f"{100 * lift:.2f} % of the time: grip was lost." if lift > 0
           else "never left the road.")))
    rdf = t.get("road_damage_factor")
    if rdf is not None:
        out.append(_verdict(
            "warn" if rdf > 1.05 else "ok",
            f"Road damage: by the fourth-power law the dynamic loads wear the pavement {_num(rdf, 3)} times as much "
            "as the same axles at their static loads would (1 on a perfectly smooth road)."))
    if t.get("energy_per_km_J") is not None:
        out.append(_verdict(
            "ok", f"Energy: the suspension and tyres dissipate {_num(t['energy_per_km_J'] / 1000, 4)} kJ per km, "
            "energy the engine supplies and the dampers and tyres turn into heat and wear."))
    fuel = t.get("fuel")
    if fuel:
        out.append(_verdict(
            "warn" if (fuel.get("roughness_l_per_100km") or 0) > 0.01 * (fuel.get("l_per_100km") or 0) else "ok",
            f"Fuel: {_num(fuel['l_per_100km'], 4)} L/100 km, of which {_num(fuel['roughness_l_per_100km'], 3)} "
            "L/100 km is the roughness's share (against the same road smoothed over 30 m)."))
    return out


def _impact_wear_and_fuel(report: Mapping, inputs: Mapping) -> list[str]:
    """Where the energy goes (wear indicators), and the fuel of a cruise run."""
    t = report["total"]
    out = []
    wear = t.get("wear")
    if wear:
        total = sum(float(wear.get(k) or 0) for k in ("dampers_j_per_km", "tires_j_per_km", "friction_j_per_km"))
        rows = [(name, (wear.get(key) or 0) / 1000, 100 * (wear.get(key) or 0) / total if total > 0 else None)
                for name, key in (("dampers", "dampers_j_per_km"), ("tyres", "tires_j_per_km"),
                                  ("friction", "friction_j_per_km"))]
        out.append("<h2>Wear: where the energy goes</h2>")
        out.append("<p>The energy the suspension and tyres dissipate per km, by where the heat goes: damper heat "
                   "ages the dampers' oil and seals, tyre hysteresis heats and wears the tyres, dry friction "
                   "wears the leaf springs' interleaves.</p>")
        out.append(_table(("where", "kJ/km", "share %"), [(a, _Shown(_num(b, 4)), _Shown(_fixed(c, 1)))
                                                           for a, b, c in rows]))
    fuel = t.get("fuel")
    if fuel:
        bsfc = inputs.get("bsfc_g_per_kwh")
        out.append("<h2>Fuel</h2>")
        share = (100 * fuel["roughness_l_per_100km"] / fuel["l_per_100km"]) if fuel["l_per_100km"] else None
        out.append(_verdict(
            "warn" if (share or 0) > 1 else "ok",
            f"Cruising at the set speed the vehicle burns {_num(fuel['l_per_100km'], 4)} L/100 km"
            + (f" at a brake-specific fuel consumption of {_num(bsfc, 4)} g/kWh" if bsfc else "")
            + f"; on the same road smoothed over 30 m (grades kept, roughness removed) "
            f"{_num(fuel['smooth_l_per_100km'], 4)} L/100 km, so the roughness costs "
            f"{_num(fuel['roughness_l_per_100km'], 3)} L/100 km"
            + (f" ({_fixed(share, 2)} % of the fuel)." if share is not None else ".")))
        # Litres per 100 km to the millilitre: the drive's work is known far better, the BSFC not.
        rows = [[f"{sg['start_m']:.0f}–{sg['end_m']:.0f}", *[_Shown(_fixed(sg["fuel"][k], 3)) for k in
                                                            ("l_per_100km", "smooth_l_per_100km",
                                                             "roughness_l_per_100km")]]
                for sg in report.get("segments", []) if sg.get("fuel")]
        rows.append(["whole road", *[_Shown(_fixed(fuel[k], 3)) for k in
                                     ("l_per_100km", "smooth_l_per_100km", "roughness_l_per_100km")]])
        out.append(_table(("segment m", "fuel L/100 km", "smoothed road L/100 km", "roughness L/100 km"), rows))
    return out


def _impact_distribution_figures(report: Mapping) -> list[str]:
    from . import plot

    d = report["distributions"]
    hours = report.get("exposure_s", 28800) / 3600
    out = ["<h2>The seat</h2>"]
    out.append(_figure_or_note(
        lambda: plot.seat_third_octaves(report),
        f"One-third-octave band r.m.s. of the seat's acceleration per axis over the whole road, against the "
        f"ISO 2631 (1978) boundaries for {hours:g} h a day: reduced comfort (dotted), fatigue-decreased "
        "proficiency (solid), exposure limit (dashed); vertical boundaries for z, horizontal for x and y."))
    out.append(_figure_or_note(
        lambda: plot.seat_psds(report),
        "The seat's acceleration PSDs, unweighted (solid) and with the ISO 2631-1 frequency weighting of the "
        "axis (dashed: Wk vertical, Wd horizontal, We rotations); the weighted curve's area is a_w²."))
    out.append("<h2>Tyre loads</h2>")
    out.append(_figure_or_note(
        lambda: plot.tire_load_distribution(report),
        "Distribution of each axle's tyre loads over their static loads; the DLC is the standard deviation of "
        "P/P_static, and a tyre at zero load has left the road."))
    if d.get("worst_segment"):
        w = d["worst_segment"]
        seg = report["segments"][int(w["index"])]
        out.append("<h2>The worst segment</h2>")
        out.append(_figure_or_note(
            lambda: plot.worst_segment(report),
            f"The segment {seg['start_m']:.0f}–{seg['end_m']:.0f} m, where the seat's a_w is highest "
            f"({_num(seg['seat']['aw'], 3)} m/s²): its first {float(w['t'][-1]):.3g} s simulated again from a "
            f"lead-in, with the load of its worst tyre ({_e(w['tire'])}) and the road under that tyre."))
    if d.get("road_psd"):
        classes = ", ".join(f"{k}: class {v['iso8608_class']}" for k, v in d["road_psd"].items() if v.get("iso8608_class"))
        out.append("<h2>The road</h2>")
        out.append(_figure_or_note(
            lambda: plot.profile_psd(d["road_psd"]),
            "The road's displacement PSD against the ISO 8608 classes (shaded bands)"
            + (f"; {classes}, Gd(n0) fitted with waviness 2." if classes else ".")))
    return out


def impact_html(report: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML report of an impact run: `report` is the ``impact --json``
    object (``roughride.impact()``), `inputs` what made it (model, road, speed,
    options, command)."""
    from . import plot

    inputs = dict(inputs or {})
    t = report["total"]
    tracks = list(t.get("iri", {}))
    body = [f"<p>{_e(report['model'])} at {_num(report['speed_kmh'], 4)} km/h over {_e(report['road'])}, "
            f"{_num(t['end_m'] - t['start_m'], 6)} m; seat channel {_e(report.get('seat_channel', '?'))}; "
            f"daily exposure {_num(report.get('exposure_s', 28800) / 3600, 3)} h.</p>",
            "<h2>Verdicts</h2>", *_impact_verdicts(report), "<h2>Summary</h2>"]
    seat, safety = t["seat"], t["safety"]
    summary = [(f"IRI {k}", "m/km", v) for k, v in t.get("iri", {}).items()]
    summary += [("seat a_w", "m/s²", seat.get("aw")), ("seat a_v", "m/s²", seat.get("av")),
                ("A(8)", "m/s²", seat.get("a8")), ("VDV", "m/s^1.75", seat.get("vdv")),
                ("DLC (worst tyre)", "–", safety.get("dlc")), ("lift-off share", "%", 100 * (safety.get("lift_off_share") or 0)),
                ("minimum tyre load", "N", safety.get("min_tire_load")),
                ("road-damage factor", "–", t.get("road_damage_factor")),
                ("energy dissipated", "kJ/km", (t.get("energy_per_km_J") or 0) / 1000)]
    if t.get("fuel"):
        summary.append(("fuel", "L/100 km", t["fuel"]["l_per_100km"]))
        summary.append(("fuel: the roughness's share", "L/100 km", t["fuel"]["roughness_l_per_100km"]))
    body.append(_table(("measure", "unit", "value"), summary, left=2))
    if report.get("segments"):
        body.append("<h2>Along the road</h2>")
        body.append(_figure_or_note(lambda: plot.impact_segments(report),
                                    "Each measure per segment against distance; dashed: the whole road."))
        rows = []
        for s in report["segments"]:
            rows.append([f"{s['start_m']:.0f}–{s['end_m']:.0f}", *[s["iri"].get(k) for k in tracks],
                         s["seat"].get("aw"), s["seat"].get("vdv"), s["seat"].get("a8"), s["seat"].get("comfort", ""),
                         s["safety"].get("dlc"), 100 * (s["safety"].get("lift_off_share") or 0),
                         s.get("road_damage_factor"), (s.get("energy_per_km_J") or 0) / 1000])
        heads = ["segment m", *[f"IRI {k} m/km" for k in tracks], "a_w m/s²", "VDV", "A(8) m/s²", "comfort",
                 "DLC", "lift %", "damage", "kJ/km"]
        body.append(_table(heads, rows))
    body += _impact_wear_and_fuel(report, inputs)
    if report.get("distributions"):
        body += _impact_distribution_figures(report)
    if report.get("features"):
        body.append("<h2>Road features</h2>")
        body.append("<p>Each feature added to the road, from the front tyre reaching it until the last tyre has left "
                    "it plus 1 s, and the peak responses in that window.</p>")
        rows = []
        for f in report["features"]:
            if not f.get("reached"):
                rows.append([f["spec"], "not reached", "", "", "", ""])
                continue
            rows.append([f["spec"], _Shown(f"{f['window_m'][0]:.1f}–{f['window_m'][1]:.1f}"),
                         _Shown(f"{f['window_s'][0]:.2f}–{f['window_s'][1]:.2f}"),
                         _Shown(f"{f['seat_az_min']:+.3g} to {f['seat_az_max']:+.3g}"),
                         _Shown(f"{f['tire_load_min_N'] / 1000:.2f} ({_e(f['tire_min'])})"),
                         _Shown(f"{f['tire_load_max_N'] / 1000:.2f} ({_e(f['tire_max'])})")])
        body.append(_table(("feature", "window m", "window s", f"seat {report.get('seat_channel', '')} m/s²",
                            "lowest tyre load kN", "highest tyre load kN"), rows))
    if report.get("tires"):
        body.append("<h2>Tyres</h2>")
        body.append(_table(("tyre", "DLC", "lift-off %", "road-damage factor"),
                           [(k, v.get("dlc"), 100 * (v.get("lift_off_share") or 0), v.get("road_damage_factor"))
                            for k, v in report["tires"].items()]))
    fat = report.get("fatigue", {})
    if fat.get("elements"):
        body.append(f"<h2>Fatigue (rainflow, Basquin exponent {_num(fat.get('sn_exponent', ''), 3)})</h2>")
        body.append(_table(("element", "cycles", "max range N", "equivalent range N"),
                           [(k, v.get("cycles"), v.get("max_range_N"), v.get("equivalent_range_N"))
                            for k, v in fat["elements"].items()]))
    body.append(_inputs_section(inputs))
    return _page(f"roughride impact: {report['model']} on {report['road']}", body)


# ---- sweep ---------------------------------------------------------------------

def _changes_figure(sweep: Mapping, key: str):
    """Bars of each non-speed case's relative change of `key` against the nominal."""
    from matplotlib.figure import Figure

    cases = [r for r in sweep["results"][1:] if r["change"].get(key) is not None
             and not r["case"].startswith("speed=")]
    if not cases:
        raise ValueError(f"no case changes {key!r} other than by speed")
    fig = Figure(figsize=(6.5, 0.35 * len(cases) + 1.2))
    ax = fig.add_subplot()
    values = [100 * r["change"][key] for r in cases]
    ax.barh(range(len(cases)), values, color=["#b33" if v > 0 else "#36a" for v in values], gid=f"changes:{key}")
    ax.set_yticks(range(len(cases)), [r["case"] for r in cases], fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel(f"change of {key} against the nominal (%)", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


# Each headline figure: its table heading with the unit, how it is shown, and the table it goes in.
def _sweep_columns(keys: Sequence[str]) -> list[tuple]:
    from ._plot_sweep import FIGURE_ORDER, SHARE

    def fmt(digits=4, scale=1.0, fixed=None):
        def f(v):
            if v is None:
                return _Shown("–")
            return _Shown(_fixed(scale * float(v), fixed) if fixed is not None else _num(scale * float(v), digits))
        return f

    spec = {
        "aw_x": ("a_w,x", "m/s²", fmt(), "ride"), "aw_y": ("a_w,y", "m/s²", fmt(), "ride"),
        "aw_z": ("a_w,z", "m/s²", fmt(), "ride"), "aw_roll": ("a_w,roll", "rad/s²", fmt(), "ride"),
        "aw_pitch": ("a_w,pitch", "rad/s²", fmt(), "ride"), "av_health": ("a_v", "m/s²", fmt(), "ride"),
        "a8": ("A(8)", "m/s²", fmt(), "ride"), "a8_av": ("A(8) of a_v", "m/s²", fmt(), "ride"),
        "vdv": ("VDV", "m/s^1.75", fmt(), "ride"),
        "dlc": ("DLC", "–", fmt(fixed=3), "loads"), "lift_off_share": ("lift-off", "%", fmt(scale=100, fixed=2), "loads"),
        "min_tire_load_N": ("min. tyre load", "kN", fmt(scale=1e-3, fixed=2), "loads"),
        "road_damage_factor": ("road damage", "–", fmt(fixed=3), "loads"),
        "energy_per_km_J": ("energy", "kJ/km", fmt(scale=1e-3), "energy"),
        "fuel_l_per_100km": ("fuel", "L/100 km", fmt(fixed=3), "energy"),
        "fuel_roughness_l_per_100km": ("fuel: roughness", "L/100 km", fmt(fixed=3), "energy"),
        SHARE: ("roughness share", "%", fmt(fixed=2), "energy"),
    }
    out = []
    for k in sorted(keys, key=lambda k: (FIGURE_ORDER.index(k) if k in FIGURE_ORDER else len(FIGURE_ORDER), k)):
        if k in spec:
            out.append((k, *spec[k]))
        elif k.startswith("iri_"):
            out.append((k, f"IRI {k[4:]}", "m/km", fmt(fixed=2), "loads"))
        else:
            out.append((k, k, "", fmt(), "energy"))
    return out


_SWEEP_TABLES = (("ride", "The seat"), ("loads", "Tyre loads and the road"), ("energy", "Energy and fuel"))


def sweep_html(sweep: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML report of a sweep: `sweep` is the ``sweep --json`` object
    (``roughride.sweep()``)."""
    from . import plot
    from ._plot_sweep import SHARE, _value, sweep_groups, varied_figures

    inputs = dict(inputs or {})
    results = sweep["results"]
    keys = list(results[0]["figures"])
    if "fuel_l_per_100km" in keys and "fuel_roughness_l_per_100km" in keys:
        keys.append(SHARE)
    nominal = results[0]
    body = [f"<p>{_e(sweep.get('model', '?'))}: {len(results)} cases around the nominal "
            f"({_num(nominal['speed_kmh'], 4)} km/h on {_e(nominal['road'])}, seed {nominal['seed']}), one "
            f"change at a time; daily exposure {_num(sweep.get('exposure_s', 28800) / 3600, 3)} h.</p>"]
    body.append("<h2>Verdicts</h2>")
    main_key = "aw_z" if "aw_z" in keys else keys[0]
    changed = [(r["case"], r["change"].get(main_key)) for r in results[1:] if r["change"].get(main_key) is not None]
    if changed:
        worst = max(changed, key=lambda c: c[1])
        best = min(changed, key=lambda c: c[1])
        body.append(_verdict("warn" if worst[1] > 0 else "ok",
                             f"The case that raises {main_key} most is <b>{_e(worst[0])}</b> "
                             f"({100 * worst[1]:+.1f} % against the nominal); the one that lowers it most is "
                             f"<b>{_e(best[0])}</b> ({100 * best[1]:+.1f} %)."))
    if "a8" in keys:
        over = [r["case"] for r in results if r["figures"].get("a8", 0) > _EU_A8[0]]
        over_limit = [r["case"] for r in results if r["figures"].get("a8", 0) > _EU_A8[1]]
        body.append(_verdict("bad" if over_limit else "warn" if over else "ok",
                             f"{len(over)} of {len(results)} cases exceed the EU daily exposure action value A(8) = "
                             f"{_EU_A8[0]} m/s²" + (f" ({_e(', '.join(over))})" if over else "")
                             + f", and {len(over_limit)} the limit value {_EU_A8[1]} m/s²"
                             + (f" ({_e(', '.join(over_limit))})." if over_limit else ".")))
    if "lift_off_share" in keys:
        lifted = [r["case"] for r in results if (r["figures"].get("lift_off_share") or 0) > 0]
        body.append(_verdict("bad" if lifted else "ok",
                             ("Tyres leave the road in " + _e(", ".join(lifted)) + ".") if lifted
                             else "No case lifts a tyre off the road."))
    columns = _sweep_columns(keys)
    body.append("<h2>Cases</h2>")
    for table, heading in _SWEEP_TABLES:
        cols = [c for c in columns if c[4] == table]
        if not cols:
            continue
        body.append(f"<h3>{_e(heading)}</h3>")
        body.append(_table(["case", "speed km/h", *[f"{c[1]} {c[2]}".strip() for c in cols]],
                           [[r["case"], _Shown(_num(r["speed_kmh"], 4)), *[c[3](_value(r, c[0]) if c[0] == SHARE
                                                                               else r["figures"].get(c[0]))
                                                                          for c in cols]] for r in results]))
    body.append("<h2>Change against the nominal (%)</h2>")
    for table, heading in _SWEEP_TABLES:
        cols = [c for c in columns if c[4] == table and c[0] != SHARE]
        if not cols:
            continue
        body.append(f"<h3>{_e(heading)}</h3>")
        body.append(_table(["case", *[c[1] for c in cols]],
                           [[r["case"], *[_Shown("–" if r["change"].get(c[0]) is None
                                                 else f"{100 * r['change'][c[0]]:+.1f}") for c in cols]]
                            for r in results[1:]]))
    groups = sweep_groups(sweep)
    if groups:
        body.append("<h2>Against what was swept</h2>")
    for g in groups:
        figs = varied_figures(g)
        if not figs:
            continue
        what = {"speed": "speed", "road": "the road's roughness (IRI)", "seed": "the road's seed"}.get(
            g["by"], f"the parameter {g['by']}")
        body.append(_figure_or_note(lambda g=g, figs=figs: plot.sweep_figures(sweep, g["by"], figs),
                                    f"Every headline figure that changes with {what}: the nominal case (filled) "
                                    f"and the cases that change only {what}."))
    if any(not r["case"].startswith("speed=") for r in results[1:]):
        body.append(_figure_or_note(lambda: _changes_figure(sweep, main_key),
                                    f"Relative change of {main_key} per case (speed cases left out)."))
    body.append(_inputs_section(inputs))
    return _page(f"roughride sweep: {sweep.get('model', '')}", body)


# ---- compare -------------------------------------------------------------------

def _read_columns(path: str, columns: Sequence[str]):
    """A CSV's t (or None) and the named columns, as the compare verb read them."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    if data.ndim != 2 or data.shape[1] != len(header):
        raise ValueError(f"{path}: not a table of {len(header)} columns")
    index = {name: i for i, name in enumerate(header)}
    missing = [c for c in columns if c not in index]
    if missing:
        raise ValueError(f"{path}: no column {', '.join(missing)}")
    t = data[:, index["t"]] if "t" in index else None
    return t, {c: np.ascontiguousarray(data[:, index[c]]) for c in columns}


def _compare_units(result: Mapping, inputs: Mapping) -> dict:
    """Each compared channel's unit: given in the inputs, else guessed from its name ("seat.az": m/s²)."""
    from ._plot_base import unit_of_name

    given = dict(inputs.get("units") or {})
    out = {}
    for name, c in result["channels"].items():
        out[name] = given.get(name) or unit_of_name(name) or unit_of_name(c.get("simulated_column", ""))
    return out


def _compare_figures(result: Mapping, inputs: Mapping) -> list[str]:
    from . import plot
    from ._plot_base import _label

    measured, simulated = inputs.get("measured", result["measured"]), inputs.get("simulated", result["simulated"])
    mcols = list(inputs.get("columns") or [c for c in result["channels"]])
    scols = list(inputs.get("sim_columns") or mcols)
    tm, m = _read_columns(measured, mcols)
    ts, s = _read_columns(simulated, scols)
    fs_m = 1 / np.median(np.diff(tm)) if tm is not None else inputs.get("rate_hz")
    fs_s = 1 / np.median(np.diff(ts)) if ts is not None else inputs.get("sim_rate_hz", fs_m)
    if not fs_m or not fs_s:
        raise ValueError("the files have no time column and no --rate was given")
    units = _compare_units(result, inputs)
    out = []
    for mc, sc in zip(mcols, scols):
        unit = units.get(mc, "")
        c = result["channels"].get(mc, {})
        psd = c.get("psd", {})
        band = tuple(psd.get("band_hz") or inputs.get("band_hz") or (0.5, 30))
        # The two sources as runs of one channel: one colour, solid measured, dashed simulated.
        runs = [{"t": tm if tm is not None else np.arange(len(m[mc])) / fs_m, mc: m[mc], "units": {mc: unit}},
                {"t": ts if ts is not None else np.arange(len(s[sc])) / fs_s, mc: s[sc], "units": {mc: unit}}]
        out.append(_figure_or_note(
            lambda: plot.time_history(runs, [mc], labels=["measured", f"simulated ({sc})" if sc != mc else "simulated"]),
            f"Time histories of {mc}: measured (solid) and simulated (dashed)."))
        out.append(_figure_or_note(
            lambda: plot.acceleration_psd(runs, [mc], labels=["measured", "simulated"], units={mc: unit}, band=band,
                                          segment=psd.get("measured_segment")),
            f"Welch PSDs of {mc} over the compared band {band[0]:g}–{band[1]:g} Hz, with the segments the "
            "comparison used: measured (solid) and simulated (dashed)."))
        out.append(_figure_or_note(lambda: plot.densities({"measured": m[mc], "simulated": s[sc]},
                                                          xlabel=_label(mc, unit or None)),
                                   f"Probability densities and distribution functions of {mc} on shared bins, each "
                                   "beside its Gaussian."))
    return out


def _hz(v: Any, resolution: Optional[float]) -> str:
    """A frequency to the decimals its resolution supports."""
    f = _finite_or_none(v)
    if f is None:
        return "–"
    if not resolution:
        return _num(f, 3)
    decimals = max(0, -int(math.floor(math.log10(resolution))))
    return f"{f:.{decimals}f}"


def compare_html(result: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML report of a comparison: `result` is the ``compare --json``
    object; `inputs` names the files and columns (for the figures)."""
    inputs = dict(inputs or {})
    units = _compare_units(result, inputs)
    # The measured file's rate, for the spectral resolution.
    try:
        tm, _ = _read_columns(inputs.get("measured", result["measured"]), [])
        rate = 1 / float(np.median(np.diff(tm))) if tm is not None and len(tm) > 1 else inputs.get("rate_hz")
    except (OSError, ValueError):
        rate = inputs.get("rate_hz")
    body = [f"<p>Measured <code>{_e(result['measured'])}</code> against simulated "
            f"<code>{_e(result['simulated'])}</code>: {result.get('samples', '?')} common samples aligned by "
            f"{_e(result.get('alignment', '?'))}.</p>"]
    for n in result.get("notes", []):
        body.append(f'<p class="warn">Note: {_e(n)}</p>')
    body.append("<h2>Verdicts</h2>")
    for name, c in result["channels"].items():
        r2, diff = c.get("r2"), c.get("rms_difference_pct")
        pk = c.get("peak_frequency", {})
        seg = c.get("psd", {}).get("measured_segment")
        df = float(rate) / float(seg) if rate and seg else None
        css = "ok" if (r2 or 0) > 0.7 and abs(diff or 0) < 10 else "warn"
        fm, fsim = _finite_or_none(pk.get("measured_hz")), _finite_or_none(pk.get("simulated_hz"))
        if fm is not None and fsim is not None and df and abs(fm - fsim) < df:
            peak = (f"the spectral peaks coincide within the spectral resolution of {_num(df, 2)} Hz "
                    f"(at {_hz(fm, df)} Hz)")
        else:
            peak = (f"the spectral peak lies at {_hz(fsim, df)} Hz against {_hz(fm, df)} Hz measured "
                    f"({_fixed(100 * (pk.get('relative_error') or 0), 1)} %"
                    + (f"; resolution {_num(df, 2)} Hz)" if df else ")"))
        body.append(_verdict(
            css, f"<b>{_e(name)}</b>: the simulation's r.m.s. is {_fixed(diff, 1)} % off the measurement's, R² = "
            f"{_fixed(r2, 2)} (1 is a perfect match point by point, 0 no better than the measured mean), and "
            f"{peak}."))
    body.append("<h2>Statistics</h2>")
    stats = ("mean", "ra", "rq", "variance", "rms", "skewness", "kurtosis", "min", "max", "range")
    for name, c in result["channels"].items():
        u = unit_text(units.get(name) or None)
        unit_of = {"variance": _squared(units.get(name) or None), "skewness": "–", "kurtosis": "–"}
        body.append(f"<h3>{_e(name)}</h3>")
        rows = [(k, unit_of.get(k, u), c["measured"].get(k), c["simulated"].get(k)) for k in stats
                if k in c["measured"]]
        rows += [("R²", "–", _Shown(_fixed(c.get("r2"), 3)), _Shown("")),
                 ("correlation", "–", _Shown(_fixed(c.get("correlation"), 3)), _Shown("")),
                 ("r.m.s. difference", "%", _Shown(_fixed(c.get("rms_difference_pct"), 1)), _Shown(""))]
        body.append(_table(("statistic", "unit", "measured", "simulated"), rows, left=2))
        bands = c.get("psd", {}).get("bands", [])
        if bands:
            body.append(_table(("band Hz", f"measured r.m.s. {u}", f"simulated r.m.s. {u}", "ratio –"),
                               [(_Shown(f"{b['nominal']:g}"), b["measured_rms"], b["simulated_rms"],
                                 _Shown(_fixed(b["ratio"], 3))) for b in bands],
                               left=0))
    try:
        figures = _compare_figures(result, inputs)
    except (OSError, ValueError) as e:
        figures = [f'<p class="warn">Figures not drawn: {_e(e)}.</p>']
    if figures:
        body.append("<h2>Figures</h2>")
        body += figures
    body.append(_inputs_section(inputs))
    return _page("roughride compare", body)


# ---- road infer ----------------------------------------------------------------

# The thresholds the estimator warns at (docs/inverse.md), quoted in the sentences.
_R2_BAD = 0.5
_INNOVATION_VARIANCE = (1 / 3, 3.0)
_WHITENESS_WARN = 0.6
_IRI_HALF_WIDTH = 0.10


def _finite_or_none(v: Any) -> Optional[float]:
    if v is None or isinstance(v, bool):
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _fixed(v: Any, digits: int = 2) -> str:
    """A number to `digits` decimals (IRI in m/km, R²), "–" when missing."""
    f = _finite_or_none(v)
    return _Shown("–" if f is None else f"{f:.{digits}f}")


def _interval(lo: Any, hi: Any) -> str:
    a, b = _finite_or_none(lo), _finite_or_none(hi)
    return _Shown("–" if a is None or b is None else f"{a:.2f}–{b:.2f}")


def _half_width(iri: Any, lo: Any, hi: Any) -> Optional[float]:
    """The interval's half-width over the estimate (0.043 for ±4.3 %)."""
    v, a, b = _finite_or_none(iri), _finite_or_none(lo), _finite_or_none(hi)
    if v is None or a is None or b is None or v <= 0:
        return None
    return 0.5 * (b - a) / v


def _iso8608_class(gd: float) -> Optional[str]:
    from ._plot_base import ISO8608_CLASSES

    for name, lower, upper in ISO8608_CLASSES:
        if (lower is None or gd >= lower) and (upper is None or gd < upper):
            return name
    return None


def _mri(result: Mapping) -> Optional[tuple]:
    """(MRI, lo, hi) of a two-track result: a block {"iri", "iri_lo", "iri_hi"}
    or, as earlier results wrote it, mri with mri_lo and mri_hi beside it."""
    m = result.get("mri")
    if isinstance(m, Mapping):
        return m.get("iri"), m.get("iri_lo"), m.get("iri_hi")
    if m is not None:
        return m, result.get("mri_lo"), result.get("mri_hi")
    return None


def _channel_units(result: Mapping) -> dict:
    """Each fitted channel's unit as printed: the series' unit, else the model's
    (a built-in model or a file that can still be read; none otherwise)."""
    from ._plot_base import unit_text

    chans = (result.get("series") or {}).get("channels") or {}
    units = {c: ch.get("unit") for c, ch in chans.items() if isinstance(ch, Mapping) and ch.get("unit")}
    if any(c not in units for c in result.get("fit") or {}) and isinstance(result.get("model"), str):
        try:
            of_model = dict(roughride.load_model(result["model"]).channel_units)
        except (ValueError, OSError, RuntimeError, AttributeError):
            of_model = {}
        for c in result.get("fit") or {}:
            if c not in units and of_model.get(c):
                units[c] = of_model[c]
    return {c: unit_text(u) for c, u in units.items()}


def _fit_verdict(name: str, f: Mapping, unit: Optional[str]) -> str:
    r2, var, white = (_finite_or_none(f.get(k)) for k in ("r2", "innovation_variance", "whiteness"))
    parts = [f"<b>Fit of {_e(name)}</b>: re-simulated on the estimated road, the model explains R² = "
             f"{_fixed(r2)} of the record's variance (both about their means; 1 is a perfect match, below "
             f"{_R2_BAD:g} the model does not explain the record)."]
    if var is not None or white is not None:
        parts.append(f"The normalised innovations' variance is {_fixed(var)} (1 when the model and the noise fit "
                     f"the record; {_INNOVATION_VARIANCE[0]:.2f}–{_INNOVATION_VARIANCE[1]:g} accepted) and their "
                     f"largest autocorrelation at lags 1–10 is {_fixed(white)} (near 0 when they are white; over "
                     f"{_WHITENESS_WARN:g} they are not).")
    noise = _finite_or_none(f.get("noise_sd"))
    if noise is not None:
        how = ("estimated from the record's spectrum (give --noise to fix it)" if f.get("noise_estimated")
               else "as given")
        parts.append(f"Sensor noise σ = {_num(noise, 3)} {_e(unit) if unit else 'in the channel&#x27;s unit'}, {how}.")
    if r2 is None:
        css = "warn"
        parts.append("The result gives no R²: the fit is not judged.")
    elif r2 < _R2_BAD:
        css = "bad"
        parts.append("<b>The model does not explain the record</b>: calibrate it before trusting the road.")
    else:
        css = "ok"
        if var is not None and var > _INNOVATION_VARIANCE[1]:
            css = "warn"
            parts.append("The innovations are larger than the filter predicts: the model or the noise σ does not "
                         "fit the record, and the interval is too narrow.")
        elif var is not None and var < _INNOVATION_VARIANCE[0]:
            css = "warn"
            parts.append("The innovations are smaller than the filter predicts: the noise σ is likely too large, and "
                         "the interval too wide.")
        if white is not None and white > _WHITENESS_WARN:
            css = "warn"
            parts.append("The innovations are not white: the model leaves structure in the record unexplained.")
        if css == "warn":
            parts.append("(A road with content shorter than the grid alone gives a variance of about 2 and an "
                         "autocorrelation of about 0.45, inside these bounds.)")
    return _verdict(css, " ".join(parts))


def _iri_verdict(label: str, tr: Mapping, draws: Any) -> str:
    iri, lo, hi = tr.get("iri"), tr.get("iri_lo"), tr.get("iri_hi")
    rel = _half_width(iri, lo, hi)
    css = "ok"
    text = (f"<b>{_e(label)}</b>: IRI = {_fixed(iri)} m/km, 95 % interval {_interval(lo, hi)} m/km"
            + (f" (±{100 * rel:.1f} %)" if rel is not None else "")
            + (f", the mean and spread of the IRIs of {_num(draws)} draws of the road from its posterior"
               if draws is not None else "") + ".")
    if rel is not None and rel > _IRI_HALF_WIDTH:
        css = "warn"
        text += (f" The interval is wider than ±{100 * _IRI_HALF_WIDTH:.0f} %: <b>the record does not determine the "
                 "IRI well</b> (its channels see little of the 1.3–30 m wavelengths the IRI weighs).")
    if tr.get("iri_of_profile") is not None:
        text += (f" The smoothed profile's own IRI is {_fixed(tr['iri_of_profile'])} m/km, lower where the "
                 "channels cannot see a band.")
    truth = _finite_or_none(tr.get("iri_true"))
    v = _finite_or_none(iri)
    if truth is not None and v is not None and truth > 0:
        a, b = _finite_or_none(lo), _finite_or_none(hi)
        inside = a is not None and b is not None and a <= truth <= b
        text += (f" The true IRI is {truth:.2f} m/km: the estimate is {100 * (v - truth) / truth:+.1f} % off it, "
                 + ("inside the interval." if inside else
                    "outside the interval, which covers the sensor noise and the prior, not the model's own error."))
        if not inside:
            css = "warn"
    segs = tr.get("segments") or []
    if segs:
        wide = [s for s in segs if (_half_width(s.get("iri"), s.get("iri_lo"), s.get("iri_hi")) or 0) > _IRI_HALF_WIDTH]
        text += (f" {len(wide)} of {len(segs)} segments {'has' if len(wide) == 1 else 'have'} an interval wider "
                 f"than ±{100 * _IRI_HALF_WIDTH:.0f} %"
                 + (": there the record does not determine the segment's IRI well." if wide else "."))
        if wide:
            css = "warn"
        pairs = [(_finite_or_none(s.get("iri")), _finite_or_none(s.get("iri_true")), s) for s in segs]
        pairs = [(e, t, s) for e, t, s in pairs if e is not None and t is not None and t > 0]
        if pairs:
            err = float(np.mean([abs(e - t) / t for e, t, _ in pairs]))
            covered = sum(1 for _, t, s in pairs
                          if _finite_or_none(s.get("iri_lo")) is not None and _finite_or_none(s.get("iri_hi"))
                          is not None and s["iri_lo"] <= t <= s["iri_hi"])
            text += (f" Per segment the estimate is off the true IRI by {100 * err:.1f} % on average (mean absolute), "
                     f"and {covered} of {len(pairs)} true values lie inside their intervals.")
    return _verdict(css, text)


def _coverage_verdict(series: Mapping) -> list[str]:
    """The share of the true profile inside the estimate's ±2σ band, per track with a truth."""
    out = []
    for name, tr in (series.get("tracks") or {}).items():
        if tr.get("true_m") is None or tr.get("sd_m") is None or tr.get("z_m") is None:
            continue
        z, sd, zt = (np.asarray(tr[k], dtype=float) for k in ("z_m", "sd_m", "true_m"))
        if not (z.shape == sd.shape == zt.shape) or not z.size:
            continue
        ok = np.isfinite(z) & np.isfinite(sd) & np.isfinite(zt)
        if not ok.any():
            continue
        share = float(np.mean(np.abs(zt[ok] - z[ok]) <= 2 * sd[ok]))
        css = "ok" if share >= 0.8 else "warn"
        text = (f"<b>Track {_e(name)}</b>: {100 * share:.0f} % of the true profile's points lie within ±2σ of the "
                "estimate (about 95 % where the model describes the vehicle)")
        text += "." if css == "ok" else (": fewer, so the band, which covers the sensor noise and the prior, misses "
                                         "an error of the model.")
        out.append(_verdict(css, text))
    return out


def _close_up_length(result: Mapping) -> float:
    """The length of a close-up: a segment's, else 100 m."""
    for tr in (result.get("tracks") or {}).values():
        segs = tr.get("segments") or []
        if segs:
            try:
                return max(20.0, float(segs[0]["end_m"]) - float(segs[0]["start_m"]))
            except (KeyError, TypeError, ValueError):
                break
    return 100.0


def _close_up(values, width: Optional[float]) -> Optional[tuple]:
    """A window of `width` about the middle of `values` (positions or times),
    None when the record is not at least three times as long."""
    if values is None or width is None or not len(values):
        return None
    lo, hi = float(values[0]), float(values[-1])
    if not math.isfinite(lo) or not math.isfinite(hi) or hi - lo < 3 * width:
        return None
    mid = 0.5 * (lo + hi)
    return mid - 0.5 * width, mid + 0.5 * width


def road_infer_html(result: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML report of ``road infer``: `result` is the ``road infer
    --json`` object (the road estimated from a vehicle's measured response:
    IRI per track and segment with intervals, the fit per channel, and the
    series drawn: the profile with its σ, the measured and re-simulated
    channels and their PSDs); `inputs` what made it (record, model, channels,
    options, command). Keys missing from an older result leave out what needs
    them, with a note."""
    from . import plot

    inputs = dict(inputs or {})
    model = result.get("model", "?")
    tracks: Mapping = result.get("tracks") or {}
    fit: Mapping = result.get("fit") or {}
    series = result.get("series")
    warnings = [str(w) for w in (result.get("warnings") or [])]
    several = len(tracks) > 1

    # What the run was.
    where = f" from <code>{_e(inputs['record'])}</code>" if inputs.get("record") else ""
    intro = [f"The road under {_e(model)}"
             + (f" at {_num(result['speed_kmh'], 4)} km/h" if result.get("speed_kmh") is not None else "")
             + where
             + (f", over {_fixed(result['length_m'], 0)} m" if result.get("length_m") is not None else "")
             + (f", estimated from the channel{'s' if len(fit) > 1 else ''} {_e(', '.join(fit))}" if fit else "")
             + "."]
    grid = []
    if result.get("dx_m") is not None:
        grid.append(f"grid {_num(result['dx_m'], 3)} m")
    if result.get("lag_m") is not None:
        grid.append(f"fixed-lag smoothing over {_num(result['lag_m'], 3)} m")
    if result.get("highpass_m") is not None:
        grid.append(f"profile high-passed at {_num(result['highpass_m'], 3)} m")
    if grid:
        intro.append(f"The estimate: a Kalman filter on the model's linearisation, {', '.join(grid)}.")
    prior = result.get("prior") or {}
    gd = _finite_or_none(prior.get("gd", prior.get("gd_n0")))
    if gd is not None:
        cls = _iso8608_class(gd)
        intro.append(f"The road's prior level Gd(n0) = {gd * 1e6:.3g}·10⁻⁶ m³ at n0 = 0.1 cycles/m"
                     + (f" (ISO 8608 class {cls})" if cls else "")
                     + (", fitted to the record's spectrum." if prior.get("estimated") else ", as given."))
    if result.get("draws") is not None:
        intro.append(f"Intervals from {_num(result['draws'])} draws of the road from its posterior.")
    body = [f"<p>{' '.join(intro)}</p>"]
    notes = []
    if not tracks:
        notes.append("The result has no tracks: no IRI to report.")
    if not fit:
        notes.append("The result has no fit: how well the model explains the record is not reported.")
    if series is None:
        notes.append("The result has no series (an older roughride wrote it): the estimated profile, the channels "
                     "and their spectra are not drawn.")
    for n in notes:
        body.append(f'<p class="warn">Note: {_e(n)}</p>')

    # Verdicts: the fit first (a road is only as good as the model that read it), then the IRI.
    body.append("<h2>Verdicts</h2>")
    units = _channel_units(result)
    for name, f in fit.items():
        body.append(_fit_verdict(name, f, units.get(name)))
    for name, tr in tracks.items():
        body.append(_iri_verdict(f"Track {name}", tr, result.get("draws")))
    mri = _mri(result)
    if mri is not None:
        rel = _half_width(*mri)
        body.append(_verdict(
            "warn" if rel is not None and rel > _IRI_HALF_WIDTH else "ok",
            f"<b>MRI</b> (the mean of the two tracks' IRI) = {_fixed(mri[0])} m/km, 95 % interval "
            f"{_interval(mri[1], mri[2])} m/km" + (f" (±{100 * rel:.1f} %)" if rel is not None else "") + "."
            + (" The interval is wider than ±10 %: the record does not determine the MRI well."
               if rel is not None and rel > _IRI_HALF_WIDTH else "")))
    if series is not None:
        body += _coverage_verdict(series)
    if warnings:
        one = len(warnings) == 1
        body.append(_verdict("warn", f"The estimator gave {len(warnings)} warning{'' if one else 's'} (listed below): "
                                     f"read {'it' if one else 'them'} before trusting the road."))
    else:
        body.append(_verdict("ok", "The estimator gave no warning."))
    if warnings:
        body.append("<h2>Warnings</h2><ul>" + "".join(f'<li class="warn">{_e(w)}</li>' for w in warnings) + "</ul>")

    # The IRI.
    if tracks:
        body.append("<h2>IRI</h2>")
        truth = any(tr.get("iri_true") is not None for tr in tracks.values())
        heads = ["track", "IRI m/km", "95 % interval m/km", "± %", "IRI of the smoothed profile m/km"]
        heads += ["true IRI m/km"] if truth else []
        rows = []
        for name, tr in tracks.items():
            rel = _half_width(tr.get("iri"), tr.get("iri_lo"), tr.get("iri_hi"))
            row = [name, _fixed(tr.get("iri")), _interval(tr.get("iri_lo"), tr.get("iri_hi")),
                   _fixed(None if rel is None else 100 * rel, 1), _fixed(tr.get("iri_of_profile"))]
            rows.append(row + ([_fixed(tr.get("iri_true"))] if truth else []))
        if mri is not None:
            rel = _half_width(*mri)
            rows.append(["MRI (mean of the tracks)", _fixed(mri[0]), _interval(mri[1], mri[2]),
                         _fixed(None if rel is None else 100 * rel, 1), None] + ([None] if truth else []))
        body.append(_table(heads, rows))
        names = [n for n in tracks if tracks[n].get("segments")]
        if names:
            body.append("<h3>Per segment</h3>")
            seg_truth = any(s.get("iri_true") is not None for n in names for s in tracks[n]["segments"])
            body.append(_figure_or_note(lambda: plot.iri_segments(result, tracks=names),
                                        "IRI per segment with its 95 % interval (bars)"
                                        + (" and the true IRI (black)" if seg_truth or truth else "")
                                        + "; dashed: the whole record, its interval shaded."))
            heads = ["segment m"]
            for n in names:
                prefix = f"{n}: " if several else ""
                heads += [f"{prefix}IRI m/km", f"{prefix}95 % m/km"] + ([f"{prefix}true m/km"] if seg_truth else [])
            rows = []
            for i, s in enumerate(tracks[names[0]]["segments"]):
                a, b = _finite_or_none(s.get("start_m")), _finite_or_none(s.get("end_m"))
                row = ["–" if a is None or b is None else f"{a:.0f}–{b:.0f}"]
                for n in names:
                    sn = tracks[n]["segments"][i] if i < len(tracks[n]["segments"]) else {}
                    row += [_fixed(sn.get("iri")), _interval(sn.get("iri_lo"), sn.get("iri_hi"))]
                    row += [_fixed(sn.get("iri_true"))] if seg_truth else []
                rows.append(row)
            body.append(_table(heads, rows))
        else:
            body.append('<p class="warn">Note: the result has no segments: the IRI per segment is not shown.</p>')

    # The road.
    if series is not None:
        body.append("<h2>The estimated road</h2>")
        has_truth = any(t.get("true_m") is not None for t in (series.get("tracks") or {}).values())
        hp = result.get("highpass_m")
        what = ("The estimated elevation" + (f" (high-passed at {_num(hp, 3)} m, as profilers report it)" if hp else "")
                + " with its ±2σ band" + (", over the true profile (black)" if has_truth else
                                          "; no true profile was given"))
        body.append(_figure_or_note(lambda: plot.road_estimate(result), what + "."))
        span = _close_up(series.get("x_m"), _close_up_length(result))
        if span is not None:
            body.append(_figure_or_note(lambda: plot.road_estimate(result, span=span),
                                        f"Close-up of {span[0]:.0f}–{span[1]:.0f} m: {what[0].lower()}{what[1:]}."))

    # The fit.
    if fit or series is not None:
        body.append("<h2>The fit</h2>")
    if fit:
        rows = []
        for name, f in fit.items():
            unit = units.get(name)
            rows.append([name, _fixed(f.get("r2")), _fixed(f.get("innovation_variance")), _fixed(f.get("whiteness")),
                         f.get("noise_sd"), unit or "–",
                         "estimated" if f.get("noise_estimated") else "given"])
        body.append(_table(("channel", "R²", "innovation variance (1 expected)",
                            "largest innovation autocorrelation, lags 1–10", "noise σ", "unit", "noise"), rows))
    if series is not None:
        chans = series.get("channels") or {}
        if not chans:
            body.append('<p class="warn">Note: the series have no channels: the measured and re-simulated '
                        "responses are not drawn.</p>")
        else:
            body.append(_figure_or_note(lambda: plot.response_fit(result),
                                        "Each measured channel and the model re-simulated on the estimated road, "
                                        "both about their means as R² compares them."))
            t = next(iter(chans.values())).get("t_s")
            speed = _finite_or_none(result.get("speed_kmh"))
            span_t = _close_up(t, _close_up_length(result) / (speed / 3.6) if speed else None)
            if span_t is not None:
                body.append(_figure_or_note(lambda: plot.response_fit(result, span=span_t),
                                            f"Close-up of {span_t[0]:.1f}–{span_t[1]:.1f} s: the measured and the "
                                            "re-simulated channels."))
            if any("psd" in c for c in chans.values()):
                body.append(_figure_or_note(lambda: plot.response_fit_psd(result),
                                            "Welch PSDs of each measured channel and of the re-simulated one."))
            else:
                body.append('<p class="warn">Note: the series have no PSDs of the channels: the spectra are not '
                            "drawn.</p>")

    # Calibration.
    cal = result.get("calibration") or {}
    calibrated = result.get("calibrated") or {}
    if cal or calibrated:
        body.append("<h2>Calibration</h2>")
        before, after = _finite_or_none(cal.get("objective_before")), _finite_or_none(cal.get("objective_after"))
        if before is not None and after is not None:
            lowered = after < before
            body.append(_verdict(
                "ok" if lowered else "warn",
                f"Calibration {'lowered' if lowered else 'did not lower'} the objective from {before:.4g} to "
                f"{after:.4g}" + (f" ({100 * (after - before) / before:+.1f} %)" if before else "") + "."
                + ("" if lowered else " The model's parameters were not improved by the record.")))
        params = cal.get("parameters") or {}
        if params:
            rows, at_bound = [], []
            for name, p in params.items():
                b, a, lo, hi = (_finite_or_none(p.get(k)) for k in ("before", "after", "lo", "hi"))
                rows.append([name, b, a, None if a is None or not b else 100 * (a - b) / b, lo, hi])
                if a is not None and lo is not None and hi is not None and hi > lo:
                    tol = 1e-6 * (hi - lo)
                    if a <= lo + tol or a >= hi - tol:
                        at_bound.append(name)
            body.append(_table(("parameter", "before", "after", "change %", "lower bound", "upper bound"), rows))
            if at_bound:
                body.append(_verdict(
                    "warn", f"{_e(', '.join(at_bound))} ended at a bound: the record would move "
                            f"{'it' if len(at_bound) == 1 else 'them'} further, so the bounds or the model may be "
                            "wrong."))
        elif calibrated:
            body.append(_table(("parameter", "calibrated value"), list(calibrated.items())))

    body.append(_inputs_section(inputs))
    return _page(f"roughride road infer: {model}", body)


# ---- network (roughride.network; built in _network_report.py) -------------------

def network_html(result: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML network view: `result` is :func:`roughride.network.network_result`'s dict."""
    from ._network_report import network_html as build

    return build(result, inputs)


# ---- command line --------------------------------------------------------------

def _modes_page(result: Mapping, inputs: Mapping) -> str:
    from .animate import modes_html
    return modes_html(result, inputs)


def _run_page(result: Mapping, inputs: Mapping) -> str:
    from .animate import run_html
    return run_html(result, inputs)


_BUILDERS = {"impact": impact_html, "sweep": sweep_html, "compare": compare_html, "road_infer": road_infer_html,
             "network": network_html, "modes": _modes_page, "simulate": _run_page}


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m roughride.report",
                                description="A self-contained HTML report from a verb's JSON result.")
    p.add_argument("kind", choices=sorted(_BUILDERS))
    p.add_argument("--result", required=True, help="the verb's --json output (a file)")
    p.add_argument("--inputs", help="the run's inputs as JSON (model, road, speed, options, command)")
    p.add_argument("-o", "--output", required=True, help="the report, FILE.html")
    a = p.parse_args(argv)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("roughride report: needs matplotlib: apt-get install python3-matplotlib", file=sys.stderr)
        return 1
    loaded = []
    for path in (a.result, a.inputs):
        if path is None:
            loaded.append({})
            continue
        try:
            with open(path, encoding="utf-8") as f:
                loaded.append(json.load(f))
        except OSError as e:
            print(f"roughride report: {path}: {e.strerror}", file=sys.stderr)
            return 2
        except json.JSONDecodeError as e:
            print(f"roughride report: {path}:{e.lineno}: not JSON ({e.msg})", file=sys.stderr)
            return 2
    try:
        text = _BUILDERS[a.kind](loaded[0], loaded[1])
    except (KeyError, TypeError) as e:
        print(f"roughride report: {a.result}: not a {a.kind} result (missing {e})", file=sys.stderr)
        return 2
    try:
        write(text, a.output)
    except OSError as e:
        print(f"roughride report: {a.output}: {e.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
