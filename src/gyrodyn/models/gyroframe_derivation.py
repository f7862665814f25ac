"""Symbolic derivation of the gyroframe (gyro-horizon-compass), Merkin 1961, sects. 4-6.

The frame carries two gyros of equal angular momentum H whose casings turn about axes parallel
to the frame's z axis; the spin axes lie in the frame's xy plane at angles +eps and -eps from
its y axis (Fig. 2; Ishlinsky 1956). A spring mechanism applies the torque -N(eps) about the
casing axes. The frame is suspended at O, moving over a spherical Earth; its centre of mass is
a distance l below O on the z axis.

Reference trihedron x0 y0 z0 (Fig. 1): z0 up, x0 along the absolute velocity v of O, y0 to the
left of it; its absolute rate has components ``(0, v/R, omega)``, eqs. (4.5), (4.6). The frame
is reached by alpha about z0, beta about the node x', gamma about the frame's y (Fig. 3, table
(4.7)). Generalized coordinates ``(alpha, beta, gamma, eps)``.

Everything here is derived by :func:`gyrodyn.symbolic.precession.derive`; nothing of the
paper's equations is typed in (the printed forms, for comparison, are in
``gyrodyn.reproduce.merkin1961``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Literal

import sympy as sp

from gyrodyn.errors import InputError
from gyrodyn.symbolic.codegen import NumericFunction, python_module
from gyrodyn.symbolic.frames import RotationSequence
from gyrodyn.symbolic.precession import Gyro, PrecessionEquations, PrecessionSystem, derive
from gyrodyn.symbolic.simplify import trig_canonical

__all__ = [
    "GENERATED_MODULE",
    "SYMBOLS",
    "GyroframeSymbols",
    "QuadraticForm",
    "SylvesterMinor",
    "generated_source",
    "gyroframe_equations",
    "gyroframe_system",
    "latex_equations",
    "quadratic_form",
    "sylvester_conditions",
]

#: Where the generated NumPy code lives (relative to the package) and how to regenerate it.
GENERATED_MODULE = "gyrodyn/models/_generated/gyroframe.py"
REGENERATE = "gyrodyn derive gyroframe --python > src/" + GENERATED_MODULE


@dataclass(frozen=True)
class GyroframeSymbols:
    """The SymPy symbols of the gyroframe derivation (SI units in the numeric code)."""

    alpha: sp.Symbol = sp.Symbol("alpha")
    beta: sp.Symbol = sp.Symbol("beta")
    gamma: sp.Symbol = sp.Symbol("gamma")
    eps: sp.Symbol = sp.Symbol("epsilon")
    alpha_dot: sp.Symbol = sp.Symbol("alpha_dot")
    beta_dot: sp.Symbol = sp.Symbol("beta_dot")
    gamma_dot: sp.Symbol = sp.Symbol("gamma_dot")
    eps_dot: sp.Symbol = sp.Symbol("epsilon_dot")
    delta: sp.Symbol = sp.Symbol("delta")
    eps0: sp.Symbol = sp.Symbol("epsilon_0", positive=True)
    H: sp.Symbol = sp.Symbol("H", positive=True)  # N m s, each gyro
    m: sp.Symbol = sp.Symbol("m", positive=True)  # kg, whole frame
    l: sp.Symbol = sp.Symbol("l", positive=True)  # noqa: E741  (m, centre of mass below O)
    F: sp.Symbol = sp.Symbol("F", positive=True)  # N, attraction of the Earth on the frame
    R: sp.Symbol = sp.Symbol("R", positive=True)  # m, radius of the Earth
    v: sp.Symbol = sp.Symbol("v", positive=True)  # m/s, absolute speed of O, (4.3)
    v_dot: sp.Symbol = sp.Symbol("v_dot", real=True)  # m/s^2
    omega: sp.Symbol = sp.Symbol("omega", real=True)  # rad/s, trihedron rate about z0, (4.6)
    omega_dot: sp.Symbol = sp.Symbol("omega_dot", real=True)
    kappa: sp.Symbol = sp.Symbol("kappa", positive=True)  # spring law / design law (5.1)
    d_alpha: sp.Symbol = sp.Symbol("d_alpha", nonnegative=True)  # N m s, damping (sect. 7)
    d_beta: sp.Symbol = sp.Symbol("d_beta", nonnegative=True)
    d_gamma: sp.Symbol = sp.Symbol("d_gamma", nonnegative=True)
    d_eps: sp.Symbol = sp.Symbol("d_epsilon", nonnegative=True)
    N: sp.Function = sp.Function("N")  # spring torque law N(eps), N m

    @property
    def coordinates(self) -> tuple[sp.Symbol, ...]:
        return (self.alpha, self.beta, self.gamma, self.eps)

    @property
    def velocities(self) -> tuple[sp.Symbol, ...]:
        return (self.alpha_dot, self.beta_dot, self.gamma_dot, self.eps_dot)

    @property
    def damping(self) -> tuple[sp.Symbol, ...]:
        return (self.d_alpha, self.d_beta, self.d_gamma, self.d_eps)

    def latex_names(self) -> dict[sp.Symbol, str]:
        names = {self.eps: r"\varepsilon", self.eps0: r"\varepsilon_0", self.v_dot: r"\dot{v}"}
        for q, qd in zip(self.coordinates, self.velocities, strict=True):
            names[qd] = r"\dot{" + names.get(q, sp.latex(q)) + "}"
        return names


SYMBOLS = GyroframeSymbols()


def design_spring_torque(s: GyroframeSymbols = SYMBOLS) -> sp.Expr:
    """``N(eps) = -kappa (4 H^2 / (m l R)) cos(eps) sin(eps)``: (5.1) for kappa = 1."""
    return -s.kappa * 4 * s.H**2 / (s.m * s.l * s.R) * sp.cos(s.eps) * sp.sin(s.eps)


def gyroframe_system(
    spring: Literal["general", "design"] = "general", *, damping: bool = False
) -> PrecessionSystem:
    """The gyroframe of Fig. 2 as a :class:`PrecessionSystem`.

    Parameters
    ----------
    spring : {"general", "design"}
        ``"general"``: the spring torque is an unspecified function, a non-potential force
        ``Q_eps = -N(eps)`` (4.16); the equations are the paper's (4.17). ``"design"``: the
        law (5.1) scaled by kappa, entered through its potential ``Pi_2 = integral N deps``
        (6.2), so that the first integral (6.4) includes it.
    damping : bool
        Add the dissipative forces ``Q_j = -d_j q'_j`` of sect. 7.
    """
    s = SYMBOLS
    z = sp.Matrix([0, 0, 1])
    # Increasing eps turns gyro 1's axis (sin eps, cos eps, 0) about -z, gyro 2's about +z.
    gyros = (
        Gyro(s.H, sp.Matrix([sp.sin(s.eps), sp.cos(s.eps), 0]), z, -s.eps_dot),
        Gyro(s.H, sp.Matrix([-sp.sin(s.eps), sp.cos(s.eps), 0]), z, s.eps_dot),
    )
    forces: dict = {}
    potential = sp.Integer(0)
    if spring == "general":
        forces[s.eps] = -s.N(s.eps)
    elif spring == "design":
        potential = sp.integrate(design_spring_torque(s), s.eps)
    else:
        raise InputError("spring", f"got {spring!r}", "general or design")
    if damping:
        for q, qd, d in zip(s.coordinates, s.velocities, s.damping, strict=True):
            forces[q] = forces.get(q, 0) - d * qd
    return PrecessionSystem(
        name=f"gyroframe ({spring} spring{', damped' if damping else ''})",
        coordinates=s.coordinates,
        velocities=s.velocities,
        rotation=RotationSequence((("z", s.alpha), ("x", s.beta), ("y", s.gamma))),
        trihedron_rate=sp.Matrix([0, s.v / s.R, s.omega]),
        suspension_velocity=sp.Matrix([s.v, 0, 0]),
        mass=s.m,
        centre_of_mass=sp.Matrix([0, 0, -s.l]),
        gyros=gyros,
        gravity=s.F,
        potential=potential,
        forces=forces,
        time_functions={s.v: s.v_dot, s.omega: s.omega_dot},
    )


@cache
def gyroframe_equations(
    spring: Literal["general", "design"] = "general", damping: bool = False
) -> PrecessionEquations:
    """Derived precession equations of the gyroframe (cached; about 0.2 s)."""
    return derive(gyroframe_system(spring, damping=damping))


@dataclass(frozen=True)
class QuadraticForm:
    """Second-order expansion of ``W = V - V(0)`` about alpha = beta = gamma = delta = 0.

    Attributes
    ----------
    variables : tuple
        ``(alpha, beta, gamma, delta)``, with ``eps = eps0 + delta``.
    hessian : sympy.Matrix
        4x4 Hessian of W at the equilibrium, H eliminated by (6.1): ``W = x^T K x / 2 + ...``.
    gradient : sympy.Matrix
        First derivatives at the equilibrium (zero when (6.1) holds).
    coefficients : dict
        Monomial coefficients of ``x^T K x / 2``: ``"alpha2"`` for alpha^2, ``"alpha_gamma"``
        for alpha*gamma, ...; only those that do not vanish identically.
    """

    variables: tuple[sp.Symbol, ...]
    hessian: sp.Matrix
    gradient: sp.Matrix
    coefficients: dict[str, sp.Expr]


@cache
def quadratic_form() -> QuadraticForm:
    """Expand the first integral (6.4) to second order, as the paper does for (6.5)."""
    s = SYMBOLS
    V = gyroframe_equations("design").first_integral.subs(s.kappa, 1)
    x = (s.alpha, s.beta, s.gamma, s.delta)
    V = V.subs(s.eps, s.eps0 + s.delta)
    at0 = {xi: 0 for xi in x}
    design = {s.H: s.m * s.l * s.v / (2 * sp.cos(s.eps0))}  # (6.1)

    def clean(e):
        return sp.simplify(trig_canonical(sp.expand_trig(e.subs(at0).subs(design))))

    grad = sp.Matrix([clean(sp.diff(V, xi)) for xi in x])
    K = sp.Matrix(4, 4, lambda i, j: clean(sp.diff(V, x[i], x[j])))
    names = ("alpha", "beta", "gamma", "delta")
    coeffs: dict[str, sp.Expr] = {}
    for i in range(4):
        for j in range(i, 4):
            c = sp.simplify(K[i, j] / 2 if i == j else K[i, j])
            if c != 0:
                key = f"{names[i]}2" if i == j else f"{names[i]}_{names[j]}"
                coeffs[key] = c
    return QuadraticForm(x, K, grad, coeffs)


@dataclass(frozen=True)
class SylvesterMinor:
    """A leading principal minor and what its sign depends on.

    Attributes
    ----------
    order : int
        Size k of the minor.
    minor : sympy.Expr
        The minor, factored.
    sign_condition : sympy.Expr
        An expression with the sign of the minor: the minor divided by its factors that are
        positive under the symbols' assumptions (positive symbols, squares, tan(eps0) > 0).
        Sylvester: the form is positive definite iff every ``sign_condition > 0``.
    """

    order: int
    minor: sp.Expr
    sign_condition: sp.Expr


def sylvester_conditions(K: sp.Matrix) -> list[SylvesterMinor]:
    """Sylvester's criterion for ``x^T K x`` applied symbolically, minor by minor."""
    tan_eps0 = sp.Symbol("tan_eps0", positive=True)  # 0 < eps0 < pi/2
    out = []
    for k in range(1, K.shape[0] + 1):
        minor = sp.factor(sp.simplify(K[:k, :k].det()))
        num, den = sp.fraction(sp.together(minor.subs(sp.tan(SYMBOLS.eps0), tan_eps0)))
        condition = sp.Integer(1)
        for part, power_sign in ((num, 1), (den, -1)):
            coeff, factors = sp.factor_list(part)
            condition *= sp.sign(coeff) ** power_sign
            for factor, power in factors:
                if power % 2 == 0 or factor.is_positive:
                    continue
                condition *= factor
        out.append(
            SylvesterMinor(k, minor, sp.expand(condition).subs(tan_eps0, sp.tan(SYMBOLS.eps0)))
        )
    return out


