"""``gyrodyn floquet MODEL``: the monodromy matrix, multipliers and verdict at one point.

``floquet two-rotor`` keeps its full report (Koshlyakov's first approximation beside the
Floquet analysis); every other built-in periodic model gets the generic command, its options
generated from its parameter space, and ``floquet system --file F.toml --set NAME=VALUE``
takes a user's own periodic system.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import echo_json, fail, warn
from gyrodyn.cli.spaces import option_names, parse_settings, parse_values, space_options
from gyrodyn.errors import GyrodynError, GyrodynWarning, InputError, TuningWarning
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR_SPACE

__all__ = ["floquet_app", "floquet_summary"]

floquet_app = typer.Typer(
    help="Floquet (periodic-coefficient) stability analyses.", no_args_is_help=True
)

JsonFlag = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of a table.")]
RtolOption = Annotated[float, typer.Option(help="Integration tolerance.")]
MethodOption = Annotated[
    str, typer.Option(help="auto (the fastest path that meets rtol), taylor or dopri5.")
]


def _emit(obj: dict, as_json: bool, table_fn) -> None:
    if as_json:
        echo_json(obj)
    else:
        Console(width=None if sys.stdout.isatty() else 140).print(table_fn(obj))


def _check_rtol(rtol: float) -> None:
    if not (0 < rtol < 1e-3):
        raise InputError("--rtol", f"got {rtol!r}", "0 < rtol < 1e-3")


@floquet_app.command("two-rotor")
@space_options(TWO_ROTOR_SPACE)
def floquet_two_rotor(
    rtol: RtolOption = 1e-10, as_json: JsonFlag = False, *, values: dict, choices: dict
) -> None:
    """Monodromy matrix, multipliers and Lyapunov's verdict (3.8) for the two-rotor compass
    (Koshlyakov 1959) on successive circulations to port."""
    from gyrodyn.analysis.two_rotor import analyze_two_rotor
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
    from gyrodyn.report.text import floquet_table

    names = option_names(TWO_ROTOR_SPACE)
    try:
        _check_rtol(rtol)
        p = parse_values(TWO_ROTOR_SPACE, values)
        TWO_ROTOR.check({k: [v] for k, v in p.items()}, **choices)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GyrodynWarning)
            result = analyze_two_rotor(
                TWO_ROTOR.compass(p), p["latitude"], p["speed"], p["circulation-period"],
                form=choices["form"], initial_course_rad=p["initial-course"], rtol=rtol,
            )  # fmt: skip
    except GyrodynError as exc:
        fail(exc, names)
    # the tuning (2.2) is reported in the table and the JSON (tuning_ratio, warnings), not as
    # a warning on every run of the paper's own compass
    warn(w.message for w in caught if not issubclass(w.category, TuningWarning))
    out = result.to_dict()
    out["parameters"] = TWO_ROTOR_SPACE.display(p)
    _emit(out, as_json, floquet_table)


def floquet_summary(model, p: dict[str, float], choices: dict[str, str], *, rtol: float,
                    method: str = "auto") -> dict:  # fmt: skip
    """The generic Floquet report of one point of any periodic model (JSON-ready).

    Keys: ``model``, ``parameters`` (display units) and ``parameters_si``, ``period_s``,
    ``multipliers`` and ``exponents`` (``[re, im]`` pairs by decreasing modulus; exponents
    ``log(rho) / T`` per unit of t), ``verdict`` (``"stable"``, ``"unstable"`` or
    ``"undecided"``, the kind after a colon where known), ``general_verdict`` (the message),
    ``status`` (of the integration), ``error_estimate``, ``liouville_residual``, ``monodromy``.
    """
    import numpy as np

    from gyrodyn.stability.solve import solve_floquet

    point = model.space.point(p)
    params = {k: np.atleast_1d(v) for k, v in point.items()}
    model.check(params, **choices)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GyrodynWarning)
        sol = solve_floquet(model.system(params, **choices), rtol=rtol, method=method)
    rho = np.asarray(sol.multipliers)[0]
    exps = np.asarray(sol.characteristic_exponents)[0]
    status = sol.monodromy.statuses().ravel()[0]
    from gyrodyn.stability.verdict import FloquetVerdict

    general = list(FloquetVerdict)[int(np.asarray(sol.general_verdict).ravel()[0])]
    liouville = getattr(sol.monodromy, "liouville_residual", None)
    out = {
        "model": model.name,
        "title": model.title,
        **choices,
        "parameters": model.space.display({k: float(v[0]) for k, v in params.items()}),
        "parameters_si": {k: float(v[0]) for k, v in params.items()},
        "period_s": float(np.ravel(sol.system.period_s)[0]),
        "dimension": int(sol.system.dimension),
        "multipliers": [[float(r.real), float(r.imag)] for r in rho],
        "multiplier_moduli": [float(abs(r)) for r in rho],
        "exponents": [[float(e.real), float(e.imag)] for e in exps],
        "verdict": str(np.asarray(sol.verdict_labels()).ravel()[0]),
        "general_verdict": general.value,
        "status": status.value,
        "status_name": status.name,
        "error_estimate": float(np.ravel(sol.monodromy.error_estimate)[0]),
        "monodromy": np.asarray(sol.monodromy.matrix)[0].tolist(),
    }
    if liouville is not None:
        out["liouville_residual"] = float(np.ravel(liouville)[0])
    return out


def _table(obj: dict) -> Table:
    t = Table(title=f"{obj['title']}: {obj['verdict']}")
    t.add_column("quantity")
    t.add_column("value")
    for name, v in obj["parameters"].items():
        t.add_row(name, f"{v:.6g}")
    t.add_row("period T", f"{obj['period_s']:.6g}")
    for k, (re, im) in enumerate(obj["multipliers"]):
        t.add_row(f"rho_{k + 1}", f"{re:.9g} {im:+.9g}i  (|rho| = {abs(complex(re, im)):.9g})")
    t.add_row("verdict", obj["general_verdict"])
    t.add_row("integration", f"{obj['status']} (error estimate {obj['error_estimate']:.2e})")
    return t


def register_model_floquet(model, app: typer.Typer = floquet_app) -> None:
    """``gyrodyn floquet NAME`` for a periodic model (options from its space)."""

    @space_options(model.space)
    def command(
        rtol: RtolOption = 1e-10, method: MethodOption = "auto", as_json: JsonFlag = False,
        *, values: dict, choices: dict,
    ) -> None:  # fmt: skip
        try:
            _check_rtol(rtol)
            p = parse_values(model.space, values)
            out = floquet_summary(model, p, choices, rtol=rtol, method=method)
        except GyrodynError as exc:
            fail(exc, option_names(model.space))
        _emit(out, as_json, _table)

    command.__doc__ = (
        f"Monodromy matrix, multipliers and verdict for the {model.title} at one point."
    )
    app.command(model.name)(command)


@floquet_app.command("system")
def floquet_system(
    file: Annotated[Path, typer.Option("--file", help="The system's TOML file.")],
    settings: Annotated[
        list[str] | None,
        typer.Option("--set", help="Parameter NAME=VALUE (with its unit); repeatable."),
    ] = None,
    rtol: RtolOption = 1e-10,
    method: MethodOption = "auto",
    as_json: JsonFlag = False,
) -> None:
    """Monodromy matrix, multipliers, exponents and verdict of a user-defined linear periodic
    system x' = A(t; p) x (a TOML file, see examples/systems/); unset parameters take their
    defaults."""
    names = {}
    try:
        from gyrodyn.models.periodic_system import load_system

        _check_rtol(rtol)
        model = load_system(file)
        names = {name: f"--set {name}" for name in model.space.names}
        texts = parse_settings(settings or [])
        p = parse_values(model.space, texts, names)
        out = floquet_summary(model, p, {}, rtol=rtol, method=method)
    except GyrodynError as exc:
        fail(exc, names)
    _emit(out, as_json, _table)


def _register_builtin() -> None:
    from gyrodyn.models.catalog import periodic_models

    for model in periodic_models().values():
        if model.name != "two-rotor":  # it has its own, fuller report above
            register_model_floquet(model)


_register_builtin()
