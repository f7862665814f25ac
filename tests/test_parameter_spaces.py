"""Parameter spaces (gyrodyn.parameters): one declaration gives the CLI options, chart axes,
JSON keys and validation of every command of a model."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from gyrodyn.cli.chart import register_model_chart
from gyrodyn.cli.floquet import register_model_floquet
from gyrodyn.cli.main import app as gyrodyn_app
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR, TWO_ROTOR_SPACE
from gyrodyn.parameters import Choice, Parameter, ParameterSpace
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.model import PeriodicModel
from gyrodyn.sweep import Axis, Chart, run_chart

runner = CliRunner()


class Toy(PeriodicModel):
    """x' = (alpha + beta cos t + gamma) x: one multiplier exp(2 pi (alpha + gamma)) exactly."""

    name = "toy"
    title = "toy scalar system"
    source = "this test"
    default_axes = ("alpha=-1:1:5", "beta=0:1:3")

    def __init__(self, space: ParameterSpace) -> None:
        self.space = space

    def system(self, params, **choices):
        alpha, beta = np.asarray(params["alpha"]), np.asarray(params["beta"])
        gamma = np.asarray(params.get("gamma", 0.0))

        def matrix(t):
            a = alpha + beta * np.cos(t) + gamma
            return np.asarray(a, dtype=float)[..., None, None]

        return LinearPeriodicSystem(matrix, 2 * math.pi, 1, name="toy", harmonics=1)


def _space(*extra: Parameter) -> ParameterSpace:
    return ParameterSpace(
        (
            Parameter("alpha", "dimensionless", "", -0.5, "growth", lower=-5.0, upper=5.0,
                      reason="the toy's range"),
            Parameter("beta", "dimensionless", "", 0.3, "modulation", lower=0.0,
                      reason="an amplitude"),
            *extra,
        )
    )  # fmt: skip


def _app(model) -> typer.Typer:
    app = typer.Typer()
    chart, floquet = typer.Typer(), typer.Typer()
    app.add_typer(chart, name="chart")
    app.add_typer(floquet, name="floquet")
    register_model_chart(model, chart)
    register_model_floquet(model, floquet)
    return app


