"""GeoPackage for :mod:`roughride.network`: geometry encodings and the gpkg tables.

- WKT <-> WKB (OGC Simple Features, ISO 19125-1 §8.2) for POINT, LINESTRING
  and MULTILINESTRING, 2-D or Z, either byte order on input, little endian
  on output; M ordinates are read and dropped.
- GeoPackage binary geometry (OGC GeoPackage 1.2 §2.1.3): the "GP" header
  (version, flags, srs_id, envelope) followed by the WKB.
- The GeoPackage core tables of a results file (gpkg_spatial_ref_sys,
  gpkg_contents, gpkg_geometry_columns) and the pragmas that mark it.

Encoded and decoded by hand with :mod:`struct`: no Python library for WKB
or GeoPackage is used because shapely and GDAL (the Debian-packaged ones)
are not among the project's dependencies (scripts/install-deps.sh).
"""

from __future__ import annotations

import math
import re
import sqlite3
import struct
from typing import Optional

from ._network_io import excerpt

APPLICATION_ID = 0x47504B47          # 'GPKG'
USER_VERSION = 10200                 # GeoPackage 1.2.0

# The rows gpkg_spatial_ref_sys must hold (GeoPackage 1.2, Requirement 11):
# (srs_name, srs_id, organization, organization_coordsys_id, definition, description)
WGS84_WKT = ('GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,AUTHORITY["EPSG","7030"]],'
             'AUTHORITY["EPSG","6326"]],PRIMEM["Greenwich",0,AUTHORITY["EPSG","8901"]],'
             'UNIT["degree",0.0174532925199433,AUTHORITY["EPSG","9122"]],AUTHORITY["EPSG","4326"]]')
STANDARD_SRS = [
    ("WGS 84 geodetic", 4326, "EPSG", 4326, WGS84_WKT,
     "longitude/latitude coordinates in decimal degrees on the WGS 84 spheroid"),
    ("Undefined cartesian SRS", -1, "NONE", -1, "undefined", "undefined cartesian coordinate reference system"),
    ("Undefined geographic SRS", 0, "NONE", 0, "undefined", "undefined geographic coordinate reference system"),
]

KINDS = {1: "POINT", 2: "LINESTRING", 5: "MULTILINESTRING"}
CODES = {v: k for k, v in KINDS.items()}


class GeometryError(ValueError):
    """A geometry that cannot be read (the message says why and where)."""


# ----------------------------------------------------------------------------- a geometry

# A geometry is (kind, parts, z): kind POINT, LINESTRING or MULTILINESTRING;
# parts a list of polylines, each a list of (x, y) or (x, y, z) tuples (one
# polyline of one point for a POINT, one polyline for a LINESTRING); z True
# when the points carry z.

def _fmt(v: float) -> str:
    return str(int(v)) if v.is_integer() and abs(v) < 1e15 else repr(v)


def to_wkt(geom) -> str:
    kind, parts, z = geom
    tag = " Z" if z else ""
    lines = ["(" + ", ".join(" ".join(_fmt(c) for c in p) for p in part) + ")" for part in parts]
    if kind == "MULTILINESTRING":
        return f"MULTILINESTRING{tag} (" + ", ".join(lines) + ")"
    return f"{kind}{tag} {lines[0]}"


_WKT_HEAD = re.compile(r"\s*(POINT|LINESTRING|MULTILINESTRING)\s*(Z\s*)?\(", re.IGNORECASE)


def _wkt_points(text: str, minimum: int) -> list:
    pts = []
    for pair in text.split(","):
        xs = pair.split()
        if len(xs) not in (2, 3):
            raise GeometryError(f"bad point {excerpt(pair.strip())}")
        try:
            pts.append(tuple(float(v) for v in xs))
        except ValueError:
            raise GeometryError(f"bad point {excerpt(pair.strip())}") from None
        if not all(math.isfinite(v) for v in pts[-1]):
            raise GeometryError(f"bad point {excerpt(pair.strip())}")
    if len(pts) < minimum:
        raise GeometryError("a line needs two points at least")
    return pts


