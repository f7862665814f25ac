"""Reproduction of R. P. Kuzmina, "On the estimate of the drift of a gyroscope in a gimbal
suspension", Izv. AN SSSR MTT (1985), sect. 3.

Every printed number is recomputed: the period T, the conditions (3.1), the enclosure of the
drift over T, the Magnus mean drift and the second approximation alpha^(2)(T); each is checked
by a second method (closed form vs the hierarchy (1.3) vs tight integration of (2.1); event vs
quadrature for the true period), and the published enclosure is set beside ours.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from gyrodyn.analysis.gimbal_drift import GimbalDrift, analyze_gimbal_drift
from gyrodyn.bounds.aposteriori import remainder_bound
from gyrodyn.bounds.successive import successive_approximations
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
from gyrodyn.reproduce.checks import (
    Check,
    SectionResult,
    check_dicts,
    compare_digits,
    compare_rel,
)

__all__ = [
    "FIGURES",
    "PUBLISHED",
    "alpha_approximations_dataset",
    "bound_band_dataset",
    "drift_enclosure",
    "drift_rates_dataset",
    "exact_motion",
    "first_approximation_period",
    "magnus_drift",
    "reproduce_kuzmina1985",
    "second_approximation",
]

CITATION = (
    "R. P. Kuzmina, Ob otsenke ukhoda giroskopa v kardanovom podvese (On the estimate of the "
    "drift of a gyroscope in a gimbal suspension), Izv. AN SSSR, MTT (1985)"
)

#: Sect. 3: the example (parameters from Zhuravlev 1976) and the printed results.
PUBLISHED = {
    "H_gf_cm_s": 6e3,
    "I0_gf_cm_s2": 6.0,  # A2 + C1
    "B0_gf_cm_s2": 4.0,
    "D": 0.0,
    "beta0_deg": 30.0,
    "alpha_rate0": 8.0,  # 1/s
    "beta_rate0": 0.0,
    "T_coefficient_s": 5.130e-3,  # T = 5.130e-3 / |cos beta0| s
    "drift_enclosure": (-0.204, 0.076),  # 1/s, bound on (alpha(T) - alpha0)/T
    "magnus_drift": -0.021,  # 1/s
    "alpha2_coefficient_printed": 7.695e-8,  # s^2, alpha^(2) = -coef sin b |cos b|^-3 [...]
    "alpha2_beta_weight": 2 / 9,  # the weight of beta'0^2 in alpha^(2)
}

MISPRINTS = {
    "alpha^(2)": (
        "printed alpha^(2) = -7.695e-8 sin(beta0)|cos(beta0)|^-3 [alpha'0^2 + 2/9 beta'0^2] s^2; "
        "the hierarchy (1.3), its closed form and the paper's own enclosure (centred on "
        "alpha^(2)(T)/T = -0.064 1/s) all give the coefficient 7.695e-6 s^2 = 3 pi I sqrt(I B0) "
        "/ H^2 (the exponent lost a digit). The same coefficient is printed in c_1*."
    ),
    "(2.1)": "'D alpha' beta sin 2 beta' is D alpha' beta' sin 2 beta (the derivative of I(beta)).",
    "(3.2) enclosure": "'|alpha(T) - alpha0|/T' is (alpha(T) - alpha0)/T: the bound is signed.",
}


@cache
def _analysis() -> GimbalDrift:
    """The analysis at sect. 3's example, shared by the checks and the figures."""
    P = PUBLISHED
    gyro = GimbalGyroscope.kuzmina1985()
    beta0 = math.radians(P["beta0_deg"])
    return analyze_gimbal_drift(gyro, beta0, P["alpha_rate0"], P["beta_rate0"])


