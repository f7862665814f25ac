"""Tests of the generic stability numerics (gyrodyn.stability).

References are independent: scipy.linalg.expm, scipy.integrate.solve_ivp (DOP853), np.poly
and np.roots, the Runge-Kutta order conditions, and Liouville's formula.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from gyrodyn.models.two_rotor_gyrocompass import characteristic_coefficients_constant, tuned_matrix
from gyrodyn.stability import (
    LinearPeriodicSystem,
    MonodromyStatus,
    ReciprocalVerdict,
    biquadratic_expm,
    biquadratic_roots,
    biquadratic_stable,
    boundary_margins,
    characteristic_coefficients,
    classify_reciprocal,
    lyapunov_region,
    max_amplification,
    monodromy,
    reciprocal_invariants,
    reciprocal_multipliers,
    reciprocity_residual,
    solve_floquet,
    symplecticity_residual,
    tableaus,
    verdicts,
)

RNG_SEED = 20240607


def rel_max_err(got, want):
    """max |got - want| / max |want| over the last two axes (the max-norm relative error)."""
    got, want = np.asarray(got), np.asarray(want)
    return np.max(np.abs(got - want), axis=(-2, -1)) / np.max(np.abs(want), axis=(-2, -1))


# --- Butcher tableau ------------------------------------------------------------------------------

# The coefficients are double-precision rationals of size up to ~12 whose weighted sums cancel
# to O(1): rounding is a few hundred ulps at most, so 1e-13 absolute.
TAB_ATOL = 1e-13


def _order_conditions(b, a, c):
    """(value, exact) for the 17 rooted-tree conditions up to order 5 (Butcher)."""
    ac = a @ c
    ac2 = a @ c**2
    ac3 = a @ c**3
    aac = a @ ac
    aac2 = a @ ac2
    aaac = a @ aac
    acac = a @ (c * ac)
    return {
        1: [(b.sum(), 1.0)],
        2: [(b @ c, 1 / 2)],
        3: [(b @ c**2, 1 / 3), (b @ ac, 1 / 6)],
        4: [(b @ c**3, 1 / 4), (b @ (c * ac), 1 / 8), (b @ ac2, 1 / 12), (b @ aac, 1 / 24)],
        5: [
            (b @ c**4, 1 / 5),
            (b @ (c**2 * ac), 1 / 10),
            (b @ ac**2, 1 / 20),
            (b @ (c * ac2), 1 / 15),
            (b @ ac3, 1 / 20),
            (b @ (c * aac), 1 / 30),
            (b @ acac, 1 / 40),
            (b @ aac2, 1 / 60),
            (b @ aaac, 1 / 120),
        ],
    }


def test_dormand_prince_row_sums_equal_nodes():
    t = tableaus.DORMAND_PRINCE_54
    np.testing.assert_allclose(t.a.sum(axis=1), t.c, rtol=0, atol=TAB_ATOL)
    assert np.all(np.triu(t.a) == 0), "explicit: a strictly lower triangular"
    assert t.stages == 7 and t.order == 5 and t.error_order == 4


def test_dormand_prince_b_has_order_5():
    t = tableaus.DORMAND_PRINCE_54
    conds = _order_conditions(t.b, t.a, t.c)
    for order in range(1, 6):
        for k, (value, exact) in enumerate(conds[order]):
            assert value == pytest.approx(exact, abs=TAB_ATOL), (order, k)


def test_dormand_prince_b_hat_has_order_4_not_5():
    t = tableaus.DORMAND_PRINCE_54
    conds = _order_conditions(t.b_hat, t.a, t.c)
    for order in range(1, 5):
        for k, (value, exact) in enumerate(conds[order]):
            assert value == pytest.approx(exact, abs=TAB_ATOL), (order, k)
    # an embedded pair: b_hat must differ from b at order 5, or the error estimate is void
    assert any(abs(v - e) > 1e-6 for v, e in conds[5])


def test_dormand_prince_first_same_as_last():
    # FSAL: the last stage is evaluated at the propagated solution (c = 1, a[-1] = b)
    t = tableaus.DORMAND_PRINCE_54
    assert t.c[-1] == 1.0
    np.testing.assert_array_equal(t.a[-1], t.b)


# --- monodromy: constant coefficients -------------------------------------------------------------

# The step control keeps each local error below rtol * ||X||; the global error is at most the
# sum over the steps, damped or amplified by ||exp(A s)|| ~ e^{||A|| T}. With rtol = 1e-11,
# ~100 steps and ||A|| T ~ 2, a relative error of 1e-9 leaves a wide margin (observed ~1e-11).


def test_monodromy_constant_matrix_is_expm():
    rng = np.random.default_rng(RNG_SEED)
    A = rng.normal(size=(3, 3))
    T = 1.3
    res = monodromy(lambda t: A, T, rtol=1e-11)
    assert res.matrix.shape == (3, 3)
    assert res.ok
    assert rel_max_err(res.matrix, scipy.linalg.expm(A * T)) < 1e-9


def test_monodromy_batch_of_constant_matrices():
    rng = np.random.default_rng(RNG_SEED + 1)
    A = rng.normal(size=(3, 2, 3, 3)) * np.array([0.3, 1.0])[None, :, None, None]
    T = 1.7
    res = monodromy(lambda t: A, T, rtol=1e-11)
    assert res.matrix.shape == (3, 2, 3, 3)
    assert res.status.shape == (3, 2)
    assert np.all(res.ok)
    want = np.array([[scipy.linalg.expm(A[i, j] * T) for j in range(2)] for i in range(3)])
    assert np.all(rel_max_err(res.matrix, want) < 1e-9)
    # the constant trace integrates exactly: Liouville holds to the error of det(M)
    assert np.all(res.liouville_residual < 1e-9)


def test_monodromy_period_array_broadcasts():
    rng = np.random.default_rng(RNG_SEED + 2)
    A = rng.normal(size=(3, 1, 2, 2))
    periods = np.array([0.5, 1.0, 2.0, 3.0])  # (4,) against batch (3, 1) -> (3, 4)
    res = monodromy(lambda t: A, periods, rtol=1e-11)
    assert res.matrix.shape == (3, 4, 2, 2)
    want = np.array([[scipy.linalg.expm(A[i, 0] * T) for T in periods] for i in range(3)])
    assert np.all(rel_max_err(res.matrix, want) < 1e-9)


def test_monodromy_single_matrix_many_periods():
    A = np.array([[0.0, 1.0], [-4.0, -0.1]])
    periods = np.array([0.3, 1.1, 2.9])
    res = monodromy(lambda t: A, periods, rtol=1e-11)
    assert res.matrix.shape == (3, 2, 2)
    for k, T in enumerate(periods):
        assert rel_max_err(res.matrix[k], scipy.linalg.expm(A * T)) < 1e-9


# --- monodromy: Mathieu/Hill equations ------------------------------------------------------------

MATHIEU_A = np.array([1.0, 2.5, 0.3, 4.0, -0.5])
MATHIEU_B = np.array([0.5, 1.0, 0.2, 2.0, 0.3])


def mathieu_matrix(a, b, c=0.0):
    """A(t) of x'' + c x' + (a + 2 b cos 2t) x = 0, batched over (a, b); period pi."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)

    def A(t):
        q = a + 2 * b * np.cos(2 * np.asarray(t))
        M = np.zeros((*q.shape, 2, 2))
        M[..., 0, 1] = 1.0
        M[..., 1, 0] = -q
        M[..., 1, 1] = -c
        return M

    return A


