"""roughride.network against hostile or unlucky input and events: a run
stopped by a signal, a task that kills its worker, a results file that
cannot be written (read-only, a FIFO, a device), out-of-range study values,
YAML tricks (duplicate keys, aliases, control characters, size), files
outside the study's folder, long or binary values in messages, and a
seeded mutation fuzz of the study reader.

The machine may run the tests as root: a read-only file or folder is then
still writable by this process, and the checks refuse it by its mode bits
(as they say); the tests hold either way.
"""

import os
import random
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

distributed = pytest.importorskip("distributed")
yaml = pytest.importorskip("yaml")
psutil = pytest.importorskip("psutil")        # distributed requires it

import roughride  # noqa: E402
import roughride.network as rn  # noqa: E402
from roughride import _network_db  # noqa: E402
from roughride._network_study import StudyError  # noqa: E402
from roughride._network_task import impact_task  # noqa: E402

FLEET = "fleet:\n  - {name: car, model: golden-car, speed: 80, share: 1}\n"


def small_study(folder, sections=2, fleet=FLEET, more="", length=100, name="study.yaml"):
    """`sections` sections over one generated profile (the task keys differ by the section id)."""
    folder.mkdir(parents=True, exist_ok=True)
    if not (folder / "p.csv").exists():
        roughride.generate("iso8608:C", length=length, seed=3).write(str(folder / "p.csv"))
    (folder / "sections.csv").write_text("id,profile,length_m\n" + "".join(f"s{i},p.csv,{length}\n"
                                                                          for i in range(sections)))
    (folder / name).write_text(f"sections: sections.csv\n{fleet}{more}")
    return folder / name


@pytest.fixture
def no_cluster(monkeypatch):
    """Fails the test if a run gets as far as starting a cluster."""
    def refuse(*args, **kwargs):
        raise AssertionError("a cluster was started: the input should have been refused before")
    monkeypatch.setattr(rn, "_client", refuse)


class Watchdog:
    """SIGALRM after `seconds`: a call that would block (a FIFO opened) fails the test instead of hanging it."""

    def __init__(self, seconds):
        self.seconds = seconds

    def __enter__(self):
        def hang(signum, frame):
            raise AssertionError(f"blocked for {self.seconds} s")
        self.old = signal.signal(signal.SIGALRM, hang)
        signal.setitimer(signal.ITIMER_REAL, self.seconds)

    def __exit__(self, *exc):
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, self.old)


def one_error_line(capsys):
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# ----------------------------------------------------------------------------- a signal stops the run cleanly

def count_rows(db):
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
        try:
            return con.execute("SELECT count(*) FROM results").fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return 0


def gone(p):
    try:
        return p.status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


@pytest.mark.parametrize("sig,via", [(signal.SIGTERM, "python"), (signal.SIGINT, "python"), (signal.SIGTERM, "cli")],
                         ids=["SIGTERM", "SIGINT", "SIGTERM-to-the-command-line"])
