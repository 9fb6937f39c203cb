"""Draws the figures of docs/figures.md with roughride.plot (fixed seeds).

    PYTHONPATH=build/python /usr/bin/python3 docs/figures/make_figures.py [NAME ...]

writes docs/figures/NAME.png for each figure (all of them without NAME):
time, profile-psd, psd, third-octave, frf, densities, speed, segments,
coherence, modes. A figure whose binding this roughride lacks is skipped with
a message.
"""

import os
import sys

import roughride
import roughride.plot as rp

HERE = os.path.dirname(os.path.abspath(__file__))
TRUCK = "truck-trailer-9dof"


def time():
    m = roughride.load_model(TRUCK)
    road = roughride.generate("iso8608:C", length=200, seed=1)
    r = roughride.simulate(m, road, 70, channels=["seat.az", "susp1.travel", "tire1.force"])
    return rp.time_history(r, road=road, title="truck-trailer-9dof at 70 km/h over 200 m of ISO 8608 class C")


def profile_psd():
    road = roughride.generate("iso8608:C", length=1000, seed=1)
    return rp.profile_psd(road, title="1 km of generated class C road against the ISO 8608 classes")


def psd():
    m = roughride.load_model(TRUCK)
    runs = roughride.spectral(m, "powerlaw:class=B", [40, 70, 100], points=1000, band="0.3:40")
    return rp.acceleration_psd(runs, ["seat.az"], title="truck seat, two-slope class B road: PSD against speed")


def third_octave():
    m = roughride.load_model(TRUCK)
    s = roughride.spectral(m, "powerlaw:class=B", 70, points=2000)
    return rp.third_octave(s, "seat.az", exposures=(1, 8),
                           title="truck seat at 70 km/h, class B: one-third octaves against ISO 2631 (1978)")


def frf():
    m = roughride.load_model(TRUCK)
    curves = {f"seat.az, road at {v} km/h": roughride.frf(m, "seat.az", "road", v, band="0.3:30", points=800)
              for v in (40, 100)}
    curves["seat.az, front tyre alone"] = roughride.frf(m, "seat.az", "tire1", band="0.3:30", points=800)
    return rp.frf(curves, title="truck seat acceleration per metre of road (wheelbase filtering)")


def densities():
    m = roughride.load_model("quarter-car")
    road = roughride.generate("iso8608:C", length=600, seed=2)
    runs = roughride.simulate(m, road, [40, 70, 100], channels=["body.az"])
    return rp.densities({f"{r.speed_kmh:g} km/h": r["body.az"] for r in runs}, bins=60,
                        xlabel="body acceleration body.az (m/s²)",
                        title="quarter car over class C: densities on shared bins")


def speed():
    m = roughride.load_model(TRUCK)
    s = roughride.sweep(m, "iso8608:C", 60, speeds=(30, 40, 50, 70, 80, 90), length=1000, seed=1)
    return rp.rms_vs_speed(s, ("aw_z", "dlc", "energy_per_km_J"),
                           title="truck-trailer-9dof over 1 km of class C: headline figures against speed")


def segments():
    m = roughride.load_model("quarter-car")
    road = roughride.generate("iso8608:B", length=3000, seed=5,
                              add=["pothole:at=1250,depth=0.05,length=1.5", "bump:at=2300,height=0.08,length=3.7"])
    rep = roughride.impact(m, road, 60, segment=200)
    return rp.impact_segments(rep, title="quarter car at 60 km/h, class B with a pothole and a bump: per 200 m")


def coherence():
    road = roughride.generate("iso8608:C", length=2000, seed=3, tracks=2, coherence="paper-fit")
    return rp.coherence(road, "paper-fit", segment=2048,
                        title="two tracks generated with the paper-fit coherence (Welch, 102 m segments)")


def modes():
    return rp.mode_shapes(roughride.load_model(TRUCK), count=6)


FIGURES = {"time": time, "profile-psd": profile_psd, "psd": psd, "third-octave": third_octave, "frf": frf,
           "densities": densities, "speed": speed, "segments": segments, "coherence": coherence, "modes": modes}


def main(names):
    import matplotlib
    matplotlib.use("Agg")
    for name in names or FIGURES:
        try:
            fig = FIGURES[name]()
        except (AttributeError, NotImplementedError) as e:   # a binding this build lacks
            print(f"skipped {name}: {e}", file=sys.stderr)
            continue
        path = os.path.join(HERE, f"{name}.png")
        rp.save(fig, path, dpi=100)
        print(f"wrote {path} ({os.path.getsize(path) // 1024} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
