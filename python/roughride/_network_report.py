"""The network view of :mod:`roughride.report`: a study's worst sections.

Built from :func:`roughride.network.network_result` (the ranked sections of
a results file, with their geometry, the failed tasks and the fleet): a
table and a bar chart of the worst sections, a map of the sections coloured
by the ranking measure where the study gave geometry (WKT; a POINT as a
marker), the failed sections with their errors, and the fleet.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Optional

from ._network_study import MEASURES, wkt_lines
from ._html_base import _e, _figure_or_note, _inputs_section, _num, _page, _table, _verdict

_SHOWN = ("iri", "seat_aw", "a8", "dlc", "lift_share", "damage", "energy_kj_per_km")


def _label(by: str, units: Mapping) -> str:
    return "weighted cost" if by == "cost" else f"{by} ({units.get(by, MEASURES.get(by, ('',))[0])})"


def _worst_chart(worst: list, by: str, units: Mapping):
    from matplotlib.figure import Figure

    if not worst:
        raise ValueError("no section has a value")
    fig = Figure(figsize=(6.5, 0.3 * len(worst) + 1.2))
    ax = fig.add_subplot()
    ax.barh(range(len(worst)), [r["value"] for r in worst], color="#b33", gid="network:worst")
    ax.set_yticks(range(len(worst)), [r["section"] for r in worst], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(_label(by, units), fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def _map(sections: list, by: str, units: Mapping):
    from matplotlib import colormaps
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    drawn = [(r, wkt_lines(r["geometry"])) for r in sections if r.get("geometry")]
    if not drawn:
        raise ValueError("no section has geometry")
    values = [r["value"] for r, _ in drawn if r["value"] is not None]
    norm = Normalize(min(values, default=0), max(values, default=1))
    cmap = colormaps["viridis"]
    fig = Figure(figsize=(6.5, 5))
    ax = fig.add_subplot()
    for r, lines in drawn:
        colour = "#999" if r["value"] is None else cmap(norm(r["value"]))
        points = [line[0] for line in lines if len(line) == 1]       # a section given as a POINT
        if points:
            ax.scatter([p[0] for p in points], [p[1] for p in points], color=[colour], s=25,
                       marker="o" if r["value"] is not None else "x", gid=f"section:{r['section']}")
        if len(points) < len(lines):
            ax.add_collection(LineCollection([line for line in lines if len(line) > 1], colors=[colour],
                                             linewidths=2.5 if r["value"] is not None else 1,
                                             linestyles="solid" if r["value"] is not None else "dashed",
                                             gid=f"section:{r['section']}"))
    ax.autoscale()
    ax.set_aspect("equal", adjustable="datalim")
    ax.tick_params(labelsize=8)
    from matplotlib.cm import ScalarMappable
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.8)
    bar.set_label(_label(by, units), fontsize=9)
    bar.ax.tick_params(labelsize=8)
    fig.tight_layout()
    return fig


def network_html(result: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The HTML network view of a ranked study: `result` is
    :func:`roughride.network.network_result`'s dict (``by``, ``top``,
    ``sections`` worst first, ``failed``, ``fleet``, ``weights``)."""
    inputs = dict(inputs or {})
    by, units = result["by"], result.get("units", {})
    sections = list(result["sections"])
    top = int(result.get("top") or 20)
    worst = [r for r in sections if r.get("value") is not None][:top]
    failed = result.get("failed", [])
    total_km = sum(r["length_m"] for r in sections) / 1000
    body = [f"<p>{len(sections)} sections, {_num(total_km, 5)} km, ranked by {_e(_label(by, units))}; fleet: "
            + _e(", ".join(f"{v['name']} ({v['model']} at {_num(v['speed_kmh'], 4)} km/h)"
                           for v in result.get("fleet", []))) + ".</p>", "<h2>Verdicts</h2>"]
    if worst:
        w = worst[0]
        body.append(_verdict("warn", f"The worst section is <b>{_e(w['section'])}</b> ({_e(_label(by, units))} "
                             f"{_num(w['value'], 4)}); the {len(worst)} worst are {_num(sum(r['length_m'] for r in worst) / 1000, 4)} "
                             f"km of the network's {_num(total_km, 5)} km."))
    body.append(_verdict("bad" if failed else "ok",
                         f"{len(failed)} task(s) failed (listed below); their sections are not ranked." if failed
                         else "Every section × vehicle task completed."))
    if by == "cost":
        body.append(_verdict("ok", "Weighted cost = length (km) × Σ over vehicles of traffic × Σ over measures of "
                             "weight × measure ÷ the network's mean of that measure; weights: "
                             + _e(", ".join(f"{k} {v:g}" for k, v in result.get("weights", {}).items())) + "."))
    body.append(f"<h2>The {len(worst)} worst sections</h2>")
    body.append(_figure_or_note(lambda: _worst_chart(worst, by, units),
                                f"The worst sections by {_label(by, units)}, worst at the top."))
    heads = ["rank", "section", "lane", "length m", _label(by, units),
             *[f"{m} ({units.get(m, '')})" for m in _SHOWN]]
    body.append(_table(heads, [[r["rank"], r["section"], r.get("lane") or "", r["length_m"], r["value"],
                                *[r.get(m) for m in _SHOWN]] for r in worst], left=3))
    if any(r.get("geometry") for r in sections):
        body.append("<h2>Map</h2>")
        body.append(_figure_or_note(lambda: _map(sections, by, units),
                                    f"The sections coloured by {_label(by, units)} (grey dashed: no value)."))
    if failed:
        body.append("<h2>Failed tasks</h2>")
        body.append(_table(("section", "vehicle", "error"), [(f["section"], f["vehicle"], f["error"] or "")
                                                             for f in failed], left=3))
    if result.get("fleet"):
        body.append("<h2>Fleet</h2>")
        body.append(_table(("vehicle", "model", "speed km/h", "share"),
                           [(v["name"], v["model"], v["speed_kmh"], v["share"]) for v in result["fleet"]], left=2))
    inputs.setdefault("study", result.get("study", ""))
    body.append(_inputs_section(inputs))
    return _page("roughride network", body)
