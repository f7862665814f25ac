"""``gyrodyn boundaries MODEL``: every stability boundary of a parameter plane, traced.

One command per built-in periodic model (options generated from its parameter space) and
``boundaries system --file F.toml`` for a user's own periodic system.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from gyrodyn.cli.common import check_writable, echo_json, fail, make_output_dir
from gyrodyn.cli.spaces import option_names, parse_settings, parse_values, space_options
from gyrodyn.errors import GyrodynError, InputError

__all__ = ["boundaries_app"]

boundaries_app = typer.Typer(
    help="Stability boundaries traced by continuation (tongues, tips, certified points).",
    no_args_is_help=True,
)

XOption = Annotated[str | None, typer.Option("--x", help="Axis NAME=START:STOP (with units).")]
YOption = Annotated[str | None, typer.Option("--y", help="Axis NAME=START:STOP (with units).")]
SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", help="Fixed parameter NAME=VALUE (with its unit); repeatable."),
]
CertifyOption = Annotated[
    bool,
    typer.Option(
        "--certify",
        help="Enclose every traced point by an interval Newton (Krawczyk) step over the "
        "validated monodromy.",
    ),
]
OutOption = Annotated[Path, typer.Option(help="NetCDF file of the curves.")]
PngOption = Annotated[Path | None, typer.Option(help="PNG picture of the curves.")]
SamplesOption = Annotated[int, typer.Option(help="Samples per scan line (seeding).")]
InteriorOption = Annotated[int, typer.Option(help="Interior scan lines each way (seeding).")]
RtolOption = Annotated[float, typer.Option(help="Integration tolerance of the monodromies.")]
JsonOption = Annotated[bool, typer.Option("--json", help="Print the JSON of the curves.")]


def run_boundaries_cli(
    model, values: dict[str, str], labels: dict[str, str], choices: dict[str, str], *,
    x: str | None, y: str | None, certify: bool, out: Path, png: Path | None, samples: int,
    interior: int, rtol: float, as_json: bool,
) -> None:  # fmt: skip
    """Everything ``boundaries MODEL`` does, for any model: parse, trace, write."""
    from gyrodyn.boundaries.problem import BoundaryProblem
    from gyrodyn.boundaries.trace import trace_boundaries

    names = {"x": "--x", "y": "--y", "rtol": "--rtol", **labels}
    try:
        if x is None or y is None:
            raise InputError("--x" if x is None else "--y", "missing", "NAME=START:STOP",
                             f"Parameters: {', '.join(model.space.names)}")  # fmt: skip
        if not 51 <= samples <= 20001:
            raise InputError("--samples", f"got {samples}", "51 to 20001 samples per line")
        if not 0 <= interior <= 50:
            raise InputError("--interior", f"got {interior}", "0 to 50 lines each way")
        space = model.space
        from gyrodyn.sweep.grid import parse_range

        (px, *xr), (py, *yr) = parse_range(x, space, "--x"), parse_range(y, space, "--y")
        ax, ay = (px.name, *xr), (py.name, *yr)
        if ax[0] == ay[0]:
            raise InputError("--y", f"the same parameter as --x ({ax[0]})", "two different")
        given = {k: v for k, v in values.items() if k not in (ax[0], ay[0])}
        fixed = parse_values(space, given, labels)
        problem = BoundaryProblem(model, ax, ay, fixed, choices, rtol=rtol)
        if certify:
            from gyrodyn.boundaries.certified import check_certifiable

            check_certifiable(problem)  # refused before any work, with the reason
        for path, option in ((out, "--out"), (png, "--png")):
            check_writable(path, option=option)
        stages = []

        def progress(stage: str) -> None:
            stages.append(stage)
            if not as_json and sys.stderr.isatty():
                Console(stderr=True).print(f"[dim]{stage}...[/dim]")

        result = trace_boundaries(problem, samples=samples, interior=interior, certify=certify,
                                  progress=progress)  # fmt: skip
    except GyrodynError as exc:
        fail(exc, names)
    make_output_dir(out.parent)
    ds = result.to_xarray()
    ds.to_netcdf(out, engine="netcdf4")
    files = [str(out)]
    if png is not None:
        import matplotlib

        matplotlib.use("Agg")
        make_output_dir(png.parent)
        fig, _ = result.plot()
        fig.savefig(png, dpi=120)
        files.append(str(png))
    summary = result.to_dict()
    summary["files"] = files
    if as_json:
        echo_json(summary)
        return
    con = Console(soft_wrap=True)
    con.print(f"{len(result.curves)} curves, {len(result.tongues)} tongues, "
              f"{len(result.touches)} resonances without a measurable tongue; "
              f"{summary['timings']['total_s']:.1f} s")  # fmt: skip
    for tg in summary["tongues"]:
        widest = max((w["width"] for w in tg["widths"] if w["width"]), default=None)
        tip = tg["tip"]
        tip_text = ", ".join(f"{k} {v:.4g}" for k, v in tip.items() if k != "order") if tip else "-"
        con.print(f"  tongue {tg['label']}: curves {tg['curves']}, tip {tip_text}, "
                  f"widest crossing {widest:.4g}" if widest is not None else
                  f"  tongue {tg['label']}: curves {tg['curves']}, tip {tip_text}")  # fmt: skip
    regions = summary["regions"]
    if certify:
        confirmed = sum(1 for r in regions if r["certificate"] and r["certificate"]["confirms"])
        con.print(f"  {len(regions)} regions, the verdict proved at an interior point of "
                  f"{confirmed}")  # fmt: skip
    con.print("wrote " + ", ".join(files))


def register_model_boundaries(model, app: typer.Typer = boundaries_app) -> None:
    """``gyrodyn boundaries NAME`` for a periodic model."""

    @space_options(model.space, help_prefix="Fixed (unless an axis): ")
    def command(
        x: XOption = None, y: YOption = None, certify: CertifyOption = False,
        out: OutOption = Path("boundaries.nc"), png: PngOption = None,
        samples: SamplesOption = 401, interior: InteriorOption = 3,
        rtol: RtolOption = 1e-12, as_json: JsonOption = False, *, values: dict, choices: dict,
    ) -> None:  # fmt: skip
        run_boundaries_cli(
            model, values, option_names(model.space), choices, x=x, y=y, certify=certify,
            out=out, png=png, samples=samples, interior=interior, rtol=rtol, as_json=as_json,
        )  # fmt: skip

    command.__doc__ = (
        f"Every stability boundary of the {model.title} in a plane of two of its parameters, "
        "traced by continuation: curves, tongues with their resonances and tips."
    )
    app.command(model.name)(command)


@boundaries_app.command("system")
def boundaries_system(
    file: Annotated[Path, typer.Option("--file", help="The system's TOML file.")],
    x: XOption = None, y: YOption = None, settings: SetOption = None,
    certify: CertifyOption = False, out: OutOption = Path("boundaries.nc"),
    png: PngOption = None, samples: SamplesOption = 401, interior: InteriorOption = 3,
    rtol: RtolOption = 1e-12, as_json: JsonOption = False,
) -> None:  # fmt: skip
    """Every stability boundary of a user-defined linear periodic system x' = A(t; p) x (a
    TOML file, see examples/systems/) in a plane of two of its parameters."""
    try:
        from gyrodyn.models.periodic_system import load_system

        model = load_system(file)
        values = parse_settings(settings or [])
    except GyrodynError as exc:
        fail(exc)
    labels = {name: f"--set {name}" for name in model.space.names}
    run_boundaries_cli(
        model, values, labels, {}, x=x, y=y, certify=certify, out=out, png=png,
        samples=samples, interior=interior, rtol=rtol, as_json=as_json,
    )  # fmt: skip


def _register_builtin() -> None:
    from gyrodyn.models.catalog import periodic_models

    for model in periodic_models().values():
        register_model_boundaries(model)


_register_builtin()
