"""The two-rotor gyrocompass's parameters (SI) and the paper's point (Koshlyakov 1959).

:class:`TwoRotorGyrocompass` (Pl, s, 2B, the Earth) with the quantities of its parameters
(the tuning ratio of (2.2), cos(eps0) of (1.1), p^2 of (2.4)); :data:`PAPER_POINT`, the
compass and circulation of sect. 4; the unit :data:`GRAM_FORCE_CM_N_M`; the tolerances of
the transformed forms; the latitude check of the transformation (2.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, KNOT_M_S, Earth
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass.formulas import cos_eps0 as _cos_eps0
from gyrodyn.models.two_rotor_gyrocompass.formulas import p_squared
from gyrodyn.parameters import Parameter

__all__ = ["COMPASS_PARAMETERS", "GRAM_FORCE_CM_N_M", "PAPER_POINT", "Form", "TwoRotorGyrocompass"]

Form = Literal["simplified", "exact", "full"]
GRAM_FORCE_CM_N_M = 9.80665e-5  # 1 gf cm in N m
_TUNING_TOLERANCE = 1e-6
_MU_LIMIT = 0.3


_SECT4 = "Koshlyakov 1959, sect. 4"
_INSTRUMENTS = (
    "Within three to four orders of magnitude of the paper's compass (Pl = 4550 g cm, "
    "s = 200 g cm, 2B = 21e4 g cm s): the span of real gyrocompasses"
)

#: The compass's own parameters, declared once: their ranges check every compass
#: (:class:`TwoRotorGyrocompass`), and the model's parameter space (``space.py``) lists them.
COMPASS_PARAMETERS = (
    Parameter(
        "Pl", "torque", "gf*cm", 4550 * GRAM_FORCE_CM_N_M, "pendulous moment", _SECT4,
        lower=0.0, lower_open=True, symbol="Pl",
        reason="The sphere's centre of mass is below its suspension (g = gram-force)",
        scope_lower=1 * GRAM_FORCE_CM_N_M, scope_upper=1e7 * GRAM_FORCE_CM_N_M,
        scope_reason=_INSTRUMENTS,
    ),
    Parameter(
        "s", "torque", "gf*cm", 200 * GRAM_FORCE_CM_N_M, "spring stiffness", _SECT4,
        lower=0.0, lower_open=True, symbol="s",
        reason="The spring between the rotors' frames restores (g = gram-force)",
        scope_lower=1e-3 * GRAM_FORCE_CM_N_M, scope_upper=1e7 * GRAM_FORCE_CM_N_M,
        scope_reason=_INSTRUMENTS,
    ),
    Parameter(
        "2B", "angular_momentum", "gf*cm*s", 21e4 * GRAM_FORCE_CM_N_M,
        "angular momentum of both rotors", _SECT4, lower=0.0, lower_open=True, symbol="2B",
        reason="The rotors spin (g = gram-force)",
        scope_lower=1e2 * GRAM_FORCE_CM_N_M, scope_upper=1e9 * GRAM_FORCE_CM_N_M,
        scope_reason=_INSTRUMENTS,
    ),
)  # fmt: skip
_PL, _S, _2B = COMPASS_PARAMETERS


def _check_transformable_latitude(latitude_rad: ArrayLike) -> None:
    """The variables (2.1) and the coefficients tg/ctg(phi) of (2.3) need 0 < |phi| < 90 deg."""
    phi = np.asarray(latitude_rad, dtype=float)
    bad = ~np.isfinite(phi) | (np.abs(phi) >= math.pi / 2) | (phi == 0)
    if np.any(bad):
        raise InputError(
            "latitude",
            f"got {float(np.degrees(phi[bad].ravel()[0])):.6g} deg",
            "0 < |latitude| < 90 deg for the transformed forms (2.3)/(4.5)",
            "At the equator the transformation (2.1) is singular: choose the full form (1.2)",
        )


@dataclass(frozen=True)
class TwoRotorGyrocompass:
    """Parameters of a two-rotor gyrocompass (SI; arrays broadcast as parameter points).

    Parameters
    ----------
    pendulous_moment_N_m : float or ndarray
        Pendulous moment Pl of the gyrosphere (N m).
    spring_stiffness_N_m : float or ndarray
        Slope s of the restoring torque of the spring link, M = s delta (0.2) (N m / rad).
    spin_momentum_N_m_s : float or ndarray
        2B, the sum of the rotors' angular momenta (N m s).
    earth : Earth
    """

    pendulous_moment_N_m: ArrayLike
    spring_stiffness_N_m: ArrayLike
    spin_momentum_N_m_s: ArrayLike
    earth: Earth = EARTH

    def __post_init__(self) -> None:
        _PL.check(self.pendulous_moment_N_m)
        _S.check(self.spring_stiffness_N_m)
        _2B.check(self.spin_momentum_N_m_s)

    @classmethod
    def koshlyakov1959(cls, earth: Earth = EARTH) -> TwoRotorGyrocompass:
        """The compass of Koshlyakov 1959, sect. 4: Pl = 4550 g cm, s = 200 g cm,
        2B = 21e4 g cm s (gram-force)."""
        return cls(_PL.default, _S.default, _2B.default, earth)

    @property
    def tuning_ratio(self) -> NDArray:
        """kappa = 2Bg / (Pl R u); the tuning condition (2.2) is kappa = 1."""
        e = self.earth
        return (
            np.asarray(self.spin_momentum_N_m_s)
            * e.gravity_m_s2
            / (np.asarray(self.pendulous_moment_N_m) * e.equatorial_speed_m_s)
        )

    def cos_eps0(self, absolute_speed: ArrayLike) -> NDArray:
        """cos(eps0) = Pl V / (2Bg), eq. (1.1) (:func:`.formulas.cos_eps0`)."""
        return _cos_eps0(
            np.asarray(self.pendulous_moment_N_m),
            np.asarray(self.spin_momentum_N_m_s),
            self.earth.gravity_m_s2,
            np.asarray(absolute_speed),
        )

    def p2(self, sin2_eps0: ArrayLike) -> NDArray:
        """p^2 = Pl s / (2B sin eps0)^2 (s^-2), eq. (2.4) (:func:`.formulas.p_squared`)."""
        return p_squared(
            np.asarray(self.pendulous_moment_N_m),
            np.asarray(self.spring_stiffness_N_m),
            np.asarray(self.spin_momentum_N_m_s),
            np.asarray(sin2_eps0),
        )

    def schuler_tuned_stiffness(self, latitude_rad: ArrayLike) -> NDArray:
        """The spring slope s that makes p = nu at sin(eps0) = sin(phi) (sect. 6), N m/rad.

        ``s = nu^2 (2B sin(phi))^2 / Pl``.
        """
        return (
            self.earth.schuler_frequency_sq
            * (np.asarray(self.spin_momentum_N_m_s) * np.sin(latitude_rad)) ** 2
            / np.asarray(self.pendulous_moment_N_m)
        )

    def with_stiffness(self, spring_stiffness_N_m: ArrayLike) -> TwoRotorGyrocompass:
        return TwoRotorGyrocompass(
            self.pendulous_moment_N_m, spring_stiffness_N_m, self.spin_momentum_N_m_s, self.earth
        )


_PAPER = TwoRotorGyrocompass.koshlyakov1959()

#: Koshlyakov 1959, sect. 4, in SI: the compass and its circulation to port started North,
#: under the parameter names of charts and certificates (``gyrodyn chart``, ``certify``).
PAPER_POINT: dict[str, float] = {
    "latitude": math.radians(80.0),
    "speed": 30 * KNOT_M_S,
    "circulation-period": 240.0,
    "initial-course": 0.0,
    "Pl": float(_PAPER.pendulous_moment_N_m),
    "s": float(_PAPER.spring_stiffness_N_m),
    "2B": float(_PAPER.spin_momentum_N_m_s),
}
