"""Stability charts over a parameter plane (gyrodyn.sweep): axes, chunks, resume, dask, Dataset.

The model is Koshlyakov 1959's two-rotor gyrocompass on circulations. Most tests share one
12 x 10 chart over speed 0-90 kn and circulation period 12-20 min at 80 deg (a Krein tongue of
UNSTABLE_COMPLEX points lies inside it), cut into 8 chunks of 16 points.
"""

from __future__ import annotations

import io
import json
import math
import shutil
import time
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

import gyrodyn.sweep.chart as chart_mod
from gyrodyn.analysis.two_rotor import analyze_two_rotor
from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import GyrodynWarning, InputError
from gyrodyn.models.two_rotor_gyrocompass import TwoRotorGyrocompass
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.plotting.chart import VERDICT_COLOURS, plot_stability_chart
from gyrodyn.stability.floquet import MonodromyStatus
from gyrodyn.stability.lyapunov import ReciprocalVerdict, lyapunov_region
from gyrodyn.sweep import Axis, Chart, evaluate_chunk, run_chart
from gyrodyn.sweep.chart import FIELDS

SPACE = TWO_ROTOR.space
DEFAULTS = SPACE.defaults()
PARAMETERS = SPACE.names
KNOT = 1852.0 / 3600.0  # m/s, by definition of the knot
STABLE = ReciprocalVerdict.STABLE.code
COMPLEX = ReciprocalVerdict.UNSTABLE_COMPLEX.code
# A1, A2 of one point from two integrations that need not take the same steps (a batched
# engine may share its steps within a chunk; the Taylor fast path steps per point): each
# integration's global error over one period is within some 10-100 rtol (the library's own
# error_estimate stays below 1e-8 at rtol = 1e-10 on these charts), so the two may differ by
# about twice that; A1 and A2 are O(1) here, hence the same number relative and absolute.
CONSISTENCY = 100.0  # times chart.rtol, relative and absolute


def _tongue_chart(chunk_size: int = 16) -> Chart:
    return Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:90kn:12", SPACE, "--x"),
        Axis.parse("circulation-period=12min:20min:10", SPACE, "--y"),
        chunk_size=chunk_size,
    )


def _small_chart(**kw) -> Chart:
    """Koshlyakov's neighbourhood, 4 x 3 points: cheap (short periods)."""
    kw.setdefault("chunk_size", 5)
    return Chart(
        TWO_ROTOR,
        Axis.parse(kw.pop("x", "speed=25kn:35kn:4"), SPACE, "--x"),
        Axis.parse(kw.pop("y", "circulation-period=3.5min:4.5min:3"), SPACE, "--y"),
        choices={"form": kw.pop("form")} if "form" in kw else {},
        **kw,
    )


def _compass() -> TwoRotorGyrocompass:
    return TwoRotorGyrocompass(DEFAULTS["Pl"], DEFAULTS["s"], DEFAULTS["2B"], EARTH)


def _single(chart: Chart, iy: int, ix: int):
    """The single-point analysis (``gyrodyn floquet two-rotor``) at one grid point."""
    p = chart.point_parameters(iy * chart.shape[1] + ix, iy * chart.shape[1] + ix + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GyrodynWarning)
        return analyze_two_rotor(
            TwoRotorGyrocompass(p["Pl"][0], p["s"][0], p["2B"][0], EARTH),
            float(p["latitude"][0]),
            float(p["speed"][0]),
            float(p["circulation-period"][0]),
            form=chart.choices["form"],
            initial_course_rad=float(p["initial-course"][0]),
            rtol=chart.rtol,
        ).solution


def _assert_same_data(a: xr.Dataset, b: xr.Dataset) -> None:
    """Bit for bit: every data variable, the coordinates and the attributes."""
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        assert a[name].dtype == b[name].dtype, name
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name
    xr.testing.assert_identical(a, b)


def _files(workdir) -> set[str]:
    return {p.name for p in workdir.iterdir()}


@pytest.fixture(scope="module")
def tongue(tmp_path_factory):
    """(chart, its work directory, Dataset) of a clean in-process run."""
    chart = _tongue_chart()
    work = tmp_path_factory.mktemp("tongue") / "parts"
    return chart, work, run_chart(chart, work)