def mathieu_reference(a, b, c=0.0, rtol=1e-12, atol=1e-14):
    """X(pi) by scipy's DOP853, one point at a time."""

    def rhs(t, y):
        A = np.array([[0.0, 1.0], [-(a + 2 * b * math.cos(2 * t)), -c]])
        return (A @ y.reshape(2, 2)).ravel()

    sol = solve_ivp(rhs, (0.0, math.pi), np.eye(2).ravel(), method="DOP853", rtol=rtol, atol=atol)
    assert sol.success
    return sol.y[:, -1].reshape(2, 2)


@pytest.fixture(scope="module")
def mathieu_ref():
    return np.array([mathieu_reference(a, b) for a, b in zip(MATHIEU_A, MATHIEU_B, strict=True)])


def test_mathieu_monodromy_matches_dop853(mathieu_ref):
    # DOP853 at rtol 1e-12 is good to ~1e-12; the engine at its default rtol = 1e-10 is
    # good to N_steps * rtol ~ 2e-8 at the very worst (observed ~1e-10): tolerance 1e-8.
    res = monodromy(mathieu_matrix(MATHIEU_A, MATHIEU_B), math.pi)
    assert res.matrix.shape == (5, 2, 2)
    assert np.all(res.ok)
    err = rel_max_err(res.matrix, mathieu_ref)
    assert np.all(err < 1e-8), err
    # the reported error estimate is an upper estimate of the actual error (within 10x)
    assert np.all(err < 10 * np.maximum(res.error_estimate, 1e-15))


