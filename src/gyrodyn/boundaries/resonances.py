"""Where tongues start: the resonances of a constant-coefficient edge of the plane.

Where the periodic part of A(t) vanishes along an edge (the ship at rest, q = 0), the
system has constant coefficients with eigenvalues ``+- i omega_j`` and the circulation
frequency ``Omega = 2 pi / T``. Tongues of parametric resonance start on that edge at the
points where (Yakubovich & Starzhinskii, *Linear Differential Equations with Periodic
Coefficients*, 1975, ch. VI; Koshlyakov 1959, sect. 4, the band nu^2 < Omega^2 < p^2):

- ``2 omega_j = k Omega``: a multiplier pair meets at +1 (k even) or -1 (k odd);
- ``omega_i + omega_j = k Omega`` (i != j): a combination resonance, a Krein collision;
- ``|omega_i - omega_j| = k Omega``: a difference resonance (a collision too; for a
  Hamiltonian system it opens a tongue only for modes of opposite Krein signature).

The predictions label the traced tongues and are verified against them; they never replace
a traced point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.boundaries.functions import BoundaryKind
from gyrodyn.boundaries.problem import BoundaryProblem

__all__ = ["Resonance", "constant_edges", "predict_resonances"]

EDGES = {"u=0": (0, 0.0), "u=1": (0, 1.0), "v=0": (1, 0.0), "v=1": (1, 1.0)}


@dataclass(frozen=True)
class Resonance:
    """A predicted tongue tip on a constant-coefficient edge.

    Attributes
    ----------
    edge : str
        ``u=0``, ``u=1``, ``v=0`` or ``v=1``.
    u, v : float
        The tip (scaled coordinates).
    label : str
        e.g. ``2 w1 = 3 W`` (``w_j`` the edge's natural frequencies, lowest first, ``W`` the
        frequency 2 pi / T of the periodic coefficients).
    kind : BoundaryKind
        The boundary function that vanishes there.
    order : int
        k.
    """

    edge: str
    u: float
    v: float
    label: str
    kind: BoundaryKind
    order: int


def _edge_points(edge: str, t: NDArray) -> tuple[NDArray, NDArray]:
    axis, level = EDGES[edge]
    lvl = np.full(t.shape, level)
    return (lvl, t) if axis == 0 else (t, lvl)


def constant_edges(problem: BoundaryProblem, samples: int = 5, tol: float = 1e-13) -> list[str]:
    """The edges along which A(t) is constant in t (its periodic part vanishes)."""
    out = []
    ts = np.linspace(0.05, 0.95, samples)
    for edge in EDGES:
        u, v = _edge_points(edge, ts)
        system = problem.system(u, v)
        T = np.broadcast_to(np.asarray(system.period_s, dtype=float), u.shape)
        times = np.linspace(0.0, 1.0, 7, endpoint=False)[:, None] * T
        A = np.stack([np.broadcast_to(system.matrix(tt), (u.size, system.dimension,
                                                           system.dimension))
                      for tt in times])  # fmt: skip
        spread = np.max(np.abs(A - A[:1]), axis=(0, 2, 3))
        scale = np.maximum(np.max(np.abs(A), axis=(0, 2, 3)), 1e-300)
        if np.all(spread <= tol * scale):
            out.append(edge)
    return out


def predict_resonances(
    problem: BoundaryProblem, edges: list[str] | None = None, samples: int = 801,
    max_order: int = 40,
) -> list[Resonance]:  # fmt: skip
    """Every resonance tip on the constant edges (:func:`constant_edges`) up to ``max_order``."""
    edges = constant_edges(problem) if edges is None else edges
    kinds = problem.kinds
    collision = BoundaryKind.KREIN if BoundaryKind.KREIN in kinds else BoundaryKind.COMPLEX
    out: list[Resonance] = []
    t = np.linspace(0.0, 1.0, samples)
    for edge in edges:
        r_all, names = _orders(problem, edge, t)
        found = []  # (combo, k, t_lo, t_hi)
        for c in range(len(names)):
            r = r_all[:, c]
            for k in range(1, max_order + 1):
                f = r - k
                fin = np.isfinite(f[:-1]) & np.isfinite(f[1:])
                for q in np.nonzero(fin & (np.sign(f[:-1]) * np.sign(f[1:]) <= 0)
                                    & (f[:-1] != f[1:]))[0]:  # fmt: skip
                    found.append((c, k, t[q], t[q + 1]))
        if not found:
            continue
        # refine every bracket at once: the orders are cheap (constant matrices)
        combo = np.array([f[0] for f in found])
        order = np.array([f[1] for f in found], dtype=float)
        lo = np.array([f[2] for f in found])
        hi = np.array([f[3] for f in found])
        rows = np.arange(combo.size)
        f_lo = _orders(problem, edge, lo)[0][rows, combo] - order
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            f_mid = _orders(problem, edge, mid)[0][rows, combo] - order
            left = np.sign(f_mid) == np.sign(f_lo)
            lo, f_lo = np.where(left, mid, lo), np.where(left, f_mid, f_lo)
            hi = np.where(left, hi, mid)
            if np.all(hi - lo < 1e-15):
                break
        for q in range(combo.size):
            name, c_kind = names[combo[q]]
            k = int(order[q])
            if c_kind is None:  # 2 w_j = k W: through +1 for even k, -1 for odd
                kk = BoundaryKind.PLUS_ONE if k % 2 == 0 else BoundaryKind.MINUS_ONE
            else:
                kk = collision
            if kk not in kinds:
                continue
            uu, vv = _edge_points(edge, np.array([0.5 * (lo[q] + hi[q])]))
            out.append(Resonance(edge, float(uu[0]), float(vv[0]), f"{name} = {k} W", kk, k))
    return out


def _orders(problem: BoundaryProblem, edge: str, t: NDArray):
    """Every combination's order ``(sum of frequencies) / W`` at points of an edge:
    (array (m, combinations), [(name, kind or None)])."""
    u, v = _edge_points(edge, np.asarray(t, dtype=float))
    system = problem.system(u, v)
    n = system.dimension
    A = np.broadcast_to(system.matrix(0.0), (u.size, n, n))
    lam = np.linalg.eigvals(A)
    w = np.sort(np.where(lam.imag > 0, lam.imag, np.nan), axis=-1)  # positive frequencies
    m = int(np.max(np.sum(np.isfinite(w), axis=-1))) if w.size else 0
    W = 2 * np.pi / np.broadcast_to(np.asarray(system.period_s, dtype=float), u.shape)
    cols, names = [], []
    for i in range(m):
        cols.append(2 * w[:, i] / W)
        names.append((f"2 w{i + 1}", None))
        for j in range(i + 1, m):
            cols.append((w[:, i] + w[:, j]) / W)
            names.append((f"w{i + 1} + w{j + 1}", True))
            cols.append((w[:, j] - w[:, i]) / W)
            names.append((f"w{j + 1} - w{i + 1}", True))
    if not cols:
        return np.zeros((u.size, 0)), []
    return np.stack(cols, axis=-1), names
