"""The command line for the gyroframe: `derive`, `simulate`, `reproduce merkin1961`."""

import json
import textwrap

import pytest
import xarray as xr
from typer.testing import CliRunner

from gyrodyn.cli.main import app

runner = CliRunner()


def test_derive_latex_prints_the_four_equations():
    res = runner.invoke(app, ["derive", "gyroframe", "--latex"])
    assert res.exit_code == 0, res.output
    eqs = [line for line in res.stdout.splitlines() if "(4.17," in line]
    assert len(eqs) == 4 and all("= 0" in e for e in eqs)
    assert r"\varepsilon" in res.stdout and r"\dot{\alpha}" in res.stdout
    assert "V = " in res.stdout


def test_derive_python_is_the_generated_module():
    res = runner.invoke(app, ["derive", "gyroframe", "--python"])
    assert res.exit_code == 0
    namespace: dict = {}
    exec(compile(res.stdout, "<derived>", "exec"), namespace)
    from gyrodyn.models._generated import gyroframe as committed

    assert set(namespace["__all__"]) == set(committed.__all__)


def test_derive_design_spring_lists_the_quadratic_form():
    res = runner.invoke(app, ["derive", "gyroframe", "--spring", "design"])
    assert res.exit_code == 0
    assert "W[alpha_gamma]" in res.stdout and "W[beta_gamma]" not in res.stdout


def test_reproduce_merkin1961_json():
    res = runner.invoke(app, ["reproduce", "merkin1961", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["paper"] == "merkin1961"
    assert {"eps0", "N_eps0", "quadratic_form", "stability_margin", "nu"} <= set(data)
    assert {"first_integral_rel_drift", "eigenvalues_damped", "checks"} <= set(data)


def test_simulate_flags_write_netcdf_csv_and_plot(tmp_path):
    res = runner.invoke(
        app,
        ["simulate", "gyroframe", "--duration", "20min", "--beta0", "0.1deg",
         "--out", str(tmp_path), "--format", "both", "--json"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["status"] == "COMPLETED" and summary["duration_s"] == pytest.approx(1200.0)
    assert 0.05 < summary["max_tilt_deg"] < 90
    ds = xr.open_dataset(tmp_path / "gyroframe.nc")
    assert {"alpha", "beta", "gamma", "epsilon", "v", "omega", "V"} <= set(ds.data_vars)
    assert ds["beta"].attrs["units"] == "deg" and float(ds["beta"][0]) == pytest.approx(0.1)
    assert (tmp_path / "gyroframe.csv").stat().st_size > 0
    assert (tmp_path / "gyroframe.png").stat().st_size > 10_000


def test_simulate_scenario_file(tmp_path):
    res = runner.invoke(
        app,
        ["simulate", "gyroframe", "--scenario", "examples/zigzag.toml", "--duration", "10min",
         "--out", str(tmp_path), "--json"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["max_tilt_deg"] < 1e-6  # starts on the design motion of sect. 5


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--speed", "600kn", "--latitude", "0deg"], "too fast"),
        (["--beta0", "90deg"], "gimbal lock"),
        (["--H", "-1 N*m*s"], "--H: -1 N*m*s is outside its range; allowed: H > 0 N*m*s"),
        (["--mass", "0 kg"], "--mass: 0 kg is outside its range; allowed: mass > 0 kg"),
        (["--arm", "3 kg"], "--arm"),
        (["--latitude", "90deg"], "latitude"),
        (["--format", "xls"], "--format"),
        (["--rtol", "1"], "--rtol"),
        (["--duration", "0 s"], "duration"),
    ],
)
def test_simulate_bad_input_exit_2(args, needle, tmp_path):
    res = runner.invoke(app, ["simulate", "gyroframe", *args, "--out", str(tmp_path)])
    assert res.exit_code == 2, res.output
    assert needle in res.output and "Traceback" not in res.output


def test_simulate_bad_scenario_lists_every_problem(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        textwrap.dedent(
            """
            [start]
            latitude = "95 deg"
            speed = "20"
            course = "0 deg"
            [[legs]]
            kind = "straight"
            duration = "-5 min"
            """
        )
    )
    res = runner.invoke(app, ["simulate", "gyroframe", "--scenario", str(bad)])
    assert res.exit_code == 2
    for needle in ("latitude", "speed", "duration"):
        assert needle in res.output


def test_scenario_errors_keep_table_names(tmp_path):
    """A problem message that names a TOML table ([rolling]) reaches the terminal intact: the
    CLI must not read the brackets as console markup."""
    path = tmp_path / "bad.toml"
    path.write_text(
        '[start]\nlatitude = "70 deg"\nspeed = "15 kn"\ncourse = "45 deg"\n'
        '[[legs]]\nkind = "straight"\nduration = "5 min"\n'
        '[rolling]\namplitude = "10 deg"\nperiod = "8 s"\n'
    )
    res = CliRunner().invoke(app, ["simulate", "gyroframe", "--scenario", str(path)])
    assert res.exit_code == 2
    assert "lever_arm" in res.output and "[rolling]" in res.output
