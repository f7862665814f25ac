"""A user's own linear periodic system ``x' = A(t; p) x``, read from a TOML file.

The file declares the matrix A(t) and the period T as expressions in the time ``t`` and the
parameters, and every parameter with its unit, default and range. :func:`load_system` turns it
into a :class:`PeriodicSystemModel`, a :class:`~gyrodyn.stability.model.PeriodicModel` that
``gyrodyn chart system --file F.toml``, ``gyrodyn floquet system --file F.toml`` and
:class:`gyrodyn.sweep.Chart` accept like any built-in model.

File format
-----------
::

    [system]
    name = "mathieu"                   # optional (default: the file's stem)
    title = "Mathieu equation x'' + (a - 2 q cos 2t) x = 0"    # optional
    source = "McLachlan 1947"          # optional
    period = "pi"                      # T (s): an expression in the parameters (no t)
    state = ["x", "v"]                 # optional: names of the n state variables
    matrix = [["0", "1"],              # A(t): n rows of n expressions in t and the parameters
              ["-(a - 2*q*cos(2*t))", "0"]]
    symplectic_form = [["0", "1"], ["-1", "0"]]   # optional: constant J, A^T J + J A = 0

    [parameters.a]                     # one table per parameter, in the order of the file
    unit = ""                          # pint unit of default and range; "" or "1": a number
    default = 1.0                      # a number in `unit`, or a text with a unit ("2 rad/s")
    range = [-10, 40]                  # optional: closed [lo, hi]; inf / -inf: unbounded;
                                       # or interval text with open ends: "(0, inf)", "[0, 1)"
    doc = "characteristic number a"    # optional: one line
    symbol = "a"                       # optional; also `source`, `reason`, `magnitude`

Parameter names are identifiers (``[A-Za-z][A-Za-z0-9_]*``) other than the reserved ``t``,
``pi``, ``E`` and the function names. Values are SI inside: ``t`` is in seconds, T in seconds,
and each parameter enters the expressions in its SI unit (``unit = "deg"`` gives radians).
Entries may also be plain TOML numbers (``0``, ``1.5``).

Safety
------
Expression texts are never given to Python's ``eval`` (nor to ``sympy.sympify``, which calls
it): each is parsed by :func:`ast.parse` in ``"eval"`` mode and its syntax tree walked against
a whitelist (:func:`parse_expression`): numbers, the names ``t``, ``pi``, ``E`` and the
declared parameters, ``+ - * / **``, unary ``-`` and ``+``, and calls of ``sin cos tan exp log
sqrt sinh cosh tanh abs`` with one argument. Anything else (attributes, subscripts, lambdas,
strings, comparisons, other names or calls, keyword arguments) is refused with an
:class:`~gyrodyn.errors.InputError` naming the key (``system.matrix[1][0]``) and what is
allowed; numeric powers are bounded so that no expression can make SymPy compute a huge
integer. Every problem of a file is reported at once (:class:`SystemFileError`).

Detection of trigonometric polynomials
--------------------------------------
With ``t = T tau / (2 pi)`` (T symbolic, it may depend on the parameters), each entry is
rewritten in exponentials and expanded; it is a trigonometric polynomial when every
``exp(i k tau)`` has an integer k and the coefficients are free of tau. The largest ``|k|``
over all entries (at most 64) is declared as ``harmonics`` on the system, so that the Taylor
fast path takes exact Fourier coefficients (:func:`~gyrodyn.stability.solve.floquet_monodromy`);
otherwise ``harmonics`` is ``None`` and ``method="auto"`` probes, then falls back to
Runge-Kutta. (``cos 2t`` with the period pi is the first harmonic: harmonics are counted in
``2 pi t / T``.)

Ball arithmetic
---------------
When A(t) is a trigonometric polynomial, :meth:`PeriodicSystemModel.ball_entries` gives its
Fourier coefficients in python-flint ball arithmetic (for validated monodromies and their
parameter derivatives): the coefficients are found once, exactly, by SymPy
(:func:`fourier_coefficients`: the discrete Fourier transform of 2K + 1 samples, exact for a
polynomial of degree K) and evaluated on balls or Taylor series of the parameters by a walk of
their trees (:func:`ball_function`): integers exactly, rationals, pi and E as enclosures,
never through a float.
"""

from __future__ import annotations

import ast
import dataclasses
import keyword
import math
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp
from numpy.typing import NDArray

from gyrodyn.errors import InputError
from gyrodyn.parameters import Parameter, ParameterSpace
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.model import PeriodicModel
from gyrodyn.units import kind_of_unit, parse_quantity, registry

if TYPE_CHECKING:
    from gyrodyn.bounds.validated.linear import TrigEntries

__all__ = [
    "FUNCTIONS",
    "PeriodicSystemModel",
    "SystemFileError",
    "ball_function",
    "fourier_coefficients",
    "load_system",
    "parse_expression",
    "trig_harmonics",
]

