"""Monodromy matrices of linear periodic systems, batched over parameter points.

A system ``dx/dt = A(t) x`` with ``A(t + T) = A(t)`` is given by a callable ``A(t)`` that
returns the matrices of all parameter points at once, shape ``(..., n, n)``. ``t`` may be a
scalar or an array broadcastable to the batch shape (points with different periods are
integrated over the same normalized time ``sigma = t / T`` in [0, 1]).

The fundamental matrix X(t), X(0) = I (Koshlyakov 1959, eq. (3.6)), is integrated with an
embedded Runge-Kutta pair and a step chosen for every step from the pair's local error
estimate, norm-wise relative to ``||X||`` of each point and maximised over the batch, so that
every point meets ``rtol``. ``tr A`` is integrated alongside, so that the invariant
``det X(T) = exp(int_0^T tr A dt)`` (Liouville) can be checked per point.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.errors import InputError
from gyrodyn.fields import Quantity, to_dataset
from gyrodyn.stability.tableaus import DORMAND_PRINCE_54, Tableau

__all__ = [
    "RK_METHODS",
    "LinearPeriodicSystem",
    "MonodromyResult",
    "MonodromyStatus",
    "Propagation",
    "monodromy",
    "propagate",
]

MatrixFunction = Callable[[NDArray], NDArray]
#: The Runge-Kutta pairs of this engine, by name (``method=`` of :func:`propagate` and
#: :func:`monodromy`). "auto" (the fastest path that meets rtol, Taylor or Runge-Kutta) is
#: not a tableau: it belongs to :func:`gyrodyn.stability.solve.floquet_monodromy`.
RK_METHODS: dict[str, Tableau] = {"dopri5": DORMAND_PRINCE_54}


# Helpers of the results' __repr__ and to_xarray (shared with stability.solve) --------------
def _batch_dims(shape: tuple[int, ...], dims: Sequence[str] | None) -> tuple[str, ...]:
    """Names of the batch axes: the caller's, or ``point_0``, ``point_1``, ..."""
    if dims is None:
        return tuple(f"point_{k}" for k in range(len(shape)))
    dims = tuple(dims)
    if len(dims) != len(shape):
        raise InputError(
            "dims", f"got {len(dims)} names {dims!r}", f"{len(shape)} names for batch shape {shape}"
        )
    return dims


def _batch_text(shape: tuple[int, ...]) -> str:
    """``"single point"`` or ``"batch shape (2, 3), 6 points"``."""
    if shape == ():
        return "single point"
    return f"batch shape {shape}, {math.prod(shape)} points"


def _code_counts(codes: ArrayLike, members: Sequence[enum.Enum]) -> str:
    """``"OK 5, MAX_STEPS 1"``: how many points carry each code (index into ``members``)."""
    codes = np.asarray(codes).ravel()
    parts = [
        f"{m.name} {n}" for k, m in enumerate(members) if (n := int(np.count_nonzero(codes == k)))
    ]
    return ", ".join(parts) or "no points"


def _span(values: ArrayLike, unit: str = "", fmt: str = ".6g") -> str:
    """One value, or ``"min .. max"`` of the finite values of a batch, with its unit."""
    v = np.asarray(values, dtype=float).ravel()
    finite = v[np.isfinite(v)]
    suffix = f" {unit}" if unit else ""
    if v.size == 1:
        return f"{v[0]:{fmt}}{suffix}"
    if finite.size == 0:
        return "nan (no finite value)"
    lo, hi = float(finite.min()), float(finite.max())
    text = f"{lo:{fmt}}{suffix}" if lo == hi else f"{lo:{fmt}} .. {hi:{fmt}}{suffix}"
    return text if finite.size == v.size else f"{text} ({v.size - finite.size} not finite)"


class MonodromyStatus(enum.Enum):
    """Outcome of the integration at one parameter point; the value is the message."""

    OK = "integrated to the requested tolerance"
    NONFINITE = "A(t) returned a non-finite entry at this point"
    MAX_STEPS = "step budget exhausted before the end of the interval"
    STEP_UNDERFLOW = "step size underflow: the tolerance cannot be met in double precision"

    @property
    def code(self) -> int:
        return list(MonodromyStatus).index(self)

    @classmethod
    def from_code(cls, code: int) -> MonodromyStatus:
        return list(cls)[int(code)]


