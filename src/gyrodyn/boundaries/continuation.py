"""Pseudo-arclength continuation of boundary curves ``g(u, v) = 0``, all curves in lockstep.

Every curve advances at once: each iteration is one batched Floquet problem of all the
curves' predictor, corrector or gradient points (Allgower & Georg, *Introduction to
Numerical Continuation Methods*, 1990, ch. 2, 6; Keller 1977 for the arclength form).

Per step of a curve at the point z with unit tangent t (``t`` perpendicular to grad g):

1. Predictor ``z_p = z + h t``.
2. Corrector: Newton's method on ``g(z) = 0, t . (z - z_p) = 0`` with the chord Jacobian
   ``[grad g(z); t]``, i.e. ``z <- z - g(z) grad g / |grad g|^2`` on the line through z_p.
3. Acceptance: the corrector converged (``|g| <= tol`` within a few iterations, a move of at
   most ``h / 2``); the new tangent turns by less than ``max_turn`` (curvature control); and
   the new gradient points the same way as the old one (``cos > 0.9``): two boundaries of a
   thin tongue are parallel with opposite gradients, so a jump from one to the other is seen
   and refused. A refused step halves h; an easy one grows it by 1.5, up to ``max_step``.
4. Ends: leaving the unit square (the crossing is corrected onto the edge), a position error
   ``4 err(g) / |grad g|`` above ``max_error`` (near a tip), the step falling below ``min_step`` (a tip where two curves meet, a cusp or a crossing: the gradient
   vanishes), returning to the start (a closed curve), meeting another seed of the same
   curve (its own continuation covers the rest), or ``max_points``.

Gradients are central differences of the boundary functions (four points per accepted
step, in the same batch as the other curves' work); their error ``O(delta^2)`` only slows
the corrector, never the accuracy of the points, which is the corrector's ``|g| <= tol``.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from gyrodyn.boundaries.problem import BoundaryProblem

__all__ = ["CurveEnd", "HalfCurve", "continue_curves"]


class CurveEnd(enum.Enum):
    """Why a traced curve stops; the value is the message."""

    EDGE = "leaves the plane's rectangle"
    SINGULAR = "the step collapsed: a tip, cusp or crossing (the gradient vanishes)"
    UNRESOLVED = (
        "approaches a tip: the zero is no longer resolved to the accuracy asked (two "
        "boundaries closer than the precision tells apart)"
    )
    CLOSED = "closed: returned to its start"
    TIP = (
        "ends at its tongue's tip, the predicted resonance (closed there by a straight "
        "stretch where the two boundaries are closer than their accuracy)"
    )
    JOINED = "joins the curve traced from another seed"
    MAX_POINTS = "stopped at the most points per curve"
    FAILED = "the monodromy failed to integrate here"


@dataclass
class HalfCurve:
    """One direction of continuation from a seed."""

    seed: int
    side: int  # +1 along the seed's tangent, -1 against it
    kind: int
    points: list = field(default_factory=list)  # (u, v) corrected points, the seed first
    accuracy: list = field(default_factory=list)  # per point: |g| tolerance / |grad g|
    end: CurveEnd | None = None
    joined: tuple[int, int] | None = None  # (seed, side) where it continues


def _gradients(problem: BoundaryProblem, z: NDArray, kinds: NDArray, delta: float):
    """Central-difference gradients of g_kind at the points z (m, 2); also returns g, err."""
    m = z.shape[0]
    offs = np.array([[0, 0], [delta, 0], [-delta, 0], [0, delta], [0, -delta]])
    # the stencil stays in the plane (parameters outside it may be invalid)
    zs = np.clip(z, delta, 1 - delta)
    pts = (zs[None, :, :] + offs[:, None, :]).reshape(-1, 2)
    pts[:m] = z
    ev = problem.evaluate(pts[:, 0], pts[:, 1])
    g = ev.values[np.arange(5 * m), np.tile(kinds, 5)].reshape(5, m)
    e = ev.error[np.arange(m), kinds]
    grad = np.stack([(g[1] - g[2]) / (2 * delta), (g[3] - g[4]) / (2 * delta)], axis=-1)
    return g[0], grad, e


def _inside(z: NDArray, eps: float = 1e-12) -> NDArray:
    return np.all((z >= -eps) & (z <= 1 + eps), axis=-1)


def continue_curves(
    problem: BoundaryProblem,
    seeds: NDArray,
    kinds: NDArray,
    *,
    max_step: float = 0.02,
    min_step: float = 1e-7,
    first_step: float = 0.005,
    max_turn: float = 0.12,
    max_points: int = 4000,
    delta: float = 1e-6,
    corrector_iterations: int = 8,
    max_error: float = 1e-6,
) -> list[HalfCurve]:
    """Trace both directions of the curve through every seed, all in lockstep.

    Parameters
    ----------
    problem : BoundaryProblem
    seeds : ndarray, shape (m, 2)
        Points (u, v) on the curves (zeros of their functions to the scan's accuracy).
    kinds : ndarray of int, shape (m,)
        Index of each seed's boundary function in ``problem.kinds``.
    max_error : float
        Largest position error of a point (scaled units): ``4 err(g) / |grad g|``, the
        corrector's tolerance over the slope. Near a tip the slope vanishes with the
        tongue's width and the curve ends there (:attr:`CurveEnd.UNRESOLVED`).

    Returns
    -------
    list of HalfCurve
        Two per seed (sides +1 and -1); a half that another seed's continuation covers
        ends :attr:`CurveEnd.JOINED` with its points replaced by that covering path.
    """
    seeds = np.asarray(seeds, dtype=float).reshape(-1, 2)
    kinds = np.asarray(kinds, dtype=int)
    m = seeds.shape[0]
    g0, grad0, e0 = _gradients(problem, seeds, kinds, delta)
    acc0 = 4 * e0 / np.linalg.norm(grad0, axis=-1)
    tan0 = np.stack([-grad0[:, 1], grad0[:, 0]], axis=-1)
    tan0 /= np.linalg.norm(tan0, axis=-1, keepdims=True)
    gdir0 = grad0 / np.linalg.norm(grad0, axis=-1, keepdims=True)

    halves: list[HalfCurve] = []
    for s in range(m):
        for side in (1, -1):
            halves.append(HalfCurve(s, side, int(kinds[s]), [tuple(seeds[s])], [acc0[s]]))
    H = len(halves)
    z = np.repeat(seeds, 2, axis=0)
    t = np.repeat(tan0, 2, axis=0) * np.tile([1.0, -1.0], m)[:, None]
    grad = np.repeat(grad0, 2, axis=0)
    kind_h = np.repeat(kinds, 2)
    h = np.full(H, first_step)
    active = np.isfinite(np.repeat(g0, 2)) & np.all(np.isfinite(grad), axis=-1)
    for i in np.nonzero(~active)[0]:
        halves[i].end = CurveEnd.FAILED
    unresolved = active & ~(np.repeat(acc0, 2) <= max_error)  # a seed too near a tip
    for i in np.nonzero(unresolved)[0]:
        halves[i].end = CurveEnd.UNRESOLVED
    active &= ~unresolved
    travelled = np.zeros(H)

    while np.any(active):
        idx = np.nonzero(active)[0]
        zp = z[idx] + h[idx, None] * t[idx]
        out = ~_inside(zp)
        for q in np.nonzero(out)[0]:  # the predictor leaves the plane: end on its edge
            i = idx[q]
            halves[i].points.append(tuple(_to_edge(problem, z[i], zp[q], kind_h[i], grad[i])))
            halves[i].accuracy.append(halves[i].accuracy[-1])  # corrected as well as its neighbour
            halves[i].end = CurveEnd.EDGE
            active[i] = False
        idx, zp = idx[~out], zp[~out]
        if idx.size == 0:
            continue
        # the corrector moves along the old gradient's line through z_p: a 1-D zero, found
        # by the secant method from the chord slope |grad g| (superlinear, no new gradient)
        gn = grad[idx]
        norm = np.linalg.norm(gn, axis=-1)
        nhat = gn / norm[:, None]
        lam = np.zeros(idx.size)
        lam_prev = np.full(idx.size, np.nan)
        g_prev = np.full(idx.size, np.nan)
        conv = np.zeros(idx.size, dtype=bool)
        bad = np.zeros(idx.size, dtype=bool)
        iters = np.zeros(idx.size, dtype=int)
        acc = np.full(idx.size, np.nan)
        for _ in range(corrector_iterations):
            work = np.nonzero(~conv & ~bad)[0]
            if work.size == 0:
                break
            zw = np.clip(zp[work] - lam[work, None] * nhat[work], 0.0, 1.0)
            ev = problem.evaluate(zw[:, 0], zw[:, 1])
            gv = ev.values[np.arange(work.size), kind_h[idx[work]]]
            tol = 4 * ev.error[np.arange(work.size), kind_h[idx[work]]]
            iters[work] += 1
            bad[work[~np.isfinite(gv)]] = True
            done = np.abs(gv) <= tol
            conv[work[done]] = True
            acc[work] = tol / norm[work]
            with np.errstate(all="ignore"):
                secant = (gv - g_prev[work]) / (lam[work] - lam_prev[work])
            slope = np.where(np.isfinite(secant) & (secant != 0), -secant, norm[work])
            # g decreases along +lam at rate |grad g|: lam_new = lam + g / slope
            lam_new = lam[work] + gv / slope
            g_prev[work] = gv
            lam_prev[work] = lam[work]
            lam[work] = np.where(done, lam[work], lam_new)
        zc = np.clip(zp - lam[:, None] * nhat, 0.0, 1.0)
        zc[bad] = np.nan
        moved = np.linalg.norm(zc - zp, axis=-1)
        ok = conv & np.all(np.isfinite(zc), axis=-1) & (moved <= 0.5 * h[idx])
        # gradients at the candidate points (only those the corrector accepted)
        cand = idx[ok]
        if cand.size:
            gz, gr, ez = _gradients(problem, zc[ok], kind_h[cand], delta)
            acc_new = 4 * ez / np.linalg.norm(gr, axis=-1)
            tn = np.stack([-gr[:, 1], gr[:, 0]], axis=-1)
            tn /= np.linalg.norm(tn, axis=-1, keepdims=True)
            flip = np.sum(tn * t[cand], axis=-1) < 0
            tn[flip] *= -1
            cos_turn = np.clip(np.sum(tn * t[cand], axis=-1), -1, 1)
            gdir_old = grad[cand] / np.linalg.norm(grad[cand], axis=-1, keepdims=True)
            gdir_new = gr / np.linalg.norm(gr, axis=-1, keepdims=True)
            same_branch = np.sum(gdir_old * gdir_new, axis=-1) > 0.9
            good = np.isfinite(gz) & (np.arccos(cos_turn) <= max_turn) & same_branch
        else:
            good = np.zeros(0, dtype=bool)
        accept = np.zeros(idx.size, dtype=bool)
        accept[np.nonzero(ok)[0][good]] = True

        # refused steps: halve; collapse ends the curve
        for q in np.nonzero(~accept)[0]:
            i = idx[q]
            h[i] *= 0.5
            if h[i] < min_step:
                halves[i].end = CurveEnd.SINGULAR
                active[i] = False
        if not np.any(accept):
            continue
        acc_local = np.nonzero(ok)[0][good]  # positions in idx
        acc_cand = np.nonzero(good)[0]  # positions in cand
        for q, c in zip(acc_local, acc_cand, strict=True):
            i = idx[q]
            znew = zc[q]
            if not acc_new[c] <= max_error:  # a tip: two zeros too close to tell apart
                halves[i].end = CurveEnd.UNRESOLVED
                active[i] = False
                continue
            if not _inside(znew[None])[0]:
                zedge = _to_edge(problem, z[i], znew, kind_h[i], grad[i])
                halves[i].points.append(tuple(zedge))
                halves[i].accuracy.append(acc_new[c])
                halves[i].end = CurveEnd.EDGE
                active[i] = False
                continue
            halves[i].points.append(tuple(znew))
            halves[i].accuracy.append(acc_new[c])
            travelled[i] += np.linalg.norm(znew - z[i])
            # closed: back at its seed, after going around
            seed_pt = seeds[halves[i].seed]
            if travelled[i] > 4 * max_step and np.linalg.norm(znew - seed_pt) < h[i]:
                halves[i].points.append(tuple(seed_pt))
                halves[i].accuracy.append(acc0[halves[i].seed])
                halves[i].end = CurveEnd.CLOSED
                active[i] = False
                continue
            z[i], t[i], grad[i] = znew, tn[c], gr[c]
            cos_t = np.clip(np.sum(tn[c] * t[i]), -1, 1)
            if iters[q] <= 3 and np.arccos(cos_t) < max_turn / 3:
                h[i] = min(1.5 * h[i], max_step)
            elif iters[q] >= 6:
                h[i] *= 0.7
            if len(halves[i].points) >= max_points:
                halves[i].end = CurveEnd.MAX_POINTS
                active[i] = False
        _join(halves, active, z, seeds, kinds, gdir0, tan0, grad, h)
    return halves


def _join(halves, active, z, seeds, kinds, gdir0, tan0, grad, h) -> None:
    """End the halves that reached another seed of the same curve (same kind, same
    gradient direction), and hand the seed's backward half the covering path."""
    for i in np.nonzero(active)[0]:
        hc = halves[i]
        if len(hc.points) < 2:
            continue
        a, b = np.asarray(hc.points[-2]), np.asarray(hc.points[-1])
        seg = b - a
        L2 = float(seg @ seg)
        if L2 == 0:
            continue
        cand = np.nonzero((kinds == hc.kind) & (np.arange(kinds.size) != hc.seed))[0]
        if cand.size == 0:
            continue
        P = seeds[cand]
        s = np.clip(((P - a) @ seg) / L2, 0.0, 1.0)
        d = np.linalg.norm(a + s[:, None] * seg - P, axis=-1)
        gd = grad[i] / np.linalg.norm(grad[i])
        near = (d <= max(1e-7, 0.02 * np.sqrt(L2))) & (gdir0[cand] @ gd > 0.9) & (s > 0)
        if not np.any(near):
            continue
        j = int(cand[np.nonzero(near)[0][np.argmin(s[near])]])
        direction = seg / np.sqrt(L2)
        side_j = 1 if float(tan0[j] @ direction) > 0 else -1
        hc.points[-1] = tuple(seeds[j])
        hc.end, hc.joined = CurveEnd.JOINED, (j, side_j)
        active[i] = False
        back = 2 * j + (0 if -side_j == 1 else 1)  # the half of j heading back along hc
        other = halves[back]
        if other.end is CurveEnd.JOINED and other.joined and other.joined[0] == hc.seed:
            continue  # both met at once: consistent already
        other.points = list(reversed(hc.points))
        other.accuracy = list(reversed(hc.accuracy))
        other.end, other.joined = CurveEnd.JOINED, (hc.seed, -hc.side)
        active[back] = False


def _to_edge(problem, z_in, z_out, kind, grad, iterations=8):
    """The curve's crossing of the unit square's edge between an inside and an outside
    point, corrected onto the edge by Newton's method along it (chord derivative)."""
    d = z_out - z_in
    with np.errstate(divide="ignore", invalid="ignore"):
        s_each = np.where(d > 0, (1 - z_in) / d, np.where(d < 0, -z_in / d, np.inf))
    axis = int(np.argmin(s_each))
    s = float(np.clip(s_each[axis], 0.0, 1.0))
    z = z_in + s * d
    z[axis] = 1.0 if d[axis] > 0 else 0.0
    other = 1 - axis
    slope = grad[other]
    if slope == 0:
        return z
    z = np.clip(z, 0.0, 1.0)
    for _ in range(iterations):
        ev = problem.evaluate(z[None, 0], z[None, 1])
        g, e = ev.values[0, kind], ev.error[0, kind]
        if not np.isfinite(g) or abs(g) <= 4 * e:
            break
        w = z[other] - g / slope
        if not 0 <= w <= 1:
            break
        z[other] = w
    return z
