"""Merkin's gyroframe on a ship making successive circulations, as a periodic model.

The ship circles to port at constant speed v_s with period T (``Maneuver.circulation``, as
for the two-rotor compass). The trihedron x0 y0 z0 of the gyroframe (Merkin 1961, Fig. 1) then
moves with the exact kinematics (4.3)-(4.6) (:func:`~gyrodyn.scenarios.kinematics.gyroframe_trihedron`)

``v = sqrt(v_N^2 + (v_E + R u cos(phi))^2)``,
``omega = u sin(phi) + (v_E/R) tan(phi) + theta'``,
``theta = atan2(v_N, v_E + R u cos(phi))``,

all T-periodic (the latitude phi(t) included: the ship returns to its point after a circle).
The absolute speed v(t) swings by +- v_s about R u cos(phi) and omega(t) by about
``v_s/(R u cos(phi)) 2 pi/T`` about ``u sin(phi)``.

The steady motion
-----------------
With the design spring (5.1), ``N = -(4H^2/(m l R)) cos(eps) sin(eps)``, the motion

``alpha = beta = gamma = 0,  eps = eps0(t),  2H cos(eps0(t)) = m l v(t)``   (6.1)

solves the precession equations (4.17) for every v(t), omega(t) (the fourth equation gives
``eps' = d eps0/dt``): the frame stays level and points North (up to theta) throughout the
circulation. It is the periodic relative equilibrium whose stability the model decides. It
exists where ``0 < m l v(t) < 2H`` over the whole circle (:meth:`GyroframeModel.check`).

The variational equations
-------------------------
With ``q' = F(q, t)`` the precession equations solved for the velocities (generated from the
symbolic derivation, ``_generated/gyroframe.velocities_undamped``) and the perturbation
``x = (alpha, beta, gamma, delta)``, ``eps = eps0(t) + delta``,

``x' = A(t) x,   A(t) = dF/dq (q*(t), t)``,

T-periodic. ``dF/dq`` is taken by the complex step ``Im F(q* + i h e_k) / h`` (h = 1e-30):
exact to rounding, with no truncation error, since F is analytic and its generated code
is elementwise NumPy.

The constant symplectic form
----------------------------
The precession equations are Lagrange's for ``L = R1 + R0 + T1 + T0 - Pi``, linear in the
velocities; their gyroscopic matrix (``M q' = f``, M antisymmetric) depends on q only, not on
t. The flow therefore preserves the 2-form of M: the linearized flow Phi satisfies
``Phi(t)^T M(q*(t)) Phi(t) = M(q*(0))``. Along the steady motion

``M(q*) = 2H cos(eps0) (e_alpha ^ e_beta) - 2H sin(eps0) (e_gamma ^ e_delta)``,

which varies with eps0(t). In the scaled state

``y = S(t) x,  S = diag(sqrt(cos eps0), sqrt(cos eps0), sqrt(sin eps0), sqrt(sin eps0))``

the form is the constant ``J = [[0, 1], [-1, 0]] (+) [[0, -1], [1, 0]]`` (times 2H) and

``y' = B(t) y,  B = S A S^-1 + S' S^-1,  B^T J + J B = 0``:

a linear Hamiltonian system with a constant J. Its monodromy ``S(0) M_x S(0)^-1`` has the
multipliers of the angles' one (S is T-periodic). The characteristic equation is reciprocal,
so Lyapunov's criterion (3.8) (Koshlyakov 1959) applies; the model's verdict is the general
one from the multipliers, which uses the Krein signatures of J (see :class:`GyroframeModel`
for why it is the sharper of the two here).

Spring mistuning (``spring_scale != 1``) has no such motion, and damping (sect. 7) makes the
design motion a non-solution when eps0 varies (the term ``-d eps0'``); both are left to
simulation (:func:`~gyrodyn.models.gyroframe.simulate_gyroframe`). The undamped verdict says
where dissipation matters: where the energy W (6.5) is indefinite (omega above nu on average,
mixed Krein signatures), any dissipation destabilizes (sect. 7, Kelvin-Tait-Chetaev).

Comparison with Merkin's limit
------------------------------
Merkin's (6.6)-(6.7), ``omega < nu = sqrt(g/R)``, is for constant v and omega. Read
quasi-statically for a circulation it asks ``max_t |omega(t)| < nu``:
:func:`~gyrodyn.models.gyroframe_turns.turn_rate_limits` gives the slowest such circulation, drawn
on speed x circulation-period charts (:meth:`GyroframeModel.overlays`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError
from gyrodyn.models._generated import gyroframe as _gen
from gyrodyn.models.gyroframe import FRAME_PARAMETERS
from gyrodyn.parameters import ParameterSpace
from gyrodyn.scenarios.kinematics import gyroframe_trihedron
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.scenarios.space import circulation_parameters
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.model import PeriodicModel

__all__ = [
    "GYROFRAME",
    "GYROFRAME_SPACE",
    "REFERENCE_POINT",
    "SYMPLECTIC_FORM",
    "GyroframeCirculation",
    "GyroframeModel",
]

_KN = 1852.0 / 3600.0
_SRC = "the reproduction of Merkin 1961 (illustrative frame)"
_STEP = 1e-30  # complex step (rad): no cancellation, so any tiny step is exact

#: The operating point of the reproduction (SI): the defaults of ``Gyroframe()`` and of
#: ``gyrodyn simulate gyroframe`` (60 deg, 20 kn, course East), on a 12-min circulation.
REFERENCE_POINT = {
    "latitude": math.radians(60.0),
    "speed": 20.0 * _KN,
    "circulation-period": 720.0,
    "initial-course": math.radians(90.0),
    "H": 10.0,
    "mass": 10.0,
    "arm": 3.75e-3,
}

#: The constant symplectic form of the scaled state y (in units of 2H), shape (4, 4).
SYMPLECTIC_FORM = np.array(
    [[0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 1.0, 0.0]]
)

GYROFRAME_SPACE = ParameterSpace(
    (
        *circulation_parameters(REFERENCE_POINT, _SRC),
        *FRAME_PARAMETERS,
    ),
)  # fmt: skip


def _frame_args(H, m, arm, earth: Earth) -> tuple:
    """The parameters of the generated code: H, m, l, F = m GM/R^2, R, kappa = 1."""
    return (H, m, arm, m * earth.attraction_m_s2, earth.radius_m, 1.0)


class GyroframeCirculation:
    """The gyroframe's steady motion on a circulation and its variational equations, batched.

    Parameters
    ----------
    maneuver : Maneuver
        A periodic manoeuvre (``Maneuver.circulation``), batch shape ``(...)``.
    H_N_m_s, mass_kg, arm_m : array_like
        H, m, l of the frame (N m s, kg, m), broadcast with the manoeuvre's batch.
    earth : Earth
    """

    def __init__(self, maneuver: Maneuver, H_N_m_s: ArrayLike, mass_kg: ArrayLike,
                 arm_m: ArrayLike, earth: Earth = EARTH) -> None:  # fmt: skip
        self.maneuver = maneuver
        shape = np.broadcast_shapes(
            maneuver.batch_shape, np.shape(H_N_m_s), np.shape(mass_kg), np.shape(arm_m)
        )
        self.H, self.m, self.arm = (
            np.broadcast_to(np.asarray(a, dtype=float), shape) for a in (H_N_m_s, mass_kg, arm_m)
        )
        self.shape = shape
        self.earth = earth
        self.args = _frame_args(self.H, self.m, self.arm, earth)

    @property
    def period_s(self) -> NDArray:
        """T (s), shape ``batch_shape``."""
        return np.broadcast_to(np.asarray(self.maneuver.period_s, dtype=float), self.shape)

    def trihedron(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """``(v, dv/dt, omega)`` (m/s, m/s^2, rad/s) at ``t`` (s), eqs. (4.3)-(4.6)."""
        mv = self.maneuver
        v_n, v_e, a_n, a_e = mv.kinematics(t)
        v, v_dot, _, omega = gyroframe_trihedron(mv.latitude_rad(t), v_n, v_e, a_n, a_e, self.earth)
        return tuple(np.broadcast_to(a, np.broadcast_shapes(a.shape, self.shape)) for a in
                     (v, v_dot, omega))  # fmt: skip

    def cos_eps0(self, v: ArrayLike) -> NDArray:
        """cos(eps0) = m l v / (2H), eq. (6.1)."""
        return self.m * self.arm * np.asarray(v) / (2.0 * self.H)

    def steady_state(self, t: ArrayLike) -> NDArray:
        """q*(t) = (0, 0, 0, eps0(t)) (rad), shape ``(..., 4)``."""
        v, _, _ = self.trihedron(t)
        eps0 = np.arccos(self.cos_eps0(v))
        z = np.zeros_like(eps0)
        return np.stack([z, z, z, eps0], axis=-1)

    def velocities(self, state: ArrayLike, t: ArrayLike) -> NDArray:
        """q' = F(q, t) of the precession equations (4.17) with (5.1), undamped, (..., 4)."""
        v, v_dot, omega = self.trihedron(t)
        s = np.asarray(state)
        out = _gen.velocities_undamped(*np.moveaxis(s, -1, 0), v, v_dot, omega, *self.args)
        return np.stack(out, axis=-1)

    def matrix(self, t: ArrayLike) -> NDArray:
        """A(t) = dF/dq at q*(t) (1/s), shape ``(..., 4, 4)``, by the complex step."""
        v, v_dot, omega = self.trihedron(t)
        eps0 = np.arccos(self.cos_eps0(v))
        q = [np.zeros_like(eps0, dtype=complex) for _ in range(3)] + [eps0.astype(complex)]
        cols = []
        for k in range(4):
            qk = list(q)
            qk[k] = qk[k] + 1j * _STEP
            out = _gen.velocities_undamped(*qk, v, v_dot, omega, *self.args)
            cols.append(np.stack([np.imag(o) for o in out], axis=-1) / _STEP)
        return np.stack(cols, axis=-1)

    def scaling(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        """Diagonals of S(t) and of S'(t) S(t)^-1 (1/s), each of shape ``(..., 4)``."""
        v, v_dot, _ = self.trihedron(t)
        c = self.cos_eps0(v)
        s = np.sqrt(1.0 - c**2)
        c_dot = self.m * self.arm * v_dot / (2.0 * self.H)
        s_dot = -c * c_dot / s
        diag = np.stack([np.sqrt(c), np.sqrt(c), np.sqrt(s), np.sqrt(s)], axis=-1)
        rate = np.stack([c_dot / (2 * c), c_dot / (2 * c), s_dot / (2 * s), s_dot / (2 * s)],
                        axis=-1)  # fmt: skip
        return diag, rate

    def hamiltonian_matrix(self, t: ArrayLike) -> NDArray:
        """B(t) = S A S^-1 + S' S^-1 (1/s) of the scaled state, ``B^T J + J B = 0``."""
        A = self.matrix(t)
        diag, rate = self.scaling(t)
        B = diag[..., :, None] * A / diag[..., None, :]
        idx = np.arange(4)
        B[..., idx, idx] += rate
        return B

    def system(self, *, scaled: bool = True) -> LinearPeriodicSystem:
        """The variational system: in y with J (default) or in the angles x (no form)."""
        if scaled:
            return LinearPeriodicSystem(
                self.hamiltonian_matrix, self.period_s, 4, SYMPLECTIC_FORM,
                name="gyroframe on a circulation (Merkin 1961), scaled state y = S x",
            )  # fmt: skip
        return LinearPeriodicSystem(
            self.matrix, self.period_s, 4, None,
            name="gyroframe on a circulation (Merkin 1961), angles", reciprocal=True,
        )  # fmt: skip


class GyroframeModel(PeriodicModel):
    """Merkin's gyroframe with the design spring (5.1) on successive circulations to port.

    The system of a point is the variational system of :class:`GyroframeCirculation` about
    the level motion (6.1) on ``Maneuver.circulation(latitude, speed, circulation-period,
    initial-course)``, in the scaled state with the constant symplectic form
    :data:`SYMPLECTIC_FORM`: Hamiltonian, so the characteristic equation is reciprocal and
    Lyapunov's (3.8) (``FloquetSolution.verdict``) is computed too. The chart's verdict is
    nevertheless the general one from the multipliers with their Krein signatures
    (``reciprocal = False``): the instabilities of this system are the thin principal
    parametric resonances ``2 pi / T = 2 (nu -+ u sin(phi))``, where a multiplier pair splits
    from rho = -1 by only ~1e-4 per period; A1, A2 of (3.8) move by the square of that
    splitting (~1e-8, the size of their uncertainty), so (3.8) leaves those points
    undecided, while the multipliers themselves decide them.
    """

    name = "gyroframe"
    title = "gyroframe on circulations, Merkin 1961"
    source = "Merkin 1961"
    space = GYROFRAME_SPACE
    reciprocal = False
    reference = REFERENCE_POINT
    reference_label = "the reproduction's operating point (Merkin 1961, sect. 6)"
    default_axes = ("speed=0kn:40kn:41", "circulation-period=1min:15min:57")

    def maneuver(self, params: Mapping[str, NDArray]) -> Maneuver:
        return Maneuver.circulation(
            params["latitude"], params["speed"], params["circulation-period"],
            params["initial-course"],
        )  # fmt: skip

    def circulation(self, params: Mapping[str, NDArray]) -> GyroframeCirculation:
        return GyroframeCirculation(
            self.maneuver(params), params["H"], params["mass"], params["arm"], EARTH
        )

    def check(self, params: Mapping[str, NDArray]) -> None:
        """The level motion (6.1) must exist over the whole circle: ``0 < m l v(t) < 2H``.

        On a circulation the absolute speed (4.3) runs between ``|R u cos(phi) - v_s|`` and
        ``R u cos(phi) + v_s`` (the ship heads West and East). Too fast (``m l v >= 2H``) the
        gyros cannot balance; near ``v = 0`` (a ship as fast as the Earth's surface, at high
        latitude) the gyro axes are opposed (``cos(eps0) -> 0``, (4.17) singular) and the
        trihedron's turn rate theta' is unbounded.
        """
        from gyrodyn.models.gyroframe import EVENT_DISTANCE  # SciPy: only when a point is checked

        lat = np.abs(np.asarray(params["latitude"], dtype=float))
        v_s = np.asarray(params["speed"], dtype=float)
        H, m, arm = (np.asarray(params[k], dtype=float) for k in ("H", "mass", "arm"))
        east = EARTH.equatorial_speed_m_s * np.cos(lat)
        v_max, v_min = east + v_s, np.abs(east - v_s)
        limit = 2.0 * H / (m * arm)
        too_fast = m * arm * v_max / (2.0 * H) >= 1.0 - EVENT_DISTANCE
        if np.any(too_fast):
            k = np.argmax(too_fast)
            raise InputError(
                "speed",
                f"the absolute speed R u cos(phi) + v_s reaches {v_max.ravel()[k]:.6g} m/s on "
                f"the circle: cos(eps0) = m l v / (2H) reaches 1 (eq. (6.1)), the frame cannot "
                "settle",
                f"R u cos(phi) + speed < 2H/(m l) = {np.ravel(limit)[k]:.6g} m/s (less 0.1 %)",
                "Use gyros with a larger H, a smaller m l, or a higher latitude",
            )
        opposed = m * arm * v_min / (2.0 * H) <= EVENT_DISTANCE
        if np.any(opposed):
            k = np.argmax(opposed)
            raise InputError(
                "speed",
                f"heading West the absolute speed |R u cos(phi) - v_s| falls to "
                f"{v_min.ravel()[k]:.6g} m/s: cos(eps0) = m l v / (2H) <= 1e-3, the gyro axes "
                "are opposed and the trihedron's turn rate is unbounded",
                "|R u cos(latitude) - speed| > 2e-3 H/(m l)",
                "Choose a lower latitude or another ship speed",
            )

    def system(self, params: Mapping[str, NDArray]) -> LinearPeriodicSystem:
        return self.circulation(params).system()

    def overlays(self, x, y, fixed: Mapping[str, float]) -> list:
        """Merkin's omega < nu read quasi-statically: the circulations with max|omega| = nu.

        For each ship speed, the period ``T = 2 pi / r`` of the slowest turn to port that
        takes |omega(t)| of (4.6) to nu (6.7) on some course
        (:func:`~gyrodyn.models.gyroframe_turns.turn_rate_limits`); shorter periods break the
        paper's bound on part of every circle. Only for speed x circulation-period axes.
        """
        from gyrodyn.models.gyroframe import Gyroframe
        from gyrodyn.models.gyroframe_turns import turn_rate_limits

        names = (x.name, y.name)
        if set(names) != {"speed", "circulation-period"}:
            return []
        sp = self.space["speed"]
        speed_axis = x if x.name == "speed" else y
        v = np.linspace(float(speed_axis.values.min()), float(speed_axis.values.max()), 200)
        v = v[v > 0]
        get = {p.name: float(fixed.get(p.name, p.default)) for p in self.space}
        rate = turn_rate_limits(
            Gyroframe(get["H"], get["mass"], get["arm"]), get["latitude"], v
        ).port_rad_s
        period_axis = y if x.name == "speed" else x
        with np.errstate(divide="ignore"):
            period = 2 * np.pi / rate
        lo, hi = float(period_axis.values.min()), float(period_axis.values.max())
        ok = np.isfinite(period) & (period >= lo) & (period <= hi)  # inside the chart only
        period = period[ok]
        xs = sp.to_display(v[ok])
        ys = self.space["circulation-period"].to_display(period)
        if x.name != "speed":
            xs, ys = ys, xs
        return [("max |omega| = nu (Merkin (6.7), quasi-static)", xs, ys)]


#: The model instance that ``gyrodyn chart gyroframe`` uses.
GYROFRAME = GyroframeModel()
