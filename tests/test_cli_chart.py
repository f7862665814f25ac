"""``gyrodyn chart two-rotor``: files, JSON summary, resume, local dask cluster, bad input."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from gyrodyn.cli.main import app
from gyrodyn.stability.lyapunov import ReciprocalVerdict

runner = CliRunner()

# 8 x 6 = 48 points around Koshlyakov's (30 kn, 4 min), 3 chunks of 16
AXES = ["--x", "speed=20kn:40kn:8", "--y", "circulation-period=3min:5min:6", "--chunk", "16"]


def _chart(*args: str):
    return runner.invoke(app, ["chart", "two-rotor", *args])


def _load(path) -> xr.Dataset:
    with xr.open_dataset(path, engine="netcdf4", mask_and_scale=False) as ds:
        return ds.load()


def _assert_same_data(a: xr.Dataset, b: xr.Dataset) -> None:
    assert set(a.data_vars) == set(b.data_vars) and len(a.data_vars) == 13
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name
    np.testing.assert_array_equal(a["x"].values, b["x"].values)
    np.testing.assert_array_equal(a["y"].values, b["y"].values)
    assert a.attrs == b.attrs


@pytest.fixture(scope="module")
def first(tmp_path_factory):
    """One run with every output: (directory, result, JSON summary, Dataset)."""
    d = tmp_path_factory.mktemp("chart")
    out, png, svg = d / "OUT.nc", d / "P.png", d / "S.svg"
    res = _chart(*AXES, "--out", str(out), "--png", str(png), "--svg", str(svg), "--json")
    assert res.exit_code == 0, res.output
    return d, res, json.loads(res.stdout), _load(out)


def test_chart_writes_the_files_and_a_json_summary(first):
    d, _, summary, ds = first
    out, png, svg = d / "OUT.nc", d / "P.png", d / "S.svg"
    for path in (out, png, svg):
        assert path.stat().st_size > 0, path
    assert png.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert ET.parse(svg).getroot().tag.endswith("svg")
    assert summary["files"] == [str(out), str(png), str(svg)]
    assert summary["points"] == 48
    counts = summary["verdicts"]
    assert set(counts) == {v.name for v in ReciprocalVerdict} | {"FAILED"}
    assert sum(counts.values()) == 48
    # the counts are those of the file
    for v in ReciprocalVerdict:
        assert counts[v.name] == int(np.sum(ds["verdict"].values == v.code)), v.name
    assert counts["STABLE"] > 0
    assert dict(ds.sizes) == {"y": 6, "x": 8}
    np.testing.assert_allclose(ds["x"].values, np.linspace(20, 40, 8), rtol=1e-14)
    np.testing.assert_allclose(ds["y"].values, np.linspace(3, 5, 6), rtol=1e-14)
    assert ds.attrs["chart_key"] == summary["chart_key"] and ds.attrs["chunk_size"] == 16
    # the default work directory, next to OUT
    parts = d / "OUT.nc.parts"
    assert sorted(p.name for p in parts.iterdir()) == [
        "chart.json",
        "chunk_000000.npz",
        "chunk_000001.npz",
        "chunk_000002.npz",
    ]


def test_rerun_resumes_with_identical_data(first):
    d, _, summary, ds = first
    parts = d / "OUT.nc.parts"
    mtimes = {p.name: p.stat().st_mtime_ns for p in parts.iterdir()}
    res = _chart(*AXES, "--out", str(d / "OUT.nc"), "--json")
    assert res.exit_code == 0, res.output
    again = json.loads(res.stdout)
    assert again["chart_key"] == summary["chart_key"]
    assert again["verdicts"] == summary["verdicts"]
    # nothing was recomputed: the chunk files are untouched
    assert {p.name: p.stat().st_mtime_ns for p in parts.iterdir()} == mtimes
    _assert_same_data(_load(d / "OUT.nc"), ds)


def test_dask_local_gives_identical_data(first, tmp_path):
    _, _, summary, ds = first
    out = tmp_path / "dask.nc"
    res = _chart(*AXES, "--out", str(out), "--dask-local", "2", "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["chart_key"] == summary["chart_key"]
    assert len(list((tmp_path / "dask.nc.parts").glob("chunk_*.npz"))) == 3
    _assert_same_data(_load(out), ds)


def test_text_summary(tmp_path):
    out = tmp_path / "c.nc"
    res = _chart(
        "--x", "speed=25kn:35kn:3", "--y", "circulation-period=3.5min:4.5min:2", "--out", str(out)
    )
    assert res.exit_code == 0, res.output
    assert "6 points; STABLE: 6" in res.stdout and "wrote" in res.stdout
    assert out.stat().st_size > 0


SMALL = ["--x", "speed=25kn:35kn:3", "--y", "circulation-period=3.5min:4.5min:2"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--x", "foo=0kn:10kn:3", "--y", SMALL[3]], "unknown parameter 'foo'"),
        (["--x", "speed=0kn:10kn:3", "--y", "depth=1m:2m:3"], "unknown parameter 'depth'"),
        (["--x", "speed0kn:10kn:3", "--y", SMALL[3]], "cannot read"),
        (["--x", "speed=0:10:3", "--y", SMALL[3]], "--x speed start"),
        (["--x", "speed=0kn:10kn:1", "--y", SMALL[3]], "COUNT"),
        (["--x", SMALL[1], "--y", "speed=1kn:2kn:3"], "--y"),
        ([*SMALL, "--latitude", "95deg"], "latitude"),
        ([*SMALL, "--latitude", "80"], "--latitude"),
        ([*SMALL, "--form", "weird"], "--form"),
        ([*SMALL, "--chunk", "0"], "--chunk"),
        ([*SMALL, "--rtol", "0.1"], "--rtol"),
        ([*SMALL, "--scheduler", "tcp://127.0.0.1:1", "--dask-local", "2"], "--scheduler"),
    ],
)
def test_bad_input_exit_2_without_traceback(tmp_path, args, needle):
    out = tmp_path / "c.nc"
    res = _chart(*args, "--out", str(out))
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit)
    assert needle in res.output
    assert "Traceback" not in res.output
    assert not out.exists() and not (tmp_path / "c.nc.parts").exists()


def test_workdir_of_another_chart_exit_2(tmp_path):
    work = tmp_path / "shared-parts"
    ok = _chart(*SMALL, "--out", str(tmp_path / "a.nc"), "--workdir", str(work))
    assert ok.exit_code == 0, ok.output
    files = sorted(p.name for p in work.iterdir())
    other = ["--x", "speed=25kn:35kn:4", "--y", SMALL[3]]
    res = _chart(*other, "--out", str(tmp_path / "b.nc"), "--workdir", str(work))
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit)
    assert "--workdir" in res.output and "another chart" in res.output
    assert "Traceback" not in res.output
    assert not (tmp_path / "b.nc").exists()
    assert sorted(p.name for p in work.iterdir()) == files
