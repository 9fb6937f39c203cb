"""roughride.network with GeoPackage: sections read from a GeoPackage or a
plain SQLite table, results written as a GeoPackage.

References: WKB and GeoPackage binary byte strings written out from the
specifications (OGC 06-103r4 §8.2, OGC GeoPackage 1.2 §2.1.3), a study read
from the same sections as CSV, and the GeoPackage's required tables and
rows checked with plain sqlite3 and this file's own decoder.
"""

import csv
import json
import os
import re
import shutil
import sqlite3
import struct
import subprocess

import pytest

distributed = pytest.importorskip("distributed")
pytest.importorskip("yaml")

import roughride.network as rn  # noqa: E402
from roughride import _network_gpkg as gp  # noqa: E402
from roughride._network_db import RESULT_COLUMNS  # noqa: E402
from test_network import FLEET, NUMBERS, write_study  # noqa: E402

# ----------------------------------------------------------------------------- WKB and GeoPackage binary

POINT_LE = bytes.fromhex("0101000000" "000000000000F03F" "0000000000000040")                  # POINT (1 2)
LINE_LE = bytes.fromhex("0102000000" "02000000" "000000000000F03F" "0000000000000040"
                        "0000000000000840" "0000000000001040")                                  # LINESTRING (1 2, 3 4)
LINE_BE = bytes.fromhex("0000000002" "00000002" "3FF0000000000000" "4000000000000000"
                        "4008000000000000" "4010000000000000")
POINT_BE = bytes.fromhex("0000000001" "4000000000000000" "C008000000000000")                  # POINT (2 -3)


def test_wkb_of_the_specification_round_trips():
    assert gp.to_wkb(gp.parse_wkt("POINT (1 2)")) == POINT_LE
    assert gp.to_wkb(gp.parse_wkt("LINESTRING (1 2, 3 4)")) == LINE_LE
    assert gp.to_wkt(gp.parse_wkb(POINT_LE)) == "POINT (1 2)"
    assert gp.to_wkt(gp.parse_wkb(LINE_LE)) == "LINESTRING (1 2, 3 4)"
    # Big endian in, the same geometry out (written little endian).
    assert gp.parse_wkb(LINE_BE) == gp.parse_wkb(LINE_LE)
    assert gp.to_wkt(gp.parse_wkb(POINT_BE)) == "POINT (2 -3)"
    # A MultiLineString whose parts have their own byte order each.
    multi = bytes.fromhex("0105000000" "02000000") + LINE_LE + LINE_BE
    assert gp.to_wkt(gp.parse_wkb(multi)) == "MULTILINESTRING ((1 2, 3 4), (1 2, 3 4))"
    assert gp.to_wkb(gp.parse_wkb(multi)) == bytes.fromhex("0105000000" "02000000") + LINE_LE + LINE_LE
    # ISO Z (1002) kept; M (2002) read and dropped.
    line_z = bytes.fromhex("01EA030000" "02000000") + struct.pack("<6d", 1, 2, 3, 4, 5, 6.5)
    assert gp.to_wkt(gp.parse_wkb(line_z)) == "LINESTRING Z (1 2 3, 4 5 6.5)"
    assert gp.to_wkb(gp.parse_wkt("LINESTRING Z (1 2 3, 4 5 6.5)")) == line_z
    line_m = bytes.fromhex("01D2070000" "02000000") + struct.pack("<6d", 1, 2, 9, 3, 4, 9)
    assert gp.to_wkt(gp.parse_wkb(line_m)) == "LINESTRING (1 2, 3 4)"
    # Empty: a point of NaN, a line of no points.
    assert gp.parse_wkb(bytes.fromhex("0101000000") + struct.pack("<2d", float("nan"), float("nan"))) is None
    assert gp.parse_wkb(bytes.fromhex("0102000000" "00000000")) is None


