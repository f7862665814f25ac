"""Validated monodromy enclosures and stability certificates (gyrodyn.bounds.validated).

Every enclosure is checked against an independent exact value: flint's rigorous matrix
exponential for constant coefficients, a rotating-frame system with a closed-form monodromy
matrix, Liouville's formula, the symplectic structure of Koshlyakov's (4.5), and SciPy's
DOP853 at tight tolerance for the paper's point.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from flint import arb, arb_mat, arb_series, ctx
from typer.testing import CliRunner

from conftest import scipy_monodromy
from gyrodyn.analysis.certify import (
    PARAMETERS,
    certify_two_rotor,
    two_rotor_ball_system,
)
from gyrodyn.bounds.validated import (
    BallTrigSystem,
    Verdict,
    ball,
    enclose_monodromy,
    enclose_monodromy_sensitivity,
    lyapunov_certificate,
    max_width,
    multiplier_certificate,
    reciprocal_invariants_ball,
)
from gyrodyn.bounds.validated.decimals import decimal_interval
from gyrodyn.cli.main import app
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass, symplectic_form_tuned
from gyrodyn.reproduce.koshlyakov1959 import PUBLISHED, paper_ball_system

KN = 1852.0 / 3600.0
ZERO4 = arb_mat(4, 4)


def _mat(a) -> arb_mat:
    return arb_mat([[arb(float(x)) for x in row] for row in np.asarray(a)])


def _contains_float(enc: arb_mat, M: np.ndarray, tol: float) -> bool:
    """Every float entry, widened by ``tol`` (its own error), meets the enclosure."""
    return all(
        enc[i, j].overlaps(arb(float(M[i, j]), tol))
        for i in range(M.shape[0])
        for j in range(M.shape[1])
    )


def _paper_system(prec: int = 53) -> BallTrigSystem:
    """Koshlyakov 1959 (4.5) with the printed p^2, Omega0^2, nu^2 (sect. 4), in balls."""
    old = ctx.prec
    ctx.prec = prec
    try:
        return paper_ball_system()
    finally:
        ctx.prec = old


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_constant_coefficients_contain_the_rigorous_exponential(seed):
    """A(t) = A0: the enclosure contains exp(A0 T), computed by flint's rigorous arb_mat.exp
    at 256 bits (a tiny ball), and the entries are a few ulps wide."""
    rng = np.random.default_rng(seed)
    A0 = rng.normal(scale=0.5, size=(4, 4))
    T = 2 * math.pi / 1.3
    enc = enclose_monodromy(BallTrigSystem(_mat(A0), (ZERO4,), (ZERO4,), arb(1.3)))
    old = ctx.prec
    ctx.prec = 256
    try:
        exact = (_mat(A0) * (2 * arb.pi() / arb(1.3))).exp()
    finally:
        ctx.prec = old
    assert all(enc.matrix[i, j].contains(exact[i, j]) for i in range(4) for j in range(4))
    scale = float(np.abs(np.asarray(exact.mid().tolist(), dtype=float)).max())
    assert enc.width < 1e-12 * max(scale, 1.0)
    # SciPy's expm, an independent float method, to its own error (relative to the norm)
    np.testing.assert_allclose(
        np.array(enc.matrix.mid().tolist(), dtype=float), scipy_expm(A0 * T),
        rtol=0, atol=1e-12 * max(scale, 1.0),
    )  # fmt: skip


def scipy_expm(a):
    from scipy.linalg import expm

    return expm(a)


def test_rotating_frame_system_has_its_closed_form_monodromy():
    """x' = (R(t) A0 R(t)^T + w J) x with R(t) the rotation by w t has X(t) = R(t) exp(A0 t),
    so X(T) = exp(A0 T): a genuinely time-periodic A(t) (second harmonic) with an exact
    monodromy matrix."""
    w = 0.7
    # dyadic: the combinations below are exact in binary, as the reference matrix is
    a, b, c, d = 0.125, 0.875, -0.625, -0.0625
    # R A0 R^T for A0 = [[a, b], [c, d]] expands into constant, cos 2wt and sin 2wt parts
    tr, k1, k2, k3 = (a + d) / 2, (a - d) / 2, (b + c) / 2, (b - c) / 2
    A_const = [[tr, k3 - w], [-k3 + w, tr]]
    A_cos = [[k1, k2], [k2, -k1]]
    A_sin = [[-k2, k1], [k1, k2]]
    zero = arb_mat(2, 2)
    sys = BallTrigSystem(_mat(A_const), (zero, _mat(A_cos)), (zero, _mat(A_sin)), arb(w))
    # check the expansion itself at one time against R A0 R^T + w J
    t = 0.37
    R = np.array([[math.cos(w * t), -math.sin(w * t)], [math.sin(w * t), math.cos(w * t)]])
    direct = R @ np.array([[a, b], [c, d]]) @ R.T + w * np.array([[0.0, -1.0], [1.0, 0.0]])
    np.testing.assert_allclose(np.array(sys.matrix(t).mid().tolist(), dtype=float), direct,
                               atol=1e-15)  # fmt: skip
    enc = enclose_monodromy(sys)
    old = ctx.prec
    ctx.prec = 256
    try:
        exact = (_mat([[a, b], [c, d]]) * (2 * arb.pi() / arb(w))).exp()
    finally:
        ctx.prec = old
    assert all(enc.matrix[i, j].contains(exact[i, j]) for i in range(2) for j in range(2))
    assert enc.width < 1e-12


def test_paper_point_encloses_the_floating_point_monodromy_and_is_tight():
    """Koshlyakov 1959, (4.5) at sect. 4's point with the printed parameters: the enclosure
    contains SciPy's DOP853 monodromy (rtol 1e-13, error ~1e-11 on entries up to 28), has
    width <= 1e-12 at 53 bits and <= 1e-30 at 128 bits, and A1, A2 agree with (4.18) to its
    three printed decimals."""
    hl = HighLatitudeCompass.from_paper(
        PUBLISHED["p2"], PUBLISHED["Omega0_sq"], PUBLISHED["nu2"], math.radians(80.0), 240.0
    )
    M_float = scipy_monodromy(hl.matrix, 240.0, rtol=1e-13, atol=1e-15)
    enc53 = enclose_monodromy(_paper_system(53), prec=53)
    assert enc53.width <= 1e-12
    assert _contains_float(enc53.matrix, M_float, 1e-10)
    enc128 = enclose_monodromy(_paper_system(128), prec=128)
    assert enc128.width <= 1e-30
    assert all(
        enc53.matrix[i, j].contains(enc128.matrix[i, j]) or enc53.matrix[i, j].overlaps(
            enc128.matrix[i, j])
        for i in range(4) for j in range(4)
    )  # fmt: skip
    A1, A2 = reciprocal_invariants_ball(enc53.matrix)
    a1_pub, a2_pub = PUBLISHED["eq_4_18"]
    assert abs(A1 - a1_pub) < 0.0005 and abs(A2 - a2_pub) < 0.0005


def test_liouville_and_symplectic_structure_hold_in_the_enclosure():
    """det M contains exp(int tr A) = 1 (tr A = 0 for (4.5)), and M^T J M - J contains 0 for
    the constant J of (2.3) (Koshlyakov 1959, sect. 3: the equation is reciprocal)."""
    M = enclose_monodromy(_paper_system(128), prec=128).matrix
    assert M.det().contains(1)
    Jf = symplectic_form_tuned(math.radians(80.0))
    old = ctx.prec
    ctx.prec = 128
    try:
        phi = arb(80) * arb.pi() / 180
        J = _mat(Jf)
        J[2, 3], J[3, 2] = -phi.tan(), phi.tan()
        R = M.transpose() * J * M - J
    finally:
        ctx.prec = old
    assert all(R[i, j].contains(0) for i in range(4) for j in range(4))
    assert max_width(R) < 1e-25


def test_physical_compass_both_forms_contain_the_float_results():
    """The physical compass (printed Pl, s, 2B) at the paper's point: forms (4.5) and (2.3)
    with (3.4)/(3.5) enclose the float monodromy of ``two_rotor_system`` of the same form."""
    import warnings

    from gyrodyn.errors import TuningWarning
    from gyrodyn.models.two_rotor_gyrocompass import TwoRotorGyrocompass, two_rotor_system
    from gyrodyn.scenarios import Maneuver

    compass = TwoRotorGyrocompass.koshlyakov1959()
    ship = Maneuver.circulation(math.radians(80.0), 30 * KN, 240.0, initial_course_rad=0.0)
    p = {k: arb(v) for k, v in PARAMETERS.items()}
    for form in ("simplified", "exact"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TuningWarning)
            system = two_rotor_system(compass, ship, form=form)
        M_float = scipy_monodromy(system.matrix, 240.0, rtol=1e-13, atol=1e-15)
        enc = enclose_monodromy(two_rotor_ball_system(p, form), prec=53)
        assert enc.width < 1e-10, form
        assert _contains_float(enc.matrix, M_float, 1e-10), form


def _values(rows) -> arb_mat:
    """The value (coefficient 0) of nested lists of arb or arb_series entries."""

    def value(x):
        c = x.coeffs() if isinstance(x, arb_series) else [arb(x)]
        return c[0] if c else arb(0)

    return arb_mat([[value(x) for x in row] for row in rows])


def _contains_float_ulps(enc: arb_mat, M: np.ndarray, ulps: int = 4) -> bool:
    """Every float entry, widened by a few of its ulps (its own rounding: NumPy's sin, cos,
    tan are not correctly rounded), meets the ball."""
    return all(
        enc[i, j].overlaps(arb(float(M[i, j]), ulps * float(np.spacing(abs(M[i, j])))))
        for i in range(M.shape[0])
        for j in range(M.shape[1])
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ball_and_float_coefficients_are_the_same_formulas(seed):
    """certify's A(t) and the model's are one set of formulas
    (``gyrodyn.models.two_rotor_gyrocompass.formulas``, balls vs NumPy): at random parameter
    points and times the ball matrix of every form certify builds contains the float matrix of
    the same form to a few ulps: (4.5) (balls, and series parameters as the sensitivities use
    them), (2.3) with (3.4)/(3.5) (series in t), and (4.5) from its own parameters."""
    import warnings

    from gyrodyn.analysis.certify import high_latitude_ball_system, simplified_entries
    from gyrodyn.errors import ApproximationWarning, TuningWarning
    from gyrodyn.models.two_rotor_gyrocompass import TwoRotorGyrocompass, two_rotor_coefficients
    from gyrodyn.scenarios import Maneuver

    rng = np.random.default_rng(seed)
    for _ in range(3):
        point = {
            "latitude": math.radians(rng.uniform(20.0, 85.0)),
            "speed": rng.uniform(0.5, 20.0),
            "circulation-period": rng.uniform(120.0, 1200.0),
            "initial-course": rng.uniform(0.0, 2 * math.pi),
            **{k: PARAMETERS[k] * rng.uniform(0.7, 1.3) for k in ("Pl", "s", "2B")},
        }
        balls = {k: arb(x) for k, x in point.items()}
        compass = TwoRotorGyrocompass(point["Pl"], point["s"], point["2B"])
        ship = Maneuver.circulation(point["latitude"], point["speed"],
                                    point["circulation-period"], point["initial-course"])  # fmt: skip
        times = rng.uniform(0.0, point["circulation-period"], 4)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TuningWarning)
            warnings.simplefilter("ignore", ApproximationWarning)
            coefs = {f: two_rotor_coefficients(compass, ship, f) for f in ("simplified", "exact")}
        simplified = two_rotor_ball_system(balls, "simplified")
        exact = two_rotor_ball_system(balls, "exact")
        # a parameter as the series p + eps (the sensitivities' automatic differentiation)
        name = str(rng.choice(list(point)))
        old_cap = ctx.cap
        ctx.cap = 2
        try:
            series = simplified_entries({**balls, name: arb_series([balls[name], 1])})
        finally:
            ctx.cap = old_cap
        w = series.omega.coeffs()[0] if isinstance(series.omega, arb_series) else series.omega
        for t in times:
            assert _contains_float_ulps(simplified.matrix(arb(t)), coefs["simplified"].matrix(t))
            A = _values(exact.matrix_function(arb_series([arb(t), 1])))
            assert _contains_float_ulps(A, coefs["exact"].matrix(t))
            A = (_values(series.A0) + _values(series.cos[0]) * (w * t).cos()
                 + _values(series.sin[0]) * (w * t).sin())  # fmt: skip
            assert _contains_float_ulps(A, coefs["simplified"].matrix(t)), name
        # (4.5) from its own parameters, as the paper prints them
        nu2, p2, Om2 = (rng.uniform(1e-6, 3e-6), rng.uniform(1e-6, 1e-4), rng.uniform(1e-7, 1e-4))
        hl = HighLatitudeCompass.from_paper(p2, Om2, nu2, point["latitude"],
                                            point["circulation-period"])  # fmt: skip
        hb = high_latitude_ball_system(
            balls["latitude"], arb(hl.earth_rate_rad_s), arb(nu2), arb(p2), arb(Om2),
            balls["circulation-period"],
        )  # fmt: skip
        for t in times:
            assert _contains_float_ulps(hb.matrix(arb(t)), hl.matrix(t))


def test_lyapunov_certificate_proves_disproves_and_abstains():
    """(3.8): a point well inside is proved, each kind of outside is disproved with its
    reason, and balls that straddle a boundary are undecided."""
    assert lyapunov_certificate(arb(-2.8), arb(3.7)).verdict is Verdict.PROVED
    c = lyapunov_certificate(arb(0.0), arb(4.0))  # A1^2 = 0 < 4 (A2 - 2) = 8
    assert c.verdict is Verdict.DISPROVED and "complex quadruple" in c.reason
    c = lyapunov_certificate(arb(-3.0), arb(3.0))  # A2 + 2 + 2 A1 = -1 < 0
    assert c.verdict is Verdict.DISPROVED and "rho, 1/rho > 0" in c.reason
    c = lyapunov_certificate(arb(3.0), arb(3.0))
    assert c.verdict is Verdict.DISPROVED and "rho, 1/rho < 0" in c.reason
    # on the boundary A1^2 = 4 (A2 - 2): A1 = -2, A2 = 3
    assert lyapunov_certificate(arb(-2.0, 1e-9), arb(3.0)).verdict is Verdict.UNDECIDED
    # every verdict agrees with the float classification at random points (a ball of radius 0)
    rng = np.random.default_rng(5)
    from gyrodyn.stability.lyapunov import lyapunov_region

    for a1, a2 in rng.uniform([-5, -3], [5, 7], size=(200, 2)):
        v = lyapunov_certificate(arb(a1), arb(a2)).verdict
        assert (v is Verdict.PROVED) == bool(lyapunov_region(a1, a2))


def test_multiplier_certificates():
    """(b) all |rho| < 1 proves asymptotic stability; (c) one |rho| > 1 proves instability; a
    rotation (|rho| = 1) stays undecided."""
    assert multiplier_certificate(_mat(np.diag([0.5, -0.3, 0.2]))).verdict is Verdict.PROVED
    assert multiplier_certificate(_mat([[1.5, 1.0], [0.0, 0.2]])).verdict is Verdict.DISPROVED
    r = multiplier_certificate(_mat([[0.6, -0.8], [0.8, 0.6]]))
    assert r.verdict is Verdict.UNDECIDED


def test_sensitivity_contains_the_finite_difference_derivative():
    """dM/dv over a small speed box (augmented variational system) contains the central
    difference of the float monodromy, within the difference's error O(h^2)."""
    p = {k: arb(v) for k, v in PARAMETERS.items()}
    v0, dv = PARAMETERS["speed"], 1e-3
    p["speed"] = ball(v0 - dv, v0 + dv)
    from gyrodyn.analysis.certify import simplified_entries

    _, dM, _ = enclose_monodromy_sensitivity(simplified_entries, p, ["speed"])
    mats = []
    for v in (v0 - 1e-4, v0 + 1e-4):
        q = {k: arb(x) for k, x in PARAMETERS.items()}
        q["speed"] = arb(v)
        mats.append(np.array(enclose_monodromy(two_rotor_ball_system(q)).matrix.mid().tolist(),
                             dtype=float))  # fmt: skip
    fd = (mats[1] - mats[0]) / 2e-4
    assert _contains_float(dM[0], fd, 1e-6 * float(np.abs(fd).max()))


