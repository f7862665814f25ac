"""Time histories of a gyroframe simulation (Merkin 1961)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_damped_response", "plot_first_integral", "plot_gyroframe_trajectory"]


def _legend_outside(ax, **kwargs):
    """The axes' legend to the right of the axes, where it cannot cover data (the figure's
    constrained layout makes room for it)."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                     fontsize="small", **kwargs)  # fmt: skip


def plot_gyroframe_trajectory(trajectory, *, title: str | None = None):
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


def plot_first_integral(ds):
    """Frame angles and the relative variation of the first integral V (Merkin 1961, (3.2)).

    Parameters
    ----------
    ds : xarray.Dataset
        As made by ``gyrodyn.reproduce.merkin1961.first_integral_dataset``: over ``t`` (s)
        ``alpha``, ``beta``, ``gamma``, ``epsilon_minus_epsilon0`` (deg) and
        ``V_relative_variation`` (1); attrs ``omega_over_nu``, ``rtol``.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 3 Axes
        alpha and eps - eps0 (deg); beta and gamma (deg); (V(t) - V(0))/W(0) (1), with the
        integrator's rtol marked; time in hours on the shared x axis.
    """
    import matplotlib.pyplot as plt

    t_h = ds["t"].values / 3600.0
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 7.5), constrained_layout=True)
    axes[0].plot(t_h, ds["alpha"], label=r"$\alpha$ (azimuth)")
    axes[0].plot(
        t_h, ds["epsilon_minus_epsilon0"], color="C3", label=r"$\varepsilon-\varepsilon_0$"
    )
    axes[0].set_ylabel("angle (deg)")
    _legend_outside(axes[0])
    axes[1].plot(t_h, ds["beta"], color="C1", label=r"$\beta$")
    axes[1].plot(t_h, ds["gamma"], color="C2", label=r"$\gamma$")
    axes[1].set_ylabel("tilt (deg)")
    _legend_outside(axes[1])
    rtol = float(ds.attrs.get("rtol", np.nan))
    axes[2].plot(t_h, ds["V_relative_variation"], color="C4", label=r"$(V(t)-V(0))/W(0)$")
    if np.isfinite(rtol):
        for sign in (1, -1):
            axes[2].axhline(
                sign * rtol,
                color="k",
                ls="--",
                lw=0.8,
                label="integrator rtol" if sign > 0 else None,
            )
    axes[2].set_ylabel("relative variation of V (1)")
    _legend_outside(axes[2])
    axes[2].set_xlabel("time (h)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    ratio = ds.attrs.get("omega_over_nu")
    note = f", $\\omega/\\nu$ = {ratio:.3g}" if ratio is not None else ""
    fig.suptitle(
        "First integral V (3.2), (6.4) along the undamped gyroframe (4.17)" + note,
        fontsize="medium",
    )
    return fig, axes


def plot_damped_response(ds):
    """Damped frame (Merkin 1961, sect. 7) at omega below and above nu, criterion (6.6).

    Parameters
    ----------
    ds : xarray.Dataset
        As made by ``gyrodyn.reproduce.merkin1961.damped_response_dataset``: over ``case``
        and ``t`` (s) the angles ``alpha``, ``beta``, ``gamma``, ``epsilon_minus_epsilon0``,
        ``deviation`` and ``deviation_linear`` (deg); per case ``omega_over_nu`` (1),
        ``stability_margin`` (N), ``max_real_eigenvalue`` (1/s).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of (n_case + 1) Axes
        One panel of angles (deg) per case, then the largest frame angle of every case on a
        logarithmic scale (deg), simulated (solid) and linearized (dotted); time in hours.
    """
    import matplotlib.pyplot as plt

    t_h = ds["t"].values / 3600.0
    cases = list(ds["case"].values)
    n = len(cases) + 1
    fig, axes = plt.subplots(
        n, 1, sharex=True, figsize=(8.0, 0.6 + 2.4 * n), constrained_layout=True, squeeze=False
    )
    axes = axes[:, 0]
    names = (
        ("alpha", r"$\alpha$"),
        ("beta", r"$\beta$"),
        ("gamma", r"$\gamma$"),
        ("epsilon_minus_epsilon0", r"$\varepsilon-\varepsilon_0$"),
    )
    for k, case in enumerate(cases):
        c = ds.sel(case=case)
        ratio = f"$\\omega = {float(c['omega_over_nu']):.3g}\\,\\nu$"
        axes[k].set_title(
            f"{ratio} ({case} $\\nu$): margin (6.6) = {float(c['stability_margin']):.3g} N, "
            f"max Re $\\lambda$ = {float(c['max_real_eigenvalue']):.2g} 1/s",
            fontsize="small",
        )
        for j, (name, tex) in enumerate(names):
            axes[k].plot(t_h, c[name], color=f"C{j}", label=tex)
        axes[k].set_ylabel("angle (deg)")
        _legend_outside(axes[k])
        color = f"C{k + 4}"
        axes[-1].semilogy(t_h, c["deviation"], color=color, label=f"{ratio}, simulated")
        axes[-1].semilogy(
            t_h, c["deviation_linear"], color=color, ls=":", lw=1.5, label=f"{ratio}, linearized"
        )
    axes[-1].set_ylabel(r"max($|\alpha|,|\beta|,|\gamma|$) (deg)")
    _legend_outside(axes[-1])
    axes[-1].set_xlabel("time (h)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(
        "Damped gyroframe (sect. 7): stable iff $\\omega<\\nu$, (6.6)-(6.7)", fontsize="medium"
    )
    return fig, axes
