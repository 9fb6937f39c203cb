"""Figures of the road inferred from a ride (roughride.infer_road). Part of
roughride.plot."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Optional, Sequence

import numpy as np

import roughride

from ._plot_base import (  # noqa: F401
    FIGURE_NAMES, FIGURE_UNITS, FONT, ISO8608_CLASSES, ISO8608_N0, ISO8608_W, KIND_NAMES, KIND_STYLES,
    TICK, WIDTH, _as_list, _axes, _fs_of, _label, _legend, _lib, _new_figure, _road,
    _Run, _squared, _title, unit_text,
)


# ----------------------------------------------------------------------------- 11. the road inferred from the ride

def _infer_series(result: Mapping) -> Mapping:
    """The "series" block of a ``road infer`` result (or that block itself)."""
    if not isinstance(result, Mapping):
        raise TypeError(f"expected a road infer result (a mapping), not {type(result).__name__}")
    if "series" in result:
        return result["series"]
    if "x_m" in result or "channels" in result:
        return result
    raise ValueError("the result has no series (positions, profiles and channels)")


def _along(x: np.ndarray) -> tuple[np.ndarray, str]:
    """Positions in m, or in km for 2 km and longer, with the axis label."""
    km = x.size > 1 and float(x[-1] - x[0]) >= 2000
    return (x * 1e-3, "distance x (km)") if km else (x, "distance x (m)")


def _finite(values) -> np.ndarray:
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


def _headroom(ax, values: Sequence[np.ndarray], share: float = 0.35) -> None:
    """Y limits about the drawn values with room above them for the legend."""
    allv = np.concatenate([np.ravel(v) for v in values]) if values else np.array([])
    allv = allv[np.isfinite(allv)]
    if not allv.size:
        return
    lo, hi = float(allv.min()), float(allv.max())
    rng = hi - lo if hi > lo else (abs(hi) or 1.0)
    ax.set_ylim(lo - 0.05 * rng, hi + share * rng)


def _within(x: np.ndarray, span) -> np.ndarray:
    """The points of x inside `span` (lo, hi), all of them without one."""
    if span is None:
        return np.ones(x.shape, dtype=bool)
    lo, hi = (float(v) for v in span)
    keep = (x >= lo) & (x <= hi)
    if keep.sum() < 2:
        raise ValueError(f"fewer than two points between {lo:g} and {hi:g}")
    return keep


def road_estimate(result: Mapping, tracks=None, *, sigmas: float = 2.0, span=None, title: Optional[str] = None):
    """The road a ``road infer`` result estimated, one panel per track (or
    `tracks`): the estimated elevation (mm, high-passed as the result says)
    with its ±`sigmas` σ band from the estimate's own standard deviation, and
    the true elevation over it where the result carries one (``true_m``).
    `span`: (from, to) in m, a close-up. `result`: the result dict with
    ``series`` (``x_m``, ``tracks`` → ``z_m``, ``sd_m``, ``true_m``), or that
    series block."""
    series = _infer_series(result)
    if "x_m" not in series or not series.get("tracks"):
        raise ValueError("the series have no estimated profile (x_m and tracks)")
    x_all = np.asarray(series["x_m"], dtype=float)
    names = _as_list(tracks) or list(series["tracks"])
    for name in names:
        if name not in series["tracks"]:
            raise ValueError(f"no track {name!r} in the series (tracks: {', '.join(series['tracks'])})")
    keep = _within(x_all, span)
    x = x_all[keep]
    xs, xlabel = _along(x)
    highpass = result.get("highpass_m") if result is not series else None
    several = len(names) > 1
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    for ax, name in zip(axs, names):
        tr = series["tracks"][name]

        def column(key: str, what: str) -> np.ndarray:
            v = np.asarray(tr[key], dtype=float)
            if v.shape != x_all.shape:
                raise ValueError(f"track {name!r} has {v.size} {what} for {x_all.size} positions")
            return v[keep] * 1e3

        z = column("z_m", "elevations")
        drawn = [z]
        if tr.get("sd_m") is not None:
            sd = column("sd_m", "standard deviations")
            ax.fill_between(xs, z - sigmas * sd, z + sigmas * sd, color="C0", alpha=0.25, lw=0, zorder=1,
                            label=f"estimate ± {sigmas:g}σ", gid=f"band:{name}")
            drawn += [z - sigmas * sd, z + sigmas * sd]
        if tr.get("true_m") is not None:
            zt = column("true_m", "true elevations")
            ax.plot(xs, zt, lw=0.6, color="k", zorder=2, label="true profile", gid=f"true:{name}")
            drawn.append(zt)
        ax.plot(xs, z, lw=0.7, color="C0", zorder=3, gid=f"estimate:{name}",
                label="estimate" + (f", high-passed at {float(highpass):g} m" if highpass else ""))
        ax.set_ylabel(f"{name}: elevation (mm)" if several else "elevation (mm)", fontsize=FONT)
        _headroom(ax, drawn)
        _legend(ax, loc="upper right", ncols=3)
    axs[-1].set_xlabel(xlabel, fontsize=FONT)
    axs[-1].set_xlim(float(xs[0]), float(xs[-1]))
    _title(fig, title)
    return fig


def iri_segments(result: Mapping, tracks=None, *, title: Optional[str] = None):
    """The IRI a ``road infer`` result gives per segment, one panel per track
    (or `tracks`): each segment's estimate at its middle with its 95 %
    interval as a bar, the true IRI over the segment where the result carries
    it (``iri_true``), the whole record's estimate dashed with its interval
    shaded. `result`: the result dict (``tracks`` → ``segments``)."""
    all_tracks = result.get("tracks") if isinstance(result, Mapping) else None
    if not all_tracks:
        raise ValueError("the result has no tracks")
    names = _as_list(tracks) or list(all_tracks)
    for name in names:
        if name not in all_tracks:
            raise ValueError(f"no track {name!r} in the result (tracks: {', '.join(all_tracks)})")
        if not all_tracks[name].get("segments"):
            raise ValueError(f"track {name!r} has no segments")
    first = all_tracks[names[0]]["segments"]
    km = float(first[-1]["end_m"]) - float(first[0]["start_m"]) >= 2000
    scale = 1e-3 if km else 1.0
    several = len(names) > 1
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    lo_x, hi_x = math.inf, -math.inf
    for ax, name in zip(axs, names):
        tr = all_tracks[name]
        segs = tr["segments"]
        starts = np.array([float(s["start_m"]) for s in segs]) * scale
        ends = np.array([float(s["end_m"]) for s in segs]) * scale
        lo_x, hi_x = min(lo_x, float(starts[0])), max(hi_x, float(ends[-1]))
        iri = _finite(s.get("iri") for s in segs)
        lo = _finite(s.get("iri_lo") for s in segs)
        hi = _finite(s.get("iri_hi") for s in segs)
        drawn = [iri, lo, hi]
        if tr.get("iri") is not None:
            whole = float(tr["iri"])
            if tr.get("iri_lo") is not None and tr.get("iri_hi") is not None:
                ax.axhspan(float(tr["iri_lo"]), float(tr["iri_hi"]), color="C0", alpha=0.1, lw=0, zorder=0,
                           gid=f"whole_interval:{name}")
            ax.axhline(whole, ls="--", lw=0.9, color="C0", zorder=1, gid=f"whole:{name}",
                       label=f"whole record: {whole:.2f} m/km")
            drawn.append(np.array([whole]))
        if any(s.get("iri_true") is not None for s in segs):
            truth = _finite(s.get("iri_true") for s in segs)
            ax.hlines(truth, starts, ends, color="k", lw=1.3, zorder=2, label="true IRI", gid=f"true:{name}")
            drawn.append(truth)
        if tr.get("iri_true") is not None:
            ax.axhline(float(tr["iri_true"]), ls=":", lw=1.0, color="k", zorder=1, gid=f"whole_true:{name}",
                       label=f"whole record, true: {float(tr['iri_true']):.2f} m/km")
            drawn.append(np.array([float(tr["iri_true"])]))
        err = np.vstack([np.where(np.isfinite(lo), iri - lo, 0.0), np.where(np.isfinite(hi), hi - iri, 0.0)])
        ax.errorbar(0.5 * (starts + ends), iri, yerr=np.clip(err, 0.0, None), fmt="o", ms=3.5, color="C0",
                    elinewidth=1.1, capsize=3, zorder=3, label="estimate, 95 % interval", gid=f"iri:{name}")
        allv = np.concatenate(drawn)
        allv = allv[np.isfinite(allv)]
        if allv.size:
            vmin, vmax = float(allv.min()), float(allv.max())
            pad = 0.12 * (vmax - vmin) if vmax > vmin else 0.05 * abs(vmax) or 0.05
            ax.set_ylim(max(0.0, vmin - pad), vmax + 2.2 * pad)
        ax.set_ylabel(f"IRI {name} (m/km)" if several else "IRI (m/km)", fontsize=FONT)
        _legend(ax, loc="upper right", ncols=2)
    axs[-1].set_xlabel("distance (km)" if km else "distance (m)", fontsize=FONT)
    axs[-1].set_xlim(lo_x, hi_x)
    _title(fig, title)
    return fig


def _fit_channels(result: Mapping, channels, need: str) -> tuple[Mapping, list[str], Mapping]:
    series = _infer_series(result)
    chans = series.get("channels") or {}
    if not chans:
        raise ValueError("the series have no channels")
    names = _as_list(channels) or [c for c, v in chans.items() if need in v]
    if not names:
        raise ValueError(f"no channel of the series has {need!r}")
    for c in names:
        if c not in chans:
            raise ValueError(f"no channel {c!r} in the series (channels: {', '.join(chans)})")
        if need not in chans[c]:
            raise ValueError(f"channel {c!r} has no {need!r}")
    fit = result.get("fit", {}) if result is not series else {}
    return chans, names, fit or {}


def response_fit(result: Mapping, channels=None, *, remove_mean: bool = True, span=None,
                 title: Optional[str] = None):
    """Each measured channel of a ``road infer`` result against the model
    re-simulated on the estimated road, in time, one panel per channel (or
    `channels`), with the channel's R² in the legend. ``remove_mean``: both
    signals about their own means over the whole record, as R² compares them
    (a sensor's offset then does not push the curves apart). `span`: (from,
    to) in s, a close-up. `result`: the result dict with ``series`` →
    ``channels`` → ``t_s``, ``measured``, ``resimulated``, ``unit``."""
    chans, names, fit = _fit_channels(result, channels, "measured")
    fig = _new_figure(min(1.1 + 1.9 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    t0, t1 = math.inf, -math.inf
    for ax, c in zip(axs, names):
        ch = chans[c]
        t = np.asarray(ch["t_s"], dtype=float)
        m = np.asarray(ch["measured"], dtype=float)
        r = np.asarray(ch["resimulated"], dtype=float)
        if not (t.shape == m.shape == r.shape) or t.size < 2:
            raise ValueError(f"channel {c!r}: {t.size} times, {m.size} measured and {r.size} re-simulated values")
        if remove_mean:
            m, r = m - np.mean(m), r - np.mean(r)
        keep = _within(t, span)
        t, m, r = t[keep], m[keep], r[keep]
        t0, t1 = min(t0, float(t[0])), max(t1, float(t[-1]))
        r2 = (fit.get(c) or {}).get("r2")
        ax.plot(t, m, lw=0.6, color="C0", label="measured", gid=f"measured:{c}")
        ax.plot(t, r, lw=0.6, color="C1", alpha=0.85, gid=f"resimulated:{c}",
                label="re-simulated on the estimated road" + (f", R² = {float(r2):.2f}" if r2 is not None else ""))
        name = c  # the caption says both are about their means
        ax.set_ylabel(_label(name, ch.get("unit")), fontsize=FONT)
        _headroom(ax, [m, r])
        _legend(ax, loc="upper right", ncols=2)
    axs[-1].set_xlabel("time t (s)", fontsize=FONT)
    axs[-1].set_xlim(t0, t1)
    _title(fig, title)
    return fig


def response_fit_psd(result: Mapping, channels=None, *, title: Optional[str] = None):
    """The PSDs a ``road infer`` result gives of each measured channel and of
    the model re-simulated on the estimated road, log-log, one panel per
    channel (or `channels`). `result`: the result dict with ``series`` →
    ``channels`` → ``psd`` (``f_hz``, ``measured``, ``resimulated``,
    ``unit``)."""
    chans, names, _ = _fit_channels(result, channels, "psd")
    fig = _new_figure(min(1.1 + 2.1 * len(names), 9.5))
    axs = _axes(fig, len(names), 1, sharex=True)[:, 0]
    for ax, c in zip(axs, names):
        p = chans[c]["psd"]
        f = np.asarray(p["f_hz"], dtype=float)
        pm = np.asarray(p["measured"], dtype=float)
        pr = np.asarray(p["resimulated"], dtype=float)
        if not (f.shape == pm.shape == pr.shape):
            raise ValueError(f"channel {c!r}: {f.size} frequencies, {pm.size} measured and {pr.size} re-simulated "
                             "PSD values")
        for values, colour, label, gid in ((pm, "C0", "measured", "measured"),
                                           (pr, "C1", "re-simulated on the estimated road", "resimulated")):
            keep = (f > 0) & (values > 0)
            if not keep.any():
                raise ValueError(f"channel {c!r}: no positive {gid} PSD to draw on log axes")
            ax.loglog(f[keep], values[keep], lw=0.9, color=colour, label=label, gid=f"psd:{gid}:{c}")
        unit = p.get("unit") or f"{_squared(chans[c].get('unit'))}/Hz"
        ax.set_ylabel(f"PSD of {c} ({unit_text(unit)})", fontsize=FONT)
        _legend(ax, loc="lower left")
    axs[-1].set_xlabel("frequency f (Hz)", fontsize=FONT)
    _title(fig, title)
    return fig
