"""`gyrodyn drift gimbal` and `gyrodyn reproduce kuzmina1985` (Kuzmina 1985)."""

import json
import math

import pytest
from typer.testing import CliRunner

from gyrodyn.cli.main import app

runner = CliRunner()

KEYS = ("T", "drift_over_T", "drift_bound", "alpha2_T", "mean_drift", "true_period", "magnus_drift")


def drift(*args):
    return runner.invoke(app, ["drift", "gimbal", *args])


def drift_json(*args):
    res = drift(*args, "--json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


@pytest.fixture(scope="module")
def default():
    return drift_json()


def same(a, b, rel):
    for key in KEYS:  # drift_bound: a pair, compared elementwise
        assert a[key] == pytest.approx(b[key], rel=rel), key


def test_json_contract(default):
    """Kuzmina 1985, sect. 3's example by default: beta0 = 30 deg, alpha'0 = 8/s."""
    for key in KEYS:
        assert key in default, key
    lo, hi = default["drift_bound"]
    assert lo <= default["drift_over_T"] <= hi
    assert -0.204 <= lo < hi <= 0.076  # inside the published enclosure (3.2)
    assert abs(default["T"] * math.cos(math.radians(30)) - 5.130e-3) <= 0.5e-6
    assert round(default["magnus_drift"], 3) == -0.021


def test_explicit_parameters_equal_defaults(default):
    custom = drift_json(
        "--H", "6e3 gf*cm*s", "--I", "6 gf*cm*s^2", "--B0", "4 gf*cm*s^2", "--D", "0 gf*cm*s^2",
        "--beta0", "30deg", "--alpha-rate0", "8/s", "--beta-rate0", "0/s",
    )  # fmt: skip
    same(custom, default, rel=1e-14)  # the same floats reach the same computation


def test_si_input(default):
    """SI spellings of the same gyro: 6e3 gf cm s = 0.588399 N m s, 6 gf cm s^2 =
    5.88399e-4 kg m^2 (exact decimals), 30 deg = pi/6 rad, 8/s = 8 rad/s."""
    si = drift_json(
        "--H", "0.588399 N*m*s", "--I", "5.88399e-4 kg*m^2", "--B0", "3.92266e-4 kg*m^2",
        "--D", "0 kg*m^2", "--beta0", f"{math.pi / 6!r} rad", "--alpha-rate0", "8 rad/s",
    )  # fmt: skip
    # the unit conversions differ by a few ulps; every output depends smoothly on the inputs
    same(si, default, rel=1e-9)
    deg = drift_json("--alpha-rate0", f"{math.degrees(8.0)!r} deg/s")
    same(deg, default, rel=1e-9)


def test_large_rate_bound_does_not_apply():
    """Kuzmina 1985, sect. 3: for larger rates (3.1) fails and (3.2) cannot be used."""
    out = drift_json("--alpha-rate0", "30/s", "--pieces", "60")
    assert out["drift_bound"] is None
    assert out["drift_bound_applies"] is False
    assert "(2.7)" in out["drift_bound_reason"]
    for key in ("drift_over_T", "mean_drift", "true_period", "magnus_drift", "alpha2_T"):
        assert isinstance(out[key], float)
    table = drift("--alpha-rate0", "30/s", "--pieces", "60")
    assert table.exit_code == 0, table.output
    assert "does not apply" in table.stdout and "(2.7)" in table.stdout


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--beta0", "90deg"], "beta0"),
        (["--beta0", "-90deg"], "beta0"),
        (["--H=-6e3 gf*cm*s"], "H (angular momentum)"),
        (["--H", "6e3"], "--H"),
        (["--I=-6 gf*cm*s^2"], "I0 = A2 + C1"),
        (["--I", "6 gf*cm"], "--I"),
        (["--B0=-4 gf*cm*s^2"], "B0 = B1 + A"),
        (["--D", "6 gf*cm*s^2"], "D = C1 - A - A1"),
        (["--alpha-rate0", "8"], "--alpha-rate0"),
        (["--beta-rate0", "3 deg"], "--beta-rate0"),
        (["--pieces", "0"], "--pieces"),
    ],
)
def test_bad_input_exit_2_no_traceback(args, needle):
    res = drift(*args)
    assert res.exit_code == 2, res.output
    assert needle in res.output
    assert "error" in res.output
    assert "Traceback" not in res.output


def test_reproduce_kuzmina1985_json():
    res = runner.invoke(app, ["reproduce", "kuzmina1985", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert all(c["ok"] for c in data["checks"])
    for key in KEYS:
        assert key in data
