"""Two-rotor gyrocompass (Koshlyakov 1959): the model against the paper and against itself."""

import math
import warnings

import numpy as np
import pytest
from scipy.linalg import expm

from conftest import scipy_monodromy
from gyrodyn.constants import EARTH, KNOT_M_S
from gyrodyn.errors import ApproximationWarning, InputError, TuningWarning
from gyrodyn.models.two_rotor_gyrocompass import (
    HighLatitudeCompass,
    TwoRotorGyrocompass,
    characteristic_coefficients_constant,
    constant_coefficient_stable,
    critical_speed_m_s,
    full_matrix,
    omega_coupling,
    symplectic_form_full,
    symplectic_form_tuned,
    tuned_matrix,
    two_rotor_system,
)
from gyrodyn.scenarios import Maneuver
from gyrodyn.stability import (
    biquadratic_roots,
    lyapunov_region,
    max_amplification,
    reciprocal_invariants,
    solve_floquet,
)

PHI = math.radians(80.0)
U = EARTH.rate_rad_s


def _quiet(fn, *a, **k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TuningWarning)
        return fn(*a, **k)


def test_tuned_matrix_is_1_2_under_tuning():
    """(2.3) is (1.2) in the variables (2.1) when 2Bg = Pl R u (2.2)."""
    e = EARTH
    Pl = 0.45
    compass = TwoRotorGyrocompass(Pl, 0.02, Pl * e.equatorial_speed_m_s / e.gravity_m_s2, e)
    assert compass.tuning_ratio == pytest.approx(1.0, rel=1e-15)
    sin2 = np.sin(PHI) ** 2
    Omega = 3.1e-3
    Ay = full_matrix(compass, sin2, Omega)
    # x1 = y1 / (R u cos phi), x4 = y4 / (2B sin phi): A_x = D A_y D^-1
    D = np.diag(
        [
            1 / (e.equatorial_speed_m_s * np.cos(PHI)),
            1,
            1,
            1 / (compass.spin_momentum_N_m_s * np.sin(PHI)),
        ]
    )
    Ax = D @ Ay @ np.linalg.inv(D)
    expected = tuned_matrix(PHI, U, e.schuler_frequency_sq, compass.p2(sin2), Omega)
    np.testing.assert_allclose(Ax, expected, rtol=1e-13, atol=1e-18)


@pytest.mark.parametrize("Omega", [0.0, 2.5e-3, -4e-3])
def test_hamiltonian_structure(Omega):
    """A^T J + J A = 0 for every Omega and p: the reason the characteristic equation is reciprocal."""
    A = tuned_matrix(PHI, U, 1.5e-6, 2.1e-5, Omega)
    J = symplectic_form_tuned(PHI)
    np.testing.assert_allclose(A.T @ J + J @ A, 0, atol=1e-15)
    c = TwoRotorGyrocompass.koshlyakov1959()
    Ay = full_matrix(c, 0.97, Omega)
    Jy = symplectic_form_full(c)
    np.testing.assert_allclose(
        Ay.T @ Jy + Jy @ Ay, 0, atol=1e-12 * np.abs(Ay).max() * np.abs(Jy).max()
    )


def test_3_7_second_order_form():
    """(3.7): x1'' + (nu^2 - Omega^2) x1 = 2 Omega tg(phi) x4' for constant Omega (and ctg for x4)."""
    nu2, p2, Om = 1.5376e-6, 2.03e-5, 3.2e-3
    A = tuned_matrix(PHI, U, nu2, p2, Om)
    x0 = np.array([0.3, -0.2, 0.5, 0.1])
    x, dx, ddx = x0, A @ x0, A @ A @ x0
    assert ddx[0] + (nu2 - Om**2) * x[0] == pytest.approx(2 * Om * np.tan(PHI) * dx[3], rel=1e-12)
    assert ddx[3] + (p2 - Om**2) * x[3] == pytest.approx(-2 * Om / np.tan(PHI) * dx[0], rel=1e-12)


def test_characteristic_polynomial_2_5():
    """(2.5): det(lambda I - A) = lambda^4 + b lambda^2 + c for constant Omega, p."""
    nu2, p2 = 1.5376e-6, 2.03e-5
    for Om2 in (0.5e-6, 1.02438e-5, 4e-5):
        A = tuned_matrix(PHI, U, nu2, p2, math.sqrt(Om2))
        b, c = characteristic_coefficients_constant(p2, nu2, Om2)
        coeffs = np.poly(A)
        # odd coefficients vanish to rounding of the eigenvalues (|lambda| <= sqrt(b))
        assert abs(coeffs[1]) < 1e-12 * math.sqrt(b) and abs(coeffs[3]) < 1e-12 * b**1.5
        np.testing.assert_allclose(coeffs[[2, 4]], [b, c], rtol=1e-9)
        # (2.6)/(2.7): bounded iff Omega^2 outside the band (nu^2, p^2)
        assert bool(constant_coefficient_stable(p2, nu2, Om2)) == (not (nu2 < Om2 < p2))
        grows = np.max(np.linalg.eigvals(A).real) > 1e-9
        assert grows == (nu2 < Om2 < p2)


