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
from gyrodyn.stability.floquet import MonodromyResult, MonodromyStatus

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
        cls, A, period_s: ArrayLike, *, max_harmonics: int = 64, tol: float = 1e-14
    ) -> TrigPolynomialSystem:
        """Fourier coefficients of a smooth periodic ``A(t)`` (batched callable), by FFT.

        ``A`` is sampled at ``N = 2 max_harmonics + 2`` times per period (times per point:
        ``t = T j / N``); harmonics above ``max_harmonics`` are dropped and the largest dropped
        or unresolved coefficient is recorded as ``truncation``.
        """
        T = np.asarray(period_s, dtype=float)
        N = 2 * max_harmonics + 2
        samples = np.stack([np.asarray(A(T * (j / N)), dtype=float) for j in range(N)], axis=-3)
        coef = np.fft.rfft(samples, axis=-3) / N  # (..., N//2+1, n, n)
        A0 = coef[..., 0, :, :].real
        K = max_harmonics
        C = 2 * coef[..., 1 : K + 1, :, :].real
        S = -2 * coef[..., 1 : K + 1, :, :].imag
        # the top harmonic measures what the sampling does not resolve
        scale = np.maximum(np.max(np.abs(A0), axis=(-2, -1)), 1e-300)
        tail = np.max(np.abs(coef[..., K + 1 :, :, :]), axis=(-3, -2, -1)) * 2
        used = np.max(np.abs(C) + np.abs(S), axis=(-2, -1))  # (..., K)
        small = np.abs(C) <= tol * scale[..., None, None, None]
        C = np.where(small, 0.0, C)
        S = np.where(np.abs(S) <= tol * scale[..., None, None, None], 0.0, S)
        A0 = np.where(np.abs(A0) <= tol * scale[..., None, None], 0.0, A0)
        used = np.max(np.abs(C) + np.abs(S), axis=(-2, -1))
        keep = int(np.max(np.nonzero(np.any(used > tol * scale[..., None], axis=tuple(range(used.ndim - 1))))[0], initial=-1)) + 1  # fmt: skip
        out = cls.from_coefficients(
            A0, C[..., : max(keep, 1), :, :], S[..., : max(keep, 1), :, :], T
        )
        trunc = np.array(np.broadcast_to(tail, out.batch_shape).reshape(-1))
        fitted = cls(out.A0, out.C, out.S, out.period_s, out.batch_shape, trunc)
        # off-grid probes catch what the grid aliases (a harmonic above N/2 folds onto a low one)
        for frac in (0.1234567, 0.5678901, 0.9012345):
            t = T * frac
            miss = np.abs(np.asarray(A(t), dtype=float) - fitted.matrix(t))
            miss = np.broadcast_to(np.max(miss, axis=(-2, -1)), out.batch_shape).reshape(-1)
            trunc = np.maximum(trunc, miss)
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


@numba.njit(cache=True)
def _product(nz, count, A, X, out):  # pragma: no cover - compiled
    """out = A X over the first ``count`` entries (i, l) of A's nonzero pattern ``nz``."""
    n = X.shape[0]
    for i in range(n):
        for j in range(n):
            out[i, j] = 0.0
    for e in range(count):
        i, l2 = nz[e, 0], nz[e, 1]
        a = A[i, l2]
        for j in range(n):
            out[i, j] += a * X[l2, j]


@numba.njit(cache=True)
def _one_point(
    A0, C, S, nz0, nzC, nzS, cntC, cntS, T_end, T, tol, order, max_steps, M
):  # pragma: no cover
    n = A0.shape[0]
    K = C.shape[0]
    p = order
    w = 2.0 * math.pi / T
    Xc = np.zeros((p + 1, n, n))
    CX = np.zeros((K, p + 1, n, n))
    SX = np.zeros((K, p + 1, n, n))
    tmp = np.zeros((n, n))
    ck = np.zeros((K, p + 1))
    sk = np.zeros((K, p + 1))
    X = np.eye(n)
    t = 0.0
    err = 0.0
    steps = 0
    while t < T_end:
        if steps >= max_steps:
            M[:, :] = X
            return _MAX_STEPS, err, steps
        # Taylor coefficients of cos(k w (t + tau)) and sin(...) in tau
        for k in range(K):
            kw = (k + 1) * w
            c0, s0 = math.cos(kw * t), math.sin(kw * t)
            fac = 1.0
            for j in range(p + 1):
                r = j % 4
                if r == 0:
                    dc, ds = c0, s0
                elif r == 1:
                    dc, ds = -s0, c0
                elif r == 2:
                    dc, ds = -c0, -s0
                else:
                    dc, ds = s0, -c0
                ck[k, j] = fac * dc
                sk[k, j] = fac * ds
                fac *= kw / (j + 1)
        Xc[0, :, :] = X
        for m in range(p):
            # products with the constant matrices, once per order, over their nonzeros
            for k in range(K):
                if cntC[k]:
                    _product(nzC[k], cntC[k], C[k], Xc[m], CX[k, m])
                if cntS[k]:
                    _product(nzS[k], cntS[k], S[k], Xc[m], SX[k, m])
            _product(nz0, nz0.shape[0], A0, Xc[m], tmp)
            for k in range(K):
                if cntC[k]:
                    for j in range(m + 1):
                        c = ck[k, j]
                        for i in range(n):
                            for j2 in range(n):
                                tmp[i, j2] += c * CX[k, m - j, i, j2]
                if cntS[k]:
                    for j in range(m + 1):
                        c = sk[k, j]
                        for i in range(n):
                            for j2 in range(n):
                                tmp[i, j2] += c * SX[k, m - j, i, j2]
            inv = 1.0 / (m + 1)
            for i in range(n):
                for j2 in range(n):
                    Xc[m + 1, i, j2] = tmp[i, j2] * inv
        nX = 0.0
        n1 = 0.0
        n2 = 0.0
        for i in range(n):
            for j2 in range(n):
                nX = max(nX, abs(X[i, j2]))
                n1 = max(n1, abs(Xc[p - 1, i, j2]))
                n2 = max(n2, abs(Xc[p, i, j2]))
        h = T_end - t
        if n1 > 0.0:
            h = min(h, SAFETY * (tol * nX / n1) ** (1.0 / (p - 1)))
        if n2 > 0.0:
            h = min(h, SAFETY * (tol * nX / n2) ** (1.0 / p))
        if not (h > 1e-14 * T) and T_end - t > 1e-14 * T:
            M[:, :] = X
            return _UNDERFLOW, err, steps
        err += (n1 * h ** (p - 1) + n2 * h**p) / nX
        for i in range(n):  # X(t + h) by Horner
            for j2 in range(n):
                y = Xc[p, i, j2]
                for m in range(p - 1, -1, -1):
                    y = y * h + Xc[m, i, j2]
                X[i, j2] = y
        t = t + h if T_end - t > h else T_end
        steps += 1
    M[:, :] = X
    return _OK, err, steps


