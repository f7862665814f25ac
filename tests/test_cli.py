"""The command line: contracts of `gyrodyn reproduce` and `gyrodyn floquet two-rotor`."""

import json
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from gyrodyn.cli.main import app

runner = CliRunner()


def test_floquet_two_rotor_json_contract():
    res = runner.invoke(
        app,
        [
            "floquet",
            "two-rotor",
            "--latitude",
            "80deg",
            "--speed",
            "30kn",
            "--circulation-period",
            "4min",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    for key in (
        "latitude_rad",
        "earth_rate",
        "p2",
        "nu2",
        "mu",
        "omega",
        "monodromy",
        "multipliers",
        "A1",
        "A2",
        "stable",
        "instability_band",
    ):
        assert key in data
    assert data["latitude_rad"] == pytest.approx(1.3962634015954636)
    assert len(data["multipliers"]) == 4 and all(len(m) == 2 for m in data["multipliers"])
    assert data["stable"] is True
    assert data["instability_band"]["inside"] is True


def test_floquet_units_and_forms():
    a = runner.invoke(
        app,
        [
            "floquet",
            "two-rotor",
            "--speed",
            "15.433333m/s",
            "--circulation-period",
            "240s",
            "--latitude",
            "1.3962634rad",
            "--json",
        ],
    )
    b = runner.invoke(app, ["floquet", "two-rotor", "--json"])
    assert a.exit_code == b.exit_code == 0
    assert json.loads(a.stdout)["A1"] == pytest.approx(json.loads(b.stdout)["A1"], abs=1e-6)
    for form in ("exact", "full"):
        r = runner.invoke(
            app,
            [
                "floquet",
                "two-rotor",
                "--form",
                form,
                "--json",
                "--Pl",
                "4550 g cm",
                "--s",
                "200 g cm",
                "--2B",
                "21e4 g cm s",
            ],
        )
        assert r.exit_code == 0, r.output
        assert json.loads(r.stdout)["form"] == form


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--latitude", "90deg"], "latitude"),
        (["--latitude", "-91deg"], "latitude"),
        (["--speed", "30"], "unit"),
        (["--speed", "800m/s", "--form", "full", "--latitude", "5deg"], "cos(eps0)"),
        (["--circulation-period", "-4min"], "period"),
        (["--circulation-period", "0s"], "period"),
        (["--Pl", "0 g cm"], "Pl"),
        (["--s", "-200 g cm"], "--s: -200 gf*cm is outside its range; allowed: s > 0 gf*cm"),
        (["--2B", "-1 g cm s"], "2B"),
        (["--form", "weird"], "--form"),
    ],
)
def test_bad_input_exit_2_no_traceback(args, needle):
    res = runner.invoke(app, ["floquet", "two-rotor", *args])
    assert res.exit_code == 2
    assert needle in res.output
    assert "Traceback" not in res.output


def test_reproduce_json_and_out(tmp_path):
    res = runner.invoke(app, ["reproduce", "koshlyakov1959", "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["stable"] is True and data["A1"] == pytest.approx(-2.848, abs=5e-4)
    assert (tmp_path / "results.json").exists()
    table = runner.invoke(app, ["reproduce"])
    assert table.exit_code == 0 and "(4.16)" in table.stdout


def test_console_script_help_everywhere():
    for args in ([], ["reproduce"], ["floquet"], ["floquet", "two-rotor"]):
        out = subprocess.run(
            [sys.executable, "-m", "gyrodyn.cli.main", *args, "--help"],
            capture_output=True,
            text=True,
            check=False,
        )
        assert out.returncode == 0 and "Usage" in out.stdout


def test_floquet_two_rotor_reports_distance_and_exponents():
    """The boundary distance: the signed distance of (A1, A2) to the boundary of (3.8), and the
    Floquet exponents (neutral at the paper's stable point: real parts ~ 0)."""
    from gyrodyn.stability.lyapunov import boundary_distance

    res = runner.invoke(app, ["floquet", "two-rotor", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["boundary_distance"] == pytest.approx(
        float(boundary_distance(data["A1"], data["A2"])), rel=1e-12
    )
    assert data["boundary_distance"] > 0 and data["stable"] is True
    exps = np.array(data["characteristic_exponents"])
    assert exps.shape == (4, 2) and np.max(np.abs(exps[:, 0])) < 1e-9
