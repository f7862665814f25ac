"""Ship manoeuvres: the velocity history of the gyrocompass's suspension point.

Courses are navigational: measured from North towards East (rad), so that
``v_N = v cos(course)``, ``v_E = v sin(course)``. A turn to port (anticlockwise seen from
above) decreases the course. Koshlyakov's circulations (1959, eqs. (3.1) and sect. 4) are
turns to port started East (course 90 deg) and North (course 0).

:class:`ShipOscillation` (``Maneuver.with_oscillations``) adds the motion of a suspension
point above the centre of rotation when the ship rolls and pitches.
"""

from __future__ import annotations

import bisect
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError

__all__ = [
    "MAX_OSCILLATION_AMPLITUDE_RAD",
    "Leg",
    "LegSequence",
    "Maneuver",
    "Oscillation",
    "ShipOscillation",
    "SteadyTurn",
    "leg_corners",
    "shortest_oscillation_s",
]

_TAYLOR_LIMIT = 1e-3  # |turn angle| below which the latitude integral uses its series
_AT_REST_M_S = 1e-12  # below this speed the course is not defined by the velocity
_PERIOD_RTOL = 1e-9  # relative tolerance of "T divides P"
_MAX_MULTIPLE = 64  # largest multiple of the longest oscillation period tried as common period
_SAMPLES_PER_OSCILLATION = 64  # sampling of speed_maxima per shortest oscillation period

#: Largest rolling or pitching amplitude (rad, 30 deg): the suspension point's motion is
#: linearised in the angle (sin(theta) ~ theta, error < 5 % at 30 deg).
MAX_OSCILLATION_AMPLITUDE_RAD = math.radians(30.0)


def _check_latitude(latitude_rad: NDArray, parameter: str = "latitude") -> None:
    if not np.all(np.isfinite(latitude_rad)) or np.any(np.abs(latitude_rad) >= math.pi / 2):
        worst = float(np.max(np.abs(np.degrees(latitude_rad))))
        raise InputError(
            parameter,
            f"|latitude| = {worst:.6g} deg",
            "-90 deg < latitude < 90 deg",
            "At the pole the meridian, and with it the gyrocompass's North, is undefined",
        )


def _check_positive(value: NDArray, parameter: str, unit: str, *, allow_zero: bool = False) -> None:
    bad = ~np.isfinite(value) | ((value < 0) if allow_zero else (value <= 0))
    if np.any(bad):
        relation = ">= 0" if allow_zero else "> 0"
        raise InputError(
            parameter,
            f"got {float(np.asarray(value)[bad].ravel()[0]):.6g} {unit}",
            f"{relation} {unit}",
        )


def _leg_state(tau, v0, c0, acc, rate):
    """Velocity, acceleration and northward displacement after ``tau`` s on a leg.

    On a leg the speed changes at constant ``acc`` (m/s^2) and the course at constant
    ``rate`` (rad/s); the northward distance is the integral of v_N (exact on the sphere,
    since d(latitude)/dt = v_N / R).
    """
    v = v0 + acc * tau
    c = c0 + rate * tau
    cos_c, sin_c = np.cos(c), np.sin(c)
    v_n, v_e = v * cos_c, v * sin_c
    a_n = acc * cos_c - v * rate * sin_c
    a_e = acc * sin_c + v * rate * cos_c
    turn = rate * tau
    small = np.abs(turn) < _TAYLOR_LIMIT
    safe_rate = np.where(small, 1.0, rate)
    exact = (v * sin_c - v0 * np.sin(c0)) / safe_rate + acc * (cos_c - np.cos(c0)) / safe_rate**2
    series = (
        v0 * tau * np.cos(c0)
        + (acc * np.cos(c0) - v0 * rate * np.sin(c0)) * tau**2 / 2
        - (acc * rate * np.sin(c0) + v0 * rate**2 * np.cos(c0) / 2) * tau**3 / 3
    )
    north = np.where(small, series, exact)
    return v_n, v_e, a_n, a_e, north


