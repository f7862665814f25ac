"""The contract between a gyrocompass model and what judges its heading: error theory, settling
rules and the type-test bench.

A heading model simulates the compass along a ship's motion and returns its heading error,
``compass heading - true heading`` (rad, positive clockwise seen from above, i.e. the
compass reads a course too far to starboard), sampled on a regular grid. Everything that
judges a compass (:mod:`gyrodyn.standards`, :mod:`gyrodyn.analysis.compass_errors`) uses only
this contract, so that a new compass model is judged by adding a model, not by editing them.

Contract of a :class:`HeadingModel`:

1. ``name`` is the model's CLI name (``gyrodyn models``), ``title`` a one-line description.
2. ``simulate_heading(maneuver, duration_s=..., initial_error_rad=..., sample_s=...)``
   integrates the model from its settled state on the initial course and speed, displaced by
   ``initial_error_rad`` in azimuth, along ``maneuver`` (a
   :class:`gyrodyn.scenarios.ship.Maneuver`, e.g. a scenario file's ``maneuver``, which
   includes its rolling and pitching, :class:`gyrodyn.scenarios.ship.ShipOscillation`) for
   ``duration_s`` and returns a :class:`HeadingRun`; bad input raises
   :class:`gyrodyn.errors.InputError` naming the quantity (never a NaN history).
3. ``settle_point_rad(latitude_rad, speed_m_s, course_rad)`` is the model's own steady
   heading error on a straight course at constant speed (the closed form the model's theory
   gives, e.g. the speed error plus a damping error), for comparison with the simulation.
4. The operating point of the error theory is :data:`OPERATING_POINT` (latitude, speed,
   course) for every model, checked by :func:`check_operating_point`.
5. ``space`` is the model's :class:`gyrodyn.parameters.ParameterSpace`; ``from_point(**p)``
   builds the model from a point of it (SI values), ``default()`` at the space's defaults.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, KNOT_M_S, Earth
from gyrodyn.errors import InputError, NumericalError
from gyrodyn.parameters import Parameter, ParameterSpace, degrees
from gyrodyn.scenarios.space import MAX_SPEED_M_S

__all__ = [
    "LATITUDE_REASON",
    "MAX_LATITUDE_RAD",
    "OPERATING_POINT",
    "HeadingModel",
    "HeadingRun",
    "check_latitude",
    "check_operating_point",
    "integrate_affine",
    "integrate_along",
]

#: Largest step against the shortest rolling or pitching period of a heading simulation.
STEPS_PER_OSCILLATION = 8


@dataclass(frozen=True)
class HeadingRun:
    """A simulated heading-error history.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Regular time grid (s), from 0.
    heading_error_rad : ndarray, shape (n,)
        Compass heading minus true heading (rad).
    true_heading_rad : ndarray, shape (n,)
        The ship's course over the grid (rad, from North towards East, in [0, 2 pi)).
    speed_m_s, latitude_rad : ndarray, shape (n,)
        The ship's speed and latitude over the grid.
    model : str
        The model's name.
    description : str
        What was simulated (the compass and the motion), for reports.
    extra : dict
        Further histories a model offers (name -> (unit, ndarray of shape (n,))), e.g. the
        tilt of the sensitive element.
    """

    t_s: NDArray
    heading_error_rad: NDArray
    true_heading_rad: NDArray
    speed_m_s: NDArray
    latitude_rad: NDArray
    model: str
    description: str = ""
    extra: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = np.shape(self.t_s)
        for name in ("heading_error_rad", "true_heading_rad", "speed_m_s", "latitude_rad"):
            if np.shape(getattr(self, name)) != n:
                raise ValueError(f"{name} has shape {np.shape(getattr(self, name))}, t_s {n}")


@runtime_checkable
class HeadingModel(Protocol):
    """A gyrocompass model that can be judged (see the module docstring's contract)."""

    name: str
    title: str

    def simulate_heading(
        self,
        maneuver,
        *,
        duration_s: float,
        initial_error_rad: float = 0.0,
        sample_s: float = 60.0,
    ) -> HeadingRun: ...

    def settle_point_rad(
        self, latitude_rad: float, speed_m_s: float, course_rad: float
    ) -> float: ...


def integrate_along(rhs, y0, maneuver, t_out, *, rtol: float, atol: float, what: str) -> NDArray:
    """A compass's state along ``maneuver`` on the grid ``t_out``, piece by piece.

    ``scipy.integrate.solve_ivp`` (DOP853, dense output) restarts at every corner of the legs
    (:func:`gyrodyn.scenarios.ship.leg_corners`: the accelerations jump there) and, with
    rolling or pitching, steps at most 1/:data:`STEPS_PER_OSCILLATION` of the shortest period.

    Parameters
    ----------
    rhs : callable
        ``(t, y) -> y'``.
    y0 : array_like, shape (m,)
        The state at ``t_out[0] = 0``.
    maneuver : Maneuver
    t_out : ndarray, shape (n,)
        Increasing output times (s), from 0.
    rtol, atol : float
        The integrator's tolerances.
    what : str
        The compass, for the message of a failed integration.

    Returns
    -------
    ndarray, shape (n, m)

    Raises
    ------
    NumericalError
        If the integrator fails.
    """
    from scipy.integrate import solve_ivp

    from gyrodyn.scenarios.ship import leg_corners, shortest_oscillation_s

    y = np.asarray(y0, dtype=float)
    end = float(t_out[-1])
    max_step = shortest_oscillation_s(maneuver) / STEPS_PER_OSCILLATION
    edges = np.concatenate([[0.0], leg_corners(maneuver, end), [end]])
    out = np.empty((np.size(t_out), y.size))
    out[0] = y
    for a, b in itertools.pairwise(edges):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                        max_step=max_step)  # fmt: skip
        if sol.status < 0 or not np.all(np.isfinite(sol.y[:, -1])):
            raise NumericalError(
                f"the integration of the {what} failed at t = {float(sol.t[-1]):.6g} s: "
                f"{sol.message}",
                "Try a looser rtol, or a shorter run",
            )
        inside = (t_out > a) & (t_out <= b)
        if np.any(inside):
            out[inside] = sol.sol(t_out[inside]).T
        y = sol.y[:, -1]
        out[t_out == b] = y  # a grid point on a corner: the piece's own end
    return out


