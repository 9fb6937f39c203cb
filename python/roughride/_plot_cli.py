"""``python -m roughride.plot``: roughride's figures from the CLI's output files.

The command line of :mod:`roughride.plot` (the C++ ``roughride plot`` verb
forwards its options here unchanged). Bad input prints a message naming the
file on stderr and returns 2, writing nothing; a missing matplotlib returns 1.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from typing import Optional, Sequence

import numpy as np

import roughride

from ._plot_base import SUFFIX_UNITS, save, unit_text
from ._plot_figures import coherence, frf, impact_segments, profile_psd, rms_vs_speed
from ._plot_impact import seat_psds, seat_third_octaves, tire_load_distribution, worst_segment
from ._plot_modes import mode_shapes
from ._plot_signals import acceleration_psd, densities, third_octave, time_history
from ._plot_sweep import channel_rms_vs_speed, sweep_figures, sweep_groups

KINDS = ("time", "psd", "third-octave", "density", "frf", "speed", "segments", "profile-psd", "coherence",
         "modes", "sweep", "rms-speed", "seat-octaves", "seat-psd", "tire-loads", "worst-segment", "road-psd")
IMPACT_KINDS = ("seat-octaves", "seat-psd", "tire-loads", "worst-segment", "road-psd")
SERIES_KINDS = ("time", "psd", "third-octave", "density")
PROFILE_SUFFIXES = (".erd", ".crg", ".txt", ".dat")

EPILOG = """\
kinds and their INPUT:
  time          a `roughride simulate -o` CSV (t,x,<channels>); --road ROAD [--length --seed] adds the road panel
  psd           time-series CSV(s): Welch PSD of --channels (default: the accelerations); or the PSD CSV
                `roughride spectral -o` writes (f, CHANNEL[@RUN]...)
  third-octave  a time-series CSV or a `spectral -o` PSD CSV: one-third-octave r.m.s. of one channel against
                the ISO 2631 (1978) boundaries for --exposure hours (default 1,8)
  density       time-series CSV(s): probability densities of --channels on shared bins (--bins, --range LO:HI)
  frf           the CSV `roughride frf -o` writes (f,magnitude,phase_deg; --model M --channels C for the
                unit) or `frf --json` output; several overlay
  speed         a `roughride sweep --json` file: --figures (default aw_z) against speed
  sweep         a `roughride sweep --json` file: every figure the cases change (or --figures) against what was
                swept: --by speed|road|seed|PARAMETER (default: the first the sweep has)
  rms-speed     a `roughride simulate --speed A,B,… [--measured SPEED:FILE] --json` file: each channel's r.m.s.
                against speed (--channels), the measured runs as markers
  seat-octaves, seat-psd, tire-loads, worst-segment, road-psd
                a `roughride impact --json --distributions` file: the seat's one-third octaves per axis against
                ISO 2631 (1978) (--exposure), its PSDs, the tyre loads per axle, the worst segment, the road's PSD
  segments      a `roughride impact --json` file: --figures (default iri,aw,dlc,road_damage_factor,
                energy_per_km_J) per segment
  profile-psd   a road profile (.csv, .erd, .crg, .txt/.dat), a generator spec with --length/--seed, or the
                PSD CSV `roughride road analyze -o` writes (n,gd)
  coherence     a two-track profile (--target SPEC), or the CSV `roughride road coherence -o` writes
  modes         a model name or model file: --count mode shapes in --views (default side,front,top)