#: The functions an expression may call, by their name in the file.
FUNCTIONS: dict[str, type[sp.Function]] = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "exp": sp.exp, "log": sp.log,
    "sqrt": sp.sqrt, "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh, "abs": sp.Abs,
}  # fmt: skip
_CONSTANTS = {"pi": sp.pi, "E": sp.E}
#: The time symbol of every expression (seconds).
TIME = sp.Symbol("t", real=True)
_TAU = sp.Dummy("tau", real=True)
_Z = sp.Dummy("z")
_RESERVED = {"t", *_CONSTANTS, *FUNCTIONS}
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
_INTERVAL = re.compile(r"^\s*([\[(])\s*([^,\s]+)\s*,\s*([^,\s]+)\s*([\])])\s*$")
#: Longest expression text; largest numeric exponent; largest numeric power (bits).
MAX_TEXT = 10_000
MAX_EXPONENT = 100
MAX_BITS = 4096
MAX_DIMENSION = 64
MAX_HARMONICS = 64

_SYSTEM_KEYS = ("name", "title", "source", "period", "state", "matrix", "symplectic_form")
_PARAMETER_KEYS = ("unit", "default", "range", "doc", "symbol", "source", "reason", "magnitude")


class SystemFileError(InputError):
    """A system file with one or more problems; all of them are listed.

    Parameters
    ----------
    source : str
        The file name (or the name given to :meth:`PeriodicSystemModel.from_toml_text`).
    problems : list of tuple
        ``(key, problem, allowed)`` per problem; ``key`` is the file key (``system.period``,
        ``system.matrix[1][0]``, ``parameters.a.default``).

    Attributes
    ----------
    problems : list of tuple
    keys : list of str
        The keys of the problems, in file order.
    """

    def __init__(self, source: str, problems: list[tuple[str, str, str]]) -> None:
        self.source = source
        self.problems = list(problems)
        self.keys = [p[0] for p in self.problems]
        if len(self.problems) == 1:
            key, problem, allowed = self.problems[0]
            super().__init__(f"{source}: {key}", problem, allowed)
        else:
            listed = " | ".join(f"{k}: {p} (allowed: {a})" for k, p, a in self.problems)
            super().__init__(
                source, f"{len(self.problems)} problems in the system file: {listed}",
                "as listed with each problem",
            )  # fmt: skip

    def __str__(self) -> str:
        if len(self.problems) == 1:
            return super().__str__()
        lines = [f"{self.source}: {len(self.problems)} problems in the system file:"]
        lines += [f"  - {k}: {p}; allowed: {a}" for k, p, a in self.problems]
        return "\n".join(lines)

    def __reduce__(self):
        return (type(self), (self.source, self.problems))


class _Problems:
    def __init__(self) -> None:
        self.items: list[tuple[str, str, str]] = []

    def add(self, key: str, problem: str, allowed: str) -> None:
        self.items.append((key, problem, allowed))


# ------------------------------------------------------------------------------ expressions
class _RefusedError(Exception):
    """An expression outside the whitelist (internal; becomes an InputError with its key)."""


def _allowed_text(names) -> str:
    names = ", ".join(names) or "none declared"
    return (
        "numbers; + - * / ** and unary -; the names t, pi, E and the parameters "
        f"({names}); calls of {' '.join(FUNCTIONS)} with one argument"
    )


def parse_expression(text: str | int | float, names: Mapping[str, sp.Symbol], key: str = "expr"):
    """A SymPy expression from ``text``, read through a whitelist of syntax (never ``eval``).

    Parameters
    ----------
    text : str or number
        The expression as written in the file (``"-(a - 2*q*cos(2*t))"``), or a number.
    names : mapping
        The names allowed besides ``t``, ``pi`` and ``E``: parameter name -> its symbol.
    key : str
        The file key, for the message.

    Returns
    -------
    sympy.Expr

    Raises
    ------
    InputError
        Naming ``key``, for any syntax outside the whitelist (see the module docstring).
    """
    allowed = _allowed_text(names)
    if isinstance(text, bool) or not isinstance(text, str | int | float):
        raise InputError(key, f"got {text!r}, not an expression", f"a text or a number; {allowed}")
    if isinstance(text, int | float):
        if not math.isfinite(text):
            raise InputError(key, f"{text!r} is not finite", "a finite number")
        return sp.Integer(text) if isinstance(text, int) else sp.Rational(repr(text))
    if len(text) > MAX_TEXT:
        raise InputError(key, f"a text of {len(text)} characters", f"at most {MAX_TEXT}")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise InputError(key, f"cannot read {text!r} ({exc.msg})", allowed) from None
    except (RecursionError, MemoryError, ValueError):
        raise InputError(key, f"cannot read {text!r} (nested too deeply)", allowed) from None
    try:
        return _build(tree.body, names)
    except _RefusedError as exc:
        raise InputError(key, f"{exc} in {text!r}", allowed) from None
    except RecursionError:
        raise InputError(key, f"{text!r} is nested too deeply", allowed) from None


_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


