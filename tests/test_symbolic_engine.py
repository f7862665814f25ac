"""The SymPy engine behind the precession equations (gyrodyn.symbolic) and its generated code.

Covered here: the trigonometric normal form, frames and rotation sequences, the Routh-function
derivation on a case derived by hand, the first integral of Merkin 1961, sect. 3, the NumPy code
generator, and the staleness guard for the committed module ``models/_generated/gyroframe.py``.
The gyroframe's equations themselves are checked against Newton-Euler in
``test_gyroframe_newton_euler.py`` and are not re-checked here.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy as sp

from gyrodyn.models._generated import gyroframe as generated
from gyrodyn.models.gyroframe_derivation import (
    SYMBOLS,
    generated_source,
    gyroframe_equations,
    gyroframe_system,
)
from gyrodyn.symbolic.codegen import NumericFunction, python_module
from gyrodyn.symbolic.frames import RotationSequence, cross, dot, elementary_rotation
from gyrodyn.symbolic.precession import Gyro, PrecessionSystem, derive
from gyrodyn.symbolic.simplify import trig_canonical, trig_equal

RNG_SEED = 19610627  # Merkin 1961 was received on 27 VI 1961
a, b, c = sp.symbols("a b c", real=True)
a_dot, b_dot, c_dot = sp.symbols("a_dot b_dot c_dot", real=True)


def _at_random_points(exprs, symbols, n=20, seed=RNG_SEED):
    """Evaluate SymPy expressions at ``n`` random points (uniform in [-3, 3])."""
    f = sp.lambdify(symbols, exprs, "numpy")
    rng = np.random.default_rng(seed)
    return [np.asarray(f(*rng.uniform(-3.0, 3.0, len(symbols))), dtype=float) for _ in range(n)]


# --- trig_canonical / trig_equal ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("lhs", "rhs"),
    [
        (sp.sin(a) ** 2 + sp.cos(a) ** 2, sp.Integer(1)),
        (sp.sin(a) ** 4 - sp.cos(a) ** 4, sp.sin(a) ** 2 - sp.cos(a) ** 2),
        (sp.sin(a) ** 3, sp.sin(a) - sp.sin(a) * sp.cos(a) ** 2),
        (
            (sp.sin(a) ** 2 + sp.cos(a) ** 2) * sp.sin(b) ** 2 * sp.cos(c),
            sp.cos(c) - sp.cos(b) ** 2 * sp.cos(c),
        ),
        (
            sp.sin(a) ** 2 * sp.sin(b) ** 2 * sp.sin(c) ** 2,
            (1 - sp.cos(a) ** 2) * (1 - sp.cos(b) ** 2) * (1 - sp.cos(c) ** 2),
        ),
        (sp.tan(a + b) * (1 - sp.tan(a) * sp.tan(b)), sp.tan(a) + sp.tan(b)),
    ],
    ids=["pythagoras", "fourth-powers", "odd-power", "three-angles", "product", "tan-sum"],
)
def test_trig_identities_reduce_to_the_same_normal_form(lhs, rhs):
    """Equal trigonometric polynomials have identical normal forms (module docstring), so the
    difference reduces to exactly 0 without the sympy.simplify fallback of trig_equal."""
    assert trig_canonical(lhs - rhs) == 0
    assert trig_canonical(lhs) == trig_canonical(rhs)
    assert trig_equal(lhs, rhs)


@pytest.mark.parametrize(
    ("lhs", "rhs"),
    [
        (sp.sin(a) ** 2 + sp.cos(a) ** 2, 1 + sp.sin(a) * sp.cos(b) / 10**6),
        (sp.sin(a) ** 4 - sp.cos(a) ** 4, sp.sin(a) ** 2 - sp.cos(b) ** 2),
        (sp.sin(a) ** 2 * sp.sin(b), sp.sin(b) - sp.cos(a) ** 2 * sp.sin(a)),
    ],
    ids=["small-term", "wrong-angle", "swapped-factor"],
)
def test_perturbed_identities_are_not_equal(lhs, rhs):
    """A perturbed identity keeps a non-zero normal form, and trig_equal says False."""
    assert trig_canonical(lhs - rhs) != 0
    assert not trig_equal(lhs, rhs)


def test_tan_is_outside_the_normal_form_but_trig_equal_falls_back():
    """The normal form covers polynomials in sin and cos (tan only through the addition
    formula): tan(a) cos(a) - sin(a) keeps a non-zero normal form, and trig_equal decides it
    through its sympy.simplify fallback."""
    assert trig_canonical(sp.tan(a) * sp.cos(a) - sp.sin(a)) != 0
    assert trig_equal(sp.tan(a) * sp.cos(a), sp.sin(a))
    assert not trig_equal(sp.tan(a) * sp.cos(a), sp.sin(b))


def test_normal_form_has_no_sine_powers_and_is_numerically_unchanged():
    """The normal form has sin only to the first power and is the same function (checked at
    random points to rounding, 1e-13 of the terms' size ~ 10)."""
    expr = (sp.sin(a) + sp.cos(b)) ** 5 * sp.sin(c) ** 3 - sp.sin(a) ** 6 * sp.cos(c)
    canon = trig_canonical(expr)
    powers = [p for p in canon.atoms(sp.Pow) if isinstance(p.base, sp.sin)]
    assert powers == []
    for x, y in zip(
        _at_random_points(expr, (a, b, c)), _at_random_points(canon, (a, b, c)), strict=True
    ):
        assert abs(x - y) <= 1e-12


# --- Frames ---------------------------------------------------------------------------------------


def test_elementary_rotations_are_passive_and_turn_anticlockwise():
    """Rows are the new axes in old components: about z by a, the new x axis is (cos a, sin a, 0)
    (turned towards the old y), the old x axis has new components (cos a, -sin a, 0)."""
    ca, sa = sp.cos(a), sp.sin(a)
    assert elementary_rotation("z", a) == sp.Matrix([[ca, sa, 0], [-sa, ca, 0], [0, 0, 1]])
    assert elementary_rotation("x", a) == sp.Matrix([[1, 0, 0], [0, ca, sa], [0, -sa, ca]])
    assert elementary_rotation("y", a) == sp.Matrix([[ca, 0, -sa], [0, 1, 0], [sa, 0, ca]])
    # composition about one axis adds the angles
    for axis in "xyz":
        product = elementary_rotation(axis, a) * elementary_rotation(axis, b)
        diff = product - elementary_rotation(axis, a + b).applyfunc(sp.expand_trig)
        assert all(trig_canonical(e) == 0 for e in diff)


def test_cross_and_dot_basics():
    x, y, z = sp.eye(3).col(0), sp.eye(3).col(1), sp.eye(3).col(2)
    assert cross(x, y) == z and cross(y, z) == x and cross(z, x) == y
    p = sp.Matrix(sp.symbols("p0:3"))
    q = sp.Matrix(sp.symbols("q0:3"))
    assert (cross(p, q) + cross(q, p)).expand() == sp.zeros(3, 1)
    assert sp.expand(dot(p, cross(p, q))) == 0
    assert sp.expand(dot(q, cross(p, q))) == 0
    assert dot(p, q) == p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
    # Lagrange's identity |p x q|^2 = |p|^2 |q|^2 - (p.q)^2
    pxq = cross(p, q)
    assert sp.expand(dot(pxq, pxq) - dot(p, p) * dot(q, q) + dot(p, q) ** 2) == 0


SEQUENCES = {
    "merkin-zxy": (("z", a), ("x", b), ("y", c)),  # Merkin 1961, Fig. 3
    "euler-zxz": (("z", a), ("x", b), ("z", c)),
    "tait-bryan-xyz": (("x", a), ("y", b), ("z", c)),
}


@pytest.mark.parametrize("steps", SEQUENCES.values(), ids=SEQUENCES.keys())
def test_rotation_matrix_is_proper_orthonormal(steps):
    C = RotationSequence(steps).matrix
    assert all(trig_canonical(e) == 0 for e in C * C.T - sp.eye(3))
    assert trig_canonical(C.det()) == 1


@pytest.mark.parametrize("steps", SEQUENCES.values(), ids=SEQUENCES.keys())
def test_relative_rate_is_the_skew_part_of_minus_Cdot_CT(steps):
    """dC/dt = -[omega_r]x C (body components), with dC/dt by the chain rule: -dC/dt C^T is
    skew and its axial vector is what relative_rate sums from the elementary rates."""
    seq = RotationSequence(steps)
    rates = {a: a_dot, b: b_dot, c: c_dot}
    C = seq.matrix
    C_dot = sum((sp.diff(C, q) * rates[q] for q in (a, b, c)), sp.zeros(3, 3))
    W = -C_dot * C.T
    assert all(trig_canonical(e) == 0 for e in W + W.T)
    axial = sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])
    omega = seq.relative_rate(rates)
    assert all(trig_canonical(e) == 0 for e in axial - omega)
    # the check can fail: adding the rates about the axes' own labels, without carrying each
    # through the later rotations, does not give the body's rate
    naive = sp.zeros(3, 1)
    for axis, angle in steps:
        naive["xyz".index(axis)] += rates[angle]
    assert any(trig_canonical(e) != 0 for e in axial - naive)


