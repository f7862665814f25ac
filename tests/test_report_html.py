"""The self-contained HTML page of ``gyrodyn reproduce --out DIR`` (DIR/index.html)."""

from __future__ import annotations

import json
from html import escape
from html.parser import HTMLParser

from typer.testing import CliRunner

from gyrodyn.cli.main import app
from gyrodyn.report.html import STATEMENTS, reproduction_page


class _Page(HTMLParser):
    """Collects check rows, their cells, sections and every external reference."""

    def __init__(self):
        super().__init__()
        self.rows, self.sections, self.external, self.local = [], [], [], []
        self.images = []
        self._row = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for key in ("src", "href"):
            ref = attrs.get(key) or ""
            if not ref or ref.startswith(("#", "data:")):
                continue
            # a relative link to a file beside the page (the data behind a figure) is local;
            # anything with a scheme, or rooted, would need more than the directory
            if ":" in ref or ref.startswith("/"):
                self.external.append(ref)
            else:
                self.local.append(ref)
        if tag == "img":
            self.images.append(attrs.get("src") or "")
        if tag == "section":
            self.sections.append(attrs.get("id"))
        if tag == "tr" and attrs.get("class") == "check":
            self._row = []
        if tag == "td" and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "td" and self._row is not None and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        if tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _parse(text: str) -> _Page:
    page = _Page()
    page.feed(text)
    page.close()
    return page


def test_page_has_one_row_per_check_and_escapes_markup():
    """Synthetic results: every check is one table row with its equation, values, relative
    difference and verdict; markup in names is escaped, not interpreted; nothing external."""
    results = {
        "koshlyakov1959": {
            "citation": "V. N. Koshlyakov, PMM 23(5), 1959",
            "checks": [
                {"name": "A1 <first>", "equation": "(4.16)", "published": -2.848,
                 "computed": -2.84810, "ok": True, "rel_diff": 3.6e-5, "tolerance": "rel 1e-4"},
                {"name": "m", "equation": "(4.13)", "published": 1.4e-3, "computed": 2e-3,
                 "ok": False, "rel_diff": 0.43, "tolerance": "rel 1e-5", "note": "a note"},
            ],
            "misprints": {"(4.17)": "two lines merged in the print"},
        }
    }  # fmt: skip
    text = reproduction_page(results)
    page = _parse(text)
    assert page.sections == ["koshlyakov1959"]
    assert len(page.rows) == 2
    assert page.rows[0][0] == "A1 <first>" and "<first>" not in text  # escaped
    assert page.rows[0][1] == "(4.16)" and page.rows[0][5] == "ok"
    assert page.rows[1][5] == "FAIL" and page.rows[1][4] == "4.3e-01"
    assert "1 reproduced</span>, <span class='misprint'>0 misprints found</span>" in text
    assert "1 failed</span></span> (of 2 published values)" in text
    assert "two lines merged in the print" in text and escape(STATEMENTS["koshlyakov1959"]) in text
    assert page.external == []


