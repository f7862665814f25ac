"""Merkin 1961 reproduced: every printed formula against the derivation; the stability claims.

The printed formulas are typed in from the paper (after the repairs of the misprints the reproduction
lists); the derivation is gyrodyn's Routh-function engine. Independent numeric checks below use
only the printed formulas and NumPy.
"""

import math

import numpy as np
import pytest
import sympy as sp

from gyrodyn.constants.earth import EARTH, KNOT_M_S
from gyrodyn.models.gyroframe import Gyroframe
from gyrodyn.models.gyroframe_derivation import SYMBOLS, sylvester_conditions
from gyrodyn.reproduce.merkin1961 import (
    MISPRINTS,
    OPERATING_POINT,
    _symbolic_check,
    printed_formulas,
    reproduce_merkin1961,
)


@pytest.fixture(scope="module")
def result():
    return reproduce_merkin1961()


def test_every_check_passes_and_cites_an_equation(result):
    failed = [c["name"] for c in result["checks"] if not c["ok"]]
    assert not failed
    assert all(c["equation"] for c in result["checks"])
    cited = {c["equation"] for c in result["checks"]}
    for eq in ("(4.7)", "(4.8)", "(4.9)", "(4.11)", "(4.14)", "(4.15)", "(4.16)", "(4.17)"):
        assert eq in cited
    assert {"(5.1)", "(6.2)", "(6.5)", "(6.6)", "(6.7)"} <= cited


def test_json_contract(result):
    """The keys of the reproduction's contract, with their shapes."""
    for key in ("eps0", "N_eps0", "stability_margin", "nu", "first_integral_rel_drift"):
        assert isinstance(result[key], float) and math.isfinite(result[key])
    assert set(result["quadratic_form"]) == {
        "alpha2",
        "beta2",
        "gamma2",
        "delta2",
        "alpha_gamma",
        "beta_delta",
    }
    eig = result["eigenvalues_damped"]
    assert set(eig) == {"omega_half_nu", "omega_twice_nu"}
    for pairs in eig.values():
        assert len(pairs) == 4 and all(len(p) == 2 for p in pairs)
    assert max(p[0] for p in eig["omega_half_nu"]) < 0  # asymptotically stable, sect. 7
    assert max(p[0] for p in eig["omega_twice_nu"]) > 0  # unstable, sect. 7
    assert result["first_integral_rel_drift"] < 1e-9


def test_operating_point_values_from_the_formulas(result):
    """eps0 (6.1), N (5.1), (6.6), nu (6.7) recomputed here from the inputs alone."""
    frame = Gyroframe()
    lat = math.radians(OPERATING_POINT["latitude_deg"])
    v_e = OPERATING_POINT["speed_kn"] * KNOT_M_S  # course East: v_N = 0, constant v, omega
    v = EARTH.radius_m * EARTH.rate_rad_s * math.cos(lat) + v_e  # (4.3)
    omega = EARTH.rate_rad_s * math.sin(lat) + v_e / EARTH.radius_m * math.tan(lat)  # (4.6)
    H, m, l, R = frame.H_N_m_s, frame.mass_kg, frame.arm_m, EARTH.radius_m
    F = m * EARTH.gm_m3_s2 / R**2
    eps0 = math.acos(m * l * v / (2 * H))
    assert result["eps0"] == pytest.approx(eps0, rel=1e-14)
    assert result["N_eps0"] == pytest.approx(
        -4 * H**2 / (m * l * R) * math.cos(eps0) * math.sin(eps0), rel=1e-13
    )
    assert result["stability_margin"] == pytest.approx(
        F - m * v**2 / R - m * R * omega**2, rel=1e-13
    )
    assert result["nu"] == pytest.approx(math.sqrt((F / m - v**2 / R) / R), rel=1e-14)
    qf = result["quadratic_form"]
    t = math.tan(eps0)
    expected = {  # (6.5) as derived: l/2 [ ... ], with the cross term on alpha*gamma
        "alpha2": l / 2 * m * v**2 / R,
        "beta2": l / 2 * F,
        "gamma2": l / 2 * (F - m * v**2 / R),
        "delta2": l / 2 * m * v**2 / R * t**2,
        "alpha_gamma": -m * l * omega * v,
        "beta_delta": m * l * omega * v * t,
    }
    for key, value in expected.items():
        assert qf[key] == pytest.approx(value, rel=1e-11), key


def _printed_V(x, v, omega, frame):
    """Merkin 1961, eq. (6.4) as printed (stray printed minus removed), in plain NumPy."""
    a, b, g, d = x
    H, m, l, R = frame.H_N_m_s, frame.mass_kg, frame.arm_m, frame.earth.radius_m
    F = frame.attraction_N
    eps0 = math.acos(m * l * v / (2 * H))
    return (
        -l * (F - m * v**2 / R) * np.cos(b) * np.cos(g)
        + H**2 / (m * l * R) * np.cos(2 * (eps0 + d))
        - m * l * omega * v * (np.sin(a) * np.sin(g) - np.cos(a) * np.sin(b) * np.cos(g))
        - 2 * H * np.cos(eps0 + d) * (v / R * np.cos(a) * np.cos(b) + omega * np.sin(b))
    )  # the constant -m v^2/2 is left out: it would swamp the differences


