"""roughride.network: rank a road network by what it does to a fleet, on Dask.

A study (docs/network.md) names a sections CSV or GeoPackage/SQLite table
(one profile file per section) and a fleet; :func:`run` builds one task per
section × vehicle, each :func:`roughride.impact` over the C++ library in a
Dask worker, and the client writes every result to SQLite or a GeoPackage
as it arrives (one transaction per batch, one row per (section, vehicle)); :func:`rank` orders the sections::

    import roughride.network as rn
    rn.run("study.yaml", "out.sqlite")                 # a LocalCluster on this machine
    rn.run("study.yaml", "out.sqlite", scheduler="tcp://HOST:8786")
    for r in rn.rank("out.sqlite", by="cost")[:10]:
        print(r["rank"], r["section"], r["value"])

``python -m roughride.network run|rank|report …`` is the CLI's
``roughride network`` (``--help``).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import os
import shutil
import signal
import sqlite3
import sys
import tempfile
import threading
import time
import weakref
from typing import Any, Callable, Optional, Sequence

from . import _network_gpkg
from ._network_db import (check_writable, compute_totals, connect, finished_keys, open_existing, parse_weights,
                          write_inputs, write_rows, write_totals)
from ._network_db import rank as _rank
from ._network_io import printable
from ._network_study import DEFAULT_WEIGHTS, MEASURES, Study, StudyError, load_study
from ._network_task import impact_task, totals_row  # noqa: F401  (public; its own module: see there)

__all__ = ["load_study", "run", "local_cluster", "rank", "network_result", "impact_task", "Study", "StudyError", "MEASURES",
           "DEFAULT_WEIGHTS", "Stopped", "stop_on_signals", "main"]


# ----------------------------------------------------------------------------- stopping on a signal

STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP", "SIGINT") if hasattr(signal, n))


class Stopped(BaseException):
    """A run stopped by a signal under :func:`stop_on_signals`: ``signum``,
    ``name`` ('SIGTERM') and ``counts`` (what :func:`run` had written, or
    None when it stopped before the tasks). A BaseException, as
    KeyboardInterrupt is, so that no ``except Exception`` on the way swallows it."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum, self.name, self.counts = signum, signal.Signals(signum).name, None


class _Stopper:
    def __init__(self):
        self.received: Optional[int] = None
        self.raised = False         # Stopped raised once; the stop then runs to its end
        self.held = 0

    def stop(self):
        self.raised = True
        raise Stopped(self.received)

    def handle(self, signum, frame):
        if self.received is not None:
            # A second signal while stopping: now, the worker processes
            # killed; committed rows stay (SQLite rolls a cut transaction back).
            with contextlib.suppress(Exception):
                sys.stderr.write(f"roughride network: stopped at once by a second {signal.Signals(signum).name}\n")
                sys.stderr.flush()
            _reap(set())
            for space in list(_SPACES):
                shutil.rmtree(space, ignore_errors=True)
            os._exit(128 + signum)
        self.received = signum
        if not self.held:
            self.stop()


_STOPPER: Optional[_Stopper] = None


@contextlib.contextmanager
def stop_on_signals():
    """While in this block, SIGTERM, SIGHUP and SIGINT stop :func:`run`
    cleanly: nothing more is submitted, the pending tasks are cancelled, the
    LocalCluster is closed (its workers gone), the rows committed so far stay
    and the totals are written; then :class:`Stopped` is raised. A signal
    that this process inherited as ignored (nohup) stays ignored. A batch of
    rows being committed when the signal comes is committed first. A second
    signal while stopping ends the process at once (os._exit(128 + signum)),
    its child processes killed. Only in the main thread (elsewhere the block
    changes nothing); ``roughride network`` runs in it and exits with 128 + signum."""
    global _STOPPER
    if threading.current_thread() is not threading.main_thread():
        yield None
        return
    stopper = _Stopper()
    # A signal the parent set to be ignored stays ignored (nohup's SIGHUP,
    # SIGINT of a shell's background job), as Python does for SIGINT.
    old = {s: signal.signal(s, stopper.handle) for s in STOP_SIGNALS if signal.getsignal(s) is not signal.SIG_IGN}
    previous, _STOPPER = _STOPPER, stopper
    try:
        yield stopper
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        _STOPPER = previous