#: Highest latitude of the heading models (rad), 80 deg: the high latitude of Koshlyakov 1959.
MAX_LATITUDE_RAD = degrees(80.0)

LATITUDE_REASON = (
    "The directive force H Omega cos(phi) vanishes at the pole and the errors grow as "
    "sec(phi) and tan(phi): the model is kept to the high latitude of Koshlyakov 1959 "
    "(sect. 4, 80 deg); IMO A.424(XI) 4.1 asks a gyrocompass to settle up to 70 deg"
)


#: The ship's operating point of the error theory (latitude, speed, course); the joint limit
#: on speed and course is :func:`check_operating_point`.
OPERATING_POINT = ParameterSpace(
    (
        Parameter(
            "latitude", "angle", "deg", degrees(45.0), "latitude", "the 45 deg of the "
            "classical speed-error example (20 kn due North: 1.794 deg)",
            upper=MAX_LATITUDE_RAD, magnitude=True, reason=LATITUDE_REASON,
        ),
        Parameter(
            "speed", "speed", "kn", 20 * KNOT_M_S, "ship speed", "the classical example",
            lower=0.0, reason="A speed is a magnitude; the course gives the direction",
            scope_upper=MAX_SPEED_M_S,
            scope_reason="Ships make under 100 kn; 2000 kn is twice the Earth's surface speed",
        ),
        Parameter(
            "course", "angle", "deg", 0.0, "course (0 North, 90 deg East)",
            "the classical example", reason="Any finite angle (0 North, 90 deg East)",
            scope_lower=-2 * math.pi, scope_upper=2 * math.pi,
            scope_reason="A course is an angle modulo 360 deg: give it within one turn",
        ),
    )
)  # fmt: skip