def test_mathieu_monodromy_is_unimodular(mathieu_ref):
    # tr A = 0: det M = 1 (Liouville); the residual is the error of det M ~ ||M||^2 * error
    res = monodromy(mathieu_matrix(MATHIEU_A, MATHIEU_B), math.pi)
    assert np.all(res.liouville_residual < 1e-8)
    np.testing.assert_allclose(np.linalg.det(res.matrix), 1.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(np.linalg.det(mathieu_ref), 1.0, rtol=0, atol=1e-10)


def test_damped_hill_equation_liouville():
    # tr A = -c: det M = exp(-c T). At rtol = 1e-12 the error of M is ~1e-12 relative, so
    # that of det M (a 2x2 product of entries ~ ||M||^2 / det M ~ 10) is ~1e-11 << 1e-9.
    c = np.array([0.1, 0.5, 2.0])
    a, b = np.array([1.0, 2.0, 3.0]), np.array([0.4, 0.7, 0.2])
    res = monodromy(mathieu_matrix(a, b, c), math.pi, rtol=1e-12)
    assert np.all(res.ok)
    assert np.all(res.liouville_residual < 1e-9)
    np.testing.assert_allclose(np.linalg.det(res.matrix), np.exp(-c * math.pi), rtol=1e-9)
    ref = np.array([mathieu_reference(ai, bi, ci) for ai, bi, ci in zip(a, b, c, strict=True)])
    assert np.all(rel_max_err(res.matrix, ref) < 1e-8)


def test_monodromy_error_decreases_with_rtol():
    a, b = MATHIEU_A[:3], MATHIEU_B[:3]
    ref = np.array(
        [mathieu_reference(ai, bi, rtol=1e-13, atol=1e-15) for ai, bi in zip(a, b, strict=True)]
    )
    errs = []
    for rtol in (1e-6, 1e-8, 1e-10):
        res = monodromy(mathieu_matrix(a, b), math.pi, rtol=rtol)
        errs.append(np.max(rel_max_err(res.matrix, ref)))
    # with per-step control of a 5th-order pair the global error scales ~ rtol: each 100x
    # tighter tolerance must buy at least 10x, and each error stays within 100 * rtol
    assert errs[0] > 10 * errs[1] > 100 * errs[2], errs
    for e, rtol in zip(errs, (1e-6, 1e-8, 1e-10), strict=True):
        assert e < 100 * rtol


def test_nonfinite_point_is_flagged_and_others_stay_accurate(mathieu_ref):
    base = mathieu_matrix(MATHIEU_A, MATHIEU_B)

    def A(t):
        M = base(t)
        M[2, 1, 0] = np.nan
        return M

    res = monodromy(A, math.pi)
    assert res.status[2] == MonodromyStatus.NONFINITE.code
    assert res.statuses()[2] is MonodromyStatus.NONFINITE
    others = np.array([0, 1, 3, 4])
    assert np.all(res.status[others] == MonodromyStatus.OK.code)
    assert np.all(rel_max_err(res.matrix[others], mathieu_ref[others]) < 1e-8)
    assert not res.ok[2]


def test_nonfinite_late_in_the_period():
    # a point whose A(t) becomes nan only after t = 1 is still flagged
    base = mathieu_matrix(MATHIEU_A[:2], MATHIEU_B[:2])

    def A(t):
        M = base(t)
        if float(np.max(t)) > 1.0:
            M[1] = np.nan
        return M

    res = monodromy(A, math.pi)
    assert res.statuses().tolist() == [MonodromyStatus.OK, MonodromyStatus.NONFINITE]


def test_infinite_entry_is_flagged_nonfinite():
    # an infinite entry is non-finite too: the point gets NONFINITE, the others are unharmed
    base = mathieu_matrix(MATHIEU_A[:2], MATHIEU_B[:2])

    def A(t):
        M = base(t)
        M[1, 1, 0] = -np.inf
        return M

    res = monodromy(A, math.pi)
    assert res.statuses().tolist() == [MonodromyStatus.OK, MonodromyStatus.NONFINITE]


def test_monodromy_status_codes_round_trip():
    for s in MonodromyStatus:
        assert MonodromyStatus.from_code(s.code) is s


# --- Lyapunov's criterion ------------------------------------------------------------------------

J4 = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.eye(2), np.zeros((2, 2))]])


