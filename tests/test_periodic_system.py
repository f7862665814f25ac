"""User-defined periodic systems from TOML files (gyrodyn.models.periodic_system).

The Mathieu chart is checked against an independent method: the characteristic values
a_r(q), b_r(q) from Hill's determinants (the truncated tridiagonal matrices of the Fourier
recurrences of the four parity classes of Mathieu functions).
"""

from __future__ import annotations

import ast
import builtins
import json
from pathlib import Path

import numpy as np
import pytest

from gyrodyn.errors import InputError
from gyrodyn.models.periodic_system import (
    PeriodicSystemModel,
    SystemFileError,
    load_system,
    parse_expression,
)
from gyrodyn.stability.solve import floquet_monodromy, solve_floquet
from gyrodyn.stability.verdict import FloquetVerdict

ROOT = Path(__file__).resolve().parents[1]
MATHIEU = ROOT / "examples" / "systems" / "mathieu.toml"
DAMPED = ROOT / "examples" / "systems" / "damped_hill.toml"

STABLE_CODES = (
    FloquetVerdict.ASYMPTOTICALLY_STABLE.code,
    FloquetVerdict.NEUTRAL_SIMPLE.code,
    FloquetVerdict.NEUTRAL_KREIN_DEFINITE.code,
)


def _text(matrix='[["0", "1"], ["-(a - 2*q*cos(2*t))", "0"]]', period='"pi"', extra=""):
    return f"""
[system]
period = {period}
matrix = {matrix}
{extra}
[parameters.a]
default = 1.0
range = [-10, 40]
[parameters.q]
default = 0.5
"""


# --------------------------------------------------------------------- Hill's determinants
def mathieu_characteristic_values(q: float, size: int = 40) -> dict[str, np.ndarray]:
    """a_r(q) (even) and b_r(q) (odd) from the truncated recurrence matrices, r = 0..

    y'' + (a - 2q cos 2x) y = 0 with y = sum A_k cos(kx) or sum B_k sin(kx) gives
    (a - k^2) A_k = q (A_{k-2} + A_{k+2}) with the end rows of each parity class; a is an
    eigenvalue of the tridiagonal matrix diag(k^2) + q (off-diagonals).
    """

    def tri(diag, off, first_off=None):
        M = np.diag(np.asarray(diag, dtype=float))
        o = np.full(len(diag) - 1, float(off))
        if first_off is not None:
            o[0] = first_off
        return np.linalg.eigvalsh(M + np.diag(o, 1) + np.diag(o, -1))

    k_even = 2 * np.arange(size)
    k_odd = 2 * np.arange(size) + 1
    # cos(2r x): A_0 row a A0 = q A2, A_2 row (a - 4) A2 = q (2 A0 + A4): symmetrised by sqrt 2
    a_even = tri(k_even**2, q, np.sqrt(2) * q)
    b_even = tri(k_even[1:] ** 2, q)  # sin(2r x), r >= 1
    d = k_odd**2.0
    a_odd = tri(np.concatenate([[1 + q], d[1:]]), q)  # cos((2r+1) x)
    b_odd = tri(np.concatenate([[1 - q], d[1:]]), q)  # sin((2r+1) x)
    a = np.empty(2 * size)
    b = np.empty(2 * size)
    a[0::2], a[1::2] = a_even, a_odd
    b[0] = np.nan  # there is no b_0
    b[2::2], b[1::2] = b_even, b_odd
    return {"a": a[: 2 * size - 4], "b": b[: 2 * size - 4]}


def mathieu_theory_unstable(a: np.ndarray, q: float) -> np.ndarray:
    """Unstable below a0(q) and inside b_r < a < a_r, r >= 1 (q > 0)."""
    cv = mathieu_characteristic_values(q)
    out = a < cv["a"][0]
    for r in range(1, 10):
        lo, hi = sorted((cv["b"][r], cv["a"][r]))
        out |= (a > lo) & (a < hi)
    return out


