"""Two-rotor gyrocompass on a manoeuvring ship (Koshlyakov 1959).

State and forms
---------------
``form="full"``: equations (1.2) of perturbed motion, exact for any parameters, written in
the variables ``y = (V alpha, beta, gamma, 2B sin(eps0) delta)`` so that no derivative of
V(t) or eps0(t) is needed (the system integrated is in ``z = (y1 / (R u cos phi0), beta,
gamma, y4 / (2B sin phi0))``, the scaling of (2.1) at the initial latitude)::

    y1' = g beta + (g / Pl) Omega y4
    beta' = -y1 / R + Omega gamma
    gamma' = -Omega beta - s / (2B sin eps0)^2 y4
    y4' = Pl gamma - (Pl / g) Omega y1

with cos(eps0) = Pl V / (2Bg) (1.1) and Omega(t) of (1.3).

``form="exact"``: the transformed equations (2.3) in ``x = (x1, x2, x3, x4)`` of (2.1),
exact when the tuning (2.2) ``2Bg = Pl R u`` holds, with p^2(t) from (2.4), (3.4) and
Omega(t) from (3.5)/(4.2). The printed (2.3) has ``tg(phi)`` in the x4-equation; the
derivation from (1.2), as well as (3.7) and (4.5), give ``ctg(phi)``, which is used.

``form="simplified"``: the high-latitude form (4.5): p constant with sin(eps0) = sin(phi)
(4.4) and Omega = a_N / (R u cos(phi)) (4.3), i.e. ``-mu omega sin(omega t)`` on the
circulation started North.

Coefficients and simulation
---------------------------
:func:`two_rotor_coefficients` builds A(t) of any form on any manoeuvre, periodic or not;
:func:`two_rotor_system` wraps it for Floquet analysis of a periodic one, and
:func:`simulate_two_rotor` integrates the perturbed motion ``x' = A(t) x`` along a voyage
(:class:`TwoRotorTrajectory`).

Hamiltonian structure
---------------------
For every Omega(t) and p(t) the matrices of both (1.2) and (2.3) satisfy
``A^T J + J A = 0`` with the constant ``J`` of :func:`symplectic_form_tuned` /
:func:`symplectic_form_full`, so M^T J M = J and the characteristic equation of the
monodromy matrix is reciprocal for every periodic manoeuvre, not only for the even
coefficients of sect. 3.
"""

from __future__ import annotations

import enum
import itertools
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, KNOT_M_S, Earth
from gyrodyn.errors import ApproximationWarning, InputError, TuningWarning
from gyrodyn.scenarios.kinematics import (
    absolute_speed_m_s,
    darboux_rate_rad_s,
    simplified_darboux_rate_rad_s,
)
from gyrodyn.scenarios.ship import LegSequence, Maneuver, SteadyTurn
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.linear import biquadratic_expm, biquadratic_roots, biquadratic_stable

__all__ = [
    "DEVIATION_NAMES",
    "PAPER_POINT",
    "FirstApproximation",
    "Form",
    "HighLatitudeCompass",
    "TwoRotorCoefficients",
    "TwoRotorGyrocompass",
    "TwoRotorStatus",
    "TwoRotorTrajectory",
    "characteristic_coefficients_constant",
    "critical_speed_m_s",
    "energy_weights",
    "full_matrix",
    "simulate_two_rotor",
    "symplectic_form_full",
    "symplectic_form_tuned",
    "tuned_matrix",
    "two_rotor_coefficients",
    "two_rotor_system",
]

Form = Literal["simplified", "exact", "full"]
GRAM_FORCE_CM_N_M = 9.80665e-5  # 1 gf cm in N m
_TUNING_TOLERANCE = 1e-6
_MU_LIMIT = 0.3


def _positive(value: ArrayLike, parameter: str, unit: str) -> NDArray:
    arr = np.asarray(value, dtype=float)
    if np.any(~np.isfinite(arr) | (arr <= 0)):
        raise InputError(
            parameter, f"got {float(arr.ravel()[np.argmin(arr.ravel())]):.6g} {unit}", f"> 0 {unit}"
        )
    return arr