@pytest.mark.parametrize("blob,message", [
    (LINE_LE[:-3], "truncated WKB"),
    (LINE_LE + b"\0", "1 bytes after the WKB"),
    (bytes.fromhex("0103000000") + bytes(4), "unsupported WKB geometry type 3"),
    (bytes.fromhex("0201000000") + bytes(16), "bad WKB byte order 2"),
    (bytes.fromhex("0102000000" "FFFFFF7F"), "truncated WKB"),
    (bytes.fromhex("0105000000" "01000000") + POINT_LE, "holds LineStrings, not a Point"),
])
def test_bad_wkb_is_refused_saying_why(blob, message):
    with pytest.raises(gp.GeometryError, match=message):
        gp.parse_wkb(blob)


def test_geopackage_binary_header_by_hand():
    # "GP", version 0, flags 0b00000011 (envelope [minx maxx miny maxy], little endian), srs_id 4326.
    header = b"GP\x00\x03" + struct.pack("<i4d", 4326, 1, 3, 2, 4)
    assert gp.to_gpkg(gp.parse_wkt("LINESTRING (1 2, 3 4)"), 4326) == header + LINE_LE
    assert gp.parse_gpkg(header + LINE_LE) == (4326, ("LINESTRING", [[(1.0, 2.0), (3.0, 4.0)]], False))
    # Big-endian header (flag bit 0 clear), no envelope, big-endian WKB.
    assert gp.parse_gpkg(b"GP\x00\x00" + struct.pack(">i", 25832) + LINE_BE)[0] == 25832
    # An xyz envelope (code 2: 6 doubles) is skipped.
    assert gp.parse_gpkg(b"GP\x00\x05" + struct.pack("<i6d", -1, 0, 0, 0, 0, 0, 0) + POINT_LE)[1][1] == [[(1.0, 2.0)]]
    # The empty flag.
    assert gp.parse_gpkg(b"GP\x00\x11" + struct.pack("<i", 0) + POINT_LE) == (0, None)
    for blob, message in [(b"XY\x00\x01" + bytes(4) + POINT_LE, "no 'GP' header"),
                          (b"GP\x01\x01" + bytes(4) + POINT_LE, "version 1"),
                          (b"GP\x00\x21" + bytes(4) + POINT_LE, "extended"),
                          (b"GP\x00\x0d" + bytes(4) + POINT_LE, "bad envelope code 6"),
                          (b"GP\x00\x03" + bytes(12), "truncated GeoPackage geometry header")]:
        with pytest.raises(gp.GeometryError, match=message):
            gp.parse_gpkg(blob)


# ----------------------------------------------------------------------------- GeoPackages made here

def my_gpkg_blob(points, srs_id):
    """This test's own encoder: GeoPackage header without envelope + LE WKB LineString."""
    return (b"GP\x00\x01" + struct.pack("<i", srs_id) + struct.pack("<BII", 1, 2, len(points))
            + b"".join(struct.pack("<2d", *p) for p in points))


def my_decode(blob):
    """This test's own decoder of what the results file holds: envelope code 1,
    little endian, a 2-D LineString."""
    assert blob[:2] == b"GP" and blob[2] == 0, blob[:4]
    flags = blob[3]
    assert flags & 1 and (flags >> 1) & 7 == 1 and not flags & 0x30
    srs_id, minx, maxx, miny, maxy = struct.unpack_from("<i4d", blob, 4)
    order, code, n = struct.unpack_from("<BII", blob, 40)
    assert (order, code) == (1, 2) and len(blob) == 49 + 16 * n
    pts = [struct.unpack_from("<2d", blob, 49 + 16 * i) for i in range(n)]
    assert (minx, maxx, miny, maxy) == (min(p[0] for p in pts), max(p[0] for p in pts),
                                        min(p[1] for p in pts), max(p[1] for p in pts))
    return srs_id, pts


def wkt_points(text):
    return [tuple(float(v) for v in p.split()) for p in re.search(r"\(([^()]*)\)", text).group(1).split(",")]


UTM32 = ("ETRS89 / UTM zone 32N", 25832, "EPSG", 25832, 'PROJCS["ETRS89 / UTM zone 32N"]', "test SRS")


