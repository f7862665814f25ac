"""Time histories of a gyroframe simulation (Merkin 1961)."""

from __future__ import annotations

import numpy as np

from gyrodyn.models.gyroframe import GyroframeTrajectory

__all__ = ["plot_gyroframe_trajectory"]


def plot_gyroframe_trajectory(trajectory: GyroframeTrajectory, *, title: str | None = None):
    """Angles, gyro angle error, trihedron rate against nu, and the first integral.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 4 Axes
        Frame angles (deg); eps - eps0 (deg); omega and +-nu (rad/s); W = V - V(eq) (J).
    """
    import matplotlib.pyplot as plt

    tr = trajectory
    t_min = tr.t_s / 60.0
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.0, 9.0), constrained_layout=True)
    deg = np.degrees(tr.state)
    for k, name in enumerate(("alpha", "beta", "gamma")):
        axes[0].plot(t_min, deg[:, k], label=f"$\\{name}$")
    axes[0].set_ylabel("frame angles (deg)")
    axes[0].legend(loc="upper right", ncols=3)
    axes[1].plot(t_min, np.degrees(tr.state[:, 3] - tr.eps0_rad), color="C3")
    axes[1].set_ylabel(r"$\varepsilon-\varepsilon_0$ (deg)")
    nu = tr.frame.nu_rad_s(tr.v_m_s)
    axes[2].plot(t_min, tr.omega_rad_s, label=r"$\omega$ (4.6)")
    axes[2].plot(t_min, nu, "k--", lw=0.8, label=r"$\pm\nu$ (6.7)")
    axes[2].plot(t_min, -nu, "k--", lw=0.8)
    axes[2].set_ylabel("rate (rad/s)")
    axes[2].legend(loc="best", ncols=2)
    steady = np.ptp(tr.v_m_s) == 0 and np.ptp(tr.omega_rad_s) == 0
    if tr.frame.spring_scale == 1.0:
        axes[3].plot(t_min, tr.perturbation_energy_J, color="C4")
        axes[3].set_ylabel("W = V - V(eq) (J)")
        if not steady:
            axes[3].set_title("v, omega vary: V is not an integral here", fontsize="small")
    axes[3].set_xlabel("time (min)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(title or f"Gyroframe (Merkin 1961): {tr.description} - {tr.message}")
    return fig, axes
