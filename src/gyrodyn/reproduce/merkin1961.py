"""Reproduction of D. R. Merkin, "On the stability of motion of a gyroframe", PMM 25 (1961).

The paper prints formulas, not numbers. Every printed formula of sects. 4-6 is compared with
the one derived by gyrodyn's Routh-function engine (the difference reduced to zero in the
trigonometric normal form); the stability results are then checked numerically on an
illustrative instrument: the design motion of sect. 5 on a manoeuvre, the first integral along
simulated trajectories, Sylvester's criterion, and the damped eigenvalues of sect. 7.

Where the printed text is garbled or misprinted the check says so in its note, and the
derivation decides (see ``MISPRINTS``).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from gyrodyn.constants.earth import KNOT_M_S
from gyrodyn.errors import InputError
from gyrodyn.models.gyroframe import Gyroframe, TrihedronMotion, simulate_gyroframe
from gyrodyn.models.gyroframe_derivation import (
    SYMBOLS,
    gyroframe_equations,
    quadratic_form,
    sylvester_conditions,
)
from gyrodyn.models.gyroframe_turns import turn_rate_limits
from gyrodyn.plotting.gyroframe import plot_damped_response, plot_first_integral
from gyrodyn.reproduce.checks import Check, SectionResult, check_dicts
from gyrodyn.reproduce.figures import Figure
from gyrodyn.scenarios.kinematics import gyroframe_trihedron
from gyrodyn.scenarios.ship import Leg, Maneuver
from gyrodyn.symbolic.simplify import trig_equal

__all__ = [
    "FIGURES",
    "MISPRINTS",
    "OPERATING_POINT",
    "damped_response_dataset",
    "design_motion_on_manoeuvre",
    "dissipation",
    "equations_of_motion",
    "first_integral",
    "first_integral_conservation",
    "first_integral_dataset",
    "horizon_compass_motion",
    "linearization",
    "printed_formulas",
    "quadratic_form_section",
    "reproduce_merkin1961",
    "steady_motion",
    "sylvester_criterion",
    "turn_rate_application",
]

CITATION = (
    "D. R. Merkin, Ob ustoichivosti dvizheniya giroramy (On the stability of motion of a "
    "gyroframe), PMM 25 (1961); A. Yu. Ishlinsky, K teorii girogorizontkompasa, PMM 20(4), 1956"
)

#: The illustrative operating point (the paper has no numbers): a ship at 60 deg N steaming
#: East at 20 kn, so that v and omega are constant as sect. 6 assumes.
OPERATING_POINT = {"latitude_deg": 60.0, "speed_kn": 20.0, "course_deg": 90.0}

#: What the printed text gets wrong, and how it was decided.
MISPRINTS = {
    "(4.17)": (
        "The print runs the first two equations together: the '=' between the first equation's "
        "right side and the second's left side '-2H cos(eps)(alpha' cos(beta) - ...)' is lost. "
        "Split there, both agree with the derivation term by term."
    ),
    "(6.4)": (
        "a stray '-' after 'ml omega v' ('- ml omega v - (sin alpha sin gamma - ...)'): the "
        "term is -ml omega v (sin alpha sin gamma - cos alpha sin beta cos gamma), as (3.2) with "
        "(4.14) requires."
    ),
    "(6.5)": (
        "the cross term is printed -2 m omega v beta gamma; the derivation gives "
        "-2 m omega v alpha gamma (its only source is -ml omega v sin(alpha) sin(gamma) in T0, "
        "(4.14)). Sylvester's criterion yields (6.6) from either form (the printed one needs in "
        "addition F(F - m v^2/R) > m^2 omega^2 v^2, which (6.6) implies), so the criterion "
        "cannot decide; the derivation, the printed (6.4) itself expanded numerically, and the "
        "simulated first integral all give alpha gamma."
    ),
    "(6.6) text": "'W' = const' is printed for W' = 0 (the derivative of W vanishes).",
}


def _s(expr) -> str:
    return sp.sstr(expr)


def printed_formulas() -> dict[str, sp.Expr | sp.Matrix]:
    """The paper's formulas as printed (after the repairs of the misprints listed in ``MISPRINTS``).

    Equations (4.17) are given as ``left side - right side``, with ``d/dt(2H cos eps)``
    written out as ``-2H sin(eps) eps'`` and ``dv/dt`` as ``v_dot``.
    """
    s = SYMBOLS
    a, b, g, e = s.alpha, s.beta, s.gamma, s.eps
    ad, bd, gd, ed = s.velocities
    H, m, l, F, R, v, vd, w = s.H, s.m, s.l, s.F, s.R, s.v, s.v_dot, s.omega  # noqa: E741 (the paper's symbols)
    sa, ca, sb, cb, sg, cg = sp.sin(a), sp.cos(a), sp.sin(b), sp.cos(b), sp.sin(g), sp.cos(g)
    se, ce = sp.sin(e), sp.cos(e)
    d2Hcos = -2 * H * se * ed
    N = s.N(e)
    eps0, delta, t0 = s.eps0, s.delta, sp.tan(s.eps0)
    return {
        "(4.7)": sp.Matrix(
            [
                [ca * cg - sa * sb * sg, sa * cg + ca * sb * sg, -cb * sg],
                [-sa * cb, ca * cb, sb],
                [ca * sg + sa * sb * cg, sa * sg - ca * sb * cg, cb * cg],
            ]
        ),
        "(4.8)": sp.Matrix(
            [
                v / R * (sa * cg + ca * sb * sg) - w * cb * sg,
                v / R * ca * cb + w * sb,
                v / R * (sa * sg - ca * sb * cg) + w * cb * cg,
            ]
        ),
        "(4.9)": sp.Matrix([-ad * cb * sg + bd * cg, ad * sb + gd, ad * cb * cg + bd * sg]),
        "(4.10)": ad * sb + gd + v / R * ca * cb + w * sb,
        "(4.11) R1": 2 * H * ce * (ad * sb + gd),
        "(4.11) R0": 2 * H * ce * (v / R * ca * cb + w * sb),
        "(4.12)": sp.Matrix(
            [v * (ca * cg - sa * sb * sg), -v * sa * cb, v * (ca * sg + sa * sb * cg)]
        ),
        "(4.14) T1": m
        * l
        * v
        * ((sa * sg - ca * sb * cg) * ad - sa * cb * cg * bd - (ca * cg - sa * sb * sg) * gd),
        "(4.14) T0": m * v**2 / 2
        + m * l * w * v * (sa * sg - ca * sb * cg)
        - m * l * v**2 / R * cb * cg,
        "(4.15)": -F * l * cb * cg,
        "(4.16) Q_beta": -F * l * sb * cg,
        "(4.16) Q_gamma": -F * l * cb * sg,
        "(4.17) alpha": d2Hcos * sb
        + 2 * H * ce * cb * bd
        + 2 * H * ce * v / R * sa * cb
        - (-m * l * vd * (sa * sg - ca * sb * cg) + m * l * w * v * (ca * sg + sa * sb * cg)),
        "(4.17) beta": -2 * H * ce * (ad * cb - v / R * ca * sb + w * cb)
        - (
            m * l * vd * sa * cb * cg
            - m * l * w * v * ca * cb * cg
            - (F - m * v**2 / R) * l * sb * cg
        ),
        "(4.17) gamma": d2Hcos
        - (
            m * l * vd * (ca * cg - sa * sb * sg)
            + m * l * w * v * (sa * cg + ca * sb * sg)
            - (F - m * v**2 / R) * l * cb * sg
        ),
        "(4.17) eps": 2 * H * se * (ad * sb + gd + v / R * ca * cb + w * sb) + N,
        "(4.17) reduced": 2 * H * ce * (bd + v / R * sa)
        - (
            -m * l * vd * sa * cb * sg
            + m * l * w * v * ca * cb * sg
            + (F - m * v**2 / R) * l * sb * sg
        ),
        "(5.1) N": -4 * H**2 / (m * l * R) * ce * se,
        "(6.2)": H**2 / (m * l * R) * sp.cos(2 * e),
        "(6.3)": -F * l * cb * cg + H**2 / (m * l * R) * sp.cos(2 * e),
        "(6.4)": -l * (F - m * v**2 / R) * cb * cg
        + H**2 / (m * l * R) * sp.cos(2 * (eps0 + delta))
        - m * v**2 / 2
        - m * l * w * v * (sa * sg - ca * sb * cg)
        - 2 * H * sp.cos(eps0 + delta) * (v / R * ca * cb + w * sb),
        "(6.5)": l
        / 2
        * (
            m * v**2 / R * a**2
            + F * b**2
            + (F - m * v**2 / R) * g**2
            + m * v**2 / R * t0**2 * delta**2
            - 2 * m * w * v * b * g
            + 2 * m * w * v * t0 * b * delta
        ),
        "(6.6)": F - m * v**2 / R - m * R * w**2,
    }


def _symbolic_check(name, equation, printed, derived, note="", up_to_constant=()) -> Check:
    if up_to_constant:
        diff = printed - derived
        ok = all(trig_equal(sp.diff(diff, x), 0) for x in up_to_constant)
        tolerance = "equal up to a constant: every partial derivative of the difference is 0"
        return Check(name, equation, _s(printed), _s(derived), bool(ok), tolerance, None, note)
    if isinstance(printed, sp.MatrixBase):
        ok = all(trig_equal(p, d) for p, d in zip(printed, derived, strict=True))
    else:
        ok = trig_equal(printed, derived)
    return Check(
        name,
        equation,
        _s(printed),
        _s(derived),
        bool(ok),
        "identical as functions (difference reduces to 0 in the trigonometric normal form)",
        None,
        note,
    )


# --- the sections of the paper, one function each --------------------------------------------


@dataclass(frozen=True)
class EquationsOfMotion(SectionResult):
    """Sect. 4, (4.7)-(4.17): kinematics, Routh function and the precession equations."""


def equations_of_motion() -> EquationsOfMotion:
    """Sect. 4, (4.7)-(4.17): every printed formula against the Routh-function derivation.

    The direction cosines (4.7), the rates (4.8)-(4.10), the Routh terms (4.11), the velocity
    of the suspension point (4.12), the kinetic terms (4.14), the potential (4.15) and forces
    (4.16), the four precession equations (4.17) and the first reduced by the third.

    Returns
    -------
    EquationsOfMotion
        One symbolic check per formula (see ``MISPRINTS`` for (4.17)).
    """
    s = SYMBOLS
    P = printed_formulas()
    eq = gyroframe_equations("general")
    omega = eq.trihedron_rate_body + eq.relative_rate
    checks = [
        _symbolic_check("direction cosines", "(4.7)", P["(4.7)"], eq.direction_cosines),
        _symbolic_check("trihedron rate, frame axes", "(4.8)", P["(4.8)"], eq.trihedron_rate_body),
        _symbolic_check("relative rate, frame axes", "(4.9)", P["(4.9)"], eq.relative_rate),
        _symbolic_check("absolute rate on y", "(4.10)", P["(4.10)"], omega[1]),
        _symbolic_check("Routh term R1", "(4.11)", P["(4.11) R1"], eq.R1),
        _symbolic_check("Routh term R0", "(4.11)", P["(4.11) R0"], eq.R0),
        _symbolic_check(
            "velocity of O, frame axes", "(4.12)", P["(4.12)"], eq.suspension_velocity_body
        ),
        _symbolic_check("kinetic term T1", "(4.14)", P["(4.14) T1"], eq.T1),
        _symbolic_check("kinetic term T0", "(4.14)", P["(4.14) T0"], eq.T0),
        _symbolic_check("potential of gravity", "(4.15)", P["(4.15)"], eq.Pi),
        _symbolic_check("force Q_beta", "(4.16)", P["(4.16) Q_beta"], -sp.diff(eq.Pi, s.beta)),
        _symbolic_check("force Q_gamma", "(4.16)", P["(4.16) Q_gamma"], -sp.diff(eq.Pi, s.gamma)),
    ]
    for k, q in enumerate(("alpha", "beta", "gamma", "eps")):
        note = MISPRINTS["(4.17)"] if q in ("alpha", "beta") else ""
        checks.append(
            _symbolic_check(
                f"precession equation for {q}", "(4.17)", P[f"(4.17) {q}"], eq.residuals[k], note
            )
        )
    # the paper's reduction: first equation minus sin(beta) times the third, over cos(beta)
    reduced = (eq.residuals[0] - sp.sin(s.beta) * eq.residuals[2]) / sp.cos(s.beta)
    checks.append(
        _symbolic_check(
            "first equation reduced by the third",
            "(4.17), text after it",
            P["(4.17) reduced"],
            reduced,
        )
    )
    return EquationsOfMotion(checks=tuple(checks))


@dataclass(frozen=True)
class HorizonCompassMotion(SectionResult):
    """Sect. 5, (5.1): alpha = beta = gamma = 0 is a motion of (4.17)."""

    residuals: tuple[str, ...]
    eps_dot: str


def horizon_compass_motion() -> HorizonCompassMotion:
    """Sect. 5, (5.1): with 2H cos(eps) = m l v and the spring N(eps) of (5.1), the frame at
    alpha = beta = gamma = 0 satisfies equations 1, 2, 4 of (4.17); equation 3 gives
    eps' = d/dt arccos(m l v/2H), so the motion persists for any v(t), omega(t).

    Returns
    -------
    HorizonCompassMotion
        The residuals of equations 1, 2, 4, eps' from equation 3 and the check.
    """
    s = SYMBOLS
    P = printed_formulas()
    eq = gyroframe_equations("general")
    zero_q = {s.alpha: 0, s.beta: 0, s.gamma: 0}
    still = {s.alpha_dot: 0, s.beta_dot: 0, s.gamma_dot: 0}
    at_rest = [r.subs(zero_q).subs(still) for r in eq.residuals]
    H_design = s.m * s.l * s.v / (2 * sp.cos(s.eps))
    cond = [
        sp.simplify(at_rest[k].subs(s.N(s.eps), P["(5.1) N"]).subs(s.H, H_design))
        for k in (0, 1, 3)
    ]
    # the third equation fixes eps'; it must be d/dt arccos(m l v / 2H) (0 < eps < pi)
    eps_dot = sp.solve(at_rest[2], s.eps_dot)[0]
    tracking = sp.simplify(eps_dot + s.m * s.l * s.v_dot / (2 * s.H * sp.sin(s.eps)))
    check = Check(
        "horizon-compass motion alpha = beta = gamma = 0",
        "(5.1)",
        "2H cos(eps) omega = m l omega v; 2H sin(eps) v/R = -N(eps)",
        f"equations 1, 2, 4 with (5.1): {[_s(c) for c in cond]}; equation 3: eps' = {_s(eps_dot)}",
        all(c == 0 for c in cond) and tracking == 0,
        "exact (symbolic)",
        None,
        "equation 3 gives eps' = -m l v'/(2H sin eps) = d/dt arccos(m l v/2H): with (5.1) "
        "the motion persists for any v(t), omega(t)",
    )
    return HorizonCompassMotion(
        checks=(check,), residuals=tuple(_s(c) for c in cond), eps_dot=_s(eps_dot)
    )


@dataclass(frozen=True)
class FirstIntegral(SectionResult):
    """Sect. 6, (6.2)-(6.4): the spring potential and the first integral V."""


def first_integral() -> FirstIntegral:
    """Sect. 6, (6.2)-(6.4): the potential Pi2 of the spring (6.2) (-dPi2/deps = N(eps) of
    (5.1)) and the first integral V (6.4), (3.2), both equal to the derivation up to a
    constant.

    Returns
    -------
    FirstIntegral
        The two symbolic checks (see ``MISPRINTS`` for (6.4)).
    """
    s = SYMBOLS
    P = printed_formulas()
    eq = gyroframe_equations("general")
    design = gyroframe_equations("design")
    Pi2 = (design.Pi - eq.Pi).subs(s.kappa, 1)
    spring = _symbolic_check(
        "potential of the spring",
        "(6.2)",
        P["(6.2)"],
        Pi2,
        "equal up to the constant of integration; -dPi2/deps is N(eps) of (5.1)",
        up_to_constant=(s.eps,),
    )
    V = design.first_integral.subs(s.kappa, 1).subs(s.eps, s.eps0 + s.delta)
    integral = _symbolic_check(
        "first integral V",
        "(6.4), (3.2)",
        P["(6.4)"],
        V,
        MISPRINTS["(6.4)"] + " Equal up to the constant of (6.2).",
        up_to_constant=(s.alpha, s.beta, s.gamma, s.delta),
    ).as_misprint()  # the printed sign is wrong: the repaired (6.4) is what agrees
    return FirstIntegral(checks=(spring, integral))


@dataclass(frozen=True)
class QuadraticFormResult(SectionResult):
    """Sect. 6, (6.5): V - V(0) to second order in the deviations."""

    coefficients: dict[str, str]


def quadratic_form_section(qf) -> QuadraticFormResult:
    """Sect. 6, (6.5): every coefficient of the quadratic part of V - V(0) against the printed
    one, and no linear terms at the motion (6.1).

    Parameters
    ----------
    qf : QuadraticForm
        The derived form (:func:`gyrodyn.models.gyroframe_derivation.quadratic_form`).

    Returns
    -------
    QuadraticFormResult
        The derived coefficients by monomial (as strings) and the checks (see ``MISPRINTS``
        for (6.5)).
    """
    s = SYMBOLS
    P = printed_formulas()
    x = (s.alpha, s.beta, s.gamma, s.delta)
    printed_K = sp.hessian(P["(6.5)"], x)
    names = ("alpha", "beta", "gamma", "delta")
    checks = []
    for i in range(4):
        for j in range(i, 4):
            key = f"{names[i]}2" if i == j else f"{names[i]}_{names[j]}"
            derived = qf.coefficients.get(key, sp.Integer(0))
            printed = sp.simplify(printed_K[i, j] / 2 if i == j else printed_K[i, j])
            if derived == 0 and printed == 0:
                continue
            agree = trig_equal(printed, derived)
            note = ""
            misprinted = key in ("alpha_gamma", "beta_gamma")
            if misprinted:
                note = MISPRINTS["(6.5)"]
            checks.append(
                Check(
                    f"V - V(0): coefficient of {key}",
                    "(6.5)",
                    _s(printed),
                    _s(derived),
                    bool(agree) or misprinted,
                    "identical" if agree else "misprint identified; the derivation decides",
                    None,
                    note,
                    "misprint" if misprinted and not agree else "",
                )
            )
    linear = all(g == 0 for g in qf.gradient)
    checks.append(
        Check(
            "V - V(0) has no linear terms",
            "(6.5), with (6.1)",
            "0",
            _s(list(qf.gradient)),
            linear,
            "exact (symbolic)",
        )
    )
    return QuadraticFormResult(
        checks=tuple(checks), coefficients={k: _s(c) for k, c in qf.coefficients.items()}
    )


@dataclass(frozen=True)
class SylvesterResult(SectionResult):
    """Sect. 6, (6.6)-(6.7): Sylvester's criterion and the Schuler condition."""

    margin: str
    schuler: str