def test_a_signal_stops_the_run_keeps_its_rows_and_leaves_no_worker(tmp_path, sig, via):
    # 150 tasks of a truck on 1 km: several seconds of work on one worker.
    # "cli": the signal goes to `roughride network run`, which forwards it to
    # its Python child (what `timeout` and a scheduler do).
    if via == "cli" and not os.environ.get("ROUGHRIDE_BIN"):
        pytest.skip("ROUGHRIDE_BIN is not set")
    study = small_study(tmp_path, 150, "fleet:\n  - {name: truck, model: truck-trailer-9dof, speed: 70, share: 1}\n",
                        length=1000)
    db = tmp_path / "out.sqlite"
    args = ["run", str(study), "--db", str(db), "--workers", "1", "--quiet"]
    command = [os.environ["ROUGHRIDE_BIN"], "network"] if via == "cli" else [sys.executable, "-m", "roughride.network"]
    p = subprocess.Popen(command + args, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    try:
        deadline = time.monotonic() + 150          # the cluster starts slowly on a loaded machine
        while count_rows(db) == 0:
            assert p.poll() is None, p.stderr.read()
            assert time.monotonic() < deadline, "no row written"
            time.sleep(0.1)
        workers = psutil.Process(p.pid).children(recursive=True)
        assert workers
        start = time.monotonic()
        p.send_signal(sig)
        rc = p.wait(timeout=30)
        took = time.monotonic() - start
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    err = p.stderr.read()
    assert rc == 128 + sig, err
    lines = err.splitlines()
    assert len(lines) == 1 and signal.Signals(sig).name in lines[0] and "Traceback" not in err, err
    assert took < 30
    # The rows written are whole and readable; the run did stop; the totals are there.
    con = sqlite3.connect(db)
    try:
        assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        rows = con.execute("SELECT status, seat_aw FROM results").fetchall()
        assert 1 <= len(rows) < 150 and all(s == "ok" and aw > 0 for s, aw in rows)
        assert con.execute("SELECT count(*) FROM section_totals").fetchone()[0] == 150
    finally:
        con.close()
    assert f"after {len(rows)} of 150 tasks" in lines[0]
    assert len([r for r in rn.rank(str(db), "seat_aw") if r["rank"]]) == len(rows)
    # No worker process is left (the ones seen while it ran, the resource tracker too).
    deadline = time.monotonic() + 10
    while not all(gone(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert all(gone(w) for w in workers), [w.cmdline() for w in workers if not gone(w)]


def test_stop_on_signals_raises_stopped_for_sighup_and_leaves_ignored_signals_ignored():
    with pytest.raises(rn.Stopped) as e:
        with rn.stop_on_signals():
            os.kill(os.getpid(), signal.SIGHUP)
            time.sleep(5)
    assert e.value.signum == signal.SIGHUP and e.value.name == "SIGHUP" and e.value.counts is None
    assert signal.getsignal(signal.SIGHUP) is signal.SIG_DFL       # restored
    old = signal.signal(signal.SIGHUP, signal.SIG_IGN)            # as nohup leaves it
    try:
        with rn.stop_on_signals():
            os.kill(os.getpid(), signal.SIGHUP)
            time.sleep(0.2)
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, old)


def _sleep_long(flag):
    open(flag, "w").close()
    time.sleep(60)


def test_the_worker_processes_a_close_left_are_ended_and_other_children_are_not(tmp_path):
    import multiprocessing

    before = rn._children()
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    flag = tmp_path / "running"
    worker = multiprocessing.get_context("spawn").Process(target=_sleep_long, args=(str(flag),))  # as a nanny does
    worker.start()
    try:
        deadline = time.monotonic() + 60
        while not flag.exists():
            assert worker.is_alive() and time.monotonic() < deadline
            time.sleep(0.05)
        start = time.monotonic()
        proc = psutil.Process(worker.pid)
        rn._reap(before, wait=3)
        assert gone(proc) and time.monotonic() - start < 8      # (reaped by psutil: worker.exitcode stays None)
        assert other.poll() is None
    finally:
        other.kill()
        other.wait()
        if worker.is_alive():
            worker.kill()


# ----------------------------------------------------------------------------- a task that kills its worker

def deadly_task(spec):
    """impact_task, except that section 'doomed' kills its worker process and 'odd' raises a TypeError."""
    if spec["section"] == "doomed":
        os.kill(os.getpid(), signal.SIGKILL)
    if spec["section"] == "odd":
        raise TypeError("an error impact_task does not record")
    return impact_task(spec)


def test_a_task_that_kills_its_workers_is_a_failed_row_and_the_study_goes_on(tmp_path, monkeypatch):
    import cloudpickle
    import dask

    study = small_study(tmp_path, 3)
    with open(tmp_path / "sections.csv", "a") as f:
        f.write("doomed,p.csv,100\nodd,p.csv,100\n")
    monkeypatch.setattr(rn, "impact_task", deadly_task)
    cloudpickle.register_pickle_by_value(sys.modules[__name__])       # the workers need not import this file
    db = str(tmp_path / "out.sqlite")
    try:
        # One death allowed before Dask gives the task up (3 by default: the
        # same mechanism, slower); one task at a time on the worker, so that
        # only the deadly one is on it when it dies.
        with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                              "distributed.scheduler.worker-saturation": 1.0}):
            with distributed.LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1", processes=True,
                                          dashboard_address=None, silence_logs=50) as cluster:
                counts = rn.run(study, db, scheduler=cluster.scheduler_address)
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert (counts["ok"], counts["failed"]) == (3, 2)
    con = sqlite3.connect(db)
    con.row_factory = sqlite3.Row
    rows = {r["section"]: dict(r) for r in con.execute("SELECT * FROM results")}
    con.close()
    assert all(rows[f"s{i}"]["status"] == "ok" for i in range(3))
    doomed = rows["doomed"]
    assert doomed["status"] == "failed" and doomed["vehicle"] == "car" and doomed["task_key"]
    assert doomed["error"].startswith("KilledWorker: the worker process running this task died 2 times"), doomed
    assert rows["odd"]["status"] == "failed"
    assert rows["odd"]["error"] == "TypeError: an error impact_task does not record"
    # Such rows are rerun like any failed task.
    con = sqlite3.connect(db)
    try:
        rerun = {t["key"] for t in rn.load_study(study).tasks()} - _network_db.finished_keys(con)
    finally:
        con.close()
    assert rerun == {doomed["task_key"], rows["odd"]["task_key"]}


