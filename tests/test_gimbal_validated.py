"""Guaranteed enclosures of the gimbal drift (Kuzmina 1985, sect. 3): ball arithmetic."""

import json
import math
import warnings
from decimal import Decimal
from fractions import Fraction

import pytest
from flint import arb
from typer.testing import CliRunner

from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift, true_nutation_period
from gyrodyn.analysis.gimbal_validated import validated_gimbal_drift
from gyrodyn.bounds.validated.decimals import decimal_interval
from gyrodyn.cli.main import app
from gyrodyn.errors import InputError
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope

GYRO = GimbalGyroscope.kuzmina1985()
BETA0 = math.radians(30)
PUBLISHED = (-0.204, 0.076)  # (3.2), 1/s
runner = CliRunner()


@pytest.fixture(scope="module")
def float_analysis():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return analyze_gimbal_drift(GYRO, BETA0, 8.0, 0.0)


@pytest.fixture(scope="module")
def validated():
    return validated_gimbal_drift(GYRO, BETA0, 8.0, 0.0)


@pytest.fixture(scope="module")
def box():
    return validated_gimbal_drift(GYRO, (math.radians(29), math.radians(31)), 8.0, 0.0)


def near_or_inside(x: arb, value: float, rtol: float) -> bool:
    """value lies in x widened by rtol |value| (float references carry their own error)."""
    slack = rtol * abs(value)
    return float(x.lower()) - slack <= value <= float(x.upper()) + slack


def test_drift_over_T_enclosure(validated, float_analysis):
    """Width <= 1e-10 1/s at 53 bits; it contains DOP853's value (rtol 1e-13) and lies inside
    our successive-approximation enclosure (2.8) and the published one (3.2)."""
    enc = validated.drift_over_T_enclosure
    assert validated.status == "proved"
    assert validated.precision_bits == 53
    assert validated.drift_over_T_width <= 1e-10
    assert near_or_inside(enc, float_analysis.drift_over_T, 1e-13)
    lo, hi = float_analysis.drift_bound
    assert lo < enc.lower() and enc.upper() < hi
    assert PUBLISHED[0] < enc.lower() and enc.upper() < PUBLISHED[1]


def test_mean_drift_enclosure(validated, float_analysis):
    """The mean drift over the true period: the DOP853 Poincare-section value agrees to 1e-13.

    The float quadrature of GimbalGyroscope.nutation is only good to ~1.5e-9 relative here
    (its integrands lose digits near the turning points: E - U(beta) cancels), more than the
    enclosure's width (~3e-15), so it is checked to 1e-8 and not for containment.
    """
    enc = validated.mean_drift_enclosure
    assert validated.mean_drift_width <= 1e-13
    assert near_or_inside(enc, float_analysis.mean_drift, 1e-13)
    assert near_or_inside(enc, float_analysis.mean_drift_quadrature, 1e-8)
    assert near_or_inside(validated.true_period_enclosure, float_analysis.true_period, 1e-11)
    # beta'0 = 0: the start is the lower turning point
    assert validated.beta_min_enclosure.contains(arb(BETA0))


def test_magnus_is_outside_by_the_next_order():
    """Magnus's averaged drift is the lowest order in the rates: it lies outside the
    enclosure, by a relative amount first order in the nutation amplitude, so the ratio
    (mean - magnus) / magnus / amplitude tends to a constant as the rates shrink (it changes
    by a few per cent from 4 to 2 1/s, less than from 8 to 4)."""
    ratios = []
    for rate in (8.0, 4.0, 2.0):
        v = validated_gimbal_drift(GYRO, BETA0, rate, 0.0)
        magnus = GYRO.magnus_drift_rad_s(BETA0, rate, 0.0)
        assert not v.mean_drift_enclosure.contains(arb(magnus))
        mean = float(v.mean_drift_enclosure.mid())
        amplitude = float((v.beta_max_enclosure - v.beta_min_enclosure).mid())
        ratios.append((mean - magnus) / magnus / amplitude)
        if rate == 8.0:
            assert round(magnus, 3) == -0.021  # the printed Magnus value, sect. 3
    first, second = abs(ratios[1] - ratios[0]), abs(ratios[2] - ratios[1])
    assert second < first and second < 0.05 * abs(ratios[2])


