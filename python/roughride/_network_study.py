"""The network study file of :mod:`roughride.network`: reading and checking it.

A study is a YAML file naming a sections CSV, a fleet and options
(docs/network.md). Everything is checked before anything runs or is written:
a mistake raises :class:`StudyError` naming the file, the line and the field.
"""

from __future__ import annotations

import csv
import hashlib
import math
import os
import re
from dataclasses import dataclass, field
from typing import Optional

import roughride


class StudyError(ValueError):
    """Bad study input: ``file``, ``line`` (1-based, 0 when unknown) and ``field``."""

    def __init__(self, file: str, line: int, field_: str, detail: str):
        self.file, self.line, self.field, self.detail = file, line, field_, detail
        where = f"{file}:{line}" if line else file
        super().__init__(f"{where}: {field_}: {detail}" if field_ else f"{where}: {detail}")


# The measures of a results row (column, unit, what it is), all "higher is worse".
MEASURES = {
    "iri": ("m/km", "International Roughness Index of the profile (mean of its tracks)"),
    "seat_aw": ("m/s²", "seat frequency-weighted r.m.s. a_w (ISO 2631-1)"),
    "seat_av": ("m/s²", "seat vibration total value a_v"),
    "seat_vdv": ("m/s^1.75", "seat vibration dose value over the section"),
    "a8": ("m/s²", "A(8) of one pass (exposure: section, the default), or for the study's daily exposure"),
    "dlc": ("–", "dynamic load coefficient of the worst tyre"),
    "lift_share": ("–", "share of the time a tyre is off the road"),
    "damage": ("–", "road-damage factor (power law, 1 on a smooth road)"),
    "energy_kj_per_km": ("kJ/km", "energy dissipated by the suspension and tyres per km"),
    "dampers_kj_per_km": ("kJ/km", "energy dissipated by the dampers per km"),
    "tires_kj_per_km": ("kJ/km", "energy dissipated by the tyres per km"),
    "fuel_l_per_100km": ("L/100 km", "fuel (longitudinal: cruise only)"),
    "fuel_roughness_l_per_100km": ("L/100 km", "the roughness's share of the fuel (cruise only)"),
}

# The weighted cost's default weights (docs/network.md).
DEFAULT_WEIGHTS = {"energy_kj_per_km": 1.0, "seat_aw": 1.0, "dlc": 1.0, "damage": 1.0}

_WKT = re.compile(r"^\s*(MULTI)?LINESTRING\s*(Z\s*)?\(", re.IGNORECASE)


@dataclass(frozen=True)
class Vehicle:
    name: str
    model: str            # a built-in name or an absolute model-file path
    speed_kmh: float
    share: float          # normalised: the shares sum to 1
    longitudinal: str = "constant"


@dataclass(frozen=True)
class Section:
    id: str
    profile: str          # absolute path
    lane: str
    length_m: float
    geometry: Optional[str]
    traffic: dict = field(default_factory=dict)   # vehicle name -> vehicles per day (or the share)
    line: int = 0


@dataclass
class Study:
    path: str
    sections_path: str
    sections: list
    fleet: list
    segment: float = 100.0
    exposure: str = "section"   # "section": A(8) of one pass; else impact's --exposure
    weights: dict = field(default_factory=lambda: dict(DEFAULT_WEIGHTS))
    traffic_unit: str = "share"     # "vehicles/day" when the sections CSV has aadt_<vehicle> columns

    def tasks(self) -> list[dict]:
        """One task per section × vehicle: plain data (picklable), with its key."""
        out = []
        for s in self.sections:
            try:
                st = os.stat(s.profile)
                stamp = f"{st.st_size}:{st.st_mtime_ns}"
            except OSError:
                stamp = "missing"
            for v in self.fleet:
                spec = {"section": s.id, "lane": s.lane, "vehicle": v.name, "model": v.model,
                        "speed_kmh": v.speed_kmh, "profile": s.profile, "segment": self.segment,
                        "exposure": self.exposure, "longitudinal": v.longitudinal}
                ident = repr(sorted(spec.items())) + stamp + _model_stamp(v.model)
                spec["key"] = "rr-impact-" + hashlib.sha1(ident.encode()).hexdigest()[:20]
                out.append(spec)
        return out


def _model_stamp(model: str) -> str:
    if os.path.isfile(model):
        with open(model, "rb") as f:
            return hashlib.sha1(f.read()).hexdigest()
    return model


# ----------------------------------------------------------------------------- YAML with line numbers