class Maneuver(ABC):
    """The velocity history of the suspension point over a spherical Earth.

    Contract of a subclass (which implements ``_state``, ``batch_shape``, ``latitude0_rad``
    and ``period_s``; ``velocity``, ``acceleration`` and ``latitude_rad`` derive from
    ``_state``):

    1. ``velocity(t)`` returns ``(v_north, v_east)`` in m/s as arrays of shape
       ``batch_shape`` (broadcast with ``t``); ``t`` is in s, ``t >= 0``.
    2. ``acceleration(t)`` returns their time derivatives in m/s^2, exactly (not by
       differencing): the rate of the Darboux trihedron depends on them.
    3. ``latitude_rad(t)`` is the ship's latitude; ``latitude0_rad`` the latitude at t = 0, at
       which the fixed-latitude models of Koshlyakov 1959 are evaluated.
    4. ``period_s`` is the period of the velocity history (an array of ``batch_shape``),
       ``inf`` for a constant velocity, or ``None`` for a history that does not repeat.
    5. Velocity is continuous in time: courses and speeds change at finite rates, so that the
       trihedron's rate Omega(t) is a function and not a Dirac impulse.
    """

    earth: Earth

    @property
    @abstractmethod
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the batch of parameter points."""

    @property
    @abstractmethod
    def latitude0_rad(self) -> NDArray:
        """Latitude at t = 0 (rad), shape ``batch_shape``."""

    @property
    @abstractmethod
    def period_s(self) -> NDArray | None:
        """Period of the velocity history (s)."""

    @abstractmethod
    def _state(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
        """``(v_N, v_E, dv_N/dt, dv_E/dt, northward distance since t = 0)`` at ``t``."""

    def kinematics(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """``(v_north, v_east, dv_north/dt, dv_east/dt)`` at ``t`` from one evaluation of the
        state (m/s, m/s^2): what equations that need both use."""
        v_n, v_e, a_n, a_e, _ = self._state(t)
        return v_n, v_e, a_n, a_e

    def kinematics_and_latitude(
        self, t: ArrayLike
    ) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
        """:meth:`kinematics` and :meth:`latitude_rad` at ``t`` from one evaluation of the
        state: ``(v_north, v_east, dv_north/dt, dv_east/dt, latitude)``."""
        v_n, v_e, a_n, a_e, north = self._state(t)
        return v_n, v_e, a_n, a_e, self.latitude0_rad + north / self.earth.radius_m

    def velocity(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """``(v_north, v_east)`` at time ``t`` (m/s)."""
        v_n, v_e, *_ = self._state(t)
        return v_n, v_e

    def acceleration(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """``(dv_north/dt, dv_east/dt)`` at time ``t`` (m/s^2)."""
        _, _, a_n, a_e, _ = self._state(t)
        return a_n, a_e

    def latitude_rad(self, t: ArrayLike) -> NDArray:
        """Latitude of the ship at time ``t`` (rad): d(latitude)/dt = v_N / R."""
        return self.latitude0_rad + self._state(t)[4] / self.earth.radius_m

    def course_and_rate(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """The ship's course (rad) and its rate d(course)/dt (rad/s) at time ``t``.

        Derived from the velocity: ``course = atan2(v_E, v_N)`` and
        ``d(course)/dt = (v_N a_E - v_E a_N) / v^2``. Where the ship is at rest
        (``|v| < 1e-12 m/s``) the velocity defines no course: this default returns course 0
        (North) and rate 0 there; :class:`SteadyTurn` and :class:`LegSequence` override it with
        their exact course, which stays defined at rest.

        Returns
        -------
        course_rad, course_rate_rad_s : ndarray
            Shape ``batch_shape`` broadcast with ``t``.
        """
        v_n, v_e, a_n, a_e, _ = self._state(t)
        speed_sq = v_n**2 + v_e**2
        moving = speed_sq > _AT_REST_M_S**2
        course = np.where(moving, np.arctan2(v_e, v_n), 0.0)
        rate = np.where(moving, (v_n * a_e - v_e * a_n) / np.where(moving, speed_sq, 1.0), 0.0)
        return course, rate

    @property
    def harmonics(self) -> int | None:
        """Number of harmonics of ``2 pi t / period_s`` if the velocity history is exactly a
        trigonometric polynomial (a circulation: 1), else ``None``."""
        return None

    def speed_maxima(self, samples: int = 512) -> tuple[NDArray, NDArray]:
        """Largest ship speed ``|v|`` and largest absolute speed ``V`` of (1.1) (at the initial
        latitude) over one period, m/s, arrays of ``batch_shape``.

        Sampled at ``samples`` equally spaced times of a period (of the legs' duration if the
        history does not repeat); subclasses with a closed form override this.
        """
        period = self.period_s
        # a history that does not repeat: its legs' duration; constant velocity: any span
        span = float(getattr(self, "duration_s", 1.0)) or 1.0
        period = np.broadcast_to(
            np.asarray(span if period is None else period, dtype=float), self.batch_shape
        )
        period = np.where(np.isfinite(period), period, span)
        t = np.linspace(0.0, 1.0, samples + 1)[:-1].reshape((-1,) + (1,) * period.ndim) * period
        v_n, v_e = self.velocity(t)
        east = self.earth.equatorial_speed_m_s * np.cos(self.latitude0_rad) + v_e
        return np.max(np.hypot(v_n, v_e), axis=0), np.max(np.hypot(east, v_n), axis=0)

    # Named constructors -------------------------------------------------------------------
    @staticmethod
    def constant(
        latitude_rad: ArrayLike, speed_m_s: ArrayLike, course_rad: ArrayLike, earth: Earth = EARTH
    ) -> SteadyTurn:
        """Constant course and speed."""
        return SteadyTurn(latitude_rad, speed_m_s, course_rad, 0.0, earth)

    @staticmethod
    def circulation(
        latitude_rad: ArrayLike,
        speed_m_s: ArrayLike,
        period_s: ArrayLike,
        initial_course_rad: ArrayLike = 0.0,
        sense: Literal["port", "starboard"] = "port",
        earth: Earth = EARTH,
    ) -> SteadyTurn:
        """Successive circulations (a turning circle) with period ``period_s``.

        ``initial_course_rad = pi/2`` with ``sense="port"`` is Koshlyakov's (3.1),
        ``v_N = v sin(omega t), v_E = v cos(omega t)``; ``initial_course_rad = 0`` is his
        section 4, ``v_N = v cos(omega t), v_E = -v sin(omega t)``.
        """
        period = np.asarray(period_s, dtype=float)
        _check_positive(period, "circulation period", "s")
        if sense not in ("port", "starboard"):
            raise InputError("sense", f"got {sense!r}", "'port' or 'starboard'")
        sign = -1.0 if sense == "port" else 1.0
        return SteadyTurn(
            latitude_rad, speed_m_s, initial_course_rad, sign * 2 * np.pi / period, earth
        )

    @staticmethod
    def sequence(
        latitude_rad: float,
        speed_m_s: float,
        course_rad: float,
        legs: list[Leg] | tuple[Leg, ...],
        *,
        repeat: bool = False,
        earth: Earth = EARTH,
    ) -> LegSequence:
        """A sequence of legs (straight runs, turns, speed changes), optionally repeated."""
        return LegSequence(latitude_rad, speed_m_s, course_rad, tuple(legs), repeat, earth)

    def with_oscillations(
        self,
        *,
        rolling: Oscillation | None = None,
        pitching: Oscillation | None = None,
        lever_arm_m: ArrayLike,
    ) -> ShipOscillation:
        """This manoeuvre with rolling and/or pitching; see :class:`ShipOscillation`."""
        return ShipOscillation(self, rolling=rolling, pitching=pitching, lever_arm_m=lever_arm_m)


class SteadyTurn(Maneuver):
    """Constant speed and constant rate of turn (0 for a straight course); batched.

    Parameters
    ----------
    latitude_rad, speed_m_s, initial_course_rad, turn_rate_rad_s : array_like
        Broadcast together to ``batch_shape``. ``turn_rate_rad_s`` is d(course)/dt: negative
        for a turn to port.
    earth : Earth
    """

    def __init__(
        self,
        latitude_rad: ArrayLike,
        speed_m_s: ArrayLike,
        initial_course_rad: ArrayLike,
        turn_rate_rad_s: ArrayLike,
        earth: Earth = EARTH,
    ) -> None:
        arrays = np.broadcast_arrays(
            *(
                np.asarray(a, dtype=float)
                for a in (latitude_rad, speed_m_s, initial_course_rad, turn_rate_rad_s)
            )
        )
        self._lat, self.speed_m_s, self.initial_course_rad, self.turn_rate_rad_s = (
            np.array(a) for a in arrays
        )
        _check_latitude(self._lat)
        _check_positive(self.speed_m_s, "ship speed", "m/s", allow_zero=True)
        if not np.all(np.isfinite(self.initial_course_rad)):
            raise InputError("course", "not finite", "a finite angle")
        if not np.all(np.isfinite(self.turn_rate_rad_s)):
            raise InputError("turn rate", "not finite", "a finite rate")
        self.earth = earth

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return self._lat.shape

    @property
    def latitude0_rad(self) -> NDArray:
        return self._lat

    @property
    def period_s(self) -> NDArray:
        rate = np.abs(self.turn_rate_rad_s)
        with np.errstate(divide="ignore"):
            return np.where(rate > 0, 2 * np.pi / np.where(rate > 0, rate, 1.0), np.inf)

    @property
    def harmonics(self) -> int:
        return 1

    def speed_maxima(self, samples: int = 512) -> tuple[NDArray, NDArray]:
        """Closed form: ``|v|`` is constant; on a turn the course passes East, where
        ``V = R u cos(phi) + v`` is largest, on a straight course V is that of the course."""
        v = self.speed_m_s
        east_speed = self.earth.equatorial_speed_m_s * np.cos(self._lat)
        c = self.initial_course_rad
        straight = np.hypot(east_speed + v * np.sin(c), v * np.cos(c))
        V = np.where(self.turn_rate_rad_s != 0, east_speed + v, straight)
        return v.copy(), V

    @property
    def circulation_frequency_rad_s(self) -> NDArray:
        """omega = 2 pi / T (rad/s), Koshlyakov 1959, eq. (3.1)."""
        return np.abs(self.turn_rate_rad_s)

    def course_and_rate(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """Exact: ``initial_course + turn_rate t`` (not reduced mod 2 pi) and ``turn_rate``."""
        course = self.initial_course_rad + self.turn_rate_rad_s * np.asarray(t, dtype=float)
        return course, np.broadcast_to(self.turn_rate_rad_s, course.shape).copy()

    def _state(self, t):
        return _leg_state(
            np.asarray(t, dtype=float),
            self.speed_m_s,
            self.initial_course_rad,
            0.0,
            self.turn_rate_rad_s,
        )


@dataclass(frozen=True)
class Leg:
    """One leg of a :class:`LegSequence`: ``duration_s`` at constant rates.

    Parameters
    ----------
    duration_s : float
        Length of the leg (s), > 0.
    acceleration_m_s2 : float
        Constant rate of change of speed along the leg (m/s^2).
    turn_rate_rad_s : float
        Constant rate of change of course (rad/s); negative to port.
    """

    duration_s: float
    acceleration_m_s2: float = 0.0
    turn_rate_rad_s: float = 0.0

    def __post_init__(self) -> None:
        _check_positive(np.asarray(self.duration_s, dtype=float), "leg duration", "s")
        for name in ("acceleration_m_s2", "turn_rate_rad_s"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"leg {name}", "not finite", "a finite number")

    @classmethod
    def straight(cls, duration_s: float) -> Leg:
        """Hold course and speed."""
        return cls(duration_s)

    @classmethod
    def turn(cls, angle_rad: float, duration_s: float) -> Leg:
        """Change course by ``angle_rad`` (negative to port) at a constant rate."""
        return cls(duration_s, turn_rate_rad_s=angle_rad / duration_s)

    @classmethod
    def change_speed(cls, delta_m_s: float, duration_s: float) -> Leg:
        """Change speed by ``delta_m_s`` at a constant acceleration."""
        return cls(duration_s, acceleration_m_s2=delta_m_s / duration_s)


@dataclass(frozen=True)
class LegSequence(Maneuver):
    """A sequence of legs joined with continuous velocity (scalar, not batched).

    After the last leg the ship holds its final course and speed, unless ``repeat`` is set,
    in which case the sequence repeats and must end on its initial course and speed.
    """

    initial_latitude_rad: float
    initial_speed_m_s: float
    initial_course_rad: float
    legs: tuple[Leg, ...]
    repeat: bool = False
    earth: Earth = EARTH
    _table: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _check_latitude(np.asarray(self.initial_latitude_rad, dtype=float))
        _check_positive(
            np.asarray(self.initial_speed_m_s, dtype=float), "ship speed", "m/s", allow_zero=True
        )
        if not self.legs:
            raise InputError("legs", "the sequence is empty", "at least one Leg")
        starts, v0, c0, north0 = [0.0], [self.initial_speed_m_s], [self.initial_course_rad], [0.0]
        for k, leg in enumerate(self.legs):
            *_, north = _leg_state(
                leg.duration_s, v0[-1], c0[-1], leg.acceleration_m_s2, leg.turn_rate_rad_s
            )
            speed_end = v0[-1] + leg.acceleration_m_s2 * leg.duration_s
            if speed_end < -1e-12:
                raise InputError(
                    f"legs[{k}]",
                    f"the speed falls to {speed_end:.6g} m/s",
                    "speed >= 0 throughout",
                    "Shorten the deceleration",
                )
            starts.append(starts[-1] + leg.duration_s)
            v0.append(max(speed_end, 0.0))
            c0.append(c0[-1] + leg.turn_rate_rad_s * leg.duration_s)
            north0.append(north0[-1] + float(north))
        if self.repeat:
            dcourse = math.remainder(c0[-1] - c0[0], 2 * math.pi)
            if abs(v0[-1] - v0[0]) > 1e-9 * max(1.0, v0[0]) or abs(dcourse) > 1e-9:
                raise InputError(
                    "repeat",
                    f"the sequence ends at {v0[-1]:.6g} m/s on course {math.degrees(c0[-1]):.6g} deg, "
                    f"but starts at {v0[0]:.6g} m/s on course {math.degrees(c0[0]):.6g} deg",
                    "a repeated sequence ends on its initial course (mod 360 deg) and speed",
                    "Add a turn or speed-change leg that closes the cycle",
                )
        table = {
            "start": np.array(starts[:-1]),
            "v0": np.array(v0[:-1]),
            "c0": np.array(c0[:-1]),
            "north0": np.array(north0[:-1]),
            "acc": np.array([leg.acceleration_m_s2 for leg in self.legs]),
            "rate": np.array([leg.turn_rate_rad_s for leg in self.legs]),
            "end": starts[-1],
            "final": (v0[-1], c0[-1], north0[-1]),
            "start_list": [float(x) for x in starts[:-1]],
        }
        object.__setattr__(self, "_table", table)

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return ()

    @property
    def latitude0_rad(self) -> NDArray:
        return np.asarray(self.initial_latitude_rad, dtype=float)

    @property
    def duration_s(self) -> float:
        """Total duration of the legs (s)."""
        return self._table["end"]

    @property
    def period_s(self) -> NDArray | None:
        return np.asarray(self.duration_s) if self.repeat else None

    def _locate(self, t):
        """The leg at ``t``: ``(tau, v0, c0, acc, rate, north0, cycles)``, each shaped like
        ``t``; ``tau`` is the time since the leg's start (or since the end of the legs)."""
        tab = self._table
        if np.ndim(t) == 0:  # an integrator's call: the same arithmetic, without arrays
            return self._locate_one(float(t))
        t = np.asarray(t, dtype=float)
        if np.any(t < 0):
            raise InputError("t", "negative time", "t >= 0 s")
        if self.repeat:
            cycles = np.floor(t / tab["end"])
            t_local = t - cycles * tab["end"]
        else:
            cycles = np.zeros_like(t)
            t_local = t
        k = np.clip(np.searchsorted(tab["start"], t_local, side="right") - 1, 0, len(self.legs) - 1)
        tau = t_local - tab["start"][k]
        acc, rate = tab["acc"][k], tab["rate"][k]
        if not self.repeat:
            # past the last leg the ship holds its final course and speed
            after = t_local > tab["end"]
            v_end, c_end, n_end = tab["final"]
            tau = np.where(after, t_local - tab["end"], tau)
            acc, rate = np.where(after, 0.0, acc), np.where(after, 0.0, rate)
            v0 = np.where(after, v_end, tab["v0"][k])
            c0 = np.where(after, c_end, tab["c0"][k])
            n0 = np.where(after, n_end, tab["north0"][k])
        else:
            v0, c0, n0 = tab["v0"][k], tab["c0"][k], tab["north0"][k]
        return tau, v0, c0, acc, rate, n0, cycles

    def _locate_one(self, t: float):
        """:meth:`_locate` of one time, bit for bit (``bisect`` for ``searchsorted``)."""
        tab = self._table
        if t < 0:
            raise InputError("t", "negative time", "t >= 0 s")
        end = tab["end"]
        if self.repeat:
            cycles = math.floor(t / end)
            t_local = t - cycles * end
        else:
            cycles, t_local = 0.0, t
        k = min(max(bisect.bisect_right(tab["start_list"], t_local) - 1, 0), len(self.legs) - 1)
        if not self.repeat and t_local > end:  # past the last leg: its final course and speed
            v_end, c_end, n_end = tab["final"]
            return t_local - end, v_end, c_end, 0.0, 0.0, n_end, float(cycles)
        tau = t_local - tab["start"][k]
        return (tau, tab["v0"][k], tab["c0"][k], tab["acc"][k], tab["rate"][k],
                tab["north0"][k], float(cycles))  # fmt: skip

    def _state(self, t):
        tau, v0, c0, acc, rate, n0, cycles = self._locate(t)
        v_n, v_e, a_n, a_e, north = _leg_state(tau, v0, c0, acc, rate)
        cycle_north = self._table["final"][2] if self.repeat else 0.0
        return v_n, v_e, a_n, a_e, n0 + north + cycles * cycle_north

    def course_and_rate(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """Exact: the course of the current leg (defined also at rest) and its turn rate."""
        tau, _, c0, _, rate, _, _ = self._locate(t)
        return np.asarray(c0 + rate * tau, dtype=float), np.asarray(rate, dtype=float)


# Rolling and pitching -------------------------------------------------------------------------
@dataclass(frozen=True)
class Oscillation:
    """A harmonic angular oscillation of the hull, ``angle(t) = amplitude sin(2 pi t/period + phase)``.

    Used for rolling (angle theta, positive with the starboard side down) and pitching (angle
    psi, positive bow up); see :class:`ShipOscillation`.

    Parameters
    ----------
    amplitude_rad : array_like
        Amplitude (rad), ``0 <= amplitude < 30 deg`` (:data:`MAX_OSCILLATION_AMPLITUDE_RAD`).
    period_s : array_like
        Period (s), > 0.
    phase_rad : array_like, optional
        Phase at t = 0 (rad); default 0 (the hull upright and moving to positive angles).

    Notes
    -----
    Arrays broadcast with each other and with the batch of the manoeuvre they are added to.
    Scalars are stored as float, arrays as float ndarrays.
    """

    amplitude_rad: float | NDArray
    period_s: float | NDArray
    phase_rad: float | NDArray = 0.0

    def __post_init__(self) -> None:
        for name in ("amplitude_rad", "period_s", "phase_rad"):
            value = np.asarray(getattr(self, name), dtype=float)
            object.__setattr__(self, name, float(value) if value.ndim == 0 else value.copy())
        amplitude = np.asarray(self.amplitude_rad)
        bad = (
            ~np.isfinite(amplitude) | (amplitude < 0) | (amplitude >= MAX_OSCILLATION_AMPLITUDE_RAD)
        )
        if np.any(bad):
            raise InputError(
                "oscillation amplitude",
                f"got {math.degrees(float(amplitude[bad].ravel()[0])):.6g} deg",
                "0 deg <= amplitude < 30 deg",
                "The suspension point's motion is linearised in the angle",
            )
        _check_positive(np.asarray(self.period_s), "oscillation period", "s")
        if not np.all(np.isfinite(self.phase_rad)):
            raise InputError("oscillation phase", "not finite", "a finite angle")

    def angle(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """The angle (rad) and its first two time derivatives (rad/s, rad/s^2) at ``t`` (s)."""
        omega = 2.0 * np.pi / np.asarray(self.period_s)
        arg = omega * np.asarray(t, dtype=float) + self.phase_rad
        sin_arg, cos_arg = np.sin(arg), np.cos(arg)
        return (
            self.amplitude_rad * sin_arg,
            self.amplitude_rad * omega * cos_arg,
            -self.amplitude_rad * omega**2 * sin_arg,
        )


def _divides(period_s: NDArray, oscillation_period_s: NDArray) -> NDArray:
    """Whether ``period_s`` is a whole multiple (>= 1) of ``oscillation_period_s``, to 1e-9."""
    ratio = period_s / oscillation_period_s
    n = np.round(ratio)
    return (n >= 1) & (np.abs(ratio - n) <= _PERIOD_RTOL * ratio)


class ShipOscillation(Maneuver):
    """A manoeuvre with rolling and/or pitching: the suspension point moves against the hull.

    The suspension point sits ``lever_arm_m`` above the centre of rotation (one height for the
    roll and the pitch axes). For small angles, rolling ``theta(t)`` displaces it to starboard
    by ``h theta`` and pitching ``psi(t)`` displaces it forwards by ``-h psi``:

    * rolling: ``theta`` > 0 with the starboard side down; a point above the roll axis then
      moves to starboard, so the athwartship velocity (positive to starboard) is
      ``u_s = h theta'``;
    * pitching: ``psi`` > 0 bow up; a point above the pitch axis then moves aft, so the
      fore-and-aft velocity (positive forwards) is ``u_f = -h psi'``.

    These velocities, turned by the base manoeuvre's course ``c(t)`` into North/East, add to
    its velocity::

        v_N = v_N,base + u_f cos(c) - u_s sin(c)
        v_E = v_E,base + u_f sin(c) + u_s cos(c)

    and their time derivatives, including the course rate ``c'`` (``d(dv_N)/dt = u_f' cos c -
    u_s' sin c - c' dv_E``, ``d(dv_E)/dt = u_f' sin c + u_s' cos c + c' dv_N``), to its
    acceleration: this is how rolling enters the gyrocompass equations, the source of the
    classical intercardinal rolling error (on an intercardinal course the athwartship
    accelerations have both a North and an East component). The kinematics is that of a
    point on a rigid hull to first order in the angles; the vertical motion of the point and
    terms of second order in the angles are not modelled. ``c`` and ``c'`` come from the base's
    :meth:`Maneuver.course_and_rate` (the course of the velocity, exact for
    :class:`SteadyTurn` and :class:`LegSequence`, defined also when the ship is at rest).

    Latitude: the northward displacement is the base's plus ``X_N(t) - X_N(0)``, where
    ``X_N = x_f cos(c) - x_s sin(c)`` is the northward offset of the point from the centre of
    rotation (``x_f = -h psi``, ``x_s = h theta``). On a straight course this is exactly the
    integral of the added ``v_N``; in a turn it differs from that integral by the offset's
    turning, a bounded term of order ``h amplitude`` (a metre or so, ~1e-7 rad of latitude).

    Parameters
    ----------
    base : Maneuver
        The ship's own manoeuvre (its centre of rotation).
    rolling, pitching : Oscillation or None
        The oscillations; None for none.
    lever_arm_m : array_like
        Height h of the suspension point above the centre of rotation (m), >= 0.

    Attributes
    ----------
    base, rolling, pitching, lever_arm_m, earth
        As given (``earth`` is the base's).

    Notes
    -----
    ``batch_shape`` is the broadcast of the base's and of every parameter's shape.
    ``period_s``: see the property. With zero amplitudes (or ``h = 0``) velocity,
    acceleration, latitude, period, harmonics and speed maxima are those of the base.
    """

    def __init__(
        self,
        base: Maneuver,
        *,
        rolling: Oscillation | None = None,
        pitching: Oscillation | None = None,
        lever_arm_m: ArrayLike,
    ) -> None:
        if not isinstance(base, Maneuver):
            raise InputError("base", f"got {type(base).__name__}", "a Maneuver")
        for name, value in (("rolling", rolling), ("pitching", pitching)):
            if value is not None and not isinstance(value, Oscillation):
                raise InputError(name, f"got {type(value).__name__}", "an Oscillation or None")
        self.base = base
        self.rolling = rolling
        self.pitching = pitching
        self.lever_arm_m = np.array(lever_arm_m, dtype=float)
        _check_positive(self.lever_arm_m, "lever arm", "m", allow_zero=True)
        self.earth = base.earth
        shapes = [base.batch_shape, self.lever_arm_m.shape]
        for osc in self._oscillations:
            shapes += [np.shape(osc.amplitude_rad), np.shape(osc.period_s), np.shape(osc.phase_rad)]
        try:
            self._shape = np.broadcast_shapes(*shapes)
        except ValueError:
            raise InputError(
                "oscillation parameters",
                f"shapes {shapes} do not broadcast",
                "arrays that broadcast with the manoeuvre's batch",
            ) from None
        # constant over the voyage: found once, not on every evaluation of the state
        self._moving = self._active()
        course0, _ = base.course_and_rate(0.0)
        x_f0, _, _, x_s0, _, _ = self._offsets(0.0)
        self._offset_n0 = x_f0 * np.cos(course0) - x_s0 * np.sin(course0)

    @property
    def _oscillations(self) -> tuple[Oscillation, ...]:
        return tuple(o for o in (self.rolling, self.pitching) if o is not None)

    def _active(self) -> list[tuple[Oscillation, NDArray]]:
        """Each oscillation with the mask (``batch_shape``) of points where it moves the point."""
        out = []
        for osc in self._oscillations:
            mask = np.broadcast_to(
                (np.asarray(osc.amplitude_rad) > 0) & (self.lever_arm_m > 0), self._shape
            )
            if np.any(mask):
                out.append((osc, mask))
        return out

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return self._shape

    @property
    def latitude0_rad(self) -> NDArray:
        return np.broadcast_to(self.base.latitude0_rad, self._shape).copy()

    @property
    def duration_s(self) -> float:
        """The base's ``duration_s`` (a :class:`LegSequence`'s legs); AttributeError if none."""
        return self.base.duration_s  # type: ignore[attr-defined]

    def course_and_rate(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """The ship's course and rate: the base's (rolling does not turn the ship)."""
        return self.base.course_and_rate(t)

    def _offsets(self, t):
        """Forward and starboard offset (m), velocity (m/s), acceleration (m/s^2) of the point."""
        h = self.lever_arm_m
        zero = np.zeros(np.broadcast_shapes(self._shape, np.shape(t)))
        x_f, u_f, du_f = zero, zero, zero
        x_s, u_s, du_s = zero, zero, zero
        if self.rolling is not None:
            theta, dtheta, ddtheta = self.rolling.angle(t)
            x_s, u_s, du_s = h * theta, h * dtheta, h * ddtheta
        if self.pitching is not None:
            psi, dpsi, ddpsi = self.pitching.angle(t)
            # bow up moves a point above the pitch axis aft
            x_f, u_f, du_f = -h * psi, -h * dpsi, -h * ddpsi
        return x_f, u_f, du_f, x_s, u_s, du_s

    def _state(self, t):
        t = np.asarray(t, dtype=float)
        v_n, v_e, a_n, a_e, north = self.base._state(t)
        if not self._moving:
            return v_n, v_e, a_n, a_e, north
        course, rate = self.base.course_and_rate(t)
        cos_c, sin_c = np.cos(course), np.sin(course)
        x_f, u_f, du_f, x_s, u_s, du_s = self._offsets(t)
        dv_n = u_f * cos_c - u_s * sin_c
        dv_e = u_f * sin_c + u_s * cos_c
        # the ship-fixed velocity turns with the course: d/dt (cos c, sin c) = c' (-sin c, cos c)
        da_n = du_f * cos_c - du_s * sin_c - rate * dv_e
        da_e = du_f * sin_c + du_s * cos_c + rate * dv_n
        # northward offset of the point from the centre, relative to t = 0
        offset_n = (x_f * cos_c - x_s * sin_c) - self._offset_n0
        return v_n + dv_n, v_e + dv_e, a_n + da_n, a_e + da_e, north + offset_n

    @property
    def period_s(self) -> NDArray | None:
        """Period of the velocity history (s), ``batch_shape``, or None.

        * no oscillation moves the point (zero amplitudes or ``h = 0``): the base's;
        * a periodic base (finite period P): P where every oscillation period divides P (P/T a
          whole number to 1e-9 relative), else None;
        * a constant-velocity base (``inf``): the oscillations' common period, the smallest
          multiple ``k T_max`` (``k <= 64``, ``T_max`` the longest oscillation period) that
          every oscillation period divides, else None;
        * a base that does not repeat: None.

        None as soon as one batch point has no period.
        """
        active = self._moving
        base = self.base.period_s
        if not active or base is None:
            return base
        P = np.broadcast_to(np.asarray(base, dtype=float), self._shape)
        periods = [np.broadcast_to(np.asarray(o.period_s), self._shape) for o, _ in active]
        masks = [m for _, m in active]

        def common(candidate):
            ok = np.ones(self._shape, dtype=bool)
            for T, m in zip(periods, masks, strict=True):
                ok &= ~m | _divides(candidate, T)
            return ok

        finite = np.isfinite(P)
        result = np.where(finite, P, np.inf)
        ok = np.where(finite, common(np.where(finite, P, 1.0)), True)
        longest = np.max([np.where(m, T, 0.0) for T, m in zip(periods, masks, strict=True)], axis=0)
        pending = ~finite & (longest > 0)
        for k in range(1, _MAX_MULTIPLE + 1):
            if not np.any(pending):
                break
            found = pending & common(np.where(pending, k * longest, 1.0))
            result = np.where(found, k * longest, result)
            pending &= ~found
        if not np.all(ok) or np.any(pending):
            return None
        return result

    @property
    def harmonics(self) -> int | None:
        """Exact for a :class:`SteadyTurn` base, else None.

        With period P (:attr:`period_s`) and ``n_k = P / T_k``: on a turn ``c(t)`` is linear
        and the velocity ``R(c(t)) (v + u(t))`` has ``1 + max n_k`` harmonics; on a straight
        course ``max n_k``. The largest over the batch.
        """
        active = self._moving
        if not active:
            return self.base.harmonics
        period = self.period_s
        if period is None or not isinstance(self.base, SteadyTurn):
            return None
        turning = np.broadcast_to(self.base.turn_rate_rad_s != 0, self._shape)
        most = np.where(turning, 1, 0)
        for osc, mask in active:
            n = np.round(period / np.broadcast_to(np.asarray(osc.period_s), self._shape))
            most = np.maximum(most, np.where(mask, n + turning, 0))
        return int(np.max(most))

    def speed_maxima(self, samples: int = 512) -> tuple[NDArray, NDArray]:
        """Sampled over one period, or the legs' duration (else 64 longest oscillation periods)
        when the history does not repeat, with at least 64 samples per shortest oscillation
        period; the base's own when no oscillation moves the point."""
        active = self._moving
        if not active:
            return self.base.speed_maxima(samples)
        shortest = float(min(np.min(np.asarray(o.period_s)) for o, _ in active))
        longest = float(max(np.max(np.asarray(o.period_s)) for o, _ in active))
        # no period (or inf where a point has no oscillation): the legs, else many oscillations
        span = float(getattr(self.base, "duration_s", 0.0) or _MAX_MULTIPLE * longest)
        period = self.period_s
        period = np.broadcast_to(np.asarray(span if period is None else period), self._shape)
        period = np.where(np.isfinite(period), period, span)
        n = max(
            int(samples), math.ceil(_SAMPLES_PER_OSCILLATION * float(np.max(period)) / shortest)
        )
        t = np.linspace(0.0, 1.0, n + 1)[:-1].reshape((-1,) + (1,) * period.ndim) * period
        v_n, v_e = self.velocity(t)
        east = self.earth.equatorial_speed_m_s * np.cos(self.latitude0_rad) + v_e
        return np.max(np.hypot(v_n, v_e), axis=0), np.max(np.hypot(east, v_n), axis=0)


#: Repeated legs are integrated piece by piece between their corners up to this many pieces.
MAX_CORNERS = 5000


def leg_corners(maneuver: Maneuver, duration_s: float) -> NDArray:
    """Times in (0, duration_s) where the accelerations may jump: the starts of the legs.

    A wrapper with a ``base`` manoeuvre (rolling on top of a voyage) has its base's corners;
    a steady turn none (its motion is analytic); repeated legs none beyond
    :data:`MAX_CORNERS` pieces. Integrators restart at the corners.
    """
    base = getattr(maneuver, "base", None)
    if isinstance(base, Maneuver):
        return leg_corners(base, duration_s)
    if not isinstance(maneuver, LegSequence):
        return np.empty(0)
    ends = np.cumsum([leg.duration_s for leg in maneuver.legs])
    cycle = float(ends[-1])
    starts = np.concatenate([[0.0], ends])
    if maneuver.repeat:
        cycles = math.ceil(duration_s / cycle)
        if cycles * len(maneuver.legs) > MAX_CORNERS:
            return np.empty(0)
        starts = (np.arange(cycles)[:, None] * cycle + starts[None, :-1]).ravel()
    return np.unique(starts[(starts > 0) & (starts < duration_s)])


def shortest_oscillation_s(maneuver: Maneuver) -> float:
    """The shortest rolling or pitching period of ``maneuver`` (s), ``inf`` without them."""
    if not isinstance(maneuver, ShipOscillation):
        return math.inf
    periods = [np.min(o.period_s) for o in (maneuver.rolling, maneuver.pitching) if o is not None]
    return float(min(periods)) if periods else math.inf
