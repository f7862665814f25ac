"""The Earth as the gyro-instruments of the three papers see it: a sphere that rotates.

Defaults and their sources
--------------------------
rate_rad_s = 7.292115e-5 rad/s
    Nominal mean angular velocity of the Earth, IERS Conventions (2010), Table 1.1
    (also the GRS80 / WGS84 defining constant).
radius_m = 6 371 008.8 m
    Mean radius R1 = (2a + b)/3 of the GRS80 ellipsoid, Moritz, "Geodetic Reference
    System 1980", J. Geodesy 74 (2000) 128-133.
gravity_m_s2 = 9.80665 m/s^2
    Standard acceleration of gravity, 3rd CGPM (1901).
gm_m3_s2 = 3.986004418e14 m^3/s^2
    Geocentric gravitational constant GM, IERS Conventions (2010), Table 1.1. The attraction
    GM/R^2 (no centrifugal part) is what acts in an inertial analysis such as Merkin 1961's.

The papers use rounded values (Koshlyakov 1959's nu^2 = 0.15376e-5 s^-2 is g/R with
g = 9.81 m/s^2 and R = 6380 km); the reproduction reports what each choice changes instead
of adopting those values silently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gyrodyn.errors import InputError

__all__ = ["EARTH", "KNOT_M_S", "Earth"]

#: International nautical mile per hour (1852 m / 3600 s), exact by definition (1929).
KNOT_M_S = 1852.0 / 3600.0


@dataclass(frozen=True)
class Earth:
    """A rotating spherical Earth.

    Parameters
    ----------
    rate_rad_s : float
        Angular velocity of the Earth u (rad/s).
    radius_m : float
        Radius R of the sphere (m).
    gravity_m_s2 : float
        Magnitude g of apparent gravity (m/s^2), taken constant over the sphere.
    gm_m3_s2 : float
        Gravitational constant of the Earth GM (m^3/s^2).
    """

    rate_rad_s: float = 7.292115e-5
    radius_m: float = 6_371_008.8
    gravity_m_s2: float = 9.80665
    gm_m3_s2: float = 3.986004418e14

    def __post_init__(self) -> None:
        for name in ("rate_rad_s", "radius_m", "gravity_m_s2", "gm_m3_s2"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"Earth.{name}", f"got {value!r}", "a finite positive number")

    @property
    def schuler_frequency_sq(self) -> float:
        """nu^2 = g/R (s^-2), the square of the Schuler frequency (Koshlyakov 1959, eq. (2.4))."""
        return self.gravity_m_s2 / self.radius_m

    @property
    def schuler_frequency_rad_s(self) -> float:
        """nu = sqrt(g/R) (rad/s)."""
        return math.sqrt(self.schuler_frequency_sq)

    @property
    def schuler_period_s(self) -> float:
        """T0 = 2 pi sqrt(R/g) (s), about 84.4 min (Koshlyakov 1959, introduction)."""
        return 2.0 * math.pi / self.schuler_frequency_rad_s

    @property
    def attraction_m_s2(self) -> float:
        """GM/R^2 (m/s^2): the gravitational attraction per unit mass on the sphere."""
        return self.gm_m3_s2 / self.radius_m**2

    @property
    def equatorial_speed_m_s(self) -> float:
        """R u (m/s), the speed of a point of the equator in inertial space."""
        return self.radius_m * self.rate_rad_s


#: The default Earth used throughout gyrodyn.
EARTH = Earth()
