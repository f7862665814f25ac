"""Reproduction of V. N. Koshlyakov, "On the theory of gyrocompasses", PMM 23 (1959).

Every number the paper prints is recomputed, and each is also obtained by a second,
independent method (closed form vs matrix exponential vs numerical integration; the batched
Runge-Kutta engine vs SciPy's DOP853).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from gyrodyn.constants.earth import EARTH, KNOT_M_S, Earth
from gyrodyn.errors import GyrodynWarning
from gyrodyn.models.two_rotor_gyrocompass import (
    GRAM_FORCE_CM_N_M,
    HighLatitudeCompass,
    TwoRotorGyrocompass,
    characteristic_coefficients_constant,
    tuned_matrix,
    two_rotor_system,
)
from gyrodyn.plotting.gyrocompass import (
    plot_multiplier_cases,
    plot_swing_up,
    plot_two_rotor_chart,
)
from gyrodyn.reproduce.checks import (
    Check,
    SectionResult,
    check_dicts,
    compare_digits,
    compare_rel,
    rel_diff,
)
from gyrodyn.reproduce.figures import Figure
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.floquet import monodromy
from gyrodyn.stability.linear import biquadratic_roots
from gyrodyn.stability.lyapunov import ReciprocalVerdict, lyapunov_region, reciprocal_invariants
from gyrodyn.stability.solve import FloquetSolution, max_amplification, solve_floquet

__all__ = [
    "FIGURES",
    "PUBLISHED",
    "circulation_forms",
    "compute_multipliers",
    "compute_stability_chart",
    "compute_swing_up",
    "first_approximation",
    "integration",
    "monodromy_structure",
    "operating_point",
    "paper_ball_system",
    "physical_parameters",
    "reproduce_koshlyakov1959",
    "schuler_tuning",
    "swing_up",
    "validated",
]

CITATION = (
    "V. N. Koshlyakov, K teorii girokompasov (On the theory of gyrocompasses), PMM 23(5), 1959"
)

#: Numbers printed in the paper (sect. 4), with their equation numbers.
PUBLISHED = {
    "p2": 2.0300e-5,  # s^-2, sect. 4
    "Omega0_sq": 1.02438e-5,  # s^-2, sect. 4
    "nu2": 0.15376e-5,  # s^-2, sect. 4
    "m": 1.405799e-3,  # s^-1, (4.13)
    "q": 6.655935e-3,  # s^-1, (4.13)
    "matrix_4_16": [
        [0.932136, 28.392466, -1.123568, -0.491128],
        [-0.00456165, 0.932136, -0.0909062, -0.031682],
        [-0.00558646, -0.0865987, 0.492616, -0.177823],
        [-0.0160291, -0.198115, 4.249876, 0.492616],
    ],
    "eq_4_17": (-2.849, 3.805),  # (A1, A2) of rho^4 - 2.849 rho^3 + 3.805 rho^2 - ...
    "eq_4_18": (-2.848, 3.809),  # "Strela" integration of (4.5)
    "latitude_deg": 80.0,
    "speed_kn": 30.0,
    "period_min": 4.0,
    "Pl_gf_cm": 4550.0,
    "s_gf_cm": 200.0,
    "2B_gf_cm_s": 21e4,
}


def _scipy_monodromy(A, period: float) -> np.ndarray:
    """Monodromy by SciPy's DOP853 (an integrator independent of gyrodyn's engine)."""
    sol = solve_ivp(
        lambda t, y: (A(t) @ y.reshape(4, 4)).ravel(),
        (0.0, period),
        np.eye(4).ravel(),
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
    )
    return sol.y[:, -1].reshape(4, 4)


def paper_ball_system(earth: Earth = EARTH):
    """(4.5) with the printed p^2, Omega0^2, nu^2 of sect. 4 in ball arithmetic (the
    ``BallTrigSystem`` of ``HighLatitudeCompass.from_paper``), at the current precision.

    The printed decimals are read as decimals (``arb("0.15376e-5")``), so the balls contain
    the numbers the paper prints, not their binary roundings.
    """
    from flint import arb

    from gyrodyn.analysis.certify import high_latitude_ball_system

    P = PUBLISHED
    return high_latitude_ball_system(
        arb(repr(P["latitude_deg"])) * arb.pi() / 180, arb(repr(earth.rate_rad_s)),
        arb(repr(P["nu2"])), arb(repr(P["p2"])), arb(repr(P["Omega0_sq"])),
        arb(repr(P["period_min"])) * 60,
    )  # fmt: skip


def _validated_checks(P: dict, A1: float, A2: float, earth: Earth) -> list[Check]:
    """(4.18) and (3.8) in ball arithmetic: a guaranteed enclosure of M, stability proved."""
    from flint import arb, ctx

    from gyrodyn.bounds.validated import (
        Verdict,
        enclose_monodromy,
        lyapunov_certificate,
        reciprocal_invariants_ball,
    )
    from gyrodyn.bounds.validated.decimals import decimal_interval

    old = ctx.prec
    ctx.prec = 53
    try:
        enc = enclose_monodromy(paper_ball_system(earth), prec=53)
        B1, B2 = reciprocal_invariants_ball(enc.matrix)
        cert = lyapunov_certificate(B1, B2)
    finally:
        ctx.prec = old
    i1, i2 = decimal_interval(B1, 13), decimal_interval(B2, 13)
    half = 0.5e-3 * (1 + 1e-9)
    return [
        Check(
            "stable by (3.8): proved in ball arithmetic",
            "(3.8), (4.18)",
            "stable",
            f"{cert.verdict.value}: A1 in [{i1[0]}, {i1[1]}], A2 in [{i2[0]}, {i2[1]}] "
            f"(53 bits, monodromy width {enc.width:.1e})",
            cert.verdict is Verdict.PROVED,
            "every point of the enclosure inside (3.8)",
        ),
        Check(
            "A1, A2 of (4.18) and the engine inside the guaranteed enclosure",
            "(4.18)",
            f"{P['eq_4_18'][0]}, {P['eq_4_18'][1]} (3 decimals)",
            f"engine {A1:.12f}, {A2:.12f}",
            bool(
                abs(B1 - P["eq_4_18"][0]) < half
                and abs(B2 - P["eq_4_18"][1]) < half
                and B1.overlaps(arb(A1, 1e-9))
                and B2.overlaps(arb(A2, 1e-9))
            ),
            "printed digits; engine within its error 1e-9",
        ),
    ]


# --- the sections of the paper, one function each --------------------------------------------


@dataclass(frozen=True)
class OperatingPoint(SectionResult):
    """Sect. 2 and 4: the high-latitude compass (4.5) from the printed p^2, Omega0^2, nu^2."""

    latitude_rad: float
    period_s: float
    omega_rad_s: float
    compass: HighLatitudeCompass
    mu: float


def operating_point(earth: Earth = EARTH) -> OperatingPoint:
    """Sect. 2 and 4: the system (4.5) at phi = 80 deg, T = 4 min, built from the printed
    intermediate quantities p^2, Omega0^2 = (2/pi mu omega)^2 and nu^2 (no checks).

    Parameters
    ----------
    earth : Earth
        Earth constants (its rotation rate u enters (4.5)).

    Returns
    -------
    OperatingPoint
        Latitude, circulation period T, circulation rate omega = 2 pi/T, the compass and
        mu of (4.2).
    """
    P = PUBLISHED
    phi = math.radians(P["latitude_deg"])
    period = P["period_min"] * 60.0
    hl = HighLatitudeCompass.from_paper(
        P["p2"], P["Omega0_sq"], P["nu2"], phi, period, earth.rate_rad_s
    )
    return OperatingPoint(
        checks=(),
        latitude_rad=phi,
        period_s=period,
        omega_rad_s=2 * math.pi / period,
        compass=hl,
        mu=float(hl.mu),
    )


@dataclass(frozen=True)
class FirstApproximationResult(SectionResult):
    """Sect. 4, (4.11)-(4.17): the piecewise-constant first approximation."""

    m: float
    q: float
    monodromy: np.ndarray
    A1: float
    A2: float


def first_approximation(
    op: OperatingPoint, earth: Earth = EARTH, rtol: float = 1e-10
) -> FirstApproximationResult:
    """Sect. 4, (4.11)-(4.17): Omega(t) replaced by the square wave +-Omega0.

    Checks m and q of (4.13), the band (4.11) nu^2 < Omega0^2 < p^2, every element of the
    monodromy matrix (4.16) (the closed form (4.14)-(4.15) also against the matrix
    exponential and Runge-Kutta integration of the two constant halves), A1, A2 of (4.17)
    and Lyapunov's criterion (3.8) on them.

    Parameters
    ----------
    op : OperatingPoint
        The system of :func:`operating_point`.
    earth : Earth
        Earth constants.
    rtol : float
        Relative tolerance of the integration of the halves.

    Returns
    -------
    FirstApproximationResult
        m, q (1/s), the monodromy matrix of (4.16), A1, A2 of (4.17) and the checks.
    """
    P = PUBLISHED
    phi, period, hl = op.latitude_rad, op.period_s, op.compass
    checks: list[Check] = []
    fa = hl.first_approximation()
    checks.append(
        compare_rel(
            "m",
            "(4.13)",
            P["m"],
            float(fa.m),
            1e-5,
            "7 printed digits; rounding of p2, Omega0^2, nu^2",
        )
    )
    checks.append(
        compare_rel(
            "q",
            "(4.13)",
            P["q"],
            float(fa.q),
            1e-5,
            "7 printed digits; rounding of p2, Omega0^2, nu^2",
        )
    )
    checks.append(
        Check(
            "Omega0^2 in the band (4.11)",
            "(4.11)",
            "nu^2 < Omega0^2 < p^2",
            str(bool(fa.in_band)),
            bool(fa.in_band),
            "exact",
        )
    )

    M1 = fa.monodromy
    pub = np.array(P["matrix_4_16"])
    for j in range(4):
        for k in range(4):
            checks.append(
                compare_rel(
                    f"x_{j + 1}{k + 1}(T)",
                    "(4.16)",
                    float(pub[j, k]),
                    float(M1[j, k]),
                    1e-3,
                    "printed 6 digits, computed by hand from constants printed to 4-5 digits",
                )
            )
    # second and third methods for (4.16): matrix exponential (Pade) and numerical integration
    A_minus = tuned_matrix(phi, earth.rate_rad_s, P["nu2"], P["p2"], -hl.Omega0)
    A_plus = tuned_matrix(phi, earth.rate_rad_s, P["nu2"], P["p2"], hl.Omega0)
    half = period / 2
    M_expm = expm(A_plus * half) @ expm(A_minus * half)
    M_int = (
        monodromy(lambda t: A_plus, half, rtol=rtol).matrix
        @ monodromy(lambda t: A_minus, half, rtol=rtol).matrix
    )
    for label, other in (("scipy.linalg.expm", M_expm), ("Runge-Kutta integration", M_int)):
        d = float(np.max(np.abs(M1 - other)) / np.max(np.abs(M1)))
        checks.append(
            Check(
                f"(4.14) closed form vs {label}",
                "(4.14)-(4.16)",
                None,
                d,
                d < 1e-8,
                "rel <= 1e-8 (integration tolerance 1e-10 over 2 half-periods)",
                d,
            )
        )

    A1f, A2f = (float(a) for a in reciprocal_invariants(M1))
    A1p, A2p = (float(a) for a in reciprocal_invariants(pub))
    # The printed matrix (4.16) itself gives A1 = -2.849504: (4.17) is truncated, not rounded,
    # to three decimals, so agreement is to one unit of the last printed place.
    trunc = f"abs < 1e-3 (3 decimals, truncated: the printed (4.16) gives A1 = {A1p:.6f}, A2 = {A2p:.6f})"
    for label, pubv, ours in (("A1", P["eq_4_17"][0], A1f), ("A2", P["eq_4_17"][1], A2f)):
        d = abs(ours - pubv)
        checks.append(
            Check(
                f"{label} (first approximation)",
                "(4.17)",
                pubv,
                ours,
                d < 1e-3,
                trunc,
                d / abs(pubv),
            )
        )
    checks.append(
        Check(
            "stable by (3.8), first approximation",
            "(3.8), (4.17)",
            "stable",
            "stable" if lyapunov_region(A1f, A2f) else "unstable",
            bool(lyapunov_region(A1f, A2f)),
            "exact inequalities",
        )
    )
    return FirstApproximationResult(
        checks=tuple(checks), m=float(fa.m), q=float(fa.q), monodromy=M1, A1=A1f, A2=A2f
    )


@dataclass(frozen=True)
class IntegrationResult(SectionResult):
    """Sect. 3-4, (4.18): the monodromy of (4.5) by integration over one period."""

    solution: FloquetSolution
    A1: float
    A2: float
    stable: bool


def integration(op: OperatingPoint, rtol: float = 1e-10) -> IntegrationResult:
    """Sect. 3-4, (4.18): the paper's "Strela" integration of (4.5) over one circulation.

    Checks A1, A2 of the characteristic equation of the monodromy matrix against (4.18) to
    the printed digits, Lyapunov's criterion (3.8) with the integration error as margin, and
    gyrodyn's engine against SciPy's DOP853.

    Parameters
    ----------
    op : OperatingPoint
        The system of :func:`operating_point`.
    rtol : float
        Relative tolerance of the integration.

    Returns
    -------
    IntegrationResult
        The Floquet solution, A1, A2, the verdict of (3.8) and the checks.
    """
    P = PUBLISHED
    hl = op.compass
    checks: list[Check] = []
    sol = solve_floquet(hl.system(), rtol=rtol)
    A1, A2 = float(sol.A1), float(sol.A2)
    checks.append(compare_digits("A1 by integrating (4.5)", "(4.18)", P["eq_4_18"][0], A1, 3))
    checks.append(compare_digits("A2 by integrating (4.5)", "(4.18)", P["eq_4_18"][1], A2, 3))
    checks.append(
        Check(
            "stable by (3.8), integration of (4.5)",
            "(3.8), (4.18)",
            "stable",
            "stable" if bool(sol.stable) else sol.verdicts().item().name,
            bool(sol.stable),
            "(3.8) with the integration error as margin",
        )
    )
    M_ref = _scipy_monodromy(hl.matrix, op.period_s)
    A1r, A2r = (float(a) for a in reciprocal_invariants(M_ref))
    d_inv = max(abs(A1 - A1r), abs(A2 - A2r))
    checks.append(
        Check(
            "A1, A2: gyrodyn engine vs SciPy DOP853",
            "(4.18)",
            None,
            d_inv,
            d_inv < 1e-7,
            "abs <= 1e-7 (both integrators at rtol <= 1e-10)",
            d_inv,
        )
    )
    return IntegrationResult(
        checks=tuple(checks), solution=sol, A1=A1, A2=A2, stable=bool(sol.stable)
    )


@dataclass(frozen=True)
class ValidatedResult(SectionResult):
    """(3.8), (4.18) in ball arithmetic."""


def validated(integ: IntegrationResult, earth: Earth = EARTH) -> ValidatedResult:
    """(3.8) and (4.18) proved: a guaranteed enclosure of the monodromy of (4.5) with the
    printed p^2, Omega0^2, nu^2 (:func:`paper_ball_system`), stability certified by (3.8),
    and the printed (4.18) and the engine's A1, A2 inside it.

    Parameters
    ----------
    integ : IntegrationResult
        The float integration of :func:`integration`.
    earth : Earth
        Earth constants.

    Returns
    -------
    ValidatedResult
        The two checks.
    """
    return ValidatedResult(checks=tuple(_validated_checks(PUBLISHED, integ.A1, integ.A2, earth)))


@dataclass(frozen=True)
class StructureResult(SectionResult):
    """Sect. 3: the structure of the monodromy matrix (Liouville, reciprocity, symplecticity)."""

    liouville_residual: float
    reciprocity_residual: float
    symplecticity_residual: float
    multiplier_pairing: float


def monodromy_structure(integ: IntegrationResult) -> StructureResult:
    """Sect. 3, (3.8) ff.: det M = 1 (Liouville, tr A = 0 in (4.5)), the reciprocal
    characteristic equation, M^T J M = J and the multipliers in pairs rho, 1/rho.

    Parameters
    ----------
    integ : IntegrationResult
        The integration of :func:`integration`.

    Returns
    -------
    StructureResult
        The residuals and their checks.
    """
    sol = integ.solution
    checks: list[Check] = []
    liou = float(sol.monodromy.liouville_residual)
    checks.append(
        Check(
            "det M = exp(int tr A) = 1",
            "Liouville; tr A = 0 in (4.5)",
            1.0,
            float(np.linalg.det(sol.monodromy.matrix)),
            liou < 1e-8,
            "abs <= 1e-8",
            liou,
        )
    )
    rec = float(sol.reciprocity_residual)
    checks.append(
        Check(
            "characteristic equation reciprocal",
            "(3.8) ff.",
            0.0,
            rec,
            rec < 1e-8,
            "abs <= 1e-8",
            rec,
        )
    )
    symp = float(sol.symplecticity_residual)
    checks.append(
        Check(
            "M^T J M = J (Hamiltonian structure)",
            "module docstring",
            0.0,
            symp,
            symp < 1e-8,
            "rel <= 1e-8",
            symp,
        )
    )
    mods = np.abs(sol.multipliers)
    pair = float(np.max(np.abs(np.sort(mods) * np.sort(mods)[::-1] - 1)))
    checks.append(
        Check(
            "multipliers in pairs rho, 1/rho",
            "(3.8) ff.",
            0.0,
            pair,
            pair < 1e-6,
            "abs <= 1e-6 (eigenvalues near the unit circle are ill-conditioned: ~sqrt(eps))",
            pair,
        )
    )
    return StructureResult(
        checks=tuple(checks),
        liouville_residual=liou,
        reciprocity_residual=rec,
        symplecticity_residual=symp,
        multiplier_pairing=pair,
    )


@dataclass(frozen=True)
class PhysicalParameters(SectionResult):
    """Sect. 2 and 4: the printed Pl, s, 2B, speed in physical units, against p^2, Omega0^2,
    nu^2."""

    compass: TwoRotorGyrocompass
    speed_m_s: float
    north: Maneuver
    p2: float
    Omega0_sq: float
    nu2: float
    implied_2B_N_m_s: float
    implied_mu: float
    implied_speed_m_s: float

    def physical_parameters(self) -> dict:
        """The JSON block ``physical_parameters``."""
        compass = self.compass
        return {
            "Pl_N_m": compass.pendulous_moment_N_m,
            "s_N_m": compass.spring_stiffness_N_m,
            "2B_N_m_s": compass.spin_momentum_N_m_s,
            "speed_m_s": self.speed_m_s,
            "tuning_ratio_2Bg_over_PlRu": float(compass.tuning_ratio),
        }

    def discrepancy(self) -> dict:
        """The JSON block ``discrepancy``: why the physical values differ from the printed."""
        P = PUBLISHED
        p2_phys, Om2_phys, nu2_phys = self.p2, self.Omega0_sq, self.nu2
        implied_2B, implied_mu = self.implied_2B_N_m_s, self.implied_mu
        implied_speed = self.implied_speed_m_s
        return {
            "p2_physical": p2_phys,
            "Omega0_sq_physical": Om2_phys,
            "nu2_physical": nu2_phys,
            "p2_rel_diff": p2_phys / P["p2"] - 1,
            "Omega0_sq_rel_diff": Om2_phys / P["Omega0_sq"] - 1,
            "nu2_rel_diff": nu2_phys / P["nu2"] - 1,
            "nu2_with_g_9.81_R_6380km": 9.81 / 6.38e6,
            "implied_2B_gf_cm_s": implied_2B / GRAM_FORCE_CM_N_M,
            "implied_speed_kn": implied_speed / KNOT_M_S,
            "implied_mu": implied_mu,
            "explanation": (
                "nu^2: the paper's 0.15376e-5 is g/R with g = 9.81 m/s^2 and R = 6380 km "
                f"(= {9.81 / 6.38e6:.5e}); ours uses standard gravity and the mean radius. "
                f"p^2: Pl s/(2B sin phi)^2 with the printed Pl, s, 2B gives {p2_phys:.5e}, "
                f"{100 * (p2_phys / P['p2'] - 1):+.2f}% off the printed 2.0300e-5; since sin^2(eps0) <= 1 "
                "no choice of Earth constants closes the gap, which needs 2B = "
                f"{implied_2B / GRAM_FORCE_CM_N_M:.4g} g cm s instead of the printed 21e4 "
                "(a misprint of '21.5', or a different s): the printed matrix (4.16) is "
                "reproduced from the printed p^2, so the paper computed with p^2 = 2.0300e-5. "
                f"Omega0^2: (2/pi mu omega)^2 at 30 kn gives {Om2_phys:.5e} "
                f"({100 * (Om2_phys / P['Omega0_sq'] - 1):+.2f}%); the printed value implies "
                f"mu = {implied_mu:.5f}, a speed of {implied_speed / KNOT_M_S:.2f} kn with our R u cos(phi): "
                "within the rounding of R, u, cos 80 deg and the knot of a 1959 hand computation."
            ),
        }


def _p2_check(op: OperatingPoint, p2_phys: float, implied_2B: float, earth: Earth) -> Check:
    """p^2 of (4.4) from the printed Pl, s, 2B against the printed p^2: a misprint where the
    gap exceeds what 1959's Earth constants explain and the printed matrix (4.16) is
    reproduced from the printed p^2 but not from the p^2 of the printed Pl, s, 2B."""
    P = PUBLISHED
    pub = np.array(P["matrix_4_16"])

    def worst(p2: float) -> float:  # the largest relative error of (4.16) computed with p2
        hl = HighLatitudeCompass.from_paper(
            p2, P["Omega0_sq"], P["nu2"], op.latitude_rad, op.period_s, earth.rate_rad_s
        )
        return float(np.max(np.abs(hl.first_approximation().monodromy - pub) / np.abs(pub)))

    rtol, matrix_rtol = 5e-3, 1e-3  # as nu^2 (constants of 1959) and as (4.16)
    d = rel_diff(p2_phys, P["p2"])
    with_printed, with_physical = worst(P["p2"]), worst(p2_phys)
    misprint = d > rtol and with_printed <= matrix_rtol < with_physical
    note = (
        f"printed: p^2 = {P['p2']:.4e} 1/s^2 beside Pl = {P['Pl_gf_cm']:g} g cm, "
        f"s = {P['s_gf_cm']:g} g cm, 2B = {P['2B_gf_cm_s']:.3g} g cm s; derived: "
        f"Pl s/(2B sin phi)^2 = {p2_phys:.5e} ({100 * (p2_phys / P['p2'] - 1):+.2f}%), which "
        f"needs 2B = {implied_2B / GRAM_FORCE_CM_N_M:.4g} g cm s; decided by (4.16): computed "
        f"with the printed p^2 no element is more than {with_printed:.1e} (relative) off the "
        f"print, with the p^2 of the printed 2B up to {with_physical:.1e}, so the paper "
        "computed with the printed p^2 and the printed 2B (or s) is the misprint; no choice "
        "of Earth constants closes the gap (see discrepancy)."
    )
    return Check(
        "p^2 = Pl s/(2B sin phi)^2 from the printed Pl, s, 2B",
        "(4.4), sect. 4",
        P["p2"],
        p2_phys,
        bool(d <= rtol or misprint),
        f"rel <= {rtol:g} (differences of g, R between 1959 and today); else a misprint "
        f"if (4.16) is reproduced (rel <= {matrix_rtol:g}) from the printed p^2 only",
        d,
        note,
        "misprint" if misprint else "",
    )


def physical_parameters(op: OperatingPoint, earth: Earth = EARTH) -> PhysicalParameters:
    """Sect. 2 and 4: p^2 = Pl s/(2B sin phi)^2, Omega0^2 = (2/pi mu omega)^2 and nu^2 = g/R
    (2.4) recomputed from the printed Pl, s, 2B and 30 kn, and the 2B, mu and speed that the
    printed p^2 and Omega0^2 imply.

    Parameters
    ----------
    op : OperatingPoint
        The operating point of :func:`operating_point`.
    earth : Earth
        Earth constants (today's g, R, u).

    Returns
    -------
    PhysicalParameters
        The compass, the circulation started North, the physical p^2, Omega0^2, nu^2, the
        implied values and the two checks of nu^2.
    """
    P = PUBLISHED
    phi, period, omega = op.latitude_rad, op.period_s, op.omega_rad_s
    compass = TwoRotorGyrocompass(
        P["Pl_gf_cm"] * GRAM_FORCE_CM_N_M,
        P["s_gf_cm"] * GRAM_FORCE_CM_N_M,
        P["2B_gf_cm_s"] * GRAM_FORCE_CM_N_M,
        earth,
    )
    speed = P["speed_kn"] * KNOT_M_S
    north = Maneuver.circulation(phi, speed, period, 0.0, "port", earth)
    phys = HighLatitudeCompass.from_physical(compass, north)
    p2_phys, Om2_phys, nu2_phys = float(phys.p2), float(phys.Omega0) ** 2, float(phys.nu2)
    implied_2B = math.sqrt(
        compass.pendulous_moment_N_m * compass.spring_stiffness_N_m / (P["p2"] * math.sin(phi) ** 2)
    )
    implied_mu = math.pi / 2 * math.sqrt(P["Omega0_sq"]) / omega
    implied_speed = implied_mu * earth.equatorial_speed_m_s * math.cos(phi)
    checks = (
        compare_rel(
            "nu^2 = g/R",
            "(2.4), sect. 4",
            P["nu2"],
            nu2_phys,
            5e-3,
            "differences of g, R between 1959 and today",
            "see discrepancy",
        ),
        compare_rel(
            "nu^2 = g/R with g = 9.81 m/s^2, R = 6380 km",
            "sect. 4",
            P["nu2"],
            9.81 / 6.38e6,
            5e-5,
            "5 printed digits: confirms the paper's constants",
        ),
        _p2_check(op, p2_phys, implied_2B, earth),
    )
    return PhysicalParameters(
        checks=checks,
        compass=compass,
        speed_m_s=speed,
        north=north,
        p2=p2_phys,
        Omega0_sq=Om2_phys,
        nu2=nu2_phys,
        implied_2B_N_m_s=implied_2B,
        implied_mu=implied_mu,
        implied_speed_m_s=implied_speed,
    )


@dataclass(frozen=True)
class CirculationForms(SectionResult):
    """Sect. 3-4: the circulation started East (3.1) vs North (4.1); exact vs simplified."""

    truncation: tuple[dict, ...]


def circulation_forms(
    op: OperatingPoint, phys: PhysicalParameters, earth: Earth = EARTH, rtol: float = 1e-10
) -> CirculationForms:
    """Sect. 3-4: the physical compass on the circulation started East, (3.1), (3.4)-(3.5),
    and North, (4.1)-(4.2) (a time shift of T/4: similar monodromy matrices), and the
    simplified, exact and full forms of the equations at 70, 75 and 80 deg.

    Parameters
    ----------
    op : OperatingPoint
        The operating point of :func:`operating_point`.
    phys : PhysicalParameters
        The physical compass of :func:`physical_parameters`.
    earth : Earth
        Earth constants.
    rtol : float
        Relative tolerance of the integrations.

    Returns
    -------
    CirculationForms
        One row per latitude (the JSON block ``truncation_mu``) and the East/North check.
    """
    phi, period = op.latitude_rad, op.period_s
    compass, north, speed = phys.compass, phys.north, phys.speed_m_s
    with warnings.catch_warnings():
        warnings.simplefilter(
            "ignore"
        )  # the printed compass violates (2.2) by 2.5%: recorded below
        east = Maneuver.circulation(phi, speed, period, math.pi / 2, "port", earth)
        s_n = solve_floquet(two_rotor_system(compass, north, "exact"), rtol=rtol)
        s_e = solve_floquet(two_rotor_system(compass, east, "exact"), rtol=rtol)
        d_ne = float(max(abs(s_n.A1 - s_e.A1), abs(s_n.A2 - s_e.A2)))
        check = Check(
            "A1, A2: circulation started East (3.1) vs North (sect. 4)",
            "(3.4)/(3.5) vs (4.1)/(4.2)",
            None,
            d_ne,
            d_ne < 1e-8,
            "abs <= 1e-8 (a time shift of T/4: M is similar)",
            d_ne,
        )
        lat_deg = np.array([70.0, 75.0, 80.0])
        circ = Maneuver.circulation(np.radians(lat_deg), speed, period, 0.0, "port", earth)
        forms = {
            f: solve_floquet(two_rotor_system(compass, circ, f), rtol=rtol)
            for f in ("simplified", "exact", "full")
        }
    hl_lat = HighLatitudeCompass.from_physical(compass, circ)
    truncation = tuple(
        {
            "latitude_deg": float(lat_deg[i]),
            "mu": float(hl_lat.mu[i]),
            **{f"A1_{f}": float(s.A1[i]) for f, s in forms.items()},
            **{f"A2_{f}": float(s.A2[i]) for f, s in forms.items()},
            "dA1_exact_minus_simplified": float(forms["exact"].A1[i] - forms["simplified"].A1[i]),
            "dA2_exact_minus_simplified": float(forms["exact"].A2[i] - forms["simplified"].A2[i]),
            **{f"stable_{f}": bool(s.stable[i]) for f, s in forms.items()},
        }
        for i in range(3)
    )
    return CirculationForms(checks=(check,), truncation=truncation)


@dataclass(frozen=True)
class SwingUp(SectionResult):
    """Sect. 5: the swing-up over half a circulation."""

    interval_s: float
    max_amplification_energy_norm: float
    at_t_s: float
    first_approximation_exp_m_t: float

    def growth(self) -> dict:
        """The JSON block ``half_circulation_growth``."""
        return {
            "interval_s": self.interval_s,
            "max_amplification_energy_norm": self.max_amplification_energy_norm,
            "at_t_s": self.at_t_s,
            "first_approximation_exp_m_t": self.first_approximation_exp_m_t,
            "note": (
                "largest ||x(t)||_W/||x(0)||_W over 0 <= t <= pi/omega and over all initial "
                "states, in the norm W of energy_weights (conserved by the free oscillations, "
                "and by the whole motion when p = nu); exp(m pi/omega) is the hyperbolic growth "
                "of the first approximation (4.14)"
            ),
        }


def swing_up(op: OperatingPoint, fa: FirstApproximationResult, rtol: float = 1e-10) -> SwingUp:
    """Sect. 5: the largest amplification of (4.5) over half a circulation, 0 <= t <= pi/omega,
    in the energy norm, beside exp(m pi/omega) of the first approximation (4.14) (no checks).

    Parameters
    ----------
    op : OperatingPoint
        The operating point of :func:`operating_point`.
    fa : FirstApproximationResult
        The first approximation of :func:`first_approximation` (its m).
    rtol : float
        Relative tolerance of the integration.

    Returns
    -------
    SwingUp
        The amplification, when it is reached, and exp(m pi/omega).
    """
    hl, period = op.compass, op.period_s
    amp, t_amp = max_amplification(hl.system(), period / 2, weights=hl.energy_weights(), rtol=rtol)
    return SwingUp(
        checks=(),
        interval_s=period / 2,
        max_amplification_energy_norm=float(amp),
        at_t_s=float(t_amp),
        first_approximation_exp_m_t=math.exp(fa.m * period / 2),
    )


@dataclass(frozen=True)
class SchulerTuning(SectionResult):
    """Sect. 6: the remedy p = nu (the Schuler-tuned spring)."""

    verdict_3_8: str
    krein_margin: float
    bounded: bool
    max_amplification_10_periods: float
    s_N_m: float
    p2: float
    nu2: float
    max_real_root_over_Omega0: float
    A1: float
    A2: float
    half_circulation_amplification: float

    def remedy(self) -> dict:
        """The JSON block ``remedy_p_equals_nu``."""
        return {
            "verdict_3_8": self.verdict_3_8,
            "krein_margin_A1sq_minus_4A2_plus_8": self.krein_margin,
            "bounded": self.bounded,
            "note": (
                "at p = nu the multipliers are double (A1^2 = 4(A2 - 2), the boundary of (3.8), "
                "so (3.8) cannot decide), but the quadratic form ||W x||^2 is conserved for every "
                "Omega(t): the motion is bounded and there is no swing-up, as sect. 6 states"
            ),
            "max_amplification_10_periods": self.max_amplification_10_periods,
            "s_gf_cm": self.s_N_m / GRAM_FORCE_CM_N_M,
            "s_N_m": self.s_N_m,
            "p2": self.p2,
            "nu2": self.nu2,
            "max_real_root_over_Omega0": self.max_real_root_over_Omega0,
            "A1": self.A1,
            "A2": self.A2,
            "half_circulation_amplification": self.half_circulation_amplification,
        }


def schuler_tuning(
    op: OperatingPoint, phys: PhysicalParameters, rtol: float = 1e-10
) -> SchulerTuning:
    """Sect. 6: the spring s tuned so that p = nu. No root of the constant-coefficient
    characteristic equation (4.10) leaves the imaginary axis for any Omega0, and the energy
    norm is conserved over 10 circulations (bounded motion, no swing-up).

    Parameters
    ----------
    op : OperatingPoint
        The operating point of :func:`operating_point`.
    phys : PhysicalParameters
        The physical compass of :func:`physical_parameters`.
    rtol : float
        Relative tolerance of the integrations.

    Returns
    -------
    SchulerTuning
        The tuned stiffness, p^2, the verdict of (3.8), the amplifications and the checks.
    """
    P = PUBLISHED
    phi, period = op.latitude_rad, op.period_s
    compass, nu2_phys = phys.compass, phys.nu2
    s_tuned = float(compass.schuler_tuned_stiffness(phi))
    tuned = compass.with_stiffness(s_tuned)
    p2_tuned = float(tuned.p2(math.sin(phi) ** 2))
    Om2_grid = np.linspace(0.0, 4 * P["Omega0_sq"], 401)
    b, c = characteristic_coefficients_constant(p2_tuned, nu2_phys, Om2_grid)
    roots = biquadratic_roots(b, c)
    max_real = float(np.max(np.abs(roots.real)))
    hl_tuned = HighLatitudeCompass.from_physical(tuned, phys.north)
    sol_tuned = solve_floquet(hl_tuned.system(), rtol=rtol)
    amp_tuned, _ = max_amplification(
        hl_tuned.system(), period / 2, weights=hl_tuned.energy_weights(), rtol=rtol
    )
    checks = [
        Check(
            "p = nu: no positive root of (4.10) for any Omega0",
            "sect. 6, (4.10)",
            0.0,
            max_real,
            max_real < 1e-9 * math.sqrt(p2_tuned),
            "max |Re lambda| <= 1e-9 p over 0 <= Omega0^2 <= 4 x printed",
            max_real,
        )
    ]
    amp_long, _ = max_amplification(
        hl_tuned.system(), 10 * period, weights=hl_tuned.energy_weights(), samples=2400, rtol=rtol
    )
    checks.append(
        Check(
            "p = nu: ||x||_W conserved over 10 circulations",
            "sect. 6",
            1.0,
            float(amp_long),
            abs(float(amp_long) - 1) < 1e-8,
            "abs <= 1e-8 (integration tolerance 1e-10 x 10 periods)",
            abs(float(amp_long) - 1),
        )
    )
    return SchulerTuning(
        checks=tuple(checks),
        verdict_3_8=sol_tuned.verdicts().item().name,
        krein_margin=float(sol_tuned.A1**2 - 4 * (sol_tuned.A2 - 2)),
        bounded=bool(abs(float(amp_long) - 1) < 1e-8),
        max_amplification_10_periods=float(amp_long),
        s_N_m=s_tuned,
        p2=p2_tuned,
        nu2=nu2_phys,
        max_real_root_over_Omega0=max_real,
        A1=float(sol_tuned.A1),
        A2=float(sol_tuned.A2),
        half_circulation_amplification=float(amp_tuned),
    )


def reproduce_koshlyakov1959(earth: Earth = EARTH, rtol: float = 1e-10) -> dict:
    """Recompute sect. 2-6 of Koshlyakov 1959 and compare with every printed number.

    Calls the sections in order: :func:`operating_point` (sect. 2, 4), :func:`first_approximation`
    (sect. 4, (4.11)-(4.17)), :func:`integration` (sect. 3-4, (4.18)), :func:`validated`
    ((3.8), (4.18) in ball arithmetic), :func:`monodromy_structure` (sect. 3),
    :func:`physical_parameters` (sect. 2, 4, (2.4)), :func:`circulation_forms` (sect. 3-4,
    (3.1)-(3.5), (4.1)-(4.2)), :func:`swing_up` (sect. 5) and :func:`schuler_tuning` (sect. 6).

    Parameters
    ----------
    earth : Earth
        Earth constants.
    rtol : float
        Relative tolerance of the integrations.

    Returns
    -------
    dict
        JSON-ready; keys ``p2``, ``Omega0_sq``, ``nu2``, ``m``, ``q``,
        ``monodromy_first_approx``, ``A1_first_approx``, ``A2_first_approx``, ``monodromy``,
        ``A1``, ``A2``, ``stable``, ``checks`` (a list of {name, equation, published,
        computed, ok, ...}) and the supporting studies.
    """
    P = PUBLISHED
    op = operating_point(earth)
    fa = first_approximation(op, earth, rtol)
    integ = integration(op, rtol)
    proved = validated(integ, earth)
    structure = monodromy_structure(integ)
    phys = physical_parameters(op, earth)
    forms = circulation_forms(op, phys, earth, rtol)
    growth = swing_up(op, fa, rtol)
    remedy = schuler_tuning(op, phys, rtol)
    sol = integ.solution
    return {
        "paper": "koshlyakov1959",
        "citation": CITATION,
        "earth": {
            "rate_rad_s": earth.rate_rad_s,
            "radius_m": earth.radius_m,
            "gravity_m_s2": earth.gravity_m_s2,
        },
        "latitude_deg": P["latitude_deg"],
        "circulation_period_s": op.period_s,
        "p2": P["p2"],
        "Omega0_sq": P["Omega0_sq"],
        "nu2": P["nu2"],
        "mu": op.mu,
        "omega": op.omega_rad_s,
        "m": fa.m,
        "q": fa.q,
        "monodromy_first_approx": fa.monodromy.tolist(),
        "A1_first_approx": fa.A1,
        "A2_first_approx": fa.A2,
        "monodromy": sol.monodromy.matrix.tolist(),
        "A1": integ.A1,
        "A2": integ.A2,
        "stable": integ.stable,
        "multipliers": [[float(r.real), float(r.imag)] for r in sol.multipliers],
        "physical_parameters": phys.physical_parameters(),
        "discrepancy": phys.discrepancy(),
        "truncation_mu": list(forms.truncation),
        "half_circulation_growth": growth.growth(),
        "remedy_p_equals_nu": remedy.remedy(),
        "checks": check_dicts(fa, integ, proved, structure, phys, forms, growth, remedy),
    }


# --- figures of the reproduction page ------------------------------------------------------

#: The paper's operating point (sect. 4) and, for contrast, a point in an instability band of
#: the chart (:func:`compute_stability_chart`): the same speed, a circulation of 18 min, where
#: (3.8) fails by a complex quadruple off the unit circle.
PAPER_SPEED_KN = 30.0
PAPER_PERIOD_MIN = 4.0
BAND_PERIOD_MIN = 18.0

_DIMENSIONLESS = "1"
_VERDICT_ATTRS = {
    "flag_values": [v.code for v in ReciprocalVerdict],
    "flag_meanings": " ".join(v.name for v in ReciprocalVerdict),
}


def _circulation_system(form: str, speed_kn: float, period_min: float):
    """The compass of sect. 4 on circulations to port started North, as a periodic system."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    north = Maneuver.circulation(
        math.radians(PUBLISHED["latitude_deg"]), speed_kn * KNOT_M_S, period_min * 60.0, 0.0, "port"
    )
    with warnings.catch_warnings():
        # the printed compass violates (2.2) by 2.5 % (see "discrepancy"): known, recorded
        warnings.simplefilter("ignore", GyrodynWarning)
        return two_rotor_system(compass, north, form)


