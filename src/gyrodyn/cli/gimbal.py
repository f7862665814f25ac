"""``gyrodyn drift gimbal``: drift of a gimbaled gyroscope over one nutation period."""

from __future__ import annotations

import math
import warnings
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from gyrodyn.cli.common import echo_json, fail, progress_bar
from gyrodyn.cli.spaces import option_names, parse_values, space_options
from gyrodyn.errors import GyrodynError, InputError
from gyrodyn.models.gimbal_space import GIMBAL_SPACE

drift_app = typer.Typer(help="Drift of gyroscopes (Kuzmina 1985).", no_args_is_help=True)

#: rad/s -> deg/h
DEG_PER_H = math.degrees(1.0) * 3600.0

#: the drift rates of the JSON (rad/s = 1/s), each also given in deg/h as ``KEY_deg_per_h``
_RATES = ("drift_over_T", "second_approximation_drift", "mean_drift", "magnus_drift")


def _deg_per_h(x):
    return None if x is None or not math.isfinite(x) else x * DEG_PER_H


def _period_text(seconds: float) -> str:
    """``"5.92384 ms"``, ``"12.3 s"``, ``"125 s (2.08333 min)"``."""
    if not math.isfinite(seconds):
        return "none"
    if seconds < 1.0:
        return f"{seconds:.6g} s ({seconds * 1e3:.6g} ms)"
    if seconds < 60.0:
        return f"{seconds:.6g} s"
    return f"{seconds:.6g} s ({seconds / 60:.6g} min)"


def _rate_text(x) -> str:
    if x is None or not math.isfinite(x):
        return "none"
    return f"{x:.6g} 1/s = {x * DEG_PER_H:.6g} deg/h"


@drift_app.command("gimbal")
@space_options(GIMBAL_SPACE, ranges=["beta0"])
def drift_gimbal(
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
    max_pieces: Annotated[int, typer.Option(help="Most pieces of the --beta0-range box.")] = 128,
    *,
    values: dict,
    choices: dict,
    ranges: dict,
) -> None:
    """Exact drift over T, Kuzmina's rigorous bound (2.8), the second approximation, the mean
    drift over the true nutation period, and the Magnus drift (Kuzmina 1985). With
    --validated, guaranteed enclosures of the drift over T and of the mean drift, as [lo, hi]
    decimal strings lo, hi rounded outward (--beta0-range LO:HI: the mean drift for every beta0 of
    the box)."""
    from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift
    from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope

    names = option_names(GIMBAL_SPACE)
    try:
        if not 1 <= pieces <= 100_000:
            raise InputError("--pieces", f"got {pieces}", "1 to 100000")
        si = parse_values(GIMBAL_SPACE, values)
        gyro = GimbalGyroscope.from_space(si)
        b0, ad0, bd0 = si["beta0"], si["alpha-rate0"], si["beta-rate0"]
        beta0_range = ranges["beta0"]
        if beta0_range is not None and not validated:
            raise InputError("--beta0-range", "given without --validated", "add --validated")
        box = None
        if beta0_range is not None:
            box = GIMBAL_SPACE["beta0"].parse_range(beta0_range, "--beta0-range")
            if not box[0] < box[1]:
                raise InputError("--beta0-range", f"{beta0_range!r} is empty", "LO < HI")
        if validated and not 16 <= prec <= 4096:
            raise InputError("--prec", f"got {prec}", "16 to 4096 bits")
        if validated and not 1 <= max_pieces <= 100_000:
            raise InputError("--max-pieces", f"got {max_pieces}", "1 to 100000")
        gyro.check_initial_conditions(b0, ad0, bd0)
        with progress_bar("drift gimbal", quiet=as_json) as bar:
            task = bar.add_task("drift", total=3 if validated else 1)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # quadrature cross-checks report their accuracy
                result = analyze_gimbal_drift(gyro, b0, ad0, bd0, pieces=pieces)
            bar.advance(task)
            out = result.to_dict()
            if validated:
                out.update(_validated(gyro, b0, ad0, bd0, prec, box, max_pieces, bar, task))
    except GyrodynError as exc:
        fail(exc, names)
    out["inputs"] = _inputs(si)
    for key in _RATES:
        out[f"{key}_deg_per_h"] = _deg_per_h(out[key])
    bound = out["drift_bound"]
    out["drift_bound_deg_per_h"] = None if bound is None else [b * DEG_PER_H for b in bound]
    out["T_min"] = out["T"] / 60
    out["true_period_min"] = out["true_period"] / 60
    if as_json:
        echo_json(out)
        return
    _print_table(out, si, validated)


def _inputs(si: dict) -> dict:
    """Every input used: SI value and the text in its display unit."""
    return {
        p.name: {"si": si[p.name], "si_unit": p.quantity_kind.si_unit,
                 "text": p.display_text(si[p.name])}
        for p in GIMBAL_SPACE
    }  # fmt: skip