def test_hill_determinants_agree_with_known_values():
    cv = mathieu_characteristic_values(1.0)
    # the values at q = 1 of Abramowitz and Stegun, Table 20.1
    assert cv["a"][0] == pytest.approx(-0.45513860, abs=1e-7)
    assert cv["b"][1] == pytest.approx(-0.11024882, abs=1e-7)
    assert cv["a"][1] == pytest.approx(1.85910807, abs=1e-7)
    assert cv["b"][2] == pytest.approx(3.91702477, abs=1e-7)
    assert cv["a"][2] == pytest.approx(4.37130098, abs=1e-7)
    q0 = mathieu_characteristic_values(0.0)
    assert np.allclose(q0["a"][:6], np.arange(6) ** 2)
    assert np.allclose(q0["b"][1:6], np.arange(1, 6) ** 2)
    special = pytest.importorskip("scipy.special")
    for r in range(4):
        assert cv["a"][r] == pytest.approx(special.mathieu_a(r, 1.0), abs=1e-8)
        if r:
            assert cv["b"][r] == pytest.approx(special.mathieu_b(r, 1.0), abs=1e-8)


# ----------------------------------------------------------------------------- parsing
def test_examples_load_and_their_matrices_are_the_hand_written_ones():
    rng = np.random.default_rng(0)
    m = load_system(MATHIEU)
    assert m.name == "mathieu" and m.space.names == ("a", "q") and m.dimension == 2
    assert m.state == ("x", "v")
    a, q = rng.uniform(-5, 20, 7), rng.uniform(0, 5, 7)
    sys = m.system(m.space.point({"a": a, "q": q}))
    assert np.allclose(sys.period_s, np.pi)
    for t in rng.uniform(0, 10, 5):
        want = np.zeros((7, 2, 2))
        want[:, 0, 1] = 1
        want[:, 1, 0] = -(a - 2 * q * np.cos(2 * t))
        assert np.allclose(sys.matrix(t), want, rtol=1e-14, atol=1e-14)
    d = load_system(DAMPED)
    assert d.space.names == ("a", "b", "c")
    a, b, c = rng.uniform(0, 3, 4), rng.uniform(-1, 1, 4), rng.uniform(0, 1, 4)
    sys = d.system(d.space.point({"a": a, "b": b, "c": c}))
    assert np.allclose(sys.period_s, 2 * np.pi)
    t = 0.7
    want = np.stack([np.stack([0 * a, 0 * a + 1], -1),
                     np.stack([-(a + b * np.cos(t)), -c], -1)], -2)  # fmt: skip
    assert np.allclose(sys.matrix(t), want)
    # t broadcast against the batch (the Taylor path samples per-point times)
    assert sys.matrix(np.full(4, t)).shape == (4, 2, 2)


def test_describe_and_ranges():
    d = load_system(DAMPED)
    c = d.space["c"]
    assert c.lower == 0 and not c.lower_open and c.upper is None
    desc = d.describe()
    assert desc["harmonics"] == 1 and desc["dimension"] == 2
    json.dumps(desc)
    m = PeriodicSystemModel.from_toml_text(
        _text().replace("range = [-10, 40]", 'range = "(0, 40]"'), "x.toml"
    )
    a = m.space["a"]
    assert a.lower == 0 and a.lower_open and a.upper == 40 and not a.upper_open


def test_units_enter_in_si():
    text = """
[system]
period = "2*pi/w"
matrix = [["0", "1"], ["-w**2", "0"]]
[parameters.w]
unit = "rad/s"
default = "60 rpm"
range = [0.1, 100]
"""
    m = PeriodicSystemModel.from_toml_text(text, "w.toml")
    w = m.space["w"]
    assert w.default == pytest.approx(2 * np.pi)
    assert w.lower == pytest.approx(0.1)
    assert float(m.period(m.space.point({}))) == pytest.approx(1.0)


