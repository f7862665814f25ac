"""``gyrodyn chart MODEL``: stability charts of any periodic model over a parameter plane.

One command per built-in model (its options generated from the model's parameter space) and
``chart system --file F.toml`` for a user's own periodic system; all share :func:`run_chart_cli`.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from gyrodyn.cli.common import check_writable, echo_json, fail, make_output_dir
from gyrodyn.cli.spaces import option_names, parse_settings, parse_values, space_options
from gyrodyn.errors import GyrodynError, InputError

chart_app = typer.Typer(help="Stability charts over parameter planes.", no_args_is_help=True)

XOption = Annotated[str | None, typer.Option("--x", help="Axis NAME=START:STOP:COUNT.")]
YOption = Annotated[str | None, typer.Option("--y", help="Axis NAME=START:STOP:COUNT.")]
SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", help="Fixed parameter NAME=VALUE (with its unit); repeatable."),
]
RtolOption = Annotated[float, typer.Option(help="Integration tolerance.")]
ChunkOption = Annotated[int, typer.Option(help="Points per chunk (bounds the memory).")]
OutOption = Annotated[Path, typer.Option(help="NetCDF file for the chart.")]
PngOption = Annotated[Path | None, typer.Option(help="PNG picture of the chart.")]
SvgOption = Annotated[Path | None, typer.Option(help="SVG picture of the chart.")]
BoundariesOption = Annotated[
    Path | None,
    typer.Option(help="Draw the curves of this file (from `gyrodyn boundaries`) over the PNG/SVG."),
]
WorkdirOption = Annotated[
    Path | None, typer.Option(help="Chunk directory (default OUT.parts); reruns resume.")
]
SchedulerOption = Annotated[
    str | None, typer.Option(help="Address of a dask.distributed scheduler.")
]
DaskLocalOption = Annotated[
    int | None, typer.Option(help="Start a local dask cluster with N workers.")
]
AdaptiveOption = Annotated[
    bool,
    typer.Option(
        help="Boundary-first: refine only where a boundary or a resonance may pass (no resume)."
        " Hamiltonian models follow the Krein signatures of the multipliers and find tongues"
        " thinner than the coarse lattice; other models use the margins of (3.8) and may miss"
        " them."
    ),
]
LevelsOption = Annotated[
    int,
    typer.Option(
        help="Adaptive: coarse lattice every 2^LEVELS points (each axis k 2^LEVELS + 1 points)."
    ),
]
MaxPointsOption = Annotated[
    int, typer.Option(help="Refuse a chart of more points than this (raise it on purpose).")
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print a JSON summary.")]

#: Names the chart core gives its arguments -> the options that set them.
_OPTIONS = {
    "x": "--x", "y": "--y", "rtol": "--rtol", "chunk_size": "--chunk", "levels": "--levels",
    "max_points": "--max-points",
}  # fmt: skip


def run_chart_cli(
    model, values: dict[str, str], labels: dict[str, str], choices: dict[str, str], *,
    x: str, y: str, rtol: float, chunk: int, out: Path, png: Path | None, svg: Path | None,
    workdir: Path | None, scheduler: str | None, dask_local: int | None, adaptive: bool,
    levels: int, max_points: int, as_json: bool, boundaries: Path | None = None,
) -> None:  # fmt: skip
    """Everything ``chart MODEL`` does, for any model: parse, compute (resumable), write."""
    import numpy as np

    from gyrodyn.sweep import Axis, Chart, run_chart
    from gyrodyn.sweep.chart import write_netcdf

    client = cluster = None
    names = {**_OPTIONS, **labels}
    try:
        if scheduler is not None and dask_local is not None:
            raise InputError("--scheduler", "given with --dask-local", "one of the two")
        if dask_local is not None and dask_local < 1:
            raise InputError("--dask-local", f"got {dask_local}", "N >= 1 workers")
        space = model.space
        ax, ay = Axis.parse(x, space, "--x"), Axis.parse(y, space, "--y")
        given = {k: v for k, v in values.items() if k not in (ax.name, ay.name)}
        fixed = parse_values(space, given, labels)
        chart = Chart(model, ax, ay, fixed, choices, rtol=rtol, chunk_size=chunk,
                      max_points=max_points)  # fmt: skip
        for path, option in ((out, "--out"), (png, "--png"), (svg, "--svg")):
            check_writable(path, option=option)
        curves = _read_boundaries(boundaries, ax.name, ay.name, png or svg)
        check_writable(workdir, directory=True, option="--workdir")
        make_output_dir(out.parent)  # the one directory check_writable allowed
        work = workdir or out.with_name(out.name + ".parts")
        if workdir is None:
            check_writable(work, directory=True, option="--workdir")
            _supersede_default_parts(work, chart.key())
        if dask_local is not None:
            from distributed import Client, LocalCluster

            cluster = LocalCluster(n_workers=dask_local, threads_per_worker=1)
            client = Client(cluster)
        elif scheduler:
            from distributed import Client

            client = Client(scheduler)
        if adaptive and (client is not None):
            raise InputError("--adaptive", "with a dask cluster", "in-process (it is fast)")
        bar = Progress(
            TextColumn("chart"), BarColumn(), MofNCompleteColumn(), TextColumn("chunks"),
            TimeRemainingColumn(), console=Console(stderr=True), transient=True,
            disable=as_json or not sys.stderr.isatty(),
        )  # fmt: skip
        if adaptive:
            from gyrodyn.sweep.adaptive import run_adaptive

            ds, _ = run_adaptive(chart, levels=levels)
        else:
            with bar:
                task = bar.add_task("chunks", total=len(chart.chunks()))
                ds = run_chart(
                    chart, work, client=client, lazy=True,
                    progress=lambda d, n: bar.update(task, completed=d),
                )  # fmt: skip
    except GyrodynError as exc:
        fail(exc, names)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    import xarray as xr

    for path in (png, svg):
        if path is not None:
            make_output_dir(path.parent)  # the one directory check_writable allowed
    write_netcdf(ds, out)  # streamed from the chunk files: memory bounded by the chunk size
    ds = xr.open_dataset(out, engine="netcdf4", mask_and_scale=False)
    files = [str(out)]
    if png or svg:
        import matplotlib

        matplotlib.use("Agg")
        from gyrodyn.plotting.chart import plot_stability_chart

        overlays = model.overlays(ax, ay, chart.fixed, **chart.choices)
        fig, axes = plot_stability_chart(ds, mark=chart.reference_mark(), overlays=overlays)
        if curves is not None:
            from gyrodyn.plotting.boundaries import draw_boundaries

            handles = axes.get_legend().legend_handles + draw_boundaries(axes, curves)
            axes.legend(handles=handles, loc="upper right", fontsize="small", framealpha=0.9)
        for path in (png, svg):
            if path is not None:
                fig.savefig(path, dpi=120)
                files.append(str(path))
    counts = {
        name: int(np.sum(ds["verdict"].values == code))
        for code, name in enumerate(ds["verdict"].attrs["flag_meanings"].split())
    }
    counts["FAILED"] = int(np.sum(ds["verdict"].values < 0))
    summary = {"model": model.name, "points": int(chart.n_points), "verdicts": counts,
               "files": files, "chart_key": ds.attrs["chart_key"],
               "evaluated": int(ds.attrs.get("evaluated_points", chart.n_points))}  # fmt: skip
    if as_json:
        echo_json(summary)
    else:
        Console(soft_wrap=True).print(
            f"{chart.n_points} points; " + ", ".join(f"{k}: {v}" for k, v in counts.items())
        )
        Console(soft_wrap=True).print("wrote " + ", ".join(files))


def _read_boundaries(path: Path | None, x_name: str, y_name: str, picture) -> object:
    """The curves of ``--boundaries``, checked against the chart's axes (None if not given)."""
    if path is None:
        return None
    if not picture:
        raise InputError("--boundaries", "given without --png or --svg", "a picture to draw on")
    if not path.is_file():
        raise InputError("--boundaries", f"no file {path}", "a NetCDF file of gyrodyn boundaries")
    import xarray as xr

    try:
        ds = xr.load_dataset(path, engine="netcdf4")
    except (OSError, ValueError) as exc:
        raise InputError("--boundaries", f"cannot read {path}: {exc}",
                         "a NetCDF file of gyrodyn boundaries") from exc  # fmt: skip
    if "curve_index" not in ds or "x_name" not in ds.attrs:
        raise InputError("--boundaries", f"{path} holds no traced boundaries",
                         "a NetCDF file of gyrodyn boundaries")  # fmt: skip
    if (ds.attrs["x_name"], ds.attrs["y_name"]) != (x_name, y_name):
        raise InputError(
            "--boundaries",
            f"its plane is {ds.attrs['x_name']} x {ds.attrs['y_name']}",
            f"the chart's plane, {x_name} x {y_name}",
        )
    return ds


