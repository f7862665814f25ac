"""Figures of gyrodyn's results (matplotlib). Every function returns its figure and axes."""

from gyrodyn.plotting.chart import plot_stability_chart
from gyrodyn.plotting.gyroframe import plot_gyroframe_trajectory

__all__ = ["plot_gyroframe_trajectory", "plot_stability_chart"]
