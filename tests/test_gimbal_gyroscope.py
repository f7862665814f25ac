"""The gimbaled gyroscope of Kuzmina 1985: equations (2.1), the Cauchy matrix (2.4), the true
nutation and the Magnus drift."""

import math

import numpy as np
import pytest
import sympy as sp
from flint import arb, arb_mat, ctx
from scipy.linalg import expm

from gyrodyn.analysis.gimbal_drift import true_nutation_period
from gyrodyn.errors import InputError
from gyrodyn.models.gimbal_gyroscope import GRAM_FORCE_CM, GimbalGyroscope

KUZMINA = GimbalGyroscope.kuzmina1985()
#: A gyro with D != 0 (I(beta) depends on beta): I0 = 6, B0 = 4, D = 2 gf cm s^2.
WITH_D = GimbalGyroscope(
    6e3 * GRAM_FORCE_CM, 6 * GRAM_FORCE_CM, 4 * GRAM_FORCE_CM, 2 * GRAM_FORCE_CM
)
BETA0 = math.radians(30.0)


def loglog_slope(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


# --- (2.1) ------------------------------------------------------------------------------------


def test_equations_are_the_lagrange_equations():
    """Kuzmina 1985, eq. (2.1): the Euler-Lagrange equations of
    L = I(b) a'^2/2 + B0 b'^2/2 + H a' sin(b), I(b) = I0 - D cos^2(b), derived here."""
    t = sp.Symbol("t")
    H, I0, B0, D = sp.symbols("H I0 B0 D", positive=True)
    a, b = sp.Function("a")(t), sp.Function("b")(t)
    inertia = I0 - D * sp.cos(b) ** 2
    L = inertia * a.diff(t) ** 2 / 2 + B0 * b.diff(t) ** 2 / 2 + H * a.diff(t) * sp.sin(b)
    eqs = [sp.diff(L.diff(q.diff(t)), t) - L.diff(q) for q in (a, b)]
    add, bdd = sp.symbols("add bdd")
    ad, bd, bb = sp.symbols("ad bd bb")
    subs = {a.diff(t, 2): add, b.diff(t, 2): bdd}
    eqs = [e.subs(subs) for e in eqs]
    eqs = [e.subs({a.diff(t): ad, b.diff(t): bd}).subs(b, bb) for e in eqs]
    sol = sp.solve(eqs, [add, bdd], dict=True)[0]
    acc = sp.lambdify((bb, ad, bd, H, I0, B0, D), [sol[add], sol[bdd]], "math")
    rng = np.random.default_rng(21)
    for gyro in (KUZMINA, WITH_D):
        for _ in range(20):
            y = np.array([rng.uniform(-3, 3), rng.uniform(-1.4, 1.4), *rng.uniform(-20, 20, 2)])
            got = gyro.rhs(0.0, y)
            want = acc(y[1], y[2], y[3], gyro.H_N_m_s, gyro.I0_kg_m2, gyro.B0_kg_m2, gyro.D_kg_m2)
            assert got[:2] == pytest.approx(y[2:], rel=1e-15)
            # two float evaluations of the same rational expressions: a few ulps apart
            scale = np.max(np.abs(want))
            assert np.allclose(got[2:], want, rtol=1e-12, atol=1e-13 * scale)


@pytest.mark.parametrize("rtol", [1e-9, 1e-13])
@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_energy_and_momentum_conserved(gyro, rtol):
    """E = I a'^2/2 + B0 b'^2/2 and p = I a' + H sin b are first integrals of (2.1)."""
    ad, bd = 8.0, -3.0
    T = gyro.nutation_period_s(BETA0)
    t = np.linspace(0.0, 20 * T, 801)
    sol = gyro.simulate(BETA0, ad, bd, t[-1], t_eval=t, rtol=rtol, atol=1e-16)
    E, p = gyro.energy_J(sol.y.T), gyro.momentum_N_m_s(sol.y.T)
    # DOP853 keeps the local error below rtol per step; over 20 periods (~1000 steps) the
    # global drift stays below 1e3 rtol. p's varying parts I a' and H sin b are both of
    # size ~ H * amplitude, the scale of p's error.
    amp = gyro.nutation_amplitude_rad(BETA0, ad, bd)
    assert np.max(np.abs(E / E[0] - 1)) < 1e3 * rtol
    assert np.max(np.abs(p - p[0])) / (gyro.H_N_m_s * amp) < 1e3 * rtol


def test_from_moments():
    """Kuzmina 1985, eq. (2.1): I0 = A2 + C1, B0 = B1 + A, D = C1 - A - A1 and
    I(beta) = A2 + (A + A1) cos^2 beta + C1 sin^2 beta."""
    rng = np.random.default_rng(5)
    for _ in range(10):
        A, A1, A2, B1, C1 = rng.uniform(1e-5, 1e-3, 5)
        g = GimbalGyroscope.from_moments(0.5, A, A1, A2, B1, C1)
        assert g.I0_kg_m2 == pytest.approx(A2 + C1, rel=1e-15)
        assert g.B0_kg_m2 == pytest.approx(B1 + A, rel=1e-15)
        assert g.D_kg_m2 == pytest.approx(C1 - A - A1, rel=1e-15, abs=1e-18)
        beta = rng.uniform(-1.5, 1.5, 7)
        want = A2 + (A + A1) * np.cos(beta) ** 2 + C1 * np.sin(beta) ** 2
        assert np.allclose(g.inertia(beta), want, rtol=1e-13)


H, I0, B0 = 0.588399, 5.88399e-4, 3.92266e-4


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda: GimbalGyroscope(0.0, I0, B0), "H (angular momentum)"),
        (lambda: GimbalGyroscope(-H, I0, B0), "H (angular momentum)"),
        (lambda: GimbalGyroscope(math.nan, I0, B0), "H (angular momentum)"),
        (lambda: GimbalGyroscope(H, -I0, B0), "I0"),
        (lambda: GimbalGyroscope(H, I0, -B0), "B0"),
        (lambda: GimbalGyroscope(H, I0, B0, I0), "D < I0"),
        (lambda: GimbalGyroscope(H, I0, B0, 2 * I0), "D < I0"),
        (lambda: GimbalGyroscope.from_moments(H, -1e-4, 1e-4, 1e-4, 1e-4, 1e-4), "A:"),
        (lambda: GimbalGyroscope.from_moments(H, 1e-4, -1e-4, 1e-4, 1e-4, 1e-4), "A1"),
        (lambda: GimbalGyroscope.from_moments(H, 1e-4, 1e-4, -1e-4, 1e-4, 1e-4), "A2"),
        (lambda: GimbalGyroscope.from_moments(H, 1e-4, 1e-4, 1e-4, -1e-4, 1e-4), "B1"),
        (lambda: GimbalGyroscope.from_moments(H, 1e-4, 1e-4, 1e-4, 1e-4, -1e-4), "C1"),
        (lambda: KUZMINA.nutation_period_s(math.pi / 2), "gimbal lock"),
        (lambda: KUZMINA.nutation_period_s(-math.pi / 2), "gimbal lock"),
        (lambda: KUZMINA.simulate(math.radians(90.0), 1.0, 0.0, 1e-3), "gimbal lock"),
        (lambda: KUZMINA.scaled_problem(math.pi / 2), "gimbal lock"),
        (lambda: KUZMINA.magnus_drift_rad_s(-math.pi / 2, 1.0, 0.0), "gimbal lock"),
        (lambda: KUZMINA.nutation(BETA0, 0.0, 0.0), "initial rates"),
    ],
)
def test_bad_input(make, needle):
    with pytest.raises(InputError) as info:
        make()
    assert needle in str(info.value)
    assert "allowed" in str(info.value)