def _validated_checks(gyro, beta0: float, r, plo: float, phi: float) -> list[Check]:
    """(3.2) against a guaranteed enclosure of the validated Taylor integrator."""
    from flint import arb

    from gyrodyn.analysis.gimbal_validated import validated_gimbal_drift
    from gyrodyn.bounds.validated.decimals import decimal_interval

    P = PUBLISHED
    v = validated_gimbal_drift(gyro, beta0, P["alpha_rate0"], P["beta_rate0"])
    d, m = v.drift_over_T_enclosure, v.mean_drift_enclosure
    di, mi = decimal_interval(d, 13), decimal_interval(m, 13)
    lo, hi = r.drift_bound or (math.nan, math.nan)
    inside = bool(d.overlaps(arb(r.drift_over_T, 1e-12)) and lo <= d.lower() and d.upper() <= hi
                  and plo <= d.lower() and d.upper() <= phi)  # fmt: skip
    return [
        Check(
            "validated enclosure of (alpha(T) - alpha0)/T (interval Taylor, ball arithmetic)",
            "(3.2), (2.1)",
            f"[{plo}, {phi}] 1/s (published)",
            f"[{di[0]}, {di[1]}] 1/s, width {float(2 * d.rad()):.1e}",
            inside,
            "inside (2.8) and (3.2); contains DOP853 at rtol 1e-13 (error 1e-12)",
        ),
        Check(
            "validated enclosure of the mean drift over the true period",
            "(2.1), first integrals",
            r.mean_drift,
            f"[{mi[0]}, {mi[1]}] 1/s",
            bool(m.overlaps(arb(r.mean_drift, 1e-8 * abs(r.mean_drift)))),
            "contains the float quadrature within its error (rel 1e-8)",
        ),
    ]


# --- the sections of the paper, one function each --------------------------------------------


@dataclass(frozen=True)
class PeriodResult(SectionResult):
    """Sect. 3: the period T of the first approximation."""

    T_s: float
    T_coefficient_s: float


def first_approximation_period(r: GimbalDrift) -> PeriodResult:
    """Sect. 3: T = 2 pi sqrt(I B0)/(H |cos beta0|) of the first approximation, against the
    printed T |cos beta0| = 5.130e-3 s.

    Parameters
    ----------
    r : GimbalDrift
        The analysis at the example (:func:`_analysis`).

    Returns
    -------
    PeriodResult
        T (s), T |cos beta0| (s) and the check.
    """
    P = PUBLISHED
    cos_b = abs(math.cos(math.radians(P["beta0_deg"])))
    check = compare_digits(
        "period of the first approximation, T |cos beta0|",
        "sect. 3",
        P["T_coefficient_s"],
        r.T * cos_b,
        6,
        "T = 2 pi sqrt(I B0)/(H |cos beta0|)",
    )
    return PeriodResult(checks=(check,), T_s=r.T, T_coefficient_s=r.T * cos_b)


@dataclass(frozen=True)
class DriftEnclosure(SectionResult):
    """Sect. 2-3, (2.7)-(2.8), (3.1)-(3.2): the rigorous enclosure of the drift over T."""

    bound: tuple[float, float]
    published: tuple[float, float]
    drift_over_T: float