def test_reproduce_out_writes_the_page_of_every_check(tmp_path):
    """``gyrodyn reproduce kuzmina1985 --out DIR``: index.html lists every check of
    results.json (Kuzmina 1985) with its published and computed values, self-contained."""
    res = CliRunner().invoke(app, ["reproduce", "kuzmina1985", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    results = json.loads((tmp_path / "results.json").read_text())
    page = _parse((tmp_path / "index.html").read_text(encoding="utf-8"))
    checks = results["kuzmina1985"]["checks"]
    assert page.sections == ["kuzmina1985"]
    assert [r[0].split("  ")[0] for r in page.rows] and len(page.rows) == len(checks)
    for row, ch in zip(page.rows, checks, strict=True):
        assert row[0].startswith(" ".join(ch["name"].split()))
        assert row[1] == ch["equation"]
        assert row[5] == {"ok": "ok", "misprint": "misprint", "failed": "FAIL"}[ch["status"]]
    assert page.external == []
    # every figure is embedded, every data file it links to is there
    assert page.images and all(src.startswith("data:image/svg+xml;base64,") for src in page.images)
    assert page.local and all((tmp_path / ref).is_file() for ref in page.local)


_LABEL = {"ok": "ok", "misprint": "misprint", "failed": "FAIL"}


def test_misprints_have_their_own_badge_count_and_evidence():
    """A misprint row is neither reproduced nor failed: its own badge, its own count, and its
    evidence in a row of its own under it; a dict without ``status`` follows ``ok``."""
    results = {
        "kuzmina1985": {
            "checks": [
                {"name": "a", "equation": "(1)", "published": 1.0, "computed": 1.0, "ok": True,
                 "rel_diff": 0.0, "tolerance": "rel 1e-4", "status": "ok"},
                {"name": "b", "equation": "(2)", "published": 7.695e-6, "computed": 7.6953e-6,
                 "ok": True, "rel_diff": 3.9e-5, "tolerance": "rel 1e-4", "status": "misprint",
                 "note": "printed 7.695e-8; derived 7.695e-6; decided by the hierarchy"},
                {"name": "c", "equation": "(3)", "published": 2.0, "computed": 3.0, "ok": False,
                 "rel_diff": 0.5, "tolerance": "rel 1e-4", "status": "failed"},
                {"name": "d", "equation": "(4)", "published": 2.0, "computed": 2.0, "ok": True,
                 "rel_diff": 0.0, "tolerance": "rel 1e-4"},
            ]
        }
    }  # fmt: skip
    text = reproduction_page(results)
    page = _parse(text)
    assert [r[5] for r in page.rows] == ["ok", "misprint", "FAIL", "ok"]
    counts = (
        "<span class='ok'>2 reproduced</span>, <span class='misprint'>1 misprint found</span>, "
        "<span class='fail'>1 failed</span>"
    )
    assert text.count(counts) == 2  # the paper and the page
    assert "class='badge misprint'" in text and "data-status='misprint'" in text
    evidence = text.split("<tr class='evidence'>", 1)[1].split("</tr>", 1)[0]
    assert "printed 7.695e-8; derived 7.695e-6; decided by the hierarchy" in evidence


def test_symbolic_cells_are_mathml_and_prose_stays_text():
    """Formula cells (SymPy strings) become MathML, whole (no cut), with x_dot as a dotted x
    and a matrix as a grid; prose, numbers and ranges stay text."""
    from gyrodyn.report.html import _as_expr, _cell

    long = " + ".join(f"H_{k}*alpha_dot*sin(beta)*cos(epsilon)" for k in range(2, 30))
    cell = _cell(long)
    assert cell.startswith("<td class='math'") and cell.count("<math") > 5  # it wraps
    assert "..." not in cell and "<mi>29</mi>" in cell  # the full expression (H_29)
    assert "<mover><mi>&#945;</mi><mo>&#729;</mo></mover>" in cell  # alpha, dotted
    assert "<mi>N</mi>" in _cell("2*H*sin(epsilon) + N(epsilon)")  # not sympy's N, not 'n'
    matrix = _cell("Matrix([[cos(alpha), -sin(alpha)], [sin(alpha), cos(alpha)]])")
    assert "class='matrix'" in matrix and matrix.count("<math") == 4
    assert "&gt;" in _cell("F - R*m*omega**2 - m*v**2/R > 0")
    for text in ("stable", "-2.848, 3.809 (3 decimals)", "[-0.204, 0.076] 1/s (published)",
                 "nu^2 < Omega0^2 < p^2", "b = 0.2001, a c = 0.008882", "0", "True",
                 "equations 1, 2, 4 with (5.1): ['0', '0', '0']", "x.__class__"):  # fmt: skip
        assert _as_expr(text) is None, text
        assert "<math" not in _cell(text)


def test_merkin_symbolic_rows_are_mathml():
    """On the page of Merkin 1961 every symbolic row shows published and derived formulas as
    MathML; the misprinted cross terms of (6.5) carry the misprint badge."""
    from gyrodyn.reproduce.merkin1961 import reproduce_merkin1961

    result = reproduce_merkin1961()
    text = reproduction_page({"merkin1961": result})
    rows = text.split("<tr class='check'")[1:]
    by_name = {r.split("<td class='name'>", 1)[1].split("<", 1)[0]: r for r in rows}
    for name in ("direction cosines", "precession equation for beta", "first integral V"):
        assert by_name[name].count("<td class='math'") == 2, name
    row = by_name["V - V(0): coefficient of alpha_gamma"]
    assert "badge misprint" in row and "<math" in row
