"""``gyrodyn certify two-rotor``: stability of the two-rotor compass proved in ball arithmetic."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import echo_json, fail
from gyrodyn.cli.spaces import option_names, parse_values, space_options
from gyrodyn.errors import GyrodynError, InputError
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR, TWO_ROTOR_SPACE

certify_app = typer.Typer(
    help="Guaranteed (validated) verdicts: proved, disproved or undecided.", no_args_is_help=True
)

#: certify proves the forms it can write in ball arithmetic (not the full form (1.2))
_FORMS = ("simplified", "exact")


@certify_app.command("two-rotor")
@space_options(TWO_ROTOR_SPACE, ranges=TWO_ROTOR_SPACE.names)
def certify_two_rotor_cmd(
    prec: Annotated[int, typer.Option(help="Bits of the ball arithmetic (53 and up).")] = 53,
    max_prec: Annotated[
        int, typer.Option(help="An undecided point is retried at doubled precision up to this.")
    ] = 256,
    max_depth: Annotated[int, typer.Option(help="Bisections of an undecided box.")] = 6,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    *,
    values: dict,
    choices: dict,
    ranges: dict,
) -> None:
    """Prove or disprove Lyapunov stability (3.8) of the two-rotor gyrocompass (Koshlyakov
    1959) on circulations to port, for a point or for every point of a parameter box
    (--NAME-range LO:HI for any parameter; --form simplified or exact)."""
    import numpy as np

    from gyrodyn.analysis.certify import certify_two_rotor
    from gyrodyn.bounds.validated.certificates import Verdict
    from gyrodyn.bounds.validated.decimals import decimal_interval

    form = choices["form"]
    try:
        if form not in _FORMS:
            raise InputError(
                "--form", f"got {form!r}", " or ".join(_FORMS),
                "The full form (1.2) is not written in ball arithmetic; certify the exact "
                "form (2.3), which equals it under the tuning (2.2)",
            )  # fmt: skip
        if not 53 <= prec <= 4096:
            raise InputError("--prec", f"got {prec}", "53 to 4096 bits")
        if not prec <= max_prec <= 4096:
            raise InputError("--max-prec", f"got {max_prec}", f"{prec} (--prec) to 4096 bits")
        if not 0 <= max_depth <= 16:
            raise InputError("--max-depth", f"got {max_depth}", "0 to 16")
        box: dict = parse_values(TWO_ROTOR_SPACE, values)
        for k, text in ranges.items():
            if text is not None:
                box[k] = TWO_ROTOR_SPACE[k].parse_range(text, f"--{k}-range")
        # the conditions that involve a choice, on the box's end points (as chart and floquet)
        TWO_ROTOR.check({k: np.atleast_1d(v) for k, v in box.items()}, form=form)
        is_box = any(isinstance(v, tuple) and v[0] < v[1] for v in box.values())
        p = prec
        while True:
            cert = certify_two_rotor(box, form=form, prec=p, max_depth=max_depth)
            if cert.verdict is not Verdict.UNDECIDED or is_box or 2 * p > max_prec:
                break
            p *= 2  # a point: more bits narrow the enclosure
    except GyrodynError as exc:
        fail(exc, option_names(TWO_ROTOR_SPACE))
    out = cert.to_dict()
    lo_hi = [TWO_ROTOR_SPACE.display({k: v[i] for k, v in cert.box.items()}) for i in (0, 1)]
    out["box"] = {k: [lo_hi[0][k], lo_hi[1][k]] for k in cert.box}  # display units
    if as_json:
        echo_json(out)
        return
    t = Table(title=f"Two-rotor gyrocompass, form {form}: {cert.verdict.message}")
    t.add_column("quantity")
    t.add_column("enclosure")
    for name, (lo, hi) in cert.box.items():  # every input the proof covers, as typed back
        p = TWO_ROTOR_SPACE[name]
        value = p.display_text(lo) if lo == hi else f"{p.display_text(lo)} .. {p.display_text(hi)}"
        t.add_row(name, value)
    a1, a2 = decimal_interval(cert.A1, 15), decimal_interval(cert.A2, 15)
    t.add_row("A1 (3.9)", f"[{a1[0]}, {a1[1]}]")
    t.add_row("A2 (3.10)", f"[{a2[0]}, {a2[1]}]")
    t.add_row("monodromy width", f"{cert.monodromy_width:.3g}")
    t.add_row("reason", cert.reason)
    t.add_row("pieces", f"{cert.pieces} ({out['undecided_pieces']} undecided)")
    t.add_row("precision", f"{cert.precision_bits} bits")
    t.add_row("time", f"{cert.seconds:.3g} s")
    Console().print(t)
