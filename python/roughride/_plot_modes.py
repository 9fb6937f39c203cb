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

def mode_shapes(model, modes=None, *, count: int = 6, scale: Optional[float] = None,
                title: Optional[str] = None):
    """Side views (x-z) of the model's first `count` modes (or `modes`: Mode
    objects or 1-based indices): each body a line through its points (sorted
    by x) at rest (grey) and displaced by the mode shape (coloured; the
    points' vertical and longitudinal displacements ``sketch["vertical"] @
    shape``, ``sketch["longitudinal"] @ shape`` from ``model.sketch``),
    largest displacement `scale` m (default 8 % of the vehicle's length),
    tyres as marks at their wheel points with a line to the ground."""
    if not hasattr(model, "sketch"):
        raise NotImplementedError("Model.sketch is missing from this roughride build (rebuild the package)")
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
    vertical = np.asarray(sketch["vertical"], dtype=float)
    longitudinal = np.asarray(sketch["longitudinal"], dtype=float)
    body_names = list(sketch["body_names"])
    tyre_pts = [i for i, p in enumerate(names) if p.startswith("tire:")]
    x, z = pos[:, 0], pos[:, 2]
    length = max(float(np.ptp(x)), 1e-3)
    height = max(float(np.ptp(z)), 1e-3)
    ground = min(0.0, float(z.min())) - (0.08 * height if tyre_pts and z[tyre_pts].min() <= 0 else 0.0)
    amp = scale if scale is not None else 0.08 * max(length, height)
    ncols = 2 if len(chosen) > 1 else 1
    nrows = math.ceil(len(chosen) / ncols)
    panel_h = max(1.2, min(2.4, WIDTH / ncols * (height + 2 * amp + abs(ground)) / (length + 2 * amp) + 0.7))
    fig = _new_figure(min(0.6 + panel_h * nrows, 9.8))
    axs = _axes(fig, nrows, ncols)
    xs_all, zs_all = [x, np.array([x.min(), x.max()])], [z, np.array([ground])]
    for k, ax in enumerate(axs.flat):
        if k >= len(chosen):
            ax.set_visible(False)
            continue
        m = chosen[k]
        shape = np.real(np.asarray(m.shape))
        dz, dxl = vertical @ shape, longitudinal @ shape
        peak = float(np.max(np.abs(np.concatenate([dz, dxl])))) or 1.0
        s = amp / peak
        xd, zd = x + s * dxl, z + s * dz
        xs_all.append(xd)
        zs_all.append(zd)
        ax.axhline(ground, color="0.4", lw=0.8)
        for b in sorted(set(body.tolist()) - {-1}):
            idx = np.where(body == b)[0]
            idx = idx[np.argsort(x[idx], kind="stable")]
            ax.plot(x[idx], z[idx], "-", color="0.7", lw=1.6, marker=".", ms=3,
                    gid=f"rest:{body_names[b] if b < len(body_names) else b}")
            one_point = np.ptp(x[idx]) < 1e-9      # a body drawn as a point (a seat, an axle): a square
            ax.plot(xd[idx], zd[idx], "-", color=f"C{b % 10}", lw=1.6, marker="s" if one_point else ".",
                    ms=5 if one_point else 3,
                    gid=f"mode{m.index}:{body_names[b] if b < len(body_names) else b}")
        for i in tyre_pts:
            ax.plot([xd[i], x[i]], [zd[i], ground], "-", color="k", lw=0.7)
            ax.plot(xd[i], zd[i], "o", mfc="none", mec="k", ms=6, gid=f"tyre:{names[i][5:]}")
        ax.set_title(f"mode {m.index}: {m.undamped_hz:.2f} Hz, ζ = {m.damping_ratio:.2f}, {m.dominant}",
                     fontsize=FONT)
    # the same limits in every panel, equal scales on x and z
    xa, za = np.concatenate(xs_all), np.concatenate(zs_all)
    pad = 0.05 * max(np.ptp(xa), np.ptp(za))
    for ax in axs.flat:
        ax.set_xlim(xa.min() - pad, xa.max() + pad)
        ax.set_ylim(za.min() - pad, za.max() + pad)
        ax.set_aspect("equal", adjustable="datalim")
    for ax in axs[-1, :]:
        ax.set_xlabel("x (m)", fontsize=FONT)
    for ax in axs[:, 0]:
        ax.set_ylabel("z (m)", fontsize=FONT)
    _title(fig, title if title is not None else f"{model.name}: mode shapes (largest displacement {amp:.2g} m)")
    return fig
