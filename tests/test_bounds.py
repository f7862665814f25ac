"""Successive approximations (Kuzmina 1985, sect. 1) and the rigorous a-posteriori bound
(Kuzmina 1985, eqs. (2.5)-(2.8))."""

import math

import numpy as np
import pytest
import sympy as sp
from flint import arb, ctx
from scipy.integrate import solve_ivp

from gyrodyn.bounds.aposteriori import arb_lambdify, remainder_bound
from gyrodyn.bounds.successive import CauchyProblem, successive_approximations
from gyrodyn.errors import InputError
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope

GYRO = GimbalGyroscope.kuzmina1985()
BETA0 = math.radians(30.0)
x, y = sp.symbols("x y")


def loglog_slope(u, v):
    return float(np.polyfit(np.log(u), np.log(v), 1)[0])


def logistic_exact(x0, t):
    """x' = -x + x^2: x(t) = x0 e^-t / (1 - x0 (1 - e^-t))."""
    return x0 * np.exp(-t) / (1 - x0 * (1 - np.exp(-t)))


LOGISTIC = CauchyProblem((x,), sp.Matrix([-x + x**2]), name="logistic")


# --- CauchyProblem and the hierarchy (1.3) ----------------------------------------------------


def test_cauchy_problem_refuses_bad_input():
    """Kuzmina 1985, eq. (1.1) needs f(0, t) = 0 and only numbers besides x and t."""
    with pytest.raises(InputError, match=r"f\(0, t\) = \[1\]; allowed: f\(0, t\) = 0"):
        CauchyProblem((x,), sp.Matrix([-x + 1]))
    with pytest.raises(InputError, match=r"allowed: f\(0, t\) = 0"):
        CauchyProblem((x, y), sp.Matrix([y, sp.cos(x)]))
    with pytest.raises(InputError, match=r"free symbols \['a'\]"):
        CauchyProblem((x,), sp.Matrix([-sp.Symbol("a") * x]))
    # zero only after simplification is still zero
    CauchyProblem((x,), sp.Matrix([sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1 - x]))


def test_homogeneous_parts_and_linear_matrix():
    f = sp.Matrix([y + x * y - x**3, -x + 2 * x**2 + sp.sin(y)])
    prob = CauchyProblem((x, y), f)
    f1, f2, f3 = prob.homogeneous_parts(3)
    for got, want in ((f1, [y, -x + y]), (f2, [x * y, 2 * x**2]), (f3, [-(x**3), -(y**3) / 6])):
        assert all(sp.expand(g - w) == 0 for g, w in zip(got, want, strict=True))
    assert prob.linear_matrix == sp.Matrix([[0, 1], [-1, 1]])


def test_forcing_terms_by_hand():
    """Kuzmina 1985, eq. (1.3): g_k is the degree-k part of f(X_{k-1}).
    x' = -x + x^2: g_2 = x1^2, g_3 = 2 x1 x2, g_4 = x2^2 + 2 x1 x3."""
    (s1, s2, s3, s4), (g2, g3, g4) = LOGISTIC.forcing_terms(4)
    assert [str(s) for s in (s1, s2, s3, s4)] == ["x1_0", "x2_0", "x3_0", "x4_0"]
    assert sp.expand(g2[0] - s1**2) == 0
    assert sp.expand(g3[0] - 2 * s1 * s2) == 0
    assert sp.expand(g4[0] - s2**2 - 2 * s1 * s3) == 0
    # two dimensions, with a cubic term: g_3 = D f_2(x1) x2 + f_3(x1)
    prob = CauchyProblem((x, y), sp.Matrix([y + x * y - x**3, -x + 2 * x**2 + sp.sin(y)]))
    syms, (g2, g3) = prob.forcing_terms(3)
    a0, a1, b0, b1 = syms[0], syms[1], syms[2], syms[3]  # x1 = (a0, a1), x2 = (b0, b1)
    assert sp.expand(g2[0] - a0 * a1) == 0 and sp.expand(g2[1] - 2 * a0**2) == 0
    assert sp.expand(g3[0] - (a0 * b1 + a1 * b0 - a0**3)) == 0
    assert sp.expand(g3[1] - (4 * a0 * b0 - a1**3 / 6)) == 0


