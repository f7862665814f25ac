"""Stability charts of reciprocal models from Chebyshev interpolants of Lyapunov's invariants.

For a reciprocal 4x4 model the verdict of a point is a function of Lyapunov's invariants A1, A2
alone (region (3.8), :func:`~gyrodyn.stability.lyapunov.classify_reciprocal`), and A1, A2 are
analytic functions of the parameters wherever the monodromy matrix is. The plane is cut into
tiles; on each tile A1 and A2 are sampled at the tensor Chebyshev points of the second kind
(``(degree + 1)^2`` monodromy matrices) and interpolated, and the interpolants are classified
on the tile's grid points. Three checks decide where the interpolant may speak:

1. **Resolution.** The interpolation error of a tile is estimated from the tail of its
   Chebyshev coefficients, ``e = safety * sum |c_ij|`` over the last two rows and columns
   (``max(i, j) >= degree - 1``) plus the rounding level; a tile is resolved only if along
   each direction the tail decays fast enough for that to be a bound (or lies at the rounding
   level) and ``e <= max_bound``, for A1 and for A2.
2. **Test points.** ``tests`` grid points of a resolved tile are evaluated directly; the tile is
   accepted only if every one of them is within ``e`` of the interpolant (A1 and A2 each), and
   its verdict agrees where the interpolant would claim it.
3. **Margins.** In an accepted tile a point takes the interpolant's verdict only where none of
   the three margins of (3.8) (:func:`~gyrodyn.stability.lyapunov.boundary_margins`) can change
   sign within ``e`` plus the direct evaluation's own uncertainty; elsewhere it is evaluated.

A tile that fails 1 is halved across the directions that its coefficients do not resolve (a
plane may oscillate along one axis only), one that fails 2 in both; the pieces are sampled
afresh while that is cheaper than evaluating them, else evaluated point by point. The guarantee is conditional and says so:
*a surrogate verdict equals the direct one wherever the tile's error bound holds at that point*;
the bound comes from the coefficient tail and is checked at the test points, not proved
between them.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.polynomial import chebyshev

from gyrodyn.errors import GyrodynWarning, InputError
from gyrodyn.stability.floquet import MonodromyStatus
from gyrodyn.stability.lyapunov import (
    boundary_margins,
    classify_reciprocal,
    invariants_uncertainty,
)
from gyrodyn.stability.solve import solve_floquet
from gyrodyn.sweep.chart import FIELDS, Chart, _dataset, evaluate_points

__all__ = ["TILE_REASONS", "TILE_STATUSES", "run_surrogate", "sign_safe"]

#: What became of a tile (the ``tile_status`` variable's flag meanings, by code).
TILE_STATUSES = ("ACCEPTED", "SPLIT", "DIRECT")
#: Why (``tile_reason``): accepted, a sample failed or was not finite, the coefficient tail
#: above ``max_bound``, a test point outside the bound (or with another verdict).
TILE_REASONS = ("OK", "SAMPLE_FAILED", "NOT_RESOLVED", "TEST_FAILED")

# the direct verdict's uncertainty of A1, A2 varies between a tile's samples (its maximum sits
# on the tile's edges, where samples are; measured ratio 1.00 on the two-rotor plane): twice
# the samples' maximum is taken for the tile
_UNCERTAINTY_FACTOR = 2.0
# the rounding level of A1, A2 from a monodromy matrix, relative to their size (and to 1):
# two evaluations of one point in different batches differ by a few 1e-15 for A of order 1
_ROUNDING = 1e-12
# the Dataset's variables that the interpolants give at the surrogate points
_INTERPOLATED = ("A1", "A2", "margin_krein", "margin_plus_one", "margin_minus_one")
# points per batched evaluation of the interpolants (memory, not results)
_BATCH_POINTS = 1 << 20


def run_surrogate(
    chart: Chart,
    *,
    tile: int = 128,
    degree: int = 16,
    tests: int = 16,
    safety: float = 2.0,
    max_bound: float = 1e-6,
    max_depth: int = 3,
    seed: int = 0,
):
    """A reciprocal model's chart from tensor Chebyshev interpolants of A1, A2 per tile.

    Parameters
    ----------
    chart : Chart
        A chart of a reciprocal model (Lyapunov's (3.8) is its verdict).
    tile : int
        Grid cells per tile side at the first level (the axes are cut into
        ``round((n - 1) / tile)`` near-equal pieces).
    degree : int
        Polynomial degree per axis: ``(degree + 1)^2`` samples per tile.
    tests : int
        Grid points per tile evaluated directly to check the error bound.
    safety : float
        Factor on the coefficient tail in the error estimate.
    max_bound : float
        Largest error estimate (of A1 or A2) with which a tile counts as resolved.
    max_depth : int
        How often a tile may be halved (across one direction or both).
    seed : int
        Seed of the test points' choice.

    Returns
    -------
    xarray.Dataset
        The variables of :func:`~gyrodyn.sweep.chart.run_chart`'s Dataset; at the surrogate
        points ``A1``, ``A2`` and the three margins are the interpolants', and
        ``boundary_distance``, ``max_abs_rho``, ``log_max_abs_rho``, ``growth_rate``,
        ``general_verdict``, ``status`` and ``error_estimate`` are left out (NaN or -2), as
        at the inferred points of :func:`~gyrodyn.sweep.adaptive.run_adaptive`. Added per
        point: ``surrogate`` (1: the verdict is the interpolant's, 0: evaluated),
        ``evaluated`` (its complement) and ``surrogate_tile`` (the index along ``tile`` of
        the tile whose interpolant gave the verdict, -1 where evaluated). Per tile (dimension
        ``tile``, every level's tiles): grid bounds ``tile_x0 .. tile_y1``, ``tile_level``,
        ``tile_status`` (:data:`TILE_STATUSES`), ``tile_reason`` (:data:`TILE_REASONS`), the
        error bounds ``bound_A1``, ``bound_A2``, the largest errors found at its test points
        ``test_error_A1``, ``test_error_A2``, and the direct evaluation's ``uncertainty``
        taken for it. Attributes: ``chart_mode``, ``evaluated_points``, ``sampled_points``
        (off-grid Chebyshev samples), ``monodromies`` (their sum), ``surrogate_points``,
        ``guarantee``.

    Raises
    ------
    InputError
        For a model that is not reciprocal (its verdict is not a function of A1, A2), and for
        parameters out of range.

    Notes
    -----
    On a tile ``[x_0, x_1] x [y_0, y_1]`` (grid indices) the samples are at
    ``x = (x_0 + x_1)/2 + (x_1 - x_0)/2 cos(pi k / n)``, k = 0..n (likewise y), and the
    interpolant is ``p(s, t) = sum_{i, j <= n} c_ij T_i(t) T_j(s)`` in the tile's coordinates
    ``s, t`` in [-1, 1]. For f analytic in the Bernstein ellipse E_rho, bounded by M there,
    the Chebyshev coefficients obey ``|a_k| <= 2 M rho^-k``, and aliasing bounds the error of
    the interpolant by the series' tail, ``||f - p_n|| <= 2 sum_{k > n} |a_k|`` (Trefethen,
    *Approximation Theory and Approximation Practice*, SIAM 2013, ch. 4 and Thms. 8.1, 8.2;
    in two variables the tail is every ``a_ij`` with ``max(i, j) > n``, at most the rows
    ``i > n`` and the columns ``j > n``). With geometric decay ``|a_k| ~ |a_n| q^(k-n)`` along
    a direction, its part of the tail is at most its last two rows (columns) ``n - 1, n`` once
    these sum to no more than half the two before them (``q^2 <= 1/2``): the estimate is
    ``safety`` times the last two rows and columns, plus the rounding level of the samples,
    and a tile whose coefficients decay more slowly (above the rounding level) is not
    resolved. That is an estimate under a model of the decay, which the test points check.

    **Guarantee.** Let ``e1, e2`` be a tile's bounds and ``u`` the direct evaluation's
    uncertainty of A1, A2 (the tolerance of :func:`classify_reciprocal` in
    :func:`~gyrodyn.stability.lyapunov.invariants_uncertainty`, ``12 err max(||M||_max, 1)^2``; for the
    tile twice its largest value at the samples). A point is given the interpolant's verdict
    only where :func:`sign_safe` holds with ``r1 = e1 + u``, ``r2 = e2 + u``: no margin of (3.8)
    changes sign in the box ``|dA1| <= r1, |dA2| <= r2``. The verdict of (3.8) is constant on
    every connected set on which no margin vanishes, so *if the direct invariants at the point
    lie within (e1, e2) of the interpolant and its uncertainty is at most u, the surrogate
    verdict is the direct one* (and never UNDECIDED: a point the direct evaluation would
    leave undecided is not claimed). The premise is checked at ``tests`` points per tile,
    not proved between them; a failed integration between samples (``status`` not OK) is
    not detected.

    The work is array operations over all the tiles of a level at once (samples as one
    batched Floquet problem, coefficients and test points as stacked products) and over all
    accepted tiles of one shape at once (their grids); the loops run over levels and tile
    shapes, a handful of each.
    """
    if not chart.reciprocal:
        raise InputError(
            "model",
            f"{chart.model.title} is not reciprocal: its verdict is not a function of Lyapunov's "
            "A1, A2",
            "a reciprocal (Hamiltonian 4x4) model",
            "Use run_chart (every point) or run_adaptive (boundary-first) for it",
        )
    _check_int("tile", tile, 2, "at least 2 grid cells")
    _check_int("degree", degree, 4, "4 or more")
    _check_int("tests", tests, 1, "at least 1 test point per tile")
    _check_int("max_depth", max_depth, 0, "0 or more")
    for name, value in (("safety", safety), ("max_bound", max_bound)):
        if not (np.isfinite(value) and value > 0):
            raise InputError(name, f"got {value!r}", "a finite number > 0")

    ny, nx = chart.shape
    n = degree
    flat = {
        k: np.full(ny * nx, np.nan if t == np.float64 else -2, dtype=t) for k, t in FIELDS.items()
    }
    done = np.zeros(ny * nx, dtype=bool)

    def evaluate(idx: np.ndarray) -> None:
        """Evaluate the grid points of the flat indices not yet evaluated, chunk by chunk."""
        idx = np.unique(idx)
        idx = idx[~done[idx]]
        for a in range(0, idx.size, chart.chunk_size):
            part = idx[a : a + chart.chunk_size]
            res = evaluate_points(chart, part)
            for k in FIELDS:
                flat[k][part] = res[k]
        done[idx] = True

    nodes = np.cos(np.pi * np.arange(n + 1) / n)  # Chebyshev points of the second kind
    to_coef = np.linalg.inv(chebyshev.chebvander(nodes, n))  # values at nodes -> coefficients
    rng = np.random.default_rng(seed)

    bx, by = _cuts(nx - 1, tile), _cuts(ny - 1, tile)
    gx0, gy0 = np.meshgrid(bx[:-1], by[:-1])
    gx1, gy1 = np.meshgrid(bx[1:], by[1:])
    level_tiles = np.stack([gx0.ravel(), gx1.ravel(), gy0.ravel(), gy1.ravel()], axis=1)
    table: list[dict[str, np.ndarray]] = []
    accepted: list[tuple[np.ndarray, ...]] = []  # per level: tiles, c1, c2, r1, r2, ids
    n_sampled = 0
    first = 0  # index of the level's first tile in the table
    for level in range(max_depth + 1):
        if level_tiles.size == 0:
            break
        x0, x1, y0, y1 = level_tiles.T
        m = x0.size
        # the samples of every tile of the level: one batched Floquet problem
        px = _node_values(chart.x.values, x0, x1, nodes)  # (m, n + 1)
        py = _node_values(chart.y.values, y0, y1, nodes)
        sx = np.broadcast_to(px[:, None, :], (m, n + 1, n + 1)).ravel()
        sy = np.broadcast_to(py[:, :, None], (m, n + 1, n + 1)).ravel()
        A1s, A2s, us, oks = _sample(chart, sx, sy)
        n_sampled += sx.size
        shape3 = (m, n + 1, n + 1)  # [tile, y node, x node]
        ok = oks.reshape(shape3).all(axis=(1, 2))
        c1 = to_coef @ np.where(ok[:, None, None], A1s.reshape(shape3), 0.0) @ to_coef.T
        c2 = to_coef @ np.where(ok[:, None, None], A2s.reshape(shape3), 0.0) @ to_coef.T
        e1, short1 = _tail_bound(c1, safety, max_bound)
        e2, short2 = _tail_bound(c2, safety, max_bound)
        short = short1 | short2  # (tile, direction y / x): not resolved along it
        u = _UNCERTAINTY_FACTOR * np.max(us.reshape(m, -1), axis=1)
        resolved = ok & ~short.any(axis=1) & (e1 <= max_bound) & (e2 <= max_bound)

        # test points of the resolved tiles, drawn uniformly from each tile's grid points
        tx = x0[:, None] + rng.integers(0, x1 - x0 + 1, size=(tests, m)).T
        ty = y0[:, None] + rng.integers(0, y1 - y0 + 1, size=(tests, m)).T
        tidx = ty * nx + tx  # (m, tests)
        evaluate(tidx[resolved].ravel())
        s = (2.0 * (tx - x0[:, None]) - (x1 - x0)[:, None]) / (x1 - x0)[:, None]
        t = (2.0 * (ty - y0[:, None]) - (y1 - y0)[:, None]) / (y1 - y0)[:, None]
        i1, i2 = _interpolate(c1, s, t), _interpolate(c2, s, t)
        d1, d2 = flat["A1"][tidx], flat["A2"][tidx]
        with np.errstate(invalid="ignore"):
            err1 = np.abs(i1 - d1)
            err2 = np.abs(i2 - d2)
            within = (err1 <= e1[:, None]) & (err2 <= e2[:, None])  # NaN (failed): False
        claim = sign_safe(i1, i2, (e1 + u)[:, None], (e2 + u)[:, None])
        agree = ~claim | (classify_reciprocal(i1, i2) == flat["verdict"][tidx])
        passed = resolved & np.all(within & agree, axis=1)

        # halve a tile across the directions its coefficients do not resolve (both where a
        # sample or a test point failed), while it has 2 cells there, and only while the
        # children's samples cost less than half the tile's points
        across = np.where((resolved | ~short.any(axis=1))[:, None], True, short)
        across &= np.stack([y1 - y0 >= 2, x1 - x0 >= 2], axis=1)
        children = 2 ** across.sum(axis=1)
        cheaper = children * ((n + 1) ** 2 + tests) < (x1 - x0 + 1) * (y1 - y0 + 1) / 2
        split = ~passed & across.any(axis=1) & cheaper & (level < max_depth)
        status = np.where(passed, 0, np.where(split, 1, 2))
        reason = np.where(~ok, 1, np.where(~resolved, 2, np.where(~passed, 3, 0)))
        with np.errstate(invalid="ignore"):
            test_max1 = np.where(resolved, np.max(err1, axis=1), np.nan)
            test_max2 = np.where(resolved, np.max(err2, axis=1), np.nan)
        table.append({
            "tile_x0": x0, "tile_x1": x1, "tile_y0": y0, "tile_y1": y1,
            "tile_level": np.full(m, level), "tile_status": status, "tile_reason": reason,
            "bound_A1": np.where(ok, e1, np.nan), "bound_A2": np.where(ok, e2, np.nan),
            "test_error_A1": test_max1, "test_error_A2": test_max2,
            "uncertainty": np.where(ok, u, np.nan),
        })  # fmt: skip
        good = np.flatnonzero(passed)
        if good.size:
            r1, r2 = e1[good] + u[good], e2[good] + u[good]
            accepted.append((level_tiles[good], c1[good], c2[good], r1, r2, first + good))
        first += m
        level_tiles = _children(level_tiles[split], across[split])

    # the accepted tiles' grids, one stacked product per tile shape; a tile owns its grid
    # points but those of its right and top edges, which belong to the next tile (the plane's
    # own last column and row excepted): the final tiles partition the grid
    surrogate = np.zeros(ny * nx, dtype=bool)
    owner = np.full(ny * nx, -1, dtype=np.int32)
    values = {k: np.full(ny * nx, np.nan) for k in _INTERPOLATED}
    for tiles, c1, c2, r1, r2, ids in accepted:
        widths = tiles[:, 1] - tiles[:, 0]
        heights = tiles[:, 3] - tiles[:, 2]
        for w, h in set(zip(widths.tolist(), heights.tolist(), strict=True)):
            sel = np.flatnonzero((widths == w) & (heights == h))
            tx_ = chebyshev.chebvander(np.linspace(-1.0, 1.0, w + 1), n)  # (w + 1, n + 1)
            ty_ = chebyshev.chebvander(np.linspace(-1.0, 1.0, h + 1), n)
            lx, ly = np.arange(w + 1), np.arange(h + 1)
            local = ly[:, None] * nx + lx[None, :]
            step = max(1, _BATCH_POINTS // local.size)
            for a in range(0, sel.size, step):
                part = sel[a : a + step]
                x0, x1, y0, y1 = tiles[part].T
                own = ((lx < w) | (x1 == nx - 1)[:, None])[:, None, :] & (
                    (ly < h) | (y1 == ny - 1)[:, None]
                )[:, :, None]
                idx = (y0 * nx + x0)[:, None, None] + local  # (tiles, h + 1, w + 1)
                v1 = ty_ @ c1[part] @ tx_.T
                v2 = ty_ @ c2[part] @ tx_.T
                safe, margins = _safe_margins(v1, v2, r1[part, None, None], r2[part, None, None])
                take = safe & own & ~done[idx]
                pts = idx[take]
                for k, v in zip(_INTERPOLATED, (v1, v2, *margins), strict=True):
                    values[k][pts] = v[take]
                owner[pts] = np.broadcast_to(ids[part, None, None], idx.shape)[take]
                surrogate[pts] = True
    evaluate(np.flatnonzero(~surrogate & ~done))

    # the Dataset: boundary fields from _dataset at the evaluated points (A1, A2 are NaN at the
    # surrogate points there); the interpolants' A1, A2 and margins then fill the surrogate
    # points, whose boundary_distance (a cubic solve per point) is left out
    ds = _dataset(chart, {k: v.reshape(ny, nx) for k, v in flat.items()})
    verdict = ds["verdict"].values.copy().reshape(-1)
    verdict[surrogate] = classify_reciprocal(values["A1"][surrogate], values["A2"][surrogate])
    ds["verdict"] = (ds["verdict"].dims, verdict.reshape(ny, nx), ds["verdict"].attrs)
    for k in _INTERPOLATED:
        field = np.where(surrogate, values[k], ds[k].values.reshape(-1))
        ds[k] = (ds[k].dims, field.reshape(ny, nx), ds[k].attrs)
    dims = ("y", "x")
    marks = {
        "surrogate": (surrogate, "1: verdict of the Chebyshev interpolant, 0: evaluated"),
        "evaluated": (~surrogate, "1: evaluated, 0: inferred"),
        "surrogate_tile": (owner, "tile whose interpolant gave the verdict (-1: evaluated)"),
    }
    for name, (mark, long_name) in marks.items():
        dtype = np.int32 if name == "surrogate_tile" else np.int8
        ds[name] = (dims, mark.reshape(ny, nx).astype(dtype), {"long_name": long_name})
    columns = {k: np.concatenate([row[k] for row in table]) for k in table[0]}
    meta = {
        "tile_x0": "first grid column (x index)", "tile_x1": "last grid column",
        "tile_y0": "first grid row (y index)", "tile_y1": "last grid row",
        "tile_level": "times halved",
        "bound_A1": "interpolation error bound of A1 (coefficient tail)",
        "bound_A2": "interpolation error bound of A2 (coefficient tail)",
        "test_error_A1": "largest |A1 interpolated - A1 evaluated| at the test points",
        "test_error_A2": "largest |A2 interpolated - A2 evaluated| at the test points",
        "uncertainty": "direct evaluation's uncertainty of A1, A2 taken for the tile",
    }  # fmt: skip
    for k, v in columns.items():
        attrs = {"long_name": meta.get(k, k), "units": "1"}
        if k == "tile_status":
            attrs = {"long_name": "what became of the tile",
                     "flag_values": list(range(len(TILE_STATUSES))),
                     "flag_meanings": " ".join(TILE_STATUSES)}  # fmt: skip
        elif k == "tile_reason":
            attrs = {"long_name": "why",
                     "flag_values": list(range(len(TILE_REASONS))),
                     "flag_meanings": " ".join(TILE_REASONS)}  # fmt: skip
        dtype = np.int8 if k in ("tile_status", "tile_reason", "tile_level") else v.dtype
        ds[k] = (("tile",), v.astype(dtype), attrs)
    n_eval = int(done.sum())
    ds.attrs.update({
        "chart_mode": (f"Chebyshev surrogate, tile={tile}, degree={degree}, tests={tests}, "
                       f"safety={safety}, max_bound={max_bound}, max_depth={max_depth}, "
                       f"seed={seed}"),
        "evaluated_points": n_eval,
        "sampled_points": int(n_sampled),
        "monodromies": int(n_eval + n_sampled),
        "surrogate_points": int(surrogate.sum()),
        "guarantee": ("a surrogate verdict equals the direct one wherever its tile's error "
                      "bounds (bound_A1, bound_A2) and uncertainty hold at the point; the bounds "
                      "are estimated from the Chebyshev coefficient tail and checked at the "
                      "tile's test points, not proved between them"),
    })  # fmt: skip
    return ds


def sign_safe(A1, A2, r1, r2) -> np.ndarray:
    """Where none of the three margins of (3.8) can vanish in ``|dA1| <= r1, |dA2| <= r2``.

    With ``kappa = A1^2 - 4 (A2 - 2)``, ``pi_+- = A2 + 2 +- 2 A1``
    (:func:`~gyrodyn.stability.lyapunov.boundary_margins`)::

        |d kappa| <= 2 |A1| r1 + r1^2 + 4 r2,   |d pi_+-| <= r2 + 2 r1,

    exactly, so the test is ``|kappa| > 2 |A1| r1 + r1^2 + 4 r2`` and ``|pi_+-| > r2 + 2 r1``.
    The verdict of :func:`~gyrodyn.stability.lyapunov.classify_reciprocal` (the kind of
    instability included) depends only on which connected piece of the (A1, A2) plane, cut
    by the three zero sets, holds the point; where this holds the box lies in one piece, so
    every point of it has the centre's verdict, and so has, not UNDECIDED, every point of it
    classified with a tolerance box that stays inside. NaN gives False.
    """
    return _safe_margins(A1, A2, r1, r2)[0]


def _safe_margins(A1, A2, r1, r2):
    """:func:`sign_safe` and the three margins it tested."""
    A1, A2 = np.asarray(A1, dtype=float), np.asarray(A2, dtype=float)
    kappa, plus, minus = boundary_margins(A1, A2)
    line = r2 + 2 * r1
    with np.errstate(invalid="ignore"):
        safe = (
            (np.abs(kappa) > 2 * np.abs(A1) * r1 + r1 * r1 + 4 * r2)
            & (np.abs(plus) > line)
            & (np.abs(minus) > line)
        )
    return safe, (kappa, plus, minus)


def _tail_bound(c: np.ndarray, safety: float, max_bound: float):
    """The error estimate of each tile from its coefficients ``c[tile, i (y), j (x)]``, and
    along which directions (y, x) the tail does not resolve it.

    ``||f - p|| <= 2 sum_{max(i, j) > n} |a_ij| <= 2 (sum_{i > n} + sum_{j > n}) |a_ij|``;
    with geometric decay ``q`` along a direction its part beyond n is at most its last two
    rows (columns) ``n - 1, n`` once they sum to no more than half the two before them
    (``q^2 <= 1/2``; pairs of rows, since A1, A2 may decay in steps of two). The estimate is
    ``safety`` times the last two rows and columns plus :data:`_ROUNDING` of the largest
    coefficient (and of 1): below that the samples' rounding decides, the coefficients stop
    decaying, and every direct value, test points included, carries that much noise. A
    direction is not resolved where its tail is above the rounding level and decays more
    slowly, or where it alone would spend more than half of ``max_bound``.
    """
    n = c.shape[-1] - 1
    size = np.abs(c)
    floor = _ROUNDING * np.maximum(np.max(size, axis=(1, 2)), 1.0)
    short, total = [], floor.copy()
    for axis in (1, 2):  # rows (y), then columns (x)
        line = np.sum(size, axis=3 - axis)  # (tile, degree along this direction)
        last = line[:, n - 1] + line[:, n]
        previous = line[:, n - 3] + line[:, n - 2]
        fast = (last <= previous / 2) | (last <= floor)
        short.append(~fast | (safety * last > max_bound / 2))
        total += safety * last
    return total, np.stack(short, axis=1)


def _check_int(name: str, value, lowest: int, allowed: str) -> None:
    if not isinstance(value, int | np.integer) or isinstance(value, bool) or value < lowest:
        raise InputError(name, f"got {value!r}", allowed)


def _cuts(cells: int, tile: int) -> np.ndarray:
    """Grid indices cutting ``cells`` cells into ``round(cells / tile)`` near-equal pieces."""
    k = max(1, round(cells / tile))
    return np.round(np.linspace(0, cells, k + 1)).astype(np.int64)


def _node_values(values: np.ndarray, i0: np.ndarray, i1: np.ndarray, nodes: np.ndarray):
    """The axis values (SI) at the Chebyshev nodes of the index intervals ``[i0, i1]``."""
    where = (i0 + i1)[:, None] / 2 + (i1 - i0)[:, None] / 2 * nodes[None, :]
    return np.interp(where, np.arange(values.size), values)  # the axis is equally spaced


def _sample(chart: Chart, xs: np.ndarray, ys: np.ndarray):
    """A1, A2, the verdict's uncertainty of them and success at off-grid points, in chunks."""
    A1, A2, u = (np.empty(xs.size) for _ in range(3))
    ok = np.empty(xs.size, dtype=bool)
    for a in range(0, xs.size, chart.chunk_size):
        b = min(a + chart.chunk_size, xs.size)
        p = chart.parameters(xs[a:b], ys[a:b])
        with warnings.catch_warnings():
            # tuning and mu warnings are per chart, reported once by the caller
            warnings.simplefilter("ignore", GyrodynWarning)
            sol = solve_floquet(chart.model.system(p, **chart.choices), rtol=chart.rtol)
        res = sol.monodromy
        M = res.matrix
        scaled = np.zeros(b - a, bool) if res.log_scale is None else res.log_scale > 0
        good = (res.status == MonodromyStatus.OK.code) & ~scaled
        A1[a:b], A2[a:b] = np.broadcast_to(sol.A1, (b - a,)), np.broadcast_to(sol.A2, (b - a,))
        good &= np.isfinite(A1[a:b]) & np.isfinite(A2[a:b])
        # the tolerance solve_floquet gives classify_reciprocal
        u[a:b] = np.broadcast_to(invariants_uncertainty(M, res.error_estimate), (b - a,))
        ok[a:b] = good
    return A1, A2, u, ok


def _interpolate(c: np.ndarray, s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``sum_ij c[k, i, j] T_i(t[k, p]) T_j(s[k, p])`` per tile k and point p."""
    Vs, Vt = chebyshev.chebvander(s, c.shape[-1] - 1), chebyshev.chebvander(t, c.shape[-2] - 1)
    return np.einsum("kpi,kij,kpj->kp", Vt, c, Vs)


def _children(tiles: np.ndarray, across: np.ndarray) -> np.ndarray:
    """The halves or quarters of each tile ``(x0, x1, y0, y1)``: halved across y and/or x
    where ``across[:, 0]`` and/or ``across[:, 1]`` hold; the pieces share their middle lines."""
    out = []
    for cut_y, cut_x in ((True, True), (True, False), (False, True)):
        sel = (across[:, 0] == cut_y) & (across[:, 1] == cut_x)
        x0, x1, y0, y1 = tiles[sel].T
        xs = [(x0, (x0 + x1) // 2), ((x0 + x1) // 2, x1)] if cut_x else [(x0, x1)]
        ys = [(y0, (y0 + y1) // 2), ((y0 + y1) // 2, y1)] if cut_y else [(y0, y1)]
        out += [np.stack([a, b, c, d], axis=1) for c, d in ys for a, b in xs]
    return np.concatenate(out) if out else tiles.reshape(0, 4)