@dataclass(frozen=True)
class LinearPeriodicSystem:
    """``dx/dt = A(t) x`` with ``A`` periodic of period ``period_s``.

    Parameters
    ----------
    matrix : callable
        ``t -> A(t)``, shape ``(*batch_shape, n, n)``; ``t`` scalar or broadcastable to
        ``batch_shape``.
    period_s : array_like
        Period T (s), scalar or of ``batch_shape``.
    dimension : int
        n.
    symplectic_form : ndarray, optional
        A constant skew matrix J, shape ``(n, n)`` or ``(*batch_shape, n, n)``, with
        ``A^T J + J A = 0`` for all t: the system is Hamiltonian and its monodromy matrix M
        satisfies ``M^T J M = J``, hence the characteristic equation is reciprocal.
    name : str
        What the system is, for reports.
    harmonics : int, optional
        Set by a model that knows ``A(t)`` to be exactly a trigonometric polynomial in
        ``2 pi t / T`` with at most this many harmonics (Koshlyakov's (4.5) on a circulation:
        1). The Taylor fast path then takes its Fourier coefficients from ``2 harmonics + 2``
        samples, with no search for the truncation.
    reciprocal : bool, optional
        Whether the characteristic equation of M is reciprocal (its multipliers come in pairs
        ``rho, 1/rho``) at every point. ``None`` (default): exactly when a
        ``symplectic_form`` is given (Hamiltonian). ``True`` declares it without a form
        (e.g. a time-reversible system, ``R A(-t) R = -A(t)``); ``False`` refuses it. For
        n = 4 a reciprocal system gets Lyapunov's verdict (3.8) from
        :func:`~gyrodyn.stability.solve.solve_floquet`, any other the general one.
    """

    matrix: MatrixFunction
    period_s: ArrayLike
    dimension: int
    symplectic_form: NDArray | None = None
    name: str = ""
    harmonics: int | None = None
    reciprocal: bool | None = None

    @property
    def is_reciprocal(self) -> bool:
        """The declared :attr:`reciprocal`, or whether a ``symplectic_form`` is given."""
        if self.reciprocal is not None:
            return bool(self.reciprocal)
        return self.symplectic_form is not None


@dataclass(frozen=True)
class Propagation:
    """Fundamental matrices at requested fractions of the interval.

    Attributes
    ----------
    fractions : ndarray, shape (k,)
        Output points sigma in (0, 1], times ``t = sigma * t_end``.
    matrices : ndarray, shape (k, *batch_shape, n, n)
    log_det : ndarray, shape (k, *batch_shape)
        ``int_0^t tr A`` at the output points.
    status : ndarray of int, shape batch_shape
        :class:`MonodromyStatus` codes.
    error_estimate : ndarray, shape batch_shape
        Sum of the accepted local error estimates relative to ``||X||`` (max-norm): an
        estimate of the global relative error of X at the end.
    steps : int
        Accepted steps (common to the batch).
    """

    fractions: NDArray
    matrices: NDArray
    log_det: NDArray
    status: NDArray
    error_estimate: NDArray
    steps: int

    def statuses(self) -> NDArray:
        """Status of each point as :class:`MonodromyStatus` members (object array)."""
        return np.vectorize(MonodromyStatus.from_code, otypes=[object])(self.status)