def latex_equations(spring: Literal["general", "design"] = "general") -> list[str]:
    """The four precession equations (4.17) in LaTeX, as ``lhs = 0`` lines."""
    s = SYMBOLS
    eqs = gyroframe_equations(spring)
    names = s.latex_names()
    return [sp.latex(sp.collect(e, [s.H, s.m]), symbol_names=names) + " = 0" for e in eqs.residuals]


def generated_source() -> str:
    """Source of the NumPy module the numeric gyroframe model imports."""
    s = SYMBOLS
    eqs = gyroframe_equations("design", damping=True)
    state = s.coordinates
    inputs = (s.v, s.v_dot, s.omega)
    params = (s.H, s.m, s.l, s.F, s.R, s.kappa)
    V = gyroframe_equations("design").first_integral
    undamped = gyroframe_equations("design")
    hess = sp.hessian(V, state)
    functions = [
        NumericFunction(
            "matrix",
            (*state, *params, *s.damping),
            eqs.matrix,
            "Coefficient matrix M (N m s) of the precession equations M q' = f, shape (..., 4, 4).\n"
            "Gyroscopic (antisymmetric) part from R1, plus diag(d) of sect. 7.",
        ),
        NumericFunction(
            "forcing",
            (*state, *inputs, *params),
            tuple(eqs.forcing),
            "Right-hand side f (N m) of M q' = f: Merkin 1961, eqs. (4.17) with (5.1)*kappa.",
        ),
        NumericFunction(
            "velocities_undamped",
            (*state, *inputs, *params),
            undamped.velocities_explicit,
            "q' = M^-1 f without damping, solved symbolically (rad/s).",
        ),
        NumericFunction(
            "first_integral",
            (*state, *inputs, *params),
            (V,),
            "V = Pi - T0 - R0 (J), Merkin 1961, eqs. (3.2), (6.4); conserved for constant v,\n"
            "omega and no damping.",
        ),
        NumericFunction(
            "first_integral_reduced",
            (*state, *inputs, *params),
            (V + s.m * s.v**2 / 2,),
            "V + m v^2/2 (J): the first integral without its constant term m v^2/2, whose\n"
            "size (~m v^2) would swamp the variation of V in floating point.",
        ),
        NumericFunction(
            "first_integral_hessian",
            (*state, *inputs, *params),
            hess,
            "Hessian of V with respect to (alpha, beta, gamma, eps) (J/rad^2), shape (..., 4, 4).",
        ),
    ]
    return python_module(
        functions,
        title="Gyroframe (Merkin 1961) precession equations, generated from the derivation.",
        regenerate=REGENERATE,
    )
