"""The structured Taylor fast path (gyrodyn.stability.taylor) against independent methods."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gyrodyn.constants import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass
from gyrodyn.stability import monodromy
from gyrodyn.stability.floquet import LinearPeriodicSystem, MonodromyStatus
from gyrodyn.stability.lyapunov import reciprocal_invariants
from gyrodyn.stability.solve import floquet_monodromy
from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig


def koshlyakov_points(n, seed=3):
    rng = np.random.default_rng(seed)
    return HighLatitudeCompass(
        math.radians(80.0),
        EARTH.rate_rad_s,
        EARTH.schuler_frequency_sq,
        2.1e-5,
        rng.uniform(0.0, 0.6, n),
        2 * np.pi / rng.uniform(60.0, 1200.0, n),
    )


def scipy_monodromy(A, T, rtol=1e-13):
    sol = solve_ivp(
        lambda t, y: (A(t) @ y.reshape(A(0.0).shape)).ravel(),
        (0.0, T),
        np.eye(A(0.0).shape[0]).ravel(),
        method="DOP853",
        rtol=rtol,
        atol=rtol * 1e-3,
    )
    return sol.y[:, -1].reshape(A(0.0).shape)


def test_koshlyakov_4_5_matches_the_rk_engine_and_scipy():
    """Koshlyakov 1959, (4.5): A1, A2 from the Taylor path agree with the batched RK engine
    (both at rtol 1e-11; their sum of errors ~1e-10 relative) and with SciPy at 1e-13."""
    hl = koshlyakov_points(40)
    trig = TrigPolynomialSystem.from_function(hl.matrix, hl.period_s, max_harmonics=4)
    assert trig.harmonics == 1  # (4.5) is exactly A0 + sin(w t) B
    res = monodromy_trig(trig, rtol=1e-11)
    assert np.all(res.ok)
    rk = monodromy(hl.matrix, hl.period_s, rtol=1e-11)
    a, b = reciprocal_invariants(res.matrix), reciprocal_invariants(rk.matrix)
    for x, y in zip(a, b, strict=True):
        assert np.max(np.abs(x - y) / np.maximum(np.abs(y), 1)) < 1e-9
    for i in (0, 7, 19):
        one = HighLatitudeCompass(
            hl.latitude_rad, hl.earth_rate_rad_s, hl.nu2, hl.p2, hl.mu[i], hl.omega_rad_s[i]
        )
        ref = scipy_monodromy(one.matrix, float(one.period_s))
        assert np.max(np.abs(res.matrix[i] - ref)) < 1e-10 * np.max(np.abs(ref))
    assert np.max(res.liouville_residual) < 1e-12  # det M = exp(int tr A) = 1 here


def mathieu(a, q):
    """x'' + (a - 2 q cos 2t) x = 0 as A(t) = [[0, 1], [-a + 2 q cos 2t, 0]], period pi."""
    a, q = np.broadcast_arrays(np.asarray(a, float), np.asarray(q, float))
    A0 = np.zeros((*a.shape, 2, 2))
    A0[..., 0, 1] = 1.0
    A0[..., 1, 0] = -a
    C = np.zeros((*a.shape, 1, 2, 2))
    C[..., 0, 1, 0] = 2 * q
    return TrigPolynomialSystem.from_coefficients(A0, C, np.zeros_like(C), np.full(a.shape, np.pi))


def test_mathieu_q0_is_the_harmonic_oscillator():
    """q = 0: M is the rotation by sqrt(a) pi, trace 2 cos(pi sqrt(a)) (closed form)."""
    a = np.linspace(0.1, 30.0, 50)
    res = monodromy_trig(mathieu(a, 0.0), rtol=1e-12)
    tr = np.trace(res.matrix, axis1=-2, axis2=-1)
    assert np.max(np.abs(tr - 2 * np.cos(np.pi * np.sqrt(a)))) < 1e-10


def test_mathieu_against_scipy_and_the_first_tongue():
    """q != 0: trace against SciPy at rtol 1e-13; the first instability tongue of the Mathieu
    chart starts at a = 1 (|tr M| > 2 just inside, for small q; a = 1 - q + ... edge)."""
    a = np.array([0.5, 1.0, 2.5, 4.0, 7.3])
    q = np.array([0.3, 0.2, 1.0, 2.0, 0.7])
    res = monodromy_trig(mathieu(a, q), rtol=1e-12)
    for i in range(a.size):

        def A(t, i=i):
            return np.array([[0.0, 1.0], [-a[i] + 2 * q[i] * np.cos(2 * t), 0.0]])

        ref = scipy_monodromy(A, np.pi)
        assert np.max(np.abs(res.matrix[i] - ref)) < 1e-9 * max(1.0, np.max(np.abs(ref)))
    inside = monodromy_trig(mathieu(1.0, 0.2), rtol=1e-12).matrix
    outside = monodromy_trig(mathieu(1.5, 0.2), rtol=1e-12).matrix
    assert abs(np.trace(inside)) > 2 and abs(np.trace(outside)) < 2


def test_points_are_independent():
    """Each point has its own steps: its result does not depend on its neighbours."""
    hl = koshlyakov_points(30)
    trig = TrigPolynomialSystem.from_function(hl.matrix, hl.period_s, max_harmonics=2)
    full = monodromy_trig(trig, rtol=1e-10).matrix
    one = TrigPolynomialSystem.from_coefficients(trig.A0[5], trig.C[5], trig.S[5], trig.period_s[5])
    assert np.array_equal(monodromy_trig(one, rtol=1e-10).matrix, full[5])


def test_nonfinite_points_get_a_status_not_a_nan_chart():
    A0 = np.zeros((3, 2, 2))
    A0[:, 0, 1] = 1.0
    A0[:, 1, 0] = -1.0
    A0[1, 1, 0] = np.nan
    C = np.zeros((3, 1, 2, 2))
    res = monodromy_trig(TrigPolynomialSystem.from_coefficients(A0, C, C, 2 * np.pi), rtol=1e-10)
    assert res.status.tolist() == [0, MonodromyStatus.NONFINITE.code, 0]
    assert np.allclose(res.matrix[0], np.eye(2), atol=1e-9)


def test_bad_input():
    with pytest.raises(InputError, match="period"):
        TrigPolynomialSystem.from_coefficients(np.zeros((2, 2)), np.zeros((1, 2, 2)),
                                               np.zeros((1, 2, 2)), -1.0)  # fmt: skip
    with pytest.raises(InputError, match="coefficient shapes"):
        TrigPolynomialSystem.from_coefficients(np.zeros((2, 3)), np.zeros((1, 2, 2)),
                                               np.zeros((1, 2, 2)), 1.0)  # fmt: skip
    with pytest.raises(InputError, match="rtol"):
        monodromy_trig(mathieu(1.0, 0.1), rtol=0.5)


def test_fourier_form_and_refusal():
    """A smooth non-polynomial A(t) is resolved when its Fourier series converges within 64
    harmonics; one that converges too slowly is refused by method='taylor', and 'auto' falls
    back to the RK engine with the same answer."""

    def fast(t):  # 1/(2 + cos t): coefficients decay like 0.27^k
        t = np.asarray(t, dtype=float)
        A = np.zeros((*t.shape, 2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -1.0 / (2 + np.cos(t))
        return A

    def slow(t):  # 1/(1.05 + cos t): decay like 0.73^k, needs ~110 harmonics
        t = np.asarray(t, dtype=float)
        A = np.zeros((*t.shape, 2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -0.1 / (1.05 + np.cos(t))
        return A

    T = 2 * np.pi
    M_fast = floquet_monodromy(LinearPeriodicSystem(fast, T, 2), rtol=1e-11, method="taylor")
    assert np.max(np.abs(M_fast.matrix - scipy_monodromy(fast, T))) < 1e-9
    with pytest.raises(InputError, match="trigonometric polynomial"):
        floquet_monodromy(LinearPeriodicSystem(slow, T, 2), rtol=1e-11, method="taylor")
    auto = floquet_monodromy(LinearPeriodicSystem(slow, T, 2), rtol=1e-11)
    assert np.max(np.abs(auto.matrix - scipy_monodromy(slow, T))) < 1e-8


def test_half_period_symmetry_gives_the_same_monodromy():
    """(4.5) on circulations started North and the Mathieu equation have a reversing symmetry
    R A(-t) R = -A(t) (R a sign matrix): M = R X(T/2)^-1 R X(T/2) equals the full-period M;
    a phase-shifted harmonic (cos and sin mixed, no such R) is integrated over the full period."""
    from gyrodyn.stability.taylor import _reversing_symmetry

    hl = koshlyakov_points(25)
    trig = TrigPolynomialSystem.from_function(hl.matrix, hl.period_s, max_harmonics=2)
    assert _reversing_symmetry(trig) is not None
    half = monodromy_trig(trig, rtol=1e-12).matrix
    full = monodromy_trig(trig, rtol=1e-12, use_symmetry=False).matrix
    assert np.max(np.abs(half - full) / np.max(np.abs(full), axis=(-2, -1))[:, None, None]) < 1e-10
    assert _reversing_symmetry(mathieu(2.0, 0.5)) is not None
    shifted = TrigPolynomialSystem.from_coefficients(
        trig.A0[0], trig.S[0] * 0.6, trig.S[0] * 0.8, trig.period_s[0]
    )
    assert _reversing_symmetry(shifted) is None


def test_aliased_harmonics_are_not_taken_for_resolved():
    """A pure 20th harmonic sampled on the 8-harmonic grid folds onto a low harmonic; the
    off-grid probes see the mismatch and 'auto' falls back to the RK engine (same answer)."""

    def high(t):
        t = np.asarray(t, dtype=float)
        A = np.zeros((*t.shape, 2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -1.0 - 0.3 * np.cos(20 * t)
        return A

    T = 2 * np.pi
    trig = TrigPolynomialSystem.from_function(high, T, max_harmonics=8)
    assert trig.truncation.max() > 0.1
    auto = floquet_monodromy(LinearPeriodicSystem(high, T, 2), rtol=1e-11)
    assert np.max(np.abs(auto.matrix - scipy_monodromy(high, T))) < 1e-8
