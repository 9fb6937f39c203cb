#!/usr/bin/env python3
"""roughride against scipy's solve_ivp (RK45) on the same equations.

The 9-DOF truck over 1 km of ISO 8608 class B road at 90 km/h, 1 kHz output.
roughride exports its compiled equations (`model check --json --matrices`);
this script integrates exactly those equations with scipy's RK45 at the same
tolerances (rtol 1e-3, atol 1e-6) and the same step limit (one road sample
interval), on the same road file, and compares the seat-acceleration r.m.s.
and the wall time. Usage: compare_scipy.py path/to/roughride
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

MODEL = "truck-trailer-9dof"
SPEED = 90 / 3.6
RATE = 1000.0


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else "build/roughride"
    tmp = tempfile.mkdtemp(prefix="rr-scipy-")
    road_file = os.path.join(tmp, "road.csv")
    run([exe, "road", "generate", "--psd", "iso8608:B", "--length", "1000", "--dx", "0.05", "--seed", "1",
         "-o", road_file])
    data = np.loadtxt(road_file, delimiter=",", comments="#", skiprows=1)
    x_road, z_road = data[:, 0] - data[0, 0], data[:, 1]
    dx = x_road[1] - x_road[0]

    info = json.loads(run([exe, "model", "check", MODEL, "--json", "--matrices"]))
    mx = info["matrices"]
    M = np.array(mx["mass"])
    Minv = np.linalg.inv(M)
    qg = np.array(mx["gravity_force"])
    E = np.array(mx["element_rows"])
    ke = np.array([e["stiffness"] for e in mx["elements"]])
    ce = np.array([e["damping"] for e in mx["elements"]])
    pe = np.array([e["preload"] for e in mx["elements"]])
    T = np.array(mx["tire_rows"])
    kt = np.array([t["stiffness"] for t in mx["tires"]])
    ct = np.array([t["damping"] for t in mx["tires"]])
    offset = np.array([t["offset"] for t in mx["tires"]])
    seat = next(c for c in mx["channels"] if c["name"] == "seat.az")
    seat_row = np.array(mx["kinematic_rows"][seat["index"]])
    n = M.shape[0]
    slopes = np.diff(z_road) / dx

    def road(s):
        z = np.interp(s, x_road, z_road)
        i = np.clip((s / dx).astype(int), 0, len(slopes) - 1)
        slope = np.where((s <= 0) | (s >= x_road[-1]), 0.0, slopes[i])
        return z, slope * SPEED

    def accel(t, y):
        z, zd = y[:n], y[n:2 * n]
        s = y[2 * n] - offset
        r, rd = road(s)
        f = pe + ke * (E @ z) + ce * (E @ zd)
        h, hd = T @ z - r, T @ zd - rd
        load = np.maximum(0.0, -(kt * h + ct * hd))
        return Minv @ (qg - E.T @ f + T.T @ load)

    def rhs(t, y):
        return np.concatenate([y[n:2 * n], accel(t, y), [SPEED]])

    # Static equilibrium on the start of the road (linear model: one solve).
    K = E.T @ np.diag(ke) @ E + T.T @ np.diag(kt) @ T
    r0, _ = road(-offset)
    z0 = np.linalg.solve(K, qg - E.T @ pe + T.T @ (kt * r0))
    y0 = np.concatenate([z0, np.zeros(n), [0.0]])
    duration = x_road[-1] / SPEED
    t_eval = np.arange(0, int(duration * RATE) + 1) / RATE

    started = time.perf_counter()
    sol = solve_ivp(rhs, (0, duration), y0, method="RK45", rtol=1e-3, atol=1e-6, max_step=dx / SPEED,
                    t_eval=t_eval)
    scipy_s = time.perf_counter() - started
    seat_acc = np.array([seat_row @ accel(t, sol.y[:, k]) for k, t in enumerate(sol.t)])
    scipy_rms = float(np.sqrt(np.mean(seat_acc ** 2)))

    print(f"{'solver':<22}{'wall s':>10}{'real-time x':>14}{'seat.az rms':>14}{'vs scipy':>10}")
    print(f"{'scipy RK45':<22}{scipy_s:>10.3f}{duration / scipy_s:>14.1f}{scipy_rms:>14.5f}{'':>10}")
    results = {"scipy_rk45": {"wall_s": scipy_s, "seat_az_rms": scipy_rms, "steps": int(sol.nfev / 6)}}
    for solver in ("auto", "exact", "dopri5", "rk4", "implicit"):
        started = time.perf_counter()
        out = json.loads(run([exe, "simulate", MODEL, "--road", road_file, "--speed", "90", "--solver", solver,
                              "--json"]))
        process_s = time.perf_counter() - started
        wall = out["compute_time_s"]
        rms = out["channels"]["seat.az"]["rms"]
        diff = 100 * (rms - scipy_rms) / scipy_rms
        print(f"{'roughride ' + solver:<22}{wall:>10.4f}{duration / wall:>14.1f}{rms:>14.5f}{diff:>9.2f}%")
        results[solver] = {"wall_s": wall, "process_s": process_s, "seat_az_rms": rms,
                           "speedup_vs_scipy": scipy_s / wall, "process_speedup_vs_scipy": scipy_s / process_s,
                           "rms_diff_percent": diff, "ran": out["solver"]}
    print(f"dopri5 speed-up over scipy RK45: {results['dopri5']['speedup_vs_scipy']:.0f}x "
          f"(target >= 50x), seat r.m.s. difference {results['dopri5']['rms_diff_percent']:.2f} % (target < 3 %)")
    a = results["auto"]
    print(f"auto ({a['ran']}): {a['speedup_vs_scipy']:.0f}x scipy in process, {a['process_speedup_vs_scipy']:.0f}x as a "
          f"whole process ({a['process_s'] * 1e3:.0f} ms; target >= 1000x), {duration / a['wall_s']:.0f}x real time "
          f"in process (target >= 10^4)")
    with open(os.path.join(tmp, "results.json"), "w") as f:
        json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