@numba.njit(parallel=True, cache=True)
def _kernel(A0, C, S, nz0, nzC, nzS, cntC, cntS, rsign, half, T, tol, order, max_steps, M,
            status, err, steps):  # pragma: no cover  # fmt: skip
    for q in numba.prange(A0.shape[0]):
        finite = np.isfinite(T[q]) and np.all(np.isfinite(A0[q]))
        finite = finite and np.all(np.isfinite(C[q])) and np.all(np.isfinite(S[q]))
        if not finite:
            status[q] = _NONFINITE
            err[q] = np.inf
            M[q, :, :] = np.nan
            continue
        T_end = 0.5 * T[q] if half else T[q]
        s, e, k = _one_point(A0[q], C[q], S[q], nz0, nzC, nzS, cntC, cntS, T_end, T[q], tol,
                             order, max_steps, M[q])  # fmt: skip
        if half and s == _OK:
            # reversing symmetry R A(-t) R = -A(t): M = R X(T/2)^-1 R X(T/2)
            Xh = M[q].copy()
            Xi = np.linalg.inv(Xh)
            n = Xh.shape[0]
            for i in range(n):
                for j in range(n):
                    a = 0.0
                    for l2 in range(n):
                        a += rsign[i] * Xi[i, l2] * rsign[l2] * Xh[l2, j]
                    M[q, i, j] = a
            e = 2.0 * e
        status[q] = s
        err[q] = e
        steps[q] = k


def _pattern(A: NDArray) -> NDArray:
    """(i, l) of the entries nonzero at some point (or non-finite), as an int64 array."""
    mask = np.any((A != 0) | ~np.isfinite(A), axis=0)
    return np.argwhere(mask).astype(np.int64)


def _patterns(M: NDArray) -> tuple[NDArray, NDArray]:
    """Nonzero patterns of the K matrices of M (P, K, n, n): padded (K, width, 2), counts (K,)."""
    pats = [_pattern(M[:, k]) for k in range(M.shape[1])]
    width = max((len(p) for p in pats), default=1)
    out = np.zeros((M.shape[1], max(width, 1), 2), dtype=np.int64)
    count = np.zeros(M.shape[1], dtype=np.int64)
    for k, pat in enumerate(pats):
        out[k, : len(pat)] = pat
        count[k] = len(pat)
    return out, count


def _reversing_symmetry(system: TrigPolynomialSystem) -> NDArray | None:
    """A sign matrix R = diag(r) with R A(-t) R = -A(t) for every point, if there is one.

    Under t -> -t the cosine terms are even and the sine terms odd, so the condition is
    ``R A0 R = -A0``, ``R Ck R = -Ck``, ``R Sk R = Sk`` (checked on the exact zero patterns).
    """
    n = system.dimension
    for bits in range(2 ** (n - 1)):
        r = np.array([1.0] + [(-1.0) ** ((bits >> i) & 1) for i in range(n - 1)])
        RR = r[:, None] * r[None, :]
        if (
            np.array_equal(RR * system.A0, -system.A0)
            and np.array_equal(RR * system.C, -system.C)
            and np.array_equal(RR * system.S, system.S)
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
        period only: ``M = R X(T/2)^-1 R X(T/2)``.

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
    nzC, cntC = _patterns(system.C)
    nzS, cntS = _patterns(system.S)
    rsign = _reversing_symmetry(system) if use_symmetry else None
    half = rsign is not None
    _kernel(system.A0, system.C, system.S, _pattern(system.A0), nzC, nzS, cntC, cntS,
            np.ones(n) if rsign is None else rsign, half, system.period_s, float(rtol),
            int(order), int(max_steps), M, status, err, steps)  # fmt: skip
    err = err + system.truncation * system.period_s
    trace = np.trace(system.A0, axis1=-2, axis2=-1) * system.period_s
    with np.errstate(invalid="ignore", over="ignore"):
        liouville = np.abs(np.linalg.det(np.where(np.isfinite(M), M, 0.0)) * np.exp(-trace) - 1)
    shape = system.batch_shape
    return MonodromyResult(
        M.reshape(*shape, n, n),
        status.reshape(shape),
        err.reshape(shape),
        liouville.reshape(shape),
        int(steps.max(initial=0)),
    )
