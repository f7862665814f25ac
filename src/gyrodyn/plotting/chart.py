"""Stability charts over a parameter plane: Lyapunov's criterion (3.8) of Koshlyakov 1959 for
reciprocal systems, the general verdict from the multipliers for any other."""

from __future__ import annotations

import numpy as np

__all__ = ["VERDICT_COLOURS", "plot_stability_chart"]

#: Colour of each verdict (and of points whose integration failed).
VERDICT_COLOURS = {
    "FAILED": "#000000",
    # the members of gyrodyn.stability.ReciprocalVerdict, in its order (codes 0..4)
    "STABLE": "#d9f0d3",
    "UNSTABLE_REAL_POSITIVE": "#d6604d",
    "UNSTABLE_REAL_NEGATIVE": "#4393c3",
    "UNSTABLE_COMPLEX": "#f4a582",
    "UNDECIDED": "#bababa",
    # the members of gyrodyn.stability.FloquetVerdict (the general verdict)
    "ASYMPTOTICALLY_STABLE": "#a6dba0",
    "NEUTRAL_SIMPLE": "#d9f0d3",
    "NEUTRAL_KREIN_DEFINITE": "#e7f5e1",
    "UNSTABLE": "#d6604d",
}
_LABELS = {
    "FAILED": "integration failed",
    "STABLE": "stable (3.8)",
    "UNSTABLE_REAL_POSITIVE": "unstable, rho = +1 type",
    "UNSTABLE_REAL_NEGATIVE": "unstable, rho = -1 type",
    "UNSTABLE_COMPLEX": "unstable, complex quadruple (Krein)",
    "UNDECIDED": "undecided (on a boundary)",
    "ASYMPTOTICALLY_STABLE": "asymptotically stable",
    "NEUTRAL_SIMPLE": "stable (simple multipliers on the circle)",
    "NEUTRAL_KREIN_DEFINITE": "stable (definite Krein signature)",
    "UNSTABLE": "unstable",
}


def _uniform(v: np.ndarray) -> bool:
    d = np.diff(np.asarray(v, dtype=float))
    return d.size > 0 and bool(np.allclose(d, d[0], rtol=1e-9, atol=0))


def _axis_label(coord) -> str:
    """``long_name (units)``; a pure number shows no unit."""
    name, units = coord.attrs.get("long_name", coord.name), str(coord.attrs.get("units", ""))
    return name if units in ("", "1", "dimensionless") else f"{name} ({units})"


def plot_stability_chart(
    ds,
    *,
    mark: tuple[float, float] | None = None,
    title: str | None = None,
    overlays=(),
):
    """Verdict regions, boundary contours of (3.8) and an operating point.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`gyrodyn.sweep.run_chart`.
    mark : (x, y), optional
        A point to mark, in the axes' display units (e.g. the paper's operating point).
    overlays : sequence of (label, xs, ys)
        Curves to draw, in the axes' display units (e.g. a limit stated in the paper).

    Returns
    -------
    fig, ax
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    # code k means flag_meanings[k] (the dataset says which verdict each code is); -1 failed
    meanings = ds["verdict"].attrs.get("flag_meanings", " ".join(list(VERDICT_COLOURS)[1:]))
    names = ["FAILED", *str(meanings).split()]
    cmap = ListedColormap([VERDICT_COLOURS.get(n, "#ffffff") for n in names])
    norm = BoundaryNorm(np.arange(-1.5, len(names) - 0.5), cmap.N)
    x, y = ds["x"].values, ds["y"].values
    fig, ax = plt.subplots(figsize=(7.5, 5.5), constrained_layout=True)
    # a NetCDF reader may have turned the missing value (-1, failed) into NaN
    verdict = np.nan_to_num(np.asarray(ds["verdict"].values, dtype=float), nan=-1.0)
    if verdict.size > 512 * 512 and _uniform(x) and _uniform(y):
        # a raster: a mesh of millions of quads costs gigabytes in the renderer
        dx, dy = (x[1] - x[0]) / 2, (y[1] - y[0]) / 2
        ax.imshow(verdict, cmap=cmap, norm=norm, origin="lower", aspect="auto",
                  interpolation="nearest", extent=(x[0] - dx, x[-1] + dx, y[0] - dy, y[-1] + dy))  # fmt: skip
    else:
        ax.pcolormesh(x, y, verdict, cmap=cmap, norm=norm, shading="nearest")
    styles = {"margin_krein": "-", "margin_plus_one": "--", "margin_minus_one": ":"}
    for var, ls in styles.items():
        if var not in ds:  # the margins exist for Lyapunov's criterion only
            continue
        values = np.ma.masked_invalid(ds[var].values)
        if values.count() and values.min() < 0 < values.max():
            ax.contour(x, y, values, levels=[0.0], colors="k", linewidths=0.8, linestyles=ls)
    present = set(np.unique(verdict).astype(int).tolist())
    handles = [
        Patch(color=VERDICT_COLOURS.get(n, "#ffffff"), label=_LABELS.get(n, n))
        for code, n in enumerate(names, start=-1)
        if code in present
    ]
    for label, xs, ys in overlays:
        (line,) = ax.plot(xs, ys, color="#762a83", linewidth=1.6, linestyle="-.", label=label)
        handles.append(line)
    if mark is not None:
        ax.plot(*mark, marker="*", color="k", markersize=12, linestyle="none")
        handles.append(plt.Line2D([], [], marker="*", color="k", linestyle="none",
                                  markersize=10, label="operating point"))  # fmt: skip
    ax.legend(handles=handles, loc="upper right", fontsize="small", framealpha=0.9)
    ax.set_xlabel(_axis_label(ds["x"]))
    ax.set_ylabel(_axis_label(ds["y"]))
    if title is None:
        form = f", form {ds.attrs['form']}" if "form" in ds.attrs else ""
        criterion = ds["verdict"].attrs.get("long_name", "verdict")
        title = f"{ds.attrs.get('model', '')}{form}: {criterion}"
    ax.set_title(title, fontsize="medium")
    return fig, ax