def _build(node: ast.AST, names: Mapping[str, sp.Symbol]):
    """The whitelist walk of :func:`parse_expression`."""
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool) or not isinstance(value, int | float):
            what = "a string" if isinstance(value, str | bytes) else f"the constant {value!r}"
            raise _RefusedError(f"{what} is not allowed")
        if isinstance(value, float):
            if not math.isfinite(value):
                raise _RefusedError(f"the number {value!r} is not finite")
            return sp.Rational(repr(value))
        return sp.Integer(value)
    if isinstance(node, ast.Name):
        if node.id == "t":
            return TIME
        if node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if node.id in names:
            return names[node.id]
        raise _RefusedError(f"unknown name {node.id!r}")
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        operand = _build(node.operand, names)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left, right = _build(node.left, names), _build(node.right, names)
        if isinstance(node.op, ast.Add):
            return left + right
        if isinstance(node.op, ast.Sub):
            return left - right
        if isinstance(node.op, ast.Mult):
            return left * right
        if isinstance(node.op, ast.Div):
            if right == 0:
                raise _RefusedError("a division by zero")
            return left / right
        return _power(left, right)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.BitXor):
        raise _RefusedError("the operator ^ (write powers as **)")
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            what = node.func.id if isinstance(node.func, ast.Name) else ast.dump(node.func)[:40]
            raise _RefusedError(f"a call of {what!r}, not one of the allowed functions")
        if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            raise _RefusedError(f"{node.func.id} needs exactly one argument (no keywords)")
        return FUNCTIONS[node.func.id](_build(node.args[0], names))
    if isinstance(node, ast.Attribute):
        raise _RefusedError(f"attribute access .{node.attr} is not allowed")
    what = {
        ast.Lambda: "a lambda", ast.Subscript: "a subscript", ast.Compare: "a comparison",
        ast.BoolOp: "a boolean operation", ast.IfExp: "a conditional expression",
        ast.JoinedStr: "a string", ast.List: "a list", ast.Tuple: "a tuple",
        ast.Dict: "a dict", ast.Set: "a set",
    }.get(type(node), f"the syntax {type(node).__name__}")  # fmt: skip
    raise _RefusedError(f"{what} is not allowed")


def _power(base, exponent):
    """``base ** exponent`` with bounded numeric powers (SymPy would evaluate them exactly)."""
    if exponent.is_number:
        value = complex(exponent.evalf())
        if abs(value) > MAX_EXPONENT:
            raise _RefusedError(f"the exponent {exponent} (at most {MAX_EXPONENT} in magnitude)")
        if base.is_Rational:
            bits = max(abs(base.p).bit_length(), abs(base.q).bit_length())
            if bits * abs(value) > MAX_BITS:
                raise _RefusedError(f"a number too large ({base} ** {exponent})")
    if base == 0 and exponent.is_number and (exponent.is_negative or exponent == 0):
        raise _RefusedError("0 to a non-positive power")
    return base**exponent


def trig_harmonics(entries, period, max_harmonics: int = MAX_HARMONICS) -> int | None:
    """Largest harmonic of entries that are trigonometric polynomials in ``2 pi t / T``.

    Parameters
    ----------
    entries : iterable of sympy.Expr
        Expressions in :data:`TIME` and the parameters.
    period : sympy.Expr
        T, possibly depending on the parameters.
    max_harmonics : int
        Give up (``None``) above this.

    Returns
    -------
    int or None
        K >= 0 such that every entry is ``sum_{|k| <= K} c_k exp(2 pi i k t / T)`` with
        coefficients free of t, or ``None`` if some entry is not of that form.
    """
    top = 0
    for e in entries:
        if not e.has(TIME):
            continue
        k = _entry_harmonics(e.subs(TIME, period * _TAU / (2 * sp.pi)), max_harmonics)
        if k is None or k > max_harmonics:
            return None
        top = max(top, k)
    return top


def _entry_harmonics(e, max_harmonics: int) -> int | None:
    if not e.has(_TAU):
        return 0
    for p in e.atoms(sp.Pow):  # cos(t)**65 has harmonic 65: refuse before expanding it
        if p.base.has(_TAU) and p.exp.is_Integer and abs(int(p.exp)) > max_harmonics:
            return None
    try:
        e = sp.expand(e.rewrite(sp.exp))
    except Exception:  # SymPy may fail on exotic forms: not detected then
        return None
    bad = False

    def to_z(x):
        nonlocal bad
        arg = sp.expand(x.args[0])
        c = arg.coeff(_TAU)
        rest = sp.expand(arg - c * _TAU)
        k = sp.simplify(c / sp.I)
        if rest.has(_TAU) or not k.is_Integer:
            bad = True
            return x
        return sp.exp(rest) * _Z ** int(k)

    e = e.replace(lambda x: isinstance(x, sp.exp) and x.has(_TAU), to_z)
    if bad or e.has(_TAU):
        return None
    top = 0
    for term in sp.Add.make_args(sp.expand(e)):
        coeff, power = term.as_coeff_exponent(_Z)
        if coeff.has(_Z) or not power.is_Integer:
            return None
        top = max(top, abs(int(power)))
    return top