@contextlib.contextmanager
def _held():
    """A stop signal that comes inside is raised when the block is done (a batch's commit is not cut short)."""
    stopper = _STOPPER
    if stopper is None:
        yield
        return
    stopper.held += 1
    try:
        yield
    finally:
        stopper.held -= 1
    if not stopper.held and stopper.received is not None and not stopper.raised:
        stopper.stop()


def _children() -> Optional[set]:
    """The pids of this process's child processes now (None without psutil, which distributed requires)."""
    try:
        import psutil
    except ImportError:
        return None
    try:
        return {p.pid for p in psutil.Process().children(recursive=True)}
    except psutil.Error:
        return set()


def _reap(before: Optional[set], wait: float = 3.0) -> None:
    """Ends the worker processes (multiprocessing's spawned children, as
    Dask's nannies start them) started since `before` that are still there:
    SIGTERM, then SIGKILL after `wait` s. Other child processes and
    multiprocessing's resource tracker (it ends with this process) are left."""
    if before is None:
        return
    try:
        import psutil
    except ImportError:
        return

    def worker(p) -> bool:
        try:
            return p.pid not in before and any("spawn_main" in part or "forkserver" in part for part in p.cmdline())
        except psutil.Error:
            return False
    try:
        left = [p for p in psutil.Process().children(recursive=True) if worker(p)]
    except psutil.Error:
        return
    for p in left:
        with contextlib.suppress(psutil.Error):
            p.terminate()
    _, alive = psutil.wait_procs(left, timeout=wait)
    for p in alive:
        with contextlib.suppress(psutil.Error):
            p.kill()
    psutil.wait_procs(alive, timeout=wait)


# ----------------------------------------------------------------------------- running a study

def local_cluster(workers: Optional[int] = None, threads: int = 1):
    """A Dask LocalCluster on this machine for a study: `workers` processes
    (default: the cores) of `threads` threads, its workers' allocator set for
    the tasks' buffers (below)."""
    try:
        import dask
        from distributed import LocalCluster
    except ImportError:
        raise ImportError("roughride network needs Dask: apt-get install python3-dask python3-distributed") from None
    logging.getLogger("distributed").setLevel(logging.ERROR)
    # A task allocates and frees a few MB of buffers (the seat record, its
    # weighting's FFT, the accumulators). Dask's workers start with glibc's
    # trim threshold at 64 kB, so every task maps those buffers afresh and the
    # kernel zeroes them page by page: a third of a car's task time on a
    # 1 km section (17 ms a task with the thresholds below, 29.5 ms with
    # Dask's). Freed memory up to 128 MB stays in the worker for the next
    # task; glibc reads these before the worker process starts.
    #
    # The workers' scratch space is a folder of this cluster's own, removed
    # with it: workers that were killed leave lock files there that the next
    # cluster's workers would otherwise find and report on stderr.
    space = tempfile.mkdtemp(prefix="roughride-dask-")
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": 64 << 20,
                              "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 128 << 20}):
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=threads,
                                   processes=True, host="127.0.0.1", dashboard_address=None,
                                   silence_logs=logging.ERROR, local_directory=space)
    except BaseException:
        shutil.rmtree(space, ignore_errors=True)
        raise
    _SPACES.add(space)
    weakref.finalize(cluster, _remove_space, space)
    return cluster


_SPACES: set = set()        # the scratch folders of the LocalClusters started here and not yet closed


def _remove_space(space: str) -> None:
    _SPACES.discard(space)
    shutil.rmtree(space, ignore_errors=True)


def _client(scheduler: Optional[str], workers: Optional[int], threads: int):
    try:
        from distributed import Client
    except ImportError:
        raise ImportError("roughride network needs Dask: apt-get install python3-dask python3-distributed") from None
    if scheduler:
        try:
            return Client(scheduler, timeout="30s"), None
        except (OSError, TimeoutError) as e:
            raise RuntimeError(f"cannot reach the Dask scheduler {scheduler}: {e}") from None
    cluster = local_cluster(workers, threads)
    return Client(cluster), cluster


