"""The gimbaled gyroscope's parameters (Kuzmina 1985), declared once.

A light module (no SciPy, no SymPy): ``gyrodyn drift gimbal`` builds its options from
:data:`GIMBAL_SPACE` without loading the numerics, and :class:`GimbalGyroscope` checks every
instance against the same declarations.
"""

from __future__ import annotations

from gyrodyn.parameters import Parameter, ParameterSpace, degrees

__all__ = [
    "GIMBAL_PARAMETERS",
    "GIMBAL_SPACE",
    "GRAM_FORCE_CM",
    "INITIAL_CONDITIONS",
    "LOCK_MARGIN_DEG",
]

#: 1 gf cm in N m (the papers' unit of torque; "g cm s" of angular momentum likewise).
GRAM_FORCE_CM = 9.80665e-5

_SECT3 = "Kuzmina 1985, sect. 3"

#: Closest approach to gimbal lock, of beta0 and of the turning points of the nutation (deg).
#: Within it 1 - sin(beta) < 1.5e-10: double precision keeps too few digits of the distance
#: to the lock for the turning points, and the nutation period grows without bound there.
LOCK_MARGIN_DEG = 1e-3
_LOCK = degrees(90.0 - LOCK_MARGIN_DEG)

#: The gyroscope's own parameters, declared once: their ranges check every
#: :class:`GimbalGyroscope` and generate the options of ``gyrodyn drift gimbal``. Angular
#: momentum and inertias are bounded to 1e-3..1e10 (1e-6..1e10) gram-force units so that
#: their squares and products (H^2, I B0, the energies of the well) stay far inside the
#: float range; D < I0 is a joint condition, checked by the class.
GIMBAL_PARAMETERS = (
    Parameter(
        "H", "angular_momentum", "gf*cm*s", 6e3 * GRAM_FORCE_CM, "rotor angular momentum",
        _SECT3, lower=1e-3 * GRAM_FORCE_CM, upper=1e10 * GRAM_FORCE_CM, symbol="H",
        reason="H (angular momentum) of the spinning rotor is positive (g = gram-force); "
        "the bounds keep H^2 and the energies of the well inside the float range",
    ),
    Parameter(
        "I", "inertia", "gf*cm*s^2", 6.0 * GRAM_FORCE_CM,
        "moment of inertia about the outer axis at beta = 90 deg", _SECT3,
        lower=1e-6 * GRAM_FORCE_CM, upper=1e10 * GRAM_FORCE_CM, symbol="I0 = A2 + C1",
        reason="I0 = A2 + C1 (inertia) is a sum of moments of inertia, positive "
        "(g = gram-force)",
    ),
    Parameter(
        "B0", "inertia", "gf*cm*s^2", 4.0 * GRAM_FORCE_CM,
        "moment of inertia about the inner axis", _SECT3,
        lower=1e-6 * GRAM_FORCE_CM, upper=1e10 * GRAM_FORCE_CM, symbol="B0 = B1 + A",
        reason="B0 = B1 + A (inertia) is a sum of moments of inertia, positive "
        "(g = gram-force)",
    ),
    Parameter(
        "D", "inertia", "gf*cm*s^2", 0.0, "inertia difference, I(beta) = I0 - D cos^2(beta)",
        _SECT3, lower=-1e10 * GRAM_FORCE_CM, upper=1e10 * GRAM_FORCE_CM,
        symbol="D = C1 - A - A1",
        reason="D = C1 - A - A1 is a difference of moments of inertia; jointly D < I0, so "
        "that I(beta) > 0 (g = gram-force)",
    ),
)  # fmt: skip

#: The initial conditions of the nutation (alpha0 = 0 by the symmetry of the cyclic angle).
#: The rates' absolute bound is a physical cap; the one that binds is joint: the nutation
#: must close inside ``|beta| <= 90 deg - LOCK_MARGIN_DEG``, which bounds the nutation energy
#: by about ``H^2 / I`` (for D = 0 and beta'0 = 0: ``-H (1 + sin beta0) / (2 I) < alpha'0 <
#: H (1 - sin beta0) / (2 I)``); :meth:`GimbalGyroscope.check_initial_conditions` computes it.
INITIAL_CONDITIONS = (
    Parameter(
        "beta0", "angle", "deg", degrees(30.0), "initial inner-ring angle", _SECT3,
        upper=_LOCK, magnitude=True, symbol="beta0",
        reason=f"At |beta0| = 90 deg the rotor axis lies along the outer axis (gimbal lock) "
        f"and the nutation frequency H cos(beta0)/sqrt(I B0) vanishes; within "
        f"{LOCK_MARGIN_DEG:g} deg of it double precision keeps too few digits of 1 - sin(beta0)",
    ),
    Parameter(
        "alpha-rate0", "angular_rate", "rad/s", 8.0, "initial outer-ring rate", _SECT3,
        upper=1e4, magnitude=True, symbol="alpha'0",
        reason="1e4 rad/s (95,000 rpm) caps any ring; jointly the nutation must close inside "
        f"|beta| <= {90 - LOCK_MARGIN_DEG:g} deg, which bounds the rates by about H/I",
    ),
    Parameter(
        "beta-rate0", "angular_rate", "rad/s", 0.0, "initial inner-ring rate", _SECT3,
        upper=1e4, magnitude=True, symbol="beta'0",
        reason="1e4 rad/s (95,000 rpm) caps any ring; jointly the nutation must close inside "
        f"|beta| <= {90 - LOCK_MARGIN_DEG:g} deg, which bounds the rates by about H/sqrt(I B0)",
    ),
)  # fmt: skip

#: ``gyrodyn drift gimbal``'s parameter space: the gyroscope, then the initial conditions.
GIMBAL_SPACE = ParameterSpace((*GIMBAL_PARAMETERS, *INITIAL_CONDITIONS))