# ------------------------------------------------------------------------ ball arithmetic
def fourier_coefficients(entry, period, harmonics: int) -> tuple[object, list, list]:
    """Exact Fourier coefficients of a trigonometric polynomial in ``tau = 2 pi t / T``.

    ``entry = c0 + sum_{k=1}^{K} (a_k cos(k tau) + b_k sin(k tau))``; with the N = 2K + 1
    samples ``f_j`` at ``t_j = j T / N`` (``tau_j = 2 pi j / N``) the discrete orthogonality of
    cos and sin (``k + m <= 2K < N``: no aliasing) gives, exactly,

        c0 = (1/N) sum_j f_j,   a_k = (2/N) sum_j f_j cos(k tau_j),
        b_k = (2/N) sum_j f_j sin(k tau_j).

    Parameters
    ----------
    entry : sympy.Expr
        In :data:`TIME` and the parameters, a trigonometric polynomial of degree at most
        ``harmonics`` in ``2 pi t / T`` (as :func:`trig_harmonics` detects).
    period : sympy.Expr
        T (s), in the parameters.
    harmonics : int
        K >= 0.

    Returns
    -------
    c0 : sympy.Expr
    a, b : list of sympy.Expr
        ``a_k``, ``b_k`` for k = 1..K (expanded; zeros are exact ``0``).
    """
    K = int(harmonics)
    if not entry.has(TIME):
        return entry, [sp.Integer(0)] * K, [sp.Integer(0)] * K
    N = 2 * K + 1
    samples = [entry.subs(TIME, period * sp.Rational(j, N)) for j in range(N)]
    c0 = sp.expand(sp.Add(*samples) / N)
    a, b = [], []
    for k in range(1, K + 1):
        angles = [2 * sp.pi * sp.Rational(j * k, N) for j in range(N)]
        cos_sum = sp.Add(*[f * sp.cos(x) for f, x in zip(samples, angles, strict=True)])
        sin_sum = sp.Add(*[f * sp.sin(x) for f, x in zip(samples, angles, strict=True)])
        a.append(sp.expand(sp.Rational(2, N) * cos_sum))
        b.append(sp.expand(sp.Rational(2, N) * sin_sum))
    return c0, a, b


def _abs_ball(x):
    from flint import arb

    if isinstance(x, arb):
        return abs(x)
    c = x.coeffs()
    value = c[0] if c else arb(0)
    if value > 0:
        return x
    if value < 0:
        return -x
    raise InputError(
        "system.matrix", "abs() of a parameter expression whose ball contains 0: not "
        "differentiable there", "expressions differentiable at the parameter point",
    )  # fmt: skip


def _sinh_ball(x):
    if hasattr(x, "sinh"):
        return x.sinh()
    e = x.exp()
    return (e - 1 / e) / 2


def _cosh_ball(x):
    if hasattr(x, "cosh"):
        return x.cosh()
    e = x.exp()
    return (e + 1 / e) / 2


def _tanh_ball(x):
    if hasattr(x, "tanh"):
        return x.tanh()
    e = (2 * x).exp()
    return (e - 1) / (e + 1)


#: The functions of :data:`FUNCTIONS` on python-flint balls and Taylor series (sqrt is a power).
_BALL_FUNCTIONS = {
    sp.sin: lambda x: x.sin(), sp.cos: lambda x: x.cos(), sp.tan: lambda x: x.tan(),
    sp.exp: lambda x: x.exp(), sp.log: lambda x: x.log(), sp.sinh: _sinh_ball,
    sp.cosh: _cosh_ball, sp.tanh: _tanh_ball, sp.Abs: _abs_ball,
}  # fmt: skip


def ball_function(expr, symbols):
    """``expr`` as a function of balls: ``f(values)`` with one ``arb`` or ``arb_series`` per
    symbol, every operation in ball arithmetic (python-flint).

    Integers are exact, rationals ``p / q`` the ball of the quotient, ``pi`` and ``E`` their
    enclosures at the working precision: no constant passes through a float, so the result
    encloses the expression's value at every point of the balls.

    Parameters
    ----------
    expr : sympy.Expr
        Numbers, the symbols, ``+ * **``, pi, E and the functions of :data:`FUNCTIONS`.
    symbols : sequence of sympy.Symbol
        The order of the values.

    Returns
    -------
    callable
        ``f(values) -> arb or arb_series``.

    Raises
    ------
    InputError
        For a node outside that set (SymPy's infinities, a symbol not listed).
    """
    index = {s: i for i, s in enumerate(symbols)}
    return _compile(expr, index)


