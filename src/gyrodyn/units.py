"""Physical quantities at the input boundary (pint); the numerical core sees plain SI floats.

Gyro-instrument literature of the 1950s writes torques in gram-force centimetres ("g cm")
and angular momenta in "g cm s". Where a quantity is expected to be a torque or an angular
momentum and the user's unit has the dimension of that quantity divided by an acceleration
(i.e. "g" was meant as gram-force), the value is multiplied by standard gravity. This is the
convention of the papers and it is stated in every error and docstring that uses it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

from gyrodyn.errors import InputError

if TYPE_CHECKING:  # pint loads on the first quantity read: `gyrodyn --help` stays fast
    import pint

__all__ = [
    "DISPLAY_FACTORS",
    "KINDS",
    "QuantityKind",
    "display_factor",
    "kind_of_unit",
    "parse_quantity",
    "registry",
]


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The package's single unit registry."""
    import pint

    return pint.UnitRegistry()


@dataclass(frozen=True)
class QuantityKind:
    """An expected kind of quantity: its SI unit and an example spelling for error messages."""

    si_unit: str
    example: str
    gravitational: bool = False  # accept "g" meaning gram-force
    needs_angle: bool = False  # the unit must contain an angle ("1 Hz" is not a turn rate)


KINDS: dict[str, QuantityKind] = {
    "angle": QuantityKind("radian", "80deg"),
    "speed": QuantityKind("meter / second", "30kn or 15.4m/s"),
    "time": QuantityKind("second", "4min or 240s"),
    "torque": QuantityKind("newton * meter", "4550gf*cm or 0.446N*m", gravitational=True),
    "angular_momentum": QuantityKind(
        "newton * meter * second", "21e4gf*cm*s or 20.59N*m*s", gravitational=True
    ),
    "frequency_sq": QuantityKind("1 / second ** 2", "2.03e-5/s^2"),
    "acceleration": QuantityKind("meter / second ** 2", "0.05 m/s^2 or 0.1 kn/s"),
    "turn_rate": QuantityKind("radian / second", "1 deg/s or 0.0175 rad/s", needs_angle=True),
    "angular_rate": QuantityKind("radian / second", "8/s or 5 deg/s"),
    "mass": QuantityKind("kilogram", "10 kg"),
    "length": QuantityKind("meter", "3.75 mm"),
    "inertia": QuantityKind(
        "kilogram * meter ** 2", "6 gf*cm*s^2 or 5.884e-4 kg*m^2", gravitational=True
    ),
    "dimensionless": QuantityKind("dimensionless", "1.2"),
}


#: SI -> display-unit factors of the units the built-in models show, so that texts such as
#: ``--help``'s defaults need no pint (which takes half a second to load); any other pair goes
#: through pint. ``tests/test_parameter_spaces.py`` checks every factor against pint.
DISPLAY_FACTORS: dict[tuple[str, str], float] = {
    ("radian", "deg"): 180.0 / math.pi,
    ("meter / second", "kn"): 3600.0 / 1852.0,
    ("second", "min"): 1.0 / 60.0,
    ("newton * meter", "gf*cm"): 1.0 / 9.80665e-5,
    ("newton * meter * second", "gf*cm*s"): 1.0 / 9.80665e-5,
    ("newton * meter * second", "N*m*s"): 1.0,
    ("kilogram", "kg"): 1.0,
    ("kilogram * meter ** 2", "gf*cm*s^2"): 1.0 / 9.80665e-5,
    ("radian / second", "rad/s"): 1.0,
    ("meter", "mm"): 1e3,
    ("dimensionless", ""): 1.0,
}


def display_factor(si_unit: str, unit: str) -> float:
    """The factor that turns a value in ``si_unit`` into ``unit`` (for texts, not data)."""
    if si_unit == unit or (si_unit, unit) in DISPLAY_FACTORS:
        return DISPLAY_FACTORS.get((si_unit, unit), 1.0)
    return float(registry().Quantity(1.0, si_unit).to(unit).magnitude)


def kind_of_unit(unit: str) -> QuantityKind:
    """The kind of quantity measured in ``unit`` (pint spelling; ``""`` or ``"1"``: a pure
    number), for parameters that a user declares with their own unit."""
    if unit.strip() in ("", "1", "dimensionless"):
        return KINDS["dimensionless"]
    ureg = registry()
    try:
        q = ureg.Quantity(1.0, unit)
    except Exception as exc:  # pint raises several unrelated types for bad text
        raise InputError("unit", f"cannot read {unit!r} as a unit ({exc})", "a pint unit") from None
    si = q.to_base_units().units
    needs_angle = "radian" in str(ureg.Quantity(1.0, unit).to_root_units().units)
    return QuantityKind(str(si) if str(si) else "dimensionless", unit, needs_angle=needs_angle)


