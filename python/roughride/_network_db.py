"""The results database of :mod:`roughride.network` (SQLite; docs/network.md).

Tables: ``sections``, ``fleet``, ``traffic`` (the study's inputs), ``results``
(one row per section × vehicle, primary key (section, vehicle)),
``section_totals`` (traffic-weighted per section) and ``meta``. Every write
is one transaction, so a row is in the file whole or not at all.
"""

from __future__ import annotations

import json
import math
import os
import sqlite3
import stat
from typing import Any, Iterable, Optional, Sequence
from urllib.request import pathname2url

from . import _network_gpkg as gpkg
from ._network_io import file_problem, kind_of
from ._network_study import DEFAULT_WEIGHTS, MEASURES, Study

# results columns besides the measures: (name, SQL type)
RESULT_KEYS = [("section", "TEXT NOT NULL"), ("vehicle", "TEXT NOT NULL"), ("lane", "TEXT"), ("model", "TEXT"),
               ("speed_kmh", "REAL"), ("status", "TEXT NOT NULL"), ("error", "TEXT"), ("warning", "TEXT"),
               ("length_m", "REAL"), ("duration_s", "REAL"), ("tracks", "INTEGER"), ("comfort", "TEXT"),
               ("worst_tire", "TEXT"), ("min_tire_load_n", "REAL"), ("task_key", "TEXT NOT NULL"),
               ("elapsed_s", "REAL"), ("worker", "TEXT"), ("road", "TEXT"), ("iri_lo", "REAL"), ("iri_hi", "REAL"),
               ("fit_r2", "REAL")]
RESULT_COLUMNS = [k for k, _ in RESULT_KEYS] + list(MEASURES)

# table: (columns, its key, what it is); in a GeoPackage every table has an
# INTEGER PRIMARY KEY fid first (the GeoPackage specification's rule) and
# the key is UNIQUE.
_TABLES = {
    "meta": ("key TEXT, value TEXT", "key", "the study's path, segment, exposure, weights"),
    "sections": ("id TEXT, lane TEXT, profile TEXT, length_m REAL, geometry TEXT, record TEXT", "id",
                 "the study's sections (geometry as WKT)"),
    "fleet": ("name TEXT, model TEXT, speed_kmh REAL, share REAL, longitudinal TEXT", "name", "the study's fleet"),
    "traffic": ("section TEXT, vehicle TEXT, per_day REAL", "section, vehicle", "vehicles per day (or shares)"),
    "results": (", ".join([f"{k} {t}" for k, t in RESULT_KEYS] + [f"{m} REAL" for m in MEASURES]),
                "section, vehicle", "one row per section x vehicle: impact's totals"),
    "section_totals": ("section TEXT, lane TEXT, length_m REAL, status TEXT, failed INTEGER, traffic REAL, "
                       "vehicle_km REAL, energy_kj REAL, cost REAL, " + ", ".join(f"{m} REAL" for m in MEASURES),
                       "section", "traffic-weighted totals and the weighted cost per section"),
}
FEATURES = "section_totals"         # the GeoPackage's feature table, its geometry column GEOM
GEOM = "geom"


def _create(name: str, gpkg: bool, geometry_type: str = "GEOMETRY") -> str:
    cols, key, _ = _TABLES[name]
    if not gpkg:
        return f"CREATE TABLE IF NOT EXISTS {name} ({cols}, PRIMARY KEY ({key}))"
    geom = f", {GEOM} {geometry_type}" if name == FEATURES else ""
    return f"CREATE TABLE IF NOT EXISTS {name} (fid INTEGER PRIMARY KEY AUTOINCREMENT, {cols}{geom}, UNIQUE ({key}))"


def connect(path: str) -> sqlite3.Connection:
    """The results file, created when new: plain SQLite, or a GeoPackage
    (docs/network.md) when the name ends in .gpkg."""
    con = sqlite3.connect(path, timeout=60)
    con.row_factory = sqlite3.Row
    if not path.lower().endswith(".gpkg"):
        con.executescript(";\n".join(_create(t, False) for t in _TABLES) + ";")
        _add_new_columns(con)
        return con
    tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    if tables and not gpkg.is_geopackage(con):
        con.close()
        raise ValueError(f"{path}: exists and is not a GeoPackage (application_id): remove it, or name a .sqlite")
    con.execute("BEGIN")
    try:
        gpkg.create_core(con)
        for t, (_, _, what) in _TABLES.items():
            con.execute(_create(t, True))
            con.execute("INSERT OR IGNORE INTO gpkg_contents (table_name, data_type, identifier, description, srs_id) "
                        "VALUES (?,?,?,?,?)", (t, "features" if t == FEATURES else "attributes", t, what,
                                               -1 if t == FEATURES else None))
        con.execute("INSERT OR IGNORE INTO gpkg_geometry_columns VALUES (?,?,'GEOMETRY',-1,0,0)", (FEATURES, GEOM))
        con.commit()
        _add_new_columns(con)
    except BaseException:
        con.rollback()
        con.close()
        raise
    return con


