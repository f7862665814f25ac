"""Named parameter axes with units, parsed at the boundary (``speed=0kn:40kn:400``)."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.errors import InputError
from gyrodyn.units import KINDS, parse_quantity, registry

__all__ = ["PARAMETERS", "Axis", "Parameter"]


@dataclass(frozen=True)
class Parameter:
    """A chartable model parameter: its quantity kind and the unit charts display it in."""

    name: str
    kind: str
    display_unit: str
    long_name: str


#: Parameters of the two-rotor gyrocompass chart (Koshlyakov 1959).
PARAMETERS = {
    p.name: p
    for p in (
        Parameter("speed", "speed", "kn", "ship speed"),
        Parameter("circulation-period", "time", "min", "circulation period T"),
        Parameter("latitude", "angle", "deg", "latitude"),
        Parameter("initial-course", "angle", "deg", "course at t = 0"),
        Parameter("Pl", "torque", "gf*cm", "pendulous moment Pl"),
        Parameter("s", "torque", "gf*cm", "spring stiffness s"),
        Parameter("2B", "angular_momentum", "gf*cm*s", "angular momentum of both rotors 2B"),
    )
}

_SPEC = re.compile(r"^\s*([A-Za-z0-9_-]+)\s*=\s*([^:]+):([^:]+):\s*(\d+)\s*$")


@dataclass(frozen=True)
class Axis:
    """Equally spaced values of one parameter.

    Attributes
    ----------
    parameter : Parameter
    values : ndarray
        In SI units (the core's units).
    display : ndarray
        The same values in ``parameter.display_unit``.
    """

    parameter: Parameter
    values: NDArray
    display: NDArray

    @property
    def name(self) -> str:
        return self.parameter.name

    @classmethod
    def parse(cls, spec: str, option: str = "--x") -> Axis:
        """``NAME=START:STOP:COUNT``, e.g. ``speed=0kn:40kn:400`` (COUNT >= 2)."""
        m = _SPEC.match(spec)
        if not m:
            raise InputError(
                option,
                f"cannot read {spec!r}",
                "NAME=START:STOP:COUNT, e.g. speed=0kn:40kn:400",
            )
        name, start, stop, count = m.group(1), m.group(2), m.group(3), int(m.group(4))
        if name not in PARAMETERS:
            raise InputError(option, f"unknown parameter {name!r}", ", ".join(PARAMETERS))
        if count < 2:
            raise InputError(option, f"COUNT = {count}", "COUNT >= 2")
        p = PARAMETERS[name]
        lo = parse_quantity(start, p.kind, f"{option} {name} start")
        hi = parse_quantity(stop, p.kind, f"{option} {name} stop")
        if not hi > lo:
            raise InputError(option, f"{name}: stop <= start", "START < STOP")
        values = np.linspace(lo, hi, count)
        return cls(p, values, display_values(p, values))

    def describe(self) -> dict:
        return {
            "name": self.name,
            "unit": self.parameter.display_unit,
            "start": float(self.display[0]),
            "stop": float(self.display[-1]),
            "count": int(self.values.size),
        }


def display_values(p: Parameter, values_si: NDArray) -> NDArray:
    """SI values in the parameter's display unit (gram-force units for torques)."""
    ureg = registry()
    si = KINDS[p.kind].si_unit
    return ureg.Quantity(np.asarray(values_si, dtype=float), si).to(p.display_unit).magnitude