# ----------------------------------------------------------------------------- the results file, checked first

def make_fifo(path):
    os.mkfifo(path)
    return path


DB_CASES = [
    ("read-only folder", lambda d: (d / "ro").mkdir(mode=0o555) or d / "ro" / "out.sqlite",
     "its folder", "is read-only (mode 0555"),
    ("read-only file", lambda d: (d / "out.sqlite").write_bytes(b"") or os.chmod(d / "out.sqlite", 0o444)
     or d / "out.sqlite", "the results file is read-only (mode 0444", ""),
    ("FIFO", lambda d: make_fifo(d / "out.sqlite"), "a FIFO (named pipe), not a regular file", ""),
    ("device", lambda d: "/dev/null", "/dev/null: a character device, not a regular file", ""),
    ("folder", lambda d: d, "a folder, not a regular file", ""),
    ("dangling link", lambda d: (d / "out.sqlite").symlink_to(d / "nowhere") or d / "out.sqlite",
     "a symbolic link to nothing", ""),
    ("no folder", lambda d: d / "nosuch" / "out.sqlite", "no such folder", ""),
]


@pytest.mark.parametrize("what,make,message,more", DB_CASES, ids=[c[0] for c in DB_CASES])
def test_a_results_file_that_cannot_be_written_is_refused_before_any_work(tmp_path, capsys, no_cluster, what, make,
                                                                          message, more):
    study = small_study(tmp_path / "s")
    db = make(tmp_path)
    try:
        before = sorted(os.listdir(tmp_path))
        with Watchdog(20):
            assert rn.main(["run", str(study), "--db", str(db)]) == 2
        line = one_error_line(capsys)
        assert line.startswith(f"roughride network: {db}: ") and message in line and more in line, line
        assert sorted(os.listdir(tmp_path)) == before
        if what == "FIFO":     # rank and report do not block on it either
            with Watchdog(20):
                assert rn.main(["rank", str(db)]) == 2
            assert "a FIFO (named pipe), not a regular file" in one_error_line(capsys)
    finally:
        for p in (tmp_path / "ro", tmp_path / "out.sqlite"):
            if p.exists() and not p.is_symlink():
                os.chmod(p, 0o755)


def test_a_read_only_results_file_is_refused_as_root_too_and_a_writable_one_is_not(tmp_path, capsys, no_cluster):
    study = small_study(tmp_path)
    db = tmp_path / "out.sqlite"
    db.write_bytes(b"")
    db.chmod(0o444)
    assert _network_db._read_only(str(db), os.stat(db)) is not None
    db.chmod(0o644)
    # Writable and empty: accepted as a new file (the run goes on to start a cluster, refused here).
    with pytest.raises(AssertionError, match="a cluster was started"):
        rn.run(study, str(db))


# ----------------------------------------------------------------------------- study values out of range

OUT_OF_RANGE = [
    ("segment: 1e-9\n", "", "study.yaml:4: segment: 1e-09 m is outside 1 to 1e+09 m"),
    ("segment: 1e12\n", "", "study.yaml:4: segment: 1e+12 m is outside 1 to 1e+09 m"),
    ("segment: -1\n", "", "study.yaml:4: segment: -1 m is outside 1 to 1e+09 m (0: the whole section as one segment)"),
    ("segment: .nan\n", "", "study.yaml:4: segment: must be a finite number, not nan"),
    ("segment: 1\n", "1e9", "study.yaml:4: segment: 1 m cuts section 's0' (1e+09 m) into 1e+09 segments, more than "
                            "impact's limit of 10000000"),
    ("exposure: 0h\n", "", "study.yaml:4: exposure: '0h': a daily exposure is more than 0 and at most 24 h"),
    ("exposure: 48h\n", "", "study.yaml:4: exposure: '48h': a daily exposure"),
    ("cost: {damage: -1}\n", "", "study.yaml:4: cost.damage: -1 is outside 0 to 1e+09"),
    ("", "1e12", "sections.csv:2: length_m: 1e+12 m is outside 0 to 1e+09 m"),
    # 1000 km at 80 km/h: 45 000 s of output at 1 kHz, more samples than the library holds.
    ("", "1e6", "study.yaml:3: fleet[0].speed: 80 km/h over section 's0' (1e+06 m) is 4.5e+07 samples at 1000 Hz, "
                "more than the library's limit of 10000000 (ROUGHRIDE_MAX_SAMPLES)"),
]


