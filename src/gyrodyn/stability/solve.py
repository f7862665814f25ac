"""Floquet analysis of a linear periodic system: problem -> :func:`solve_floquet` -> solution."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.errors import InputError
from gyrodyn.stability.floquet import (
    LinearPeriodicSystem,
    MonodromyResult,
    MonodromyStatus,
    _batch_dims,
    _batch_text,
    _code_counts,
    _span,
    monodromy,
    propagate,
)
from gyrodyn.stability.lyapunov import (
    ReciprocalVerdict,
    boundary_distance,
    classify_reciprocal,
    reciprocal_invariants,
    reciprocal_multipliers,
    reciprocity_residual,
    symplecticity_residual,
    verdicts,
)
from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig
from gyrodyn.stability.verdict import floquet_verdict

__all__ = [
    "FloquetSolution",
    "amplification_history",
    "floquet_monodromy",
    "max_amplification",
    "solve_floquet",
]

#: Harmonics of the first Fourier probe, and of the second, beyond which "auto" leaves the
#: Taylor path for the Runge-Kutta engine (A(t) then is not smooth enough to be worth it).
AUTO_MAX_HARMONICS = 8
MAX_HARMONICS = 64


def floquet_monodromy(
    system: LinearPeriodicSystem, *, rtol: float = 1e-10, method: str = "auto"
) -> MonodromyResult:
    """Monodromy matrices by the best available path.

    A system that declares its harmonics (:attr:`LinearPeriodicSystem.harmonics`, at most 64)
    goes straight to the Taylor path with exact coefficients under "auto" and "taylor".
    ``method="taylor"``: the structured fast path (:mod:`gyrodyn.stability.taylor`) on the
    Fourier form of A(t); refused if A(t) is not a trigonometric polynomial (to rtol) with at
    most 64 harmonics. ``"auto"``: Taylor when A(t) is resolved by ``AUTO_MAX_HARMONICS``,
    32 or ``MAX_HARMONICS`` harmonics (probed in turn), else the batched Runge-Kutta engine
    (:func:`monodromy`). ``"dopri5"`` goes to :func:`monodromy` directly (the Runge-Kutta
    engine, for A(t) with corners, such as leg sequences).
    """
    if method in ("auto", "taylor") and system.harmonics is not None and system.harmonics <= 64:
        trig = TrigPolynomialSystem.from_function(
            system.matrix, system.period_s, max_harmonics=max(system.harmonics, 1), exact=True
        )
        return monodromy_trig(trig, rtol=rtol)
    if method in ("auto", "taylor"):
        # a cheap probe first; analytic A(t) (e.g. the exact form (2.3)) need more harmonics
        for K in (AUTO_MAX_HARMONICS, 32, MAX_HARMONICS):
            trig = TrigPolynomialSystem.from_function(
                system.matrix, system.period_s, max_harmonics=K
            )
            if bool(np.all(trig.truncation * trig.period_s <= 0.01 * rtol)):
                return monodromy_trig(trig, rtol=rtol)
        if method == "taylor":
            raise InputError(
                "method",
                f"A(t) is not a trigonometric polynomial with <= {MAX_HARMONICS} harmonics to "
                "within rtol",
                "method='auto' or a Runge-Kutta method",
            )
        method = "auto"
    return monodromy(system.matrix, system.period_s, rtol=rtol, method=method)


@dataclass(frozen=True)
class FloquetSolution:
    """Floquet analysis of a batch of 4x4 Hamiltonian periodic systems.

    Attributes
    ----------
    system : LinearPeriodicSystem
    monodromy : MonodromyResult
    multipliers : ndarray, complex, shape (..., 4)
        Eigenvalues of M, sorted by decreasing modulus.
    A1, A2 : ndarray, shape (...)
        Lyapunov's invariants (3.9)-(3.10).
    verdict : ndarray of int8, shape (...)
        :class:`ReciprocalVerdict` codes from (3.8), with the integration error as the
        uncertainty of A1, A2.
    growth_rate : ndarray, shape (...)
        ``max log|rho| / T`` (1/s); 0 on the stable side.
    reciprocity_residual, symplecticity_residual : ndarray, shape (...)
        Invariant checks (``nan`` where no symplectic form is known).
    """

    system: LinearPeriodicSystem
    monodromy: MonodromyResult
    multipliers: NDArray
    A1: NDArray
    A2: NDArray
    verdict: NDArray
    growth_rate: NDArray
    reciprocity_residual: NDArray
    symplecticity_residual: NDArray
    log_rho: NDArray | None = None

    @property
    def log_multipliers(self) -> NDArray:
        """``log rho = log|rho| + i arg rho`` (complex, shape (..., 4)); finite also where
        rho itself overflows (growth past e^230 over one period)."""
        if self.log_rho is not None:
            return self.log_rho
        with np.errstate(divide="ignore"):
            return np.log(np.abs(self.multipliers)) + 1j * np.angle(self.multipliers)

    @property
    def characteristic_exponents(self) -> NDArray:
        """Floquet exponents ``log(rho) / T`` (1/s; imaginary parts modulo 2 pi / T)."""
        T = np.asarray(self.system.period_s, dtype=float)[..., None]
        return self.log_multipliers / T

    @property
    def general_verdict(self) -> NDArray:
        """:class:`~gyrodyn.stability.verdict.FloquetVerdict` codes from the multipliers and,
        for Hamiltonian systems, their Krein signatures; the multipliers' uncertainty is taken
        as 100 times the integration error estimate (at least 1e-9)."""
        tol = np.maximum(100 * np.asarray(self.monodromy.error_estimate, dtype=float), 1e-9)
        return floquet_verdict(
            self.monodromy.matrix,
            tol=tol,
            symplectic_form=self.system.symplectic_form,
            multipliers=self.multipliers,
        )

    @property
    def boundary_distance(self) -> NDArray:
        """Signed distance of (A1, A2) to the boundary of (3.8), > 0 inside."""
        return boundary_distance(self.A1, self.A2)

    @property
    def stable(self) -> NDArray:
        """True where (3.8) holds beyond the numerical error."""
        return self.verdict == ReciprocalVerdict.STABLE.code

    def verdicts(self) -> NDArray:
        """Verdicts as :class:`ReciprocalVerdict` members."""
        return verdicts(self.verdict)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch of parameter points (``()`` for one point)."""
        return tuple(np.shape(self.A1))

    def __repr__(self) -> str:
        shape = self.batch_shape
        name = self.system.name or "linear periodic system"
        lines = [f"FloquetSolution({name}; {_batch_text(shape)})"]
        lines.append(f"  period T: {_span(self.system.period_s, 's')}")
        if shape == ():
            v = self.verdicts().item()
            status = self.monodromy.statuses().item()
            lines += [
                f"  verdict: {v.name} ({v.value})",
                "  multipliers: " + ", ".join(f"{r:.6g}" for r in self.multipliers),
                "  |rho|: " + ", ".join(f"{abs(r):.6g}" for r in self.multipliers),
                f"  A1 = {float(self.A1):.10g}, A2 = {float(self.A2):.10g} (Lyapunov (3.9)-(3.10));"
                f" boundary distance {float(self.boundary_distance):.4g}",
                f"  growth rate: {float(self.growth_rate):.6g} 1/s",
                f"  monodromy: {status.name}, error estimate "
                f"{float(self.monodromy.error_estimate):.2e}, {self.monodromy.steps} steps",
            ]
        else:
            lines += [
                f"  verdicts: {_code_counts(self.verdict, list(ReciprocalVerdict))}",
                f"  max |rho|: {_span(np.abs(self.multipliers[..., 0]))}",
                f"  A1: {_span(self.A1)}; A2: {_span(self.A2)}",
                f"  growth rate: {_span(self.growth_rate, '1/s')}",
                f"  monodromy: {_code_counts(self.monodromy.status, list(MonodromyStatus))}; error "
                f"estimate {_span(self.monodromy.error_estimate, fmt='.2e')}",
            ]
        return "\n".join(lines)

    def to_xarray(self, dims: Sequence[str] | None = None):
        """The solution as an ``xarray.Dataset``.

        Parameters
        ----------
        dims : sequence of str, optional
            Names of the batch axes; ``point_0``, ``point_1``, ... if omitted.

        Returns
        -------
        xarray.Dataset
            Per point: ``T`` (the period), ``A1``, ``A2``, ``boundary_distance``, ``verdict`` (codes,
            with ``flag_meanings``), ``growth_rate``, the residuals, and the monodromy data of
            :meth:`MonodromyResult.to_xarray`; per point and multiplier (dim ``multiplier``,
            by decreasing modulus): ``multiplier_real``, ``multiplier_imag``,
            ``multiplier_abs``, ``multiplier_angle``. Every variable has ``units`` and
            ``long_name``.
        """
        import xarray as xr

        shape = self.batch_shape
        d = _batch_dims(shape, dims)
        dm = (*d, "multiplier")
        rho = np.asarray(self.multipliers)
        one = "1"
        data = {
            "T": (
                d,
                np.broadcast_to(np.asarray(self.system.period_s, dtype=float), shape),
                {"units": "s", "long_name": "period of A(t)"},
            ),
            "multiplier_real": (dm, rho.real, {"units": one, "long_name": "Re rho"}),
            "multiplier_imag": (dm, rho.imag, {"units": one, "long_name": "Im rho"}),
            "multiplier_abs": (dm, np.abs(rho), {"units": one, "long_name": "|rho|"}),
            "multiplier_angle": (dm, np.angle(rho), {"units": "rad", "long_name": "arg rho"}),
            "A1": (d, np.asarray(self.A1), {"units": one, "long_name": "Lyapunov's A1 (3.9)"}),
            "A2": (d, np.asarray(self.A2), {"units": one, "long_name": "Lyapunov's A2 (3.10)"}),
            "boundary_distance": (
                d,
                np.asarray(self.boundary_distance),
                {"units": one, "long_name": "signed distance to the boundary of (3.8), > 0 inside"},
            ),
            "verdict": (
                d,
                np.asarray(self.verdict),
                {
                    "units": one,
                    "long_name": "Lyapunov verdict (3.8)",
                    "flag_values": list(range(len(ReciprocalVerdict))),
                    "flag_meanings": " ".join(v.name for v in ReciprocalVerdict),
                },
            ),
            "growth_rate": (
                d,
                np.asarray(self.growth_rate),
                {"units": "1/s", "long_name": "max log|rho| / T (0 on the stable side)"},
            ),
            "reciprocity_residual": (
                d,
                np.asarray(self.reciprocity_residual),
                {"units": one, "long_name": "reciprocity residual of det(rho I - M)"},
            ),
            "symplecticity_residual": (
                d,
                np.asarray(self.symplecticity_residual),
                {"units": one, "long_name": "symplecticity residual of M (nan: no form known)"},
            ),
        }
        coords = {
            "multiplier": (
                "multiplier",
                np.arange(rho.shape[-1]),
                {"units": one, "long_name": "multiplier index, by decreasing |rho|"},
            )
        }
        ds = xr.Dataset(data, coords=coords, attrs={"system": self.system.name})
        return ds.merge(self.monodromy.to_xarray(d), combine_attrs="no_conflicts")

    def plot(self, *, ax=None, title: str | None = None):
        """The multipliers against the unit circle (:func:`gyrodyn.plotting.floquet.plot_multipliers`).

        One marker set per point (a legend for up to 10 points); returns ``(fig, ax)``.
        """
        # plotting is a higher layer: imported here, so that stability never needs matplotlib
        from gyrodyn.plotting.floquet import plot_multipliers

        rows = np.asarray(self.multipliers).reshape(-1, np.shape(self.multipliers)[-1])
        codes = np.asarray(self.verdict).ravel()
        names = [v.name for v in ReciprocalVerdict]
        if self.batch_shape == ():
            labels = [names[int(codes[0])]]
        elif rows.shape[0] <= 10:
            idx = np.ndindex(self.batch_shape)
            labels = [f"point {i}: {names[int(c)]}" for i, c in zip(idx, codes, strict=True)]
        else:
            labels = None
        return plot_multipliers(rows, labels=labels, ax=ax, title=title or self.system.name or None)