def compute_multipliers(rtol: float = 1e-10):
    """Floquet multipliers at the paper's point, by (4.5) and (1.2), and in a band.

    Cases: ``paper_simplified`` (form (4.5)) and ``paper_full`` (form (1.2)) at 80 deg,
    30 kn, T = 4 min (Koshlyakov 1959, sect. 4), and ``band_simplified``: (4.5) at 30 kn,
    T = 18 min, inside an instability band of the chart.

    Returns
    -------
    xarray.Dataset
        Dims ``case`` (3) and ``k`` (4, by decreasing |rho|): ``rho_real``, ``rho_imag``,
        ``abs_rho`` (case, k); ``A1``, ``A2`` (3.9)-(3.10), ``verdict`` (codes of
        :class:`ReciprocalVerdict`), ``det_monodromy`` (case); all dimensionless.
    """
    import xarray as xr

    cases = (
        ("paper_simplified", "simplified", PAPER_PERIOD_MIN, "(4.5), T = 4 min"),
        ("paper_full", "full", PAPER_PERIOD_MIN, "(1.2), T = 4 min"),
        ("band_simplified", "simplified", BAND_PERIOD_MIN, "(4.5), T = 18 min (band)"),
    )
    sols = [
        solve_floquet(_circulation_system(form, PAPER_SPEED_KN, t_min), rtol=rtol)
        for _, form, t_min, _ in cases
    ]
    rho = np.stack([np.asarray(s.multipliers).reshape(4) for s in sols])
    per_case = {
        "A1": ([float(s.A1) for s in sols], "Lyapunov's invariant A1 = -tr M (3.9)", {}),
        "A2": ([float(s.A2) for s in sols], "Lyapunov's invariant A2 (3.10)", {}),
        "verdict": (
            np.array([int(s.verdict) for s in sols], dtype=np.int8),
            "Lyapunov's verdict (3.8)",
            _VERDICT_ATTRS,
        ),
        "det_monodromy": (
            [float(np.linalg.det(s.monodromy.matrix)) for s in sols],
            "det M (Liouville: 1, since tr A = 0)",
            {},
        ),
    }
    data_vars = {
        "rho_real": (("case", "k"), rho.real, {"long_name": "Re rho, multiplier"}),
        "rho_imag": (("case", "k"), rho.imag, {"long_name": "Im rho, multiplier"}),
        "abs_rho": (("case", "k"), np.abs(rho), {"long_name": "|rho|, multiplier modulus"}),
        **{
            name: (("case",), np.asarray(v), {"long_name": ln, **extra})
            for name, (v, ln, extra) in per_case.items()
        },
    }
    for _, _, attrs in data_vars.values():
        attrs["units"] = _DIMENSIONLESS
    coords = {
        "case": ("case", [c[0] for c in cases], {"long_name": "case", "units": _DIMENSIONLESS}),
        "k": ("k", np.arange(4), {"long_name": "multiplier index, by decreasing |rho|",
                                  "units": _DIMENSIONLESS}),
        "form": ("case", [c[1] for c in cases], {"long_name": "form of the equations",
                                                 "units": _DIMENSIONLESS}),
        "label": ("case", [c[3] for c in cases], {"long_name": "legend label",
                                                  "units": _DIMENSIONLESS}),
        "speed_kn": ("case", np.full(3, PAPER_SPEED_KN), {"long_name": "ship speed",
                                                          "units": "kn"}),
        "period_min": ("case", np.array([c[2] for c in cases]),
                       {"long_name": "circulation period T", "units": "min"}),
    }  # fmt: skip
    attrs = {
        "title": "Floquet multipliers of the two-rotor gyrocompass on a circulation",
        "source": "Koshlyakov 1959, eqs. (4.5), (1.2), criterion (3.8), sect. 3-4",
        "latitude_deg": PUBLISHED["latitude_deg"],
        "compass": "Pl = 4550 gf cm, s = 200 gf cm, 2B = 21e4 gf cm s (sect. 4)",
        "manoeuvre": "circulations to port, started North (sect. 4)",
        "rtol": rtol,
        # p^2 of (4.4) from the printed Pl, s, 2B against the printed p^2 (the discrepancy)
        "p2_physical_per_s2": float(
            TwoRotorGyrocompass.koshlyakov1959().p2(
                math.sin(math.radians(PUBLISHED["latitude_deg"])) ** 2
            )
        ),
        "p2_printed_per_s2": PUBLISHED["p2"],
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _multipliers_caption(ds) -> str:
    excess = 100 * (ds.attrs["p2_physical_per_s2"] / ds.attrs["p2_printed_per_s2"] - 1)
    return (
        "Floquet multipliers of the two-rotor gyrocompass at the paper's point (80 deg, "
        "30 kn, T = 4 min, sect. 4) by the simplified form (4.5) and the full equations "
        "(1.2): all four on the unit circle, stable by (3.8). For contrast, a circulation "
        "of 18 min at the same speed, inside an instability band: a complex quadruple "
        f"off the circle. Computed from the printed Pl, s, 2B, whose p^2 is {excess:.1f} % "
        "above the printed one (see the discrepancy note), so A1, A2 differ from (4.18) in "
        "the second decimal."
    )


def compute_stability_chart(rtol: float = 1e-10):
    """Lyapunov's verdict (3.8) over ship speed x circulation period around the paper's point.

    Speed 0-40 kn (101 values, 0.4 kn apart) by period 1-30 min (117 values, 0.25 min
    apart), form (4.5) at 80 deg with the compass of sect. 4: the paper's point (30 kn,
    4 min) and the contrast point (30 kn, 18 min) are grid points. The period reaches 30 min
    because the instability bands lie at T of about 15-27 min: below 10 min the whole plane
    is stable.

    Returns
    -------
    xarray.Dataset
        The chart of :func:`gyrodyn.sweep.chart.run_chart` (numpy-backed), dims ``(y, x)``
        with ``x`` the speed (kn), ``y`` the period (min); attributes ``mark_x``, ``mark_y``
        (the paper's point) and ``band_x``, ``band_y`` (the contrast point), in kn and min.
    """
    import tempfile

    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
    from gyrodyn.sweep.chart import Chart, run_chart
    from gyrodyn.sweep.grid import Axis

    SPACE = TWO_ROTOR.space

    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:40kn:101", SPACE),
        Axis.parse("circulation-period=1min:30min:117", SPACE),
        {},
        choices={"form": "simplified"},
        rtol=rtol,
        chunk_size=1 << 14,  # the whole chart in one batch
    )
    with tempfile.TemporaryDirectory(prefix="gyrodyn-chart-") as work:
        ds = run_chart(chart, work).load()  # eager: the chunk files go with the directory
    for name, var in ds.data_vars.items():
        var.attrs.setdefault("units", _DIMENSIONLESS)
        var.attrs.setdefault("long_name", name)
    ds.attrs.update(
        title="Stability chart of the two-rotor gyrocompass: speed x circulation period",
        source="Koshlyakov 1959, eq. (4.5), criterion (3.8), sect. 3-4",
        latitude_deg=PUBLISHED["latitude_deg"],
        mark_x=PAPER_SPEED_KN,
        mark_y=PAPER_PERIOD_MIN,
        band_x=PAPER_SPEED_KN,
        band_y=BAND_PERIOD_MIN,
    )
    return ds


