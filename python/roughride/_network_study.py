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
import sqlite3
from dataclasses import dataclass, field
from typing import Optional
from urllib.request import pathname2url

import roughride

from ._network_gpkg import GeometryError, column_wkt, parse_wkt


class StudyError(ValueError):
    """Bad study input: ``file``, ``line`` (1-based, 0 when unknown) and
    ``field``; in a database of sections also ``table`` and ``row``."""

    def __init__(self, file: str, line: int, field_: str, detail: str, *, table: Optional[str] = None,
                 row: Optional[str] = None):
        self.file, self.line, self.field, self.detail = file, line, field_, detail
        self.table, self.row = table, row
        where = f"{file}:{line}" if line else file
        if table is not None:
            where += f": table {table!r}"
        if row is not None:
            where += f": row {row}"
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
    profile: str          # absolute path ("" for a section whose road is inferred from a record)
    lane: str
    length_m: float
    geometry: Optional[str]
    traffic: dict = field(default_factory=dict)   # vehicle name -> vehicles per day (or the share)
    line: int = 0
    record: str = ""      # absolute path of a ride record the section's road is inferred from


@dataclass(frozen=True)
class Records:
    """The study's `records:` block: the probe vehicle that made the sections'
    ride records and how to read them (``road infer``'s options)."""
    model: str            # a built-in name or an absolute model-file path
    channels: tuple
    noise: tuple = ()     # (channel, σ in the record's units) pairs
    input_units: str = "si"
    speed_kmh: Optional[float] = None
    prior: Optional[str] = None

    def options(self) -> dict:
        return {"model": self.model, "channels": list(self.channels), "noise": dict(self.noise),
                "input_units": self.input_units, "speed_kmh": self.speed_kmh, "prior": self.prior}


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
    sections_table: Optional[str] = None   # the table of a GeoPackage/SQLite sections file
    srs_id: int = -1                # of the geometry: the input GeoPackage's, else the study's srs (-1)
    srs_row: Optional[tuple] = None     # the input's gpkg_spatial_ref_sys row of that srs_id
    records: Optional[Records] = None   # how the sections' ride records are read (sections with `record`)

    def tasks(self) -> list[dict]:
        """One task per section × vehicle: plain data (picklable), with its key."""
        out = []
        for s in self.sections:
            try:
                st = os.stat(s.record or s.profile)
                stamp = f"{st.st_size}:{st.st_mtime_ns}"
            except OSError:
                stamp = "missing"
            inference = None
            if s.record:
                inference = self.records.options()
                stamp += _model_stamp(self.records.model)
            for v in self.fleet:
                spec = {"section": s.id, "lane": s.lane, "vehicle": v.name, "model": v.model,
                        "speed_kmh": v.speed_kmh, "profile": s.profile, "segment": self.segment,
                        "exposure": self.exposure, "longitudinal": v.longitudinal, "record": s.record,
                        "inference": repr(sorted(inference.items())) if inference else ""}
                ident = repr(sorted(spec.items())) + stamp + _model_stamp(v.model)
                if inference:
                    spec["inference"] = inference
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

    known = {"sections", "sections_table", "fleet", "segment", "exposure", "cost", "srs", "records"}
    for k in data:
        if k not in known:
            fail((k,), f"unknown key (known: {', '.join(sorted(known))})")
    if "sections" not in data or not isinstance(data["sections"], str) or not data["sections"].strip():
        fail(("sections",), "the sections file's path (CSV, GeoPackage or SQLite, relative to the study file) is "
             "required", "sections")
    table = data.get("sections_table")
    if table is not None and (not isinstance(table, str) or not table.strip()):
        fail(("sections_table",), "the name of a table of the sections file")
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
    srs = None
    if "srs" in data:
        srs = data["srs"]
        if isinstance(srs, bool) or srs not in (-1, 0, 4326):
            fail(("srs",), f"{srs!r}: 4326 (WGS 84 longitude/latitude), -1 (undefined Cartesian, the default) or 0 "
                 "(undefined geographic); a GeoPackage's sections bring their own")
    records = _read_records(data["records"], base, fail) if "records" in data else None
    study = Study(path=path, sections_path=os.path.abspath(os.path.join(base, data["sections"])),
                  sections=[], fleet=fleet, segment=segment, exposure=exposure, weights=weights,
                  sections_table=table.strip() if table else None, srs_id=-1 if srs is None else srs,
                  records=records)
    study.sections, study.traffic_unit = _read_sections(study, base, lines)
    if srs is not None and study.srs_row is not None and study.srs_id != srs:
        fail(("srs",), f"srs {srs} but the sections' GeoPackage geometry has srs_id {study.srs_id}")
    return study


