"""Parameter spaces: every fact about a model's parameters, declared once.

A :class:`Parameter` holds a parameter's name (the CLI option ``--NAME``, the chart axis
``NAME=START:STOP:COUNT``, the JSON key, the voyage-file key where one applies), its quantity
kind and display unit, its default, its valid range with the physical reason, a one-line doc
and its source. A :class:`ParameterSpace` is a model's ordered set of them. Everything that
shows or checks a parameter is generated from here: the options of every command of that
model, chart axes, certification boxes, ``gyrodyn models --json``, the CLI reference and the
parameter tables of the guide; :meth:`ParameterSpace.validate` is the one place where values
are checked, with one message per parameter.

Values in the core are plain SI floats (or arrays of them); text with units is read only
here, at the boundary (:func:`gyrodyn.units.parse_quantity`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.errors import InputError
from gyrodyn.units import KINDS, QuantityKind, display_factor, parse_quantity, registry

__all__ = ["Choice", "Parameter", "ParameterSpace"]


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _shown(x: float) -> float:
    """A display value without the last bits of unit conversion (30.000000000000004 kn)."""
    return float(f"{float(x):.12g}")


@dataclass(frozen=True)
class Parameter:
    """One model parameter.

    Parameters
    ----------
    name : str
        The one name of the parameter everywhere: ``--NAME`` on the command line, the chart
        axis, the JSON key, the key in files (``circulation-period``, ``Pl``, ``2B``, ``a``).
    kind : str or QuantityKind
        A key of :data:`gyrodyn.units.KINDS` (``"angle"``, ``"speed"``, ...), or a
        :class:`~gyrodyn.units.QuantityKind` (user-defined systems).
    unit : str
        The display unit (pint spelling): defaults, ranges and chart axes are shown in it.
    default : float
        Default value in SI units (the kind's ``si_unit``).
    doc : str
        One line: what it is.
    source : str
        Where the default comes from (``"Koshlyakov 1959, sect. 4"``).
    lower, upper : float, optional
        Valid range in SI units (``None``: unbounded on that side).
    lower_open, upper_open : bool
        Whether the bound itself is excluded.
    magnitude : bool
        The range applies to ``|value|`` (a latitude north or south).
    reason : str
        The physical reason for the range, shown with every range error.
    symbol : str
        The paper's symbol (``"T"``, ``"phi"``), for long names.
    scope_lower, scope_upper : float, optional
        The span of real instruments and voyages (SI, closed; ``None``: as the range), inside
        the range: a value the model defines but no instrument or ship has (a circulation of
        1e300 s, a pendulous moment of 1e300 g cm) is refused too, before it reaches the
        numerics. Applies to ``|value|`` with ``magnitude``.
    scope_reason : str
        Why the span ends where it does, shown with every error outside it.
    """

    name: str
    kind: str | QuantityKind
    unit: str
    default: float
    doc: str
    source: str = ""
    lower: float | None = None
    upper: float | None = None
    lower_open: bool = False
    upper_open: bool = False
    magnitude: bool = False
    reason: str = ""
    symbol: str = ""
    scope_lower: float | None = None
    scope_upper: float | None = None
    scope_reason: str = ""

    def __post_init__(self) -> None:
        default = np.asarray(self.default, dtype=float)
        if not (self.within(default) and self.in_scope(default)):
            raise ValueError(f"parameter {self.name}: default {self.default} outside its range")

    # ------------------------------------------------------------------ units and display
    @property
    def quantity_kind(self) -> QuantityKind:
        return KINDS[self.kind] if isinstance(self.kind, str) else self.kind

    @property
    def option(self) -> str:
        """The command-line option: ``--NAME``."""
        return f"--{self.name}"

    @property
    def long_name(self) -> str:
        return f"{self.doc} {self.symbol}".strip() if self.symbol else self.doc

    def to_display(self, values_si: ArrayLike) -> NDArray:
        """SI values in :attr:`unit` (gram-force units for torques)."""
        si = self.quantity_kind.si_unit
        if si == self.unit:
            return np.asarray(values_si, dtype=float)
        ureg = registry()
        return ureg.Quantity(np.asarray(values_si, dtype=float), si).to(self.unit).magnitude

    def display_text(self, value_si: float) -> str:
        """``"4 min"``: a value in the display unit, as the user may type it back."""
        unit = "" if self.unit in ("", "1", "dimensionless") else f" {self.unit}"
        value = float(value_si) * display_factor(self.quantity_kind.si_unit, self.unit)
        return f"{_fmt(value)}{unit}"

    @property
    def default_text(self) -> str:
        return self.display_text(self.default)

    # ------------------------------------------------------------------------- range
    def within(self, values_si: NDArray) -> NDArray:
        """Where values are finite and inside the range (elementwise)."""
        v = np.abs(values_si) if self.magnitude else values_si
        ok = np.isfinite(values_si)
        with np.errstate(invalid="ignore"):
            if self.lower is not None:
                ok &= (v > self.lower) if self.lower_open else (v >= self.lower)
            if self.upper is not None:
                ok &= (v < self.upper) if self.upper_open else (v <= self.upper)
        return ok

    def in_scope(self, values_si: NDArray) -> NDArray:
        """Where values lie in the span of real instruments (:attr:`scope_lower`, ...)."""
        v = np.abs(values_si) if self.magnitude else np.asarray(values_si, dtype=float)
        ok = np.ones(np.shape(v), dtype=bool)
        with np.errstate(invalid="ignore"):
            if self.scope_lower is not None:
                ok &= v >= self.scope_lower
            if self.scope_upper is not None:
                ok &= v <= self.scope_upper
        return ok

    @property
    def scope_text(self) -> str:
        """The span of real instruments in display units, e.g. ``"0.1 min <= T <= 1440 min"``;
        ``""`` when the range is the whole story."""
        if self.scope_lower is None and self.scope_upper is None:
            return ""
        var = f"|{self.name}|" if self.magnitude else self.name
        # a side the span leaves open is the range's own
        lo, lo_op = (
            (self.scope_lower, "<=")
            if self.scope_lower is not None
            else (self.lower, "<" if self.lower_open else "<=")
        )
        hi, hi_op = (self.scope_upper, "<=") if self.scope_upper is not None else (
            self.upper, "<" if self.upper_open else "<=")  # fmt: skip
        text = var
        if lo is not None:
            text = f"{self.display_text(lo)} {lo_op} {text}"
        if hi is not None:
            text = f"{text} {hi_op} {self.display_text(hi)}"
        return text

    @property
    def allowed(self) -> str:
        """The range in display units, e.g. ``"0 deg < |latitude| < 90 deg"``."""
        if self.magnitude and self.upper is not None and not self.lower:
            # a symmetric range reads better signed: -90 deg < latitude < 90 deg
            op = "<" if self.upper_open else "<="
            if self.lower == 0.0 and self.lower_open:
                return f"0 < |{self.name}| {op} {self.display_text(self.upper)}"
            hi = self.display_text(self.upper)
            return f"-{hi} {op} {self.name} {op} {hi}"
        var = f"|{self.name}|" if self.magnitude else self.name
        lo = "" if self.lower is None else self.display_text(self.lower)
        hi = "" if self.upper is None else self.display_text(self.upper)
        lo_op = "<" if self.lower_open else "<="
        hi_op = "<" if self.upper_open else "<="
        if lo and hi:
            text = f"{lo} {lo_op} {var} {hi_op} {hi}"
        elif lo:
            text = f"{var} {'>' if self.lower_open else '>='} {lo}"
        elif hi:
            text = f"{var} {hi_op} {hi}"
        else:
            text = f"a finite {self.name}"
        return text

    def check(self, values_si: ArrayLike, label: str | None = None) -> NDArray:
        """The values as a float array, or :class:`InputError` naming this parameter.

        Parameters
        ----------
        values_si : array_like
            SI values (one or many points).
        label : str, optional
            How to name the parameter in the message (default: its name).
        """
        a = np.asarray(values_si, dtype=float)
        ok = self.within(a)
        if not np.all(ok):
            bad = a[~ok].ravel()
            finite = bad[np.isfinite(bad)]
            shown = finite[np.argmax(np.abs(finite))] if finite.size else bad[0]
            what = "not a finite number" if not np.isfinite(shown) else "outside its range"
            value = str(shown) if not np.isfinite(shown) else self.display_text(float(shown))
            problem = f"{value} is {what}"
            if a.size > 1:
                problem += f" ({int(np.sum(~ok))} of {a.size} values)"
            raise InputError(label or self.name, problem, self.allowed, self.reason)
        out = ~self.in_scope(a)
        if np.any(out):
            bad = a[out].ravel()
            shown = bad[np.argmax(np.abs(bad))]
            problem = f"{self.display_text(float(shown))} is beyond any real instrument or voyage"
            if a.size > 1:
                problem += f" ({int(np.sum(out))} of {a.size} values)"
            raise InputError(label or self.name, problem, self.scope_text, self.scope_reason)
        return a

    # ----------------------------------------------------------------------- parsing
    def parse(self, text: str | float, label: str | None = None) -> float:
        """Read ``text`` (a quantity with its unit, e.g. ``"4min"``) and check it: SI float."""
        value = parse_quantity(text, self.quantity_kind, label or self.name)
        return float(self.check(value, label))

    def parse_range(self, text: str, label: str | None = None) -> tuple[float, float]:
        """``"LO:HI"`` with units -> (lo, hi) in SI, both checked, ``lo <= hi``."""
        label = label or f"{self.name}-range"
        parts = text.split(":")
        if len(parts) != 2:
            raise InputError(
                label,
                f"cannot read {text!r}",
                f"LO:HI with units, e.g. {self.default_text}:{self.default_text}".replace(" ", ""),
            )
        lo, hi = (self.parse(p.strip(), label) for p in parts)
        if not lo <= hi:
            raise InputError(label, f"{text!r} is reversed", "LO <= HI")
        return lo, hi

    def describe(self) -> dict:
        """JSON description: name, unit, default, range, doc, source (display units)."""
        return {
            "name": self.name,
            "option": self.option,
            "kind": self.kind if isinstance(self.kind, str) else self.quantity_kind.si_unit,
            "unit": self.unit,
            "si_unit": self.quantity_kind.si_unit,
            "default": _shown(self.to_display(self.default)),
            "default_si": float(self.default),
            "range": {
                "lower": None if self.lower is None else _shown(self.to_display(self.lower)),
                "upper": None if self.upper is None else _shown(self.to_display(self.upper)),
                "lower_open": self.lower_open,
                "upper_open": self.upper_open,
                "magnitude": self.magnitude,
                "text": self.allowed,
                "reason": self.reason,
            },
            "scope": {
                "lower": None
                if self.scope_lower is None
                else _shown(self.to_display(self.scope_lower)),
                "upper": None
                if self.scope_upper is None
                else _shown(self.to_display(self.scope_upper)),
                "text": self.scope_text,
                "reason": self.scope_reason,
            },
            "doc": self.doc,
            "symbol": self.symbol,
            "source": self.source,
        }


@dataclass(frozen=True)
class Choice:
    """A discrete option of a model (``--form simplified|exact|full``).

    Parameters
    ----------
    name : str
        The option's name (``form`` -> ``--form``).
    values : tuple of str
    default : str
    doc : str
        One line; may name each value.
    """

    name: str
    values: tuple[str, ...]
    default: str
    doc: str

    @property
    def option(self) -> str:
        return f"--{self.name}"

    def check(self, value: str, label: str | None = None) -> str:
        if value not in self.values:
            raise InputError(label or self.name, f"got {value!r}", " | ".join(self.values))
        return value

    def describe(self) -> dict:
        return {"name": self.name, "option": self.option, "values": list(self.values),
                "default": self.default, "doc": self.doc}  # fmt: skip


@dataclass(frozen=True)
class ParameterSpace:
    """A model's parameters, in order, with their discrete options.

    Parameters
    ----------
    parameters : tuple of Parameter
    choices : tuple of Choice
    """

    parameters: tuple[Parameter, ...]
    choices: tuple[Choice, ...] = ()
    _index: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = [p.name for p in self.parameters] + [c.name for c in self.choices]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate parameter names in {names}")
        object.__setattr__(self, "_index", {p.name: p for p in self.parameters})

    def __iter__(self) -> Iterator[Parameter]:
        return iter(self.parameters)

    def __len__(self) -> int:
        return len(self.parameters)

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> Parameter:
        try:
            return self._index[name]
        except KeyError:
            raise InputError(name, "not a parameter of this model", ", ".join(self.names)) from None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._index)

    def choice(self, name: str) -> Choice:
        for c in self.choices:
            if c.name == name:
                return c
        raise KeyError(name)

    def defaults(self) -> dict[str, float]:
        """Every parameter at its default (SI)."""
        return {p.name: float(p.default) for p in self.parameters}

    def point(self, values: Mapping[str, ArrayLike] | None = None) -> dict[str, NDArray]:
        """Defaults overridden by ``values``, every value checked; arrays broadcast together.

        Raises
        ------
        InputError
            For an unknown name or a value outside its parameter's range.
        """
        values = dict(values or {})
        for name in values:
            self[name]  # unknown names raise, listing the known ones
        full = {p.name: values.get(p.name, p.default) for p in self.parameters}
        checked = {name: self[name].check(v) for name, v in full.items()}
        shape = np.broadcast_shapes(*(np.shape(v) for v in checked.values()))
        return {k: np.broadcast_to(v, shape) for k, v in checked.items()}

    def validate(self, values: Mapping[str, ArrayLike]) -> dict[str, NDArray]:
        """Check the given values (no defaults added): the one place of every range check."""
        return {name: self[name].check(v) for name, v in values.items()}

    def display(self, values: Mapping[str, float]) -> dict[str, float]:
        """SI values in their parameters' display units, by name (the JSON keys of a command's
        inputs), without the last bits of unit conversion."""
        return {name: _shown(self[name].to_display(v)) for name, v in values.items()}

    def describe(self) -> dict:
        return {
            "parameters": [p.describe() for p in self.parameters],
            "choices": [c.describe() for c in self.choices],
        }

    def markdown_table(self) -> str:
        """The parameter table of the guide (generated, never typed)."""
        rows = [
            "| parameter | meaning | unit | default | valid range | why | source |",
            "|---|---|---|---|---|---|---|",
        ]
        for p in self.parameters:
            valid, why = p.allowed, p.reason
            if p.scope_text:  # the span of real instruments narrows the range
                valid += f"; real instruments: {p.scope_text}"
                why = f"{why} {p.scope_reason}".strip()
            cells = (f"`{p.option}`", p.long_name, p.unit or "1", p.default_text, valid, why,
                     p.source)  # fmt: skip
            rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        for c in self.choices:
            rows.append(f"| `{c.option}` | {c.doc} | | {c.default} | {' / '.join(c.values)} | | |")
        return "\n".join(rows) + "\n"


def degrees(x: float) -> float:
    """Degrees in radians, for range declarations (``upper=degrees(90)``)."""
    return math.radians(x)
