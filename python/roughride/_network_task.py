"""The task of :mod:`roughride.network`: one section × vehicle, run in a Dask worker.

A module of its own so that a worker unpickles :func:`impact_task` by its
name (``roughride._network_task.impact_task``) whatever runs the client.
"""

from __future__ import annotations

import functools
import math
import os
import socket
import time
import warnings
from typing import Any

import roughride

from ._network_io import printable


@functools.lru_cache(maxsize=32)
def _model(spec: str) -> roughride.Model:
    """A compiled model, loaded once per worker process (Model objects are not pickled)."""
    return roughride.load_model(spec)


def totals_row(report: dict) -> dict[str, Any]:
    """The results columns of an ``impact --json`` object's total."""
    t = report["total"]
    seat, safety, wear = t["seat"], t["safety"], t.get("wear", {})
    iri = list(t.get("iri", {}).values())
    fuel = t.get("fuel") or {}
    kj = (lambda v: None if v is None else v / 1000)
    return {"iri": sum(iri) / len(iri) if iri else None, "tracks": len(iri), "seat_aw": seat.get("aw"),
            "seat_av": seat.get("av"), "seat_vdv": seat.get("vdv"), "a8": seat.get("a8"),
            "comfort": seat.get("comfort"), "dlc": safety.get("dlc"), "lift_share": safety.get("lift_off_share"),
            "worst_tire": safety.get("worst_tire"), "min_tire_load_n": safety.get("min_tire_load"),
            "damage": t.get("road_damage_factor"), "energy_kj_per_km": kj(t.get("energy_per_km_J")),
            "dampers_kj_per_km": kj(wear.get("dampers_j_per_km")), "tires_kj_per_km": kj(wear.get("tires_j_per_km")),
            "fuel_l_per_100km": fuel.get("l_per_100km"),
            "fuel_roughness_l_per_100km": fuel.get("roughness_l_per_100km"),
            "length_m": t["end_m"] - t["start_m"], "duration_s": t.get("duration_s")}


def section_road(profile: str, lane: str):
    """The road of a section: the profile file as `impact --road` reads it,
    or, with a lane, one of its tracks (a track name such as left/right) or,
    in an OpenCRG file, the elevations at lateral offsets in m ("1.75", or
    "2.65;0.85" for a left and a right wheel track)."""
    if not lane:
        return profile
    if profile.lower().endswith(".crg"):
        return roughride.read_profile(profile, offsets=[float(v) for v in lane.split(";")])
    road = roughride.read_profile(profile)
    if lane not in road.track_names:
        raise roughride.InputError(f"{profile}: lane {lane!r}: no such track (the file has "
                                   f"{', '.join(road.track_names)})")
    return roughride.Road(road[lane], road.dx, road.x0)


@functools.lru_cache(maxsize=8)
def _inferred(record: str, stamp: str, options: tuple) -> roughride.RoadInference:
    """A section's road inferred from its ride record (``road infer``), once
    per worker for all the fleet's vehicles on it; `stamp` (the file's size
    and time) makes a changed record a new key."""
    o = dict(options)
    speed = o.get("speed_kmh")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # its warnings go into the row, once
        return roughride.infer_road(_model(o["model"]), record, list(o["channels"]),
                                    None if speed is None else speed / 3.6, input_units=o["input_units"],
                                    noise=dict(o["noise"]) or None, prior=o.get("prior"), segment=o["segment"])


def inferred_road(spec: dict) -> roughride.RoadInference:
    st = os.stat(spec["record"])
    o = dict(spec["inference"], segment=spec["segment"])
    key = tuple(sorted((k, tuple(sorted(v.items())) if isinstance(v, dict) else tuple(v) if isinstance(v, list)
                        else v) for k, v in o.items()))
    return _inferred(spec["record"], f"{st.st_size}:{st.st_mtime_ns}", key)


def impact_task(spec: dict) -> dict[str, Any]:
    """One section × vehicle: the results row. Bad input or an untrustworthy
    run gives a row with status 'failed' and the error (the study goes on)."""
    row = {k: spec[k] for k in ("section", "lane", "vehicle", "model", "speed_kmh")}
    row["task_key"] = spec["key"]
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    start = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            per_section = spec["exposure"] == "section"
            inferred = inferred_road(spec) if spec.get("record") else None
            road = inferred.profile if inferred is not None else section_road(spec["profile"], spec["lane"])
            report = roughride.impact(_model(spec["model"]), road,
                                      spec["speed_kmh"],
                                      segment=spec["segment"], exposure="8h" if per_section else spec["exposure"],
                                      longitudinal=spec["longitudinal"])
        row.update(totals_row(report))
        row["road"] = "profile"
        if inferred is not None:
            # The IRI of the posterior draws and its interval, not of the
            # smoothed estimate the vehicles drove (which is a little smoother).
            tracks = inferred.track_names
            row["road"] = "inferred"
            row["iri"] = sum(inferred.iri[t]["iri"] for t in tracks) / len(tracks)
            row["iri_lo"] = sum(inferred.iri[t]["iri_lo"] for t in tracks) / len(tracks)
            row["iri_hi"] = sum(inferred.iri[t]["iri_hi"] for t in tracks) / len(tracks)
            row["fit_r2"] = min(f["r2"] for f in inferred.fit.values())
            for w in inferred.warnings:
                caught.append(warnings.WarningMessage(w, RuntimeWarning, "", 0))
        if per_section and row["a8"] is not None:
            # A(8) grows as √T: the contribution of one pass, T = the time on the section.
            row["a8"] *= math.sqrt(row["duration_s"] / 28800.0)
        row["status"], row["error"] = "ok", None
        row["warning"] = printable("; ".join(dict.fromkeys(str(w.message) for w in caught)), 2000) or None
    except (roughride.InputError, roughride.NumericalError, ValueError, ArithmeticError, OSError,
            RuntimeError, KeyError) as e:
        # What the message quotes of a file is kept printable and short.
        row["status"], row["error"] = "failed", f"{type(e).__name__}: {printable(e, 500)}"
    row["elapsed_s"] = time.perf_counter() - start
    return row
