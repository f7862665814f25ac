"""Simulation of the two-rotor gyrocompass along a voyage (Koshlyakov 1959).

:func:`simulate_two_rotor` integrates the perturbed motion ``x' = A(t) x`` of any form
along any manoeuvre, piece by piece between the legs' corners, into a
:class:`TwoRotorTrajectory` (histories, energy-norm amplification, xarray export, plot).
"""

from __future__ import annotations

import enum
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.errors import InputError
from gyrodyn.fields import Quantity, to_dataset
from gyrodyn.models.two_rotor_gyrocompass.coefficients import _check_form, _coefficients
from gyrodyn.models.two_rotor_gyrocompass.compass import Form, TwoRotorGyrocompass
from gyrodyn.models.two_rotor_gyrocompass.equations import energy_weights
from gyrodyn.scenarios.ship import Maneuver, leg_corners

__all__ = ["DEVIATION_NAMES", "TwoRotorStatus", "TwoRotorTrajectory", "simulate_two_rotor"]

#: Names of the perturbed-motion coordinates of Koshlyakov 1959, sect. 1.
DEVIATION_NAMES = ("alpha", "beta", "gamma", "delta")
DEVIATION_LONG_NAMES = (
    "azimuth deviation of the gyrosphere",
    "elevation of the gyrosphere's North end above the tangent plane",
    "rotation of the gyrosphere about the North-South line",
    "deviation of the rotors' angle eps from its equilibrium eps0 (1.1)",
)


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
        return to_dataset(self, _TRAJECTORY_QUANTITIES, coords=_TIME, attrs=attrs)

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


_X_LONG_NAMES = (
    "x1 = V alpha / (R u cos phi0), scaled azimuth deviation (2.1)",
    "x2 = beta (2.1)",
    "x3 = gamma (2.1)",
    "x4 = sin(eps0) delta / sin(phi0), scaled rotor deviation (2.1)",
)
#: The exported quantities of :meth:`TwoRotorTrajectory.to_xarray`, declared once (dim t).
_TRAJECTORY_QUANTITIES = (
    *(
        Quantity(name, "deg", long, ("t",), lambda r, k=k: np.degrees(r.angles_rad)[:, k])
        for k, (name, long) in enumerate(zip(DEVIATION_NAMES, DEVIATION_LONG_NAMES, strict=True))
    ),
    *(
        Quantity(f"x{k + 1}", "rad", long, ("t",), lambda r, k=k: r.state[:, k])
        for k, long in enumerate(_X_LONG_NAMES)
    ),
    Quantity("speed", "m/s", "speed of the suspension point over the ground", ("t",),
             lambda r: r.speed_m_s),
    Quantity("course", "deg", "ship's course, from North towards East", ("t",),
             lambda r: np.degrees(r.course_rad)),
    Quantity("latitude", "deg", "ship's latitude", ("t",), lambda r: np.degrees(r.latitude_rad)),
    Quantity("V", "m/s", "absolute speed of the suspension point (1.1)", ("t",),
             lambda r: r.absolute_speed_m_s),
    Quantity("Omega", "rad/s", "rate of the Darboux trihedron (1.3)", ("t",),
             lambda r: r.Omega_rad_s),
    Quantity("p2", "s^-2", "p^2 = Pl s / (2B sin eps0)^2 (2.4)", ("t",), lambda r: r.p2_per_s2),
    Quantity("energy_norm", "s^-1/2", "weighted energy norm ||W x|| of the state", ("t",),
             lambda r: r.energy_norm),
    Quantity("amplification", "1", "energy-norm amplification ||W x(t)|| / ||W x(0)||", ("t",),
             lambda r: r.amplification),
)  # fmt: skip
_TIME = (Quantity("t", "s", "time", ("t",), lambda r: r.t_s),)


def check_scaled_latitude(maneuver: Maneuver) -> float:
    """The initial latitude (rad) of an unbatched manoeuvre, refused at the equator and the
    poles, where the scaling (2.1) of the state is singular or meaningless."""
    phi0 = float(maneuver.latitude0_rad)
    if not (0 < abs(phi0) < math.pi / 2):
        raise InputError(
            "latitude",
            f"got {math.degrees(phi0):.6g} deg",
            "0 < |latitude| < 90 deg",
            "The state is scaled by (2.1) at the initial latitude, singular at the equator "
            "and meaningless at the pole",
        )
    return phi0


def check_along(coef, t_out: NDArray, latitude_rad: NDArray | None = None) -> None:
    """What a simulation checks on its output grid, as :class:`InputError`: the rotors'
    equilibrium angle of (1.1) exists (``sin^2 eps0 > 0``) and, where the latitude is tracked
    (``latitude_rad`` given), the ship stays off the pole."""
    if latitude_rad is not None and np.any(np.abs(latitude_rad) >= math.pi / 2):
        k = int(np.argmax(np.abs(latitude_rad) >= math.pi / 2))
        raise InputError(
            "voyage",
            f"the ship reaches the pole at t = {t_out[k]:.6g} s",
            "|latitude| < 90 deg throughout",
            "Shorten the run, or leave track_latitude off",
        )
    sin2 = np.broadcast_to(np.asarray(coef.sin2_eps0(t_out), dtype=float), np.shape(t_out))
    if np.any(~np.isfinite(sin2) | (sin2 <= 0)):
        k = int(np.argmax(~np.isfinite(sin2) | (sin2 <= 0)))
        raise InputError(
            "ship speed",
            f"at t = {t_out[k]:.6g} s cos(eps0) = Pl V/(2Bg) of (1.1) reaches 1: the rotors "
            "cannot settle, the compass has no equilibrium",
            "an absolute speed V below the compass's limit throughout",
            "Reduce the ship speed, or increase 2B / decrease Pl",
        )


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
        (1.2), (2.3) or (4.5); see the package docstring.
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
    phi0 = check_scaled_latitude(maneuver)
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
    check_along(coef, t_out, lat_out if track_latitude and form == "full" else None)

    x0 = angles0 * coef.state_scaling(0.0)
    if atol is None:
        atol = 1e-3 * rtol * float(np.max(np.abs(x0)))
    last_report = [-math.inf]

    def rhs(t, x):
        if progress is not None and t - last_report[0] > 2e-3 * duration_s:
            last_report[0] = t
            progress(t)
        return coef.matrix(t) @ x

    edges = np.concatenate([[0.0], leg_corners(maneuver, duration_s), [duration_s]])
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
