"""``gyrodyn drift gimbal`` on bad and edge inputs: one line, exit 2, bounded time."""

import json
import math
import time

import pytest
from typer.testing import CliRunner

from gyrodyn.cli.main import app
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
from gyrodyn.models.gimbal_space import GIMBAL_SPACE

runner = CliRunner()

#: a generous bound on the wall time of one refused input (s)
BOUND_S = 20.0

BAD = [
    # (arguments, the option the message must name)
    (["--beta0", "90deg"], "--beta0"),
    (["--beta0", "-90deg"], "--beta0"),
    (["--beta0", "91deg"], "--beta0"),
    (["--beta0", "100deg"], "--beta0"),
    (["--beta0", "180deg"], "--beta0"),
    (["--beta0", "-91deg"], "--beta0"),
    (["--beta0", "89.9999deg"], "--beta0"),
    (["--beta0", "nan deg"], "--beta0"),
    (["--beta0", "inf deg"], "--beta0"),
    (["--beta0", "30"], "--beta0"),
    (["--beta0", ""], "--beta0"),
    (["--beta0", "30 m"], "--beta0"),
    (["--alpha-rate0", "nan/s"], "--alpha-rate0"),
    (["--alpha-rate0", "inf/s"], "--alpha-rate0"),
    (["--alpha-rate0", "1e12/s"], "--alpha-rate0"),
    (["--alpha-rate0", "-1e12/s"], "--alpha-rate0"),
    (["--alpha-rate0", "300/s"], "--alpha-rate0"),
    (["--alpha-rate0", "8"], "--alpha-rate0"),
    (["--alpha-rate0", ""], "--alpha-rate0"),
    (["--alpha-rate0", "0/s"], "--alpha-rate0"),
    (["--beta-rate0", "nan/s"], "--beta-rate0"),
    (["--beta-rate0", "1e12/s"], "--beta-rate0"),
    (["--beta-rate0", "3 deg"], "--beta-rate0"),
    (["--alpha-rate0", "0/s", "--beta-rate0", "5000/s"], "--beta-rate0"),
    (["--beta0", "89deg"], "--alpha-rate0"),  # 8/s at 89 deg swings past gimbal lock
    (["--H", "nan gf*cm*s"], "--H"),
    (["--H", "-6e3 gf*cm*s"], "--H"),
    (["--H", "0 gf*cm*s"], "--H"),
    (["--H", "6e3"], "--H"),
    (["--H", "1e300 gf*cm*s"], "--H"),
    (["--H", "1e-300 gf*cm*s"], "--H"),
    (["--I", "inf gf*cm*s^2"], "--I"),
    (["--I", "6 gf*cm"], "--I"),
    (["--I", "-6 gf*cm*s^2"], "--I"),
    (["--B0", "0 kg*m^2"], "--B0"),
    (["--B0", "nan kg*m^2"], "--B0"),
    (["--D", "6 gf*cm*s^2"], "--D"),
    (["--D", "-inf gf*cm*s^2"], "--D"),
    (["--validated", "--beta0-range", "31deg:29deg"], "--beta0-range"),
    (["--validated", "--beta0-range", "29deg:29deg"], "--beta0-range"),
    (["--validated", "--beta0-range", "29deg"], "--beta0-range"),
    (["--validated", "--beta0-range", "-inf deg:31deg"], "--beta0-range"),
    (["--validated", "--beta0-range", "29deg:nan deg"], "--beta0-range"),
    (["--validated", "--beta0-range", "29deg:95deg"], "--beta0-range"),
    (["--beta0-range", "29deg:31deg"], "--beta0-range"),
    (["--validated", "--prec", "8"], "--prec"),
    (["--pieces", "0"], "--pieces"),
]


@pytest.mark.parametrize(("args", "option"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_one_line_exit_2(args, option):
    start = time.perf_counter()
    res = runner.invoke(app, ["drift", "gimbal", *args])
    seconds = time.perf_counter() - start
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith(f"error: {option}"), lines[0]
    assert "allowed:" in lines[0]
    assert seconds < BOUND_S


def test_non_finite_named_as_such():
    res = runner.invoke(app, ["drift", "gimbal", "--beta0", "nan deg"])
    assert "not a finite number" in res.stderr and "gimbal lock (cos" not in res.stderr


def test_rate_bound_is_stated_and_holds():
    """The message's allowed interval of alpha'0 is where the nutation closes: D = 0,
    beta'0 = 0: -H (1 + sin beta0) / (2 I) < alpha'0 < H (1 - sin beta0) / (2 I)."""
    res = runner.invoke(app, ["drift", "gimbal", "--alpha-rate0", "300/s"])
    assert "-750 rad/s < alpha-rate0 < 250 rad/s" in res.stderr


def _json(*args):
    start = time.perf_counter()
    res = runner.invoke(app, ["drift", "gimbal", *args, "--json"])
    assert time.perf_counter() - start < BOUND_S
    assert res.exit_code == 0, res.output
    assert "NaN" not in res.stdout and "Infinity" not in res.stdout
    return json.loads(res.stdout)


@pytest.mark.parametrize(
    "args",
    [
        ["--beta0", "89deg", "--alpha-rate0", "0.05/s"],
        ["--beta0", "-89deg", "--alpha-rate0", "-0.05/s"],
        ["--alpha-rate0", "240/s", "--pieces", "60"],  # near the largest rate at 30 deg
        ["--alpha-rate0", "-8/s", "--beta-rate0", "4/s"],
        ["--beta0", "0deg", "--beta-rate0", "1/s"],
    ],
)
def test_valid_edges_answer_without_nan(args):
    out = _json(*args)
    for key in ("T", "drift_over_T", "mean_drift", "true_period", "magnus_drift"):
        assert isinstance(out[key], float) and math.isfinite(out[key]), key
        if key.endswith("drift") or key == "drift_over_T":
            assert out[f"{key}_deg_per_h"] == pytest.approx(out[key] * 206264.80624709636)
    assert set(out["inputs"]) == set(GIMBAL_SPACE.names)


def test_validated_near_gimbal_lock_bounded():
    """Inside the range, very near gimbal lock: answers (or says why) in bounded time."""
    start = time.perf_counter()
    res = runner.invoke(
        app, ["drift", "gimbal", "--beta0", "89.99deg", "--alpha-rate0", "-0.05/s",
              "--validated", "--json"],
    )  # fmt: skip
    assert time.perf_counter() - start < 60
    assert res.exit_code in (0, 4), res.output
    if res.exit_code == 0:
        out = json.loads(res.stdout)
        assert out["validated"]["drift_over_T_note"]
        assert out["mean_drift_enclosure"] is not None


def test_table_echoes_inputs_and_units():
    res = runner.invoke(app, ["drift", "gimbal", "--pieces", "60"])
    assert res.exit_code == 0, res.output
    for p in GIMBAL_SPACE:
        assert p.option in res.stdout
    assert "deg/h" in res.stdout and "ms" in res.stdout


def test_model_uses_the_space():
    gyro = GimbalGyroscope.from_space(GIMBAL_SPACE.defaults())
    assert gyro == GimbalGyroscope.kuzmina1985()
    with pytest.raises(Exception, match="gimbal lock"):
        gyro.nutation_period_s(math.radians(100.0))