def _read_records(node, base: str, fail) -> Records:
    """The `records:` block: model, channels, and optionally noise, input_units, speed (km/h), prior."""
    at = ("records",)
    if not isinstance(node, dict):
        fail(at, "a mapping {model, channels, noise, input_units, speed, prior}", "records")
    known = ("model", "channels", "noise", "input_units", "speed", "prior")
    for k in node:
        if k not in known:
            fail(at + (k,), f"unknown key (known: {', '.join(known)})")
    for k in ("model", "channels"):
        if k not in node:
            fail(at, f"missing {k}", f"records.{k}")
    model = str(node["model"]).strip()
    candidate = os.path.join(base, model)
    if os.path.isfile(candidate):
        model = os.path.abspath(candidate)
    try:
        probe = roughride.load_model(model)
    except (roughride.InputError, OSError) as e:
        fail(at + ("model",), str(e))
    channels = node["channels"]
    if isinstance(channels, str):
        channels = [c.strip() for c in channels.split(",") if c.strip()]
    if not isinstance(channels, list) or not channels:
        fail(at + ("channels",), "a list of the probe model's channels")
    known_channels = set(probe.channels)
    for c in channels:
        if str(c) not in known_channels:
            fail(at + ("channels",), f"{c!r}: the model {probe.name!r} has no such channel")
    noise = node.get("noise", {}) or {}
    if not isinstance(noise, dict):
        fail(at + ("noise",), "a mapping {channel: sigma} in the records' units")
    for c, sigma in noise.items():
        if str(c) not in [str(x) for x in channels]:
            fail(at + ("noise", c), "not one of the records' channels")
        _number(sigma, lambda d: fail(at + ("noise", c), d))
    units = str(node.get("input_units", "si")).strip()
    if units not in ("si", "g"):
        fail(at + ("input_units",), f"{units!r}: si (m/s²) or g")
    speed = None
    if "speed" in node:
        speed = _number(node["speed"], lambda d: fail(at + ("speed",), d + " (km/h)"))
    prior = node.get("prior")
    if prior is not None and (not isinstance(prior, str) or not prior.startswith("iso8608:")):
        fail(at + ("prior",), f"{prior!r}: an ISO 8608 class of waviness 2 (iso8608:C or iso8608:Gd=2.56e-4)")
    return Records(model=model, channels=tuple(str(c) for c in channels),
                   noise=tuple(sorted((str(c), float(v)) for c, v in noise.items())), input_units=units,
                   speed_kmh=speed, prior=prior)


SQLITE_SUFFIXES = (".gpkg", ".sqlite", ".sqlite3", ".db")
_KNOWN_COLUMNS = ("id", "profile", "record", "lane", "length_m", "geometry")


