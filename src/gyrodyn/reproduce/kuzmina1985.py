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
from functools import cache

from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift
from gyrodyn.bounds.successive import successive_approximations
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
from gyrodyn.reproduce.checks import Check, compare_digits, compare_rel

__all__ = ["PUBLISHED", "reproduce_kuzmina1985"]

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
def _default() -> dict:
    P = PUBLISHED
    gyro = GimbalGyroscope.kuzmina1985()
    beta0 = math.radians(P["beta0_deg"])
    r = analyze_gimbal_drift(gyro, beta0, P["alpha_rate0"], P["beta_rate0"])
    out = r.to_dict()
    cos_b = abs(math.cos(beta0))
    checks: list[Check] = []
    checks.append(
        compare_digits(
            "period of the first approximation, T |cos beta0|",
            "sect. 3",
            P["T_coefficient_s"],
            r.T * cos_b,
            6,
            "T = 2 pi sqrt(I B0)/(H |cos beta0|)",
        )
    )
    checks.append(
        Check(
            "conditions (3.1) hold at the example",
            "(3.1), (2.7)",
            "1 - b > 0, (1 - b)^2 - 4ac > 0",
            f"b = {out['bound_terms']['b']:.4g}, a c = "
            f"{out['bound_terms']['a'] * out['bound_terms']['c']:.4g}",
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
    checks.append(
        compare_digits(
            "Magnus mean drift",
            "sect. 3",
            P["magnus_drift"],
            r.magnus_drift,
            3,
            "averaging to second order in the rates",
        )
    )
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
        )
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
            (out["alpha2_T_enclosure"][0] + out["alpha2_T_enclosure"][1]) / 2,
            r.alpha2_T,
            1e-9,
            "DOP853 at rtol 1e-12 vs acb.integral",
        )
    )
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
    out.update(
        {
            "paper": "kuzmina1985",
            "citation": CITATION,
            "published": {k: (list(v) if isinstance(v, tuple) else v) for k, v in P.items()},
            "side_by_side": {
                "drift_bound_published": list(P["drift_enclosure"]),
                "drift_bound_ours": [lo, hi],
                "drift_over_T_exact": r.drift_over_T,
                "second_approximation_drift": r.alpha2_T / r.T,
                "mean_drift_true_period": r.mean_drift,
                "magnus_drift": r.magnus_drift,
                "magnus_drift_published": P["magnus_drift"],
            },
            "misprints": MISPRINTS,
            "checks": [c.to_dict() for c in checks],
        }
    )
    return out


def reproduce_kuzmina1985() -> dict:
    """Every number of Kuzmina 1985, sect. 3, with its check (JSON-ready)."""
    return copy.deepcopy(_default())


#: The figures of this paper's page (:class:`gyrodyn.reproduce.figures.Figure`).
FIGURES: tuple = ()
