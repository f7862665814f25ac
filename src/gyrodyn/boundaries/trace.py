"""Trace every stability boundary of a plane: problem -> :func:`trace_boundaries` -> result.

1. Scan lines (:mod:`~gyrodyn.boundaries.seeds`): every zero of every boundary function on
   the rectangle's edges and interior lines, thin tongues included.
2. Continuation (:mod:`~gyrodyn.boundaries.continuation`) from every zero, all curves in
   lockstep; halves that meet another seed are joined, so each curve is traced once.
3. Each traced point is marked as a *stability* boundary where the verdicts on its two sides
   differ (a zero of the Krein discriminant off the unit circle, or a multiplier through +1
   while another pair is already off the circle, changes the kind of instability only).
4. Tongues: on each scan line, an unstable interval between two zeros joins their curves
   into one region; every region between the curves gets an interior point (with
   certification, its verdict is proved there); each tongue is labelled by the resonance predicted at a constant-
   coefficient edge (:mod:`~gyrodyn.boundaries.resonances`) where its curves end.
5. Tips (two curves of a tongue ending together) and crossings (curves of different kinds
   meeting) are listed.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from gyrodyn.boundaries.continuation import CurveEnd, HalfCurve, continue_curves
from gyrodyn.boundaries.functions import BoundaryKind, separates_stability, stable_side
from gyrodyn.boundaries.problem import BoundaryProblem
from gyrodyn.boundaries.resonances import Resonance, constant_edges, predict_resonances
from gyrodyn.boundaries.seeds import ScanLine, Touch, default_lines, scan

__all__ = ["BoundaryCurve", "BoundarySet", "Region", "Tongue", "trace_boundaries"]


@dataclass
class BoundaryCurve:
    """One traced boundary curve.

    Attributes
    ----------
    kind : BoundaryKind
    u, v : ndarray
        Its points, scaled coordinates, in order along the curve.
    stability : ndarray of bool
        Whether the point separates stable from unstable (else a change of instability).
    ends : tuple of CurveEnd
        Why it stops at its first and last point.
    closed : bool
    accuracy : ndarray
        Per point, its position error normal to the curve (scaled units): the corrector's
        tolerance on g over ``|grad g|``.
    certified : ndarray of bool or None
        Per point, when certification ran: proved to hold a zero of the boundary function.
    enclosure : ndarray (m, 4) or None
        ``x_lo, x_hi, y_lo, y_hi`` (SI) of each certified point's box.
    """

    kind: BoundaryKind
    u: NDArray
    v: NDArray
    stability: NDArray
    ends: tuple[CurveEnd, CurveEnd]
    closed: bool = False
    accuracy: NDArray | None = None
    certified: NDArray | None = None
    enclosure: NDArray | None = None

    @property
    def size(self) -> int:
        return int(self.u.size)


@dataclass
class Tongue:
    """A connected unstable region crossing the scan lines, with the curves that bound it.

    Attributes
    ----------
    curves : list of int
        Indices into :attr:`BoundarySet.curves`.
    label : str
        The resonance that opens it (``2 w1 = 3 W``), or its kinds when none is predicted.
    resonance : Resonance or None
    crossings : list of (line, t_lo, t_hi)
        Where it crosses the scan lines (scaled coordinates).
    """

    curves: list[int]
    label: str
    resonance: Resonance | None = None
    crossings: list = field(default_factory=list)


@dataclass
class BoundarySet:
    """Every traced boundary of a plane (the result of :func:`trace_boundaries`)."""

    problem: BoundaryProblem
    curves: list[BoundaryCurve]
    tongues: list[Tongue]
    touches: list[Touch]
    resonances: list[Resonance]
    tips: list[tuple[float, float, int, int]]
    crossings: list[tuple[float, float, int, int]]
    lines: list[ScanLine]
    timings: dict[str, float]
    regions: list[Region] = field(default_factory=list)

    def to_dict(self) -> dict:
        """The JSON of ``gyrodyn boundaries --json`` (display units)."""
        from gyrodyn.boundaries.output import to_dict

        return to_dict(self)

    def to_xarray(self):
        from gyrodyn.boundaries.output import to_xarray

        return to_xarray(self)

    def plot(self, ax=None, **kwargs):
        """Draw the curves (returns (fig, ax)); see :func:`gyrodyn.plotting.boundaries`."""
        from gyrodyn.plotting.boundaries import plot_boundaries

        return plot_boundaries(self.to_xarray(), ax=ax, **kwargs)


def _walk(halves: list[HalfCurve], seed: int, side: int, seen: set):
    """Follow joined halves from a seed: (points, accuracies, end, closed)."""
    pts: list = []
    acc: list = []
    s, sd = seed, side
    while True:
        hc = halves[2 * s + (0 if sd == 1 else 1)]
        seen.add(s)
        first = 0 if not pts else 1
        pts.extend(hc.points[first:])
        acc.extend(hc.accuracy[first:])
        if hc.end is CurveEnd.JOINED and hc.joined is not None:
            s, sd = hc.joined
            if s == seed or s in seen:  # back at a seed of this walk: a closed chain
                return pts, acc, CurveEnd.CLOSED, True
            continue
        return pts, acc, hc.end or CurveEnd.MAX_POINTS, hc.end is CurveEnd.CLOSED


def _assemble(halves: list[HalfCurve], n_seeds: int, kinds) -> tuple[list, NDArray]:
    """Chains of half-curves -> curves; returns (curves as (kind, pts, ends, closed), the
    curve index of every seed)."""
    curve_of = np.full(n_seeds, -1)
    out = []
    for s in range(n_seeds):
        if curve_of[s] >= 0:
            continue
        if all(halves[2 * s + k].end is CurveEnd.UNRESOLVED for k in (0, 1)):
            continue  # a seed whose zero is not resolved (beside a tip): no curve
        seen: set = set()
        fwd, acc_f, end_f, closed = _walk(halves, s, 1, seen)
        if closed:
            pts, acc, ends = fwd, acc_f, (CurveEnd.CLOSED, CurveEnd.CLOSED)
        else:
            back, acc_b, end_b, _ = _walk(halves, s, -1, seen)
            pts = list(reversed(back))[:-1] + fwd
            acc = list(reversed(acc_b))[:-1] + acc_f
            ends = (end_b, end_f)
        for q in seen:
            if curve_of[q] < 0:
                curve_of[q] = len(out)
        out.append((kinds[s], np.asarray(pts, dtype=float), ends, closed,
                    np.asarray(acc, dtype=float)))  # fmt: skip
    return out, curve_of


def _stability_flags(problem: BoundaryProblem, curves) -> list[NDArray]:
    """Whether each traced point separates stable from unstable (one batch)."""
    if not curves:
        return []
    P = np.concatenate([c[1] for c in curves])
    ev = problem.evaluate(P[:, 0], P[:, 1])
    out, k = [], 0
    for kind, pts, *_ in curves:
        m = pts.shape[0]
        out.append(separates_stability(ev.M[k : k + m], problem.structure, kind) & ev.ok[k : k + m])
        k += m
    return out


def _find(parent, i):
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@dataclass(frozen=True)
class _Interval:
    """A stretch of a scan line between consecutive zeros (curve -1: the line's end)."""

    line: int
    t_lo: float
    t_hi: float
    below: int
    above: int
    unstable: bool


def _intervals(problem, lines, roots, curve_of) -> list[_Interval]:
    """Every scan line cut at its zeros, each stretch's verdict at its midpoint (one batch)."""
    by_line: dict[int, list[tuple[float, int]]] = {k: [] for k in range(len(lines))}
    for r_idx, r in enumerate(roots):
        if curve_of[r_idx] >= 0:
            by_line[r.line].append((r.t, int(curve_of[r_idx])))
    cuts = []
    for line, lst in by_line.items():
        lst = [(0.0, -1), *sorted(lst), (1.0, -1)]
        for (ta, ca), (tb, cb) in itertools.pairwise(lst):
            if tb - ta > 0:
                cuts.append((line, ta, tb, ca, cb))
    if not cuts:
        return []
    mids = [lines[c[0]].points(np.array([0.5 * (c[1] + c[2])])) for c in cuts]
    ev = problem.evaluate(np.concatenate([m[0] for m in mids]),
                          np.concatenate([m[1] for m in mids]))  # fmt: skip
    unstable = ~stable_side(ev.M, problem.structure) & ev.ok
    return [_Interval(*c, bool(unstable[q])) for q, c in enumerate(cuts)]


def _tongues(intervals: list[_Interval], n_curves: int) -> list[Tongue]:
    """Unstable stretches between two zeros join their curves into one region: a tongue."""
    parent = list(range(n_curves))
    crossing_of: dict[int, list] = {}
    for iv in intervals:
        if not iv.unstable or iv.below < 0 or iv.above < 0:
            continue
        ra, rb = _find(parent, iv.below), _find(parent, iv.above)
        if ra != rb:
            parent[rb] = ra
        crossing_of.setdefault(iv.below, []).append((iv.line, iv.t_lo, iv.t_hi))
    groups: dict[int, list[int]] = {}
    crosses: dict[int, list] = {}
    for c, lst in crossing_of.items():
        crosses.setdefault(_find(parent, c), []).extend(lst)
    for c in range(n_curves):
        root = _find(parent, c)
        if root in crosses:
            groups.setdefault(root, []).append(c)
    return [Tongue(sorted(g), "", None, sorted(crosses[root])) for root, g in groups.items()]


@dataclass
class Region:
    """A region between the traced curves, told apart by the curves that bound it on the
    scan lines, with one interior point (the middle of its widest stretch). Every region a
    scan line crosses is listed at least once; one that different lines see between
    different curves is listed once per such pair (each with its own point).

    Attributes
    ----------
    unstable : bool
        The float verdict at the point.
    bounded_by : list of int
        Curves that bound it (indices into :attr:`BoundarySet.curves`).
    u, v : float
        The interior point (scaled coordinates).
    certificate : object or None
        With certification: the validated verdict at the point
        (:func:`~gyrodyn.boundaries.certified.certify_interior`).
    """

    unstable: bool
    bounded_by: list[int]
    u: float
    v: float
    certificate: object = None


def _regions(lines, intervals: list[_Interval], tongues: list[Tongue]) -> list[Region]:
    tongue_of = {c: k for k, tg in enumerate(tongues) for c in tg.curves}
    best: dict[tuple, _Interval] = {}
    for iv in intervals:
        bound = frozenset(c for c in (iv.below, iv.above) if c >= 0)
        if iv.unstable and iv.below in tongue_of:
            key = ("tongue", tongue_of[iv.below])
        else:
            key = (iv.unstable, bound)
        if key not in best or iv.t_hi - iv.t_lo > best[key].t_hi - best[key].t_lo:
            best[key] = iv
    out = []
    for key, iv in best.items():
        u, v = lines[iv.line].points(np.array([0.5 * (iv.t_lo + iv.t_hi)]))
        bound = tongues[key[1]].curves if key[0] == "tongue" else sorted(key[1])
        out.append(Region(iv.unstable, list(bound), float(u[0]), float(v[0])))
    return out


def _end_rays(pts: NDArray) -> list[tuple[NDArray, NDArray]]:
    """Both ends of a polyline with their outward directions (from the last few points)."""
    if pts.shape[0] < 2:
        return [(pts[0], np.zeros(2))]
    k = min(4, pts.shape[0] - 1)
    return [(pts[0], pts[0] - pts[k]), (pts[-1], pts[-1] - pts[-1 - k])]


def _label(tongues, curves, resonances, tol: float = 0.02) -> None:
    """Each tongue gets the predicted resonance its curves run into: a curve end, continued
    straight on to the resonance's edge, lands within ``tol`` of the tip (scaled units)."""
    from gyrodyn.boundaries.resonances import EDGES

    for tg in tongues:
        best, best_d = None, tol
        for c in tg.curves:
            kind, pts = curves[c][0], curves[c][1]
            for res in resonances:
                if res.kind.label != kind.label:
                    continue
                axis, level = EDGES[res.edge]
                for p, d in _end_rays(pts):
                    if abs(p[axis] - level) < 1e-12:
                        hit = p
                    elif d[axis] != 0 and (level - p[axis]) / d[axis] > 0:
                        hit = p + d * (level - p[axis]) / d[axis]
                    else:
                        continue
                    dist = float(np.hypot(*(hit - (res.u, res.v))))
                    if dist < best_d:
                        best, best_d = res, dist
        kinds = sorted({curves[c][0].label for c in tg.curves})
        tg.resonance = best
        tg.label = best.label if best is not None else " / ".join(kinds)


def _close_to_tips(tongues, curves, tol: float = 0.02) -> list:
    """A labelled tongue's curves that end short of its tip (unresolved there) are closed
    to the tip by a straight stretch: its points carry the accuracy ``nan`` (not traced)."""
    from gyrodyn.boundaries.resonances import EDGES

    out = list(curves)
    for tg in tongues:
        res = tg.resonance
        if res is None:
            continue
        axis, level = EDGES[res.edge]
        tip = np.array([res.u, res.v])
        for c in tg.curves:
            kind, pts, ends, closed, acc = out[c]
            if closed:
                continue
            ends = list(ends)
            for which, (p, d) in enumerate(_end_rays(pts)):
                if ends[which] not in (CurveEnd.UNRESOLVED, CurveEnd.SINGULAR):
                    continue
                if d[axis] == 0 or (level - p[axis]) / d[axis] <= 0:
                    continue
                hit = p + d * (level - p[axis]) / d[axis]
                if np.hypot(*(hit - tip)) >= tol:
                    continue
                if which == 0:
                    pts, acc = np.vstack([tip, pts]), np.concatenate([[np.nan], acc])
                else:
                    pts, acc = np.vstack([pts, tip]), np.concatenate([acc, [np.nan]])
                ends[which] = CurveEnd.TIP
            out[c] = (kind, pts, tuple(ends), closed, acc)
    return out


def _tips_and_crossings(curves) -> tuple[list, list]:
    tips, crossings = [], []
    ends = []
    for i, c in enumerate(curves):
        if c[3]:
            continue
        pts = c[1]
        ends.append((i, 0, pts[0], c[2][0]))
        ends.append((i, 1, pts[-1], c[2][1]))
    for a in range(len(ends)):
        for b in range(a + 1, len(ends)):
            i, _, pa, ea = ends[a]
            j, _, pb, eb = ends[b]
            if i == j or curves[i][0] is not curves[j][0]:
                continue
            if np.hypot(*(pa - pb)) < 5e-3 and {ea, eb} & {CurveEnd.SINGULAR, CurveEnd.UNRESOLVED}:
                mid = 0.5 * (pa + pb)
                tips.append((float(mid[0]), float(mid[1]), i, j))
    for i in range(len(curves)):
        for j in range(i + 1, len(curves)):
            if curves[i][0] is curves[j][0]:
                continue
            pt = _intersection(curves[i][1], curves[j][1])
            if pt is not None:
                crossings.append((float(pt[0]), float(pt[1]), i, j))
    return tips, crossings


def _intersection(P: NDArray, Q: NDArray):
    """A crossing point of two polylines (the first found), or None."""
    if P.shape[0] < 2 or Q.shape[0] < 2:
        return None
    lo = np.maximum(P.min(0), Q.min(0))
    hi = np.minimum(P.max(0), Q.max(0))
    if np.any(lo > hi):
        return None
    a, b = P[:-1], P[1:]
    c, d = Q[:-1], Q[1:]
    r = b - a
    s = d - c
    denom = r[:, None, 0] * s[None, :, 1] - r[:, None, 1] * s[None, :, 0]
    qp = c[None, :, :] - a[:, None, :]
    with np.errstate(all="ignore"):
        t = (qp[..., 0] * s[None, :, 1] - qp[..., 1] * s[None, :, 0]) / denom
        w = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / denom
    hit = (denom != 0) & (t >= 0) & (t <= 1) & (w >= 0) & (w <= 1)
    if not np.any(hit):
        return None
    i, j = np.argwhere(hit)[0]
    return a[i] + t[i, j] * r[i]


def trace_boundaries(
    problem: BoundaryProblem,
    *,
    lines: list[ScanLine] | None = None,
    samples: int = 401,
    interior: int = 3,
    max_step: float = 0.02,
    min_step: float = 1e-5,
    max_error: float = 1e-6,
    certify: bool = False,
    progress=None,
) -> BoundarySet:
    """Every stability boundary of the problem's rectangle, traced.

    Parameters
    ----------
    problem : BoundaryProblem
    lines : list of ScanLine, optional
        Default: the edges and ``interior`` lines each way, ``samples`` points each.
    max_step, min_step : float
        Largest and smallest continuation step (scaled units).
    max_error : float
        Largest position error of a traced point (scaled units); a curve ends where its
        zero is no longer resolved so well (near a tongue's tip).
    certify : bool
        Enclose every traced point by a Krawczyk step over the validated monodromy
        (:mod:`gyrodyn.boundaries.certified`); the model must give its ball entries.
    progress : callable, optional
        ``progress(stage: str)`` as each stage starts.

    Returns
    -------
    BoundarySet
    """
    timings: dict[str, float] = {}
    lines = default_lines(samples, interior) if lines is None else lines
    t0 = time.perf_counter()
    if progress:
        progress("scan")
    roots, touches, _ = scan(problem, lines)
    timings["scan_s"] = time.perf_counter() - t0

    t1 = time.perf_counter()
    if progress:
        progress("continuation")
    kinds = problem.kinds
    seeds = np.array([[r.u, r.v] for r in roots]).reshape(-1, 2)
    seed_kinds = np.array([r.kind for r in roots], dtype=int)
    halves = continue_curves(
        problem, seeds, seed_kinds, max_step=max_step, min_step=min_step, max_error=max_error
    )
    raw, curve_of = _assemble(halves, len(roots), [kinds[k] for k in seed_kinds])
    timings["continuation_s"] = time.perf_counter() - t1

    t2 = time.perf_counter()
    intervals = _intervals(problem, lines, roots, curve_of)
    tongues = _tongues(intervals, len(raw))
    regions = _regions(lines, intervals, tongues)
    edges = constant_edges(problem)
    resonances = predict_resonances(problem, edges)
    _label(tongues, raw, resonances)
    tips, crossings = _tips_and_crossings(raw)
    raw = _close_to_tips(tongues, raw)
    flags = _stability_flags(problem, raw)
    curves = [
        BoundaryCurve(kind, pts[:, 0].copy(), pts[:, 1].copy(), flags[i], ends, closed, acc)
        for i, (kind, pts, ends, closed, acc) in enumerate(raw)
    ]
    timings["analysis_s"] = time.perf_counter() - t2
    if certify:
        t3 = time.perf_counter()
        if progress:
            progress("certification")
        from gyrodyn.boundaries.certified import certify_curves, certify_interior

        certify_curves(problem, curves)
        for region in regions:  # one validated point proves each region's verdict
            region.certificate = certify_interior(problem, region.u, region.v)
        timings["certification_s"] = time.perf_counter() - t3
    timings["total_s"] = time.perf_counter() - t0
    return BoundarySet(problem, curves, tongues, touches, resonances, tips, crossings, lines,
                       timings, regions)  # fmt: skip