@pytest.mark.parametrize("more,length,message", OUT_OF_RANGE)
def test_out_of_range_study_values_exit_2_before_anything_runs(tmp_path, capsys, no_cluster, monkeypatch, more,
                                                              length, message):
    monkeypatch.setenv("ROUGHRIDE_MAX_SAMPLES", "1e7")
    study = small_study(tmp_path, more=more)
    if length:
        (tmp_path / "sections.csv").write_text(f"id,profile,length_m\ns0,p.csv,{length}\n")
    assert rn.main(["run", str(study), "--db", str(tmp_path / "out.sqlite")]) == 2
    line = one_error_line(capsys)
    assert message.replace("study.yaml", str(study)).replace("sections.csv", str(tmp_path / "sections.csv")) in line
    assert not (tmp_path / "out.sqlite").exists()


@pytest.mark.parametrize("vehicle,message", [
    ("{name: car, model: golden-car, speed: 5000, share: 1}", "fleet[0].speed: 5000 km/h is outside 0.01 to 1000 km/h"),
    ("{name: car, model: golden-car, speed: 0.001, share: 1}", "fleet[0].speed: 0.001 km/h is outside"),
    ("{name: car, model: golden-car, speed: 80, share: 1e300}", "fleet[0].share: 1e+300 is outside 0 to 1e+09"),
    ("{name: car, model: golden-car, speed: 80, share: 1, longitudinal: [cruise]}",
     "fleet[0].longitudinal: must be text, not ['cruise']"),
])
def test_out_of_range_vehicle_values(tmp_path, vehicle, message):
    study = small_study(tmp_path, fleet=f"fleet:\n  - {vehicle}\n")
    with pytest.raises(StudyError) as e:
        rn.load_study(study)
    assert e.value.line == 3 and message in str(e.value)


def test_out_of_range_records_and_traffic(tmp_path):
    study = small_study(tmp_path, more="records:\n  model: quarter-car\n  channels: [body.az]\n  speed: 2000\n")
    with pytest.raises(StudyError, match="records.speed: 2000 km/h is outside 0.01 to 1000 km/h") as e:
        rn.load_study(study)
    assert e.value.line == 7
    study = small_study(tmp_path, more="records:\n  model: quarter-car\n  channels: [body.az]\n  prior: iso8608:Q\n")
    with pytest.raises(StudyError, match="records.prior: .*'Q' is not a class"):
        rn.load_study(study)
    small_study(tmp_path)
    (tmp_path / "sections.csv").write_text("id,profile,length_m,aadt_car\ns0,p.csv,100,1e300\n")
    with pytest.raises(StudyError, match=r"sections.csv:2: aadt_car: 1e\+300 vehicles a day is outside"):
        rn.load_study(tmp_path / "study.yaml")


# ----------------------------------------------------------------------------- YAML: duplicates, aliases, bytes

def refused(tmp_path, text, name="study.yaml"):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    small_study(tmp_path, name="other.yaml")        # the sections and profile beside it
    start = time.monotonic()
    with Watchdog(20), pytest.raises(StudyError) as e:
        rn.load_study(path)
    assert time.monotonic() - start < 5
    assert str(e.value).isprintable() and len(str(e.value)) < 1500
    return e.value


