"""Precession equations of gyroscopic systems by the Routh-function method (SymPy).

Method (Merkin 1961, sects. 1-3, after Merkin, "Gyroscopic systems", 1956): a carrier body with
fast symmetric rotors is suspended at a point O that moves in a prescribed way; the coordinate
trihedron of O turns at a prescribed rate. With the spin angular momenta H_i constant, the
rotors' spin coordinates are ignorable and the Routh function stands in for the Lagrangian::

    L = T1 + T0 + R1 + R0 - Pi,        d/dt dL/dq'_j - dL/dq_j = Q_j,

where

* ``R1 + R0 = sum_i H_i (omega_i . e_i)``: for each rotor, the projection on its spin axis
  e_i of all angular velocities except the spin (carrier and casing), times H_i (the rule
  under Merkin's (4.10)); R1 collects the terms linear in q', R0 the rest;
* ``T1 + T0`` are the terms of the kinetic energy T = T' + m v^2/2 + m v . v_c' (Merkin's
  (1.2)) that are linear in, and free of, q': ``T1 = m v . (omega_r x r_c)``,
  ``T0 = m v^2/2 + m v . (omega_e x r_c)``, where omega_e is the trihedron's absolute rate,
  omega_r the body's rate relative to it and r_c the centre of mass (the paper's (2.3));
* the precession approximation drops every term quadratic in q' (T2) and the carrier's own
  rotational energy T', whose terms are smaller than R1, R0 by the ratio of the carrier's
  angular momentum to H.

The equations are then linear in the generalized velocities, ``M(q, t) q' = f(q, t)``; M is
antisymmetric (gyroscopic) plus the dissipative part of Q. When R0, T0 and T1 do not depend
on time explicitly and Q = -dPi/dq, multiplying by q'_j and summing gives the first integral
``V = Pi - T0 - R0`` (Merkin's (3.2)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from gyrodyn.errors import InputError
from gyrodyn.symbolic.frames import AXES, RotationSequence, cross, dot
from gyrodyn.symbolic.simplify import trig_canonical

__all__ = ["Gyro", "PrecessionEquations", "PrecessionSystem", "derive"]


@dataclass(frozen=True)
class Gyro:
    """One rotor of spin angular momentum ``angular_momentum`` (constant, N m s).

    Parameters
    ----------
    angular_momentum : sympy.Expr
        H_i, the rotor's spin angular momentum.
    axis : sympy.Matrix
        Unit vector of the spin axis, body components (e.g. ``(sin eps, cos eps, 0)``).
    casing_axis : sympy.Matrix, optional
        Axis of the casing's rotation relative to the body, body components.
    casing_rate : sympy.Expr
        Rate of that rotation (rad/s), e.g. ``eps'`` or ``-eps'``.
    """

    angular_momentum: sp.Expr
    axis: sp.Matrix
    casing_axis: sp.Matrix | None = None
    casing_rate: sp.Expr = sp.Integer(0)


@dataclass(frozen=True)
class PrecessionSystem:
    """A gyroscopic system on a moving base, as data.

    Contract:

    1. ``coordinates`` and ``velocities`` are paired SymPy symbols q_j and q'_j; the angles of
       ``rotation`` are among the coordinates.
    2. ``trihedron_rate`` and ``suspension_velocity`` are components in the reference
       trihedron of its absolute angular velocity and of the absolute velocity of O; they may
       contain the ``time_functions`` (prescribed histories such as v(t), omega(t)), whose
       rates are the symbols they map to.
    3. ``centre_of_mass`` is the position of the centre of mass from O, body components.
    4. ``gravity`` is the magnitude F of the attraction on the whole system, directed along
       minus ``up_axis`` of the trihedron; it enters the potential as F * (height of the
       centre of mass).
    5. ``potential`` is any further potential energy; ``forces`` maps coordinates to
       non-potential generalized forces, which may depend on q and linearly on q'.
    """

    name: str
    coordinates: tuple[sp.Symbol, ...]
    velocities: tuple[sp.Symbol, ...]
    rotation: RotationSequence
    trihedron_rate: sp.Matrix
    suspension_velocity: sp.Matrix
    mass: sp.Expr
    centre_of_mass: sp.Matrix
    gyros: tuple[Gyro, ...]
    gravity: sp.Expr = sp.Integer(0)
    up_axis: str = "z"
    potential: sp.Expr = sp.Integer(0)
    forces: dict = field(default_factory=dict)
    time_functions: dict = field(default_factory=dict)
    time: sp.Symbol = sp.Symbol("t")

    def __post_init__(self) -> None:
        if len(self.coordinates) != len(self.velocities):
            raise InputError(
                "velocities",
                f"{len(self.velocities)} velocities for {len(self.coordinates)} coordinates",
                "one velocity per coordinate",
            )
        unknown = [a for _, a in self.rotation.steps if a not in self.coordinates]
        if unknown:
            raise InputError(
                "rotation", f"angles {unknown} are not among the coordinates", "coordinates"
            )

    def time_derivative(self, expr: sp.Expr) -> sp.Expr:
        """Total time derivative of ``expr(q, prescribed(t), t)`` along the motion."""
        out = sp.diff(expr, self.time)
        for q, qd in zip(self.coordinates, self.velocities, strict=True):
            out += sp.diff(expr, q) * qd
        for p, pd in self.time_functions.items():
            out += sp.diff(expr, p) * pd
        return out


def _split_linear(expr: sp.Expr, velocities) -> tuple[sp.Expr, sp.Expr]:
    """``(linear part, velocity-free part)`` of an expression affine in the velocities."""
    expr = sp.expand(expr)
    free = expr.subs({qd: 0 for qd in velocities})
    return sp.expand(expr - free), free


@dataclass(frozen=True)
class PrecessionEquations:
    """The derived quantities and equations of a :class:`PrecessionSystem`.

    Attributes are SymPy expressions; every vector is in body components unless named
    otherwise. ``residuals[j]`` is ``d/dt dL/dq'_j - dL/dq_j - Q_j`` (zero along motions),
    ``matrix`` and ``forcing`` write the equations as ``matrix * q' = forcing``.
    """

    system: PrecessionSystem
    direction_cosines: sp.Matrix
    trihedron_rate_body: sp.Matrix
    relative_rate: sp.Matrix
    suspension_velocity_body: sp.Matrix
    R1: sp.Expr
    R0: sp.Expr
    T1: sp.Expr
    T0: sp.Expr
    Pi: sp.Expr
    residuals: tuple[sp.Expr, ...]
    matrix: sp.Matrix
    forcing: sp.Matrix

    @property
    def lagrangian(self) -> sp.Expr:
        """``T1 + T0 + R1 + R0 - Pi``."""
        return self.T1 + self.T0 + self.R1 + self.R0 - self.Pi

    @property
    def first_integral(self) -> sp.Expr:
        """``V = Pi - T0 - R0`` (Merkin 1961, eq. (3.2)).

        Conserved when R0, T0, T1 are free of time and all forces are potential; the caller
        is responsible for those conditions (e.g. constant v and omega).
        """
        return self.Pi - self.T0 - self.R0

    @cached_property
    def velocities_explicit(self) -> tuple[sp.Expr, ...]:
        """The equations solved for the generalized velocities, ``q' = matrix^-1 forcing``."""
        out = []
        for s in self.matrix.LUsolve(self.forcing):
            num, den = sp.fraction(sp.together(s))
            out.append(sp.factor_terms(trig_canonical(num)) / sp.factor(den))
        return tuple(out)

    @cached_property
    def pfaffian_determinant(self) -> sp.Expr:
        """``det(matrix)``: where it vanishes the precession equations are singular."""
        return sp.factor(sp.simplify(self.matrix.det()))