def parse_wkt(text: str):
    """(kind, parts, z) of a WKT POINT, LINESTRING or MULTILINESTRING (x y [z])."""
    m = _WKT_HEAD.match(text)
    if not m or not text.rstrip().endswith(")"):
        raise GeometryError("not a WKT POINT, LINESTRING or MULTILINESTRING")
    kind = m.group(1).upper()
    body = text[m.end():text.rstrip().rindex(")")]
    if kind == "MULTILINESTRING":
        parts = [_wkt_points(p, 2) for p in re.findall(r"\(([^()]*)\)", body)]
        if not parts or re.sub(r"\([^()]*\)", "", body).strip(" ,") or "(" in re.sub(r"\([^()]*\)", "", body):
            raise GeometryError("a MULTILINESTRING is ((x y, x y, ...), (x y, ...))")
    elif "(" in body or ")" in body:
        raise GeometryError(f"a {kind} is {kind} (x y, ...)")
    else:
        parts = [_wkt_points(body, 1 if kind == "POINT" else 2)]
        if kind == "POINT" and len(parts[0]) != 1:
            raise GeometryError("a POINT has one point")
    dims = {len(p) for part in parts for p in part}
    if len(dims) != 1:
        raise GeometryError("every point needs the same number of coordinates")
    return kind, parts, dims == {3}


# ----------------------------------------------------------------------------- WKB

def to_wkb(geom) -> bytes:
    """Little-endian ISO WKB (Z types are 1000 + the 2-D code)."""
    kind, parts, z = geom
    code = CODES[kind] + (1000 if z else 0)
    fmt = "<3d" if z else "<2d"

    def line(pts):
        return struct.pack("<BII", 1, CODES["LINESTRING"] + (1000 if z else 0), len(pts)) + \
            b"".join(struct.pack(fmt, *p) for p in pts)
    if kind == "POINT":
        return struct.pack("<BI", 1, code) + struct.pack(fmt, *parts[0][0])
    if kind == "LINESTRING":
        return line(parts[0])
    return struct.pack("<BII", 1, code, len(parts)) + b"".join(line(p) for p in parts)


class _Reader:
    def __init__(self, data: bytes, offset: int = 0):
        self.data, self.pos = data, offset

    def take(self, fmt: str):
        size = struct.calcsize(fmt)
        if self.pos + size > len(self.data):
            raise GeometryError(f"truncated WKB: {len(self.data) - self.pos} bytes left at byte {self.pos}, "
                                f"{size} needed")
        out = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return out

    def head(self):
        at = self.pos
        (order,) = self.take("B")
        if order not in (0, 1):
            raise GeometryError(f"bad WKB byte order {order} at byte {at} (0 big endian, 1 little endian)")
        end = "<" if order else ">"
        (code,) = self.take(end + "I")
        base, dims = code % 1000, code // 1000
        if base not in KINDS or dims > 3:
            raise GeometryError(f"unsupported WKB geometry type {code} at byte {at} (supported: Point, "
                                "LineString, MultiLineString, 2-D, Z, M or ZM in ISO codes)")
        return end, KINDS[base], dims in (1, 3), dims in (2, 3)

    def points(self, end, n, z, m):
        width = 2 + z + m
        if n > (len(self.data) - self.pos) // (8 * width):
            raise GeometryError(f"truncated WKB: {n} points announced at byte {self.pos}, fewer bytes left")
        flat = self.take(f"{end}{n * width}d")
        return [tuple(flat[i * width:i * width + 2 + z]) for i in range(n)]