BAD = {
    "unknown name": (_text(matrix='[["0", "1"], ["-foo*a", "0"]]'), "matrix[1][0]", "foo"),
    "__import__": (_text(matrix="""[["0", "1"], ["__import__('os').system('touch PWNED')", "0"]]"""),
                   "matrix[1][0]", "__import__"),
    "attribute": (_text(matrix='[["0", "1"], ["a.real", "0"]]'), "matrix[1][0]", "attribute"),
    "dunder attribute": (_text(matrix='[["().__class__", "1"], ["a", "0"]]'), "matrix[0][0]",
                         "attribute"),
    "lambda": (_text(matrix='[["0", "1"], ["(lambda: 1)()", "0"]]'), "matrix[1][0]", "call"),
    "bare lambda": (_text(matrix='[["0", "lambda x: x"], ["a", "0"]]'), "matrix[0][1]",
                    "lambda"),
    "string": (_text(matrix="""[["0", "1"], ["'abc'", "0"]]"""), "matrix[1][0]", "string"),
    "subscript": (_text(matrix='[["0", "1"], ["a[0]", "0"]]'), "matrix[1][0]", "subscript"),
    "keyword argument": (_text(matrix='[["0", "1"], ["cos(x=t)", "0"]]'), "matrix[1][0]",
                         "argument"),
    "caret": (_text(matrix='[["0", "1"], ["a^2", "0"]]'), "matrix[1][0]", "**"),
    "huge power": (_text(matrix='[["0", "1"], ["10**10**10", "0"]]'), "matrix[1][0]",
                   "exponent"),
    "syntax": (_text(matrix='[["0", "1"], ["a +", "0"]]'), "matrix[1][0]", "cannot read"),
    "wrong shape": (_text(matrix='[["0", "1"], ["a"]]'), "system.matrix", "square"),
    "not a list": (_text(matrix='"a"'), "system.matrix", "square"),
    "missing period": (_text(period='"pi"').replace('period = "pi"\n', ""), "system.period",
                       "missing"),
    "period with t": (_text(period='"pi + t"'), "system.period", "depends on t"),
    "negative period": (_text(period='"-pi"'), "system.period", "positive"),
    "period with an unknown name": (_text(period='"2*pi/w"'), "system.period", "'w'"),
    "default outside range": (_text().replace("default = 1.0", "default = 50.0"),
                              "parameters.a.default", "outside"),
    "unknown key": (_text(extra='colour = "red"'), "system.colour", "unknown key"),
    "bad parameter name": (_text() + "[parameters.t]\ndefault = 1\n", "parameters.t",
                           "cannot be used"),
    "bad range": (_text().replace("range = [-10, 40]", "range = [40, -10]"),
                  "parameters.a.range", "lo < hi"),
    "symplectic not Hamiltonian": (
        _text(matrix='[["0", "1"], ["-a", "-q"]]', extra='symplectic_form = [["0", "1"], ["-1", "0"]]'),
        "symplectic_form", "A^T J + J A",
    ),
    "symplectic not skew": (_text(extra='symplectic_form = [["1", "0"], ["0", "1"]]'),
                            "symplectic_form", "skew"),
}  # fmt: skip