def make_gpkg(path, csv_path, *, table="roads", srs=UTM32, drop=(), blob=None, more_tables=(), extra=True,
              registered=True):
    """A minimal GeoPackage of the CSV's sections, written with sqlite3 only."""
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = [c for c in rows[0] if c not in ("geometry", *drop)]
    con = sqlite3.connect(path)
    con.executescript("""
        PRAGMA application_id = 1196444487; PRAGMA user_version = 10200;
        CREATE TABLE gpkg_spatial_ref_sys (srs_name TEXT NOT NULL, srs_id INTEGER PRIMARY KEY, organization TEXT
          NOT NULL, organization_coordsys_id INTEGER NOT NULL, definition TEXT NOT NULL, description TEXT);
        CREATE TABLE gpkg_contents (table_name TEXT PRIMARY KEY, data_type TEXT NOT NULL, identifier TEXT,
          description TEXT, last_change TEXT, min_x REAL, min_y REAL, max_x REAL, max_y REAL, srs_id INTEGER);
        CREATE TABLE gpkg_geometry_columns (table_name TEXT, column_name TEXT, geometry_type_name TEXT,
          srs_id INTEGER, z INTEGER, m INTEGER);""")
    con.execute("INSERT INTO gpkg_spatial_ref_sys VALUES (?,?,?,?,?,?)", srs)
    for name in (table, *more_tables):
        con.execute(f"CREATE TABLE {name} (fid INTEGER PRIMARY KEY, geom LINESTRING"
                    + "".join(f", {c} {'REAL' if c == 'length_m' or c.startswith('aadt') else 'TEXT'}" for c in cols)
                    + (", name TEXT" if extra else "") + ")")
        if registered:
            con.execute("INSERT INTO gpkg_contents (table_name, data_type, srs_id) VALUES (?, 'features', ?)",
                        (name, srs[1]))
        con.execute("INSERT INTO gpkg_geometry_columns VALUES (?, 'geom', 'LINESTRING', ?, 0, 0)", (name, srs[1]))
    for i, r in enumerate(rows):
        g = blob(i) if blob else my_gpkg_blob(wkt_points(r["geometry"]), srs[1]) if r["geometry"] else None
        values = [float(r[c]) if c == "length_m" or c.startswith("aadt") else r[c] for c in cols]
        con.execute(f"INSERT INTO {table} (geom, {', '.join(cols)}{', name' if extra else ''}) VALUES "
                    f"(?{', ?' * len(cols)}{', ?' if extra else ''})", [g, *values, *(["a road"] if extra else [])])
    con.commit()
    con.close()
    return rows


def study_yaml(folder, sections, name, more=""):
    fleet = "".join(f"  - {{name: {v}, model: {m}, speed: {s}, share: {sh}}}\n" for v, m, s, sh in FLEET)
    (folder / name).write_text(f"sections: {sections}\n{more}fleet:\n{fleet}segment: 100\n")
    return folder / name


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gpkg")
    write_study(folder, 3, [100, 160, 120], aadt=True)
    make_gpkg(folder / "sections.gpkg", folder / "sections.csv")
    study_yaml(folder, "sections.gpkg", "gpkg.yaml")
    return folder


@pytest.fixture(scope="module")
def client():
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def runs(folder, client):
    csv_db, gpkg_db = str(folder / "csv.sqlite"), str(folder / "out.gpkg")
    rn.run(folder / "study.yaml", csv_db, client=client)
    counts = rn.run(folder / "gpkg.yaml", gpkg_db, client=client)
    return csv_db, gpkg_db, counts


def table(db, name, order):
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    try:
        return [dict(r) for r in con.execute(f"SELECT * FROM {name} ORDER BY {order}")]
    finally:
        con.close()


# ----------------------------------------------------------------------------- sections from a GeoPackage

