"""Analyses that combine a model, a manoeuvre and the stability numerics into one result."""

from gyrodyn.analysis.two_rotor import TwoRotorFloquet, analyze_two_rotor

__all__ = ["TwoRotorFloquet", "analyze_two_rotor"]
