"""Stability charts of any periodic model over a parameter plane, chunked and resumable.

A chart is a grid over two named parameters of a model's parameter space (the others fixed)
and a :class:`~gyrodyn.stability.model.PeriodicModel` that builds the batched linear periodic
system of any set of points. The grid is cut into chunks of ``chunk_size`` points (row-major
over (y, x)); each chunk is one batched Floquet problem (:func:`evaluate_chunk`, a pure
function of the chart and the chunk's index range), written to its own file in the work
directory as soon as it is done. A rerun with the same chart finds the finished chunks and
computes only the rest; a different chart refuses the directory. Chunks run in-process, or
on a ``dask.distributed`` cluster, with the same results bit for bit (the same function on
the same chunk). This module knows no instrument.
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gyrodyn.errors import GyrodynWarning, InputError
from gyrodyn.stability.floquet import MonodromyStatus
from gyrodyn.stability.lyapunov import ReciprocalVerdict, boundary_distance, boundary_margins
from gyrodyn.stability.model import PeriodicModel
from gyrodyn.stability.solve import solve_floquet
from gyrodyn.stability.verdict import FloquetVerdict
from gyrodyn.sweep.grid import Axis

__all__ = [
    "FIELDS",
    "MAX_POINTS",
    "Chart",
    "assemble",
    "evaluate_chunk",
    "evaluate_points",
    "run_chart",
    "write_netcdf",
]

#: Per-point result arrays of a chunk and their dtypes.
FIELDS = {
    "A1": np.float64,
    "A2": np.float64,
    "max_abs_rho": np.float64,
    "log_max_abs_rho": np.float64,
    "growth_rate": np.float64,
    "verdict": np.int8,
    "general_verdict": np.int8,
    "status": np.int8,
    "error_estimate": np.float64,
}

#: Largest chart computed without ``max_points`` raised explicitly (about 2 min on 2 cores).
MAX_POINTS = 10_000_000


@dataclass(frozen=True)
class Chart:
    """A stability chart of a periodic model over two of its parameters.

    Parameters
    ----------
    model : PeriodicModel
        Any model that builds a batched linear periodic system from parameter arrays.
    x, y : Axis
        The two varied parameters (of ``model.space``).
    fixed : dict
        SI values of the other parameters; missing ones take their defaults.
    choices : dict
        The model's discrete choices (``{"form": "simplified"}``); missing ones take theirs.
    rtol : float
    chunk_size : int
        Points per batched Floquet problem (memory is bounded by this, not by the chart).
    max_points : int
        Refuse a larger chart (raise it explicitly for a bigger one).

    Notes
    -----
    The verdict of a reciprocal model is Lyapunov's (3.8)
    (:class:`~gyrodyn.stability.lyapunov.ReciprocalVerdict`), with A1, A2 and the margins of
    its boundaries; of any other model the general verdict from the multipliers
    (:class:`~gyrodyn.stability.verdict.FloquetVerdict`).
    """

    model: PeriodicModel
    x: Axis
    y: Axis
    fixed: dict = field(default_factory=dict)
    choices: dict = field(default_factory=dict)
    rtol: float = 1e-10
    chunk_size: int = 4096
    max_points: int = MAX_POINTS

    def __post_init__(self) -> None:
        space = self.model.space
        if self.x.name == self.y.name:
            raise InputError("y", f"the same parameter as x ({self.x.name})", "two different")
        for axis in (self.x, self.y):
            if axis.name not in space:
                raise InputError(axis.name, "not a parameter of this model", ", ".join(space.names))
        object.__setattr__(self, "choices", self.model.choices(self.choices))
        fixed = space.validate(self.fixed)  # unknown names and ranges: the space's message
        object.__setattr__(self, "fixed", {k: float(v) for k, v in fixed.items()})
        if not (0 < self.rtol < 1e-3):
            raise InputError("rtol", f"got {self.rtol!r}", "0 < rtol < 1e-3")
        if not (1 <= self.chunk_size <= 1_000_000):
            raise InputError("chunk_size", f"got {self.chunk_size}", "1 to 1000000 points")
        if self.n_points > self.max_points:
            raise InputError(
                "max_points",
                f"the chart has {self.n_points:,} points, more than {self.max_points:,}",
                f"at most {self.max_points:,} points",
                "Use fewer points per axis, or raise the limit explicitly",
            )
        # cross-parameter conditions over the whole plane: the corners and edges decide
        self.model.check(self._plane_samples(), **self.choices)

    def _plane_samples(self) -> dict[str, np.ndarray]:
        """Every x value with every y value's extremes and vice versa (the plane's edges)."""
        xs, ys = self.x.values, self.y.values
        ex = np.concatenate([xs, xs, np.full(ys.size, xs[0]), np.full(ys.size, xs[-1])])
        ey = np.concatenate([np.full(xs.size, ys[0]), np.full(xs.size, ys[-1]), ys, ys])
        return self.parameters(ex, ey)

    # ------------------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return (self.y.values.size, self.x.values.size)

    @property
    def n_points(self) -> int:
        return self.shape[0] * self.shape[1]

    @property
    def reciprocal(self) -> bool:
        return bool(self.model.reciprocal)

    @property
    def verdict_enum(self):
        """The verdict of this chart: Lyapunov's (3.8) or the general one."""
        return ReciprocalVerdict if self.reciprocal else FloquetVerdict

    def fixed_value(self, name: str) -> float:
        return float(self.fixed.get(name, self.model.space[name].default))

    def values(self, name: str) -> np.ndarray:
        """All values a parameter takes in the chart (SI)."""
        if name == self.x.name:
            return self.x.values
        if name == self.y.name:
            return self.y.values
        return np.atleast_1d(self.fixed_value(name))

    def chunks(self) -> list[tuple[int, int]]:
        n, c = self.n_points, self.chunk_size
        return [(i, min(i + c, n)) for i in range(0, n, c)]

    def describe(self) -> dict:
        """Everything that determines the results (the key of a work directory)."""
        fixed = {
            p.name: self.fixed_value(p.name)
            for p in self.model.space
            if p.name not in (self.x.name, self.y.name)
        }
        return {
            "model": self.model.title,
            **self.choices,
            "rtol": self.rtol,
            "chunk_size": self.chunk_size,
            "x": {**self.x.describe(), "si": self.x.values.tolist()},
            "y": {**self.y.describe(), "si": self.y.values.tolist()},
            "fixed_si": fixed,
        }

    def key(self) -> str:
        text = json.dumps(self.describe(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def point_parameters(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """SI parameter values of the flat points ``start..stop-1`` (row-major over (y, x))."""
        return self.parameters_at(np.arange(start, stop))

    def parameters_at(self, flat_index: np.ndarray) -> dict[str, np.ndarray]:
        """SI parameter values at arbitrary flat indices (row-major over (y, x))."""
        idx = np.asarray(flat_index, dtype=np.int64)
        iy, ix = np.divmod(idx, self.shape[1])
        return self.parameters(self.x.values[ix], self.y.values[iy])

    def parameters(self, xs: np.ndarray, ys: np.ndarray) -> dict[str, np.ndarray]:
        """Every parameter of the model (SI arrays) at the points ``(xs, ys)`` of the plane,
        the others at their fixed values."""
        out = {}
        for p in self.model.space:
            if p.name == self.x.name:
                out[p.name] = xs
            elif p.name == self.y.name:
                out[p.name] = ys
            else:
                out[p.name] = np.full(xs.size, self.fixed_value(p.name))
        return out

    def reference_mark(self) -> tuple[float, float] | None:
        """The model's reference point in display units, where the chart's plane holds it
        (every fixed parameter at its reference value, both axes having one)."""
        ref = self.model.reference
        if not ref or self.x.name not in ref or self.y.name not in ref:
            return None
        for name, v in ref.items():
            if name not in (self.x.name, self.y.name) and not np.isclose(
                self.fixed_value(name), v, rtol=1e-12, atol=0
            ):
                return None
        return (
            float(self.x.parameter.to_display(ref[self.x.name])),
            float(self.y.parameter.to_display(ref[self.y.name])),
        )


def evaluate_chunk(chart: Chart, start: int, stop: int) -> dict[str, np.ndarray]:
    """Floquet analysis of the chart points ``start..stop-1`` as one batch (pure function)."""
    return evaluate_points(chart, np.arange(start, stop))


def evaluate_points(chart: Chart, flat_index: np.ndarray) -> dict[str, np.ndarray]:
    """Floquet analysis of the chart points at the given flat indices, as one batch."""
    _, sol = solve_points(chart, flat_index)
    return point_fields(chart, sol, np.size(flat_index))


def solve_points(chart: Chart, flat_index: np.ndarray):
    """The model's system at the chart points ``flat_index`` and its Floquet solution."""
    p = chart.parameters_at(flat_index)
    with warnings.catch_warnings():
        # tuning and mu warnings are per chart, reported once by the caller
        warnings.simplefilter("ignore", GyrodynWarning)
        system = chart.model.system(p, **chart.choices)
        return system, solve_floquet(system, rtol=chart.rtol)


def point_fields(chart: Chart, sol, n: int) -> dict[str, np.ndarray]:
    """The chart's per-point fields (:data:`FIELDS`) of a solution of ``n`` points."""
    log_rho = sol.log_multipliers[..., 0].real  # finite also where |rho| overflows
    ok = sol.monodromy.status == MonodromyStatus.OK.code
    with np.errstate(over="ignore"):
        rho = np.exp(log_rho)
    verdict = sol.verdict if chart.reciprocal else sol.general_verdict
    out = {
        "A1": np.where(ok, sol.A1, np.nan),
        "A2": np.where(ok, sol.A2, np.nan),
        "max_abs_rho": np.where(ok, rho, np.nan),
        "log_max_abs_rho": np.where(ok, log_rho, np.nan),
        "growth_rate": np.where(ok, sol.growth_rate, np.nan),
        "verdict": np.where(ok, verdict, -1),
        "general_verdict": np.where(ok, sol.general_verdict, -1),
        "status": sol.monodromy.status,
        "error_estimate": sol.monodromy.error_estimate,
    }
    # the batch is flat; a field constant over it may be a scalar
    return {
        k: np.array(np.broadcast_to(np.asarray(v, dtype=FIELDS[k]), (n,))) for k, v in out.items()
    }


def _chunk_path(workdir: Path, k: int) -> Path:
    return workdir / f"chunk_{k:06d}.npz"


def _prepare_workdir(chart: Chart, workdir: Path) -> None:
    workdir.mkdir(parents=True, exist_ok=True)
    spec = workdir / "chart.json"
    key = chart.key()
    if spec.exists():
        stored = json.loads(spec.read_text())
        if stored.get("key") != key:
            raise InputError(
                "--workdir",
                f"{workdir} holds the chunks of another chart (key {stored.get('key')})",
                f"an empty directory or one of this chart (key {key})",
                "Delete it, or pass another --workdir",
            )
    else:
        spec.write_text(json.dumps({"key": key, **chart.describe()}, indent=1))


def _save(path: Path, result: dict) -> None:
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, **result)
    os.replace(tmp, path)  # atomic: a crash never leaves a half-written chunk


def run_chart(
    chart: Chart,
    workdir: str | Path,
    *,
    client=None,
    progress: Callable[[int, int], None] | None = None,
    lazy: bool = False,
):
    """Compute (or resume) a chart; returns an ``xarray.Dataset`` (see :func:`assemble`).

    Parameters
    ----------
    workdir : path
        Where finished chunks live; a rerun resumes from them.
    client : dask.distributed.Client, optional
        Run the missing chunks on that cluster instead of in-process.
    progress : callable, optional
        ``progress(done, total)`` after each chunk.
    """
    workdir = Path(workdir)
    _prepare_workdir(chart, workdir)
    chunks = chart.chunks()
    todo = [k for k in range(len(chunks)) if not _chunk_path(workdir, k).exists()]
    done = len(chunks) - len(todo)
    if progress:
        progress(done, len(chunks))
    if client is None:
        for k in todo:
            _save(_chunk_path(workdir, k), evaluate_chunk(chart, *chunks[k]))
            done += 1
            if progress:
                progress(done, len(chunks))
    else:
        from distributed import as_completed

        key = chart.key()  # a hash of every axis value: once, not per chunk
        futures = {
            client.submit(evaluate_chunk, chart, *chunks[k], pure=True, key=f"chunk-{key}-{k}"): k
            for k in todo
        }
        for fut in as_completed(futures):
            _save(_chunk_path(workdir, futures[fut]), fut.result())
            done += 1
            if progress:
                progress(done, len(chunks))
    return assemble(chart, workdir, lazy=lazy)


_SLAB_POINTS = 1 << 18


def assemble(chart: Chart, workdir: str | Path, *, lazy: bool = False):
    """The chart as an ``xarray.Dataset`` from its chunk files.

    ``lazy=True``: the variables are dask arrays that read the chunk files when computed, so
    that writing the Dataset (``to_netcdf(..., engine="netcdf4")``) streams it chunk by chunk
    and memory stays bounded by the chunk size, not by the chart size.
    """
    workdir = Path(workdir)
    if not lazy:
        flat = {k: np.empty(chart.n_points, dtype=t) for k, t in FIELDS.items()}
        for k, (a, b) in enumerate(chart.chunks()):
            with np.load(_chunk_path(workdir, k)) as data:
                for name in FIELDS:
                    flat[name][a:b] = data[name]
        ny, nx = chart.shape
        return _dataset(chart, {k: v.reshape(ny, nx) for k, v in flat.items()})
    import dask
    import dask.array as da

    ny, nx = chart.shape
    # slabs of whole rows, of at least a chunk: few, large writes; memory per slab is fixed
    rows = max(1, max(chart.chunk_size, _SLAB_POINTS) // nx)
    slabs = []
    for r0 in range(0, ny, rows):
        r1 = min(r0 + rows, ny)
        slab = dask.delayed(_read_rows, pure=True)(chart, workdir, r0, r1)
        slabs.append((slab, r1 - r0))
    grid = {
        name: da.concatenate(
            [da.from_delayed(dask.delayed(_field)(slab, name), (m, nx), dtype) for slab, m in slabs]
        )
        for name, dtype in FIELDS.items()
    }
    return _dataset(chart, grid)


def _read_rows(chart: Chart, workdir: Path, r0: int, r1: int) -> dict[str, np.ndarray]:
    """Rows ``r0..r1-1`` of every field, from the chunk files that overlap them."""
    nx = chart.shape[1]
    a, b = r0 * nx, r1 * nx
    out = {name: np.empty(b - a, dtype=t) for name, t in FIELDS.items()}
    c = chart.chunk_size
    for k in range(a // c, (b - 1) // c + 1):
        lo, hi = k * c, min((k + 1) * c, chart.n_points)
        s0, s1 = max(lo, a), min(hi, b)
        with np.load(_chunk_path(workdir, k)) as data:
            for name in FIELDS:
                out[name][s0 - a : s1 - a] = data[name][s0 - lo : s1 - lo]
    return {name: v.reshape(r1 - r0, nx) for name, v in out.items()}


def _field(slab: dict[str, np.ndarray], name: str) -> np.ndarray:
    return slab[name]


def write_netcdf(ds, path: str | Path) -> None:
    """Write a chart Dataset to NetCDF-4, computing dask-backed variables block by block."""
    import dask

    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        with dask.config.set(scheduler="synchronous"):  # one block in memory at a time
            ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)  # a failed write leaves no half-written file behind


def _boundary_fields(A1: np.ndarray, A2: np.ndarray) -> tuple[np.ndarray, ...]:
    """The three margins (:func:`boundary_margins`) and :func:`boundary_distance` of flat A1,
    A2, computed only at the points where they are numbers (the margins where neither is NaN,
    the distance where both are finite; NaN elsewhere, as those functions give there): the
    same numbers per point, at the cost of the points that have them (an adaptive chart
    leaves most of its grid unevaluated)."""
    number = ~(np.isnan(A1) | np.isnan(A2))
    finite = number & np.isfinite(A1) & np.isfinite(A2)
    if finite.all():
        return (*boundary_margins(A1, A2), boundary_distance(A1, A2))
    krein, plus, minus, distance = (np.full(np.shape(A1), np.nan) for _ in range(4))
    krein[number], plus[number], minus[number] = boundary_margins(A1[number], A2[number])
    if finite.any():
        distance[finite] = boundary_distance(A1[finite], A2[finite])
    return krein, plus, minus, distance


def _dataset(chart: Chart, grid: dict[str, np.ndarray]):
    """The Dataset of a chart from its per-point arrays of shape (ny, nx)."""
    import xarray as xr

    ny, nx = chart.shape
    flat = {k: v.reshape(-1) for k, v in grid.items()}
    dims = ("y", "x")
    if hasattr(grid["A1"], "map_blocks"):  # dask: derived fields block by block
        A1, A2 = grid["A1"], grid["A2"]
        krein, plus, minus = (
            A1.map_blocks(lambda a, b, i=i: boundary_margins(a, b)[i], A2, dtype=float)
            for i in range(3)
        )
        distance = A1.map_blocks(boundary_distance, A2, dtype=float)
        flat = grid  # (ny, nx) already; reshape below is then the identity
    elif chart.reciprocal:
        krein, plus, minus, distance = _boundary_fields(flat["A1"], flat["A2"])
    else:  # no (3.8): the margins are dropped below, so none is computed
        krein = plus = minus = distance = None
    verdict_names = [v.name for v in chart.verdict_enum]
    verdict_long = (
        "Lyapunov verdict (3.8)" if chart.reciprocal
        else "Floquet verdict (multipliers, Krein signatures)"
    )  # fmt: skip
    data_vars = {
        "A1": (dims, flat["A1"].reshape(ny, nx), {"long_name": "Lyapunov's A1 (3.9)"}),
        "A2": (dims, flat["A2"].reshape(ny, nx), {"long_name": "Lyapunov's A2 (3.10)"}),
        "max_abs_rho": (dims, flat["max_abs_rho"].reshape(ny, nx), {"long_name": "max |rho|"}),
        "log_max_abs_rho": (dims, flat["log_max_abs_rho"].reshape(ny, nx), {"long_name": "log max |rho|"}),
        "growth_rate": (dims, flat["growth_rate"].reshape(ny, nx), {"units": "1/s", "long_name": "max log|rho| / T"}),
        "verdict": (
            dims, flat["verdict"].reshape(ny, nx),
            {"long_name": verdict_long, "flag_values": list(range(len(verdict_names))),
             "flag_meanings": " ".join(verdict_names), "missing_value": -1},
        ),
        "general_verdict": (
            dims, flat["general_verdict"].reshape(ny, nx),
            {"long_name": "general Floquet verdict (multipliers, Krein signatures)",
             "flag_values": list(range(len(FloquetVerdict))),
             "flag_meanings": " ".join(v.name for v in FloquetVerdict), "missing_value": -1},
        ),
        "status": (
            dims, flat["status"].reshape(ny, nx),
            {"long_name": "integration status", "flag_values": list(range(len(MonodromyStatus))),
             "flag_meanings": " ".join(s.name for s in MonodromyStatus)},
        ),
        "error_estimate": (dims, flat["error_estimate"].reshape(ny, nx), {"long_name": "estimated relative error of M"}),
    }  # fmt: skip
    if chart.reciprocal:
        data_vars.update({
            "margin_krein": (dims, krein.reshape(ny, nx), {"long_name": "A1^2 - 4(A2 - 2): Krein-collision boundary"}),
            "margin_plus_one": (dims, plus.reshape(ny, nx), {"long_name": "A2 + 2 + 2 A1: rho = +1 boundary"}),
            "margin_minus_one": (dims, minus.reshape(ny, nx), {"long_name": "A2 + 2 - 2 A1: rho = -1 boundary"}),
            "boundary_distance": (dims, distance.reshape(ny, nx), {"long_name": "signed distance in (A1, A2) to the boundary of (3.8), > 0 inside"}),
        })  # fmt: skip
    else:  # Lyapunov's invariants and margins exist for (3.8) only
        del data_vars["A1"], data_vars["A2"]
    for _, _, var_attrs in data_vars.values():
        if "flag_values" not in var_attrs:  # CF: flag variables carry meanings, not units
            var_attrs.setdefault("units", "1")
    coords = {
        "x": ("x", chart.x.display, {"units": chart.x.parameter.unit,
                                     "long_name": chart.x.parameter.long_name,
                                     "parameter": chart.x.name}),
        "y": ("y", chart.y.display, {"units": chart.y.parameter.unit,
                                     "long_name": chart.y.parameter.long_name,
                                     "parameter": chart.y.name}),
    }  # fmt: skip
    desc = chart.describe()
    criterion = (
        "Lyapunov's criterion (3.8) on the monodromy matrix" if chart.reciprocal
        else "multipliers of the monodromy matrix and their Krein signatures"
    )  # fmt: skip
    attrs = {
        "model": desc["model"],
        "model_name": chart.model.name,
        **chart.choices,
        "rtol": chart.rtol,
        "chunk_size": chart.chunk_size,
        "chart_key": chart.key(),
        "fixed_parameters_si": json.dumps(desc["fixed_si"]),
        "source": f"{chart.model.source}, {criterion}" if chart.model.source else criterion,
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)
