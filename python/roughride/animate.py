"""roughride.animate: self-contained pages that animate a run or a model's
modes (docs/figures.md). Each page is one HTML file: the data inline as
JSON, drawn on canvases by an inline script, nothing fetched.

    import roughride, roughride.animate as ra
    m = roughride.load_model("quarter-car")
    ra.write(ra.modes_html(ra.modes_data(m)), "modes.html")
    r = roughride.simulate(m, "iso8608:C", 60, length=100, motion_frames=1500)
    ra.write(ra.run_html(r.motion), "run.html")

``roughride modes MODEL --html FILE`` and ``roughride simulate … --html
FILE`` write the same pages. A page opened with ``#t=SECONDS`` (a run) or
``#phase=DEGREES`` (modes) starts paused there.
"""

from __future__ import annotations

import html
import json
from collections.abc import Mapping
from typing import Any, Optional

from ._plot_base import atomic_write_text

__all__ = ["run_html", "modes_html", "modes_data", "write"]


def write(text: str, path) -> None:
    """Writes a page atomically (a temporary name in the same folder, then renamed)."""
    atomic_write_text(path, text)


def modes_data(model) -> dict:
    """What ``modes --html`` draws, from a loaded model: its sketch and each
    mode's point displacements (the library's ``sketch_json`` and
    ``mode_sketch_json``)."""
    from . import _core

    modes = _core.mode_sketch_json(model)
    notes = list(_core.modal_notes(model))
    return {"model": model.name, "dof": model.dof, "sketch": _core.sketch_json(model), "modes": modes,
            "notes": notes}


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _json(data: Mapping) -> str:
    # Inside <script type="application/json">: "</" must not close the element.
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/")