def solve_floquet(
    system: LinearPeriodicSystem, *, rtol: float = 1e-10, method: str = "auto"
) -> FloquetSolution:
    """Monodromy matrix, multipliers, Lyapunov invariants and verdict of a 4x4 system.

    Parameters
    ----------
    system : LinearPeriodicSystem
        Dimension 4 with a reciprocal characteristic equation (Hamiltonian, see
        ``symplectic_form``); the verdict is Lyapunov's (3.8).
    rtol : float
        Integration tolerance; the estimated error of M (scaled by ``||M||``) is the
        uncertainty under which a point near a boundary of (3.8) stays undecided.
    """
    if system.dimension != 4:
        raise InputError(
            "system.dimension",
            f"got n = {system.dimension}",
            "n = 4 (Lyapunov's reciprocal criterion (3.8) is for 4x4 systems)",
        )
    res = floquet_monodromy(system, rtol=rtol, method=method)
    M = res.matrix
    A1, A2 = reciprocal_invariants(M)
    norm = np.max(np.abs(M), axis=(-2, -1))
    # A1 is a sum of 4 entries, A2 of 12 products: scale the relative error accordingly
    uncertainty = 12 * np.maximum(res.error_estimate, 1e-15) * np.maximum(norm, 1.0) ** 2
    verdict = classify_reciprocal(A1, A2, uncertainty)
    if system.symplectic_form is not None:
        # M is symplectic: its multipliers are the roots of the reciprocal equation (3.8 ff.)
        # in A1, A2, with exact reciprocal pairs (and 4x cheaper than a general eigensolver)
        mult = reciprocal_multipliers(A1, A2)
        mult = np.where(np.all(np.isfinite(M), axis=(-2, -1))[..., None], mult, np.nan)
    else:
        mult = np.linalg.eigvals(np.where(np.isfinite(M), M, 0.0))
    order = np.argsort(-np.abs(mult), axis=-1)
    mult = np.take_along_axis(mult, order, axis=-1)
    with np.errstate(divide="ignore"):
        log_rho = np.log(np.abs(mult)) + 1j * np.angle(mult)
    scale = np.broadcast_to(
        np.asarray(0.0 if res.log_scale is None else res.log_scale, dtype=float), A1.shape
    )
    if np.any(scale > 0):
        A1, A2, mult, log_rho, verdict = _rescaled(
            res, scale, A1, A2, mult, log_rho, verdict, system.symplectic_form is not None
        )
    period = np.broadcast_to(np.asarray(system.period_s, dtype=float), A1.shape)
    growth = np.maximum(log_rho[..., 0].real, 0.0) / period
    growth = np.where(verdict == ReciprocalVerdict.STABLE.code, 0.0, growth)
    if system.symplectic_form is not None:
        symp = symplecticity_residual(M, system.symplectic_form)
    else:
        symp = np.full(A1.shape, np.nan)
    recip = reciprocity_residual(M)
    if np.any(scale > 0):  # M exp(-s) is neither symplectic nor reciprocal: no check there
        recip, symp = (np.where(scale > 0, np.nan, r) for r in (recip, symp))
    return FloquetSolution(system, res, mult, A1, A2, verdict, growth, recip, symp, log_rho)


