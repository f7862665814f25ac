"""Boundary-first charts: evaluate a coarse lattice, then refine only where a boundary may pass.

The dense chart's grid is the finest level. A coarse lattice (every ``2^L``-th point on each
axis) is evaluated first; a cell (four corners) is split while it may contain a stability
boundary, and otherwise its interior takes its corners' verdict. A cell is split when

* its corners do not all have the same verdict, or any corner failed or is undecided; or
* one of the three boundary margins of (3.8) (``A1^2 - 4(A2 - 2)``, the Krein collisions that
  rho = +-1 tests miss, and ``A2 + 2 +- 2 A1``) comes within ``band`` times its variation over the
  cell of zero at a corner: a boundary (or a thin tongue) may cross the cell between corners.

Each level's new points are one batched Floquet problem. The result marks which points were
evaluated; elsewhere the verdict is inferred. The error is not bounded: a tongue that lies
wholly inside a coarse cell, with every corner on one side and no margin near zero at a corner,
is filled with the corners' verdict (``benchmarks/bench_adaptive.py`` counts such misses
against the dense chart; docs/guide/stability_charts.md gives the figures).
"""

from __future__ import annotations

import numpy as np

from gyrodyn.errors import InputError
from gyrodyn.stability.lyapunov import boundary_margins
from gyrodyn.sweep.chart import FIELDS, Chart, _dataset, evaluate_points

__all__ = ["run_adaptive"]


def run_adaptive(chart: Chart, *, levels: int = 4, band: float = 0.5):
    """A chart evaluated boundary-first; returns ``(xarray.Dataset, n_evaluated)``.

    Parameters
    ----------
    levels : int
        The coarse lattice takes every ``2^levels``-th point; each axis must have
        ``k 2^levels + 1`` points.
    band : float
        Refinement margin, as a fraction of a margin's variation over the cell.

    Notes
    -----
    Every level is array operations over all its cells at once: the split test over the
    cells' corner arrays, the fill of the unsplit cells' interiors by painting their blocks
    on the grid, and the new points (the 3 x 3 points of each split cell not yet evaluated,
    in row-major order) as one batched Floquet problem.
    """
    ny, nx = chart.shape
    step = 2**levels
    if levels < 1 or (ny - 1) % step or (nx - 1) % step:
        raise InputError(
            "levels",
            f"the axes have {nx} and {ny} points",
            f"each axis k * 2^levels + 1 = k * {step} + 1 points, levels >= 1",
        )
    undecided = chart.verdict_enum.UNDECIDED.code
    flat = {
        k: np.full(ny * nx, np.nan if t == np.float64 else -2, dtype=t) for k, t in FIELDS.items()
    }
    done = np.zeros(ny * nx, dtype=bool)

    def evaluate(idx: np.ndarray) -> None:
        """Evaluate the points of the sorted, distinct flat indices not yet evaluated."""
        idx = idx[~done[idx]]
        if idx.size == 0:
            return
        res = evaluate_points(chart, idx)
        for k in FIELDS:
            flat[k][idx] = res[k]
        done[idx] = True

    lattice_y, lattice_x = np.arange(0, ny, step), np.arange(0, nx, step)
    evaluate((lattice_y[:, None] * nx + lattice_x[None, :]).ravel())
    # the cells of a level: their top-left corners' flat indices
    cells = (lattice_y[:-1, None] * nx + lattice_x[None, :-1]).ravel()
    filled = np.full((ny, nx), -2, dtype=np.int8)
    verdict = flat["verdict"]
    s = step
    while s > 1 and cells.size:
        corners = np.stack([cells, cells + s, cells + s * nx, cells + s * nx + s])
        v = verdict[corners]
        split = (v != v[0]).any(axis=0) | (v < 0).any(axis=0) | (v == undecided).any(axis=0)
        even = np.flatnonzero(~split)  # one verdict on every corner: the margins decide
        if even.size:
            A1, A2 = flat["A1"][corners[:, even]], flat["A2"][corners[:, even]]
            near = np.zeros(even.size, dtype=bool)
            for m in boundary_margins(A1, A2):
                near |= np.min(np.abs(m), axis=0) <= band * np.ptp(m, axis=0)
            split[even[near]] = True
        keep = cells[~split]
        _paint(filled, keep, verdict[keep], s)
        h = s // 2
        parents = cells[split]
        offsets = (np.array([0, h, s])[:, None] * nx + np.array([0, h, s])[None, :]).ravel()
        wanted = np.zeros(ny * nx, dtype=bool)
        wanted[(parents[:, None] + offsets[None, :]).ravel()] = True
        evaluate(np.flatnonzero(wanted))  # distinct, in row-major order
        children = np.array([0, h, h * nx, h * nx + h])
        cells, s = (parents[:, None] + children[None, :]).ravel(), h
    # the cells of spacing 1 have every point evaluated: nothing is left to fill
    done = done.reshape(ny, nx)
    final = np.where(done, verdict.reshape(ny, nx), filled)
    ds = _dataset(chart, {k: flat[k].reshape(ny, nx) for k in FIELDS})
    ds["verdict"] = (("y", "x"), final.astype(np.int8), ds["verdict"].attrs)
    ds["evaluated"] = (("y", "x"), done.astype(np.int8), {"long_name": "1: evaluated, 0: inferred"})
    ds.attrs["chart_mode"] = f"boundary-first, levels={levels}, band={band}"
    ds.attrs["evaluated_points"] = int(done.sum())
    return ds, int(done.sum())


def _paint(filled: np.ndarray, cells: np.ndarray, verdicts: np.ndarray, s: int) -> None:
    """Give the closed ``(s+1) x (s+1)`` blocks of the cells (top-left flat indices) their
    verdicts (>= 0). Cells of one level that share an edge share its two corners, hence their
    verdict, so the order among them does not matter; a finer level paints later."""
    if cells.size == 0:
        return
    ny, nx = filled.shape
    lattice = np.full(((ny - 1) // s, (nx - 1) // s), -1, dtype=np.int8)
    iy, ix = np.divmod(cells, nx)
    lattice[iy // s, ix // s] = verdicts
    rows = np.repeat(lattice, s, axis=0)  # (ny - 1, (nx - 1) / s): rows y0..y0+s-1
    for dst, src in (
        (filled[:-1, :-1], np.repeat(rows, s, axis=1)),  # the half-open blocks
        (filled[s::s, :-1], np.repeat(lattice, s, axis=1)),  # their bottom edges
        (filled[:-1, s::s], rows),  # their right edges
        (filled[s::s, s::s], lattice),  # their bottom-right corners
    ):
        np.copyto(dst, src, where=src >= 0)
