"""Structured fast path: monodromy matrices of trigonometric-polynomial systems by Taylor series.

For ``A(t) = A0 + sum_{k=1..K} [Ck cos(k w t) + Sk sin(k w t)]``, ``w = 2 pi / T`` per point, the
Taylor coefficients of A about any t are exact (derivatives of cos and sin), so the
fundamental matrix's coefficients follow from the recursion

    X_{m+1} = ( A0 X_m + sum_k sum_{j=0..m} [c_kj (Ck X_{m-j}) + s_kj (Sk X_{m-j})] ) / (m + 1)

with ``c_kj = (k w)^j / j! * d^j cos`` and likewise for sin. The products ``Ck X_i`` are formed
once per order, so a step costs ``(2K + 1) p`` small matrix products and ``K p^2`` axpys. Each
parameter point is integrated on its own (own step sizes, own error control: the step is
chosen from the last two coefficients, Jorba & Zou 2005), in a compiled loop (numba,
parallel over points). Smooth periodic A(t) that are not finite trigonometric sums are brought
to this form by :meth:`TrigPolynomialSystem.from_function` (FFT, truncated where the
coefficients fall below the tolerance; the truncation is added to the error estimate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.errors import InputError
from gyrodyn.stability.floquet import (
    MonodromyResult,
    MonodromyStatus,
    _segment_count,
    periodic_log_multipliers,
    segments_pass,
    spread_lost,
)

__all__ = ["TrigPolynomialSystem", "monodromy_trig"]

#: Step safety factor on the Jorba-Zou step (chosen by bench_chart: A1, A2 errors ~1e-3 rtol).
SAFETY = 0.85
_OK = MonodromyStatus.OK.code
_NONFINITE = MonodromyStatus.NONFINITE.code
_MAX_STEPS = MonodromyStatus.MAX_STEPS.code
_UNDERFLOW = MonodromyStatus.STEP_UNDERFLOW.code


@dataclass(frozen=True)
class TrigPolynomialSystem:
    """``A(t) = A0 + sum_k Ck cos(k w t) + Sk sin(k w t)``, batched over parameter points.

    Attributes
    ----------
    A0 : ndarray, shape (P, n, n)
    C, S : ndarray, shape (P, K, n, n)
    period_s : ndarray, shape (P,)
        T = 2 pi / w.
    batch_shape : tuple
        The shape the P points came from.
    truncation : ndarray, shape (P,)
        Max-norm of the Fourier terms dropped (0 for an exact trigonometric polynomial).
    """

    A0: NDArray
    C: NDArray
    S: NDArray
    period_s: NDArray
    batch_shape: tuple[int, ...]
    truncation: NDArray

    @classmethod
    def from_coefficients(
        cls, A0: ArrayLike, C: ArrayLike, S: ArrayLike, period_s: ArrayLike
    ) -> TrigPolynomialSystem:
        """From arrays of shape ``(..., n, n)``, ``(..., K, n, n)``, ``(..., K, n, n)``, ``(...)``."""
        A0 = np.asarray(A0, dtype=float)
        C, S = np.asarray(C, dtype=float), np.asarray(S, dtype=float)
        n = A0.shape[-1]
        if A0.shape[-2:] != (n, n) or C.shape[-2:] != (n, n) or C.shape != S.shape:
            raise InputError(
                "A(t)",
                f"coefficient shapes {A0.shape}, {C.shape}, {S.shape}",
                "A0 (..., n, n) and C, S (..., K, n, n) of equal shape",
            )
        batch = np.broadcast_shapes(A0.shape[:-2], C.shape[:-3], np.shape(period_s))
        K = C.shape[-3]
        T = np.broadcast_to(np.asarray(period_s, dtype=float), batch).reshape(-1)
        if np.any(~(T > 0)) or np.any(~np.isfinite(T)):
            raise InputError("period", "not all periods are finite and > 0", "T > 0 s")
        # writable C-contiguous copies: numba compiles one specialization per layout/flags
        return cls(
            np.array(np.broadcast_to(A0, (*batch, n, n)).reshape(-1, n, n), order="C"),
            np.array(np.broadcast_to(C, (*batch, K, n, n)).reshape(-1, K, n, n), order="C"),
            np.array(np.broadcast_to(S, (*batch, K, n, n)).reshape(-1, K, n, n), order="C"),
            np.array(T, order="C"),
            batch,
            np.zeros(T.size),
        )

    @classmethod
    def from_function(
        cls,
        A,
        period_s: ArrayLike,
        *,
        max_harmonics: int = 64,
        tol: float = 1e-14,
        exact: bool = False,
    ) -> TrigPolynomialSystem:
        """Fourier coefficients of a smooth periodic ``A(t)`` (batched callable), by FFT.

        ``A`` is sampled at ``N = 2 max_harmonics + 2`` times per period (times per point:
        ``t = T j / N``); harmonics above ``max_harmonics`` are dropped and the largest dropped
        or unresolved coefficient is recorded as ``truncation`` (from the top of the spectrum
        and from three off-grid probes, which catch harmonics aliased onto low ones).
        Coefficients below ``tol`` times the largest value of their entry are FFT roundoff
        and set to exact zeros (the kernel and the symmetry detection use the zero pattern).

        ``exact=True``: the caller knows A(t) to be a trigonometric polynomial with at most
        ``max_harmonics`` harmonics (:attr:`LinearPeriodicSystem.harmonics`); the samples then
        determine it exactly and no truncation is searched for.
        """
        if not (isinstance(max_harmonics, int | np.integer) and 1 <= max_harmonics <= 256):
            raise InputError("max_harmonics", f"got {max_harmonics!r}", "an integer 1..256")
        T = np.asarray(period_s, dtype=float)
        N = 2 * max_harmonics + 2
        first = np.asarray(A(T * 0.0), dtype=float)
        n = first.shape[-1]
        if first.ndim < 2 or first.shape[-2:] != (n, n):
            raise InputError("A(t)", f"returned shape {first.shape}", "(..., n, n)")
        batch = np.broadcast_shapes(first.shape[:-2], T.shape)
        samples = np.empty((*batch, N, n, n))  # filled in place: no list of N copies
        samples[..., 0, :, :] = first
        for j in range(1, N):
            samples[..., j, :, :] = A(T * (j / N))
        if N <= 16:  # a direct DFT is cheaper than the FFT's overhead for a few samples
            angle = 2 * np.pi * np.outer(np.arange(N // 2 + 1), np.arange(N)) / N
            coef = np.einsum("kj,...jil->...kil", np.exp(-1j * angle), samples) / N
        else:
            coef = np.fft.rfft(samples, axis=-3) / N  # (..., N//2+1, n, n)
        K = max_harmonics
        floor = tol * np.max(np.abs(samples), axis=-3)  # (..., n, n): roundoff level per entry
        A0 = coef[..., 0, :, :].real
        C = 2 * coef[..., 1 : K + 1, :, :].real
        S = -2 * coef[..., 1 : K + 1, :, :].imag
        A0 = np.where(np.abs(A0) <= floor, 0.0, A0)
        C = np.where(np.abs(C) <= floor[..., None, :, :], 0.0, C)
        S = np.where(np.abs(S) <= floor[..., None, :, :], 0.0, S)
        used = np.any((C != 0) | (S != 0), axis=(-2, -1))  # (..., K)
        used = np.any(used.reshape(-1, K), axis=0) if used.ndim > 1 else used
        keep = max(int(np.max(np.nonzero(used)[0], initial=-1)) + 1, 1)
        out = cls.from_coefficients(A0, C[..., :keep, :, :], S[..., :keep, :, :], T)
        if exact:
            return out
        scale = np.maximum(np.max(np.abs(A0), axis=(-2, -1)), 1e-300)
        tail = np.max(np.abs(coef[..., K + 1 :, :, :]), axis=(-3, -2, -1)) * 2
        tail = np.where(tail <= tol * scale, 0.0, tail)
        trunc = np.array(np.broadcast_to(tail, out.batch_shape).reshape(-1))
        # a probe that misses by less than tol times the point's largest entry is roundoff
        level = tol * np.broadcast_to(np.max(np.abs(samples), axis=(-3, -2, -1)), out.batch_shape)
        level = level.reshape(-1)
        for frac in (0.1234567, 0.5678901, 0.9012345):
            t = T * frac
            miss = np.abs(np.asarray(A(t), dtype=float) - out.matrix(t))
            miss = np.broadcast_to(np.max(miss, axis=(-2, -1)), out.batch_shape).reshape(-1)
            trunc = np.maximum(trunc, np.where(miss <= level, 0.0, miss))
        return cls(out.A0, out.C, out.S, out.period_s, out.batch_shape, trunc)

    @property
    def dimension(self) -> int:
        return self.A0.shape[-1]

    @property
    def harmonics(self) -> int:
        return self.C.shape[1]

    def matrix(self, t: ArrayLike) -> NDArray:
        """A(t) for all points, shape ``(*batch_shape, n, n)`` (for cross-checks)."""
        t = np.broadcast_to(np.asarray(t, dtype=float), self.batch_shape).reshape(-1)
        w = 2 * np.pi / self.period_s
        k = np.arange(1, self.harmonics + 1)
        phase = (w * t)[:, None] * k[None, :]
        A = self.A0 + np.einsum("pk,pkij->pij", np.cos(phase), self.C)
        A = A + np.einsum("pk,pkij->pij", np.sin(phase), self.S)
        return A.reshape(*self.batch_shape, self.dimension, self.dimension)


_SIGN_P = np.array([1.0, 0.0, -1.0, 0.0])
_SIGN_Q = np.array([0.0, 1.0, 0.0, -1.0])


@numba.njit(cache=True, fastmath={"contract"})
def _integrate(A0, nz0, ent, a, b, w, t0, t_end, T, tol, p, max_steps, X, Xc, tmp, g, kp, trig, sp, sq, ntup):  # pragma: no cover  # fmt: skip
    """X <- Phi(t_end, t0) (from X(t0) = I); returns (status, error, steps, log_scale).

    ``X(t_end) = exp(log_scale) * X`` (X is renormalized when it grows past 1e100, so that
    violently unstable points keep a finite matrix and their multipliers in log form).
    ``ntup`` is a tuple of n zeros: its length is a compile-time constant, so that the loops
    over a matrix row are unrolled (one compiled specialization per dimension).
    """
    n = len(ntup)
    E = ent.shape[0]
    K = a.shape[1]
    for i in range(n):
        for c in range(n):
            X[i, c] = 1.0 if i == c else 0.0
    t = t0
    err = 0.0
    log_scale = 0.0
    steps = 0
    while t < t_end:
        if steps >= max_steps:
            return _MAX_STEPS, err, steps, log_scale
        # Taylor coefficients of the varying entries about t: for cos(kwt + kw tau) and
        # sin(...), order j is (kw)^j / j! times +-cos or +-sin (period 4 in j)
        for k in range(K):
            trig[k, 0] = math.cos((k + 1) * w * t)
            trig[k, 1] = math.sin((k + 1) * w * t)
        for e in range(E):
            for j in range(p + 1):
                g[e, j] = 0.0
            for k in range(K):
                ak, bk = a[e, k], b[e, k]
                if ak == 0.0 and bk == 0.0:
                    continue
                P = ak * trig[k, 0] + bk * trig[k, 1]
                Q = bk * trig[k, 0] - ak * trig[k, 1]
                for j in range(p + 1):
                    g[e, j] += kp[k, j] * (sp[j & 3] * P + sq[j & 3] * Q)
        # X_{m+1} = (A0 X_m + sum_e sum_j g_ej E_e X_{m-j}) / (m + 1) over the nonzeros
        for i in range(n):
            for c in range(n):
                Xc[0, i, c] = X[i, c]
        for m in range(p):
            # accumulate in tmp, not in a view of Xc: no aliasing, so the c-loops vectorize
            for i in range(n):
                for c in range(n):
                    tmp[i, c] = 0.0
            for z in range(nz0.shape[0]):
                i, l2 = nz0[z, 0], nz0[z, 1]
                av = A0[i, l2]
                for c in range(n):
                    tmp[i, c] += av * Xc[m, l2, c]
            for e in range(E):
                i, l2 = ent[e, 0], ent[e, 1]
                for j in range(m + 1):
                    gv = g[e, j]
                    for c in range(n):
                        tmp[i, c] += gv * Xc[m - j, l2, c]
            inv = 1.0 / (m + 1)
            for i in range(n):
                for c in range(n):
                    Xc[m + 1, i, c] = tmp[i, c] * inv
        nX = 0.0
        n1 = 0.0
        n2 = 0.0
        for i in range(n):
            for c in range(n):
                nX = max(nX, abs(X[i, c]))
                n1 = max(n1, abs(Xc[p - 1, i, c]))
                n2 = max(n2, abs(Xc[p, i, c]))
        if not (math.isfinite(n1) and math.isfinite(n2)):
            return _NONFINITE, np.inf, steps, log_scale
        h = t_end - t
        if n1 > 0.0:
            h = min(h, SAFETY * (tol * nX / n1) ** (1.0 / (p - 1)))
        if n2 > 0.0:
            h = min(h, SAFETY * (tol * nX / n2) ** (1.0 / p))
        if not (h > 1e-14 * T) and t_end - t > 1e-14 * T:
            return _UNDERFLOW, err, steps, log_scale
        err += (n1 * h ** (p - 1) + n2 * h**p) / nX
        for i in range(n):  # X(t + h) by Horner
            for c in range(n):
                X[i, c] = Xc[p, i, c]
        for m in range(p - 1, -1, -1):
            for i in range(n):
                for c in range(n):
                    X[i, c] = X[i, c] * h + Xc[m, i, c]
        big = 0.0
        for i in range(n):
            for c in range(n):
                big = max(big, abs(X[i, c]))
        if big > 1e100:  # keep the scale apart: the multipliers then live in log form
            log_scale += math.log(big)
            for i in range(n):
                for c in range(n):
                    X[i, c] /= big
        t = t + h if t_end - t > h else t_end
        steps += 1
    return _OK, err, steps, log_scale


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


@numba.njit(cache=True)
def _reflect(r, X, Xi, W, G, v, u):  # pragma: no cover - compiled
    """X <- ``R X^-1 R X`` (R = diag(r)); returns the roundoff amplification of the inverse.

    The amplification is the Perron root of ``|X^-1| |X|`` (Skeel's condition matrix), which
    unlike ``||X|| ||X^-1||`` does not see a mere diagonal scaling of the state variables;
    infinity if X is singular.
    """
    n = X.shape[0]
    if not _invert(X, Xi, W):
        return np.inf
    for i in range(n):
        for j in range(n):
            s = 0.0
            gs = 0.0
            for l2 in range(n):
                s += r[i] * Xi[i, l2] * r[l2] * X[l2, j]
                gs += abs(Xi[i, l2]) * abs(X[l2, j])
            W[i, j] = s
            G[i, j] = gs
    for i in range(n):
        for j in range(n):
            X[i, j] = W[i, j]
        v[i] = 1.0
    lam = 0.0
    for _ in range(30):  # power iteration; G > 0 entrywise in practice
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
    return lam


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
def _kernel(A0, nz0, ent, a, b, T, mode, r_half, r_quarter, tol, order, max_steps, block, M, status,
            err, steps, log_scale, ntup):  # pragma: no cover  # fmt: skip
    P, n = A0.shape[0], A0.shape[1]
    E, K, p = a.shape[1], a.shape[2], order
    for blk in numba.prange((P + block - 1) // block):
        # one workspace per block of points, not per point
        X = np.empty((n, n))
        Y = np.empty((n, n))
        Xi = np.empty((n, n))
        W = np.empty((n, n))
        G = np.empty((n, n))
        v = np.empty(n)
        u = np.empty(n)
        Xc = np.empty((p + 1, n, n))
        tmp = np.empty((n, n))
        g = np.empty((max(E, 1), p + 1))
        kp = np.empty((max(K, 1), p + 1))
        trig = np.empty((max(K, 1), 2))
        for q in range(blk * block, min(P, (blk + 1) * block)):
            if not _finite(q, T, A0, a, b):
                status[q] = _NONFINITE
                err[q] = np.inf
                M[q, :, :] = np.nan
                continue
            w = 2.0 * math.pi / T[q]
            for k in range(K):
                kw = (k + 1) * w
                kp[k, 0] = 1.0
                for j in range(1, p + 1):
                    kp[k, j] = kp[k, j - 1] * kw / j
            # symmetric modes integrate part of the period and reflect; they fall back to the
            # full period where the reflections' roundoff (amplification * eps) would exceed tol
            md = mode
            Tq = T[q]
            while True:
                t_end = Tq / (1.0 if md == 0 else (2.0 if md == 1 else 4.0))
                s, e, k_, ls = _integrate(A0[q], nz0, ent, a[q], b[q], w, 0.0, t_end, Tq, tol, p,
                                          max_steps, X, Xc, tmp, g, kp, trig, _SIGN_P, _SIGN_Q, ntup)  # fmt: skip
                if s != _OK or md == 0:
                    break
                Y[:, :] = X
                if md == 1:  # about 0: M = R X(T/2)^-1 R X(T/2)
                    kappa = _reflect(r_half, Y, Xi, W, G, v, u)
                    e = e * (1.0 + kappa)
                elif md == 2:  # about T/4, then about 0
                    c1 = _reflect(r_quarter, Y, Xi, W, G, v, u)
                    c2 = _reflect(r_half, Y, Xi, W, G, v, u)
                    e = e * (1.0 + c1) * (1.0 + c2)
                    kappa = c1 * c2
                else:  # about T/4 and 3T/4: M = Phi(T, T/2) Phi(T/2, 0)
                    c1 = _reflect(r_quarter, Y, Xi, W, G, v, u)
                    s, e2, k2, ls = _integrate(A0[q], nz0, ent, a[q], b[q], w, 0.5 * Tq, 0.75 * Tq,
                                               Tq, tol, p, max_steps, X, Xc, tmp, g, kp, trig,
                                               _SIGN_P, _SIGN_Q, ntup)  # fmt: skip
                    k_ += k2
                    if s != _OK:
                        break
                    c2 = _reflect(r_quarter, X, Xi, W, G, v, u)
                    for i in range(n):
                        for j in range(n):
                            acc = 0.0
                            for l2 in range(n):
                                acc += X[i, l2] * Y[l2, j]
                            W[i, j] = acc
                    Y[:, :] = W
                    e = e * (1.0 + c1) + e2 * (1.0 + c2)
                    kappa = c1 + c2
                if kappa * 2.2e-16 <= tol:
                    X[:, :] = Y
                    ls = 0.0  # the scale cancels in R X^-1 R X
                    break
                md = 0
            M[q, :, :] = X
            status[q] = s
            err[q] = e
            steps[q] = k_
            log_scale[q] = ls


@numba.njit(parallel=True, cache=True)
def _segment_kernel(A0, nz0, ent, a, b, T, tol, order, max_steps, segs, status, ntup):  # pragma: no cover  # fmt: skip
    """segs[q, j] <- Phi((j + 1) T / K, j T / K) of point q, each from the identity (times
    exp(log_scale) of its own renormalization, folded back: a segment is short)."""
    P, K, n = A0.shape[0], segs.shape[1], A0.shape[1]
    E, H, p = a.shape[1], a.shape[2], order
    for q in numba.prange(P):
        X = np.empty((n, n))
        Xc = np.empty((p + 1, n, n))
        tmp = np.empty((n, n))
        g = np.empty((max(E, 1), p + 1))
        kp = np.empty((max(H, 1), p + 1))
        trig = np.empty((max(H, 1), 2))
        w = 2.0 * math.pi / T[q]
        for k in range(H):
            kw = (k + 1) * w
            kp[k, 0] = 1.0
            for j in range(1, p + 1):
                kp[k, j] = kp[k, j - 1] * kw / j
        status[q] = _OK
        for j in range(K):
            s, _e, _k, ls = _integrate(A0[q], nz0, ent, a[q], b[q], w, T[q] * j / K,
                                      T[q] * (j + 1) / K, T[q], tol, p, max_steps, X, Xc, tmp,
                                      g, kp, trig, _SIGN_P, _SIGN_Q, ntup)  # fmt: skip
            f = math.exp(ls)
            for i in range(n):
                for c in range(n):
                    segs[q, j, i, c] = X[i, c] * f
            if s != _OK:
                status[q] = s
                break


def _segmented_trig(system: TrigPolynomialSystem, idx, M, log_scale, trace, rtol, order, max_steps):
    """Log multipliers of the points ``idx`` from K segment matrices (Taylor, each from the
    identity) by :func:`~gyrodyn.stability.floquet.periodic_log_multipliers`; (logs, ok)."""
    n = system.dimension
    K = _segment_count(M, log_scale, trace)
    sub = TrigPolynomialSystem(system.A0[idx], system.C[idx], system.S[idx],
                               system.period_s[idx], (idx.size,), system.truncation[idx])  # fmt: skip
    ent, a, b = _entries(sub)
    segs = np.zeros((idx.size, K, n, n))
    st = np.zeros(idx.size, dtype=np.int8)
    _segment_kernel(sub.A0, _pattern(sub.A0), ent, a, b, sub.period_s, float(rtol), int(order),
                    int(max_steps), segs, st, (0,) * n)  # fmt: skip
    logs = periodic_log_multipliers(segs)
    return logs, (st == _OK) & segments_pass(logs, trace, rtol)


def _entries(system: TrigPolynomialSystem) -> tuple[NDArray, NDArray, NDArray]:
    """Entry form: the (i, l) that vary in time at some point, and their Fourier coefficients
    ``a, b`` of shape (P, E, K) (``A_il(t) = A0_il + sum_k a_k cos(k w t) + b_k sin(k w t)``)."""
    C, S = system.C, system.S
    vary = np.any((C != 0) | (S != 0) | ~np.isfinite(C) | ~np.isfinite(S), axis=(0, 1))
    ent = np.argwhere(vary).astype(np.int64)
    a = np.ascontiguousarray(np.moveaxis(C[:, :, ent[:, 0], ent[:, 1]], 1, 2))
    b = np.ascontiguousarray(np.moveaxis(S[:, :, ent[:, 0], ent[:, 1]], 1, 2))
    return ent.reshape(-1, 2), a, b


def _pattern(A: NDArray) -> NDArray:
    """(i, l) of the entries nonzero at some point (or non-finite), as an int64 array."""
    mask = np.any((A != 0) | ~np.isfinite(A), axis=0)
    return np.argwhere(mask).astype(np.int64).reshape(-1, 2)


def _reversing_symmetry(system: TrigPolynomialSystem, quarter: bool = False) -> NDArray | None:
    """A sign matrix R = diag(r) with ``R A(2c - t) R = -A(t)`` for every point, if any.

    ``c = 0`` (default): under t -> -t cosines are even and sines odd, so the condition is
    ``R A0 R = -A0``, ``R Ck R = -Ck``, ``R Sk R = Sk``. ``c = T/4`` (``quarter``): under
    t -> T/2 - t, ``cos(k w t)`` gains ``(-1)^k`` and ``sin(k w t)`` gains ``-(-1)^k``, so
    ``R Ck R = -(-1)^k Ck`` and ``R Sk R = (-1)^k Sk``. Checked on the exact zero patterns.
    """
    n = system.dimension
    k = np.arange(1, system.harmonics + 1)
    sign_c = -((-1.0) ** k) if quarter else -np.ones(k.size)
    sign_s = (-1.0) ** k if quarter else np.ones(k.size)
    # RR * X = sign * X for every point iff RR = sign on X's nonzero pattern (RR is +-1)
    nz0 = np.any(system.A0 != 0, axis=0)
    nzC = np.any(system.C != 0, axis=0)
    nzS = np.any(system.S != 0, axis=0)
    for bits in range(2 ** (n - 1)):
        r = np.array([1.0] + [(-1.0) ** ((bits >> i) & 1) for i in range(n - 1)])
        RR = r[:, None] * r[None, :]
        if (
            np.all(RR[nz0] == -1.0)
            and np.all((RR[None] == sign_c[:, None, None])[nzC])
            and np.all((RR[None] == sign_s[:, None, None])[nzS])
        ):
            return r
    return None


def monodromy_trig(
    system: TrigPolynomialSystem,
    *,
    rtol: float = 1e-10,
    order: int = 20,
    max_steps: int = 10_000,
    use_symmetry: bool = True,
) -> MonodromyResult:
    """Monodromy matrices of a trigonometric-polynomial system, point by point (compiled).

    Parameters
    ----------
    rtol : float
        Target relative accuracy of each step's truncation (the estimate sums them).
    order : int
        Taylor order p (20 suits rtol 1e-10..1e-14 on these systems).
    use_symmetry : bool
        Where a reversing symmetry ``R A(-t) R = -A(t)`` exists (R a sign matrix; e.g. (4.5)
        on circulations started North, the Mathieu equation), integrate over half the
        period only: ``M = R X(T/2)^-1 R X(T/2)``; where a second one about ``T/4`` exists
        too (``R' A(T/2 - t) R' = -A(t)``; (4.5) again), over a quarter:
        ``X(T/2) = R' X(T/4)^-1 R' X(T/4)``. With the one about T/4 alone (the exact form
        (2.3) on a circulation started North), over [0, T/4] and [T/2, 3T/4]. A point whose
        reflections would lose more than rtol to roundoff (the Perron root of
        ``|X^-1| |X|`` times eps) is integrated over the full period.

    Returns
    -------
    MonodromyResult
        ``steps`` is the largest per-point step count; the Liouville residual uses
        ``int_0^T tr A = T tr A0`` (the harmonics integrate to zero).
    """
    if not (0 < rtol < 1e-2):
        raise InputError("rtol", f"got {rtol!r}", "0 < rtol < 1e-2")
    if not (4 <= order <= 40):
        raise InputError("order", f"got {order!r}", "4 <= order <= 40")
    P, n = system.A0.shape[0], system.dimension
    M = np.empty((P, n, n))
    status = np.zeros(P, dtype=np.int8)
    err = np.zeros(P)
    steps = np.zeros(P, dtype=np.int64)
    log_scale = np.zeros(P)
    ent, a, b = _entries(system)
    r_half = _reversing_symmetry(system) if use_symmetry else None
    r_quarter = _reversing_symmetry(system, quarter=True) if use_symmetry else None
    mode = {(False, False): 0, (True, False): 1, (True, True): 2, (False, True): 3}[
        (r_half is not None, r_quarter is not None)
    ]
    ones = np.ones(n)
    _kernel(system.A0, _pattern(system.A0), ent, a, b, system.period_s, mode,
            ones if r_half is None else r_half, ones if r_quarter is None else r_quarter,
            float(rtol), int(order), int(max_steps), 16, M, status, err, steps, log_scale, (0,) * n)  # fmt: skip
    err = err + system.truncation * system.period_s
    trace = np.trace(system.A0, axis1=-2, axis2=-1) * system.period_s
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        Mf = np.where(np.isfinite(M), M, 0.0)
        sign, logdet = np.linalg.slogdet(Mf)
        liouville = np.abs(sign * np.exp(logdet + n * log_scale - trace) - 1)
    lost = spread_lost(M, log_scale, trace, rtol, status)
    log_rho = None
    if np.any(lost):
        status[lost] = MonodromyStatus.SPREAD_LOST.code
        idx = np.nonzero(lost)[0]
        logs, fixed = _segmented_trig(
            system, idx, M[idx], log_scale[idx], trace[idx], rtol, order, max_steps
        )
        log_rho = np.full((P, n), np.nan, dtype=complex)
        log_rho[idx] = logs
        status[idx[fixed]] = _OK
        log_rho = log_rho.reshape(*system.batch_shape, n)
    shape = system.batch_shape
    return MonodromyResult(
        M.reshape(*shape, n, n),
        status.reshape(shape),
        err.reshape(shape),
        liouville.reshape(shape),
        int(steps.max(initial=0)),
        log_scale.reshape(shape),
        log_rho,
    )