# ---------------------------------------------------------------------------- Axis.parse
def test_axis_parse_si_and_display_values():
    a = Axis.parse("speed=0kn:40kn:5", SPACE)
    np.testing.assert_allclose(a.display, [0, 10, 20, 30, 40], rtol=1e-14, atol=1e-13)
    np.testing.assert_allclose(a.values, np.array([0, 10, 20, 30, 40]) * KNOT, rtol=1e-14)
    assert a.name == "speed" and a.parameter is SPACE["speed"]
    assert a.describe() == {
        "name": "speed",
        "unit": "kn",
        "start": 0.0,
        "stop": pytest.approx(40.0, rel=1e-14),  # kn -> m/s -> kn
        "count": 5,
    }

    t = Axis.parse("circulation-period=240s:6min:3", SPACE, "--y")  # any unit in, minutes shown
    np.testing.assert_allclose(t.values, [240, 300, 360], rtol=1e-14)
    np.testing.assert_allclose(t.display, [4, 5, 6], rtol=1e-14)

    lat = Axis.parse("latitude=10deg:80deg:3", SPACE)
    np.testing.assert_allclose(lat.values, np.radians([10, 45, 80]), rtol=1e-14)
    np.testing.assert_allclose(lat.display, [10, 45, 80], rtol=1e-14)

    # gram-force torques (the paper's units): 1 gf cm = 9.80665e-5 N m
    pl = Axis.parse("Pl=4000gf*cm:5000gf*cm:3", SPACE)
    np.testing.assert_allclose(pl.values, np.array([4000, 4500, 5000]) * 9.80665e-5, rtol=1e-14)
    np.testing.assert_allclose(pl.display, [4000, 4500, 5000], rtol=1e-14)

    spaced = Axis.parse(" speed = 0 kn : 40 kn : 5 ", SPACE)
    np.testing.assert_array_equal(spaced.values, a.values)


@pytest.mark.parametrize(
    ("spec", "needle"),
    [
        ("foo=0kn:40kn:5", "unknown parameter 'foo'"),
        ("speed0kn:40kn:5", "cannot read"),
        ("speed=0kn:40kn", "cannot read"),
        ("speed=0kn:40kn:2.5", "cannot read"),
        ("speed=0kn:40kn:-3", "cannot read"),
        ("speed=0kn:40kn:1", "COUNT = 1"),
        ("speed=0kn:40kn:0", "COUNT = 0"),
        ("speed=40kn:20kn:5", "stop <= start"),
        ("speed=20kn:20kn:5", "stop <= start"),
        ("speed=0:40:5", "has no unit"),
        ("speed=0kn:40:5", "has no unit"),
        ("speed=0min:4min:3", "dimension"),
        ("circulation-period=1kn:2kn:3", "dimension"),
    ],
)
def test_axis_parse_errors_name_the_option(spec, needle):
    with pytest.raises(InputError) as exc:
        Axis.parse(spec, SPACE, "--y")
    assert exc.value.parameter.startswith("--y")
    assert str(exc.value).startswith("--y")
    assert needle in str(exc.value)


# --------------------------------------------------------------------------- Chart checks
LAT90 = math.radians(90.0)


@pytest.mark.parametrize(
    ("kwargs", "parameter"),
    [
        ({"y": "speed=10kn:20kn:3"}, "y"),
        ({"fixed": {"latitude": LAT90}}, "latitude"),
        ({"fixed": {"latitude": -LAT90}}, "latitude"),
        ({"fixed": {"latitude": LAT90}, "form": "full"}, "latitude"),
        ({"fixed": {"latitude": 0.0}}, "latitude"),
        ({"fixed": {"latitude": 0.0}, "form": "exact"}, "latitude"),
        ({"y": "latitude=0deg:80deg:3"}, "latitude"),
        ({"y": "latitude=10deg:90deg:3", "form": "full"}, "--y latitude stop"),
        ({"x": "latitude=-5deg:5deg:3"}, "latitude"),
        (
            {"y": "latitude=70deg:80deg:3", "fixed": {"circulation-period": 0.0}},
            "circulation-period",
        ),
        ({"y": "circulation-period=0min:4min:3"}, "--y circulation-period start"),
        ({"y": "circulation-period=-1min:4min:3"}, "--y circulation-period start"),
        ({"x": "speed=-5kn:5kn:3"}, "--x speed start"),
        ({"fixed": {"Pl": 0.0}}, "Pl"),
        ({"fixed": {"s": -1.0}}, "s"),
        ({"fixed": {"2B": 0.0}}, "2B"),
        ({"fixed": {"depth": 1.0}}, "depth"),
        ({"form": "weird"}, "form"),
        ({"rtol": 0.0}, "rtol"),
        ({"rtol": -1e-10}, "rtol"),
        ({"rtol": 1e-2}, "rtol"),
        ({"chunk_size": 0}, "chunk_size"),
        ({"chunk_size": 1_000_001}, "chunk_size"),
    ],
)
def test_chart_validation(kwargs, parameter):
    with pytest.raises(InputError) as exc:
        _small_chart(**kwargs)
    assert exc.value.parameter == parameter


