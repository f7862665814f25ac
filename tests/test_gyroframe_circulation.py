"""The gyroframe (Merkin 1961) on successive circulations as a periodic model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models.catalog import periodic_models
from gyrodyn.models.gyroframe import Gyroframe, TrihedronMotion, simulate_gyroframe
from gyrodyn.models.gyroframe_circulation import GYROFRAME, SYMPLECTIC_FORM
from gyrodyn.stability.solve import floquet_monodromy, solve_floquet
from gyrodyn.stability.verdict import FloquetVerdict
from gyrodyn.sweep.chart import Chart, run_chart
from gyrodyn.sweep.grid import Axis

KN = 1852.0 / 3600.0


def point(**values):
    return GYROFRAME.space.point(values)


def by_angle(rho):
    return rho[np.argsort(np.angle(rho))]


def test_registered():
    assert periodic_models()["gyroframe"] is GYROFRAME


def test_steady_motion_is_a_solution_and_B_is_hamiltonian():
    c = GYROFRAME.circulation(point(speed=30 * KN, **{"circulation-period": 300.0}))
    t = np.linspace(0.0, 300.0, 13)[:, None] * np.ones(1)
    q = c.steady_state(t)
    h = 1e-2
    eps_dot = (c.steady_state(t + h)[..., 3] - c.steady_state(t - h)[..., 3]) / (2 * h)
    F = c.velocities(q, t)
    # (0, 0, 0, eps0(t)) solves (4.17) with (5.1): alpha' = beta' = gamma' = 0, eps' = eps0'
    np.testing.assert_allclose(F[..., :3], 0.0, atol=1e-18)
    np.testing.assert_allclose(F[..., 3], eps_dot, rtol=1e-6, atol=1e-12)
    B = c.hamiltonian_matrix(t)
    J = SYMPLECTIC_FORM
    resid = np.swapaxes(B, -1, -2) @ J + J @ B
    assert np.max(np.abs(resid)) < 1e-14 * np.max(np.abs(B))


def test_straight_course_matches_constant_linearization():
    # speed 0: the suspension point moves with the Earth only, v = R u cos(phi) and
    # omega = u sin(phi) are constant and A must be Gyroframe.linearization (sect. 6)
    p = point(speed=0.0)
    c = GYROFRAME.circulation(p)
    v, _, omega = c.trihedron(0.0)
    ref = Gyroframe().linearization(float(v), float(omega))
    np.testing.assert_allclose(c.matrix(17.0), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_monodromy_against_nonlinear_simulation():
    """(a) The linear system's monodromy vs finite differences of the nonlinear model."""
    T = 360.0
    p = point(speed=30 * KN, **{"circulation-period": T})
    c = GYROFRAME.circulation(p)
    M = floquet_monodromy(c.system(scaled=False), rtol=1e-12).matrix
    frame = Gyroframe(10.0, 10.0, 3.75e-3)
    motion = TrihedronMotion.from_maneuver(GYROFRAME.maneuver({k: float(v) for k, v in p.items()}))
    eps0_T = c.steady_state(T)[3]
    h = 1e-5
    fd = np.empty((4, 4))
    for k in range(4):
        cols = []
        for sign in (1.0, -1.0):
            off = np.zeros(4)
            off[k] = sign * h
            run = simulate_gyroframe(frame, motion, T, offsets_rad=off, n_output=2,
                                     rtol=1e-12, atol=1e-15)  # fmt: skip
            x = run.state[-1].copy()
            x[3] -= eps0_T
            cols.append(x)
        fd[:, k] = (cols[0] - cols[1]) / (2 * h)
    np.testing.assert_allclose(M, fd, atol=2e-6 * np.abs(M).max())