def compute_swing_up(samples: int = 480, rtol: float = 1e-10):
    """Swing-up over half a circulation at the paper's point (Koshlyakov 1959, sect. 5).

    System (4.5) from the printed p^2, Omega0^2, nu^2 (sect. 4; the one whose monodromy is
    (4.16)/(4.18)), integrated over ``0 <= t <= pi/omega = T/2`` = 120 s.

    Parameters
    ----------
    samples : int
        Number of equally spaced times after t = 0 (the dataset has ``samples + 1``).

    Returns
    -------
    xarray.Dataset
        Over ``t`` (s): ``amplification`` = ``||W X(t) W^-1||_2`` (the worst case over all
        x(0) in the norm ``||W x||`` of :func:`energy_weights`), its
        ``running_max_amplification``, ``first_approximation_growth`` = exp(m t) with m of
        (4.13), and the response ``response_x1`` ... ``response_x4`` = x_j(t) for x(0) =
        (1, 0, 0, 0) (a unit azimuth deviation, (2.1)) with its ``response_energy_norm``;
        all dimensionless.
    """
    import xarray as xr

    from gyrodyn.stability.solve import amplification_history

    P = PUBLISHED
    period_s = P["period_min"] * 60.0
    hl = HighLatitudeCompass.from_paper(
        P["p2"], P["Omega0_sq"], P["nu2"], math.radians(P["latitude_deg"]), period_s
    )
    half_s = period_s / 2
    w = hl.energy_weights()
    _, amp, X = amplification_history(hl.system(), half_s, weights=w, samples=samples, rtol=rtol)
    amp = np.concatenate([[1.0], amp])  # X(0) = I
    X = np.concatenate([np.eye(4)[None], X])
    t_s = np.linspace(0.0, half_s, samples + 1)
    x = X[:, :, 0]  # the first column: the motion from x(0) = e1
    m = float(hl.first_approximation().m)
    k_max = int(np.argmax(amp))
    names = {
        1: "x1, azimuth deviation (2.1)",
        2: "x2 = beta, elevation of the north end",
        3: "x3 = gamma, rotation about North-South",
        4: "x4, rotor deflection delta (2.1)",
    }
    data_vars = {
        "amplification": (amp, "max over x(0) of ||W x(t)|| / ||W x(0)||"),
        "running_max_amplification": (
            np.maximum.accumulate(amp),
            "max over 0 <= s <= t of ||W X(s) W^-1||_2",
        ),
        "first_approximation_growth": (np.exp(m * t_s), "exp(m t), m of (4.13)"),
        "response_energy_norm": (
            np.linalg.norm(w * x, axis=-1) / w[0],
            "||W x(t)|| / ||W x(0)|| for x(0) = e1",
        ),
        **{f"response_x{k}": (x[:, k - 1], names[k] + " per unit x1(0)") for k in names},
    }
    ds = xr.Dataset(
        {
            k: ("t", v, {"units": _DIMENSIONLESS, "long_name": ln})
            for k, (v, ln) in data_vars.items()
        },
        coords={
            "t": ("t", t_s, {"units": "s", "long_name": "time since the start of the circulation"})
        },
        attrs={
            "title": "Swing-up of the two-rotor gyrocompass over half a circulation",
            "source": "Koshlyakov 1959, eq. (4.5), sect. 5 (first approximation (4.13)-(4.14))",
            "parameters": "printed p^2 = 2.0300e-5, Omega0^2 = 1.02438e-5, nu^2 = 0.15376e-5 "
            "s^-2; latitude 80 deg, T = 4 min",
            "period_s": period_s,
            "m_per_s": m,
            "max_amplification": float(amp[k_max]),
            "t_at_max_s": float(t_s[k_max]),
            "weights": "W = energy_weights(phi, u, nu^2, p^2) (norm conserved when p = nu)",
            "rtol": rtol,
        },
    )
    return ds


