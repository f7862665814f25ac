"""The two-rotor gyrocompass (Anschutz/Geckeler type, Koshlyakov 1959) as a heading model.

:class:`TwoRotorHeadingModel` meets the contract of :mod:`gyrodyn.models.heading`
(``HeadingModel``; its runs are :class:`~gyrodyn.models.heading.HeadingRun`) with the
equations of the package: the compass follows the moving equilibrium of
Koshlyakov 1959, the gyrosphere on the meridian of the Darboux trihedron of the absolute
velocity V, which stands off the true meridian by the speed deviation
``delta_V = atan2(v_N, R u cos(phi) + v_E)`` (the exact angle of V from East, of which (1.3)'s
``alpha* = v_N / (R u cos(phi) + v_E)`` is the small-angle form). The gyrosphere deviates
from it by the perturbation alpha of (1.2) (alpha > 0: the North end towards West, see
:mod:`~gyrodyn.models.two_rotor_gyrocompass.damper`), so

    heading error = compass heading - true heading = delta_V(t) + alpha(t).

Without the damper (``damper=None``) alpha is that of :func:`simulate_two_rotor` (form
"full", (1.2)), unchanged; the equilibrium follows every manoeuvre (1.1), so a compass started
settled (``initial_error_rad = 0``) shows the speed deviation alone. With the damper alpha is
that of the damped equations ``x' = A(t) x + b(t)`` of
:func:`~gyrodyn.models.two_rotor_gyrocompass.damper.damped_two_rotor_coefficients`, started
from the damper's settled state on the initial course (:func:`settled_deviation`); the oil,
driven by the accelerations, moves the compass off the meridian during manoeuvres. On a
straight course both settle at the speed deviation: the damper adds no steady error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError, NumericalError
from gyrodyn.models.heading import (
    STEPS_PER_OSCILLATION,
    HeadingRun,
    integrate_affine,
    integrate_along,
)
from gyrodyn.models.two_rotor_gyrocompass.coefficients import _coefficients
from gyrodyn.models.two_rotor_gyrocompass.compass import COMPASS_PARAMETERS, TwoRotorGyrocompass
from gyrodyn.models.two_rotor_gyrocompass.damper import (
    DAMPER,
    DAMPER_PARAMETERS,
    DampedSwing,
    OilDamper,
    _check_latitude,
    damped_two_rotor_coefficients,
    straight_course_matrix,
    straight_course_swing,
)
from gyrodyn.models.two_rotor_gyrocompass.simulation import (
    TwoRotorStatus,
    check_along,
    check_scaled_latitude,
    simulate_two_rotor,
)
from gyrodyn.parameters import ParameterSpace
from gyrodyn.scenarios.kinematics import speed_deviation_rad
from gyrodyn.scenarios.ship import (
    Maneuver,
    ShipOscillation,
    leg_corners,
    shortest_oscillation_s,
)
from gyrodyn.scenarios.space import MAX_VOYAGE_S, VOYAGE_REASON

__all__ = [
    "DEFAULT_ATOL_RAD",
    "DEFAULT_RTOL",
    "TWO_ROTOR_HEADING_SPACE",
    "TwoRotorHeadingModel",
]

#: Tolerances of ``solve_ivp`` (DOP853), those of :func:`simulate_two_rotor`'s default rtol.
DEFAULT_RTOL = 1e-10
#: Absolute tolerance of the damped integration (rad): the oil's forced deviations are of
#: order Omega V / g ~ 1e-3 rad, so 1e-12 rad keeps their relative error near rtol.
DEFAULT_ATOL_RAD = 1e-12

#: The heading model's parameters: the compass's (Pl, s, 2B) and its damper's, and the damper
#: on or off.
TWO_ROTOR_HEADING_SPACE = ParameterSpace((*COMPASS_PARAMETERS, *DAMPER_PARAMETERS), (DAMPER,))

_MAX_SAMPLES = 2_000_000  # a longer history would not fit a report; refuse it early
_NAMES = {
    "Pl": "pendulous_moment_N_m",
    "s": "spring_stiffness_N_m",
    "2B": "spin_momentum_N_m_s",
    "damper-time-constant": "time_constant_s",
    "damper-ratio": "moment_ratio",
}


@dataclass(frozen=True)
class TwoRotorHeadingModel:
    """The two-rotor gyrocompass with (or without) its hydraulic damper, as a heading model.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
        Scalar parameters; default Koshlyakov 1959's (sect. 4).
    damper : OilDamper or None
        Scalar parameters; ``None``: no damper (equations (1.2) unchanged).
    track_latitude : bool
        Evaluate V, Omega (and V') at the ship's current latitude, and the speed deviation
        with them (:func:`simulate_two_rotor`'s option); else at the initial latitude.

    Notes
    -----
    :data:`TWO_ROTOR_HEADING_SPACE` holds the parameters (``from_point`` takes its names);
    the Earth is the compass's.
    """

    compass: TwoRotorGyrocompass = field(default_factory=TwoRotorGyrocompass.koshlyakov1959)
    damper: OilDamper | None = field(default_factory=OilDamper)
    track_latitude: bool = True

    name: ClassVar[str] = "two-rotor"
    title: ClassVar[str] = (
        "two-rotor gyrocompass with hydraulic damper (Anschutz/Geckeler type, Koshlyakov 1959)"
    )
    space: ClassVar[ParameterSpace] = TWO_ROTOR_HEADING_SPACE

    def __post_init__(self) -> None:
        if not isinstance(self.compass, TwoRotorGyrocompass):
            raise InputError(
                "compass", f"got {type(self.compass).__name__}", "a TwoRotorGyrocompass"
            )
        if self.damper is not None and not isinstance(self.damper, OilDamper):
            raise InputError("damper", f"got {type(self.damper).__name__}", "an OilDamper or None")
        values = {"Pl": self.compass.pendulous_moment_N_m, "s": self.compass.spring_stiffness_N_m,
                  "2B": self.compass.spin_momentum_N_m_s}  # fmt: skip
        if self.damper is not None:
            values["damper-time-constant"] = self.damper.time_constant_s
            values["damper-ratio"] = self.damper.moment_ratio
        for name, value in values.items():
            if np.ndim(value) != 0:
                raise InputError(name, f"got an array of shape {np.shape(value)}", "one number")

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_point(cls, earth: Earth = EARTH, **point) -> TwoRotorHeadingModel:
        """The model at a point of :data:`TWO_ROTOR_HEADING_SPACE` (names as in the space, SI
        values; the choice ``damper`` by value, "on" or "off"); names left out take their
        defaults."""
        unknown = sorted(set(point) - set(_NAMES) - {"damper"})
        if unknown:
            raise InputError(unknown[0], "not a parameter of this model",
                             ", ".join([*_NAMES, "damper"]))  # fmt: skip
        switch = DAMPER.check(point.pop("damper", DAMPER.default))
        values = cls.space.point(point)
        compass = TwoRotorGyrocompass(
            float(values["Pl"]), float(values["s"]), float(values["2B"]), earth
        )
        damper = OilDamper(float(values["damper-time-constant"]), float(values["damper-ratio"]))
        return cls(compass, damper if switch == "on" else None)

    @classmethod
    def default(cls) -> TwoRotorHeadingModel:
        """The model at the space's defaults (Koshlyakov's compass, the damper on)."""
        return cls.from_point()

    def without_damper(self) -> TwoRotorHeadingModel:
        """The same compass with the damper off."""
        return replace(self, damper=None)

    # ------------------------------------------------------------------ quantities
    def settle_point_rad(self, latitude_rad: float, speed_m_s: float, course_rad: float) -> float:
        """The steady heading error on a straight course at constant speed (rad).

        The exact speed deviation ``tan(delta_V) = V cos K / (R u cos(phi) + V sin K)``
        (V the ship's speed, K its course, u the Earth's rate); the damper adds nothing (its
        steady moment is held by a steady tilt, :func:`settled_deviation`).

        Parameters
        ----------
        latitude_rad, speed_m_s, course_rad : float or array_like
            Latitude (rad, ``|phi| < 90 deg``), speed (m/s, >= 0), course (rad, from North
            towards East); arrays broadcast (then an array is returned).

        Raises
        ------
        InputError
            A latitude of +-90 deg (or not finite), a negative or non-finite speed, a ship
            too fast for the compass (cos(eps0) of (1.1) >= 1).
        """
        _check_latitude(latitude_rad)
        # the manoeuvre checks speed and course; the coefficients the compass's equilibrium
        motion = Maneuver.constant(latitude_rad, speed_m_s, course_rad, self.compass.earth)
        _coefficients(self.compass, motion, "full", False, stacklevel=3)
        v_n, v_e = motion.velocity(0.0)
        value = speed_deviation_rad(motion.latitude0_rad, v_n, v_e, self.compass.earth, exact=True)
        return float(value) if np.ndim(value) == 0 else np.asarray(value)

    def swing(
        self, latitude_rad: float, speed_m_s: float = 0.0, course_rad: float = 0.0
    ) -> DampedSwing:
        """The damped swing on a straight course (:func:`straight_course_swing`); without a
        damper that of oil without moment (damping factor 1)."""
        damper = self.damper if self.damper is not None else OilDamper(moment_ratio=0.0)
        return straight_course_swing(self.compass, damper, latitude_rad, speed_m_s, course_rad)

    # ------------------------------------------------------------------ simulation
    def simulate_heading(
        self,
        maneuver: Maneuver,
        *,
        duration_s: float,
        initial_error_rad: float = 0.0,
        sample_s: float = 60.0,
        rtol: float = DEFAULT_RTOL,
        atol_rad: float = DEFAULT_ATOL_RAD,
    ) -> HeadingRun:
        """Integrate the compass along ``maneuver`` (the contract of
        :mod:`gyrodyn.models.heading`).

        The compass starts settled on the initial course and speed of the ship's own
        manoeuvre (a rolling ship's base): on the trihedron's meridian, with the damper's
        steady tilt and oil level (:func:`settled_deviation`), displaced in azimuth by
        ``initial_error_rad`` (alpha(0)). Without the damper this is
        :func:`simulate_two_rotor` (form "full", the same tolerance; alpha = 0 throughout
        when the initial error is 0, the equilibrium being a motion of (1.2)). With it the
        damped equations are integrated piece by piece between the legs' corners (DOP853),
        the step at most 1/8 of the shortest rolling or pitching period; under rolling or
        pitching in steps fixed in advance at that cap, A(t) and b(t) evaluated for many
        steps at once (the same method and error test; the steps are halved where the test
        fails).

        Parameters
        ----------
        maneuver : Maneuver
            An unbatched manoeuvre, ``0 < |latitude| < 90 deg`` at the start.
        duration_s : float
            Length of the run (s), ``0 < duration <= 30 days``.
        initial_error_rad : float
            alpha(0) (rad), ``|.| < 90 deg`` (the equations are linear in it).
        sample_s : float
            Largest spacing of the output grid (s), ``0 < sample_s <= duration_s``: the grid
            is regular, from 0 to the duration, with spacing ``duration / ceil(duration /
            sample_s)`` (``sample_s`` itself when it divides the duration).
        rtol : float
            Relative tolerance of ``solve_ivp``, ``0 < rtol < 1e-3``.
        atol_rad : float
            Absolute tolerance of the damped integration (rad), ``0 < atol < 1e-3``; the
            undamped one takes :func:`simulate_two_rotor`'s default.

        Returns
        -------
        HeadingRun

        Raises
        ------
        InputError
            A batched or non-manoeuvre input, a bad duration, sampling, initial error or
            tolerance, a latitude of 0 or +-90 deg, a ship too fast for the compass, a compass
            whose damped equations do not settle on the initial course.
        NumericalError
            If the integrator fails.
        """
        t_out, base = self._check_run(maneuver, duration_s, initial_error_rad, sample_s)
        if not (isinstance(rtol, int | float) and 0 < rtol < 1e-3):
            raise InputError("rtol", f"got {rtol!r}", "0 < rtol < 1e-3")
        if not (isinstance(atol_rad, int | float) and 0 < atol_rad < 1e-3):
            raise InputError("atol", f"got {atol_rad!r}", "0 < atol < 1e-3")
        if self.damper is None:
            alpha, beta, eta = self._undamped(maneuver, t_out, float(initial_error_rad), rtol)
        else:
            alpha, beta, eta = self._damped(
                maneuver, base, t_out, float(initial_error_rad), rtol, atol_rad
            )
        e = self.compass.earth
        latitude = np.broadcast_to(maneuver.latitude_rad(t_out), t_out.shape).copy()
        v_n, v_e = (np.broadcast_to(v, t_out.shape) for v in maneuver.velocity(t_out))
        # the trihedron's meridian at the latitude at which the equations take V and Omega
        lat_eq = latitude if self.track_latitude else float(maneuver.latitude0_rad)
        deviation = np.asarray(speed_deviation_rad(lat_eq, v_n, v_e, e, exact=True), dtype=float)
        course = np.mod(np.broadcast_to(base.course_and_rate(t_out)[0], t_out.shape), 2 * math.pi)
        b_n, b_e = (np.broadcast_to(v, t_out.shape) for v in base.velocity(t_out))
        extra = {
            "speed_deviation": ("rad", deviation),
            "azimuth_deviation": ("rad", alpha),
            "tilt": ("rad", beta),
        }
        if eta is not None:
            extra["oil_level"] = ("rad", eta)
        return HeadingRun(
            t_s=t_out,
            heading_error_rad=deviation + alpha,
            true_heading_rad=course,
            speed_m_s=np.hypot(b_n, b_e),
            latitude_rad=latitude,
            model=self.name,
            description=self._description(maneuver, float(duration_s)),
            extra=extra,
        )

    def _description(self, maneuver: Maneuver, duration_s: float) -> str:
        c = self.compass
        damper = (
            "no damper"
            if self.damper is None
            else f"damper tau = {float(self.damper.time_constant_s) / 60:.6g} min, q/Pl = "
            f"{float(self.damper.moment_ratio):.6g}"
        )
        return (
            f"{self.title}: Pl = {float(c.pendulous_moment_N_m):.6g} N m, s = "
            f"{float(c.spring_stiffness_N_m):.6g} N m/rad, 2B = "
            f"{float(c.spin_momentum_N_m_s):.6g} N m s, {damper}; "
            f"{type(maneuver).__name__} for {duration_s / 3600:.6g} h"
        )

    def _check_run(self, maneuver, duration_s, initial_error_rad, sample_s):
        if not isinstance(maneuver, Maneuver):
            raise InputError("maneuver", f"got {type(maneuver).__name__}", "a Maneuver")
        if maneuver.batch_shape != ():
            raise InputError(
                "maneuver", f"a batch of shape {maneuver.batch_shape}", "one voyage (unbatched)",
                "Simulate one point at a time",
            )  # fmt: skip
        if not (
            isinstance(duration_s, int | float)
            and math.isfinite(duration_s)
            and 0 < duration_s <= MAX_VOYAGE_S
        ):
            raise InputError("duration", f"got {duration_s!r} s", "0 s < duration <= 30 days",
                             VOYAGE_REASON)  # fmt: skip
        if not (isinstance(sample_s, int | float) and 0 < sample_s <= duration_s):
            raise InputError("sample", f"got {sample_s!r} s", "0 s < sample <= duration")
        if duration_s / sample_s > _MAX_SAMPLES:
            raise InputError(
                "sample", f"{duration_s / sample_s:.6g} samples",
                f"at most {_MAX_SAMPLES} samples per run", "Sample more coarsely",
            )  # fmt: skip
        if not (
            isinstance(initial_error_rad, int | float)
            and math.isfinite(initial_error_rad)
            and abs(initial_error_rad) < math.pi / 2
        ):
            raise InputError(
                "initial-error", f"got {initial_error_rad!r} rad", "|initial error| < 90 deg",
                "The perturbed-motion equations (1.2) are linear in the deviations: they hold "
                "for small angles, never beyond a quarter turn",
            )  # fmt: skip
        check_scaled_latitude(maneuver)
        n = math.ceil(duration_s / sample_s - 1e-9) + 1
        t_out = np.linspace(0.0, float(duration_s), n)
        base = maneuver.base if isinstance(maneuver, ShipOscillation) else maneuver
        return t_out, base

    def _check_grid(self, coef, maneuver: Maneuver, t_out: NDArray) -> None:
        """What :func:`simulate_two_rotor` checks on the grid: the pole, the rotors' angle."""
        lat = maneuver.latitude_rad(t_out) if self.track_latitude else None
        check_along(coef, t_out, None if lat is None else np.asarray(lat, dtype=float))

    def _undamped(self, maneuver, t_out, initial_error_rad, rtol):
        if initial_error_rad == 0.0:  # the equilibrium is a motion of (1.2): it stays put
            coef = _coefficients(self.compass, maneuver, "full", self.track_latitude, stacklevel=4)
            self._check_grid(coef, maneuver, t_out)
            zero = np.zeros(t_out.shape)
            return zero, zero.copy(), None
        run = simulate_two_rotor(
            self.compass, maneuver, float(t_out[-1]),
            initial_state_rad=(initial_error_rad, 0.0, 0.0, 0.0), form="full", rtol=rtol,
            track_latitude=self.track_latitude, n_output=t_out.size,
        )  # fmt: skip
        if run.status is not TwoRotorStatus.COMPLETED:
            raise NumericalError(
                f"the integration of the two-rotor compass failed: {run.message}",
                "Try a looser rtol, or a shorter run",
            )
        return run.angles_rad[:, 0].copy(), run.angles_rad[:, 1].copy(), None

    def _damped(self, maneuver, base, t_out, initial_error_rad, rtol, atol_rad):
        coef = damped_two_rotor_coefficients(
            self.compass, self.damper, maneuver, "full", track_latitude=self.track_latitude
        )
        self._check_grid(coef.base, maneuver, t_out)
        # settled on the initial course and speed of the ship's own manoeuvre
        v_n0, v_e0 = (float(v) for v in base.velocity(0.0))
        phi0 = float(maneuver.latitude0_rad)
        A0, b0 = straight_course_matrix(
            self.compass, self.damper, phi0, math.hypot(v_n0, v_e0), math.atan2(v_e0, v_n0)
        )
        lam = np.linalg.eigvals(A0)
        growth = float(np.max(lam.real))
        # oil without moment (q = 0) leaves the swings neutral: only growth is refused
        if not growth <= 1e-9 * float(np.max(np.abs(lam))):
            raise InputError(
                "damper-ratio",
                f"the damped compass has no settled state on the initial course (an "
                f"eigenvalue of its straight-course equations has real part {growth:.6g} 1/s)",
                "a compass and damper whose straight-course swings do not grow",
                "Reduce q/Pl",
            )
        x = np.linalg.solve(A0, -b0)
        x[0] += initial_error_rad * float(coef.state_scaling(0.0)[0])
        matrix, forcing = coef.matrix, coef.forcing
        period = shortest_oscillation_s(maneuver)
        if math.isfinite(period):  # rolling or pitching: the same DOP853, batched
            out = integrate_affine(
                matrix, forcing, x, t_out, leg_corners(maneuver, float(t_out[-1])),
                period / STEPS_PER_OSCILLATION, rtol=rtol, atol=atol_rad,
                what="damped two-rotor compass",
            )  # fmt: skip
        else:

            def rhs(t, state):
                return matrix(t) @ state + forcing(t)

            out = integrate_along(rhs, x, maneuver, t_out, rtol=rtol, atol=atol_rad,
                                  what="damped two-rotor compass")  # fmt: skip
        angles = out / coef.state_scaling(t_out)
        return angles[:, 0], angles[:, 1], angles[:, 4]