def _read_sections(study: Study, base: str, lines: dict):
    """The sections and the traffic unit, from the CSV or the GeoPackage/SQLite table."""
    if study.sections_path.lower().endswith(SQLITE_SUFFIXES):
        return _read_table(study, base, lines)
    if study.sections_table is not None:
        raise StudyError(study.path, lines.get(("sections_table",), 0), "sections_table",
                         "only for a GeoPackage or SQLite sections file (" + ", ".join(SQLITE_SUFFIXES) + ")")
    csv_path = study.sections_path
    try:
        with open(csv_path, encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(study.path, lines.get(("sections",), 0), "sections",
                         f"{csv_path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    numbered = [(i + 1, r) for i, r in enumerate(rows) if r and any(c.strip() for c in r)
                and not r[0].lstrip().startswith("#")]
    if not numbered:
        raise StudyError(csv_path, 0, "", "empty file (no header line)")
    head_line, header = numbered[0]
    header = [h.strip() for h in header]

    def at_head(field_, detail):
        raise StudyError(csv_path, head_line, field_, detail)
    aadt = check_columns(header, study.fleet, at_head, "the header is " + ",".join(header))

    def records():
        for line, row in numbered[1:]:
            if len(row) != len(header):
                raise StudyError(csv_path, line, "", f"{len(row)} fields, the header has {len(header)}")

            def fail(field_, detail, line=line):
                raise StudyError(csv_path, line, field_, detail)
            yield line, {h: c.strip() for h, c in zip(header, row)}, fail
    sections = build_sections(records(), base, study.fleet, aadt, study.records is not None)
    if not sections:
        raise StudyError(csv_path, head_line, "", "no sections (only a header line)")
    return sections, ("vehicles/day" if aadt else "share")


def check_columns(columns: list, fleet: list, fail, listing: str, others_ignored: bool = False) -> list:
    """Checks a sections table's column names; returns its aadt_ columns.
    others_ignored: columns not of the study are ignored (a database table),
    except an aadt_ column of no fleet vehicle (a misspelt one would lose its traffic)."""
    for need in ("id", "length_m"):
        if need not in columns:
            fail(need, f"missing column ({listing})")
    if "profile" not in columns and "record" not in columns:
        fail("profile", f"missing column: each section's profile, or its ride record (record) ({listing})")
    names = {v.name for v in fleet}
    aadt = [h for h in columns if h.startswith("aadt_")]
    for h in columns:
        if h not in _KNOWN_COLUMNS and h not in {f"aadt_{n}" for n in names} and \
                (not others_ignored or h.startswith("aadt_")):
            fail(h, "unknown column (known: id, profile, record, lane, length_m, "
                 f"geometry, aadt_<vehicle> for the fleet's {', '.join(sorted(names))})")
    if aadt and len(aadt) != len(names):
        missing = sorted(f"aadt_{n}" for n in names if f"aadt_{n}" not in aadt)
        fail(missing[0], "traffic counts are given for some vehicles but not "
             "for this one: give aadt_<vehicle> for every vehicle of the fleet, or none")
    return aadt


def build_sections(records, base: str, fleet: list, aadt: list, have_records: bool = False) -> list:
    """Sections from (line, {column: text}, fail(field, detail)) records, checked
    the same way whatever file they come from."""
    names = {v.name for v in fleet}
    sections, seen = [], set()
    for line, cell, fail in records:
        sid = cell["id"]
        if not sid:
            fail("id", "empty")
        if sid in seen:
            fail("id", f"{sid!r} appears twice")
        seen.add(sid)
        given_profile, given_record = cell.get("profile", ""), cell.get("record", "")
        if bool(given_profile) == bool(given_record):
            fail("record" if given_record else "profile",
                 "give the section's profile or its ride record (record), one of the two")
        profile = record = ""
        if given_profile:
            profile = os.path.abspath(os.path.join(base, given_profile))
            if not os.path.isfile(profile):
                fail("profile", f"no such file: {profile}")
        else:
            if not have_records:
                fail("record", "a section with a ride record needs the study's records: block (the probe vehicle "
                     "that made it, its channels)")
            record = os.path.abspath(os.path.join(base, given_record))
            if not os.path.isfile(record):
                fail("record", f"no such file: {record}")
            if cell.get("lane"):
                fail("lane", "a lane picks a track of a profile file; a record's road is inferred whole")

        lane = cell.get("lane", "")
        if lane and profile.lower().endswith(".crg"):
            try:
                [float(v) for v in lane.split(";")]
            except ValueError:
                fail("lane", f"{lane!r}: an OpenCRG lane is its lateral offset(s) in m, 'v' or 'v_left;v_right'")

        def bad(field_):
            return lambda detail: fail(field_, detail)
        length = _number(cell["length_m"], bad("length_m"))
        geometry = cell.get("geometry") or None
        if geometry is not None:
            try:
                parse_wkt(geometry)
            except GeometryError as e:
                fail("geometry", str(e))
        if aadt:
            traffic = {n: _number(cell[f"aadt_{n}"], bad(f"aadt_{n}"), positive=False) for n in sorted(names)}
            for n, t in traffic.items():
                if t < 0:
                    fail(f"aadt_{n}", "must not be negative")
        else:
            traffic = {v.name: v.share for v in fleet}
        sections.append(Section(sid, profile, lane, length, geometry, traffic, line, record))
    return sections


# ----------------------------------------------------------------------------- sections in a GeoPackage/SQLite file

def _read_table(study: Study, base: str, lines: dict):
    """The sections of a table of a GeoPackage or plain SQLite file: the CSV's
    columns (others ignored), the geometry from the GeoPackage geometry column
    or, in plain SQLite, a column `geometry` (WKT, or a GeoPackage/WKB blob)."""
    path = study.sections_path
    if not os.path.isfile(path):
        raise StudyError(study.path, lines.get(("sections",), 0), "sections", f"no such file: {path}")
    try:
        con = sqlite3.connect(f"file:{pathname2url(path)}?mode=ro", uri=True)
        names = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type IN ('table', 'view')")]
    except sqlite3.DatabaseError as e:
        raise StudyError(path, 0, "", f"not a GeoPackage or SQLite database ({e})") from None
    try:
        return _table_sections(con, names, study, base, lines)
    except sqlite3.DatabaseError as e:
        raise StudyError(path, 0, "", f"cannot read the database: {e}") from None
    finally:
        con.close()


def _table_sections(con, names: list, study: Study, base: str, lines: dict):
    path, gpkg = study.sections_path, "gpkg_contents" in names
    if gpkg:
        kinds = dict(con.execute("SELECT table_name, data_type FROM gpkg_contents "
                                 "WHERE data_type IN ('features', 'attributes') ORDER BY table_name"))
        tables, what = list(kinds), "feature or attribute table"
    else:
        kinds = {}
        tables, what = sorted(n for n in names if not n.startswith(("sqlite_", "gpkg_", "rtree_"))), "table"
    if study.sections_table is not None:
        if study.sections_table not in tables:
            raise StudyError(study.path, lines.get(("sections_table",), 0), "sections_table",
                             f"{study.sections_table!r}: no such {what} in {path} (it has: {', '.join(tables) or 'none'})")
        table = study.sections_table
    elif len(tables) == 1:
        table = tables[0]
    elif not tables:
        raise StudyError(path, 0, "", f"no {what}{' in gpkg_contents' if gpkg else ''}: no sections")
    else:
        raise StudyError(path, 0, "", f"{len(tables)} tables ({', '.join(tables)}): name the sections' one with "
                         f"sections_table: in {study.path}")

    def at_table(field_, detail):
        raise StudyError(path, 0, field_, detail, table=table)
    geom_col = None
    if kinds.get(table) == "features":
        found = con.execute("SELECT column_name, srs_id FROM gpkg_geometry_columns WHERE table_name = ?",
                            (table,)).fetchone()
        if found is None:
            at_table("", "a features table without its row in gpkg_geometry_columns")
        geom_col, srs_id = found
        srs_row = con.execute("SELECT srs_name, srs_id, organization, organization_coordsys_id, definition, "
                              "description FROM gpkg_spatial_ref_sys WHERE srs_id = ?", (srs_id,)).fetchone()
        if srs_row is None:
            at_table(geom_col, f"srs_id {srs_id} is not in gpkg_spatial_ref_sys")
        study.srs_id, study.srs_row = srs_id, tuple(srs_row)
    quoted = '"' + table.replace('"', '""') + '"'
    columns = [r[1] for r in con.execute(f"PRAGMA table_info({quoted})")]
    ours = [c for c in columns if c != geom_col]
    if geom_col is not None and "geometry" in ours:
        at_table("geometry", f"a column beside the table's geometry column {geom_col!r}: which is the geometry?")
    aadt = check_columns(ours, study.fleet, at_table, "the table has " + ", ".join(columns), others_ignored=True)
    try:
        cursor = con.execute(f"SELECT rowid, * FROM {quoted} ORDER BY rowid")
    except sqlite3.OperationalError:        # a view or a WITHOUT ROWID table: in its own order
        cursor = con.execute(f"SELECT NULL, * FROM {quoted}")
    want = {"id", "profile", "record", "lane", "length_m", *aadt}

    def records():
        for n, values in enumerate(cursor, start=1):
            rowid = values[0] if values[0] is not None else n
            row = dict(zip(columns, values[1:]))
            sid = row["id"]
            label = f"id {_text(sid)!r} (rowid {rowid})" if _text(sid) else f"rowid {rowid}"

            def fail(field_, detail, label=label):
                raise StudyError(path, 0, field_, detail, table=table, row=label)
            cell = {}
            for c in want:
                if isinstance(row.get(c), bytes):
                    fail(c, "a BLOB, not text or a number")
                cell[c] = _text(row.get(c))
            try:
                cell["geometry"] = column_wkt(row.get(geom_col or "geometry"), geom_col is not None, study.srs_id)
            except GeometryError as e:
                fail(geom_col or "geometry", str(e))
            yield rowid, cell, fail
    sections = build_sections(records(), base, study.fleet, aadt, study.records is not None)
    if not sections:
        at_table("", "no sections (the table is empty)")
    return sections, ("vehicles/day" if aadt else "share")


def _text(value) -> str:
    """A database value as the CSV's text (a float as its shortest exact form)."""
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else str(value).strip()


def wkt_lines(text: str) -> list[list[tuple[float, float]]]:
    """The polylines of a WKT LINESTRING / MULTILINESTRING (x, y; z dropped);
    a POINT is one polyline of one point."""
    return [[p[:2] for p in part] for part in parse_wkt(text)[1]]
