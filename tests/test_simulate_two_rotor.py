"""Simulation of the two-rotor gyrocompass along a voyage (Koshlyakov 1959), model and CLI.

The checks are independent of the integrator under test: the monodromy matrix of the Floquet
engine on a circulation, the matrix exponential on a straight course, and the exact energy
conservation for p = nu (sect. 6).
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import matplotlib
import numpy as np
import pytest
import xarray as xr
from scipy.linalg import expm
from typer.testing import CliRunner

from gyrodyn.cli.main import app
from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError, TuningWarning
from gyrodyn.models.two_rotor_gyrocompass import (
    DEVIATION_NAMES,
    TwoRotorGyrocompass,
    TwoRotorStatus,
    full_matrix,
    simulate_two_rotor,
    tuned_matrix,
    two_rotor_system,
)
from gyrodyn.scenarios.ship import Leg, Maneuver, SteadyTurn
from gyrodyn.stability.solve import solve_floquet

matplotlib.use("Agg")

runner = CliRunner()
EXAMPLES = sorted(Path(__file__).resolve().parents[1].glob("examples/*.toml"))
KN = 1852.0 / 3600.0
RTOL = 1e-10
# Global error of DOP853 over a few oscillations stays within a few rtol of the solution's
# size (measured ~0.02 rtol on one circulation); 20 rtol leaves room without hiding a bug.
GLOBAL_ERROR_FACTOR = 20.0


def _quiet(fn, *a, **k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TuningWarning)
        return fn(*a, **k)


@pytest.fixture(scope="module")
def compass():
    return TwoRotorGyrocompass.koshlyakov1959()


@pytest.fixture(scope="module")
def circulation():
    """Koshlyakov's sect. 4: 80 deg, 30 kn, one circle to port in 4 min, started North."""
    return Maneuver.circulation(math.radians(80.0), 30 * KN, 240.0)


# --- model --------------------------------------------------------------------------------


@pytest.mark.parametrize("form", ["full", "exact", "simplified"])
def test_circulation_state_at_T_and_2T_is_the_monodromy_applied(compass, circulation, form):
    T = float(circulation.period_s)
    angles0 = np.radians([1.0, 0.01, -0.02, 0.05])
    run = _quiet(
        simulate_two_rotor, compass, circulation, 2 * T, initial_state_rad=angles0, form=form,
        rtol=RTOL, n_output=3,
    )  # fmt: skip
    assert run.status is TwoRotorStatus.COMPLETED
    M = _quiet(solve_floquet, _quiet(two_rotor_system, compass, circulation, form), rtol=1e-12)
    M = M.monodromy.matrix
    x0 = run.state[0]
    np.testing.assert_allclose(run.angles_rad[0], angles0, rtol=1e-15)
    tol = GLOBAL_ERROR_FACTOR * RTOL * np.max(np.abs(M)) * np.max(np.abs(x0))
    assert np.max(np.abs(run.state[1] - M @ x0)) < tol
    assert np.max(np.abs(run.state[2] - M @ M @ x0)) < 2 * tol * np.max(np.abs(M))


@pytest.mark.parametrize("form", ["full", "exact"])
def test_straight_course_is_the_matrix_exponential(compass, form):
    phi, v, c = math.radians(75.0), 12.0, math.radians(45.0)
    ship = Maneuver.constant(phi, v, c)
    e = EARTH
    # constant coefficients, built here from (1.1), (1.3), (2.4) and not by the model's A(t)
    V = math.hypot(e.equatorial_speed_m_s * math.cos(phi) + v * math.sin(c), v * math.cos(c))
    Omega = e.rate_rad_s * math.sin(phi) + v * math.sin(c) / e.radius_m * math.tan(phi)
    if form == "exact":
        sin2 = 1 - (V / e.equatorial_speed_m_s) ** 2
        A = tuned_matrix(phi, e.rate_rad_s, e.schuler_frequency_sq, compass.p2(sin2), Omega)
    else:
        sin2 = 1 - (float(compass.pendulous_moment_N_m) * V
                    / (float(compass.spin_momentum_N_m_s) * e.gravity_m_s2)) ** 2  # fmt: skip
        d = np.array(
            [
                1 / (e.equatorial_speed_m_s * math.cos(phi)),
                1.0,
                1.0,
                1 / (float(compass.spin_momentum_N_m_s) * math.sin(phi)),
            ]
        )
        A = full_matrix(compass, sin2, Omega) * d[:, None] / d[None, :]
    duration_s = 2 * 3600.0
    run = _quiet(simulate_two_rotor, compass, ship, duration_s, form=form, rtol=RTOL, n_output=9)
    x0 = run.state[0]
    expected = np.stack([expm(A * t) @ x0 for t in run.t_s])
    tol = GLOBAL_ERROR_FACTOR * RTOL * np.max(np.abs(expected))
    assert np.max(np.abs(run.state - expected)) < tol
    # a constant Omega far below nu: no swing-up, the norm only breathes
    assert run.max_amplification < 1.1


