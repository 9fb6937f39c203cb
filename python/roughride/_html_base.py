"""The building blocks of roughride's HTML pages (roughride.report and the
network view): the style sheet, escaping, numbers to their precision,
tables, inline SVG figures, verdict sentences, the inputs section and the
page around them."""

from __future__ import annotations

import datetime
import html
import io
import json
import math
from collections.abc import Mapping
from typing import Any, Sequence

import numpy as np

import roughride

_CSS = """
body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;font-size:14px;color:#222;max-width:60em;margin:2em auto;
padding:0 1em;line-height:1.4}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.2em .5em;
text-align:right}th{background:#f0f0f0}td.l,th.l{text-align:left}
.scroll{overflow-x:auto}figure{margin:1em 0}figure svg{max-width:100%;height:auto}figcaption{font-size:.9em;color:#555}
.verdict{margin:.3em 0}.bad{color:#a00}.warn{color:#a60}.ok{color:#060}
code,pre{font-family:DejaVu Sans Mono,monospace;font-size:.9em;background:#f6f6f6}pre{padding:.5em;overflow-x:auto;
white-space:pre-wrap}
"""


# ---- building blocks ---------------------------------------------------------

def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _num(v: Any, digits: int = 4) -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    try:
        f = float(v)
    except (TypeError, ValueError):
        return _e(v)
    if math.isnan(f):
        return "–"
    if 10 ** digits <= abs(f) < 1e9:  # 27318 to 4 digits: 27320, not 2.732e+04
        return str(int(round(f, digits - 1 - int(math.floor(math.log10(abs(f)))))))
    return f"{f:.{digits}g}"


class _Shown(str):
    """A number already written to the precision it has: a table prints it as is."""


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]], left: int = 1) -> str:
    """A table (scrolling sideways when wider than the page); the first
    `left` columns are text (left-aligned); numbers to 4 significant digits,
    unless written already (_Shown)."""
    out = ['<div class="scroll"><table><tr>']
    out += [f'<th class="l">{_e(h)}</th>' if i < left else f"<th>{_e(h)}</th>" for i, h in enumerate(headers)]
    out.append("</tr>")
    for row in rows:
        out.append("<tr>")
        for i, v in enumerate(row):
            if i < left:
                out.append(f'<td class="l">{_e(v)}</td>')
            else:
                out.append(f"<td>{_e(v) if isinstance(v, _Shown) else _num(v)}</td>")
        out.append("</tr>")
    out.append("</table></div>")
    return "".join(out)


def _svg(fig) -> str:
    """A matplotlib Figure as inline SVG: no XML declaration or DOCTYPE, text
    as paths (no font is needed to show it), no metadata (no date: the same
    run gives the same file)."""
    import matplotlib

    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "path", "svg.hashsalt": "roughride"}):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    text = buf.getvalue()
    start = text.find("<svg")
    return text[start:] if start >= 0 else text


def _figure(fig, caption: str) -> str:
    return f"<figure>{_svg(fig)}<figcaption>{_e(caption)}</figcaption></figure>"


def _figure_or_note(make, caption: str) -> str:
    """A figure, or a sentence saying why it is missing (a report is still
    written when one figure cannot be drawn from the data at hand)."""
    try:
        return _figure(make(), caption)
    except (ValueError, KeyError, TypeError) as e:
        return f'<p class="warn">{_e(caption)}: not drawn ({_e(e)}).</p>'


def _verdict(css: str, text: str) -> str:
    return f'<p class="verdict {css}">{text}</p>'


def _inputs_section(inputs: Mapping) -> str:
    rows = []
    for k, v in inputs.items():
        if k in ("command", "version"):
            continue
        if v in (None, "", [], {}):
            continue
        rows.append((k, json.dumps(v, ensure_ascii=False) if isinstance(v, (dict, list)) else str(v)))
    parts = ["<h2>Inputs</h2>"]
    if inputs.get("command"):
        parts.append(f"<p>To repeat this run:</p><pre>{_e(inputs['command'])}</pre>")
    if rows:
        parts.append(_table(("input", "value"), rows, left=2))
    parts.append(f"<p>roughride {_e(inputs.get('version', roughride.__version__))}, report written "
                 f"{_e(datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC'))}.</p>")
    return "".join(parts)


def _page(title: str, body: Sequence[str]) -> str:
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{_e(title)}</h1>" + "".join(body) + "</body></html>\n")