def drift_enclosure(gyro: GimbalGyroscope, r: GimbalDrift, bound_terms: dict) -> DriftEnclosure:
    """Sect. 2-3, (2.7)-(2.8), (3.1)-(3.2): the conditions (3.1) at the example, our
    enclosure of (alpha(T) - alpha0)/T containing the exact value, the validated (interval
    Taylor) enclosure inside both, and the width against the published [-0.204, 0.076] 1/s.

    Parameters
    ----------
    gyro : GimbalGyroscope
        The gyroscope of the example.
    r : GimbalDrift
        The analysis at the example (:func:`_analysis`).
    bound_terms : dict
        The terms a, b, c of (2.7) (``bound_terms`` of ``r.to_dict()``).

    Returns
    -------
    DriftEnclosure
        Our and the published enclosure (1/s), the exact drift over T and the checks.
    """
    P = PUBLISHED
    beta0 = math.radians(P["beta0_deg"])
    checks: list[Check] = []
    checks.append(
        Check(
            "conditions (3.1) hold at the example",
            "(3.1), (2.7)",
            "1 - b > 0, (1 - b)^2 - 4ac > 0",
            f"b = {bound_terms['b']:.4g}, a c = {bound_terms['a'] * bound_terms['c']:.4g}",
            r.bound.holds,
            "rigorous (ball arithmetic)",
        )
    )
    lo, hi = r.drift_bound or (math.nan, math.nan)
    plo, phi = P["drift_enclosure"]
    contains = lo <= r.drift_over_T <= hi
    checks.append(
        Check(
            "our rigorous enclosure of (alpha(T) - alpha0)/T contains the exact value",
            "(3.2)",
            f"[{plo}, {phi}] 1/s (published)",
            f"[{lo:.6f}, {hi:.6f}] 1/s contains {r.drift_over_T:.6f}",
            bool(contains and plo <= r.drift_over_T <= phi),
            "containment (rigorous bound vs DOP853 at rtol 1e-13)",
        )
    )
    checks.extend(_validated_checks(gyro, beta0, r, plo, phi))
    checks.append(
        Check(
            "our enclosure is at least as tight as the published one",
            "(3.2)",
            phi - plo,
            hi - lo,
            bool(hi - lo <= phi - plo),
            "width <= published width",
            None,
            f"{(phi - plo) / (hi - lo):.1f} times tighter",
        )
    )
    return DriftEnclosure(
        checks=tuple(checks), bound=(lo, hi), published=(plo, phi), drift_over_T=r.drift_over_T
    )


@dataclass(frozen=True)
class MagnusDrift(SectionResult):
    """Sect. 3: Magnus's mean drift (averaging to second order in the rates)."""

    magnus_drift: float


def magnus_drift(r: GimbalDrift) -> MagnusDrift:
    """Sect. 3: the Magnus mean drift against the printed -0.021 1/s.

    Parameters
    ----------
    r : GimbalDrift
        The analysis at the example (:func:`_analysis`).

    Returns
    -------
    MagnusDrift
        The drift (1/s) and the check.
    """
    check = compare_digits(
        "Magnus mean drift",
        "sect. 3",
        PUBLISHED["magnus_drift"],
        r.magnus_drift,
        3,
        "averaging to second order in the rates",
    )
    return MagnusDrift(checks=(check,), magnus_drift=r.magnus_drift)


@dataclass(frozen=True)
class SecondApproximation(SectionResult):
    """Sect. 3, (1.3), (2.5): the second approximation alpha^(2)(T)."""

    alpha2_T: float
    coefficient_s2: float
    beta_weight: float


