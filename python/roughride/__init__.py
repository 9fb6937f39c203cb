"""roughride: ride dynamics over road profiles, from Python.

The C++ library bound with pybind11 (``roughride._core``); this package holds no
physics, only argument handling and result containers. Every function is a CLI
verb with the CLI's defaults, numpy arrays in and out (docs/python.md)::

    import roughride
    m = roughride.load_model("quarter-car", set={"ks": 20000})
    r = roughride.simulate(m, road="iso8608:C", length=300, seed=5, speed=60)
    r["body.az"], r.t            # numpy arrays owning the simulation's buffers

Bad input raises :class:`InputError` (a ``ValueError``) with ``file``,
``line`` and ``field``; untrustworthy numbers :class:`NumericalError` (an
``ArithmeticError``).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from typing import Any, Iterator, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import (  # noqa: F401  (re-exported)
    InputError,
    Mode,
    Model,
    NumericalError,
    Road,
    analyze,
    compare,
    cross_spectra,
    densities,
    generate,
    iri,
    iri_file,
    iso2631,
    iso2631_5_risk,
    iso2631_1978,
    iso2631_1978_durations,
    load_model,
    load_road,
    model_text,
    models,
    modes,
    psd,
    read_profile,
    record_lag,
    resample_onto,
    stats,
    sweep,
    third_octave,
    track_coherence,
    weighting,
    weighting_response,
)

__version__ = _core.__version__

__all__ = [
    "InputError", "NumericalError", "Model", "Mode", "Road", "SimulationResult",
    "load_model", "models", "model_text", "modes", "simulate", "rig", "spectral", "frf", "impact",
    "read_profile", "load_road", "generate", "iri", "iri_file", "analyze",
    "weighting", "weighting_response", "iso2631", "iso2631_5_risk", "psd", "stats", "compare",
    "cross_spectra", "densities", "resample_onto", "record_lag",
    "sweep", "third_octave", "iso2631_1978", "iso2631_1978_durations", "track_coherence",
    "infer_road", "RoadInference", "merge_roads", "RoadMerge",
]

InputError.__module__ = "roughride"
NumericalError.__module__ = "roughride"

RoadLike = Union[str, "os.PathLike[str]", Road, np.ndarray, Sequence[float]]


class SimulationResult(Mapping):
    """One simulation run: the time base, the front tyre's position and every
    reported channel as numpy arrays, with names and units.

    ``r["body.az"]`` is a channel (a float64 array that owns the simulation's
    buffer: no copy was made), ``r.t`` the time in s, ``r.x`` the front tyre's
    position on the profile in m, ``r.units["body.az"]`` its unit,
    ``r.summary`` the object ``roughride simulate --json`` prints (per-channel
    statistics, tyre contact, solver counters). ``r.to_pandas()`` gives a
    DataFrame indexed by t when pandas is installed. Iterating gives the
    channel names.
    """

    __slots__ = ("t", "x", "names", "units", "quantities", "summary", "motion", "_values")

    def __init__(self, run: dict):
        self.t: np.ndarray = run["t"]
        self.x: np.ndarray = run["x"]
        self.names: list[str] = list(run["names"])
        self.units: dict[str, str] = dict(zip(run["names"], run["units"]))
        self.quantities: dict[str, str] = dict(zip(run["names"], run["quantities"]))
        self.summary: dict[str, Any] = run["summary"]
        # With simulate(motion_frames=N): the model's motion, for roughride.animate.run_html; else None.
        self.motion: Optional[dict] = run.get("motion")
        self._values: dict[str, np.ndarray] = dict(zip(run["names"], run["values"]))

    def __getitem__(self, name: str) -> np.ndarray:
        if name in ("t", "x") and name not in self._values:
            return getattr(self, name)
        try:
            return self._values[name]
        except KeyError:
            raise KeyError(f"no channel {name!r} in this run (channels: {', '.join(self.names)})") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    @property
    def channels(self) -> dict[str, np.ndarray]:
        """{name: array} of the reported channels, in model order (the arrays themselves, not copies)."""
        return dict(self._values)

    @property
    def speed_kmh(self) -> float:
        return float(self.summary["speed_kmh"])

    @property
    def stats(self) -> dict[str, dict[str, float]]:
        """Per channel: mean, rms, std, min, max over the run."""
        return self.summary["channels"]

    def to_pandas(self):
        """The channels as a pandas DataFrame indexed by t (with an x column);
        raises ImportError when pandas is not installed."""
        import pandas as pd  # optional dependency

        data = {"x": self.x}
        data.update(self._values)
        return pd.DataFrame(data, index=pd.Index(self.t, name="t"), copy=False)

    def __repr__(self) -> str:
        return (f"<roughride.SimulationResult {self.summary['model']} at {self.speed_kmh:g} km/h: "
                f"{len(self.t)} samples, channels {', '.join(self.names)}>")


def _road_kwargs(road, kw: dict) -> tuple[Any, dict]:
    # A plain sequence of numbers is an array road.
    if not isinstance(road, (str, os.PathLike, Road, np.ndarray)):
        road = np.asarray(road, dtype=float)
    return road, kw


def simulate(model: Model, road: RoadLike, speed: Union[float, str, Sequence[Union[float, str]]], *,
             length: float = 0.0, dx: float = 0.05, seed: int = 1, tracks: int = 0, coherence: str = "",
             track_width: float = 0.0, units: str = "", strict: bool = False, same_track: bool = False,
             add: Sequence[str] = (), rate: float = 1000.0, solver: str = "auto", rtol: float = 1e-3,
             atol: float = 1e-6, step: float = 0.0, duration: float = 0.0, distance: float = 0.0,
             channels: Union[None, str, Sequence[str]] = None, longitudinal: str = "constant",
             wind: float = 0.0, bsfc: float = 200.0, forces: Sequence[str] = (), motion_frames: int = 0):
    """Time-domain response of `model` driven over `road` (``roughride simulate``).

    road: a generator spec ("iso8608:C", "hac:...", "flat"), a profile file
    path, a :class:`Road`, or an array of elevations in m (1-D: one track;
    2-D: rows left, right) sampled every `dx` m. speed: km/h as a number, or a
    string such as "90kmh" / "25m/s"; a list gives one run per speed (a list
    of results). length: the length of a generated road and, for any road, the
    distance to travel (0: the whole profile), as the CLI's --length. The
    other keywords are the CLI's options of the same names (wind in km/h;
    forces: --force's inputs, e.g. ["engine:z=200@60"]). motion_frames > 0
    also records the model's motion for ``roughride.animate.run_html`` in at
    most that many frames (``result.motion``; ``simulate --html``).
    Returns a :class:`SimulationResult` (a list of them for several speeds).
    """
    road, _ = _road_kwargs(road, {})
    runs = _core.simulate(model, road, speed, length=length, dx=dx, seed=seed, tracks=tracks,
                          coherence=coherence, track_width=track_width, units=units, strict=strict,
                          same_track=same_track, add=list(add), rate=rate, solver=solver, rtol=rtol,
                          atol=atol, step=step, duration=duration, distance=distance, channels=channels,
                          longitudinal=longitudinal, wind=wind, bsfc=bsfc, forces=list(forces),
                          motion_frames=motion_frames)
    results = [SimulationResult(r) for r in runs]
    for r in results:
        for tyre, s in r.summary["tires"].items():
            if s["lift_off_events"] > 0:
                warnings.warn(f"tyre '{tyre}' lost contact {s['lift_off_events']} time(s), "
                              f"{100 * s['lift_off_share']:.2f} % of the time at {r.speed_kmh:g} km/h",
                              RuntimeWarning, stacklevel=2)
    several = isinstance(speed, (list, tuple, np.ndarray)) or (isinstance(speed, str) and "," in speed)
    return results if several else results[0]


def rig(model: Model, inputs: str, *, rig_rate: float = 1000.0, rate: float = 1000.0, solver: str = "auto",
        rtol: float = 1e-3, atol: float = 1e-6, duration: float = 0.0,
        channels: Union[None, str, Sequence[str]] = None, forces: Sequence[str] = ()):
    """The vehicle on a rig (``roughride simulate --rig``): each tyre on an
    actuator whose vertical displacement follows `inputs`, a CSV file (t in s,
    then one column per tyre named after it, m) or a generated input
    ("sine:f=2,amplitude=0.005,duration=10", "sweep:…", "step:…", "ramp:…";
    docs/engine.md, rig runs) sampled at `rig_rate` Hz. No road, no speed.
    forces: force inputs as --force takes them (a seven-post rig's
    force-controlled body actuators; displacement-controlled posts are
    columns, or posts=, naming the model's ground points). Returns a
    :class:`SimulationResult` (its position `x` is 0); for a "ramp:" input
    its summary has ``ramp_rates``, each wheel's ride and wheel rate (the
    quasi-static load case), as ``simulate --rig ramp:… --json``.
    """
    result = SimulationResult(_core.rig(model, inputs, rig_rate=rig_rate, rate=rate, solver=solver, rtol=rtol,
                                        atol=atol, duration=duration, channels=channels,
                                        forces=list(forces)))
    for tyre, s in result.summary["tires"].items():
        if s["lift_off_events"] > 0:
            warnings.warn(f"tyre '{tyre}' lost contact {s['lift_off_events']} time(s), "
                          f"{100 * s['lift_off_share']:.2f} % of the time on the rig", RuntimeWarning, stacklevel=2)
    return result


def spectral(model: Model, road_psd: str, speed: Union[float, str, Sequence[Union[float, str]]], *,
             band: Union[str, tuple[float, float]] = "0.1:80", points: int = 2000, coherence: str = "none",
             track_width: float = 0.0, channels: Union[None, str, Sequence[str]] = None,
             seat: Union[None, str] = None, keep_psd: bool = True):
    """Frequency-domain analysis of the linearised model on a random road
    (``roughride spectral``). Returns the dict ``spectral --json`` prints, plus
    ``frequency_hz`` (the grid, an array) and each channel's ``psd`` (an
    array, unit²/Hz); a list of them for several speeds."""
    runs = _core.spectral(model, road_psd, speed, band=band, points=points, coherence=coherence,
                          track_width=track_width, channels=channels, seat=seat, keep_psd=keep_psd)
    several = isinstance(speed, (list, tuple, np.ndarray)) or (isinstance(speed, str) and "," in speed)
    return runs if several else runs[0]


def frf(model: Model, channel: str, input: str, speed: Union[None, float, str] = None, *,
        band: Union[str, tuple[float, float]] = "0.1:80", points: int = 2000) -> dict:
    """Frequency response of `channel` per metre of road (``roughride frf``):
    at tyre `input` alone, or with input="road" under every tyre with the
    wheelbase delays at `speed`. Returns frequency_hz, response (complex),
    magnitude, phase_deg (arrays), unit and the peak."""
    return _core.frf(model, channel, input, speed, band=band, points=points)


def impact(model: Model, road: RoadLike, speed: Union[float, str], *, length: float = 0.0, dx: float = 0.05,
           seed: int = 1, tracks: int = 0, coherence: str = "", track_width: float = 0.0, units: str = "",
           strict: bool = False, same_track: bool = False, add: Sequence[str] = (), segment: float = 100.0,
           exposure: Union[str, float] = "8h", rate: float = 1000.0, solver: str = "auto",
           longitudinal: str = "constant", bsfc: float = 200.0, damage_exponent: float = 4.0,
           sn_exponent: float = 3.0, seat_z: str = "", seat_x: str = "", seat_y: str = "",
           seat_roll: str = "", seat_pitch: str = "", distributions: bool = False, shocks: bool = False,
           start_age: float = 20.0, exposure_years: int = 40, days_per_year: int = 240) -> dict:
    """The road-impact report (``roughride impact``): the dict ``impact --json``
    prints (segments, total, tyres, fatigue). `road` as in :func:`simulate`;
    exposure in s or as "8h", "90min". With `distributions`, also what the
    HTML report draws (``impact --json --distributions``): the seat's PSDs
    and one-third octaves per axis, the tyre-load histograms, the road's PSD
    and an excerpt of the worst segment. With `shocks`, ISO 2631-5 per
    segment and in total (``impact --shocks``, key ``iso2631_5``: the 2018
    method and the withdrawn 2004 one), the risk over `exposure_years` from
    `start_age` at `days_per_year`."""
    road, _ = _road_kwargs(road, {})
    return _core.impact(model, road, speed, length=length, dx=dx, seed=seed, tracks=tracks,
                        coherence=coherence, track_width=track_width, units=units, strict=strict,
                        same_track=same_track, add=list(add), segment=segment, exposure=exposure, rate=rate,
                        solver=solver, longitudinal=longitudinal, bsfc=bsfc, damage_exponent=damage_exponent,
                        sn_exponent=sn_exponent, seat_z=seat_z, seat_x=seat_x, seat_y=seat_y,
                        seat_roll=seat_roll, seat_pitch=seat_pitch, distributions=distributions, shocks=shocks,
                        start_age=start_age, exposure_years=exposure_years, days_per_year=days_per_year)


class RoadInference(Mapping):
    """The road estimated from a ride (:func:`infer_road`, docs/inverse.md).

    ``r["z"]`` (a one-track model) or ``r["left"]``, ``r["right"]`` is the
    estimated elevation in m at the positions ``r.x`` (m along the road, from
    the record's first ``x``, or from 0 without one), high-passed at
    ``summary["highpass_m"]``;
    ``r.sd[track]`` its 1 σ, m. ``r.iri[track]`` is the whole record's IRI in
    m/km: ``{"iri", "iri_lo", "iri_hi", "iri_of_profile"}``, the mean of the
    posterior draws and its 95 % interval, and the IRI of the estimated
    profile itself; ``r.segments[track]`` the same per segment, as arrays with
    ``start_m`` and ``end_m``; ``r.mri`` the two tracks' mean (None for one).
    ``r.fit`` per channel: ``r2``, ``whiteness``, ``innovation_variance``,
    ``noise_sd`` (SI), ``noise_estimated``, ... ``r.summary`` is the object
    ``roughride road infer --json`` prints, ``r.warnings`` the model-fit
    warnings, ``r.profile`` the estimate as a :class:`Road`. Iterating gives
    the track names.
    """

    __slots__ = ("profile", "x", "track_names", "sd", "iri", "segments", "mri", "summary", "warnings")

    def __init__(self, run: dict):
        self.profile: Road = run["profile"]
        self.x: np.ndarray = self.profile.x
        self.track_names: list[str] = list(run["track_names"])
        self.sd: dict[str, np.ndarray] = dict(run["sd"])
        self.iri: dict[str, dict[str, float]] = dict(run["iri"])
        self.segments: dict[str, dict[str, np.ndarray]] = dict(run["segments"])
        self.mri: Union[None, dict[str, float]] = run["mri"]
        self.summary: dict[str, Any] = run["summary"]
        self.warnings: list[str] = list(run["warnings"])

    def __getitem__(self, track: str) -> np.ndarray:
        if track not in self.track_names:
            raise KeyError(f"no track {track!r} in this estimate (tracks: {', '.join(self.track_names)})")
        return self.profile[track]

    def __iter__(self) -> Iterator[str]:
        return iter(self.track_names)

    def __len__(self) -> int:
        return len(self.track_names)

    @property
    def fit(self) -> dict[str, dict[str, Any]]:
        """Per channel, the summary's fit: r2, whiteness, innovation_variance, noise_sd (SI), noise_estimated, ..."""
        return self.summary["fit"]

    @property
    def speed_kmh(self) -> float:
        """The record's median speed."""
        return float(self.summary["speed_kmh"])

    def __repr__(self) -> str:
        iri = ", ".join(f"{t} IRI {self.iri[t]['iri']:.2f} m/km" for t in self.track_names)
        return (f"<roughride.RoadInference {self.summary['model']}: {self.summary['length_m']:.0f} m at "
                f"{self.speed_kmh:.1f} km/h, {iri}>")


RecordLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def infer_road(model: Union[Model, str, "os.PathLike[str]"], record: RecordLike,
               channels: Union[str, Sequence[str]], speed: Union[None, float] = None, *,
               input_units: str = "si", noise: Union[None, Mapping[str, float]] = None,
               prior: Union[None, str] = None, segment: float = 100.0, dx: float = 0.0,
               highpass: float = 91.0, lag: float = 0.0, draws: int = 64, seed: int = 1,
               set: Union[None, Mapping[str, float]] = None,
               calibrate: Union[None, str, Mapping[str, tuple]] = None,
               reference: Union[None, str, "os.PathLike[str]", Road] = None, consistency: bool = False,
               max_evaluations: int = 80) -> RoadInference:
    """The road from the ride (``roughride road infer``, docs/inverse.md): the
    road under each track of `model` estimated from a record of its response.

    model: a :class:`Model`, a built-in model name or a model file.
    record: a CSV path, or a mapping of 1-D arrays (a dict, a DataFrame) with
    ``"t"`` (s, strictly increasing), one entry per name in `channels`, and
    optionally ``"x"`` (m) or ``"v"`` (m/s) per row. channels: the measured
    channels, named as the model's (a list, or "a,b"). speed: the constant
    speed in **m/s** (not km/h as the CLI's --speed) when the record has
    neither x nor v. input_units: "si" (accelerations in m/s²) or "g", as
    the CLI's --input-units. noise: {channel: σ} in the record's units;
    channels not named have theirs estimated from the record
    (``r.fit[channel]["noise_estimated"]``). prior: "iso8608:C" or
    "iso8608:Gd=…" (waviness 2); None: the level fitted to the record.
    segment (m, 0: whole record only), dx (m, 0: one record sample per grid
    step), highpass (m, 0: none), lag (m, 0: from the vehicle), draws and
    seed as the CLI's options of the same names. set: {parameter: value}
    overrides of a model given by name or file.

    Calibration first (the CLI's --calibrate): calibrate names the parameters
    to fit, "ks=8000:40000,cs=500:3000" or {"ks": (8000, 40000)}, from the
    model's values; with reference (a profile file or a :class:`Road` under
    part of the drive, its x in the record's frame: the model re-simulated
    there fitted to the record) or consistency=True (no reference: the
    record's likelihood, the rear axles predicted from the road the front
    ones revealed). The model must then be a name or a file. The fitted
    values and the objective before and after are in
    ``r.summary["calibrated"]`` and ``r.summary["calibration"]``. A
    reference without calibrate is only compared: its IRI is
    ``r.summary["tracks"][track]["iri_true"]`` (where it covers the whole
    record) and per segment it covers.

    Returns a :class:`RoadInference`; its fit warnings are also issued as
    RuntimeWarning. A bad record or argument raises :class:`InputError`
    naming the field (``t``, a channel, ``speed``, ...).
    """
    if isinstance(model, os.PathLike):
        model = os.fspath(model)
    if isinstance(record, os.PathLike):
        record = os.fspath(record)
    elif not isinstance(record, (str, dict)) and hasattr(record, "keys"):
        # A mapping or a DataFrame: its columns by name.
        record = {str(k): record[k] for k in record.keys()}
    result = RoadInference(_core.infer_road(model, record, channels, speed, input_units=input_units,
                                            noise=noise, prior=prior or "", segment=segment, dx=dx,
                                            highpass=highpass, lag=lag, draws=draws, seed=seed, set=set,
                                            calibrate=calibrate,
                                            reference=os.fspath(reference) if isinstance(reference, os.PathLike)
                                            else reference,
                                            consistency=consistency, max_evaluations=max_evaluations))
    for w in result.warnings:
        warnings.warn(w, RuntimeWarning, stacklevel=2)
    return result


class RoadMerge(Mapping):
    """Estimates of one road combined (:func:`merge_roads`): ``r["z"]`` (or
    ``"left"``, ``"right"``) the merged elevation in m at ``r.x``, ``r.sd``
    its 1 σ per track, ``r.iri[track]`` the merged profile's IRI in m/km,
    ``r.summary`` the object ``roughride road merge --json`` prints (each
    input's shift and, per segment, the merged IRI beside each input's),
    ``r.profile`` the merged :class:`Road`."""

    __slots__ = ("profile", "x", "sd", "summary")

    def __init__(self, run: dict):
        self.profile: Road = run["profile"]
        self.x: np.ndarray = self.profile.x
        self.sd: dict[str, np.ndarray] = dict(run["sd"])
        self.summary: dict[str, Any] = run["summary"]

    def __getitem__(self, track: str) -> np.ndarray:
        return self.profile[track]

    def __iter__(self) -> Iterator[str]:
        return iter(self.profile.track_names)

    def __len__(self) -> int:
        return len(self.profile.track_names)

    @property
    def iri(self) -> dict[str, float]:
        return {t: v["iri"] for t, v in self.summary["tracks"].items()}

    @property
    def warnings(self) -> list[str]:
        return list(self.summary["warnings"])


def merge_roads(estimates: Sequence[Union[RoadInference, str, "os.PathLike[str]"]], *, align: str = "position",
                max_shift: float = 50.0, segment: float = 100.0) -> RoadMerge:
    """Several estimates of one road (``roughride road merge``): each a
    :class:`RoadInference` or the CSV ``road infer -o`` wrote, aligned by
    position (align="position": their x as they are) or by the cross-
    correlation of their profiles (align="correlation", shifts up to
    max_shift m), combined point by point weighted by 1/σ² (their errors
    taken as independent); IRI per segment of `segment` m."""
    items = []
    for e in estimates:
        if isinstance(e, RoadInference):
            items.append((e.summary.get("model", "estimate"), float(e.profile.x0), float(e.profile.dx),
                          list(e.track_names), np.vstack([e[t] for t in e.track_names]),
                          np.vstack([e.sd[t] for t in e.track_names])))
        else:
            items.append(os.fspath(e))
    result = RoadMerge(_core.merge_roads(items, align=align, max_shift=max_shift, segment=segment))
    for w in result.warnings:
        warnings.warn(w, RuntimeWarning, stacklevel=2)
    return result