def test_merkin_table_4_7_and_rates_4_9():
    """The direction cosines and relative rates of Merkin 1961, table (4.7) and eq. (4.9)."""
    seq = RotationSequence(SEQUENCES["merkin-zxy"])
    ca, sa, cb, sb, cg, sg = (f(x) for x in (a, b, c) for f in (sp.cos, sp.sin))
    table = sp.Matrix(
        [
            [ca * cg - sa * sb * sg, sa * cg + ca * sb * sg, -cb * sg],
            [-sa * cb, ca * cb, sb],
            [ca * sg + sa * sb * cg, sa * sg - ca * sb * cg, cb * cg],
        ]
    )
    assert all(trig_canonical(e) == 0 for e in seq.matrix - table)
    rates_4_9 = sp.Matrix(
        [-a_dot * cb * sg + b_dot * cg, a_dot * sb + c_dot, a_dot * cb * cg + b_dot * sg]
    )
    omega = seq.relative_rate({a: a_dot, b: b_dot, c: c_dot})
    assert all(trig_canonical(e) == 0 for e in omega - rates_4_9)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_single_axis_rotation_rate(axis):
    omega = RotationSequence(((axis, a),)).relative_rate({a: a_dot})
    expected = sp.zeros(3, 1)
    expected["xyz".index(axis)] = a_dot
    assert omega == expected


