"""Seeds of the boundary curves: every zero of every boundary function on scan lines, the
tongues narrower than the lines' spacing included.

A grid sees a tongue only where a grid point falls inside it. A scan line sees more: a thin
tongue crossing it makes the boundary function of its kind dip to (or just below) zero
between two samples, a local minimum of ``s g`` (``s`` the sign of g there) that the samples
resolve even when the dip below zero does not. Every such minimum is refined (golden-section
search on the smooth function), and where it goes below the function's uncertainty the two
zeros beside it are the tongue's boundaries; where it stays within the uncertainty, the
resonance is recorded as a *touch* (a tongue too thin for the working precision, or of zero
width). Every zero is then refined by the Illinois method. All of it is batched: each
iteration is one Floquet problem of every open bracket at once.

The scan lines are the rectangle's edges and interior lines parallel to them, in the scaled
coordinates of :class:`~gyrodyn.boundaries.problem.BoundaryProblem`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.boundaries.problem import BoundaryProblem

__all__ = ["Root", "ScanLine", "Touch", "default_lines", "scan"]

_GOLD = (np.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class ScanLine:
    """A line of the unit square: ``varies`` ("u" or "v") runs over [0, 1], the other
    coordinate is ``level``."""

    varies: str
    level: float
    samples: int

    def points(self, t: NDArray) -> tuple[NDArray, NDArray]:
        t = np.asarray(t, dtype=float)
        lvl = np.full(t.shape, self.level)
        return (t, lvl) if self.varies == "u" else (lvl, t)


@dataclass(frozen=True)
class Root:
    """A zero of boundary function ``kind`` on scan line ``line`` at parameter ``t``.

    ``pair`` numbers the thin tongue whose two boundaries this root and its partner are
    (found from one refined minimum), ``None`` for a plain sign change.
    """

    line: int
    kind: int
    t: float
    u: float
    v: float
    pair: int | None = None


@dataclass(frozen=True)
class Touch:
    """A resonance where ``s g`` dips to within its uncertainty of zero but not below: a
    tongue thinner than the precision resolves, or of zero width (coexistence).

    ``depth`` is the refined minimum of ``s g`` (>= -uncertainty), ``uncertainty`` its error.
    """

    line: int
    kind: int
    t: float
    u: float
    v: float
    depth: float
    uncertainty: float


def default_lines(samples: int = 401, interior: int = 3) -> list[ScanLine]:
    """The four edges and ``interior`` equally spaced lines each way."""
    levels = np.linspace(0.0, 1.0, interior + 2)
    return [ScanLine(axis, float(lvl), samples) for axis in ("u", "v") for lvl in levels]


def _evaluate(problem: BoundaryProblem, lines: list[ScanLine], line_idx: NDArray, t: NDArray):
    u = np.empty(t.size)
    v = np.empty(t.size)
    for k in np.unique(line_idx):
        sel = line_idx == k
        u[sel], v[sel] = lines[k].points(t[sel])
    ev = problem.evaluate(u, v)
    return ev.values, ev.error, u, v


def _golden_minimum(problem, lines, line_idx, kind, sign, a, b, iterations):
    """Batched golden-section minimization of ``sign * g_kind`` on [a, b] per candidate."""
    c = b - _GOLD * (b - a)
    d = a + _GOLD * (b - a)
    vals, err, _, _ = _evaluate(problem, lines, np.concatenate([line_idx, line_idx]),
                                np.concatenate([c, d]))  # fmt: skip
    m = a.size
    rows = np.arange(m)
    fc = sign * vals[rows, kind]
    fd = sign * vals[m + rows, kind]
    for _ in range(iterations):
        left = fc < fd  # the minimum is in [a, d]: d becomes the right end
        a, b = np.where(left, a, c), np.where(left, d, b)
        c_next = np.where(left, b - _GOLD * (b - a), d)
        d_next = np.where(left, c, a + _GOLD * (b - a))
        f_new = (
            sign
            * _evaluate(problem, lines, line_idx, np.where(left, c_next, d_next))[0][rows, kind]
        )
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
        c, d = c_next, d_next
    t = np.where(fc < fd, c, d)
    vals, err, _, _ = _evaluate(problem, lines, line_idx, t)
    return t, sign * vals[rows, kind], err[rows, kind]


def _illinois(problem, lines, line_idx, kind, a, b, fa, fb, tol_t, iterations=80):
    """Batched Illinois (modified regula falsi) zeros of g_kind in brackets [a, b]."""
    rows = np.arange(a.size)
    side = np.zeros(a.size, dtype=int)
    for _ in range(iterations):
        open_ = np.abs(b - a) > tol_t
        if not np.any(open_):
            break
        with np.errstate(all="ignore"):
            x = (a * fb - b * fa) / (fb - fa)
        mid = 0.5 * (a + b)
        x = np.where(np.isfinite(x) & (x > np.minimum(a, b)) & (x < np.maximum(a, b)), x, mid)
        fx = _evaluate(problem, lines, line_idx, x)[0][rows, kind]
        exact = fx == 0
        same_a = np.sign(fx) == np.sign(fa)
        # keep the bracket; halve the stale end's value when the same end stays twice
        a_new = np.where(same_a, x, a)
        fa_new = np.where(same_a, fx, np.where(side == -1, fa / 2, fa))
        b_new = np.where(same_a, b, x)
        fb_new = np.where(same_a, np.where(side == 1, fb / 2, fb), fx)
        side = np.where(same_a, 1, -1)
        a = np.where(open_, np.where(exact, x, a_new), a)
        b = np.where(open_, np.where(exact, x, b_new), b)
        fa = np.where(open_, fa_new, fa)
        fb = np.where(open_, fb_new, fb)
    return 0.5 * (a + b)


def scan(
    problem: BoundaryProblem,
    lines: list[ScanLine] | None = None,
    *,
    min_iterations: int = 48,
) -> tuple[list[Root], list[Touch], dict]:
    """Every zero of every boundary function on the scan lines, thin tongues included.

    Returns
    -------
    roots : list of Root
        Refined to about 1e-13 of the line (scaled units).
    touches : list of Touch
    samples : dict
        ``t``, ``values`` (line, sample, kind) of the scan, for the record.
    """
    lines = default_lines() if lines is None else lines
    K = len(problem.kinds)
    ts = [np.linspace(0.0, 1.0, ln.samples) for ln in lines]
    idx = np.concatenate([np.full(t.size, k) for k, t in enumerate(ts)])
    vals, err, _, _ = _evaluate(problem, lines, idx, np.concatenate(ts))

    brackets = []  # (line, kind, a, b, fa, fb, pair)
    minima = []  # (line, kind, a, b, sign)
    offset = 0
    for k, t in enumerate(ts):
        g = vals[offset : offset + t.size]
        e = err[offset : offset + t.size]
        offset += t.size
        for j in range(K):
            gj, ej = g[:, j], e[:, j]
            fin = np.isfinite(gj)
            s = np.sign(gj)
            for i in np.nonzero(fin[:-1] & fin[1:] & (s[:-1] * s[1:] < 0))[0]:
                brackets.append((k, j, t[i], t[i + 1], gj[i], gj[i + 1], None))
            for i in np.nonzero(fin[:-1] & fin[1:] & (gj[:-1] == 0))[0]:
                brackets.append((k, j, t[i], t[i], 0.0, 0.0, None))
            a = np.abs(gj)
            inner = np.arange(1, t.size - 1)
            ok = fin[inner - 1] & fin[inner] & fin[inner + 1]
            ok &= (s[inner - 1] == s[inner]) & (s[inner + 1] == s[inner]) & (s[inner] != 0)
            ok &= (a[inner] <= a[inner - 1]) & (a[inner] <= a[inner + 1])
            # a valley whose parabola through the three samples reaches down near zero
            y0, y1, y2 = a[inner - 1], a[inner], a[inner + 1]
            curv = y0 - 2 * y1 + y2
            with np.errstate(all="ignore"):
                bottom = y1 - (y2 - y0) ** 2 / (8 * curv)
            ok &= (bottom < 0.5 * np.minimum(y0, y2)) | (y1 < 1e3 * ej[inner])
            for i in inner[ok]:
                minima.append((k, j, t[i - 1], t[i + 1], s[i]))

    touches: list[Touch] = []
    pair_count = 0
    if minima:
        mk = np.array([m[0] for m in minima])
        mj = np.array([m[1] for m in minima])
        ma = np.array([m[2] for m in minima], dtype=float)
        mb = np.array([m[3] for m in minima], dtype=float)
        ms = np.array([m[4] for m in minima], dtype=float)
        width = float(np.max(mb - ma))
        iters = max(min_iterations, int(np.ceil(np.log(1e-13 / width) / np.log(_GOLD))))
        tmin, fmin, emin = _golden_minimum(problem, lines, mk, mj, ms, ma, mb, iters)
        for q in range(tmin.size):
            if not np.isfinite(fmin[q]):
                continue
            if fmin[q] < -emin[q]:  # a thin tongue: two zeros around the minimum
                ga = ms[q]  # s g > 0 at the bracket's ends (same sign as the samples)
                brackets.append((mk[q], mj[q], ma[q], tmin[q], ga, -ga, pair_count))
                brackets.append((mk[q], mj[q], tmin[q], mb[q], -ga, ga, pair_count))
                pair_count += 1
            elif fmin[q] <= emin[q]:
                u, v = lines[mk[q]].points(np.array([tmin[q]]))
                touches.append(Touch(int(mk[q]), int(mj[q]), float(tmin[q]), float(u[0]),
                                     float(v[0]), float(fmin[q]), float(emin[q])))  # fmt: skip

    roots: list[Root] = []
    if brackets:
        bk = np.array([b[0] for b in brackets])
        bj = np.array([b[1] for b in brackets])
        ba = np.array([b[2] for b in brackets], dtype=float)
        bb = np.array([b[3] for b in brackets], dtype=float)
        # the ends' true values (a thin tongue's ends were given by sign only)
        ends, _, _, _ = _evaluate(problem, lines, np.concatenate([bk, bk]),
                                  np.concatenate([ba, bb]))  # fmt: skip
        rows = np.arange(ba.size)
        fa, fb = ends[rows, bj], ends[ba.size + rows, bj]
        t = _illinois(problem, lines, bk, bj, ba, bb, fa, fb, tol_t=1e-14)
        for q in range(t.size):
            u, v = lines[bk[q]].points(np.array([t[q]]))
            roots.append(Root(int(bk[q]), int(bj[q]), float(t[q]), float(u[0]), float(v[0]),
                              brackets[q][6]))  # fmt: skip
    record = {"lines": lines, "t": ts, "values": vals}
    return roots, touches, record