def parse_wkb(data: bytes):
    """(kind, parts, z) of a WKB POINT, LINESTRING or MULTILINESTRING; None
    when empty (a point of NaN, no points, no lines)."""
    r = _Reader(bytes(data))
    end, kind, z, m = r.head()
    if kind == "POINT":
        parts = [r.points(end, 1, z, m)]
        empty = all(math.isnan(v) for v in parts[0][0])
    elif kind == "LINESTRING":
        (n,) = r.take(end + "I")
        parts = [r.points(end, n, z, m)]
        empty = n == 0
    else:
        (count,) = r.take(end + "I")
        parts = []
        for _ in range(count):
            at = r.pos
            e2, k2, z2, m2 = r.head()
            if k2 != "LINESTRING" or (z2, m2) != (z, m):
                raise GeometryError(f"a MultiLineString holds {'Z ' if z else ''}LineStrings, not a "
                                    f"{k2.title()} (byte {at})")
            (n,) = r.take(e2 + "I")
            parts.append(r.points(e2, n, z, m))
        parts = [p for p in parts if p]
        empty = not parts
    if r.pos != len(r.data):
        raise GeometryError(f"{len(r.data) - r.pos} bytes after the WKB geometry (at byte {r.pos})")
    if empty:
        return None
    for p in parts:
        if kind != "POINT" and len(p) < 2:
            raise GeometryError("a line needs two points at least")
        if not all(math.isfinite(v) for pt in p for v in pt):
            raise GeometryError("a coordinate is not a finite number")
    return kind, parts, z


# ----------------------------------------------------------------------------- GeoPackage binary

def envelope(geom) -> tuple:
    """(min_x, max_x, min_y, max_y), the order of the GeoPackage header."""
    xs = [p[0] for part in geom[1] for p in part]
    ys = [p[1] for part in geom[1] for p in part]
    return min(xs), max(xs), min(ys), max(ys)


def to_gpkg(geom, srs_id: int) -> bytes:
    """GeoPackage binary: magic "GP", version 0, flags (little endian, an
    [min_x, max_x, min_y, max_y] envelope), srs_id, envelope, WKB."""
    flags = 0b0000_0011            # bits 3-1 envelope code 1, bit 0 little endian
    return b"GP" + struct.pack("<BBi4d", 0, flags, srs_id, *envelope(geom)) + to_wkb(geom)


_ENVELOPE = {0: 0, 1: 4, 2: 6, 3: 6, 4: 8}       # doubles after srs_id, by envelope code


def parse_gpkg(blob: bytes):
    """(srs_id, geometry or None) of a GeoPackage binary geometry."""
    blob = bytes(blob)
    if len(blob) < 8 or blob[:2] != b"GP":
        raise GeometryError("not a GeoPackage geometry (no 'GP' header)")
    version, flags = blob[2], blob[3]
    if version != 0:
        raise GeometryError(f"GeoPackage geometry version {version} (0, version 1, is known)")
    if flags & 0b0010_0000:
        raise GeometryError("an extended GeoPackage geometry (flag X): not supported")
    code = (flags >> 1) & 0b111
    if code not in _ENVELOPE:
        raise GeometryError(f"bad envelope code {code} in the GeoPackage geometry header (0 to 4)")
    end = "<" if flags & 1 else ">"
    (srs_id,) = struct.unpack_from(end + "i", blob, 4)
    start = 8 + 8 * _ENVELOPE[code]
    if len(blob) < start:
        raise GeometryError(f"truncated GeoPackage geometry header ({len(blob)} bytes, {start} needed)")
    if flags & 0b0001_0000:          # empty geometry flag
        return srs_id, None
    return srs_id, parse_wkb(blob[start:])


def column_wkt(value, registered: bool, srs_id: int) -> str:
    """The WKT ("" for none) of a sections table's geometry: a registered
    GeoPackage geometry column's blob (its srs_id checked), or a plain
    column `geometry` (WKT text as it is, a GeoPackage binary or WKB blob)."""
    if value is None:
        return ""
    if isinstance(value, str) and not registered:
        return value.strip()
    if not isinstance(value, bytes):
        raise GeometryError(f"{type(value).__name__}, not a geometry blob")
    if value[:2] == b"GP":
        blob_srs, geom = parse_gpkg(value)
        if registered and blob_srs != srs_id:
            raise GeometryError(f"srs_id {blob_srs} in the geometry, {srs_id} in gpkg_geometry_columns")
    elif not registered:
        geom = parse_wkb(value)
    else:
        raise GeometryError("not a GeoPackage geometry (no 'GP' header)")
    return "" if geom is None else to_wkt(geom)


# ----------------------------------------------------------------------------- the results file's gpkg tables

