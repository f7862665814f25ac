"""A self-contained HTML page of a reproduction: published vs computed, per paper.

One file, no network needed to view it: the style is inline, figures are embedded as SVG
text (``figures``), and nothing is fetched. The content comes from the result dictionaries
of :mod:`gyrodyn.reproduce` (the same that ``results.json`` holds).
"""

from __future__ import annotations

import base64
import datetime
from html import escape

from gyrodyn.report.text import _fmt

__all__ = ["STATEMENTS", "reproduction_page"]

#: The problem each paper solves, in two sentences, for the page's readers.
STATEMENTS = {
    "merkin1961": (
        "A gyroframe (gyro-horizon-compass) whose suspension point moves with the ship: the "
        "precession equations by the Routh-function method, the first integral as a Lyapunov "
        "function, and stability of the operating point if and only if the trihedron's rate "
        "omega stays below the Schuler frequency nu."
    ),
    "koshlyakov1959": (
        "A two-rotor gyrocompass on a ship circulating at 70-80 deg latitude: the circulation "
        "makes the coefficients periodic; the monodromy matrix and Lyapunov's criterion for the "
        "reciprocal characteristic equation decide stability, with an instability band "
        "nu^2 < Omega^2 < p^2."
    ),
    "kuzmina1985": (
        "The drift of a gimbaled astatic gyroscope: successive approximations with rigorous "
        "error bounds enclose the drift over a nutation period, compared with the Magnus mean "
        "drift."
    ),
}

_STYLE = """
body { font-family: sans-serif; max-width: 72rem; margin: 2rem auto; padding: 0 1rem;
       color: #222; line-height: 1.4; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.25rem; margin-top: 2.5rem; }
table { border-collapse: collapse; width: 100%; font-size: 0.85rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.4rem; vertical-align: top; }
th { background: #f0f0f0; text-align: left; }
td.num { font-family: monospace; white-space: nowrap; }
td.expr { font-family: monospace; font-size: 0.75rem; max-width: 22rem; overflow-wrap: anywhere; }
.scroll { overflow-x: auto; }
td.ok { color: #176317; font-weight: bold; } td.fail { color: #b00020; font-weight: bold; }
.cite { color: #555; font-style: italic; } .note { color: #555; font-size: 0.8rem; }
figure { display: inline-block; vertical-align: top; max-width: 34rem; margin: 1rem 1rem 0 0; }
figure img { max-width: 100%; height: auto; } figcaption { font-size: 0.85rem; }
"""


def _cell(value) -> str:
    text = _fmt(value, limit=240, digits=10)
    # a formula or an array wraps inside its column; a number stays on one line
    kind = "num" if len(text) <= 28 else "expr"
    return f"<td class='{kind}'>{escape(text)}</td>"


def _checks_table(checks: list[dict]) -> str:
    head = "".join(
        f"<th>{h}</th>"
        for h in ("check", "eq.", "published", "computed", "rel. diff", "ok", "tolerance")
    )
    rows = []
    for ch in checks:
        rd = ch.get("rel_diff")
        ok = bool(ch["ok"])
        note = ch.get("note") or ""
        rows.append(
            "<tr class='check'>"
            f"<td>{escape(ch['name'])}"
            + (f"<div class='note'>{escape(note)}</div>" if note else "")
            + "</td>"
            f"<td>{escape(str(ch['equation']))}</td>"
            f"{_cell(ch['published'])}"
            f"{_cell(ch['computed'])}"
            f"<td class='num'>{'-' if rd is None else f'{rd:.1e}'}</td>"
            f"<td class='{'ok' if ok else 'fail'}'>{'ok' if ok else 'FAIL'}</td>"
            f"<td class='note'>{escape(str(ch.get('tolerance', '')))}</td>"
            "</tr>"
        )
    return (
        f"<div class='scroll'><table><thead><tr>{head}</tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table></div>"
    )


def _figure(fig) -> str:
    # an <img> with a data URI: nothing to fetch, and the browser reports whether it decoded
    data = base64.b64encode(fig.svg.encode("utf-8")).decode("ascii")
    links = " ".join(
        f"<a href='{escape(path)}'>{escape(path.rsplit('.', 1)[-1].upper())}</a>"
        for path in fig.files
    )
    return (
        f"<figure id='fig-{escape(fig.key)}'>"
        f"<img src='data:image/svg+xml;base64,{data}' alt='{escape(fig.caption)}'>"
        f"<figcaption>{escape(fig.caption)}"
        + (f" <span class='note'>Data: {links}</span>" if links else "")
        + "</figcaption></figure>"
    )


def _section(name: str, result: dict, figures: list) -> str:
    parts = [f"<section id='{escape(name)}'>", f"<h2>{escape(name)}</h2>"]
    parts.append(f"<p class='cite'>{escape(result.get('citation', ''))}</p>")
    if name in STATEMENTS:
        parts.append(f"<p>{escape(STATEMENTS[name])}</p>")
    checks = result.get("checks", [])
    passed = sum(bool(c["ok"]) for c in checks)
    parts.append(f"<p>{passed} of {len(checks)} published values reproduced.</p>")
    parts.append(_checks_table(checks))
    if result.get("misprints"):
        items = "".join(
            f"<li><b>{escape(eq)}</b>: {escape(text)}</li>"
            for eq, text in result["misprints"].items()
        )
        parts.append(f"<h3>The printed text</h3><ul>{items}</ul>")
    if isinstance(result.get("discrepancy"), dict) and "explanation" in result["discrepancy"]:
        parts.append(
            "<h3>Printed vs physical parameters</h3>"
            f"<p>{escape(result['discrepancy']['explanation'])}</p>"
        )
    if figures:
        parts.append("<h3>Figures</h3>")
    for fig in figures:
        parts.append(_figure(fig))
    parts.append("</section>")
    return "\n".join(parts)


def reproduction_page(results: dict[str, dict], figures: dict[str, list] | None = None) -> str:
    """The HTML text of ``index.html``.

    Parameters
    ----------
    results : dict
        Paper name -> result dictionary of :mod:`gyrodyn.reproduce` (with ``checks``).
    figures : dict, optional
        Paper name -> list of :class:`gyrodyn.report.figures.RenderedFigure` (anything with
        ``key``, ``caption``, ``svg`` and ``files``). Each SVG is embedded as a data URI; the
        data files are linked relative to the page.
    """
    figures = figures or {}
    total = sum(len(r.get("checks", [])) for r in results.values())
    passed = sum(bool(c["ok"]) for r in results.values() for c in r.get("checks", []))
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    toc = "".join(f"<li><a href='#{escape(n)}'>{escape(n)}</a></li>" for n in results)
    body = "\n".join(_section(n, r, figures.get(n, [])) for n, r in results.items())
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<title>gyrodyn reproduction</title>"
        f"<style>{_STYLE}</style></head><body>"
        "<h1>gyrodyn: reproduction of Merkin 1961, Koshlyakov 1959 and Kuzmina 1985</h1>"
        f"<p>{passed} of {total} published values reproduced; generated {stamp}.</p>"
        f"<ul>{toc}</ul>\n{body}\n</body></html>\n"
    )
