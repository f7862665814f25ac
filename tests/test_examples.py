"""Every shipped voyage in examples/ loads, says what it does, and runs with both ship models.

The two-rotor compass runs every example in tests/test_simulate_two_rotor.py; here each one
runs with the gyroframe, and the claims written in the files' comments are checked.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from gyrodyn.cli.main import app
from gyrodyn.models.gyroframe import Gyroframe, TrihedronMotion
from gyrodyn.scenarios.file import load_scenario

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("*.toml"))
#: Total times stated in each file's header comment (s).
STATED_TOTAL_S = {
    "koshlyakov1959_circulation": 7200.0,
    "merkin1961_turn": 7230.0,
    "north_south_80deg_circulation": 4020.0,
    "rolling_70deg": 600.0,
    "zigzag": 1360.0,
}


def test_every_example_is_listed_here():
    assert {p.stem for p in EXAMPLES} == set(STATED_TOTAL_S)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_loads_with_its_stated_duration(path):
    sc = load_scenario(path)
    assert sc.name and sc.description.strip()
    assert sc.duration_s == pytest.approx(STATED_TOTAL_S[path.stem], rel=1e-12)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs_with_the_gyroframe(path, tmp_path):
    """``gyrodyn simulate gyroframe --scenario FILE`` (at most 30 min of it) completes and
    writes unit-annotated histories."""
    duration = min(STATED_TOTAL_S[path.stem], 1800.0)
    res = CliRunner().invoke(
        app,
        ["simulate", "gyroframe", "--scenario", str(path), "--duration", f"{duration}s",
         "--beta0", "0.05deg", "--damping", "0.5 N*m*s", "--rtol", "1e-8", "--out", str(tmp_path),
         "--json"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["status"] == "COMPLETED"
    assert summary["duration_s"] == pytest.approx(duration)
    ds = xr.open_dataset(tmp_path / "gyroframe.nc")
    assert all("units" in ds[v].attrs for v in ds.data_vars)
    assert (tmp_path / "gyroframe.png").stat().st_size > 10_000


def test_merkin_turn_passes_nu_only_in_the_fast_turn():
    """examples/merkin1961_turn.toml: omega < nu (Merkin 1961, (6.7)) everywhere except the
    30 s turn at 3 deg/s, where it passes nu, as its comment says."""
    sc = load_scenario(next(p for p in EXAMPLES if p.stem == "merkin1961_turn"))
    frame = Gyroframe(10.0, 10.0, 3.75e-3)
    t = np.linspace(0.0, sc.duration_s, 14461)
    v, _, omega = TrihedronMotion.from_maneuver(sc.maneuver)(t)
    ratio = np.abs(omega) / frame.nu_rad_s(v)
    fast = (t >= 6000.0) & (t <= 6030.0)  # 20 + 60 + 20 min, then 30 s
    assert ratio[fast].max() > 1.0
    assert ratio[~fast].max() < 0.2


def test_koshlyakov_circulation_closes_every_period():
    """examples/koshlyakov1959_circulation.toml: circulations to port with period 4 min at
    30 kn, started North (Koshlyakov 1959, sect. 4): the velocity repeats every 240 s."""
    sc = load_scenario(next(p for p in EXAMPLES if p.stem == "koshlyakov1959_circulation"))
    t = np.linspace(0.0, 240.0, 97)
    v0 = np.array(sc.maneuver.velocity(t))
    v1 = np.array(sc.maneuver.velocity(t + 240.0 * 7))
    np.testing.assert_allclose(v1, v0, atol=1e-9 * 30 * 1852 / 3600)
    v_n, v_e = sc.maneuver.velocity(np.array([0.0, 60.0]))
    assert v_n[0] == pytest.approx(30 * 1852 / 3600) and v_e[1] < 0  # North, then to port
    assert math.isclose(float(np.hypot(v_n[1], v_e[1])), 30 * 1852 / 3600, rel_tol=1e-12)
