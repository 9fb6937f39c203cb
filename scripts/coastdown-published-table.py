#!/usr/bin/env python3
"""tests/data/coastdown/published_means.csv: cone times that reproduce the
published per-run E_kg of the tractor-semitrailer study (only E_kg and the
mean speeds are published, not the raw times). Written by
    scripts/coastdown-published-table.py > tests/data/coastdown/published_means.csv

Per run: v_i is the section and direction's published mean initial speed,
v_f = sqrt(v_i^2 - 2 E_kg); the vehicle decelerates at a constant rate a over
the whole section, chosen so that the mean speeds over the 10 m cone pairs
are v_i and v_f exactly. With a constant a the mean speed over a pair is
(entry + exit)/2 and entry - exit = a L / mean, so the first pair is entered
at u0 = v_i + a L/(2 v_i); the last pair's entry speed v_f + a L/(2 v_f) must
equal sqrt(u0^2 - 2 a (L + S)), a quadratic in a whose small root is
a = 2E/((L+S) + sqrt((L+S)^2 - 2 c E)), c = L^2/4 (1/v_i^2 - 1/v_f^2).
Times from the first entry cone (t1 = 0) are t(x) = 2x/(u0 + sqrt(u0^2 - 2ax))
at x = L, L+S, 2L+S, written to 1 microsecond.
"""
import math

L = 10.0
SECTIONS = {"East": 714.0, "West": 518.0}
# (section, direction) -> (published mean initial speed km/h, per-run E_kg J/kg)
PUBLISHED = [
    ("East", "going", 75.5, [75.4, 73.7, 72.5, 72.1, 69.4]),
    ("East", "returning", 77.7, [100.9, 98.3, 100.8, 101.1, 98.1]),
    ("West", "going", 77.6, [65.0, 65.5, 64.5, 62.6, 63.8]),
    ("West", "returning", 77.2, [61.4, 61.0, 59.4, 58.8, 57.6]),
]


def times(v_i, e_kg, section):
    v_f = math.sqrt(v_i * v_i - 2 * e_kg)
    c = L * L / 4 * (1 / v_i**2 - 1 / v_f**2)
    a = 2 * e_kg / ((L + section) + math.sqrt((L + section) ** 2 - 2 * c * e_kg))
    u0 = v_i + a * L / (2 * v_i)
    at = lambda x: 2 * x / (u0 + math.sqrt(u0 * u0 - 2 * a * x))
    return [0.0, at(L), at(L + section), at(2 * L + section)]


print(__doc__.strip().replace("\n", "\n# ").join(["# ", ""]).replace("# \n", "#\n"))
print("# section_length_m runs from the first pair's exit cone to the last pair's entry cone.")
print("# Rounding every time to 1 us moves E_kg by at most (v_i^3 + v_f^3) 1e-6 s / L, 0.0015 J/kg.")
print("# Published E_kg (J/kg) per run is in the comment at the end of each row.")
print("section,direction,run,t1,t2,t3,t4,pair_length_m,section_length_m")
for section, direction, kmh, runs in PUBLISHED:
    for k, e in enumerate(runs, 1):
        t = times(kmh / 3.6, e, SECTIONS[section])
        print(f"{section},{direction},{k}," + ",".join(f"{x:.6f}" for x in t) + f",{L:g},{SECTIONS[section]:g}  # E_kg {e}")
