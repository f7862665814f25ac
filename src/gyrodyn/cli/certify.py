"""``gyrodyn certify two-rotor``: stability of the two-rotor compass proved in ball arithmetic."""

from __future__ import annotations

import json
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import (
    PL_DEFAULT,
    S_DEFAULT,
    TWO_B_DEFAULT,
    PlOption,
    StiffnessOption,
    TwoBOption,
    fail,
    parse_range,
)
from gyrodyn.errors import InputError

certify_app = typer.Typer(
    help="Guaranteed (validated) verdicts: proved, disproved or undecided.", no_args_is_help=True
)

_KINDS = {
    "latitude": "angle",
    "speed": "speed",
    "circulation-period": "time",
    "initial-course": "angle",
    "Pl": "torque",
    "s": "torque",
    "2B": "angular_momentum",
}


@certify_app.command("two-rotor")
def certify_two_rotor_cmd(
    latitude: Annotated[str, typer.Option(help="Latitude.")] = "80deg",
    speed: Annotated[str, typer.Option(help="Ship speed.")] = "30kn",
    circulation_period: Annotated[str, typer.Option(help="Circulation period T.")] = "4min",
    initial_course: Annotated[str, typer.Option(help="Course at t = 0.")] = "0deg",
    Pl: PlOption = PL_DEFAULT,
    s: StiffnessOption = S_DEFAULT,
    two_B: TwoBOption = TWO_B_DEFAULT,
    latitude_range: Annotated[
        str | None, typer.Option(help="A box instead: LO:HI, e.g. 79.9deg:80.1deg.")
    ] = None,
    speed_range: Annotated[str | None, typer.Option(help="LO:HI, e.g. 29kn:31kn.")] = None,
    circulation_period_range: Annotated[
        str | None, typer.Option(help="LO:HI, e.g. 3.9min:4.1min.")
    ] = None,
    form: Annotated[
        str, typer.Option(help="simplified (4.5) or exact (2.3) with (3.4)/(3.5).")
    ] = "simplified",
    prec: Annotated[int, typer.Option(help="Bits of the ball arithmetic (53 and up).")] = 53,
    max_prec: Annotated[
        int, typer.Option(help="An undecided point is retried at doubled precision up to this.")
    ] = 256,
    max_depth: Annotated[int, typer.Option(help="Bisections of an undecided box.")] = 6,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Prove or disprove Lyapunov stability (3.8) of the two-rotor gyrocompass (Koshlyakov
    1959) on circulations to port, for a point or for every point of a parameter box."""
    from gyrodyn.analysis.certify import certify_two_rotor
    from gyrodyn.bounds.validated.certificates import Verdict
    from gyrodyn.bounds.validated.decimals import decimal_interval
    from gyrodyn.units import parse_quantity

    try:
        if form not in ("simplified", "exact"):
            raise InputError("--form", f"got {form!r}", "simplified or exact")
        if not 53 <= prec <= 4096:
            raise InputError("--prec", f"got {prec}", "53 to 4096 bits")
        if not 0 <= max_depth <= 16:
            raise InputError("--max-depth", f"got {max_depth}", "0 to 16")
        values = {
            "latitude": latitude, "speed": speed, "circulation-period": circulation_period,
            "initial-course": initial_course, "Pl": Pl, "s": s, "2B": two_B,
        }  # fmt: skip
        box: dict = {k: parse_quantity(v, _KINDS[k], f"--{k}") for k, v in values.items()}
        ranges = {
            "latitude": latitude_range, "speed": speed_range,
            "circulation-period": circulation_period_range,
        }  # fmt: skip
        for k, text in ranges.items():
            if text is not None:
                box[k] = parse_range(text, _KINDS[k], f"--{k}-range")
        is_box = any(isinstance(v, tuple) and v[0] < v[1] for v in box.values())
        p = prec
        while True:
            cert = certify_two_rotor(box, form=form, prec=p, max_depth=max_depth)
            if cert.verdict is not Verdict.UNDECIDED or is_box or 2 * p > max_prec:
                break
            p *= 2  # a point: more bits narrow the enclosure
    except InputError as exc:
        fail(exc)
    out = cert.to_dict()
    if as_json:
        typer.echo(json.dumps(out, indent=2, allow_nan=False))
        return
    t = Table(title=f"Two-rotor gyrocompass, form {form}: {cert.verdict.message}")
    t.add_column("quantity")
    t.add_column("enclosure")
    a1, a2 = decimal_interval(cert.A1, 15), decimal_interval(cert.A2, 15)
    t.add_row("A1 (3.9)", f"[{a1[0]}, {a1[1]}]")
    t.add_row("A2 (3.10)", f"[{a2[0]}, {a2[1]}]")
    t.add_row("monodromy width", f"{cert.monodromy_width:.3g}")
    t.add_row("reason", cert.reason)
    t.add_row("pieces", f"{cert.pieces} ({out['undecided_pieces']} undecided)")
    t.add_row("precision", f"{cert.precision_bits} bits")
    t.add_row("time", f"{cert.seconds:.3g} s")
    Console().print(t)