def _add_new_columns(con: sqlite3.Connection) -> None:
    """A results file from an earlier version gains the columns added since
    (NULL in its old rows), so that a rerun resumes it instead of failing."""
    with con:
        for table, (cols, _, _) in _TABLES.items():
            have = {r[1] for r in con.execute(f"PRAGMA table_info({table})")}
            for col in cols.split(", "):
                name, kind = col.split(" ", 1)
                if name not in have:
                    con.execute(f"ALTER TABLE {table} ADD COLUMN {name} {kind.replace(' NOT NULL', '')}")


def _read_only(path: str, st: os.stat_result) -> Optional[str]:
    """Why this process may not write `path` (a file or a folder), or None.
    Root may write a file of mode 0444 or into a folder of mode 0555, but a
    results file or folder made read-only is refused for root too: the
    mode bits say what its owner wants."""
    try:
        if os.statvfs(path).f_flag & os.ST_RDONLY:
            return "on a read-only file system"
    except (OSError, AttributeError):
        pass
    if not os.access(path, os.W_OK):
        return f"read-only (mode {stat.S_IMODE(st.st_mode):04o})"
    if not st.st_mode & 0o222:
        return f"read-only (mode {stat.S_IMODE(st.st_mode):04o}, respected even for root)"
    return None


def check_writable(path: str) -> bool:
    """Checks, before anything is opened, that `path` can be the results
    file of a run: an existing regular file that may be written in a
    folder that may be written (SQLite's journal goes beside it), or a new
    name in such a folder. Returns whether the file exists (with content);
    ValueError naming the file and the cause otherwise. A FIFO or a device
    is refused by os.stat, never opened."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise ValueError(f"{path}: a symbolic link to nothing: name the results file itself") from None
        st = None
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: cannot use it as the results file: {getattr(e, 'strerror', None) or e}") from None
    if st is not None:
        kind = kind_of(st.st_mode)
        if kind is not None:
            raise ValueError(f"{path}: {kind}, not a regular file: the results file is an SQLite or GeoPackage file")
        why = _read_only(path, st)
        if why is not None:
            raise ValueError(f"{path}: the results file is {why}: make it writable or name another --db")
    folder = os.path.dirname(os.path.abspath(path))
    try:
        fst = os.stat(folder)
    except OSError:
        raise ValueError(f"{path}: no such folder {folder}") from None
    if not stat.S_ISDIR(fst.st_mode):
        raise ValueError(f"{path}: {folder} is not a folder")
    why = _read_only(folder, fst)
    if why is not None:
        raise ValueError(f"{path}: its folder {folder} is {why}, so the results file and SQLite's journal beside it "
                         "cannot be written")
    return st is not None and st.st_size > 0


def open_existing(path: str) -> sqlite3.Connection:
    """An existing results file, read-only; ValueError when it is not one
    (a FIFO or a device is refused before it is opened)."""
    problem = file_problem(path)
    if problem is not None:
        raise ValueError(f"{path}: {problem}: not a network results database")
    try:
        con = sqlite3.connect(f"file:{pathname2url(os.path.abspath(path))}?mode=ro", uri=True)
        con.row_factory = sqlite3.Row
        names = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.DatabaseError as e:
        raise ValueError(f"{path}: not a network results database ({e})") from None
    if not {"results", "section_totals", "sections"} <= names:
        con.close()
        raise ValueError(f"{path}: not a network results database (no results/section_totals tables)")
    return con


def write_inputs(con: sqlite3.Connection, study: Study) -> None:
    """The study's sections, fleet and traffic, replacing an earlier study's;
    results of sections or vehicles no longer in the study are dropped."""
    with con:
        for t in ("sections", "fleet", "traffic"):
            con.execute(f"DELETE FROM {t}")
        con.executemany("INSERT INTO sections (id, lane, profile, length_m, geometry, record) VALUES (?,?,?,?,?,?)",
                        [(s.id, s.lane, s.profile, s.length_m, s.geometry, s.record) for s in study.sections])
        con.executemany("INSERT INTO fleet (name, model, speed_kmh, share, longitudinal) VALUES (?,?,?,?,?)",
                        [(v.name, v.model, v.speed_kmh, v.share, v.longitudinal) for v in study.fleet])
        con.executemany("INSERT INTO traffic (section, vehicle, per_day) VALUES (?,?,?)",
                        [(s.id, v, n) for s in study.sections for v, n in s.traffic.items()])
        con.execute("DELETE FROM results WHERE section NOT IN (SELECT id FROM sections) "
                    "OR vehicle NOT IN (SELECT name FROM fleet)")
        meta = {"study": study.path, "segment_m": study.segment, "exposure": study.exposure,
                "weights": json.dumps(study.weights), "traffic_unit": study.traffic_unit}
        con.executemany("INSERT OR REPLACE INTO meta (key, value) VALUES (?,?)",
                        [(k, str(v)) for k, v in meta.items()])
        if gpkg.is_geopackage(con):
            _features_for(con, study)
            for t in ("sections", "fleet", "traffic", "results", "meta"):
                gpkg.touch(con, t)


def _features_for(con: sqlite3.Connection, study: Study) -> None:
    """The feature table's geometry type, z and SRS for this study's
    geometries: the table (derived data, rewritten by every run) is made
    again when they differ from the last run's."""
    kind, z = gpkg.type_of([gpkg.parse_wkt(s.geometry) if s.geometry else None for s in study.sections])
    now = con.execute("SELECT geometry_type_name, srs_id, z FROM gpkg_geometry_columns WHERE table_name = ?",
                      (FEATURES,)).fetchone()
    if now is not None and tuple(now) == (kind, study.srs_id, z):
        return
    con.execute(f"DROP TABLE IF EXISTS {FEATURES}")
    con.execute(_create(FEATURES, True, kind))
    gpkg.set_geometry_column(con, FEATURES, GEOM, kind, study.srs_id, z, study.srs_row)


