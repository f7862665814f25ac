"""Figures of gyrodyn's results (matplotlib). Every function returns its figure and axes."""

from gyrodyn.plotting.gyroframe import plot_gyroframe_trajectory

__all__ = ["plot_gyroframe_trajectory"]
