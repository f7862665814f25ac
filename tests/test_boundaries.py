"""Stability boundaries traced by continuation (``gyrodyn.boundaries``).

Authorities: the Mathieu equation's characteristic values a_r(q), b_r(q) from Hill's
determinants (McLachlan 1947; DLMF 28.2; computed independently in
``tests/test_periodic_system.py``), and the dense stability chart of the two-rotor
compass (Koshlyakov 1959, sect. 4) from the chart engine.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from gyrodyn.boundaries.functions import BoundaryKind, Structure, boundary_formulas, boundary_values
from gyrodyn.boundaries.problem import BoundaryProblem
from gyrodyn.boundaries.seeds import ScanLine, scan
from gyrodyn.boundaries.trace import trace_boundaries
from gyrodyn.cli.main import app
from gyrodyn.constants.earth import KNOT_M_S as KN
from gyrodyn.errors import GyrodynWarning, InputError
from gyrodyn.models.periodic_system import load_system
from test_boundaries_certified import MATHIEU
from test_periodic_system import mathieu_characteristic_values


@pytest.fixture(scope="module")
def mathieu_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sys") / "mathieu.toml"
    path.write_text(MATHIEU)
    return path


@pytest.fixture(scope="module")
def mathieu_problem(mathieu_file):
    return BoundaryProblem(
        load_system(mathieu_file), ("q", 0.0, 10.0), ("a", -16.0, 20.0), rtol=1e-13
    )


#: Position error asked of each traced point (scaled units): 36 x 2e-11 = 7e-10 in a.
MAX_ERROR = 2e-11


@pytest.fixture(scope="module")
def mathieu(mathieu_problem):
    return trace_boundaries(mathieu_problem, max_error=MAX_ERROR)


def _hill_nearest(q: float, a: float, kind: BoundaryKind) -> tuple[float, str]:
    """The characteristic value nearest to a of the multiplier's parity: +1 <-> pi-periodic
    (a_0, b_2, a_2, b_4, ...), -1 <-> 2 pi-periodic (b_1, a_1, b_3, a_3, ...)."""
    cv = mathieu_characteristic_values(q)
    names, values = [], []
    for r in range(0, 9):
        if (r % 2 == 0) == (kind is BoundaryKind.PLUS_ONE):
            names.append(f"a{r}")
            values.append(cv["a"][r])
            if r >= 1:
                names.append(f"b{r}")
                values.append(cv["b"][r])
    values = np.asarray(values)
    k = int(np.argmin(np.abs(values - a)))
    return float(values[k]), names[k]


def test_boundary_formulas_are_the_determinants_over_any_ring():
    """The polynomial forms equal det(I - M), det(I + M), det(I - Lambda^2 M) (NumPy LU)."""
    rng = np.random.default_rng(3)
    M = rng.normal(size=(5, 3, 3))
    general = boundary_values(M, Structure(3, False))
    poly = np.stack(boundary_formulas(Structure(3, False), lambda i, j: M[:, i, j], 1.0), -1)
    assert np.allclose(general, poly, rtol=1e-12, atol=1e-12)
    assert np.allclose(general[:, 0], np.linalg.det(np.eye(3) - M), rtol=1e-12)
    # reciprocal 4x4: Lyapunov's margins; det(I - M) = A2 + 2 + 2 A1 for any reciprocal M
    theta = np.array([0.3, 1.1])
    R = np.zeros((4, 4))
    for b, th in enumerate(theta):
        R[2 * b : 2 * b + 2, 2 * b : 2 * b + 2] = [[np.cos(th), -np.sin(th)],
                                                   [np.sin(th), np.cos(th)]]  # fmt: skip
    vals = boundary_values(R, Structure(4, True))
    assert vals[0] == pytest.approx(np.linalg.det(np.eye(4) - R), rel=1e-12)
    assert vals[1] == pytest.approx(np.linalg.det(np.eye(4) + R), rel=1e-12)
    sig = 2 * np.cos(theta)
    assert vals[2] == pytest.approx((sig[0] - sig[1]) ** 2, rel=1e-12)


def test_mathieu_curves_agree_with_hills_determinant(mathieu):
    """Every traced point of every curve is a characteristic value a_r(q) or b_r(q) of its
    multiplier's parity to 1e-9 (Hill's determinant), r = 0..3 all found over q in [0, 10]."""
    P = mathieu.problem
    found: dict[str, tuple[float, float]] = {}
    worst = 0.0
    for c in mathieu.curves:
        q, a = P.to_display(c.u, c.v)
        for qi, ai, acc in zip(q, a, c.accuracy, strict=True):
            if qi < 1e-6 or not np.isfinite(acc):
                continue  # q = 0: the tips a = r^2, double zeros
            ref, name = _hill_nearest(qi, ai, c.kind)
            worst = max(worst, abs(ai - ref))
            lo, hi = found.get(name, (np.inf, -np.inf))
            found[name] = (min(lo, qi), max(hi, qi))
    assert worst < 1e-9
    for c in mathieu.curves:  # the stated position error is what was asked
        traced = np.isfinite(c.accuracy)  # the rest: the straight stretch to a tongue's tip
        assert np.all(c.accuracy[traced] <= MAX_ERROR)
        assert np.all(np.isfinite(c.accuracy[1:-1]))
    for name in ("a0", "a1", "a2", "a3", "b1", "b2", "b3"):
        lo, hi = found[name]
        assert hi == pytest.approx(10.0), (name, lo, hi)
        r = int(name[1])
        if r >= 1:
            # traced down to where the slope of g, proportional to the tongue's width, no
            # longer resolves the zero to MAX_ERROR: there the tongue (Hill) is thinner than
            # 0.05 (0.14 % of the plane), and the tip a = r^2 closes it
            cv = mathieu_characteristic_values(lo)
            assert lo <= 0.1 or abs(cv["a"][r] - cv["b"][r]) < 0.05, (name, lo)
        else:  # a_0 is a simple zero down to q = 0 (its last point is on that edge)
            assert lo <= 0.1


def test_mathieu_tongues_start_at_the_resonances(mathieu):
    """The tongues b_r < a < a_r start at a = r^2 on q = 0 (2 w1 = r W with w1 = sqrt(a),
    W = 2): labelled so, with the tip there."""
    labels = {tg.label: tg for tg in mathieu.tongues}
    for r in (1, 2, 3, 4):
        tg = labels[f"2 w1 = {r} W"]
        _, a_tip = mathieu.problem.to_display(tg.resonance.u, tg.resonance.v)
        assert float(a_tip) == pytest.approx(r * r, rel=1e-6)
        kinds = {mathieu.curves[c].kind for c in tg.curves}
        assert kinds == {BoundaryKind.PLUS_ONE if r % 2 == 0 else BoundaryKind.MINUS_ONE}


def test_a_tongue_between_two_samples_is_found(mathieu_problem):
    """At q = 2.5 the tongue b_4 < a < a_4 is far narrower than a scan line's spacing: the
    refined minimum finds both of its boundaries (Hill's values to 1e-9)."""
    cv = mathieu_characteristic_values(2.5)
    width = cv["a"][4] - cv["b"][4]
    line = ScanLine("v", 0.25, 61)  # u = 0.25 <-> q = 2.5; spacing 36/60 = 0.6 in a
    assert width < 0.6 / 10
    t = np.linspace(0, 1, 61)
    a_samples = -16 + 36 * t
    assert not np.any((a_samples > cv["b"][4]) & (a_samples < cv["a"][4]))  # the grid misses it
    roots, _, _ = scan(mathieu_problem, [line])
    a_roots = np.sort([-16 + 36 * r.t for r in roots if r.pair is not None])
    assert a_roots.size >= 2
    got = [min(a_roots, key=lambda x: abs(x - ref)) for ref in (cv["b"][4], cv["a"][4])]
    assert abs(got[0] - cv["b"][4]) < 1e-9 and abs(got[1] - cv["a"][4]) < 1e-9


def test_certified_mathieu_points_and_regions(mathieu_file):
    """With certification: every traced point away from the tips is proved to hold a zero
    whose box contains Hill's value, and each region's verdict is proved at its point (Hill:
    unstable below a_0 and inside b_r < a < a_r)."""
    P = BoundaryProblem(load_system(mathieu_file), ("q", 0.5, 1.5), ("a", -1.0, 5.0))
    bset = trace_boundaries(P, samples=101, interior=1, max_step=0.05, certify=True)
    for c in bset.curves:
        traced = np.isfinite(c.accuracy)
        assert np.all(c.certified[traced]), c.kind
        q_lo, q_hi, a_lo, a_hi = c.enclosure[c.certified].T
        assert np.all(q_lo == q_hi)
        for q, lo, hi in zip(q_lo, a_lo, a_hi, strict=True):
            ref, _ = _hill_nearest(q, 0.5 * (lo + hi), c.kind)
            assert lo <= ref <= hi
    assert bset.regions
    for rg in bset.regions:
        q, a = P.to_display(rg.u, rg.v)
        cv = mathieu_characteristic_values(float(q))
        hill_unstable = a < cv["a"][0] or any(
            min(cv["a"][r], cv["b"][r]) < a < max(cv["a"][r], cv["b"][r]) for r in (1, 2, 3)
        )
        assert rg.unstable == hill_unstable
        assert rg.certificate.verdict.value == ("disproved" if hill_unstable else "proved")


@pytest.fixture(scope="module")
def two_rotor():
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR

    P = BoundaryProblem(TWO_ROTOR, ("speed", 0.0, 40 * KN), ("circulation-period", 60.0, 3600.0),
                        fixed={"latitude": np.radians(80.0)})  # fmt: skip
    return trace_boundaries(P)


def _tongue_intervals(bset, V_kn: float, traced_only: bool) -> list[tuple[float, float]]:
    """Each tongue's period interval (min) at the speed V, from its curves (with or without
    the straight stretches that close them to their tips)."""
    P = bset.problem
    out = []
    for tg in bset.tongues:
        ys = []
        for c in tg.curves:
            cv = bset.curves[c]
            keep = np.isfinite(cv.accuracy) if traced_only else np.ones(cv.size, bool)
            x, y = P.to_display(cv.u[keep], cv.v[keep])
            if x.min() <= V_kn <= x.max():
                order = np.argsort(x)
                ys.append(float(np.interp(V_kn, x[order], y[order])))
        if len(ys) >= 2:
            out.append((min(ys), max(ys)))
    return out


def test_two_rotor_every_tongue_of_the_dense_chart_is_traced(two_rotor):
    """Koshlyakov 1959 at 80 deg: every unstable point of a dense chart (Lyapunov's (3.8))
    lies inside a traced tongue, and every stable point outside them."""
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
    from gyrodyn.stability.lyapunov import ReciprocalVerdict
    from gyrodyn.sweep import Axis, Chart
    from gyrodyn.sweep.chart import evaluate_chunk

    space = TWO_ROTOR.space
    chart = Chart(TWO_ROTOR, Axis.linspace(space["speed"], 2 * KN, 40 * KN, 20),
                  Axis.linspace(space["circulation-period"], 60.0, 3600.0, 400),
                  {"latitude": np.radians(80.0)}, rtol=1e-12)  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GyrodynWarning)
        res = evaluate_chunk(chart, 0, chart.n_points)
    verdict = res["verdict"].reshape(chart.shape)
    V = chart.x.display
    T = chart.y.display
    unstable_codes = {v.code for v in ReciprocalVerdict if v.name.startswith("UNSTABLE")}
    n_unstable = 0
    for j, Vj in enumerate(V):
        closed = _tongue_intervals(two_rotor, float(Vj), traced_only=False)
        traced = _tongue_intervals(two_rotor, float(Vj), traced_only=True)
        for i, Ti in enumerate(T):
            if verdict[i, j] in unstable_codes:
                n_unstable += 1
                assert any(lo - 1e-6 <= Ti <= hi + 1e-6 for lo, hi in closed), (Vj, Ti)
            elif verdict[i, j] == ReciprocalVerdict.STABLE.code:
                assert not any(lo + 1e-6 < Ti < hi - 1e-6 for lo, hi in traced), (Vj, Ti)
    assert n_unstable > 100