Several time-series CSVs overlay on time, psd and third-octave (one colour per channel, a line style per
file); --labels names them (default: what differs between the file names).
Without --kind the kind is inferred where the input says it (sweep/impact/frf JSON, the coherence and
FRF CSVs, profile files, models); a time-series CSV needs --kind. Output: .png or .svg from -o's suffix.
Exit status: 0 written, 2 bad input or options (nothing written), 1 matplotlib (or a binding) missing.
"""


class Failure(Exception):
    """A message for stderr: exit status 2."""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=os.environ.get("ROUGHRIDE_PLOT_PROG", "python -m roughride.plot"),
        description="Draw a figure of roughride results (docs/figures.md).",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="input file(s), or a model for --kind modes")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="figure to write: .png or .svg")
    p.add_argument("--kind", choices=KINDS, help="the figure (inferred when the input says it)")
    p.add_argument("--channels", metavar="A,B", help="channels of a CSV (profile-psd: the tracks)")
    p.add_argument("--title", help="figure title")
    p.add_argument("--road", metavar="ROAD", help="time: the road of the run (profile file or generator spec)")
    p.add_argument("--seed", type=int, default=1, help="seed of a generated --road / profile spec (default 1)")
    p.add_argument("--length", type=float, default=0.0, metavar="M", help="length of a generated road, m")
    p.add_argument("--exposure", default="1,8", metavar="H[,H2]",
                   help="third-octave: exposure times in hours (1/60 to 24; '90min', '8h' read too)")
    p.add_argument("--bins", type=int, default=50, help="density: number of shared bins (default 50)")
    p.add_argument("--range", metavar="LO:HI", help="density: the bins' range")
    p.add_argument("--target", metavar="SPEC", help="coherence: the model's coherence beside the estimate")
    p.add_argument("--model", metavar="MODEL", help="model of a CSV's channels (their units)")
    p.add_argument("--count", type=int, default=6, help="modes: how many (default 6)")
    p.add_argument("--dpi", type=int, default=100, help="PNG resolution (default 100)")
    p.add_argument("--figures", metavar="A,B", help="speed, segments, sweep: the figures or measures to draw")
    p.add_argument("--labels", metavar="A,B", help="the legend's name of each input (time, psd, third-octave, density)")
    p.add_argument("--xlim", "--band", dest="xlim", metavar="LO:HI",
                   help="the horizontal axis' range (psd: the frequency band, Hz; time: s)")
    p.add_argument("--xscale", choices=("log", "linear"), help="psd: the frequency axis (default log)")
    p.add_argument("--yscale", choices=("log", "linear"), help="psd: the PSD axis (default log)")
    p.add_argument("--by", metavar="WHAT", help="sweep: speed, road, seed or a parameter's name")
    p.add_argument("--views", default="side,front,top", metavar="A,B", help="modes: the views (side, front, top)")
    return p


# ----------------------------------------------------------------------------- reading

def _context(path: str, e: BaseException) -> str:
    if isinstance(e, roughride.InputError):
        text = str(e)
        if not e.file:          # an option's value (its field), not the file's content
            return text
        return text if e.file in text else f"{path}: {text}"
    text = str(e) if not isinstance(e, KeyError) else f"no {e.args[0]!r}"
    return text if text.startswith(path + ":") else f"{path}: {text}"


def read_csv(path: str) -> tuple[list[str], np.ndarray]:
    """A CSV with a header line ('#' comments before it skipped): (names, rows × columns)."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise Failure(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    head = next((i for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")), None)
    if head is None:
        raise Failure(f"{path}: empty file (no header line)")
    names = [s.strip() for s in lines[head].split(",")]
    if any(not n for n in names) or len(set(names)) != len(names):
        raise Failure(f"{path}:{head + 1}: bad header {lines[head]!r} (comma-separated unique column names)")
    try:
        float(names[0])
        raise Failure(f"{path}:{head + 1}: no header line (the first line holds numbers)")
    except ValueError:
        pass
    try:
        data = np.loadtxt(path, delimiter=",", comments="#", skiprows=head + 1, ndmin=2, encoding="utf-8")
    except ValueError:
        data = None
    if data is None or data.shape[1] != len(names):
        for i in range(head + 1, len(lines)):      # find the bad line for the message
            ln = lines[i].split("#", 1)[0].strip()
            if not ln:
                continue
            cells = ln.split(",")
            if len(cells) != len(names):
                raise Failure(f"{path}:{i + 1}: {len(cells)} fields, the header has {len(names)}")
            for name, c in zip(names, cells):
                try:
                    float(c)
                except ValueError:
                    raise Failure(f"{path}:{i + 1}: field {name}: not a number: {c.strip()!r}") from None
        raise Failure(f"{path}: malformed CSV")
    if data.shape[0] == 0:
        raise Failure(f"{path}: no data rows")
    return names, data


def _read_json(path: str):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise Failure(f"{path}: cannot read: {e.strerror or e}") from None
    except (ValueError, UnicodeDecodeError) as e:
        where = f":{e.lineno}" if isinstance(e, json.JSONDecodeError) else ""
        raise Failure(f"{path}{where}: not JSON: {getattr(e, 'msg', e)}") from None