def test_schuler_tuned_stiffness_conserves_the_energy_norm(compass, circulation):
    """sect. 6: for p = nu the weighted norm is an integral for every Omega(t)."""
    phi = float(circulation.latitude0_rad)
    tuned = compass.with_stiffness(compass.schuler_tuned_stiffness(phi))
    run = _quiet(simulate_two_rotor, tuned, circulation, 3600.0, form="simplified", rtol=RTOL)
    np.testing.assert_allclose(run.p2_per_s2, run.nu_rad_s**2, rtol=1e-12)
    assert np.max(np.abs(run.amplification - 1.0)) < 1e3 * RTOL
    # the paper's compass (p^2 > Omega0^2 > nu^2, inside the band (4.11)) swings up
    paper = _quiet(simulate_two_rotor, compass, circulation, 3600.0, form="simplified")
    assert paper.max_amplification > 1.3


def test_non_periodic_voyage_and_its_outputs(compass):
    ship = Maneuver.sequence(
        math.radians(78.0), 10.0, 0.0, [Leg.straight(300.0), Leg.turn(-math.pi, 120.0)]
    )
    run = simulate_two_rotor(compass, ship, 900.0, n_output=181, description="turn to South")
    assert run.status is TwoRotorStatus.COMPLETED and run.duration_s == 900.0
    assert run.t_s.shape == (181,) and run.state.shape == (181, 4)
    assert np.all(np.isfinite(run.state)) and np.all(np.isfinite(run.energy_norm))
    # the ship turns to port through West onto South
    assert np.degrees(run.course_rad[0]) == pytest.approx(0.0, abs=1e-9)
    assert np.degrees(run.course_rad[-1]) == pytest.approx(180.0, abs=1e-6)
    assert np.max(np.abs(run.Omega_rad_s)) > 10 * EARTH.rate_rad_s  # the turn's d(alpha*)/dt
    ds = run.to_xarray()
    for name in (*DEVIATION_NAMES, "x1", "x4", "speed", "course", "latitude", "Omega", "p2",
                 "energy_norm", "amplification"):  # fmt: skip
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds["alpha"].attrs["units"] == "deg" and float(ds["alpha"][0]) == pytest.approx(1.0)
    assert ds.attrs["source"] == "Koshlyakov 1959, eq. (1.2)"
    assert ds.attrs["spin_momentum_2B_N_m_s"] == pytest.approx(21e4 * 9.80665e-5)
    text = repr(run)
    assert 4 <= len(text.splitlines()) <= 10 and "amplification" in text and "rad/s" in text
    assert "turn to South" in text and "[" not in text.splitlines()[0]
    fig, axes = run.plot()
    assert len(axes) == 5 and all(ax.get_ylabel() for ax in axes)
    import matplotlib.pyplot as plt

    plt.close(fig)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"duration_s": -60.0}, "duration"),
        ({"duration_s": float("nan")}, "duration"),
        ({"initial_state_rad": (0.0, 0.0, 0.0, 0.0)}, "equilibrium"),
        ({"initial_state_rad": (1.0, 2.0)}, "initial state"),
        ({"form": "approximate"}, "form"),
        ({"rtol": 0.5}, "rtol"),
    ],
)
def test_bad_arguments_raise_input_error(compass, circulation, kwargs, needle):
    args = {"duration_s": 60.0} | kwargs
    with pytest.raises(InputError, match=needle):
        simulate_two_rotor(compass, circulation, **args)