def _user_texts(text: str) -> list[str]:
    """The expression texts of a system file (those the loader must never evaluate)."""
    import tomllib

    system = tomllib.loads(text).get("system", {})
    out = [system.get("period", "")]
    for key in ("matrix", "symplectic_form"):
        rows = system.get(key, [])
        out += [e for row in rows if isinstance(row, list) for e in row] if isinstance(
            rows, list) else [rows]  # fmt: skip
    return [e for e in out if isinstance(e, str) and len(e.strip()) >= 4]


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_files_name_the_key_and_evaluate_nothing(case, monkeypatch, tmp_path):
    """The message names the key; no user text reaches eval, exec, compile (other than
    ast.parse's) or SymPy's parse_expr (SymPy parses strings of its own)."""
    import sympy.parsing.sympy_parser as sympy_parser

    text, key, words = BAD[case]
    monkeypatch.chdir(tmp_path)
    texts = _user_texts(text)
    seen = []

    def guarded(name, original):
        def call(source, *args, **kwargs):
            flags = args[2] if len(args) > 2 else kwargs.get("flags", 0)
            if name == "compile" and flags & ast.PyCF_ONLY_AST:  # ast.parse: a tree only
                return original(source, *args, **kwargs)
            if isinstance(source, str | bytes):
                code = source if isinstance(source, str) else source.decode(errors="replace")
                seen.extend(t for t in texts if t in code)
            return original(source, *args, **kwargs)

        return call

    for name in ("eval", "exec", "compile"):
        monkeypatch.setattr(builtins, name, guarded(name, getattr(builtins, name)))

    monkeypatch.setattr(sympy_parser, "parse_expr", guarded("parse_expr", sympy_parser.parse_expr))
    with pytest.raises(InputError) as info:
        PeriodicSystemModel.from_toml_text(text, "bad.toml")
    message = str(info.value)
    assert key in message and words in message, message
    assert "bad.toml" in message
    assert seen == []
    assert not (tmp_path / "PWNED").exists()


def test_every_problem_is_reported_at_once():
    text = _text(matrix='[["0", "foo"], ["a.b", "0"]]', period='"t"')
    with pytest.raises(SystemFileError) as info:
        PeriodicSystemModel.from_toml_text(text, "many.toml")
    keys = info.value.keys
    assert {"system.matrix[0][1]", "system.matrix[1][0]", "system.period"} <= set(keys)
    assert "3 problems" in str(info.value)


def test_parse_expression_whitelist():
    import sympy as sp

    a = sp.Symbol("a", real=True)
    e = parse_expression("sqrt(abs(a)) + exp(-t) * tanh(2.5) - E**2 / pi", {"a": a})
    assert e.has(a)
    assert parse_expression(0.1, {}) == sp.Rational(1, 10)
    for text in ("open('x')", "a if a else 0", "a < 1", "[a]", "sin(a, a)", "1j", "True"):
        with pytest.raises(InputError, match="expr"):
            parse_expression(text, {"a": a})


# --------------------------------------------------------------------------- detection
def test_trigonometric_polynomials_are_detected_in_harmonics_of_the_period():
    assert load_system(MATHIEU).harmonics == 1  # cos 2t over the period pi: the first
    assert load_system(DAMPED).harmonics == 1
    cases = {
        ('"pi"', '[["0", "1"], ["-(a - 2*q*cos(2*t)**2)", "sin(4*t)*q"]]'): 2,
        ('"2*pi"', '[["0", "1"], ["-(a - 2*q*cos(2*t))", "0"]]'): 2,
        ('"2*pi/a"', '[["0", "1"], ["-(1 + q*cos(3*a*t))", "sin(a*t)"]]'): 3,
        ('"2*pi"', '[["0", "1"], ["-a", "0"]]'): 0,
        ('"2*pi"', '[["0", "1"], ["-(a + q*exp(cos(t)))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*abs(cos(t)))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*tan(t))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*cos(a*t))", "0"]]'): None,  # not of period 2 pi
        ('"2*pi"', '[["0", "1"], ["-(a + q*cos(t/2))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*cos(t)/(2 + sin(t)))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*sqrt(1 + cos(t)**2))", "0"]]'): None,
        ('"2*pi"', '[["0", "1"], ["-(a + q*cos(t)**64)", "0"]]'): 64,
        ('"2*pi"', '[["0", "1"], ["-(a + q*cos(t)**65)", "0"]]'): None,  # above 64
        ('"2*pi"', '[["0", "1"], ["-(a + q*((cos(t)**100)**100)**100)", "0"]]'): None,
    }
    text = "\n[parameters.a]\ndefault = 1.0\nrange = [0.5, 40]\n[parameters.q]\ndefault = 0.5\n"
    for (period, matrix), want in cases.items():
        m = PeriodicSystemModel.from_toml_text(
            f"[system]\nperiod = {period}\nmatrix = {matrix}\n{text}", "d.toml"
        )
        assert m.harmonics == want, (period, matrix, m.harmonics)