@pytest.mark.parametrize("text,line,field,detail", [
    ("sections: sections.csv\nsegment: 100\n" + FLEET + "segment: 200\n", 5, "segment",
     "given twice (first on line 2)"),
    ("sections: sections.csv\nfleet:\n  - {name: car, model: golden-car, speed: 80, speed: 90, share: 1}\n", 3,
     "fleet[0].speed", "given twice (first on line 3)"),
    ("sections: sections.csv\n" + FLEET + "cost:\n  damage: 1\n  damage: 2\n", 6, "cost.damage", "given twice"),
    # 1 and 1.0 are one key once read, so twice.
    ("sections: sections.csv\n" + FLEET + "cost: {1: 1, 1.0: 2}\n", 4, "cost.1.0", "given twice"),
])
def test_a_key_given_twice_is_refused_with_its_line(tmp_path, text, line, field, detail):
    e = refused(tmp_path, text)
    assert (e.line, e.field) == (line, field) and detail in e.detail, str(e)


LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 10) + "]\n" for i in range(8))


@pytest.mark.parametrize("text,line,detail", [
    (LAUGHS, 1, "YAML anchors and aliases (&name, *name) are not allowed in a study file"),
    ("sections: sections.csv\nfleet:\n  - &car {name: car, model: golden-car, speed: 80, share: 1}\n  - *car\n", 3,
     "anchors and aliases"),
    ("sections: sections.csv\nfleet:\n  - {<<: {name: car, model: golden-car}, speed: 80, share: 1}\n", 3,
     "YAML merge keys (<<) are not allowed"),
    ("sections: sections.csv\n" + FLEET + "x: " + "[" * 200 + "]" * 200 + "\n", 4, "nested more than 64 levels deep"),
    ("sections: sections.csv\n" + FLEET + "segment: 1\x00\n", 4, "a control character U+0000"),
    ("sections: sections.csv\n" + FLEET + "# \x1b[31m red\n", 4, "a control character U+001B"),
    (b"sections: sections.csv\n" + FLEET.encode() + b"segment: \xff\xfe\n", 4, "not UTF-8 text (byte 0xff at offset"),
])
def test_yaml_tricks_and_bytes_are_refused_quickly_with_the_line(tmp_path, text, line, detail):
    e = refused(tmp_path, text)
    assert e.line == line and detail in e.detail, str(e)


def test_a_study_file_too_large_a_fifo_or_a_device_is_refused_without_blocking(tmp_path):
    big = tmp_path / "big.yaml"
    with open(big, "wb") as f:
        f.write(b"sections: sections.csv\n" + FLEET.encode())
        f.truncate((16 << 20) + 1)
    with pytest.raises(StudyError, match=r"big.yaml: cannot read the study: 16777217 bytes, larger than a study file "
                       r"may be \(16 MiB\)"):
        rn.load_study(big)
    with Watchdog(20):
        with pytest.raises(StudyError, match=r"fifo.yaml: cannot read the study: a FIFO \(named pipe\), not a regular "
                           "file"):
            rn.load_study(make_fifo(tmp_path / "fifo.yaml"))
        with pytest.raises(StudyError, match="cannot read the study: a character device, not a regular file"):
            rn.load_study("/dev/zero")
        # The sections CSV as a FIFO, or (outside paths allowed) a device.
        study = small_study(tmp_path / "s")
        os.remove(tmp_path / "s" / "sections.csv")
        make_fifo(tmp_path / "s" / "sections.csv")
        with pytest.raises(StudyError, match=r"study.yaml:1: sections: a FIFO \(named pipe\), not a regular file: "):
            rn.load_study(study)
        (tmp_path / "s" / "dev.yaml").write_text("sections: /dev/zero\n" + FLEET)
        with pytest.raises(StudyError, match="dev.yaml:1: sections: a character device, not a regular file: /dev/zero"):
            rn.load_study(tmp_path / "s" / "dev.yaml", allow_outside_paths=True)
        # A profile that is a FIFO: refused at load, never handed to a worker.
        (tmp_path / "s" / "sections.csv").unlink()
        (tmp_path / "s" / "sections.csv").write_text("id,profile,length_m\na,pipe.csv,100\n")
        make_fifo(tmp_path / "s" / "pipe.csv")
        with pytest.raises(StudyError, match=r"sections.csv:2: profile: a FIFO \(named pipe\), not a regular file"):
            rn.load_study(study)


# ----------------------------------------------------------------------------- files outside the study's folder

