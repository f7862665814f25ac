"""Figures of the gimbaled gyroscope's nutation and drift (Kuzmina 1985).

Every function takes an :class:`xarray.Dataset` only (the data written next to the
reproduction page, or :meth:`gyrodyn.analysis.gimbal_drift.GimbalDrift.to_xarray`) and returns
``(fig, axes)``. Angles are drawn in mrad or urad and times in ms; the datasets are in SI.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "plot_alpha_approximations",
    "plot_bound_band",
    "plot_drift_rates",
    "plot_gimbal_drift",
]


def _legend_outside(ax, **kwargs):
    """The axes' legend to the right of the axes, where it cannot cover data (the figure's
    constrained layout makes room for it)."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                     fontsize="small", **kwargs)  # fmt: skip


_MS_PER_S = 1e3
_MRAD_PER_RAD = 1e3
_URAD_PER_RAD = 1e6


def _t_ms(ds):
    return np.asarray(ds["t"].values, dtype=float) * _MS_PER_S


def _mark_T(ax, T_ms: float) -> None:
    ax.axvline(T_ms, color="0.5", lw=0.6, ls=":")


def plot_alpha_approximations(ds):
    """alpha(t) of (2.1) against the partial sums X_1, X_2 of (1.3), and their errors.

    Parameters
    ----------
    ds : xarray.Dataset
        Over ``t`` (s): ``alpha_exact``, ``alpha_X1``, ``alpha_X2`` (rad, alpha - alpha0);
        attribute ``T_s`` (the period of the first approximation).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 2 Axes
        alpha - alpha0 (mrad); |alpha - X_n| (urad, log scale).
    """
    import matplotlib.pyplot as plt

    t = _t_ms(ds)
    exact = ds["alpha_exact"].values
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8.0, 6.5), constrained_layout=True)
    ax = axes[0]
    ax.plot(t, exact * _MRAD_PER_RAD, color="k", lw=2.2, label="exact, (2.1)")
    ax.plot(t, ds["alpha_X1"].values * _MRAD_PER_RAD, color="C0", ls="--", label="$X_1$, (1.3)")
    ax.plot(t, ds["alpha_X2"].values * _MRAD_PER_RAD, color="C3", lw=1.0, label="$X_2$, (1.3)")
    ax.set_ylabel(r"$\alpha-\alpha^\circ$ (mrad)")
    _legend_outside(ax)
    ax = axes[1]
    # |error| on a log axis: the two errors differ by the small parameter (about 30 times)
    floor = 1e-12
    for name, color, label in (
        ("alpha_X1", "C0", r"$|\alpha-X_1|$ (2nd order)"),
        ("alpha_X2", "C3", r"$|\alpha-X_2|$ (3rd order)"),
    ):
        err = np.abs(exact - ds[name].values) * _URAD_PER_RAD
        ax.semilogy(t, np.maximum(err, floor), color=color, label=label)
    ax.set_ylim(bottom=1e-3)
    ax.set_ylabel("error (urad)")
    ax.set_xlabel("time t (ms)")
    _legend_outside(ax)
    T_ms = float(ds.attrs.get("T_s", t[-1] / _MS_PER_S)) * _MS_PER_S
    for ax in axes:
        _mark_T(ax, T_ms)
        ax.grid(True, lw=0.3)
    fig.suptitle(
        "Kuzmina 1985: alpha(t) of (2.1) vs the successive approximations (1.3), "
        f"0 <= t <= T = {T_ms:.3f} ms",
        fontsize="medium",
    )
    return fig, axes


