"""The gyroframe's Routh-function equations against the moment (Newton-Euler) equations.

Merkin 1961, eqs. (1.1), (4.17); Ishlinsky 1956. ``gyroframe_equations("general")`` derives the
precession equations from a Routh function (Lagrange's equations). Here the same system is
written independently, with NumPy, as Ishlinsky did: the moment equation about the moving
suspension point O, ``dK/dt = r_c x (F - m w_O)`` with ``K = H e1 + H e2`` (precession
approximation), projected on the three rotation axes z0, x' (node), y; and the casing equation
``-(d(H e1)/dt).z + (d(H e2)/dt).z + N = 0``. The body's relative rate comes from a finite
difference of the direction cosines, not from the axis formula, and w_O from differentiating
the absolute velocity of O. Both sets of residuals must agree at random states.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from gyrodyn.models.gyroframe_derivation import SYMBOLS, gyroframe_equations

RNG_SEED = 19610417
N_POINTS = 300

# Central difference of C along the unit direction of (alpha', beta', gamma'), step H_FD (rad):
# truncation ~ H_FD^2/6 * |C'''| ~ 2e-13, rounding ~ 2^-52 / H_FD ~ 2e-10, both relative to
# |(alpha', beta', gamma')|. The residuals carry that error times 2H; every other term is
# exact to rounding (1e-15). So 1e-9 of the sum of the terms' bounds leaves a margin of ~5.
H_FD = 1e-6
RTOL = 1e-9

_ARGS = (
    "alpha",
    "beta",
    "gamma",
    "eps",
    "alpha_dot",
    "beta_dot",
    "gamma_dot",
    "eps_dot",
    "H",
    "m",
    "l",
    "F",
    "R",
    "v",
    "v_dot",
    "omega",
)
_N_VALUE = sp.Symbol("N_value")


# --- Independent mechanics (NumPy only) ------------------------------------------------------


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(b):
    c, s = np.cos(b), np.sin(b)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _ry(g):
    c, s = np.cos(g), np.sin(g)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _dcm(angles):
    """Rows: body axes in trihedron components (alpha about z0, beta about x', gamma about y)."""
    alpha, beta, gamma = angles
    return _ry(gamma) @ _rx(beta) @ _rz(alpha)


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _relative_rate_fd(angles, rates):
    """(omega_r, asymmetry): body components of the rate relative to the trihedron.

    dC/dt = -[omega_r]x C, so [omega_r]x = -dC/dt C^T; dC/dt by a central difference along the
    unit direction of the angle rates. ``asymmetry`` is the size of the non-skew part (should
    be at the level of the difference error).
    """
    angles, rates = np.asarray(angles, float), np.asarray(rates, float)
    speed = np.linalg.norm(rates)
    if speed == 0.0:
        return np.zeros(3), 0.0
    u = rates / speed
    dC = (_dcm(angles + H_FD * u) - _dcm(angles - H_FD * u)) / (2 * H_FD) * speed
    W = -dC @ _dcm(angles).T
    A = (W - W.T) / 2
    return np.array([A[2, 1], A[0, 2], A[1, 0]]), np.max(np.abs(W + W.T)) / 2


def _suspension_acceleration(p):
    """Absolute acceleration of O, trihedron components: d/dt(v x0) = v' x0 + v omega_e x x0."""
    omega_e = np.array([0.0, p["v"] / p["R"], p["omega"]])
    return np.array([p["v_dot"], 0.0, 0.0]) + np.cross(omega_e, [p["v"], 0.0, 0.0])


def newton_euler(p, casing_sign_2=1.0, inertial=True):
    """(residuals, scales) of the moment equations at the state/parameters ``p`` (a dict).

    ``residuals`` are ordered as the coordinates (alpha, beta, gamma, eps); ``scales`` bound
    the size of the terms summed in each. ``casing_sign_2=-1`` or ``inertial=False`` build
    deliberately wrong equations (the check must then fail).
    """
    angles = np.array([p["alpha"], p["beta"], p["gamma"]])
    rates = np.array([p["alpha_dot"], p["beta_dot"], p["gamma_dot"]])
    C = _dcm(angles)
    x, y, z = np.eye(3)
    omega_e = np.array([0.0, p["v"] / p["R"], p["omega"]])
    omega_r, _ = _relative_rate_fd(angles, rates)
    omega = C @ omega_e + omega_r

    H, eps, eps_dot = p["H"], p["eps"], p["eps_dot"]
    e1 = np.array([np.sin(eps), np.cos(eps), 0.0])
    e2 = np.array([-np.sin(eps), np.cos(eps), 0.0])
    omega_1 = omega - eps_dot * z  # casing 1 turns about -z as eps grows
    omega_2 = omega + casing_sign_2 * eps_dot * z
    dK1 = H * np.cross(omega_1, e1)  # absolute rate of H e1 (e1 fixed in casing 1)
    dK2 = H * np.cross(omega_2, e2)
    dK = dK1 + dK2

    r_c = np.array([0.0, 0.0, -p["l"]])
    gravity = -p["F"] * (C @ z)  # along -z0
    w_O = C @ _suspension_acceleration(p)
    force = gravity - (p["m"] * w_O if inertial else 0.0)
    moment = np.cross(r_c, force)

    axes = (C @ z, _ry(p["gamma"]) @ x, y)  # z0, node x', body y: the axes of alpha', beta', gamma'
    res = [float((dK - moment) @ a) for a in axes]
    res.append(float(-dK1 @ z + dK2 @ z + p["N"]))

    w, q1 = np.linalg.norm(omega), np.sum(np.abs(rates))
    bound = 2 * H * (abs(eps_dot) + w + q1) + p["l"] * (p["F"] + p["m"] * np.linalg.norm(w_O))
    scale_eps = H * (np.linalg.norm(omega_1) + np.linalg.norm(omega_2) + q1) + abs(p["N"])
    return np.array(res), np.array([bound, bound, bound, scale_eps])


# --- Sampling and the derived equations ------------------------------------------------------


def _signed_log_uniform(rng, lo, hi, n):
    return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(lo, hi, n)


def _random_points(n=N_POINTS, seed=RNG_SEED):
    """States and parameters: angles with cos(beta), sin(eps), cos(eps) away from 0, rates and
    parameters log-uniform over several decades so that every term dominates somewhere."""
    rng = np.random.default_rng(seed)
    eps = rng.choice([-1.0, 1.0], n) * rng.uniform(0.15, np.pi / 2 - 0.15, n)
    m = 10.0 ** rng.uniform(-0.5, 2.0, n)  # kg
    pts = dict(
        alpha=rng.uniform(-np.pi, np.pi, n),
        beta=rng.uniform(-1.25, 1.25, n),
        gamma=rng.uniform(-np.pi, np.pi, n),
        eps=eps + rng.choice([0.0, np.pi], n),
        alpha_dot=_signed_log_uniform(rng, -6, 0, n),  # rad/s
        beta_dot=_signed_log_uniform(rng, -6, 0, n),
        gamma_dot=_signed_log_uniform(rng, -6, 0, n),
        eps_dot=_signed_log_uniform(rng, -6, 0, n),
        H=10.0 ** rng.uniform(-1.5, 1.5, n),  # N m s
        m=m,
        l=10.0 ** rng.uniform(-3.5, -1.0, n),  # m
        F=m * rng.uniform(1.0, 25.0, n),  # N
        R=10.0 ** rng.uniform(6.0, 7.0, n),  # m
        v=10.0 ** rng.uniform(0.0, 3.0, n),  # m/s
        v_dot=rng.uniform(-10.0, 10.0, n),  # m/s^2
        omega=_signed_log_uniform(rng, -7, -2, n),  # rad/s
        N=_signed_log_uniform(rng, -5, 1, n),  # N m
    )
    return pts


def _point(pts, k):
    return {name: float(val[k]) for name, val in pts.items()}


@pytest.fixture(scope="module")
def routh():
    """Lambdified Routh residuals (alpha, beta, gamma, eps), N(eps) -> a plain argument."""
    s = SYMBOLS
    residuals = gyroframe_equations("general").residuals
    residuals = [r.subs(s.N(s.eps), _N_VALUE) for r in residuals]
    args = [getattr(s, name) for name in _ARGS] + [_N_VALUE]
    free = set().union(*(r.free_symbols for r in residuals))
    assert free <= set(args), f"unexpected symbols {free - set(args)}"
    f = sp.lambdify(args, residuals, "numpy")

    def evaluate(pts):
        n = len(pts["alpha"])
        out = f(*(pts[name] for name in _ARGS), pts["N"])
        return np.array([np.broadcast_to(np.asarray(r, float), (n,)) for r in out]).T

    return evaluate


def _compare(routh, pts, **wrong):
    """Boolean (n, 4): the Routh and Newton-Euler residuals agree within RTOL * scale."""
    lagrange = routh(pts)
    ok = np.empty_like(lagrange, dtype=bool)
    for k in range(lagrange.shape[0]):
        ne, scale = newton_euler(_point(pts, k), **wrong)
        ok[k] = np.abs(lagrange[k] - ne) <= RTOL * scale
    return ok


# --- Tests -------------------------------------------------------------------------------------


def test_suspension_acceleration_by_differencing_the_absolute_velocity():
    """w_O = (v', omega v, -v^2/R): difference V = T^T (v, 0, 0) with the trihedron attitude
    T(t) = expm(-[omega_e]x t) T(0) (rows: trihedron axes in inertial components)."""
    rng = np.random.default_rng(RNG_SEED + 1)
    h = 1e-2  # s; the O(h^2) error is ~ h^2 |omega_e|^2 |w_O| <~ 1e-8 |w_O|
    for _ in range(20):
        p = dict(
            v=10.0 ** rng.uniform(0, 3),
            v_dot=rng.uniform(-10, 10),
            R=10.0 ** rng.uniform(6, 7),
            omega=rng.choice([-1, 1]) * 10.0 ** rng.uniform(-7, -2),
        )
        omega_e = np.array([0.0, p["v"] / p["R"], p["omega"]])
        T0 = scipy.linalg.expm(_skew(rng.normal(size=3)))  # any initial attitude
        V = [
            (scipy.linalg.expm(-_skew(omega_e) * t) @ T0).T
            @ np.array([p["v"] + p["v_dot"] * t, 0, 0])
            for t in (h, -h)
        ]
        w_fd = T0 @ (V[0] - V[1]) / (2 * h)
        want = np.array([p["v_dot"], p["omega"] * p["v"], -(p["v"] ** 2) / p["R"]])
        np.testing.assert_allclose(_suspension_acceleration(p), want, rtol=1e-15, atol=0)
        size = np.abs(p["v_dot"]) + p["v"] * np.linalg.norm(omega_e)
        np.testing.assert_allclose(w_fd, want, rtol=0, atol=1e-8 * size)


def test_relative_rate_from_direction_cosines_matches_rotation_axes():
    """-dC/dt C^T is skew, and its vector is alpha' z0 + beta' x' + gamma' y (body components),
    to the difference error (~1e-10 of the rates' size)."""
    pts = _random_points()
    for k in range(N_POINTS):
        p = _point(pts, k)
        angles = np.array([p["alpha"], p["beta"], p["gamma"]])
        rates = np.array([p["alpha_dot"], p["beta_dot"], p["gamma_dot"]])
        C = _dcm(angles)
        w_fd, asym = _relative_rate_fd(angles, rates)
        axes = np.column_stack([C @ [0, 0, 1], _ry(p["gamma"]) @ [1, 0, 0], [0, 1, 0]])
        size = np.linalg.norm(rates)
        assert asym <= 1e-9 * size
        np.testing.assert_allclose(w_fd, axes @ rates, rtol=0, atol=1e-9 * size)
        # C is orthonormal with det +1 (a proper rotation)
        np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(C) == pytest.approx(1.0, abs=1e-14)


def test_total_gyro_moment_rate_formula():
    """sum H omega_i x e_i = d/dt(2H cos eps) y + omega x K: the two forms of dK/dt agree."""
    pts = _random_points(n=50)
    y, z = np.eye(3)[1:]
    for k in range(50):
        p = _point(pts, k)
        omega = np.random.default_rng(k).normal(size=3)
        H, eps, eps_dot = p["H"], p["eps"], p["eps_dot"]
        e1 = np.array([np.sin(eps), np.cos(eps), 0.0])
        e2 = np.array([-np.sin(eps), np.cos(eps), 0.0])
        per_gyro = H * np.cross(omega - eps_dot * z, e1) + H * np.cross(omega + eps_dot * z, e2)
        K = H * (e1 + e2)
        total = -2 * H * np.sin(eps) * eps_dot * y + np.cross(omega, K)
        np.testing.assert_allclose(per_gyro, total, rtol=0, atol=1e-14 * H * (1 + abs(eps_dot)))


def test_routh_residuals_equal_newton_euler_residuals(routh):
    """Merkin's (4.17) from the Routh function = Ishlinsky's moment equations, all 4, at every
    random point, to RTOL of the summed terms' size."""
    pts = _random_points()
    ok = _compare(routh, pts)
    bad = np.argwhere(~ok)
    assert ok.all(), f"{len(bad)} mismatches, first (point, equation): {bad[:5].tolist()}"


@pytest.mark.parametrize("part", ["H", "m", "F", "N"])
def test_agreement_term_group_by_term_group(routh, part):
    """Both sides are linear in H, m, F, N separately: compare each group alone, so that small
    terms (e.g. H v/R beside F l) are checked at their own scale."""
    pts = _random_points(seed=RNG_SEED + 2)
    for other in {"H", "m", "F", "N"} - {part}:
        pts[other] = np.zeros_like(pts[other])
    ok = _compare(routh, pts)
    assert ok.all(), f"group {part}: {np.count_nonzero(~ok)} mismatches"


@pytest.mark.parametrize(
    "wrong", [dict(casing_sign_2=-1.0), dict(inertial=False)], ids=["casing-sign", "no-inertia"]
)
def test_check_detects_wrong_mechanics(routh, wrong):
    """The comparison can fail: with gyro 2's casing rate of the wrong sign, or without the
    inertial force -m w_O, the residuals disagree at (nearly) every point."""
    pts = _random_points()
    ok = _compare(routh, pts, **wrong)
    failing = np.count_nonzero(~ok.all(axis=1))
    assert failing >= 0.95 * N_POINTS


def test_design_law_equilibrium_zeroes_newton_euler_and_routh(routh):
    """alpha = beta = gamma = 0, 2H cos eps = m l v, N = -(4H^2/(m l R)) cos eps sin eps (Merkin's
    (5.1)), eps' = -m l v'/(2H sin eps), no other rates: all four residuals vanish."""
    pts = _random_points(n=100, seed=RNG_SEED + 3)
    eps = np.abs(pts["eps"]) % (np.pi / 2)
    eps = np.clip(eps, 0.15, np.pi / 2 - 0.15)
    m, arm, R, v, v_dot = pts["m"], pts["l"], pts["R"], pts["v"], pts["v_dot"]
    H = m * arm * v / (2 * np.cos(eps))
    pts.update(
        alpha=0 * eps,
        beta=0 * eps,
        gamma=0 * eps,
        eps=eps,
        alpha_dot=0 * eps,
        beta_dot=0 * eps,
        gamma_dot=0 * eps,
        H=H,
        N=-4 * H**2 / (m * arm * R) * np.cos(eps) * np.sin(eps),
        eps_dot=-m * arm * v_dot / (2 * H * np.sin(eps)),
    )
    lagrange = routh(pts)
    for k in range(100):
        ne, scale = newton_euler(_point(pts, k))
        assert np.all(np.abs(ne) <= 1e-13 * scale), (k, ne, scale)
        assert np.all(np.abs(lagrange[k]) <= 1e-13 * scale), (k, lagrange[k], scale)
    # off the design law (N halved) the casing equation is left with exactly -N/2
    ne, _ = newton_euler({**_point(pts, 0), "N": pts["N"][0] / 2})
    assert ne[3] == pytest.approx(-pts["N"][0] / 2, rel=1e-9)