def _rescaled(res, scale, A1, A2, mult, log_rho, verdict, symplectic: bool):
    """Points whose monodromy matrix is stored as ``M exp(-scale)`` (it would overflow).

    There ``A1 = -tr M`` and ``A2`` scale by ``e^s`` and ``e^(2s)`` (and may be +-inf), the
    multipliers are ``e^s eig(M exp(-s))`` in log form, and the point is unstable: a matrix
    past 1e100 cannot have its multipliers on the unit circle in double precision. For a
    symplectic M the small multipliers are lost in the scaled matrix; they are the
    reciprocals of the large ones, ``log(1/rho) = -log rho``.
    """
    big = scale > 0
    A1, A2, mult, log_rho, verdict = (np.array(a) for a in (A1, A2, mult, log_rho, verdict))
    s = scale[big]
    with np.errstate(over="ignore", invalid="ignore"):
        A1[big] = A1[big] * np.exp(s)
        A2[big] = A2[big] * np.exp(2 * s)
    logs = res.log_multipliers()[big]  # log eig of the stored matrix + log_scale
    logs = np.take_along_axis(logs, np.argsort(-logs.real, axis=-1), axis=-1)
    if symplectic:
        logs = np.stack([logs[:, 0], logs[:, 1], -logs[:, 1], -logs[:, 0]], axis=-1)
    log_rho[big] = logs
    with np.errstate(over="ignore"):
        mult[big] = np.exp(logs)
    top = logs[:, 0]
    V = ReciprocalVerdict
    # the type of instability from the largest multiplier's direction
    arg = np.abs(top.imag)
    codes = np.where(arg < 1e-6, V.UNSTABLE_REAL_POSITIVE.code,
                     np.where(np.pi - arg < 1e-6, V.UNSTABLE_REAL_NEGATIVE.code,
                              V.UNSTABLE_COMPLEX.code))  # fmt: skip
    verdict[big] = codes
    return A1, A2, mult, log_rho, verdict