CORE_SCHEMA = """
CREATE TABLE IF NOT EXISTS gpkg_spatial_ref_sys (srs_name TEXT NOT NULL, srs_id INTEGER NOT NULL PRIMARY KEY,
  organization TEXT NOT NULL, organization_coordsys_id INTEGER NOT NULL, definition TEXT NOT NULL,
  description TEXT);
CREATE TABLE IF NOT EXISTS gpkg_contents (table_name TEXT NOT NULL PRIMARY KEY, data_type TEXT NOT NULL,
  identifier TEXT UNIQUE, description TEXT DEFAULT '',
  last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
  min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE, srs_id INTEGER,
  CONSTRAINT fk_gc_r_srs_id FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id));
CREATE TABLE IF NOT EXISTS gpkg_geometry_columns (table_name TEXT NOT NULL, column_name TEXT NOT NULL,
  geometry_type_name TEXT NOT NULL, srs_id INTEGER NOT NULL, z TINYINT NOT NULL, m TINYINT NOT NULL,
  CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name),
  CONSTRAINT uk_gc_table_name UNIQUE (table_name),
  CONSTRAINT fk_gc_tn FOREIGN KEY (table_name) REFERENCES gpkg_contents(table_name),
  CONSTRAINT fk_gc_srs FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys (srs_id));
"""

_NOW = "strftime('%Y-%m-%dT%H:%M:%fZ','now')"


def is_geopackage(con: sqlite3.Connection) -> bool:
    return con.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID


def create_core(con: sqlite3.Connection) -> None:
    """The pragmas and core tables (in the caller's transaction)."""
    con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
    con.execute(f"PRAGMA user_version = {USER_VERSION}")
    for stmt in filter(str.strip, CORE_SCHEMA.split(";")):
        con.execute(stmt)
    con.executemany("INSERT OR IGNORE INTO gpkg_spatial_ref_sys VALUES (?,?,?,?,?,?)", STANDARD_SRS)


def set_geometry_column(con: sqlite3.Connection, table: str, column: str, type_name: str, srs_id: int,
                        z: int, srs_row: Optional[tuple]) -> None:
    """Registers `table`.`column` as the features' geometry; srs_row: the
    gpkg_spatial_ref_sys row of an SRS other than the standard three."""
    if srs_row is not None and srs_id not in (-1, 0, 4326):
        con.execute("INSERT OR REPLACE INTO gpkg_spatial_ref_sys VALUES (?,?,?,?,?,?)", srs_row)
    con.execute("UPDATE gpkg_contents SET srs_id = ? WHERE table_name = ?", (srs_id, table))
    con.execute("INSERT OR REPLACE INTO gpkg_geometry_columns VALUES (?,?,?,?,?,0)",
                (table, column, type_name, srs_id, z))


def touch(con: sqlite3.Connection, table: str, extent: Optional[tuple] = None) -> None:
    """last_change of `table` to now; extent (min_x, max_x, min_y, max_y) for features."""
    if extent is None:
        con.execute(f"UPDATE gpkg_contents SET last_change = {_NOW} WHERE table_name = ?", (table,))
    else:
        con.execute(f"UPDATE gpkg_contents SET last_change = {_NOW}, min_x = ?, max_x = ?, min_y = ?, max_y = ? "
                    "WHERE table_name = ?", (*extent, table))


def type_of(geoms: list) -> tuple[str, int]:
    """gpkg_geometry_columns' geometry_type_name and z for the sections'
    geometries: their one kind, else GEOMETRY; z 1 all, 0 none, 2 some."""
    geoms = [g for g in geoms if g is not None]
    kinds = {g[0] for g in geoms}
    zs = {g[2] for g in geoms}
    return (kinds.pop() if len(kinds) == 1 else "GEOMETRY"), (2 if len(zs) > 1 else int(zs == {True}))


def merged_extent(geoms: list) -> Optional[tuple]:
    boxes = [envelope(g) for g in geoms if g is not None]
    if not boxes:
        return None
    return (min(b[0] for b in boxes), max(b[1] for b in boxes), min(b[2] for b in boxes), max(b[3] for b in boxes))
