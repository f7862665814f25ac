"""``gyrodyn``: command-line entry point (Typer).

Every command prints a readable table by default and one JSON object with ``--json``.
Bad input exits with code 2 and one line on stderr naming the parameter.
"""

from __future__ import annotations

import json
import sys
import time
import warnings
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

import gyrodyn.cli.two_rotor  # noqa: F401 (registers the command)
from gyrodyn.cli.certify import certify_app
from gyrodyn.cli.chart import chart_app
from gyrodyn.cli.common import (
    PL_DEFAULT,
    S_DEFAULT,
    TWO_B_DEFAULT,
    PlOption,
    StiffnessOption,
    TwoBOption,
    fail,
    parse_compass,
    warn,
)
from gyrodyn.cli.gimbal import drift_app
from gyrodyn.cli.gyroframe import derive_app, simulate_app
from gyrodyn.errors import GyrodynWarning, InputError

app = typer.Typer(
    name="gyrodyn",
    help="Dynamics, stability and drift of gyroscopic instruments on moving bases.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
floquet_app = typer.Typer(
    help="Floquet (periodic-coefficient) stability analyses.", no_args_is_help=True
)
app.add_typer(floquet_app, name="floquet")
app.add_typer(derive_app, name="derive")
app.add_typer(simulate_app, name="simulate")
app.add_typer(drift_app, name="drift")
app.add_typer(chart_app, name="chart")
app.add_typer(certify_app, name="certify")

JsonFlag = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of a table.")]


def _emit(obj: dict, as_json: bool, table_fn) -> None:
    if as_json:
        typer.echo(json.dumps(obj, indent=2, allow_nan=False))
    else:
        Console(width=None if sys.stdout.isatty() else 140).print(table_fn(obj))


@app.command()
def reproduce(
    paper: Annotated[
        str, typer.Argument(help="Which paper: merkin1961, koshlyakov1959, kuzmina1985, or all.")
    ] = "all",
    as_json: JsonFlag = False,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            help="Directory for results.json, index.html and the figures' data (created if "
            "missing).",
        ),
    ] = None,
    figures: Annotated[
        bool,
        typer.Option(
            "--figures/--no-figures", help="With --out: compute and draw each paper's figures."
        ),
    ] = True,
) -> None:
    """Reproduce every published number of the seed papers, side by side with ours."""
    from gyrodyn.report.text import reproduction_table, truncation_table
    from gyrodyn.reproduce import PAPERS

    names = list(PAPERS) if paper == "all" else [paper]
    unknown = [n for n in names if n not in PAPERS]
    if unknown:
        fail(InputError("PAPER", f"unknown paper {unknown[0]!r}", "all, " + ", ".join(PAPERS)))
    t_start = time.perf_counter()
    results = {n: PAPERS[n]() for n in names}
    payload = results[names[0]] if len(names) == 1 else {"papers": results}
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(results, indent=2, allow_nan=False))
        from gyrodyn.report.figures import render_figures
        from gyrodyn.report.html import reproduction_page
        from gyrodyn.reproduce import FIGURES

        drawn = {n: render_figures(n, FIGURES[n], out) for n in names} if figures else {}
        (out / "index.html").write_text(reproduction_page(results, drawn), encoding="utf-8")
        manifest = {
            "papers": names,
            "seconds": round(time.perf_counter() - t_start, 3),
            "figures": {
                n: [{"key": f.key, "files": list(f.files), "seconds": round(f.seconds, 3)}
                    for f in fs]
                for n, fs in drawn.items()
            },
        }  # fmt: skip
        (out / "manifest.json").write_text(json.dumps(manifest, indent=2))
    if as_json:
        typer.echo(json.dumps(payload, indent=2, allow_nan=False))
    else:
        console = Console(width=None if sys.stdout.isatty() else 140)
        for r in results.values():
            console.print(reproduction_table(r))
            if "truncation_mu" in r:
                console.print(truncation_table(r["truncation_mu"]))
            if "misprints" in r:
                for eq_, text in r["misprints"].items():
                    console.print(f"[bold]Seed text, {escape(eq_)}:[/] {escape(text)}")
            if "discrepancy" in r:
                console.print(
                    "[bold]Printed vs physical parameters:[/] " + r["discrepancy"]["explanation"]
                )
        if out is not None:
            console.print(
                f"results written to {out / 'results.json'} and {out / 'index.html'} "
                f"({manifest['seconds']:.1f} s)"
            )
    failed = [c["name"] for r in results.values() for c in r["checks"] if not c["ok"]]
    if failed:
        Console(stderr=True).print(f"[red]{len(failed)} check(s) failed:[/] " + "; ".join(failed))
        raise typer.Exit(code=1)


@floquet_app.command("two-rotor")
def floquet_two_rotor(
    latitude: Annotated[str, typer.Option(help="Latitude, e.g. 80deg.")] = "80deg",
    speed: Annotated[str, typer.Option(help="Ship speed, e.g. 30kn or 15m/s.")] = "30kn",
    circulation_period: Annotated[
        str, typer.Option(help="Circulation period T, e.g. 4min.")
    ] = "4min",
    Pl: PlOption = PL_DEFAULT,
    s: StiffnessOption = S_DEFAULT,
    two_B: TwoBOption = TWO_B_DEFAULT,
    form: Annotated[
        str, typer.Option(help="simplified (4.5), exact (2.3) or full (1.2).")
    ] = "simplified",
    initial_course: Annotated[
        str, typer.Option(help="Course at t = 0 (0deg North, 90deg East).")
    ] = "0deg",
    rtol: Annotated[float, typer.Option(help="Integration tolerance.")] = 1e-10,
    as_json: JsonFlag = False,
) -> None:
    """Monodromy matrix, multipliers and Lyapunov's verdict (3.8) for the two-rotor compass
    (Koshlyakov 1959) on successive circulations to port."""
    from gyrodyn.analysis.two_rotor import analyze_two_rotor
    from gyrodyn.report.text import floquet_table
    from gyrodyn.units import parse_quantity

    try:
        if form not in ("simplified", "exact", "full"):
            raise InputError("--form", f"got {form!r}", "simplified, exact or full")
        if not (0 < rtol < 1e-3):
            raise InputError("--rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
        compass = parse_compass(Pl, s, two_B)
        lat = parse_quantity(latitude, "angle", "--latitude")
        v = parse_quantity(speed, "speed", "--speed")
        T = parse_quantity(circulation_period, "time", "--circulation-period")
        c0 = parse_quantity(initial_course, "angle", "--initial-course")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GyrodynWarning)
            result = analyze_two_rotor(
                compass, lat, v, T, form=form, initial_course_rad=c0, rtol=rtol
            )
    except InputError as exc:
        fail(exc)
    warn(w.message for w in caught)
    _emit(result.to_dict(), as_json, floquet_table)


@app.command()
def reference(
    out: Annotated[
        Path | None, typer.Option("--out", help="Write to this file instead of stdout.")
    ] = None,
) -> None:
    """Print the CLI reference (every command's help) as Markdown: docs/cli.md."""
    from gyrodyn.cli.reference import cli_reference

    text = cli_reference(app)
    if out is None:
        typer.echo(text, nl=False)
    else:
        out.write_text(text, encoding="utf-8")


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except InputError as exc:  # raised outside a command's own handler
        Console(stderr=True, soft_wrap=True).print(f"[red]error:[/] {exc}", highlight=False)
        sys.exit(2)


if __name__ == "__main__":
    main()