def check_latitude(latitude_rad: ArrayLike, parameter: str = "latitude") -> None:
    """Raise :class:`InputError` where ``|latitude| > 80 deg`` (or not finite).

    Parameters
    ----------
    latitude_rad : array_like
        Latitudes (rad).
    parameter : str
        The name in the message.
    """
    phi = np.asarray(latitude_rad, dtype=float)
    bad = ~np.isfinite(phi) | (np.abs(phi) > MAX_LATITUDE_RAD)
    if np.any(bad):
        worst = phi[bad].ravel()
        shown = worst[np.argmax(np.where(np.isfinite(worst), np.abs(worst), np.inf))]
        raise InputError(
            parameter,
            f"{math.degrees(float(shown)):.6g} deg is too close to the pole"
            if np.isfinite(shown)
            else f"{shown} is not a finite latitude",
            "-80 deg <= latitude <= 80 deg",
            "The compass loses its directive force H Omega cos(phi) as cos(phi) -> 0 (at "
            "80 deg 17 % of the equator's); its errors grow as sec(phi) and tan(phi)",
        )


def check_operating_point(
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike,
    course_rad: ArrayLike,
    earth: Earth = EARTH,
    parameter: str = "speed",
) -> None:
    """Raise :class:`InputError` for a latitude beyond 80 deg or a ship too fast for the
    compass: ``|V cos K| >= R Omega cos(phi)``, or running West as fast as the Earth's
    surface turns East (``R Omega cos(phi) + V sin K <= 0``: no North-seeking equilibrium).

    Parameters
    ----------
    latitude_rad, speed_m_s, course_rad : array_like
        The ship's latitude (rad), speed (m/s, >= 0) and course (rad), broadcast together.
    earth : Earth
    parameter : str
        The name in the speed message.
    """
    check_latitude(latitude_rad)
    v = np.asarray(speed_m_s, dtype=float)
    if np.any(~np.isfinite(v) | (v < 0)):
        raise InputError(parameter, f"got {float(np.min(v)):.6g} m/s", "a finite speed >= 0")
    north = np.abs(v * np.cos(course_rad))
    surface = earth.equatorial_speed_m_s * np.cos(latitude_rad)
    too_fast = north >= surface
    if np.any(too_fast):
        k = np.unravel_index(np.argmax(np.where(too_fast, north / surface, 0)), too_fast.shape)
        vn, rs = (
            float(np.broadcast_to(north, too_fast.shape)[k]),
            float(np.broadcast_to(surface, too_fast.shape)[k]),
        )
        raise InputError(
            parameter,
            f"|V cos K| = {vn / KNOT_M_S:.6g} kn reaches the Earth's surface speed "
            f"R Omega cos(phi) = {rs / KNOT_M_S:.6g} kn",
            "|V cos K| < R Omega cos(phi)",
            "The speed error arcsin(V cos K/(R Omega cos phi)) has no value there and the "
            "exact one reaches 45 deg: the compass shows no meridian. Reduce the speed",
        )
    west = surface + v * np.sin(course_rad) <= 0
    if np.any(west):
        raise InputError(
            parameter,
            "the ship runs West at the Earth's surface speed R Omega cos(phi) or faster",
            "R Omega cos(phi) + V sin K > 0",
            "The horizontal rate that the compass seeks then points South or vanishes: the "
            "compass has no North-seeking equilibrium. Reduce the speed",
        )


# --- linear equations under rolling: DOP853 in fixed steps, batched over the steps -----------

#: Steps of one chunk of the batched integration (its arrays then take some 10 MB).
_CHUNK_STEPS = 2048
#: Most steps between two nodes of the step grid: longer output intervals are split, so that a
#: chunk holds whole intervals.
_MAX_INTERVAL_STEPS = 256
#: Times an interval whose steps fail the error test is halved before the run gives up.
_MAX_REFINEMENTS = 8


