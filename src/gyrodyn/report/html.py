"""A self-contained HTML page of a reproduction: published vs computed, per paper.

One file, no network needed to view it: the style is inline, figures are embedded as SVG
text (``figures``), formulas are MathML (rendered by the browser, no script), and nothing is
fetched. The content comes from the result dictionaries of :mod:`gyrodyn.reproduce` (the
same that ``results.json`` holds).

Each check is shown with its status (:attr:`gyrodyn.reproduce.checks.Check.status`): "ok"
(reproduced), "misprint" (the print is wrong; the evidence is in the row) or "FAIL"; each
paper counts the three.
"""

from __future__ import annotations

import base64
import datetime
import re
from functools import cache
from html import escape

from gyrodyn.report.text import _fmt
from gyrodyn.reproduce.checks import status_of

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
td.math { max-width: 19rem; min-width: 9rem; }
td.math math { font-size: 0.95rem; math-style: normal; } td.math .matrix.wide math { font-size: 0.72rem; }
td.name { min-width: 9rem; } td.tol { min-width: 7rem; }
.terms { line-height: 1.9; }
.matrix { display: inline-grid; gap: 0.15rem 0.7rem; padding: 0.1rem 0.35rem; align-items: center;
          border-left: 2px solid #555; border-right: 2px solid #555; border-radius: 4px; }
.scroll { overflow-x: auto; }
.badge { display: inline-block; padding: 0 0.45em; border-radius: 0.6em; font-weight: bold;
         white-space: nowrap; }
.badge.ok { color: #176317; background: #e3f3e3; }
.badge.misprint { color: #7a4a00; background: #fde9c4; }
.badge.fail { color: #fff; background: #b00020; }
tr[data-status='misprint'] > td, tr.evidence > td { background: #fff8ea; }
tr[data-status='misprint'] > td { border-bottom: none; }
tr.evidence > td { border-top: none; color: #5a3a00; font-size: 0.8rem; }
.counts .ok { color: #176317; } .counts .misprint { color: #7a4a00; }
.counts .fail { color: #b00020; }
.cite { color: #555; font-style: italic; } .note { color: #555; font-size: 0.8rem; }
figure { display: inline-block; vertical-align: top; max-width: 100%; margin: 1rem 1rem 0 0; }
figure img { max-width: 100%; height: auto; } figcaption { font-size: 0.85rem; max-width: 60rem; }
"""


# --- formulas as MathML ---------------------------------------------------------------------

#: A SymPy string (``sympy.sstr``) and nothing else: names, numbers, operators, brackets.
_EXPR_CHARS = re.compile(r"^[A-Za-z0-9_\s+\-*/().,\[\]<>=]+$")
#: Prose, not a formula: two operands side by side with only a space between them.
_PROSE = re.compile(r"[A-Za-z0-9_)\]]\s+[A-Za-z0-9_(\[]")
_NAME = re.compile(r"[A-Za-z_]\w*")
#: What an expression cell may call; every other name is a symbol (or, called, a function).
_FUNCTIONS = ("sin", "cos", "tan", "cot", "sqrt", "exp", "log", "Abs", "sign", "Matrix")
#: Split a formula into separately wrapping pieces when its text is longer than this.
_SPLIT_CHARS = 36


def _as_expr(value):
    """The SymPy object that the cell's text prints, or None where it is not a formula."""
    if not isinstance(value, str):
        return None
    text = value.strip()
    if (
        not text
        or not _EXPR_CHARS.match(text)
        or _PROSE.search(text)
        or not re.search(r"[A-Za-z]", text)
        or not re.search(r"[-+*/()<>=]", text)
        or re.search(r"[A-Za-z_]\.|\.[A-Za-z_]", text)  # attribute access: not SymPy output
        or text in ("True", "False")
    ):
        return None
    import sympy as sp
    from sympy.parsing.sympy_parser import auto_number, parse_expr

    known = {name: getattr(sp, name) for name in _FUNCTIONS}
    known |= {"pi": sp.pi, "Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational}
    names: dict[str, object] = {}
    for m in _NAME.finditer(text):
        name = m.group()
        if name in known or name in names:
            continue
        called = text[m.end() :].lstrip().startswith("(")
        names[name] = sp.Function(name) if called else sp.Symbol(name)
    try:
        # every name is bound above, so nothing else is reachable from the text
        expr = parse_expr(text, local_dict=names, global_dict=known, transformations=(auto_number,))
    except Exception:
        return None
    if isinstance(expr, sp.Basic | sp.MatrixBase) and not isinstance(expr, sp.Number):
        return expr
    return None


@cache
def _printer():
    """MathML presentation (:func:`sympy.printing.mathml.mathml`'s printer), with ``x_dot``
    as x with a dot and undefined functions (``N(epsilon)``) under their own names."""
    import sympy as sp
    from sympy.core.function import AppliedUndef
    from sympy.printing.mathml import MathMLPresentationPrinter

    class Printer(MathMLPresentationPrinter):
        def _print_Symbol(self, sym, style="plain"):
            if sym.name.endswith("_dot") and len(sym.name) > 4:
                base = super()._print_Symbol(sp.Symbol(sym.name[:-4]), style)
                # not accent="true": Chromium then sets the dot into tall letters (beta)
                over = self.dom.createElement("mover")
                dot = self.dom.createElement("mo")
                dot.appendChild(self.dom.createTextNode("\u02d9"))
                over.appendChild(base)
                over.appendChild(dot)
                return over
            return super()._print_Symbol(sym, style)

        def _print_Function(self, e):
            if not isinstance(e, AppliedUndef):
                return super()._print_Function(e)
            mrow = self.dom.createElement("mrow")
            mrow.appendChild(self._print_Symbol(sp.Symbol(e.func.__name__)))
            mrow.appendChild(self._paren_comma_separated(*e.args))
            return mrow

    return Printer()


def _ml(expr) -> str:
    return _printer().doprint(expr)


def _pieces(expr, depth: int = 0) -> list[str]:
    """``expr`` as MathML fragments, each a whole number of terms or factors, to be set as
    separate ``<math>`` elements so that a long formula wraps between them."""
    import sympy as sp

    if depth > 6 or len(sp.sstr(expr)) <= _SPLIT_CHARS:
        return [_ml(expr)]
    if isinstance(expr, sp.Add):
        out: list[str] = []
        for i, term in enumerate(expr.as_ordered_terms()):
            negative = term.could_extract_minus_sign()
            sub = _pieces(-term if negative else term, depth + 1)
            if i or negative:
                sub[0] = f"<mo>{'-' if negative else '+'}</mo>" + sub[0]
            out += sub
        return out
    if isinstance(expr, sp.Mul):
        num, den = sp.fraction(expr)
        if den != 1:
            inner = _pieces(num, depth + 1)
            if len(inner) == 1:
                return [_ml(expr)]
            head = f"<mfrac><mn>1</mn>{_ml(den)}</mfrac><mo>(</mo>"
            return [head + inner[0], *inner[1:-1], inner[-1] + "<mo>)</mo>"]
        factors = expr.as_ordered_factors()
        k = next((i for i, f in enumerate(factors) if isinstance(f, sp.Add)), None)
        if k is None:
            return [_ml(expr)]
        inner = _pieces(factors[k], depth + 1)
        before, after = factors[:k], factors[k + 1 :]
        if before == [sp.Integer(-1)]:
            pre = "<mo>-</mo>"
        else:
            pre = _ml(sp.Mul(*before)) if before else ""
        post = _ml(sp.Mul(*after)) if after else ""
        if len(inner) == 1:
            return [pre + "<mo>(</mo>" + inner[0] + "<mo>)</mo>" + post]
        return [pre + "<mo>(</mo>" + inner[0], *inner[1:-1], inner[-1] + "<mo>)</mo>" + post]
    if isinstance(expr, sp.core.relational.Relational):
        op = escape({">": ">", "<": "<", ">=": "\u2265", "<=": "\u2264", "==": "="}.get(
            expr.rel_op, expr.rel_op
        ))  # fmt: skip
        rhs = _pieces(expr.rhs, depth + 1)
        return [*_pieces(expr.lhs, depth + 1), f"<mo>{op}</mo>" + rhs[0], *rhs[1:]]
    return [_ml(expr)]


def _math(expr) -> str:
    """HTML for ``expr``: inline MathML pieces that wrap; a matrix as a bracketed grid."""
    import sympy as sp

    def run(e) -> str:
        return "<span class='terms'>" + " ".join(
            f"<math display='inline'><mrow>{piece}</mrow></math>" for piece in _pieces(e)
        ) + "</span>"  # fmt: skip

    if isinstance(expr, sp.MatrixBase):
        cells = "".join(f"<span class='entry'>{run(e)}</span>" for e in expr)
        return (
            f"<span class='matrix{' wide' if expr.cols > 2 else ''}' "
            f"style='grid-template-columns: repeat({expr.cols}, auto)'>"
            f"{cells}</span>"
        )
    return run(expr)


def _cell(value) -> str:
    expr = _as_expr(value)
    if expr is not None:
        # the full formula, as mathematics; its SymPy text stays at hand as the tooltip
        text = " ".join(str(value).split())
        return f"<td class='math' title='{escape(text)}'>{_math(expr)}</td>"
    text = _fmt(value, limit=2000, digits=10)
    # a formula or an array wraps inside its column; a number stays on one line
    kind = "num" if len(text) <= 28 else "expr"
    return f"<td class='{kind}'>{escape(text)}</td>"


# --- the tables ------------------------------------------------------------------------------

#: The badge of each status: its label and CSS class.
_BADGES = {"ok": ("ok", "ok"), "misprint": ("misprint", "misprint"), "failed": ("FAIL", "fail")}


def _counts(checks: list[dict]) -> dict[str, int]:
    counts = {"ok": 0, "misprint": 0, "failed": 0}
    for ch in checks:
        counts[status_of(ch)] += 1
    return counts


def _counts_text(checks: list[dict]) -> str:
    """ "N reproduced, M misprints found, K failed (of T published values)", as HTML."""
    c = _counts(checks)
    return (
        f"<span class='counts'><span class='ok'>{c['ok']} reproduced</span>, "
        f"<span class='misprint'>{c['misprint']} misprint{'' if c['misprint'] == 1 else 's'} "
        f"found</span>, <span class='fail'>{c['failed']} failed</span></span> "
        f"(of {len(checks)} published values)"
    )


def _checks_table(checks: list[dict]) -> str:
    head = "".join(
        f"<th>{h}</th>"
        for h in ("check", "eq.", "published", "computed", "rel. diff", "status", "tolerance")
    )
    rows = []
    for ch in checks:
        rd = ch.get("rel_diff")
        status = status_of(ch)
        label, css = _BADGES[status]
        note = ch.get("note") or ""
        evidence = ""
        if status == "misprint":
            # the evidence spans the table under its row: what is printed, what is derived,
            # how it was decided
            detail = ""
            evidence = (
                f"<tr class='evidence'><td colspan='7'><b>Misprint</b> (published: the "
                f"printed value or its reading; computed: the derivation). {escape(note)}"
                "</td></tr>"
            )
        else:
            detail = f"<div class='note'>{escape(note)}</div>" if note else ""
        rows.append(
            f"<tr class='check' data-status='{status}'>"
            f"<td class='name'>{escape(ch['name'])}{detail}</td>"
            f"<td>{escape(str(ch['equation']))}</td>"
            f"{_cell(ch['published'])}"
            f"{_cell(ch['computed'])}"
            f"<td class='num'>{'-' if rd is None else f'{rd:.1e}'}</td>"
            f"<td class='status'><span class='badge {css}'>{label}</span></td>"
            f"<td class='note tol'>{escape(str(ch.get('tolerance', '')))}</td>"
            "</tr>" + evidence
        )
    return (
        f"<div class='scroll'><table><thead><tr>{head}</tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table></div>"
    )


#: CSS pixels per point: the browser's 96 px per inch over 72 pt per inch.
_PX_PER_PT = 96 / 72


def _natural_size(svg: str) -> str:
    """``width`` and ``height`` attributes (CSS px) of the SVG's own size, so that a figure is
    shown at its drawn size (its fonts at their point sizes) unless the page is narrower."""
    root = re.search(r"<svg\b[^>]*>", svg)
    if root is None:
        return ""
    size = dict(re.findall(r'\b(width|height)="([\d.]+)pt"', root.group(0)))
    if set(size) != {"width", "height"}:
        return ""
    return " ".join(f"{k}='{round(float(v) * _PX_PER_PT)}'" for k, v in sorted(size.items()))


def _figure(fig) -> str:
    # an <img> with a data URI: nothing to fetch, and the browser reports whether it decoded
    data = base64.b64encode(fig.svg.encode("utf-8")).decode("ascii")
    size = _natural_size(fig.svg)
    links = " ".join(
        f"<a href='{escape(path)}'>{escape(path.rsplit('.', 1)[-1].upper())}</a>"
        for path in fig.files
    )
    return (
        f"<figure id='fig-{escape(fig.key)}'>"
        f"<img src='data:image/svg+xml;base64,{data}' {size} alt='{escape(fig.caption)}'>"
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
    parts.append(f"<p>{_counts_text(checks)}.</p>")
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
    every = [c for r in results.values() for c in r.get("checks", [])]
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    toc = "".join(f"<li><a href='#{escape(n)}'>{escape(n)}</a></li>" for n in results)
    body = "\n".join(_section(n, r, figures.get(n, [])) for n, r in results.items())
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<title>gyrodyn reproduction</title>"
        f"<style>{_STYLE}</style></head><body>"
        "<h1>gyrodyn: reproduction of Merkin 1961, Koshlyakov 1959 and Kuzmina 1985</h1>"
        f"<p>{_counts_text(every)}; generated {stamp}.</p>"
        f"<ul>{toc}</ul>\n{body}\n</body></html>\n"
    )
