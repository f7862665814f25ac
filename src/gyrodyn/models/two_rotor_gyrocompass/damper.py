"""The hydraulic (oil) damper of the two-rotor gyrocompass: its equations, linear analysis and
Floquet system.

What is taken and what is derived
---------------------------------
Taken: the undamped equations (1.2) of Koshlyakov 1959 and their frame (the Darboux trihedron
x0 y0 z0 of the absolute velocity V: x0 along V, z0 up, Omega about z0, V/R about y0); and the
arrangement of the damper of the Anschutz/Geckeler instrument as the descriptions of it give
it (Koshlyakov, *Teoriya giroskopicheskikh kompasov*, Nauka 1972; the textbooks' "damping in
azimuth" of the Anschutz compass): two oil vessels on the gyrosphere's North-South line,
joined by a narrow tube, whose oil lags the tilt and whose displaced weight acts about the
East-West axis. Derived here, from the flow and the moment equations, and not compared with
the monograph's own formulas: everything below.

Derivation
----------
Let the vessels, of free-surface area S each, sit at ``+-a`` on the sphere's North-South axis
``e_y``, and let w be the oil volume moved from the North vessel to the South one. Laminar
(Poiseuille) flow through the tube of hydraulic resistance r carries ``w' = rho g dh / r``,
with dh the difference of the free-surface heights measured along the specific force
``f = a_s - g_vec`` (``|f| ~ g``): ``dh = 2a (e_y . f)/g - 2w/S``. With the oil level
difference written as the tilt at which it would be level, ``eta = w / (a S)`` (rad),

    tau eta' = e_y . f / g - eta,        tau = r S / (2 rho g)                        (D1)

To first order in the deviations, ``e_y = (-alpha, 1, beta)`` in x0 y0 z0 and
``f = (V', Omega V, g)`` (the suspension point's acceleration ``(V', Omega V, -V^2/R)`` less
gravity), so ``e_y . f / g = beta + Omega V / g - alpha V' / g``.

The moved oil, of first moment ``-2 a rho w e_y``, feels the moment
``2 a rho w e_y x f = q eta (1, 0, -V'/g)`` (first order), with

    q = 2 a^2 S rho g  (N m per rad of eta: the moment per unit level difference)    (D2)

Its x0 part opposes the pendulous moment ``-Pl beta`` (oil runs to the low end); its z0 part
is the vertical moment of the moved mass under the acceleration V' along x0.

The moment equations ``dH/dt + omega x H = M`` of the sphere (angular momentum
``H = (Pl V/g - 2B sin(eps0) delta) (-alpha, 1, beta)``, trihedron rate
``omega = (0, V/R, Omega)``, pendulum moment ``Pl (gamma, -beta, 1) x f / g``) give the first
three equations of (1.2) as their x0, y0 and z0 components (the x0 one after dropping
``(V^2 / gR) Pl beta``, at most 3.5e-3 of ``Pl beta`` (V = R u), as (1.2) does); this fixes
the signs: alpha > 0 turns the North end towards West (anticlockwise seen from above). Adding the damper's
moment, with ``eps = q / Pl`` the moment ratio, and keeping first-order terms::

    (Pl/g) (V alpha)' - Pl beta - 2B sin(eps0) Omega delta = -q eta              (D3)
    beta' + V alpha / R - Omega gamma = -eps (V'/V) eta                          (D4)

the other two equations of (1.2) unchanged, and (D1) as the fifth. In
``y = (V alpha, beta, gamma, 2B sin(eps0) delta)``:
``y1' += -g eps eta``, ``y2' += -eps (V'/V) eta``,
``eta' = (beta - (V'/(g V)) y1 - eta)/tau + Omega V/(g tau)``. The last term is a forcing: the
oil feels the acceleration Omega V across the velocity, which the rotors compensate for the
pendulum ((1.1)) but nothing compensates for the oil. The perturbed motion with a damper is
therefore ``x' = A(t) x + b(t)`` (:class:`DampedTwoRotorCoefficients`): on a manoeuvre the
oil is driven and the compass leaves the trihedron's meridian (the damper's manoeuvre error);
the homogeneous part decides stability.

Consequences
------------
* Straight course at constant speed (V' = 0, Omega constant): the steady state has
  ``alpha0 = gamma0 = 0``, ``beta0 = eps (Omega V/g) / (1 - eps - Omega^2/p^2)``,
  ``2B sin(eps0) delta0 = -Omega beta0 Pl / p^2``, ``eta0 = beta0 + Omega V/g``: the oil's
  steady moment is held by a steady tilt, and the damper adds **no** steady azimuth error
  (:func:`settled_deviation`): the settle point stays the speed deviation.
* Omega -> 0 (the equator at rest, or neglecting Omega beside nu): (alpha, beta, eta)
  separate from (gamma, delta), with the characteristic cubic
  ``tau lambda^3 + lambda^2 + nu^2 tau lambda + nu^2 (1 - eps) = 0``
  (:func:`schuler_damper_roots`); Routh-Hurwitz: asymptotically stable for ``0 < eps < 1``
  (``a2 a1 - a3 a0 = eps nu^2 tau``). To first order in eps the swing decays at
  ``sigma = eps nu^2 tau / (2 (1 + nu^2 tau^2))``, fastest at ``nu tau = 1``.
* The damping factor is the ratio of successive swings to the same side,
  ``exp(sigma T_d)`` with ``T_d = 2 pi / omega_d`` the damped period, from the eigenvalue
  ``-sigma + i omega_d`` of the Schuler swing (:func:`straight_course_swing`).
* The damped system is not Hamiltonian: ``tr A = -1/tau`` ((1.2) has a zero trace), so
  ``det M = exp(-T / tau)`` over a period T, and the Floquet verdict is the general one from
  the multipliers (:func:`damped_two_rotor_system`).

Defaults (a design choice, derived)
-----------------------------------
``tau = sqrt(R/g) = 1/nu`` (13.4 min), where the weak damper's decay rate above is largest;
``eps = 0.6``: at that tau, the least ratio whose swing envelope ``30 deg exp(-sigma t)``,
from the 30 deg initial error of the settling clause of the built-in standard ``imo-a424``,
is within 0.35 deg (half the 0.7 deg band of "settled") one hour (the span of its three
readings 30 min apart) before its 6 h, ``sigma >= ln(30/0.35) / 5 h = 0.199 nu``, is 0.543
(roots of the cubic); 0.6 rounds it up (damping factor 5.81, damped period 1.198 Schuler
periods). ``tests/test_two_rotor_damper.py`` recomputes both.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass.coefficients import (
    TwoRotorCoefficients,
    _check_form,
    _coefficients,
    _period_of,
)
from gyrodyn.models.two_rotor_gyrocompass.compass import Form, TwoRotorGyrocompass
from gyrodyn.models.two_rotor_gyrocompass.equations import energy_weights
from gyrodyn.models.two_rotor_gyrocompass.formulas import (
    NUMPY_MATH,
    MathNamespace,
    absolute_speed,
    east_speed,
)
from gyrodyn.parameters import Choice, Parameter, ParameterSpace
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.floquet import LinearPeriodicSystem

__all__ = [
    "DAMPER",
    "DAMPER_PARAMETERS",
    "DAMPER_SPACE",
    "DampedSwing",
    "DampedTwoRotorCoefficients",
    "OilDamper",
    "absolute_speed_rate",
    "damped_two_rotor_coefficients",
    "damped_two_rotor_system",
    "damper_entries",
    "oil_drive",
    "schuler_damper_cubic",
    "schuler_damper_roots",
    "settled_deviation",
    "straight_course_coefficients",
    "straight_course_matrix",
    "straight_course_swing",
]

#: The derivation of the defaults (module docstring).
_DESIGN = (
    "design choice, derived in gyrodyn.models.two_rotor_gyrocompass.damper: tau = 1/nu "
    "maximises a weak damper's decay; q/Pl = 0.6 rounds up the least ratio (0.543) whose "
    "envelope takes 30 deg to 0.35 deg 1 h before the 6 h of the imo-a424 settling clause"
)

#: The damper's parameters, declared once.
DAMPER_PARAMETERS = (
    Parameter(
        "damper-time-constant", "time", "min", math.sqrt(EARTH.radius_m / EARTH.gravity_m_s2),
        "time constant of the oil's flow between the vessels", _DESIGN,
        lower=0.0, lower_open=True, symbol="tau",
        reason="The oil takes time to flow through the tube: tau = r S / (2 rho g) > 0",
        scope_lower=1.0, scope_upper=86400.0,
        scope_reason="Oil that follows the tilt within a second damps nothing (and makes the "
        "equations stiff); oil that takes over a day to flow stands still through any "
        "settling",
    ),
    Parameter(
        "damper-ratio", "dimensionless", "", 0.6,
        "moment of the displaced oil per unit level difference over the pendulous moment",
        _DESIGN, lower=0.0, upper=1.0, upper_open=True, symbol="q/Pl",
        reason="0 is oil without moment (the undamped compass); at q = Pl the oil's steady "
        "moment cancels the pendulous moment and the compass loses its directive force (the "
        "constant term nu^2 (1 - q/Pl) of the characteristic cubic vanishes)",
    ),
)  # fmt: skip
_TAU, _RATIO = DAMPER_PARAMETERS

#: The damper on or off (off: the existing undamped equations (1.2), unchanged).
DAMPER = Choice("damper", ("on", "off"), "on", "Hydraulic damper: on, or off (equations (1.2))")

#: The damper's parameter space (its parameters and the on/off choice).
DAMPER_SPACE = ParameterSpace(DAMPER_PARAMETERS, (DAMPER,))


@dataclass(frozen=True)
class OilDamper:
    """A hydraulic damper: oil vessels on the gyrosphere's North-South line.

    Parameters
    ----------
    time_constant_s : float or ndarray
        tau = r S / (2 rho g) of (D1), s; > 0.
    moment_ratio : float or ndarray
        eps = q / Pl, the moment per unit level difference (D2) over the pendulous moment;
        ``0 <= eps < 1``.

    Raises
    ------
    InputError
        A value outside the ranges of :data:`DAMPER_PARAMETERS`.
    """

    time_constant_s: ArrayLike = float(_TAU.default)
    moment_ratio: ArrayLike = float(_RATIO.default)

    def __post_init__(self) -> None:
        _TAU.check(self.time_constant_s)
        _RATIO.check(self.moment_ratio)

    def moment_per_tilt_N_m(self, compass: TwoRotorGyrocompass) -> NDArray:
        """q = eps Pl = 2 a^2 S rho g (N m per rad of level difference), (D2)."""
        return np.asarray(self.moment_ratio) * np.asarray(compass.pendulous_moment_N_m)

    @classmethod
    def for_damping_factor(
        cls, factor: float, time_constant_s: float | None = None, earth: Earth = EARTH
    ) -> OilDamper:
        """The damper of the given damping factor on the cubic (Omega -> 0).

        Parameters
        ----------
        factor : float
            Ratio of successive swings to the same side, > 1.
        time_constant_s : float, optional
            tau (s); default 1/nu.
        earth : Earth

        Raises
        ------
        InputError
            A factor no ratio ``0 < eps < 1`` reaches at this tau.
        """
        from scipy.optimize import brentq

        tau = float(_TAU.default) if time_constant_s is None else float(time_constant_s)
        _TAU.check(tau)

        def excess(ratio: float) -> float:
            return float(_cubic_factor(cls(tau, ratio), earth)) - factor

        lo, hi = 1e-12, 1.0 - 1e-9
        if not (math.isfinite(factor) and excess(lo) < 0 < excess(hi)):
            top = excess(hi) + factor
            raise InputError(
                "damping factor",
                f"got {factor!r}",
                f"1 < factor < {top:.6g} at tau = {tau:.6g} s",
                "The factor grows with the ratio q/Pl, which must stay below 1",
            )
        return cls(tau, brentq(excess, lo, hi, xtol=1e-14, rtol=1e-14))


# --- the formulas the damper adds (generic over the number type, as formulas.py) ------------


def absolute_speed_rate(phi, v_n, v_e, a_n, a_e, u, R, xp: MathNamespace, latitude_moves=False):
    """dV/dt of V = sqrt((R u cos(phi) + v_E)^2 + v_N^2) of (1.1) (m/s^2).

    ``(v_N a_N + D D') / V`` with ``D = R u cos(phi) + v_E`` and ``D' = a_E`` at fixed
    latitude (the paper's assumption, as in Omega of (1.3)), ``D' = a_E - u sin(phi) v_N``
    where ``latitude_moves`` (``phi' = v_N / R``).
    """
    east = east_speed(phi, v_e, u, R, xp)
    east_rate = a_e - u * xp.sin(phi) * v_n if latitude_moves else a_e
    return (v_n * a_n + east * east_rate) / absolute_speed(phi, v_n, v_e, u, R, xp)


def damper_entries(ratio, tau, g, d1, V, V_rate) -> dict:
    """The entries (D1), (D3), (D4) add to A of (1.2) in the state ``(z1, z2, z3, z4, eta)``.

    ``z1 = d1 V alpha`` (``d1 = 1/(R u cos phi0)``, the scaling of (2.1)), ``z2 = beta``,
    ``eta`` the oil level difference (rad):
    ``z1' += -g eps d1 eta``, ``z2' += -eps (V'/V) eta``,
    ``eta' = (z2 - V' z1 / (g V d1) - eta) / tau`` (+ :func:`oil_drive`).
    """
    return {
        (0, 4): -g * ratio * d1,
        (1, 4): -ratio * V_rate / V,
        (4, 0): -V_rate / (g * V * d1 * tau),
        (4, 1): 1.0 / tau,
        (4, 4): -1.0 / tau,
    }


def oil_drive(Omega, V, g, tau):
    """``Omega V / (g tau)`` (1/s): the oil's forcing by the acceleration across V, (D1)."""
    return Omega * V / (g * tau)


def schuler_damper_cubic(nu2, tau, ratio):
    """``(tau, 1, nu^2 tau, nu^2 (1 - eps))``: the coefficients, highest power first, of the
    characteristic cubic of (alpha, beta, eta) for Omega -> 0."""
    return tau, 1.0, nu2 * tau, nu2 * (1.0 - ratio)


# --- the damped coefficients ----------------------------------------------------------------


@dataclass(frozen=True)
class DampedTwoRotorCoefficients:
    """``x' = A(t) x + b(t)``: the perturbed motion of the compass with its damper.

    Built by :func:`damped_two_rotor_coefficients`. The state is that of the undamped form
    (:attr:`TwoRotorCoefficients.state_scaling`) with the oil level difference eta (rad)
    appended: ``x = (x1, x2, x3, x4, eta)``.

    Attributes
    ----------
    base : TwoRotorCoefficients
        The undamped coefficients (A(t) of (1.2), (2.3) or (4.5)).
    damper : OilDamper
    matrix : callable
        ``t -> A(t)`` (t in s), shape ``(*batch_shape, 5, 5)``.
    forcing : callable
        ``t -> b(t)``, shape ``(*batch_shape, 5)``: :func:`oil_drive` in the last row.
    absolute_speed_rate_m_s2 : callable
        ``t -> V'(t)`` (m/s^2) of the form's V (0 for "simplified", where V is constant).
    name : str
    """

    base: TwoRotorCoefficients
    damper: OilDamper
    matrix: Callable[[ArrayLike], NDArray]
    forcing: Callable[[ArrayLike], NDArray]
    absolute_speed_rate_m_s2: Callable[[ArrayLike], NDArray]
    name: str

    def state_scaling(self, t: ArrayLike) -> NDArray:
        """``x = scaling * (alpha, beta, gamma, delta, eta)``, shape ``(*shape, 5)``."""
        s = self.base.state_scaling(t)
        return np.concatenate([s, np.ones((*s.shape[:-1], 1))], axis=-1)


def damped_two_rotor_coefficients(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    motion: Maneuver,
    form: Form = "full",
    *,
    track_latitude: bool = False,
) -> DampedTwoRotorCoefficients:
    """A(t) and b(t) of the compass with its oil damper, on any manoeuvre.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    damper : OilDamper
        Arrays broadcast with the compass's and the manoeuvre's points.
    motion : Maneuver
    form : {"full", "exact", "simplified"}
        The undamped part: (1.2), (2.3) or (4.5) (:func:`two_rotor_coefficients`); the
        damper's rows (:func:`damper_entries`) take the form's V(t) and Omega(t).
    track_latitude : bool
        For ``form="full"``: V, Omega and V' at the ship's current latitude.

    Raises
    ------
    InputError
        As :func:`two_rotor_coefficients`.
    """
    return _damped(compass, damper, motion, form, track_latitude, stacklevel=4)


def _damped(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    motion: Maneuver,
    form: Form,
    track_latitude: bool,
    stacklevel: int,
) -> DampedTwoRotorCoefficients:
    """:func:`damped_two_rotor_coefficients`; ``stacklevel`` makes the warnings name the
    user's line."""
    if not isinstance(damper, OilDamper):
        raise InputError("damper", f"got {type(damper).__name__}", "an OilDamper")
    _check_form(form)
    base = _coefficients(compass, motion, form, track_latitude, stacklevel=stacklevel)
    e = compass.earth
    u, R, g = e.rate_rad_s, e.radius_m, e.gravity_m_s2
    phi0 = base.latitude0_rad
    d1 = 1.0 / (e.equatorial_speed_m_s * np.cos(phi0))
    ratio = np.asarray(damper.moment_ratio, dtype=float)
    tau = np.asarray(damper.time_constant_s, dtype=float)
    moves = bool(track_latitude) and form == "full"

    def V_rate(t):
        if form == "simplified":  # (4.5) holds V at R u cos(phi0)
            return np.zeros(np.broadcast_shapes(np.shape(t), phi0.shape))
        v_n, v_e, a_n, a_e, lat_t = motion.kinematics_and_latitude(t)
        lat = lat_t if moves else phi0
        return absolute_speed_rate(lat, v_n, v_e, a_n, a_e, u, R, NUMPY_MATH, moves)

    def A(t):
        A4 = base.matrix(t)
        V = base.absolute_speed_m_s(t)
        entries = damper_entries(ratio, tau, g, d1, V, V_rate(t))
        shape = np.broadcast_shapes(A4.shape[:-2], *(np.shape(v) for v in entries.values()))
        out = np.zeros((*shape, 5, 5))
        out[..., :4, :4] = A4
        for (i, j), value in entries.items():
            out[..., i, j] = value
        return out

    def b(t):
        drive = oil_drive(base.darboux_rate_rad_s(t), base.absolute_speed_m_s(t), g, tau)
        out = np.zeros((*np.shape(drive), 5))
        out[..., 4] = drive
        return out

    return DampedTwoRotorCoefficients(
        base, damper, A, b, V_rate, f"{base.name}, with the oil damper (D1)-(D4)"
    )


def damped_two_rotor_system(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    motion: Maneuver,
    form: Form = "full",
    *,
    track_latitude: bool = False,
) -> LinearPeriodicSystem:
    """The homogeneous damped equations ``x' = A(t) x`` (5 x 5) on a periodic manoeuvre.

    The forcing b(t) of the oil does not enter stability: the multipliers of A(t) decide it.
    The system is not Hamiltonian (``tr A = -1/tau``): no symplectic form, ``reciprocal=False``,
    so :func:`gyrodyn.stability.solve.solve_floquet` gives the general verdict, and
    ``det M = exp(-T/tau)``. With ``moment_ratio = 0`` the upper-left 4 x 4 block of M is the
    monodromy of :func:`two_rotor_system` (the oil moves but acts on nothing).

    Parameters
    ----------
    compass, damper, motion, form, track_latitude
        As :func:`damped_two_rotor_coefficients`; ``motion`` periodic.

    Raises
    ------
    InputError
        A manoeuvre that is not periodic, or as :func:`two_rotor_coefficients`.
    """
    _check_form(form)
    period = _period_of(motion)
    c = _damped(compass, damper, motion, form, track_latitude, stacklevel=5)
    fourier = None
    if c.base.fourier is not None:  # "simplified": A(t) is affine in Omega(t)
        base_fourier = c.base.fourier

        def fourier():
            A0, C, S = base_fourier()
            # V is constant there, so the damper's entries are: A(t) - A4(t) at any t
            out = c.matrix(0.0)
            out[..., :4, :4] = A0
            pad = [(0, 0)] * (C.ndim - 2) + [(0, 1), (0, 1)]
            return out, np.pad(C, pad), np.pad(S, pad)

    return LinearPeriodicSystem(
        c.matrix, period, 5, None, c.name, c.base.harmonics, reciprocal=False, fourier=fourier
    )


# --- constant coefficients: a straight course ------------------------------------------------


def _check_latitude(latitude_rad: ArrayLike) -> None:
    phi = np.asarray(latitude_rad, dtype=float)
    bad = ~np.isfinite(phi) | (np.abs(phi) >= math.pi / 2)
    if np.any(bad):
        shown = phi[bad].ravel()[0]
        raise InputError(
            "latitude",
            f"got {math.degrees(float(shown)):.6g} deg",
            "-90 deg < latitude < 90 deg",
            "At the pole the meridian, the Darboux trihedron and the compass's North are undefined",
        )


def straight_course_coefficients(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike,
    course_rad: ArrayLike,
) -> DampedTwoRotorCoefficients:
    """The damped coefficients of (1.2) on a straight course at constant speed (constant in
    time: ``matrix(0.0)``, ``forcing(0.0)``, ``state_scaling(0.0)``); arguments as
    :func:`straight_course_matrix`."""
    _check_latitude(latitude_rad)
    motion = Maneuver.constant(latitude_rad, speed_m_s, course_rad, compass.earth)
    return _damped(compass, damper, motion, "full", False, stacklevel=4)


def straight_course_matrix(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike,
    course_rad: ArrayLike,
) -> tuple[NDArray, NDArray]:
    """A and b of the damped equations (1.2) with (D1)-(D4) on a straight course at constant
    speed (constant coefficients, V' = 0): shapes ``(..., 5, 5)`` and ``(..., 5)``, in the
    state ``(x1, x2, x3, x4, eta)`` of :class:`DampedTwoRotorCoefficients`.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    damper : OilDamper
    latitude_rad, speed_m_s, course_rad : array_like
        The ship's latitude (rad, ``|phi| < 90 deg``), speed (m/s) and course (rad, from
        North towards East), broadcast together.

    Raises
    ------
    InputError
        A latitude of +-90 deg, a ship too fast for the compass (cos(eps0) of (1.1) >= 1).
    """
    c = straight_course_coefficients(compass, damper, latitude_rad, speed_m_s, course_rad)
    return c.matrix(0.0), c.forcing(0.0)


def settled_deviation(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike,
    course_rad: ArrayLike,
) -> NDArray:
    """The steady deviation ``(alpha, beta, gamma, delta, eta)`` (rad) from the Darboux
    equilibrium on a straight course, shape ``(..., 5)``: the solution of ``A x + b = 0``.

    alpha and gamma vanish (to rounding); beta, delta and eta are those of the module
    docstring: the damper adds no steady azimuth error.

    Parameters
    ----------
    compass, damper, latitude_rad, speed_m_s, course_rad
        As :func:`straight_course_matrix`.
    """
    c = straight_course_coefficients(compass, damper, latitude_rad, speed_m_s, course_rad)
    x = np.linalg.solve(c.matrix(0.0), -c.forcing(0.0)[..., None])[..., 0]
    return x / c.state_scaling(0.0)


def schuler_damper_roots(damper: OilDamper, earth: Earth = EARTH) -> NDArray:
    """Roots (1/s) of ``tau lambda^3 + lambda^2 + nu^2 tau lambda + nu^2 (1 - eps) = 0``,
    the cubic of (alpha, beta, eta) for Omega -> 0, shape ``(..., 3)``, by decreasing
    imaginary part (the swing's root first, then the oil's real root, then the conjugate)."""
    tau = np.asarray(damper.time_constant_s, dtype=float)
    ratio = np.asarray(damper.moment_ratio, dtype=float)
    a3, a2, a1, a0 = schuler_damper_cubic(earth.schuler_frequency_sq, tau, ratio)
    shape = np.broadcast_shapes(tau.shape, ratio.shape)
    companion = np.zeros((*shape, 3, 3))
    companion[..., 0, 0] = -a2 / a3
    companion[..., 0, 1] = -a1 / a3
    companion[..., 0, 2] = -a0 / a3
    companion[..., 1, 0] = companion[..., 2, 1] = 1.0
    roots = np.linalg.eigvals(companion)
    return np.take_along_axis(roots, np.argsort(-roots.imag, axis=-1), axis=-1)


def _cubic_factor(damper: OilDamper, earth: Earth) -> NDArray:
    """The damping factor of the swing's root of :func:`schuler_damper_roots`."""
    root = schuler_damper_roots(damper, earth)[..., 0]
    return np.exp(2 * math.pi * -root.real / root.imag)


@dataclass(frozen=True)
class DampedSwing:
    """The Schuler swing of the damped compass on a straight course, from the eigenvalues.

    Attributes
    ----------
    eigenvalues_per_s : ndarray, complex, shape (..., 5)
        Eigenvalues of A of :func:`straight_course_matrix` (1/s).
    swing_per_s : ndarray, complex, shape (...)
        The swing's eigenvalue ``-sigma + i omega_d`` (Im > 0): the complex one whose
        eigenvector lies most in (x1, x2), measured in the energy norm of
        :func:`energy_weights`.
    natural_period_s : ndarray, shape (...)
        The undamped compass's swing period at the same point (s): the same choice among the
        eigenvalues of the 4 x 4 block, (1.2).
    """

    eigenvalues_per_s: NDArray
    swing_per_s: NDArray
    natural_period_s: NDArray

    @property
    def decay_rate_per_s(self) -> NDArray:
        """sigma = -Re lambda (1/s)."""
        return -self.swing_per_s.real

    @property
    def damped_period_s(self) -> NDArray:
        """T_d = 2 pi / omega_d (s)."""
        return 2 * math.pi / self.swing_per_s.imag

    @property
    def damping_factor(self) -> NDArray:
        """exp(sigma T_d): the ratio of successive swings to the same side."""
        return np.exp(self.decay_rate_per_s * self.damped_period_s)


def _swing_root(A: NDArray, weights: NDArray) -> NDArray:
    """The complex eigenvalue (Im > 0) of A whose eigenvector has the largest share of its
    weighted (x1..x4) energy in (x1, x2)."""
    lam, vec = np.linalg.eig(A)
    energy = np.abs(vec[..., :4, :] * weights[..., :, None]) ** 2
    share = np.sum(energy[..., :2, :], axis=-2) / np.sum(energy, axis=-2)
    share = np.where(lam.imag > 0, share, -1.0)
    k = np.argmax(share, axis=-1)
    return np.take_along_axis(lam, k[..., None], axis=-1)[..., 0], lam


def straight_course_swing(
    compass: TwoRotorGyrocompass,
    damper: OilDamper,
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike = 0.0,
    course_rad: ArrayLike = 0.0,
) -> DampedSwing:
    """Eigen-analysis of the damped compass on a straight course at constant speed.

    Parameters
    ----------
    compass, damper, latitude_rad, speed_m_s, course_rad
        As :func:`straight_course_matrix` (batched).

    Returns
    -------
    DampedSwing
        Damped and natural period, decay rate, damping factor.
    """
    c = straight_course_coefficients(compass, damper, latitude_rad, speed_m_s, course_rad)
    e = compass.earth
    weights = energy_weights(
        c.base.latitude0_rad, e.rate_rad_s, e.schuler_frequency_sq, c.base.p2(0.0)
    )
    A = c.matrix(0.0)
    swing, lam = _swing_root(A, weights)
    natural, _ = _swing_root(A[..., :4, :4], weights)
    order = np.argsort(-lam.imag, axis=-1)
    return DampedSwing(np.take_along_axis(lam, order, axis=-1), swing, 2 * math.pi / natural.imag)
