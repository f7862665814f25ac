"""The numeric gyroframe model (Merkin 1961): inputs, equations, stability, simulation, voyage.

``gyrodyn.models.gyroframe`` evaluates code generated from the derivation (checked against it in
``test_symbolic_engine.py`` and against Newton-Euler in ``test_gyroframe_newton_euler.py``);
here the numeric layer on top: input checks, the linear solve, the first integral and its
quadratic form (6.5), the stability boundary omega = nu (6.6)-(6.7) and sect. 7, the
simulations, the voyage kinematics (4.3)-(4.6) and the turn-rate limits built on them.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models._generated import gyroframe as generated
from gyrodyn.models.gyroframe import (
    Gyroframe,
    SimulationStatus,
    TrihedronMotion,
    simulate_gyroframe,
)
from gyrodyn.models.gyroframe_turns import trihedron_rate_on_turn, turn_rate_limits
from gyrodyn.scenarios.kinematics import gyroframe_trihedron
from gyrodyn.scenarios.ship import Leg, Maneuver

RNG_SEED = 1961
FRAME = Gyroframe()  # H = 10 N m s, m = 10 kg, l = 3.75 mm: settles below 533 m/s
V_ABS = 350.0  # m/s, absolute speed of a ship at latitude ~41 deg
EPS = np.finfo(float).eps


def _params(frame: Gyroframe) -> tuple[float, ...]:
    """Argument tail (H, m, l, F, R, kappa) of the generated functions."""
    return (
        frame.H_N_m_s,
        frame.mass_kg,
        frame.arm_m,
        frame.attraction_N,
        frame.earth.radius_m,
        frame.spring_scale,
    )


def _nu(v=V_ABS, frame=FRAME) -> float:
    return float(frame.nu_rad_s(v))


# --- Bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "label", "allowed"),
    [
        ("H_N_m_s", "H", "H > 0 N*m*s"),
        ("mass_kg", "mass", "mass > 0 kg"),
        ("arm_m", "arm", "arm > 0 mm"),
        ("spring_scale", "spring scale kappa", "a finite number > 0"),
    ],
)
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf], ids=["0", "neg", "nan", "inf"])
def test_non_positive_or_non_finite_parameters_are_refused(name, label, allowed, value):
    """The frame's ranges are its parameter space's (the CLI's --H, --mass, --arm)."""
    with pytest.raises(InputError, match=re.escape(label)) as info:
        Gyroframe(**{name: value})
    assert info.value.parameter == label
    assert allowed in str(info.value)


@pytest.mark.parametrize(
    "damping", [(0.0, -0.1, 0.0, 0.0), (math.nan, 0.0, 0.0, 0.0), (1.0, 1.0, 1.0)]
)
def test_bad_damping_is_refused(damping):
    with pytest.raises(InputError, match=r"damping: .*four finite numbers >= 0"):
        Gyroframe(damping_N_m_s=damping)
    with pytest.raises(InputError, match="damping"):
        FRAME.with_damping((*damping[:3], -1.0))


@pytest.mark.parametrize("factor", [1.0001, 1.5])
def test_too_fast_for_the_frame(factor):
    """(6.1) 2H cos(eps0) = m l v has no solution for m l v >= 2H."""
    v = factor * FRAME.max_speed_m_s
    with pytest.raises(InputError, match="too fast") as info:
        FRAME.eps0_rad(v)
    assert info.value.parameter == "speed"
    with pytest.raises(InputError, match="too fast"):
        FRAME.eps0_rad([300.0, v])  # one bad element refuses the batch
    with pytest.raises(InputError, match="too fast"):
        FRAME.equilibrium(v)
    assert FRAME.eps0_rad(0.999 * FRAME.max_speed_m_s) > 0


@pytest.mark.parametrize(
    ("state", "condition"),
    [
        ((0.0, math.pi / 2, 0.0, 1.0), "cos(beta) = 0"),
        ((0.0, -math.pi / 2, 0.0, 1.0), "cos(beta) = 0"),
        ((0.0, 0.1, 0.0, 0.0), "sin(eps) = 0"),
        ((0.0, 0.1, 0.0, math.pi), "sin(eps) = 0"),
        ((0.0, 0.1, 0.0, math.pi / 2), "cos(eps) = 0"),
    ],
)
def test_check_regular_refuses_singular_configurations(state, condition):
    with pytest.raises(InputError, match=re.escape(condition)):
        Gyroframe.check_regular(state)
    batch = np.array([(0.1, 0.2, 0.3, 1.0), state])
    with pytest.raises(InputError, match=re.escape(condition)):
        Gyroframe.check_regular(batch)
    Gyroframe.check_regular(np.add(state, (0.0, 1e-3, 0.0, 1e-3)))  # close is allowed


def test_mistuned_spring_has_no_equilibrium():
    """With kappa != 1, (4.17) at alpha = beta = gamma = 0 asks for two different eps (sect. 5)."""
    mistuned = Gyroframe(spring_scale=1.1)
    for call in (
        lambda: mistuned.equilibrium(V_ABS),
        lambda: mistuned.hessian(V_ABS, 1e-4),
        lambda: mistuned.perturbation_energy_J([0, 0, 0, 1.0], V_ABS, 1e-4),
    ):
        with pytest.raises(InputError, match="spring scale"):
            call()


def test_simulation_refuses_a_voyage_that_becomes_too_fast():
    """A frame good to 480 m/s; the ship heads East on the equator (v = R u + 5 = 470 m/s,
    (4.3)) and speeds up by 20 m/s after 100 s: refused before integrating."""
    frame = Gyroframe(H_N_m_s=FRAME.mass_kg * FRAME.arm_m * 480.0 / 2)
    voyage = Maneuver.sequence(
        0.0, 5.0, math.pi / 2, [Leg.straight(100.0), Leg.change_speed(20.0, 200.0)]
    )
    v0 = TrihedronMotion.from_maneuver(voyage)(0.0)[0]
    assert v0 < frame.max_speed_m_s  # fine at the start
    with pytest.raises(InputError, match="too fast"):
        simulate_gyroframe(frame, voyage, 400.0, n_output=41)
    simulate_gyroframe(frame, voyage, 20.0, n_output=3)  # the first leg is fine


# --- Equations ------------------------------------------------------------------------------


def _random_states(rng, shape):
    """States with |cos beta|, |sin eps|, |cos eps| >= 0.2 (cond(M) <~ 1e2)."""
    eps = rng.uniform(0.2, math.pi / 2 - 0.2, shape) * rng.choice([-1.0, 1.0], shape)
    return np.stack(
        [
            rng.uniform(-math.pi, math.pi, shape),
            rng.uniform(-1.3, 1.3, shape),
            rng.uniform(-math.pi, math.pi, shape),
            eps + rng.choice([0.0, math.pi], shape),
        ],
        axis=-1,
    )


def test_numeric_solve_equals_the_generated_explicit_velocities():
    """np.linalg.solve(M, f) against the symbolic M^-1 f: the solve loses cond(M) <~ 30 times
    the rounding of M and f (~1e-16 of their terms), so 1e-13 of the |M^-1| |f| scale."""
    rng = np.random.default_rng(RNG_SEED)
    n = 200
    states = _random_states(rng, (n,))
    v = rng.uniform(100.0, 500.0, n)
    v_dot = rng.uniform(-1.0, 1.0, n)
    omega = rng.uniform(-1e-3, 1e-3, n)
    got = FRAME.velocities(states, v, v_dot, omega)
    want = np.stack(
        generated.velocities_undamped(*states.T, v, v_dot, omega, *_params(FRAME)), axis=-1
    )
    M = FRAME.matrix(states)
    f = FRAME.forcing(states, v, v_dot, omega)
    scale = np.linalg.norm(np.linalg.inv(M), axis=(-2, -1)) * np.linalg.norm(f, axis=-1)
    assert np.all(np.abs(got - want) <= 1e-13 * scale[:, None])
    # damping changes the answer (the check is not vacuous)
    damped = FRAME.with_damping((1.0, 1.0, 1.0, 1.0)).velocities(states, v, v_dot, omega)
    assert np.all(np.max(np.abs(damped - want), axis=-1) > 1e-6 * scale)


def test_batched_velocities_equal_a_loop():
    rng = np.random.default_rng(RNG_SEED + 1)
    states = _random_states(rng, (5, 3))
    v = rng.uniform(100.0, 500.0, (5, 3))
    omega = rng.uniform(-1e-3, 1e-3, 3)  # broadcasts along the last batch axis
    frame = FRAME.with_damping((0.1, 0.2, 0.3, 0.4))
    out = frame.velocities(states, v, 0.01, omega)
    assert out.shape == (5, 3, 4)
    for i in range(5):
        for j in range(3):
            one = frame.velocities(states[i, j], v[i, j], 0.01, omega[j])
            np.testing.assert_allclose(out[i, j], one, rtol=1e-14, atol=0)


def _term_size(frame, v, omega):
    """S, the sum of the sizes of V's terms (J), bounding V and its derivatives: each
    derivative of a term multiplies it by at most 2 (cos 2 eps) per order."""
    H, m, arm, F, R, _ = _params(frame)
    return (
        F * arm
        + m * arm * v**2 / R
        + 4 * H**2 / (m * arm * R)
        + 2 * H * (v / R + abs(omega))
        + 2 * m * arm * abs(omega) * v
    )


@pytest.mark.parametrize("omega_over_nu", [0.5, -1.7])
def test_hessian_matches_central_differences_of_W(omega_over_nu):
    """K = Hessian of V at the equilibrium against differences of W = V - V(eq) with step
    h = 1e-4 rad. W, not V: V holds -m v^2/2 ~ 6e5 J, whose rounding alone would be 1e-10 J.
    Error bound: truncation h^2/6 max|d^4 W| <= h^2/6 * 16 S, plus rounding 40 eps S / h^2
    (four values of W, each good to ~10 eps S, over 4 h^2) -- about 3e-7 J of K ~ 1e-4..0.2."""
    omega = omega_over_nu * _nu()
    K = FRAME.hessian(V_ABS, omega)
    eq = FRAME.equilibrium(V_ABS)
    h = 1e-4
    S = _term_size(FRAME, V_ABS, omega)
    tol = h**2 / 6 * 16 * S + 40 * EPS * S / h**2
    E = np.eye(4) * h

    def W(dx):
        return float(FRAME.perturbation_energy_J(eq + dx, V_ABS, omega))

    K_fd = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            K_fd[i, j] = (W(E[i] + E[j]) - W(E[i] - E[j]) - W(E[j] - E[i]) + W(-E[i] - E[j])) / (
                4 * h**2
            )
    assert np.all(np.abs(K_fd - K) <= tol), (K_fd - K, tol)
    assert np.all(np.abs(K - K.T) <= 1e-15 * np.max(np.abs(K)))
    assert tol < 1e-2 * np.min(np.abs(np.diag(K)))  # the comparison is informative
    assert W(np.zeros(4)) == 0.0


def test_equilibrium_is_a_stationary_point_of_V():
    """Merkin 1961, (6.5) has no linear terms when (6.1) holds: central differences of W at the
    equilibrium vanish to truncation h^2/6 * 8 S plus rounding 10 eps S / h, while the terms
    that cancel (e.g. 2 H omega cos(eps0) and m l omega v in dW/dbeta) are ~1e-3 J."""
    omega = 0.5 * _nu()
    eq = FRAME.equilibrium(V_ABS)
    h = 1e-4
    S = _term_size(FRAME, V_ABS, omega)
    tol = h**2 / 6 * 8 * S + 10 * EPS * S / h
    params = _params(FRAME)

    def gradient(at):
        out = np.empty(4)
        for i, dx in enumerate(np.eye(4) * h):
            plus, minus = (
                generated.first_integral_reduced(*(at + sign * dx), V_ABS, 0.0, omega, *params)[0]
                for sign in (1.0, -1.0)
            )
            out[i] = (plus - minus) / (2 * h)
        return out

    assert np.all(np.abs(gradient(eq)) <= tol)
    cancelled = FRAME.mass_kg * FRAME.arm_m * abs(omega) * V_ABS
    assert tol < 1e-4 * cancelled
    # off the design angle (eps0 of another speed) the linear terms are back
    off = FRAME.equilibrium(1.01 * V_ABS)
    assert np.max(np.abs(gradient(off))) > 1e3 * tol


@pytest.mark.parametrize(("v", "omega"), [(350.0, 6e-4), (200.0, -3e-4), (420.0, 2e-5)])
def test_quadratic_form_is_merkins_6_5(v, omega):
    """Merkin 1961, eq. (6.5) (l/2)[m v^2/R alpha^2 + F beta^2 + (F - m v^2/R) gamma^2
    + m v^2/R tan^2(eps0) delta^2 - 2 m omega v alpha gamma + 2 m omega v tan(eps0) beta delta].

    The paper prints the fifth term as beta gamma; expanding (6.4), it comes from
    -m l omega v sin(alpha) sin(gamma), an alpha gamma term. Rounding of the generated Hessian
    is ~1e-15 relative, so 1e-12."""
    q = FRAME.quadratic_form(v, omega)
    _, m, arm, F, R, _ = _params(FRAME)
    tan_eps0 = math.tan(float(FRAME.eps0_rad(v)))
    expected = {
        "alpha2": arm / 2 * m * v**2 / R,
        "beta2": arm / 2 * F,
        "gamma2": arm / 2 * (F - m * v**2 / R),
        "delta2": arm / 2 * m * v**2 / R * tan_eps0**2,
        "alpha_gamma": -m * arm * omega * v,
        "beta_delta": m * arm * omega * v * tan_eps0,
    }
    assert set(q) == set(expected)
    for key, value in expected.items():
        assert q[key] == pytest.approx(value, rel=1e-12), key
    # without the trihedron's turn the cross terms go
    assert set(FRAME.quadratic_form(v, 0.0)) == {"alpha2", "beta2", "gamma2", "delta2"}


# --- Stability: Merkin 1961, sects. 6-7 ----------------------------------------------------


@pytest.mark.parametrize("v", [150.0, 350.0, 460.0])
def test_stability_margin_changes_sign_at_nu(v):
    """(6.6) F - m v^2/R - m R omega^2 > 0 <=> |omega| < nu with nu^2 = (F/m - v^2/R)/R (6.7)."""
    nu = _nu(v)
    m, R = FRAME.mass_kg, FRAME.earth.radius_m
    for sign in (1.0, -1.0):
        assert FRAME.stability_margin_N(v, sign * nu * (1 - 1e-6)) > 0
        assert FRAME.stability_margin_N(v, sign * nu * (1 + 1e-6)) < 0
    omega = 0.5 * nu
    assert FRAME.stability_margin_N(v, omega) == pytest.approx(
        m * R * (nu**2 - omega**2), rel=1e-12
    )
    # the paper's nu = sqrt(g/R) with F - m v^2/R = m g: g = GM/R^2 - v^2/R here
    assert nu == pytest.approx(math.sqrt(FRAME.apparent_gravity_m_s2(v) / R), rel=1e-15)


@pytest.mark.parametrize("omega_over_nu", [0.2, 0.5, 0.9, -0.5])
@pytest.mark.parametrize("v", [300.0, 465.0])
def test_undamped_eigenvalues_are_the_two_schuler_swings(v, omega_over_nu):
    """For |omega| < nu: lambda = +-i(nu - |omega|), +-i(nu + |omega|), purely imaginary (W is
    positive definite and M0 gyroscopic). From the characteristic equation (see
    Gyroframe.characteristic_roots_sq) the first-order correction in mu^2 = (v/R)^2 is
    +mu^2/(4 nu) on both; we allow mu^2/(2 nu) (twice it, for the O(mu^4) terms) and check the
    correction itself to 10%. Rounding in eig: ~1e-16 * |A| / gap, < 1e-13 |lambda| here."""
    nu, omega = _nu(v), omega_over_nu * _nu(v)
    mu2 = (v / FRAME.earth.radius_m) ** 2
    lam = FRAME.eigenvalues(v, omega)
    assert np.all(np.abs(lam.real) < 1e-12 * np.abs(lam))
    freq = np.sort(lam.imag[lam.imag > 0])
    expected = np.array([nu - abs(omega), nu + abs(omega)])
    assert np.all(np.abs(freq - expected) <= mu2 / (2 * nu))
    np.testing.assert_allclose(freq - expected, mu2 / (4 * nu), rtol=0.1)
    # against the closed-form roots s = lambda^2
    roots = FRAME.characteristic_roots_sq(v, omega)
    np.testing.assert_allclose(np.sort(-(freq**2)), np.sort(roots), rtol=1e-9)


@pytest.mark.parametrize("v", [300.0, 465.0])
def test_real_positive_eigenvalue_between_nu_and_its_gyroscopic_bound(v):
    """nu^2 < omega^2 < nu^2 + mu^2: one root s = lambda^2 > 0, a real pair +-sqrt(s); to
    leading order s = mu^4/(16 nu^2) at the middle of the band, i.e. lambda ~ mu^2/(4 nu)."""
    nu, mu2 = _nu(v), (v / FRAME.earth.radius_m) ** 2
    omega = math.sqrt(nu**2 + mu2 / 2)
    lam = FRAME.eigenvalues(v, omega)
    top = lam[-1]
    assert top.real > 0 and abs(top.imag) < 1e-12 * np.max(np.abs(lam))
    assert top.real == pytest.approx(mu2 / (4 * nu), rel=0.05)
    assert FRAME.characteristic_roots_sq(v, omega)[1] == pytest.approx(top.real**2, rel=1e-6)
    # beyond the band the gyroscopic stabilization returns: all imaginary again
    lam = FRAME.eigenvalues(v, math.sqrt(nu**2 + 2 * mu2))
    assert np.all(np.abs(lam.real) < 1e-9 * np.abs(lam))


@pytest.mark.parametrize("omega_over_nu", [0.3, 0.7, 0.95, -0.7, 1.05, 1.5, 3.0, -1.5])
def test_damping_decides_stability_at_omega_equal_nu(omega_over_nu):
    """Merkin 1961, sect. 7: with small dissipation (0.05 N m s against 2H = 20 N m s) the
    motion is asymptotically stable for |omega| < nu and unstable for |omega| > nu, even where
    the undamped frame is gyroscopically stable. The real parts are >= 1e-3 |lambda| here,
    far above the eig rounding (~1e-13 |lambda|)."""
    frame = FRAME.with_damping((0.05, 0.05, 0.05, 0.05))
    lam = frame.eigenvalues(V_ABS, omega_over_nu * _nu())
    size = np.max(np.abs(lam))
    if abs(omega_over_nu) < 1:
        assert np.all(lam.real < -1e-4 * size)
    else:
        assert np.max(lam.real) > 1e-4 * size


# --- Simulation ------------------------------------------------------------------------------

SCHULER_PERIOD = 2 * math.pi / _nu()
OFFSETS = (1e-2, 2e-2, -1e-2, 1e-2)  # rad
STEADY_OMEGA = 0.4 * _nu()
RTOL_DOP = 1e-10
RTOL_RK = 1e-9


@pytest.fixture(scope="module")
def steady_runs():
    """Three Schuler periods of free oscillation at constant v, omega, by DOP853 and RK45."""
    motion = TrihedronMotion.steady(V_ABS, STEADY_OMEGA)
    duration = 3 * SCHULER_PERIOD
    kw = dict(offsets_rad=OFFSETS, n_output=301, atol=1e-13)
    dop = simulate_gyroframe(FRAME, motion, duration, rtol=RTOL_DOP, method="DOP853", **kw)
    rk = simulate_gyroframe(FRAME, motion, duration, rtol=RTOL_RK, method="RK45", **kw)
    return dop, rk


def test_horizon_compass_motion_along_a_manoeuvre():
    """Zero offsets: alpha = beta = gamma = 0, eps = eps0(v(t)) is a motion for any v(t), omega(t)
    with the design spring (Merkin 1961, sect. 5). A voyage with a straight run, a 90-degree
    turn and a speed change. Only eps moves; its error is the integrator's: local errors of
    rtol = 1e-12 on eps ~ 1 rad, largest at the leg joints (where v' and omega jump), summed
    over the steps, ~4e-11, so 1e-9 leaves a margin of 25. Nothing drives alpha, beta, gamma
    but rounding and eps's error."""
    voyage = Maneuver.sequence(
        math.radians(45.0),
        10.0,
        0.0,
        [Leg.straight(120.0), Leg.turn(math.pi / 2, 240.0), Leg.change_speed(5.0, 240.0)],
    )
    run = simulate_gyroframe(FRAME, voyage, 720.0, n_output=145, rtol=1e-12, atol=1e-13)
    assert run.status is SimulationStatus.COMPLETED
    assert np.max(np.abs(run.state[:, :3])) < 1e-9
    assert np.max(np.abs(run.state[:, 3] - run.eps0_rad)) < 1e-9
    # the voyage did change v and omega (the check is not of a trivial motion)
    assert np.ptp(run.v_m_s) > 4.0 and np.ptp(run.omega_rad_s) > 1e-4
    assert np.ptp(run.state[:, 3]) > 1e3 * 1e-9


def test_first_integral_is_conserved_in_steady_motion(steady_runs):
    """W = V - V(eq) (3.3) over three Schuler periods. The relative drift of W is a few times
    the integrator's rtol (the swings are integrated to rtol and W is quadratic in them; seen:
    2.6 rtol for DOP853, 4.7 rtol for RK45), so 1e-9 = 10 rtol for DOP853 and 30 rtol for
    RK45. W itself is good to ~1e-16 of V's terms (~0.4 J), ~1e-12 of W (~1e-4 J)."""
    dop, rk = steady_runs
    for run, rtol in ((dop, RTOL_DOP), (rk, RTOL_RK)):
        assert run.status is SimulationStatus.COMPLETED
        W = run.perturbation_energy_J
        assert W[0] > 0
        tol = 10 * rtol if run is dop else 30 * rtol
        assert np.max(np.abs(W - W[0])) < tol * W[0]
    # the frame did swing (alpha, beta, gamma changed by more than their offsets' size)
    assert np.all(np.ptp(dop.state[:, :3], axis=0) > 1e-2)


def test_integrators_agree(steady_runs):
    """DOP853 (rtol 1e-10) and RK45 (rtol 1e-9) converge to the same trajectory: each global error
    is about rtol * max|y| (eps ~ 1 rad dominates) per radian of the fastest swing, which turns
    (nu + |omega|) T ~ 26 rad, so the difference is within (1e-10 + 1e-9) * 1 rad * 27."""
    dop, rk = steady_runs
    phase = (_nu() + abs(STEADY_OMEGA)) * dop.t_s[-1]
    tol = (RTOL_DOP + RTOL_RK) * np.max(np.abs(dop.state)) * (1 + phase)
    assert dop.t_s.shape == rk.t_s.shape
    diff = np.max(np.abs(dop.state - rk.state))
    assert diff <= tol
    assert diff > 0  # two different integrators


def test_damping_dissipates_W():
    """dW/dt = -(a alpha'^2 + ...) <= 0 (Merkin 1961, sect. 7): W does not increase between
    outputs by more than the integration error (~1e-10 W0), and falls substantially."""
    frame = FRAME.with_damping((0.05, 0.05, 0.05, 0.05))
    run = simulate_gyroframe(
        frame, TrihedronMotion.steady(V_ABS, STEADY_OMEGA), 2 * SCHULER_PERIOD,
        offsets_rad=OFFSETS, n_output=201,
    )  # fmt: skip
    W = run.perturbation_energy_J
    assert np.all(np.diff(W) <= 1e-10 * W[0])
    assert W[-1] < 0.5 * W[0]


def test_gimbal_lock_stops_the_run():
    """A frame tipped past the vertical (beta0 = pi/2 + 0.3) with heavy damping (d = 2H): gravity
    swings it back through beta = pi/2, where the equations are singular (det M0 ~ cos^2 beta
    undamped); the run stops there with GIMBAL_LOCK. A shorter run does not reach it."""
    frame = FRAME.with_damping((20.0, 20.0, 20.0, 20.0))
    motion = TrihedronMotion.steady(V_ABS, 0.0)
    offsets = (0.0, math.pi / 2 + 0.3, 0.0, 0.0)
    run = simulate_gyroframe(frame, motion, 100.0, offsets_rad=offsets, n_output=1001)
    assert run.status is SimulationStatus.GIMBAL_LOCK
    t_lock = float(re.search(r"at t = ([0-9.eE+-]+) s", run.message).group(1))
    assert 0 < t_lock < 100.0
    assert run.t_s[-1] <= t_lock < run.t_s[-1] + 0.1 + 1e-9  # outputs every 0.1 s up to it
    assert np.all(np.cos(run.state[:, 1]) < 0)
    assert abs(np.cos(run.state[-1, 1])) < 0.05
    short = simulate_gyroframe(frame, motion, 0.5 * t_lock, offsets_rad=offsets, n_output=11)
    assert short.status is SimulationStatus.COMPLETED


def test_to_xarray(steady_runs):
    run = steady_runs[0]
    ds = run.to_xarray()
    units = {
        "alpha": "deg",
        "beta": "deg",
        "gamma": "deg",
        "epsilon": "deg",
        "v": "m/s",
        "omega": "rad/s",
        "V": "J",
    }
    for name, unit in units.items():
        assert ds[name].attrs["units"] == unit
        assert ds[name].dims == ("t",)
    assert ds["t"].attrs["units"] == "s"
    np.testing.assert_array_equal(ds["beta"].values, np.degrees(run.state[:, 1]))
    np.testing.assert_array_equal(ds["V"].values, run.first_integral_J)
    np.testing.assert_array_equal(ds["omega"].values, run.omega_rad_s)
    assert ds.attrs["status"] == "COMPLETED"


# --- Voyage kinematics: Merkin 1961, eqs. (4.1)-(4.6) ----------------------------------------


@pytest.mark.parametrize("latitude_deg", [-60.0, 0.0, 35.0, 70.0])
@pytest.mark.parametrize("v_east", [12.0, -8.0])
def test_straight_east_west_course(latitude_deg, v_east):
    """On a parallel v_N = 0: v = R u cos(phi) + v_E (4.3), theta = 0 (4.4) and
    omega = u sin(phi) + (v_E/R) tan(phi) (4.6); constant, so v' = 0."""
    phi = math.radians(latitude_deg)
    course = math.pi / 2 if v_east > 0 else -math.pi / 2
    voyage = Maneuver.constant(phi, abs(v_east), course)
    t = np.linspace(0.0, 3600.0, 7)
    v, v_dot, omega = TrihedronMotion.from_maneuver(voyage)(t)
    R, u = EARTH.radius_m, EARTH.rate_rad_s
    np.testing.assert_allclose(v, R * u * math.cos(phi) + v_east, rtol=1e-14)
    np.testing.assert_allclose(v_dot, 0.0, atol=1e-15)
    want = u * math.sin(phi) + v_east / R * math.tan(phi)
    np.testing.assert_allclose(omega, want, rtol=1e-12, atol=1e-20)
    theta = gyroframe_trihedron(phi, *voyage.velocity(t), *voyage.acceleration(t))[2]
    np.testing.assert_allclose(theta, 0.0, atol=1e-15)


def test_from_maneuver_refuses_a_batch():
    batch = Maneuver.constant([0.1, 0.2], 10.0, 0.0)
    with pytest.raises(InputError, match="a single voyage"):
        TrihedronMotion.from_maneuver(batch)


def test_trihedron_rates_against_differences_along_a_turn():
    """A circulation (period 600 s, 15 m/s) at 70 deg N; theta' = omega - u sin(phi) -
    (v_E/R) tan(phi) against a central difference of theta(t) (4.4), and v' against one of v,
    with the latitude moving at v_N/R (4.1). Step 0.1 s: truncation h^2/6 r^2 ~ 2e-7 relative,
    rounding eps/h ~ 1e-14 rad/s, so 2e-6 of the largest rate. Holding the latitude fixed in
    the derivative (dropping -u sin(phi) v_N from d(R u cos phi)/dt) is off by ~6e-4 of it."""
    voyage = Maneuver.circulation(math.radians(70.0), 15.0, 600.0, initial_course_rad=0.3)
    R, u = EARTH.radius_m, EARTH.rate_rad_s
    t = np.linspace(0.0, 600.0, 41)[1:]
    h = 0.1

    def kinematics(time):
        phi = voyage.latitude_rad(time)
        v_n, v_e = voyage.velocity(time)
        a_n, a_e = voyage.acceleration(time)
        return phi, v_n, v_e, a_n, a_e, gyroframe_trihedron(phi, v_n, v_e, a_n, a_e)

    phi, v_n, v_e, a_n, a_e, (v, v_dot, _, omega) = kinematics(t)
    theta_dot = omega - u * np.sin(phi) - v_e / R * np.tan(phi)
    theta_fd = np.unwrap([kinematics(t + h)[-1][2], kinematics(t - h)[-1][2]], axis=0)
    theta_fd = (theta_fd[0] - theta_fd[1]) / (2 * h)
    v_fd = (kinematics(t + h)[-1][0] - kinematics(t - h)[-1][0]) / (2 * h)
    tol = 2e-6 * np.max(np.abs(theta_dot))
    assert np.max(np.abs(theta_fd - theta_dot)) < tol
    assert np.max(np.abs(v_fd - v_dot)) < 2e-6 * np.max(np.abs(v_dot))
    # from_maneuver gives the same omega and v'
    v_m, vd_m, omega_m = TrihedronMotion.from_maneuver(voyage)(t)
    np.testing.assert_allclose(v_m, v, rtol=1e-15)
    np.testing.assert_allclose(omega_m, omega, rtol=1e-15)
    np.testing.assert_allclose(vd_m, v_dot, rtol=1e-15)
    # the check sees the latitude change
    east = R * u * np.cos(phi) + v_e
    fixed_latitude = (a_n * east - v_n * a_e) / (v_n**2 + east**2)
    assert np.max(np.abs(theta_fd - fixed_latitude)) > 10 * tol


# --- Turn-rate limits (models.gyroframe_turns) -------------------------------------------------


@pytest.mark.parametrize(("latitude_deg", "speed"), [(45.0, 10.0), (75.0, 10.0), (80.0, 20.0)])
def test_turn_rate_limits_by_brute_force(latitude_deg, speed):
    """Scanning turn rates and a finer course grid: below the limit |omega| < nu everywhere;
    at the limit |omega| = nu is reached; just above it, exceeded. The limit's own course grid
    (0.25 deg) can miss the worst course by 0.125 deg, i.e. overestimate by ~1e-5 relative, so
    the scan stops at 0.999 of the limit."""
    phi = math.radians(latitude_deg)
    limits = turn_rate_limits(FRAME, phi, speed)
    courses = np.linspace(0.0, 2 * math.pi, 4 * 1440 + 1)
    for sign, limit in ((-1.0, float(limits.port_rad_s)), (1.0, float(limits.starboard_rad_s))):
        assert 0 < limit < 1.0
        rates = sign * limit * np.linspace(0.0, 0.999, 100)[:, None]
        omega, nu = trihedron_rate_on_turn(FRAME, phi, speed, courses[None, :], rates)
        assert np.max(np.abs(omega) / nu) < 1.0
        omega, nu = trihedron_rate_on_turn(FRAME, phi, speed, courses, sign * limit)
        assert np.max(np.abs(omega) / nu) == pytest.approx(1.0, abs=1e-4)
        omega, nu = trihedron_rate_on_turn(FRAME, phi, speed, courses, sign * 1.01 * limit)
        assert np.max(np.abs(omega) / nu) > 1.0
    worst = limits.worst_course_starboard_rad
    omega, nu = trihedron_rate_on_turn(FRAME, phi, speed, worst, float(limits.starboard_rad_s))
    assert abs(omega) / nu == pytest.approx(1.0, rel=1e-9)


def test_turn_rate_limits_fall_with_latitude_and_speed():
    """theta' is a larger part of the ship's turn rate where R u cos(phi) is small and the ship
    fast; so the limits decrease with both."""
    latitudes = np.radians([30.0, 45.0, 60.0, 75.0, 85.0])
    speeds = np.array([5.0, 10.0, 20.0])
    limits = turn_rate_limits(FRAME, latitudes[:, None], speeds[None, :])
    for rate in (limits.port_rad_s, limits.starboard_rad_s):
        assert rate.shape == (5, 3)
        assert np.all(np.diff(rate, axis=0) < 0)
        assert np.all(np.diff(rate, axis=1) < 0)