def finished_keys(con: sqlite3.Connection) -> set:
    """Task keys with an ok row: a rerun skips them (failed ones run again)."""
    return {r[0] for r in con.execute("SELECT task_key FROM results WHERE status = 'ok'")}


def write_rows(con: sqlite3.Connection, rows: Iterable[dict]) -> int:
    """Inserts rows in one transaction; a row of the same (section, vehicle)
    (a changed input, a failed one run again) is replaced, never doubled."""
    cols = RESULT_COLUMNS
    sql = (f"INSERT INTO results ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))}) "
           f"ON CONFLICT (section, vehicle) DO UPDATE SET "
           + ", ".join(f"{c} = excluded.{c}" for c in cols if c not in ("section", "vehicle")))
    rows = list(rows)
    with con:
        con.executemany(sql, [tuple(r.get(c) for c in cols) for r in rows])
        if gpkg.is_geopackage(con):
            gpkg.touch(con, "results")
    return len(rows)


def _weighted(pairs: Sequence[tuple[float, Optional[float]]]) -> Optional[float]:
    pairs = [(n, x) for n, x in pairs if x is not None]
    total = sum(n for n, _ in pairs)
    if not pairs or total <= 0:
        return None
    return sum(n * x for n, x in pairs) / total


def compute_totals(con: sqlite3.Connection, weights: Optional[dict] = None) -> list[dict]:
    """The traffic-weighted totals per section (docs/network.md), with the
    weighted cost under `weights` (default: the study's)."""
    if weights is None:
        meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
        weights = json.loads(meta.get("weights", json.dumps(DEFAULT_WEIGHTS)))
    unknown = sorted(set(weights) - set(MEASURES))
    if unknown:
        raise ValueError(f"weights: unknown measure {unknown[0]!r} (known: {', '.join(MEASURES)})")
    traffic = {}
    for r in con.execute("SELECT section, vehicle, per_day FROM traffic"):
        traffic[(r["section"], r["vehicle"])] = r["per_day"]
    results = {}
    for r in con.execute("SELECT * FROM results"):
        results[(r["section"], r["vehicle"])] = dict(r)
    vehicles = [r[0] for r in con.execute("SELECT name FROM fleet ORDER BY rowid")]
    out = []
    for s in con.execute("SELECT * FROM sections ORDER BY rowid"):
        rows = [(traffic.get((s["id"], v), 0.0), results.get((s["id"], v))) for v in vehicles]
        failed = sum(1 for _, r in rows if r is None or r["status"] != "ok")
        ok = [(n, r) for n, r in rows if r is not None and r["status"] == "ok"]
        n_total = sum(n for n, _ in rows)
        km = s["length_m"] / 1000
        t = {"section": s["id"], "lane": s["lane"], "length_m": s["length_m"],
             "status": "ok" if failed == 0 else ("missing" if all(r is None for _, r in rows) else "failed"),
             "failed": failed, "traffic": n_total, "vehicle_km": km * n_total,
             "energy_kj": None if failed else km * sum(n * r["energy_kj_per_km"] for n, r in ok)}
        for m in MEASURES:
            t[m] = None if failed else _weighted([(n, r[m]) for n, r in ok])
        t["_rows"] = ok
        out.append(t)
    _costs(out, weights)
    for t in out:
        del t["_rows"]
    return out


