"""``gyrodyn chart two-rotor``: stability charts over a parameter plane."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from gyrodyn.cli.common import (
    PL_DEFAULT,
    S_DEFAULT,
    TWO_B_DEFAULT,
    PlOption,
    StiffnessOption,
    TwoBOption,
    fail,
)
from gyrodyn.errors import InputError

chart_app = typer.Typer(help="Stability charts over parameter planes.", no_args_is_help=True)


@chart_app.command("two-rotor")
def chart_two_rotor(
    x: Annotated[
        str, typer.Option("--x", help="Axis NAME=START:STOP:COUNT.")
    ] = "speed=0kn:40kn:400",
    y: Annotated[str, typer.Option("--y", help="Axis NAME=START:STOP:COUNT.")] = (
        "circulation-period=1min:15min:400"
    ),
    latitude: Annotated[str, typer.Option(help="Fixed latitude (unless an axis).")] = "80deg",
    speed: Annotated[str, typer.Option(help="Fixed ship speed.")] = "30kn",
    circulation_period: Annotated[str, typer.Option(help="Fixed circulation period.")] = "4min",
    initial_course: Annotated[str, typer.Option(help="Course at t = 0.")] = "0deg",
    Pl: PlOption = PL_DEFAULT,
    s: StiffnessOption = S_DEFAULT,
    two_B: TwoBOption = TWO_B_DEFAULT,
    form: Annotated[str, typer.Option(help="simplified (4.5), exact (2.3) or full (1.2).")] = (
        "simplified"
    ),
    rtol: Annotated[float, typer.Option(help="Integration tolerance.")] = 1e-10,
    chunk: Annotated[int, typer.Option(help="Points per chunk (bounds the memory).")] = 4096,
    out: Annotated[Path, typer.Option(help="NetCDF file for the chart.")] = Path("chart.nc"),
    png: Annotated[Path | None, typer.Option(help="PNG picture of the chart.")] = None,
    svg: Annotated[Path | None, typer.Option(help="SVG picture of the chart.")] = None,
    workdir: Annotated[
        Path | None, typer.Option(help="Chunk directory (default OUT.parts); reruns resume.")
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option(help="Address of a dask.distributed scheduler.")
    ] = None,
    dask_local: Annotated[
        int | None, typer.Option(help="Start a local dask cluster with N workers.")
    ] = None,
    adaptive: Annotated[
        bool, typer.Option(help="Boundary-first: refine only near boundaries (no resume).")
    ] = False,
    levels: Annotated[
        int, typer.Option(help="Adaptive: coarse lattice every 2^LEVELS points.")
    ] = 4,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
) -> None:
    """Lyapunov's verdict (3.8) for the two-rotor gyrocompass (Koshlyakov 1959) on
    circulations, over a plane of two parameters; the paper's point is marked."""
    import numpy as np

    from gyrodyn.sweep import DEFAULTS, PARAMETERS, Axis, TwoRotorChart, run_chart
    from gyrodyn.sweep.chart import write_netcdf
    from gyrodyn.units import parse_quantity

    client = cluster = None
    try:
        if scheduler is not None and dask_local is not None:
            raise InputError("--scheduler", "given with --dask-local", "one of the two")
        if dask_local is not None and dask_local < 1:
            raise InputError("--dask-local", f"got {dask_local}", "N >= 1 workers")
        ax, ay = Axis.parse(x, "--x"), Axis.parse(y, "--y")
        given = {
            "latitude": (latitude, "--latitude"),
            "speed": (speed, "--speed"),
            "circulation-period": (circulation_period, "--circulation-period"),
            "initial-course": (initial_course, "--initial-course"),
            "Pl": (Pl, "--Pl"),
            "s": (s, "--s"),
            "2B": (two_B, "--2B"),
        }
        fixed = {
            name: parse_quantity(text, PARAMETERS[name].kind, flag)
            for name, (text, flag) in given.items()
            if name not in (ax.name, ay.name)
        }
        chart = TwoRotorChart(ax, ay, fixed, form=form, rtol=rtol, chunk_size=chunk)
        if dask_local is not None:
            from distributed import Client, LocalCluster

            cluster = LocalCluster(n_workers=dask_local, threads_per_worker=1)
            client = Client(cluster)
        elif scheduler:
            from distributed import Client

            client = Client(scheduler)
        if adaptive and (client is not None):
            raise InputError("--adaptive", "with a dask cluster", "in-process (it is fast)")
        work = workdir or out.with_name(out.name + ".parts")
        bar = Progress(
            TextColumn("chart"), BarColumn(), MofNCompleteColumn(), TextColumn("chunks"),
            TimeRemainingColumn(), console=Console(stderr=True), transient=True,
            disable=as_json or not sys.stderr.isatty(),
        )  # fmt: skip
        if adaptive:
            from gyrodyn.sweep.adaptive import run_adaptive

            try:
                ds, _ = run_adaptive(chart, levels=levels)
            except ValueError as exc:
                raise InputError("--levels", str(exc), "axis counts k 2^LEVELS + 1") from None
        else:
            with bar:
                task = bar.add_task("chunks", total=len(chart.chunks()))
                ds = run_chart(
                    chart, work, client=client, lazy=True,
                    progress=lambda d, n: bar.update(task, completed=d),
                )  # fmt: skip
    except InputError as exc:
        fail(exc)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    import xarray as xr

    out.parent.mkdir(parents=True, exist_ok=True)
    write_netcdf(ds, out)  # streamed from the chunk files: memory bounded by the chunk size
    ds = xr.open_dataset(out, engine="netcdf4", mask_and_scale=False)
    files = [str(out)]
    if png or svg:
        import matplotlib

        matplotlib.use("Agg")
        from gyrodyn.plotting.chart import plot_stability_chart

        point = {k: v for k, v in DEFAULTS.items()}
        mark = None
        # the star is the paper's point: only where every fixed parameter is the paper's too
        paper_plane = all(
            np.allclose(chart.values(k), v, rtol=1e-12, atol=0)
            for k, v in point.items()
            if k not in (ax.name, ay.name)
        )
        if paper_plane and ax.name in point and ay.name in point:
            from gyrodyn.sweep.grid import display_values

            mark = (
                float(display_values(ax.parameter, np.array([point[ax.name]]))[0]),
                float(display_values(ay.parameter, np.array([point[ay.name]]))[0]),
            )
        fig, _ = plot_stability_chart(ds, mark=mark)
        for path in (png, svg):
            if path is not None:
                fig.savefig(path, dpi=120)
                files.append(str(path))
    counts = {
        name: int(np.sum(ds["verdict"].values == code))
        for code, name in enumerate(ds["verdict"].attrs["flag_meanings"].split())
    }
    counts["FAILED"] = int(np.sum(ds["verdict"].values < 0))
    summary = {"points": int(chart.n_points), "verdicts": counts, "files": files,
               "chart_key": ds.attrs["chart_key"],
               "evaluated": int(ds.attrs.get("evaluated_points", chart.n_points))}  # fmt: skip
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
    else:
        Console().print(
            f"{chart.n_points} points; " + ", ".join(f"{k}: {v}" for k, v in counts.items())
        )
        Console().print("wrote " + ", ".join(files))
