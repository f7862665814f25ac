"""What every command shares: option types, parsing helpers, one-line errors (exit code 2)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

from gyrodyn.errors import GyrodynError, InputError

__all__ = [
    "OPTION_NAMES",
    "ScenarioOption",
    "TurnRateOption",
    "check_writable",
    "echo_json",
    "fail",
    "json_text",
    "make_output_dir",
    "option_name",
    "parse_range",
    "progress_bar",
    "run_duration",
    "voyage_from_options",
    "warn",
    "write_histories",
]

ScenarioOption = Annotated[
    Path | None, typer.Option(help="Voyage file (TOML), see examples/. Overrides the flags.")
]
TurnRateOption = Annotated[
    str, typer.Option(help="Steady rate of turn, negative to port, e.g. '-1.5 deg/s'.")
]


#: The names the core gives its arguments -> the options that set them, for every command;
#: a model parameter ``NAME`` is ``--NAME`` (see :func:`option_name`).
OPTION_NAMES = {
    "rtol": "--rtol", "chunk_size": "--chunk", "form": "--form", "levels": "--levels",
    "max_points": "--max-points", "prec": "--prec", "max_prec": "--max-prec",
    "max_depth": "--max-depth", "method": "--method", "ship speed": "--speed",
}  # fmt: skip


def option_name(parameter: str, names: dict[str, str] | None = None) -> str:
    """The option (or file key) the user typed for a core parameter name."""
    if names and parameter in names:
        return names[parameter]
    return OPTION_NAMES.get(parameter, parameter)


def fail(exc: GyrodynError, names: dict[str, str] | None = None) -> None:
    """Print ``exc`` as one line on stderr and exit with its code (2 for bad input, 4 for a
    numerical failure; no traceback). ``names`` maps the core's parameter names to the
    options of this command (by default :data:`OPTION_NAMES`)."""
    if isinstance(exc, InputError) and option_name(exc.parameter, names) != exc.parameter:
        exc = exc.renamed(option_name(exc.parameter, names))
    # escaped: messages name TOML tables like [rolling], which rich would take for markup
    Console(stderr=True, soft_wrap=True).print(
        f"[red]error:[/] {escape(str(exc))}", highlight=False
    )
    raise typer.Exit(code=exc.exit_code)


def json_text(obj) -> str:
    """``obj`` as indented JSON; a non-finite number (an amplification that overflowed, a
    quantity undefined at a point) becomes ``null``, never ``NaN``/``Infinity``, which JSON
    readers refuse."""
    import json
    import math

    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        return x

    return json.dumps(clean(obj), indent=2, allow_nan=False)


def echo_json(obj) -> None:
    """Print :func:`json_text` of ``obj`` on stdout."""
    typer.echo(json_text(obj))


def check_writable(path: Path | None, *, directory: bool = False, option: str = "") -> None:
    """Refuse an output path that cannot be written, before anything is computed.

    Only one directory is ever created for an output: the file's own directory (or, with
    ``directory``, the output directory itself), and only where its parent exists; a path
    under missing directories is refused, so a typo never builds a tree (at the filesystem's
    root, say).

    Parameters
    ----------
    path : Path or None
        A file to write (or, with ``directory``, a directory to create or fill).
    directory : bool
        ``path`` is an output directory.
    option : str
        The option that named the path (``--out``), for the message.
    """
    import os

    if path is None:
        return
    label = f"{option}: {path}" if option else str(path)
    if directory:
        if path.exists() and not path.is_dir():
            raise InputError(label, "is a file, not a directory", "a directory path")
    elif path.is_dir():
        raise InputError(label, "is a directory", "a file path", "Name a file in it")
    own = path if directory else path.parent  # the one directory that may be created
    probe = own if own.exists() else own.parent
    if not probe.exists():
        missing = probe
        while not missing.parent.exists():
            missing = missing.parent
        if not missing.parent.is_dir():
            raise InputError(label, f"{missing.parent} is a file, not a directory",
                             "a writable path")  # fmt: skip
        raise InputError(
            label, f"the directory {missing} does not exist",
            "a path whose directory exists, or whose directory's parent does (one directory "
            "is created)", "Create the directories first, or check the path",
        )  # fmt: skip
    if not probe.is_dir():
        raise InputError(label, f"{probe} is a file, not a directory", "a writable path")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(label, f"{probe} is not writable", "a writable path")


def make_output_dir(directory: Path) -> None:
    """Create the one output directory that :func:`check_writable` allowed (not its parents)."""
    directory.mkdir(exist_ok=True)


def warn(messages) -> None:
    """Print each distinct warning message once on stderr."""
    for text in sorted({str(m) for m in messages}):
        Console(stderr=True, soft_wrap=True).print(
            f"[yellow]warning:[/] {escape(text)}", highlight=False
        )


def as_option(exc: InputError, option: str) -> InputError:
    """The same error under the name the user typed (a model names its own parameters)."""
    return exc.renamed(option)


def parse_range(text: str, kind: str, option: str, *, strict: bool = False) -> tuple[float, float]:
    """``"LO:HI"`` with units (``"29kn:31kn"``) -> (lo, hi) in SI; InputError if malformed or
    reversed (or empty, with ``strict``)."""
    from gyrodyn.units import parse_quantity

    parts = text.split(":")
    if len(parts) != 2:
        raise InputError(option, f"cannot read {text!r}", "LO:HI with units, e.g. 29kn:31kn")
    lo, hi = (parse_quantity(p.strip(), kind, option) for p in parts)
    if not (lo < hi if strict else lo <= hi):
        raise InputError(option, f"{text!r} is {'empty or ' if strict else ''}reversed",
                         "LO < HI" if strict else "LO <= HI")  # fmt: skip
    return lo, hi


def voyage_from_options(
    scenario: Path | None, latitude: str, speed: str, course: str, turn_rate: str,
    default_duration_s: float,
):  # fmt: skip
    """The voyage of a ``simulate`` command: the scenario file, or a steady turn from flags.

    Returns
    -------
    maneuver : Maneuver
    duration_s : float
        The scenario's own duration, or ``default_duration_s``.
    label : str
    names : dict
        Model parameter name -> the option (or file) the user gave it with, for messages.
    """
    from gyrodyn.scenarios.file import load_scenario
    from gyrodyn.scenarios.ship import SteadyTurn
    from gyrodyn.scenarios.space import RUN, SHIP

    if scenario is not None:
        sc = load_scenario(scenario)
        # the voyage's own values: name the file, not a flag the user did not give
        names = dict.fromkeys(("latitude", "ship speed"), f"--scenario {scenario}")
        return sc.maneuver, sc.duration_s, sc.name, names
    # every flag read and checked by its declaration (range, span of real voyages, reason)
    lat = SHIP["latitude"].parse(latitude, "--latitude")
    v = SHIP["speed"].parse(speed, "--speed")
    c = RUN["course"].parse(course, "--course")
    r = RUN["turn-rate"].parse(turn_rate, "--turn-rate")
    names = {"latitude": "--latitude", "ship speed": "--speed", "course": "--course",
             "turn rate": "--turn-rate"}  # fmt: skip
    try:
        maneuver = SteadyTurn(lat, v, c, r)
    except InputError as exc:
        option = names.get(exc.parameter)
        raise as_option(exc, option) if option else exc from None
    label = f"{latitude}, {speed}, course {course}, turn {turn_rate}"
    return maneuver, default_duration_s, label, names


def run_duration(text: str | None, default_s: float, source: str = "") -> float:
    """The length of a ``simulate`` run: ``--duration`` read and checked, or ``default_s``
    (a voyage file's own, checked too: ``source`` names the file), within the longest voyage
    (:data:`gyrodyn.scenarios.space.MAX_VOYAGE_S`)."""
    from gyrodyn.scenarios.space import RUN

    if text is not None:
        return RUN["duration"].parse(text, "--duration")
    return float(RUN["duration"].check(default_s, source or "--duration"))


def progress_bar(label: str, *, quiet: bool):
    """A rich progress bar on stderr; silent with ``quiet`` (e.g. --json) or without a TTY."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(
        TextColumn(label), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
        TimeRemainingColumn(), console=Console(stderr=True), transient=True,
        disable=quiet or not sys.stderr.isatty(),
    )  # fmt: skip