_STYLE = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:1.5em auto;max-width:1000px;color:#222;
padding:0 1em}h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.4em}p.note{color:#555;font-size:.92em}
.views{display:flex;gap:8px;flex-wrap:wrap}.view{border:1px solid #ccc;background:#fff}
.view canvas{display:block}.cap{font-size:.85em;color:#444;text-align:center;padding:2px}
.controls{display:flex;align-items:center;gap:12px;margin:.6em 0}.controls input[type=range]{flex:1}
button{font-size:1em;padding:.2em .9em}table{border-collapse:collapse;font-size:.9em}
td,th{border:1px solid #ccc;padding:.2em .6em;text-align:right}th{background:#f3f3f3}
td.l,th.l{text-align:left}.legend span{display:inline-block;margin-right:1em;font-size:.85em}
.legend i{display:inline-block;width:1.2em;height:.25em;vertical-align:middle;margin-right:.3em}
"""

# Shared drawing code: views with equal scales, body outlines (convex hulls), wheels.
_COMMON_JS = r"""
const D = JSON.parse(document.getElementById('data').textContent);
const COLORS = ['#1f77b4','#ff7f0e','#2ca02c','#d62728','#9467bd','#8c564b','#e377c2','#7f7f7f','#bcbd22','#17becf'];
const VIEWS = {side: [0, 2], front: [1, 2], top: [0, 1]};
function hull(pts) {
  const p = pts.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lo = [], hi = [];
  for (const q of p) { while (lo.length >= 2 && cross(lo[lo.length - 2], lo[lo.length - 1], q) <= 0) lo.pop(); lo.push(q); }
  for (let i = p.length - 1; i >= 0; --i) {
    const q = p[i];
    while (hi.length >= 2 && cross(hi[hi.length - 2], hi[hi.length - 1], q) <= 0) hi.pop();
    hi.push(q);
  }
  hi.pop(); lo.pop();
  return lo.concat(hi);
}
function makeView(canvas, box) {
  // box: [umin, umax, vmin, vmax] in m; one scale on both axes.
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height, pad = 14;
  const s = Math.min((w - 2 * pad) / Math.max(box[1] - box[0], 1e-6), (h - 2 * pad) / Math.max(box[3] - box[2], 1e-6));
  const cu = (box[0] + box[1]) / 2, cv = (box[2] + box[3]) / 2;
  return {ctx, w, h, s, px: (u, v) => [w / 2 + (u - cu) * s, h / 2 - (v - cv) * s]};
}
function drawBodies(view, axes, pos, bodies) {
  const ctx = view.ctx;
  for (const [b, idx] of bodies) {
    const pts = idx.map(i => [pos[i][axes[0]], pos[i][axes[1]]]);
    const outline = hull(pts).map(q => view.px(q[0], q[1]));
    ctx.strokeStyle = COLORS[b % 10]; ctx.fillStyle = COLORS[b % 10];
    ctx.lineWidth = 2;
    if (outline.length >= 2) {
      ctx.beginPath(); ctx.moveTo(outline[0][0], outline[0][1]);
      for (const q of outline.slice(1)) ctx.lineTo(q[0], q[1]);
      if (outline.length > 2) ctx.closePath();
      ctx.globalAlpha = 0.12; if (outline.length > 2) ctx.fill(); ctx.globalAlpha = 1; ctx.stroke();
    }
    // A body of one point (a seat, an axle, a quarter car's body) is a square that shows.
    const mark = idx.length === 1 ? 5 : 2;
    for (const q of pts) { const [x, y] = view.px(q[0], q[1]); ctx.fillRect(x - mark, y - mark, 2 * mark, 2 * mark); }
  }
}
function drawWheels(view, name, pos, tires, radius) {
  const ctx = view.ctx;
  ctx.strokeStyle = '#222'; ctx.lineWidth = 1.5;
  for (const t of tires) {
    if (t.point < 0) continue;
    // A point tyre has no radius: its wheel is drawn reaching the ground from its centre at rest.
    const c = pos[t.point], r = (t.radius_m > 0 ? t.radius_m : Math.max(D.sketch.rest[t.point][2], radius / 3));
    ctx.beginPath();
    if (name === 'side') {
      const [x, y] = view.px(c[0], c[2]); ctx.arc(x, y, r * view.s, 0, 2 * Math.PI);
    } else if (name === 'front') {
      const [x, y] = view.px(c[1] - 0.1, c[2] + r), [x2, y2] = view.px(c[1] + 0.1, c[2] - r);
      ctx.rect(x, y, x2 - x, y2 - y);
    } else {
      const [x, y] = view.px(c[0] - r, c[1] + 0.1), [x2, y2] = view.px(c[0] + r, c[1] - 0.1);
      ctx.rect(x, y, x2 - x, y2 - y);
    }
    ctx.stroke();
  }
}
function bodyGroups(sketch) {
  const m = new Map();
  sketch.body.forEach((b, i) => { if (b >= 0 && !sketch.points[i].startsWith('tire:')) { if (!m.has(b)) m.set(b, []); m.get(b).push(i); } });
  return [...m.entries()];
}
function legend(el, sketch) {
  el.innerHTML = sketch.body_names.map((n, b) => '<span><i style="background:' + COLORS[b % 10] + '"></i>' +
    n.replace(/[&<>]/g, c => ({'&': '&amp;', '<': '&lt;', '>': '&gt;'}[c])) + '</span>').join('') +
    '<span><i style="background:#222"></i>wheels</span>';
}
function hashValue(key) {
  const m = new RegExp('[#&]' + key + '=([-0-9.eE]+)').exec(location.hash);
  return m ? parseFloat(m[1]) : null;
}
"""


def _page(title: str, body: str, data: Mapping, script: str) -> str:
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{_e(title)}</title>"
            f"<style>{_STYLE}</style></head><body><h1>{_e(title)}</h1>{body}"
            f"<script type=\"application/json\" id=\"data\">{_json(data)}</script>"
            f"<script>{_COMMON_JS}{script}</script></body></html>\n")


# ----------------------------------------------------------------------------- modes

_MODES_JS = r"""
const groups = bodyGroups(D.sketch);
const rest = D.sketch.rest;
const n = rest.length;
let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (const p of rest) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5);
const amp = 0.06 * size;   // the largest displacement drawn, m
const radius = 0.3;
for (let k = 0; k < 3; ++k) { lo[k] -= amp + radius; hi[k] += amp + radius; }
lo[2] = Math.min(lo[2], -0.05);
document.getElementById('amp').textContent = amp.toPrecision(2);
legend(document.getElementById('legend'), D.sketch);
const cards = [];
for (const mode of D.modes) {
  const views = {};
  for (const name of Object.keys(VIEWS)) {
    const canvas = document.getElementById('m' + mode.index + '-' + name);
    const a = VIEWS[name];
    views[name] = makeView(canvas, [lo[a[0]], hi[a[0]], lo[a[1]], hi[a[1]]]);
  }
  cards.push({mode, views});
}
let phase = 0, playing = true, last = null;
const given = hashValue('phase');
if (given !== null) { phase = given * Math.PI / 180; playing = false; }
function draw() {
  const f = Math.sin(phase);
  for (const {mode, views} of cards) {
    const d = mode.displacement;
    const pos = rest.map((p, i) => [p[0] + amp * f * d[3 * i], p[1] + amp * f * d[3 * i + 1], p[2] + amp * f * d[3 * i + 2]]);
    for (const name of Object.keys(VIEWS)) {
      const v = views[name];
      v.ctx.clearRect(0, 0, v.w, v.h);
      if (name !== 'top') {   // the ground
        const [x0, y0] = v.px(-1e3, 0), [x1] = v.px(1e3, 0);
        v.ctx.strokeStyle = '#888'; v.ctx.lineWidth = 1; v.ctx.beginPath(); v.ctx.moveTo(x0, y0); v.ctx.lineTo(x1, y0); v.ctx.stroke();
      }
      drawBodies(v, VIEWS[name], pos, groups);
      drawWheels(v, name, pos, D.sketch.tires, radius);
    }
  }
  document.getElementById('phase').textContent = Math.round((phase * 180 / Math.PI) % 360);
}
function tick(now) {
  if (playing) { if (last !== null) phase += 2 * Math.PI * (now - last) / 1500; last = now; draw(); }
  else last = null;
  requestAnimationFrame(tick);
}
document.getElementById('play').addEventListener('click', () => {
  playing = !playing; document.getElementById('play').textContent = playing ? 'pause' : 'play';
});
document.getElementById('play').textContent = playing ? 'pause' : 'play';
draw();
requestAnimationFrame(tick);
"""


def modes_html(data: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The animated page of a model's modes: `data` as ``modes_data`` (or the
    ``modes --html`` result) — each mode in three views (side x–z, front y–z,
    top x–y) with a legend of bodies, play and pause; a table of the modes."""
    inputs = dict(inputs or {})
    modes = list(data["modes"])
    if not modes:
        raise ValueError("the model has no modes to animate")
    rows = "".join(
        f"<tr><td>{m['index']}</td><td>{m['undamped_hz']:.4g}</td><td>{m['damped_hz']:.4g}</td>"
        f"<td>{m['damping_ratio']:.3f}</td><td class=\"l\">{_e(m['dominant'])}</td></tr>" for m in modes)
    body = [f"<p>{_e(data['model'])}: {len(modes)} modes about the static equilibrium. Each moves as "
            f"sin(ωt) times its shape, one cycle in 1.5 s whatever its frequency; the largest displacement drawn "
            f"is <span id=\"amp\"></span> m. Views: side (x forward to the right, z up), front (y, the vehicle's "
            f"left, to the right), top (x to the right, y up).</p>",
            '<div class="controls"><button id="play">pause</button><span>phase <span id="phase">0</span>°</span>'
            '</div><div class="legend" id="legend"></div>',
            *[f"<p class=\"note\">Note: {_e(n)}.</p>" for n in data.get("notes", [])],
            "<table><tr><th>mode</th><th>undamped Hz</th><th>damped Hz</th><th>ζ –</th>"
            f"<th class=\"l\">dominant</th></tr>{rows}</table>"]
    for m in modes:
        body.append(f"<h2>Mode {m['index']}: {m['undamped_hz']:.3g} Hz, ζ = {m['damping_ratio']:.2f}, "
                    f"{_e(m['dominant'])}</h2><div class=\"views\">")
        for name, w in (("side", 380), ("front", 220), ("top", 340)):
            body.append(f'<div class="view"><canvas id="m{m["index"]}-{name}" width="{w}" height="200"></canvas>'
                        f'<div class="cap">{name}</div></div>')
        body.append("</div>")
    if inputs.get("command"):
        body.append(f"<p class=\"note\">Made by <code>{_e(inputs['command'])}</code> (roughride "
                    f"{_e(inputs.get('version', ''))}).</p>")
    return _page(f"roughride modes: {data['model']}", "".join(body), data, _MODES_JS)


# ----------------------------------------------------------------------------- a run

_RUN_JS = r"""
const S = D.sketch, M = D.motion;
const groups = bodyGroups(S);
const rest = S.rest, np = rest.length, nt = M.tires, nf = M.t.length, nc = M.channels.length;
const radius = 0.3;
// Which tyre is the front one (offset 0), and where it sits in the vehicle frame.
let front = 0;
S.tires.forEach((t, i) => { if (t.offset_m < S.tires[front].offset_m) front = i; });
const xFront = S.tires.length && S.tires[front].point >= 0 ? rest[S.tires[front].point][0] : 0;
// The road strip's elevation on the run's reference (the road under the front tyre at the start).
const strip = D.road && D.road.x && D.road.x.length ? D.road : null;
const stripNames = strip ? Object.keys(strip.tracks) : [];
function stripAt(track, s) {
  const x = strip.x, z = strip.tracks[track];
  if (s <= x[0]) return z[0];
  if (s >= x[x.length - 1]) return z[z.length - 1];
  let a = 0, b = x.length - 1;
  while (b - a > 1) { const m = (a + b) >> 1; if (x[m] <= s) a = m; else b = m; }
  return z[a] + (z[b] - z[a]) * (s - x[a]) / (x[b] - x[a]);
}
const trackOf = t => (strip && strip.tracks[t.track] ? t.track : stripNames[0]);
const ref = strip && nt ? stripAt(trackOf(S.tires[front]), M.x[0] - S.tires[front].offset_m) - M.road[front] : 0;
// Vertical exaggeration: the motion's and the road's range made a tenth of the vehicle's size.
let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (const p of rest) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5);
let span = 0;
for (let i = 0; i < M.displacement.length; ++i) span = Math.max(span, Math.abs(M.displacement[i]));
for (let i = 0; i < M.road.length; ++i) span = Math.max(span, Math.abs(M.road[i]));
const scale = span > 0 ? Math.min(200, Math.max(1, Math.round(0.1 * size / span))) : 1;
document.getElementById('scale').textContent = scale;
const margin = 0.15 * size + radius;
const boxes = {side: [lo[0] - margin - 2, hi[0] + margin + 2, Math.min(lo[2], 0) - 0.25 * size, hi[2] + margin],
               front: [lo[1] - margin, hi[1] + margin, Math.min(lo[2], 0) - 0.25 * size, hi[2] + margin]};
const views = {};
for (const name of Object.keys(boxes)) views[name] = makeView(document.getElementById('v-' + name), boxes[name]);
legend(document.getElementById('legend'), S);
// The traces: each channel in its own band, with its range.
const tc = document.getElementById('traces'), tctx = tc.getContext('2d');
const shown = Math.min(nc, 6), band = tc.height / Math.max(shown, 1);
const ranges = [];
for (let c = 0; c < shown; ++c) {
  let a = Infinity, b = -Infinity;
  for (let f = 0; f < nf; ++f) { const v = M.values[f * nc + c]; a = Math.min(a, v); b = Math.max(b, v); }
  if (!(b > a)) { a -= 1; b += 1; }
  ranges.push([a, b]);
}
function drawTraces(frame) {
  tctx.clearRect(0, 0, tc.width, tc.height);
  const left = 170, w = tc.width - left - 8;
  tctx.font = '11px sans-serif';
  for (let c = 0; c < shown; ++c) {
    const [a, b] = ranges[c], top = c * band + 4, h = band - 8;
    tctx.strokeStyle = '#ddd'; tctx.strokeRect(left, top, w, h);
    tctx.fillStyle = '#222';
    const unit = (M.channels[c].unit || '–').replace('^2', '²').replace('^3', '³');
    tctx.fillText(M.channels[c].name + ' (' + unit + ')', 4, top + 12);
    tctx.fillStyle = '#666';
    tctx.fillText(a.toPrecision(3) + ' to ' + b.toPrecision(3), 4, top + 26);
    tctx.strokeStyle = COLORS[c % 10]; tctx.lineWidth = 1; tctx.beginPath();
    for (let f = 0; f < nf; ++f) {
      const x = left + w * f / Math.max(nf - 1, 1), y = top + h - h * (M.values[f * nc + c] - a) / (b - a);
      if (f === 0) tctx.moveTo(x, y); else tctx.lineTo(x, y);
    }
    tctx.stroke();
  }
  const x = left + w * frame / Math.max(nf - 1, 1);
  tctx.strokeStyle = '#d00'; tctx.lineWidth = 1.5; tctx.beginPath(); tctx.moveTo(x, 0); tctx.lineTo(x, tc.height); tctx.stroke();
}
function drawFrame(frame) {
  const base = frame * np * 3;
  const pos = rest.map((p, i) => [p[0] + scale * M.displacement[base + 3 * i], p[1] + scale * M.displacement[base + 3 * i + 1],
                                  p[2] + scale * M.displacement[base + 3 * i + 2]]);
  const X = M.x[frame];
  // Side view: the road under the vehicle scrolls by; the vehicle stays.
  const v = views.side;
  v.ctx.clearRect(0, 0, v.w, v.h);
  if (strip) {
    stripNames.forEach((name, k) => {
      v.ctx.strokeStyle = k ? '#aaa' : '#555'; v.ctx.lineWidth = 1.2; v.ctx.beginPath();
      const b = boxes.side;
      for (let u = b[0]; u <= b[1]; u += (b[1] - b[0]) / 400) {
        const s = X + (u - xFront), [x, y] = v.px(u, scale * (stripAt(name, s) - ref));
        if (u === b[0]) v.ctx.moveTo(x, y); else v.ctx.lineTo(x, y);
      }
      v.ctx.stroke();
    });
  } else {
    const [x0, y0] = v.px(-1e3, 0), [x1] = v.px(1e3, 0);
    v.ctx.strokeStyle = '#555'; v.ctx.beginPath(); v.ctx.moveTo(x0, y0); v.ctx.lineTo(x1, y0); v.ctx.stroke();
  }
  drawBodies(v, VIEWS.side, pos, groups);
  drawWheels(v, 'side', pos, S.tires, radius);
  // Front view: the road under each tyre as a short ground line.
  const f = views.front;
  f.ctx.clearRect(0, 0, f.w, f.h);
  S.tires.forEach((t, i) => {
    if (t.point < 0) return;
    const y = rest[t.point][1], z = scale * M.road[frame * nt + i];
    const [a, b] = f.px(y - 0.25, z), [c] = f.px(y + 0.25, z);
    f.ctx.strokeStyle = '#555'; f.ctx.lineWidth = 2; f.ctx.beginPath(); f.ctx.moveTo(a, b); f.ctx.lineTo(c, b); f.ctx.stroke();
  });
  drawBodies(f, VIEWS.front, pos, groups);
  drawWheels(f, 'front', pos, S.tires, radius);
  drawTraces(frame);
  document.getElementById('clock').textContent = 't = ' + M.t[frame].toFixed(3) + ' s, x = ' + X.toFixed(2) + ' m';
  slider.value = frame;
}
const slider = document.getElementById('slider');
slider.max = nf - 1;
let frame = 0, playing = true, last = null, clock = M.t[0];
const given = hashValue('t');
if (given !== null) {
  playing = false;
  while (frame + 1 < nf && M.t[frame + 1] <= given + 1e-9) ++frame;
}
function tick(now) {
  if (playing) {
    if (last !== null) clock += (now - last) / 1000 * parseFloat(document.getElementById('rate').value);
    last = now;
    if (clock > M.t[nf - 1]) clock = M.t[0];
    while (frame + 1 < nf && M.t[frame + 1] <= clock) ++frame;
    if (M.t[frame] > clock) frame = 0;
    drawFrame(frame);
  } else last = null;
  requestAnimationFrame(tick);
}
const play = document.getElementById('play');
play.textContent = playing ? 'pause' : 'play';
play.addEventListener('click', () => { playing = !playing; clock = M.t[frame]; play.textContent = playing ? 'pause' : 'play'; });
slider.addEventListener('input', () => { frame = parseInt(slider.value, 10); clock = M.t[frame]; drawFrame(frame); });
drawFrame(frame);
requestAnimationFrame(tick);
"""


def run_html(data: Mapping, inputs: Optional[Mapping] = None) -> str:
    """The animated page of a run: `data` as ``simulate --html`` writes it
    (or ``SimulationResult.motion``): the model's sketch in side and front
    views, its wheels and the road under them, the displacements scaled (the
    factor on the page), play, pause, a time slider and a speed choice, and
    the channels' traces with a moving cursor."""
    inputs = dict(inputs or {})
    m = data["motion"]
    frames = len(m["t"])
    if frames < 2:
        raise ValueError("the run has fewer than two frames to animate")
    dec = int(m.get("decimation", 1))
    rate = float(m.get("frame_rate_hz", 0))
    channels = m.get("channels", [])
    what = "on the rig" if data.get("rig") else f"at {float(data.get('speed_kmh', 0)):.4g} km/h over {data.get('road_source', '?')}"
    notes = [f"{_e(data['model'])} {_e(what)}: {frames} frames over {float(m['t'][-1]) - float(m['t'][0]):.4g} s."]
    if dec > 1:
        notes.append(f"The run is decimated for the page: one frame in {dec} of its output samples "
                     f"({rate:.4g} frames per second of simulated time); the traces show the same frames.")
    if len(channels) > 6:
        notes.append(f"The traces show the first 6 of the run's {len(channels)} channels.")
    notes.append("Displacements and the road are drawn <span id=\"scale\"></span> times their size (the vehicle "
                 "at its true size), so that the motion shows; the road scrolls under the vehicle.")
    body = [f"<p>{' '.join(notes)}</p>",
            '<div class="controls"><button id="play">pause</button><input type="range" id="slider" min="0" '
            'value="0" step="1" aria-label="time"><span id="clock"></span><label>speed <select id="rate">'
            '<option value="0.1">0.1×</option><option value="0.25">0.25×</option><option value="1" selected>1×'
            '</option><option value="4">4×</option></select></label></div>',
            '<div class="legend" id="legend"></div>',
            '<div class="views"><div class="view"><canvas id="v-side" width="620" height="260"></canvas>'
            '<div class="cap">side (x forward to the right, z up)</div></div>'
            '<div class="view"><canvas id="v-front" width="300" height="260"></canvas>'
            '<div class="cap">front (y, the vehicle\'s left, to the right)</div></div></div>',
            f'<h2>Channels</h2><canvas id="traces" width="940" height="{90 * max(1, min(len(channels), 6))}" '
            'class="view"></canvas>']
    if inputs.get("command"):
        body.append(f"<p class=\"note\">Made by <code>{_e(inputs['command'])}</code> (roughride "
                    f"{_e(inputs.get('version', ''))}).</p>")
    return _page(f"roughride simulate: {data['model']}", "".join(body), data, _RUN_JS)
