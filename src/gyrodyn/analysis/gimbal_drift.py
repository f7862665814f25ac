"""Drift of a gimbaled gyroscope over one nutation period (Kuzmina 1985): every estimate at once.

For given initial rates the analysis reports, at t = T (the period of the first
approximation):

* the exact ``(alpha(T) - alpha0)/T``, by tight integration of (2.1) (DOP853, checked with
  Radau);
* the second approximation alpha^(2)(T) of (1.3), integrated from the hierarchy and enclosed
  rigorously (``acb.integral``);
* Kuzmina's bound (2.8), computed rigorously in ball arithmetic, when (2.7) holds;
* the true nutation period (an event on beta' = 0, checked by quadrature) and the mean drift
  rate over it;
* the Magnus mean drift by averaging.

Why the numbers differ: over the true period the first-order nutation closes and the mean
drift is second order, close to Magnus's value. At t = T it does not close: the nonlinear
nutation is slower (its period is longer by a relative amount of the order of the amplitude),
so the first-order oscillation of alpha, of amplitude ~ alpha'0/omega, is caught a phase short
of its start, and that phase error divided by T is of the same order as the drift itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gyrodyn.bounds.aposteriori import AposterioriBound, remainder_bound
from gyrodyn.bounds.successive import successive_approximations
from gyrodyn.bounds.theorem import TheoremConstants, theorem_constants
from gyrodyn.errors import NumericalError
from gyrodyn.fields import Quantity, repr_lines, to_dataset
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope

__all__ = [
    "MAX_EVALUATIONS",
    "RADAU_MAX_EVALUATIONS",
    "GimbalDrift",
    "analyze_gimbal_drift",
    "true_nutation_period",
]

#: Most right-side evaluations of a DOP853 integration of (2.1) (about 2 s; Kuzmina's
#: example needs 767 over T): bounds the time near gimbal lock, where the nutation slows.
MAX_EVALUATIONS = 120_000
#: Most evaluations of the Radau cross-check (about 5 s; Kuzmina's example needs 13085);
#: beyond it the cross-check is left out (``null``), the DOP853 result stands.
RADAU_MAX_EVALUATIONS = 60_000

EXPLANATION = (
    "drift_over_T is (alpha(T) - alpha0)/T at T = 2 pi sqrt(I B0)/(H |cos beta0|), the period "
    "of the linearized nutation. The true (nonlinear) nutation is slower, so at t = T the "
    "first-order oscillation of alpha (amplitude ~ alpha'0/omega) has not closed, and its phase "
    "error adds a term of the same order as the drift itself. mean_drift is the mean rate over "
    "the true period, where the oscillation closes: a second-order effect, which the Magnus "
    "formula (averaging, lowest order in the rates) approximates; they differ at the next "
    "order in the amplitude."
)


def true_nutation_period(
    gyro: GimbalGyroscope,
    beta0_rad: float,
    alpha_rate0: float,
    beta_rate0: float,
    *,
    period_hint_s: float | None = None,
) -> tuple[float, float]:
    """``(period_s, alpha advance over it)`` from a Poincare section of (2.1).

    The section passes through the start: beta = beta0 crossed in the direction of beta'0, or,
    when the start is a turning point (beta'0 = 0), beta' = 0 crossed in the direction of
    beta''0. The first return in that direction (after a quarter of T, to skip the start) is
    one period. Integrated with DOP853 at rtol 1e-13 over 3 T, or, where ``period_hint_s``
    (the quadrature's period) exceeds 2 T, over 1.5 times the hint; the returns are then
    counted after a quarter of the shorter of T and the hint.

    Raises
    ------
    NumericalError
        No return to the section, or more than :data:`MAX_EVALUATIONS` evaluations.
    """
    T = gyro.nutation_period_s(beta0_rad)
    window, skip = 3 * T, 0.25 * T
    if period_hint_s is not None and math.isfinite(period_hint_s) and period_hint_s > 0:
        if period_hint_s > 2 * T:
            window = 1.5 * period_hint_s
        skip = 0.25 * min(T, period_hint_s)
    y0 = np.array([0.0, beta0_rad, alpha_rate0, beta_rate0])
    # section through the start: the plane beta = beta0 crossed with the sign of beta' at the
    # start, or beta' = 0 with the sign of beta'' when the start is a turning point
    if beta_rate0 != 0.0:

        def section(t, y):
            return y[1] - beta0_rad

        section.direction = 1.0 if beta_rate0 > 0 else -1.0
    else:
        bdd = gyro.rhs(0.0, y0)[3]

        def section(t, y):
            return y[3]

        section.direction = 1.0 if bdd > 0 else -1.0
    sol = gyro.simulate(
        beta0_rad, alpha_rate0, beta_rate0, window, max_evaluations=MAX_EVALUATIONS,
        events=section,
    )  # fmt: skip
    times = [t for t in sol.t_events[0] if t > skip]
    if not times:
        raise NumericalError(
            f"no return to the Poincare section within {window:.6g} s ({window / T:.3g} T)",
            "Try smaller rates or beta0 farther from gimbal lock",
        )
    P = float(times[0])
    return P, float(sol.sol(P)[0])


@dataclass(frozen=True)
class GimbalDrift:
    """Results of :func:`analyze_gimbal_drift` (SI units: s, rad, rad/s).

    ``to_dict`` gives the JSON contract of ``gyrodyn drift gimbal`` and
    ``gyrodyn reproduce kuzmina1985``.
    """

    beta0_rad: float
    alpha_rate0: float
    beta_rate0: float
    T: float
    time_scale_s: float
    drift_over_T: float
    drift_over_T_radau: float
    alpha1_T: float
    alpha2_T: float
    alpha2_T_enclosure: tuple[float, float]
    alpha3_T: float
    bound: AposterioriBound
    mean_drift: float
    mean_drift_quadrature: float
    true_period: float
    true_period_quadrature: float
    magnus_drift: float
    theorem: dict[int, TheoremConstants]
    eps: float

    def theorem_summary(self) -> dict:
        """The theorem's constants (sect. 1) and whether they cover this initial condition."""
        out = {}
        tau_T = self.T / self.time_scale_s
        for n, tc in self.theorem.items():
            applies = self.eps <= tc.eps_star and tau_T <= tc.time_limit(self.eps)
            out[f"n{n}"] = {
                **tc.to_dict(),
                "eps": self.eps,
                "applies": applies,
                "bound_at_T_rad": tc.bound(self.eps, tau_T) if applies else None,
                "note": (
                    "covers this initial condition"
                    if applies
                    else f"eps = {self.eps:.3g} exceeds eps_* = {tc.eps_star:.3g}: the theorem's "
                    "constants are worst-case; the a-posteriori bound (2.8) is the usable one"
                ),
            }
        return out

    @property
    def drift_bound(self) -> tuple[float, float] | None:
        """Rigorous ``[lo, hi]`` for (alpha(T) - alpha0)/T, or None where (2.7) fails."""
        enc = self.bound.enclosure()
        if enc is None:
            return None
        return (float(enc.lower()) / self.T, float(enc.upper()) / self.T)

    def to_dict(self) -> dict:
        b = self.bound
        bound = self.drift_bound

        def f(x):
            return None if x is None else float(x.mid())

        def up(x):
            return None if x is None else float(x.upper())

        return {
            "beta0_deg": math.degrees(self.beta0_rad),
            "alpha_rate0": self.alpha_rate0,
            "beta_rate0": self.beta_rate0,
            "T": self.T,
            "time_scale_s": self.time_scale_s,
            "drift_over_T": self.drift_over_T,
            "drift_bound": None if bound is None else list(bound),
            "drift_bound_applies": b.holds,
            "drift_bound_reason": b.reason,
            "alpha1_T": self.alpha1_T,
            "alpha2_T": self.alpha2_T,
            "alpha2_T_enclosure": list(self.alpha2_T_enclosure),
            "alpha3_T": self.alpha3_T,
            "second_approximation_drift": self.alpha2_T / self.T,
            "mean_drift": self.mean_drift,
            "true_period": self.true_period,
            "magnus_drift": self.magnus_drift,
            "bound_terms": {
                "a": f(b.a),
                "b": f(b.b),
                "c": f(b.c),
                "a1": f(b.a1),
                "b1": f(b.b1),
                "c1_star": up(b.c1_star),
                "v_star": up(b.v_star),
                "box_radius": b.box_radius,
                "remainder_rad": up(b.remainder),
                "units": "scaled variables of (2.2): angles in rad, rates times t*",
            },
            "cross_checks": {
                "drift_over_T_radau": self.drift_over_T_radau,
                "mean_drift_quadrature": self.mean_drift_quadrature,
                "true_period_quadrature": self.true_period_quadrature,
            },
            "theorem": self.theorem_summary(),
            "explanation": EXPLANATION,
        }

    def __repr__(self) -> str:
        bound = self.drift_bound
        enclosure = (
            f"[{bound[0]:.6f}, {bound[1]:.6f}] rad/s" if bound is not None
            else f"none ({self.bound.reason})"
        )  # fmt: skip
        d = self.to_dict()

        def line(name: str) -> str:
            return repr_lines(d, [_REPR[name]], width=34, sep=" = ")[0]

        return "\n".join(
            [
                f"GimbalDrift(beta0 = {math.degrees(self.beta0_rad):.6g} deg, alpha'0 = "
                f"{self.alpha_rate0:.6g} rad/s, beta'0 = {self.beta_rate0:.6g} rad/s)",
                f"  T = {self.T * 1e3:.6g} ms (linear nutation period), t* = "
                f"{self.time_scale_s * 1e3:.6g} ms, eps = {self.eps:.4g}",
                line("drift_over_T"),
                f"  rigorous enclosure (2.8)           = {enclosure}",
                line("second_approximation_drift"),
                f"  mean drift over true period        = {self.mean_drift:.6f} rad/s "
                f"(period {self.true_period * 1e3:.6g} ms)",
                line("magnus_drift"),
            ]
        )

    def to_xarray(self):
        """The numbers of :meth:`to_dict` as a unit-annotated :class:`xarray.Dataset`.

        Returns
        -------
        xarray.Dataset
            Scalar variables named as the keys of ``to_dict`` (nested ``bound_terms`` and
            ``cross_checks`` flattened; intervals split into ``_lower``/``_upper``; a missing
            bound is NaN), each with ``units`` and ``long_name``. Rates in rad/s (the paper's
            1/s), angles in rad, times in s; ``bound_terms`` in the scaled variables of (2.2).
        """
        d = self.to_dict()
        return to_dataset(
            {**d, "eps": self.eps},
            _DRIFT_QUANTITIES,
            attrs={
                "title": "Drift of a gimbaled gyroscope over one nutation period",
                "source": "Kuzmina 1985, eqs. (1.3), (2.1), (2.8); Magnus averaging",
                "drift_bound_reason": d["drift_bound_reason"],
            },
        )

    def plot(self):
        """The drift estimates side by side: :func:`gyrodyn.plotting.gimbal.plot_gimbal_drift`.

        Returns
        -------
        fig, axes
        """
        from gyrodyn.plotting.gimbal import plot_gimbal_drift  # plotting is a higher layer

        return plot_gimbal_drift(self.to_xarray())


def _num(x) -> float:
    """A JSON number, NaN for a missing one."""
    return math.nan if x is None else float(x)


def _bound_end(k: int):
    return lambda d: (d["drift_bound"] or [math.nan, math.nan])[k]


def _term(key: str):
    return lambda d: _num(d["bound_terms"][key])


def _check(key: str):
    return lambda d: d["cross_checks"][key]


#: The exported numbers of :meth:`GimbalDrift.to_xarray`, declared once: scalars read from
#: :meth:`GimbalDrift.to_dict` (nested ``bound_terms`` and ``cross_checks`` flattened,
#: intervals split into ``_lower``/``_upper``). Those with a ``label`` are lines of the repr.
_DRIFT_QUANTITIES = (
    Quantity("beta0_deg", "deg", "initial inner-ring angle beta0"),
    Quantity("alpha_rate0", "rad/s", "initial outer-ring rate alpha'0"),
    Quantity("beta_rate0", "rad/s", "initial inner-ring rate beta'0"),
    Quantity("T", "s", "period T of the first approximation"),
    Quantity("time_scale_s", "s", "time scale t* of (2.2)"),
    Quantity("eps", "1", "small parameter eps = max |x0| of (2.2)"),
    Quantity("drift_over_T", "rad/s", "exact (alpha(T) - alpha0)/T, (2.1)",
             label="exact drift (alpha(T) - alpha0)/T", fmt=".6f"),
    Quantity("drift_bound_lower", "rad/s", "rigorous lower bound of the drift, (2.8)",
             getter=_bound_end(0)),
    Quantity("drift_bound_upper", "rad/s", "rigorous upper bound of the drift, (2.8)",
             getter=_bound_end(1)),
    Quantity("drift_bound_applies", "1", "1 if conditions (2.7) hold, else 0",
             getter=lambda d: int(d["drift_bound_applies"])),
    Quantity("alpha1_T", "rad", "first approximation alpha^(1)(T), (1.3)"),
    Quantity("alpha2_T", "rad", "second-order term alpha^(2)(T), (1.3)"),
    Quantity("alpha2_T_enclosure_lower", "rad", "rigorous lower bound of alpha^(2)(T)",
             getter=lambda d: d["alpha2_T_enclosure"][0]),
    Quantity("alpha2_T_enclosure_upper", "rad", "rigorous upper bound of alpha^(2)(T)",
             getter=lambda d: d["alpha2_T_enclosure"][1]),
    Quantity("alpha3_T", "rad", "third-order term alpha^(3)(T), (1.3)"),
    Quantity("second_approximation_drift", "rad/s", "alpha^(2)(T)/T",
             label="second approximation alpha2(T)/T", fmt=".6f"),
    Quantity("mean_drift", "rad/s", "mean drift over the true nutation period"),
    Quantity("true_period", "s", "true (nonlinear) nutation period"),
    Quantity("magnus_drift", "rad/s", "Magnus mean drift (averaging)",
             label="Magnus mean drift", fmt=".6f"),
    Quantity("bound_a", "1/rad", "a of v <= c + b v + a v^2, (2.6)", getter=_term("a")),
    Quantity("bound_b", "1", "b of v <= c + b v + a v^2, (2.6)", getter=_term("b")),
    Quantity("bound_c", "rad", "c of v <= c + b v + a v^2, (2.6)", getter=_term("c")),
    Quantity("bound_a1", "1/rad", "a_1 of (2.8)", getter=_term("a1")),
    Quantity("bound_b1", "1", "b_1 of (2.8)", getter=_term("b1")),
    Quantity("bound_c1_star", "rad", "c_1* of (2.8) (upper bound)", getter=_term("c1_star")),
    Quantity("bound_v_star", "rad", "v* of (2.7) (upper bound)", getter=_term("v_star")),
    Quantity("bound_box_radius", "rad", "a priori box radius V",
             getter=lambda d: d["bound_terms"]["box_radius"]),
    Quantity("bound_remainder_rad", "rad", "right-hand side of (2.8) (upper bound)",
             getter=_term("remainder_rad")),
    Quantity("drift_over_T_radau", "rad/s", "exact drift over T, Radau cross-check",
             getter=_check("drift_over_T_radau")),
    Quantity("mean_drift_quadrature", "rad/s", "mean drift over the true period, quadrature",
             getter=_check("mean_drift_quadrature")),
    Quantity("true_period_quadrature", "s", "true nutation period, quadrature",
             getter=_check("true_period_quadrature")),
)  # fmt: skip
_REPR = {q.name: q for q in _DRIFT_QUANTITIES if q.label}


def analyze_gimbal_drift(
    gyro: GimbalGyroscope,
    beta0_rad: float,
    alpha_rate0: float,
    beta_rate0: float,
    *,
    pieces: int = 400,
) -> GimbalDrift:
    """Exact drift, successive approximations, Kuzmina's rigorous bound and Magnus's drift.

    Raises
    ------
    InputError
        An initial condition out of range, or a nutation that reaches gimbal lock
        (:meth:`GimbalGyroscope.check_initial_conditions`).
    NumericalError
        An integration over T needed more than :data:`MAX_EVALUATIONS` evaluations.
    """
    gyro.check_initial_conditions(beta0_rad, alpha_rate0, beta_rate0)
    T = gyro.nutation_period_s(beta0_rad)
    ts = gyro.time_scale_s(beta0_rad)
    nut = gyro.nutation(beta0_rad, alpha_rate0, beta_rate0)
    exact = gyro.simulate(beta0_rad, alpha_rate0, beta_rate0, T, max_evaluations=MAX_EVALUATIONS)
    try:
        radau = gyro.simulate(
            beta0_rad, alpha_rate0, beta_rate0, T, method="Radau", rtol=1e-12, atol=1e-15,
            max_evaluations=RADAU_MAX_EVALUATIONS,
        )  # fmt: skip
        drift_radau = float(radau.y[0, -1]) / T
    except NumericalError:
        drift_radau = math.nan  # too slow near gimbal lock: the cross-check is left out
    problem = gyro.scaled_problem(beta0_rad)
    x0 = [0.0, 0.0, ts * alpha_rate0, ts * beta_rate0]
    tau_T = T / ts
    approx = successive_approximations(problem, x0, np.array([0.0, tau_T]), 3)
    bound = remainder_bound(
        problem,
        lambda s: gyro.cauchy_matrix(beta0_rad, s, balls=True),
        x0,
        tau_T,
        pieces=pieces,
    )
    P, advance = true_nutation_period(
        gyro, beta0_rad, alpha_rate0, beta_rate0, period_hint_s=nut.period_s
    )
    enc2 = bound.x2_target
    eps = max(abs(v) for v in x0)
    _, omega, _ = gyro.linear_parameters(beta0_rad)
    theorem = {}
    for n in (1, 2):
        # the validity interval T eps^-theta must reach tau_T at this eps
        theta = 0.5
        theorem[n] = theorem_constants(
            problem,
            lambda s: gyro.cauchy_matrix(beta0_rad, s, balls=True),
            2 * math.pi / abs(omega),
            n=n,
            T=tau_T * eps**theta * (1 + 1e-9),  # just past tau_T, against rounding
            theta=theta,
        )
    return GimbalDrift(
        beta0_rad=beta0_rad,
        alpha_rate0=alpha_rate0,
        beta_rate0=beta_rate0,
        T=T,
        time_scale_s=ts,
        drift_over_T=float(exact.sol(T)[0]) / T,
        drift_over_T_radau=drift_radau,
        alpha1_T=float(approx.terms[0][-1, 0]),
        alpha2_T=float(approx.terms[1][-1, 0]),
        alpha2_T_enclosure=(float(enc2.lower()), float(enc2.upper())),
        alpha3_T=float(approx.terms[2][-1, 0]),
        bound=bound,
        mean_drift=advance / P,
        mean_drift_quadrature=nut.mean_drift_rad_s,
        true_period=P,
        true_period_quadrature=nut.period_s,
        magnus_drift=gyro.magnus_drift_rad_s(beta0_rad, alpha_rate0, beta_rate0),
        theorem=theorem,
        eps=eps,
    )