def random_symplectic(rng, scale=0.7):
    S = rng.normal(size=(4, 4)) * scale
    S = S + S.T
    return scipy.linalg.expm(J4 @ S)


def principal_minors_2x2(M):
    return sum(M[i, i] * M[j, j] - M[i, j] * M[j, i] for i in range(4) for j in range(i + 1, 4))


def test_reciprocal_invariants_of_symplectic_matrix():
    rng = np.random.default_rng(RNG_SEED + 3)
    for _ in range(5):
        M = random_symplectic(rng)
        A1, A2 = reciprocal_invariants(M)
        assert A1 == pytest.approx(-np.trace(M), rel=1e-14, abs=1e-14)
        assert A2 == pytest.approx(principal_minors_2x2(M), rel=1e-14, abs=1e-14)
        # the characteristic polynomial of a symplectic matrix is reciprocal:
        # np.poly(M) = [1, A1, A2, A1, 1]; np.poly goes through the eigenvalues, whose error
        # is ~eps ||M|| per root, so compare to 1e-10 relative to ||M||^2
        p = np.poly(M)
        scale = np.max(np.abs(M)) ** 2
        np.testing.assert_allclose(p, [1.0, A1, A2, A1, 1.0], rtol=0, atol=1e-10 * scale)


def test_characteristic_coefficients_match_np_poly():
    rng = np.random.default_rng(RNG_SEED + 4)
    Ms = rng.normal(size=(6, 4, 4))
    got = characteristic_coefficients(Ms)
    assert got.shape == (6, 5)
    for M, c in zip(Ms, got, strict=True):
        np.testing.assert_allclose(c, np.poly(M), rtol=1e-10, atol=1e-10)


def test_reciprocity_and_symplecticity_residuals():
    rng = np.random.default_rng(RNG_SEED + 5)
    M = random_symplectic(rng)
    scale = np.max(np.abs(M)) ** 2
    assert symplecticity_residual(M, J4) < 1e-13 * scale
    assert reciprocity_residual(M) < 1e-12 * scale
    R = rng.normal(size=(4, 4))
    assert symplecticity_residual(R, J4) > 0.1
    assert reciprocity_residual(R) > 1e-3


def _roots_test_stable(A1, A2):
    """All roots of rho^4 + A1 rho^3 + A2 rho^2 + A1 rho + 1 on |rho| = 1 and distinct."""
    r = np.roots([1.0, A1, A2, A1, 1.0])
    on_circle = np.all(np.abs(np.abs(r) - 1.0) < 1e-9)
    gaps = np.abs(r[:, None] - r[None, :])[np.triu_indices(4, 1)]
    return bool(on_circle and np.min(gaps) > 1e-6)