def sylvester_criterion(qf) -> SylvesterResult:
    """Sect. 6, (6.6)-(6.7): Sylvester's criterion on the derived (6.5) is equivalent to the
    margin (6.6) F - m v^2/R - m R omega^2 > 0, which with F - m v^2/R = m g is omega < nu,
    nu = sqrt(g/R) (6.7).

    Parameters
    ----------
    qf : QuadraticForm
        The derived form of (6.5).

    Returns
    -------
    SylvesterResult
        The margin (6.6), (6.6)/(m R) with g = nu^2 R, and the two checks.
    """
    s = SYMBOLS
    margin = printed_formulas()["(6.6)"]
    minors = sylvester_conditions(qf.hessian)
    S = sp.Symbol("S", positive=True)  # the margin (6.6)
    F_of_S = margin.subs(s.F, 0) * -1 + S  # F = m v^2/R + m R omega^2 + S

    def positive_when_margin_positive(expr) -> bool:
        poly = sp.Poly(sp.expand(expr.subs(s.F, F_of_S)), S)
        coeffs = poly.coeffs()
        return all(c.is_nonnegative for c in coeffs) and any(c.is_positive for c in coeffs)

    sufficient = all(positive_when_margin_positive(m.sign_condition) for m in minors)
    necessary = any(sp.simplify(m.sign_condition / margin).is_positive for m in minors)
    g = sp.Symbol("g", positive=True)
    nu = sp.Symbol("nu", positive=True)
    with_g = sp.simplify(margin.subs(s.F, s.m * g + s.m * s.v**2 / s.R) / (s.m * s.R))
    schuler = sp.simplify(with_g.subs(g, nu**2 * s.R))
    checks = (
        Check(
            "Sylvester's criterion on the derived (6.5)",
            "(6.6)",
            _s(margin) + " > 0",
            "; ".join(f"minor {m.order}: sign of {_s(m.sign_condition)}" for m in minors),
            bool(sufficient and necessary),
            "symbolic: each minor > 0 when (6.6) holds, and one minor has the sign of (6.6)",
            None,
            "the last minor is (F - m R omega^2)(6.6) up to positive factors, and "
            "F - m R omega^2 = (6.6) + m v^2/R",
        ),
        Check(
            "(6.6) with F - m v^2/R = m g",
            "(6.7)",
            "omega < nu, nu = sqrt(g/R)",
            f"(6.6)/(m R) = {_s(with_g)} = {_s(schuler)} with g = nu^2 R",
            bool(sp.simplify(schuler - (nu**2 - s.omega**2)) == 0),
            "exact (symbolic)",
        ),
    )
    return SylvesterResult(checks=checks, margin=_s(margin), schuler=_s(schuler))