def _is_json(path: str) -> bool:
    if path.lower().endswith(".json"):
        return True
    try:
        with open(path, "rb") as f:
            return f.read(64).lstrip()[:1] in (b"{", b"[")
    except OSError:
        return False


def _header(path: str) -> list[str]:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for ln in f:
                if ln.strip() and not ln.lstrip().startswith("#"):
                    return [s.strip() for s in ln.split(",")]
    except OSError as e:
        raise Failure(f"{path}: cannot read: {e.strerror or e}") from None
    return []


def infer_kind(path: str) -> str:
    """The figure an input file implies; Failure naming the candidates otherwise."""
    if not os.path.exists(path):
        if path in roughride.models():
            return "modes"
        if ":" in path:
            return "profile-psd"
        raise Failure(f"{path}: no such file")
    low = path.lower()
    if low.endswith((".yaml", ".yml")):
        return "modes"
    if _is_json(path):
        d = _read_json(path)
        if isinstance(d, dict):
            if "results" in d:
                first = (d["results"] or [{}])[0]
                return "sweep" if "figures" in first else "rms-speed"
            if "segments" in d:
                return "segments"
            if "magnitude" in d and "frequency_hz" in d:
                return "frf"
            if "n" in d and "coherence" in d:
                return "coherence"
        raise Failure(f"{path}: a JSON file of no known kind: say --kind speed, segments or frf")
    if low.endswith(PROFILE_SUFFIXES):
        return "profile-psd"
    names = _header(path)
    if names[:2] == ["n", "coherence"]:
        return "coherence"
    if names[:2] == ["n", "gd"]:
        return "profile-psd"
    if names[:3] == ["f", "magnitude", "phase_deg"]:
        return "frf"
    if names[:1] == ["x"] and names[1:] in (["z"], ["left", "right"]):
        return "profile-psd"
    if names[:1] == ["f"]:
        raise Failure(f"{path}: a PSD CSV fits --kind psd or third-octave: say which")
    if names[:1] == ["t"]:
        raise Failure(f"{path}: a time series fits --kind {', '.join(SERIES_KINDS)}: say which")
    raise Failure(f"{path}: cannot tell the figure from the file: say --kind "
                  f"({', '.join(KINDS)})")


class _Series:
    """A time-series CSV (t[,x],<channels>)."""

    def __init__(self, path: str, units: dict):
        self.path = path
        names, data = read_csv(path)
        if names[0] != "t":
            raise Failure(f"{path}:1: the first column is {names[0]!r}, not t (a time series: t,x,<channels>)")
        self.columns = {n: np.ascontiguousarray(data[:, i]) for i, n in enumerate(names)}
        self.channels = [n for n in names if n not in ("t", "x")]
        if not self.channels:
            raise Failure(f"{path}:1: no channel columns beside t and x")
        self.units = {c: units.get(c, SUFFIX_UNITS.get(c.rsplit(".", 1)[-1], "")) for c in self.channels}
        try:
            from ._plot_base import _fs_of
            self.fs = _fs_of(self.columns["t"])
        except ValueError as e:
            raise Failure(f"{path}: {e}") from None

    def pick(self, wanted: list[str], default_acc: bool) -> list[str]:
        for c in wanted:
            if c not in self.columns or c in ("t", "x"):
                raise Failure(f"{self.path}: no channel {c!r} (channels: {', '.join(self.channels)})")
        if wanted:
            return wanted
        if default_acc:
            acc = [c for c in self.channels if self.units.get(c) == "m/s^2"]
            return acc or self.channels
        return self.channels

    def mapping(self, channels: list[str]) -> dict:
        m = {"t": self.columns["t"]}
        if "x" in self.columns:
            m["x"] = self.columns["x"]
        m.update({c: self.columns[c] for c in channels})
        m["units"] = {c: self.units[c] for c in channels}
        return m


def _hours(text: str) -> list[float]:
    out = []
    for part in (s.strip() for s in text.split(",") if s.strip()):
        try:
            if part.endswith("min"):
                out.append(float(part[:-3]) / 60)
            elif part.endswith("h"):
                out.append(float(part[:-1]))
            elif part.endswith("s"):
                out.append(float(part[:-1]) / 3600)
            else:
                out.append(float(part))
        except ValueError:
            raise Failure(f"--exposure: not a time in hours: {part!r}") from None
    if not out:
        raise Failure("--exposure: no exposure time")
    return out


