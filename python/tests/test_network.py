"""roughride.network: a road-network study on a local Dask cluster.

The numbers are checked against `roughride impact` run section by section
through the CLI (another process, the C++ verb); a killed worker, a
malformed section, a rerun and the ranking against hand computations.
"""

import json
import math
import os
import shutil
import signal
import sqlite3

import pytest

distributed = pytest.importorskip("distributed")
pytest.importorskip("yaml")

import roughride  # noqa: E402
import roughride.network as rn  # noqa: E402
from roughride._network_task import impact_task  # noqa: E402

FLEET = [("truck", "truck-trailer-9dof", 70, 0.3), ("car", "golden-car", 80, 0.7)]
CLASSES = ["iso8608:B", "iso8608:C", "iso8608:D"]


def write_study(folder, n, lengths, bad=False, aadt=True, name="study.yaml"):
    """n generated sections (fixed seeds) and, with bad, one malformed profile."""
    os.makedirs(folder / "profiles", exist_ok=True)
    head = "id,profile,lane,length_m,geometry" + (",aadt_truck,aadt_car" if aadt else "")
    rows = [head]
    for i in range(n):
        length = lengths[i % len(lengths)]
        path = folder / "profiles" / f"s{i}.csv"
        if not path.exists():
            roughride.generate(CLASSES[i % 3], length=length, seed=100 + i).write(str(path))
        geom = f'"LINESTRING ({300 * i} 0, {300 * i + length} {20 * i})"'
        rows.append(f"s{i},profiles/s{i}.csv,,{length},{geom}" + (f",{50 * (i + 1)},{900 - 60 * i}" if aadt else ""))
    if bad:
        (folder / "profiles" / "broken.csv").write_text("x,z\n0,0\n0.05,abc\n0.1,0\n")
        rows.append("broken,profiles/broken.csv,,100,," + ("10,10" if aadt else ""))
    (folder / "sections.csv").write_text("\n".join(rows) + "\n")
    fleet = "".join(f"  - {{name: {v}, model: {m}, speed: {s}, share: {sh}}}\n" for v, m, s, sh in FLEET)
    (folder / name).write_text(f"sections: sections.csv\nfleet:\n{fleet}segment: 100\n")
    return folder / name


def local_cluster():
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", processes=True,
                                    dashboard_address=None, silence_logs=40)


def rows_of(db):
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    try:
        return [dict(r) for r in con.execute("SELECT * FROM results ORDER BY section, vehicle")]
    finally:
        con.close()


NUMBERS = ["speed_kmh", "iri", "seat_aw", "seat_av", "seat_vdv", "a8", "dlc", "lift_share", "damage",
           "energy_kj_per_km", "dampers_kj_per_km", "tires_kj_per_km", "length_m", "duration_s"]


@pytest.fixture(scope="module")
def cluster():
    with local_cluster() as c:
        yield c


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return write_study(tmp_path_factory.mktemp("network"), 5, [100, 180, 260, 300, 140], bad=True)


@pytest.fixture(scope="module")
def reference(study, cluster, tmp_path_factory):
    db = str(tmp_path_factory.mktemp("db") / "out.sqlite")
    counts = rn.run(study, db, scheduler=cluster.scheduler_address)
    return db, counts