def _csv_name(var) -> str:
    """``name [units]``; a coded (flag) column lists its codes: ``status [0=OK 1=...]``."""
    meanings = var.attrs.get("flag_meanings")
    if meanings:
        values = var.attrs.get("flag_values", range(len(str(meanings).split())))
        codes = " ".join(f"{v}={m}" for v, m in zip(values, str(meanings).split(), strict=False))
        return f"{var.name} [{codes}]"
    units = var.attrs.get("units")
    return f"{var.name} [{units}]" if units not in (None, "") else str(var.name)


def csv_frame(ds):
    """A dataset as a table whose headers carry units and the legends of coded columns."""
    frame = ds.to_dataframe()
    frame.columns = [_csv_name(ds[c]) for c in frame.columns]
    frame.index.names = [_csv_name(ds[n]) if n in ds.coords else n for n in frame.index.names]
    return frame


def write_histories(run, out: Path, stem: str, fmt: str) -> list[str]:
    """Write a simulation's ``to_xarray()`` (NetCDF and/or CSV) and its ``plot()`` (PNG).

    Parameters
    ----------
    run : a trajectory with ``to_xarray()`` and ``plot()``
    out : Path
        Output directory (created).
    stem : str
        File stem, e.g. ``"gyroframe"`` -> ``gyroframe.nc``, ``.csv``, ``.png``.
    fmt : {"netcdf", "csv", "both"}

    Returns
    -------
    list of str
        The files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    make_output_dir(out)
    ds = run.to_xarray()
    files = []
    if fmt in ("netcdf", "both"):
        ds.to_netcdf(out / f"{stem}.nc", engine="netcdf4")
        files.append(str(out / f"{stem}.nc"))
    if fmt in ("csv", "both"):
        csv_frame(ds).to_csv(out / f"{stem}.csv")
        files.append(str(out / f"{stem}.csv"))
    fig, _ = run.plot()
    try:
        fig.savefig(out / f"{stem}.png", dpi=110)
    finally:
        plt.close(fig)
    files.append(str(out / f"{stem}.png"))
    return files
