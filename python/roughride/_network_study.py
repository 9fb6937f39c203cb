"""The network study file of :mod:`roughride.network`: reading and checking it.

A study is a YAML file naming a sections CSV, a fleet and options
(docs/network.md). Everything is checked before anything runs or is written:
a mistake raises :class:`StudyError` naming the file, the line and the field.
"""

from __future__ import annotations

import csv
import functools
import hashlib
import io
import math
import os
import re
import sqlite3
from dataclasses import dataclass, field
from typing import Optional
from urllib.request import pathname2url

import roughride

from ._network_gpkg import GeometryError, column_wkt, parse_wkt
from ._network_io import FileProblem, decode_text, excerpt, file_problem, printable, read_regular


class StudyError(ValueError):
    """Bad study input: ``file``, ``line`` (1-based, 0 when unknown) and
    ``field``; in a database of sections also ``table`` and ``row``."""

    def __init__(self, file: str, line: int, field_: str, detail: str, *, table: Optional[str] = None,
                 row: Optional[str] = None):
        # What the message quotes of a file is bounded and printable
        # whatever the caller passed (a key, a column name, a C++ message).
        field_, detail = printable(field_, 80), printable(detail, 1000)
        self.file, self.line, self.field, self.detail = file, line, field_, detail
        self.table, self.row = table, row
        where = f"{file}:{line}" if line else file
        if table is not None:
            where += f": table {printable(table, 80)!r}"
        if row is not None:
            where += f": row {printable(row, 80)}"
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
    if os.path.isabs(model):
        try:
            return hashlib.sha1(read_regular(model)).hexdigest()
        except FileProblem:
            pass
    return model


# ----------------------------------------------------------------------------- limits of a study's values

MAX_STUDY_BYTES = 16 << 20      # a study file larger than this is refused
MAX_NESTING = 64                # YAML collections nested deeper are refused
SPEED_KMH = (0.01, 1000.0)      # the library's speed range (impact --speed)
SEGMENT_M = (1.0, 1e9)          # a segment: 0 (the whole section) or this range, m
MAX_LENGTH_M = 1e9              # a section's length (the library's largest distance)
MAX_SEGMENTS = 1e7              # segments one impact run may have (impact --segment)
MAX_COUNT = 1e9                 # a share, an AADT (vehicles a day) or a cost weight
MAX_EXPOSURE_S = 86400.0        # a daily exposure is at most 24 h
MAX_LANE_OFFSET_M = 1000.0      # an OpenCRG lane's lateral offset
IMPACT_RATE_HZ = 1000.0         # the output rate of a network task's impact run


def max_samples() -> float:
    """The library's limit on one array's samples (ROUGHRIDE_MAX_SAMPLES, default 400 000 000)."""
    text = os.environ.get("ROUGHRIDE_MAX_SAMPLES", "")
    try:
        value = float(text)
    except ValueError:
        return 4e8
    return value if 1 <= value <= 1e15 else 4e8


# ----------------------------------------------------------------------------- YAML with line numbers

class _Refused(Exception):
    """A study file refused while composing it: the YAML mark and why."""

    def __init__(self, mark, detail: str, field_: str = ""):
        super().__init__(detail)
        self.line = mark.line + 1 if mark is not None else 0
        self.detail, self.field = detail, field_


_LOADER = None


def _loader_class():
    """PyYAML's SafeLoader that refuses anchors and aliases (a study has no
    use for them, and nested aliases expand exponentially) and collections
    nested deeper than MAX_NESTING (the composer recurses)."""
    global _LOADER
    if _LOADER is None:
        import yaml

        class StudyLoader(yaml.SafeLoader):
            _depth = 0

            def compose_node(self, parent, index):
                event = self.peek_event()
                if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
                    raise _Refused(event.start_mark, "YAML anchors and aliases (&name, *name) are not allowed in a "
                                   "study file: write each value out")
                if self._depth >= MAX_NESTING:
                    raise _Refused(event.start_mark, f"nested more than {MAX_NESTING} levels deep")
                self._depth += 1
                try:
                    return super().compose_node(parent, index)
                finally:
                    self._depth -= 1
        _LOADER = StudyLoader
    return _LOADER


