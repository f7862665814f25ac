"""Figures of the reproduction page: data files beside the page, SVG drawings, captions."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
import xarray as xr

from gyrodyn.report.figures import render_figures
from gyrodyn.reproduce import FIGURES, PAPERS, Figure


def _sine() -> xr.Dataset:
    t = np.linspace(0.0, 10.0, 51)
    return xr.Dataset(
        {"x": ("t", np.sin(t), {"units": "rad", "long_name": "angle"})},
        coords={"t": ("t", t, {"units": "s", "long_name": "time"})},
        attrs={"title": "a sine", "source": "test", "amplitude": 1.0},
    )


def _plot(ds):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot(ds["t"], ds["x"])
    return fig, ax


def test_render_writes_netcdf_csv_and_standalone_svg(tmp_path):
    """The data round-trip through NetCDF and CSV; the drawing is a well-formed SVG document;
    a caption given as a function is evaluated on the figure's own dataset."""
    fig = Figure("sine", lambda ds: f"amplitude {ds.attrs['amplitude']:g} rad", _sine, _plot)
    (r,) = render_figures("paper", (fig,), tmp_path)
    assert r.caption == "amplitude 1 rad"
    assert r.files == ("data/paper/sine.nc", "data/paper/sine.csv")
    back = xr.open_dataset(tmp_path / r.files[0])
    np.testing.assert_array_equal(back["x"].values, _sine()["x"].values)
    assert back["x"].attrs["units"] == "rad"
    rows = (tmp_path / r.files[1]).read_text().splitlines()
    assert rows[0] == "t,x" and len(rows) == 52
    root = ET.fromstring(r.svg.encode())
    assert root.tag.endswith("svg")


def test_figure_keys_are_file_names():
    with pytest.raises(ValueError, match="letters, digits"):
        Figure("bad key/..", "c", _sine, _plot)


def test_every_paper_has_figures_with_unique_keys():
    """Each paper's page has figures, at least two per paper."""
    assert set(FIGURES) == set(PAPERS)
    for paper, figures in FIGURES.items():
        keys = [f.key for f in figures]
        assert len(figures) >= 2, paper
        assert len(set(keys)) == len(keys), paper


# --- readable at the page's width ------------------------------------------------------------

#: The page's content width (``max-width: 72rem`` at 16 px per rem), in inches at 96 px/inch:
#: a figure up to this wide is shown at its drawn size, its fonts at their point sizes.
PAGE_WIDTH_IN = 72 * 16 / 96
#: The smallest font (pt) readable at 1:1 on a screen: 8 pt = 10.7 CSS px.
MIN_FONT_PT = 8.0


@pytest.fixture(scope="module")
def drawn():
    """Every figure of the page, drawn (Agg) from its dataset: (paper, key, fig)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs = []
    for paper, figures in FIGURES.items():
        for f in figures:
            fig, _ = f.plot(f.compute())
            fig.canvas.draw()
            figs.append((paper, f.key, fig))
    yield figs
    for *_, fig in figs:
        plt.close(fig)


def _data_points(ax, renderer):
    """Per line of the axes: the display coordinates of its data points inside the axes'
    limits, its marker radius (px) and whether it has markers."""
    out = []
    x0, x1 = sorted(ax.get_xlim())
    y0, y1 = sorted(ax.get_ylim())
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        x, y = (np.asarray(v, dtype=float) for v in line.get_data())
        if x.size == 1 and y.size > 1:
            x = np.full_like(y, x[0])
        if y.size == 1 and x.size > 1:
            y = np.full_like(x, y[0])
        if line.get_transform() != ax.transData:  # axhline/axvline span the axes: not data
            continue
        ok = np.isfinite(x) & np.isfinite(y) & (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
        marker = line.get_marker() not in (None, "None", "", " ")
        radius = line.get_markersize() / 2 * renderer.points_to_pixels(1.0) if marker else 0.0
        pts = ax.transData.transform(np.column_stack([x[ok], y[ok]])) if ok.any() else []
        out.append((line, pts, radius, marker))
    return out


def test_figures_fit_the_page_with_readable_fonts(drawn):
    """Each figure is at most the page's width (so it is shown 1:1) and no text on it is
    smaller than 8 pt."""
    import matplotlib.text as mtext

    for paper, key, fig in drawn:
        renderer = fig.canvas.get_renderer()
        width_in = fig.get_tightbbox(renderer).width
        assert width_in <= PAGE_WIDTH_IN, (paper, key, width_in)
        sizes = [
            t.get_fontsize()
            for t in fig.findobj(mtext.Text)
            if t.get_visible() and t.get_text().strip()
        ]
        assert min(sizes) >= MIN_FONT_PT, (paper, key, min(sizes))


def test_legends_cover_no_data_and_no_marker_is_cut(drawn):
    """A legend inside an axes covers none of its data points; every marker drawn inside an
    axes is whole (its centre at least a marker radius from the edges)."""
    for paper, key, fig in drawn:
        renderer = fig.canvas.get_renderer()
        for ax in fig.axes:
            box = ax.get_window_extent(renderer)
            legend = ax.get_legend()
            points = _data_points(ax, renderer)
            if legend is not None:
                lbox = legend.get_window_extent(renderer)
                if lbox.overlaps(box):
                    for line, pts, _, _ in points:
                        inside = [p for p in pts if lbox.contains(*p)]
                        assert not inside, (paper, key, line.get_label(), inside[:3])
            for line, pts, radius, marker in points:
                if not marker or not len(pts):
                    continue
                px, py = np.asarray(pts).T
                margin = np.minimum.reduce([px - box.x0, box.x1 - px, py - box.y0, box.y1 - py])
                assert margin.min() >= radius - 0.5, (paper, key, line.get_label(), margin.min())
