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
