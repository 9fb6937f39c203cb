# %% [markdown]
# # The truck's seat σ against speed, from Python
#
# A notebook in the percent format (Jupyter with jupytext, VS Code, Spyder
# open it as cells; `python3 docs/python_example.py` runs it top to bottom).
# It reproduces the figure of the 9-DOF truck-with-trailer study that `spectral` was built for: the
# standard deviation of the seat's vertical acceleration of the truck with a
# drawbar trailer (`truck-trailer-9dof`) against speed on an ISO 8608 class-B
# road (the two-slope `powerlaw:class=B`), empty and laden, from the
# frequency-domain analysis, with time-domain runs over generated class-B
# roads as a check. The CLI equivalent of the lines is
#
#     roughride spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 30,40,...,110 \
#         --case empty:cargo_tractor=0,cargo_trailer=0 --case full:cargo_tractor=12400,cargo_trailer=12400
#
# Run from the build tree: `PYTHONPATH=build/python /usr/bin/python3 docs/python_example.py`.
# With matplotlib the figure is saved as docs/figures/python-truck-seat-sigma.png.

# %%
import pathlib

import numpy as np

import roughride

speeds = np.arange(30, 111, 5)  # km/h
cases = {"empty": {"cargo_tractor": 0, "cargo_trailer": 0},
         "full": {"cargo_tractor": 12400, "cargo_trailer": 12400}}

# %% [markdown]
# ## Frequency domain: one call per load case, all speeds at once

# %%
sigma, aw = {}, {}
for label, cargo in cases.items():
    truck = roughride.load_model("truck-trailer-9dof", set=cargo)
    runs = roughride.spectral(truck, "powerlaw:class=B", speed=list(speeds), channels="seat.az", points=1000)
    sigma[label] = np.array([r["channels"]["seat.az"]["rms"] for r in runs])
    aw[label] = np.array([r["channels"]["seat.az"]["aw"] for r in runs])

print(f"{'km/h':>6} " + " ".join(f"{'σ ' + k:>10} {'a_w ' + k:>10}" for k in cases))
for i, v in enumerate(speeds):
    print(f"{v:>6.0f} " + " ".join(f"{sigma[k][i]:>10.4f} {aw[k][i]:>10.4f}" for k in cases))

# %% [markdown]
# ## Time domain: the same σ from simulations over generated roads
#
# A few speeds; the road is the same two-slope PSD generated once per run
# (1 km, a fixed seed). Its σ scatters around the spectral line by the
# realisation's few per cent.

# %%
check_speeds = [40, 70, 100]
simulated = {}
for label, cargo in cases.items():
    truck = roughride.load_model("truck-trailer-9dof", set=cargo)
    runs = roughride.simulate(truck, road="powerlaw:class=B", length=1000, seed=1, speed=check_speeds,
                              channels="seat.az")
    # r["seat.az"] is the seat's acceleration, a numpy array over r.t.
    simulated[label] = [float(np.std(r["seat.az"][r.t > 2.0])) for r in runs]
    for v, s in zip(check_speeds, simulated[label]):
        print(f"{label} {v} km/h: σ simulated {s:.4f} m/s², spectral {np.interp(v, speeds, sigma[label]):.4f} m/s²")

# %% [markdown]
# ## The figure (saved when matplotlib is installed)

# %%
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib not installed: no figure")

if plt is not None:
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, colour in zip(cases, ("tab:blue", "tab:red")):
        ax.plot(speeds, sigma[label], color=colour, label=f"σ seat.az, {label} (spectral)")
        ax.plot(speeds, aw[label], color=colour, linestyle="--", label=f"a_w (Wk), {label}")
        ax.plot(check_speeds, simulated[label], "o", color=colour, label=f"σ simulated, {label}")
    ax.set_xlabel("speed, km/h")
    ax.set_ylabel("seat vertical acceleration, m/s²")
    ax.set_title("truck-trailer-9dof on an ISO 8608 class-B road")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    here = pathlib.Path(__file__).resolve().parent if "__file__" in globals() else pathlib.Path("docs")
    out = here / "figures" / "python-truck-seat-sigma.png"
    out.parent.mkdir(exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