def test_successive_approximations_closed_form():
    """x' = -x + x^2: x_k(t) = x0^k e^-t (1 - e^-t)^(k-1) (the series of the exact solution in
    x0), and X_n differs from the solution by O(x0^(n+1))."""
    x0 = 0.3
    t = np.linspace(0.0, 6.0, 25)
    approx = successive_approximations(LOGISTIC, [x0], t, 4)
    assert approx.order == 4 and approx.terms.shape == (4, 25, 1)
    for k in range(1, 5):
        want = x0**k * np.exp(-t) * (1 - np.exp(-t)) ** (k - 1)
        # the hierarchy is integrated at rtol 1e-12: 1e-10 of the term's size leaves margin
        assert np.allclose(approx.terms[k - 1][:, 0], want, rtol=0, atol=1e-10 * x0**k)
    err = np.max(np.abs(approx.partial_sum(4)[:, 0] - logistic_exact(x0, t)))
    # remainder sum_{k>4} x0^k e^-t (1 - e^-t)^(k-1) <= x0^5 / (1 - x0)
    assert err <= x0**5 / (1 - x0)
    assert err > 1e-3 * x0**5  # and it is really there (not swallowed by the integration)
    with pytest.raises(ValueError):
        successive_approximations(LOGISTIC, [x0], t, 0)


def test_convergence_order_gimbal():
    """The theorem of Kuzmina 1985, sect. 1: at fixed tau, ||x(tau) - X_n(tau)|| = O(eps^(n+1)),
    eps = ||x0||, for the gimbal system (2.2) at tau = T / t*."""
    ts, T = GYRO.time_scale_s(BETA0), GYRO.nutation_period_s(BETA0)
    tau = T / ts
    prob = GYRO.scaled_problem(BETA0)
    eps, errors = [], {1: [], 2: [], 3: []}
    for ad in (8.0, 4.0, 2.0, 1.0):
        bd = -0.5 * ad
        x0 = [0.0, 0.0, ts * ad, ts * bd]
        # the exact solution: (2.1) in dimensional form (DOP853, rtol 1e-13), rescaled
        yT = GYRO.simulate(BETA0, ad, bd, T).sol(T)
        xT = np.array([yT[0], yT[1] - BETA0, ts * yT[2], ts * yT[3]])
        approx = successive_approximations(prob, x0, [0.0, tau], 3)
        eps.append(max(abs(v) for v in x0))
        for n in (1, 2, 3):
            errors[n].append(np.max(np.abs(xT - approx.partial_sum(n)[-1])))
    # smallest error ~ 1e-10 (n = 3), integration errors ~ 1e-15: the slopes are clean;
    # the next order shifts them by O(eps / ||x||-scale) ~ 0.02
    for n in (1, 2, 3):
        assert loglog_slope(eps, errors[n]) == pytest.approx(n + 1, abs=0.2)


# --- the a-posteriori bound (2.5)-(2.8) -------------------------------------------------------


def flow(beta0):
    return lambda s: GYRO.cauchy_matrix(beta0, s, balls=True)


def scaled(beta0, ad, bd):
    ts, T = GYRO.time_scale_s(beta0), GYRO.nutation_period_s(beta0)
    return GYRO.scaled_problem(beta0), [0.0, 0.0, ts * ad, ts * bd], T / ts, T


def random_cases(n=8):
    rng = np.random.default_rng(1985)
    return [(math.radians(rng.uniform(-60, 60)), *rng.uniform(-4, 4, 2)) for _ in range(n)]


