"""Motion of the ship (the suspension point) over a rotating spherical Earth."""

from gyrodyn.scenarios.file import Scenario, ScenarioError, load_scenario, parse_scenario
from gyrodyn.scenarios.kinematics import (
    absolute_speed_m_s,
    darboux_rate_rad_s,
    gyroframe_trihedron,
    simplified_darboux_rate_rad_s,
    speed_deviation_rad,
    speed_deviation_rate_rad_s,
)
from gyrodyn.scenarios.ship import (
    Leg,
    LegSequence,
    Maneuver,
    Oscillation,
    ShipOscillation,
    SteadyTurn,
)

__all__ = [
    "Leg",
    "LegSequence",
    "Maneuver",
    "Oscillation",
    "Scenario",
    "ScenarioError",
    "ShipOscillation",
    "SteadyTurn",
    "absolute_speed_m_s",
    "darboux_rate_rad_s",
    "gyroframe_trihedron",
    "load_scenario",
    "parse_scenario",
    "simplified_darboux_rate_rad_s",
    "speed_deviation_rad",
    "speed_deviation_rate_rad_s",
]