def _compile(e, index):
    from flint import arb

    if e.is_Symbol:
        if e not in index:
            raise InputError("system", f"the symbol {e} has no value", "the parameters")
        i = index[e]
        return lambda v: v[i]
    if e.is_Integer:
        n = int(e)
        return lambda v: arb(n)
    if e.is_Rational:
        p, q = int(e.p), int(e.q)
        return lambda v: arb(p) / q
    if e.is_Float:  # SymPy's binary floats are exact rationals
        r = sp.Rational(e)
        p, q = int(r.p), int(r.q)
        return lambda v: arb(p) / q
    if e is sp.pi:
        return lambda v: arb.pi()
    if e is sp.E:
        return lambda v: arb.const_e()
    if e.is_Add or e.is_Mul:
        parts = [_compile(a, index) for a in e.args]
        add = e.is_Add

        def combine(v):
            out = parts[0](v)
            for f in parts[1:]:
                out = out + f(v) if add else out * f(v)
            return out

        return combine
    if e.is_Pow:
        base, exponent = e.args
        fb = _compile(base, index)
        if exponent.is_Integer:
            n = int(exponent)
            return lambda v: fb(v) ** n
        if exponent == sp.Rational(1, 2):
            return lambda v: fb(v).sqrt()
        fe = _compile(exponent, index)
        return lambda v: fb(v) ** fe(v)
    if isinstance(e, sp.Function) and type(e) in _BALL_FUNCTIONS and len(e.args) == 1:
        fn, fa = _BALL_FUNCTIONS[type(e)], _compile(e.args[0], index)
        return lambda v: fn(fa(v))
    raise InputError(
        "system.matrix", f"{e} cannot be evaluated in ball arithmetic",
        "finite expressions of the allowed functions",
    )  # fmt: skip


@dataclass(frozen=True)
class _BallFourier:
    """The Fourier coefficients of A(t) and the period as functions of balls."""

    constant: list  # n*n functions, row-major
    cos: list  # K lists of n*n functions
    sin: list
    period: object


# --------------------------------------------------------------------------------- model
@dataclass(frozen=True)
class _Compiled:
    """The numeric functions of a model (one lambdify per model)."""

    entries: object  # (t, *params) -> list of n*n values
    period: object  # (*params) -> T


