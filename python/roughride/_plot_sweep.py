"""A sweep's figures against what was swept (``sweep()``, ``sweep --json``):
the nominal case with the cases that change one thing of it — the speed
(km/h), the road (its IRI, m/km, the ISO 8608 class marked), a parameter (%
of its nominal value) or the road's seed — one panel per headline figure
that the group varies. Part of roughride.plot."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Optional

import numpy as np

from ._plot_base import FIGURE_NAMES, FIGURE_UNITS, FONT, TICK, _axes, _label, _new_figure, _title

# The headline figures in the order a report shows them; others follow.
FIGURE_ORDER = ("aw_z", "aw_x", "aw_y", "aw_roll", "aw_pitch", "av_health", "a8", "a8_av", "vdv", "dlc",
                "lift_off_share", "min_tire_load_N", "road_damage_factor", "energy_per_km_J", "fuel_l_per_100km",
                "fuel_roughness_l_per_100km", "fuel_roughness_share")
SHARE = "fuel_roughness_share"   # derived: fuel_roughness / fuel, %


def _nominal(sweep: Mapping) -> Mapping:
    results = list(sweep["results"])
    name = sweep.get("nominal", results[0]["case"] if results else None)
    for r in results:
        if r["case"] == name:
            return r
    raise ValueError("the sweep has no nominal case")


def _iri(r: Mapping) -> float:
    values = [float(v) for k, v in r["figures"].items() if k.startswith("iri_") and v is not None]
    return float(np.mean(values)) if values else float("nan")


def sweep_groups(sweep: Mapping) -> list[dict]:
    """The one-at-a-time groups of a sweep, each the nominal and the cases
    that change one thing of it, sorted along that thing: dicts with ``by``
    ("speed", "road", "seed" or the parameter's name), ``xlabel``, ``x``,
    ``ticks`` (a label per point) and ``cases`` (the results). Groups of
    fewer than two points are left out."""
    nominal = _nominal(sweep)
    others = [r for r in sweep["results"] if r is not nominal]

    def same(r, *keys):
        return all(r.get(k) == nominal.get(k) for k in keys)

    groups = []
    speed = [r for r in others if str(r["case"]).startswith("speed=") and same(r, "parameters", "road", "seed")]
    if speed:
        rows = sorted([nominal, *speed], key=lambda r: float(r["speed_kmh"]))
        groups.append({"by": "speed", "xlabel": "speed (km/h)", "x": [float(r["speed_kmh"]) for r in rows],
                       "ticks": [f"{float(r['speed_kmh']):.4g}" for r in rows], "cases": rows})
    road = [r for r in others if r.get("road") != nominal.get("road") and same(r, "parameters", "seed")
            and abs(float(r["speed_kmh"]) - float(nominal["speed_kmh"])) < 1e-9]
    if road and all(np.isfinite(_iri(r)) for r in [nominal, *road]):
        rows = sorted([nominal, *road], key=_iri)
        groups.append({"by": "road", "xlabel": "road roughness: IRI (m/km), the road marked",
                       "x": [_iri(r) for r in rows],
                       "ticks": [str(r["road"]).replace("iso8608:", "class ") for r in rows], "cases": rows})
    seeds = [r for r in others if r.get("seed") != nominal.get("seed") and same(r, "parameters", "road")
             and abs(float(r["speed_kmh"]) - float(nominal["speed_kmh"])) < 1e-9]
    if seeds:
        rows = sorted([nominal, *seeds], key=lambda r: int(r["seed"]))
        groups.append({"by": "seed", "xlabel": "seed of the generated road (–)", "x": [int(r["seed"]) for r in rows],
                       "ticks": [str(r["seed"]) for r in rows], "cases": rows})
    nominal_values = {}
    for r in others:
        nominal_values.update(r.get("nominal_parameters") or {})
    by_parameter: dict = {}
    for r in others:
        p = r.get("parameters") or {}
        if len(p) == 1 and same(r, "road", "seed") and abs(float(r["speed_kmh"]) - float(nominal["speed_kmh"])) < 1e-9:
            by_parameter.setdefault(next(iter(p)), []).append(r)
    for name, rows in by_parameter.items():
        base = nominal_values.get(name)
        if base:
            xs = [100.0, *[100.0 * float(r["parameters"][name]) / float(base) for r in rows]]
            xlabel = f"{name} (% of its nominal value {float(base):.6g})"
        else:   # no nominal value to scale by: the values themselves
            xs = [float("nan"), *[float(r["parameters"][name]) for r in rows]]
            xlabel = f"{name} (the model's unit)"
        pairs = sorted(zip(xs, [nominal, *rows]), key=lambda p: (np.isnan(p[0]), p[0]))
        pairs = [p for p in pairs if np.isfinite(p[0])]
        if len(pairs) >= 2:
            groups.append({"by": name, "xlabel": xlabel, "x": [p[0] for p in pairs],
                           "ticks": [f"{p[0]:.4g}" for p in pairs], "cases": [p[1] for p in pairs]})
    return groups


def _value(r: Mapping, key: str) -> float:
    f = r["figures"]
    if key == SHARE:
        fuel, rough = f.get("fuel_l_per_100km"), f.get("fuel_roughness_l_per_100km")
        return 100.0 * float(rough) / float(fuel) if fuel else float("nan")
    v = f.get(key)
    return float("nan") if v is None else float(v)


def varied_figures(group: Mapping) -> list[str]:
    """The headline figures the group's cases change (by more than 1e-9
    relative), in report order; with the fuel, the roughness's share of it."""
    rows = group["cases"]
    keys = [k for k in FIGURE_ORDER if k == SHARE or all(k in r["figures"] for r in rows)]
    keys += [k for k in rows[0]["figures"] if k not in keys and not k.startswith("iri_")
             and all(k in r["figures"] for r in rows)]
    if not all("fuel_l_per_100km" in r["figures"] for r in rows):
        keys.remove(SHARE)
    out, drawn = [], []
    for k in keys:
        v = np.array([_value(r, k) for r in rows])
        finite = v[np.isfinite(v)]
        if finite.size < 2 or not np.ptp(finite) > 1e-9 * max(np.max(np.abs(finite)), 1e-300):
            continue
        # A figure equal to one already drawn (a one-axis seat: a_v = a_w,z = A(8)) is left out.
        if any(np.allclose(v, d, rtol=1e-12, atol=0, equal_nan=True) for d in drawn):
            continue
        out.append(k)
        drawn.append(v)
    return out