def test_files_outside_the_study_folder_are_refused_unless_allowed(tmp_path, capsys, no_cluster):
    inner, outer = tmp_path / "study", tmp_path / "elsewhere"
    study = small_study(inner)
    small_study(outer, name="x.yaml")
    (outer / "car.yaml").write_text(roughride.model_text("quarter-car"))
    (inner / "link.csv").symlink_to(outer / "p.csv")
    cases = [
        (f"sections: {outer / 'sections.csv'}\n" + FLEET, "sections", "an absolute path"),
        ("sections: ../elsewhere/sections.csv\n" + FLEET, "sections", f"it leads to {outer / 'sections.csv'}"),
        ("sections: sections.csv\nfleet:\n  - {name: car, model: ../elsewhere/car.yaml, speed: 80, share: 1}\n",
         "fleet[0].model", "it leads to"),
        (f"sections: sections.csv\nfleet:\n  - {{name: car, model: {outer / 'car.yaml'}, speed: 80, share: 1}}\n",
         "fleet[0].model", "an absolute path"),
        ("sections: sections.csv\n" + FLEET + "records:\n  model: ../elsewhere/car.yaml\n  channels: [body.az]\n",
         "records.model", "it leads to"),
    ]
    for text, field, how in cases:
        study.write_text(text)
        with pytest.raises(StudyError) as e:
            rn.load_study(study)
        assert e.value.field == field and how in e.value.detail and "--allow-outside-paths" in e.value.detail, e.value
        rn.load_study(study, allow_outside_paths=True)
    # Profiles in the sections CSV: by '..', absolute, or a symbolic link out of the folder.
    study.write_text("sections: sections.csv\n" + FLEET)
    for profile in ("../elsewhere/p.csv", str(outer / "p.csv"), "link.csv"):
        (inner / "sections.csv").write_text(f"id,profile,length_m\na,{profile},100\n")
        with pytest.raises(StudyError, match="sections.csv:2: profile: .* is outside the study's folder"):
            rn.load_study(study)
        loaded = rn.load_study(study, allow_outside_paths=True)
        assert loaded.sections[0].profile == os.path.abspath(os.path.join(inner, profile))
    # The command line's option: the study is accepted and the run goes on to the results file.
    assert rn.main(["run", str(study), "--db", str(tmp_path), "--allow-outside-paths"]) == 2
    assert "a folder, not a regular file" in one_error_line(capsys)
    assert rn.main(["run", str(study), "--db", str(tmp_path)]) == 2
    assert "is outside the study's folder" in one_error_line(capsys)


# ----------------------------------------------------------------------------- messages quote excerpts only

def test_messages_quote_a_short_printable_excerpt_of_what_failed(tmp_path):
    junk = "\x01\x7f" + "z" * 10000
    study = small_study(tmp_path)
    (tmp_path / "sections.csv").write_text(f"id,profile,length_m\na,p.csv,\"{'9' * 5000}x\"\n")
    with pytest.raises(StudyError) as e:
        rn.load_study(study)
    assert e.value.line == 2 and e.value.field == "length_m" and "'99999" in e.value.detail
    assert len(e.value.detail) < 100
    cases = [
        FLEET.replace("speed: 80", f"speed: \"{'7' * 3000}q\""),
        FLEET.replace("name: car", "name: \"\\e[31mcar" + "c" * 500 + "\""),
        FLEET.replace("speed: 80", "speed: " + "9" * 5000),             # an integer past Python's str() limit
        FLEET + "k" * 300 + ": 1\n",
        FLEET + f"exposure: \"{junk}\"\n",
        FLEET + "srs: !!binary " + "QUJD" * 1000 + "\n",
        FLEET + "segment: !!timestamp 2023-02-30\n",
    ]
    for text in cases:
        study.write_text("sections: sections.csv\n" + text)
        with pytest.raises(StudyError) as e:
            rn.load_study(study)
        message = str(e.value)
        assert message.isprintable() and len(message) < len(str(study)) + 400, message
        assert "zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz" not in message and "\x1b" not in message
    (tmp_path / "sections.csv").write_text("id,profile,length_m,geometry\n"
                                           f"a,p.csv,100,\"LINESTRING (0 0, 1 {'q' * 9000})\"\n")
    study.write_text("sections: sections.csv\n" + FLEET)
    with pytest.raises(StudyError) as e:
        rn.load_study(study)
    assert e.value.field == "geometry" and len(e.value.detail) < 100 and str(e.value).isprintable(), e.value


# ----------------------------------------------------------------------------- a seeded mutation fuzz