def test_the_cluster_gives_impact_section_by_section(reference, study, cli):
    db, counts = reference
    assert counts["tasks"] == 12 and counts["ok"] == 10 and counts["failed"] == 2 and counts["skipped"] == 0
    rows = [r for r in rows_of(db) if r["status"] == "ok"]
    assert len(rows) == 10 and len({(r["section"], r["vehicle"]) for r in rows}) == 10
    models = {v: (m, s) for v, m, s, _ in FLEET}
    for r in rows:
        model, speed = models[r["vehicle"]]
        j = cli.json("impact", model, "--road", study.parent / "profiles" / f"{r['section']}.csv",
                     "--speed", speed, "--segment", 100, "--quiet")["total"]
        assert r["speed_kmh"] == speed
        assert r["iri"] == sum(j["iri"].values()) / len(j["iri"])
        assert r["seat_aw"] == j["seat"]["aw"] and r["seat_vdv"] == j["seat"]["vdv"]
        assert r["dlc"] == j["safety"]["dlc"] and r["lift_share"] == j["safety"]["lift_off_share"]
        assert r["damage"] == j["road_damage_factor"]
        assert r["energy_kj_per_km"] == j["energy_per_km_J"] / 1000
        assert r["duration_s"] == j["duration_s"] and r["length_m"] == j["end_m"] - j["start_m"]
        # A(8) of one pass: the 8-hour figure scaled by √(T / 8 h).
        assert r["a8"] == pytest.approx(j["seat"]["a8"] * math.sqrt(j["duration_s"] / 28800), rel=1e-14)
    # The two vehicles do differ, and the generated classes B, C, D are ordered by IRI.
    iri = {r["section"]: r["iri"] for r in rows}
    assert iri["s0"] < iri["s1"] < iri["s2"]


def test_a_malformed_section_is_recorded_failed_and_the_rest_completes(reference):
    db, _ = reference
    failed = [r for r in rows_of(db) if r["status"] != "ok"]
    assert {(r["section"], r["vehicle"]) for r in failed} == {("broken", "truck"), ("broken", "car")}
    for r in failed:
        assert "broken.csv:3" in r["error"] and "abc" in r["error"] and r["iri"] is None
    ranked = rn.rank(db, "cost")
    assert ranked[-1]["section"] == "broken" and ranked[-1]["rank"] is None and ranked[-1]["status"] == "failed"
    assert [r["rank"] for r in ranked[:-1]] == [1, 2, 3, 4, 5]


