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
import json
import os
import sys
import time
from typing import Any, Callable, Optional, Sequence

from ._network_db import (compute_totals, connect, finished_keys, open_existing, parse_weights, write_inputs,
                          write_rows, write_totals)
from ._network_db import rank as _rank
from ._network_study import DEFAULT_WEIGHTS, MEASURES, Study, StudyError, load_study
from ._network_task import impact_task, totals_row  # noqa: F401  (public; its own module: see there)

__all__ = ["load_study", "run", "local_cluster", "rank", "network_result", "impact_task", "Study", "StudyError", "MEASURES",
           "DEFAULT_WEIGHTS", "main"]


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
    import logging

    logging.getLogger("distributed").setLevel(logging.ERROR)
    # A task allocates and frees a few MB of buffers (the seat record, its
    # weighting's FFT, the accumulators). Dask's workers start with glibc's
    # trim threshold at 64 kB, so every task maps those buffers afresh and the
    # kernel zeroes them page by page: a third of a car's task time on a
    # 1 km section (17 ms a task with the thresholds below, 29.5 ms with
    # Dask's). Freed memory up to 128 MB stays in the worker for the next
    # task; glibc reads these before the worker process starts.
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": 64 << 20,
                          "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 128 << 20}):
        return LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=threads, processes=True,
                            host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR)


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
        progress: Optional[Callable[[str], None]] = None) -> dict[str, Any]:
    """Runs a study (a path or a :class:`Study`) and writes `db` (SQLite; a GeoPackage when it ends in .gpkg).

    scheduler: a Dask scheduler's address (tcp://HOST:8786); without one a
    LocalCluster of `workers` processes (default: the machine's cores) of
    `threads` threads on 127.0.0.1 is started and closed. client: an open
    distributed.Client to use instead. on_result(row, client) is called in
    this process after each row is committed. Tasks whose ok row is in `db`
    with the same inputs are skipped. Returns counts: tasks, skipped, ok,
    failed, seconds."""
    study = study if isinstance(study, Study) else load_study(study)
    say = progress or (lambda text: None)
    start = time.perf_counter()
    done = set()
    if os.path.exists(db):
        con = open_existing(db)
        try:
            done = finished_keys(con)
        finally:
            con.close()
    tasks = study.tasks()
    pending = [t for t in tasks if t["key"] not in done]
    counts = {"tasks": len(tasks), "skipped": len(tasks) - len(pending), "ok": 0, "failed": 0}
    say(f"{len(tasks)} tasks ({len(study.sections)} sections × {len(study.fleet)} vehicles), "
        f"{counts['skipped']} already done")
    own, cluster = client is None and bool(pending), None
    if own:           # before the database is made: an unreachable scheduler writes nothing
        client, cluster = _client(scheduler, workers, threads)
    try:
        con = connect(db)
        try:
            write_inputs(con, study)
            if pending:
                _gather(client, pending, con, counts, on_result, say)
            write_totals(con, compute_totals(con))
        finally:
            con.close()
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    counts["seconds"] = time.perf_counter() - start
    return counts


def _gather(client, pending: list, con, counts: dict, on_result, say) -> None:
    from distributed import as_completed

    futures = client.map(impact_task, pending, key=[t["key"] for t in pending], pure=False)
    written, last = 0, time.monotonic()
    results = as_completed(futures, with_results=True)
    for batch in results.batches():
        rows = [row for _, row in batch]
        write_rows(con, rows)
        for fut, row in batch:
            counts[row["status"]] += 1
            fut.release()
            if on_result is not None:
                on_result(row, client)
        written += len(rows)
        if time.monotonic() - last > 5:
            say(f"{written} of {len(pending)} written")
            last = time.monotonic()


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
  run STUDY.yaml --db OUT.sqlite|OUT.gpkg [--scheduler tcp://HOST:8786] [--workers N]
      one task per section × vehicle on Dask; results written as they arrive; a rerun skips finished tasks
  rank OUT.sqlite [--by MEASURE|cost] [--vehicle NAME] [--weights M=W,...] [--top N] [--json]
      the sections worst first
  report OUT.sqlite -o OUT.html [--by MEASURE|cost] [--top N]
      the HTML network view: table, chart of the worst sections, a map where geometry is given
measures: """ + ", ".join(MEASURES) + """
Exit status: 0 done (failed sections are rows with status 'failed'), 2 bad input (nothing written),
1 Dask missing or the cluster failed.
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
        if a.verb == "run":
            if a.workers is not None and a.workers < 1 or a.threads < 1:
                raise ValueError("--workers and --threads must be at least 1")
            study = load_study(a.study)
            _check_folder(a.db)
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
    except BrokenPipeError:          # `rank | head`
        sys.stderr.close()
        return 0
    except OSError as e:
        print(f"roughride network: {getattr(e, 'filename', '') or ''}: {e.strerror or e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