def _check_transformable_latitude(latitude_rad: ArrayLike) -> None:
    """The variables (2.1) and the coefficients tg/ctg(phi) of (2.3) need 0 < |phi| < 90 deg."""
    phi = np.asarray(latitude_rad, dtype=float)
    bad = ~np.isfinite(phi) | (np.abs(phi) >= math.pi / 2) | (phi == 0)
    if np.any(bad):
        raise InputError(
            "latitude",
            f"got {float(np.degrees(phi[bad].ravel()[0])):.6g} deg",
            "0 < |latitude| < 90 deg for the transformed forms (2.3)/(4.5)",
            "At the equator the transformation (2.1) is singular; use form='full'",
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
        _positive(self.pendulous_moment_N_m, "Pl (pendulous moment)", "N m")
        _positive(self.spring_stiffness_N_m, "s (spring stiffness)", "N m/rad")
        _positive(self.spin_momentum_N_m_s, "2B (angular momentum of both rotors)", "N m s")

    @classmethod
    def koshlyakov1959(cls, earth: Earth = EARTH) -> TwoRotorGyrocompass:
        """The compass of Koshlyakov 1959, sect. 4: Pl = 4550 g cm, s = 200 g cm,
        2B = 21e4 g cm s (gram-force)."""
        return cls(
            4550 * GRAM_FORCE_CM_N_M, 200 * GRAM_FORCE_CM_N_M, 21e4 * GRAM_FORCE_CM_N_M, earth
        )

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
        """cos(eps0) = Pl V / (2Bg), eq. (1.1)."""
        return (
            np.asarray(self.pendulous_moment_N_m)
            * np.asarray(absolute_speed)
            / (np.asarray(self.spin_momentum_N_m_s) * self.earth.gravity_m_s2)
        )

    def p2(self, sin2_eps0: ArrayLike) -> NDArray:
        """p^2 = Pl s / (2B sin eps0)^2 (s^-2), eq. (2.4)."""
        return (
            np.asarray(self.pendulous_moment_N_m)
            * np.asarray(self.spring_stiffness_N_m)
            / (np.asarray(self.spin_momentum_N_m_s) ** 2 * np.asarray(sin2_eps0))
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


# --- coefficient matrices ----------------------------------------------------------------


def omega_coupling(latitude_rad: ArrayLike) -> NDArray:
    """G = dA/dOmega of the transformed system (2.3), shape (..., 4, 4)."""
    phi = np.asarray(latitude_rad, dtype=float)
    G = np.zeros((*phi.shape, 4, 4))
    G[..., 0, 3] = np.tan(phi)
    G[..., 1, 2] = 1.0
    G[..., 2, 1] = -1.0
    G[..., 3, 0] = -1.0 / np.tan(phi)
    return G


def tuned_matrix(
    latitude_rad: ArrayLike,
    earth_rate_rad_s: float,
    nu2: ArrayLike,
    p2: ArrayLike,
    Omega: ArrayLike,
) -> NDArray:
    """Coefficient matrix of (2.3) (and (4.5)), ``x' = A x``, shape (..., 4, 4).

    Rows: ``x1' = nu^2/(u cos phi) x2 + Omega tg(phi) x4``,
    ``x2' = -u cos(phi) x1 + Omega x3``, ``x3' = -Omega x2 - (p^2/nu^2) u sin(phi) x4``,
    ``x4' = nu^2/(u sin phi) x3 - Omega ctg(phi) x1``.
    """
    phi = np.asarray(latitude_rad, dtype=float)
    nu2, p2, Omega = (np.asarray(a, dtype=float) for a in (nu2, p2, Omega))
    u = earth_rate_rad_s
    shape = np.broadcast_shapes(phi.shape, nu2.shape, p2.shape, Omega.shape)
    c, s = np.cos(phi), np.sin(phi)
    A = np.zeros((*shape, 4, 4))
    A[..., 0, 1] = nu2 / (u * c)
    A[..., 0, 3] = Omega * s / c
    A[..., 1, 0] = -u * c
    A[..., 1, 2] = Omega
    A[..., 2, 1] = -Omega
    A[..., 2, 3] = -p2 / nu2 * u * s
    A[..., 3, 0] = -Omega * c / s
    A[..., 3, 2] = nu2 / (u * s)
    return A


def full_matrix(compass: TwoRotorGyrocompass, sin2_eps0: ArrayLike, Omega: ArrayLike) -> NDArray:
    """Coefficient matrix of (1.2) in ``y = (V alpha, beta, gamma, 2B sin(eps0) delta)``."""
    e = compass.earth
    Pl = np.asarray(compass.pendulous_moment_N_m, dtype=float)
    k = np.asarray(compass.spring_stiffness_N_m) / (
        np.asarray(compass.spin_momentum_N_m_s) ** 2 * np.asarray(sin2_eps0)
    )
    Omega = np.asarray(Omega, dtype=float)
    shape = np.broadcast_shapes(Pl.shape, k.shape, Omega.shape)
    g, R = e.gravity_m_s2, e.radius_m
    A = np.zeros((*shape, 4, 4))
    A[..., 0, 1] = g
    A[..., 0, 3] = g / Pl * Omega
    A[..., 1, 0] = -1.0 / R
    A[..., 1, 2] = Omega
    A[..., 2, 1] = -Omega
    A[..., 2, 3] = -k
    A[..., 3, 0] = -Pl / g * Omega
    A[..., 3, 2] = Pl
    return A


def symplectic_form_tuned(latitude_rad: ArrayLike) -> NDArray:
    """J with ``A^T J + J A = 0`` for every matrix of (2.3): J = [[0,1],[-1,0]] (+) tg(phi) [[0,-1],[1,0]]."""
    phi = np.asarray(latitude_rad, dtype=float)
    J = np.zeros((*phi.shape, 4, 4))
    J[..., 0, 1], J[..., 1, 0] = 1.0, -1.0
    J[..., 2, 3], J[..., 3, 2] = -np.tan(phi), np.tan(phi)
    return J


def symplectic_form_full(compass: TwoRotorGyrocompass) -> NDArray:
    """J with ``A^T J + J A = 0`` for every matrix of (1.2): J = [[0,1],[-1,0]] (+) (g/Pl) [[0,-1],[1,0]]."""
    r = compass.earth.gravity_m_s2 / np.asarray(compass.pendulous_moment_N_m, dtype=float)
    J = np.zeros((*r.shape, 4, 4))
    J[..., 0, 1], J[..., 1, 0] = 1.0, -1.0
    J[..., 2, 3], J[..., 3, 2] = -r, r
    return J


def energy_weights(
    latitude_rad: ArrayLike, earth_rate_rad_s: float, nu2: ArrayLike, p2: ArrayLike
) -> NDArray:
    """Diagonal W, shape (..., 4), of the norm ``||W x||`` used to measure swing-up.

    ``W = (sqrt(u c), nu/sqrt(u c), nu/sqrt(u c), p s sqrt(u)/(nu sqrt(c)))`` with
    ``c = cos(phi), s = sin(phi)``. In this norm the free oscillations of (2.3) (Omega = 0,
    frequencies nu and p) are rotations and the Omega-coupling of x2 and x3 is skew; the
    coupling of x1 and x4 is skew too exactly when p = nu. So for p = nu the norm is
    conserved for every Omega(t) (Koshlyakov's sect. 6: no swing-up at all), and an
    amplification > 1 is a genuine swing-up rather than a change of units between the
    coordinates.
    """
    phi = np.asarray(latitude_rad, dtype=float)
    nu2, p2 = np.asarray(nu2, dtype=float), np.asarray(p2, dtype=float)
    u = earth_rate_rad_s
    c, s = np.cos(phi), np.sin(phi)
    nu = np.sqrt(nu2)
    w1 = np.sqrt(u * c)
    w2 = nu / w1
    return np.stack(
        np.broadcast_arrays(w1, w2, w2, np.sqrt(p2) * s * np.sqrt(u) / (nu * np.sqrt(c))), axis=-1
    )


def characteristic_coefficients_constant(
    p2: ArrayLike, nu2: ArrayLike, Omega2: ArrayLike
) -> tuple[NDArray, NDArray]:
    """b and c of ``lambda^4 + b lambda^2 + c = 0`` for constant Omega and p, eq. (2.5).

    ``b = p^2 + nu^2 + 2 Omega^2``, ``c = (Omega^2 - p^2)(Omega^2 - nu^2)``.
    """
    p2, nu2, Omega2 = (np.asarray(a, dtype=float) for a in (p2, nu2, Omega2))
    return p2 + nu2 + 2 * Omega2, (Omega2 - p2) * (Omega2 - nu2)


def critical_speed_m_s(
    period_s: ArrayLike, latitude_rad: ArrayLike, earth: Earth = EARTH
) -> NDArray:
    """Ship speed above which Omega0 > nu on a circulation of period T, eq. (4.12).

    ``v > (pi/2) (T / T0) R u cos(phi)`` with T0 the Schuler period.
    """
    return (
        math.pi
        / 2
        * np.asarray(period_s)
        / earth.schuler_period_s
        * earth.equatorial_speed_m_s
        * np.cos(latitude_rad)
    )


# --- the high-latitude form (4.5) and its first approximation ------------------------------


@dataclass(frozen=True)
class FirstApproximation:
    """Koshlyakov's first approximation (sect. 4): Omega = -Omega0 on (0, pi/omega) and
    +Omega0 on (pi/omega, 2 pi/omega), eqs. (4.7)-(4.16).

    Attributes
    ----------
    Omega0 : ndarray
        (2/pi) mu omega (rad/s), eq. (4.8).
    lam2 : ndarray, shape (..., 2)
        The two roots lambda^2 of (4.10); ``m^2`` and ``-q^2`` inside the band (4.11).
    m, q : ndarray
        Roots (4.13) ``lambda = +-m, +-qi`` (m = nan outside the band (4.11)).
    first_half, second_half : ndarray, shape (..., 4, 4)
        exp(A(-Omega0) pi/omega) and exp(A(+Omega0) pi/omega), by the closed form (4.14).
    monodromy : ndarray, shape (..., 4, 4)
        ``second_half @ first_half``, the matrix (4.16).
    in_band : ndarray of bool
        (4.11): nu^2 < Omega0^2 < p^2, where (4.10) has a positive root m.
    """

    Omega0: NDArray
    lam2: NDArray
    m: NDArray
    q: NDArray
    first_half: NDArray
    second_half: NDArray
    monodromy: NDArray
    in_band: NDArray


@dataclass(frozen=True)
class HighLatitudeCompass:
    """The simplified system (4.5) on a circulation started North, from its own parameters.

    ``x' = A(t) x`` with ``A(t) = tuned_matrix(phi, u, nu^2, p^2, -mu omega sin(omega t))``.

    Parameters
    ----------
    latitude_rad : float or ndarray
    earth_rate_rad_s : float
    nu2 : float or ndarray
        g/R (s^-2).
    p2 : float or ndarray
        p^2 = Pl s / (2B sin phi)^2 (s^-2).
    mu : float or ndarray
        v / (R u cos phi).
    omega_rad_s : float or ndarray
        2 pi / T.
    """

    latitude_rad: ArrayLike
    earth_rate_rad_s: float
    nu2: ArrayLike
    p2: ArrayLike
    mu: ArrayLike
    omega_rad_s: ArrayLike

    def __post_init__(self) -> None:
        _check_transformable_latitude(self.latitude_rad)
        _positive(self.nu2, "nu^2", "s^-2")
        _positive(self.p2, "p^2", "s^-2")
        _positive(self.omega_rad_s, "omega (circulation frequency)", "rad/s")
        mu = np.asarray(self.mu, dtype=float)
        if np.any(~np.isfinite(mu) | (mu < 0)):
            raise InputError("mu", f"got {float(mu.ravel()[0]):.6g}", "mu >= 0")

    @classmethod
    def from_paper(
        cls,
        p2: float,
        Omega0_sq: float,
        nu2: float,
        latitude_rad: float,
        period_s: float,
        earth_rate_rad_s: float = EARTH.rate_rad_s,
    ) -> HighLatitudeCompass:
        """From the intermediate quantities of Koshlyakov 1959, sect. 4 (mu from (4.8))."""
        omega = 2 * math.pi / period_s
        return cls(
            latitude_rad,
            earth_rate_rad_s,
            nu2,
            p2,
            math.pi / 2 * math.sqrt(Omega0_sq) / omega,
            omega,
        )

    @classmethod
    def from_physical(
        cls, compass: TwoRotorGyrocompass, circulation: SteadyTurn
    ) -> HighLatitudeCompass:
        """From the compass and a circulation (p from sin(eps0) = sin(phi), (4.4))."""
        e = compass.earth
        phi = circulation.latitude0_rad
        return cls(
            phi,
            e.rate_rad_s,
            e.schuler_frequency_sq,
            compass.p2(np.sin(phi) ** 2),
            circulation.speed_m_s / (e.equatorial_speed_m_s * np.cos(phi)),
            circulation.circulation_frequency_rad_s,
        )

    @property
    def Omega0(self) -> NDArray:
        """Omega0 = (2/pi) mu omega (rad/s), eq. (4.8)."""
        return 2 / math.pi * np.asarray(self.mu) * np.asarray(self.omega_rad_s)

    @property
    def period_s(self) -> NDArray:
        return 2 * math.pi / np.asarray(self.omega_rad_s, dtype=float)

    def matrix(self, t: ArrayLike) -> NDArray:
        """A(t) of (4.5), shape (..., 4, 4)."""
        om = np.asarray(self.omega_rad_s, dtype=float)
        Omega = -np.asarray(self.mu) * om * np.sin(om * np.asarray(t))
        return tuned_matrix(self.latitude_rad, self.earth_rate_rad_s, self.nu2, self.p2, Omega)

    def system(self) -> LinearPeriodicSystem:
        return LinearPeriodicSystem(
            self.matrix,
            self.period_s,
            4,
            symplectic_form_tuned(self.latitude_rad),
            "Koshlyakov 1959 (4.5)",
            harmonics=1,
        )

    def energy_weights(self) -> NDArray:
        return energy_weights(self.latitude_rad, self.earth_rate_rad_s, self.nu2, self.p2)

    def first_approximation(self) -> FirstApproximation:
        """Monodromy of the piecewise-constant Omega = -+Omega0 system, (4.13)-(4.16)."""
        Om0 = self.Omega0
        b, c = characteristic_coefficients_constant(self.p2, self.nu2, Om0**2)
        roots = biquadratic_roots(b, c)
        lam2 = np.stack([roots[..., 0] ** 2, roots[..., 2] ** 2], axis=-1)
        in_band = (np.asarray(self.nu2) < Om0**2) & (Om0**2 < np.asarray(self.p2))
        m = np.where(in_band, roots[..., 0].real, np.nan)
        q = np.abs(roots[..., 2].imag)
        half = np.pi / np.asarray(self.omega_rad_s)
        props = [
            biquadratic_expm(
                tuned_matrix(
                    self.latitude_rad, self.earth_rate_rad_s, self.nu2, self.p2, sign * Om0
                ),
                half,
                lam2[..., 0],
                lam2[..., 1],
            )
            for sign in (-1.0, 1.0)
        ]
        return FirstApproximation(Om0, lam2, m, q, props[0], props[1], props[1] @ props[0], in_band)


# --- general manoeuvres ------------------------------------------------------------------


def _period_of(motion: Maneuver) -> NDArray:
    period = motion.period_s
    if period is None or np.any(~np.isfinite(np.asarray(period))):
        raise InputError(
            "manoeuvre",
            "the velocity history is not periodic",
            "a periodic manoeuvre (a circulation, or Maneuver.sequence(..., repeat=True))",
            "Floquet theory needs periodic coefficients; for constant coefficients use the "
            "characteristic equation (2.5)",
        )
    return np.asarray(period, dtype=float)


def _speed_limits(
    compass: TwoRotorGyrocompass, motion: Maneuver, tuned: bool
) -> tuple[NDArray, NDArray]:
    """sin^2(eps0) at the initial latitude's largest absolute speed, and the largest ship
    speed, per point (:meth:`Maneuver.speed_maxima`).

    Raises if cos(eps0) of (1.1) reaches 1 anywhere: the compass then has no equilibrium.
    """
    e = compass.earth
    ship_speed, V = motion.speed_maxima()
    cos_e = V / e.equatorial_speed_m_s if tuned else compass.cos_eps0(V)
    worst = float(np.max(cos_e))
    if worst >= 1.0:
        limit = (
            "V < R u (eq. (1.1) with (2.2))"
            if tuned
            else f"V < 2Bg/Pl = {float(np.min(np.asarray(compass.spin_momentum_N_m_s) * e.gravity_m_s2 / np.asarray(compass.pendulous_moment_N_m))):.6g} m/s"
        )
        raise InputError(
            "ship speed",
            f"cos(eps0) = Pl V/(2Bg) reaches {worst:.6g} > 1 in (1.1) (absolute speed V up to "
            f"{float(np.max(V)):.6g} m/s): the rotors cannot settle, the compass has no equilibrium",
            limit,
            "Reduce the ship speed, or increase 2B / decrease Pl",
        )
    return 1.0 - cos_e**2, ship_speed


def _check_form(form: str) -> None:
    if form not in ("simplified", "exact", "full"):
        raise InputError("form", f"got {form!r}", "'simplified', 'exact' or 'full'")


@dataclass(frozen=True)
class TwoRotorCoefficients:
    """The coefficients of the perturbed-motion equations along any manoeuvre.

    Built by :func:`two_rotor_coefficients`; the manoeuvre need not be periodic. The system is
    ``x' = A(t) x`` in the state of the chosen form (module docstring): ``x`` of (2.1) for
    "exact" and "simplified", the equivalent scaling ``z`` of (1.2) for "full".

    Attributes
    ----------
    compass : TwoRotorGyrocompass
    form : {"simplified", "exact", "full"}
    latitude0_rad : ndarray
        The latitude phi0 at t = 0 at which (2.1) scales the state (rad).
    matrix : callable
        ``t -> A(t)`` (t in s), shape ``(*batch_shape, 4, 4)``.
    darboux_rate_rad_s : callable
        ``t -> Omega(t)`` (rad/s) as it enters A(t): (1.3) for "full" and "exact", its
        leading term (4.3) for "simplified".
    sin2_eps0 : callable
        ``t -> sin^2(eps0(t))``: (1.1) for "full", (1.1) with (2.2) for "exact",
        sin^2(phi0) (4.4) for "simplified".
    absolute_speed_m_s : callable
        ``t -> V(t)`` (m/s) of (1.1) as the form uses it (R u cos(phi0) for "simplified").
    symplectic_form : ndarray, shape (..., 4, 4)
        J with ``A^T J + J A = 0``.
    name : str
    harmonics : int or None
        See :attr:`LinearPeriodicSystem.harmonics`.
    """

    compass: TwoRotorGyrocompass
    form: str
    latitude0_rad: NDArray
    matrix: Callable[[ArrayLike], NDArray]
    darboux_rate_rad_s: Callable[[ArrayLike], NDArray]
    sin2_eps0: Callable[[ArrayLike], NDArray]
    absolute_speed_m_s: Callable[[ArrayLike], NDArray]
    symplectic_form: NDArray
    name: str
    harmonics: int | None = None

    @property
    def nu2(self) -> float:
        """nu^2 = g/R (s^-2), eq. (2.4)."""
        return self.compass.earth.schuler_frequency_sq

    def p2(self, t: ArrayLike) -> NDArray:
        """p^2(t) = Pl s / (2B sin eps0(t))^2 (s^-2), eq. (2.4)."""
        return self.compass.p2(self.sin2_eps0(t))

    def state_scaling(self, t: ArrayLike) -> NDArray:
        """``x = scaling * (alpha, beta, gamma, delta)``, shape ``(*shape, 4)``, eq. (2.1).

        ``(V / (R u cos phi0), 1, 1, sin(eps0) / sin(phi0))``; identically 1 for "simplified"
        (V = R u cos(phi), sin(eps0) = sin(phi), (4.4)).
        """
        e = self.compass.earth
        phi0 = self.latitude0_rad
        if self.form == "simplified":
            first = last = np.ones(np.broadcast_shapes(np.shape(t), phi0.shape))
        else:
            first = self.absolute_speed_m_s(t) / (e.equatorial_speed_m_s * np.cos(phi0))
            # eps0 lies in (0, pi/2) by (1.1); sin(phi0) carries the hemisphere, as in (2.1)
            last = np.sqrt(self.sin2_eps0(t)) / np.sin(phi0)
        return np.stack(np.broadcast_arrays(first, 1.0, 1.0, last), axis=-1)


def _coefficients(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form,
    track_latitude: bool,
    stacklevel: int,
) -> TwoRotorCoefficients:
    """:func:`two_rotor_coefficients`; ``stacklevel`` makes the warnings name the user's line."""
    _check_form(form)
    e = compass.earth
    phi0 = motion.latitude0_rad
    if form in ("simplified", "exact"):
        _check_transformable_latitude(phi0)
        kappa = np.asarray(compass.tuning_ratio).ravel()
        worst = float(kappa[np.argmax(np.abs(kappa - 1))])
        if abs(worst - 1) > _TUNING_TOLERANCE:
            warnings.warn(
                f"the tuning condition (2.2) 2Bg = Pl R u does not hold: 2Bg/(Pl R u) = {worst:.6g}; "
                f"the transformed form '{form}' ((2.3)/(4.5)) is then only approximate, to "
                f"O(|2Bg/(Pl R u) - 1|); form='full' integrates the exact equations (1.2)",
                TuningWarning,
                stacklevel=stacklevel,
            )
        nu2 = e.schuler_frequency_sq
        if form == "simplified":
            sin2 = np.sin(phi0) ** 2
            _, ship_speed = _speed_limits(compass, motion, tuned=True)
            p2 = compass.p2(sin2)
            mu = float(np.max(ship_speed / (e.equatorial_speed_m_s * np.cos(phi0))))
            if mu > _MU_LIMIT:
                warnings.warn(
                    f"mu = v/(R u cos(phi)) reaches {mu:.3g} > {_MU_LIMIT}: the simplified form "
                    "(4.5) drops O(mu^2) terms; use form='exact'",
                    ApproximationWarning,
                    stacklevel=stacklevel,
                )

            def Omega_of(t):
                a_n, _ = motion.acceleration(t)
                return simplified_darboux_rate_rad_s(phi0, a_n, e)

            def A(t):
                return tuned_matrix(phi0, e.rate_rad_s, nu2, p2, Omega_of(t))

            def sin2_of(t):
                return np.broadcast_to(sin2, np.broadcast_shapes(np.shape(t), np.shape(sin2)))

            def V_of(t):
                V0 = e.equatorial_speed_m_s * np.cos(phi0)
                return np.broadcast_to(V0, np.broadcast_shapes(np.shape(t), np.shape(V0)))

            name = "Koshlyakov 1959 (4.5), simplified"
            # A(t) is affine in a_N(t): as many harmonics as the manoeuvre's velocity
            harmonics = motion.harmonics
        else:
            _speed_limits(compass, motion, tuned=True)

            def kin(t):  # V (1.1), sin^2(eps0) by (2.2), Omega (3.3): one state evaluation
                v_n, v_e, a_n, a_e = motion.kinematics(t)
                V = absolute_speed_m_s(phi0, v_n, v_e, e)
                sin2 = 1.0 - (V / e.equatorial_speed_m_s) ** 2
                return V, sin2, darboux_rate_rad_s(phi0, v_n, v_e, a_n, a_e, e)

            def A(t):
                _, sin2, Omega = kin(t)
                return tuned_matrix(phi0, e.rate_rad_s, nu2, compass.p2(sin2), Omega)

            def V_of(t):
                return kin(t)[0]

            def sin2_of(t):
                return kin(t)[1]

            def Omega_of(t):
                return kin(t)[2]

            name = "Koshlyakov 1959 (2.3) with (3.4)/(3.5)"
            harmonics = None
        J = symplectic_form_tuned(phi0)
    else:
        _speed_limits(compass, motion, tuned=False)

        # z = D y with the constant scaling of (2.1) at the initial point: the state is then
        # comparable with x of the other forms and the error control sees balanced entries.
        d = np.stack(
            np.broadcast_arrays(
                1.0 / (e.equatorial_speed_m_s * np.cos(phi0)),
                1.0,
                1.0,
                1.0 / (np.asarray(compass.spin_momentum_N_m_s) * np.sin(phi0)),
            ),
            axis=-1,
        )
        d_ratio = d[..., :, None] / d[..., None, :]

        def kin(t):  # V (1.1), sin^2(eps0), Omega (1.3): one state evaluation per call
            lat = motion.latitude_rad(t) if track_latitude else phi0
            v_n, v_e, a_n, a_e = motion.kinematics(t)
            V = absolute_speed_m_s(lat, v_n, v_e, e)
            sin2 = 1.0 - compass.cos_eps0(V) ** 2
            return V, sin2, darboux_rate_rad_s(lat, v_n, v_e, a_n, a_e, e)

        def A(t):
            _, sin2, Omega = kin(t)
            return full_matrix(compass, sin2, Omega) * d_ratio

        def V_of(t):
            return kin(t)[0]

        def sin2_of(t):
            return kin(t)[1]

        def Omega_of(t):
            return kin(t)[2]

        name = "Koshlyakov 1959 (1.2), full"
        harmonics = None
        J = symplectic_form_full(compass) / (d[..., :, None] * d[..., None, :])
    return TwoRotorCoefficients(
        compass, form, np.asarray(phi0, dtype=float), A, Omega_of, sin2_of, V_of, J, name,
        harmonics,
    )  # fmt: skip


def two_rotor_coefficients(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form = "exact",
    *,
    track_latitude: bool = False,
) -> TwoRotorCoefficients:
    """A(t) of the perturbed-motion equations on any manoeuvre, periodic or not.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    motion : Maneuver
    form : {"simplified", "exact", "full"}
        (4.5), (2.3) with (3.4)/(3.5), or (1.2); see the module docstring.
    track_latitude : bool
        For ``form="full"`` only: evaluate Omega(t) and V(t) at the ship's current latitude
        instead of its initial one.

    Raises
    ------
    InputError
        Unknown form; latitude 0 or +-90 deg for the transformed forms; a ship so fast that
        cos(eps0) of (1.1) reaches 1 (the compass has no equilibrium).

    Warns
    -----
    TuningWarning
        ``form`` is "simplified" or "exact" and (2.2) does not hold to 1e-6.
    ApproximationWarning
        ``form="simplified"`` with mu > 0.3.
    """
    return _coefficients(compass, motion, form, track_latitude, stacklevel=3)


def two_rotor_system(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form = "exact",
    *,
    track_latitude: bool = False,
) -> LinearPeriodicSystem:
    """The perturbed-motion equations of the two-rotor gyrocompass on a periodic manoeuvre.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    motion : Maneuver
        A periodic manoeuvre (``period_s`` finite).
    form : {"simplified", "exact", "full"}
        (4.5), (2.3) with (3.4)/(3.5), or (1.2); see the module docstring.
    track_latitude : bool
        For ``form="full"`` only: evaluate Omega(t) at the ship's current latitude instead of
        its initial one.

    Warns
    -----
    TuningWarning
        ``form`` is "simplified" or "exact" and (2.2) does not hold to 1e-6.
    ApproximationWarning
        ``form="simplified"`` with mu > 0.3.

    See Also
    --------
    two_rotor_coefficients : the same A(t) on any manoeuvre.
    simulate_two_rotor : integrate it along a voyage.
    """
    _check_form(form)
    period = _period_of(motion)
    c = _coefficients(compass, motion, form, track_latitude, stacklevel=3)
    return LinearPeriodicSystem(c.matrix, period, 4, c.symplectic_form, c.name, c.harmonics)


def constant_coefficient_stable(p2: ArrayLike, nu2: ArrayLike, Omega2: ArrayLike) -> NDArray:
    """(2.6)/(2.7): bounded motion for constant Omega and p iff Omega^2 is outside (nu^2, p^2)."""
    b, c = characteristic_coefficients_constant(p2, nu2, Omega2)
    return biquadratic_stable(b, c)


# --- simulation along a voyage -----------------------------------------------------------

#: Names of the perturbed-motion coordinates of Koshlyakov 1959, sect. 1.
DEVIATION_NAMES = ("alpha", "beta", "gamma", "delta")
DEVIATION_LONG_NAMES = (
    "azimuth deviation of the gyrosphere",
    "elevation of the gyrosphere's North end above the tangent plane",
    "rotation of the gyrosphere about the North-South line",
    "deviation of the rotors' angle eps from its equilibrium eps0 (1.1)",
)
#: The repeated legs of a scenario are integrated piece by piece (A(t) has corners at the
#: leg boundaries) unless there would be more pieces than this.
_MAX_SEGMENTS = 5000


class TwoRotorStatus(enum.Enum):
    """How a simulation of the two-rotor gyrocompass ended; each member's value is its message."""

    COMPLETED = "integrated to the end"
    FAILED = "stopped: the integrator failed"


@dataclass(frozen=True, repr=False)
class TwoRotorTrajectory:
    """Time histories of the perturbed motion of the two-rotor gyrocompass along a voyage.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Regular time grid (s).
    state : ndarray, shape (n, 4)
        The integrated state (rad): ``x = (x1, x2, x3, x4)`` of (2.1), i.e.
        ``x1 = V alpha / (R u cos phi0)``, ``x2 = beta``, ``x3 = gamma``,
        ``x4 = sin(eps0) delta / sin(phi0)`` (for "full" the same scaling ``z`` of (1.2)).
    angles_rad : ndarray, shape (n, 4)
        The paper's deviations ``(alpha, beta, gamma, delta)`` (rad), see :data:`DEVIATION_NAMES`.
    speed_m_s, course_rad, latitude_rad : ndarray, shape (n,)
        The ship's speed, course (from North towards East, in [0, 2 pi)) and latitude.
    absolute_speed_m_s : ndarray, shape (n,)
        V of (1.1) as the form uses it.
    Omega_rad_s : ndarray, shape (n,)
        The rate Omega(t) of the Darboux trihedron as it enters A(t) ((1.3), or (4.3)).
    p2_per_s2 : ndarray, shape (n,)
        p^2(t) = Pl s / (2B sin eps0)^2 (s^-2), eq. (2.4).
    nu_rad_s : float
        Schuler frequency nu = sqrt(g/R) (rad/s).
    energy_norm : ndarray, shape (n,)
        ``||W(t) x(t)||`` with W of :func:`energy_weights` at p^2(t) (s^-1/2); conserved
        for p = nu, so its growth measures how badly the compass swings up.
    status : TwoRotorStatus
    message : str
    compass : TwoRotorGyrocompass
    form : str
    system_name : str
    description : str
        The voyage, for reports.
    rtol : float
    track_latitude : bool
    """

    t_s: NDArray
    state: NDArray
    angles_rad: NDArray
    speed_m_s: NDArray
    course_rad: NDArray
    latitude_rad: NDArray
    absolute_speed_m_s: NDArray
    Omega_rad_s: NDArray
    p2_per_s2: NDArray
    nu_rad_s: float
    energy_norm: NDArray
    status: TwoRotorStatus
    message: str
    compass: TwoRotorGyrocompass
    form: str
    system_name: str
    description: str = ""
    rtol: float = 1e-10
    track_latitude: bool = False

    @property
    def amplification(self) -> NDArray:
        """``||W x(t)|| / ||W x(0)||``, shape (n,): > 1 is a genuine swing-up."""
        return self.energy_norm / self.energy_norm[0]

    @property
    def max_amplification(self) -> float:
        return float(np.max(self.amplification))

    @property
    def duration_s(self) -> float:
        """Time reached (s): the requested duration unless the run stopped early."""
        return float(self.t_s[-1])

    def to_xarray(self):
        """The histories as an ``xarray.Dataset``: angles in deg, every variable with its
        ``units`` and ``long_name``, the compass parameters and sources in ``attrs``."""
        import xarray as xr

        deg = np.degrees(self.angles_rad)
        data = {
            name: (("t",), deg[:, k], {"units": "deg", "long_name": long})
            for k, (name, long) in enumerate(
                zip(DEVIATION_NAMES, DEVIATION_LONG_NAMES, strict=True)
            )
        }
        x_long = (
            "x1 = V alpha / (R u cos phi0), scaled azimuth deviation (2.1)",
            "x2 = beta (2.1)",
            "x3 = gamma (2.1)",
            "x4 = sin(eps0) delta / sin(phi0), scaled rotor deviation (2.1)",
        )
        for k, long in enumerate(x_long):
            data[f"x{k + 1}"] = (("t",), self.state[:, k], {"units": "rad", "long_name": long})
        t = ("t",)
        data |= {
            "speed": (
                t,
                self.speed_m_s,
                {"units": "m/s", "long_name": "speed of the suspension point over the ground"},
            ),
            "course": (
                t,
                np.degrees(self.course_rad),
                {"units": "deg", "long_name": "ship's course, from North towards East"},
            ),
            "latitude": (
                t,
                np.degrees(self.latitude_rad),
                {"units": "deg", "long_name": "ship's latitude"},
            ),
            "V": (
                t,
                self.absolute_speed_m_s,
                {"units": "m/s", "long_name": "absolute speed of the suspension point (1.1)"},
            ),
            "Omega": (
                t,
                self.Omega_rad_s,
                {"units": "rad/s", "long_name": "rate of the Darboux trihedron (1.3)"},
            ),
            "p2": (
                t,
                self.p2_per_s2,
                {"units": "s^-2", "long_name": "p^2 = Pl s / (2B sin eps0)^2 (2.4)"},
            ),
            "energy_norm": (
                t,
                self.energy_norm,
                {"units": "s^-1/2", "long_name": "weighted energy norm ||W x|| of the state"},
            ),
            "amplification": (
                t,
                self.amplification,
                {"units": "1", "long_name": "energy-norm amplification ||W x(t)|| / ||W x(0)||"},
            ),
        }
        c = self.compass
        attrs = {
            "model": "two-rotor gyrocompass on a manoeuvring ship",
            "source": "Koshlyakov 1959, eq. (1.2)",
            "equations": self.system_name,
            "form": self.form,
            "pendulous_moment_Pl_N_m": float(c.pendulous_moment_N_m),
            "spring_stiffness_s_N_m_per_rad": float(c.spring_stiffness_N_m),
            "spin_momentum_2B_N_m_s": float(c.spin_momentum_N_m_s),
            "tuning_ratio_2Bg_over_PlRu": float(c.tuning_ratio),
            "nu_rad_s": self.nu_rad_s,
            "earth_rate_rad_s": c.earth.rate_rad_s,
            "earth_radius_m": c.earth.radius_m,
            "gravity_m_s2": c.earth.gravity_m_s2,
            "rtol": self.rtol,
            "track_latitude": int(self.track_latitude),
            "status": self.status.name,
            "message": self.message,
            "voyage": self.description,
        }
        return xr.Dataset(
            data, coords={"t": ("t", self.t_s, {"units": "s", "long_name": "time"})}, attrs=attrs
        )

    def plot(self, **kwargs):
        """:func:`gyrodyn.plotting.two_rotor.plot_two_rotor_trajectory`: (fig, axes)."""
        from gyrodyn.plotting.two_rotor import plot_two_rotor_trajectory

        return plot_two_rotor_trajectory(self, **kwargs)

    def __repr__(self) -> str:
        amp = self.amplification
        k = int(np.argmax(amp))
        peak = np.degrees(np.max(np.abs(self.angles_rad), axis=0))
        Om = self.Omega_rad_s
        p = np.sqrt(self.p2_per_s2)
        lines = [
            f"TwoRotorTrajectory: {self.system_name} (form={self.form!r})",
            f"  voyage: {self.description or 'unnamed'}; t = 0 .. {self.duration_s:.6g} s, "
            f"{self.t_s.size} samples",
            f"  latitude {np.degrees(self.latitude_rad[0]):.6g} deg, ship speed up to "
            f"{float(np.max(self.speed_m_s)):.4g} m/s",
            f"  Omega in [{float(np.min(Om)):.4g}, {float(np.max(Om)):.4g}] rad/s, "
            f"nu = {self.nu_rad_s:.4g} rad/s, p in [{float(np.min(p)):.4g}, "
            f"{float(np.max(p)):.4g}] rad/s",
            "  max |alpha, beta, gamma, delta| = " + ", ".join(f"{v:.4g}" for v in peak) + " deg",
            f"  energy-norm amplification: max {amp[k]:.4g} at t = {self.t_s[k]:.6g} s, "
            f"final {amp[-1]:.4g}",
            f"  status: {self.status.name} ({self.message})",
        ]
        return "\n".join(lines)


def _breakpoints(maneuver: Maneuver, duration_s: float) -> NDArray:
    """Times in (0, duration_s) where A(t) may have a corner: the starts of the legs."""
    base = getattr(maneuver, "base", None)
    if isinstance(base, Maneuver):  # e.g. rolling on top of a voyage: the voyage's corners
        return _breakpoints(base, duration_s)
    if not isinstance(maneuver, LegSequence):
        return np.empty(0)  # a steady turn: A(t) is analytic
    ends = np.cumsum([leg.duration_s for leg in maneuver.legs])
    cycle = float(ends[-1])
    starts = np.concatenate([[0.0], ends])
    if maneuver.repeat:
        cycles = math.ceil(duration_s / cycle)
        if cycles * len(maneuver.legs) > _MAX_SEGMENTS:
            return np.empty(0)
        starts = (np.arange(cycles)[:, None] * cycle + starts[None, :-1]).ravel()
    return np.unique(starts[(starts > 0) & (starts < duration_s)])


def simulate_two_rotor(
    compass: TwoRotorGyrocompass,
    maneuver: Maneuver,
    duration_s: float,
    *,
    initial_state_rad: ArrayLike | None = None,
    form: Form = "full",
    rtol: float = 1e-10,
    atol: float | None = None,
    track_latitude: bool = False,
    n_output: int = 2001,
    method: str = "DOP853",
    description: str = "",
    progress: Callable[[float], None] | None = None,
) -> TwoRotorTrajectory:
    """Integrate the perturbed motion of the two-rotor gyrocompass along a voyage.

    The compass's undisturbed motion follows the moving equilibrium: the gyrosphere on the
    Darboux trihedron's meridian with the rotors at eps0(t) of (1.1). Equations (1.2) are the
    homogeneous linear equations of the deviations from it; this function integrates
    ``x' = A(t) x`` (:func:`two_rotor_coefficients`) from the given initial deviation, for
    any manoeuvre, periodic or not. A zero deviation stays zero; a nonzero one oscillates
    with the frequencies nu and p, and grows where the manoeuvre drives Omega^2 into the
    band nu^2 < Omega^2 < p^2 (2.6)/(4.11) long enough: the swing-up of the compass.
    The weighted energy norm (:func:`energy_weights`) measures that growth; it is
    conserved for p = nu (sect. 6).

    Parameters
    ----------
    compass : TwoRotorGyrocompass
        Scalar parameters.
    maneuver : Maneuver
        The voyage (unbatched), e.g. a :class:`SteadyTurn` or a scenario's
        :class:`LegSequence`.
    duration_s : float
        Length of the run (s), > 0.
    initial_state_rad : array_like, shape (4,), optional
        The initial deviation ``(alpha, beta, gamma, delta)`` (rad) from the equilibrium,
        see :data:`DEVIATION_NAMES`; default an azimuth deviation alpha = 1 deg.
    form : {"full", "exact", "simplified"}
        (1.2), (2.3) or (4.5); see the module docstring.
    rtol : float
        Relative tolerance of ``scipy.integrate.solve_ivp``, 0 < rtol < 1e-3.
    atol : float, optional
        Absolute tolerance (rad); default ``1e-3 rtol max|x(0)|`` (the equations are linear:
        only the ratio to the initial deviation matters).
    track_latitude : bool
        For ``form="full"``: evaluate Omega(t) and V(t) at the ship's current latitude.
    n_output : int
        Number of equally spaced output times, >= 2.
    method : str
        ``solve_ivp`` method (default DOP853).
    description : str
        The voyage, for reports.
    progress : callable, optional
        Called with the time reached (s) now and then, for a progress bar.

    Returns
    -------
    TwoRotorTrajectory
        Sampled from the dense output on ``n_output`` regular times.

    Raises
    ------
    InputError
        A latitude of 0 or +-90 deg, a ship too fast for the compass to settle (cos(eps0) of
        (1.1) reaching 1), a non-positive or non-finite duration, a bad initial state or
        tolerance.

    Warns
    -----
    TuningWarning, ApproximationWarning
        As :func:`two_rotor_system`.
    """
    from scipy.integrate import solve_ivp

    _check_form(form)
    if not (isinstance(duration_s, int | float) and math.isfinite(duration_s) and duration_s > 0):
        raise InputError("duration", f"got {duration_s!r} s", "a finite time > 0 s")
    duration_s = float(duration_s)
    if not (isinstance(rtol, int | float) and 0 < rtol < 1e-3):
        raise InputError("rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
    if int(n_output) < 2:
        raise InputError("n_output", f"got {n_output!r}", "an integer >= 2")
    params = (compass.pendulous_moment_N_m, compass.spring_stiffness_N_m)
    if maneuver.batch_shape != () or any(
        np.ndim(a) for a in (*params, compass.spin_momentum_N_m_s)
    ):
        raise InputError(
            "compass / manoeuvre",
            "got a batch of parameter points",
            "scalar parameters and an unbatched manoeuvre",
            "Simulate one point at a time; use two_rotor_system for batched Floquet analysis",
        )
    phi0 = float(maneuver.latitude0_rad)
    if not (0 < abs(phi0) < math.pi / 2):
        raise InputError(
            "latitude",
            f"got {math.degrees(phi0):.6g} deg",
            "0 < |latitude| < 90 deg",
            "The state is scaled by (2.1) at the initial latitude, singular at the equator "
            "and meaningless at the pole",
        )
    if initial_state_rad is None:
        initial_state_rad = (math.radians(1.0), 0.0, 0.0, 0.0)
    angles0 = np.asarray(initial_state_rad, dtype=float)
    if angles0.shape != (4,) or not np.all(np.isfinite(angles0)):
        raise InputError(
            "initial state",
            f"got {initial_state_rad!r}",
            "four finite angles (alpha, beta, gamma, delta) in rad",
        )
    if not np.any(angles0):
        raise InputError(
            "initial state",
            "all four deviations are zero: that is the equilibrium itself, which stays put",
            "a nonzero deviation (alpha, beta, gamma, delta)",
            "Give e.g. alpha = 1 deg",
        )
    coef = _coefficients(compass, maneuver, form, track_latitude, stacklevel=3)

    t_out = np.linspace(0.0, duration_s, int(n_output))
    lat_out = np.asarray(maneuver.latitude_rad(t_out), dtype=float)
    if track_latitude and form == "full" and np.any(np.abs(lat_out) >= math.pi / 2):
        k = int(np.argmax(np.abs(lat_out) >= math.pi / 2))
        raise InputError(
            "voyage",
            f"the ship reaches the pole at t = {t_out[k]:.6g} s",
            "|latitude| < 90 deg throughout",
            "Shorten the run, or leave track_latitude off",
        )
    sin2_out = np.asarray(coef.sin2_eps0(t_out), dtype=float)
    if np.any(~np.isfinite(sin2_out) | (sin2_out <= 0)):
        k = int(np.argmax(~np.isfinite(sin2_out) | (sin2_out <= 0)))
        raise InputError(
            "ship speed",
            f"at t = {t_out[k]:.6g} s cos(eps0) = Pl V/(2Bg) of (1.1) reaches 1: the rotors "
            "cannot settle, the compass has no equilibrium",
            "an absolute speed V below the compass's limit throughout",
            "Reduce the ship speed, or increase 2B / decrease Pl",
        )

    x0 = angles0 * coef.state_scaling(0.0)
    if atol is None:
        atol = 1e-3 * rtol * float(np.max(np.abs(x0)))
    last_report = [-math.inf]

    def rhs(t, x):
        if progress is not None and t - last_report[0] > 2e-3 * duration_s:
            last_report[0] = t
            progress(t)
        return coef.matrix(t) @ x

    edges = np.concatenate([[0.0], _breakpoints(maneuver, duration_s), [duration_s]])
    x_out = np.full((t_out.size, 4), np.nan)
    x_out[0] = x0
    status, message = TwoRotorStatus.COMPLETED, TwoRotorStatus.COMPLETED.value
    x = x0
    for a, b in itertools.pairwise(edges):
        sol = solve_ivp(rhs, (a, b), x, method=method, rtol=rtol, atol=atol, dense_output=True)
        end = float(sol.t[-1])
        inside = (t_out > a) & (t_out <= end)
        if sol.status < 0 or not np.all(np.isfinite(sol.y[:, -1])):
            status = TwoRotorStatus.FAILED
            message = f"{status.value} at t = {end:.6g} s: {sol.message}"
            if np.any(inside):
                x_out[inside] = sol.sol(t_out[inside]).T
            break
        if np.any(inside):
            x_out[inside] = sol.sol(t_out[inside]).T
        x = sol.y[:, -1]
        # the grid point at a leg boundary is the end of a piece: take it exactly
        x_out[t_out == b] = x
    finite = np.all(np.isfinite(x_out), axis=1)
    reached = int(np.argmin(finite)) if not np.all(finite) else t_out.size
    if progress is not None:
        progress(float(t_out[reached - 1]))

    t_s = t_out[:reached]
    state = x_out[:reached]
    v_n, v_e = (np.broadcast_to(a, t_s.shape) for a in maneuver.velocity(t_s))
    p2 = np.broadcast_to(coef.p2(t_s), t_s.shape)
    e = compass.earth
    weights = energy_weights(phi0, e.rate_rad_s, coef.nu2, p2)
    return TwoRotorTrajectory(
        t_s=t_s,
        state=state,
        angles_rad=state / coef.state_scaling(t_s),
        speed_m_s=np.hypot(v_n, v_e),
        # the ship's heading (the suspension point's velocity wobbles with rolling)
        course_rad=np.mod(
            np.broadcast_to(maneuver.course_and_rate(t_s)[0], t_s.shape), 2 * math.pi
        ),
        latitude_rad=lat_out[:reached],
        absolute_speed_m_s=np.broadcast_to(coef.absolute_speed_m_s(t_s), t_s.shape).copy(),
        Omega_rad_s=np.broadcast_to(coef.darboux_rate_rad_s(t_s), t_s.shape).copy(),
        p2_per_s2=p2.copy(),
        nu_rad_s=math.sqrt(coef.nu2),
        energy_norm=np.linalg.norm(weights * state, axis=1),
        status=status,
        message=message,
        compass=compass,
        form=form,
        system_name=coef.name,
        description=description,
        rtol=float(rtol),
        track_latitude=bool(track_latitude),
    )