@pytest.mark.parametrize(("beta0", "ad", "bd"), random_cases())
def test_bound_contains_the_exact_drift(beta0, ad, bd):
    """Kuzmina 1985, eq. (2.8): |x1(tau) - x1^(1) - x1^(2)| <= c_1* + b_1 v* + a_1 v*^2,
    here at tau = T / t* for random beta0 in +-60 deg and rates up to 4/s, where (2.7) holds."""
    prob, x0, tau, T = scaled(beta0, ad, bd)
    bound = remainder_bound(prob, flow(beta0), x0, tau, pieces=60)
    assert bound.holds, bound.reason
    assert "(2.7) hold" in bound.reason
    exact = float(GYRO.simulate(beta0, ad, bd, T).sol(T)[0])  # alpha(T) - alpha0
    enc = bound.enclosure()
    assert enc.contains(exact)  # rigorous; the integration error (~1e-16) is far inside
    approx = successive_approximations(prob, x0, [0.0, tau], 2)
    x1, x2 = approx.terms[0][-1, 0], approx.terms[1][-1, 0]
    assert abs(exact - x1 - x2) <= float(bound.remainder.upper())
    # x^(1) in the bound is Phi(tau) x0 in balls (float value: errors ~ 1e-16 eps)
    assert abs(float(bound.x1_target.mid()) - x1) <= 1e-13 * max(abs(v) for v in x0)
    # x^(2) by acb.integral vs the hierarchy integrated at rtol 1e-12 (1e-10 leaves margin)
    assert abs(float(bound.x2_target.mid()) - x2) <= float(bound.x2_target.rad()) + 1e-10 * abs(x2)
    assert bound.v_star is not None and float(bound.v_star.upper()) < bound.box_radius


def test_bound_on_the_logistic_equation():
    """The bound is generic (Kuzmina 1985, sect. 1: any (1.1) with a known Cauchy matrix):
    x' = -x + x^2 with U = e^-(t - s), against the closed-form solution."""
    x0, tau = 0.1, 2.0
    bound = remainder_bound(LOGISTIC, lambda s: [[(-s).exp()]], [x0], tau, pieces=100)
    assert bound.holds, bound.reason
    old = ctx.prec
    try:
        ctx.prec = 128
        # remainder_bound reads x0 and tau exactly, as the binary doubles they are
        e, xb = (-arb(tau)).exp(), arb(x0)
        exact = xb * e / (1 - xb * (1 - e))
        x2_exact = xb**2 * (e - e * e)
        assert bound.x2_target.overlaps(x2_exact)
        assert bound.enclosure().contains(exact)
    finally:
        ctx.prec = old
    true_rem = abs(float((exact - xb * e - x2_exact).mid()))
    assert true_rem <= float(bound.remainder.upper()) <= 100 * true_rem  # valid, not vacuous


def test_remainder_shrinks_like_eps_cubed():
    """Kuzmina 1985, eq. (2.8): c_1* = O(eps^3), v* = O(eps^2), b_1 = O(eps), so the remainder
    is O(eps^3); the next order (b ~ eps, a_1 v*^2 ~ eps^4) moves the slope by ~ b <= 0.1."""
    prob, _, tau, _ = scaled(BETA0, 0.0, 0.0)
    ts = GYRO.time_scale_s(BETA0)
    eps, rem = [], []
    for ad in (4.0, 2.0, 1.0, 0.5):
        bound = remainder_bound(prob, flow(BETA0), [0, 0, ts * ad, 0], tau, pieces=60)
        assert bound.holds
        eps.append(ts * ad)
        rem.append(float(bound.remainder.upper()))
    assert loglog_slope(eps, rem) == pytest.approx(3.0, abs=0.15)


def largest_valid_tau(prob, fl, x0, tau0, pieces=20):
    """The largest tau at which (2.7) holds, to 5 %, by doubling then geometric bisection."""
    lo = tau0 / 4
    assert remainder_bound(prob, fl, x0, lo, pieces=pieces).holds
    hi = tau0
    while remainder_bound(prob, fl, x0, hi, pieces=pieces).holds:
        lo, hi = hi, 2 * hi
    while hi / lo > 1.05:
        mid = math.sqrt(lo * hi)
        if remainder_bound(prob, fl, x0, mid, pieces=pieces).holds:
            lo = mid
        else:
            hi = mid
    return lo