def _parse_number(text: str | float | int, parameter: str) -> float:
    """A pure number (a ratio, a coefficient): plain digits, or a dimensionless quantity."""
    import pint

    if isinstance(text, int | float):
        return float(text)
    raw = str(text).strip()
    try:
        return float(raw)
    except ValueError:
        pass
    try:
        q = registry().Quantity(raw)
        if isinstance(q, pint.Quantity):
            return float(q.to("dimensionless").magnitude)
        return float(q)
    except Exception:  # pint raises several unrelated types for bad text
        raise InputError(
            parameter, f"cannot read {raw!r} as a number", "a pure number, e.g. 1.2 or 3e-2"
        ) from None


def parse_quantity(text: str | float | int, kind: str | QuantityKind, parameter: str) -> float:
    """Parse a quantity given with its unit and return its value in SI units.

    Parameters
    ----------
    text : str
        The quantity as typed, e.g. ``"80deg"``, ``"30 kn"``, ``"4min"``, ``"4550 g cm"``.
    kind : str or QuantityKind
        A key of :data:`KINDS`, or a kind of its own (:func:`kind_of_unit`). A
        ``dimensionless`` kind takes plain numbers.
    parameter : str
        The parameter's name, for the error message.

    Returns
    -------
    float
        The value in the SI unit of ``kind`` (rad, m/s, s, N m, N m s, 1/s^2).

    Raises
    ------
    InputError
        If no unit is given, the text is not a quantity, or its dimension is wrong.
    """
    import pint

    spec = KINDS[kind] if isinstance(kind, str) else kind
    ureg = registry()
    if spec.si_unit == "dimensionless":
        return _parse_number(text, parameter)
    if isinstance(text, int | float):
        raise InputError(
            parameter,
            f"the number {text!r} has no unit",
            f"a quantity in {spec.si_unit} or a compatible unit",
            f"Write it with its unit, e.g. {spec.example}",
        )
    raw = str(text).strip()
    try:
        q = ureg.Quantity(raw)
    except Exception as exc:  # pint raises several unrelated types for bad text
        raise InputError(
            parameter,
            f"cannot read {raw!r} as a quantity ({exc})",
            f"a number with a unit, e.g. {spec.example}",
        ) from None
    if not isinstance(q, pint.Quantity) or (q.dimensionless and spec.si_unit != "radian"):
        if isinstance(q, pint.Quantity) and not q.unitless:  # e.g. "20 deg" for a speed
            raise InputError(
                parameter,
                f"{raw!r} is dimensionless (an angle or a ratio), not a quantity in {spec.si_unit}",
                f"a quantity convertible to {spec.si_unit}",
                f"e.g. {spec.example}",
            )
        raise InputError(
            parameter,
            f"{raw!r} has no unit",
            f"a quantity in {spec.si_unit} or a compatible unit",
            f"Write it with its unit, e.g. {spec.example}",
        )
    if spec.si_unit == "radian" and q.unitless:
        raise InputError(
            parameter,
            f"{raw!r} has no unit",
            "an angle in deg or rad",
            f"Write it with its unit, e.g. {spec.example}",
        )
    target = ureg.Unit(spec.si_unit)
    if spec.gravitational and not q.check(target.dimensionality):
        as_force = q * ureg.Quantity(1.0, "standard_gravity")
        if as_force.check(target.dimensionality):
            q = as_force
    if spec.needs_angle and "radian" not in str(q.to_root_units().units):
        # pint takes the radian as dimensionless: "1 Hz" would silently become 1 rad/s
        raise InputError(
            parameter,
            f"{raw!r} has no angle in its unit",
            "an angle per time, e.g. deg/s, rad/s or rpm",
            f"Write e.g. {spec.example}",
        )
    try:
        return float(q.to(target).magnitude)
    except pint.DimensionalityError:
        raise InputError(
            parameter,
            f"{raw!r} has dimension {q.dimensionality}, not that of {spec.si_unit}",
            f"a quantity convertible to {spec.si_unit}",
            f"e.g. {spec.example}",
        ) from None
