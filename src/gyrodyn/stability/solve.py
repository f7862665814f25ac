"""Floquet analysis of a linear periodic system: problem -> :func:`solve_floquet` -> solution.

Any dimension n: the multipliers, exponents, growth rate and the general verdict
(:mod:`gyrodyn.stability.verdict`) always; for a 4x4 system with a reciprocal characteristic
equation (Hamiltonian) also Lyapunov's invariants and verdict (3.8)
(:mod:`gyrodyn.stability.lyapunov`), which is then the verdict that applies.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from gyrodyn.errors import InputError
from gyrodyn.fields import Quantity, to_dataset
from gyrodyn.stability.floquet import (
    RK_METHODS,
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
    invariants_uncertainty,
    reciprocal_invariants,
    reciprocal_multipliers,
    reciprocity_residual,
    symplecticity_residual,
    verdicts,
)
from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig
from gyrodyn.stability.verdict import FloquetVerdict, floquet_verdict

__all__ = [
    "FLOQUET_METHODS",
    "VERDICT_LABELS",
    "FloquetSolution",
    "amplification_history",
    "floquet_monodromy",
    "max_amplification",
    "solve_floquet",
]

#: Harmonics of the Fourier probes of an opaque A(t), in turn (each costs 2 K + 5 calls of
#: A over the batch); beyond the last, "auto" leaves the Taylor path for the Runge-Kutta
#: engine (A(t) then is not smooth enough to be worth it).
AUTO_PROBES = (2, 8, 32, 64)
MAX_HARMONICS = AUTO_PROBES[-1]

#: ``method=`` of :func:`floquet_monodromy` and :func:`solve_floquet`: "auto" (the fastest
#: path that meets rtol), "taylor" (insist on the Taylor fast path), or a Runge-Kutta pair of
#: :data:`gyrodyn.stability.floquet.RK_METHODS` ("dopri5").
FLOQUET_METHODS: tuple[str, ...] = ("auto", "taylor", *RK_METHODS)

#: The text verdict of each verdict member (one table for both enums): "stable",
#: "unstable" or "undecided", with the kind of instability after a colon where known. The
#: JSON contract of :meth:`FloquetSolution.verdict_labels`. Asymptotic and neutral (bounded)
#: stability are both "stable". A general ``UNSTABLE`` is refined by the direction of the
#: largest multiplier into one of the three kinds of the reciprocal verdict.
VERDICT_LABELS: dict[enum.Enum, str] = {
    ReciprocalVerdict.STABLE: "stable",
    ReciprocalVerdict.UNSTABLE_REAL_POSITIVE: "unstable: real positive multiplier",
    ReciprocalVerdict.UNSTABLE_REAL_NEGATIVE: "unstable: real negative multiplier",
    ReciprocalVerdict.UNSTABLE_COMPLEX: "unstable: complex multipliers",
    ReciprocalVerdict.UNDECIDED: "undecided",
    FloquetVerdict.ASYMPTOTICALLY_STABLE: "stable",
    FloquetVerdict.NEUTRAL_SIMPLE: "stable",
    FloquetVerdict.NEUTRAL_KREIN_DEFINITE: "stable",
    FloquetVerdict.UNSTABLE: "unstable",
    FloquetVerdict.UNDECIDED: "undecided",
}
_GENERAL_STABLE = tuple(v.code for v in FloquetVerdict if VERDICT_LABELS[v] == "stable")


def floquet_monodromy(
    system: LinearPeriodicSystem, *, rtol: float = 1e-10, method: str = "auto"
) -> MonodromyResult:
    """Monodromy matrices by the fastest path that meets ``rtol`` (any dimension n).

    A system that declares its harmonics (:attr:`LinearPeriodicSystem.harmonics`, at most 64)
    goes straight to the Taylor path with exact coefficients under "auto" and "taylor" (its
    :attr:`~LinearPeriodicSystem.fourier` where given, else from ``2 K + 2`` samples).
    ``method="taylor"``: the structured fast path (:mod:`gyrodyn.stability.taylor`) on the
    Fourier form of A(t); refused if A(t) is not a trigonometric polynomial (to rtol) with at
    most 64 harmonics. ``"auto"``: Taylor when A(t) is resolved by the harmonics of
    ``AUTO_PROBES`` (2, 8, 32, 64, probed in turn), else the batched Runge-Kutta engine
    (:func:`monodromy`, Dormand-Prince 5(4)). A Runge-Kutta name of
    :data:`~gyrodyn.stability.floquet.RK_METHODS` (``"dopri5"``) goes to :func:`monodromy`
    directly (for A(t) with corners, such as leg sequences). This is the one meaning of
    "auto" in gyrodyn: :func:`monodromy` itself, the Runge-Kutta engine, refuses it.
    """
    if method not in FLOQUET_METHODS:
        raise InputError("method", f"got {method!r}", ", ".join(repr(m) for m in FLOQUET_METHODS))
    if method in ("auto", "taylor") and system.harmonics is not None and system.harmonics <= 64:
        if system.fourier is not None:  # the model's own coefficients: nothing to sample
            A0, C, S = system.fourier()
            trig = TrigPolynomialSystem.from_coefficients(A0, C, S, system.period_s)
            return monodromy_trig(trig, rtol=rtol)
        trig = TrigPolynomialSystem.from_function(
            system.matrix, system.period_s, max_harmonics=max(system.harmonics, 1), exact=True
        )
        return monodromy_trig(trig, rtol=rtol)
    if method in ("auto", "taylor"):
        # a cheap probe first; analytic A(t) (e.g. the exact form (2.3)) need more harmonics
        for K in AUTO_PROBES:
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
                "auto (the fastest path that meets rtol) or a Runge-Kutta method such as dopri5",
            )
        method = "dopri5"
    return monodromy(system.matrix, system.period_s, rtol=rtol, method=method)


@dataclass(frozen=True)
class FloquetSolution:
    """Floquet analysis of a batch of linear periodic systems ``x' = A(t) x`` of dimension n.

    For a 4x4 system with a reciprocal characteristic equation (:attr:`reciprocal`: a
    ``symplectic_form`` is given, i.e. Hamiltonian, or ``LinearPeriodicSystem.reciprocal``)
    the verdict that applies is Lyapunov's (3.8); for any other the general one
    (:attr:`general_verdict`), and the fields of (3.8) are ``nan`` / ``-1``.

    Attributes
    ----------
    system : LinearPeriodicSystem
    monodromy : MonodromyResult
    multipliers : ndarray, complex, shape (..., n)
        Eigenvalues of M, sorted by decreasing modulus (``inf`` where |rho| overflows: see
        :attr:`log_multipliers`; ``nan`` where the integration failed, n != 4).
    A1, A2 : ndarray, shape (...)
        Lyapunov's invariants (3.9)-(3.10); ``nan`` unless :attr:`reciprocal`.
    verdict : ndarray of int8, shape (...)
        :class:`ReciprocalVerdict` codes from (3.8), with the integration error as the
        uncertainty of A1, A2; ``-1`` (not applicable) unless :attr:`reciprocal`.
    growth_rate : ndarray, shape (...)
        ``max log|rho| / T`` (1/s); 0 on the stable side (of the verdict that applies).
    reciprocity_given, symplecticity_given : ndarray, shape (...), optional
        The invariant checks, where the caller has them; otherwise
        :attr:`reciprocity_residual` and :attr:`symplecticity_residual` compute them from
        the monodromy on first use (``nan`` where no symplectic form is known, where n != 4
        for the reciprocity of ``det(rho I - M)``, and where M is stored rescaled).
    log_rho : ndarray, complex, shape (..., n), optional
        The log multipliers (see :attr:`log_multipliers`).
    reciprocal : bool
        Whether Lyapunov's criterion (3.8) applies (n = 4, reciprocal characteristic
        equation). Inferred when omitted: n = 4 with verdict codes >= 0.
    """

    system: LinearPeriodicSystem
    monodromy: MonodromyResult
    multipliers: NDArray
    A1: NDArray
    A2: NDArray
    verdict: NDArray
    growth_rate: NDArray
    reciprocity_given: NDArray | None = None
    symplecticity_given: NDArray | None = None
    log_rho: NDArray | None = None
    reciprocal: bool | None = None

    def __post_init__(self) -> None:
        if self.reciprocal is None:
            codes = np.asarray(self.verdict)
            inferred = np.shape(self.multipliers)[-1] == 4 and bool(np.all(codes >= 0))
            object.__setattr__(self, "reciprocal", inferred)

    @property
    def log_multipliers(self) -> NDArray:
        """``log rho = log|rho| + i arg rho`` (complex, shape (..., n)); finite also where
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
    def dimension(self) -> int:
        """n, the number of multipliers of each point."""
        return int(np.shape(self.multipliers)[-1])

    @cached_property
    def reciprocity_residual(self) -> NDArray:
        """``max(|c1 - c3|, |c4 - 1|)`` of ``det(rho I - M)`` per point (``nan`` where n != 4
        or M is stored rescaled); computed on first use (a chart does not need it)."""
        if self.reciprocity_given is not None:
            return self.reciprocity_given
        M, unchecked = self.monodromy.matrix, _unchecked(self.monodromy)
        if M.shape[-1] != 4:
            return np.full(unchecked.shape, np.nan)
        with np.errstate(invalid="ignore", over="ignore"):
            return np.where(unchecked, np.nan, reciprocity_residual(M))

    @cached_property
    def symplecticity_residual(self) -> NDArray:
        """``||M^T J M - J|| / ||J||`` per point (``nan`` where no symplectic form is known or
        M is stored rescaled); computed on first use."""
        if self.symplecticity_given is not None:
            return self.symplecticity_given
        J, unchecked = self.system.symplectic_form, _unchecked(self.monodromy)
        if J is None:
            return np.full(unchecked.shape, np.nan)
        with np.errstate(invalid="ignore", over="ignore"):
            return np.where(unchecked, np.nan, symplecticity_residual(self.monodromy.matrix, J))

    @cached_property
    def general_verdict(self) -> NDArray:
        """:class:`~gyrodyn.stability.verdict.FloquetVerdict` codes from the multipliers and,
        for Hamiltonian systems, their Krein signatures; the multipliers' uncertainty is taken
        as 100 times the integration error estimate (at least 1e-9). Any n."""
        return _general_codes(self.monodromy, self.multipliers, self.system.symplectic_form)

    @property
    def liouville_residual(self) -> NDArray:
        """``|det M - exp(int tr A)| / exp(int tr A)`` (Liouville), from the monodromy."""
        return self.monodromy.liouville_residual

    @property
    def boundary_distance(self) -> NDArray:
        """Signed distance of (A1, A2) to the boundary of (3.8), > 0 inside (``nan`` unless
        :attr:`reciprocal`)."""
        if not self.reciprocal:
            return np.full(self.batch_shape, np.nan)
        return boundary_distance(self.A1, self.A2)

    @property
    def stable(self) -> NDArray:
        """True where the verdict that applies says stable beyond the numerical error: (3.8)
        holds where :attr:`reciprocal`, else the general verdict is asymptotically stable or
        neutral (bounded)."""
        if self.reciprocal:
            return self.verdict == ReciprocalVerdict.STABLE.code
        return np.isin(self.general_verdict, _GENERAL_STABLE)

    def verdicts(self) -> NDArray:
        """The verdict that applies, as enum members (object array): :class:`ReciprocalVerdict`
        where :attr:`reciprocal`, else :class:`~gyrodyn.stability.verdict.FloquetVerdict`."""
        if self.reciprocal:
            return verdicts(self.verdict)
        return _members(FloquetVerdict, self.general_verdict)

    def verdict_labels(self) -> NDArray:
        """The verdict per point as text (a JSON contract), array of str of the batch shape.

        Each label is ``"stable"``, ``"unstable"`` or ``"undecided"``, with the kind of
        instability after a colon where known: ``"unstable: real positive multiplier"``,
        ``"unstable: real negative multiplier"``, ``"unstable: complex multipliers"``
        (:data:`VERDICT_LABELS`). From Lyapunov's verdict (3.8) where :attr:`reciprocal`,
        else from the general verdict, whose ``UNSTABLE`` gets the kind of its largest
        multiplier (its direction: arg within 1e-6 of 0, of pi, or neither). Asymptotically
        stable and neutral (bounded) points are both ``"stable"``.
        """
        if self.reciprocal:
            table = np.array([VERDICT_LABELS[v] for v in ReciprocalVerdict])
            return table[np.asarray(self.verdict, dtype=int)]
        codes = np.asarray(self.general_verdict, dtype=int)
        out = np.array([VERDICT_LABELS[v] for v in FloquetVerdict])[codes]
        kinds = np.array([VERDICT_LABELS[v] for v in ReciprocalVerdict])
        top = self.log_multipliers[..., 0]
        kind = np.where(np.isfinite(top), kinds[_instability_kind(top)], out)
        return np.where(codes == FloquetVerdict.UNSTABLE.code, kind, out)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch of parameter points (``()`` for one point)."""
        return tuple(np.shape(self.multipliers)[:-1])

    def __repr__(self) -> str:
        if not self.reciprocal:
            return self._repr_general()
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

    def _repr_general(self) -> str:
        shape, n = self.batch_shape, self.dimension
        name = self.system.name or "linear periodic system"
        lines = [f"FloquetSolution({name}; n = {n}, {_batch_text(shape)})"]
        lines.append(f"  period T: {_span(self.system.period_s, 's')}")
        why = f"n = {n}" if n != 4 else "not reciprocal"
        rule = f"  general verdict from the multipliers ({why}: Lyapunov's (3.8) does not apply)"
        if shape == ():
            v = self.verdicts().item()
            status = self.monodromy.statuses().item()
            shown = self.multipliers[:8]
            more = f", ... ({n} in all)" if n > 8 else ""
            lines += [
                f"  verdict: {v.name} ({v.value})",
                rule,
                "  multipliers: " + ", ".join(f"{r:.6g}" for r in shown) + more,
                "  |rho|: " + ", ".join(f"{abs(r):.6g}" for r in shown) + more,
                f"  growth rate: {float(self.growth_rate):.6g} 1/s",
                f"  Liouville residual: {float(self.liouville_residual):.2e}",
                f"  monodromy: {status.name}, error estimate "
                f"{float(self.monodromy.error_estimate):.2e}, {self.monodromy.steps} steps",
            ]
        else:
            with np.errstate(over="ignore"):
                top = np.exp(self.log_multipliers[..., 0].real)
            lines += [
                f"  verdicts: {_code_counts(self.general_verdict, list(FloquetVerdict))}",
                rule,
                f"  max |rho|: {_span(top)}",
                f"  growth rate: {_span(self.growth_rate, '1/s')}",
                f"  Liouville residual: {_span(self.liouville_residual, fmt='.2e')}",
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
            Per point: ``T`` (the period), ``general_verdict`` (codes, with
            ``flag_meanings``), ``growth_rate``, the residuals, and the monodromy data of
            :meth:`MonodromyResult.to_xarray`; where :attr:`reciprocal` also ``A1``, ``A2``,
            ``boundary_distance`` and ``verdict`` (codes of (3.8), with ``flag_meanings``).
            Per point and multiplier (dim ``multiplier``, by decreasing modulus):
            ``multiplier_real``, ``multiplier_imag``, ``multiplier_abs``,
            ``multiplier_angle``. Every variable has ``units`` and ``long_name``; the
            attribute ``reciprocal`` is 1 where (3.8) is the verdict, else 0.
        """
        d = _batch_dims(self.batch_shape, dims)
        quantities = (
            _SOLUTION_HEAD + (_SOLUTION_RECIPROCAL if self.reciprocal else ()) + _SOLUTION_TAIL
        )
        attrs = {"system": self.system.name, "reciprocal": int(bool(self.reciprocal))}
        ds = to_dataset(self, quantities, batch_dims=d, coords=_SOLUTION_COORDS, attrs=attrs)
        return ds.merge(self.monodromy.to_xarray(d), combine_attrs="no_conflicts")

    def plot(self, *, ax=None, title: str | None = None):
        """The multipliers against the unit circle (:func:`gyrodyn.plotting.floquet.plot_multipliers`).

        One marker set per point (a legend for up to 10 points, with the name of the verdict
        that applies); non-finite multipliers (overflow, failed points) are left out.
        Returns ``(fig, ax)``.
        """
        # plotting is a higher layer: imported here, so that stability never needs matplotlib
        from gyrodyn.plotting.floquet import plot_multipliers

        rows = np.asarray(self.multipliers).reshape(-1, np.shape(self.multipliers)[-1])
        rows = np.where(np.isfinite(rows), rows, np.nan)
        names = [v.name for v in self.verdicts().ravel()]
        if self.batch_shape == ():
            labels = names
        elif rows.shape[0] <= 10:
            idx = np.ndindex(self.batch_shape)
            labels = [f"point {i}: {v}" for i, v in zip(idx, names, strict=True)]
        else:
            labels = None
        return plot_multipliers(rows, labels=labels, ax=ax, title=title or self.system.name or None)