@dataclass(frozen=True)
class SteadyMotion(SectionResult):
    """Sect. 5-6 on the illustrative instrument at ``OPERATING_POINT`` (no checks)."""

    frame: Gyroframe
    v_m_s: float
    omega_rad_s: float
    nu_rad_s: float
    eps0_rad: float
    N_eps0_N_m: float
    quadratic_form: dict[str, float]
    stability_margin_N: float

    def operating_point(self) -> dict:
        """The JSON block ``operating_point``."""
        frame = self.frame
        return {
            **OPERATING_POINT,
            "absolute_speed_m_s": self.v_m_s,
            "omega_rad_s": self.omega_rad_s,
            "H_N_m_s": frame.H_N_m_s,
            "mass_kg": frame.mass_kg,
            "arm_m": frame.arm_m,
            "attraction_N": frame.attraction_N,
        }


def steady_motion(frame: Gyroframe) -> SteadyMotion:
    """Sect. 5-6 at ``OPERATING_POINT``: v and omega of (4.3), (4.6), eps0 and N(eps0) of
    (5.1), the quadratic form (6.5), the margin (6.6) and nu of (6.7).

    Parameters
    ----------
    frame : Gyroframe
        The instrument.

    Returns
    -------
    SteadyMotion
        The steady motion's values.
    """
    v, omega = _steady_motion(frame)
    eps0 = float(frame.eps0_rad(v))
    return SteadyMotion(
        checks=(),
        frame=frame,
        v_m_s=v,
        omega_rad_s=omega,
        nu_rad_s=float(frame.nu_rad_s(v)),
        eps0_rad=eps0,
        N_eps0_N_m=float(frame.spring_torque_N_m(eps0)),
        quadratic_form=frame.quadratic_form(v, omega),
        stability_margin_N=float(frame.stability_margin_N(v, omega)),
    )


