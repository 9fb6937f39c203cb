"""Mode shapes of a model. Part of roughride.plot."""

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


# ----------------------------------------------------------------------------- 10. mode shapes

VIEW_AXES = {"side": (0, 2), "front": (1, 2), "top": (0, 1)}
VIEW_LABELS = {"side": ("x (m)", "z (m)"), "front": ("y, left + (m)", "z (m)"), "top": ("x (m)", "y, left + (m)")}


def _hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D points (Andrew's monotone chain), closed; a line or a point when degenerate."""
    p = np.unique(np.round(points, 12), axis=0)
    if len(p) < 3:
        return p
    p = p[np.lexsort((p[:, 1], p[:, 0]))]

    def half(pts):
        out = []
        for q in pts:
            while len(out) >= 2 and np.cross(out[-1] - out[-2], q - out[-2]) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = half(p), half(p[::-1])
    ring = np.array(lower[:-1] + upper[:-1])
    return np.vstack([ring, ring[:1]]) if len(ring) >= 3 else ring


def mode_shapes(model, modes=None, *, count: int = 6, scale: Optional[float] = None,
                views=("side", "front", "top"), title: Optional[str] = None):
    """The model's first `count` modes (or `modes`: Mode objects or 1-based
    indices), one row each, in `views`: side (x–z), front (y–z, the
    vehicle's left to the right) and top (x–y). Each body at rest (grey)
    and displaced by the mode shape (coloured, a legend of bodies below):
    in the side view a line through its points sorted by x, in the front and
    top views its outline (the convex hull of its points); the points'
    displacements are ``sketch["longitudinal"|"lateral"|"vertical"] @
    shape`` from ``model.sketch``, the largest `scale` m (default 8 % of the
    vehicle's size); tyres as marks at their wheel points with a line to
    the ground (side and front)."""
    if not hasattr(model, "sketch"):
        raise NotImplementedError("Model.sketch is missing from this roughride build (rebuild the package)")
    views = [v for v in _as_list(views)]
    for v in views:
        if v not in VIEW_AXES:
            raise ValueError(f"unknown view {v!r} (views: side, front, top)")
    sketch = model.sketch
    all_modes = None
    if modes is None:
        all_modes = roughride.modes(model)
        chosen = list(all_modes)[:count]
    else:
        chosen = []
        for m in modes:
            if isinstance(m, (int, np.integer)):
                all_modes = all_modes if all_modes is not None else roughride.modes(model)
                chosen.append(all_modes[int(m) - 1])
            else:
                chosen.append(m)
    if not chosen:
        raise ValueError("no mode to draw")
    pos = np.asarray(sketch["position"], dtype=float)
    body = np.asarray(sketch["body"], dtype=int)
    names = list(sketch["points"])
    rows = [np.asarray(sketch[k], dtype=float) if k in sketch else np.zeros((len(names), len(chosen[0].shape)))
            for k in ("longitudinal", "lateral", "vertical")]
    body_names = list(sketch["body_names"])
    tyre_pts = [i for i, p in enumerate(names) if p.startswith("tire:")]
    size = max(float(np.ptp(pos[:, 0])), float(np.ptp(pos[:, 1])), float(np.ptp(pos[:, 2])), 1e-3)
    ground = min(0.0, float(pos[:, 2].min())) - (0.08 * float(np.ptp(pos[:, 2]) or size)
                                                 if tyre_pts and pos[tyre_pts, 2].min() <= 0 else 0.0)
    amp = scale if scale is not None else 0.08 * size
    ratios = {"side": 2.2, "front": 1.0, "top": 1.6}
    fig = _new_figure(min(0.9 + 1.55 * len(chosen), 9.8))
    axs = _axes(fig, len(chosen), len(views), gridspec_kw={"width_ratios": [ratios[v] for v in views]})
    drawn = {b: None for b in sorted(set(body.tolist()) - {-1})}
    extent = {v: [] for v in views}
    for k, m in enumerate(chosen):
        shape = np.real(np.asarray(m.shape))
        d = np.stack([r @ shape for r in rows], axis=1)          # points × 3, m per unit of shape
        peak = float(np.max(np.abs(d))) or 1.0
        moved = pos + (amp / peak) * d
        for j, view in enumerate(views):
            ax = axs[k, j]
            u, v = VIEW_AXES[view]
            extent[view] += [pos[:, [u, v]], moved[:, [u, v]]]
            if view != "top":
                ax.axhline(ground, color="0.4", lw=0.8)
                extent[view].append(np.array([[pos[:, u].min(), ground]]))
            for b in drawn:
                idx = np.where(body == b)[0]
                label = body_names[b] if b < len(body_names) else str(b)
                colour = f"C{b % 10}"
                if view == "side":
                    idx = idx[np.argsort(pos[idx, 0], kind="stable")]
                    ax.plot(pos[idx, 0], pos[idx, 2], "-", color="0.7", lw=1.6, marker=".", ms=3, gid=f"rest:{label}")
                    one_point = np.ptp(pos[idx, 0]) < 1e-9   # a body drawn as a point (a seat, an axle): a square
                    line, = ax.plot(moved[idx, 0], moved[idx, 2], "-", color=colour, lw=1.6,
                                    marker="s" if one_point else ".", ms=5 if one_point else 3,
                                    gid=f"mode{m.index}:{label}")
                else:
                    rest_h, move_h = _hull(pos[idx][:, [u, v]]), _hull(moved[idx][:, [u, v]])
                    ax.plot(rest_h[:, 0], rest_h[:, 1], "-", color="0.75", lw=1.2, marker=".", ms=2,
                            gid=f"rest:{label}:{view}")
                    line, = ax.plot(move_h[:, 0], move_h[:, 1], "-", color=colour, lw=1.4,
                                    marker="s" if len(move_h) == 1 else ".", ms=5 if len(move_h) == 1 else 2,
                                    gid=f"mode{m.index}:{label}:{view}")
                drawn[b] = drawn[b] or line
            for i in tyre_pts:
                if view != "top":
                    ax.plot([moved[i, u], pos[i, u]], [moved[i, v], ground], "-", color="k", lw=0.7)
                ax.plot(moved[i, u], moved[i, v], "o", mfc="none", mec="k", ms=6,
                        gid=f"tyre:{names[i][5:]}" + ("" if view == "side" else f":{view}"))
            if j == 0:
                ax.set_title(f"mode {m.index}: {m.undamped_hz:.2f} Hz, ζ = {m.damping_ratio:.2f}, {m.dominant}",
                             fontsize=FONT)
    # One scale per view (equal on both axes), the same in every row.
    for j, view in enumerate(views):
        pts = np.concatenate(extent[view])
        pad = 0.06 * max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 0.5)
        for k in range(len(chosen)):
            ax = axs[k, j]
            ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
            ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
            ax.set_aspect("equal", adjustable="datalim")
            ax.tick_params(labelsize=TICK - 1)
        axs[-1, j].set_xlabel(f"{view}: {VIEW_LABELS[view][0]}", fontsize=FONT)
        axs[len(chosen) // 2, j].set_ylabel(VIEW_LABELS[view][1], fontsize=TICK)
        for k in range(len(chosen)):
            if k != len(chosen) // 2:
                axs[k, j].set_ylabel(VIEW_LABELS[view][1], fontsize=TICK)
    handles = [h for h in drawn.values() if h is not None]
    labels = [body_names[b] if b < len(body_names) else str(b) for b, h in drawn.items() if h is not None]
    if handles:   # the legend of bodies, beside the first row (the layout makes room for it)
        axs[0, -1].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=TICK - 1,
                          frameon=False, title="bodies", title_fontsize=TICK - 1)
    _title(fig, title if title is not None else f"{model.name}: mode shapes (largest displacement {amp:.2g} m)")
    return fig