# The exported quantities of FloquetSolution.to_xarray, declared once: the head, those of
# Lyapunov's criterion (3.8) (only where it applies), the tail, and the coordinate.
_SOLUTION_HEAD = (
    Quantity(
        "T", "s", "period of A(t)", (...,),
        lambda s: np.broadcast_to(np.asarray(s.system.period_s, dtype=float), s.batch_shape),
    ),
    Quantity("multiplier_real", "1", "Re rho", (..., "multiplier"),
             lambda s: np.asarray(s.multipliers).real),
    Quantity("multiplier_imag", "1", "Im rho", (..., "multiplier"),
             lambda s: np.asarray(s.multipliers).imag),
    Quantity("multiplier_abs", "1", "|rho|", (..., "multiplier"),
             lambda s: np.abs(np.asarray(s.multipliers))),
    Quantity("multiplier_angle", "rad", "arg rho", (..., "multiplier"),
             lambda s: np.angle(np.asarray(s.multipliers))),
)  # fmt: skip
_SOLUTION_RECIPROCAL = (
    Quantity("A1", "1", "Lyapunov's A1 (3.9)", (...,), lambda s: np.asarray(s.A1)),
    Quantity("A2", "1", "Lyapunov's A2 (3.10)", (...,), lambda s: np.asarray(s.A2)),
    Quantity(
        "boundary_distance", "1", "signed distance to the boundary of (3.8), > 0 inside",
        (...,), lambda s: np.asarray(s.boundary_distance),
    ),
    Quantity(
        "verdict", "1", "Lyapunov verdict (3.8)", (...,), lambda s: np.asarray(s.verdict),
        flags=ReciprocalVerdict,
    ),
)  # fmt: skip
_SOLUTION_TAIL = (
    Quantity(
        "general_verdict", "1", "Floquet verdict (multipliers, Krein signatures)", (...,),
        lambda s: np.asarray(s.general_verdict), flags=FloquetVerdict,
    ),
    Quantity(
        "growth_rate", "1/s", "max log|rho| / T (0 on the stable side)", (...,),
        lambda s: np.asarray(s.growth_rate),
    ),
    Quantity(
        "reciprocity_residual", "1", "reciprocity residual of det(rho I - M) (nan: n != 4)",
        (...,), lambda s: np.asarray(s.reciprocity_residual),
    ),
    Quantity(
        "symplecticity_residual", "1", "symplecticity residual of M (nan: no form known)",
        (...,), lambda s: np.asarray(s.symplecticity_residual),
    ),
)  # fmt: skip
_SOLUTION_COORDS = (
    Quantity(
        "multiplier",
        "1",
        "multiplier index, by decreasing |rho|",
        ("multiplier",),
        lambda s: np.arange(s.dimension),
    ),
)