def _dop853_tableau():
    """The coefficients of ``solve_ivp``'s DOP853 (Hairer, Norsett & Wanner), those of the
    adaptive integration this replaces under rolling: A, B, C of the 12 stages, E3, E5."""
    from scipy.integrate._ivp import dop853_coefficients as dop

    n = dop.N_STAGES
    return dop.A[:n, :n], dop.B, dop.C[:n], dop.E3, dop.E5


def _step_grid(nodes: NDArray, counts: NDArray) -> tuple[NDArray, NDArray]:
    """Start and end of the steps that split each interval of ``nodes`` into ``counts`` equal
    ones; an interval's last step ends exactly on its node."""
    k = np.repeat(np.arange(counts.size), counts)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    j = np.arange(k.size) - first[k]
    width = (nodes[1:] - nodes[:-1])[k] / counts[k]
    t0 = nodes[k] + j * width
    t1 = np.where(j + 1 == counts[k], nodes[k + 1], nodes[k] + (j + 1) * width)
    return t0, t1


def _step_matrices(matrix, forcing, t0: NDArray, t1: NDArray, m: int):
    """The DOP853 step of ``x' = A(t) x + b(t)`` as matrices of the augmented state ``(x, 1)``.

    For a linear system a step is linear in its start: ``y1 = M y0``, and the two error
    estimates of the method are ``E5 y0`` and ``E3 y0``. Returns M, shape (n, m+1, m+1), and
    E5, E3, shape (n, m, m+1), for the steps ``[t0, t1]``. The stages at a step's end take
    the time one rounding below it, so that at a corner of the legs (where the accelerations
    jump) the step sees only its own leg.
    """
    a_rk, b_rk, c_rk, e3, e5 = _dop853_tableau()
    stages = c_rk.size
    n, k = t0.size, m + 1
    h = t1 - t0
    end = np.nextafter(t1, t0)
    times = np.minimum(t0[:, None] + c_rk[None, :] * h[:, None], end[:, None])
    times = np.concatenate([times, end[:, None]], axis=1)  # the last: f at the end, for E3, E5
    flat = times.ravel()
    aug = np.zeros((flat.size, k, k))
    aug[:, :m, :m] = matrix(flat)
    aug[:, :m, m] = forcing(flat)
    aug = aug.reshape(n, stages + 1, k, k)
    eye = np.eye(k)
    hs = h[:, None, None]
    K = np.empty((stages + 1, n, k, k))
    for s in range(stages):
        Y = eye + hs * np.tensordot(a_rk[s, :s], K[:s], axes=(0, 0)) if s else eye
        K[s] = aug[:, s] @ Y
    M = eye + hs * np.tensordot(b_rk, K[:stages], axes=(0, 0))
    K[stages] = aug[:, stages] @ M
    E5 = np.tensordot(e5, K, axes=(0, 0))[:, :m]
    E3 = np.tensordot(e3, K, axes=(0, 0))[:, :m]
    return M, E5, E3