def test_box_of_the_chart_is_proved_stable_and_contains_its_points():
    """Koshlyakov 1959: stability (3.8) proved for every point of speed 29.5-30.5 kn,
    period 238-242 s; the A1, A2 hulls contain the values at sampled points."""
    box = {"speed": (29.5 * KN, 30.5 * KN), "circulation-period": (238.0, 242.0)}
    cert = certify_two_rotor(box, max_depth=4)
    assert cert.verdict is Verdict.PROVED
    for v, T in [(29.5, 238.0), (30.5, 242.0), (29.9, 241.0)]:
        c = certify_two_rotor({"speed": v * KN, "circulation-period": T})
        assert cert.A1.contains(c.A1) and cert.A2.contains(c.A2)


def test_box_across_a_band_edge_is_undecided_with_both_kinds_of_pieces():
    """A box of circulation periods across the lower edge of the Krein band at 30 kn
    (about 15.73 min) cannot be decided as a whole: some of its
    pieces are proved stable, others disproved."""
    cert = certify_two_rotor({"circulation-period": (15.0 * 60, 16.6 * 60)}, max_depth=3)
    kinds = {c.verdict for _, c in cert.details.pieces}
    assert cert.verdict is Verdict.UNDECIDED
    assert Verdict.PROVED in kinds and Verdict.DISPROVED in kinds
    # the proved pieces lie below the disproved ones
    top_proved = max(b["circulation-period"][1] for b, c in cert.details.pieces
                     if c.verdict is Verdict.PROVED)  # fmt: skip
    low_disproved = min(b["circulation-period"][0] for b, c in cert.details.pieces
                        if c.verdict is Verdict.DISPROVED)  # fmt: skip
    assert top_proved <= low_disproved