def run(study, db: str, *, scheduler: Optional[str] = None, workers: Optional[int] = None, threads: int = 1,
        client=None, on_result: Optional[Callable[[dict, Any], None]] = None,
        progress: Optional[Callable[[str], None]] = None, allow_outside_paths: bool = False) -> dict[str, Any]:
    """Runs a study (a path or a :class:`Study`) and writes `db` (SQLite; a GeoPackage when it ends in .gpkg).

    scheduler: a Dask scheduler's address (tcp://HOST:8786); without one a
    LocalCluster of `workers` processes (default: the machine's cores) of
    `threads` threads on 127.0.0.1 is started and closed. client: an open
    distributed.Client to use instead. on_result(row, client) is called in
    this process after each row is committed. Tasks whose ok row is in `db`
    with the same inputs are skipped. allow_outside_paths: the study may
    name files outside its folder (docs/network.md). The database is
    checked before anything runs: ValueError when it is not a regular file
    (or a new name) that may be written. Under :func:`stop_on_signals` a
    signal stops the run cleanly (:class:`Stopped`); so does Ctrl-C
    (KeyboardInterrupt) without it. Returns counts: tasks, skipped, ok,
    failed, seconds."""
    study = study if isinstance(study, Study) else load_study(study, allow_outside_paths=allow_outside_paths)
    db = os.fspath(db)
    say = progress or (lambda text: None)
    start = time.perf_counter()
    done = set()
    if check_writable(db):          # before any work: a FIFO, a device, a read-only file or folder is refused
        con = open_existing(db)
        try:
            if db.lower().endswith(".gpkg") and not _network_gpkg.is_geopackage(con):
                raise ValueError(f"{db}: exists and is not a GeoPackage (application_id): remove it, or name a "
                                 ".sqlite")
            done = finished_keys(con)
        finally:
            con.close()
    tasks = study.tasks()
    pending = [t for t in tasks if t["key"] not in done]
    counts = {"tasks": len(tasks), "skipped": len(tasks) - len(pending), "ok": 0, "failed": 0}
    say(f"{len(tasks)} tasks ({len(study.sections)} sections × {len(study.fleet)} vehicles), "
        f"{counts['skipped']} already done")
    own, cluster = client is None and bool(pending), None
    before = _children() if own else None
    dask_log_levels = {n: logging.getLogger(n).level for n in _DASK_LOGGERS}    # quieted for the teardown
    try:
        if own:           # before the database is made: an unreachable scheduler writes nothing
            with _held():     # a half-started cluster would not close: a signal waits for the start
                client, cluster = _client(scheduler, workers, threads)
        stopped = None
        con = connect(db)
        try:
            write_inputs(con, study)
            try:
                if pending:
                    _gather(client, pending, con, counts, on_result, say)
            except (Stopped, KeyboardInterrupt) as e:       # stopped: the totals of the rows so far, then raised
                stopped = e
            finally:
                if own:       # the workers gone before anything else
                    own = False
                    _close(client, cluster, before)
            write_totals(con, compute_totals(con))
        finally:
            con.close()
        if stopped is not None:
            if isinstance(stopped, Stopped):
                stopped.counts = counts
            raise stopped
    except Stopped as e:
        if e.counts is None:
            e.counts = counts
        raise
    finally:
        if own:
            _close(client, cluster, before)
        for name, level in dask_log_levels.items():       # restored when the run is over
            logging.getLogger(name).setLevel(level)
    counts["seconds"] = time.perf_counter() - start
    return counts


# Dask's loggers that have a level of their own (the others inherit "distributed"'s).
_DASK_LOGGERS = ("distributed", "distributed.client")


def _quiet_distributed_logs() -> None:
    """Only CRITICAL records of Dask's loggers in this process from now on:
    for the teardown of a run, whose errors (keys being gathered as the
    workers go) are the stop's own doing, not news."""
    for name in _DASK_LOGGERS:
        logging.getLogger(name).setLevel(logging.CRITICAL)


