"""Boundary-first charts (gyrodyn.sweep.adaptive) against the dense chart."""

import numpy as np
import pytest

from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.stability.lyapunov import ReciprocalVerdict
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