class PeriodicSystemModel(PeriodicModel):
    """A linear periodic system declared in a TOML file (see the module docstring).

    Build it with :func:`load_system`, :meth:`from_toml_text` or :meth:`from_dict`.

    Attributes
    ----------
    matrix_expr : sympy.Matrix
        A(t) in :data:`TIME` and the parameter symbols (SI).
    period_expr : sympy.Expr
        T in the parameters (s).
    harmonics : int or None
        The detected number of harmonics of A(t) in ``2 pi t / T`` (``None``: not a
        trigonometric polynomial, or above 64).
    symplectic_form : ndarray or None
        The declared constant J (checked: skew, invertible, ``A^T J + J A = 0``).
    state : tuple of str
        Names of the state variables.
    """

    def __init__(self, *, name, title, source, space, matrix_expr, period_expr, symbols,
                 state, symplectic_form, texts) -> None:  # fmt: skip
        self.name = name
        self.title = title
        self.source = source
        self.space = space
        self.matrix_expr = matrix_expr
        self.period_expr = period_expr
        self.symbols = symbols
        self.state = tuple(state)
        self.symplectic_form = symplectic_form
        self.texts = texts
        self.dimension = matrix_expr.shape[0]
        self.reciprocal = symplectic_form is not None and self.dimension == 4
        self.reference = None
        self.harmonics = trig_harmonics(list(matrix_expr), period_expr)
        args = [TIME, *symbols.values()]
        with np.errstate(all="ignore"):
            entries = sp.lambdify(args, list(matrix_expr), modules="numpy", dummify=True)
            period = sp.lambdify(list(symbols.values()), period_expr, modules="numpy",
                                 dummify=True)  # fmt: skip
        self._compiled = _Compiled(entries, period)
        self._balls: _BallFourier | None = None  # built on the first ball_entries call

    # -------------------------------------------------------------------------- readers
    @classmethod
    def from_toml_text(cls, text: str, name: str = "<string>") -> PeriodicSystemModel:
        """The model of a system file's text; ``name`` labels the messages (and is the
        model's name when the file gives none)."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise SystemFileError(
                name, [("toml", f"not valid TOML ({exc})", "a TOML file")]
            ) from None
        return cls.from_dict(data, name)

    @classmethod
    def from_dict(cls, data: Mapping, name: str = "<dict>") -> PeriodicSystemModel:
        """The model of a system file already read into a dict (same keys as the file).

        Raises
        ------
        SystemFileError
            Listing every problem found, each with its key.
        """
        problems = _Problems()
        model = _read(data, name, problems)
        if problems.items:
            raise SystemFileError(name, problems.items)
        return model

    # ------------------------------------------------------------------------ contract
    def _args(self, params: Mapping[str, NDArray]) -> list[NDArray]:
        return [np.asarray(params[p], dtype=float) for p in self.space.names]

    def period(self, params: Mapping[str, NDArray]) -> NDArray:
        """T (s) at the given points, checked finite and positive (``InputError`` naming
        ``period``)."""
        args = self._args(params)
        shape = np.broadcast_shapes(*(a.shape for a in args)) if args else ()
        with np.errstate(all="ignore"):
            T = np.broadcast_to(np.asarray(self._compiled.period(*args), dtype=float), shape)
        ok = np.isfinite(T) & (T > 0)
        if not np.all(ok):
            bad = float(T[~ok].ravel()[0])
            raise InputError(
                "period", f"T = {self.texts['period']} is {bad:g} at some parameter points",
                "a finite positive period", "Restrict the parameters' ranges",
            )  # fmt: skip
        return np.array(T)

    def check(self, params: Mapping[str, NDArray], **choices: str) -> None:
        """The period must be finite and positive at every point."""
        self.period(params)

    def system(self, params: Mapping[str, NDArray], **choices: str) -> LinearPeriodicSystem:
        """The batched ``x' = A(t) x`` at parameter points (SI arrays of one shape)."""
        if choices:
            raise InputError(next(iter(choices)), "not an option of this model", "none")
        args = self._args(params)
        batch = np.broadcast_shapes(*(a.shape for a in args)) if args else ()
        T = self.period(params)
        n = self.dimension
        f = self._compiled.entries

        def matrix(t):
            t = np.asarray(t, dtype=float)
            shape = np.broadcast_shapes(t.shape, batch)
            out = np.empty((*shape, n, n))
            with np.errstate(all="ignore"):
                values = f(t, *args)
            for k, v in enumerate(values):
                out[..., k // n, k % n] = v
            return out

        return LinearPeriodicSystem(
            matrix, T, n, symplectic_form=self.symplectic_form, name=self.title,
            harmonics=self.harmonics, reciprocal=self.reciprocal,
        )  # fmt: skip

    def ball_entries(self, params: Mapping[str, object], **choices: str) -> TrigEntries:
        """A(t) of one point as a trigonometric polynomial in ball arithmetic (contract
        item 8 of :class:`~gyrodyn.stability.model.PeriodicModel`).

        ``A(t) = A0 + sum_k (C_k cos(k w t) + S_k sin(k w t))`` with ``w = 2 pi / T``: the
        exact Fourier coefficients of :func:`fourier_coefficients` (found once) evaluated by
        :func:`ball_function`; T may depend on the parameters.

        Parameters
        ----------
        params : mapping name -> arb or arb_series (floats are taken as exact balls)
            Every parameter, SI.

        Returns
        -------
        TrigEntries

        Raises
        ------
        InputError
            If A(t) is not a trigonometric polynomial in t (``harmonics`` is ``None``), or for
            a choice (a system file has none).
        """
        if choices:
            raise InputError(next(iter(choices)), "not an option of this model", "none")
        if self.harmonics is None:
            raise InputError(
                "system.matrix",
                "certified boundary points and verdicts need A(t) as a trigonometric "
                "polynomial in t; this system's A(t) is none (no finite sum of harmonics of "
                f"2 pi t / T, up to {MAX_HARMONICS}, was detected)",
                "entries that are sums of c_k cos(2 pi k t / T) and s_k sin(2 pi k t / T) "
                "with coefficients free of t",
                "Leave out --certify",
            )
        from flint import arb

        from gyrodyn.bounds.validated.linear import TrigEntries

        if self._balls is None:
            self._balls = self._ball_fourier()
        f, n = self._balls, self.dimension
        values = [_as_ball(params[name]) for name in self.space.names]

        def rows(fs):
            return [[fs[i * n + j](values) for j in range(n)] for i in range(n)]

        omega = 2 * arb.pi() / f.period(values)
        return TrigEntries(rows(f.constant), [rows(c) for c in f.cos],
                           [rows(c) for c in f.sin], omega)  # fmt: skip

    def _ball_fourier(self) -> _BallFourier:
        symbols = [self.symbols[name] for name in self.space.names]
        K = self.harmonics
        const, cos, sin = [], [[] for _ in range(K)], [[] for _ in range(K)]
        for e in self.matrix_expr:  # row-major
            c0, a, b = fourier_coefficients(e, self.period_expr, K)
            const.append(ball_function(c0, symbols))
            for k in range(K):
                cos[k].append(ball_function(a[k], symbols))
                sin[k].append(ball_function(b[k], symbols))
        return _BallFourier(const, cos, sin, ball_function(self.period_expr, symbols))

    def describe(self) -> dict:
        """JSON: the base description plus the expressions, the state and the harmonics."""
        return {
            **super().describe(),
            "dimension": self.dimension,
            "state": list(self.state),
            "period": self.texts["period"],
            "matrix": self.texts["matrix"],
            "harmonics": self.harmonics,
            "symplectic_form": None
            if self.symplectic_form is None
            else self.symplectic_form.tolist(),
        }


def _as_ball(x):
    """A ball or series as given; a number (or a one-point array) as its exact ball."""
    from flint import arb, arb_series

    if isinstance(x, arb | arb_series):
        return x
    flat = np.ravel(np.asarray(x, dtype=float))
    if flat.size != 1:
        raise InputError("params", f"an array of {flat.size} values", "one parameter point")
    return arb(float(flat[0]))


def load_system(path: str | Path) -> PeriodicSystemModel:
    """The model of a system file (TOML, see the module docstring).

    Raises
    ------
    InputError
        If the file cannot be read; :class:`SystemFileError` listing every problem in it.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(str(path), f"cannot read the file ({exc})", "a UTF-8 TOML file") from None
    return PeriodicSystemModel.from_toml_text(text, str(path))


# ------------------------------------------------------------------------------- reading
def _read(data: Mapping, source: str, problems: _Problems) -> PeriodicSystemModel | None:
    for key in data:
        if key not in ("system", "parameters"):
            problems.add(key, "unknown table", "the tables [system] and [parameters.NAME]")
    system = data.get("system")
    if not isinstance(system, dict):
        problems.add("system", "missing" if system is None else "not a table",
                     "a [system] table with period and matrix")  # fmt: skip
        system = {}
    for key in system:
        if key not in _SYSTEM_KEYS:
            problems.add(f"system.{key}", "unknown key", "keys " + ", ".join(_SYSTEM_KEYS))
    tables = data.get("parameters", {})
    if not isinstance(tables, dict):
        problems.add("parameters", "not a table", "tables [parameters.NAME]")
        tables = {}
    parameters, symbols = [], {}
    for pname, table in tables.items():
        p = _parameter(pname, table, problems)
        symbols[pname] = sp.Symbol(pname, real=True)
        if p is not None:
            parameters.append(p)
    texts = {}
    # the period
    period = None
    if "period" not in system:
        problems.add("system.period", "missing", 'an expression in the parameters, e.g. "pi"')
    else:
        texts["period"] = str(system["period"])
        period = _expression(system["period"], symbols, "system.period", problems)
        if period is not None and period.has(TIME):
            problems.add("system.period", "depends on t", "an expression in the parameters")
            period = None
    # the matrix
    rows = system.get("matrix")
    matrix = None
    if rows is None:
        problems.add("system.matrix", "missing", "n rows of n expressions")
    else:
        texts["matrix"] = rows
        matrix = _matrix(rows, symbols, "system.matrix", problems)
    n = matrix.shape[0] if matrix is not None else None
    state = system.get("state")
    if state is None:
        state = [f"x{k + 1}" for k in range(n or 0)]
    elif not (isinstance(state, list) and all(isinstance(s, str) for s in state)) or (
        n is not None and len(state) != n
    ):
        problems.add("system.state", f"got {state!r}", f"a list of {n or 'n'} names")
    J = None
    if "symplectic_form" in system and matrix is not None:
        J = _symplectic(system["symplectic_form"], matrix, symbols, problems)
    # texts
    name = system.get("name", Path(source).stem if source[:1] != "<" else "system")
    title = system.get("title", f"periodic system {name}")
    src = system.get("source", source)
    for key, value in (("name", name), ("title", title), ("source", src)):
        if not isinstance(value, str):
            problems.add(f"system.{key}", f"got {value!r}", "a text")
    if problems.items or period is None or matrix is None:
        return None
    at = {symbols[p.name]: sp.Float(p.default) for p in parameters}
    try:  # at the defaults, before anything is compiled
        T0 = complex(period.subs(at).evalf())
    except (TypeError, ValueError):  # zoo, nan: no number
        T0 = complex(math.nan)
    if not (T0.imag == 0 and math.isfinite(T0.real) and T0.real > 0):
        problems.add("system.period", f"T = {texts['period']} is {T0.real:g} at the defaults",
                     "a finite positive period")  # fmt: skip
        return None
    model = PeriodicSystemModel(
        name=name, title=title, source=src, space=ParameterSpace(tuple(parameters)),
        matrix_expr=matrix, period_expr=period, symbols=symbols, state=state,
        symplectic_form=J, texts=texts,
    )  # fmt: skip
    return model


def _expression(text, symbols, key: str, problems: _Problems):
    try:
        return parse_expression(text, symbols, key)
    except InputError as exc:
        problems.add(key, exc.problem, exc.allowed)
        return None


def _matrix(rows, symbols, key: str, problems: _Problems, *, constant: bool = False):
    shape_ok = (
        isinstance(rows, list) and 1 <= len(rows) <= MAX_DIMENSION
        and all(isinstance(r, list) and len(r) == len(rows) for r in rows)
    )  # fmt: skip
    if not shape_ok:
        shape = (
            [len(r) if isinstance(r, list) else "?" for r in rows]
            if isinstance(rows, list) else type(rows).__name__
        )  # fmt: skip
        problems.add(key, f"not a square matrix (row lengths {shape})",
                     f"a list of n rows of n entries, 1 <= n <= {MAX_DIMENSION}")  # fmt: skip
        return None
    n = len(rows)
    out, ok = [], True
    for i, row in enumerate(rows):
        for j, text in enumerate(row):
            e = _expression(text, symbols, f"{key}[{i}][{j}]", problems)
            if e is not None and constant and e.free_symbols:
                problems.add(f"{key}[{i}][{j}]", f"{text!r} is not constant",
                             "numbers and pi, E (no t, no parameters)")  # fmt: skip
                e = None
            ok &= e is not None
            out.append(e)
    return sp.Matrix(n, n, out) if ok else None


def _symplectic(rows, A, symbols, problems: _Problems) -> NDArray | None:
    key = "system.symplectic_form"
    J = _matrix(rows, symbols, key, problems, constant=True)
    if J is None:
        return None
    if J.shape != A.shape:
        problems.add(key, f"shape {J.shape}", f"the matrix's shape {A.shape}")
        return None
    if J.T != -J:
        problems.add(key, "not skew-symmetric", "a constant J with J^T = -J, det J != 0")
        return None
    if J.det() == 0:
        problems.add(key, "singular", "a constant J with J^T = -J, det J != 0")
        return None
    residual = A.T * J + J * A
    for (i, j), r in np.ndenumerate(np.array(residual, dtype=object)):
        if sp.simplify(r) != 0:
            problems.add(key, f"A^T J + J A = {sp.simplify(r)} != 0 at entry [{i}][{j}]",
                         "a J for which the system is Hamiltonian (A^T J + J A = 0)")  # fmt: skip
            return None
    return np.array(J.evalf(), dtype=float)


def _number(value, unit: str, kind, key: str, problems: _Problems) -> float | None:
    """A number in ``unit`` (or a text with its own unit) -> SI."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        problems.add(key, f"got {value!r}", f"a number in {unit or 'pure numbers'} or a quantity")
        return None
    try:
        if isinstance(value, str):
            return parse_quantity(value, kind, key)
        if kind.si_unit == "dimensionless" or not math.isfinite(value):
            return float(value)
        return float(registry().Quantity(float(value), unit).to(kind.si_unit).magnitude)
    except InputError as exc:
        problems.add(key, exc.problem, exc.allowed)
        return None


def _bound(value, unit, kind, key, problems) -> float | None:
    """One end of a range in ``unit`` -> SI; +-inf: unbounded (returned as inf)."""
    if isinstance(value, int | float) and not isinstance(value, bool) and math.isinf(value):
        return float(value)
    return _number(value, unit, kind, key, problems)


def _parameter(name: str, table, problems: _Problems) -> Parameter | None:
    key = f"parameters.{name}"
    if not _NAME.match(name) or keyword.iskeyword(name) or name in _RESERVED:
        problems.add(key, f"the name {name!r} cannot be used",
                     "an identifier [A-Za-z][A-Za-z0-9_]* other than t, pi, E and the "
                     "function names")  # fmt: skip
        return None
    if not isinstance(table, dict):
        problems.add(key, "not a table", f"a [{key}] table with unit, default, range, doc")
        return None
    for k in table:
        if k not in _PARAMETER_KEYS:
            problems.add(f"{key}.{k}", "unknown key", "keys " + ", ".join(_PARAMETER_KEYS))
    unit = table.get("unit", "")
    if not isinstance(unit, str):
        problems.add(f"{key}.unit", f"got {unit!r}", 'a pint unit text, "" for a number')
        return None
    try:
        kind = kind_of_unit(unit)
    except InputError as exc:
        problems.add(f"{key}.unit", exc.problem, exc.allowed)
        return None
    if "default" not in table:
        problems.add(f"{key}.default", "missing", f"a number in {unit or 'pure numbers'}")
        return None
    default = _number(table["default"], unit, kind, f"{key}.default", problems)
    lower = upper = None
    lower_open = upper_open = False
    if "range" in table:
        rng, rkey = table["range"], f"{key}.range"
        ends = None
        if isinstance(rng, list) and len(rng) == 2:
            ends = rng
        elif isinstance(rng, str) and (m := _INTERVAL.match(rng)):
            lower_open, upper_open = m.group(1) == "(", m.group(4) == ")"
            ends = []
            for text in (m.group(2), m.group(3)):
                try:
                    ends.append(float(text))
                except ValueError:
                    ends.append(text)  # a quantity with its unit, read below
        else:
            problems.add(rkey, f"got {rng!r}",
                         "[lo, hi] (closed; inf for unbounded) or an interval text such as "
                         "\"(0, inf)\" or \"[0, 1)\"")  # fmt: skip
        if ends is not None:
            lo = _bound(ends[0], unit, kind, rkey, problems)
            hi = _bound(ends[1], unit, kind, rkey, problems)
            if lo is not None and hi is not None:
                if not lo < hi:
                    problems.add(rkey, f"got {rng!r}", "lo < hi")
                    return None
                lower = None if math.isinf(lo) else lo
                upper = None if math.isinf(hi) else hi
    texts = {}
    for k in ("doc", "symbol", "source", "reason"):
        v = table.get(k, name if k == "doc" else "")
        if not isinstance(v, str):
            problems.add(f"{key}.{k}", f"got {v!r}", "a text")
            v = ""
        texts[k] = v
    magnitude = table.get("magnitude", False)
    if not isinstance(magnitude, bool):
        problems.add(f"{key}.magnitude", f"got {magnitude!r}", "true or false")
        magnitude = False
    if default is None:
        return None
    fields = (texts["doc"], texts["source"], lower, upper, lower_open, upper_open, magnitude,
              texts["reason"], texts["symbol"])  # fmt: skip
    try:
        return Parameter(name, kind, unit, default, *fields)
    except ValueError:  # the default outside the range: the range's own text says why
        probe = object.__new__(Parameter)  # without __post_init__'s check, for its texts
        values = (name, kind, unit, default, *fields)
        for i, f in enumerate(dataclasses.fields(Parameter)):  # later fields: their defaults
            object.__setattr__(probe, f.name, values[i] if i < len(values) else f.default)
        shown = probe.display_text(default) if math.isfinite(default) else repr(default)
        problems.add(f"{key}.default", f"{shown} is outside the range", probe.allowed)
        return None
