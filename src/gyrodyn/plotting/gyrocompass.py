"""Figures of the two-rotor gyrocompass on a circulating ship (Koshlyakov 1959).

Each function draws one figure of the reproduction page from its dataset alone (the
datasets of :mod:`gyrodyn.reproduce.koshlyakov1959`); none of them computes anything.
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot_multiplier_cases", "plot_swing_up", "plot_two_rotor_chart"]


def _outside_legend(ax, **kwargs) -> None:
    """Move the axes' legend to the right of the axes, where it cannot cover data."""
    legend = ax.get_legend()
    handles = legend.legend_handles if legend is not None else None
    if handles:
        labels = [t.get_text() for t in legend.get_texts()]
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                  borderaxespad=0.0, fontsize="small", **kwargs)  # fmt: skip


def plot_multiplier_cases(ds):
    """Floquet multipliers of each case against the unit circle, Koshlyakov 1959, (3.8).

    Parameters
    ----------
    ds : xarray.Dataset
        Dims ``(case, k)``: ``rho_real``, ``rho_imag`` (case, k); ``A1``, ``A2``,
        ``verdict`` (case, with ``flag_meanings``); coordinate ``label`` (case).

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib.axes.Axes
        The complex rho plane (dimensionless).
    """
    import matplotlib.pyplot as plt

    from gyrodyn.plotting.floquet import plot_multipliers

    rho = ds["rho_real"].values + 1j * ds["rho_imag"].values
    names = ds["verdict"].attrs["flag_meanings"].split()
    labels = [
        f"{lab}: A1 = {a1:.3f}, A2 = {a2:.3f}, {names[int(v)] if v >= 0 else 'FAILED'}"
        for lab, a1, a2, v in zip(
            ds["label"].values,
            ds["A1"].values,
            ds["A2"].values,
            ds["verdict"].values,
            strict=True,
        )
    ]
    fig, ax = plt.subplots(figsize=(9.0, 5.0), constrained_layout=True)
    title = "Floquet multipliers rho of (4.5) and (1.2): Lyapunov's criterion (3.8)"
    plot_multipliers(rho, labels=labels, ax=ax, title=title)
    ax.set_xlabel("Re rho (dimensionless)")
    ax.set_ylabel("Im rho (dimensionless)")
    _outside_legend(ax)
    return fig, ax


def plot_two_rotor_chart(ds):
    """Stability chart of (3.8) over a parameter plane, with the paper's point marked.

    Parameters
    ----------
    ds : xarray.Dataset
        A chart of :func:`gyrodyn.sweep.run_chart`; the attributes ``mark_x``, ``mark_y``
        (the paper's point) and optionally ``band_x``, ``band_y`` (a point in an instability
        band) are in the axes' display units.

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import QuadMesh

    from gyrodyn.plotting.chart import plot_stability_chart

    mark = (float(ds.attrs["mark_x"]), float(ds.attrs["mark_y"]))
    title = (
        f"Two-rotor gyrocompass, form {ds.attrs.get('form', '')} (4.5): "
        "Lyapunov's criterion (3.8) on the monodromy matrix"
    )
    fig, ax = plot_stability_chart(ds, mark=mark, title=title)
    fig.set_size_inches(10.0, 5.5)
    for artist in ax.collections:
        if isinstance(artist, QuadMesh):
            # one bitmap instead of ~10^4 SVG paths (2 MB): the contours stay vectors
            artist.set_rasterized(True)
    legend = ax.get_legend()
    handles = list(legend.legend_handles)
    labels = [t.get_text() for t in legend.get_texts()]
    labels[-1] = "Koshlyakov's point (sect. 4)"
    if "band_x" in ds.attrs:
        ax.plot(float(ds.attrs["band_x"]), float(ds.attrs["band_y"]), marker="D",
                color="k", fillstyle="none", markersize=9, linestyle="none")  # fmt: skip
        handles.append(plt.Line2D([], [], marker="D", color="k", fillstyle="none",
                                  linestyle="none", markersize=8))  # fmt: skip
        labels.append("contrast point in a band")
    # the boundaries of (3.8) that plot_stability_chart contours (where a margin changes sign)
    contours = (
        ("margin_krein", "-", "A1^2 = 4(A2 - 2) (Krein collision)"),
        ("margin_plus_one", "--", "A2 + 2 + 2 A1 = 0 (rho = +1)"),
        ("margin_minus_one", ":", "A2 + 2 - 2 A1 = 0 (rho = -1)"),
    )
    for var, ls, text in contours:
        values = np.ma.masked_invalid(ds[var].values)
        if values.count() and values.min() < 0 < values.max():
            handles.append(plt.Line2D([], [], color="k", lw=0.8, linestyle=ls))
            labels.append(text)
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0, fontsize="small")  # fmt: skip
    return fig, ax


def plot_swing_up(ds):
    """Swing-up over half a circulation, Koshlyakov 1959, sect. 5.

    Parameters
    ----------
    ds : xarray.Dataset
        Over ``t`` (s): ``amplification``, ``running_max_amplification``,
        ``first_approximation_growth``, ``response_energy_norm`` and ``response_x1`` ...
        ``response_x4`` (dimensionless).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 3 Axes
        Amplification factors; x1 and x4; x2 and x3 (per unit x1(0)).
    """
    import matplotlib.pyplot as plt

    t = ds["t"].values
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 8.5), constrained_layout=True)
    ax = axes[0]
    ax.plot(t, ds["amplification"].values, color="C3",
            label="worst case over x(0): ||W X(t) W^-1||_2")  # fmt: skip
    ax.plot(t, ds["running_max_amplification"].values, color="k", lw=0.8, linestyle="--",
            label="its running maximum")  # fmt: skip
    ax.plot(t, ds["response_energy_norm"].values, color="C0",
            label="x(0) = e1: ||W x(t)|| / ||W x(0)||")  # fmt: skip
    ax.plot(t, ds["first_approximation_growth"].values, color="C2", linestyle=":",
            label="exp(m t), first approximation (4.13)-(4.14)")  # fmt: skip
    ax.set_ylabel("amplification (dimensionless)")
    ax.legend(loc="upper left", fontsize="small")
    ax.set_title("Swing-up over half a circulation 0 < t < pi/omega, (4.5), sect. 5",
                 fontsize="medium")  # fmt: skip
    for k, colour in ((1, "C0"), (4, "C1")):
        axes[1].plot(t, ds[f"response_x{k}"].values, color=colour,
                     label=ds[f"response_x{k}"].attrs["long_name"])  # fmt: skip
    axes[1].set_ylabel("x_j / x1(0) (dimensionless)")
    axes[1].legend(loc="center left", fontsize="small")
    for k, colour in ((2, "C2"), (3, "C4")):
        axes[2].plot(t, ds[f"response_x{k}"].values, color=colour,
                     label=ds[f"response_x{k}"].attrs["long_name"])  # fmt: skip
    axes[2].set_ylabel("x_j / x1(0) (dimensionless)")
    axes[2].legend(loc="lower left", fontsize="small")
    axes[2].set_xlabel(f"time t ({ds['t'].attrs.get('units', 's')})")
    for a in axes:
        a.grid(True, lw=0.3)
    axes[0].set_ylim(bottom=min(0.95, float(np.nanmin(ds["response_energy_norm"].values))))
    return fig, np.asarray(axes)