@dataclass(frozen=True)
class ManoeuvreResult(SectionResult):
    """Sect. 5, (5.1): the design motion simulated along a manoeuvre."""

    max_tilt_rad: float
    max_eps_error_rad: float
    speed_spread_m_s: float
    rate_spread_rad_s: float


def design_motion_on_manoeuvre(frame: Gyroframe) -> ManoeuvreResult:
    """Sect. 5, (5.1): the frame, started on the horizon-compass motion, stays level and on
    North (eps = eps0(v(t))) along a manoeuvre on which v and omega change.

    Parameters
    ----------
    frame : Gyroframe
        The instrument.

    Returns
    -------
    ManoeuvreResult
        The largest deviations, the spreads of v and omega, and the check.
    """
    lat = math.radians(OPERATING_POINT["latitude_deg"])
    maneuver = Maneuver.sequence(
        lat,
        10 * KNOT_M_S,
        0.0,
        [
            Leg.straight(600.0),
            Leg.turn(math.radians(90.0), 120.0),
            Leg.change_speed(15 * KNOT_M_S, 300.0),
            Leg.turn(math.radians(-360.0), 240.0),
            Leg.straight(600.0),
        ],
        earth=frame.earth,
    )
    run = simulate_gyroframe(frame, maneuver, 2400.0, rtol=1e-12, atol=1e-15)
    tilt = float(np.max(np.abs(run.state[:, :3])))
    eps_err = float(np.max(np.abs(run.state[:, 3] - run.eps0_rad)))
    spread = (float(np.ptp(run.v_m_s)), float(np.ptp(run.omega_rad_s)))
    check = Check(
        "frame stays level and on North along a manoeuvre",
        "sect. 5, (5.1)",
        "alpha = beta = gamma = 0, eps = eps0(v(t))",
        f"max |alpha, beta, gamma| = {tilt:.3g} rad, max |eps - eps0| = {eps_err:.3g} rad "
        f"(v varies by {spread[0]:.3g} m/s, omega by {spread[1]:.3g} rad/s)",
        tilt < 1e-9 and eps_err < 1e-9,
        "< 1e-9 rad (integration at rtol 1e-12)",
    )
    return ManoeuvreResult(
        checks=(check,),
        max_tilt_rad=tilt,
        max_eps_error_rad=eps_err,
        speed_spread_m_s=spread[0],
        rate_spread_rad_s=spread[1],
    )


@dataclass(frozen=True)
class FirstIntegralConservation(SectionResult):
    """Sect. 6, (3.2), (6.4): V along simulated perturbed trajectories."""

    rel_drift_dop853: float
    rel_drift_rk45: float