def second_approximation(
    gyro: GimbalGyroscope, r: GimbalDrift, alpha2_T_enclosure: tuple[float, float] | list
) -> SecondApproximation:
    """Sect. 3, (1.3), (2.5): the coefficient of alpha^(2)(T) (printed 7.695e-8, read 7.695e-6,
    see ``MISPRINTS``), the weight 2/9 of beta'0^2 from the hierarchy (1.3), and the hierarchy
    against the rigorous integral of U g_2 (2.5).

    Parameters
    ----------
    gyro : GimbalGyroscope
        The gyroscope of the example.
    r : GimbalDrift
        The analysis at the example (:func:`_analysis`).
    alpha2_T_enclosure : pair of float
        The rigorous enclosure of alpha^(2)(T) (``alpha2_T_enclosure`` of ``r.to_dict()``).

    Returns
    -------
    SecondApproximation
        alpha^(2)(T), its coefficient (s^2), the weight of beta'0^2 and the checks.
    """
    P = PUBLISHED
    beta0 = math.radians(P["beta0_deg"])
    cos_b = abs(math.cos(beta0))
    checks: list[Check] = []
    coef = -r.alpha2_T / (math.sin(beta0) / cos_b**3 * P["alpha_rate0"] ** 2)
    checks.append(
        compare_rel(
            "alpha^(2)(T) coefficient (printed 7.695e-8, read 7.695e-6)",
            "sect. 3",
            P["alpha2_coefficient_printed"] * 100,
            coef,
            1e-4,
            "4 printed digits",
            MISPRINTS["alpha^(2)"],
        ).as_misprint()  # printed 7.695e-8: only the exponent's repair is reproduced
    )
    # weight of beta'0^2 in alpha^(2)(T): from the hierarchy at (0, 1) vs (1, 0)
    problem, ts, tau = gyro.scaled_problem(beta0), r.time_scale_s, r.T / r.time_scale_s
    unit_a, unit_b = (
        successive_approximations(problem, [0, 0, ts * ad, ts * bd], [0.0, tau], 2).terms[1][-1, 0]
        for ad, bd in ((1.0, 0.0), (0.0, 1.0))
    )
    checks.append(
        compare_rel(
            "weight of beta'0^2 in alpha^(2)(T)",
            "sect. 3",
            P["alpha2_beta_weight"],
            unit_b / unit_a,
            1e-9,
            "exact rational; the hierarchy is integrated at rtol 1e-12",
        )
    )
    checks.append(
        compare_rel(
            "alpha^(2)(T): hierarchy (1.3) vs rigorous integral of U g_2",
            "(1.3), (2.5)",
            (alpha2_T_enclosure[0] + alpha2_T_enclosure[1]) / 2,
            r.alpha2_T,
            1e-9,
            "DOP853 at rtol 1e-12 vs acb.integral",
        )
    )
    return SecondApproximation(
        checks=tuple(checks),
        alpha2_T=r.alpha2_T,
        coefficient_s2=coef,
        beta_weight=float(unit_b / unit_a),
    )


@dataclass(frozen=True)
class ExactMotion(SectionResult):
    """(2.1) integrated: the exact drift, the true nutation period and the mean drift."""

    drift_over_T: float
    true_period_s: float
    mean_drift: float
    nutation_amplitude_rad: float


def exact_motion(gyro: GimbalGyroscope, r: GimbalDrift) -> ExactMotion:
    """The exact equations (2.1) and their first integrals: the drift over T by DOP853 and
    Radau, the true nutation period and the mean drift over it by Poincare section and by
    quadrature, and Magnus's mean drift (sect. 3) against the exact one.

    Parameters
    ----------
    gyro : GimbalGyroscope
        The gyroscope of the example.
    r : GimbalDrift
        The analysis at the example (:func:`_analysis`).

    Returns
    -------
    ExactMotion
        The exact drift over T (1/s), the true period (s), the mean drift (1/s), the nutation
        amplitude (rad) and the checks.
    """
    P = PUBLISHED
    beta0 = math.radians(P["beta0_deg"])
    checks: list[Check] = []
    checks.append(
        compare_rel(
            "exact drift over T: DOP853 vs Radau",
            "(2.1)",
            r.drift_over_T_radau,
            r.drift_over_T,
            1e-8,
            "two integrators at rtol 1e-13 / 1e-12",
        )
    )
    checks.append(
        compare_rel(
            "true nutation period: Poincare section vs quadrature",
            "(2.1), first integrals",
            r.true_period_quadrature,
            r.true_period,
            1e-9,
            "quadrature of 2 int dbeta/beta' at rtol 1e-10",
        )
    )
    checks.append(
        compare_rel(
            "mean drift over the true period: section vs quadrature",
            "(2.1), first integrals",
            r.mean_drift_quadrature,
            r.mean_drift,
            1e-7,
            "quadrature of alpha' dbeta/beta' at rtol 1e-10; period error times alpha'0",
        )
    )
    amplitude = gyro.nutation_amplitude_rad(beta0, P["alpha_rate0"], P["beta_rate0"])
    checks.append(
        compare_rel(
            "Magnus vs exact mean drift",
            "sect. 3",
            r.mean_drift,
            r.magnus_drift,
            5 * amplitude,
            f"5 a: the next order in the nutation amplitude a = {amplitude:.3g} rad",
        )
    )
    return ExactMotion(
        checks=tuple(checks),
        drift_over_T=r.drift_over_T,
        true_period_s=r.true_period,
        mean_drift=r.mean_drift,
        nutation_amplitude_rad=float(amplitude),
    )


