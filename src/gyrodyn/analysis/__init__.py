"""Analyses that combine a model, a manoeuvre and the stability numerics into one result."""

from gyrodyn.analysis.gyroframe import TurnRateLimits, trihedron_rate_on_turn, turn_rate_limits
from gyrodyn.analysis.two_rotor import TwoRotorFloquet, analyze_two_rotor

__all__ = [
    "TurnRateLimits",
    "TwoRotorFloquet",
    "analyze_two_rotor",
    "trihedron_rate_on_turn",
    "turn_rate_limits",
]