def test_lyapunov_region_agrees_with_roots():
    # 1e-3 from a boundary the roots are >= ~sqrt(1e-3) / 4 ~ 1e-2 off the circle (or apart),
    # far more than np.roots' error (~1e-13 for simple roots) and the 1e-9 / 1e-6 thresholds.
    rng = np.random.default_rng(RNG_SEED + 6)
    A1 = rng.uniform(-5, 5, 3000)
    A2 = rng.uniform(-3, 7, 3000)
    margins = np.stack(boundary_margins(A1, A2))
    keep = np.all(np.abs(margins) > 1e-3, axis=0)
    A1, A2 = A1[keep], A2[keep]
    region = lyapunov_region(A1, A2)
    by_roots = np.array([_roots_test_stable(x, y) for x, y in zip(A1, A2, strict=True)])
    assert region.sum() > 50 and (~region).sum() > 50  # the sample covers both sides
    np.testing.assert_array_equal(region, by_roots)


def _invariants_of(multipliers):
    p = np.poly(multipliers).real
    np.testing.assert_allclose([p[3], p[4]], [p[1], 1.0], atol=1e-12)  # reciprocal
    return p[1], p[2]


def test_classify_reciprocal_instability_types():
    V = ReciprocalVerdict
    e = np.exp(1j)
    cases = [
        ([2, 0.5, e, e.conjugate()], V.UNSTABLE_REAL_POSITIVE),
        ([-2, -0.5, e, e.conjugate()], V.UNSTABLE_REAL_NEGATIVE),
        (
            [1.3 * np.exp(0.7j), 1.3 * np.exp(-0.7j), np.exp(0.7j) / 1.3, np.exp(-0.7j) / 1.3],
            V.UNSTABLE_COMPLEX,
        ),
        ([np.exp(0.5j), np.exp(-0.5j), np.exp(2.0j), np.exp(-2.0j)], V.STABLE),
    ]
    A1 = np.array([_invariants_of(m)[0] for m, _ in cases])
    A2 = np.array([_invariants_of(m)[1] for m, _ in cases])
    codes = classify_reciprocal(A1, A2, 1e-9)
    assert codes.dtype == np.int8
    assert verdicts(codes).tolist() == [want for _, want in cases]
    # lyapunov_region agrees on the stable one only
    assert lyapunov_region(A1, A2).tolist() == [False, False, False, True]


def test_classify_reciprocal_undecided_near_boundary():
    V = ReciprocalVerdict
    # A1 = 0, A2 = 2 - d: Krein margin A1^2 - 4 (A2 - 2) = 4 d; the region is left at A2 = 2
    d = 1e-4
    A1, A2 = 0.0, 2.0 - d
    assert verdicts(classify_reciprocal(A1, A2, 0.1 * d)).item() is V.STABLE
    assert verdicts(classify_reciprocal(A1, A2, 2 * d)).item() is V.UNDECIDED
    # near rho = +1: A2 + 2 + 2 A1 = d
    A1, A2 = -1.5, 1.0 + d
    assert verdicts(classify_reciprocal(A1, A2, 0.1 * d)).item() is V.STABLE
    assert verdicts(classify_reciprocal(A1, A2, 2 * d)).item() is V.UNDECIDED
    # exactly on a boundary without tolerance: not decided either way
    assert verdicts(classify_reciprocal(0.0, 2.0)).item() is V.UNDECIDED


def test_reciprocal_multipliers_are_the_roots():
    rng = np.random.default_rng(RNG_SEED + 7)
    A1 = rng.uniform(-5, 5, 40)
    A2 = rng.uniform(-3, 7, 40)
    margins = np.stack(boundary_margins(A1, A2))
    keep = np.all(np.abs(margins) > 1e-2, axis=0)  # simple roots: error ~eps / gap
    rho = reciprocal_multipliers(A1[keep], A2[keep])
    assert rho.shape == (keep.sum(), 4)
    for r, a1, a2 in zip(rho, A1[keep], A2[keep], strict=True):
        ref = np.roots([1.0, a1, a2, a1, 1.0])
        d = np.abs(r[:, None] - ref[None, :])
        assert np.max(np.min(d, axis=1)) < 1e-9
        assert np.max(np.min(d, axis=0)) < 1e-9  # a bijection, not 4 copies of one root


