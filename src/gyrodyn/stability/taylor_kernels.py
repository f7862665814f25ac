"""Compiled kernels of the Taylor fast path (numba): lanes of points integrated in lockstep.

:mod:`gyrodyn.stability.taylor` owns the method and the batch logic; this module holds only
the two compiled loops it calls, and is imported only when they are used:

* :func:`integrate_intervals` -- ``X_q = Phi(t1_q, t0_q)`` of the system of point ``idx_q``
  for a batch of intervals. ``LANES`` intervals are integrated together, each with its own
  step sizes and error control, in arrays whose last axis is the lane, so that the Taylor
  recursion runs in SIMD registers across points (AVX2: four doubles); a lane that has
  reached its end takes steps of length zero, which leave it unchanged.
* :func:`reflect_batch` -- ``R X^-1 R X`` and Skeel's roundoff amplification, point by point.

One compiled specialization serves every dimension n and every number of harmonics (the
array types do not depend on them), so the first use compiles once (some 10-20 s) and the
cache beside this file serves every later process: :func:`ready` says whether it exists.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gyrodyn.stability.floquet import MonodromyStatus
from gyrodyn.stability.taylor import _SIGN_P, _SIGN_Q, SAFETY

#: Points integrated together (two AVX2 vectors of doubles).
LANES = 8
#: Lane blocks per iteration of the parallel loop (one workspace each).
_BLOCKS = 16
OK = MonodromyStatus.OK.code
NONFINITE = MonodromyStatus.NONFINITE.code
MAX_STEPS = MonodromyStatus.MAX_STEPS.code
UNDERFLOW = MonodromyStatus.STEP_UNDERFLOW.code


@numba.njit(cache=True, fastmath={"contract"}, nogil=True)
def _lanes(A0, nz0, ent, a, b, w, t0, t1, T, tol, p, max_steps, live, X, Xc, tmp, g, kp, trig, st, er, ks, ls, t, h, nX, n1, n2, Pc, Qc, active):  # pragma: no cover  # fmt: skip
    """X[:, :, ln] <- Phi(t1[ln], t0[ln]) for the live lanes (from X(t0) = I).

    Shapes: A0, X, tmp (n, n, L); a, b (E, K, L); Xc (p + 1, n, n, L); g (E, p + 1, L);
    kp (K, p + 1, L); trig (K, 2, L); w, t0, t1, T, st, er, ks, ls, live and the scratch t,
    h, nX, n1, n2, Pc, Qc, active (L,), each its own array (views of one would alias, and
    the loops over lanes would no longer vectorize). Per lane, ``X(t1) = exp(ls) X`` (X is renormalized when it grows past
    1e100). Allocates nothing: allocations in a parallel loop serialize the threads.
    """
    n = X.shape[0]
    E, K, L = a.shape[0], a.shape[1], X.shape[2]  # a run-time trip count vectorizes (measured)
    nact = 0
    for ln in range(L):
        t[ln] = t0[ln]
        er[ln] = 0.0
        ls[ln] = 0.0
        ks[ln] = 0
        st[ln] = OK
        active[ln] = live[ln] and t0[ln] < t1[ln]
        if active[ln]:
            nact += 1
    for i in range(n):
        for c in range(n):
            for ln in range(L):
                X[i, c, ln] = 1.0 if i == c else 0.0
    while nact > 0:
        for ln in range(L):
            if active[ln] and ks[ln] >= max_steps:
                st[ln] = MAX_STEPS
                active[ln] = False
        # Taylor coefficients of the varying entries about t: for cos(kwt + kw tau) and
        # sin(...), order j is (kw)^j / j! times +-cos or +-sin (period 4 in j)
        for k in range(K):
            for ln in range(L):
                trig[k, 0, ln] = math.cos((k + 1) * w[ln] * t[ln])
                trig[k, 1, ln] = math.sin((k + 1) * w[ln] * t[ln])
        for e in range(E):
            for j in range(p + 1):
                for ln in range(L):
                    g[e, j, ln] = 0.0
            for k in range(K):
                for ln in range(L):
                    Pc[ln] = a[e, k, ln] * trig[k, 0, ln] + b[e, k, ln] * trig[k, 1, ln]
                    Qc[ln] = b[e, k, ln] * trig[k, 0, ln] - a[e, k, ln] * trig[k, 1, ln]
                for j in range(p + 1):
                    sp, sq = _SIGN_P[j & 3], _SIGN_Q[j & 3]
                    for ln in range(L):
                        g[e, j, ln] += kp[k, j, ln] * (sp * Pc[ln] + sq * Qc[ln])
        # X_{m+1} = (A0 X_m + sum_e sum_j g_ej E_e X_{m-j}) / (m + 1) over the nonzeros
        for i in range(n):
            for c in range(n):
                for ln in range(L):
                    Xc[0, i, c, ln] = X[i, c, ln]
        for m in range(p):
            for i in range(n):
                for c in range(n):
                    for ln in range(L):
                        tmp[i, c, ln] = 0.0
            for z in range(nz0.shape[0]):
                i, l2 = nz0[z, 0], nz0[z, 1]
                for c in range(n):
                    for ln in range(L):
                        tmp[i, c, ln] += A0[i, l2, ln] * Xc[m, l2, c, ln]
            for e in range(E):
                i, l2 = ent[e, 0], ent[e, 1]
                for j in range(m + 1):
                    for c in range(n):
                        for ln in range(L):
                            tmp[i, c, ln] += g[e, j, ln] * Xc[m - j, l2, c, ln]
            inv = 1.0 / (m + 1)
            for i in range(n):
                for c in range(n):
                    for ln in range(L):
                        Xc[m + 1, i, c, ln] = tmp[i, c, ln] * inv
        for ln in range(L):
            nX[ln] = 0.0
            n1[ln] = 0.0
            n2[ln] = 0.0
        for i in range(n):
            for c in range(n):
                for ln in range(L):
                    nX[ln] = max(nX[ln], abs(X[i, c, ln]))
                    n1[ln] = max(n1[ln], abs(Xc[p - 1, i, c, ln]))
                    n2[ln] = max(n2[ln], abs(Xc[p, i, c, ln]))
        for ln in range(L):
            h[ln] = 0.0
            if not active[ln]:
                continue
            if not (math.isfinite(n1[ln]) and math.isfinite(n2[ln])):
                st[ln] = NONFINITE
                er[ln] = np.inf
                active[ln] = False
                continue
            hl = t1[ln] - t[ln]
            if n1[ln] > 0.0:
                hl = min(hl, SAFETY * (tol * nX[ln] / n1[ln]) ** (1.0 / (p - 1)))
            if n2[ln] > 0.0:
                hl = min(hl, SAFETY * (tol * nX[ln] / n2[ln]) ** (1.0 / p))
            if not (hl > 1e-14 * T[ln]) and t1[ln] - t[ln] > 1e-14 * T[ln]:
                st[ln] = UNDERFLOW
                active[ln] = False
                continue
            er[ln] += (n1[ln] * hl ** (p - 1) + n2[ln] * hl**p) / nX[ln]
            h[ln] = hl
        # X(t + h) by Horner, kept only in the lanes that stepped
        for i in range(n):
            for c in range(n):
                for ln in range(L):
                    tmp[i, c, ln] = Xc[p, i, c, ln]
        for m in range(p - 1, -1, -1):
            for i in range(n):
                for c in range(n):
                    for ln in range(L):
                        tmp[i, c, ln] = tmp[i, c, ln] * h[ln] + Xc[m, i, c, ln]
        for i in range(n):
            for c in range(n):
                for ln in range(L):
                    if active[ln]:
                        X[i, c, ln] = tmp[i, c, ln]
        nact = 0
        for ln in range(L):
            if not active[ln]:
                continue
            big = 0.0
            for i in range(n):
                for c in range(n):
                    big = max(big, abs(X[i, c, ln]))
            if big > 1e100:  # keep the scale apart: the multipliers then live in log form
                ls[ln] += math.log(big)
                for i in range(n):
                    for c in range(n):
                        X[i, c, ln] /= big
            t[ln] = t[ln] + h[ln] if t1[ln] - t[ln] > h[ln] else t1[ln]
            ks[ln] += 1
            active[ln] = t[ln] < t1[ln]
            if active[ln]:
                nact += 1


@numba.njit(cache=True)
def _finite(q, T, A0, a, b):  # pragma: no cover - compiled
    if not math.isfinite(T[q]):
        return False
    for x in A0[q].ravel():
        if not math.isfinite(x):
            return False
    for x in a[q].ravel():
        if not math.isfinite(x):
            return False
    for x in b[q].ravel():
        if not math.isfinite(x):
            return False
    return True


@numba.njit(parallel=True, cache=True)
def integrate_intervals(A0, nz0, ent, a, b, T, idx, t0, t1, tol, p, max_steps, X, st, er, ks, ls):  # pragma: no cover  # fmt: skip
    """``X[q] <- Phi(t1[q], t0[q])`` of point ``idx[q]`` (times ``exp(-ls[q])``).

    A0 (P, n, n); a, b (P, E, K): the Fourier coefficients of the varying entries ``ent``;
    T (P,); idx, t0, t1 (N,); outputs X (N, n, n), st, er, ks, ls (N,).
    """
    N, n = idx.shape[0], A0.shape[1]
    E, K, L = a.shape[1], a.shape[2], LANES
    nblk = (N + L - 1) // L
    for sup in numba.prange((nblk + _BLOCKS - 1) // _BLOCKS):
        # one workspace per thread's run of lane blocks: no allocation per block
        A0b = np.empty((n, n, L))
        ab = np.empty((E, K, L))
        bb = np.empty((E, K, L))
        Xb = np.empty((n, n, L))
        Xc = np.empty((p + 1, n, n, L))
        tmp = np.empty((n, n, L))
        g = np.empty((max(E, 1), p + 1, L))
        kp = np.empty((max(K, 1), p + 1, L))
        trig = np.empty((max(K, 1), 2, L))
        w, t0b, t1b, Tb, erb = np.empty(L), np.empty(L), np.empty(L), np.empty(L), np.empty(L)
        t, h, nX, n1, n2 = np.empty(L), np.empty(L), np.empty(L), np.empty(L), np.empty(L)
        Pc, Qc = np.empty(L), np.empty(L)
        live = np.empty(L, dtype=np.bool_)
        active = np.empty(L, dtype=np.bool_)
        stb = np.empty(L, dtype=np.int8)
        ksb = np.empty(L, dtype=np.int64)
        lsb = np.empty(L)
        for blk in range(sup * _BLOCKS, min(nblk, (sup + 1) * _BLOCKS)):
            for ln in range(L):
                r = blk * L + ln
                q = idx[min(r, N - 1)]
                for i in range(n):
                    for c in range(n):
                        A0b[i, c, ln] = A0[q, i, c] if math.isfinite(A0[q, i, c]) else 0.0
                for e in range(E):
                    for k in range(K):
                        ab[e, k, ln] = 0.0
                        bb[e, k, ln] = 0.0
                w[ln] = 1.0
                Tb[ln] = 1.0
                t0b[ln] = 0.0
                t1b[ln] = 0.0
                live[ln] = r < N and _finite(q, T, A0, a, b)
                if r < N and not live[ln]:
                    st[r] = NONFINITE
                    er[r] = np.inf
                    ks[r] = 0
                    ls[r] = 0.0
                    X[r, :, :] = np.nan
                if not live[ln]:  # a padding lane keeps harmless values
                    for k in range(K):
                        for j in range(p + 1):
                            kp[k, j, ln] = 0.0
                    continue
                for e in range(E):
                    for k in range(K):
                        ab[e, k, ln] = a[q, e, k]
                        bb[e, k, ln] = b[q, e, k]
                w[ln] = 2.0 * math.pi / T[q]
                Tb[ln] = T[q]
                t0b[ln] = t0[r]
                t1b[ln] = t1[r]
                for k in range(K):
                    kw = (k + 1) * w[ln]
                    kp[k, 0, ln] = 1.0
                    for j in range(1, p + 1):
                        kp[k, j, ln] = kp[k, j - 1, ln] * kw / j
            _lanes(A0b, nz0, ent, ab, bb, w, t0b, t1b, Tb, tol, p, max_steps, live, Xb, Xc, tmp,
                   g, kp, trig, stb, erb, ksb, lsb, t, h, nX, n1, n2, Pc, Qc, active)  # fmt: skip
            for ln in range(L):
                r = blk * L + ln
                if r < N and live[ln]:
                    for i in range(n):
                        for c in range(n):
                            X[r, i, c] = Xb[i, c, ln]
                    st[r] = stb[ln]
                    er[r] = erb[ln]
                    ks[r] = ksb[ln]
                    ls[r] = lsb[ln]


@numba.njit(cache=True)
def _invert(X, Xi, W):  # pragma: no cover - compiled
    """Xi <- X^-1 by Gauss-Jordan with partial pivoting (no allocation); False if singular."""
    n = X.shape[0]
    for i in range(n):
        for j in range(n):
            W[i, j] = X[i, j]
            Xi[i, j] = 1.0 if i == j else 0.0
    for col in range(n):
        piv = col
        for i in range(col + 1, n):
            if abs(W[i, col]) > abs(W[piv, col]):
                piv = i
        if W[piv, col] == 0.0:
            return False
        if piv != col:
            for j in range(n):
                W[col, j], W[piv, j] = W[piv, j], W[col, j]
                Xi[col, j], Xi[piv, j] = Xi[piv, j], Xi[col, j]
        d = 1.0 / W[col, col]
        for j in range(n):
            W[col, j] *= d
            Xi[col, j] *= d
        for i in range(n):
            if i != col:
                f = W[i, col]
                if f != 0.0:
                    for j in range(n):
                        W[i, j] -= f * W[col, j]
                        Xi[i, j] -= f * Xi[col, j]
    return True


@numba.njit(parallel=True, cache=True)
def reflect_batch(r, X, out, kappa):  # pragma: no cover - compiled
    """``out[q] <- R X[q]^-1 R X[q]`` (R = diag(r)) and ``kappa[q]``, the roundoff amplification
    of the inverse: the Perron root of ``|X^-1| |X|`` (Skeel's condition matrix), which unlike
    ``||X|| ||X^-1||`` does not see a mere diagonal scaling of the state; inf if singular."""
    P, n = X.shape[0], X.shape[1]
    block = 64
    for blk in numba.prange((P + block - 1) // block):
        Xi = np.empty((n, n))  # one workspace per block of points
        W = np.empty((n, n))
        G = np.empty((n, n))
        v = np.empty(n)
        u = np.empty(n)
        for q in range(blk * block, min(P, (blk + 1) * block)):
            kappa[q] = _reflect_one(r, X[q], out[q], Xi, W, G, v, u)


@numba.njit(cache=True)
def _reflect_one(r, X, out, Xi, W, G, v, u):  # pragma: no cover - compiled
    n = X.shape[0]
    if not _invert(X, Xi, W):
        out[:, :] = X
        return np.inf
    for i in range(n):
        for j in range(n):
            s = 0.0
            gs = 0.0
            for l2 in range(n):
                s += r[i] * Xi[i, l2] * r[l2] * X[l2, j]
                gs += abs(Xi[i, l2]) * abs(X[l2, j])
            out[i, j] = s
            G[i, j] = gs
    for i in range(n):
        v[i] = 1.0
    lam = 0.0
    for _ in range(30):  # power iteration; G > 0 entrywise in practice
        prev = lam
        lam = 0.0
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += G[i, j] * v[j]
            u[i] = s
            lam = max(lam, s)
        if not (lam > 0.0):
            break
        for i in range(n):
            v[i] = u[i] / lam
        if abs(lam - prev) <= 1e-6 * lam:  # an amplification factor: six digits are plenty
            break
    return lam


def kernel_array(x):
    """``x`` as the kernels take it: C-contiguous, aligned and writable (Numba compiles, and
    caches, one specialization per layout and flag: every caller passes this one)."""
    return np.require(x, requirements=("C", "A", "W"))


def _example_args():
    """Arguments of the one specialization each kernel has (a 2 x 2 system, one harmonic)."""
    P, n = 1, 2
    A0 = np.zeros((P, n, n))
    ab = np.zeros((P, 1, 1))
    integrate = (
        A0, np.zeros((1, 2), dtype=np.int64), np.zeros((1, 2), dtype=np.int64), ab, ab.copy(),
        np.ones(P), np.zeros(P, dtype=np.int64), np.zeros(P), np.ones(P), 1e-10, 20, 10,
        np.empty((P, n, n)), np.zeros(P, dtype=np.int8), np.zeros(P),
        np.zeros(P, dtype=np.int64), np.zeros(P),
    )  # fmt: skip
    reflect = (np.ones(n), np.eye(n)[None].copy(), np.empty((P, n, n)), np.empty(P))
    return ((integrate_intervals, integrate), (reflect_batch, reflect))


def ready() -> bool:
    """Whether both kernels are compiled in this process or in the on-disk cache.

    Asks Numba's cache for the one specialization of each kernel (loading it costs some
    0.1 s); should that interface change, the answer is True and the kernels are simply
    compiled at their first call.
    """
    global _READY
    if _READY:  # loaded once, loaded for the process's life
        return True
    for kernel, args in _example_args():
        sig = tuple(numba.typeof(x) for x in args)
        if sig in kernel.overloads:
            continue
        try:
            if kernel._cache.load_overload(sig, kernel.targetctx) is None:
                return False
        except Exception:  # a private interface: assume ready
            return True
        kernel.compile(sig)  # found: load it now (the call would)
    _READY = True
    return True


_READY = False


def compile_all() -> None:
    """Compile (or load) both kernels now, by one tiny call each."""
    for kernel, args in _example_args():
        kernel(*args)