def test_bad_voyages_raise_input_error(compass):
    with pytest.raises(InputError, match="latitude"):
        simulate_two_rotor(compass, Maneuver.constant(math.radians(90.0), 5.0, 0.0), 60.0)
    with pytest.raises(InputError, match="latitude"):
        simulate_two_rotor(compass, Maneuver.constant(0.0, 5.0, 0.0), 60.0)
    with pytest.raises(InputError, match="cannot settle"):
        simulate_two_rotor(compass, SteadyTurn(math.radians(80.0), 900 * KN, 0.0, 0.0), 60.0)
    with pytest.raises(InputError, match="batch"):
        simulate_two_rotor(compass, Maneuver.constant(np.radians([70.0, 80.0]), 5.0, 0.0), 60.0)


# --- command line -------------------------------------------------------------------------


@pytest.mark.parametrize("scenario", EXAMPLES, ids=lambda p: p.stem)
def test_cli_on_every_example_writes_netcdf_with_units(scenario, tmp_path):
    res = runner.invoke(
        app,
        ["simulate", "two-rotor", "--scenario", str(scenario), "--duration", "3min",
         "--rtol", "1e-8", "--out", str(tmp_path), "--json"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["status"] == "COMPLETED" and summary["duration_s"] == pytest.approx(180.0)
    ds = xr.open_dataset(tmp_path / "two_rotor.nc")
    for name, units in (("alpha", "deg"), ("beta", "deg"), ("gamma", "deg"), ("delta", "deg"),
                        ("Omega", "rad/s"), ("p2", "s^-2"), ("course", "deg")):  # fmt: skip
        assert ds[name].attrs["units"] == units
    assert ds["t"].attrs["units"] == "s" and float(ds["alpha"][0]) == pytest.approx(1.0)
    ds.close()
    assert (tmp_path / "two_rotor.png").stat().st_size > 10_000
    assert not (tmp_path / "two_rotor.csv").exists()


def test_cli_steady_flags_csv_json_summary_and_warning(tmp_path):
    res = runner.invoke(
        app,
        ["simulate", "two-rotor", "--latitude", "80deg", "--speed", "30kn", "--turn-rate",
         "-1.5 deg/s", "--duration", "8min", "--form", "exact", "--alpha0", "0deg",
         "--delta0", "0.5deg", "--out", str(tmp_path), "--format", "csv", "--json"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert {"status", "message", "form", "duration_s", "max_amplification", "files"} <= set(summary)
    assert summary["form"] == "exact" and summary["max_amplification"] >= 1.0
    assert any("(2.2)" in w for w in summary["warnings"])  # Koshlyakov's compass is not tuned
    assert summary["max_abs_deg"]["delta"] >= 0.5 and summary["max_abs_deg"]["alpha"] > 0
    assert sorted(Path(f).name for f in summary["files"]) == ["two_rotor.csv", "two_rotor.png"]
    header = (tmp_path / "two_rotor.csv").read_text().splitlines()[0].split(",")
    # every header carries its unit (or, for a coded column, its codes)
    assert {"t [s]", "alpha [deg]", "delta [deg]", "Omega [rad/s]", "amplification [1]"} <= set(
        header
    )
    assert not (tmp_path / "two_rotor.nc").exists()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--latitude", "90deg"], "--latitude"),
        (["--latitude", "0deg"], "--latitude"),
        (["--speed", "900kn"], "--speed"),
        (["--duration", "-5min"], "--duration"),
        (["--form", "approximate"], "--form"),
        (["--format", "xls"], "--format"),
        (["--rtol", "1"], "--rtol"),
        (["--Pl", "-1 gf*cm"], "--Pl"),
        (["--s", "0 gf*cm"], "--s"),
        (["--2B", "3 kg"], "--2B"),
        (["--alpha0", "1 kn"], "--alpha0"),
        (["--alpha0", "0deg"], "--alpha0"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(args, needle, tmp_path):
    res = runner.invoke(app, ["simulate", "two-rotor", *args, "--out", str(tmp_path)])
    assert res.exit_code == 2, res.output
    assert needle in res.output and "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1, res.output