def first_integral_conservation(steady: SteadyMotion) -> FirstIntegralConservation:
    """Sect. 6, (3.2), (6.4): the first integral along a trajectory from
    ``FIRST_INTEGRAL_OFFSETS_RAD`` over 10 Schuler periods (DOP853; the figure's trajectory)
    and over 1 (RK45).

    Parameters
    ----------
    steady : SteadyMotion
        The steady motion of :func:`steady_motion`.

    Returns
    -------
    FirstIntegralConservation
        The largest relative drifts of V and the check.
    """
    frame, v, omega = steady.frame, steady.v_m_s, steady.omega_rad_s
    periods = 10 * 2 * math.pi / steady.nu_rad_s
    drifts = {}
    for method in ("DOP853", "RK45"):
        # the DOP853 run is also the figure's (first_integral_dataset): one trajectory
        tr = _undamped_run(frame, v, omega, periods if method == "DOP853" else periods / 10,
                           method, 1e-12, 1e-15, 2001)  # fmt: skip
        W = tr.perturbation_energy_J
        drifts[method] = float(np.max(np.abs(W - W[0])) / abs(W[0]))
    check = Check(
        "first integral conserved",
        "(3.2), (6.4)",
        "V = const",
        f"max |W(t) - W(0)| / W(0) = {drifts['DOP853']:.3g} over 10 Schuler periods "
        f"(DOP853); {drifts['RK45']:.3g} over 1 (RK45)",
        drifts["DOP853"] < 1e-9 and drifts["RK45"] < 1e-9,
        "< 1e-9 relative to W(0) (integration at rtol 1e-12)",
    )
    return FirstIntegralConservation(
        checks=(check,), rel_drift_dop853=drifts["DOP853"], rel_drift_rk45=drifts["RK45"]
    )


@dataclass(frozen=True)
class Linearization(SectionResult):
    """Sect. 6: the linearization of (4.17) about the design motion."""

    eigenvalues: np.ndarray
    roots_sq: np.ndarray


def linearization(steady: SteadyMotion) -> Linearization:
    """Sect. 6, linearization of (4.17): the numeric eigenvalues against the roots of the
    closed-form characteristic equation (purely imaginary below nu).

    Parameters
    ----------
    steady : SteadyMotion
        The steady motion of :func:`steady_motion`.

    Returns
    -------
    Linearization
        The eigenvalues (1/s), the roots lambda^2 (1/s^2) and the check.
    """
    frame, v, omega, nu = steady.frame, steady.v_m_s, steady.omega_rad_s, steady.nu_rad_s
    lam = frame.eigenvalues(v, omega)
    s_num = np.sort((lam**2).real)[::2]
    s_ana = np.sort(frame.characteristic_roots_sq(v, omega))
    check = Check(
        "undamped eigenvalues: numeric vs closed-form characteristic equation",
        "linearization of (4.17)",
        f"lambda^2 = {list(map(float, s_ana))}",
        f"lambda^2 = {list(map(float, s_num))}",
        bool(np.allclose(s_num, s_ana, rtol=1e-9)) and float(np.max(np.abs(lam.real))) < 1e-9 * nu,
        "rel <= 1e-9 (LAPACK eigenvalues of a 4x4 matrix)",
    )
    return Linearization(checks=(check,), eigenvalues=lam, roots_sq=s_ana)


@dataclass(frozen=True)
class Dissipation(SectionResult):
    """Sect. 7: the damped frame below and above nu."""

    damping_N_m_s: float
    eigenvalues: dict[str, np.ndarray]
    growth_rate: float
    fitted_growth_rate: float


def dissipation(steady: SteadyMotion) -> Dissipation:
    """Sect. 7: with dissipation on every coordinate the equilibrium is asymptotically stable
    at omega = nu/2 and unstable at omega = 2 nu; the growth rate of the unstable mode is
    confirmed by simulation.

    Parameters
    ----------
    steady : SteadyMotion
        The steady motion of :func:`steady_motion`.

    Returns
    -------
    Dissipation
        The damping coefficient, the damped eigenvalues, the growth rates and the checks.
    """
    frame, v, nu = steady.frame, steady.v_m_s, steady.nu_rad_s
    damping = 0.05 * 2 * frame.H_N_m_s * math.cos(steady.eps0_rad)
    damped = frame.with_damping([damping] * 4)
    eig = {}
    for key, w in (("omega_half_nu", nu / 2), ("omega_twice_nu", 2 * nu)):
        eig[key] = damped.eigenvalues(v, w)
    growth = float(np.max(eig["omega_twice_nu"].real))
    checks = [
        Check(
            "damped equilibrium: asymptotically stable below nu, unstable above",
            "sect. 7",
            "Re lambda < 0 at omega = nu/2; some Re lambda > 0 at omega = 2 nu",
            f"max Re = {float(np.max(eig['omega_half_nu'].real)):.3g} and {growth:.3g} 1/s",
            bool(np.max(eig["omega_half_nu"].real) < 0 and growth > 0),
            "sign of the real parts",
        )
    ]
    # One oscillation period P of the growing mode multiplies its amplitude by exp(Re P).
    mode = eig["omega_twice_nu"][np.argmax(eig["omega_twice_nu"].real)]
    P = 2 * math.pi / abs(float(mode.imag))
    unstable = simulate_gyroframe(
        damped,
        TrihedronMotion.steady(v, 2 * nu),
        3 * P,
        offsets_rad=(1e-8, 1e-8, 1e-8, 1e-8),
        n_output=3001,
        rtol=1e-12,
        atol=1e-17,
    )
    amp = np.linalg.norm(unstable.state[:, :3], axis=1)
    fitted = float(np.log(amp[3000] / amp[2000]) / P)  # after 2 P the damped modes are gone
    checks.append(
        Check(
            "growth rate above nu: simulation vs eigenvalue",
            "sect. 7",
            growth,
            fitted,
            abs(fitted - growth) <= 1e-3 * growth,
            "rel <= 1e-3 (amplitude ratio over one period of the growing mode; the quadratic "
            "terms at the final amplitude, 6e-4 rad, are of that relative order)",
            abs(fitted - growth) / growth,
        )
    )
    return Dissipation(
        checks=tuple(checks),
        damping_N_m_s=damping,
        eigenvalues=eig,
        growth_rate=growth,
        fitted_growth_rate=fitted,
    )


