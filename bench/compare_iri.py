#!/usr/bin/env python3
"""A 5 M-sample road profile's IRI: `roughride road iri` (the IRI alone, the
file streamed through a parallel parse) and `roughride road analyze` (IRI,
ISO 8608 class, statistics) against the vectorised Python way.

The reference reads the CSV with pandas.read_csv (numpy.loadtxt where pandas
is not installed, as on Debian without python3-pandas: the script says which
ran), applies ASTM E1926's 250 mm moving average, runs the golden car as one
scipy.signal.lfilter (its transfer function from elevation to suspension
rate, discretised with a first-order hold: the profile is linear between
samples), and classifies the profile by ISO 8608 from a Welch PSD (Gd(n0) of
w = 2 fitted over 0.011–2.83 cycles/m). Both run as separate processes under
/usr/bin/time: wall time and peak memory side by side, and the IRI of both
(they must agree). Usage: compare_iri.py path/to/roughride [LENGTH_M]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

V = 80 / 3.6  # m/s, the golden car's speed


def reference(path, classify=True):
    import numpy as np
    from scipy import signal

    started = time.perf_counter()
    try:
        import pandas as pd

        reader = "pandas.read_csv"
        table = pd.read_csv(path)
        x, z = table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy()
    except ImportError:
        reader = "numpy.loadtxt"  # pandas is not installed
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        x, z = data[:, 0], data[:, 1]
    read_s = time.perf_counter() - started
    dx = (x[-1] - x[0]) / (len(x) - 1)
    # ASTM E1926: 250 mm moving average (dx < 0.25 m).
    k = max(1, int(round(0.25 / dx)))
    zs = np.convolve(z, np.ones(k) / k, mode="valid") if k > 1 else z
    # Golden car, states (z_s, z_s', z_u, z_u'), input the road elevation, output z_s' - z_u'.
    k1, k2, c, mu = 653.0, 63.3, 6.0, 0.15
    a = np.array([[0, 1, 0, 0], [-k2, -c, k2, c], [0, 0, 0, 1], [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    b = np.array([[0], [0], [0], [k1 / mu]])
    cmat = np.array([[0, 1, 0, -1]])
    num, den = signal.ss2tf(a, b, cmat, np.zeros((1, 1)))
    numd, dend, _ = signal.cont2discrete((num, den), dx / V, method="foh")
    rate = signal.lfilter(np.ravel(numd), dend, zs - zs[0])
    iri = 1000 * np.mean(np.abs(rate)) / V  # m/km: (1/L)∫|z_s' - z_u'| dt
    if not classify:
        print(json.dumps({"reader": reader, "read_s": read_s, "total_s": time.perf_counter() - started,
                          "iri": float(iri)}))
        return
    # ISO 8608: Welch displacement PSD of the detrended profile, Gd(n0) for w = 2.
    trend = np.polyfit(x, z, 1)
    n, gd = signal.welch(z - np.polyval(trend, x), fs=1 / dx, nperseg=int(2 ** np.ceil(np.log2(100 / dx))))
    band = (n >= 0.011) & (n <= 2.83)
    gd_n0 = float(np.exp(np.mean(np.log(gd[band] * (n[band] / 0.1) ** 2))))
    classes = "ABCDEFGH"
    bounds = [32e-6 * 4 ** i for i in range(8)]
    cls = next((classes[i] for i, hi in enumerate(bounds) if gd_n0 < hi), "H")
    total_s = time.perf_counter() - started
    print(json.dumps({"reader": reader, "read_s": read_s, "total_s": total_s, "iri": float(iri), "gd_n0": gd_n0,
                      "class": cls}))


def timed(cmd):
    out = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M", *cmd], capture_output=True, text=True, check=True)
    line = [l for l in out.stderr.splitlines() if l.startswith("TIME ")][-1].split()
    return out.stdout, float(line[1]), int(line[2]) / 1024  # stdout, wall s, peak MB


def main():
    if len(sys.argv) > 2 and sys.argv[1] in ("--reference", "--reference-iri"):
        reference(sys.argv[2], classify=sys.argv[1] == "--reference")
        return
    exe = sys.argv[1] if len(sys.argv) > 1 else "build/roughride"
    length = float(sys.argv[2]) if len(sys.argv) > 2 else 250_000.0
    tmp = tempfile.mkdtemp(prefix="rr-iri-")
    path = os.path.join(tmp, "road.csv")
    subprocess.run([exe, "road", "generate", "--psd", "iso8608:C", "--length", str(length), "--dx", "0.05",
                    "--seed", "1", "-o", path], check=True, capture_output=True)
    samples = int(length / 0.05) + 1
    size = os.path.getsize(path) / 1e6
    out, rr_s, rr_mb = timed([exe, "road", "analyze", path, "--json"])
    rr = json.loads(out)
    track = rr["tracks"]["z"]
    out, iri_s, iri_mb = timed([exe, "road", "iri", path, "--json"])
    iri_only = json.loads(out)["tracks"]["z"]["iri"]
    ref_out, ref_s, ref_mb = timed([sys.executable, os.path.abspath(__file__), "--reference", path])
    ref = json.loads(ref_out)
    iri_ref_out, iri_ref_s, iri_ref_mb = timed([sys.executable, os.path.abspath(__file__), "--reference-iri", path])
    iri_ref = json.loads(iri_ref_out)
    print(f"{samples / 1e6:.0f} M samples, {size:.0f} MB CSV")
    print(f"{'':<40}{'wall s':>9}{'peak MB':>9}{'IRI m/km':>10}{'class':>7}")
    print(f"{'roughride road iri':<40}{iri_s:>9.2f}{iri_mb:>9.0f}{iri_only:>10.4f}{'':>7}")
    print(f"{'roughride road analyze':<40}{rr_s:>9.2f}{rr_mb:>9.0f}{track['iri']:>10.4f}"
          f"{track['iso8608']['class']:>7}")
    print(f"{iri_ref['reader'] + ' + scipy lfilter, IRI only':<40}{iri_ref_s:>9.2f}{iri_ref_mb:>9.0f}"
          f"{iri_ref['iri']:>10.4f}{'':>7}")
    print(f"{ref['reader'] + ' + lfilter + Welch class':<40}{ref_s:>9.2f}{ref_mb:>9.0f}{ref['iri']:>10.4f}{ref['class']:>7}")
    print(f"IRI alone: speed-up {iri_ref_s / iri_s:.1f}x (target >= 5x against pandas + lfilter); the full "
          f"analysis against IRI + class: {ref_s / rr_s:.1f}x; reading alone took the reference {ref['read_s']:.2f} s"
          + ("" if ref["reader"].startswith("pandas") else " (pandas is not installed: numpy.loadtxt read the file)")
          + f"; IRI difference {100 * (ref['iri'] - track['iri']) / track['iri']:+.3f} %, road iri against road "
          f"analyze {abs(iri_only - track['iri']) / track['iri']:.1e} (relative)")
    os.unlink(path)
    os.rmdir(tmp)


if __name__ == "__main__":
    main()
