"""Boundary-first charts (gyrodyn.sweep.adaptive) against the dense chart."""

import math

import numpy as np
import pytest

from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.parameters import Parameter, ParameterSpace
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.lyapunov import ReciprocalVerdict
from gyrodyn.stability.model import PeriodicModel
from gyrodyn.sweep import Axis, Chart, run_adaptive, run_chart

SPACE = TWO_ROTOR.space


@pytest.fixture(scope="module")
def charts(tmp_path_factory):
    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:90kn:65", SPACE),
        Axis.parse("circulation-period=8min:20min:65", SPACE, "--y"),
        chunk_size=5000,
    )
    dense = run_chart(chart, tmp_path_factory.mktemp("dense"))
    adaptive, n_eval = run_adaptive(chart, levels=4)
    return chart, dense, adaptive, n_eval


def test_adaptive_reproduces_the_dense_verdicts_away_from_boundaries(charts):
    """The stated error band: a verdict may differ only where the dense chart itself has a
    different verdict within one grid cell (a boundary), or is UNDECIDED."""
    chart, dense, adaptive, n_eval = charts
    d, a = dense["verdict"].values, adaptive["verdict"].values
    assert len(np.unique(d)) >= 2  # the window holds a Krein tongue and stable ground
    _ny, _nx = d.shape
    for y, x in zip(*np.nonzero(d != a), strict=True):
        near = d[max(y - 1, 0) : y + 2, max(x - 1, 0) : x + 2]
        assert len(np.unique(near)) > 1 or d[y, x] == ReciprocalVerdict.UNDECIDED.code
    assert n_eval < chart.n_points / 3
    # where evaluated, the adaptive chart holds the dense chart's numbers
    ev = adaptive["evaluated"].values == 1
    assert np.allclose(adaptive["A1"].values[ev], dense["A1"].values[ev], rtol=1e-9, atol=1e-9)


def test_adaptive_grid_must_fit_the_lattice():
    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:40kn:10", SPACE),
        Axis.parse("latitude=70deg:80deg:9", SPACE, "--y"),
    )
    with pytest.raises(ValueError, match="2\\^levels"):
        run_adaptive(chart, levels=3)


# ----------------------------------------------------------------------------------------
# The vectorized refinement against the per-cell loop it replaced (kept here as reference)


def _reference_adaptive(chart, *, levels, band=0.5):
    """The per-cell implementation of run_adaptive before vectorization: (verdict, evaluated,
    per-point fields, order of the evaluation batches)."""
    from gyrodyn.stability.lyapunov import boundary_margins
    from gyrodyn.sweep.chart import FIELDS, evaluate_points

    ny, nx = chart.shape
    step = 2**levels
    undecided = chart.verdict_enum.UNDECIDED.code
    flat = {
        k: np.full(ny * nx, np.nan if t == np.float64 else -2, dtype=t) for k, t in FIELDS.items()
    }
    done = np.zeros((ny, nx), dtype=bool)
    batches = []

    def evaluate(points):
        todo = sorted(p for p in points if not done[p])
        if not todo:
            return
        iy, ix = np.array(todo).T
        idx = iy * nx + ix
        batches.append(idx)
        res = evaluate_points(chart, idx)
        for k in FIELDS:
            flat[k][idx] = res[k]
        done[iy, ix] = True

    def value(name, y, x):
        return flat[name][y * nx + x]

    def needs_split(y0, x0, s):
        corners = [(y0, x0), (y0, x0 + s), (y0 + s, x0), (y0 + s, x0 + s)]
        v = {int(value("verdict", *c)) for c in corners}
        if len(v) > 1 or min(v) < 0 or undecided in v:
            return True
        A1 = np.array([value("A1", *c) for c in corners])
        A2 = np.array([value("A2", *c) for c in corners])
        for m in boundary_margins(A1, A2):
            if np.min(np.abs(m)) <= band * np.ptp(m):
                return True
        return False

    cells = [(y, x) for y in range(0, ny - 1, step) for x in range(0, nx - 1, step)]
    evaluate({(y, x) for y in range(0, ny, step) for x in range(0, nx, step)})
    s = step
    filled = np.full((ny, nx), -2, dtype=np.int8)
    while cells:
        split = [c for c in cells if s > 1 and needs_split(*c, s)]
        split_set = set(split)
        for y0, x0 in cells:
            if (y0, x0) not in split_set:
                verdict = int(value("verdict", y0, x0))
                block = (slice(y0, y0 + s + 1), slice(x0, x0 + s + 1))
                filled[block] = np.where(done[block], filled[block], verdict)
        if s == 1:
            break
        h = s // 2
        new, children = set(), []
        for y0, x0 in split:
            children += [(y0 + dy, x0 + dx) for dy in (0, h) for dx in (0, h)]
            new |= {(py, px) for py in (y0, y0 + h, y0 + s) for px in (x0, x0 + h, x0 + s)}
        evaluate(new)
        cells, s = children, h
    verdict = np.where(done, flat["verdict"].reshape(ny, nx), filled)
    return verdict, done, {k: v.reshape(ny, nx) for k, v in flat.items()}, batches


