"""Certified boundary points (gyrodyn.boundaries.certified): a Krawczyk step on validated
monodromies (R. Krawczyk 1969, Computing 4; R. E. Moore, Interval Analysis, 1966).

Every enclosure is checked against an independent value: the Mathieu characteristic values
a_r(q), b_r(q) from Hill's determinants (McLachlan 1947; the truncated recurrence matrices
of ``test_periodic_system``), and for the two-rotor compass (Koshlyakov 1959) the zero of the
float boundary function found by Brent's method.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from flint import arb, arb_series, ctx
from scipy.optimize import brentq

from gyrodyn.boundaries.certified import (
    Dual,
    boundary_and_slope,
    certify_curves,
    certify_interior,
    certify_point,
    check_certifiable,
)
from gyrodyn.boundaries.functions import BoundaryKind, Structure, boundary_formulas
from gyrodyn.boundaries.problem import BoundaryProblem
from gyrodyn.bounds.validated import Verdict, enclose_monodromy_sensitivity
from gyrodyn.constants.earth import KNOT_M_S as KN
from gyrodyn.errors import InputError
from gyrodyn.models.gyroframe_circulation import GYROFRAME
from gyrodyn.models.periodic_system import PeriodicSystemModel, load_system
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from test_periodic_system import mathieu_characteristic_values

MATHIEU = """
[system]
name = "mathieu"
title = "Mathieu equation x'' + (a - 2 q cos 2t) x = 0"
period = "pi"
state = ["x", "v"]
matrix = [["0", "1"], ["-(a - 2*q*cos(2*t))", "0"]]
symplectic_form = [["0", "1"], ["-1", "0"]]

[parameters.a]
default = 1.0
range = [-20, 40]

[parameters.q]
default = 0.5
range = [0, 40]
"""

#: Which function vanishes on each characteristic curve (period pi of A): a_0, b_2 are
#: pi-periodic (a multiplier +1), b_1, a_1 pi-antiperiodic (-1); McLachlan 1947, ch. 2.
CURVES = (
    ("a", 0, BoundaryKind.PLUS_ONE),
    ("b", 1, BoundaryKind.MINUS_ONE),
    ("a", 1, BoundaryKind.MINUS_ONE),
    ("b", 2, BoundaryKind.PLUS_ONE),
)


@pytest.fixture(scope="module")
def mathieu(tmp_path_factory):
    path = tmp_path_factory.mktemp("systems") / "mathieu.toml"
    path.write_text(MATHIEU, encoding="utf-8")
    model = load_system(path)
    return BoundaryProblem(model, ("q", 0.0, 10.0), ("a", -20.0, 40.0))


@pytest.fixture(scope="module")
def two_rotor():
    """Koshlyakov 1959, sect. 4: 80 deg latitude, speed 0-40 kn, circulation 1-60 min."""
    return BoundaryProblem(
        TWO_ROTOR, ("speed", 0.0, 40 * KN), ("circulation-period", 60.0, 3600.0),
        fixed={"latitude": math.radians(80.0)},
    )  # fmt: skip


# --- the dual numbers -------------------------------------------------------------------------


def _dual_against_differences(structure: Structure, M0: np.ndarray, D: np.ndarray) -> None:
    duals = boundary_formulas(
        structure, lambda i, j: Dual(arb(M0[i, j]), arb(D[i, j])), Dual(arb(1))
    )
    h = 1e-5

    def f(s):
        return np.array(boundary_formulas(structure, lambda i, j: (M0 + s * D)[i, j], 1.0))

    fd = (f(h) - f(-h)) / (2 * h)
    for d, value, slope in zip(duals, f(0.0), fd, strict=True):
        assert d.value.overlaps(arb(value, 1e-12 * (1 + abs(value))))
        assert d.slope.overlaps(arb(slope, 1e-6 * (1 + abs(slope))))  # O(h^2) error


def test_dual_numbers_differentiate_the_boundary_formulas():
    """The one formula of boundary_formulas over duals gives g and dg/dp: against the
    derivative of each formula along a line of matrices M(s) = M0 + s D, by hand (2x2) and by
    central differences of the float formulas (2x2, general 3x3, reciprocal 4x4)."""
    rng = np.random.default_rng(3)
    for structure in (Structure(2, True), Structure(3, False), Structure(4, True)):
        n = structure.n
        _dual_against_differences(structure, rng.normal(size=(n, n)), rng.normal(size=(n, n)))
    two = boundary_formulas(Structure(2, True), lambda i, j: Dual(arb(1), arb(i + j)), Dual(1))
    assert two[0].slope == -2 and two[1].slope == 2  # d(2 -+ tr M) = -+ (D00 + D11)


# --- ball entries of a system file ---------------------------------------------------------


def test_system_file_ball_entries_contain_the_float_matrix():
    """The exact Fourier coefficients (2K + 1 samples) of a cubic trigonometric polynomial
    with a parameter-dependent period 2 pi / w, evaluated in balls, give A(t) at random times
    to a few ulps of the float model; a series parameter carries the derivative."""
    model = PeriodicSystemModel.from_toml_text(
        """