def _supersede_default_parts(work: Path, key: str) -> None:
    """Empty the default chunk directory ``OUT.parts`` if it holds another chart's chunks.

    ``OUT.parts`` belongs to ``OUT``: a new chart written to ``OUT`` (the everyday "same
    file, new range") replaces the old one there, so the old chunks can no longer be resumed
    and are removed. A directory the user named with ``--workdir`` is never touched (a chart
    of another key is refused there).
    """
    import json
    import shutil

    spec = work / "chart.json"
    if not spec.is_file():
        return
    try:
        stored = json.loads(spec.read_text()).get("key")
    except (OSError, ValueError):
        stored = None
    if stored != key:
        shutil.rmtree(work)


def register_model_chart(model, app: typer.Typer = chart_app) -> None:
    """``gyrodyn chart NAME`` for a periodic model: its parameter options from its space."""
    x0, y0 = model.default_axes

    @space_options(model.space, help_prefix="Fixed (unless an axis): ")
    def command(
        x: XOption = x0, y: YOption = y0, rtol: RtolOption = 1e-10, chunk: ChunkOption = 4096,
        out: OutOption = Path("chart.nc"), png: PngOption = None, svg: SvgOption = None,
        workdir: WorkdirOption = None, scheduler: SchedulerOption = None,
        dask_local: DaskLocalOption = None, adaptive: AdaptiveOption = False,
        levels: LevelsOption = 4, max_points: MaxPointsOption = 10_000_000,
        as_json: JsonOption = False, boundaries: BoundariesOption = None, *, values: dict,
        choices: dict,
    ) -> None:  # fmt: skip
        labels = option_names(model.space)
        run_chart_cli(
            model, values, labels, choices, x=x, y=y, rtol=rtol, chunk=chunk, out=out,
            png=png, svg=svg, workdir=workdir, scheduler=scheduler, dask_local=dask_local,
            adaptive=adaptive, levels=levels, max_points=max_points, as_json=as_json,
            boundaries=boundaries,
        )  # fmt: skip

    command.__doc__ = chart_help(model)
    app.command(model.name)(command)


