"""``gyrodyn simulate two-rotor``: the two-rotor gyrocompass (Koshlyakov 1959) on a voyage."""

from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from gyrodyn.cli.common import fail
from gyrodyn.cli.gyroframe import simulate_app
from gyrodyn.errors import GyrodynWarning, InputError

__all__ = ["simulate_two_rotor_cmd"]


def _as_option(exc: InputError, option: str) -> InputError:
    """The same error under the name the user typed (the model names its own parameters)."""
    return InputError(option, exc.problem, exc.allowed, exc.hint)


@simulate_app.command("two-rotor")
def simulate_two_rotor_cmd(
    scenario: Annotated[
        Path | None, typer.Option(help="Voyage file (TOML), see examples/. Overrides the flags.")
    ] = None,
    latitude: Annotated[str, typer.Option(help="Start latitude.")] = "80deg",
    speed: Annotated[str, typer.Option(help="Ship speed.")] = "30kn",
    course: Annotated[str, typer.Option(help="Course (0deg North, 90deg East).")] = "0deg",
    turn_rate: Annotated[
        str, typer.Option(help="Steady rate of turn, negative to port, e.g. '-1.5 deg/s'.")
    ] = "0 deg/s",
    duration: Annotated[
        str | None,
        typer.Option(help="Length of the run, e.g. 2h (default: the scenario's, or 2h)."),
    ] = None,
    Pl: Annotated[
        str, typer.Option("--Pl", help="Pendulous moment (g = gram-force), e.g. '4550 g cm'.")
    ] = "4550 gf*cm",
    s: Annotated[
        str, typer.Option("--s", help="Spring stiffness, torque per rad, e.g. '200 g cm'.")
    ] = "200 gf*cm",
    two_B: Annotated[
        str, typer.Option("--2B", help="Angular momentum of both rotors, e.g. '21e4 g cm s'.")
    ] = "21e4 gf*cm*s",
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
) -> None:
    """Simulate the perturbed motion of the two-rotor gyrocompass (Koshlyakov 1959) on a
    voyage: deviations from the moving equilibrium, their energy-norm amplification
    (swing-up), Omega^2 against the band nu^2 < Omega^2 < p^2; time histories and a plot."""
    import numpy as np

    from gyrodyn.models.two_rotor_gyrocompass import TwoRotorGyrocompass, simulate_two_rotor
    from gyrodyn.scenarios.file import load_scenario
    from gyrodyn.scenarios.ship import SteadyTurn
    from gyrodyn.units import parse_quantity

    try:
        if fmt not in ("netcdf", "csv", "both"):
            raise InputError("--format", f"got {fmt!r}", "netcdf, csv or both")
        if form not in ("simplified", "exact", "full"):
            raise InputError("--form", f"got {form!r}", "full, exact or simplified")
        if not (0 < rtol < 1e-3):
            raise InputError("--rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
        params = (
            parse_quantity(Pl, "torque", "--Pl"),
            parse_quantity(s, "torque", "--s"),
            parse_quantity(two_B, "angular_momentum", "--2B"),
        )
        try:
            compass = TwoRotorGyrocompass(*params)
        except InputError as exc:
            raise _as_option(exc, "--" + exc.parameter.split(" ")[0]) from None
        if scenario is not None:
            sc = load_scenario(scenario)
            maneuver, total, label = sc.maneuver, sc.duration_s, sc.name
            # the voyage's own values: name the file, not a flag the user did not give
            names = dict.fromkeys(("latitude", "ship speed"), f"--scenario {scenario}")
        else:
            lat = parse_quantity(latitude, "angle", "--latitude")
            v = parse_quantity(speed, "speed", "--speed")
            c = parse_quantity(course, "angle", "--course")
            r = parse_quantity(turn_rate, "angular_rate", "--turn-rate")
            try:
                maneuver = SteadyTurn(lat, v, c, r)
            except InputError as exc:
                option = {"latitude": "--latitude", "ship speed": "--speed"}.get(exc.parameter)
                raise _as_option(exc, option) if option else exc from None
            total, label = 2 * 3600.0, f"{latitude}, {speed}, course {course}, turn {turn_rate}"
            names = {"latitude": "--latitude", "ship speed": "--speed"}
        if duration is not None:
            total = parse_quantity(duration, "time", "--duration")
        names["duration"] = "--duration"
        angles = [
            parse_quantity(x, "angle", f"--{n}")
            for x, n in ((alpha0, "alpha0"), (beta0, "beta0"), (gamma0, "gamma0"),
                         (delta0, "delta0"))
        ]  # fmt: skip
        names["initial state"] = "--alpha0/--beta0/--gamma0/--delta0"
        progress = Progress(
            TextColumn("simulating"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
            TimeRemainingColumn(), console=Console(stderr=True), transient=True,
            disable=as_json or not sys.stderr.isatty(),
        )  # fmt: skip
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
                raise _as_option(exc, option) if option else exc from None
    except InputError as exc:
        fail(exc)
    warned = sorted({str(w.message) for w in caught if issubclass(w.category, GyrodynWarning)})
    for w in warned:
        Console(stderr=True, soft_wrap=True).print(
            f"[yellow]warning:[/] {escape(w)}", highlight=False
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    ds = run.to_xarray()
    files = []
    if fmt in ("netcdf", "both"):
        try:
            ds.to_netcdf(out / "two_rotor.nc", engine="netcdf4")
        except (ImportError, ValueError):  # netCDF4 not installed: NetCDF-3 via SciPy
            ds.to_netcdf(out / "two_rotor.nc", engine="scipy")
        files.append(str(out / "two_rotor.nc"))
    if fmt in ("csv", "both"):
        ds.to_dataframe().to_csv(out / "two_rotor.csv")
        files.append(str(out / "two_rotor.csv"))
    fig, _ = run.plot()
    fig.savefig(out / "two_rotor.png", dpi=110)
    plt.close(fig)
    files.append(str(out / "two_rotor.png"))
    peak_deg = np.degrees(np.max(np.abs(run.angles_rad), axis=0))
    in_band = (run.nu_rad_s**2 < run.Omega_rad_s**2) & (run.Omega_rad_s**2 < run.p2_per_s2)
    summary = {
        "status": run.status.name,
        "message": run.message,
        "form": run.form,
        "equations": run.system_name,
        "duration_s": run.duration_s,
        "max_amplification": run.max_amplification,
        "final_amplification": float(run.amplification[-1]),
        "max_abs_deg": {
            n: float(v) for n, v in zip(("alpha", "beta", "gamma", "delta"), peak_deg, strict=True)
        },
        "time_in_band_fraction": float(np.mean(in_band)),
        "warnings": warned,
        "files": files,
    }
    if as_json:
        typer.echo(json.dumps(summary, indent=2, allow_nan=False))
    else:
        con = Console(soft_wrap=True)
        con.print(f"{run.message}; t = {summary['duration_s']:.6g} s ({run.system_name})")
        con.print(
            f"energy-norm amplification: max {summary['max_amplification']:.4g}, final "
            f"{summary['final_amplification']:.4g}; max |alpha| = {peak_deg[0]:.4g} deg, "
            f"|delta| = {peak_deg[3]:.4g} deg"
        )
        con.print("wrote " + ", ".join(files))
    if run.status.name != "COMPLETED":
        raise typer.Exit(code=3)