def _print_table(out: dict, si: dict, validated: bool) -> None:
    table = Table(
        title=f"Gimbal drift at beta0 = {math.degrees(si['beta0']):.6g} deg (Kuzmina 1985)"
    )
    table.add_column("quantity")
    table.add_column("value")
    rows = [(f"{p.option} ({p.doc})", p.display_text(si[p.name])) for p in GIMBAL_SPACE]
    bound = out["drift_bound"]
    rows += [
        ("T (first approximation)", _period_text(out["T"])),
        ("true nutation period", _period_text(out["true_period"])),
        ("(alpha(T) - alpha0)/T exact", _rate_text(out["drift_over_T"])),
        ("rigorous bound (2.8)",
         f"[{bound[0]:.6g}, {bound[1]:.6g}] 1/s = [{bound[0] * DEG_PER_H:.6g}, "
         f"{bound[1] * DEG_PER_H:.6g}] deg/h" if bound else
         "does not apply: " + out["drift_bound_reason"]),
        ("second approximation alpha^(2)(T)/T", _rate_text(out["second_approximation_drift"])),
        ("mean drift over the true period", _rate_text(out["mean_drift"])),
        ("Magnus drift", _rate_text(out["magnus_drift"])),
    ]  # fmt: skip
    if out["cross_checks"]["drift_over_T_radau"] is None or not math.isfinite(
        out["cross_checks"]["drift_over_T_radau"]
    ):
        rows.append(("Radau cross-check", "left out (too many steps near gimbal lock)"))
    if validated:

        def show(pair, pair_h=None):
            if pair is None:
                return "none"
            text = f"[{pair[0]}, {pair[1]}] 1/s"
            if pair_h is not None:
                text += f" = [{pair_h[0]}, {pair_h[1]}] deg/h"
            return text

        v = out["validated"]
        rows += [
            ("(alpha(T) - alpha0)/T, guaranteed",
             show(out["drift_over_T_enclosure"], out.get("drift_over_T_enclosure_deg_per_h"))),
            ("mean drift, guaranteed",
             show(out["mean_drift_enclosure"], out.get("mean_drift_enclosure_deg_per_h"))),
            ("working precision", f"{out['precision_bits']} bits ({v['status']})"),
        ]  # fmt: skip
        if out["drift_over_T_enclosure"] is None:
            rows.append(("why no guaranteed drift over T", v["drift_over_T_note"]))
        if "beta0_range" in out:
            r = out["beta0_range"]
            rows.append(
                (
                    f"mean drift for beta0 in [{r['beta0_deg'][0]:.6g}, {r['beta0_deg'][1]:.6g}]"
                    " deg",
                    show(r["mean_drift_enclosure"]) + f" ({r['pieces']} pieces, {r['status']})",
                )
            )
    for k, val in rows:
        table.add_row(k, val)
    Console().print(table)
    Console(soft_wrap=True).print(out["explanation"], highlight=False)


def _in_deg_per_h(pair):
    """A decimal enclosure ``[lo, hi]`` in 1/s -> the same in deg/h, still rounded outward."""
    from flint import arb

    from gyrodyn.bounds.validated.decimals import decimal_interval

    if pair is None:
        return None
    x = arb(pair[0]).union(arb(pair[1]))
    return decimal_interval(x * 648000 / arb.pi())


def _validated(gyro, b0, ad0, bd0, prec, box, max_pieces, bar, task) -> dict:
    """The keys that ``--validated`` adds (a contract): ``drift_over_T_enclosure``,
    ``mean_drift_enclosure`` ([lo, hi] decimal strings rounded outward, 1/s),
    ``precision_bits``; the full result under ``validated``, a box under ``beta0_range``;
    the same enclosures in deg/h under ``*_deg_per_h``."""
    from gyrodyn.analysis.gimbal_validated import validated_gimbal_drift

    def progress(text):
        bar.update(task, description=text)

    v = validated_gimbal_drift(
        gyro, b0, ad0, bd0, prec=prec, max_prec=max(424, prec), progress=progress
    )
    bar.advance(task)
    d = v.to_dict()
    out = {
        "drift_over_T_enclosure": d["drift_over_T_enclosure"],
        "mean_drift_enclosure": d["mean_drift_enclosure"],
        "drift_over_T_enclosure_deg_per_h": _in_deg_per_h(d["drift_over_T_enclosure"]),
        "mean_drift_enclosure_deg_per_h": _in_deg_per_h(d["mean_drift_enclosure"]),
        "precision_bits": d["precision_bits"],
        "validated": d,
    }
    if box is not None:
        progress("beta0 box")
        vb = validated_gimbal_drift(
            gyro, box, ad0, bd0, prec=prec, max_prec=max(424, prec), max_pieces=max_pieces,
            progress=progress,
        )  # fmt: skip
        db = vb.to_dict()
        out["beta0_range"] = {
            "beta0_deg": db["beta0_deg"],
            "mean_drift_enclosure": db["mean_drift_enclosure"],
            "mean_drift_enclosure_deg_per_h": _in_deg_per_h(db["mean_drift_enclosure"]),
            "true_period_enclosure": db["true_period_enclosure"],
            "pieces": db["pieces"],
            "precision_bits": db["precision_bits"],
            "seconds": db["seconds"],
            "status": db["status"],
        }
    bar.advance(task)
    return out
