"""Physical constants with their sources (plain SI floats)."""

from gyrodyn.constants.earth import EARTH, KNOT_M_S, Earth

__all__ = ["EARTH", "KNOT_M_S", "Earth"]