BASE_STUDY = """\
# A study with every block: the fuzz's seed text.
sections: sections.csv
fleet:
  - {name: car, model: golden-car, speed: 80, share: 0.6}
  - name: probe
    model: quarter-car
    speed: 60
    share: 0.4
    longitudinal: constant
segment: 50
exposure: 8h
cost: {energy_kj_per_km: 1, seat_aw: 2, dlc: 1, damage: 0.5}
srs: 4326
records:
  model: quarter-car
  channels: [body.az]
  noise: {body.az: 0.03}
  input_units: si
  speed: 72
  prior: iso8608:C
"""
BASE_SECTIONS = """\
id,profile,record,lane,length_m,geometry,aadt_car,aadt_probe
# a comment line
a,p.csv,,,100,"LINESTRING (0 0, 100 0)",500,20
b,,ride.csv,,120,POINT (1 2),300,10
"c,1",p.csv,,,80.5,,1e3,0
"""
TOKENS = [b"*a", b"&a ", b"<<: ", b": ", b"- ", b"{", b"}", b"[", b"]", b"\x00", b"1e-9", b"-1", b".nan", b".inf",
          b"!!binary ", b"!!python/object:os.system ", b"'", b'"', b"\t", b"? ", b"|", b"%YAML 1.1\n", b"---\n",
          b"...\n", b"~", b"0x", b"1e999", b"9" * 5000, b"\xff", b"\xe2\x80\xa8", b"\r", b",", b"#", b"../",
          b"/dev/zero", b"sections: /etc/passwd\n", b"segment: 0\n", b"segment: 1\n", b"\\"]


def mutate(rng, data: bytes) -> bytes:
    for _ in range(rng.randint(1, 4)):
        op = rng.random()
        i = rng.randrange(len(data) + 1)
        if op < 0.25 and data:
            data = data[:i] + bytes([rng.randrange(256)]) + data[i + 1:]
        elif op < 0.4:
            data = data[:i] + rng.choice(TOKENS) + data[i:]
        elif op < 0.55:
            data = data[:i] + data[i + rng.randint(1, 8):]
        else:
            lines = data.split(b"\n")
            j, k = rng.randrange(len(lines)), rng.randrange(len(lines))
            if op < 0.7:
                lines.insert(k, lines[j])                 # a line twice: duplicate keys
            elif op < 0.8:
                del lines[j]
            elif op < 0.9:
                lines[j], lines[k] = lines[k], lines[j]
            else:
                lines[j] = lines[j][:rng.randrange(len(lines[j]) + 1)]
            data = b"\n".join(lines)
    return data


def test_seeded_mutations_of_a_study_load_or_raise_study_error(tmp_path):
    roughride.generate("iso8608:C", length=120, seed=1).write(str(tmp_path / "p.csv"))
    (tmp_path / "ride.csv").write_text("t,x,body.az\n0,0,0\n0.01,0.2,0.1\n")
    (tmp_path / "study.yaml").write_text(BASE_STUDY)
    (tmp_path / "sections.csv").write_text(BASE_SECTIONS)
    assert len(rn.load_study(tmp_path / "study.yaml").sections) == 3           # the seed text loads
    rng = random.Random(20240611)
    loaded = refused_n = 0
    start = time.monotonic()
    for n in range(2500):
        # Fresh file names each time (rewriting one file in place is slow on ext4).
        which = rng.random() < 0.75
        text = mutate(rng, (BASE_STUDY if which else BASE_SECTIONS).encode())
        study = tmp_path / f"study{n}.yaml"
        if which:
            study.write_bytes(text)
        else:
            (tmp_path / f"sections{n}.csv").write_bytes(text)
            study.write_text(BASE_STUDY.replace("sections.csv", f"sections{n}.csv"))
        try:
            with Watchdog(10):
                rn.load_study(study)
            loaded += 1
        except StudyError as e:
            refused_n += 1
            message = str(e)
            assert message.isprintable() and len(message) < 1500, (n, text, message)
        except BaseException as e:  # noqa: B036 - anything else is the finding, with its input
            raise AssertionError(f"mutation {n} of the {'study' if which else 'sections'} file raised "
                                 f"{type(e).__name__}: {e}; input {text!r}") from e
        study.unlink()
        if not which:
            (tmp_path / f"sections{n}.csv").unlink()
    took = time.monotonic() - start
    assert loaded > 50 and refused_n > 500, (loaded, refused_n)
    assert took < 30, took