@cache
def _default() -> dict:
    """The sections in order: :func:`first_approximation_period`, :func:`drift_enclosure`,
    :func:`magnus_drift`, :func:`second_approximation`, :func:`exact_motion`; the JSON is the
    analysis's ``to_dict()`` with the side-by-side table and the checks."""
    P = PUBLISHED
    gyro = GimbalGyroscope.kuzmina1985()
    r = _analysis()
    out = r.to_dict()
    period = first_approximation_period(r)
    enclosure = drift_enclosure(gyro, r, out["bound_terms"])
    magnus = magnus_drift(r)
    second = second_approximation(gyro, r, out["alpha2_T_enclosure"])
    exact = exact_motion(gyro, r)
    out.update(
        {
            "paper": "kuzmina1985",
            "citation": CITATION,
            "published": {k: (list(v) if isinstance(v, tuple) else v) for k, v in P.items()},
            "side_by_side": {
                "drift_bound_published": list(enclosure.published),
                "drift_bound_ours": list(enclosure.bound),
                "drift_over_T_exact": exact.drift_over_T,
                "second_approximation_drift": second.alpha2_T / period.T_s,
                "mean_drift_true_period": exact.mean_drift,
                "magnus_drift": magnus.magnus_drift,
                "magnus_drift_published": P["magnus_drift"],
            },
            "misprints": MISPRINTS,
            "checks": check_dicts(period, enclosure, magnus, second, exact),
        }
    )
    return out


def reproduce_kuzmina1985() -> dict:
    """Every number of Kuzmina 1985, sect. 3, with its check (JSON-ready)."""
    return copy.deepcopy(_default())


# ----------------------------------------------------------------------------------------
# Figures of the reproduction page

#: Time samples over [0, T] of the figures' curves; every BAND_STRIDE-th one (t = k T / 16)
#: also gets the rigorous bound (2.8).
N_SAMPLES = 401
BAND_STRIDE = 25
#: Subintervals of the bound's majorant integrals at the intermediate times: 64 keeps the 15
#: extra evaluations near 0.1 s each (looser than the 400 used at T, still rigorous).
BAND_PIECES = 64


def _attrs(units: str, long_name: str) -> dict:
    return {"units": units, "long_name": long_name}


def _time_coords(t_s, ts_s: float) -> dict:
    return {
        "t": ("t", t_s, _attrs("s", "time t")),
        "tau": ("t", t_s / ts_s, _attrs("1", "scaled time tau = t / t* of (2.2)")),
    }


@cache
def _trajectories() -> dict:
    """alpha(t) - alpha0 exact (2.1) and the terms x_1..x_3 of (1.3) on ``N_SAMPLES`` times.

    Returns a dict of read-only arrays (rad, s): ``t_s``, ``exact``, ``terms`` (3, m).
    """

    P, r = PUBLISHED, _analysis()
    gyro = GimbalGyroscope.kuzmina1985()
    beta0 = r.beta0_rad
    t_s = np.linspace(0.0, r.T, N_SAMPLES)  # t_s[-1] == T exactly: the bound's own time
    sol = gyro.simulate(beta0, P["alpha_rate0"], P["beta_rate0"], r.T, t_eval=t_s)
    x0 = [0.0, 0.0, r.time_scale_s * P["alpha_rate0"], r.time_scale_s * P["beta_rate0"]]
    approx = successive_approximations(gyro.scaled_problem(beta0), x0, t_s / r.time_scale_s, 3)
    out = {"t_s": t_s, "exact": sol.y[0], "terms": approx.terms[:, :, 0]}
    for v in out.values():
        v.setflags(write=False)
    return out