# --- derive: a gyroscopic pendulum on a moving, turning base, derived by hand ---------------


H, F, arm, m, W_base = sp.symbols("H F l m W", positive=True)
u, u_dot = sp.symbols("u u_dot", real=True)


def _pendulum(**changes) -> PrecessionSystem:
    """One rotor, spin axis along the body z (H up), in a two-axis gimbal: the body is reached by
    a about the trihedron's x, then b about the new y. The centre of mass is l below O. O moves
    at u(t) along x0 and the trihedron turns at the constant rate W about z0 (up)."""
    system = PrecessionSystem(
        name="gyroscopic pendulum",
        coordinates=(a, b),
        velocities=(a_dot, b_dot),
        rotation=RotationSequence((("x", a), ("y", b))),
        trihedron_rate=sp.Matrix([0, 0, W_base]),
        suspension_velocity=sp.Matrix([u, 0, 0]),
        mass=m,
        centre_of_mass=sp.Matrix([0, 0, -arm]),
        gyros=(Gyro(H, sp.Matrix([0, 0, 1])),),
        gravity=F,
        time_functions={u: u_dot},
    )
    return dataclasses.replace(system, **changes)


@pytest.fixture(scope="module")
def pendulum():
    return derive(_pendulum())


def test_routh_terms_of_the_pendulum_by_hand(pendulum):
    """By hand, with the body z axis (sin b, -cos b sin a, cos a cos b) in trihedron components,
    omega_r = a' x0 + b' y' and r_c x v = (0, -l u cos a cos b, -l u sin a cos b) (trihedron):

    * R1 + R0 = H (omega_e + omega_r) . z = H a' sin b + H W cos a cos b;
    * T1 = m omega_r . (r_c x v) = -m l u b' cos b;
    * T0 = m u^2/2 + m omega_e . (r_c x v) = m u^2/2 - m l W u sin a cos b;
    * Pi = F * height of the centre of mass = -F l cos a cos b (Merkin 1961, (2.3), (4.15))."""
    ca, sa, cb, sb = sp.cos(a), sp.sin(a), sp.cos(b), sp.sin(b)
    by_hand = {
        "R1": H * a_dot * sb,
        "R0": H * W_base * ca * cb,
        "T1": -m * arm * u * b_dot * cb,
        "T0": m * u**2 / 2 - m * arm * W_base * u * sa * cb,
        "Pi": -F * arm * ca * cb,
    }
    for name, expected in by_hand.items():
        assert trig_equal(getattr(pendulum, name), expected), name