@dataclass(frozen=True)
class TurnRateApplication(SectionResult):
    """Sect. 6-7 applied: the slowest steady turn at which (6.6) fails (no checks)."""

    latitudes_deg: tuple[float, ...]
    speeds_kn: tuple[float, ...]
    port_deg_s: list
    starboard_deg_s: list

    def to_dict(self) -> dict:
        """The JSON block ``turn_rate_limits``."""
        return {
            "latitudes_deg": list(self.latitudes_deg),
            "speeds_kn": list(self.speeds_kn),
            "port_deg_s": self.port_deg_s,
            "starboard_deg_s": self.starboard_deg_s,
            "explanation": (
                "Slowest steady turn (deg/s) at which |omega| of (4.6) reaches nu on some "
                "course: beyond it the quasi-static criterion (6.6) fails and, with damping, "
                "the frame swings up (sect. 7). High latitude and high speed lower the limit."
            ),
        }


def turn_rate_application(frame: Gyroframe) -> TurnRateApplication:
    """Sect. 6-7 applied: the turn rate of (4.6) at which |omega| reaches nu, (6.6)-(6.7),
    at 60, 70, 80 deg and 10, 20, 30 kn, to port and to starboard.

    Parameters
    ----------
    frame : Gyroframe
        The instrument.

    Returns
    -------
    TurnRateApplication
        The limits in deg/s (rounded to 4 decimals), latitude by speed.
    """
    lat_deg, speed_kn = (60.0, 70.0, 80.0), (10.0, 20.0, 30.0)
    limits = turn_rate_limits(
        frame,
        np.radians([[lat] for lat in lat_deg]),
        np.array(speed_kn) * KNOT_M_S,
    )
    return TurnRateApplication(
        checks=(),
        latitudes_deg=lat_deg,
        speeds_kn=speed_kn,
        port_deg_s=np.degrees(limits.port_rad_s).round(4).tolist(),
        starboard_deg_s=np.degrees(limits.starboard_rad_s).round(4).tolist(),
    )


@cache
def _default_reproduction() -> dict:
    return _reproduce(Gyroframe())


def reproduce_merkin1961(frame: Gyroframe | None = None) -> dict:
    """Every formula of Merkin 1961 rederived and compared; the stability results checked.

    Returns a JSON-ready dict with ``paper``, ``citation``, ``eps0``, ``N_eps0`` (N m),
    ``quadratic_form`` (J/rad^2, by monomial), ``quadratic_form_symbolic``,
    ``stability_margin`` (N, left side of (6.6)), ``nu`` (rad/s),
    ``first_integral_rel_drift``, ``eigenvalues_damped`` and ``checks``.
    """
    if frame is None:  # the default run is deterministic: compute it once per process
        return copy.deepcopy(_default_reproduction())
    return _reproduce(frame)


def _reproduce(frame: Gyroframe) -> dict:
    """The sections in order: the formulas of sect. 4-6 (:func:`equations_of_motion`,
    :func:`horizon_compass_motion`, :func:`first_integral`, :func:`quadratic_form_section`,
    :func:`sylvester_criterion`), then the numeric checks on ``frame``
    (:func:`steady_motion`, :func:`design_motion_on_manoeuvre`,
    :func:`first_integral_conservation`, :func:`linearization`, :func:`dissipation`,
    :func:`turn_rate_application`)."""
    qf = quadratic_form()
    equations = equations_of_motion()
    design = horizon_compass_motion()
    integral = first_integral()
    form = quadratic_form_section(qf)
    sylvester = sylvester_criterion(qf)
    steady = steady_motion(frame)
    manoeuvre = design_motion_on_manoeuvre(frame)
    conservation = first_integral_conservation(steady)
    linear = linearization(steady)
    damped = dissipation(steady)
    application = turn_rate_application(frame)
    nu = steady.nu_rad_s
    return {
        "paper": "merkin1961",
        "citation": CITATION,
        "operating_point": steady.operating_point(),
        "eps0": steady.eps0_rad,
        "eps0_deg": math.degrees(steady.eps0_rad),
        "N_eps0": steady.N_eps0_N_m,
        "quadratic_form": steady.quadratic_form,
        "stability_margin": steady.stability_margin_N,
        "nu": nu,
        "schuler_period_min": 2 * math.pi / nu / 60,
        "first_integral_rel_drift": conservation.rel_drift_dop853,
        "damping_N_m_s": damped.damping_N_m_s,
        "eigenvalues_undamped": [[float(z.real), float(z.imag)] for z in linear.eigenvalues],
        "eigenvalues_damped": {
            k: [[float(z.real), float(z.imag)] for z in val]
            for k, val in damped.eigenvalues.items()
        },
        "turn_rate_limits": application.to_dict(),
        "quadratic_form_symbolic": form.coefficients,
        "misprints": MISPRINTS,
        "checks": check_dicts(
            equations,
            design,
            integral,
            form,
            sylvester,
            manoeuvre,
            conservation,
            linear,
            damped,
            application,
        ),
    }


# Figures of the reproduction page ----------------------------------------------------------

#: Initial offsets (alpha, beta, gamma, delta) of the undamped figure (rad): finite, so that
#: the azimuth swings by some 27 deg and the conservation of V is tested beyond linear theory.
FIRST_INTEGRAL_OFFSETS_RAD = (0.01, 0.01, 0.01, 0.01)
#: Initial offsets of the damped figure (rad): small, so that the unstable run (omega = 2 nu)
#: stays clear of the singular eps = 90 deg over the plotted 3.5 h.
DAMPED_OFFSETS_RAD = (1e-4, 1e-4, 1e-4, 1e-4)
#: Dissipation of sect. 7 on every coordinate, as a fraction of the gyroscopic coefficient
#: 2H cos(eps0) (the value of the numeric check above).
DAMPING_FRACTION = 0.05
#: omega / nu of the two damped runs (the values of the numeric check above).
DAMPED_OMEGA_OVER_NU = {"below": 0.5, "above": 2.0}


def _steady_motion(frame: Gyroframe) -> tuple[float, float]:
    """Absolute speed v (m/s) and trihedron rate omega (rad/s) at ``OPERATING_POINT``.

    Eqs. (4.3), (4.6) for a ship steaming East on a parallel: both are constant.
    """
    op = OPERATING_POINT
    lat = math.radians(op["latitude_deg"])
    v_ship = op["speed_kn"] * KNOT_M_S
    course = math.radians(op["course_deg"])
    v_m_s, _, _, omega_rad_s = (
        float(x)
        for x in gyroframe_trihedron(
            lat, v_ship * math.cos(course), v_ship * math.sin(course), 0.0, 0.0, frame.earth
        )
    )
    return v_m_s, omega_rad_s