def _chart_caption(ds) -> str:
    unstable = np.isin(
        np.asarray(ds["verdict"].values),
        [v.code for v in ReciprocalVerdict if v.name.startswith("UNSTABLE")],
    )
    periods = np.asarray(ds["y"].values)[unstable.any(axis=1)]
    where = (
        f"every unstable point has a circulation period between {periods.min():.3g} and "
        f"{periods.max():.3g} {ds['y'].attrs['units']} (the bands of parametric resonance)"
        if periods.size
        else "no point of the plane is unstable"
    )
    return (
        f"Lyapunov's verdict (3.8) for (4.5) over ship speed and circulation period at "
        f"{ds.attrs['latitude_deg']:g} deg; the star is the paper's point "
        f"({ds.attrs['mark_x']:g} kn, {ds.attrs['mark_y']:g} min), the diamond the contrast "
        f"point of the first figure; {where}."
    )


#: The figures of this paper's page (:class:`gyrodyn.reproduce.figures.Figure`).
FIGURES: tuple = (
    Figure(
        "multipliers",
        _multipliers_caption,
        compute_multipliers,
        plot_multiplier_cases,
    ),
    Figure(
        "stability_chart",
        _chart_caption,
        compute_stability_chart,
        plot_two_rotor_chart,
    ),
    Figure(
        "swing_up",
        "Swing-up over half a circulation (sect. 5): the largest amplification "
        "||W X(t) W^-1||_2 of the perturbations over 0 < t < pi/omega with the hyperbolic "
        "growth exp(m t) of the first approximation (4.14), and the response of the four "
        "coordinates to a unit initial azimuth deviation, for (4.5) with the printed "
        "parameters.",
        compute_swing_up,
        plot_swing_up,
    ),
)