def test_validity_interval_grows_as_eps_decreases():
    """Kuzmina 1985, sect. 1-2: the interval on which the bound holds grows like eps^-theta as
    the initial rates shrink. Here b ~ eps tau, a ~ tau, c ~ eps^2 tau in (2.7), so theta -> 1;
    with few pieces the majorants of long intervals are coarser and theta comes out smaller."""
    prob, _, tau, _ = scaled(BETA0, 0.0, 0.0)
    ts = GYRO.time_scale_s(BETA0)
    eps, taus = [], []
    for ad in (8.0, 4.0, 2.0):
        eps.append(ts * ad)
        taus.append(largest_valid_tau(prob, flow(BETA0), [0, 0, ts * ad, 0], tau))
    assert taus[0] < taus[1] < taus[2]
    assert taus[0] > tau  # Kuzmina's example (8/s) holds at T, sect. 3
    assert -1.1 <= loglog_slope(eps, taus) <= -0.4


def test_bound_refuses_large_rates():
    """Kuzmina 1985, sect. 3: with larger rates (3.1) = (2.7) fails; alpha'0 = 30/s here."""
    prob, x0, tau, _ = scaled(BETA0, 30.0, 0.0)
    bound = remainder_bound(prob, flow(BETA0), x0, tau, pieces=40)
    assert not bound.holds
    assert bound.remainder is None and bound.v_star is None and bound.enclosure() is None
    assert "(2.7)" in bound.reason


def test_arb_lambdify_exact_constants():
    """Decimal Floats are taken as their exact binary value, rationals as balls around them."""
    old = ctx.prec
    try:
        for prec in (53, 200):
            ctx.prec = prec
            third = arb_lambdify((), sp.Rational(1, 3))()
            assert isinstance(third, arb)
            assert (3 * third).contains(1)  # a ball around 1/3, not the double 0.333...
            assert float(third.rad()) < 2.0 ** (-prec + 2)
        ctx.prec = 53
        tenth = arb_lambdify((), sp.Float(0.1))()
        assert tenth.rad() == 0 and tenth == arb(0.1)  # the double nearest 0.1, exactly
        ctx.prec = 128
        fine = arb_lambdify((), sp.Float("0.1", 30))()
        assert fine.rad() == 0 and fine != arb(0.1)  # 30 digits: a 100-bit binary value
        assert abs(fine - arb("0.1")) < 1e-30
        assert arb_lambdify((), sp.Integer(7))() == 7
        assert arb_lambdify((), sp.pi)().overlaps(arb.pi())
        f = arb_lambdify((x,), [x**2 / 3 + 2 * x, x**-2, sp.sin(x), sp.cos(x)])
        v = f(arb(3))
        assert v[0].contains(9) and v[1].contains(arb(1) / 9)
        s, c = arb_lambdify((x,), [sp.sin(x), sp.cos(x)])(arb.pi())
        assert s.contains(0) and c.contains(-1) and float(s.rad()) < 1e-30
    finally:
        ctx.prec = old


def test_non_autonomous_problem_refused():
    t = sp.Symbol("t")
    prob = CauchyProblem((x,), sp.Matrix([-x + t * x**2]), time=t)
    with pytest.raises(ValueError, match="autonomous"):
        remainder_bound(prob, lambda s: [[(-s).exp()]], [0.1], 1.0, pieces=10)


def test_dop853_of_the_scaled_problem_agrees_with_the_model():
    """The exact solution used above, by a second route: (2.2) integrated directly."""
    prob, x0, tau, T = scaled(BETA0, 8.0, -3.0)
    f = sp.lambdify(prob.state, list(prob.rhs), "numpy")
    sol = solve_ivp(lambda _, z: f(*z), (0, tau), x0, method="DOP853", rtol=1e-13, atol=1e-18)
    yT = GYRO.simulate(BETA0, 8.0, -3.0, T).sol(T)
    ts = GYRO.time_scale_s(BETA0)
    want = [yT[0], yT[1] - BETA0, ts * yT[2], ts * yT[3]]
    assert np.allclose(sol.y[:, -1], want, rtol=1e-10, atol=1e-14)