def _frame_attrs(frame: Gyroframe, v_m_s: float) -> dict:
    return {
        "H_N_m_s": frame.H_N_m_s,
        "mass_kg": frame.mass_kg,
        "arm_m": frame.arm_m,
        "damping_N_m_s": list(frame.damping_N_m_s),
        "v_m_s": v_m_s,
        "nu_rad_s": float(frame.nu_rad_s(v_m_s)),
        "eps0_deg": math.degrees(float(frame.eps0_rad(v_m_s))),
        "operating_point": (
            f"{OPERATING_POINT['latitude_deg']:g} deg N, {OPERATING_POINT['speed_kn']:g} kn, "
            f"course {OPERATING_POINT['course_deg']:g} deg"
        ),
    }


@cache
def _undamped_run(frame, v_m_s, omega_rad_s, duration_s, method, rtol, atol, n_output):
    """The frame from ``FIRST_INTEGRAL_OFFSETS_RAD`` on a steady motion: shared by the check
    "first integral conserved" and its figure, so that both show the same trajectory."""
    return simulate_gyroframe(
        frame, TrihedronMotion.steady(v_m_s, omega_rad_s), duration_s,
        offsets_rad=FIRST_INTEGRAL_OFFSETS_RAD, n_output=n_output, rtol=rtol, atol=atol,
        method=method,
    )  # fmt: skip


def first_integral_dataset(
    frame: Gyroframe | None = None,
    *,
    periods: float = 10.0,
    n_output: int = 2001,
    rtol: float = 1e-12,
    atol: float = 1e-15,
):
    """The first integral V (3.2) along an undamped trajectory on a steady motion (sect. 6).

    The frame starts from ``FIRST_INTEGRAL_OFFSETS_RAD`` off the horizon-compass motion, with
    v and omega of ``OPERATING_POINT`` (constant, omega < nu), and is integrated with DOP853.

    Parameters
    ----------
    frame : Gyroframe, optional
        Undamped frame; the default instrument if omitted.
    periods : float
        Duration in Schuler periods 2 pi / nu (6.7); 10 periods (about 14 h) cover one beat
        of the two modes at nu - omega and nu + omega.
    n_output : int
        Number of output times.
    rtol, atol : float
        Integrator tolerances (rad); stored in the attrs, the tests bound V's drift by them.

    Returns
    -------
    xarray.Dataset
        Over ``t`` (s, shape (n_output,)): ``alpha``, ``beta``, ``gamma``,
        ``epsilon_minus_epsilon0`` (deg), ``W`` = V - V(equilibrium) (J, (3.3)),
        ``V_minus_V0`` = V(t) - V(0) (J) and ``V_relative_variation`` = (V(t) - V(0)) / W(0).
        V(t) - V(0) is evaluated as W(t) - W(0): V itself carries the constant -m v^2/2
        (about -3e5 J), which would bury the variation in rounding.
    """
    import xarray as xr

    frame = Gyroframe() if frame is None else frame
    if any(frame.damping_N_m_s):
        raise InputError(
            "frame",
            f"damping {frame.damping_N_m_s} N m s",
            "an undamped frame: V (3.2) is an integral only without dissipation (sect. 6)",
        )
    v_m_s, omega_rad_s = _steady_motion(frame)
    nu_rad_s = float(frame.nu_rad_s(v_m_s))
    tr = _undamped_run(
        frame, v_m_s, omega_rad_s, periods * 2 * math.pi / nu_rad_s, "DOP853", rtol, atol, n_output
    )
    deg = np.degrees(tr.state[:, :3])
    W = tr.perturbation_energy_J
    dims = ("t",)
    data = {
        "alpha": (dims, deg[:, 0], {"units": "deg", "long_name": "azimuth alpha of the frame"}),
        "beta": (dims, deg[:, 1], {"units": "deg", "long_name": "tilt beta about the node"}),
        "gamma": (dims, deg[:, 2], {"units": "deg", "long_name": "tilt gamma about frame y"}),
        "epsilon_minus_epsilon0": (
            dims,
            np.degrees(tr.state[:, 3] - tr.eps0_rad),
            {"units": "deg", "long_name": "gyro angle offset delta = eps - eps0, (6.1)"},
        ),
        "W": (
            dims,
            W,
            {"units": "J", "long_name": "perturbation energy W = V - V(equilibrium), (3.3)"},
        ),
        "V_minus_V0": (
            dims,
            W - W[0],
            {"units": "J", "long_name": "V(t) - V(0), first integral (3.2), (6.4)"},
        ),
        "V_relative_variation": (
            dims,
            (W - W[0]) / W[0],
            {"units": "1", "long_name": "(V(t) - V(0)) / W(0)"},
        ),
    }
    attrs = {
        "title": "First integral V along the undamped gyroframe on a steady motion",
        "source": "Merkin 1961, eqs. (3.2), (6.4); precession equations (4.17)",
        **_frame_attrs(frame, v_m_s),
        "omega_rad_s": omega_rad_s,
        "omega_over_nu": omega_rad_s / nu_rad_s,
        "offsets_rad": list(FIRST_INTEGRAL_OFFSETS_RAD),
        "method": "DOP853",
        "rtol": rtol,
        "atol": atol,
        "status": tr.status.name,
        "message": tr.message,
    }
    t = ("t", tr.t_s, {"units": "s", "long_name": "time"})
    return xr.Dataset(data, coords={"t": t}, attrs=attrs)


def _pad(a: np.ndarray, n: int) -> np.ndarray:
    # a run stopped at a singular configuration: NaN after the stop
    out = np.full((n, *a.shape[1:]), np.nan)
    out[: a.shape[0]] = a
    return out