# --- (2.2)-(2.4) ------------------------------------------------------------------------------


def test_scaled_problem_is_the_model_in_scaled_variables():
    """Kuzmina 1985, eq. (2.2): tau = t/t*, x = (a - a0, b - b0, t* a', t* b'), so
    dx/dtau = t* diag(1, 1, t*, t*) F(y), y the dimensional state, F the right side of (2.1)."""
    for gyro in (KUZMINA, WITH_D):
        prob = gyro.scaled_problem(BETA0)
        f = sp.lambdify(prob.state, list(prob.rhs), "math")
        ts = gyro.time_scale_s(BETA0)
        rng = np.random.default_rng(3)
        for _ in range(10):
            x = rng.uniform(-0.05, 0.05, 4)
            y = np.array([0.2 + x[0], BETA0 + x[1], x[2] / ts, x[3] / ts])
            want = ts * np.array([1, 1, ts, ts]) * gyro.rhs(0.0, y)
            assert np.allclose(f(*x), want, rtol=1e-12, atol=1e-16)


def linear_matrix(gyro, beta0):
    return np.array(gyro.scaled_problem(beta0).linear_matrix.evalf(), dtype=float)


@pytest.mark.parametrize("beta_deg", [30.0, -45.0, 70.0])
@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_cauchy_matrix_is_expm(gyro, beta_deg):
    """Kuzmina 1985, eq. (2.4): U(tau, s) = exp(A (tau - s)), A the matrix of (2.3)."""
    b0 = math.radians(beta_deg)
    A = linear_matrix(gyro, b0)
    sigmas = np.array([0.0, 0.3, 1.0, 4.2, 7.7, 23.0])
    Phi = gyro.cauchy_matrix(b0, sigmas)
    assert Phi.shape == (6, 4, 4)
    for s, P in zip(sigmas, Phi, strict=True):
        # expm of a 4x4 matrix of norm ~ omega s <= 25: error ~ 1e-15 norm; entries are O(1)
        assert np.allclose(P, expm(A * s), rtol=0, atol=1e-12)