def test_reciprocal_multipliers_on_circle_exactly_in_region():
    # sigma = rho + 1/rho: two distinct values in (-2, 2) give A1 = -(s1 + s2), A2 = 2 + s1 s2
    s1, s2 = np.array([1.0, 1.9, -1.7]), np.array([-0.5, 1.2, 0.3])
    A1, A2 = -(s1 + s2), 2 + s1 * s2
    assert np.all(lyapunov_region(A1, A2))
    rho = reciprocal_multipliers(A1, A2)
    np.testing.assert_allclose(np.abs(rho), 1.0, rtol=0, atol=1e-14)


def test_reciprocal_multipliers_keep_the_small_ones_accurate():
    """A violently unstable quadruple rho = 1e6 e^{+-i}, 1e-6 e^{+-i}: the small pair comes
    from the product of the roots, so it keeps full relative accuracy (a difference of two
    O(1e6) numbers would leave none of it)."""
    r = 1e6 * np.exp(1j * np.array([1.0, -1.0]))
    rho = np.concatenate([r, 1 / r])
    c = np.poly(rho).real  # 1, A1, A2, A1, 1
    out = reciprocal_multipliers(c[1], c[2])
    for want in rho:
        assert np.min(np.abs(out - want) / np.abs(want)) < 1e-9


def test_solve_floquet_multipliers_are_the_eigenvalues_of_M():
    """Koshlyakov 1959, (4.5): the multipliers solve_floquet reads from A1, A2 (reciprocal
    equation) are the eigenvalues of the monodromy matrix, to the integration error, on
    stable and unstable points alike."""
    from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass
    from gyrodyn.stability.solve import solve_floquet

    rng = np.random.default_rng(RNG_SEED + 11)
    hl = HighLatitudeCompass(
        math.radians(80.0), 7.292115e-5, 0.15376e-5, 2.1e-5,
        rng.uniform(0.0, 0.6, 60), 2 * np.pi / rng.uniform(60.0, 1200.0, 60),
    )  # fmt: skip
    sol = solve_floquet(hl.system(), rtol=1e-12)
    assert np.any(sol.A1**2 > 0) and len(set(sol.verdict.tolist())) > 1
    eig = np.linalg.eigvals(sol.monodromy.matrix)
    scale = np.max(np.abs(eig), axis=-1)
    for r, e, s in zip(sol.multipliers, eig, scale, strict=True):
        d = np.abs(r[:, None] - e[None, :])
        # simple multipliers move by (error of M ~1e-12) / (their gap, > 1e-4 here)
        assert np.max(np.min(d, axis=1)) < 1e-8 * s
        assert np.max(np.min(d, axis=0)) < 1e-8 * s


# --- biquadratic closed form ---------------------------------------------------------------------

NU2 = 0.15376e-5
P2 = 2.03e-5
U = 7.292115e-5
PHI = math.radians(80.0)


def _balanced_error(E, A, t):
    """Max-norm relative error of E against expm(A t), both in balanced coordinates.

    The entries of (2.3) span five orders of magnitude; a diagonal similarity D (from
    scipy's balancing) maps rounding bounds |fl(XY) - XY| <= n eps |X||Y| onto themselves,
    so in D^-1 E D the closed form is as accurate as for a well-scaled matrix.
    """
    B, T = scipy.linalg.matrix_balance(A, permute=False)  # B = T^-1 A T, T diagonal
    d = np.diag(T)
    ref = scipy.linalg.expm(B * t)
    got = E * d[None, :] / d[:, None]
    return rel_max_err(got, ref)