def test_precession_equations_of_the_pendulum_by_hand(pendulum):
    """Lagrange with L = T1 + T0 + R1 + R0 - Pi (from the terms above), by hand:

    e_a = H b' cos b + (F l + H W) sin a cos b + m l W u cos a cos b,
    e_b = -H a' cos b + (F l + H W) cos a sin b - m l W u sin a sin b - m l u' cos b.

    The gyroscopic coupling H W adds to the pendulous moment F l; -m l u' cos b is the moment of
    the inertial force of O's acceleration. Linearized at u = W = 0 this is the classical
    precession of a heavy gyroscope, H a' = F l b, H b' = -F l a."""
    ca, sa, cb, sb = sp.cos(a), sp.sin(a), sp.cos(b), sp.sin(b)
    k = F * arm + H * W_base
    e_a = H * b_dot * cb + k * sa * cb + m * arm * W_base * u * ca * cb
    e_b = -H * a_dot * cb + k * ca * sb - m * arm * W_base * u * sa * sb - m * arm * u_dot * cb
    assert trig_equal(pendulum.residuals[0], e_a)
    assert trig_equal(pendulum.residuals[1], e_b)
    assert not trig_equal(pendulum.residuals[1], e_b + m * arm * u_dot * cb)  # can fail
    assert pendulum.matrix == sp.Matrix([[0, H * cb], [-H * cb, 0]])
    forcing = [-e_a.subs(b_dot, 0), -e_b.subs(a_dot, 0)]
    assert all(trig_equal(f, g) for f, g in zip(pendulum.forcing, forcing, strict=True))
    assert trig_equal(pendulum.pfaffian_determinant, H**2 * cb**2)
    a_rate, b_rate = pendulum.velocities_explicit
    assert trig_equal(b_rate, -(k * sa + m * arm * W_base * u * ca) / H)
    assert trig_equal(
        a_rate * H * cb, k * ca * sb - m * arm * W_base * u * sa * sb - m * arm * u_dot * cb
    )


def test_casing_consistency_check():
    """A gyro's axis that depends on a coordinate must move as its casing rate says."""
    e, e_dot = SYMBOLS.eps, SYMBOLS.eps_dot
    z = sp.Matrix([0, 0, 1])
    axis = sp.Matrix([sp.sin(e), sp.cos(e), 0])  # turns about -z as e grows
    base = _pendulum(coordinates=(a, b, e), velocities=(a_dot, b_dot, e_dot))
    for gyro in (Gyro(H, axis, z, -e_dot), Gyro(H, axis, -z, e_dot)):  # two right descriptions
        eqs = derive(dataclasses.replace(base, gyros=(gyro,)))
        assert len(eqs.residuals) == 3
    for gyro in (Gyro(H, axis, z, e_dot), Gyro(H, axis), Gyro(H, axis, z, -2 * e_dot)):
        with pytest.raises(ValueError, match="gyros\\[0\\]: d\\(axis\\)/dt"):
            derive(dataclasses.replace(base, gyros=(gyro,)))
    # the gyroframe's second gyro with the casing sign of the first
    frame = gyroframe_system("design")
    g1, g2 = frame.gyros
    wrong = dataclasses.replace(g2, casing_rate=-g2.casing_rate)
    with pytest.raises(ValueError, match="gyros\\[1\\]"):
        derive(dataclasses.replace(frame, gyros=(g1, wrong)))


def test_system_contract_is_enforced():
    with pytest.raises(ValueError, match="one velocity per coordinate"):
        _pendulum(velocities=(a_dot,))
    with pytest.raises(ValueError, match="not among the coordinates"):
        _pendulum(rotation=RotationSequence((("x", a), ("y", c))))


# --- The first integral, Merkin 1961, sect. 3 and sect. 7 -------------------------------------


def _energy_balance(eqs):
    """sum_j q'_j e_j - sum_j dV/dq_j q'_j with v, omega held constant (v' = omega' = 0).

    Merkin 1961, sect. 3: multiplying the equations by q'_j and summing, the R1, T1 terms cancel
    (they are linear and homogeneous in q'), leaving dV/dt for V = Pi - T0 - R0 (3.2). So along
    solutions (e_j = 0) dV/dt = -(this expression) + sum_j q'_j e_j = -(this expression)."""
    s = SYMBOLS
    V = eqs.first_integral
    total = sum((qd * e for qd, e in zip(s.velocities, eqs.residuals, strict=True)), sp.Integer(0))
    total -= sum((sp.diff(V, q) * qd for q, qd in zip(s.coordinates, s.velocities, strict=True)))
    return total