def test_liouville_and_symplectic_invariants():
    """(b) det M = exp(int tr A) = 1; M^T J M = J; the angles' M keeps M(q*(0))."""
    p = point(speed=40 * KN, **{"circulation-period": 240.0})
    c = GYROFRAME.circulation(p)
    res_y = floquet_monodromy(c.system(), rtol=1e-12)
    res_x = floquet_monodromy(c.system(scaled=False), rtol=1e-12)
    assert res_x.liouville_residual < 1e-9
    assert abs(np.linalg.det(res_x.matrix) - 1.0) < 1e-9  # tr A integrates to 0 over T
    My, Mx = res_y.matrix, res_x.matrix
    np.testing.assert_allclose(My.T @ SYMPLECTIC_FORM @ My, SYMPLECTIC_FORM, atol=1e-9)
    # the form of the angles is the gyroscopic matrix at the steady state at t = 0
    H, cos_e = 10.0, float(np.cos(c.steady_state(0.0)[3]))
    Om = np.zeros((4, 4))
    Om[0, 1], Om[2, 3] = 2 * H * cos_e, -2 * H * math.sqrt(1 - cos_e**2)
    Om -= Om.T
    np.testing.assert_allclose(Mx.T @ Om @ Mx, Om, atol=1e-9 * np.abs(Om).max())
    # y = S x: the two monodromies are similar, with the same multipliers
    S0 = np.diag(c.scaling(0.0)[0])
    np.testing.assert_allclose(My, S0 @ Mx @ np.linalg.inv(S0), atol=1e-9)


def test_straight_course_multipliers_from_characteristic_equation():
    p = point(speed=0.0, **{"circulation-period": 600.0})
    sol = solve_floquet(GYROFRAME.system(p), rtol=1e-12)
    c = GYROFRAME.circulation(p)
    v, _, omega = (float(a) for a in c.trihedron(0.0))
    s = Gyroframe().characteristic_roots_sq(v, omega)  # lambda^2, both < 0
    freqs = np.sort(np.sqrt(-s))
    got = np.sort(np.unique(np.round(np.abs(np.angle(sol.multipliers)) / 600.0, 12)))
    np.testing.assert_allclose(got, freqs, rtol=1e-8)


def test_verdict_against_merkin_limit():
    """(c) Merkin's omega < nu against the periodic analysis.

    Merkin (6.6)-(6.7) is for constant v and omega: read for a circulation (every instant
    as if it lasted) it asks max|omega(t)| < nu, the overlay curve. The periodic analysis
    agrees where the paper proves stability: straight courses and slow turns (omega below
    nu throughout) are stable. It refines the paper twice. (1) Short circles whose
    theta' takes omega past nu on part of every circle stay stable undamped: the excursion
    lasts a few minutes of the 84-min Schuler period and averages out, the frame swings at
    nu -+ u sin(phi) as on a straight course. (2) Slow circulations with omega < nu
    throughout are unstable at the principal parametric resonances 2 pi / T = 2 (nu -+ u
    sin(phi)) (T about 40 and 44 min at 60 deg): the periodic swing of v and omega pumps a
    Schuler mode. The tongues are narrow (about a second of T at 40 kn) and the growth slow
    (|rho| - 1 ~ 1e-4 per period) because the design law (5.1) keeps the level motion exact
    for any v(t), omega(t): only parametric terms reach the perturbations.
    """
    from gyrodyn.models.gyroframe_turns import turn_rate_limits

    lat = math.radians(60.0)
    frame = Gyroframe()
    T_crit = 2 * np.pi / float(turn_rate_limits(frame, lat, 40 * KN).port_rad_s)
    assert 6 * 60 < T_crit < 9 * 60  # 7.8 min at 40 kn
    speeds = np.array([0.0, 10.0, 40.0, 40.0, 40.0]) * KN
    speeds = speeds[:4]
    periods = np.array([600.0, 900.0, 60.0, 0.5 * T_crit])
    sol = solve_floquet(GYROFRAME.system(point(speed=speeds, **{"circulation-period": periods})))
    v = sol.general_verdict
    stable = FloquetVerdict.NEUTRAL_SIMPLE.code
    assert list(v[:2]) == [stable, stable]  # straight course, slow turn: Merkin's stable region
    assert list(v[2:4]) == [stable, stable]  # max|omega| > nu, yet stable (averaging)
    # omega < nu throughout, yet unstable at the principal parametric resonance of the Schuler
    # mode seen from the turning trihedron, 2 pi / T = 2 (nu - u sin(phi)), predicted here from
    # theory (nu at the Earth's own surface speed) and found by a scan of T around it
    nu = float(frame.nu_rad_s(EARTH.equatorial_speed_m_s * math.cos(lat)))
    T0 = math.pi / (nu - EARTH.rate_rad_s * math.sin(lat))
    scan = T0 * (1 + np.linspace(-1e-3, 1e-3, 81))
    res = solve_floquet(
        GYROFRAME.system(point(speed=np.full(scan.size, 40 * KN), **{"circulation-period": scan}))
    )
    unstable = res.general_verdict == FloquetVerdict.UNSTABLE.code
    assert unstable.any() and not unstable[0] and not unstable[-1]
    assert np.all(np.abs(scan[unstable] / T0 - 1) < 5e-4)  # the tongue sits at the resonance
    growth = np.max(np.abs(res.multipliers[unstable]), axis=-1) - 1
    assert np.all((1e-6 < growth) & (growth < 1e-3))  # slow: only parametric terms pump it
    # the quasi-static reading says the fast circle breaks omega < nu on part of the circle
    c = GYROFRAME.circulation(point(speed=40 * KN, **{"circulation-period": 60.0}))
    t = np.linspace(0, 60.0, 721)
    v_abs, _, omega = c.trihedron(t)
    assert np.max(np.abs(omega) / frame.nu_rad_s(v_abs)) > 5