def _lines(node, path=(), out=None) -> dict:
    """{path tuple: 1-based line} of every key and item of a composed YAML node."""
    import yaml

    out = {} if out is None else out
    out[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            key = getattr(k, "value", None)
            out[path + (key,)] = k.start_mark.line + 1
            _lines(v, path + (key,), out)
            out[path + (key,)] = k.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _lines(v, path + (i,), out)
    return out


def _read_yaml(path: str):
    try:
        import yaml
    except ImportError:
        raise StudyError(path, 0, "", "reading a study needs PyYAML: apt-get install python3-yaml") from None
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(path, 0, "", f"cannot read: {getattr(e, 'strerror', None) or e}") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as e:
        line = e.problem_mark.line + 1 if e.problem_mark else 0
        raise StudyError(path, line, "", f"not YAML: {e.problem}") from None
    except yaml.YAMLError as e:
        raise StudyError(path, 0, "", f"not YAML: {e}") from None
    if not isinstance(data, dict):
        raise StudyError(path, 1, "", "a study is a mapping with sections: and fleet:")
    return data, _lines(node)


def _number(value, err, positive=True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(str(value).strip())
        except ValueError:
            err(f"not a number: {value!r}")
    value = float(value)
    if not math.isfinite(value) or (positive and not value > 0):
        err(f"must be a positive number, not {value!r}")
    return value


# ----------------------------------------------------------------------------- the study

def load_study(path: str) -> Study:
    """Reads and checks a study file (and its sections CSV, profiles' presence
    and models); raises :class:`StudyError` naming file, line and field."""
    path = os.path.abspath(os.fspath(path))
    data, lines = _read_yaml(path)
    base = os.path.dirname(path)

    def fail(where: tuple, detail: str, field_: Optional[str] = None):
        key = where
        while key and key not in lines:
            key = key[:-1]
        name = field_ if field_ is not None else ".".join(
            f"[{p}]" if isinstance(p, int) else str(p) for p in where).replace(".[", "[")
        raise StudyError(path, lines.get(key, 0), name, detail)

    known = {"sections", "fleet", "segment", "exposure", "cost"}
    for k in data:
        if k not in known:
            fail((k,), f"unknown key (known: {', '.join(sorted(known))})")
    if "sections" not in data or not isinstance(data["sections"], str) or not data["sections"].strip():
        fail(("sections",), "the sections CSV's path (relative to the study file) is required", "sections")
    if not isinstance(data.get("fleet"), list) or not data["fleet"]:
        fail(("fleet",), "a list of {name, model, speed, share} is required", "fleet")

    fleet, names = [], set()
    for i, v in enumerate(data["fleet"]):
        at = ("fleet", i)
        if not isinstance(v, dict):
            fail(at, "each vehicle is a mapping {name, model, speed, share}")
        for k in v:
            if k not in ("name", "model", "speed", "share", "longitudinal"):
                fail(at + (k,), "unknown key (known: name, model, speed, share, longitudinal)")
        for k in ("name", "model", "speed", "share"):
            if k not in v:
                fail(at, f"missing {k}", f"fleet[{i}].{k}")
        name = str(v["name"]).strip()
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
            fail(at + ("name",), f"{name!r}: use letters, digits, '_', '-' or '.'")
        if name in names:
            fail(at + ("name",), f"{name!r} is named twice")
        names.add(name)
        speed = _number(v["speed"], lambda d: fail(at + ("speed",), d + " (km/h)"))
        share = _number(v["share"], lambda d: fail(at + ("share",), d))
        model = str(v["model"]).strip()
        candidate = os.path.join(base, model)
        if os.path.isfile(candidate):
            model = os.path.abspath(candidate)
        try:
            roughride.load_model(model)
        except (roughride.InputError, OSError) as e:
            fail(at + ("model",), str(e))
        longitudinal = str(v.get("longitudinal", "constant"))
        if longitudinal not in ("constant", "cruise"):
            fail(at + ("longitudinal",), f"{longitudinal!r}: constant or cruise")
        fleet.append((name, model, speed, share, longitudinal))
    total_share = sum(f[3] for f in fleet)
    fleet = [Vehicle(n, m, s, sh / total_share, lg) for n, m, s, sh, lg in fleet]

    segment = 100.0
    if "segment" in data:
        segment = _number(data["segment"], lambda d: fail(("segment",), d + " (m)"), positive=False)
        if segment < 0:
            fail(("segment",), "must be 0 (whole section) or positive (m)")
    exposure = str(data.get("exposure", "section")).strip()
    if exposure != "section" and not re.fullmatch(r"\d+(\.\d*)?\s*(h|min|s)?", exposure):
        fail(("exposure",), f"{exposure!r}: 'section' (one pass) or a daily exposure such as 8h, 90min, 3600s")
    weights = dict(DEFAULT_WEIGHTS)
    if "cost" in data:
        if not isinstance(data["cost"], dict) or not data["cost"]:
            fail(("cost",), "a mapping {measure: weight}")
        weights = {}
        for k, w in data["cost"].items():
            if k not in MEASURES:
                fail(("cost", k), f"unknown measure (known: {', '.join(MEASURES)})")
            weights[k] = _number(w, lambda d: fail(("cost", k), d), positive=False)
    study = Study(path=path, sections_path=os.path.abspath(os.path.join(base, data["sections"])),
                  sections=[], fleet=fleet, segment=segment, exposure=exposure, weights=weights)
    study.sections, study.traffic_unit = _read_sections(study.sections_path, base, fleet,
                                                        lines.get(("sections",), 0), path)
    return study


def _read_sections(csv_path: str, base: str, fleet: list, study_line: int, study_path: str):
    try:
        with open(csv_path, encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(study_path, study_line, "sections",
                         f"{csv_path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    numbered = [(i + 1, r) for i, r in enumerate(rows) if r and any(c.strip() for c in r)
                and not r[0].lstrip().startswith("#")]
    if not numbered:
        raise StudyError(csv_path, 0, "", "empty file (no header line)")
    head_line, header = numbered[0]
    header = [h.strip() for h in header]
    for need in ("id", "profile", "length_m"):
        if need not in header:
            raise StudyError(csv_path, head_line, need, f"missing column (the header is {','.join(header)})")
    names = {v.name for v in fleet}
    aadt = [h for h in header if h.startswith("aadt_")]
    for h in header:
        if h not in ("id", "profile", "lane", "length_m", "geometry") and h not in {f"aadt_{n}" for n in names}:
            raise StudyError(csv_path, head_line, h, "unknown column (known: id, profile, lane, length_m, "
                             f"geometry, aadt_<vehicle> for the fleet's {', '.join(sorted(names))})")
    if aadt and len(aadt) != len(names):
        missing = sorted(f"aadt_{n}" for n in names if f"aadt_{n}" not in aadt)
        raise StudyError(csv_path, head_line, missing[0], "traffic counts are given for some vehicles but not "
                         "for this one: give aadt_<vehicle> for every vehicle of the fleet, or none")
    sections, seen = [], set()
    for line, row in numbered[1:]:
        if len(row) != len(header):
            raise StudyError(csv_path, line, "", f"{len(row)} fields, the header has {len(header)}")
        cell = {h: c.strip() for h, c in zip(header, row)}
        sid = cell["id"]
        if not sid:
            raise StudyError(csv_path, line, "id", "empty")
        if sid in seen:
            raise StudyError(csv_path, line, "id", f"{sid!r} appears twice")
        seen.add(sid)
        if not cell["profile"]:
            raise StudyError(csv_path, line, "profile", "empty")
        profile = os.path.abspath(os.path.join(base, cell["profile"]))
        if not os.path.isfile(profile):
            raise StudyError(csv_path, line, "profile", f"no such file: {profile}")

        lane = cell.get("lane", "")
        if lane and profile.lower().endswith(".crg"):
            try:
                [float(v) for v in lane.split(";")]
            except ValueError:
                raise StudyError(csv_path, line, "lane", f"{lane!r}: an OpenCRG lane is its lateral offset(s) in m, "
                                 "'v' or 'v_left;v_right'") from None

        def bad(field_, line=line):
            def err(detail):
                raise StudyError(csv_path, line, field_, detail)
            return err
        length = _number(cell["length_m"], bad("length_m"))
        geometry = cell.get("geometry") or None
        if geometry is not None and not _WKT.match(geometry):
            raise StudyError(csv_path, line, "geometry", "not a WKT LINESTRING or MULTILINESTRING")
        if geometry is not None:
            try:
                wkt_lines(geometry)
            except ValueError as e:
                raise StudyError(csv_path, line, "geometry", str(e)) from None
        if aadt:
            traffic = {n: _number(cell[f"aadt_{n}"], bad(f"aadt_{n}"), positive=False) for n in sorted(names)}
            for n, t in traffic.items():
                if t < 0:
                    raise StudyError(csv_path, line, f"aadt_{n}", "must not be negative")
        else:
            traffic = {v.name: v.share for v in fleet}
        sections.append(Section(sid, profile, lane, length, geometry, traffic, line))
    if not sections:
        raise StudyError(csv_path, head_line, "", "no sections (only a header line)")
    return sections, ("vehicles/day" if aadt else "share")


def wkt_lines(text: str) -> list[list[tuple[float, float]]]:
    """The polylines of a WKT LINESTRING / MULTILINESTRING (x, y; z dropped)."""
    body = text[text.index("(") + 1:text.rindex(")")]
    parts = re.findall(r"\(([^()]*)\)", body) if "(" in body else [body]
    out = []
    for p in parts:
        pts = []
        for pair in p.split(","):
            xs = pair.split()
            if len(xs) < 2:
                raise ValueError(f"bad point {pair.strip()!r}")
            try:
                pts.append((float(xs[0]), float(xs[1])))
            except ValueError:
                raise ValueError(f"bad point {pair.strip()!r}") from None
        if len(pts) < 2:
            raise ValueError("a line needs two points at least")
        out.append(pts)
    return out