def solve_floquet(
    system: LinearPeriodicSystem, *, rtol: float = 1e-10, method: str = "auto"
) -> FloquetSolution:
    """Monodromy matrix, multipliers and stability verdict of a linear periodic system.

    Any dimension n. For n = 4 with a reciprocal characteristic equation (a
    ``symplectic_form`` is given, i.e. Hamiltonian, or the system declares
    ``reciprocal=True``) the verdict is Lyapunov's (3.8) from the invariants A1, A2; for any
    other system the general verdict from the multipliers (and, given a symplectic form,
    their Krein signatures).

    Parameters
    ----------
    system : LinearPeriodicSystem
        ``x' = A(t) x``, batched over parameter points (batch shape ``(...)``).
    rtol : float
        Integration tolerance; the estimated error of M (scaled by ``||M||``) is the
        uncertainty under which a point near a stability boundary stays undecided.
    method : {"auto", "taylor", "dopri5"}
        How M is computed (:func:`floquet_monodromy`):

        - ``"auto"`` (default): the fastest path that meets ``rtol``. The Taylor fast path
          (:mod:`gyrodyn.stability.taylor`, compiled, about 100x faster) when A(t) is a
          trigonometric polynomial: at once with exact coefficients where the system
          declares ``harmonics`` (at most 64); otherwise where an FFT probe with 8, then 32,
          then 64 harmonics resolves A(t) (truncation times T within ``rtol / 100``).
          Else the batched Runge-Kutta engine with ``"dopri5"``.
        - ``"taylor"``: the Taylor path; an A(t) it cannot resolve within 64 harmonics is
          refused (:class:`~gyrodyn.errors.InputError`).
        - ``"dopri5"``: the batched Runge-Kutta engine
          (:func:`~gyrodyn.stability.floquet.monodromy`, Dormand-Prince 5(4)) for any
          callable A(t), e.g. with corners (leg sequences).

    Returns
    -------
    FloquetSolution
        Its fields, each of the batch shape ``(...)`` unless said otherwise:

        - ``system``, ``monodromy`` (:class:`MonodromyResult`: M, status, error estimate,
          Liouville residual ``|det M / exp(int tr A) - 1|``, ``log_scale`` where M would
          overflow);
        - ``multipliers`` (complex, ``(..., n)``): the eigenvalues of M by decreasing
          modulus (for a reciprocal 4x4 the roots of the reciprocal equation in A1, A2);
          ``log_multipliers`` and ``characteristic_exponents`` (``log rho / T``) stay
          finite where rho overflows;
        - ``reciprocal`` (bool): whether Lyapunov's criterion (3.8) applies;
        - ``A1``, ``A2``: Lyapunov's invariants (3.9)-(3.10), ``nan`` unless reciprocal;
        - ``verdict``: :class:`ReciprocalVerdict` codes of (3.8), ``-1`` unless reciprocal;
        - ``general_verdict``: :class:`~gyrodyn.stability.verdict.FloquetVerdict` codes,
          always, with 100 times the error estimate (at least 1e-9) as the multipliers'
          uncertainty; ``verdicts()``, ``stable`` and ``verdict_labels()`` (``"stable"``,
          ``"unstable[: kind]"``, ``"undecided"``) give the verdict that applies;
        - ``growth_rate``: ``max(log|rho|, 0) / T`` (1/s), 0 where the verdict is stable;
        - ``reciprocity_residual`` (n = 4), ``symplecticity_residual`` (a symplectic form
          given) and ``liouville_residual``: invariant checks, ``nan`` where undefined.
    """
    res = floquet_monodromy(system, rtol=rtol, method=method)
    if system.dimension == 4 and system.is_reciprocal:
        return _solve_reciprocal(system, res)
    return _solve_general(system, res)


