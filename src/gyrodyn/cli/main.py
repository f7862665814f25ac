"""``gyrodyn``: command-line entry point (Typer).

Every command prints a readable table by default and one JSON object with ``--json``.
Bad input exits with code 2 and one line on stderr naming the parameter.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

import gyrodyn.cli.two_rotor  # noqa: F401 (registers the command)
from gyrodyn.cli.boundaries import boundaries_app
from gyrodyn.cli.certify import certify_app
from gyrodyn.cli.chart import chart_app
from gyrodyn.cli.common import (
    check_writable,
    echo_json,
    fail,
)
from gyrodyn.cli.compass import errors_app, type_test_app
from gyrodyn.cli.floquet import floquet_app
from gyrodyn.cli.gimbal import drift_app
from gyrodyn.cli.gyroframe import derive_app, simulate_app
from gyrodyn.errors import GyrodynError, InputError

app = typer.Typer(
    name="gyrodyn",
    help="Dynamics, stability and drift of gyroscopic instruments on moving bases.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
app.add_typer(floquet_app, name="floquet")
app.add_typer(derive_app, name="derive")
app.add_typer(simulate_app, name="simulate")
app.add_typer(drift_app, name="drift")
app.add_typer(chart_app, name="chart")
app.add_typer(boundaries_app, name="boundaries")
app.add_typer(certify_app, name="certify")
app.add_typer(errors_app, name="errors")
app.add_typer(type_test_app, name="type-test")

JsonFlag = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of a table.")]


def _emit(obj: dict, as_json: bool, table_fn) -> None:
    if as_json:
        echo_json(obj)
    else:
        Console(width=None if sys.stdout.isatty() else 140).print(table_fn(obj))


class _Status:
    """A spinner on stderr naming the step in progress (silent without a terminal)."""

    def __init__(self, *, quiet: bool) -> None:
        self.console = Console(stderr=True)
        self.quiet = quiet or not sys.stderr.isatty()

    def __call__(self, text: str):
        from contextlib import nullcontext

        return nullcontext() if self.quiet else self.console.status(text)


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
    """Reproduce every published number of the three papers, side by side with ours."""
    from gyrodyn.report.text import reproduction_table, truncation_table
    from gyrodyn.reproduce import PAPERS

    names = list(PAPERS) if paper == "all" else [paper]
    unknown = [n for n in names if n not in PAPERS]
    try:
        if unknown:
            raise InputError("PAPER", f"unknown paper {unknown[0]!r}", "all, " + ", ".join(PAPERS))
        check_writable(out, directory=True, option="--out")
    except GyrodynError as exc:
        fail(exc)
    t_start = time.perf_counter()
    status = _Status(quiet=as_json)
    results = {}
    for n in names:
        with status(f"reproducing {n}"):
            results[n] = PAPERS[n]()
    payload = results[names[0]] if len(names) == 1 else {"papers": results}
    if out is not None:
        out.mkdir(exist_ok=True)  # its parent exists (check_writable)
        (out / "results.json").write_text(json.dumps(results, indent=2, allow_nan=False))
        from gyrodyn.report.figures import render_figures
        from gyrodyn.report.html import reproduction_page
        from gyrodyn.reproduce import FIGURES

        drawn = {}
        for n in names if figures else ():
            with status(f"drawing the figures of {n}"):
                drawn[n] = render_figures(n, FIGURES[n], out)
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
        echo_json(payload)
    else:
        console = Console(width=None if sys.stdout.isatty() else 140)
        for r in results.values():
            console.print(reproduction_table(r))
            if "truncation_mu" in r:
                console.print(truncation_table(r["truncation_mu"]))
            if "misprints" in r:
                for eq_, text in r["misprints"].items():
                    console.print(f"[bold]Printed text, {escape(eq_)}:[/] {escape(text)}")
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


@app.command("models")
def models_cmd(as_json: JsonFlag = False) -> None:
    """The built-in models and their parameter spaces (periodic ones for chart, floquet and
    boundaries, drift gimbal's, the heading models of errors and type-test), with the commands
    that take each: name, unit, default, valid range and its reason, doc and source of every
    parameter."""
    from rich.table import Table

    from gyrodyn.models.catalog import model_entries, periodic_models

    periodic = periodic_models()
    described = []
    by_name: dict[str, dict] = {}
    for name, title, space, commands in model_entries():
        if "chart" in commands:
            entry = {**periodic[name].describe(), "periodic": True}
        else:
            entry = {"name": name, "title": title, "periodic": False, **space.describe()}
        entry["commands"] = list(commands)
        if name in by_name:  # one entry per name: the second model of a name beside the first
            by_name[name]["commands"] += entry["commands"]
            by_name[name]["heading"] = entry
            continue
        by_name[name] = entry
        described.append(entry)
    if as_json:
        echo_json({"models": described})
        return
    console = Console(width=None if sys.stdout.isatty() else 140)
    tables = []
    for m in described:
        first = dict(m)
        if "heading" in m:
            first["commands"] = [c for c in m["commands"] if c not in m["heading"]["commands"]]
            tables += [first, m["heading"]]
        else:
            tables.append(m)
    for m in tables:
        t = Table(title=f"{m['name']} ({', '.join(m['commands'])}): {m['title']}")
        for col in ("option", "meaning", "unit", "default", "valid range"):
            t.add_column(col)
        for p in m["parameters"]:
            t.add_row(p["option"], p["doc"], p["unit"], f"{p['default']:.6g}", p["range"]["text"])
        for c in m["choices"]:
            t.add_row(c["option"], c["doc"], "", c["default"], " | ".join(c["values"]))
        console.print(t)


@app.command("compile")
def compile_cmd() -> None:
    """Compile the numerical kernels now (Numba; cached on disk beside the package, one
    compilation for every model and dimension): `make` runs it at set-up. Without it, the
    first analyses answer at once in NumPy and compile the kernels in the background."""
    from gyrodyn.stability.taylor import compile_kernels

    t0 = time.perf_counter()
    compile_kernels()
    Console(stderr=True).print(f"kernels compiled and cached ({time.perf_counter() - t0:.1f} s)")


@app.command()
def reference(
    out: Annotated[
        Path | None, typer.Option("--out", help="Write to this file instead of stdout.")
    ] = None,
    guide: Annotated[
        Path | None,
        typer.Option(help="Also rewrite the generated parameter tables of the guide pages here."),
    ] = None,
) -> None:
    """Print the CLI reference (every command's help, every model's parameters) as Markdown:
    docs/cli.md."""
    from gyrodyn.cli.reference import cli_reference, update_guide

    try:
        check_writable(out, option="--out")
        check_writable(guide, directory=True, option="--guide")
    except GyrodynError as exc:
        fail(exc)
    text = cli_reference(app)
    if out is None:
        typer.echo(text, nl=False)
    else:
        out.write_text(text, encoding="utf-8")
    if guide is not None:
        for page in update_guide(guide):
            Console(stderr=True).print(f"updated {page}")


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except GyrodynError as exc:  # raised outside a command's own handler
        Console(stderr=True, soft_wrap=True).print(
            f"[red]error:[/] {escape(str(exc))}", highlight=False
        )
        sys.exit(exc.exit_code)


if __name__ == "__main__":
    main()