def test_first_integral_is_conserved_for_constant_v_and_omega():
    """Undamped design gyroframe, v' = omega' = 0: the balance vanishes identically, i.e.
    V = Pi - T0 - R0 is a first integral (Merkin 1961, eqs. (3.2), (6.4))."""
    s = SYMBOLS
    balance = _energy_balance(gyroframe_equations("design"))
    assert trig_canonical(balance.subs({s.v_dot: 0, s.omega_dot: 0})) == 0


def test_first_integral_fails_when_v_changes():
    """With v' != 0 the balance is left with exactly dL1/dv v' = T1 v'/v (T1 = m l v (...)
    is the only velocity-linear term with v in it; R1 has none): V is not conserved."""
    s = SYMBOLS
    eqs = gyroframe_equations("design")
    balance = _energy_balance(eqs).subs(s.omega_dot, 0)
    assert trig_canonical(balance) != 0
    assert trig_equal(balance, eqs.T1 * s.v_dot / s.v)


def test_damping_dissipates_the_first_integral():
    """With Q_j = -d_j q'_j (Merkin 1961, sect. 7) the balance is sum_j d_j q'_j^2, so along
    solutions dV/dt = -(a alpha'^2 + b beta'^2 + c gamma'^2 + d eps'^2)."""
    s = SYMBOLS
    balance = _energy_balance(gyroframe_equations("design", damping=True))
    balance = balance.subs({s.v_dot: 0, s.omega_dot: 0})
    dissipation = sum(d * qd**2 for d, qd in zip(s.damping, s.velocities, strict=True))
    assert trig_canonical(balance) != 0
    assert trig_equal(balance, dissipation)


def test_pfaffian_determinant_of_the_gyroframe():
    """det M = 16 H^4 sin^2(eps) cos^2(eps) cos^2(beta) (undamped): singular at gimbal lock and
    where the gyro axes coincide or are opposed (the model's check_regular)."""
    s = SYMBOLS
    expected = 16 * s.H**4 * sp.sin(s.eps) ** 2 * sp.cos(s.eps) ** 2 * sp.cos(s.beta) ** 2
    assert trig_equal(gyroframe_equations("design").pfaffian_determinant, expected)
    # with damping det M has further terms (the normal form of the difference is not 0)
    damped = gyroframe_equations("design", damping=True).matrix.det()
    assert trig_canonical(damped - expected) != 0


# --- Code generation ----------------------------------------------------------------------------

x, y, z = sp.symbols("x y z", real=True)
TEST_FUNCTIONS = [
    NumericFunction(
        "scalars",
        (x, y, z),
        (sp.sin(x) * sp.exp(y / 3) + x**2 / (1 + y**2), sp.cos(x - z) ** 3 * sp.sqrt(1 + z**2)),
        "Two scalar outputs.",
    ),
    NumericFunction(
        "constant_and_linear", (x, y, z), (sp.Rational(3, 2), x + 2 * y), "Constant output."
    ),
    NumericFunction(
        "matrix2",
        (x, y, z),
        sp.Matrix([[sp.cos(x) * y, 0], [sp.atan2(y, z), sp.tan(x) ** 2 + z]]),
        "A 2x2 matrix with a zero entry.",
    ),
]


@pytest.fixture(scope="module")
def test_module():
    src = python_module(TEST_FUNCTIONS, title="Test module.", regenerate="nothing to do")
    namespace: dict = {}
    exec(compile(src, "<generated>", "exec"), namespace)
    return src, namespace


def test_generated_module_compiles_and_is_self_describing(test_module):
    src, ns = test_module
    assert ns["__all__"] == ["scalars", "constant_and_linear", "matrix2"]
    assert "Regenerate with: nothing to do" in src
    assert "Arguments, in order: x, y, z." in ns["scalars"].__doc__


def _relative_error(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    return np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))