def _solve_reciprocal(system: LinearPeriodicSystem, res: MonodromyResult) -> FloquetSolution:
    """4x4 with a reciprocal characteristic equation: Lyapunov's invariants and verdict."""
    M = res.matrix
    A1, A2 = reciprocal_invariants(M)
    uncertainty = invariants_uncertainty(M, res.error_estimate)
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
    if res.log_rho is not None and system.symplectic_form is None:
        # periodic QR where eig(M) lost the small multipliers (with a symplectic form the
        # reciprocal equation in A1, A2 keeps them exactly)
        seg = np.all(np.isfinite(res.log_rho.real), axis=-1)
        log_rho = np.where(seg[..., None], res.log_rho, log_rho)
        with np.errstate(over="ignore", invalid="ignore"):
            mult = np.where(seg[..., None], np.exp(log_rho), mult)
    period = np.broadcast_to(np.asarray(system.period_s, dtype=float), A1.shape)
    growth = np.maximum(log_rho[..., 0].real, 0.0) / period
    growth = np.where(verdict == ReciprocalVerdict.STABLE.code, 0.0, growth)
    return FloquetSolution(system, res, mult, A1, A2, verdict, growth, None, None, log_rho, True)


def _solve_general(system: LinearPeriodicSystem, res: MonodromyResult) -> FloquetSolution:
    """Any n, or a non-reciprocal 4x4: multipliers from eig(M) and the general verdict."""
    M = res.matrix
    shape = M.shape[:-2]
    finite = np.all(np.isfinite(M), axis=(-2, -1))
    mult = np.full(M.shape[:-1], np.nan, dtype=complex)
    if np.any(finite):
        mult[finite] = np.linalg.eigvals(M[finite])
    order = np.argsort(-np.abs(mult), axis=-1, kind="stable")
    mult = np.take_along_axis(mult, order, axis=-1)
    scale = np.broadcast_to(
        np.asarray(0.0 if res.log_scale is None else res.log_scale, dtype=float), shape
    )
    big = scale > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        log_rho = np.log(np.abs(mult)) + 1j * np.angle(mult) + scale[..., None]
    if np.any(big):  # M = matrix exp(log_scale) would overflow: rho = exp(log rho) may too
        with np.errstate(over="ignore", invalid="ignore"):
            mult = np.where(big[..., None], np.exp(log_rho), mult)
    if res.log_rho is not None:  # periodic QR where eig(M) lost the small multipliers
        seg = np.all(np.isfinite(res.log_rho.real), axis=-1)
        log_rho = np.where(seg[..., None], res.log_rho, log_rho)
        with np.errstate(over="ignore", invalid="ignore"):
            mult = np.where(seg[..., None], np.exp(log_rho), mult)
    J = system.symplectic_form
    codes = _general_codes(res, mult, J)
    period = np.broadcast_to(np.asarray(system.period_s, dtype=float), shape)
    growth = np.maximum(log_rho[..., 0].real, 0.0) / period
    growth = np.where(np.isin(codes, _GENERAL_STABLE), 0.0, growth)
    nan = np.full(shape, np.nan)
    sol = FloquetSolution(
        system, res, mult, nan, nan.copy(), np.full(shape, -1, dtype=np.int8), growth, None,
        None, log_rho, False,
    )  # fmt: skip
    sol.__dict__["general_verdict"] = codes  # the cached_property, computed already
    return sol