def _close(client, cluster, before: Optional[set]) -> None:
    """Closes a client and the LocalCluster this run started, then ends any
    of its worker processes still there (within seconds, whatever state the
    cluster is in)."""
    _quiet_distributed_logs()
    with _held():           # a signal now is raised when this is done
        try:
            with contextlib.suppress(Exception):
                if client is not None:
                    client.close(timeout=10)
            with contextlib.suppress(Exception):
                if cluster is not None:
                    cluster.close(timeout=20)
        finally:
            _reap(before)


def _failed_row(spec: dict, exc) -> dict:
    """The row of a task that Dask gave up (its worker died each time it ran
    it) or whose function raised outside the errors impact_task records."""
    row = {k: spec[k] for k in ("section", "lane", "vehicle", "model", "speed_kmh")}
    row["task_key"], row["status"] = spec["key"], "failed"
    if type(exc).__name__ == "KilledWorker":
        try:
            times = f"{int(exc.allowed_failures) + 1} times"
        except (AttributeError, IndexError, TypeError, ValueError):
            times = "each time it ran"
        row["error"] = (f"KilledWorker: the worker process running this task died {times} (killed, out of memory "
                        "or crashed), so Dask gave it up")
    else:
        row["error"] = f"{type(exc).__name__}: {printable(exc, 500)}"
    return row


def _gather(client, pending: list, con, counts: dict, on_result, say) -> None:
    from distributed import as_completed

    specs = {t["key"]: t for t in pending}
    with _held():
        futures = client.map(impact_task, pending, key=list(specs), pure=False)
    try:
        written, last = 0, time.monotonic()
        # raise_errors=False: a task Dask gave up (KilledWorker) or that raised
        # is a failed row of its own, and the study goes on.
        for batch in as_completed(futures, with_results=True, raise_errors=False).batches():
            rows = []
            for fut, result in batch:
                if fut.status == "finished":
                    rows.append(result)
                elif fut.status == "error":
                    exc = result[1] if isinstance(result, tuple) and len(result) == 3 else result
                    rows.append(_failed_row(specs[fut.key], exc))
                else:
                    raise RuntimeError(f"the Dask cluster dropped task {fut.key} ({fut.status}): the rows so far are "
                                       "written; run again to finish")
            with _held():
                write_rows(con, rows)
                for row in rows:
                    counts[row["status"]] += 1
            for fut, _ in batch:
                fut.release()
            if on_result is not None:
                for row in rows:
                    on_result(row, client)
            written += len(rows)
            if time.monotonic() - last > 5:
                say(f"{written} of {len(pending)} written")
                last = time.monotonic()
    except BaseException:
        # Stopped, KeyboardInterrupt or an error: nothing more runs for this study.
        # Results being fetched when the futures are cancelled make the
        # scheduler log "Couldn't gather keys" at ERROR level: noise of the
        # stop itself, kept off stderr until the run has closed (run() restores the level).
        _quiet_distributed_logs()
        with contextlib.suppress(Exception):
            client.cancel(futures)
        raise


# ----------------------------------------------------------------------------- ranking and the report

def rank(db: str, by: str = "cost", *, vehicle: Optional[str] = None, weights: Optional[dict] = None,
         top: Optional[int] = None) -> list[dict[str, Any]]:
    """The sections of a results file in order, worst first: by a measure's
    traffic-weighted value (or one vehicle's with `vehicle`), or by the
    weighted cost (docs/network.md; `weights` overrides the study's)."""
    con = open_existing(os.fspath(db))
    try:
        return _rank(con, by, vehicle=vehicle, weights=weights, top=top)
    finally:
        con.close()


