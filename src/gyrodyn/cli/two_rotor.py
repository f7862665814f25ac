"""``gyrodyn simulate two-rotor``: the two-rotor gyrocompass (Koshlyakov 1959) on a voyage."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from gyrodyn.cli.common import (
    ScenarioOption,
    TurnRateOption,
    as_option,
    check_writable,
    echo_json,
    fail,
    progress_bar,
    run_duration,
    voyage_from_options,
    warn,
    write_histories,
)
from gyrodyn.cli.gyroframe import simulate_app
from gyrodyn.cli.spaces import parse_values, space_options
from gyrodyn.errors import GyrodynError, GyrodynWarning, InputError
from gyrodyn.models.two_rotor_gyrocompass.space import INITIAL_STATE, TWO_ROTOR, TWO_ROTOR_SPACE

__all__ = ["simulate_two_rotor_cmd"]

#: The compass's parameters that the voyage (file or flags) gives instead of the space.
_VOYAGE_GIVES = ("latitude", "speed", "circulation-period", "initial-course")


@simulate_app.command("two-rotor")
@space_options(TWO_ROTOR_SPACE, exclude=_VOYAGE_GIVES, with_choices=False)
def simulate_two_rotor_cmd(
    scenario: ScenarioOption = None,
    latitude: Annotated[str, typer.Option(help="Start latitude.")] = "80deg",
    speed: Annotated[str, typer.Option(help="Ship speed.")] = "30kn",
    course: Annotated[str, typer.Option(help="Course (0deg North, 90deg East).")] = "0deg",
    turn_rate: TurnRateOption = "0 deg/s",
    duration: Annotated[
        str | None,
        typer.Option(help="Length of the run, e.g. 2h (default: the scenario's, or 2h)."),
    ] = None,
    form: Annotated[
        str, typer.Option(help="full (1.2), exact (2.3) or simplified (4.5).")
    ] = "full",
    alpha0: Annotated[str, typer.Option(help="Initial azimuth deviation alpha.")] = "1 deg",
    beta0: Annotated[str, typer.Option(help="Initial elevation beta of the North end.")] = "0 deg",
    gamma0: Annotated[str, typer.Option(help="Initial rotation gamma about N-S.")] = "0 deg",
    delta0: Annotated[str, typer.Option(help="Initial rotor deviation delta = eps - eps0.")] = (
        "0 deg"
    ),
    track_latitude: Annotated[
        bool,
        typer.Option(
            "--track-latitude/--fixed-latitude",
            help="form=full: Omega and V at the ship's current latitude (default: the start's).",
        ),
    ] = False,
    out: Annotated[Path, typer.Option(help="Output directory.")] = Path("two-rotor-run"),
    fmt: Annotated[
        str, typer.Option("--format", help="netcdf, csv or both (the plot is always PNG).")
    ] = "netcdf",
    rtol: Annotated[float, typer.Option(help="Integration tolerance.")] = 1e-10,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
    *,
    values: dict,
    choices: dict,
) -> None:
    """Simulate the perturbed motion of the two-rotor gyrocompass (Koshlyakov 1959) on a
    voyage: deviations from the moving equilibrium, their energy-norm amplification
    (swing-up), Omega^2 against the band nu^2 < Omega^2 < p^2; time histories and a plot."""
    import numpy as np

    from gyrodyn.models.two_rotor_gyrocompass import DEVIATION_NAMES, simulate_two_rotor

    try:
        check_writable(out, directory=True, option="--out")  # before the run, not after it
        if fmt not in ("netcdf", "csv", "both"):
            raise InputError("--format", f"got {fmt!r}", "netcdf, csv or both")
        if form not in ("simplified", "exact", "full"):
            raise InputError("--form", f"got {form!r}", "full, exact or simplified")
        if not (0 < rtol < 1e-3):
            raise InputError("--rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
        compass_si = parse_values(TWO_ROTOR_SPACE, values)
        compass = TWO_ROTOR.compass(compass_si)
        compass_inputs = TWO_ROTOR_SPACE.display(compass_si)
        maneuver, total, label, names = voyage_from_options(
            scenario, latitude, speed, course, turn_rate, default_duration_s=2 * 3600.0
        )
        total = run_duration(duration, total, "" if scenario is None else f"--scenario {scenario}")
        names["duration"] = "--duration"
        given = {"alpha0": alpha0, "beta0": beta0, "gamma0": gamma0, "delta0": delta0}
        angles = list(parse_values(INITIAL_STATE, given).values())
        names["initial state"] = "--alpha0/--beta0/--gamma0/--delta0"
        progress = progress_bar("simulating", quiet=as_json)
        with warnings.catch_warnings(record=True) as caught, progress:
            warnings.simplefilter("always", GyrodynWarning)
            task = progress.add_task("run", total=total)
            try:
                run = simulate_two_rotor(
                    compass, maneuver, total, initial_state_rad=angles, form=form, rtol=rtol,
                    track_latitude=track_latitude, description=label,
                    progress=lambda t: progress.update(task, completed=t),
                )  # fmt: skip
            except InputError as exc:
                option = names.get(exc.parameter)
                raise as_option(exc, option) if option else exc from None
    except GyrodynError as exc:
        fail(exc)
    warned = sorted({str(w.message) for w in caught if issubclass(w.category, GyrodynWarning)})
    warn(warned)

    files = write_histories(run, out, "two_rotor", fmt)
    peak_deg = np.degrees(np.max(np.abs(run.angles_rad), axis=0))
    in_band = (run.nu_rad_s**2 < run.Omega_rad_s**2) & (run.Omega_rad_s**2 < run.p2_per_s2)
    summary = {
        "inputs": {"voyage": label, **compass_inputs},
        "status": run.status.name,
        "message": run.message,
        "form": run.form,
        "equations": run.system_name,
        "duration_s": run.duration_s,
        "max_amplification": run.max_amplification,
        "final_amplification": float(run.amplification[-1]),
        "max_abs_deg": {n: float(v) for n, v in zip(DEVIATION_NAMES, peak_deg, strict=True)},
        "time_in_band_fraction": float(np.mean(in_band)),
        "warnings": warned,
        "files": files,
    }
    if as_json:
        echo_json(summary)
    else:
        con = Console(soft_wrap=True)
        con.print(
            f"voyage: {label}; compass Pl = {compass_inputs['Pl']:.6g} gf cm, s = "
            f"{compass_inputs['s']:.6g} gf cm, 2B = {compass_inputs['2B']:.6g} gf cm s"
        )
        con.print(f"{run.message}; t = {summary['duration_s']:.6g} s ({run.system_name})")
        con.print(
            f"energy-norm amplification: max {summary['max_amplification']:.4g}, final "
            f"{summary['final_amplification']:.4g}; max |alpha| = {peak_deg[0]:.4g} deg, "
            f"|delta| = {peak_deg[3]:.4g} deg"
        )
        con.print("wrote " + ", ".join(files))
    if run.status.name != "COMPLETED":
        raise typer.Exit(code=3)