def test_critical_speed_4_12():
    """(4.12): Omega0 = nu exactly at v = (pi/2)(T/T0) R u cos(phi)."""
    T = 240.0
    v = float(critical_speed_m_s(T, PHI))
    circ = Maneuver.circulation(PHI, v, T)
    hl = _quiet(HighLatitudeCompass.from_physical, TwoRotorGyrocompass.koshlyakov1959(), circ)
    assert float(hl.Omega0) == pytest.approx(EARTH.schuler_frequency_rad_s, rel=1e-12)


def test_first_approximation_matches_4_15_coefficients(paper):
    """The closed form against Koshlyakov's printed coefficients C1, D1, E1, G1 of (4.15)."""
    hl = HighLatitudeCompass.from_paper(**paper)
    fa = hl.first_approximation()
    m, q, Om0 = float(fa.m), float(fa.q), float(fa.Omega0)
    p2, nu2 = paper["p2"], paper["nu2"]
    k = nu2 / (U * np.cos(PHI))
    t = 120.0
    for x0 in np.eye(4):
        C1 = ((m**2 + p2 + Om0**2) * x0[0] - 2 * k * Om0 * x0[2]) / (m**2 + q**2)
        D1 = (
            k * (m**2 + p2 - Om0**2) * x0[1] - Om0 * (m**2 + Om0**2 - p2) * np.tan(PHI) * x0[3]
        ) / (m * (m**2 + q**2))
        E1 = -((p2 + Om0**2 - q**2) * x0[0] - 2 * k * Om0 * x0[2]) / (m**2 + q**2)
        G1 = -(
            k * (p2 - Om0**2 - q**2) * x0[1] - Om0 * (Om0**2 - p2 - q**2) * np.tan(PHI) * x0[3]
        ) / (q * (m**2 + q**2))
        x1 = C1 * np.cosh(m * t) + D1 * np.sinh(m * t) + E1 * np.cos(q * t) + G1 * np.sin(q * t)
        assert (fa.first_half @ x0)[0] == pytest.approx(x1, rel=1e-10, abs=1e-12)


def test_first_approximation_vs_expm_and_sign_flip(paper):
    """Second half-period: (4.15) with Omega0 -> -Omega0, i.e. exp(A(+Omega0) pi/omega)."""
    hl = HighLatitudeCompass.from_paper(**paper)
    fa = hl.first_approximation()
    Om0 = float(fa.Omega0)
    for sign, P in ((-1, fa.first_half), (1, fa.second_half)):
        A = tuned_matrix(PHI, U, paper["nu2"], paper["p2"], sign * Om0)
        np.testing.assert_allclose(P, expm(A * 120.0), rtol=1e-11, atol=1e-13)
    assert np.linalg.det(fa.monodromy) == pytest.approx(1.0, abs=1e-12)


def test_simplified_system_is_4_5(paper):
    """A(t) of HighLatitudeCompass equals (4.5) written out from the paper."""
    hl = HighLatitudeCompass.from_paper(**paper)
    mu, om, nu2, p2 = float(hl.mu), float(hl.omega_rad_s), paper["nu2"], paper["p2"]
    t = 37.0
    st = np.sin(om * t)
    x = np.array([0.2, -0.7, 1.1, 0.4])
    dx = hl.matrix(t) @ x
    c, s = np.cos(PHI), np.sin(PHI)
    assert dx[0] == pytest.approx(
        nu2 / (U * c) * x[1] - mu * om * np.tan(PHI) * st * x[3], rel=1e-13
    )
    assert dx[1] == pytest.approx(-U * c * x[0] - mu * om * st * x[2], rel=1e-13)
    assert dx[3] == pytest.approx(
        nu2 / (U * s) * x[2] + mu * om / np.tan(PHI) * st * x[0], rel=1e-13
    )
    assert dx[2] == pytest.approx(-p2 / nu2 * U * s * x[3] + mu * om * st * x[1], rel=1e-13)