@dataclass(frozen=True)
class MonodromyResult:
    """Monodromy matrices ``M = X(T)`` of a batch of periodic systems.

    Attributes
    ----------
    matrix : ndarray, shape (*batch_shape, n, n)
        ``M``, or at points with ``log_scale > 0`` the finite ``M exp(-log_scale)``.
    status : ndarray of int, shape batch_shape
        :class:`MonodromyStatus` codes; :meth:`statuses` gives the members.
    error_estimate : ndarray, shape batch_shape
        Estimated relative error of ``M`` (max-norm).
    liouville_residual : ndarray, shape batch_shape
        ``|det M - exp(int_0^T tr A)| / exp(int_0^T tr A)``.
    steps : int
    log_scale : ndarray, shape batch_shape, optional
        ``M = matrix * exp(log_scale)``: nonzero only where M itself would overflow (the
        engine renormalizes X on the way); ``None`` means zero everywhere.
    """

    matrix: NDArray
    status: NDArray
    error_estimate: NDArray
    liouville_residual: NDArray
    steps: int
    log_scale: NDArray | None = None

    def log_multipliers(self) -> NDArray:
        """``log rho`` of the eigenvalues of M, complex, shape (..., n), by decreasing modulus.

        Exact in log form where M overflows: ``log rho = log_scale + log eig(matrix)``.
        """
        M = np.where(np.isfinite(self.matrix), self.matrix, np.nan)
        finite = np.all(np.isfinite(M), axis=(-2, -1))
        rho = np.full(M.shape[:-1], np.nan, dtype=complex)
        if np.any(finite):
            rho[finite] = np.linalg.eigvals(M[finite])
        with np.errstate(divide="ignore", invalid="ignore"):
            logs = np.log(np.abs(rho)) + 1j * np.angle(rho)
        if self.log_scale is not None:
            logs = logs + np.asarray(self.log_scale)[..., None]
        order = np.argsort(-np.nan_to_num(logs.real, nan=-np.inf), axis=-1)
        return np.take_along_axis(logs, order, axis=-1)

    @property
    def ok(self) -> NDArray:
        return self.status == MonodromyStatus.OK.code

    def statuses(self) -> NDArray:
        return np.vectorize(MonodromyStatus.from_code, otypes=[object])(self.status)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch of parameter points (``()`` for one point)."""
        return tuple(np.shape(self.matrix)[:-2])

    def __repr__(self) -> str:
        shape = self.batch_shape
        n = np.shape(self.matrix)[-1]
        lines = [f"MonodromyResult(n = {n}, {_batch_text(shape)}, {self.steps} steps)"]
        if shape == ():
            status = self.statuses().item()
            lines.append(f"  status: {status.name} ({status.value})")
        else:
            lines.append(f"  status: {_code_counts(self.status, list(MonodromyStatus))}")
        lines.append(f"  error estimate: {_span(self.error_estimate, fmt='.2e')} (relative)")
        lines.append(f"  Liouville residual: {_span(self.liouville_residual, fmt='.2e')}")
        if shape == ():
            # one point: its multipliers are cheap; a batch would need eigvals of every point
            with np.errstate(over="ignore"):
                modulus = np.exp(self.log_multipliers().real)
            lines.append("  |rho|: " + ", ".join(f"{r:.6g}" for r in modulus))
        if self.log_scale is not None and np.any(np.asarray(self.log_scale) != 0):
            lines.append(f"  log_scale: {_span(self.log_scale)} (M = matrix exp(log_scale))")
        return "\n".join(lines)

    def to_xarray(self, dims: Sequence[str] | None = None):
        """The monodromy matrices and checks as an ``xarray.Dataset``.

        Parameters
        ----------
        dims : sequence of str, optional
            Names of the batch axes; ``point_0``, ``point_1``, ... if omitted.

        Returns
        -------
        xarray.Dataset
            ``monodromy`` (dims ``(*dims, "row", "column")``), ``log_scale``, ``status``,
            ``error_estimate``, ``liouville_residual``; every variable has ``units`` and
            ``long_name``; ``steps`` is an attribute.
        """
        d = _batch_dims(self.batch_shape, dims)
        return to_dataset(
            self, _MONODROMY_QUANTITIES, batch_dims=d, attrs={"steps": int(self.steps)}
        )


def _log_scale_values(res: MonodromyResult) -> NDArray:
    shape = res.batch_shape
    log_scale = np.zeros(shape) if res.log_scale is None else res.log_scale
    return np.broadcast_to(np.asarray(log_scale, dtype=float), shape)


#: The exported quantities of :meth:`MonodromyResult.to_xarray`, declared once.
_MONODROMY_QUANTITIES = (
    Quantity(
        "monodromy", "1", "monodromy matrix M = X(T) (times exp(-log_scale))",
        (..., "row", "column"), lambda r: np.asarray(r.matrix),
    ),
    Quantity("log_scale", "1", "M = monodromy * exp(log_scale)", (...,), _log_scale_values),
    Quantity(
        "status", "1", "integration status", (...,), lambda r: np.asarray(r.status),
        flags=MonodromyStatus,
    ),
    Quantity(
        "error_estimate", "1", "estimated relative error of M (max-norm)", (...,),
        lambda r: np.asarray(r.error_estimate, dtype=float),
    ),
    Quantity(
        "liouville_residual", "1", "|det M - exp(int tr A)| / exp(int tr A)", (...,),
        lambda r: np.asarray(r.liouville_residual, dtype=float),
    ),
)  # fmt: skip


def _max_abs(x: NDArray) -> NDArray:
    return np.max(np.abs(x), axis=(-2, -1))


def _tableau(method: str) -> Tableau:
    """The Runge-Kutta pair named ``method``; "auto" and unknown names are refused."""
    if method in RK_METHODS:
        return RK_METHODS[method]
    allowed = " or ".join(repr(m) for m in RK_METHODS)
    if method == "auto":
        raise InputError(
            "method",
            "'auto' is not a Runge-Kutta method of this engine",
            allowed,
            "For the fastest path that meets rtol (Taylor or Runge-Kutta) call "
            "gyrodyn.stability.floquet_monodromy or solve_floquet with method='auto'",
        )
    raise InputError("method", f"got {method!r}", allowed)


def propagate(
    A: MatrixFunction,
    t_end: ArrayLike,
    *,
    fractions: ArrayLike = (1.0,),
    rtol: float = 1e-10,
    atol: float | None = None,
    method: str = "dopri5",
    max_steps: int = 200_000,
    batch_shape: tuple[int, ...] | None = None,
) -> Propagation:
    """Integrate ``dX/dt = A(t) X``, ``X(0) = I`` over ``[0, t_end]`` for a batch of systems.

    Parameters
    ----------
    A : callable
        ``t -> (*batch_shape, n, n)``.
    t_end : array_like
        End of the interval (s), scalar or broadcastable to the batch shape.
    fractions : array_like
        Increasing output points in (0, 1] (fractions of ``t_end``); steps land on them.
    rtol : float
        Relative tolerance on each step's local error, norm-wise in ``||X||``.
    atol : float, optional
        Absolute floor of the error scale; default ``rtol * 1e-3``.
    method : {"dopri5"}
        The Runge-Kutta pair (:data:`RK_METHODS`): "dopri5", Dormand-Prince 5(4). "auto" is
        refused here: the choice between the Taylor fast path and this engine is
        :func:`~gyrodyn.stability.solve.floquet_monodromy`'s (and ``solve_floquet``'s).
    max_steps : int
    batch_shape : tuple, optional
        Known batch shape; found from ``A(0)`` otherwise.

    Returns
    -------
    Propagation
    """
    tab = _tableau(method)
    if not (0 < rtol < 1):
        raise InputError("rtol", f"got {rtol!r}", "0 < rtol < 1")
    atol = rtol * 1e-3 if atol is None else atol
    fr = np.asarray(fractions, dtype=float).ravel()
    if fr.size == 0 or np.any(np.diff(fr) <= 0) or fr[0] <= 0 or fr[-1] > 1:
        raise InputError("fractions", f"got {fr!r}", "increasing values in (0, 1]")
    t_end = np.asarray(t_end, dtype=float)
    if np.any(~np.isfinite(t_end)) or np.any(t_end <= 0):
        raise InputError(
            "period",
            f"got {t_end[~np.isfinite(t_end) | (t_end <= 0)].ravel()[:1]}",
            "finite and > 0 s",
        )

    A0 = np.asarray(A(0.0 * t_end), dtype=float)
    n = A0.shape[-1]
    shape = np.broadcast_shapes(A0.shape[:-2], t_end.shape) if batch_shape is None else batch_shape
    scale_t = np.broadcast_to(t_end, shape)[..., None, None]

    def rhs(sigma: float) -> tuple[NDArray, NDArray]:
        a = np.broadcast_to(np.asarray(A(sigma * t_end), dtype=float), (*shape, n, n))
        return a * scale_t

    X = np.broadcast_to(np.eye(n), (*shape, n, n)).copy()
    log_det = np.zeros(shape)
    status = np.zeros(shape, dtype=np.int8)
    err_sum = np.zeros(shape)
    alive = np.ones(shape, dtype=bool)
    out_m = np.empty((fr.size, *shape, n, n))
    out_ld = np.empty((fr.size, *shape))

    s_stages = tab.stages
    k = [None] * s_stages
    kt = [None] * s_stages
    sigma, h = 0.0, min(0.01, fr[0])
    next_out, steps, safety = 0, 0, 0.9
    exponent = -1.0 / (tab.error_order + 1)
    first = rhs(0.0)
    # points that went non-finite are frozen and excluded from step control; their nan must
    # not raise floating-point warnings for the healthy points
    with np.errstate(invalid="ignore", over="ignore"):
        while next_out < fr.size:
            if steps >= max_steps:
                status[alive] = MonodromyStatus.MAX_STEPS.code
                out_m[next_out:] = np.nan
                out_ld[next_out:] = np.nan
                break
            target = fr[next_out]
            h = min(h, target - sigma)
            # stages; k_i = A_i X_i, with A at sigma + c_i h
            for i in range(s_stages):
                Ai = first if i == 0 else rhs(sigma + tab.c[i] * h)
                Xi = X
                for j in range(i):
                    if tab.a[i, j] != 0.0:
                        Xi = Xi + (h * tab.a[i, j]) * k[j]
                k[i] = Ai @ Xi
                kt[i] = np.trace(Ai, axis1=-2, axis2=-1)
                last_A = Ai
            bad = alive & ~np.all(np.isfinite(np.stack(k)), axis=(0, -2, -1))
            if np.any(bad):
                status[bad] = MonodromyStatus.NONFINITE.code
                alive &= ~bad
            X_new = X + h * sum(tab.b[i] * k[i] for i in range(s_stages) if tab.b[i] != 0)
            err = h * sum((tab.b[i] - tab.b_hat[i]) * k[i] for i in range(s_stages))
            scale = atol + rtol * np.maximum(_max_abs(X), _max_abs(X_new))
            ratio = np.where(alive, _max_abs(err) / scale, 0.0)
            worst = float(np.max(ratio)) if ratio.size else 0.0
            if not np.isfinite(worst):
                worst = 1e10
            if worst <= 1.0:
                sigma += h
                X = np.where(alive[..., None, None], X_new, np.nan)
                log_det = log_det + h * sum(tab.b[i] * kt[i] for i in range(s_stages))
                err_sum += np.where(alive, _max_abs(err) / np.maximum(_max_abs(X_new), 1e-300), 0.0)
                steps += 1
                # the last node is c = 1 in the pairs used here: its A is A at the new sigma
                first = last_A if tab.c[-1] == 1.0 else rhs(sigma)
                if abs(sigma - target) <= 1e-14:
                    sigma = target
                    out_m[next_out] = X
                    out_ld[next_out] = log_det
                    next_out += 1
                factor = 5.0 if worst == 0 else min(5.0, safety * worst**exponent)
            else:
                factor = max(0.2, safety * worst**exponent)
            h = h * factor
            if h < 1e-14 * max(sigma, 1e-3):
                status[alive] = MonodromyStatus.STEP_UNDERFLOW.code
                out_m[next_out:] = np.nan
                out_ld[next_out:] = np.nan
                break
    return Propagation(fr, out_m, out_ld, status, err_sum, steps)


def monodromy(
    A: MatrixFunction,
    period: ArrayLike,
    *,
    rtol: float = 1e-10,
    atol: float | None = None,
    method: str = "dopri5",
    max_steps: int = 200_000,
) -> MonodromyResult:
    """Monodromy matrices ``M = X(T)`` of ``dx/dt = A(t) x`` for a batch of systems.

    Parameters
    ----------
    A : callable
        ``t -> (*batch_shape, n, n)``, one time (scalar or per point) for all points.
    period : float or array_like
        Period T (s), broadcastable to the batch shape.
    rtol, atol, method, max_steps
        See :func:`propagate`: ``method`` names a Runge-Kutta pair (default "dopri5"); for
        "auto" (Taylor where it meets rtol) use
        :func:`~gyrodyn.stability.solve.floquet_monodromy`.

    Returns
    -------
    MonodromyResult
        ``matrix`` of shape ``(*batch_shape, n, n)`` with per-point status, error estimate
        and the Liouville residual ``|det M / exp(int tr A) - 1|``.
    """
    prop = propagate(A, period, rtol=rtol, atol=atol, method=method, max_steps=max_steps)
    M = prop.matrices[-1]
    with np.errstate(invalid="ignore", over="ignore"):
        liouville = np.abs(np.linalg.det(M) * np.exp(-prop.log_det[-1]) - 1.0)
    return MonodromyResult(M, prop.status, prop.error_estimate, liouville, prop.steps)
