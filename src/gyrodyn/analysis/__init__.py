"""Analyses that combine a model, a manoeuvre and the stability numerics into one result."""

from gyrodyn.analysis.gyroframe import TurnRateLimits, trihedron_rate_on_turn, turn_rate_limits
from gyrodyn.analysis.two_rotor import TwoRotorFloquet, analyze_two_rotor

__all__ = [
    "GimbalDrift",
    "TurnRateLimits",
    "TwoRotorFloquet",
    "analyze_gimbal_drift",
    "analyze_two_rotor",
    "trihedron_rate_on_turn",
    "turn_rate_limits",
]


def __getattr__(name: str):
    # the drift analysis needs sympy and python-flint: load it only when asked for
    if name in ("GimbalDrift", "analyze_gimbal_drift"):
        from gyrodyn.analysis import gimbal_drift

        return getattr(gimbal_drift, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