def test_a_new_parameter_gives_option_axis_and_json_key_with_no_other_edit(tmp_path):
    gamma = Parameter("gamma", "dimensionless", "", 0.0, "shift", lower=-1.0, upper=1.0,
                      reason="small")  # fmt: skip
    before, after = Toy(_space()), Toy(_space(gamma))
    help_before = runner.invoke(_app(before), ["floquet", "toy", "--help"]).output
    assert "--gamma" not in help_before
    app = _app(after)
    for command in (["floquet", "toy"], ["chart", "toy"]):
        res = runner.invoke(app, [*command, "--help"], env={"COLUMNS": "200"})
        assert res.exit_code == 0 and "--gamma" in res.output, res.output
    # the JSON key, and the value reaching the model: rho = exp(2 pi (alpha + gamma))
    res = runner.invoke(app, ["floquet", "toy", "--alpha", "-0.2", "--gamma", "0.05", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["parameters"]["gamma"] == 0.05
    rho = complex(*out["multipliers"][0])
    assert rho.real == pytest.approx(math.exp(2 * math.pi * (-0.15)), rel=1e-9)
    assert out["verdict"] == "stable"
    # the chart axis
    axis = Axis.parse("gamma=-0.5:0.5:3", after.space, "--y")
    chart = Chart(after, Axis.parse("alpha=-1:1:5", after.space), axis)
    ds = run_chart(chart, tmp_path / "parts")
    assert ds["y"].attrs["parameter"] == "gamma"
    # its validation, from the declaration alone
    res = runner.invoke(app, ["floquet", "toy", "--gamma", "3"])
    assert res.exit_code == 2 and "--gamma" in res.output and "-1 <= gamma <= 1" in res.output
    with pytest.raises(InputError, match="gamma"):
        Axis.parse("gamma=0:2:3", after.space)
    assert [p["name"] for p in after.describe()["parameters"]] == ["alpha", "beta", "gamma"]


def test_chart_verdicts_of_a_non_reciprocal_model(tmp_path):
    """The toy's multiplier is exp(2 pi (alpha + gamma)): asymptotically stable for alpha < 0,
    unstable for alpha > 0, whatever beta (the general verdict, not Lyapunov's)."""
    model = Toy(_space())
    chart = Chart(model, Axis.parse("alpha=-1:1:5", model.space),
                  Axis.parse("beta=0:1:3", model.space, "--y"))  # fmt: skip
    ds = run_chart(chart, tmp_path / "parts")
    names = ds["verdict"].attrs["flag_meanings"].split()
    got = np.array(names, dtype=object)[ds["verdict"].values]
    alpha = ds["x"].values
    assert set(got[:, alpha < 0].ravel()) == {"ASYMPTOTICALLY_STABLE"}
    assert set(got[:, alpha > 0].ravel()) == {"UNSTABLE"}
    assert "A1" not in ds and "margin_krein" not in ds  # Lyapunov's (3.8) is for 4x4 only


# ------------------------------------------------------------------- Parameter itself
def test_ranges_open_closed_and_magnitude():
    lat = TWO_ROTOR_SPACE["latitude"]
    assert lat.allowed == "-90 deg < latitude < 90 deg"
    lat.check([-1.5, 0.0, 1.5])
    for bad in (math.pi / 2, -math.pi / 2, math.inf, math.nan):
        with pytest.raises(InputError) as info:
            lat.check(bad)
        assert info.value.parameter == "latitude"
        assert info.value.hint == lat.reason
    T = TWO_ROTOR_SPACE["circulation-period"]
    assert T.allowed == "circulation-period > 0 min"
    with pytest.raises(InputError, match="0 min is outside its range"):
        T.check(0.0)
    with pytest.raises(InputError, match=r"not a finite number"):
        T.check([60.0, math.inf])
    assert TWO_ROTOR_SPACE["speed"].allowed == "speed >= 0 kn"
    TWO_ROTOR_SPACE["speed"].check(0.0)


def test_parse_reads_units_and_checks_the_range():
    T = TWO_ROTOR_SPACE["circulation-period"]
    assert T.parse("4min") == 240.0
    assert T.parse("240 s") == 240.0
    with pytest.raises(InputError, match="has no unit"):
        T.parse("4")
    with pytest.raises(InputError) as info:
        T.parse("-4min", "--circulation-period")
    assert info.value.parameter == "--circulation-period"
    assert T.parse_range("3.9min:4.1min") == pytest.approx((234.0, 246.0))
    with pytest.raises(InputError, match="reversed"):
        T.parse_range("5min:4min")


def test_defaults_are_the_papers_point_and_round_trip_through_their_text():
    assert TWO_ROTOR_SPACE.defaults() == dict(TWO_ROTOR.reference)
    for p in TWO_ROTOR_SPACE:
        assert p.parse(p.default_text) == pytest.approx(p.default, rel=1e-12, abs=1e-15)


def test_space_point_fills_defaults_broadcasts_and_names_unknowns():
    p = TWO_ROTOR_SPACE.point({"speed": np.array([1.0, 2.0])})
    assert {k: v.shape for k, v in p.items()} == dict.fromkeys(TWO_ROTOR_SPACE.names, (2,))
    with pytest.raises(InputError) as info:
        TWO_ROTOR_SPACE.point({"depth": 3.0})
    assert info.value.parameter == "depth" and "circulation-period" in info.value.allowed


def test_a_default_outside_its_own_range_is_a_declaration_error():
    with pytest.raises(ValueError, match="default"):
        Parameter("x", "dimensionless", "", 2.0, "x", upper=1.0)


def test_choices_and_duplicate_names():
    form = Choice("form", ("a", "b"), "a", "which")
    assert form.check("b") == "b"
    with pytest.raises(InputError, match=r"a \| b"):
        form.check("c")
    with pytest.raises(ValueError, match="duplicate"):
        ParameterSpace((Parameter("form", "dimensionless", "", 0.0, "x"),), (form,))


def test_models_json_lists_every_model_with_its_space():
    res = runner.invoke(gyrodyn_app, ["models", "--json"])
    assert res.exit_code == 0, res.output
    models = {m["name"]: m for m in json.loads(res.output)["models"]}
    assert {"two-rotor", "gyroframe", "gimbal"} <= set(models)
    assert models["gimbal"]["periodic"] is False and models["two-rotor"]["periodic"] is True
    params = {p["name"]: p for p in models["two-rotor"]["parameters"]}
    assert list(params) == list(TWO_ROTOR_SPACE.names)
    assert params["circulation-period"]["unit"] == "min"
    assert params["circulation-period"]["default"] == 4.0
    assert params["latitude"]["range"]["upper"] == 90.0
    for p in params.values():
        assert {"name", "unit", "default", "range", "doc", "source"} <= set(p)


def test_display_factors_agree_with_pint():
    """The factors that keep pint out of ``--help`` are pint's own (every built-in unit)."""
    from gyrodyn.models.catalog import parameter_spaces
    from gyrodyn.units import DISPLAY_FACTORS, registry

    for (si, unit), factor in DISPLAY_FACTORS.items():
        exact = registry().Quantity(1.0, si).to(unit).magnitude if unit else 1.0
        assert factor == pytest.approx(exact, rel=1e-15), (si, unit)
    for _, space in parameter_spaces().values():
        for p in space:
            pair = (p.quantity_kind.si_unit, p.unit)
            assert pair in DISPLAY_FACTORS or pair[0] == pair[1], pair


def test_markdown_table_of_the_guide():
    table = TWO_ROTOR_SPACE.markdown_table()
    for p in TWO_ROTOR_SPACE:
        # a table cell escapes the bars of |x|
        assert f"`{p.option}`" in table and p.allowed.replace("|", "\\|") in table
