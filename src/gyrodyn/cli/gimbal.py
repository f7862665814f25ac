"""``gyrodyn drift gimbal``: drift of a gimbaled gyroscope over one nutation period."""

from __future__ import annotations

import math
import warnings
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import echo_json, fail, parse_range
from gyrodyn.errors import GyrodynError, InputError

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
    validated: Annotated[
        bool,
        typer.Option(
            "--validated",
            help="Also guaranteed (ball-arithmetic) enclosures of the drift over T and of the "
            "mean drift.",
        ),
    ] = False,
    prec: Annotated[
        int, typer.Option(help="Starting working precision of --validated (bits).")
    ] = 53,
    beta0_range: Annotated[
        str | None,
        typer.Option(
            help="With --validated: enclose the mean drift for every beta0 in LO:HI, e.g. "
            "29deg:31deg."
        ),
    ] = None,
    max_pieces: Annotated[int, typer.Option(help="Most pieces of the --beta0-range box.")] = 128,
) -> None:
    """Exact drift over T, Kuzmina's rigorous bound (2.8), the second approximation, the mean
    drift over the true nutation period, and the Magnus drift (Kuzmina 1985). With
    --validated, guaranteed enclosures of the drift over T and of the mean drift, as [lo, hi]
    decimal strings rounded outward."""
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
        if beta0_range is not None and not validated:
            raise InputError("--beta0-range", "given without --validated", "add --validated")
        box = (
            None
            if beta0_range is None
            else parse_range(beta0_range, "angle", "--beta0-range", strict=True)
        )
        if validated and not 16 <= prec <= 4096:
            raise InputError("--prec", f"got {prec}", "16 to 4096 bits")
        if validated and not 1 <= max_pieces <= 100_000:
            raise InputError("--max-pieces", f"got {max_pieces}", "1 to 100000")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # quadrature cross-checks report their own accuracy
            result = analyze_gimbal_drift(gyro, b0, ad0, bd0, pieces=pieces)
        out = result.to_dict()
        if validated:
            out.update(_validated(gyro, b0, ad0, bd0, prec, box, max_pieces))
    except GyrodynError as exc:
        fail(exc)
    if as_json:
        echo_json(out)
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
    if validated:

        def show(pair):
            return "none" if pair is None else f"[{pair[0]}, {pair[1]}]"

        rows += [
            ("(alpha(T) - alpha0)/T, guaranteed", show(out["drift_over_T_enclosure"]) + " 1/s"),
            ("mean drift, guaranteed", show(out["mean_drift_enclosure"]) + " 1/s"),
            ("working precision", f"{out['precision_bits']} bits ({out['validated']['status']})"),
        ]
        if "beta0_range" in out:
            r = out["beta0_range"]
            rows.append(
                (
                    f"mean drift for beta0 in [{r['beta0_deg'][0]:.6g}, {r['beta0_deg'][1]:.6g}]"
                    " deg",
                    show(r["mean_drift_enclosure"]) + f" 1/s ({r['pieces']} pieces)",
                )
            )
    for k, v in rows:
        table.add_row(k, v)
    Console().print(table)
    Console().print(out["explanation"], highlight=False)


def _validated(gyro, b0, ad0, bd0, prec, box, max_pieces) -> dict:
    """The keys that ``--validated`` adds (a contract): ``drift_over_T_enclosure``,
    ``mean_drift_enclosure`` ([lo, hi] decimal strings rounded outward, 1/s),
    ``precision_bits``; the full result under ``validated``, a box under ``beta0_range``."""
    from gyrodyn.analysis.gimbal_validated import validated_gimbal_drift

    v = validated_gimbal_drift(gyro, b0, ad0, bd0, prec=prec, max_prec=max(424, prec))
    d = v.to_dict()
    out = {
        "drift_over_T_enclosure": d["drift_over_T_enclosure"],
        "mean_drift_enclosure": d["mean_drift_enclosure"],
        "precision_bits": d["precision_bits"],
        "validated": d,
    }
    if box is not None:
        vb = validated_gimbal_drift(
            gyro, box, ad0, bd0, prec=prec, max_prec=max(424, prec), max_pieces=max_pieces
        )
        db = vb.to_dict()
        out["beta0_range"] = {
            "beta0_deg": db["beta0_deg"],
            "mean_drift_enclosure": db["mean_drift_enclosure"],
            "true_period_enclosure": db["true_period_enclosure"],
            "pieces": db["pieces"],
            "precision_bits": db["precision_bits"],
            "seconds": db["seconds"],
            "status": db["status"],
        }
    return out
