"""Figures of gyrodyn's results (matplotlib). Every function returns its figure and axes.

matplotlib itself is imported inside the functions, so importing this package is cheap.
"""

from gyrodyn.plotting.chart import plot_stability_chart
from gyrodyn.plotting.floquet import plot_multipliers
from gyrodyn.plotting.gimbal import (
    plot_alpha_approximations,
    plot_bound_band,
    plot_drift_rates,
    plot_gimbal_drift,
)
from gyrodyn.plotting.gyrocompass import plot_multiplier_cases, plot_swing_up, plot_two_rotor_chart
from gyrodyn.plotting.gyroframe import (
    plot_damped_response,
    plot_first_integral,
    plot_gyroframe_trajectory,
)
from gyrodyn.plotting.two_rotor import plot_two_rotor_trajectory

__all__ = [
    "plot_alpha_approximations",
    "plot_bound_band",
    "plot_damped_response",
    "plot_drift_rates",
    "plot_first_integral",
    "plot_gimbal_drift",
    "plot_gyroframe_trajectory",
    "plot_multiplier_cases",
    "plot_multipliers",
    "plot_stability_chart",
    "plot_swing_up",
    "plot_two_rotor_chart",
    "plot_two_rotor_trajectory",
]
