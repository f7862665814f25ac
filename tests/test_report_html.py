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
    assert "1 of 2 published values reproduced" in text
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
        assert row[5] == ("ok" if ch["ok"] else "FAIL")
    assert page.external == []
    # every figure is embedded, every data file it links to is there
    assert page.images and all(src.startswith("data:image/svg+xml;base64,") for src in page.images)
    assert page.local and all((tmp_path / ref).is_file() for ref in page.local)
