"""roughride.network on sections that carry ride records instead of
profiles: each record's road is inferred (``road infer``) and the fleet
driven over the estimate. Checked against the same road given as a
profile: the inferred section's IRI and the fleet's measures on it."""

import sqlite3

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")
pytest.importorskip("yaml")

import roughride  # noqa: E402
import roughride.network as rn  # noqa: E402
from roughride._network_study import StudyError  # noqa: E402

LENGTH = 400.0


def write_record(folder, road):
    """A quarter car over `road` at 72 km/h, its body accelerometer at 100 Hz with noise and an offset."""
    run = roughride.simulate(roughride.load_model("quarter-car"), road, speed=72, distance=LENGTH, rate=100.0,
                             channels=["body.az"])
    az = run["body.az"] + 0.2 + 0.03 * np.random.default_rng(2).standard_normal(len(run.t))
    np.savetxt(folder / "ride.csv", np.c_[run.t, run.x, az], delimiter=",", header="t,x,body.az", comments="",
               fmt="%.9g")


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    d = tmp_path_factory.mktemp("records")
    road = roughride.generate("iso8608:C", length=LENGTH + 40, dx=0.05, seed=21)
    roughride.Road(road["z"][: int(LENGTH / 0.05) + 1], 0.05).write(str(d / "known.csv"))
    write_record(d, road)
    (d / "sections.csv").write_text(f"id,profile,record,length_m\nknown,known.csv,,{LENGTH}\n"
                                    f"ridden,,ride.csv,{LENGTH}\n")
    (d / "study.yaml").write_text("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, "
                                  "share: 1}\nsegment: 0\nrecords:\n  model: quarter-car\n  channels: [body.az]\n"
                                  "  noise: {body.az: 0.03}\n")
    db = str(d / "out.sqlite")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1", processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster:
        rn.run(d / "study.yaml", db, scheduler=cluster.scheduler_address)
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    try:
        return {r["section"]: dict(r) for r in con.execute("SELECT * FROM results")}
    finally:
        con.close()


def test_the_inferred_section_matches_the_same_road_given_as_a_profile(rows):
    known, ridden = rows["known"], rows["ridden"]
    assert known["status"] == "ok" and ridden["status"] == "ok", (known["error"], ridden["error"])
    assert known["road"] == "profile" and ridden["road"] == "inferred"
    # The closed-loop checks put a phone's IRI within 5 % per 100 m; the
    # interval brackets the estimate.
    assert ridden["iri"] == pytest.approx(known["iri"], rel=0.05)
    assert ridden["iri_lo"] <= ridden["iri"] <= ridden["iri_hi"]
    assert ridden["fit_r2"] > 0.9
    # The golden car over the estimate feels nearly what it feels over the
    # road: the estimate is high-passed at 91 m (below the car's body mode
    # at 80 km/h) and lacks only the shortest waves, which the tyre filters.
    assert ridden["seat_aw"] == pytest.approx(known["seat_aw"], rel=0.1)


def test_a_record_section_needs_the_records_block(tmp_path):
    (tmp_path / "ride.csv").write_text("t,body.az\n0,0\n")
    (tmp_path / "sections.csv").write_text("id,record,length_m\nr,ride.csv,100\n")
    (tmp_path / "s.yaml").write_text("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, "
                                     "share: 1}\n")
    with pytest.raises(StudyError) as e:
        rn.load_study(tmp_path / "s.yaml")
    assert e.value.field == "record" and e.value.line == 2
    (tmp_path / "s.yaml").write_text("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, "
                                     "share: 1}\nrecords:\n  model: quarter-car\n  channels: [wheel.jerk]\n")
    with pytest.raises(StudyError) as e:
        rn.load_study(tmp_path / "s.yaml")
    assert e.value.field == "records.channels" and e.value.line == 6