def _unchecked(res: MonodromyResult) -> NDArray:
    """Points whose M the invariant checks cannot judge: not finite, or stored as
    ``M exp(-s)`` (neither symplectic nor reciprocal)."""
    M = res.matrix
    scale = 0.0 if res.log_scale is None else res.log_scale
    big = np.broadcast_to(np.asarray(scale, dtype=float), M.shape[:-2]) > 0
    return big | ~np.all(np.isfinite(M), axis=(-2, -1))


def _general_codes(res: MonodromyResult, mult: NDArray, J: NDArray | None) -> NDArray:
    """:func:`floquet_verdict` codes with 100 x the error estimate (>= 1e-9) as uncertainty."""
    tol = np.maximum(100 * np.asarray(res.error_estimate, dtype=float), 1e-9)
    with np.errstate(invalid="ignore", over="ignore"):  # inf - inf of overflowed multipliers
        return floquet_verdict(res.matrix, tol=tol, symplectic_form=J, multipliers=mult)


def _instability_kind(top_log: NDArray) -> NDArray:
    """:class:`ReciprocalVerdict` instability codes from the direction of the largest
    multiplier (its log): arg within 1e-6 of 0 (real positive), of pi (real negative), else
    complex."""
    V = ReciprocalVerdict
    arg = np.abs(np.asarray(top_log).imag)
    return np.where(arg < 1e-6, V.UNSTABLE_REAL_POSITIVE.code,
                    np.where(np.pi - arg < 1e-6, V.UNSTABLE_REAL_NEGATIVE.code,
                             V.UNSTABLE_COMPLEX.code))  # fmt: skip


def _members(enum_type: type[enum.Enum], codes: NDArray) -> NDArray:
    """Codes (indices into ``enum_type``) as an object array of its members."""
    members = np.empty(len(enum_type), dtype=object)
    members[:] = list(enum_type)
    return np.asarray(members[np.asarray(codes, dtype=int)], dtype=object)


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
    # the type of instability from the largest multiplier's direction
    verdict[big] = _instability_kind(logs[:, 0])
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