def _input_labels(paths: list, given: Optional[str]) -> list:
    """The legend's name of each input: --labels, else what differs between the file names
    (run-60kmh.csv, run-80kmh.csv: "60kmh", "80kmh")."""
    if given:
        labels = [s.strip() for s in given.split(",")]
        if len(labels) != len(paths):
            raise Failure(f"--labels: {len(labels)} labels for {len(paths)} inputs")
        return labels
    stems = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    if len(set(stems)) < len(stems):
        return [f"input {i + 1}" for i in range(len(paths))]
    # Whole words: the tokens between - _ . and spaces that all names share at either end are left out.
    tokens = [re.split(r"[-_. ]+", s) for s in stems]
    head = 0
    while all(len(t) > head + 1 for t in tokens) and len({t[head] for t in tokens}) == 1:
        head += 1
    tail = 0
    while all(len(t) > head + tail + 1 for t in tokens) and len({t[-1 - tail] for t in tokens}) == 1:
        tail += 1
    return [" ".join(t[head:len(t) - tail]) for t in tokens]


def _range(text: Optional[str], option: str = "--range"):
    if not text:
        return None
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise Failure(f"{option}: {text!r} is not LO:HI") from None
    if not hi > lo:
        raise Failure(f"{option}: {text!r}: HI must exceed LO")
    return lo, hi


def _units(args) -> dict:
    if not args.model:
        return {}
    try:
        return dict(roughride.load_model(args.model).channel_units)
    except roughride.InputError as e:
        raise Failure(_context(args.model, e)) from None


def _load_profile(path: str, args) -> "roughride.Road":
    if os.path.exists(path):
        return roughride.read_profile(path)
    kw = {"seed": args.seed}
    if args.length:
        kw["length"] = args.length
    return roughride.load_road(path, **kw)


# ----------------------------------------------------------------------------- figures

def _spectral_csv(kind: str, inputs: list, wanted: list, args):
    """The PSD CSV `roughride spectral -o` writes: f, then CHANNEL or CHANNEL@RUN columns (unit²/Hz)."""

    if len(inputs) != 1:
        raise Failure(f"--kind {kind} takes one PSD CSV")
    path = inputs[0]
    names, rows = read_csv(path)
    units = _units(args)
    chans = {}
    for i, col in enumerate(names[1:], start=1):
        base = col.split("@", 1)[0]
        chans[col] = {"psd": np.ascontiguousarray(rows[:, i]),
                      "unit": units.get(base, SUFFIX_UNITS.get(base.rsplit(".", 1)[-1], ""))}
    spectrum = {"frequency_hz": np.ascontiguousarray(rows[:, 0]), "channels": chans}
    chosen = []
    for w in wanted:
        match = [c for c in chans if c == w or c.split("@", 1)[0] == w]
        if not match:
            raise Failure(f"{path}: no channel {w!r} (columns: {', '.join(chans)})")
        chosen += match
    if kind == "psd":
        return acceleration_psd(spectrum, chosen or None, title=args.title)
    if not chosen:
        chosen = [c for c in chans if chans[c]["unit"] == "m/s^2"][:1] or list(chans)[:1]
    if len(chosen) != 1:
        raise Failure(f"{path}: --kind third-octave draws one column: choose one of {', '.join(chosen)}")
    return third_octave(spectrum, chosen[0], exposures=_hours(args.exposure), title=args.title)