@cache
def _band() -> dict:
    """The enclosure (2.8) of alpha(t) - alpha0 at t = k T / 16, k = 1..16 (rad).

    The last one is the analysis's own bound at T (400 pieces); the others are evaluated here
    with ``BAND_PIECES``. Returns ``index`` (positions in the time samples), ``lower``,
    ``upper``, ``remainder`` (floats rounded outwards).
    """
    import numpy as np

    P, r = PUBLISHED, _analysis()
    gyro = GimbalGyroscope.kuzmina1985()
    beta0, ts = r.beta0_rad, r.time_scale_s
    problem = gyro.scaled_problem(beta0)
    x0 = [0.0, 0.0, ts * P["alpha_rate0"], ts * P["beta_rate0"]]
    t_s = _trajectories()["t_s"]
    index = list(range(BAND_STRIDE, N_SAMPLES, BAND_STRIDE))
    lower, upper, remainder = [], [], []
    for i in index:
        if i == N_SAMPLES - 1:
            b = r.bound  # at T: reuse, do not recompute
        else:
            b = remainder_bound(
                problem,
                lambda s: gyro.cauchy_matrix(beta0, s, balls=True),
                x0,
                float(t_s[i] / ts),
                pieces=BAND_PIECES,
            )
        enc = b.enclosure()
        if enc is None:  # (2.7) fails: no band at this time
            for column in (lower, upper, remainder):
                column.append(math.nan)
            continue
        # float() rounds to nearest: step one ulp outwards to keep the enclosure rigorous
        lower.append(math.nextafter(float(enc.lower()), -math.inf))
        upper.append(math.nextafter(float(enc.upper()), math.inf))
        remainder.append(math.nextafter(float(b.remainder.upper()), math.inf))
    return {
        "index": np.array(index),
        "lower": np.array(lower),
        "upper": np.array(upper),
        "remainder": np.array(remainder),
    }


def alpha_approximations_dataset():
    """alpha(t) - alpha0 over [0, T]: exact (2.1) vs the partial sums X_1, X_2 of (1.3).

    Returns
    -------
    xarray.Dataset
        Over ``t`` (s, ``N_SAMPLES`` points; ``tau = t/t*`` alongside): ``alpha_exact``,
        ``alpha_X1``, ``alpha_X2``, ``alpha_x3`` (the third-order term), all in rad.
    """
    import xarray as xr

    r, tr = _analysis(), _trajectories()
    x = tr["terms"]
    ang = "rad"
    return xr.Dataset(
        {
            "alpha_exact": ("t", tr["exact"].copy(), _attrs(ang, "alpha - alpha0, exact (2.1)")),
            "alpha_X1": ("t", x[0].copy(), _attrs(ang, "first approximation X_1, (1.3)")),
            "alpha_X2": ("t", x[0] + x[1], _attrs(ang, "second approximation X_2, (1.2)-(1.3)")),
            "alpha_x3": ("t", x[2].copy(), _attrs(ang, "third-order term x_3 of (1.3)")),
        },
        coords=_time_coords(tr["t_s"], r.time_scale_s),
        attrs={
            "title": "alpha(t): exact vs the first and second approximations",
            "source": "Kuzmina 1985, eqs. (2.1), (1.2)-(1.3), sect. 3's example",
            "T_s": r.T,
            "eps": r.eps,
            "method": "exact: DOP853 rtol 1e-13; hierarchy (1.3): DOP853 rtol 1e-12",
        },
    )