def test_generated_code_matches_lambdify(test_module):
    """At random points, the CSE-printed code equals sympy.lambdify to 1e-13 relative: both
    evaluate the same operations in double precision, differing only by the order of a few
    roundings (~1e-16 each) on well-conditioned expressions."""
    _, ns = test_module
    rng = np.random.default_rng(RNG_SEED)
    for fn in TEST_FUNCTIONS:
        outputs = list(fn.outputs) if isinstance(fn.outputs, sp.MatrixBase) else fn.outputs
        ref = sp.lambdify(fn.arguments, outputs, "numpy")
        for _ in range(50):
            point = rng.uniform(-1.4, 1.4, 3)
            got = np.asarray(ns[fn.name](*point), dtype=float).ravel()
            assert _relative_error(got, ref(*point)) <= 1e-13, fn.name


def test_generated_code_broadcasts(test_module):
    """Arguments of shapes (5, 1), (3,) and () broadcast to (5, 3); matrices get (5, 3, 2, 2);
    constants are broadcast too; every element equals the scalar call."""
    _, ns = test_module
    rng = np.random.default_rng(RNG_SEED + 1)
    X, Y, Z = rng.uniform(-1, 1, (5, 1)), rng.uniform(-1, 1, 3), 0.25
    s1, s2 = ns["scalars"](X, Y, Z)
    k, lin = ns["constant_and_linear"](X, Y, Z)
    M = ns["matrix2"](X, Y, Z)
    assert s1.shape == s2.shape == k.shape == lin.shape == (5, 3)
    assert M.shape == (5, 3, 2, 2)
    assert np.all(k == 1.5) and np.all(M[..., 0, 1] == 0)
    for i in range(5):
        for j in range(3):
            one = ns["scalars"](X[i, 0], Y[j], Z)
            assert one[0] == s1[i, j] and one[1] == s2[i, j]
            np.testing.assert_array_equal(ns["matrix2"](X[i, 0], Y[j], Z), M[i, j])


def test_codegen_refuses_free_symbols_and_unknown_functions():
    with pytest.raises(ValueError, match=r"bad: symbols \['z'\] are not arguments"):
        python_module([NumericFunction("bad", (x, y), (x + z,), "")], title="t", regenerate="r")
    N = sp.Function("N")
    with pytest.raises(NotImplementedError):
        python_module([NumericFunction("bad", (x,), (N(x),), "")], title="t", regenerate="r")


# --- The committed generated module is the derivation's (staleness guard) --------------------

STATE = SYMBOLS.coordinates
INPUTS = (SYMBOLS.v, SYMBOLS.v_dot, SYMBOLS.omega)
PARAMS = (SYMBOLS.H, SYMBOLS.m, SYMBOLS.l, SYMBOLS.F, SYMBOLS.R, SYMBOLS.kappa)
N_STALE = 60


def _random_gyroframe_points(n=N_STALE, seed=RNG_SEED + 2):
    """States away from the singular set (|cos beta|, |sin eps|, |cos eps| >= ~0.2) and
    parameters over the ranges of real instruments; every symbol of the generated code."""
    rng = np.random.default_rng(seed)
    s = SYMBOLS
    mass = rng.uniform(1.0, 30.0, n)
    eps = rng.uniform(0.2, np.pi / 2 - 0.2, n) * rng.choice([-1.0, 1.0], n)
    return {
        s.alpha: rng.uniform(-np.pi, np.pi, n),
        s.beta: rng.uniform(-1.3, 1.3, n),
        s.gamma: rng.uniform(-np.pi, np.pi, n),
        s.eps: eps + rng.choice([0.0, np.pi], n),
        s.v: rng.uniform(1.0, 500.0, n),
        s.v_dot: rng.uniform(-1.0, 1.0, n),
        s.omega: rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-6, -2, n),
        s.H: rng.uniform(1.0, 30.0, n),
        s.m: mass,
        s.l: 10.0 ** rng.uniform(-3, -2, n),
        s.F: mass * rng.uniform(9.7, 9.9, n),
        s.R: rng.uniform(6.3e6, 6.4e6, n),
        s.kappa: rng.uniform(0.5, 2.0, n),
        **{d: rng.uniform(0.0, 5.0, n) for d in s.damping},  # N m s
    }


