"""``gyrodyn derive gyroframe`` and ``gyrodyn simulate gyroframe`` (Merkin 1961)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from gyrodyn.cli.common import (
    ScenarioOption,
    TurnRateOption,
    check_writable,
    echo_json,
    fail,
    progress_bar,
    run_duration,
    voyage_from_options,
    write_histories,
)
from gyrodyn.cli.spaces import parse_values, space_options
from gyrodyn.errors import GyrodynError, InputError
from gyrodyn.models.gyroframe_circulation import GYROFRAME_SPACE

derive_app = typer.Typer(help="Print derived equations (SymPy).", no_args_is_help=True)
simulate_app = typer.Typer(help="Integrate a model along a voyage.", no_args_is_help=True)


@derive_app.command("gyroframe")
def derive_gyroframe(
    latex: Annotated[bool, typer.Option("--latex", help="LaTeX instead of plain text.")] = False,
    python: Annotated[
        bool, typer.Option("--python", help="Print the generated NumPy module instead.")
    ] = False,
    spring: Annotated[
        str, typer.Option(help="general: torque -N(eps) (4.17); design: the law (5.1).")
    ] = "general",
) -> None:
    """The gyroframe's precession equations (4.17), Routh terms and first integral (3.2),
    derived by the Routh-function method (Merkin 1961)."""
    import sympy as sp

    from gyrodyn.models.gyroframe_derivation import (
        SYMBOLS,
        generated_source,
        gyroframe_equations,
        quadratic_form,
    )

    if spring not in ("general", "design"):
        fail(InputError("--spring", f"got {spring!r}", "general or design"))
    if python:
        typer.echo(generated_source(), nl=False)
        return
    eq = gyroframe_equations(spring)
    names = SYMBOLS.latex_names()
    coords = ("alpha", "beta", "gamma", "epsilon")

    def show(expr) -> str:
        return sp.latex(expr, symbol_names=names) if latex else sp.sstr(expr)

    lines = [
        f"% {eq.system.name}: Merkin 1961, precession equations by the Routh-function method"
        if latex
        else f"# {eq.system.name}: Merkin 1961, precession equations by the Routh-function method",
        f"R_1 = {show(eq.R1)}",
        f"R_0 = {show(eq.R0)}",
        f"T_1 = {show(eq.T1)}",
        f"T_0 = {show(eq.T0)}",
        f"\\Pi = {show(eq.Pi)}" if latex else f"Pi = {show(eq.Pi)}",
    ]
    for q, r in zip(coords, eq.residuals, strict=True):
        tag = f"(4.17, {q})"
        lines.append(f"{show(sp.collect(r, [SYMBOLS.H, SYMBOLS.m]))} = 0  {tag}")
    lines.append(f"V = {show(eq.first_integral)}  (3.2)")
    if spring == "design":
        for key, c in quadratic_form().coefficients.items():
            lines.append(f"W[{key}] = {show(c)}  (6.5)")
    typer.echo("\n".join(lines))


#: The parameters that the voyage (file or flags) gives instead of the space.
_VOYAGE_GIVES = ("latitude", "speed", "circulation-period", "initial-course")


@simulate_app.command("gyroframe")
@space_options(GYROFRAME_SPACE, exclude=_VOYAGE_GIVES)
def simulate_gyroframe_cmd(
    scenario: ScenarioOption = None,
    latitude: Annotated[str, typer.Option(help="Start latitude.")] = "60deg",
    speed: Annotated[str, typer.Option(help="Ship speed.")] = "20kn",
    course: Annotated[str, typer.Option(help="Course (0deg North, 90deg East).")] = "90deg",
    turn_rate: TurnRateOption = "0 deg/s",
    duration: Annotated[str | None, typer.Option(help="Length of the run, e.g. 3h.")] = None,
    damping: Annotated[
        str, typer.Option(help="Damping torque per angular rate on all four coordinates (sect. 7).")
    ] = "0 N*m*s",
    alpha0: Annotated[str, typer.Option(help="Initial alpha.")] = "0 deg",
    beta0: Annotated[str, typer.Option(help="Initial beta.")] = "0 deg",
    gamma0: Annotated[str, typer.Option(help="Initial gamma.")] = "0 deg",
    delta0: Annotated[str, typer.Option(help="Initial eps - eps0.")] = "0 deg",
    out: Annotated[Path, typer.Option(help="Output directory.")] = Path("gyroframe-run"),
    fmt: Annotated[
        str, typer.Option("--format", help="netcdf, csv or both (the plot is always PNG).")
    ] = "netcdf",
    rtol: Annotated[float, typer.Option(help="Integration tolerance.")] = 1e-10,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
    *,
    values: dict,
    choices: dict,
) -> None:
    """Simulate the gyroframe (Merkin 1961) on a voyage; write time histories and a plot."""
    import numpy as np

    from gyrodyn.models.gyroframe import (
        RUN_PARAMETERS,
        Gyroframe,
        TrihedronMotion,
        simulate_gyroframe,
    )

    try:
        check_writable(out, directory=True, option="--out")  # before the run, not after it
        if fmt not in ("netcdf", "csv", "both"):
            raise InputError("--format", f"got {fmt!r}", "netcdf, csv or both")
        if not (0 < rtol < 1e-3):
            raise InputError("--rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
        p = parse_values(GYROFRAME_SPACE, values)
        d = RUN_PARAMETERS["damping"].parse(damping, "--damping")
        frame = Gyroframe(p["H"], p["mass"], p["arm"], damping_N_m_s=(d,) * 4)
        maneuver, total, label, _ = voyage_from_options(
            scenario, latitude, speed, course, turn_rate, default_duration_s=3 * 3600.0
        )
        total = run_duration(duration, total, "" if scenario is None else f"--scenario {scenario}")
        given = {"alpha0": alpha0, "beta0": beta0, "gamma0": gamma0, "delta0": delta0}
        offsets = list(parse_values(RUN_PARAMETERS, given).values())
        motion = TrihedronMotion.from_maneuver(maneuver)
        motion = TrihedronMotion(motion.function, label)
        progress = progress_bar("simulating", quiet=as_json)
        with progress:
            task = progress.add_task("run", total=total)

            def tracked(t):
                progress.update(task, completed=float(np.max(t)))
                return motion(t)

            run = simulate_gyroframe(
                frame, TrihedronMotion(tracked, label), total, offsets_rad=offsets, rtol=rtol,
                atol=rtol * 1e-3,
            )  # fmt: skip
    except GyrodynError as exc:
        fail(exc)

    files = write_histories(run, out, "gyroframe", fmt)
    tilt = float(np.degrees(np.max(np.abs(run.state[:, 1:3]))))  # beta, gamma
    azimuth = float(np.degrees(np.max(np.abs(run.state[:, 0]))))
    omega_over_nu = float(np.max(np.abs(run.omega_rad_s) / frame.nu_rad_s(run.v_m_s)))
    inputs = {"voyage": label, **GYROFRAME_SPACE.display(p)}
    summary = {
        "inputs": inputs,
        "status": run.status.name,
        "message": run.message,
        "duration_s": float(run.t_s[-1]),
        "max_tilt_deg": tilt,
        "max_azimuth_deg": azimuth,
        "max_omega_over_nu": omega_over_nu,
        "files": files,
    }
    if as_json:
        echo_json(summary)
    else:
        c = Console(soft_wrap=True)
        c.print(
            f"voyage: {label}; frame H = {inputs['H']:.6g} N m s, m = {inputs['mass']:.6g} kg,"
            f" l = {inputs['arm']:.6g} mm; damping {damping}"
        )
        c.print(f"{run.message}; t = {summary['duration_s']:.6g} s")
        c.print(
            f"max |alpha| = {azimuth:.4g} deg, max |beta, gamma| = {tilt:.4g} deg; "
            f"max |omega|/nu = {omega_over_nu:.3g}"
        )
        c.print("wrote " + ", ".join(files))
    if run.status.name != "COMPLETED":
        raise typer.Exit(code=3)