def plot_bound_band(ds):
    """The rigorous enclosure (2.8) of alpha(t) around X_2, with the exact solution.

    Parameters
    ----------
    ds : xarray.Dataset
        Over ``t`` (s): ``alpha_exact``, ``alpha_X2`` (rad); ``alpha_lower``, ``alpha_upper``,
        ``remainder_bound`` (rad, NaN where the bound was not evaluated);
        ``alpha_published_lower``, ``alpha_published_upper`` (rad, only at t = T).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 2 Axes
        alpha - alpha0 with the enclosures (mrad); |alpha - X_2| and the bound (urad, log).
    """
    import matplotlib.pyplot as plt

    t = _t_ms(ds)
    exact, x2 = ds["alpha_exact"].values, ds["alpha_X2"].values
    lo, hi = ds["alpha_lower"].values, ds["alpha_upper"].values
    node = np.isfinite(lo) & np.isfinite(hi)
    pub = np.isfinite(ds["alpha_published_lower"].values)
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8.0, 6.5), constrained_layout=True)
    ax = axes[0]
    ax.plot(t, exact * _MRAD_PER_RAD, color="k", lw=1.2, label="exact, (2.1)")
    ax.plot(t, x2 * _MRAD_PER_RAD, color="C3", lw=0.8, ls="--", label=r"$X_2$, (1.3)")
    mid = (lo[node] + hi[node]) / 2
    ax.errorbar(
        t[node], mid * _MRAD_PER_RAD, yerr=(hi[node] - lo[node]) / 2 * _MRAD_PER_RAD,
        fmt="none", ecolor="C2", elinewidth=2.0, capsize=3, label="rigorous enclosure (2.8)",
    )  # fmt: skip
    if pub.any():
        # the published interval at T, drawn beside ours (shifted right for visibility)
        plo = ds["alpha_published_lower"].values[pub]
        phi = ds["alpha_published_upper"].values[pub]
        shift = 0.012 * (t[-1] - t[0])
        ax.errorbar(
            t[pub] + shift, (plo + phi) / 2 * _MRAD_PER_RAD,
            yerr=(phi - plo) / 2 * _MRAD_PER_RAD, fmt="none", ecolor="C1", elinewidth=2.0,
            capsize=4, label="published enclosure (3.2) at T",
        )  # fmt: skip
    ax.set_ylabel(r"$\alpha-\alpha^\circ$ (mrad)")
    _legend_outside(ax)
    if node.any():
        _inset_at_end(ax, t, exact, x2, lo, hi, node, ds, pub)
    ax = axes[1]
    err = np.abs(exact - x2) * _URAD_PER_RAD
    ax.semilogy(t[1:], np.maximum(err[1:], 1e-12), color="k", lw=1.0, label=r"$|\alpha-X_2|$")
    rem = ds["remainder_bound"].values
    ax.semilogy(
        t[node], rem[node] * _URAD_PER_RAD, "o-", color="C2", ms=4, lw=0.6,
        label=r"bound $c_{1*}+b_1v_*+a_1v_*^2$ (2.8)",
    )  # fmt: skip
    if pub.any():
        half = (
            ds["alpha_published_upper"].values[pub] - ds["alpha_published_lower"].values[pub]
        ) / 2
        ax.semilogy(t[pub], half * _URAD_PER_RAD, "s", color="C1", ms=6,
                    label="published half-width (3.2)")  # fmt: skip
    ax.set_ylim(bottom=1e-3)
    ax.set_ylabel("distance from $X_2$ (urad)")
    ax.set_xlabel("time t (ms)")
    _legend_outside(ax)
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(
        r"Kuzmina 1985, eq. (2.8): $|\alpha-\alpha^\circ-\alpha^{(1)}-\alpha^{(2)}|"
        r"\leq c_{1*}+b_1v_*+a_1v_*^2$ at the marked times",
        fontsize="medium",
    )
    return fig, axes


def _inset_at_end(ax, t, exact, x2, lo, hi, node, ds, pub) -> None:
    """Zoom on the last bound time, where the enclosures are compared (mrad)."""
    k = np.flatnonzero(node)[-1]
    span = t[-1] - t[0]
    inset = ax.inset_axes((0.66, 0.58, 0.32, 0.38))
    near = t >= t[k] - 0.06 * span
    inset.plot(t[near], exact[near] * _MRAD_PER_RAD, color="k", lw=1.2)
    inset.plot(t[near], x2[near] * _MRAD_PER_RAD, color="C3", lw=0.8, ls="--")
    inset.errorbar(
        t[k], (lo[k] + hi[k]) / 2 * _MRAD_PER_RAD, yerr=(hi[k] - lo[k]) / 2 * _MRAD_PER_RAD,
        fmt="none", ecolor="C2", elinewidth=2.0, capsize=3,
    )  # fmt: skip
    ylo, yhi = lo[k], hi[k]
    if pub.any():
        plo = ds["alpha_published_lower"].values[pub]
        phi = ds["alpha_published_upper"].values[pub]
        inset.errorbar(
            t[pub] + 0.012 * span, (plo + phi) / 2 * _MRAD_PER_RAD,
            yerr=(phi - plo) / 2 * _MRAD_PER_RAD, fmt="none", ecolor="C1", elinewidth=2.0,
            capsize=3,
        )  # fmt: skip
        ylo, yhi = min(ylo, plo.min()), max(yhi, phi.max())
    pad = 0.1 * (yhi - ylo)
    inset.set_ylim((ylo - pad) * _MRAD_PER_RAD, (yhi + pad) * _MRAD_PER_RAD)
    inset.set_xlim(t[k] - 0.06 * span, t[k] + 0.03 * span)
    inset.tick_params(labelsize="small")
    inset.set_title(f"near t = {t[k]:.3f} ms (mrad)", fontsize="small")
    inset.grid(True, lw=0.3)