@pytest.mark.parametrize(
    ("Omega2", "in_band"),
    [(1.02438e-5, True), (4.0e-5, False)],  # nu2 < Omega2 < p2, and > p2
)
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_biquadratic_expm_matches_expm(Omega2, in_band, sign):
    Omega = sign * math.sqrt(Omega2)
    A = tuned_matrix(PHI, U, NU2, P2, Omega)
    b, c = characteristic_coefficients_constant(P2, NU2, Omega2)
    # premise: A has the even characteristic polynomial lambda^4 + b lambda^2 + c
    # (np.poly goes through eigenvalues ~3e-3 computed to ~eps * ||A|| ~ 3e-17 absolute)
    p = np.poly(A)
    lam = math.sqrt(b)  # scale of the eigenvalues
    assert abs(p[1]) < 1e-10 * lam and abs(p[3]) < 1e-10 * lam**3
    assert p[2] == pytest.approx(b, rel=1e-10)
    assert p[4] == pytest.approx(c, rel=1e-8)
    roots = biquadratic_roots(b, c)
    l1, l2 = roots[0] ** 2, roots[2] ** 2
    np.testing.assert_allclose([l1 * l2, -(l1 + l2)], [c, b], rtol=1e-12)
    if in_band:  # (2.7): c < 0, lambda^2 = m^2 > 0 and -q^2 < 0; the positive root first
        assert l1.real > 0 > l2.real
        assert not biquadratic_stable(b, c)
    else:  # Omega^2 > p^2: both lambda^2 < 0, bounded motion
        assert l1.real < 0 and l2.real < 0
        assert biquadratic_stable(b, c)
    np.testing.assert_allclose([l1.imag, l2.imag], 0.0, atol=1e-12 * b)
    t = 120.0
    E = biquadratic_expm(A, t, l1, l2)
    assert E.shape == (4, 4) and E.dtype == float
    # the closed form divides by l1 - l2 ~ b and cancels terms ~ ||A^2|| / |l1 - l2| ~ 10-100
    # times larger than the result: ~1e-13 at worst; scipy's expm adds ~1e-15 (observed ~1e-16)
    assert _balanced_error(E, A, t) < 1e-12
    # unbalanced, as a plain check of the whole matrix
    assert rel_max_err(E, scipy.linalg.expm(A * t)) < 1e-12


def test_biquadratic_expm_batched():
    Omega = np.array([math.sqrt(1.02438e-5), -math.sqrt(4.0e-5), 0.002])
    t = np.array([60.0, 120.0, 300.0])
    A = tuned_matrix(PHI, U, NU2, P2, Omega)
    b, c = characteristic_coefficients_constant(P2, NU2, Omega**2)
    roots = biquadratic_roots(b, c)
    E = biquadratic_expm(A, t, roots[..., 0] ** 2, roots[..., 2] ** 2)
    assert E.shape == (3, 4, 4)
    for k in range(3):
        assert _balanced_error(E[k], A[k], t[k]) < 1e-12


def test_biquadratic_roots_solve_the_quartic():
    b = np.array([3.0, 1.0, -2.0, 5.0])
    c = np.array([2.0, -6.0, 0.5, 6.0])
    r = biquadratic_roots(b, c)
    assert r.shape == (4, 4)
    resid = r**4 + b[:, None] * r**2 + c[:, None]
    np.testing.assert_allclose(np.abs(resid), 0.0, atol=1e-12)
    for k in range(4):
        ref = np.roots([1.0, 0.0, b[k], 0.0, c[k]])
        assert np.max(np.min(np.abs(r[k][:, None] - ref[None, :]), axis=1)) < 1e-10
    # (2.6): stable iff b > 0, c > 0 and b^2 > 4c (all roots purely imaginary, simple)
    stable = biquadratic_stable(b, c)
    np.testing.assert_array_equal(stable, [True, False, False, True])
    np.testing.assert_array_equal(np.all(np.abs(r[stable].real) < 1e-12, axis=-1), True)


# --- maximal amplification -----------------------------------------------------------------------


def test_max_amplification_of_rotation_is_one():
    # x' = w(t) J2 x with J2 = [[0, 1], [-1, 0]]: X(t) is a rotation by int w, ||X||_2 = 1.
    # max_amplification clamps below at 1, so the check is that the integrated X never
    # exceeds it by more than the integration error (~1e-10).
    J2 = np.array([[0.0, 1.0], [-1.0, 0.0]])

    def A(t):
        return (1.0 + 0.5 * np.cos(np.asarray(t)))[..., None, None] * J2

    system = LinearPeriodicSystem(A, 2 * math.pi, 2, name="rotation")
    amp, t_at = max_amplification(system, 10.0, samples=100)
    assert float(amp) == pytest.approx(1.0, abs=1e-9)
    assert 0 < float(t_at) <= 10.0