UNITS = {**FIGURE_UNITS, "fuel_l_per_100km": "L/100 km", "fuel_roughness_l_per_100km": "L/100 km", SHARE: "%",
         "aw_roll": "rad/s^2", "aw_pitch": "rad/s^2"}
NAMES = {**FIGURE_NAMES, "fuel_l_per_100km": "fuel", "fuel_roughness_l_per_100km": "fuel: roughness",
         SHARE: "roughness share of fuel", "aw_roll": "$a_{w,roll}$", "aw_pitch": "$a_{w,pitch}$"}


def sweep_figures(sweep: Mapping, by: str = "speed", figures=None, *, title: Optional[str] = None):
    """The headline `figures` (default: every one the group varies) of the
    sweep's group `by` ("speed", "road", "seed" or a parameter's name; see
    :func:`sweep_groups`) against what was swept, one panel per figure
    with its unit; the nominal case as a filled marker."""
    groups = {g["by"]: g for g in sweep_groups(sweep)}
    if by not in groups:
        raise ValueError(f"the sweep has no group {by!r} of two cases or more (groups: {', '.join(groups) or 'none'})")
    g = groups[by]
    figures = list(figures) if figures else varied_figures(g)
    if not figures:
        raise ValueError(f"no headline figure changes along {by!r}")
    nominal = _nominal(sweep)
    x = np.asarray(g["x"], dtype=float)
    at_nominal = [i for i, r in enumerate(g["cases"]) if r is nominal or r["case"] == nominal["case"]]
    ncols = 2 if len(figures) > 4 else 1
    nrows = -(-len(figures) // ncols)
    fig = _new_figure(min(0.9 + 1.7 * nrows, 9.5))
    axs = _axes(fig, nrows, ncols, sharex=True)
    def cell(i):   # column-major: the first column fills first
        return axs[i % nrows, i // nrows]

    for i, key in enumerate(figures):
        ax = cell(i)
        y = np.array([_value(r, key) for r in g["cases"]])
        ax.plot(x, y, "o-", ms=4, lw=1.0, color="C0", mfc="white", gid=f"sweep:{by}:{key}")
        ax.plot(x[at_nominal], y[at_nominal], "o", ms=4, color="C0", gid=f"nominal:{by}:{key}")
        ax.set_ylabel(_label(NAMES.get(key, key), UNITS.get(key)), fontsize=FONT)
        ax.tick_params(labelsize=TICK)
        ax.grid(alpha=0.3)
        if by == "road":
            for xi, yi, t in zip(x, y, g["ticks"]):
                ax.annotate(t, (xi, yi), textcoords="offset points", xytext=(3, 4), fontsize=6, color="0.3")
    for j in range(len(figures), nrows * ncols):   # an empty last cell
        cell(j).set_visible(False)
    for c in range(ncols):
        last = min((c + 1) * nrows, len(figures)) - 1
        cell(last).set_xlabel(g["xlabel"], fontsize=FONT)
        cell(last).tick_params(labelbottom=True)
    _title(fig, title)
    return fig


def channel_rms_vs_speed(result: Mapping, channels=None, *, title: Optional[str] = None):
    """The r.m.s. of channels against speed from ``simulate --speed A,B,… --json``
    (its ``results``, one per speed): a line per channel through the simulated
    r.m.s., the measured runs' r.m.s. (``--measured SPEED:FILE``) as markers
    at their speeds; one panel per unit."""
    from ._plot_base import _legend, unit_text

    runs = list(result.get("results") or [result])
    if not runs or "channels" not in runs[0] or "speed_kmh" not in runs[0]:
        raise ValueError("not `roughride simulate --speed … --json` output (results with speed_kmh and channels)")
    runs = sorted(runs, key=lambda r: float(r["speed_kmh"]))
    names = list(channels) if channels else list(runs[0]["channels"])
    for c in names:
        if c not in runs[0]["channels"]:
            raise ValueError(f"no channel {c!r} in the runs (channels: {', '.join(runs[0]['channels'])})")
    units = {c: runs[0]["channels"][c].get("unit", "") for c in names}
    by_unit: dict = {}
    for c in names:
        by_unit.setdefault(units[c], []).append(c)
    fig = _new_figure(min(1.1 + 2.4 * len(by_unit), 9.5))
    axs = _axes(fig, len(by_unit), 1, sharex=True)[:, 0]
    speeds = np.array([float(r["speed_kmh"]) for r in runs])
    k = 0
    for ax, (unit, chans) in zip(axs, by_unit.items()):
        for c in chans:
            y = np.array([float(r["channels"][c]["rms"]) for r in runs])
            ax.plot(speeds, y, "-", lw=1.1, color=f"C{k % 10}", marker=".", label=f"{c}, simulated",
                    gid=f"simulated:{c}")
            mx, my = [], []
            for r in runs:
                for m in r.get("measured", []):
                    if c in m.get("channels", {}):
                        mx.append(float(r["speed_kmh"]))
                        my.append(float(m["channels"][c]["rms"]))
            if mx:
                ax.plot(mx, my, "o", ms=6, mfc="none", mec=f"C{k % 10}", mew=1.3, ls="none",
                        label=f"{c}, measured", gid=f"measured:{c}")
            k += 1
        ax.set_ylabel(f"r.m.s. ({unit_text(unit or None)})", fontsize=FONT)
        ax.tick_params(labelsize=TICK)
        _legend(ax, loc="upper left")
    axs[-1].set_xlabel("speed (km/h)", fontsize=FONT)
    model = runs[0].get("model")
    _title(fig, title if title is not None else (f"{model}: r.m.s. against speed" if model else None))
    return fig