def test_a_rerun_skips_finished_tasks_and_reruns_changed_ones(reference, study, cluster, tmp_path):
    db = str(tmp_path / "again.sqlite")
    shutil.copy(reference[0], db)
    before = {(r["section"], r["vehicle"]): r for r in rows_of(db)}
    counts = rn.run(study, db, scheduler=cluster.scheduler_address)
    # The failed ones run again (still failing); the ok ones are not touched.
    assert (counts["skipped"], counts["ok"], counts["failed"]) == (10, 0, 2)
    after = {(r["section"], r["vehicle"]): r for r in rows_of(db)}
    assert after.keys() == before.keys()
    for k, r in after.items():
        if r["status"] == "ok":
            assert r == before[k]          # elapsed_s and worker too: not recomputed
    # A changed profile file (a new mtime) reruns its section's tasks only.
    profile = study.parent / "profiles" / "s3.csv"
    st = os.stat(profile)
    os.utime(profile, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    try:
        counts = rn.run(study, db, scheduler=cluster.scheduler_address)
    finally:
        os.utime(profile, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert (counts["skipped"], counts["ok"]) == (8, 2)
    again = {(r["section"], r["vehicle"]): r for r in rows_of(db)}
    assert len(again) == 12
    for k in (("s3", "truck"), ("s3", "car")):
        assert again[k]["task_key"] != before[k]["task_key"]
        assert all(again[k][c] == before[k][c] for c in NUMBERS)


def test_a_lane_picks_a_track_of_a_two_track_profile(cluster, cli, tmp_path):
    both = roughride.generate("iso8608:C", length=150, seed=7, tracks=2, coherence="parametric:class=C")
    both.write(str(tmp_path / "both.csv"))
    roughride.Road(both["right"], both.dx).write(str(tmp_path / "right.csv"))
    (tmp_path / "sections.csv").write_text("id,profile,lane,length_m\nr,both.csv,right,150\nl,both.csv,left,150\n"
                                           "x,both.csv,middle,150\n")
    (tmp_path / "s.yaml").write_text("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, "
                                     "share: 1}\n")
    db = str(tmp_path / "lane.sqlite")
    rn.run(tmp_path / "s.yaml", db, scheduler=cluster.scheduler_address)
    rows = {r["section"]: r for r in rows_of(db)}
    j = cli.json("impact", "golden-car", "--road", tmp_path / "right.csv", "--speed", 80, "--quiet")["total"]
    assert rows["r"]["status"] == "ok" and rows["r"]["iri"] == j["iri"]["z"] and rows["r"]["seat_aw"] == j["seat"]["aw"]
    assert rows["l"]["iri"] != rows["r"]["iri"]
    assert rows["x"]["status"] == "failed" and "lane 'middle': no such track" in rows["x"]["error"]


def test_rank_and_weighted_cost_by_hand(reference, study):
    db, _ = reference
    rows = {(r["section"], r["vehicle"]): r for r in rows_of(db) if r["status"] == "ok"}
    lines = (study.parent / "sections.csv").read_text().splitlines()[1:]
    traffic, length = {}, {}
    for ln in lines:
        cells = ln.split(",")
        sid = cells[0]
        if sid == "broken":
            continue
        length[sid] = float(cells[3]) / 1000
        traffic[sid] = {"truck": float(cells[-2]), "car": float(cells[-1])}
    weights = {"energy_kj_per_km": 1.0, "seat_aw": 1.0, "dlc": 1.0, "damage": 1.0}
    ref = {}
    for m in weights:
        ref[m] = (sum(length[s] * n * rows[(s, v)][m] for s in length for v, n in traffic[s].items())
                  / sum(length[s] * n for s in length for n in traffic[s].values()))
    cost = {s: length[s] * sum(n * sum(w * rows[(s, v)][m] / ref[m] for m, w in weights.items())
                               for v, n in traffic[s].items()) for s in length}
    ranked = rn.rank(db, "cost")[:5]
    assert [r["section"] for r in ranked] == sorted(cost, key=lambda s: -cost[s])
    for r in ranked:
        assert r["value"] == pytest.approx(cost[r["section"]], rel=1e-12)
    # Other weights given at rank time: damage alone.
    only = {s: length[s] * sum(n * rows[(s, v)]["damage"] for v, n in traffic[s].items()) for s in length}
    ranked = rn.rank(db, "cost", weights={"damage": 2.0})[:5]
    assert [r["section"] for r in ranked] == sorted(only, key=lambda s: -only[s])
    # A measure: the traffic-weighted mean over the fleet; one vehicle's own value.
    aw = {s: sum(n * rows[(s, v)]["seat_aw"] for v, n in traffic[s].items()) / sum(traffic[s].values())
          for s in length}
    ranked = rn.rank(db, "seat_aw")[:5]
    assert [r["section"] for r in ranked] == sorted(aw, key=lambda s: -aw[s])
    assert all(r["value"] == pytest.approx(aw[r["section"]], rel=1e-12) for r in ranked)
    truck = rn.rank(db, "dlc", vehicle="truck")[:5]
    assert [r["value"] for r in truck] == sorted((rows[(s, "truck")]["dlc"] for s in length), reverse=True)
    with pytest.raises(ValueError, match="unknown measure"):
        rn.rank(db, "nonsense")


def test_a_killed_worker_loses_no_row_and_duplicates_none(tmp_path):
    study = write_study(tmp_path, 12, [300, 260], aadt=False)
    expected = {}
    for spec in rn.load_study(study).tasks():        # in this process, no cluster
        row = impact_task(spec)
        expected[(row["section"], row["vehicle"])] = row
    killed = {}

    def kill_one(row, client):
        if killed:
            return
        pids = client.run(os.getpid)
        busy = [w for w, keys in client.processing().items() if keys]
        assert busy, "every task finished before the first result was written: the study is too small"
        killed.update(worker=busy[0], pid=pids[busy[0]], keys=list(client.processing()[busy[0]]))
        os.kill(pids[busy[0]], signal.SIGKILL)

    db = str(tmp_path / "killed.sqlite")
    with local_cluster() as cluster:
        counts = rn.run(study, db, scheduler=cluster.scheduler_address, on_result=kill_one)
        with distributed.Client(cluster) as client:     # the nanny's restart done before the cluster closes
            client.wait_for_workers(2, timeout=300)
    assert killed["keys"], killed
    rows = rows_of(db)
    assert counts["ok"] == 24 and len(rows) == 24
    assert {(r["section"], r["vehicle"]) for r in rows} == expected.keys()
    for r in rows:
        assert r["status"] == "ok"
        e = expected[(r["section"], r["vehicle"])]
        assert all(r[c] == e[c] for c in NUMBERS), r["section"]
    # The tasks that were running on the killed worker were run again elsewhere.
    by_key = {r["task_key"]: r for r in rows}
    assert any(by_key[k]["worker"].split(":")[-1] != str(killed["pid"]) for k in killed["keys"])


def test_the_cli_runs_ranks_and_reports(study, cluster, cli, tmp_path, reference):
    db = tmp_path / "cli.sqlite"
    p = cli.run("network", "run", study, "--db", db, "--scheduler", cluster.scheduler_address, "--quiet")
    assert p.stderr == ""
    ranked = json.loads(cli.run("network", "rank", db, "--by", "damage", "--json").stdout)
    assert [r["section"] for r in ranked["sections"]] == [r["section"] for r in rn.rank(reference[0], "damage")]
    text = cli.run("network", "rank", db, "--by", "iri", "--top", "2").stdout.splitlines()
    assert len(text) == 3 and text[1].split()[1] == rn.rank(db, "iri")[0]["section"]
    cli.run("network", "report", db, "-o", tmp_path / "net.html", "--top", "3")
    html = (tmp_path / "net.html").read_text()
    assert "<svg" in html and rn.rank(db, "cost")[0]["section"] in html and "broken.csv:3" in html
    help_text = cli.run("network", "--help").stdout
    assert all(w in help_text for w in ("run", "rank", "report"))


def test_one_command_starts_its_own_local_cluster(study, cli, tmp_path, reference):
    db = tmp_path / "own.sqlite"
    p = cli.run("network", "run", study, "--db", db, "--workers", 2)
    assert "10 ok, 2 failed, 0 skipped" in p.stderr
    mine, theirs = rows_of(db), rows_of(reference[0])
    assert [(r["section"], r["vehicle"], r["status"]) for r in mine] == \
        [(r["section"], r["vehicle"], r["status"]) for r in theirs]
    assert all(a[c] == b[c] for a, b in zip(mine, theirs) for c in NUMBERS)


BAD_STUDIES = [
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: -5, share: 1}\n",
     None, "study.yaml:3: fleet[0].speed"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: no-such-car, speed: 80, share: 1}\n",
     None, "study.yaml:3: fleet[0].model"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, share: 1\n",
     None, "study.yaml:4: not YAML"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, share: 1}\nsegmnt: 5\n",
     None, "study.yaml:4: segmnt"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, share: 1}\n",
     "id,profile,length_m\na,p.csv,100\n", "sections.csv:2: profile: no such file"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, share: 1}\n",
     "id,profile,length_m,aadt_bus\na,p.csv,100,5\n", "sections.csv:1: aadt_bus: unknown column"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, share: 1}\n",
     "id,profile,length_m\na,s.yaml,100\nb,s.yaml,ten\n", "sections.csv:3: length_m"),
]


@pytest.mark.parametrize("yaml_text,csv_text,message", BAD_STUDIES)
def test_a_bad_study_exits_2_naming_file_line_and_field_and_writes_nothing(cli, tmp_path, yaml_text, csv_text,
                                                                          message):
    (tmp_path / "study.yaml").write_text(yaml_text)
    (tmp_path / "s.yaml").write_text("")
    (tmp_path / "sections.csv").write_text(csv_text or "id,profile,length_m\na,s.yaml,100\n")
    p = cli.run("network", "run", tmp_path / "study.yaml", "--db", tmp_path / "out.sqlite", check=False)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "out.sqlite").exists()


def test_rank_refuses_a_file_that_is_not_a_results_database(cli, tmp_path):
    (tmp_path / "x.sqlite").write_text("not a database")
    p = cli.run("network", "rank", tmp_path / "x.sqlite", check=False)
    assert p.returncode == 2 and "not a network results database" in p.stderr
