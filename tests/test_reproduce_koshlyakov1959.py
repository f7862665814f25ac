"""Koshlyakov 1959: every printed number, reproduced, each by two methods.

The published values are typed in from the paper (PUBLISHED), never from gyrodyn's output.
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from conftest import scipy_monodromy
from gyrodyn.constants import EARTH
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass, tuned_matrix
from gyrodyn.reproduce.koshlyakov1959 import PUBLISHED, reproduce_koshlyakov1959
from gyrodyn.stability import lyapunov_region, reciprocal_invariants, solve_floquet

PHI = math.radians(80.0)


@pytest.fixture(scope="module")
def result():
    return reproduce_koshlyakov1959()


def test_m_q_4_13(paper):
    """Koshlyakov 1959, eq. (4.13): m = 1.405799e-3, q = 6.655935e-3 from the printed p^2, Omega0^2, nu^2."""
    fa = HighLatitudeCompass.from_paper(**paper).first_approximation()
    # 7 printed digits; the inputs themselves carry 5-6 digits, so agreement to ~1e-5 relative
    assert float(fa.m) == pytest.approx(1.405799e-3, rel=1e-5)
    assert float(fa.q) == pytest.approx(6.655935e-3, rel=1e-5)
    # second method: eigenvalues of the constant-coefficient matrix (4.10)
    A = tuned_matrix(
        PHI, EARTH.rate_rad_s, paper["nu2"], paper["p2"], math.sqrt(paper["Omega0_sq"])
    )
    ev = np.linalg.eigvals(A)
    assert np.max(ev.real) == pytest.approx(1.405799e-3, rel=1e-5)
    assert np.max(ev.imag) == pytest.approx(6.655935e-3, rel=1e-5)


def test_matrix_4_16(paper):
    """Koshlyakov 1959, eq. (4.16), element by element to 1e-3 relative (printed to 6 digits)."""
    fa = HighLatitudeCompass.from_paper(**paper).first_approximation()
    published = np.array(PUBLISHED["matrix_4_16"])
    np.testing.assert_allclose(fa.monodromy, published, rtol=1e-3)
    # second method: product of two matrix exponentials (Pade), independent of the closed form
    Om0 = math.sqrt(paper["Omega0_sq"])
    u = EARTH.rate_rad_s
    A = [tuned_matrix(PHI, u, paper["nu2"], paper["p2"], s * Om0) for s in (-1, 1)]
    np.testing.assert_allclose(expm(A[1] * 120.0) @ expm(A[0] * 120.0), published, rtol=1e-3)


def test_characteristic_equation_4_17(paper):
    """Koshlyakov 1959, eq. (4.17): rho^4 - 2.849 rho^3 + 3.805 rho^2 - 2.849 rho + 1 = 0.

    The paper truncates: its own matrix (4.16) has trace 2.849504. One unit of the last place.
    """
    A1p, A2p = reciprocal_invariants(np.array(PUBLISHED["matrix_4_16"]))
    assert -2.850 < A1p < -2.849 and 3.805 < A2p < 3.806
    fa = HighLatitudeCompass.from_paper(**paper).first_approximation()
    A1, A2 = reciprocal_invariants(fa.monodromy)
    assert abs(A1 - (-2.849)) < 1e-3 and abs(A2 - 3.805) < 1e-3
    assert lyapunov_region(A1, A2)  # sect. 4: "(3.8) holds"


def test_strela_integration_4_18(paper):
    """Koshlyakov 1959, eq. (4.18): integrating (4.5) over one period gives
    rho^4 - 2.848 rho^3 + 3.809 rho^2 - 2.848 rho + 1, stable by (3.8)."""
    hl = HighLatitudeCompass.from_paper(**paper)
    sol = solve_floquet(hl.system())
    assert round(float(sol.A1), 3) == -2.848
    assert round(float(sol.A2), 3) == 3.809
    assert bool(sol.stable)
    # second, independent integrator
    ref = scipy_monodromy(hl.matrix, 240.0, method="Radau", rtol=1e-11, atol=1e-13)
    A1r, A2r = reciprocal_invariants(ref)
    assert abs(A1r - sol.A1) < 1e-6 and abs(A2r - sol.A2) < 1e-6  # Radau at 1e-11 over 240 s


def test_invariants_of_the_monodromy(paper):
    """det M = 1 (tr A = 0), multipliers in pairs rho, 1/rho, M^T J M = J."""
    sol = solve_floquet(HighLatitudeCompass.from_paper(**paper).system())
    assert sol.monodromy.liouville_residual < 1e-8
    assert sol.reciprocity_residual < 1e-8
    assert sol.symplecticity_residual < 1e-8
    mods = np.sort(np.abs(sol.multipliers))
    np.testing.assert_allclose(mods * mods[::-1], 1.0, atol=1e-6)


def test_reproduction_contract(result):
    """The JSON contract of `gyrodyn reproduce koshlyakov1959 --json`."""
    for key in (
        "p2",
        "Omega0_sq",
        "nu2",
        "m",
        "q",
        "monodromy_first_approx",
        "A1_first_approx",
        "A2_first_approx",
        "monodromy",
        "A1",
        "A2",
        "stable",
        "checks",
    ):
        assert key in result
    assert np.shape(result["monodromy"]) == (4, 4)
    assert result["stable"] is True
    assert all(
        {"name", "equation", "published", "computed", "ok"} <= set(c) for c in result["checks"]
    )
    failed = [c["name"] for c in result["checks"] if not c["ok"]]
    assert failed == []
    equations = {c["equation"] for c in result["checks"]}
    assert {"(4.13)", "(4.16)", "(4.17)", "(4.18)"} <= equations


def test_physical_parameters_discrepancy_documented(result):
    """p^2 and Omega0^2 from Pl, s, 2B, 30 kn differ from the printed ones; the report says why."""
    d = result["discrepancy"]
    # p^2 = Pl s / (2B sin phi)^2 exceeds the printed value for any sin^2(eps0) <= 1
    Pl, s, B2 = 4550.0, 200.0, 21e4
    assert d["p2_physical"] == pytest.approx(Pl * s / (B2 * math.sin(PHI)) ** 2, rel=1e-12)
    assert Pl * s / B2**2 > PUBLISHED["p2"]
    assert d["implied_2B_gf_cm_s"] == pytest.approx(2.15e5, rel=1e-3)
    assert 30.0 < d["implied_speed_kn"] < 30.3
    assert "9.81" in d["explanation"] and "6380" in d["explanation"]


def test_remedy_section_6(result):
    r = result["remedy_p_equals_nu"]
    assert r["p2"] == pytest.approx(r["nu2"], rel=1e-12)
    assert r["bounded"] is True
    assert r["half_circulation_amplification"] == pytest.approx(1.0, abs=1e-8)
    assert result["half_circulation_growth"]["max_amplification_energy_norm"] > 1.1


def test_p2_of_the_printed_2B_is_a_misprint(result):
    """p^2 from the printed Pl, s, 2B is 4.8 % above the printed p^2 (no Earth constants close
    that), and the printed (4.16) is reproduced from the printed p^2 only: the row is a
    misprint (not a failure, not a reproduction) with that evidence; every other row is ok
    and the numbers of results.json are those of the discrepancy block."""
    rows = {c["name"]: c for c in result["checks"]}
    row = rows["p^2 = Pl s/(2B sin phi)^2 from the printed Pl, s, 2B"]
    assert row["status"] == "misprint" and row["ok"]
    assert row["published"] == PUBLISHED["p2"]
    assert row["computed"] == result["discrepancy"]["p2_physical"]
    assert row["rel_diff"] == pytest.approx(result["discrepancy"]["p2_rel_diff"], rel=1e-12)
    assert "decided by (4.16)" in row["note"] and "2B" in row["note"]
    assert {c["status"] for n, c in rows.items() if c is not row} == {"ok"}