def test_a_geopackage_gives_the_csv_study_and_the_same_rows(folder, runs):
    from_csv, from_gpkg = rn.load_study(folder / "study.yaml"), rn.load_study(folder / "gpkg.yaml")
    assert len(from_gpkg.sections) == 3 and from_gpkg.srs_id == 25832
    for a, b in zip(from_csv.sections, from_gpkg.sections):
        assert (a.id, a.profile, a.lane, a.length_m, a.geometry, a.traffic) == \
            (b.id, b.profile, b.lane, b.length_m, b.geometry, b.traffic)
    assert [t["key"] for t in from_csv.tasks()] == [t["key"] for t in from_gpkg.tasks()]
    csv_db, gpkg_db, counts = runs
    assert counts["ok"] == 6 and counts["failed"] == 0
    mine, theirs = table(gpkg_db, "results", "section, vehicle"), table(csv_db, "results", "section, vehicle")
    assert len(mine) == 6
    same = [c for c in RESULT_COLUMNS if c not in ("elapsed_s", "worker")]
    assert all(a[c] == b[c] for a, b in zip(mine, theirs) for c in same)
    totals = table(gpkg_db, "section_totals", "section"), table(csv_db, "section_totals", "section")
    assert all(a[c] == b[c] for a, b in zip(*totals) for c in b)


def test_the_results_geopackage_is_valid(folder, runs):
    _, db, _ = runs
    con = sqlite3.connect(db)
    assert con.execute("PRAGMA application_id").fetchone()[0] == 0x47504B47
    assert con.execute("PRAGMA user_version").fetchone()[0] in (10200, 10300)
    assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    assert con.execute("PRAGMA foreign_key_check").fetchall() == []
    srs = {r[0]: r for r in con.execute("SELECT srs_id, organization, organization_coordsys_id, definition "
                                        "FROM gpkg_spatial_ref_sys")}
    assert {-1, 0, 4326, 25832} <= set(srs)
    assert srs[4326][1:3] == ("EPSG", 4326) and srs[-1][1:] == ("NONE", -1, "undefined")
    assert srs[0][1:] == ("NONE", 0, "undefined") and srs[25832][3] == UTM32[4]
    contents = {r[0]: r[1:] for r in con.execute("SELECT table_name, data_type, srs_id, min_x, max_x, min_y, max_y "
                                                 "FROM gpkg_contents")}
    assert contents["section_totals"][:2] == ("features", 25832)
    for t in ("results", "sections", "fleet", "traffic", "meta"):
        assert contents[t][0] == "attributes"
    for t in contents:       # every table of gpkg_contents has an INTEGER primary key
        assert [(c[2], c[5]) for c in con.execute(f"PRAGMA table_info({t})") if c[5]] == [("INTEGER", 1)]
    assert con.execute("SELECT * FROM gpkg_geometry_columns").fetchall() == \
        [("section_totals", "geom", "LINESTRING", 25832, 0, 0)]
    with open(folder / "sections.csv", newline="") as f:
        want = {r["id"]: wkt_points(r["geometry"]) for r in csv.DictReader(f)}
    got = {s: my_decode(g) for s, g in con.execute("SELECT section, geom FROM section_totals")}
    assert got.keys() == want.keys()
    assert all(got[s] == (25832, want[s]) for s in want)
    xs = [p[0] for pts in want.values() for p in pts]
    ys = [p[1] for pts in want.values() for p in pts]
    assert contents["section_totals"][2:] == (min(xs), max(xs), min(ys), max(ys))
    con.close()
    if shutil.which("ogrinfo"):           # not installed here; used where it is
        out = subprocess.run(["ogrinfo", "-so", "-al", db], capture_output=True, text=True)
        assert out.returncode == 0 and "section_totals" in out.stdout, out.stderr


def test_a_rerun_on_the_geopackage_skips_everything(folder, runs, client, tmp_path):
    db = str(tmp_path / "again.gpkg")
    shutil.copy(runs[1], db)
    before = table(db, "results", "section, vehicle")
    counts = rn.run(folder / "gpkg.yaml", db, client=client)
    assert counts["skipped"] == counts["tasks"] == 6 and counts["ok"] == 0
    assert table(db, "results", "section, vehicle") == before
    con = sqlite3.connect(db)
    assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    assert con.execute("SELECT count(*) FROM section_totals WHERE geom IS NOT NULL").fetchone() == (3,)
    con.close()


