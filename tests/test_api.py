"""The public API: top-level imports, readable results, ``to_xarray`` and ``plot``."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt

import gyrodyn
from gyrodyn import (
    FloquetSolution,
    Gyroframe,
    GyroframeTrajectory,
    InputError,
    Maneuver,
    MonodromyResult,
    TrihedronMotion,
    TwoRotorFloquet,
    TwoRotorGyrocompass,
    analyze_two_rotor,
    simulate_gyroframe,
    solve_floquet,
    two_rotor_system,
)

MAX_REPR_LINES = 15


def test_readme_example():
    import math

    from gyrodyn import Maneuver, TwoRotorGyrocompass, solve_floquet, two_rotor_system

    compass = TwoRotorGyrocompass.koshlyakov1959()
    ship = Maneuver.circulation(math.radians(80), 15.4, 240.0, initial_course_rad=0.0)
    sol = solve_floquet(two_rotor_system(compass, ship, form="full"))
    print(sol)
    ds = sol.to_xarray()
    assert bool(sol.stable)
    assert np.allclose(np.abs(sol.multipliers), 1.0, atol=1e-8)
    assert ds["A1"].item() == float(sol.A1)


@pytest.fixture(scope="module")
def compass():
    return TwoRotorGyrocompass.koshlyakov1959()


@pytest.fixture(scope="module")
def single(compass):
    ship = Maneuver.circulation(math.radians(80), 15.4, 240.0, initial_course_rad=0.0)
    return solve_floquet(two_rotor_system(compass, ship, form="full"))


@pytest.fixture(scope="module")
def batch(compass):
    # 2 periods x 3 latitudes
    ship = Maneuver.circulation(
        np.radians([60.0, 70.0, 80.0]), 15.4, np.array([[240.0], [300.0]]), initial_course_rad=0.0
    )
    return solve_floquet(two_rotor_system(compass, ship, form="full"))


@pytest.fixture(scope="module")
def analysis(compass):
    return analyze_two_rotor(compass, math.radians(80), 15.4, 240.0, form="full")


@pytest.fixture(scope="module")
def trajectory():
    frame = Gyroframe()
    motion = TrihedronMotion.steady(200.0, 0.0)
    return simulate_gyroframe(frame, motion, 600.0, offsets_rad=(0.01, 0, 0, 0), n_output=201)


def _short(text: str) -> list[str]:
    lines = text.splitlines()
    assert 1 < len(lines) < MAX_REPR_LINES
    assert max(len(line) for line in lines) < 160
    return lines


def _all_have_units(ds) -> None:
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "units" in var.attrs, name
        assert var.attrs.get("long_name"), name


# __repr__ ---------------------------------------------------------------------------------
def test_floquet_solution_repr_single(single):
    text = repr(single)
    lines = _short(text)
    assert lines[0].startswith("FloquetSolution(") and "single point" in lines[0]
    assert "240 s" in text
    assert "STABLE" in text
    assert f"{float(single.A1):.10g}" in text and f"{float(single.A2):.10g}" in text
    assert f"{single.multipliers[0]:.6g}" in text
    assert "1/s" in text


def test_floquet_solution_repr_batch(batch):
    text = repr(batch)
    _short(text)
    assert "batch shape (2, 3), 6 points" in text
    assert "240 .. 300 s" in text
    assert "STABLE 6" in text and "OK 6" in text
    assert f"{float(np.min(batch.A1)):.6g}" in text


def test_monodromy_result_repr(single, batch):
    text = repr(single.monodromy)
    _short(text)
    assert text.startswith("MonodromyResult(n = 4, single point")
    assert "OK" in text and f"{float(single.monodromy.error_estimate):.2e}" in text
    text = repr(batch.monodromy)
    _short(text)
    assert "batch shape (2, 3)" in text and "OK 6" in text


def test_two_rotor_floquet_repr(analysis):
    text = repr(analysis)
    _short(text)
    assert text.startswith("TwoRotorFloquet(form 'full'")
    assert "latitude 80 deg" in text and "15.4 m/s" in text and "T = 240 s" in text
    assert analysis.solution.verdicts().item().name in text
    assert f"{float(analysis.high_latitude.p2):.6g}" in text
    assert f"{analysis.half_circulation_amplification:.6g}" in text


def test_gyroframe_trajectory_repr(trajectory):
    text = repr(trajectory)
    _short(text)
    assert text.startswith("GyroframeTrajectory(") and "201 samples over 600 s" in text
    assert "COMPLETED" in text and "H = 10 N m s" in text
    assert f"{math.degrees(trajectory.eps0_rad[0]):.6g}" in text
    assert "array(" not in text  # no dump of the histories


def test_repr_with_nonfinite_points_stays_short(batch):
    # a point whose integration failed (nan everywhere) must not break the summary
    A1 = batch.A1.copy()
    A1[0, 0] = np.nan
    broken = FloquetSolution(
        batch.system,
        batch.monodromy,
        batch.multipliers,
        A1,
        batch.A2,
        batch.verdict,
        batch.growth_rate,
        batch.reciprocity_residual,
        batch.symplecticity_residual,
    )
    assert "(1 not finite)" in repr(broken)


# to_xarray ----------------------------------------------------------------------------------
def test_floquet_solution_to_xarray_round_trips(single):
    ds = single.to_xarray()
    _all_have_units(ds)
    assert ds["A1"].item() == float(single.A1) and ds["A2"].item() == float(single.A2)
    rho = ds["multiplier_real"].values + 1j * ds["multiplier_imag"].values
    np.testing.assert_array_equal(rho, single.multipliers)
    np.testing.assert_array_equal(ds["multiplier_abs"].values, np.abs(single.multipliers))
    np.testing.assert_array_equal(ds["monodromy"].values, single.monodromy.matrix)
    assert ds["T"].item() == 240.0 and ds["T"].attrs["units"] == "s"
    assert ds["growth_rate"].attrs["units"] == "1/s"
    assert ds["verdict"].attrs["flag_meanings"].split()[int(ds["verdict"])] == "STABLE"
    assert ds.attrs["steps"] == single.monodromy.steps


def test_floquet_solution_to_xarray_batch_dims(batch):
    ds = batch.to_xarray()
    _all_have_units(ds)
    assert ds["A1"].dims == ("point_0", "point_1")
    assert ds["multiplier_real"].dims == ("point_0", "point_1", "multiplier")
    np.testing.assert_array_equal(ds["A1"].values, batch.A1)
    named = batch.to_xarray(["period", "latitude"])
    assert named["A2"].dims == ("period", "latitude")
    np.testing.assert_array_equal(named["A2"].values, batch.A2)
    np.testing.assert_array_equal(named["T"].values, [[240.0] * 3, [300.0] * 3])
    with pytest.raises(InputError, match="dims"):
        batch.to_xarray(["only_one"])


def test_monodromy_result_to_xarray(batch):
    ds = batch.monodromy.to_xarray(("a", "b"))
    _all_have_units(ds)
    assert ds["monodromy"].dims == ("a", "b", "row", "column")
    np.testing.assert_array_equal(ds["monodromy"].values, batch.monodromy.matrix)
    np.testing.assert_array_equal(ds["status"].values, batch.monodromy.status)


def test_two_rotor_floquet_to_xarray(analysis):
    ds = analysis.to_xarray()
    _all_have_units(ds)
    assert ds["A1"].item() == float(analysis.solution.A1)
    assert ds["latitude"].item() == pytest.approx(80.0) and ds["latitude"].attrs["units"] == "deg"
    assert ds["p2"].item() == float(analysis.high_latitude.p2)
    amp = ds["half_circulation_amplification"].item()
    assert amp == analysis.half_circulation_amplification
    assert ds.attrs["form"] == "full"
    # the dictionary of the CLI and the dataset agree
    assert ds["growth_rate"].item() == analysis.to_dict()["growth_rate_per_s"]


def test_gyroframe_trajectory_to_xarray(trajectory):
    ds = trajectory.to_xarray()
    _all_have_units(ds)
    np.testing.assert_array_equal(ds["t"].values, trajectory.t_s)


# plot -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("result", ["single", "batch", "analysis"])
def test_multiplier_plots(result, request):
    obj = request.getfixturevalue(result)
    fig, ax = obj.plot()
    try:
        assert isinstance(fig, matplotlib.figure.Figure)
        assert ax.get_xlabel() == "Re rho"
        assert ax.get_title()
    finally:
        plt.close(fig)


def test_plot_into_given_axes(single):
    fig, ax = plt.subplots()
    try:
        assert single.plot(ax=ax, title="mine") == (fig, ax)
        assert ax.get_title() == "mine"
    finally:
        plt.close(fig)


def test_gyroframe_trajectory_plot(trajectory):
    fig, axes = trajectory.plot()
    try:
        assert isinstance(fig, matplotlib.figure.Figure) and len(axes) == 4
    finally:
        plt.close(fig)


def test_result_types_are_exported():
    assert gyrodyn.FloquetSolution is FloquetSolution
    assert gyrodyn.MonodromyResult is MonodromyResult
    assert gyrodyn.TwoRotorFloquet is TwoRotorFloquet
    assert gyrodyn.GyroframeTrajectory is GyroframeTrajectory
