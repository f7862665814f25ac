"""Reproduction of Kuzmina 1985, sect. 3 (the gimbal gyroscope's drift over one period)."""

import json
import math

import pytest

from gyrodyn.reproduce.kuzmina1985 import PUBLISHED, reproduce_kuzmina1985


@pytest.fixture(scope="module")
def result():
    return reproduce_kuzmina1985()


def test_all_checks_ok(result):
    checks = result["checks"]
    assert len(checks) >= 10
    failed = [c["name"] for c in checks if not c["ok"]]
    assert not failed, failed
    for c in checks:
        assert c["tolerance"] and c["equation"]  # every check states its basis


def test_json_contract(result):
    for key in (
        "T",
        "drift_over_T",
        "drift_bound",
        "alpha2_T",
        "mean_drift",
        "true_period",
        "magnus_drift",
        "checks",
        "explanation",
        "misprints",
    ):
        assert key in result, key
    assert len(result["drift_bound"]) == 2
    json.dumps(result, allow_nan=False)  # JSON-ready, no NaN


def test_drift_bound(result):
    """Kuzmina 1985, eq. (3.2): the rigorous enclosure contains the exact drift over T and
    lies inside the published -0.204 <= (alpha(T) - alpha0)/T <= 0.076 1/s."""
    lo, hi = result["drift_bound"]
    plo, phi = PUBLISHED["drift_enclosure"]
    assert (plo, phi) == (-0.204, 0.076)
    assert lo <= result["drift_over_T"] <= hi
    assert plo <= lo < hi <= phi
    assert result["drift_bound_applies"] is True
    assert "(2.7)" in result["drift_bound_reason"]


def test_period_and_magnus(result):
    """Kuzmina 1985, sect. 3: T = 5.130e-3 / |cos beta0| s; Magnus drift -0.021 1/s."""
    beta0 = math.radians(30.0)
    assert abs(result["T"] * math.cos(beta0) - 5.130e-3) <= 0.5e-6  # 4 printed digits
    assert round(result["magnus_drift"], 3) == -0.021
    # the true nutation is slower than the linear one, by O(amplitude) ~ 1 %
    assert 0 < result["true_period"] / result["T"] - 1 < 0.02


def test_second_approximation_is_the_published_centre(result):
    """The published enclosure is centred on alpha^(2)(T)/T: (-0.204 + 0.076)/2 = -0.064 1/s
    (Kuzmina 1985, eq. (3.2)), which is -3 pi I sqrt(I B0) sin b0 a'0^2 / (H^2 |cos b0|^3 T)
    exactly; the hierarchy is integrated at rtol 1e-12, so 1e-9 is its accuracy with margin."""
    centre = sum(PUBLISHED["drift_enclosure"]) / 2
    assert centre == pytest.approx(-0.064, abs=1e-15)
    assert result["alpha2_T"] / result["T"] == pytest.approx(centre, rel=1e-9)
    assert result["second_approximation_drift"] == pytest.approx(centre, rel=1e-9)
    # the rigorous enclosure of x^(2) (acb.integral) holds the hierarchy's value to its rtol
    lo, hi = result["alpha2_T_enclosure"]
    a2 = result["alpha2_T"]
    assert lo - 1e-9 * abs(a2) <= a2 <= hi + 1e-9 * abs(a2)
    assert hi - lo < 1e-12 * abs(a2)


def test_mean_drift_near_magnus(result):
    """Over the true period the drift is second order, Magnus's value to O(amplitude)."""
    m, mean = result["magnus_drift"], result["mean_drift"]
    assert mean < 0 and abs(mean / m - 1) < 0.05  # a ~ 0.009 rad, difference ~ 3 a
    # the drift over T is a different quantity: three times larger here (phase error)
    assert result["drift_over_T"] / mean > 2.5


def test_explanation(result):
    text = result["explanation"]
    assert isinstance(text, str) and len(text) > 100
    for word in ("true", "period", "Magnus", "drift_over_T"):
        assert word in text
    assert "alpha^(2)" in result["misprints"]


def test_alpha2_coefficient_is_a_misprint(result):
    """The printed 7.695e-8 is not reproduced, its reading 7.695e-6 is: status "misprint"
    (ok: not a failure), with the printed text and how it was decided in the note; every
    other row is "ok"."""
    rows = {c["name"]: c for c in result["checks"]}
    row = rows["alpha^(2)(T) coefficient (printed 7.695e-8, read 7.695e-6)"]
    assert row["status"] == "misprint" and row["ok"]
    assert "-7.695e-8" in row["note"] and "7.695e-6" in row["note"]
    assert {c["status"] for n, c in rows.items() if c is not row} == {"ok"}