def integrate_affine(matrix, forcing, x0, t_out, corners, max_step, *, rtol, atol, what):
    """``x' = A(t) x + b(t)`` on the grid ``t_out``: DOP853 in fixed steps, batched.

    Under rolling and pitching the adaptive integration steps at its cap (1/8 of the
    shortest period) throughout, its error estimate far below the tolerance: its cost is that
    of evaluating A(t) and b(t) from Python, one call per stage. Here the steps are fixed in
    advance: every output interval, split at the corners of the legs, in equal steps of at
    most ``max_step``; A(t) and b(t) are evaluated for all stages of a chunk of steps at once,
    each step becomes a matrix of the augmented state (the system being linear), and the
    state is carried across the matrices. The method, the cap and the error test are those of
    ``solve_ivp``'s DOP853: its error norm, with the same ``rtol`` and ``atol``, below 1 on
    every step; an interval with a step that fails it is halved and its chunk redone.

    Parameters
    ----------
    matrix, forcing : callable
        ``t -> A(t)``, shape (..., m, m), and ``t -> b(t)``, shape (..., m), for an array t.
    x0 : ndarray, shape (m,)
    t_out : ndarray, shape (n,)
        Increasing output times (s), from 0.
    corners : ndarray
        Times where the coefficients may jump (steps end there).
    max_step : float
        Largest step (s).
    rtol, atol : float
        Tolerances of the error test.
    what : str
        The compass, for the message of a failed integration.

    Returns
    -------
    ndarray, shape (n, m)

    Raises
    ------
    NumericalError
        A state that is not finite, or steps that still fail the error test after
        :data:`_MAX_REFINEMENTS` halvings.
    """
    m = x0.size
    end = float(t_out[-1])
    nodes = np.union1d(t_out, corners[(corners > 0) & (corners < end)])
    pieces = np.ceil(np.diff(nodes) / (_MAX_INTERVAL_STEPS * max_step) * (1.0 - 1e-12))
    nodes = np.append(_step_grid(nodes, np.maximum(pieces, 1.0).astype(int))[0], end)
    counts = np.maximum(np.ceil(np.diff(nodes) / max_step * (1.0 - 1e-12)), 1.0).astype(int)
    depth = np.zeros(counts.size, dtype=int)
    states = [np.append(np.asarray(x0, dtype=float), 1.0)]  # at the nodes done so far
    i = 0  # the first interval of the chunk
    while i < counts.size:
        j = i + max(1, int(np.searchsorted(np.cumsum(counts[i:]), _CHUNK_STEPS, side="right")))
        t0, t1 = _step_grid(nodes[i : j + 1], counts[i:j])
        M, E5, E3 = _step_matrices(matrix, forcing, t0, t1, m)
        y = np.empty((t0.size + 1, m + 1))
        y[0] = state = states[i]
        for k in range(t0.size):
            state = M[k] @ state
            y[k + 1] = state
        if not np.all(np.isfinite(y)):
            bad = int(np.argmin(np.all(np.isfinite(y), axis=1)))
            raise NumericalError(
                f"the integration of the {what} failed at t = {t0[bad - 1]:.6g} s: the state "
                "is not finite", "Try a shorter run",
            )  # fmt: skip
        # the error norm of solve_ivp's DOP853, step by step
        scale = atol + rtol * np.maximum(np.abs(y[:-1, :m]), np.abs(y[1:, :m]))
        with np.errstate(over="ignore", invalid="ignore"):
            err5 = np.einsum("kij,kj->ki", E5, y[:-1]) / scale
            err3 = np.einsum("kij,kj->ki", E3, y[:-1]) / scale
            n5, n3 = np.sum(err5**2, axis=1), np.sum(err3**2, axis=1)
            denom = np.sqrt((n5 + 0.01 * n3) * m)
            norm = (t1 - t0) * n5 / np.where(denom > 0, denom, 1.0)
        failed = ~(norm < 1.0)  # an overflowing estimate (NaN) fails too
        ends = np.cumsum(counts[i:j])
        if np.any(failed):
            bad = i + np.unique(np.searchsorted(ends, np.flatnonzero(failed), side="right"))
            if np.any(depth[bad] >= _MAX_REFINEMENTS):
                raise NumericalError(
                    f"the integration of the {what} did not meet rtol = {rtol:.3g}, atol = "
                    f"{atol:.3g} near t = {float(nodes[bad[0]]):.6g} s with steps of "
                    f"{max_step / 2**_MAX_REFINEMENTS:.3g} s",
                    "Try a looser rtol, or a shorter run",
                )  # fmt: skip
            # each half keeps the interval's count of steps: the steps are halved
            depth[bad] += 1
            nodes = np.insert(nodes, bad + 1, 0.5 * (nodes[bad] + nodes[bad + 1]))
            counts = np.insert(counts, bad + 1, counts[bad])
            depth = np.insert(depth, bad + 1, depth[bad])
            continue
        states.extend(y[ends])
        i = j
    return np.asarray(states)[np.searchsorted(nodes, t_out), :m]