def damped_response_dataset(
    frame: Gyroframe | None = None,
    *,
    duration_s: float = 3.5 * 3600.0,
    n_output: int = 1401,
    rtol: float = 1e-10,
    atol: float = 1e-13,
):
    """Damped frame (sect. 7) from a small offset, at omega below and above nu (6.6)-(6.7).

    Both runs use v of ``OPERATING_POINT``, the dissipation ``DAMPING_FRACTION`` times
    2H cos(eps0) on all four coordinates and the initial offsets ``DAMPED_OFFSETS_RAD``; they
    differ in the (constant) trihedron rate omega = ``DAMPED_OMEGA_OVER_NU`` times nu.

    Parameters
    ----------
    frame : Gyroframe, optional
        The instrument (its own damping is replaced); the default one if omitted.
    duration_s : float
        Length of both runs (s).
    n_output : int
        Number of output times.
    rtol, atol : float
        Integrator tolerances (rad).

    Returns
    -------
    xarray.Dataset
        Over ``case`` (``below``, ``above``) and ``t`` (s): ``alpha``, ``beta``, ``gamma``,
        ``epsilon_minus_epsilon0``, ``deviation`` = max(|alpha|, |beta|, |gamma|) and
        ``deviation_linear`` (the same from the linearization's solution exp(A t) x0), all in
        deg; per case ``omega`` (rad/s), ``omega_over_nu`` (1), ``stability_margin`` (N, the
        left side of (6.6)) and ``max_real_eigenvalue`` (1/s). A run stopped at a singular
        configuration is NaN after the stop (``status_<case>`` in the attrs says why).
    """
    import xarray as xr

    base = Gyroframe() if frame is None else frame
    v_m_s, _ = _steady_motion(base)
    nu_rad_s = float(base.nu_rad_s(v_m_s))
    eps0_rad = float(base.eps0_rad(v_m_s))
    damped = base.with_damping([DAMPING_FRACTION * 2 * base.H_N_m_s * math.cos(eps0_rad)] * 4)
    cases = tuple(DAMPED_OMEGA_OVER_NU)
    t_s = np.linspace(0.0, duration_s, int(n_output))
    x0 = np.asarray(DAMPED_OFFSETS_RAD, dtype=float)
    states, linear, per_case, statuses = [], [], [], {}
    for case in cases:
        omega_rad_s = DAMPED_OMEGA_OVER_NU[case] * nu_rad_s
        tr = simulate_gyroframe(
            damped,
            TrihedronMotion.steady(v_m_s, omega_rad_s),
            duration_s,
            offsets_rad=DAMPED_OFFSETS_RAD,
            n_output=n_output,
            rtol=rtol,
            atol=atol,
        )
        x = tr.state - damped.equilibrium(v_m_s)
        states.append(_pad(x, t_s.size))
        statuses[f"status_{case}"] = tr.message
        lam, modes = np.linalg.eig(damped.linearization(v_m_s, omega_rad_s))
        # x(t) = modes diag(exp(lam t)) modes^-1 x0; real for a real x0
        x_lin = ((modes * np.exp(lam * t_s[:, None, None])) @ np.linalg.solve(modes, x0)).real
        linear.append(x_lin)
        per_case.append(
            (
                omega_rad_s,
                omega_rad_s / nu_rad_s,
                float(damped.stability_margin_N(v_m_s, omega_rad_s)),
                float(lam.real.max()),
            )
        )
    x = np.degrees(np.stack(states))  # (case, t, 4)
    x_lin = np.degrees(np.stack(linear))
    omegas_rad_s, ratio, margin_N, growth_1_s = (np.array(c) for c in zip(*per_case, strict=True))
    dims = ("case", "t")
    data = {
        "alpha": (dims, x[..., 0], {"units": "deg", "long_name": "azimuth alpha of the frame"}),
        "beta": (dims, x[..., 1], {"units": "deg", "long_name": "tilt beta about the node"}),
        "gamma": (dims, x[..., 2], {"units": "deg", "long_name": "tilt gamma about frame y"}),
        "epsilon_minus_epsilon0": (
            dims,
            x[..., 3],
            {"units": "deg", "long_name": "gyro angle offset delta = eps - eps0, (6.1)"},
        ),
        "deviation": (
            dims,
            np.max(np.abs(x[..., :3]), axis=-1),
            {"units": "deg", "long_name": "largest frame angle max(|alpha|, |beta|, |gamma|)"},
        ),
        "deviation_linear": (
            dims,
            np.max(np.abs(x_lin[..., :3]), axis=-1),
            {"units": "deg", "long_name": "the same for the linearized equations, exp(A t) x0"},
        ),
        "omega": (
            ("case",),
            omegas_rad_s,
            {"units": "rad/s", "long_name": "trihedron rate omega about the vertical (4.6)"},
        ),
        "omega_over_nu": (
            ("case",),
            ratio,
            {"units": "1", "long_name": "omega / nu, Schuler frequency nu of (6.7)"},
        ),
        "stability_margin": (
            ("case",),
            margin_N,
            {"units": "N", "long_name": "F - m v^2/R - m R omega^2, left side of (6.6)"},
        ),
        "max_real_eigenvalue": (
            ("case",),
            growth_1_s,
            {"units": "1/s", "long_name": "largest real part of the damped eigenvalues"},
        ),
    }
    attrs = {
        "title": "Damped gyroframe from a small offset: omega below and above nu",
        "source": "Merkin 1961, sect. 7 and criterion (6.6)-(6.7)",
        **_frame_attrs(damped, v_m_s),
        "offsets_rad": list(DAMPED_OFFSETS_RAD),
        "damping_fraction_of_2H_cos_eps0": DAMPING_FRACTION,
        "method": "DOP853",
        "rtol": rtol,
        "atol": atol,
        **statuses,
    }
    coords = {
        "case": ("case", list(cases), {"units": "1", "long_name": "omega below or above nu"}),
        "t": ("t", t_s, {"units": "s", "long_name": "time"}),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _first_integral_caption(ds) -> str:
    swing_deg = float(np.nanmax(np.abs(ds["alpha"].values)))  # the dataset is in deg
    drift = float(np.nanmax(np.abs(ds["V_relative_variation"].values)))
    return (
        f"The undamped gyroframe on a steady motion ({ds.attrs['operating_point']}, "
        f"omega/nu = {ds.attrs['omega_over_nu']:.2g}) from offsets of "
        f"{ds.attrs['offsets_rad'][0]:g} rad: the azimuth swings by {swing_deg:.0f} deg, yet V "
        f"of (3.2), (6.4) stays constant to {drift:.1e} of W(0) (bottom: (V(t) - V(0))/W(0), "
        f"W = V - V(eq); integration rtol {ds.attrs['rtol']:g})."
    )


def _damped_caption(ds) -> str:
    ratio = [f"{float(r):.2g}" for r in ds["omega_over_nu"].values]
    return (
        f"With the damping of sect. 7 ({100 * ds.attrs['damping_fraction_of_2H_cos_eps0']:g} % "
        f"of 2H cos eps0 on every coordinate), from offsets of {ds.attrs['offsets_rad'][0]:g} "
        f"rad: at omega/nu = {ratio[0]} the frame settles, at omega/nu = {ratio[1]} it swings "
        "up, as the sign of (6.6) says. Dotted: the linearized solution."
    )


#: The figures of this paper's page (:class:`gyrodyn.reproduce.figures.Figure`).
FIGURES: tuple = (
    Figure(
        "first_integral",
        _first_integral_caption,
        first_integral_dataset,
        plot_first_integral,
    ),
    Figure(
        "damped_response",
        _damped_caption,
        damped_response_dataset,
        plot_damped_response,
    ),
)