def bound_band_dataset():
    """The rigorous enclosure (2.8) of alpha(t) - alpha0 at t = k T/16, around X_2.

    Returns
    -------
    xarray.Dataset
        Over ``t`` (s): ``alpha_exact``, ``alpha_X2`` (rad) everywhere; ``alpha_lower``,
        ``alpha_upper``, ``remainder_bound`` (rad) at the 16 bound times, NaN elsewhere;
        ``alpha_published_lower``, ``alpha_published_upper`` (rad): the printed (3.2) times T,
        at t = T only.
    """
    import numpy as np
    import xarray as xr

    r, tr, band = _analysis(), _trajectories(), _band()
    x = tr["terms"]
    m = tr["t_s"].size

    def at_nodes(values, index):
        out = np.full(m, math.nan)
        out[index] = values
        return out

    plo, phi = PUBLISHED["drift_enclosure"]
    last = np.array([m - 1])
    ang = "rad"
    return xr.Dataset(
        {
            "alpha_exact": ("t", tr["exact"].copy(), _attrs(ang, "alpha - alpha0, exact (2.1)")),
            "alpha_X2": ("t", x[0] + x[1], _attrs(ang, "second approximation X_2, (1.3)")),
            "alpha_lower": (
                "t",
                at_nodes(band["lower"], band["index"]),
                _attrs(ang, "rigorous lower bound of alpha - alpha0, (2.8)"),
            ),
            "alpha_upper": (
                "t",
                at_nodes(band["upper"], band["index"]),
                _attrs(ang, "rigorous upper bound of alpha - alpha0, (2.8)"),
            ),
            "remainder_bound": (
                "t",
                at_nodes(band["remainder"], band["index"]),
                _attrs(ang, "c_1* + b_1 v* + a_1 v*^2, right-hand side of (2.8)"),
            ),
            "alpha_published_lower": (
                "t",
                at_nodes([plo * r.T], last),
                _attrs(ang, "published lower bound of alpha(T) - alpha0, (3.2) times T"),
            ),
            "alpha_published_upper": (
                "t",
                at_nodes([phi * r.T], last),
                _attrs(ang, "published upper bound of alpha(T) - alpha0, (3.2) times T"),
            ),
        },
        coords=_time_coords(tr["t_s"], r.time_scale_s),
        attrs={
            "title": "Rigorous a-posteriori enclosure of alpha(t) around the second approximation",
            "source": "Kuzmina 1985, eqs. (2.6)-(2.8), (3.2)",
            "T_s": r.T,
            "band_pieces": f"{BAND_PIECES} before T, 400 at T",
            "theorem": (
                f"the theorem's a-priori bound (sect. 1) does not cover eps = {r.eps:.3g} "
                f"(eps_* = {r.theorem[2].eps_star:.3g} for n = 2): not drawn"
            ),
        },
    )