def test_declared_harmonics_give_the_same_monodromy_as_runge_kutta():
    m = load_system(MATHIEU)
    sys = m.system(m.space.point({"a": np.array([0.3, 2.5, 7.0]), "q": np.array([0.4, 1, 3])}))
    assert sys.harmonics == 1
    taylor = floquet_monodromy(sys, rtol=1e-11).matrix
    rk = floquet_monodromy(sys, rtol=1e-11, method="dopri5").matrix
    assert np.allclose(taylor, rk, rtol=1e-8, atol=1e-8)


def test_reciprocal_only_for_a_4x4_symplectic_form():
    assert not load_system(MATHIEU).reciprocal
    text = """
[system]
period = "pi"
matrix = [["0", "0", "1", "0"], ["0", "0", "0", "1"],
          ["-(a - 2*q*cos(2*t))", "-k", "0", "0"], ["-k", "-(a + 1)", "0", "0"]]
symplectic_form = [["0", "0", "1", "0"], ["0", "0", "0", "1"],
                   ["-1", "0", "0", "0"], ["0", "-1", "0", "0"]]
[parameters.a]
default = 2.0
[parameters.q]
default = 0.3
[parameters.k]
default = 0.1
"""
    m = PeriodicSystemModel.from_toml_text(text, "coupled.toml")
    assert m.reciprocal and m.harmonics == 1
    sol = solve_floquet(m.system(m.space.point({})))
    assert sol.reciprocal
    assert np.all(np.isfinite(sol.A1))


# ------------------------------------------------------------------------- Mathieu chart
@pytest.fixture(scope="module")
def mathieu_chart(tmp_path_factory):
    from gyrodyn.sweep import Axis, Chart, run_chart

    m = load_system(MATHIEU)
    x = Axis.linspace(m.space["q"], 0.0, 5.0, 60)
    y = Axis.linspace(m.space["a"], -2.0, 20.0, 200)
    chart = Chart(m, x, y, rtol=1e-10, chunk_size=4000)
    ds = run_chart(chart, tmp_path_factory.mktemp("mathieu") / "parts")
    return ds


def test_mathieu_chart_changes_verdict_exactly_at_the_characteristic_curves(mathieu_chart):
    ds = mathieu_chart
    names = ds["verdict"].attrs["flag_meanings"].split()
    assert names == [v.name for v in FloquetVerdict]
    qs, as_ = ds["x"].values, ds["y"].values
    da = as_[1] - as_[0]
    verdict = ds["verdict"].values  # (a, q)
    assert np.all(verdict >= 0)
    cls = np.where(np.isin(verdict, STABLE_CODES), 0,
                   np.where(verdict == FloquetVerdict.UNSTABLE.code, 1, 2))  # fmt: skip
    checked = changes = 0
    for j, q in enumerate(qs):
        cv = mathieu_characteristic_values(q)
        curves = np.concatenate([cv["a"][:10], cv["b"][1:10]])
        near = np.any(np.abs(as_[:, None] - curves[None, :]) <= 1.0 * da, axis=1)
        theory = mathieu_theory_unstable(as_, q).astype(int)
        wrong = (cls[:, j] != theory) & ~near
        assert not np.any(wrong), (q, as_[wrong], cls[wrong, j], theory[wrong])
        # every change between grid neighbours is bracketed by a characteristic value
        for i in np.nonzero(cls[1:, j] != cls[:-1, j])[0]:
            lo, hi = as_[i] - 1e-12, as_[i + 1] + 1e-12
            if cls[i, j] == 2 or cls[i + 1, j] == 2:  # undecided: a curve within a cell
                lo, hi = lo - da, hi + da
            assert np.any((curves >= lo) & (curves <= hi)), (q, as_[i], as_[i + 1])
            changes += 1
        checked += 1
    assert checked == 60 and changes > 300  # 9 curves in the window, two changes per tongue
    # away from q = 0 almost every point is decided
    assert np.mean(cls[:, qs > 0.5] == 2) < 0.01