def _frequencies_at_rest() -> tuple[float, float]:
    """The compass's natural frequencies (rad/s) with the ship at rest at 80 deg: the
    eigenvalues +- i w of its constant A, straight from NumPy (not the resonance module)."""
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR

    p = {q.name: np.array([q.default]) for q in TWO_ROTOR.space}
    p["latitude"], p["speed"] = np.array([np.radians(80.0)]), np.array([0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GyrodynWarning)
        A = TWO_ROTOR.system(p).matrix(0.0)[0]
    w = np.sort(np.linalg.eigvals(A).imag)
    return float(w[w > 0][0]), float(w[w > 0][1])


def test_two_rotor_thin_tongues_of_30_to_57_min_are_found(two_rotor):
    """The thin tongues 2 w2 = 4 W and w1 + w2 = 3 W (W = 2 pi / T), each less than 0.2 min
    wide at 40 kn, start where the frequencies at rest predict; the other resonances between
    30 and 57 min are found as touches (no measurable tongue) at their predicted periods."""
    w1, w2 = _frequencies_at_rest()

    def period_min(freq, k):  # k W = freq
        return 2 * np.pi * k / freq / 60.0

    d = two_rotor.to_dict()
    labels = {tg["label"]: tg for tg in d["tongues"]}
    for label, period in (("2 w2 = 4 W", period_min(2 * w2, 4)),
                          ("w1 + w2 = 3 W", period_min(w1 + w2, 3))):  # fmt: skip
        tg = labels[label]
        assert tg["tip"]["speed"] == 0.0
        assert tg["tip"]["circulation-period"] == pytest.approx(period, abs=1e-6)
        at40 = [w for w in tg["widths"] if w["at"].get("speed", 0) > 39.9]
        assert at40 and 0 < at40[0]["width"] < 0.2
    at_rest = [t["circulation-period"] for t in d["touches"] if t["speed"] == 0.0]
    for freq, k in ((2 * w2, 3), (2 * w2, 5), (w1 + w2, 2), (w2 - w1, 1), (2 * w1, 1)):
        T = period_min(freq, k)
        assert 30 <= T <= 57
        assert min(abs(np.asarray(at_rest) - T)) < 1e-4, (freq, k, T)
    # the stability-boundary flags: every point of these curves separates stable/unstable
    for tg in d["tongues"]:
        for c in tg["curves"]:
            assert all(d["curves"][c]["stability_boundary"])


def test_problem_refuses_bad_planes(mathieu_file):
    model = load_system(mathieu_file)
    with pytest.raises(InputError, match="not a parameter"):
        BoundaryProblem(model, ("z", 0, 1), ("a", 0, 1))
    with pytest.raises(InputError):
        BoundaryProblem(model, ("q", 0, 100), ("a", 0, 1))  # q beyond its range


runner = CliRunner()


def test_cli_boundaries_system_json_and_chart_overlay(mathieu_file, tmp_path):
    out, png = tmp_path / "b.nc", tmp_path / "b.png"
    r = runner.invoke(app, ["boundaries", "system", "--file", str(mathieu_file), "--x", "q=0:4",
                            "--y", "a=-4:10", "--samples", "101", "--interior", "1",
                            "--out", str(out), "--png", str(png), "--json"])  # fmt: skip
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert {"curves", "tongues", "timings", "resonances", "touches"} <= set(d)
    assert d["curves"] and all(
        {"kind", "points", "certified", "widest_enclosure"} <= set(c) for c in d["curves"]
    )
    assert out.is_file() and png.is_file()
    chart_png = tmp_path / "c.png"
    r = runner.invoke(app, ["chart", "system", "--file", str(mathieu_file), "--x", "q=0:4:21",
                            "--y", "a=-4:10:31", "--out", str(tmp_path / "c.nc"), "--png",
                            str(chart_png), "--boundaries", str(out)])  # fmt: skip
    assert r.exit_code == 0, r.output
    assert chart_png.is_file()
    # the other plane: refused, naming the option
    r = runner.invoke(app, ["chart", "system", "--file", str(mathieu_file), "--x", "a=-4:10:21",
                            "--y", "q=0:4:31", "--out", str(tmp_path / "d.nc"), "--png",
                            str(tmp_path / "d.png"), "--boundaries", str(out)])  # fmt: skip
    assert r.exit_code == 2 and "--boundaries" in r.output


@pytest.mark.parametrize(
    "args, option",
    [
        (["--x", "q=0:4:10", "--y", "a=-4:10"], "--x"),
        (["--x", "q=0:4", "--y", "q=0:2"], "--y"),
        (["--x", "q=4:0", "--y", "a=-4:10"], "--x"),
        (["--x", "q=0:4", "--y", "a=-4:10", "--samples", "3"], "--samples"),
        (["--y", "a=-4:10"], "--x"),
    ],
)
def test_cli_boundaries_bad_input(mathieu_file, tmp_path, args, option):
    r = runner.invoke(app, ["boundaries", "system", "--file", str(mathieu_file), *args,
                            "--out", str(tmp_path / "b.nc")])  # fmt: skip
    assert r.exit_code == 2, r.output
    assert option in r.output