def test_printed_6_4_itself_gives_alpha_gamma_not_beta_gamma():
    """The misprint in (6.5), decided without the derivation engine: a central-difference
    Hessian of the printed (6.4) at the equilibrium has the cross term on alpha*gamma.

    Step h = 1e-3 rad: truncation O(h^2) ~ 1e-6 relative, rounding ~ 1e-16 |V| / h^2 ~ 1e-10
    of the coefficients' scale.
    """
    frame = Gyroframe()
    v, omega = 240.0, 4e-4
    h = 1e-3
    K = np.zeros((4, 4))
    for i in range(4):
        for j in range(4):
            acc = 0.0
            for si, sj in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                x = np.zeros(4)
                x[i] += si * h
                x[j] += sj * h
                acc += si * sj * _printed_V(x, v, omega, frame)
            K[i, j] = acc / (4 * h * h)
    m, l = frame.mass_kg, frame.arm_m
    scale = np.max(np.abs(K))
    assert K[0, 2] == pytest.approx(-m * l * omega * v, rel=1e-5)  # alpha gamma
    assert abs(K[1, 2]) < 1e-6 * scale  # beta gamma: absent
    # the gradient vanishes when (6.1) holds: no linear terms in (6.5)
    grad = [
        (_printed_V(h * e, v, omega, frame) - _printed_V(-h * e, v, omega, frame)) / (2 * h)
        for e in np.eye(4)
    ]
    assert np.max(np.abs(grad)) < 1e-6 * scale


def test_sylvester_cannot_tell_the_printed_form_from_the_derived_one():
    """Both quadratic forms give (6.6) by Sylvester's criterion (documented in MISPRINTS)."""
    s = SYMBOLS
    x = (s.alpha, s.beta, s.gamma, s.delta)
    printed = sylvester_conditions(sp.hessian(printed_formulas()["(6.5)"], x))
    margin = printed_formulas()["(6.6)"]
    assert any(sp.simplify(m.sign_condition / (s.R * margin)) == 1 for m in printed)
    assert "alpha gamma" in MISPRINTS["(6.5)"]


def test_a_wrong_printed_formula_is_caught():
    """The symbolic comparison can fail: a flipped sign in T1 (4.14) is reported."""
    s = SYMBOLS
    P = printed_formulas()
    from gyrodyn.models.gyroframe_derivation import gyroframe_equations

    eq = gyroframe_equations()
    assert _symbolic_check("T1", "(4.14)", P["(4.14) T1"], eq.T1).ok
    wrong = P["(4.14) T1"].subs(s.beta_dot, -s.beta_dot)
    assert not _symbolic_check("T1", "(4.14)", wrong, eq.T1).ok
    assert not _symbolic_check("V", "(6.4)", P["(6.4)"] + s.alpha**2, P["(6.4)"], "", (s.alpha,)).ok


def test_turn_rate_limits_table(result):
    """The application: the limit falls with latitude and speed (ship turning, sect. 6)."""
    table = np.array(result["turn_rate_limits"]["port_deg_s"])
    assert table.shape == (3, 3)
    assert np.all(np.diff(table, axis=0) < 0) and np.all(np.diff(table, axis=1) < 0)


def test_misprinted_rows_have_status_misprint(result):
    """The rows the print gets wrong ((6.4)'s stray sign, (6.5)'s cross term beta*gamma for
    alpha*gamma) are misprints, not reproductions: status "misprint", ok (not a failure), the
    evidence in the note; (4.17), whose printed terms all agree once the lost '=' is restored,
    and every other row are "ok"."""
    status = {c["name"]: c["status"] for c in result["checks"]}
    misprints = {
        "first integral V",
        "V - V(0): coefficient of alpha_gamma",
        "V - V(0): coefficient of beta_gamma",
    }
    assert {n for n, s in status.items() if s == "misprint"} == misprints
    assert {s for n, s in status.items() if n not in misprints} == {"ok"}
    by_name = {c["name"]: c for c in result["checks"]}
    for name in misprints:
        assert by_name[name]["ok"] and by_name[name]["note"]
    cross = by_name["V - V(0): coefficient of alpha_gamma"]
    assert (cross["published"], cross["computed"]) == ("0", "-l*m*omega*v")
    assert "printed -2 m omega v beta gamma" in cross["note"]


def test_check_status_follows_ok_and_rejects_contradictions():
    """``status`` defaults from ``ok``; a misprint needs its evidence and cannot be a failure;
    :meth:`Check.as_misprint` leaves a failed check failed."""
    from gyrodyn.reproduce.checks import Check, status_of

    assert Check("a", "(1)", 1.0, 1.0, True, "t").status == "ok"
    assert Check("a", "(1)", 1.0, 2.0, False, "t").status == "failed"
    assert Check("a", "(1)", 1.0, 1.0, True, "t", note="why").as_misprint().status == "misprint"
    assert Check("a", "(1)", 1.0, 2.0, False, "t", note="why").as_misprint().status == "failed"
    with pytest.raises(ValueError, match="evidence"):
        Check("a", "(1)", 1.0, 1.0, True, "t", status="misprint")
    with pytest.raises(ValueError, match="contradicts"):
        Check("a", "(1)", 1.0, 2.0, False, "t", note="why", status="misprint")
    with pytest.raises(ValueError, match="one of"):
        Check("a", "(1)", 1.0, 1.0, True, "t", status="fine")
    assert status_of({"ok": True}) == "ok" and status_of({"ok": False}) == "failed"