def network_result(db: str, by: str = "cost", *, top: int = 20, weights: Optional[dict] = None) -> dict:
    """What the report's network view shows: the ranked sections (with their
    geometry), the failed ones, the fleet and the weights."""
    con = open_existing(os.fspath(db))
    try:
        ranked = _rank(con, by, weights=weights)
        geometry = dict(con.execute("SELECT id, geometry FROM sections").fetchall())
        for r in ranked:
            r["geometry"] = geometry.get(r["section"])
        meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
        fleet = [dict(r) for r in con.execute("SELECT * FROM fleet ORDER BY rowid")]
        failed = [dict(r) for r in con.execute(
            "SELECT section, vehicle, error FROM results WHERE status != 'ok' ORDER BY section, vehicle")]
    finally:
        con.close()
    return {"by": by, "top": top, "sections": ranked, "failed": failed, "fleet": fleet,
            "weights": weights or json.loads(meta.get("weights", "{}")), "study": meta.get("study", ""),
            "traffic_unit": meta.get("traffic_unit", "share"),
            "units": {m: u for m, (u, _) in MEASURES.items()}}


# ----------------------------------------------------------------------------- command line

EPILOG = """\
subcommands:
  run STUDY.yaml --db OUT.sqlite|OUT.gpkg [--scheduler tcp://HOST:8786] [--workers N] [--allow-outside-paths]
      one task per section × vehicle on Dask; results written as they arrive; a rerun skips finished tasks;
      SIGTERM, SIGHUP or Ctrl-C stops it cleanly (the rows so far kept, the workers closed)
  rank OUT.sqlite [--by MEASURE|cost] [--vehicle NAME] [--weights M=W,...] [--top N] [--json]
      the sections worst first
  report OUT.sqlite -o OUT.html [--by MEASURE|cost] [--top N]
      the HTML network view: table, chart of the worst sections, a map where geometry is given
measures: """ + ", ".join(MEASURES) + """
Exit status: 0 done (failed sections are rows with status 'failed'), 2 bad input (nothing written)
or a results file that cannot be read or written, 1 Dask missing or the cluster failed,
128 + the signal's number when stopped by SIGTERM (143), SIGINT (130) or SIGHUP (129).
"""


def _parser() -> argparse.ArgumentParser:
    # The command line's one declaration of `roughride network` (the C++ verb
    # passes its arguments through).
    measures = ("cost (the weighted cost, docs/network.md) or a column of `results`: "
                + ", ".join(MEASURES) + " (default cost)")
    p = argparse.ArgumentParser(prog="roughride network", description="Rank a road network by what it does to "
                                "a fleet: one `impact` task per section × vehicle\non a Dask cluster (a LocalCluster "
                                "here by default), results in SQLite as they arrive,\nthen the sections in order "
                                "(docs/network.md).", epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="verb", required=True, metavar="{run,rank,report}")
    r = sub.add_parser("run", help="run a study", description="Run a study: STUDY.yaml names the sections CSV (id, "
                       "profile, lane, length_m, geometry, aadt_<vehicle>) and the fleet ({name, model, speed, "
                       "share}); writes table `results` (one row per section × vehicle, status ok/failed with its "
                       "error) and `section_totals` (traffic-weighted). A rerun skips finished tasks; a killed "
                       "worker's tasks are retried. Bad study input: exit status 2, nothing written.")
    r.add_argument("study", metavar="STUDY.yaml", help="the study file (YAML)")
    r.add_argument("--db", required=True, metavar="OUT.sqlite",
                   help="the results file, created or continued (a GeoPackage when it ends in .gpkg)")
    r.add_argument("--scheduler", metavar="ADDR",
                   help="a running Dask scheduler, tcp://HOST:8786 (default: a LocalCluster on 127.0.0.1)")
    r.add_argument("--workers", type=int, metavar="N", help="LocalCluster worker processes (default: the cores)")
    r.add_argument("--threads", type=int, default=1, metavar="N", help="threads per LocalCluster worker (default 1)")
    r.add_argument("--allow-outside-paths", action="store_true",
                   help="let the study name files by absolute paths or outside its folder (refused by default: "
                   "a study received from someone else reads only the files beside it)")
    r.add_argument("--quiet", action="store_true", help="no progress messages on stderr")
    k = sub.add_parser("rank", help="the sections in order",
                       description="Print the sections of a results file in order, worst first.")
    k.add_argument("db", metavar="OUT.sqlite", help="the results file of `network run`")
    k.add_argument("--by", default="cost", metavar="MEASURE", help="what to rank by: " + measures)
    k.add_argument("--vehicle", metavar="NAME", help="rank by this vehicle's measure instead of the "
                   "traffic-weighted one")
    k.add_argument("--weights", metavar="M=W,...", help="the cost's weights (default: the study's cost:)")
    k.add_argument("--top", type=int, metavar="N", help="print the N worst only")
    k.add_argument("--json", action="store_true", help="print one JSON object")
    h = sub.add_parser("report", help="the HTML network view",
                       description="A self-contained HTML network view: the worst sections' table and chart, a map "
                       "where the sections have geometry, the failed sections and the fleet.")
    h.add_argument("db", metavar="OUT.sqlite", help="the results file of `network run`")
    h.add_argument("-o", "--output", required=True, metavar="OUT.html", help="the report")
    h.add_argument("--by", default="cost", metavar="MEASURE", help="what to rank by: " + measures)
    h.add_argument("--top", type=int, default=20, metavar="N",
                   help="how many of the worst sections to show (default 20)")
    return p