def chart_help(model) -> str:
    criterion = (
        "Lyapunov's verdict (3.8)" if model.reciprocal
        else "The verdict from the multipliers (with Krein signatures)"
    )  # fmt: skip
    mark = f"; {model.reference_label} is marked" if model.reference else ""
    return f"{criterion} for the {model.title}, over a plane of two of its parameters{mark}."


@chart_app.command("system")
def chart_system(
    file: Annotated[Path, typer.Option("--file", help="The system's TOML file.")],
    x: XOption = None, y: YOption = None, settings: SetOption = None,
    rtol: RtolOption = 1e-10, chunk: ChunkOption = 4096,
    out: OutOption = Path("chart.nc"), png: PngOption = None, svg: SvgOption = None,
    workdir: WorkdirOption = None, scheduler: SchedulerOption = None,
    dask_local: DaskLocalOption = None, adaptive: AdaptiveOption = False,
    levels: LevelsOption = 4, max_points: MaxPointsOption = 10_000_000,
    as_json: JsonOption = False, boundaries: BoundariesOption = None,
) -> None:  # fmt: skip
    """The stability chart of a user-defined linear periodic system x' = A(t; p) x (a TOML
    file, see examples/systems/) over a plane of two of its parameters."""
    try:
        from gyrodyn.models.periodic_system import load_system

        model = load_system(file)
        values = parse_settings(settings or [])
        if x is None or y is None:
            raise InputError(
                "--x" if x is None else "--y", "missing", "NAME=START:STOP:COUNT",
                f"Parameters of {file}: {', '.join(model.space.names)}",
            )  # fmt: skip
    except GyrodynError as exc:
        fail(exc)
    labels = {name: f"--set {name}" for name in model.space.names}
    run_chart_cli(
        model, values, labels, {}, x=x, y=y, rtol=rtol, chunk=chunk, out=out, png=png,
        svg=svg, workdir=workdir, scheduler=scheduler, dask_local=dask_local,
        adaptive=adaptive, levels=levels, max_points=max_points, as_json=as_json,
        boundaries=boundaries,
    )  # fmt: skip


def _register_builtin() -> None:
    from gyrodyn.models.catalog import periodic_models

    for model in periodic_models().values():
        register_model_chart(model)


_register_builtin()