@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_cauchy_matrix_balls(gyro):
    """The ball version of (2.4) is rigorous: it overlaps a rigorous arb_mat exponential of the
    same A, lies within expm's floating error of scipy's value, and a wide sigma ball contains
    Phi at every point inside it (what the cells of remainder_bound rely on)."""
    b0 = math.radians(-35.0)
    _, omega, k = gyro.linear_parameters(b0)
    A = linear_matrix(gyro, b0)
    w, kk = arb(omega), arb(k)
    A_ball = arb_mat([[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, -w / kk], [0, 0, w * kk, 0]])
    # the closed form's parameters reproduce A itself
    assert np.allclose(A, [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, -omega / k], [0, 0, omega * k, 0]])
    old = ctx.prec
    try:
        ctx.prec = 128
        for s in (0.0, 0.37, 3.0, 11.5):
            rows = gyro.cauchy_matrix(b0, arb(s), balls=True)
            ref = (A_ball * arb(s)).exp()
            E = expm(A * s)
            for i in range(4):
                for j in range(4):
                    ball = rows[i][j]
                    assert ball.overlaps(ref[i, j])
                    assert float(ball.rad()) < 1e-30  # tight: the check below is not vacuous
                    # scipy's expm is accurate to ~1e-15 |A s|
                    assert ball.overlaps(arb(E[i, j], 1e-13))
    finally:
        ctx.prec = old
    mid, rad = 1.3, 0.05
    rows = gyro.cauchy_matrix(b0, arb(mid, rad), balls=True)
    for s in np.linspace(mid - 0.99 * rad, mid + 0.99 * rad, 9):
        P = gyro.cauchy_matrix(b0, s)
        for i in range(4):
            for j in range(4):
                assert rows[i][j].contains(float(P[i, j]))


def test_cauchy_matrix_identity_and_semigroup():
    """U(tau, s) = Phi(tau - s): Phi(0) = 1, Phi(s + t) = Phi(s) Phi(t)."""
    for gyro in (KUZMINA, WITH_D):
        assert np.array_equal(gyro.cauchy_matrix(BETA0, 0.0), np.eye(4))
        rng = np.random.default_rng(9)
        for _ in range(10):
            s, t = rng.uniform(-10, 10, 2)
            lhs = gyro.cauchy_matrix(BETA0, s + t)
            rhs = gyro.cauchy_matrix(BETA0, s) @ gyro.cauchy_matrix(BETA0, t)
            assert np.allclose(lhs, rhs, rtol=0, atol=1e-12)  # O(1) entries, float error