class _Toy(PeriodicModel):
    """x' = (alpha + beta cos t) x: one multiplier exp(2 pi alpha), as in
    tests/test_parameter_spaces.py; not reciprocal (general verdicts, A1 and A2 NaN)."""

    name = "toy"
    title = "toy scalar system"
    source = "this test"
    space = ParameterSpace(
        (
            Parameter("alpha", "dimensionless", "", -0.5, "growth", lower=-5.0, upper=5.0,
                      reason="the toy's range"),
            Parameter("beta", "dimensionless", "", 0.3, "modulation", lower=0.0,
                      reason="an amplitude"),
        )
    )  # fmt: skip

    def system(self, params, **choices):
        alpha, beta = np.asarray(params["alpha"]), np.asarray(params["beta"])
        return LinearPeriodicSystem(
            lambda t: np.asarray(alpha + beta * np.cos(t), dtype=float)[..., None, None],
            2 * math.pi,
            1,
            name="toy",
            harmonics=1,
        )


def _toy_chart():
    model = _Toy()
    return Chart(
        model,
        Axis.parse("alpha=-1:1.3:33", model.space),
        Axis.parse("beta=0:2:17", model.space, "--y"),
    )


def _mathieu_chart():
    from pathlib import Path

    from gyrodyn.models.periodic_system import load_system

    model = load_system(Path(__file__).parents[1] / "examples" / "systems" / "mathieu.toml")
    return Chart(
        model,
        Axis.parse("q=0:5:33", model.space),
        Axis.parse("a=-2:12:65", model.space, "--y"),
    )


@pytest.mark.parametrize(
    ("which", "levels", "band"),
    [("two-rotor", 4, 0.5), ("two-rotor", 3, 0.1), ("toy", 3, 0.5), ("mathieu", 4, 0.5)],
)
def test_vectorized_refinement_is_the_per_cell_one(charts, which, levels, band):
    """Same evaluated set, evaluated in the same batches, same verdict everywhere."""
    import gyrodyn.sweep.adaptive as adaptive
    from gyrodyn.sweep.chart import FIELDS, evaluate_points

    chart = {"two-rotor": lambda: charts[0], "toy": _toy_chart, "mathieu": _mathieu_chart}[which]()
    if which in ("toy", "mathieu"):
        assert not chart.reciprocal
    ref_verdict, ref_done, ref_fields, ref_batches = _reference_adaptive(
        chart, levels=levels, band=band
    )
    batches = []

    def recording(chart_, idx):
        batches.append(np.array(idx))
        return evaluate_points(chart_, idx)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(adaptive, "evaluate_points", recording)
        ds, n_eval = run_adaptive(chart, levels=levels, band=band)
    assert len(batches) == len(ref_batches)
    for got, want in zip(batches, ref_batches, strict=True):
        np.testing.assert_array_equal(got, want)
    assert n_eval == int(ref_done.sum())
    np.testing.assert_array_equal(ds["evaluated"].values == 1, ref_done)
    np.testing.assert_array_equal(ds["verdict"].values, ref_verdict)
    assert len(np.unique(ref_verdict)) >= 2 and 0 < n_eval < chart.n_points
    for k in FIELDS:
        if k in ds and k != "verdict":
            np.testing.assert_array_equal(ds[k].values, ref_fields[k])