def test_max_amplification_of_hyperbolic_system():
    # x' = diag(1, -1) x: ||X(t)||_2 = e^t, largest at the end of [0, t_end]
    A = np.diag([1.0, -1.0])
    system = LinearPeriodicSystem(lambda t: A, 1.0, 2, name="saddle")
    t_end = 2.5
    amp, t_at = max_amplification(system, t_end, samples=50)
    # the global error of exp(t) at rtol 1e-10 over ~50 output-clipped steps is ~1e-9 relative
    assert float(amp) == pytest.approx(math.exp(t_end), rel=1e-8)
    assert float(t_at) == pytest.approx(t_end, rel=1e-14)


def test_max_amplification_batched_and_weighted():
    rates = np.array([0.5, 1.0, 2.0])
    A = np.zeros((3, 2, 2))
    A[:, 0, 0], A[:, 1, 1] = rates, -rates
    system = LinearPeriodicSystem(lambda t: A, 1.0, 2)
    # diagonal weights commute with a diagonal X: the amplification is unchanged
    w = np.array([[1.0, 10.0]] * 3)
    amp, t_at = max_amplification(system, 1.5, weights=w, samples=30)
    assert amp.shape == (3,)
    np.testing.assert_allclose(amp, np.exp(rates * 1.5), rtol=1e-8)
    np.testing.assert_allclose(t_at, 1.5, rtol=1e-14)


def test_solution_past_overflow_keeps_invariants_multipliers_and_growth():
    """A Hamiltonian system whose monodromy matrix outgrows 1e100 in one period (stored as
    M exp(-log_scale)): A1 = -tr M, the log multipliers and the growth rate are those of
    the exact M = exp(A T) = [[cosh T, sinh T], [sinh T, cosh T]] (+) rotation by T."""
    A0 = np.zeros((4, 4))
    A0[0, 1] = A0[1, 0] = 1.0  # a hyperbolic pair +-1
    A0[2, 3], A0[3, 2] = 1.0, -1.0  # an elliptic pair +-i
    J = np.zeros((4, 4))
    J[0, 1], J[1, 0], J[2, 3], J[3, 2] = 1.0, -1.0, 1.0, -1.0
    T = 300.0
    system = LinearPeriodicSystem(
        lambda t: np.broadcast_to(A0, (*np.shape(t), 4, 4)), T, 4, J, "hyperbolic", harmonics=0
    )
    sol = solve_floquet(system)
    assert float(sol.monodromy.log_scale) > 0  # the matrix was renormalized
    # -tr M = -(2 cosh T + 2 cos T), dominated by e^T
    assert float(sol.A1) == pytest.approx(-(2 * math.cosh(T) + 2 * math.cos(T)), rel=1e-9)
    logs = sol.log_multipliers
    assert logs[0].real == pytest.approx(T, rel=1e-12)
    assert logs[3].real == pytest.approx(-T, rel=1e-12)
    np.testing.assert_allclose(np.abs(logs[1:3].real), 0.0, atol=1e-9)
    # the elliptic pair e^(+-iT): arguments +-T modulo 2 pi
    arg = abs(float(logs[1].imag))
    assert min(abs(math.remainder(arg - T, 2 * math.pi)),
               abs(math.remainder(arg + T, 2 * math.pi))) < 1e-9  # fmt: skip
    assert float(sol.growth_rate) == pytest.approx(1.0, rel=1e-12)
    assert sol.verdicts().item() is ReciprocalVerdict.UNSTABLE_REAL_POSITIVE
    # the stored M exp(-log_scale) is not symplectic: no residual is claimed for it
    assert np.isnan(sol.reciprocity_residual) and np.isnan(sol.symplecticity_residual)
