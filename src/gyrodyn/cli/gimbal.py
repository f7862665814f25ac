"""``gyrodyn drift gimbal``: drift of a gimbaled gyroscope over one nutation period."""

from __future__ import annotations

import json
import math
import warnings
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import fail
from gyrodyn.errors import InputError

drift_app = typer.Typer(help="Drift of gyroscopes (Kuzmina 1985).", no_args_is_help=True)


@drift_app.command("gimbal")
def drift_gimbal(
    beta0: Annotated[str, typer.Option(help="Inner-ring angle beta0.")] = "30deg",
    alpha_rate0: Annotated[str, typer.Option(help="Initial rate alpha'0, e.g. 8/s.")] = "8/s",
    beta_rate0: Annotated[str, typer.Option(help="Initial rate beta'0.")] = "0/s",
    H: Annotated[str, typer.Option("--H", help="Rotor angular momentum.")] = "6e3 gf*cm*s",
    I: Annotated[  # noqa: E741 (the paper's symbol)
        str, typer.Option("--I", help="I0 = A2 + C1 (g = gram-force: 'g cm s^2').")
    ] = "6 gf*cm*s^2",
    B0: Annotated[str, typer.Option("--B0", help="B0 = B1 + A.")] = "4 gf*cm*s^2",
    D: Annotated[str, typer.Option("--D", help="D = C1 - A - A1.")] = "0 gf*cm*s^2",
    pieces: Annotated[int, typer.Option(help="Subintervals of the rigorous integrals.")] = 400,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Exact drift over T, Kuzmina's rigorous bound (2.8), the second approximation, the mean
    drift over the true nutation period, and the Magnus drift (Kuzmina 1985)."""
    from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift
    from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
    from gyrodyn.units import parse_quantity

    try:
        if not 1 <= pieces <= 100_000:
            raise InputError("--pieces", f"got {pieces}", "1 to 100000")
        gyro = GimbalGyroscope(
            parse_quantity(H, "angular_momentum", "--H"),
            parse_quantity(I, "inertia", "--I"),
            parse_quantity(B0, "inertia", "--B0"),
            parse_quantity(D, "inertia", "--D"),
        )
        b0 = parse_quantity(beta0, "angle", "--beta0")
        ad0 = parse_quantity(alpha_rate0, "angular_rate", "--alpha-rate0")
        bd0 = parse_quantity(beta_rate0, "angular_rate", "--beta-rate0")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # quadrature cross-checks report their own accuracy
            result = analyze_gimbal_drift(gyro, b0, ad0, bd0, pieces=pieces)
    except InputError as exc:
        fail(exc)
    out = result.to_dict()
    if as_json:
        typer.echo(json.dumps(out, indent=2, allow_nan=False))
        return
    table = Table(title=f"Gimbal drift at beta0 = {math.degrees(b0):.6g} deg (Kuzmina 1985)")
    table.add_column("quantity")
    table.add_column("value")
    bound = out["drift_bound"]
    rows = [
        ("T (first approximation)", f"{out['T']:.6g} s"),
        ("true nutation period", f"{out['true_period']:.6g} s"),
        ("(alpha(T) - alpha0)/T exact", f"{out['drift_over_T']:.6g} 1/s"),
        ("rigorous bound (2.8)", f"[{bound[0]:.6g}, {bound[1]:.6g}] 1/s" if bound else
         "does not apply: " + out["drift_bound_reason"]),
        ("second approximation alpha^(2)(T)/T", f"{out['second_approximation_drift']:.6g} 1/s"),
        ("mean drift over the true period", f"{out['mean_drift']:.6g} 1/s"),
        ("Magnus drift", f"{out['magnus_drift']:.6g} 1/s"),
    ]  # fmt: skip
    for k, v in rows:
        table.add_row(k, v)
    Console().print(table)
    Console().print(out["explanation"], highlight=False)
