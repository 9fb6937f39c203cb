"""Network benchmark: KM of generated sections (100 m to 2 km,
ISO 8608 classes B/C/D, 5 cm) × 3 vehicles through `roughride.network` on a
LocalCluster, against the CLI run section by section in a shell loop (timed
on the first --loop-sections sections and extrapolated per km).

Reports the wall time, the throughput (km × vehicles per second, per core),
the summed task time, and the peak memory of the client and of the largest
worker (results stream to SQLite: neither holds the network).

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_network.py --build build [--km 1000] [--workers N]
"""

from __future__ import annotations

import argparse
import os
import random
import resource
import shlex
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time

FLEET = [("car", "golden-car", 90, 0.7), ("van", "quarter-car", 80, 0.2), ("truck", "truck-trailer-9dof", 70, 0.1)]


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def make_network(folder: str, km: float, seed: int) -> list[tuple[str, float]]:
    import roughride

    rng = random.Random(seed)
    sections, total, i = [], 0.0, 0
    os.makedirs(os.path.join(folder, "profiles"))
    while total < km * 1000:
        length = float(rng.randint(100, 2000))
        path = os.path.join("profiles", f"s{i:05d}.csv")
        roughride.generate(["iso8608:B", "iso8608:C", "iso8608:D"][i % 3], length=length,
                           seed=seed * 100000 + i).write(os.path.join(folder, path))
        sections.append((path, length))
        total += length
        i += 1
    with open(os.path.join(folder, "sections.csv"), "w") as f:
        f.write("id,profile,length_m\n")
        f.writelines(f"s{j:05d},{p},{length:g}\n" for j, (p, length) in enumerate(sections))
    with open(os.path.join(folder, "study.yaml"), "w") as f:
        f.write("sections: sections.csv\nfleet:\n")
        f.writelines(f"  - {{name: {n}, model: {m}, speed: {s}, share: {sh}}}\n" for n, m, s, sh in FLEET)
        f.write("segment: 100\n")
    return sections


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default="build")
    p.add_argument("--km", type=float, default=1000.0)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--loop-sections", type=int, default=15, help="sections the CLI loop is timed on")
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import distributed

    import roughride.network as rn

    folder = tempfile.mkdtemp(prefix="rr-network-bench-")
    try:
        t0 = time.perf_counter()
        sections = make_network(folder, a.km, a.seed)
        km = sum(length for _, length in sections) / 1000
        print(f"network: {len(sections)} sections, {km:.1f} km, {len(FLEET)} vehicles "
              f"({', '.join(m for _, m, _, _ in FLEET)}); generated and written in {time.perf_counter() - t0:.1f} s")

        db = os.path.join(folder, "out.sqlite")
        with rn.local_cluster(a.workers) as cluster, distributed.Client(cluster) as client:
            t0 = time.perf_counter()
            counts = rn.run(os.path.join(folder, "study.yaml"), db, client=client)
            wall = time.perf_counter() - t0
            workers_mb = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
        con = sqlite3.connect(db)
        task_s, = con.execute("SELECT sum(elapsed_s) FROM results").fetchone()
        con.close()
        vkm = km * len(FLEET)
        print(f"dask, {a.workers} workers × 1 thread: {counts['ok']} ok, {counts['failed']} failed, "
              f"{wall:.1f} s wall, {vkm / wall:.1f} vehicle-km/s, {vkm / wall / a.workers:.1f} vehicle-km/s per core; "
              f"tasks' own time {task_s:.1f} s ({task_s / vkm * 1000:.1f} ms per vehicle-km)")
        print(f"peak RSS: client {_peak_rss_mb():.0f} MB, largest worker {max(workers_mb.values()):.0f} MB")

        subset = sections[:a.loop_sections]
        sub_km = sum(length for _, length in subset) / 1000
        cli = os.path.abspath(os.path.join(a.build, "roughride"))
        lines = [f"for f in {' '.join(shlex.quote(p) for p, _ in subset)}; do"]
        lines += [f"  {shlex.quote(cli)} impact {m} --road \"$f\" --speed {s} --segment 100 --quiet --json "
                  f"> /dev/null || exit 1" for _, m, s, _ in FLEET]
        lines.append("done")
        t0 = time.perf_counter()
        subprocess.run(["bash", "-c", "\n".join(lines)], cwd=folder, check=True)
        loop = time.perf_counter() - t0
        per_km = loop / sub_km
        print(f"CLI shell loop on {len(subset)} sections ({sub_km:.1f} km × {len(FLEET)} vehicles): {loop:.1f} s "
              f"wall, {sub_km * len(FLEET) / loop:.1f} vehicle-km/s; extrapolated to {km:.0f} km: {per_km * km:.0f} s "
              f"(dask is {per_km * km / wall:.2f}× faster in wall time)")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