def _costs(totals: list[dict], weights: dict) -> None:
    """cost = L_km · Σ_v n_v · Σ_m w_m · x_vm / ref_m, ref_m the network's
    traffic-and-length-weighted mean of m over the complete sections."""
    complete = [t for t in totals if t["status"] == "ok"]
    refs = {}
    for m in weights:
        num = sum(t["length_m"] / 1000 * n * r[m] for t in complete for n, r in t["_rows"] if r[m] is not None)
        den = sum(t["length_m"] / 1000 * n for t in complete for n, r in t["_rows"] if r[m] is not None)
        refs[m] = num / den if den > 0 else None
    for t in totals:
        if t["status"] != "ok":
            t["cost"] = None
            continue
        km, cost = t["length_m"] / 1000, 0.0
        for m, w in weights.items():
            ref = refs[m]
            if not w or ref is None or not ref > 0:
                continue
            cost += w * km * sum(n * r[m] for n, r in t["_rows"] if r[m] is not None) / ref
        t["cost"] = cost


def write_totals(con: sqlite3.Connection, totals: list[dict]) -> None:
    cols = ["section", "lane", "length_m", "status", "failed", "traffic", "vehicle_km", "energy_kj", "cost",
            *MEASURES]
    values = [[t.get(c) for c in cols] for t in totals]
    with con:
        con.execute("DELETE FROM section_totals")
        if gpkg.is_geopackage(con):     # the sections' geometry as GeoPackage binary
            (srs,) = con.execute("SELECT srs_id FROM gpkg_geometry_columns WHERE table_name = ?", (FEATURES,)).fetchone()
            wkt = dict(con.execute("SELECT id, geometry FROM sections").fetchall())
            geoms = {k: gpkg.parse_wkt(w) if w else None for k, w in wkt.items()}
            cols = cols + [GEOM]
            for v, t in zip(values, totals):
                g = geoms.get(t["section"])
                v.append(None if g is None else gpkg.to_gpkg(g, srs))
            gpkg.touch(con, FEATURES, gpkg.merged_extent(list(geoms.values())))
        con.executemany(f"INSERT INTO section_totals ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                        values)


def rank(con: sqlite3.Connection, by: str = "cost", vehicle: Optional[str] = None,
         weights: Optional[dict] = None, top: Optional[int] = None) -> list[dict[str, Any]]:
    """Sections in order, worst (highest) first; sections without a value
    (failed, or a measure the vehicle has not) come last with value None."""
    if by != "cost" and by not in MEASURES:
        raise ValueError(f"--by {by!r}: unknown measure (cost or one of {', '.join(MEASURES)})")
    if vehicle is not None:
        if by == "cost":
            raise ValueError("--vehicle ranks by one measure of that vehicle, not by the cost")
        names = [r[0] for r in con.execute("SELECT name FROM fleet")]
        if vehicle not in names:
            raise ValueError(f"--vehicle {vehicle!r}: not in the fleet ({', '.join(names)})")
        rows = [dict(r) for r in con.execute(
            f"SELECT s.id AS section, s.lane, s.length_m, r.status, r.error, r.{by} AS value FROM sections s "
            "LEFT JOIN results r ON r.section = s.id AND r.vehicle = ? ORDER BY s.rowid", (vehicle,))]
        for r in rows:
            r["status"] = r["status"] or "missing"
            if r["status"] != "ok":
                r["value"] = None
    else:
        totals = compute_totals(con, weights)     # from the rows: right even after an interrupted run
        rows = [{"section": t["section"], "lane": t["lane"], "length_m": t["length_m"], "status": t["status"],
                 "value": t[by], **{m: t[m] for m in MEASURES}, "cost": t["cost"], "traffic": t["traffic"]}
                for t in totals]
    have = sorted((r for r in rows if r["value"] is not None and not math.isnan(r["value"])),
                  key=lambda r: (-r["value"], r["section"]))
    rest = [r for r in rows if r["value"] is None or math.isnan(r["value"])]
    for i, r in enumerate(have):
        r["rank"] = i + 1
    for r in rest:
        r["rank"] = None
    out = have + rest
    return out[:top] if top else out


def parse_weights(text: str) -> dict:
    """'energy_kj_per_km=2,seat_aw=1' -> {measure: weight}; ValueError naming the bad one."""
    out = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        name, eq, value = part.partition("=")
        if not eq or name.strip() not in MEASURES:
            raise ValueError(f"--weights {part!r}: MEASURE=WEIGHT with a measure of {', '.join(MEASURES)}")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise ValueError(f"--weights {part!r}: {value!r} is not a number") from None
    if not out:
        raise ValueError("--weights: give MEASURE=WEIGHT[,MEASURE=WEIGHT...]")
    return out