def _reference(exprs, args, points):
    """(values, scales), shape (n, len(exprs)): lambdified expressions, and for each the sum of
    the absolute values of its numerator's terms over |denominator|, which bounds the rounding
    of any evaluation order (a few hundred operations * 1.1e-16 < 1e-13 of it)."""
    exprs = [sp.sympify(e) for e in exprs]
    scales = []
    for e in exprs:
        num, den = sp.fraction(e)
        scales.append(sp.Add(*[sp.Abs(t) for t in sp.Add.make_args(sp.expand(num))]) / sp.Abs(den))
    f = sp.lambdify(args, exprs, "numpy")
    g = sp.lambdify(args, scales, "numpy")
    values = [points[a] for a in args]
    n = len(values[0])
    as_array = [np.broadcast_to(np.asarray(r, float), (n,)) for r in f(*values)]
    scale_array = [np.broadcast_to(np.asarray(r, float), (n,)) for r in g(*values)]
    return np.stack(as_array, axis=-1), np.stack(scale_array, axis=-1)


def _assert_agrees(got, exprs, args, points, rtol=1e-12):
    want, scale = _reference(exprs, args, points)
    got = np.asarray(got, float).reshape(want.shape)
    bad = np.abs(got - want) > rtol * scale
    assert not bad.any(), f"{np.count_nonzero(bad)} mismatches, first at {np.argwhere(bad)[0]}"


@pytest.fixture(scope="module")
def points():
    return _random_gyroframe_points()


def _call(fn, args, points):
    return fn(*(points[a] for a in args))


def test_committed_matrix_and_forcing_are_the_derivation(points):
    """1e-12 of the summed term sizes: rounding alone is ~1e-14 of it (see _reference)."""
    s = SYMBOLS
    eqs = gyroframe_equations("design", damping=True)
    args_m = (*STATE, *PARAMS, *s.damping)
    _assert_agrees(_call(generated.matrix, args_m, points), list(eqs.matrix), args_m, points)
    args_f = (*STATE, *INPUTS, *PARAMS)
    forcing = np.stack(_call(generated.forcing, args_f, points), axis=-1)
    _assert_agrees(forcing, list(eqs.forcing), args_f, points)


def test_staleness_check_can_fail(points):
    """A stale module, e.g. one generated with the arm 1e-9 longer, is caught."""
    s = SYMBOLS
    eqs = gyroframe_equations("design", damping=True)
    args_f = (*STATE, *INPUTS, *PARAMS)
    forcing = np.stack(_call(generated.forcing, args_f, points), axis=-1)
    stale = [f.subs(s.l, s.l * (1 + sp.Rational(1, 10**9))) for f in eqs.forcing]
    with pytest.raises(AssertionError, match="mismatches"):
        _assert_agrees(forcing, stale, args_f, points)


def test_committed_first_integral_and_hessian_are_the_derivation(points):
    s = SYMBOLS
    V = gyroframe_equations("design").first_integral
    args = (*STATE, *INPUTS, *PARAMS)
    _assert_agrees(_call(generated.first_integral, args, points)[0], [V], args, points)
    reduced = _call(generated.first_integral_reduced, args, points)[0]
    _assert_agrees(reduced, [V + s.m * s.v**2 / 2], args, points)
    hess = _call(generated.first_integral_hessian, args, points)
    assert hess.shape == (N_STALE, 4, 4)
    _assert_agrees(hess, list(sp.hessian(V, STATE)), args, points)


def test_committed_undamped_velocities_are_the_derivation(points):
    """The explicit q' = M^-1 f (undamped, solved symbolically), and they do solve M q' = f of
    the undamped equations (to rounding, 1e-12 of |M| |q'|)."""
    s = SYMBOLS
    eqs = gyroframe_equations("design")
    args = (*STATE, *INPUTS, *PARAMS)
    qd = np.stack(_call(generated.velocities_undamped, args, points), axis=-1)
    _assert_agrees(qd, list(eqs.velocities_explicit), args, points)
    zero = {d: np.zeros(N_STALE) for d in s.damping}
    M = _call(generated.matrix, (*STATE, *PARAMS, *s.damping), {**points, **zero})
    f = np.stack(_call(generated.forcing, args, points), axis=-1)
    residual = np.einsum("nij,nj->ni", M, qd) - f
    size = np.einsum("nij,nj->ni", np.abs(M), np.abs(qd)) + np.abs(f)
    assert np.all(np.abs(residual) <= 1e-12 * size)


def test_generated_source_compiles_and_defines_the_committed_functions():
    src = generated_source()
    namespace: dict = {}
    exec(compile(src, "<gyroframe generated>", "exec"), namespace)
    assert namespace["__all__"] == generated.__all__
    for name in generated.__all__:
        assert callable(namespace[name])