def _figure(kind: str, args):

    inputs = list(args.inputs)
    wanted = [c for c in (args.channels or "").split(",") if c]
    figures = [c for c in (args.figures or "").split(",") if c]
    title = args.title
    current = inputs[0]
    try:
        if kind in ("psd", "third-octave") and _header(inputs[0])[:1] == ["f"]:
            return _spectral_csv(kind, inputs, wanted, args)
        if kind in SERIES_KINDS:
            units = _units(args)
            series = [_Series(p, units) for p in inputs]
            xlim = _range(args.xlim, "--xlim")
            if kind == "time":
                s = series[0]
                road = None
                if args.road:
                    current = args.road
                    road = _load_profile(args.road, args)
                    current = s.path
                chans = s.pick(wanted, False)
                if len(series) == 1:
                    return time_history(s.mapping(chans), None, road, xlim=xlim, title=title)
                for other in series[1:]:
                    current = other.path
                    other.pick(chans, False)
                return time_history([o.mapping(chans) for o in series], None, road, xlim=xlim,
                                       labels=_input_labels(inputs, args.labels), title=title)
            if kind == "third-octave":
                s = series[0]
                chans = s.pick(wanted, True)
                if wanted and len(wanted) != 1:
                    raise Failure("--kind third-octave draws one channel: give one in --channels")
                c = chans[0]
                if len(series) == 1:
                    return third_octave(s.columns[c], c, fs=s.fs, exposures=_hours(args.exposure), title=title)
                for other in series[1:]:
                    current = other.path
                    other.pick([c], True)
                return third_octave([o.mapping([c]) for o in series], c, exposures=_hours(args.exposure),
                                       labels=_input_labels(inputs, args.labels), title=title)
            if kind == "psd" and len(series) > 1:
                chans = series[0].pick(wanted, True)
                for other in series[1:]:
                    current = other.path
                    other.pick(chans, True)
                return acceleration_psd([o.mapping(chans) for o in series], chans,
                                           labels=_input_labels(inputs, args.labels), band=xlim,
                                           xscale=args.xscale or "log", yscale=args.yscale or "log", title=title)
            signals, rates, sunits = {}, {}, {}
            for s in series:
                current = s.path
                for c in s.pick(wanted, kind == "psd"):
                    label = c if len(series) == 1 else f"{_input_labels(inputs, args.labels)[series.index(s)]}: {c}"
                    k = 2
                    while label in signals:          # the same file twice
                        label = f"{os.path.basename(s.path)} ({k}): {c}"
                        k += 1
                    signals[label], rates[label], sunits[label] = s.columns[c], s.fs, s.units[c]
            if kind == "psd":
                return acceleration_psd(signals, fs=rates, units=sunits, band=xlim, xscale=args.xscale or "log",
                                           yscale=args.yscale or "log", title=title)
            us = set(sunits.values())
            chans = {label.rsplit(": ", 1)[-1] for label in signals}
            name = chans.pop() if len(chans) == 1 else "value"
            xlabel = f"{name} ({unit_text(us.pop())})" if len(us) == 1 else name
            return densities(signals, bins=args.bins, range=_range(args.range), xlabel=xlabel, title=title)
        if kind == "frf":
            data = []
            for p in inputs:
                current = p
                if _is_json(p):
                    d = _read_json(p)
                    if not isinstance(d, dict) or not {"frequency_hz", "magnitude", "phase_deg"} <= set(d):
                        raise Failure(f"{p}: not `roughride frf --json` output (frequency_hz, magnitude, phase_deg)")
                else:
                    names, rows = read_csv(p)
                    if names[:3] != ["f", "magnitude", "phase_deg"]:
                        raise Failure(f"{p}:1: header {','.join(names)}: expected f,magnitude,phase_deg")
                    d = {"frequency_hz": rows[:, 0], "magnitude": rows[:, 1], "phase_deg": rows[:, 2],
                         "channel": os.path.splitext(os.path.basename(p))[0]}
                    units = _units(args)      # --model with the one channel of --channels: its unit per metre
                    if len(wanted) == 1 and wanted[0] in units:
                        d["unit"] = f"{units[wanted[0]]}/m"
                    elif len(wanted) == 1 and args.model:
                        raise Failure(f"{args.model}: no channel {wanted[0]!r}")
                data.append(d)
            return frf(data, band=_range(args.xlim, "--xlim"),
                          labels=_input_labels(inputs, args.labels) if len(data) > 1 or args.labels else None,
                          title=title)
        if kind in ("speed", "segments"):
            if len(inputs) != 1:
                raise Failure(f"--kind {kind} takes one JSON file")
            d = _read_json(inputs[0])
            key = "results" if kind == "speed" else "segments"
            if not isinstance(d, dict) or key not in d:
                raise Failure(f"{inputs[0]}: no {key!r}: not `roughride {'sweep' if kind == 'speed' else 'impact'}"
                              f" --json` output")
            if kind == "speed":
                return rms_vs_speed(d, figures or ("aw_z",), title=title)
            return impact_segments(d, figures or ("iri", "aw", "dlc", "road_damage_factor", "energy_per_km_J"),
                                      title=title)
        if kind in ("sweep", "rms-speed") or kind in IMPACT_KINDS:
            if len(inputs) != 1:
                raise Failure(f"--kind {kind} takes one JSON file")
            d = _read_json(inputs[0])
            if not isinstance(d, dict):
                raise Failure(f"{inputs[0]}: not a JSON object")
            if kind == "sweep":
                if "results" not in d or not d["results"] or "figures" not in d["results"][0]:
                    raise Failure(f"{inputs[0]}: not `roughride sweep --json` output")
                groups = [g["by"] for g in sweep_groups(d)]
                by = args.by or (groups[0] if groups else "speed")
                return sweep_figures(d, by, figures or None, title=title)
            if kind == "rms-speed":
                return channel_rms_vs_speed(d, wanted or None, title=title)
            if "distributions" not in d:
                raise Failure(f"{inputs[0]}: no distributions: run `roughride impact … --json --distributions`")
            if kind == "seat-octaves":
                hours = _hours(args.exposure)
                return seat_third_octaves(d, exposure_h=hours[0] if args.exposure != "1,8" else None, title=title)
            if kind == "seat-psd":
                return seat_psds(d, title=title)
            if kind == "tire-loads":
                return tire_load_distribution(d, title=title)
            if kind == "worst-segment":
                return worst_segment(d, title=title)
            return profile_psd(d["distributions"]["road_psd"], title=title)
        if kind == "profile-psd":
            if os.path.exists(inputs[0]) and _header(inputs[0])[:2] == ["n", "gd"]:   # road analyze -o
                names, rows = read_csv(inputs[0])
                return profile_psd({"n": rows[:, 0], "gd": rows[:, 1]}, title=title)
            road = _load_profile(inputs[0], args)
            return profile_psd(road, track=wanted or None, title=title)
        if kind == "coherence":
            p = inputs[0]
            if os.path.exists(p) and not p.lower().endswith(PROFILE_SUFFIXES) and _header(p)[:2] == ["n", "coherence"]:
                names, rows = read_csv(p)
                d = {"n": rows[:, 0], "coherence": rows[:, 1],
                     "target": rows[:, names.index("target")] if "target" in names else None}
                return coherence(d, args.target, title=title)
            road = _load_profile(p, args)
            if len(road.track_names) != 2:
                raise Failure(f"{p}: coherence needs a two-track profile (x,left,right); it has "
                              f"{', '.join(road.track_names)}")
            return coherence(road, args.target, title=title)
        if kind == "modes":
            model = roughride.load_model(inputs[0])
            return mode_shapes(model, count=args.count, views=[v for v in args.views.split(",") if v],
                                  title=title)
    except Failure:
        raise
    except (roughride.InputError, ValueError, KeyError, TypeError, IndexError, OSError) as e:
        raise Failure(_context(current, e)) from None
    raise Failure(f"unknown kind {kind!r}")


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = _parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    for i in range(len(argv) - 1):      # --range -3:3: a negative bound is a value, not an option
        if argv[i] in ("--range", "--xlim", "--band") and argv[i + 1][:1] == "-":
            argv[i:i + 2] = [f"{argv[i]}={argv[i + 1]}", ""]
    argv = [a for a in argv if a != ""]
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:          # --help (0) or a usage error (2)
        return int(e.code or 0)
    try:
        import matplotlib
        matplotlib.use("Agg")
    except ImportError:
        print("roughride plot: matplotlib is missing: apt-get install python3-matplotlib", file=sys.stderr)
        return 1
    try:
        suffix = os.path.splitext(args.output)[1].lower()
        if suffix not in (".png", ".svg"):
            raise Failure(f"{args.output}: unknown figure format {suffix or '(no suffix)'}: use .png or .svg")
        if args.kind:
            kind = args.kind
        else:
            kinds = {infer_kind(p) for p in args.inputs}
            if len(kinds) != 1:
                raise Failure(f"the inputs imply different figures ({', '.join(sorted(kinds))}): say --kind")
            kind = kinds.pop()
        fig = _figure(kind, args)
        save(fig, args.output, dpi=args.dpi)
    except Failure as e:
        print(f"roughride plot: {e}", file=sys.stderr)
        return 2
    except (ImportError, NotImplementedError) as e:
        print(f"roughride plot: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"roughride plot: {args.output}: cannot write: {e.strerror or e}", file=sys.stderr)
        return 2
    print(f"roughride plot: wrote {args.output}", file=sys.stderr)
    return 0
