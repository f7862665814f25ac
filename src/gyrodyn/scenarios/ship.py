"""Ship manoeuvres: the velocity history of the gyrocompass's suspension point.

Courses are navigational: measured from North towards East (rad), so that
``v_N = v cos(course)``, ``v_E = v sin(course)``. A turn to port (anticlockwise seen from
above) decreases the course. Koshlyakov's circulations (1959, eqs. (3.1) and sect. 4) are
turns to port started East (course 90 deg) and North (course 0).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError

__all__ = ["Leg", "LegSequence", "Maneuver", "SteadyTurn"]

_TAYLOR_LIMIT = 1e-3  # |turn angle| below which the latitude integral uses its series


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

    def _state(self, t):
        tab = self._table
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
        v_n, v_e, a_n, a_e, north = _leg_state(tau, v0, c0, acc, rate)
        cycle_north = tab["final"][2] if self.repeat else 0.0
        return v_n, v_e, a_n, a_e, n0 + north + cycles * cycle_north
