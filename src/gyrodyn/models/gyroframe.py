"""Gyroframe / gyro-horizon-compass on a moving base (Merkin 1961; Ishlinsky 1956).

The numeric model evaluates code generated from the symbolic derivation in
:mod:`gyrodyn.models.gyroframe_derivation` (module ``_generated/gyroframe.py``); nothing of
the equations is written here. State ``(alpha, beta, gamma, eps)`` in rad: the frame's
azimuth, its two tilts (table (4.7)), and the gyros' angle from the frame's y axis (Fig. 2).
Inputs along a voyage: the absolute speed v (m/s) of the suspension point, its rate dv/dt and
the trihedron's rate omega (rad/s) about the vertical (eqs. (4.3), (4.6)).

Everything is batched: parameters and states broadcast over leading axes.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError
from gyrodyn.fields import Quantity, to_dataset
from gyrodyn.models._generated import gyroframe as _gen
from gyrodyn.parameters import Parameter, ParameterSpace
from gyrodyn.scenarios.kinematics import gyroframe_trihedron
from gyrodyn.scenarios.ship import Maneuver

__all__ = [
    "STATE_NAMES",
    "Gyroframe",
    "GyroframeTrajectory",
    "SimulationStatus",
    "TrihedronMotion",
    "simulate_gyroframe",
]

STATE_NAMES = ("alpha", "beta", "gamma", "epsilon")
#: Distance from a singular configuration below which the equations are refused (rad).
SINGULAR_TOLERANCE = 1e-6
#: A simulation stops when |cos(beta)|, |sin(eps)| or |cos(eps)| falls below this.
EVENT_DISTANCE = 1e-3

_ILLUSTRATIVE = "the reproduction of Merkin 1961 (illustrative frame)"
_FRAMES = (
    "Within four orders of magnitude of the illustrative frame (H = 10 N m s, m = 10 kg, "
    "l = 3.75 mm): the span of real gyroframes"
)

#: The frame's own parameters, declared once: their ranges check every :class:`Gyroframe`,
#: and the periodic model's space (``gyroframe_circulation``) lists them.
FRAME_PARAMETERS = (
    Parameter(
        "H", "angular_momentum", "N*m*s", 10.0, "spin angular momentum of each gyro",
        _ILLUSTRATIVE, lower=0.0, lower_open=True, symbol="H", reason="The gyros spin",
        scope_lower=1e-3, scope_upper=1e5, scope_reason=_FRAMES,
    ),
    Parameter(
        "mass", "mass", "kg", 10.0, "mass of the frame", _ILLUSTRATIVE, lower=0.0,
        lower_open=True, symbol="m", reason="A mass is positive",
        scope_lower=1e-3, scope_upper=1e5, scope_reason=_FRAMES,
    ),
    Parameter(
        "arm", "length", "mm", 3.75e-3, "centre of mass below the suspension point",
        _ILLUSTRATIVE, lower=0.0, lower_open=True, symbol="l",
        reason="The frame is pendulous: the design law (5.1) divides by m l",
        scope_lower=1e-6, scope_upper=10.0, scope_reason=_FRAMES,
    ),
)  # fmt: skip

_QUARTER = math.pi / 2
_TURN = math.pi
#: The options of a run (``simulate gyroframe``): the initial offsets from the design motion
#: and the damping of sect. 7, each with its range and reason.
RUN_PARAMETERS = ParameterSpace(
    (
        Parameter(
            "alpha0", "angle", "deg", 0.0, "initial azimuth offset alpha", magnitude=True,
            upper=_TURN, reason="An azimuth within half a turn either way",
        ),
        Parameter(
            "beta0", "angle", "deg", 0.0, "initial tilt beta", magnitude=True, upper=_QUARTER,
            upper_open=True,
            reason="At |beta| = 90 deg the frame is in gimbal lock: the precession equations "
            "(4.17) are singular",
        ),
        Parameter(
            "gamma0", "angle", "deg", 0.0, "initial tilt gamma", magnitude=True, upper=_TURN,
            reason="A rotation within half a turn either way",
        ),
        Parameter(
            "delta0", "angle", "deg", 0.0, "initial offset eps - eps0", magnitude=True,
            upper=_QUARTER, upper_open=True,
            reason="eps stays between 0 and 90 deg, where the gyro axes are neither opposed "
            "nor aligned",
        ),
        Parameter(
            "damping", "angular_momentum", "N*m*s", 0.0,
            "damping torque per angular rate (sect. 7)", lower=0.0,
            reason="Damping dissipates: a non-negative coefficient", scope_upper=1e5,
            scope_reason="At most the largest gyro's angular momentum per rad/s: beyond it "
            "the frame is clamped, not damped",
        ),
    )
)  # fmt: skip


@dataclass(frozen=True)
class Gyroframe:
    """Two-gyro frame of Merkin 1961, Fig. 2, with the spring law (5.1).

    Parameters
    ----------
    H_N_m_s : float
        Spin angular momentum of each gyro, H1 = H2 = H (N m s).
    mass_kg : float
        Mass m of the frame with everything it carries (kg).
    arm_m : float
        Distance l of the centre of mass below the suspension point (m).
    spring_scale : float
        kappa: the spring torque is kappa times the design law (5.1); 1 is the design.
    damping_N_m_s : tuple of 4 floats
        Dissipation coefficients (a, b, c, d) of sect. 7 on alpha', beta', gamma', eps'.
    earth : Earth
        The attraction on the frame is ``F = m GM / R^2``.

    Notes
    -----
    The defaults describe an illustrative instrument (the paper gives no numbers): with
    H = 10 N m s, m = 10 kg, l = 3.75 mm the frame settles (2H cos(eps0) = m l v, (6.1)) for
    absolute speeds below 2H/(m l) = 533 m/s, i.e. anywhere on the Earth at ship speeds.
    """

    H_N_m_s: float = FRAME_PARAMETERS[0].default
    mass_kg: float = FRAME_PARAMETERS[1].default
    arm_m: float = FRAME_PARAMETERS[2].default
    spring_scale: float = 1.0
    damping_N_m_s: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    earth: Earth = field(default=EARTH, repr=False)

    def __post_init__(self) -> None:
        for name, p in zip(("H_N_m_s", "mass_kg", "arm_m"), FRAME_PARAMETERS, strict=True):
            value = getattr(self, name)
            if not isinstance(value, int | float):
                raise InputError(p.name, f"got {value!r}", f"a number ({p.allowed})")
            p.check(value)
        kappa = self.spring_scale
        if not (isinstance(kappa, int | float) and math.isfinite(kappa) and kappa > 0):
            raise InputError("spring scale kappa", f"got {kappa!r}", "a finite number > 0")
        d = tuple(float(x) for x in self.damping_N_m_s)
        if len(d) != 4 or not all(math.isfinite(x) and x >= 0 for x in d):
            raise InputError(
                "damping", f"got {self.damping_N_m_s!r}", "four finite numbers >= 0 (N m s)"
            )
        object.__setattr__(self, "damping_N_m_s", d)

    # Parameters ----------------------------------------------------------------------------
    @property
    def attraction_N(self) -> float:
        """F = m GM/R^2 (N), the Earth's attraction on the frame (4.15)."""
        return self.mass_kg * self.earth.attraction_m_s2

    @property
    def max_speed_m_s(self) -> float:
        """2H/(m l) (m/s): above this absolute speed (6.1) has no solution."""
        return 2.0 * self.H_N_m_s / (self.mass_kg * self.arm_m)

    def _params(self) -> tuple[float, ...]:
        return (
            self.H_N_m_s,
            self.mass_kg,
            self.arm_m,
            self.attraction_N,
            self.earth.radius_m,
            self.spring_scale,
        )

    def cos_eps0(self, v_m_s: ArrayLike) -> NDArray:
        """cos(eps0) = m l v / (2H), eq. (6.1)."""
        return self.mass_kg * self.arm_m * np.asarray(v_m_s, dtype=float) / (2.0 * self.H_N_m_s)

    def eps0_rad(self, v_m_s: ArrayLike) -> NDArray:
        """Gyro angle eps0 (rad) of the horizon-compass motion at absolute speed v, (6.1).

        Raises
        ------
        InputError
            If ``m l v >= 2H``: the ship is too fast for the frame to settle.
        """
        c = self.cos_eps0(v_m_s)
        if np.any(~np.isfinite(c)) or np.any(c <= 0.0):
            raise InputError(
                "speed",
                f"absolute speed {float(np.min(np.asarray(v_m_s, dtype=float))):.6g} m/s",
                "an absolute speed > 0 m/s",
                "At v = 0, eps0 = 90 deg: the gyro axes are opposed and (4.17) is singular",
            )
        if np.any(c >= 1.0):
            worst = float(np.max(np.asarray(v_m_s, dtype=float)))
            raise InputError(
                "speed",
                f"cos(eps0) = m l v / (2H) = {float(np.max(c)):.6g} at absolute speed "
                f"{worst:.6g} m/s (the ship is too fast for the frame to settle, eq. (6.1))",
                f"0 < absolute speed < 2H/(m l) = {self.max_speed_m_s:.6g} m/s",
                "Use gyros with a larger H, or a smaller m l",
            )
        return np.arccos(c)

    def spring_torque_N_m(self, eps_rad: ArrayLike) -> NDArray:
        """N(eps) = -kappa (4H^2/(m l R)) cos(eps) sin(eps) (N m), eq. (5.1)."""
        eps = np.asarray(eps_rad, dtype=float)
        H, m, arm, _, R, kappa = self._params()
        return -kappa * 4.0 * H**2 / (m * arm * R) * np.cos(eps) * np.sin(eps)

    def apparent_gravity_m_s2(self, v_m_s: ArrayLike) -> NDArray:
        """(F - m v^2/R)/m (m/s^2): the paper's g in (6.7), exact at speed v."""
        v = np.asarray(v_m_s, dtype=float)
        return self.earth.attraction_m_s2 - v**2 / self.earth.radius_m

    def nu_rad_s(self, v_m_s: ArrayLike) -> NDArray:
        """Schuler frequency nu (rad/s) at which (6.6) changes sign: nu^2 = g_app / R, (6.7)."""
        return np.sqrt(self.apparent_gravity_m_s2(v_m_s) / self.earth.radius_m)

    def stability_margin_N(self, v_m_s: ArrayLike, omega_rad_s: ArrayLike) -> NDArray:
        """Left side of (6.6), ``F - m v^2/R - m R omega^2`` (N); > 0: stable (sect. 6)."""
        v, w = np.asarray(v_m_s, dtype=float), np.asarray(omega_rad_s, dtype=float)
        m, R = self.mass_kg, self.earth.radius_m
        return self.attraction_N - m * v**2 / R - m * R * w**2

    # Equations -----------------------------------------------------------------------------
    def equilibrium(self, v_m_s: ArrayLike) -> NDArray:
        """State (0, 0, 0, eps0(v)) of the horizon-compass motion (sect. 5), shape (..., 4).

        It exists for every v(t), omega(t) with the design spring (5.1) only: with kappa != 1
        the second and fourth equations (4.17) ask for two different eps at omega != 0.
        """
        if self.spring_scale != 1.0:
            raise InputError(
                "spring scale",
                f"kappa = {self.spring_scale:g}: alpha = beta = gamma = 0 is not a motion",
                "kappa = 1 (the design law (5.1)) for equilibria, linearizations, V - V(0)",
                "Simulate the mistuned frame instead",
            )
        eps0 = self.eps0_rad(v_m_s)
        z = np.zeros_like(eps0)
        return np.stack([z, z, z, eps0], axis=-1)

    @staticmethod
    def check_regular(state: ArrayLike, parameter: str = "state") -> None:
        """Refuse configurations where the precession equations are singular.

        ``det M = 16 H^4 sin^2(eps) cos^2(eps) cos^2(beta)`` (undamped): at cos(beta) = 0 the
        frame is in gimbal lock, at sin(eps) = 0 the gyro axes coincide (no moment about the
        casing axes can be balanced), at cos(eps) = 0 they are opposed (no angular momentum
        along y).
        """
        s = np.asarray(state, dtype=float)
        problems = []
        if np.any(np.abs(np.cos(s[..., 1])) < SINGULAR_TOLERANCE):
            problems.append("cos(beta) = 0: gimbal lock of the frame")
        if np.any(np.abs(np.sin(s[..., 3])) < SINGULAR_TOLERANCE):
            problems.append("sin(eps) = 0: the two gyro axes coincide")
        if np.any(np.abs(np.cos(s[..., 3])) < SINGULAR_TOLERANCE):
            problems.append("cos(eps) = 0: the gyro axes are opposed, no angular momentum on y")
        if problems:
            raise InputError(
                parameter,
                "; ".join(problems),
                "|cos(beta)|, |sin(eps)|, |cos(eps)| > 1e-6",
                "The precession equations (4.17) are singular there",
            )

    def matrix(self, state: ArrayLike) -> NDArray:
        """Coefficient matrix M (N m s) of ``M q' = f`` (gyroscopic + damping), (..., 4, 4)."""
        s = np.asarray(state, dtype=float)
        return _gen.matrix(*np.moveaxis(s, -1, 0), *self._params(), *self.damping_N_m_s)

    def forcing(self, state: ArrayLike, v: ArrayLike, v_dot: ArrayLike, omega: ArrayLike):
        """Right-hand side f (N m) of ``M q' = f``, shape (..., 4)."""
        s = np.asarray(state, dtype=float)
        out = _gen.forcing(*np.moveaxis(s, -1, 0), v, v_dot, omega, *self._params())
        return np.stack(out, axis=-1)

    def velocities(
        self, state: ArrayLike, v: ArrayLike, v_dot: ArrayLike, omega: ArrayLike
    ) -> NDArray:
        """Generalized velocities q' (rad/s) from ``M q' = f``, shape (..., 4)."""
        M = self.matrix(state)
        f = self.forcing(state, v, v_dot, omega)
        M, f = np.broadcast_arrays(M, f[..., None])
        return np.linalg.solve(M, f)[..., 0]

    def first_integral_J(self, state: ArrayLike, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """V = Pi - T0 - R0 (J), eqs. (3.2), (6.4); constant when v, omega are (sect. 6)."""
        s = np.asarray(state, dtype=float)
        return _gen.first_integral(*np.moveaxis(s, -1, 0), v, 0.0, omega, *self._params())[0]

    def perturbation_energy_J(self, state: ArrayLike, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """W = V - V(equilibrium) (J), the Lyapunov function (3.3).

        Evaluated without V's constant term -m v^2/2 (which would cost eight digits).
        """
        s = np.asarray(state, dtype=float)
        eq = self.equilibrium(v)
        params = self._params()
        here = _gen.first_integral_reduced(*np.moveaxis(s, -1, 0), v, 0.0, omega, *params)[0]
        there = _gen.first_integral_reduced(*np.moveaxis(eq, -1, 0), v, 0.0, omega, *params)[0]
        return here - there

    def hessian(self, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """Hessian K of V at the equilibrium (J/rad^2), variables (alpha, beta, gamma, eps)."""
        eq = self.equilibrium(v)
        return _gen.first_integral_hessian(*np.moveaxis(eq, -1, 0), v, 0.0, omega, *self._params())

    def quadratic_form(self, v: float, omega: float) -> dict[str, float]:
        """Coefficients of ``W ~ x^T K x / 2`` by monomial, as in (6.5) (J/rad^2).

        Keys ``alpha2``, ``beta2``, ``gamma2``, ``delta2`` for the squares and
        ``alpha_beta``, ``alpha_gamma``, ... for the cross terms that do not vanish
        (relative to the largest coefficient, below 1e-13).
        """
        K = np.asarray(self.hessian(v, omega), dtype=float)
        names = ("alpha", "beta", "gamma", "delta")
        scale = float(np.max(np.abs(K)))
        out = {}
        for i in range(4):
            for j in range(i, 4):
                c = K[i, i] / 2 if i == j else K[i, j]
                if abs(c) > 1e-13 * scale:
                    out[f"{names[i]}2" if i == j else f"{names[i]}_{names[j]}"] = float(c)
        return out

    def linearization(self, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """Matrix A of ``x' = A x`` about the equilibrium, for constant v and omega.

        ``M0 x' = -K x`` with M0 the coefficient matrix at the equilibrium (gyroscopic plus
        damping) and K the Hessian of V: the forcing is ``-grad V`` when v and omega are
        constant (sect. 6). Shape (..., 4, 4).
        """
        M0 = self.matrix(self.equilibrium(v))
        K = self.hessian(v, omega)
        M0, K = np.broadcast_arrays(M0, K)
        return -np.linalg.solve(M0, K)

    def eigenvalues(self, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """Eigenvalues (1/s) of :meth:`linearization`, sorted by real part, shape (..., 4)."""
        lam = np.linalg.eigvals(self.linearization(v, omega))
        order = np.lexsort((lam.imag, lam.real), axis=-1)
        return np.take_along_axis(lam, order, axis=-1)

    def characteristic_roots_sq(self, v: ArrayLike, omega: ArrayLike) -> NDArray:
        """The two roots s = lambda^2 of the undamped characteristic equation (1/s^2).

        Derived here from det(lambda M0 + K) = 0 with (6.1) (the paper stops at Lyapunov's
        function): with mu = v/R and nu from :meth:`nu_rad_s`,

        ``s^2 + (2 nu^2 + 2 omega^2 + mu^2) s + (nu^2 - omega^2)(nu^2 - omega^2 + mu^2) = 0``.

        For mu -> 0 the roots are ``-(nu -+ omega)^2``: the frame swings at nu + omega and
        nu - omega. Both roots are negative (neutral stability) for omega^2 < nu^2 and for
        omega^2 > nu^2 + mu^2 (gyroscopic stabilization, which any damping destroys, sect. 7);
        in between one root is positive. Shape (..., 2), ascending.
        """
        v = np.asarray(v, dtype=float)
        w2 = np.asarray(omega, dtype=float) ** 2
        nu2 = self.nu_rad_s(v) ** 2
        mu2 = (v / self.earth.radius_m) ** 2
        b = 2 * nu2 + 2 * w2 + mu2
        disc = 16 * nu2 * w2 + 8 * mu2 * w2 + mu2**2  # b^2 - 4c, >= 0
        root = np.sqrt(disc)
        # the smaller-magnitude root from the product, to keep its digits
        big = -(b + root) / 2
        small = (nu2 - w2) * (nu2 - w2 + mu2) / big
        return np.stack([big, small], axis=-1)

    def with_damping(self, damping_N_m_s: ArrayLike) -> Gyroframe:
        """The same frame with dissipation (a, b, c, d) (N m s), sect. 7."""
        d = np.broadcast_to(np.asarray(damping_N_m_s, dtype=float), (4,))
        return Gyroframe(
            self.H_N_m_s, self.mass_kg, self.arm_m, self.spring_scale, tuple(d), self.earth
        )


@dataclass(frozen=True)
class TrihedronMotion:
    """What the gyroframe needs of the voyage: v(t), dv/dt(t) and omega(t).

    ``motion(t)`` returns ``(v_m_s, v_dot_m_s2, omega_rad_s)`` at the times ``t`` (s).
    """

    function: Callable[[NDArray], tuple[NDArray, NDArray, NDArray]]
    description: str
    constant: bool = False

    def __call__(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        return self.function(np.asarray(t, dtype=float))

    @classmethod
    def steady(cls, v_m_s: float, omega_rad_s: float) -> TrihedronMotion:
        """Constant speed and rate, the assumption of sect. 6."""

        def fn(t):
            shape = np.shape(t)
            return np.full(shape, v_m_s), np.zeros(shape), np.full(shape, omega_rad_s)

        return cls(fn, f"v = {v_m_s:.6g} m/s, omega = {omega_rad_s:.6g} rad/s", True)

    @classmethod
    def from_maneuver(cls, maneuver: Maneuver) -> TrihedronMotion:
        """v, dv/dt, omega of a ship's manoeuvre, eqs. (4.3)-(4.6) (exact on the sphere)."""
        if maneuver.batch_shape != ():
            raise InputError("maneuver", f"batch shape {maneuver.batch_shape}", "a single voyage")

        def fn(t):
            v_n, v_e = maneuver.velocity(t)
            a_n, a_e = maneuver.acceleration(t)
            v, v_dot, _, omega = gyroframe_trihedron(
                maneuver.latitude_rad(t), v_n, v_e, a_n, a_e, maneuver.earth
            )
            return v, v_dot, omega

        return cls(fn, type(maneuver).__name__)


class SimulationStatus(enum.Enum):
    """How a simulation ended; each member's value is its message."""

    COMPLETED = "integrated to the end"
    GIMBAL_LOCK = "stopped: |cos(beta)| fell to 1e-3 (gimbal lock of the frame)"
    GYROS_ALIGNED = "stopped: |sin(eps)| fell to 1e-3 (the two gyro axes coincide)"
    GYROS_OPPOSED = "stopped: |cos(eps)| fell to 1e-3 (no angular momentum along y)"
    FAILED = "stopped: the integrator failed"


@dataclass(frozen=True)
class GyroframeTrajectory:
    """Time histories of a gyroframe simulation.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
    state : ndarray, shape (n, 4)
        ``(alpha, beta, gamma, eps)`` in rad.
    v_m_s, v_dot_m_s2, omega_rad_s : ndarray, shape (n,)
        The voyage's inputs at ``t_s``.
    eps0_rad : ndarray, shape (n,)
        The equilibrium gyro angle (6.1) at ``t_s``.
    status : SimulationStatus
    message : str
    frame : Gyroframe
    """

    t_s: NDArray
    state: NDArray
    v_m_s: NDArray
    v_dot_m_s2: NDArray
    omega_rad_s: NDArray
    eps0_rad: NDArray
    status: SimulationStatus
    message: str
    frame: Gyroframe
    description: str = ""

    @property
    def first_integral_J(self) -> NDArray:
        """V (3.2) along the trajectory (J); conserved only for a steady motion."""
        return self.frame.first_integral_J(self.state, self.v_m_s, self.omega_rad_s)

    @property
    def perturbation_energy_J(self) -> NDArray:
        """W = V - V(equilibrium) (J) along the trajectory."""
        return self.frame.perturbation_energy_J(self.state, self.v_m_s, self.omega_rad_s)

    def __repr__(self) -> str:
        n = int(np.size(self.t_s))
        t_end = float(self.t_s[-1]) if n else 0.0
        lines = [
            f"GyroframeTrajectory({self.description or 'voyage'}: {n} samples over "
            f"{t_end:.6g} s, status {self.status.name})",
            f"  {self.message}",
            f"  frame: H = {self.frame.H_N_m_s:.6g} N m s, m = {self.frame.mass_kg:.6g} kg, "
            f"l = {self.frame.arm_m:.6g} m, spring scale {self.frame.spring_scale:.6g}",
        ]
        if n:
            deg = np.degrees(self.state)
            dev = deg[:, 3] - np.degrees(self.eps0_rad)
            peak = np.max(np.abs(deg[:, :3]), axis=0)
            lines += [
                "  max |alpha|, |beta|, |gamma|: " + ", ".join(f"{x:.4g}" for x in peak) + " deg",
                f"  max |eps - eps0|: {float(np.max(np.abs(dev))):.4g} deg "
                f"(eps0 {_range_text(np.degrees(self.eps0_rad))} deg)",
                f"  v: {_range_text(self.v_m_s)} m/s, omega: {_range_text(self.omega_rad_s)} rad/s",
                "  final state (alpha, beta, gamma, eps): "
                + ", ".join(f"{x:.6g}" for x in deg[-1])
                + " deg",
            ]
        return "\n".join(lines)

    def plot(self, *, title: str | None = None):
        """Time histories (:func:`gyrodyn.plotting.gyroframe.plot_gyroframe_trajectory`).

        Returns ``(fig, axes)``: frame angles, eps - eps0, omega against nu, W = V - V(eq).
        """
        # plotting is a higher layer: imported here, so that models never needs matplotlib
        from gyrodyn.plotting.gyroframe import plot_gyroframe_trajectory

        return plot_gyroframe_trajectory(self, title=title)

    def to_xarray(self):
        """The histories as an ``xarray.Dataset`` with units and sources in attrs."""
        attrs = {
            "model": "gyroframe, Merkin 1961 (PMM 25), Fig. 2",
            "H_N_m_s": self.frame.H_N_m_s,
            "mass_kg": self.frame.mass_kg,
            "arm_m": self.frame.arm_m,
            "spring_scale": self.frame.spring_scale,
            "damping_N_m_s": list(self.frame.damping_N_m_s),
            "status": self.status.name,
            "message": self.message,
            "voyage": self.description,
        }
        return to_dataset(self, _TRAJECTORY_QUANTITIES, coords=_TIME, attrs=attrs)


#: The exported quantities of :meth:`GyroframeTrajectory.to_xarray`, declared once (dim t).
_TRAJECTORY_QUANTITIES = (
    *(
        Quantity(name, "deg", long, ("t",), lambda r, k=k: np.degrees(r.state)[:, k])
        for k, (name, long) in enumerate((
            ("alpha", "azimuth of the frame"),
            ("beta", "tilt about the node x'"),
            ("gamma", "tilt about the frame y"),
            ("epsilon", "gyro angle from y"),
        ))
    ),
    Quantity("epsilon0", "deg", "equilibrium gyro angle, Merkin 1961 (6.1)", ("t",),
             lambda r: np.degrees(r.eps0_rad)),
    Quantity("v", "m/s", "absolute speed (4.3)", ("t",), lambda r: r.v_m_s),
    Quantity("v_dot", "m/s^2", "dv/dt", ("t",), lambda r: r.v_dot_m_s2),
    Quantity("omega", "rad/s", "trihedron rate about the vertical (4.6)", ("t",),
             lambda r: r.omega_rad_s),
    Quantity("V", "J", "first integral V = Pi - T0 - R0 (3.2)", ("t",),
             lambda r: r.first_integral_J),
    # V carries -m v^2/2 (about 1e5 J): its variation is lost in rounding; W is not
    Quantity("W", "J", "perturbation energy W = V - V(equilibrium), (6.4)", ("t",),
             lambda r: r.perturbation_energy_J),
)  # fmt: skip
_TIME = (Quantity("t", "s", "time", ("t",), lambda r: r.t_s),)


def _range_text(values: NDArray) -> str:
    """``"x"`` for a constant history, ``"min .. max"`` otherwise."""
    lo, hi = float(np.min(values)), float(np.max(values))
    return f"{lo:.6g}" if lo == hi else f"{lo:.6g} .. {hi:.6g}"


def simulate_gyroframe(
    frame: Gyroframe,
    motion: TrihedronMotion | Maneuver,
    duration_s: float,
    *,
    offsets_rad: ArrayLike = (0.0, 0.0, 0.0, 0.0),
    n_output: int = 2001,
    rtol: float = 1e-10,
    atol: float = 1e-13,
    method: str = "DOP853",
) -> GyroframeTrajectory:
    """Integrate the precession equations (4.17) along a voyage.

    Parameters
    ----------
    frame : Gyroframe
    motion : TrihedronMotion or Maneuver
        The voyage; a Maneuver is turned into v, dv/dt, omega by eqs. (4.3)-(4.6).
    duration_s : float
        Length of the run (s), > 0.
    offsets_rad : array_like, shape (4,)
        Initial (alpha, beta, gamma, delta) with eps(0) = eps0(v(0)) + delta (rad); zero
        starts the frame on the horizon-compass motion of sect. 5.
    n_output : int
        Number of equally spaced output times.
    rtol, atol : float
        Tolerances of the integrator (SciPy ``solve_ivp``); ``method`` names it.

    Returns
    -------
    GyroframeTrajectory
        Stops early (with its status) at a singular configuration.
    """
    if isinstance(motion, Maneuver):
        motion = TrihedronMotion.from_maneuver(motion)
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError("duration", f"got {duration_s!r} s", "a finite time > 0 s")
    t_out = np.linspace(0.0, duration_s, int(n_output))
    v_out, vd_out, w_out = motion(t_out)
    too_fast = np.nonzero(frame.cos_eps0(v_out) >= 1.0)[0]
    if too_fast.size:
        k = int(too_fast[0])
        raise InputError(
            "voyage",
            f"at t = {t_out[k]:.6g} s the absolute speed {v_out[k]:.6g} m/s makes cos(eps0) = "
            f"m l v / (2H) >= 1: the ship is too fast for the frame (eq. (6.1))",
            f"absolute speed < 2H/(m l) = {frame.max_speed_m_s:.6g} m/s throughout",
            "Use gyros with a larger H, or a smaller m l",
        )
    eps0_out = frame.eps0_rad(v_out)
    offsets = np.asarray(offsets_rad, dtype=float)
    if offsets.shape != (4,) or not np.all(np.isfinite(offsets)):
        raise InputError("initial offsets", f"got {offsets_rad!r}", "four finite angles (rad)")
    y0 = np.array([offsets[0], offsets[1], offsets[2], eps0_out[0] + offsets[3]])
    frame.check_regular(y0, "initial state")

    def rhs(t, y):
        v, vd, w = motion(t)
        return frame.velocities(y, v, vd, w)

    # Undamped, M is singular on these sets and the rates blow up approaching them, so no
    # step crosses them: stop at a small distance. Damped, M stays regular and a step may
    # cross: catch the sign change too.
    def event(index, kind, crossing):
        def ev(t, y):
            value = (np.cos if kind == "cos" else np.sin)(y[index])
            return value if crossing else abs(value) - EVENT_DISTANCE

        ev.terminal = True
        ev.direction = 0 if crossing else -1
        return ev

    sets = [(1, "cos"), (3, "sin"), (3, "cos")]
    events = [event(i, k, False) for i, k in sets] + [event(i, k, True) for i, k in sets]
    from scipy.integrate import solve_ivp  # SciPy loads with the first simulation

    sol = solve_ivp(
        rhs, (0.0, duration_s), y0, method=method, t_eval=t_out, rtol=rtol, atol=atol,
        events=events,
    )  # fmt: skip
    status = SimulationStatus.COMPLETED
    if sol.status == 1:
        hit = min((te[0], k % 3) for k, te in enumerate(sol.t_events) if len(te))[1]
        status = (
            SimulationStatus.GIMBAL_LOCK,
            SimulationStatus.GYROS_ALIGNED,
            SimulationStatus.GYROS_OPPOSED,
        )[hit]
        t_hit = min(te[0] for te in sol.t_events if len(te))
        message = f"{status.value} at t = {t_hit:.6g} s"
    elif sol.status < 0:
        status = SimulationStatus.FAILED
        message = f"{status.value}: {sol.message}"
    else:
        message = status.value
    n = sol.t.size
    return GyroframeTrajectory(
        t_s=sol.t,
        state=sol.y.T,
        v_m_s=v_out[:n],
        v_dot_m_s2=vd_out[:n],
        omega_rad_s=w_out[:n],
        eps0_rad=eps0_out[:n],
        status=status,
        message=message,
        frame=frame,
        description=motion.description,
    )