def test_rank_and_report_read_a_geopackage(runs, cli, tmp_path):
    csv_db, gpkg_db, _ = runs
    ranked = json.loads(cli.run("network", "rank", gpkg_db, "--by", "damage", "--json").stdout)["sections"]
    assert [(r["section"], r["value"]) for r in ranked] == [(r["section"], r["value"])
                                                            for r in rn.rank(csv_db, "damage")]
    cli.run("network", "report", gpkg_db, "-o", tmp_path / "net.html", "--top", "3")
    html = (tmp_path / "net.html").read_text()
    assert "<svg" in html and "section:s2" in html


def test_plain_sqlite_with_wkt_and_the_srs_rule(folder, runs, client, tmp_path, capsys):
    with open(folder / "sections.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    con = sqlite3.connect(tmp_path / "net.sqlite")
    con.execute("CREATE TABLE network (id TEXT, profile TEXT, length_m REAL, geometry TEXT, "
                "aadt_truck INTEGER, aadt_car INTEGER)")
    con.executemany("INSERT INTO network VALUES (?,?,?,?,?,?)",
                    [(r["id"], str(folder / r["profile"]), float(r["length_m"]),
                      "POINT (9.5 47.25)" if i == 0 else r["geometry"], int(r["aadt_truck"]), int(r["aadt_car"]))
                     for i, r in enumerate(rows)])
    con.commit()
    con.close()
    study = study_yaml(tmp_path, "net.sqlite", "s.yaml", "srs: 4326\n")
    s = rn.load_study(study, allow_outside_paths=True)      # the profiles by absolute path: the same task keys
    assert s.srs_id == 4326 and s.sections[0].geometry == "POINT (9.5 47.25)"
    assert s.sections[1].traffic == rn.load_study(folder / "study.yaml").sections[1].traffic
    # Into a copy of the GeoPackage study's results: the same tasks (skipped), other geometry and SRS.
    db = str(tmp_path / "out.gpkg")
    shutil.copy(runs[1], db)
    assert rn.run(s, db, client=client)["skipped"] == 6
    con = sqlite3.connect(db)
    assert con.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    assert con.execute("SELECT geometry_type_name, srs_id FROM gpkg_geometry_columns").fetchone() == ("GEOMETRY", 4326)
    point = con.execute("SELECT geom FROM section_totals WHERE section = 's0'").fetchone()[0]
    assert point[:4] == b"GP\x00\x03" and point[40:] == bytes.fromhex("0101000000") + struct.pack("<2d", 9.5, 47.25)
    con.close()
    rn.main(["report", db, "-o", str(tmp_path / "p.html")])
    assert "section:s0" in (tmp_path / "p.html").read_text()
    # An existing results file named .gpkg that is plain SQLite is refused, not mixed.
    shutil.copy(runs[0], tmp_path / "plain.gpkg")
    assert rn.main(["run", str(study), "--db", str(tmp_path / "plain.gpkg"), "--allow-outside-paths"]) == 2
    assert "plain.gpkg: exists and is not a GeoPackage" in capsys.readouterr().err
    # Without srs: the undefined Cartesian SRS.
    assert rn.load_study(study_yaml(tmp_path, "net.sqlite", "t.yaml"), allow_outside_paths=True).srs_id == -1


# ----------------------------------------------------------------------------- bad GeoPackage inputs

def corrupt(i):
    return my_gpkg_blob([(0, 0), (1, 1)], 25832)[:-5] if i == 1 else my_gpkg_blob([(0, 0), (1, 1)], 25832)


BAD = [
    (dict(), "sections_table: nosuch\n", ["gpkg.yaml:2: sections_table: 'nosuch': no such feature or attribute "
                                         "table in", "(it has: roads)"]),
    (dict(registered=False), "", ["sections.gpkg: no feature or attribute table in gpkg_contents: no sections"]),
    (dict(more_tables=("other",)), "", ["sections.gpkg: 2 tables (other, roads): name the sections' one with "
                                        "sections_table:"]),
    (dict(drop=("length_m",)), "", ["sections.gpkg: table 'roads': length_m: missing column (the table has fid, "
                                    "geom, id,"]),
    (dict(blob=corrupt), "", ["sections.gpkg: table 'roads': row id 's1' (rowid 2): geom: truncated WKB"]),
    (dict(blob=lambda i: b"\x01\x02"), "", ["table 'roads': row id 's0' (rowid 1): geom: not a GeoPackage geometry"]),
    (dict(blob=lambda i: my_gpkg_blob([(0, 0), (1, 1)], 4326)), "",
     ["row id 's0' (rowid 1): geom: srs_id 4326 in the geometry, 25832 in gpkg_geometry_columns"]),
    (dict(), "srs: 4326\n", ["gpkg.yaml:2: srs: srs 4326 but the sections' GeoPackage geometry has srs_id 25832"]),
]


@pytest.mark.parametrize("how,more,messages", BAD)
def test_a_bad_geopackage_exits_2_naming_file_table_row_column(folder, tmp_path, capsys, how, more, messages):
    shutil.copytree(folder / "profiles", tmp_path / "profiles")   # a link out of the folder would be refused
    make_gpkg(tmp_path / "sections.gpkg", folder / "sections.csv", **how)
    study = study_yaml(tmp_path, "sections.gpkg", "gpkg.yaml", more)
    assert rn.main(["run", str(study), "--db", str(tmp_path / "out.gpkg")]) == 2
    err = capsys.readouterr().err
    assert all(m in err for m in messages), err
    assert not (tmp_path / "out.gpkg").exists()


def test_bad_values_no_table_and_not_a_database(folder, tmp_path, cli, capsys):
    shutil.copytree(folder / "profiles", tmp_path / "profiles")
    study, db = study_yaml(tmp_path, "net.sqlite", "s.yaml"), tmp_path / "out.gpkg"

    def fails(message):
        assert rn.main(["run", str(study), "--db", str(db)]) == 2
        err = capsys.readouterr().err
        assert message in err, err
        assert not db.exists()
    con = sqlite3.connect(tmp_path / "net.sqlite")
    con.execute("CREATE TABLE network (id TEXT, profile TEXT, length_m REAL, geometry TEXT, aadt_bus REAL)")
    con.commit()
    # Through the CLI once: exit status 2, the message, no traceback, no file.
    p = cli.run("network", "run", study, "--db", db, check=False)
    assert p.returncode == 2 and "net.sqlite: table 'network': aadt_bus: unknown column" in p.stderr
    assert "Traceback" not in p.stderr and not db.exists()
    con.execute("ALTER TABLE network DROP COLUMN aadt_bus")
    con.execute("INSERT INTO network VALUES ('a', 'profiles/s0.csv', -5, NULL)")
    con.commit()
    fails("net.sqlite: table 'network': row id 'a' (rowid 1): length_m: must be a positive number")
    con.execute("UPDATE network SET length_m = 100, geometry = 'LINESTRING (0 0)'")
    con.commit()
    fails("net.sqlite: table 'network': row id 'a' (rowid 1): geometry: a line needs two points at least")
    con.execute("UPDATE network SET geometry = ?", (b"\x01\x02\x00",))
    con.commit()
    fails("row id 'a' (rowid 1): geometry: truncated WKB")
    con.execute("UPDATE network SET geometry = NULL, id = NULL")
    con.commit()
    fails("net.sqlite: table 'network': row rowid 1: id: empty")
    con.execute("DROP TABLE network")
    con.commit()
    con.close()
    fails("net.sqlite: no table: no sections")
    (tmp_path / "net.sqlite").write_text("this is not a database")
    fails("net.sqlite: not a GeoPackage or SQLite database")