def amplification_history(
    system: LinearPeriodicSystem,
    t_end: float | NDArray,
    *,
    weights: NDArray | None = None,
    samples: int = 240,
    rtol: float = 1e-10,
) -> tuple[NDArray, NDArray, NDArray]:
    """``||W X(t) W^-1||_2`` on ``samples`` equal steps of ``(0, t_end]``, and X itself.

    The worst case over all initial states of ``||x(t)||_W / ||x(0)||_W`` with
    ``||x||_W = ||W x||_2`` (Koshlyakov 1959, sect. 5: growth over a finite interval).

    Parameters
    ----------
    system : LinearPeriodicSystem
    t_end : float or ndarray
        End of the interval (s), e.g. half a circulation ``pi / omega``.
    weights : ndarray, shape (..., n), optional
        Diagonal of W; identity if omitted.
    samples : int
        Number of equally spaced output times after t = 0.

    Returns
    -------
    fractions : ndarray, shape (samples,)
        ``t / t_end`` of the outputs.
    amplification : ndarray, shape (samples, ...)
    X : ndarray, shape (samples, ..., n, n)
        The fundamental matrix at those times (unweighted).
    """
    fractions = np.arange(1, samples + 1) / samples
    X = propagate(system.matrix, t_end, fractions=fractions, rtol=rtol).matrices
    WX = X
    if weights is not None:
        w = np.asarray(weights, dtype=float)
        WX = w[..., :, None] * X / w[..., None, :]
    return fractions, np.linalg.norm(WX, ord=2, axis=(-2, -1)), X


def max_amplification(
    system: LinearPeriodicSystem,
    t_end: float | NDArray,
    *,
    weights: NDArray | None = None,
    samples: int = 240,
    rtol: float = 1e-10,
) -> tuple[NDArray, NDArray]:
    """Largest amplification ``max_t ||W X(t) W^-1||_2`` over ``[0, t_end]``
    (:func:`amplification_history` at its maximum).

    Returns
    -------
    amplification : ndarray, shape (...)
    t_at_max : ndarray, shape (...)
        Time (s) at which it is reached.
    """
    fractions, norms, _ = amplification_history(
        system, t_end, weights=weights, samples=samples, rtol=rtol
    )
    k = np.argmax(norms, axis=0)
    amp = np.take_along_axis(norms, k[None], axis=0)[0]
    return np.maximum(amp, 1.0), fractions[k] * np.asarray(t_end, dtype=float)