def _print_rank(rows: list, by: str) -> None:
    unit = "" if by == "cost" else MEASURES[by][0]
    print(f"{'rank':>4}  {'section':<16} {'lane':<6} {'length_m':>9}  {by}{f' ({unit})' if unit else ''}")
    for r in rows:
        value = "failed" if r["status"] != "ok" and r["value"] is None else (
            "–" if r["value"] is None else f"{r['value']:.6g}")
        print(f"{r['rank'] or '-':>4}  {r['section']:<16} {r['lane'] or '':<6} {r['length_m']:>9.6g}  {value}")


def _check_folder(path: str) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"{path}: no such folder {folder}")


def main(argv: Optional[Sequence[str]] = None) -> int:
    try:
        a = _parser().parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0)
    try:
        with stop_on_signals():
            return _main(a)
    except Stopped as e:
        c = e.counts
        if c is None or c["ok"] + c["failed"] == 0:
            what = "before any task's row was written"
        else:
            what = (f"after {c['ok'] + c['failed']} of {c['tasks'] - c['skipped']} tasks: their rows are in {a.db}, "
                    "and a rerun does the rest")
        print(f"roughride network: stopped by {e.name} {what}", file=sys.stderr)
        return 128 + e.signum


def _main(a) -> int:
    try:
        if a.verb == "run":
            if a.workers is not None and a.workers < 1 or a.threads < 1:
                raise ValueError("--workers and --threads must be at least 1")
            study = load_study(a.study, allow_outside_paths=a.allow_outside_paths)
            say = (lambda text: None) if a.quiet else (lambda text: print(f"roughride network: {text}",
                                                                          file=sys.stderr))
            c = run(study, a.db, scheduler=a.scheduler, workers=a.workers, threads=a.threads, progress=say)
            say(f"{c['ok']} ok, {c['failed']} failed, {c['skipped']} skipped in {c['seconds']:.1f} s: {a.db}")
        elif a.verb == "rank":
            weights = parse_weights(a.weights) if a.weights else None
            rows = rank(a.db, a.by, vehicle=a.vehicle, weights=weights, top=a.top)
            if a.json:
                print(json.dumps({"by": a.by, "vehicle": a.vehicle, "sections": rows}, indent=1))
            else:
                _print_rank(rows, a.by)
        else:
            from . import report
            _check_folder(a.output)
            result = network_result(a.db, a.by, top=a.top)
            report.write(report.network_html(result, {"results": os.path.abspath(a.db)}), a.output)
    except ValueError as e:            # StudyError included: file, line and field in the message
        print(f"roughride network: {e}", file=sys.stderr)
        return 2
    except (ImportError, RuntimeError) as e:
        print(f"roughride network: {e}", file=sys.stderr)
        return 1
    except sqlite3.Error as e:      # the results file: locked, corrupt, its disk full
        print(f"roughride network: {a.db}: {printable(e, 300)}", file=sys.stderr)
        return 2
    except BrokenPipeError:          # `rank | head`
        sys.stderr.close()
        return 0
    except OSError as e:
        print(f"roughride network: {getattr(e, 'filename', '') or ''}: {e.strerror or e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