@pytest.mark.parametrize("beta_deg", [0.0, 30.0, -45.0, 60.0, 85.0])
def test_period_of_first_approximation(beta_deg):
    """Kuzmina 1985, sect. 3: T = 5.130e-3 |cos beta0|^-1 s for her gyroscope."""
    b0 = math.radians(beta_deg)
    T = KUZMINA.nutation_period_s(b0)
    assert abs(T * abs(math.cos(b0)) - 5.130e-3) <= 0.5e-6  # the 4 printed digits
    # T is the period of the Cauchy matrix (2.4), 2 pi / omega in units of t*
    ts, omega, _ = KUZMINA.linear_parameters(b0)
    assert T / ts == pytest.approx(2 * math.pi / omega, rel=1e-14)
    assert np.allclose(KUZMINA.cauchy_matrix(b0, T / ts), np.eye(4), atol=1e-12)


def test_first_approximation_closed_form():
    """Kuzmina 1985, sect. 2: x^(1)(tau) in closed form equals Phi(tau) x0."""
    for gyro, b0 in ((KUZMINA, BETA0), (WITH_D, math.radians(-50.0))):
        ts, w, k = gyro.linear_parameters(b0)
        x30, x40 = ts * 8.0, ts * -3.0
        for tau in (0.0, 0.4, 2.5, 7.7, 31.0):
            c, s = math.cos(w * tau), math.sin(w * tau)
            paper = [
                x30 * s / w - x40 * (1 - c) / (w * k),
                x30 * k * (1 - c) / w + x40 * s / w,
                x30 * c - x40 * s / k,
                x30 * k * s + x40 * c,
            ]
            got = gyro.cauchy_matrix(b0, tau) @ np.array([0.0, 0.0, x30, x40])
            assert np.allclose(got, paper, rtol=1e-12, atol=1e-15 * abs(x30))


# --- true nutation by quadrature ---------------------------------------------------------------


@pytest.mark.parametrize(("ad", "bd"), [(8.0, 0.0), (3.0, -5.0), (-6.0, 2.0)])
@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_nutation_quadrature_vs_integration(gyro, ad, bd):
    """The quadrature's period returns beta, beta' to their start; its alpha advance equals
    the integrated alpha at that time; its turning points bound the integrated beta."""
    nut = gyro.nutation(BETA0, ad, bd)
    P = nut.period_s
    t = np.linspace(0.0, P, 2001)
    sol = gyro.simulate(BETA0, ad, bd, P, t_eval=t)
    y = sol.y[:, -1]
    amp = gyro.nutation_amplitude_rad(BETA0, ad, bd)
    w = gyro.nutation_frequency_rad_s(BETA0)
    # quad at epsrel 1e-10: dP <= few 1e-10 P, so beta' is off by <= |beta''| dP ~
    # 2 pi 1e-10 amp w, beta by less; 1e-9 allows a factor ~ 10 for the doubling of half-periods
    assert abs(y[1] - BETA0) <= 1e-9 * amp
    assert abs(y[3] - bd) <= 1e-9 * amp * w
    # advance: quad's epsabs 1e-10 (|a'0| + |b'0|) P plus the period error times a' ~ a'0
    scale = (abs(ad) + abs(bd)) * P
    assert abs(y[0] - nut.alpha_advance_rad) <= 1e-9 * scale
    # turning points: extremes of the sampled beta lie inside and near them
    # (sampling 2000 points per period: the extremes are missed by <= amp (pi/2000)^2)
    assert nut.beta_min_rad - 1e-12 <= sol.y[1].min() <= nut.beta_min_rad + 1e-5 * amp
    assert nut.beta_max_rad - 1e-5 * amp <= sol.y[1].max() <= nut.beta_max_rad + 1e-12
    assert nut.mean_drift_rad_s == nut.alpha_advance_rad / P
    assert nut.energy_J == pytest.approx(float(gyro.energy_J([0.0, BETA0, ad, bd])), rel=1e-15)