@pytest.mark.parametrize("q", [0.5, 1.0, 2.5, 4.0])
def test_mathieu_verdict_flips_across_each_characteristic_value(q):
    m = load_system(MATHIEU)
    cv = mathieu_characteristic_values(q)
    delta = 1e-4
    a_pts, expect = [], []
    a0 = cv["a"][0]
    a_pts += [a0 - delta, a0 + delta]
    expect += [False, True]  # unstable below a0
    for r in range(1, 4):
        for value, inside_sign in ((cv["b"][r], +1), (cv["a"][r], -1)):
            # the tongue (b_r, a_r) is unstable
            a_pts += [value + inside_sign * delta, value - inside_sign * delta]
            expect += [False, True]
    a = np.array(a_pts)
    sol = solve_floquet(m.system(m.space.point({"a": a, "q": np.full(a.size, q)})), rtol=1e-12)
    stable = np.isin(sol.general_verdict, STABLE_CODES)
    unstable = sol.general_verdict == FloquetVerdict.UNSTABLE.code
    labels = sol.verdict_labels()
    assert list(stable) == expect, (a, labels)
    assert list(unstable) == [not e for e in expect]


# ------------------------------------------------------------------------- damped Hill
def test_damped_hill_liouville_and_asymptotic_stability():
    d = load_system(DAMPED)
    c = np.array([0.05, 0.1, 0.3])
    sys = d.system(d.space.point({"a": 2.0, "b": 0.5, "c": c}))
    res = floquet_monodromy(sys, rtol=1e-11)
    det = np.linalg.det(res.matrix)
    assert np.allclose(det, np.exp(-c * 2 * np.pi), rtol=1e-8)
    sol = solve_floquet(sys, rtol=1e-11)
    assert np.all(sol.general_verdict == FloquetVerdict.ASYMPTOTICALLY_STABLE.code)
    assert list(sol.verdict_labels()) == ["stable"] * 3
    # inside the first tongue (a near 1/4) a strong modulation still wins over the damping
    sol = solve_floquet(d.system(d.space.point({"a": 0.25, "b": 1.0, "c": 0.05})))
    assert int(sol.general_verdict) == FloquetVerdict.UNSTABLE.code


# -------------------------------------------------------------------------------- CLI
def test_cli_chart_system(tmp_path):
    from typer.testing import CliRunner

    from gyrodyn.cli.main import app

    out = tmp_path / "chart.nc"
    result = CliRunner().invoke(app, [
        "chart", "system", "--file", str(MATHIEU), "--x", "q=0:5:21", "--y", "a=-2:20:41",
        "--out", str(out), "--json",
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["model"] == "mathieu" and summary["points"] == 21 * 41
    assert summary["verdicts"]["UNSTABLE"] > 0 and summary["verdicts"]["FAILED"] == 0
    assert out.exists()


def test_cli_chart_system_bad_file(tmp_path):
    from typer.testing import CliRunner

    from gyrodyn.cli.main import app

    bad = tmp_path / "bad.toml"
    bad.write_text(_text(matrix='[["0", "1"], ["__import__(\'os\')", "0"]]'))
    result = CliRunner().invoke(app, [
        "chart", "system", "--file", str(bad), "--x", "q=0:5:3", "--y", "a=0:1:3",
        "--out", str(tmp_path / "c.nc"),
    ])  # fmt: skip
    assert result.exit_code == 2
    assert "matrix[1][0]" in result.output


def test_cli_floquet_system():
    from typer.testing import CliRunner

    from gyrodyn.cli.main import app

    args = ["floquet", "system", "--file", str(MATHIEU), "--set", "a=1.2", "--set", "q=0.5"]
    result = CliRunner().invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["model"] == "mathieu" and out["dimension"] == 2
    assert out["verdict"].startswith("unstable")  # a = 1.2 lies in the tongue (b1, a1) at q = 0.5
    assert out["period_s"] == pytest.approx(np.pi)