def _check_casing(system: PrecessionSystem, gyro: Gyro, index: int) -> None:
    """The spin axis must move in the body exactly as the casing's rotation says."""
    rate = gyro.casing_rate * gyro.casing_axis if gyro.casing_axis is not None else sp.zeros(3, 1)
    moved = sp.Matrix([system.time_derivative(c) for c in gyro.axis])
    mismatch = [trig_canonical(c) for c in moved - cross(rate, gyro.axis)]
    if any(c != 0 for c in mismatch):
        raise InputError(
            f"gyros[{index}]",
            f"d(axis)/dt in the body is {list(moved)}, but the casing rotation "
            f"{list(rate)} gives {list(cross(rate, gyro.axis))}",
            "a spin axis that moves in the body as its casing turns",
            "Fix casing_axis or casing_rate",
        )


def derive(system: PrecessionSystem) -> PrecessionEquations:
    """Build the Routh-function terms and the precession equations of ``system``."""
    q, qd = system.coordinates, system.velocities
    C = system.rotation.matrix
    rates = dict(zip(q, qd, strict=True))
    omega_r = system.rotation.relative_rate(rates)
    omega_e = C * system.trihedron_rate
    omega = omega_e + omega_r
    v_body = C * system.suspension_velocity
    r_c = system.centre_of_mass

    routh = sp.Integer(0)
    for k, gyro in enumerate(system.gyros):
        _check_casing(system, gyro, k)
        w = omega
        if gyro.casing_axis is not None:
            w = w + gyro.casing_rate * gyro.casing_axis
        routh += gyro.angular_momentum * dot(w, gyro.axis)
    R1, R0 = _split_linear(routh, qd)

    m = system.mass
    speed_sq = dot(system.suspension_velocity, system.suspension_velocity)
    T1 = trig_canonical(m * dot(v_body, cross(omega_r, r_c)))
    T0 = trig_canonical(m * speed_sq / 2 + m * dot(v_body, cross(omega_e, r_c)))

    height = (C.T * r_c)[AXES[system.up_axis]]
    Pi = trig_canonical(system.gravity * height + system.potential)

    L = T1 + T0 + R1 + R0 - Pi
    residuals = []
    for qj, qdj in zip(q, qd, strict=True):
        Q = system.forces.get(qj, sp.Integer(0))
        e = system.time_derivative(sp.diff(L, qdj)) - sp.diff(L, qj) - Q
        residuals.append(trig_canonical(e))
    n = len(q)
    M = sp.Matrix(n, n, lambda i, k: sp.factor_terms(sp.diff(residuals[i], qd[k])))
    f = sp.Matrix([-r.subs({v: 0 for v in qd}) for r in residuals])
    return PrecessionEquations(
        system=system,
        direction_cosines=C,
        trihedron_rate_body=omega_e,
        relative_rate=omega_r,
        suspension_velocity_body=v_body,
        R1=sp.factor_terms(R1),
        R0=sp.factor_terms(R0),
        T1=T1,
        T0=T0,
        Pi=Pi,
        residuals=tuple(residuals),
        matrix=M,
        forcing=f,
    )