def _walk(node, loader, path, out: dict) -> None:
    """{path tuple: 1-based line} of every key and item of a composed YAML
    node into `out`; a key given twice in a mapping or a merge key (<<) is refused."""
    import yaml

    out[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        seen = {}
        for k, v in node.value:
            if k.tag == "tag:yaml.org,2002:merge":
                raise _Refused(k.start_mark, "YAML merge keys (<<) are not allowed in a study file: write each key "
                               "out")
            key = None
            if isinstance(k, yaml.ScalarNode):          # the key as the mapping will hold it (1 and 1.0 are one)
                key = loader.construct_object(k)
                if key in seen:
                    raise _Refused(k.start_mark, f"given twice (first on line {seen[key]}): a study names each key "
                                   "once", _dotted(path + (key,)))
                seen[key] = k.start_mark.line + 1
            _walk(v, loader, path + (key,), out)
            out[path + (key,)] = k.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _walk(v, loader, path + (i,), out)


def _dotted(where: tuple) -> str:
    """('fleet', 0, 'speed') -> 'fleet[0].speed'."""
    return ".".join(f"[{p}]" if isinstance(p, int) and not isinstance(p, bool) else str(p)
                    for p in where).replace(".[", "[")


def _read_yaml(path: str):
    try:
        import yaml
    except ImportError:
        raise StudyError(path, 0, "", "reading a study needs PyYAML: apt-get install python3-yaml") from None
    try:
        raw = read_regular(path, MAX_STUDY_BYTES, "study file")
    except FileProblem as e:
        raise StudyError(path, 0, "", f"cannot read the study: {e}") from None
    text, bad = decode_text(raw)
    if bad is not None:
        raise StudyError(path, bad[0], "", bad[1])
    loader = _loader_class()(text)
    try:
        node = loader.get_single_node()
        lines: dict = {}
        if node is not None:
            _walk(node, loader, (), lines)
        data = loader.construct_document(node) if node is not None else None
    except _Refused as e:
        raise StudyError(path, e.line, e.field, e.detail) from None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line = mark.line + 1 if mark else 0
        raise StudyError(path, line, "", f"not YAML: {printable(e.problem or e.context or 'unreadable', 80)}") \
            from None
    except yaml.YAMLError as e:
        raise StudyError(path, 0, "", f"not YAML: {printable(e, 80)}") from None
    except (ValueError, TypeError, OverflowError) as e:     # a constructor's (a date such as 2023-02-30)
        raise StudyError(path, 0, "", f"a value that cannot be read: {printable(e, 80)}") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise StudyError(path, 1, "", "a study is a mapping with sections: and fleet:")
    return data, lines


def _number(value, err, positive=True) -> float:
    """A YAML number, or text of one (a CSV cell, a quoted YAML value), finite;
    positive unless `positive` is False. err(detail) raises."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        err(f"not a number: {excerpt(value)}")
    if isinstance(value, str):
        try:
            value = float(value.strip())
        except ValueError:
            err(f"not a number: {excerpt(value)}")
    try:
        value = float(value)
    except OverflowError:
        err(f"not a usable number: {excerpt(value)}")
    if not math.isfinite(value):
        err(f"must be a finite number, not {value!r}")
    if positive and not value > 0:
        err(f"must be a positive number, not {value!r}")
    return value


def _within(value: float, low: float, high: float, err, unit: str = "", what: str = "") -> float:
    """value unless outside [low, high]: err naming the range."""
    if not low <= value <= high:
        u = f" {unit}" if unit else ""
        err(f"{value:g}{u} is outside {low:g} to {high:g}{u}{what}")
    return value


def _scalar(value, err, what: str = "text") -> str:
    """A YAML scalar as text (a number too, as YAML wrote it); err for a list or mapping."""
    if isinstance(value, str):
        return value.strip()
    if isinstance(value, bool) or value is None or not isinstance(value, (int, float)):
        err(f"must be {what}, not {excerpt(value)}")
    if isinstance(value, int) and value.bit_length() > 128:
        err(f"must be {what}, not {excerpt(value)}")
    return str(value)


# ----------------------------------------------------------------------------- the files a study names

class _Paths:
    """The files a study names, relative to its folder. Unless
    allow_outside, a name that is absolute or leads out of the folder (by
    '..' or a symbolic link, resolved) is refused: a study received from
    someone else reads only the files beside it."""

    def __init__(self, study_path: str, allow_outside: bool):
        self.base = os.path.dirname(study_path)
        self.real_base = os.path.realpath(self.base)
        self.allow_outside = allow_outside

    def resolve(self, given: str, fail) -> str:
        """The absolute path of `given`; fail(detail) raises."""
        if not given or "\0" in given or any(not c.isprintable() for c in given):
            fail(f"{excerpt(given)}: not a usable file name")
        full = os.path.abspath(os.path.join(self.base, given))
        if not self.allow_outside:
            real = os.path.realpath(full)
            inside = os.path.commonpath([real, self.real_base]) == self.real_base
            if os.path.isabs(given) or not inside:
                how = "an absolute path" if os.path.isabs(given) else f"it leads to {real}"
                fail(f"{excerpt(given, 80)} is outside the study's folder {self.base} ({how}): a study reads the "
                     "files of its own folder unless run with --allow-outside-paths (allow_outside_paths=True)")
        return full

    def regular(self, given: str, fail) -> str:
        """resolve(), and the file must be a regular file (a FIFO or device is refused unopened)."""
        full = self.resolve(given, fail)
        problem = file_problem(full)
        if problem is not None:
            fail(f"{problem}: {full}")
        return full

    def model(self, given, fail) -> tuple:
        """A fleet's or the probe's model: a file beside the study (it wins over
        a built-in of the same name) or a built-in name: (the name or the
        file's absolute path, the loaded Model)."""
        text = _scalar(given, fail, "a built-in model's name or a model file")
        if not text:
            fail("empty: a built-in model's name (roughride models) or a model file")
        if "\0" in text or any(not c.isprintable() for c in text):
            fail(f"{excerpt(text)}: not a usable model name or file name")
        candidate = os.path.abspath(os.path.join(self.base, text))
        builtin = text in _builtin_names()
        if os.path.lexists(candidate) and not (builtin and os.path.isdir(candidate)):
            model = self.regular(text, fail)
        elif builtin:
            model = text
        else:
            self.resolve(text, fail)      # an absolute or outside name is refused as such
            fail(f"{excerpt(text, 80)}: no such model file ({candidate}), and no built-in model of that name "
                 f"(built-in: {', '.join(roughride.models())})")
        try:
            return model, (_builtin_model(model) if model == text and builtin else roughride.load_model(model))
        except (roughride.InputError, OSError) as e:
            fail(str(e))


@functools.lru_cache(maxsize=None)
def _builtin_names() -> frozenset:
    return frozenset(roughride.models())


@functools.lru_cache(maxsize=64)
def _builtin_model(name: str) -> roughride.Model:
    """A built-in model, compiled once per process (it is in the binary: it cannot change)."""
    return roughride.load_model(name)


@functools.lru_cache(maxsize=64)
def _prior_problem(prior: str) -> Optional[str]:
    """Why the library refuses a road prior's ISO 8608 class (None when it takes it)."""
    try:
        roughride.generate(prior, length=1.0, dx=0.5)
    except roughride.InputError as e:
        return str(e)
    return None


# ----------------------------------------------------------------------------- the study

def load_study(path: str, *, allow_outside_paths: bool = False) -> Study:
    """Reads and checks a study file (and its sections CSV, profiles' presence
    and models); raises :class:`StudyError` naming file, line and field.
    allow_outside_paths: read files named by an absolute path or outside the
    study's folder (refused by default)."""
    path = os.path.abspath(os.fspath(path))
    try:
        return _load_study(path, allow_outside_paths)
    except StudyError:
        raise
    except (ValueError, TypeError, OverflowError, RecursionError) as e:
        # A value of a kind no check above foresaw: still a study error, not a traceback.
        raise StudyError(path, 0, "", f"cannot read the study ({type(e).__name__}: {printable(e, 200)})") from None


def _load_study(path: str, allow_outside: bool) -> Study:
    data, lines = _read_yaml(path)
    paths = _Paths(path, allow_outside)

    def fail(where: tuple, detail: str, field_: Optional[str] = None):
        key = where
        while key and key not in lines:
            key = key[:-1]
        raise StudyError(path, lines.get(key, 0), field_ if field_ is not None else _dotted(where), detail)

    known = {"sections", "sections_table", "fleet", "segment", "exposure", "cost", "srs", "records"}
    for k in data:
        if k not in known:
            fail((k,), f"unknown key (known: {', '.join(sorted(known))})")
    if "sections" not in data or not isinstance(data["sections"], str) or not data["sections"].strip():
        fail(("sections",), "the sections file's path (CSV, GeoPackage or SQLite, relative to the study file) is "
             "required", "sections")
    sections_path = paths.regular(data["sections"].strip(), lambda d: fail(("sections",), d, "sections"))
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
        name = _scalar(v["name"], lambda d: fail(at + ("name",), d), "a name")
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
            fail(at + ("name",), f"{excerpt(name)}: use letters, digits, '_', '-' or '.'")
        if name in names:
            fail(at + ("name",), f"{excerpt(name)} is named twice")
        names.add(name)
        speed = _number(v["speed"], lambda d: fail(at + ("speed",), d + " (km/h)"))
        _within(speed, *SPEED_KMH, lambda d: fail(at + ("speed",), d), "km/h", ", the library's speed range")
        share = _number(v["share"], lambda d: fail(at + ("share",), d))
        _within(share, 0, MAX_COUNT, lambda d: fail(at + ("share",), d))
        model, _ = paths.model(v["model"], lambda d: fail(at + ("model",), d))
        longitudinal = _scalar(v.get("longitudinal", "constant"), lambda d: fail(at + ("longitudinal",), d))
        if longitudinal not in ("constant", "cruise"):
            fail(at + ("longitudinal",), f"{excerpt(longitudinal)}: constant or cruise")
        fleet.append((name, model, speed, share, longitudinal))
    total_share = sum(f[3] for f in fleet)
    fleet = [Vehicle(n, m, s, sh / total_share, lg) for n, m, s, sh, lg in fleet]

    segment = 100.0
    if "segment" in data:
        segment = _number(data["segment"], lambda d: fail(("segment",), d + " (m)"), positive=False)
        if segment != 0:
            _within(segment, *SEGMENT_M, lambda d: fail(("segment",), d + " (0: the whole section as one segment)"),
                    "m")
    exposure = _scalar(data.get("exposure", "section"), lambda d: fail(("exposure",), d))
    if exposure != "section":
        m = re.fullmatch(r"(\d{1,9}(?:\.\d{0,9})?)\s*(h|min|s)?", exposure)
        if not m:
            fail(("exposure",), f"{excerpt(exposure)}: 'section' (one pass) or a daily exposure such as 8h, 90min, "
                 "3600s")
        seconds = float(m.group(1)) * {"h": 3600.0, "min": 60.0}.get(m.group(2) or "s", 1.0)
        if not 0 < seconds <= MAX_EXPOSURE_S:
            fail(("exposure",), f"{exposure!r}: a daily exposure is more than 0 and at most 24 h")
    weights = dict(DEFAULT_WEIGHTS)
    if "cost" in data:
        if not isinstance(data["cost"], dict) or not data["cost"]:
            fail(("cost",), "a mapping {measure: weight}")
        weights = {}
        for k, w in data["cost"].items():
            if k not in MEASURES:
                fail(("cost", k), f"unknown measure (known: {', '.join(MEASURES)})")
            weights[k] = _number(w, lambda d: fail(("cost", k), d), positive=False)
            _within(weights[k], 0, MAX_COUNT, lambda d: fail(("cost", k), d + " (a weight is 0 or more)"))
    srs = None
    if "srs" in data:
        srs = data["srs"]
        if isinstance(srs, bool) or srs not in (-1, 0, 4326):
            fail(("srs",), f"{excerpt(srs)}: 4326 (WGS 84 longitude/latitude), -1 (undefined Cartesian, the default) "
                 "or 0 (undefined geographic); a GeoPackage's sections bring their own")
    records = _read_records(data["records"], paths, fail) if "records" in data else None
    study = Study(path=path, sections_path=sections_path,
                  sections=[], fleet=fleet, segment=segment, exposure=exposure, weights=weights,
                  sections_table=table.strip() if table else None, srs_id=-1 if srs is None else srs,
                  records=records)
    study.sections, study.traffic_unit = _read_sections(study, paths, lines)
    if srs is not None and study.srs_row is not None and study.srs_id != srs:
        fail(("srs",), f"srs {srs} but the sections' GeoPackage geometry has srs_id {study.srs_id}")
    longest = max(study.sections, key=lambda s: s.length_m)
    if segment > 0:
        if longest.length_m / segment > MAX_SEGMENTS:
            fail(("segment",), f"{segment:g} m cuts section {excerpt(longest.id)} ({longest.length_m:g} m) into "
                 f"{longest.length_m / segment:.3g} segments, more than impact's limit of {MAX_SEGMENTS:.0f}")
    limit = max_samples()
    for i, v in enumerate(study.fleet):
        samples = longest.length_m / (v.speed_kmh / 3.6) * IMPACT_RATE_HZ
        if samples > limit:
            fail(("fleet", i, "speed"), f"{v.speed_kmh:g} km/h over section {excerpt(longest.id)} "
                 f"({longest.length_m:g} m) is {samples:.3g} samples at {IMPACT_RATE_HZ:g} Hz, more than the "
                 f"library's limit of {limit:.0f} (ROUGHRIDE_MAX_SAMPLES)")
    return study


def _read_records(node, paths: _Paths, fail) -> Records:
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
    model, probe = paths.model(node["model"], lambda d: fail(at + ("model",), d))
    channels = node["channels"]
    if isinstance(channels, str):
        channels = [c.strip() for c in channels.split(",") if c.strip()]
    if not isinstance(channels, list) or not channels:
        fail(at + ("channels",), "a list of the probe model's channels")
    known_channels = set(probe.channels)
    for c in channels:
        if not isinstance(c, str) or c not in known_channels:
            fail(at + ("channels",), f"{excerpt(c)}: the model {probe.name!r} has no such channel")
    noise = node.get("noise", {}) or {}
    if not isinstance(noise, dict):
        fail(at + ("noise",), "a mapping {channel: sigma} in the records' units")
    for c, sigma in noise.items():
        if c not in channels:
            fail(at + ("noise", c), "not one of the records' channels")
        _number(sigma, lambda d: fail(at + ("noise", c), d))
    units = _scalar(node.get("input_units", "si"), lambda d: fail(at + ("input_units",), d))
    if units not in ("si", "g"):
        fail(at + ("input_units",), f"{excerpt(units)}: si (m/s²) or g")
    speed = None
    if "speed" in node:
        speed = _number(node["speed"], lambda d: fail(at + ("speed",), d + " (km/h)"))
        _within(speed, *SPEED_KMH, lambda d: fail(at + ("speed",), d), "km/h", ", the library's speed range")
    prior = node.get("prior")
    if prior is not None:
        if not isinstance(prior, str) or not prior.startswith("iso8608:"):
            fail(at + ("prior",), f"{excerpt(prior)}: an ISO 8608 class of waviness 2 (iso8608:C or "
                 "iso8608:Gd=2.56e-4)")
        problem = _prior_problem(prior)        # the library's own check of the class
        if problem is not None:
            fail(at + ("prior",), problem)
    return Records(model=model, channels=tuple(channels),
                   noise=tuple(sorted((c, float(v)) for c, v in noise.items())), input_units=units,
                   speed_kmh=speed, prior=prior)


SQLITE_SUFFIXES = (".gpkg", ".sqlite", ".sqlite3", ".db")
_KNOWN_COLUMNS = ("id", "profile", "record", "lane", "length_m", "geometry")


def _read_sections(study: Study, paths: _Paths, lines: dict):
    """The sections and the traffic unit, from the CSV or the GeoPackage/SQLite table."""
    if study.sections_path.lower().endswith(SQLITE_SUFFIXES):
        return _read_table(study, paths, lines)
    if study.sections_table is not None:
        raise StudyError(study.path, lines.get(("sections_table",), 0), "sections_table",
                         "only for a GeoPackage or SQLite sections file (" + ", ".join(SQLITE_SUFFIXES) + ")")
    csv_path = study.sections_path
    try:
        raw = read_regular(csv_path, what="sections file")
    except FileProblem as e:
        raise StudyError(study.path, lines.get(("sections",), 0), "sections", f"{csv_path}: {e}") from None
    text, bad = decode_text(raw, bom=True)
    if bad is not None:
        raise StudyError(csv_path, bad[0], "", bad[1])
    reader = csv.reader(io.StringIO(text, newline=""))
    rows = []
    try:
        for row in reader:
            rows.append((reader.line_num, row))
    except csv.Error as e:
        raise StudyError(csv_path, reader.line_num, "", f"not CSV: {printable(e, 80)}") from None
    del text, raw
    # Each row's number as the row count before (the CSV's own numbering: a
    # quoted field over two lines is one row).
    numbered = [(i + 1, r) for i, (_, r) in enumerate(rows) if r and any(c.strip() for c in r)
                and not r[0].lstrip().startswith("#")]
    if not numbered:
        raise StudyError(csv_path, 0, "", "empty file (no header line)")
    head_line, header = numbered[0]
    header = [h.strip() for h in header]

    def at_head(field_, detail):
        raise StudyError(csv_path, head_line, field_, detail)
    aadt = check_columns(header, study.fleet, at_head, "the header is " + printable(",".join(header), 200))
    if len(set(header)) != len(header):
        twice = next(h for h in header if header.count(h) > 1)
        at_head(twice, "a column named twice")

    def records():
        for line, row in numbered[1:]:
            if len(row) != len(header):
                raise StudyError(csv_path, line, "", f"{len(row)} fields, the header has {len(header)}")

            def fail(field_, detail, line=line):
                raise StudyError(csv_path, line, field_, detail)
            yield line, {h: c.strip() for h, c in zip(header, row)}, fail
    sections = build_sections(records(), paths, study.fleet, aadt, study.records is not None)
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
    if aadt and len(set(aadt)) != len(names):
        missing = sorted(f"aadt_{n}" for n in names if f"aadt_{n}" not in aadt)
        fail(missing[0], "traffic counts are given for some vehicles but not "
             "for this one: give aadt_<vehicle> for every vehicle of the fleet, or none")
    return aadt


def build_sections(records, paths: _Paths, fleet: list, aadt: list, have_records: bool = False) -> list:
    """Sections from (line, {column: text}, fail(field, detail)) records, checked
    the same way whatever file they come from."""
    names = {v.name for v in fleet}
    sections, seen = [], set()
    for line, cell, fail in records:
        sid = cell["id"]
        if not sid:
            fail("id", "empty")
        if any(not c.isprintable() for c in sid):
            fail("id", f"{excerpt(sid)}: a control character in a section's id")
        if sid in seen:
            fail("id", f"{excerpt(sid)} appears twice")
        seen.add(sid)
        given_profile, given_record = cell.get("profile", ""), cell.get("record", "")
        if bool(given_profile) == bool(given_record):
            fail("record" if given_record else "profile",
                 "give the section's profile or its ride record (record), one of the two")
        profile = record = ""
        if given_profile:
            profile = paths.regular(given_profile, lambda d: fail("profile", d))
        else:
            if not have_records:
                fail("record", "a section with a ride record needs the study's records: block (the probe vehicle "
                     "that made it, its channels)")
            record = paths.regular(given_record, lambda d: fail("record", d))
            if cell.get("lane"):
                fail("lane", "a lane picks a track of a profile file; a record's road is inferred whole")

        lane = cell.get("lane", "")
        if lane and profile.lower().endswith(".crg"):
            try:
                offsets = [float(v) for v in lane.split(";")]
            except ValueError:
                offsets = []
            if not 1 <= len(offsets) <= 2 or not all(abs(v) <= MAX_LANE_OFFSET_M for v in offsets):
                fail("lane", f"{excerpt(lane)}: an OpenCRG lane is its lateral offset(s) in m, 'v' or "
                     f"'v_left;v_right', each within ±{MAX_LANE_OFFSET_M:g} m")
        elif lane and any(not c.isprintable() for c in lane):
            fail("lane", f"{excerpt(lane)}: not a track's name")

        def bad(field_):
            return lambda detail: fail(field_, detail)
        length = _number(cell["length_m"], bad("length_m"))
        _within(length, 0, MAX_LENGTH_M, bad("length_m"), "m")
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
                _within(t, 0, MAX_COUNT, bad(f"aadt_{n}"), "vehicles a day")
        else:
            traffic = {v.name: v.share for v in fleet}
        sections.append(Section(sid, profile, lane, length, geometry, traffic, line, record))
    return sections


# ----------------------------------------------------------------------------- sections in a GeoPackage/SQLite file

def _read_table(study: Study, paths: _Paths, lines: dict):
    """The sections of a table of a GeoPackage or plain SQLite file: the CSV's
    columns (others ignored), the geometry from the GeoPackage geometry column
    or, in plain SQLite, a column `geometry` (WKT, or a GeoPackage/WKB blob)."""
    path = study.sections_path
    problem = file_problem(path)
    if problem is not None:
        raise StudyError(study.path, lines.get(("sections",), 0), "sections", f"{problem}: {path}")
    try:
        con = sqlite3.connect(f"file:{pathname2url(path)}?mode=ro", uri=True)
        names = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type IN ('table', 'view')")]
    except sqlite3.DatabaseError as e:
        raise StudyError(path, 0, "", f"not a GeoPackage or SQLite database ({e})") from None
    try:
        return _table_sections(con, names, study, paths, lines)
    except sqlite3.DatabaseError as e:
        raise StudyError(path, 0, "", f"cannot read the database: {e}") from None
    finally:
        con.close()


def _table_sections(con, names: list, study: Study, paths: _Paths, lines: dict):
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
                             f"{excerpt(study.sections_table)}: no such {what} in {path} (it has: "
                             f"{printable(', '.join(tables) or 'none', 200)})")
        table = study.sections_table
    elif len(tables) == 1:
        table = tables[0]
    elif not tables:
        raise StudyError(path, 0, "", f"no {what}{' in gpkg_contents' if gpkg else ''}: no sections")
    else:
        raise StudyError(path, 0, "", f"{len(tables)} tables ({printable(', '.join(tables), 200)}): name the "
                         f"sections' one with sections_table: in {study.path}")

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
        at_table("geometry", f"a column beside the table's geometry column {excerpt(geom_col)}: which is the geometry?")
    aadt = check_columns(ours, study.fleet, at_table, "the table has " + printable(", ".join(columns), 200),
                         others_ignored=True)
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
            label = f"id {excerpt(_text(sid))} (rowid {rowid})" if _text(sid) else f"rowid {rowid}"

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
    sections = build_sections(records(), paths, study.fleet, aadt, study.records is not None)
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