[system]
period = "2*pi/w"
matrix = [["0", "1"], ["-(k + e*cos(w*t + phi)**3)", "-c*sin(w*t)**2 + 1/3"]]
[parameters.k]
default = 1.5
[parameters.e]
default = 0.7
[parameters.w]
default = 1.3
range = "(0, inf)"
[parameters.phi]
default = 0.4
[parameters.c]
default = 0.2
"""
    )
    assert model.harmonics == 3
    point = {"k": 1.5, "e": 0.7, "w": 1.3, "phi": 0.4, "c": 0.2}
    entries = model.ball_entries({k: arb(v) for k, v in point.items()})
    system = model.system({k: np.array(v) for k, v in point.items()})
    assert len(entries.cos) == 3 and entries.A0[0][1] == 1  # exact constants
    for t in np.random.default_rng(1).uniform(0, 10, 5):
        w = entries.omega
        for i in range(2):
            for j in range(2):
                a = arb(entries.A0[i][j])
                for k in range(3):
                    a += entries.cos[k][i][j] * (w * (k + 1) * t).cos()
                    a += entries.sin[k][i][j] * (w * (k + 1) * t).sin()
                want = float(system.matrix(t)[i, j])
                assert a.overlaps(arb(want, 8e-16 * (1 + abs(want)))), (t, i, j)
    old = ctx.cap
    ctx.cap = 2
    try:
        d = model.ball_entries({**{k: arb(v) for k, v in point.items()},
                                "k": arb_series([arb(1.5), 1])})  # fmt: skip
    finally:
        ctx.cap = old
    assert d.A0[1][0].coeffs()[1] == -1  # dA10/dk


# --- Mathieu: Hill's determinants -------------------------------------------------------------


@pytest.mark.parametrize("q", [2.0, 7.0])
def test_mathieu_characteristic_values_are_enclosed(mathieu, q):
    """McLachlan 1947 (Hill's determinants): points on a_0, b_1, a_1, b_2 shifted by 1e-10
    are proved to have a unique zero of the right function within 1e-9, enclosed in an
    interval narrower than 1e-8 that contains Hill's value."""
    cv = mathieu_characteristic_values(q)
    for family, r, kind in CURVES:
        value = float(cv[family][r])
        u, v = (float(w) for w in mathieu.from_si(q, value + 1e-10))
        point = certify_point(mathieu, kind, u, v, along="y", radius_si=1e-9)
        assert point.proved, (family, r, point.reason)
        lo, hi = point.y
        assert point.x == pytest.approx(q, abs=1e-15)
        assert lo <= value <= hi, (family, r, lo, value, hi)
        assert point.width_si < 1e-8
        assert point.kind is kind


def test_mathieu_far_point_is_not_proved_and_axis_is_chosen(mathieu):
    """A point 100 radii off a_1(2) (beyond the widest radius tried, 10 r) is not proved:
    no claim without a successful Krawczyk step. Left to choose, the step runs along a (the
    curves are steep in q) with its default radius and proves the true point."""
    a1 = float(mathieu_characteristic_values(2.0)["a"][1])
    u, v = (float(w) for w in mathieu.from_si(2.0, a1 + 1e-7))
    far = certify_point(mathieu, "minus-one", u, v, along="y", radius_si=1e-9)
    assert not far.proved and far.enclosure is None and math.isnan(far.width_si)
    assert "not proved" in far.reason and far.y == pytest.approx(a1 + 1e-7, abs=1e-14)
    auto = certify_point(mathieu, BoundaryKind.MINUS_ONE, u, v)
    assert auto.proved and auto.along == "y"
    assert auto.y[0] <= a1 <= auto.y[1]


def test_mathieu_curve_is_certified_point_by_point(mathieu):
    """certify_curves: every point of a polyline on a_1(q) (Hill's values plus 1e-10),
    q = 1..4, is proved, each along a, with a box holding Hill's value and the float q."""
    qs = np.linspace(1.0, 4.0, 4)
    a1 = np.array([mathieu_characteristic_values(q)["a"][1] for q in qs])
    u, v = mathieu.from_si(qs, a1 + 1e-10)
    curve = SimpleNamespace(kind=BoundaryKind.MINUS_ONE, u=u, v=v)
    (points,) = certify_curves(mathieu, [curve])
    assert curve.certified.tolist() == [True] * 4 and len(points) == 4
    x_lo, x_hi, y_lo, y_hi = curve.enclosure.T
    assert np.all(x_lo == x_hi) and np.allclose(x_lo, qs, rtol=0, atol=1e-15)
    assert np.all((y_lo <= a1) & (a1 <= y_hi)) and np.all(y_hi - y_lo < 1e-8)


def test_mathieu_interior_verdicts(mathieu):
    """|tr M| < 2 (det M = 1: tr A = 0) proves stability between a_0 and b_1 and between a_1
    and b_2 at q = 2; |tr M| > 2 disproves it below a_0 and inside the tongue b_1 < a < a_1."""
    cv = mathieu_characteristic_values(2.0)
    cases = {
        Verdict.PROVED: [(cv["a"][0] + cv["b"][1]) / 2, (cv["a"][1] + cv["b"][2]) / 2],
        Verdict.DISPROVED: [cv["a"][0] - 3.0, (cv["b"][1] + cv["a"][1]) / 2],
    }
    for verdict, values in cases.items():
        for a in values:
            u, v = (float(w) for w in mathieu.from_si(2.0, a))
            cert = certify_interior(mathieu, u, v)
            assert cert.verdict is verdict, (a, cert.reason)


# --- the two-rotor compass ---------------------------------------------------------------------


def test_two_rotor_krein_boundary_is_certified(two_rotor):
    """Koshlyakov 1959, (3.8): at 30 kn and 80 deg the Krein margin changes sign near 15.7 min
    (the lower edge of the band); the float zero of Brent's method is certified, and it lies
    in the enclosure within its own error (the float function's error over its slope)."""
    u = 30.0 / 40.0
    index = two_rotor.kinds.index(BoundaryKind.KREIN)

    def g(v):
        return float(two_rotor.evaluate(np.array([u]), np.array([v])).values[0, index])

    lo_v, hi_v = (float(two_rotor.from_si(0.0, T * 60.0)[1]) for T in (15.0, 16.5))
    assert g(lo_v) * g(hi_v) < 0
    v0 = brentq(g, lo_v, hi_v, xtol=1e-15, rtol=1e-15)
    point = certify_point(two_rotor, BoundaryKind.KREIN, u, v0)
    assert point.proved, point.reason
    assert point.along == "y"  # the band's edge is nearly level in speed
    assert point.x == pytest.approx(30 * KN, rel=1e-15)
    T0 = float(two_rotor.to_si(u, v0)[1])
    ev = two_rotor.evaluate(np.array([u, u]), np.array([v0 - 1e-6, v0 + 1e-6]))
    slope = abs(ev.values[1, index] - ev.values[0, index]) / (2e-6 * 3540.0)  # per second
    tol = float(ev.error[0, index]) / slope
    lo, hi = point.y
    assert lo - tol <= T0 <= hi + tol
    assert point.width_si < 1e-6 and 15.5 * 60 < lo < hi < 16 * 60
    for v, verdict in ((lo_v, Verdict.PROVED), (hi_v, Verdict.DISPROVED)):
        assert certify_interior(two_rotor, u, v).verdict is verdict


def test_two_rotor_interior_verdicts(two_rotor):
    """Koshlyakov 1959 (3.8): at 30 kn, 10 and 30 min circulations are proved stable, 18 min
    (inside the Krein band) is disproved with a complex quadruple."""
    u = 30.0 / 40.0
    for minutes, verdict in ((10.0, Verdict.PROVED), (18.0, Verdict.DISPROVED),
                             (30.0, Verdict.PROVED)):  # fmt: skip
        cert = certify_interior(two_rotor, u, float(two_rotor.from_si(0.0, minutes * 60)[1]))
        assert cert.verdict is verdict, (minutes, cert.reason)
    band = certify_interior(two_rotor, u, float(two_rotor.from_si(0.0, 18 * 60)[1]))
    assert "complex quadruple" in band.reason


def test_two_rotor_slope_matches_the_sensitivity_of_the_margins(two_rotor):
    """The dual slope of the margins over a tiny period box contains the central difference
    of the float margins (error O(h^2) plus the float functions' own error)."""
    u, v = 0.75, float(two_rotor.from_si(0.0, 600.0)[1])
    params = two_rotor.parameters(np.array([u]), np.array([v]))
    box = {k: arb(float(x[0])) for k, x in params.items()}
    box["circulation-period"] = arb(600.0, 1e-6)
    M, dM, _ = enclose_monodromy_sensitivity(TWO_ROTOR.ball_entries, box, ["circulation-period"])
    duals = boundary_and_slope(two_rotor, M, dM[0])
    h = 1e-3 / 3540.0
    ev = two_rotor.evaluate(np.array([u, u]), np.array([v - h, v + h]))
    fd = (ev.values[1] - ev.values[0]) / 2e-3
    for d, want, err in zip(duals, fd, ev.error[0], strict=True):
        assert d.slope.overlaps(arb(float(want), float(2 * err / 2e-3 + 1e-6 * abs(want))))


# --- no ball entries ---------------------------------------------------------------------------


def test_models_without_ball_entries_say_so(tmp_path, two_rotor):
    """Certification needs a trigonometric-polynomial A(t) in ball arithmetic: the gyroframe,
    the two-rotor compass's exact and full forms, and a system file whose A(t) is no
    trigonometric polynomial refuse with a clear message."""
    with pytest.raises(InputError, match="trigonometric polynomial in ball arithmetic"):
        GYROFRAME.ball_entries({})
    for form in ("exact", "full"):
        with pytest.raises(InputError, match="--form simplified") as info:
            TWO_ROTOR.ball_entries({}, form=form)
        assert info.value.parameter == "--form"
    path = tmp_path / "exp.toml"
    path.write_text(MATHIEU.replace("2*q*cos(2*t)", "q*exp(cos(2*t))"), encoding="utf-8")
    model = load_system(path)
    assert model.harmonics is None
    problem = BoundaryProblem(model, ("q", 0.0, 10.0), ("a", -20.0, 40.0))
    with pytest.raises(InputError, match="trigonometric polynomial"):
        certify_point(problem, "plus-one", 0.2, 0.4, along="y", radius_si=1e-9)
    with pytest.raises(InputError, match="trigonometric polynomial"):
        certify_interior(problem, 0.2, 0.4)
    with pytest.raises(InputError, match="trigonometric polynomial"):
        check_certifiable(problem)
    exact = BoundaryProblem(TWO_ROTOR, two_rotor.x, two_rotor.y, two_rotor.fixed,
                            {"form": "exact"})  # fmt: skip
    with pytest.raises(InputError, match="--form simplified"):
        check_certifiable(exact)
    check_certifiable(two_rotor)  # the simplified form has its ball entries
    with pytest.raises(InputError, match="along"):
        certify_point(two_rotor, "krein", 0.5, 0.5, along="z", radius_si=1.0)
    with pytest.raises(InputError, match="kind"):
        certify_point(two_rotor, "complex", 0.5, 0.5, along="y", radius_si=1.0)