def test_form_simplified_from_scenario_equals_high_latitude_compass():
    """two_rotor_system(form='simplified') on a North-started circulation is (4.5)."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    circ = Maneuver.circulation(PHI, 30 * KNOT_M_S, 240.0, 0.0)
    sys_a = _quiet(two_rotor_system, compass, circ, "simplified")
    hl = HighLatitudeCompass.from_physical(compass, circ)
    for t in (0.0, 13.0, 101.0, 200.0):
        np.testing.assert_allclose(sys_a.matrix(t), hl.matrix(t), rtol=1e-13, atol=1e-17)


def test_omega_coupling_is_derivative():
    A0 = tuned_matrix(PHI, U, 1.5e-6, 2e-5, 0.0)
    A1 = tuned_matrix(PHI, U, 1.5e-6, 2e-5, 1e-3)
    np.testing.assert_allclose((A1 - A0) / 1e-3, omega_coupling(PHI), rtol=1e-9)


def test_kinematics_formulas_are_those_of_the_scenarios_module_bit_for_bit():
    """The model evaluates V (1.1) and Omega (1.3)/(3.3), (4.3) by the generic formulas it
    shares with the certificates; ``gyrodyn.scenarios.kinematics`` publishes the same
    quantities: both give the same floats, to the last bit, on batches of random points."""
    from gyrodyn.models.two_rotor_gyrocompass import formulas as f
    from gyrodyn.scenarios import kinematics as k

    rng = np.random.default_rng(3)
    phi = np.radians(rng.uniform(-85.0, 85.0, 1000))
    v_n, v_e, a_n, a_e = rng.normal(0.0, [[10.0], [10.0], [0.3], [0.3]], (4, 1000))
    u, R, xp = EARTH.rate_rad_s, EARTH.radius_m, f.NUMPY_MATH
    pairs = [
        (f.absolute_speed(phi, v_n, v_e, u, R, xp), k.absolute_speed_m_s(phi, v_n, v_e)),
        (f.darboux_rate(phi, v_n, v_e, a_n, a_e, u, R, xp),
         k.darboux_rate_rad_s(phi, v_n, v_e, a_n, a_e)),
        (f.simplified_darboux_rate(phi, a_n, u, R, xp),
         k.simplified_darboux_rate_rad_s(phi, a_n)),
    ]  # fmt: skip
    for ours, theirs in pairs:
        assert np.array_equal(ours, theirs)


def test_east_vs_north_start_same_invariants_all_forms():
    """A time shift of T/4 changes M by a similarity: A1, A2 unchanged (sect. 3 vs sect. 4)."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    circ = Maneuver.circulation(PHI, 30 * KNOT_M_S, 240.0, np.array([0.0, np.pi / 2]))
    for form in ("simplified", "exact", "full"):
        sol = solve_floquet(_quiet(two_rotor_system, compass, circ, form))
        assert abs(sol.A1[0] - sol.A1[1]) < 1e-8
        assert abs(sol.A2[0] - sol.A2[1]) < 1e-8


def test_forms_agree_to_their_truncation_orders():
    """Exact (2.3) vs simplified (4.5) differ by O(mu^2) terms; full (1.2) vs exact by the
    mistuning |kappa - 1| = 2.6 % of the paper's compass."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    lat = np.radians([70.0, 75.0, 80.0])
    circ = Maneuver.circulation(lat, 30 * KNOT_M_S, 240.0)
    sols = {
        f: solve_floquet(_quiet(two_rotor_system, compass, circ, f))
        for f in ("simplified", "exact", "full")
    }
    mu = 30 * KNOT_M_S / (EARTH.equatorial_speed_m_s * np.cos(lat))
    d_trunc = np.abs(sols["exact"].A1 - sols["simplified"].A1)
    # the dropped terms are u sin(phi) ~ mu^2 omega-scale and mu^2 omega: relative change of
    # the invariants of order mu^2 at most (A1 ~ 3)
    assert np.all(d_trunc > 0)
    assert np.all(d_trunc < 3 * 3 * mu**2)
    kappa = float(compass.tuning_ratio)
    d_tune = np.abs(sols["full"].A1 - sols["exact"].A1)
    assert np.all(d_tune < 3 * abs(kappa - 1))
    for s in sols.values():
        assert np.all(s.stable)


def test_full_form_with_tuned_compass_equals_exact():
    """Under (2.2) the full equations (1.2) and (2.3) with (3.4)/(3.5) are the same system."""
    e = EARTH
    Pl = 0.4462
    compass = TwoRotorGyrocompass(Pl, 0.0196, Pl * e.equatorial_speed_m_s / e.gravity_m_s2, e)
    circ = Maneuver.circulation(PHI, 15.0, 240.0, 0.3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", TuningWarning)
        a = solve_floquet(two_rotor_system(compass, circ, "exact"))
    b = solve_floquet(two_rotor_system(compass, circ, "full"))
    assert abs(a.A1 - b.A1) < 1e-8 and abs(a.A2 - b.A2) < 1e-8


def test_tuning_warning_and_mu_warning():
    compass = TwoRotorGyrocompass.koshlyakov1959()
    circ = Maneuver.circulation(PHI, 30 * KNOT_M_S, 240.0)
    with pytest.warns(TuningWarning, match=r"\(2\.2\)"):
        two_rotor_system(compass, circ, "exact")
    fast = Maneuver.circulation(PHI, 40.0, 240.0)
    with pytest.warns(ApproximationWarning, match="mu"):
        _quiet(two_rotor_system, compass, fast, "simplified")


def test_monodromy_vs_scipy_exact_form():
    """Second integrator on the exact periodic coefficients (3.4)/(3.5)."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    circ = Maneuver.circulation(PHI, 30 * KNOT_M_S, 240.0, np.pi / 2)
    system = _quiet(two_rotor_system, compass, circ, "exact")
    sol = solve_floquet(system)
    ref = scipy_monodromy(system.matrix, 240.0)
    np.testing.assert_allclose(sol.monodromy.matrix, ref, rtol=0, atol=1e-8 * np.abs(ref).max())
    A1, A2 = reciprocal_invariants(ref)
    assert lyapunov_region(A1, A2) == sol.stable