def test_chart_accepts_the_edges_of_its_domain():
    # latitude 0 is a valid point of the full equations (1.2) only
    full = _small_chart(y="latitude=0deg:80deg:3", form="full")
    assert full.values("latitude")[0] == 0.0
    assert _small_chart(fixed={"latitude": 0.0}, form="full").values("latitude")[0] == 0.0
    assert _small_chart(x="speed=0kn:10kn:3").values("speed")[0] == 0.0  # at rest is fine
    assert _small_chart(chunk_size=1).chunk_size == 1


# ------------------------------------------------------------------ chunks and indexing
@pytest.mark.parametrize("chunk_size", [1, 7, 16, 40, 120, 5000])
def test_chunks_cover_every_point_once(chunk_size):
    chart = _tongue_chart(chunk_size)
    chunks = chart.chunks()
    assert chart.n_points == 120 and chart.shape == (10, 12)
    assert len(chunks) == math.ceil(120 / chunk_size)
    covered = np.concatenate([np.arange(a, b) for a, b in chunks])
    np.testing.assert_array_equal(covered, np.arange(120))  # in order, no gap, no overlap
    assert all(0 < b - a <= chunk_size for a, b in chunks)


def test_point_parameters_row_major():
    fixed = {"latitude": math.radians(70.0), "Pl": 5000 * 9.80665e-5}
    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:40kn:5", SPACE),
        Axis.parse("s=100gf*cm:300gf*cm:3", SPACE, "--y"),
        fixed,
    )
    ny, nx = chart.shape
    assert (ny, nx) == (3, 5)
    p = chart.point_parameters(0, chart.n_points)
    assert set(p) == set(PARAMETERS)
    for k in range(chart.n_points):
        assert p["speed"][k] == chart.x.values[k % nx]
        assert p["s"][k] == chart.y.values[k // nx]
    np.testing.assert_array_equal(p["latitude"], math.radians(70.0))
    np.testing.assert_array_equal(p["Pl"], 5000 * 9.80665e-5)
    for name in ("circulation-period", "initial-course", "2B"):
        np.testing.assert_array_equal(p[name], DEFAULTS[name])
    # a sub-range is the same slice of the whole
    sub = chart.point_parameters(6, 11)
    for name in PARAMETERS:
        np.testing.assert_array_equal(sub[name], p[name][6:11])
    assert sub["speed"].size == 5


# -------------------------------------------------------------- evaluate_chunk, memory
def test_evaluate_chunk_is_sized_by_the_chunk(tongue):
    chart, _, ds = tongue
    out = evaluate_chunk(chart, 5, 21)
    assert set(out) == set(FIELDS)
    for name, dtype in FIELDS.items():
        assert out[name].shape == (16,), name
        assert out[name].dtype == dtype, name
    # another chunk composition, the same points to the integration accuracy
    flat = ds["A1"].values.reshape(-1)[5:21]
    np.testing.assert_allclose(
        out["A1"], flat, rtol=CONSISTENCY * chart.rtol, atol=CONSISTENCY * chart.rtol
    )
    # a chunk of the chart itself is reproduced bit for bit (a pure function)
    a, b = chart.chunks()[2]
    again = evaluate_chunk(chart, a, b)
    for name in FIELDS:
        stored = ds[name].values.reshape(-1)[a:b]
        assert np.array_equal(again[name], stored, equal_nan=True), name


def test_run_chart_integrates_no_more_than_a_chunk_at_once(tmp_path, monkeypatch):
    chart = _small_chart(chunk_size=5)  # 12 points: 5 + 5 + 2
    sizes, tolerances = [], []
    real = chart_mod.solve_floquet

    def spy(system, **kw):
        sol = real(system, **kw)
        sizes.append(sol.A1.size)
        tolerances.append(kw.get("rtol"))
        return sol

    monkeypatch.setattr(chart_mod, "solve_floquet", spy)
    run_chart(chart, tmp_path / "w")
    assert sizes == [5, 5, 2]
    assert tolerances == [chart.rtol] * 3  # the chart's tolerance reaches the integrator


# ------------------------------------------------------------ consistency with one point
def test_chart_agrees_with_the_single_point_analysis(tongue):
    chart, _, ds = tongue
    nx = chart.shape[1]
    margins = np.minimum.reduce(
        [np.abs(ds[m].values) for m in ("margin_krein", "margin_plus_one", "margin_minus_one")]
    )
    tol = CONSISTENCY * chart.rtol
    seen = set()
    for k in (0, 17, 45, 68, 100, 119):  # in 5 different chunks, first and last point included
        iy, ix = divmod(k, nx)
        # far enough from every boundary of (3.8) for the verdict to be robust
        assert margins[iy, ix] > 1e-2
        sol = _single(chart, iy, ix)
        assert sol.monodromy.status.item() == MonodromyStatus.OK.code
        np.testing.assert_allclose(ds["A1"].values[iy, ix], float(sol.A1), rtol=tol, atol=tol)
        np.testing.assert_allclose(ds["A2"].values[iy, ix], float(sol.A2), rtol=tol, atol=tol)
        assert ds["verdict"].values[iy, ix] == int(sol.verdict)
        # |rho| from the eigenvalues of M: a simple eigenvalue moves by ~ cond * |dM|
        np.testing.assert_allclose(
            ds["max_abs_rho"].values[iy, ix], abs(sol.multipliers[0]), rtol=1e-7
        )
        np.testing.assert_allclose(
            ds["growth_rate"].values[iy, ix], float(sol.growth_rate), rtol=1e-7, atol=0
        )
        seen.add(int(sol.verdict))
    assert seen == {STABLE, COMPLEX}


def test_full_form_chart_agrees_with_the_single_point_analysis(tmp_path):
    # the full equations (1.2) feel the sense of the turn (the simplified (4.5) do not), so this
    # also checks that the chart turns to port like the single-point analysis
    chart = _small_chart(
        x="speed=10kn:40kn:4",
        y="circulation-period=10min:15min:3",
        form="full",
        chunk_size=5,
    )
    ds = run_chart(chart, tmp_path / "full")
    tol = CONSISTENCY * chart.rtol
    for iy, ix in ((0, 0), (2, 3)):
        sol = _single(chart, iy, ix)
        np.testing.assert_allclose(ds["A1"].values[iy, ix], float(sol.A1), rtol=tol, atol=tol)
        np.testing.assert_allclose(ds["A2"].values[iy, ix], float(sol.A2), rtol=tol, atol=tol)
        assert ds["verdict"].values[iy, ix] == int(sol.verdict)


# ------------------------------------------------------------------------------- resume
def test_resume_recomputes_exactly_the_missing_chunk(tongue, tmp_path, monkeypatch):
    chart, work, ds = tongue
    copy = tmp_path / "parts"
    shutil.copytree(work, copy)
    (copy / "chunk_000003.npz").unlink()
    before = {p.name: p.stat().st_mtime_ns for p in copy.iterdir()}
    calls = []
    real = chart_mod.evaluate_chunk

    def counting(c, a, b):
        calls.append((a, b))
        return real(c, a, b)

    monkeypatch.setattr(chart_mod, "evaluate_chunk", counting)
    progress = []
    time.sleep(0.01)  # so that a rewritten file would show a later mtime
    again = run_chart(chart, copy, progress=lambda d, n: progress.append((d, n)))
    assert calls == [chart.chunks()[3]]
    assert progress == [(7, 8), (8, 8)]
    after = {p.name: p.stat().st_mtime_ns for p in copy.iterdir()}
    assert set(after) == set(before) | {"chunk_000003.npz"}
    assert all(after[name] == t for name, t in before.items())  # nothing else rewritten
    _assert_same_data(again, ds)

    # a complete work directory computes nothing
    calls.clear()
    _assert_same_data(run_chart(chart, copy), ds)
    assert calls == []


def test_crash_in_a_chunk_keeps_the_finished_ones(tongue, tmp_path, monkeypatch):
    chart, _, ds = tongue
    real = chart_mod.evaluate_chunk
    calls = []

    def faulty(c, a, b):
        calls.append((a, b))
        if len(calls) == 3:
            raise RuntimeError("simulated crash")
        return real(c, a, b)

    monkeypatch.setattr(chart_mod, "evaluate_chunk", faulty)
    work = tmp_path / "parts"
    with pytest.raises(RuntimeError, match="simulated crash"):
        run_chart(chart, work)
    assert _files(work) == {"chart.json", "chunk_000000.npz", "chunk_000001.npz"}

    monkeypatch.setattr(chart_mod, "evaluate_chunk", real)
    _assert_same_data(run_chart(chart, work), ds)
    assert _files(work) == {"chart.json"} | {f"chunk_{k:06d}.npz" for k in range(8)}


def test_crash_while_writing_never_leaves_a_partial_chunk(tongue, tmp_path, monkeypatch):
    chart, _, ds = tongue
    real_savez = np.savez
    writes = []

    def dies_mid_write(file, **arrays):
        writes.append(str(file))
        if len(writes) == 3:
            with open(file, "wb") as fh:
                fh.write(b"PK\x03\x04 half a zip")
            raise OSError("simulated crash while writing")
        return real_savez(file, **arrays)

    monkeypatch.setattr(np, "savez", dies_mid_write)
    work = tmp_path / "parts"
    with pytest.raises(OSError, match="simulated crash"):
        run_chart(chart, work)
    assert "chunk_000002.npz" not in _files(work)  # the final name never holds a partial file
    assert {"chunk_000000.npz", "chunk_000001.npz"} <= _files(work)

    monkeypatch.setattr(np, "savez", real_savez)
    _assert_same_data(run_chart(chart, work), ds)
    assert not [n for n in _files(work) if "tmp" in n]  # the rerun replaced the leftover


@pytest.mark.parametrize(
    "other",
    [
        {"x": "speed=25kn:36kn:4"},
        {"chunk_size": 4},  # chunk k of another layout would land on the wrong points
        {"fixed": {"latitude": math.radians(70.0)}},
        {"form": "exact"},
        {"rtol": 1e-9},
    ],
)
def test_workdir_of_another_chart_is_refused(tmp_path, other):
    work = tmp_path / "parts"
    first = _small_chart()
    run_chart(first, work)
    spec = (work / "chart.json").read_text()
    files = _files(work)
    with pytest.raises(InputError) as exc:
        run_chart(_small_chart(**other), work)
    assert exc.value.parameter == "--workdir"
    assert "--workdir" in str(exc.value) and first.key() in str(exc.value)
    assert (work / "chart.json").read_text() == spec and _files(work) == files
    assert json.loads(spec)["key"] == first.key()


# --------------------------------------------------------------------------------- dask
def test_dask_cluster_gives_the_same_chart_bit_for_bit(tongue, tmp_path):
    distributed = pytest.importorskip("distributed")
    chart, _, ds = tongue
    cluster = client = None
    try:
        cluster = distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = distributed.Client(cluster)
        assert len(client.scheduler_info()["workers"]) == 2
        progress = []
        remote = run_chart(
            chart, tmp_path / "parts", client=client, progress=lambda d, n: progress.append(d)
        )
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    assert progress == list(range(9))
    _assert_same_data(remote, ds)


# ------------------------------------------------------------------------------ Dataset
def test_dataset_layout_and_attributes(tongue):
    chart, _, ds = tongue
    assert dict(ds.sizes) == {"y": 10, "x": 12}
    assert set(ds.data_vars) == set(FIELDS) | {
        "margin_krein",
        "margin_plus_one",
        "margin_minus_one",
        "boundary_distance",
    }
    assert "general_verdict" in FIELDS
    for name in ds.data_vars:
        assert ds[name].dims == ("y", "x"), name
        assert ds[name].dtype == FIELDS.get(name, np.float64), name
    assert ds["x"].attrs == {"units": "kn", "long_name": "ship speed", "parameter": "speed"}
    assert ds["y"].attrs["units"] == "min" and ds["y"].attrs["parameter"] == "circulation-period"
    np.testing.assert_allclose(ds["x"].values, np.linspace(0, 90, 12), rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(ds["y"].values, np.linspace(12, 20, 10), rtol=1e-14)
    names = [v.name for v in ReciprocalVerdict]
    assert ds["verdict"].attrs["flag_meanings"].split() == names
    assert list(ds["verdict"].attrs["flag_values"]) == [v.code for v in ReciprocalVerdict]
    assert ds["verdict"].attrs["missing_value"] == -1
    assert ds["status"].attrs["flag_meanings"].split() == [s.name for s in MonodromyStatus]
    assert ds["growth_rate"].attrs["units"] == "1/s"
    assert ds.attrs["chart_key"] == chart.key() and ds.attrs["chunk_size"] == 16
    assert ds.attrs["form"] == "simplified" and ds.attrs["rtol"] == 1e-10
    fixed = json.loads(ds.attrs["fixed_parameters_si"])
    assert set(fixed) == set(PARAMETERS) - {"speed", "circulation-period"}
    assert fixed["latitude"] == pytest.approx(math.radians(80.0), rel=1e-15)


def test_netcdf_round_trip(tongue, tmp_path):
    _, _, ds = tongue
    path = tmp_path / "chart.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        for name in ds.data_vars:
            assert np.array_equal(back[name].values, ds[name].values, equal_nan=True), name
        np.testing.assert_array_equal(back["x"].values, ds["x"].values)
        np.testing.assert_array_equal(back["y"].values, ds["y"].values)
        assert back["x"].attrs == ds["x"].attrs and back["y"].attrs == ds["y"].attrs
        assert back.attrs["chart_key"] == ds.attrs["chart_key"]
        assert back["verdict"].attrs["flag_meanings"] == ds["verdict"].attrs["flag_meanings"]
    with xr.open_dataset(path, engine="scipy", mask_and_scale=False) as raw:
        assert raw["verdict"].dtype == np.int8 and raw["status"].dtype == np.int8
        np.testing.assert_array_equal(raw["verdict"].values, ds["verdict"].values)


def test_margins_and_multipliers_agree_with_the_verdicts(tongue):
    chart, _, ds = tongue
    A1, A2 = ds["A1"].values, ds["A2"].values
    # the same formulas on the same doubles; the atol covers a reordering of the operations
    np.testing.assert_allclose(ds["margin_krein"], A1**2 - 4 * (A2 - 2), rtol=1e-14, atol=1e-13)
    np.testing.assert_allclose(ds["margin_plus_one"], A2 + 2 + 2 * A1, rtol=1e-14, atol=1e-13)
    np.testing.assert_allclose(ds["margin_minus_one"], A2 + 2 - 2 * A1, rtol=1e-14, atol=1e-13)
    np.testing.assert_array_equal(ds["status"], MonodromyStatus.OK.code)
    assert np.all(ds["error_estimate"].values < 1e3 * chart.rtol)

    v = ds["verdict"].values
    stable, unstable = v == STABLE, v == COMPLEX
    assert stable.sum() >= 20 and unstable.sum() >= 20
    assert np.all(lyapunov_region(A1[stable], A2[stable]))
    for m in ("margin_krein", "margin_plus_one", "margin_minus_one"):
        assert np.all(ds[m].values[stable] > 0), m
    assert np.all(ds["margin_krein"].values[unstable] < 0)

    rho, log_rho, growth = (ds[n].values for n in ("max_abs_rho", "log_max_abs_rho", "growth_rate"))
    np.testing.assert_allclose(np.exp(log_rho), rho, rtol=1e-15, atol=0)  # one is the other's exp
    # Hamiltonian and stable: four simple multipliers on the unit circle, to the integration
    # error (observed ~1e-10; 1e-6 leaves room for eigenvalue conditioning)
    assert np.all(np.abs(rho[stable] - 1) < 1e-6)
    np.testing.assert_array_equal(growth[stable], 0.0)
    # complex quadruple off the circle: growth = log max|rho| / T
    T = np.broadcast_to(chart.y.values[:, None], v.shape)  # the y axis is the period (s)
    assert np.all(rho[unstable] > 1 + 1e-6)
    np.testing.assert_allclose(growth[unstable], log_rho[unstable] / T[unstable], rtol=1e-13)
    assert np.all(growth[unstable] > 0)


# ------------------------------------------------------------------- Koshlyakov's charts
def test_koshlyakov_neighbourhood_is_stable(tmp_path):
    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=25kn:35kn:5", SPACE),
        Axis.parse("circulation-period=3.5min:4.5min:5", SPACE, "--y"),
        chunk_size=8,
    )
    ds = run_chart(chart, tmp_path / "k")
    assert ds["x"].values[2] == pytest.approx(30.0) and ds["y"].values[2] == pytest.approx(4.0)
    np.testing.assert_array_equal(ds["verdict"].values, STABLE)  # the paper: stable at 30 kn
    sol = _single(chart, 2, 2)  # the paper's point itself (30 kn, 4 min, 80 deg)
    assert bool(sol.stable)
    tol = CONSISTENCY * chart.rtol
    np.testing.assert_allclose(ds["A1"].values[2, 2], float(sol.A1), rtol=tol, atol=tol)
    np.testing.assert_allclose(ds["A2"].values[2, 2], float(sol.A2), rtol=tol, atol=tol)


def test_krein_tongue_at_long_periods(tongue):
    chart, _, ds = tongue
    v = ds["verdict"].values
    iy, ix = np.nonzero(v == COMPLEX)
    assert iy.size > 0
    # no tongue at the shortest period of the chart (12 min), one further up
    assert np.all(v[0] == STABLE)
    assert 13 < ds["y"].values[iy.min()] < 15
    # independently, at three tongue points (lowest, middle and last in row-major order)
    for j in (0, iy.size // 2, iy.size - 1):
        sol = _single(chart, iy[j], ix[j])
        assert sol.verdicts().item() is ReciprocalVerdict.UNSTABLE_COMPLEX
        mods = np.sort(np.abs(sol.multipliers))
        # a complex quadruple rho, 1/rho, conj: two moduli above 1, two below, pairwise equal
        np.testing.assert_allclose(mods[2:], mods[3], rtol=1e-7)
        np.testing.assert_allclose(mods[:2] * mods[3], 1.0, rtol=1e-7)
        assert mods[3] > 1 + 1e-3
        assert float(sol.growth_rate) > 0
        np.testing.assert_allclose(
            ds["growth_rate"].values[iy[j], ix[j]], float(sol.growth_rate), rtol=1e-7
        )


# -------------------------------------------------------------------------------- plots
@pytest.fixture(scope="module")
def many_verdicts(tmp_path_factory):
    """Speed 0-90 kn x period 12-28 min: stable, Krein tongue, and a rho = +1 region."""
    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:90kn:12", SPACE),
        Axis.parse("circulation-period=12min:28min:10", SPACE, "--y"),
        chunk_size=40,
    )
    return run_chart(chart, tmp_path_factory.mktemp("many") / "parts")


def _legend_labels(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_plot_stability_chart_with_several_verdicts(many_verdicts):
    ds = many_verdicts
    present = set(np.unique(ds["verdict"].values).tolist())
    assert {STABLE, COMPLEX, ReciprocalVerdict.UNSTABLE_REAL_POSITIVE.code} <= present
    fig, ax = plot_stability_chart(ds, mark=(30.0, 16.0))
    try:
        assert ax.figure is fig
        fig.canvas.draw()
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        assert buf.getvalue().startswith(b"\x89PNG")
        labels = _legend_labels(ax)
        assert len(labels) == len(present) + 1 and labels[-1] == "operating point"
        assert "unstable, complex quadruple (Krein)" in labels
        stars = [ln for ln in ax.lines if ln.get_marker() == "*"]
        assert len(stars) == 1
        np.testing.assert_array_equal(stars[0].get_xydata(), [[30.0, 16.0]])
        assert "ship speed (kn)" in ax.get_xlabel()
        assert "circulation period T (min)" in ax.get_ylabel()
        # the pcolormesh and at least the Krein and rho = +1 boundary contours
        assert len(ax.collections) >= 3
    finally:
        plt.close(fig)


def test_plot_stability_chart_with_a_failed_point(tongue):
    _, _, ds = tongue
    bad = ds.copy(deep=True)
    bad["verdict"].values[0, 0] = -1
    for name in ("A1", "A2", "margin_krein", "margin_plus_one", "margin_minus_one"):
        bad[name].values[0, 0] = np.nan
    fig, ax = plot_stability_chart(bad, title="with a failure")
    try:
        fig.canvas.draw()
        labels = _legend_labels(ax)
        assert labels[0] == "integration failed" and len(labels) == 3
        assert ax.get_title() == "with a failure"
        assert not [ln for ln in ax.lines if ln.get_marker() == "*"]
        mesh = ax.collections[0]
        # the failed point is painted in the FAILED colour
        rgba = mesh.to_rgba(np.ma.getdata(mesh.get_array()).reshape(-1))[0]
        assert matplotlib.colors.to_hex(rgba) == VERDICT_COLOURS["FAILED"]
    finally:
        plt.close(fig)


def test_lazy_assembly_is_the_eager_dataset_and_streams_to_netcdf4(tongue, tmp_path):
    """``assemble(lazy=True)`` reads the same chunk files into dask arrays: identical data,
    and ``write_netcdf`` writes it (NetCDF-4) with every variable and attribute intact."""
    chart, work, ds = tongue
    lazy = chart_mod.assemble(chart, work, lazy=True)
    assert lazy["A1"].chunks is not None  # dask-backed, nothing read yet
    _assert_same_data(lazy.compute(), ds)
    path = tmp_path / "chart.nc"
    chart_mod.write_netcdf(lazy, path)
    with xr.open_dataset(path, engine="netcdf4", mask_and_scale=False) as back:
        for name in ds.data_vars:
            assert back[name].dtype == ds[name].dtype, name
            assert np.array_equal(back[name].values, ds[name].values, equal_nan=True), name
        assert back.attrs["chart_key"] == ds.attrs["chart_key"]


def _streamed_peak(tmp_path, n: int) -> tuple[int, int]:
    """tracemalloc peak of writing an n x n chart of synthetic chunk files, and the size
    its eager Dataset would have."""
    import tracemalloc

    chart = Chart(
        TWO_ROTOR,
        Axis.parse(f"speed=0kn:40kn:{n}", SPACE, "--x"),
        Axis.parse(f"circulation-period=1min:20min:{n}", SPACE, "--y"),
        chunk_size=16_384,
    )
    work = tmp_path / f"parts{n}"
    chart_mod._prepare_workdir(chart, work)
    rng = np.random.default_rng(0)
    for k, (a, b) in enumerate(chart.chunks()):
        chunk = {m: rng.uniform(-3, 3, b - a).astype(t) for m, t in FIELDS.items()}
        chart_mod._save(chart_mod._chunk_path(work, k), chunk)
    tracemalloc.start()
    try:
        ds = chart_mod.assemble(chart, work, lazy=True)
        chart_mod.write_netcdf(ds, tmp_path / f"c{n}.nc")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    with xr.open_dataset(tmp_path / f"c{n}.nc", engine="netcdf4") as back:
        assert back["A1"].shape == chart.shape
        assert np.array_equal(back["A1"].values, ds["A1"].values)
    per_point = sum(np.dtype(t).itemsize for t in FIELDS.values()) + 4 * 8  # + derived
    return peak, per_point * chart.n_points


def test_writing_a_chart_holds_a_few_chunks_not_the_chart(tmp_path, monkeypatch):
    """Memory is bounded by the chunk size, not by the chart size: streaming a 4x larger
    chart (synthetic chunk files; slabs shrunk to one chunk so that both charts are many
    slabs) to NetCDF does not raise the allocation peak (tracemalloc) in proportion; the
    eager Dataset would grow 4x."""
    monkeypatch.setattr(chart_mod, "_SLAB_POINTS", 16_384)
    small, eager_small = _streamed_peak(tmp_path, 390)
    large, eager_large = _streamed_peak(tmp_path, 780)
    assert eager_large > 3.9 * eager_small
    assert large < 1.6 * small, (small, large)
    assert large < 0.5 * eager_large, (large, eager_large)