def test_general_case_against_dop853():
    """D != 0 and beta'0 != 0 (the turning points are not the start): both enclosures agree
    with tight DOP853 integration of (2.1)."""
    gyro = GimbalGyroscope(GYRO.H_N_m_s, GYRO.I0_kg_m2, GYRO.B0_kg_m2, 0.4 * GYRO.I0_kg_m2)
    b0, ad0, bd0 = math.radians(40), 6.0, -3.0
    v = validated_gimbal_drift(gyro, b0, ad0, bd0)
    assert v.status == "proved"
    T = gyro.nutation_period_s(b0)
    assert v.T.contains(arb(T)) or near_or_inside(v.T, T, 1e-15)
    exact = gyro.simulate(b0, ad0, bd0, T).sol(T)[0] / T
    assert near_or_inside(v.drift_over_T_enclosure, exact, 1e-12)
    P, advance = true_nutation_period(gyro, b0, ad0, bd0)
    assert near_or_inside(v.mean_drift_enclosure, advance / P, 1e-11)
    assert near_or_inside(v.true_period_enclosure, P, 1e-11)


def test_box(box, validated):
    """beta0 in [29, 31] deg: one enclosure for the whole box, holding at sampled points."""
    enc = box.mean_drift_enclosure
    assert box.status == "proved" and box.drift_over_T_enclosure is None
    assert enc.is_finite() and 1 < len(box.pieces) <= 128
    assert enc.contains(validated.mean_drift_enclosure)
    samples = [math.radians(29 + 2 * k / 6) for k in range(7)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for b in samples:
            quad = GYRO.nutation(b, 8.0, 0.0).mean_drift_rad_s
            assert enc.lower() < quad < enc.upper(), math.degrees(b)
    for b in samples[::3]:
        point = validated_gimbal_drift(GYRO, b, 8.0, 0.0).mean_drift_enclosure
        assert enc.contains(point), math.degrees(b)
    # reasonably tight: within 2 % of the spread of the sampled true values (a lower estimate
    # of the true range, which the box must contain)
    quads = [GYRO.nutation(b, 8.0, 0.0).mean_drift_rad_s for b in samples]
    assert box.mean_drift_width < 1.02 * (max(quads) - min(quads))


def exact(ball: arb) -> Fraction:
    man, exp = ball.man_exp()
    return Fraction(int(man)) * Fraction(2) ** int(exp)


def test_decimal_strings_round_outward(validated):
    for x in (validated.drift_over_T_enclosure, validated.mean_drift_enclosure, arb(1) / 3):
        lo, hi = decimal_interval(x)
        exact_lo, exact_hi = exact(x.lower()), exact(x.upper())
        assert Fraction(Decimal(lo)) <= exact_lo and exact_hi <= Fraction(Decimal(hi))
    d = validated.to_dict()
    assert d["status"] == "proved" and d["precision_bits"] == 53


def test_bad_input():
    with pytest.raises(InputError, match="reversed"):
        validated_gimbal_drift(GYRO, (math.radians(31), math.radians(29)), 8.0, 0.0)
    with pytest.raises(InputError, match="gimbal lock"):
        validated_gimbal_drift(GYRO, math.pi / 2, 8.0, 0.0)
    with pytest.raises(InputError, match="zero"):
        validated_gimbal_drift(GYRO, BETA0, 0.0, 0.0)


# ----------------------------------------------------------------------------- CLI
def drift(*args):
    return runner.invoke(app, ["drift", "gimbal", *args])


def test_cli_validated_json():
    res = drift("--validated", "--beta0-range", "29deg:31deg", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    for key in ("T", "drift_over_T", "drift_bound", "mean_drift", "magnus_drift"):
        assert key in out, key  # the plain command's keys stay
    assert out["precision_bits"] == 53
    for key, value in (("drift_over_T_enclosure", "drift_over_T"), ("mean_drift_enclosure",
                                                                     "mean_drift")):  # fmt: skip
        lo, hi = (float(s) for s in out[key])
        assert lo < hi and hi - lo <= 1e-10
        slack = 1e-13 * abs(out[value])  # DOP853's own error
        assert lo - slack <= out[value] <= hi + slack, key
    box = out["beta0_range"]
    lo, hi = (float(s) for s in box["mean_drift_enclosure"])
    assert lo < float(out["mean_drift_enclosure"][0]) < hi and box["pieces"] > 1


@pytest.mark.parametrize(
    "args, word",
    [
        (["--validated", "--beta0-range", "31deg:29deg"], "reversed"),
        (["--validated", "--beta0-range", "29deg"], "LO:HI"),
        (["--beta0-range", "29deg:31deg"], "--validated"),
        (["--validated", "--beta0", "90deg"], "gimbal lock"),
        (["--validated", "--prec", "8"], "--prec"),
    ],
)
def test_cli_bad_input(args, word):
    res = drift(*args, "--json")
    assert res.exit_code == 2
    assert len(res.stderr.strip().splitlines()) == 1 and word in res.stderr