def _draw_rates(axes, labels, value, lower, upper, published) -> None:
    """Points with interval bars, one row per estimate, on each of ``axes`` (rad/s)."""
    y = np.arange(len(labels))[::-1]
    for ax in axes:
        for k in range(len(labels)):
            color = "C1" if published[k] else ("C2" if math.isfinite(lower[k]) else "C0")
            if math.isfinite(lower[k]):
                ax.errorbar(
                    value[k], y[k], xerr=[[value[k] - lower[k]], [upper[k] - value[k]]],
                    fmt="|", color=color, elinewidth=2.5, capsize=5, ms=10,
                )  # fmt: skip
            else:
                ax.plot(value[k], y[k], "D" if published[k] else "o", color=color, ms=6)
        ax.axvline(0.0, color="0.6", lw=0.6)
        ax.grid(True, axis="x", lw=0.3)
        ax.set_xlabel("drift rate (1/s, i.e. rad/s)")
    axes[0].set_yticks(y, labels)
    for k in range(len(labels)):
        text = f"[{lower[k]:.4f}, {upper[k]:.4f}]" if math.isfinite(lower[k]) else f"{value[k]:.4f}"
        axes[0].annotate(
            text, (value[k], y[k]), xytext=(0, 7), textcoords="offset points", ha="center",
            fontsize="small",
        )  # fmt: skip


def _rates_figure(labels, value, lower, upper, published, title):
    import matplotlib.pyplot as plt

    value, lower, upper = (np.asarray(v, dtype=float) for v in (value, lower, upper))
    zoom = any(published)  # without printed values there is nothing wide to zoom past
    fig, axes = plt.subplots(
        1, 2 if zoom else 1, sharey=True, squeeze=False, constrained_layout=True,
        figsize=(10.0 if zoom else 7.0, 0.5 * len(labels) + 1.8),
    )  # fmt: skip
    axes = axes[0]
    _draw_rates(axes, labels, value, lower, upper, published)
    if not zoom:
        fig.suptitle(title, fontsize="medium")
        return fig, axes
    axes[0].set_title("all estimates", fontsize="small")
    # the right panel zooms on our own estimates (the published enclosure is 8 times wider)
    ours = [k for k in range(len(labels)) if not published[k]]
    lo, hi = lower[ours], upper[ours]
    # with the printed point values (not the printed enclosure): no marker cut at the edge
    points = [k for k in range(len(labels)) if published[k] and not math.isfinite(lower[k])]
    ends = np.concatenate([value[ours], value[points], lo[np.isfinite(lo)], hi[np.isfinite(hi)]])
    pad = 0.08 * (ends.max() - ends.min() or 1.0)
    axes[1].set_xlim(ends.min() - pad, ends.max() + pad)
    axes[1].set_title("zoom on this reproduction's values", fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig, axes


def plot_drift_rates(ds):
    """The drift estimates of Kuzmina 1985, sect. 3, side by side.

    Parameters
    ----------
    ds : xarray.Dataset
        Over ``estimate`` (labels): ``drift`` (1/s), ``drift_lower``, ``drift_upper`` (1/s, NaN
        for a point value), ``published`` (1 for a printed number, 0 for ours).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 2 Axes
        All estimates; a zoom on this reproduction's own values (drift rate in 1/s).
    """
    labels = [str(s) for s in ds["estimate"].values]
    published = [bool(p) for p in ds["published"].values]
    return _rates_figure(
        labels, ds["drift"].values, ds["drift_lower"].values, ds["drift_upper"].values,
        published, "Kuzmina 1985, sect. 3, (3.2): drift of the gimbaled gyroscope, "
        r"$\beta^\circ=30^\circ$, $\dot\alpha^\circ=8$ 1/s",
    )  # fmt: skip


def plot_gimbal_drift(ds):
    """The estimates of one :class:`~gyrodyn.analysis.gimbal_drift.GimbalDrift`, side by side.

    Parameters
    ----------
    ds : xarray.Dataset
        :meth:`GimbalDrift.to_xarray`: scalar variables ``drift_over_T``, ``drift_bound_lower``,
        ``drift_bound_upper``, ``second_approximation_drift``, ``mean_drift``, ``magnus_drift``
        (rad/s), ``beta0_deg`` (deg), ``alpha_rate0``, ``beta_rate0`` (rad/s).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : ndarray of 1 Axes
        The estimates (drift rate in rad/s).
    """

    def v(name):
        return float(ds[name].values)

    lo, hi = v("drift_bound_lower"), v("drift_bound_upper")
    rows = [
        ("exact (alpha(T) - alpha0)/T, (2.1)", v("drift_over_T"), math.nan, math.nan),
        ("rigorous enclosure, (2.8)", (lo + hi) / 2, lo, hi),
        ("second approximation alpha2(T)/T, (1.3)", v("second_approximation_drift"),
         math.nan, math.nan),
        ("mean drift over the true period", v("mean_drift"), math.nan, math.nan),
        ("Magnus (averaging)", v("magnus_drift"), math.nan, math.nan),
    ]  # fmt: skip
    if not math.isfinite(lo):  # (2.7) failed: no enclosure to draw
        rows.pop(1)
    labels, value, lower, upper = (list(c) for c in zip(*rows, strict=True))
    title = (
        "Gimbal drift (Kuzmina 1985): "
        rf"$\beta^\circ={v('beta0_deg'):.4g}^\circ$, $\dot\alpha^\circ={v('alpha_rate0'):.4g}$, "
        rf"$\dot\beta^\circ={v('beta_rate0'):.4g}$ rad/s"
    )
    return _rates_figure(labels, value, lower, upper, [False] * len(labels), title)