@pytest.mark.parametrize("bd_ratio", [0.0, -0.7])
@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_true_period_tends_to_T_linearly(gyro, bd_ratio):
    """P - T = O(amplitude): the nonlinear nutation's centre shifts by ~ amplitude from beta0,
    where T is evaluated (Kuzmina 1985, sect. 3, T from the first approximation)."""
    # below ~0.5/s the quadrature's cancellation in p - H sin(beta) costs digits (and warns)
    rates = [8.0, 4.0, 2.0, 1.0]
    T = gyro.nutation_period_s(BETA0)
    amps, rel = [], []
    for ad in rates:
        nut = gyro.nutation(BETA0, ad, bd_ratio * ad)
        amps.append(gyro.nutation_amplitude_rad(BETA0, ad, bd_ratio * ad))
        rel.append(abs(nut.period_s / T - 1))
    # next order O(amplitude^2): the log-log slope is 1 to within ~ amplitude ~ 1e-2
    assert loglog_slope(amps, rel) == pytest.approx(1.0, abs=0.1)
    assert rel[-1] < rel[0] / 6  # rates down 8-fold: linear shrinkage gives 8


# --- Magnus drift ---------------------------------------------------------------------------


@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_magnus_closed_form(gyro):
    """For D = 0: <alpha'> = -sin b0 (I a'0^2 + B0 b'0^2) / (2 H cos^2 b0). For D != 0 the
    averaging (effective potential (p - H sin b)^2 / 2I(b), to second order) multiplies it by
    I0 / I(b0); the convergence test below checks this against the exact mean drift."""
    g = gyro
    rng = np.random.default_rng(11)
    for _ in range(10):
        b0 = rng.uniform(-1.3, 1.3)
        ad, bd = rng.uniform(-10, 10, 2)
        inertia = float(g.inertia(b0))
        want = (
            -math.sin(b0)
            * (inertia * ad**2 + g.B0_kg_m2 * bd**2)
            / (2 * g.H_N_m_s * math.cos(b0) ** 2)
            * g.I0_kg_m2
            / inertia
        )
        assert g.magnus_drift_rad_s(b0, ad, bd) == pytest.approx(want, rel=1e-13)


def test_magnus_published_value():
    """Kuzmina 1985, sect. 3: beta0 = 30 deg, alpha'0 = 8/s: Magnus drift -0.021 1/s."""
    m = KUZMINA.magnus_drift_rad_s(BETA0, 8.0, 0.0)
    assert round(m, 3) == -0.021
    assert m == pytest.approx(-0.064 / 3, rel=1e-12)  # -I a'^2 tan b0 / (2 H cos b0), exact


@pytest.mark.parametrize("beta_deg", [30.0, -45.0])
@pytest.mark.parametrize("bd_ratio", [0.0, -0.6])
@pytest.mark.parametrize("gyro", [KUZMINA, WITH_D], ids=["D=0", "D!=0"])
def test_magnus_is_the_mean_drift_to_lowest_order(gyro, bd_ratio, beta_deg):
    """Magnus's formula is the mean drift over the true nutation period to lowest order:
    their relative difference is O(amplitude). For D != 0 this checks the D-correction
    (1 + D cos^2 b0 / I(b0)) = I0 / I(b0); the factor (1 - D cos^2 b0 / I) gives a relative
    difference that tends to a constant (1 at 30 deg, 0.5 at -45 deg for WITH_D)."""
    b0 = math.radians(beta_deg)
    amps, rel = [], []
    for ad in (8.0, 4.0, 2.0, 1.0, 0.5):
        bd = bd_ratio * ad
        P, advance = true_nutation_period(gyro, b0, ad, bd)
        amps.append(gyro.nutation_amplitude_rad(b0, ad, bd))
        rel.append(abs(advance / P / gyro.magnus_drift_rad_s(b0, ad, bd) - 1))
    # relative difference ~ C a with C ~ 3 (4.5 at 45 deg); slope 1 up to O(a) ~ 1e-2
    assert rel[-1] < 10 * amps[-1]
    assert loglog_slope(amps, rel) == pytest.approx(1.0, abs=0.1)