def test_schuler_tuning_section_6():
    """Sect. 6: s with p = nu leaves (4.10) without a positive root and conserves ||W x||."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    s = compass.schuler_tuned_stiffness(PHI)
    tuned = compass.with_stiffness(s)
    assert tuned.p2(np.sin(PHI) ** 2) == pytest.approx(EARTH.schuler_frequency_sq, rel=1e-13)
    nu2 = EARTH.schuler_frequency_sq
    Om2 = np.linspace(0, 1e-4, 1001)
    b, c = characteristic_coefficients_constant(nu2, nu2, Om2)
    assert np.all(np.abs(biquadratic_roots(b, c).real) < 1e-12)
    circ = Maneuver.circulation(PHI, 30 * KNOT_M_S, 240.0)
    hl = HighLatitudeCompass.from_physical(tuned, circ)
    amp, _ = max_amplification(hl.system(), 5 * 240.0, weights=hl.energy_weights(), samples=600)
    assert amp == pytest.approx(1.0, abs=1e-8)
    # the untuned compass does swing up in the same norm over half a circulation (sect. 5)
    hl0 = HighLatitudeCompass.from_physical(compass, circ)
    amp0, _ = max_amplification(hl0.system(), 120.0, weights=hl0.energy_weights())
    assert amp0 > 1.1


def test_batched_points_match_single_points():
    """The batch engine gives each point what it would get alone."""
    compass = TwoRotorGyrocompass.koshlyakov1959()
    lat = np.radians([72.0, 80.0])
    T = np.array([180.0, 300.0])
    circ = Maneuver.circulation(lat[:, None], 15.0, T[None, :])
    batch = solve_floquet(_quiet(two_rotor_system, compass, circ, "exact"))
    assert batch.A1.shape == (2, 2)
    for i in range(2):
        for j in range(2):
            single = solve_floquet(
                _quiet(two_rotor_system, compass, Maneuver.circulation(lat[i], 15.0, T[j]), "exact")
            )
            assert abs(single.A1 - batch.A1[i, j]) < 1e-8
            assert abs(single.A2 - batch.A2[i, j]) < 1e-8


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(latitude=math.radians(90.0)), "latitude"),
        (dict(latitude=0.0), "latitude"),
        (dict(speed=500.0), "cos\\(eps0\\)"),
        (dict(period=0.0), "period"),
    ],
)
def test_bad_input_clear_errors(kwargs, match):
    compass = TwoRotorGyrocompass.koshlyakov1959()
    args = dict(latitude=PHI, speed=15.0, period=240.0) | kwargs
    with pytest.raises(InputError, match=match):
        circ = Maneuver.circulation(args["latitude"], args["speed"], args["period"])
        _quiet(two_rotor_system, compass, circ, "exact")


@pytest.mark.parametrize(
    "field", ["pendulous_moment_N_m", "spring_stiffness_N_m", "spin_momentum_N_m_s"]
)
def test_non_positive_compass_parameters(field):
    kwargs = dict(pendulous_moment_N_m=0.44, spring_stiffness_N_m=0.02, spin_momentum_N_m_s=20.6)
    kwargs[field] = -1.0
    with pytest.raises(InputError, match="> 0"):
        TwoRotorGyrocompass(**kwargs)


def test_full_form_too_fast_ship_names_limit():
    compass = TwoRotorGyrocompass.koshlyakov1959()
    circ = Maneuver.circulation(math.radians(10.0), 400.0, 240.0)
    with pytest.raises(InputError, match="2Bg/Pl"):
        two_rotor_system(compass, circ, "full")