def drift_rates_dataset():
    """The drift estimates of sect. 3 side by side, ours and the printed ones (1/s).

    Returns
    -------
    xarray.Dataset
        Over ``estimate`` (labels): ``drift`` (1/s), ``drift_lower``, ``drift_upper`` (1/s, NaN
        for a point value), ``published`` (1 for a printed number).
    """
    import numpy as np
    import xarray as xr

    P, r = PUBLISHED, _analysis()
    nan = math.nan
    lo, hi = r.drift_bound or (nan, nan)
    plo, phi = P["drift_enclosure"]
    rows = [
        ("exact (alpha(T) - alpha0)/T, (2.1)", r.drift_over_T, nan, nan, 0),
        ("rigorous enclosure, ours (2.8)", (lo + hi) / 2, lo, hi, 0),
        ("enclosure, published (3.2)", (plo + phi) / 2, plo, phi, 1),
        ("second approximation alpha2(T)/T, (1.3)", r.alpha2_T / r.T, nan, nan, 0),
        ("mean drift over the true period", r.mean_drift, nan, nan, 0),
        ("Magnus (averaging), ours", r.magnus_drift, nan, nan, 0),
        ("Magnus, published (sect. 3)", P["magnus_drift"], nan, nan, 1),
    ]
    labels, value, lower, upper, published = zip(*rows, strict=True)
    rate = "1/s"
    return xr.Dataset(
        {
            "drift": ("estimate", np.array(value), _attrs(rate, "drift rate of alpha (rad/s)")),
            "drift_lower": (
                "estimate",
                np.array(lower),
                _attrs(rate, "lower end of the interval (NaN: a point value)"),
            ),
            "drift_upper": (
                "estimate",
                np.array(upper),
                _attrs(rate, "upper end of the interval (NaN: a point value)"),
            ),
            "published": (
                "estimate",
                np.array(published, dtype=np.int8),
                _attrs("1", "1: printed in the paper, 0: this reproduction"),
            ),
        },
        coords={"estimate": ("estimate", list(labels), _attrs("1", "estimate and its source"))},
        attrs={
            "title": "Drift of the gimbaled gyroscope at sect. 3's example",
            "source": "Kuzmina 1985, eqs. (2.8), (3.2), sect. 3 (Magnus)",
            "T_s": r.T,
            "true_period_s": r.true_period,
        },
    )


def _approximations_caption(ds) -> str:
    exact = ds["alpha_exact"].values
    e1 = float(np.max(np.abs(ds["alpha_X1"].values - exact)))
    e2 = float(np.max(np.abs(ds["alpha_X2"].values - exact)))
    return (
        "alpha(t) - alpha0 of (2.1) over one period T of the first approximation (sect. 3's "
        "example), against the partial sums X_1, X_2 of the successive approximations (1.3); "
        "below, their errors: X_1 misses a second-order term, X_2 only the third-order one "
        f"(largest error {e2 / e1:.2g} of X_1's)."
    )


def _drift_caption(ds) -> str:
    names = [str(n) for n in ds["estimate"].values]
    drift = dict(zip(names, ds["drift"].values.tolist(), strict=True))
    exact = next(v for n, v in drift.items() if n.startswith("exact"))
    mean = next(v for n, v in drift.items() if n.startswith("mean drift"))
    return (
        "Drift rates in 1/s at sect. 3's example: the exact (alpha(T) - alpha0)/T, our "
        "rigorous enclosure (2.8) and the published one (3.2), the second approximation "
        "alpha^(2)(T)/T, the mean drift over the true nutation period, and Magnus's value "
        f"(ours and printed). Over T the drift is {exact / mean:.1f} times the mean drift: the "
        "first-order oscillation has not closed at T (see the explanation)."
    )


def _figures() -> tuple:
    from gyrodyn.plotting.gimbal import plot_alpha_approximations, plot_bound_band, plot_drift_rates
    from gyrodyn.reproduce.figures import Figure

    return (
        Figure(
            "alpha_approximations",
            _approximations_caption,
            alpha_approximations_dataset,
            plot_alpha_approximations,
        ),
        Figure(
            "bound_band",
            "The rigorous a-posteriori enclosure (2.8), alpha^(1) + alpha^(2) +- (c_1* + b_1 v* + "
            "a_1 v*^2), evaluated in ball arithmetic at the 16 times t = k T/16 only (the bound "
            "holds at each evaluated time; between them nothing is claimed), with the exact "
            "alpha(t) inside it; at t = T the published enclosure (3.2) times T beside ours. The "
            "theorem's a-priori bound of sect. 1 does not cover this initial condition (eps > "
            "eps_*), so it is not drawn.",
            bound_band_dataset,
            plot_bound_band,
        ),
        Figure(
            "drift_rates",
            _drift_caption,
            drift_rates_dataset,
            plot_drift_rates,
        ),
    )


#: The figures of this paper's page (:class:`gyrodyn.reproduce.figures.Figure`).
FIGURES: tuple = _figures()
