"""Boundary-first charts: evaluate a coarse lattice, then refine only where a boundary may pass.

The dense chart's grid is the finest level. A coarse lattice (every ``2^L``-th point on each
axis) is evaluated first; a cell (four corners) is split while it may contain a stability
boundary, and otherwise its interior takes its corners' verdict. A cell is split when

* its corners do not all have the same verdict, or any corner failed or is undecided; or
* one of the three boundary margins of (3.8) (``A1^2 - 4(A2 - 2)``, the Krein collisions that
  rho = +-1 tests miss, and ``A2 + 2 +- 2 A1``) comes within ``band`` times its variation over the
  cell of zero at a corner: a boundary (or a thin tongue) may cross the cell between corners.

Each level's new points are one batched Floquet problem. The result marks which points were
evaluated; elsewhere the verdict is inferred, and the stated error band is: a verdict may
differ from the dense chart only inside finest-level cells adjacent to a boundary.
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
    done = np.zeros((ny, nx), dtype=bool)

    def evaluate(points: set[tuple[int, int]]) -> None:
        todo = sorted(p for p in points if not done[p])
        if not todo:
            return
        iy, ix = np.array(todo).T
        idx = iy * nx + ix
        res = evaluate_points(chart, idx)
        for k in FIELDS:
            flat[k][idx] = res[k]
        done[iy, ix] = True

    def value(name, y, x):
        return flat[name][y * nx + x]

    def needs_split(y0, x0, s) -> bool:
        corners = [(y0, x0), (y0, x0 + s), (y0 + s, x0), (y0 + s, x0 + s)]
        v = {int(value("verdict", *c)) for c in corners}
        if len(v) > 1 or min(v) < 0 or undecided in v:
            return True
        A1 = np.array([value("A1", *c) for c in corners])
        A2 = np.array([value("A2", *c) for c in corners])
        for m in boundary_margins(A1, A2):
            spread = np.ptp(m)
            if np.min(np.abs(m)) <= band * spread:
                return True
        return False

    cells = [(y, x) for y in range(0, ny - 1, step) for x in range(0, nx - 1, step)]
    evaluate({(y, x) for y in range(0, ny, step) for x in range(0, nx, step)})
    s = step
    filled = np.full((ny, nx), -2, dtype=np.int8)
    while cells:
        split = [c for c in cells if s > 1 and needs_split(*c, s)]
        split_set = set(split)
        for y0, x0 in cells:
            if (y0, x0) not in split_set:
                verdict = int(value("verdict", y0, x0))
                filled[y0 : y0 + s + 1, x0 : x0 + s + 1] = np.where(
                    done[y0 : y0 + s + 1, x0 : x0 + s + 1],
                    filled[y0 : y0 + s + 1, x0 : x0 + s + 1],
                    verdict,
                )
        if s == 1:
            break
        h = s // 2
        new = set()
        children = []
        for y0, x0 in split:
            for dy in (0, h):
                for dx in (0, h):
                    children.append((y0 + dy, x0 + dx))
            for py in (y0, y0 + h, y0 + s):
                for px in (x0, x0 + h, x0 + s):
                    new.add((py, px))
        evaluate(new)
        cells, s = children, h
    verdict = np.where(done, flat["verdict"].reshape(ny, nx), filled)
    ds = _dataset(chart, {k: flat[k].reshape(ny, nx) for k in FIELDS})
    ds["verdict"] = (("y", "x"), verdict.astype(np.int8), ds["verdict"].attrs)
    ds["evaluated"] = (("y", "x"), done.astype(np.int8), {"long_name": "1: evaluated, 0: inferred"})
    ds.attrs["chart_mode"] = f"boundary-first, levels={levels}, band={band}"
    ds.attrs["evaluated_points"] = int(done.sum())
    return ds, int(done.sum())