def test_interval_strings_round_outward():
    x = arb(1) / 3
    lo, hi = decimal_interval(x, 10)
    assert arb(lo) < x.lower() or arb(lo).upper() <= x.lower()
    assert arb(hi) > x.upper() or arb(hi).lower() >= x.upper()
    assert float(lo) < 1 / 3 < float(hi)


def test_cli_certify_json_contract():
    """``gyrodyn certify two-rotor --json``: verdict, A1, A2 as [lo, hi] strings rounded
    outward, monodromy_width, precision_bits, seconds (the JSON contract)."""
    res = CliRunner().invoke(app, ["certify", "two-rotor", "--latitude", "80deg", "--speed",
                                   "30kn", "--circulation-period", "4min", "--json"])  # fmt: skip
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["verdict"] == "proved"
    for key in ("A1", "A2"):
        lo, hi = (float(x) for x in out[key])
        assert lo < hi and hi - lo < 1e-11
    assert out["monodromy_width"] <= 1e-12
    assert out["precision_bits"] == 53 and out["seconds"] > 0
    res = CliRunner().invoke(app, ["certify", "two-rotor", "--circulation-period", "18min",
                                   "--json"])  # fmt: skip
    assert json.loads(res.stdout)["verdict"] == "disproved"


@pytest.mark.parametrize(
    "args, name",
    [
        (["--latitude", "90deg"], "latitude"),
        (["--speed-range", "31kn:29kn"], "--speed-range"),
        (["--form", "full"], "--form"),
        (["--prec", "20"], "--prec"),
    ],
)
def test_cli_certify_bad_input(args, name):
    res = CliRunner().invoke(app, ["certify", "two-rotor", *args])
    assert res.exit_code == 2
    assert name in res.output and "Traceback" not in res.output