def test_batched_equals_pointwise():
    """(d) One batched system equals the points one by one."""
    speeds = np.array([[0.0, 15.0, 30.0], [5.0, 25.0, 40.0]]) * KN
    periods = np.array([[120.0, 300.0, 900.0], [600.0, 200.0, 75.0]])
    lats = np.radians(np.array([[30.0, 60.0, 75.0], [45.0, -60.0, 80.0]]))
    p = point(speed=speeds, latitude=lats, **{"circulation-period": periods})
    sys = GYROFRAME.system(p)
    t = 0.37 * periods
    B = sys.matrix(t)
    assert B.shape == (2, 3, 4, 4)
    sol = solve_floquet(sys, rtol=1e-11)
    for i in range(2):
        for j in range(3):
            q = {k: v[i, j] for k, v in p.items()}
            single = GYROFRAME.system(GYROFRAME.space.point(q))
            np.testing.assert_allclose(single.matrix(t[i, j]), B[i, j], rtol=1e-13, atol=1e-20)
            one = solve_floquet(single, rtol=1e-11)
            np.testing.assert_allclose(
                by_angle(one.multipliers), by_angle(sol.multipliers[i, j]),
                atol=1e-7,
            )  # fmt: skip
            assert one.general_verdict == sol.general_verdict[i, j]


def test_check_names_parameters():
    with pytest.raises(InputError, match="speed"):
        GYROFRAME.check(point(H=0.05))  # 2H/(m l) = 2.7 m/s, the Earth's surface is faster
    with pytest.raises(InputError, match="speed"):
        # at 89.9 deg R u cos(phi) = 0.81 m/s: a ship at that speed heading West stands still
        GYROFRAME.check(point(latitude=math.radians(89.9), speed=0.81))
    GYROFRAME.check(point())


def test_overlays():
    x = Axis.parse("speed=0kn:40kn:5", GYROFRAME.space)
    y = Axis.parse("circulation-period=1min:15min:5", GYROFRAME.space, "--y")
    [(label, xs, ys)] = GYROFRAME.overlays(x, y, {})
    assert "nu" in label
    assert np.all((xs > 0) & (xs <= 40 + 1e-9)) and np.all((ys >= 1 - 1e-9) & (ys <= 15 + 1e-9))
    assert np.all(np.diff(ys) > 0)  # faster ships break the bound on slower circulations
    assert GYROFRAME.overlays(Axis.parse("H=5N*m*s:20N*m*s:3", GYROFRAME.space), y, {}) == []


def test_chart_runs(tmp_path):
    """(e) A small chart through run_chart."""
    chart = Chart(
        GYROFRAME,
        Axis.parse("speed=0kn:40kn:4", GYROFRAME.space),
        Axis.parse("circulation-period=1min:15min:3", GYROFRAME.space, "--y"),
    )
    ds = run_chart(chart, tmp_path / "parts")
    assert ds["verdict"].shape == (3, 4)
    assert np.all(ds["verdict"].values == FloquetVerdict.NEUTRAL_SIMPLE.code)
