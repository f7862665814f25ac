"""Time histories of a two-rotor gyrocompass simulation (Koshlyakov 1959)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_two_rotor_trajectory"]

_ARCMIN_PER_RAD = 60.0 * 180.0 / np.pi


def plot_two_rotor_trajectory(trajectory, *, title: str | None = None):
    """Deviations, energy-norm amplification, Omega^2 against the band (nu^2, p^2), course.

    Parameters
    ----------
    trajectory : TwoRotorTrajectory
    title : str, optional
        Figure title; default names the equations, the voyage and the status.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 5 Axes
        alpha and delta (deg); beta and gamma (arcmin); ``||W x(t)|| / ||W x(0)||``;
        Omega^2 with nu^2 and p^2 (s^-2), the instability band nu^2 < Omega^2 < p^2 of
        (2.6)/(4.11) shaded; the ship's course (deg).
    """
    import matplotlib.pyplot as plt

    tr = trajectory
    t_min = tr.t_s / 60.0
    fig, axes = plt.subplots(5, 1, sharex=True, figsize=(8.5, 11.0), constrained_layout=True)

    deg = np.degrees(tr.angles_rad)
    axes[0].plot(t_min, deg[:, 0], label=r"$\alpha$ (azimuth)")
    axes[0].plot(t_min, deg[:, 3], label=r"$\delta$ (rotors, $\varepsilon-\varepsilon_0$)")
    axes[0].set_ylabel("deviation (deg)")
    axes[0].legend(loc="upper right", ncols=2, fontsize="small")

    # the tilts are two orders of magnitude smaller than alpha: their own axis, in arcmin
    arcmin = tr.angles_rad[:, 1:3] * _ARCMIN_PER_RAD
    axes[1].plot(t_min, arcmin[:, 0], color="C2", label=r"$\beta$ (North end up)")
    axes[1].plot(t_min, arcmin[:, 1], color="C3", label=r"$\gamma$ (about N-S)")
    axes[1].set_ylabel("tilt (arcmin)")
    axes[1].legend(loc="upper right", ncols=2, fontsize="small")

    amp = tr.amplification
    axes[2].plot(t_min, amp, color="C4")
    axes[2].axhline(1.0, color="k", lw=0.6, ls=":")
    axes[2].set_ylabel(r"$\|Wx(t)\|/\|Wx(0)\|$")
    k = int(np.argmax(amp))
    axes[2].set_title(
        f"energy-norm amplification: max {amp[k]:.3g} at {t_min[k]:.4g} min", fontsize="small"
    )

    nu2 = tr.nu_rad_s**2
    p2 = tr.p2_per_s2
    Om2 = tr.Omega_rad_s**2
    axes[3].fill_between(
        t_min, nu2, p2, color="C3", alpha=0.15, lw=0, label=r"band $\nu^2<\Omega^2<p^2$"
    )
    axes[3].plot(t_min, Om2, color="C0", label=r"$\Omega^2$ (1.3)")
    axes[3].plot(t_min, np.full_like(t_min, nu2), "k--", lw=0.8, label=r"$\nu^2=g/R$")
    axes[3].plot(t_min, p2, "C3--", lw=0.8, label=r"$p^2$ (2.4)")
    axes[3].set_ylabel(r"rate$^2$ (s$^{-2}$)")
    axes[3].set_ylim(0.0, 1.3 * max(float(np.max(Om2)), float(np.max(p2))))
    axes[3].ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    axes[3].legend(loc="upper right", ncols=4, fontsize="small")

    course_deg = np.degrees(tr.course_rad)
    # no vertical line where the course wraps through North
    course_deg = np.where(np.abs(np.gradient(course_deg)) > 90.0, np.nan, course_deg)
    axes[4].plot(t_min, course_deg, color="C5", lw=1.0)
    axes[4].set_ylabel("course (deg)")
    axes[4].set_ylim(-5.0, 365.0)
    axes[4].set_yticks([0, 90, 180, 270, 360])
    axes[4].set_xlabel("time (min)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    voyage = f": {tr.description}" if tr.description else ""
    fig.suptitle(
        title or f"Two-rotor gyrocompass, {tr.system_name}{voyage}\n{tr.message}",
        fontsize="medium",
    )
    return fig, axes
