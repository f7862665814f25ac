"""Traced stability boundaries (``gyrodyn boundaries``), alone or over a stability chart."""

from __future__ import annotations

import json

import numpy as np

__all__ = ["KIND_STYLES", "draw_boundaries", "plot_boundaries"]

#: Colour and line style per boundary kind.
KIND_STYLES = {
    "plus-one": ("#b2182b", "-"),
    "minus-one": ("#2166ac", "-"),
    "krein": ("#1b7837", "-"),
    "complex": ("#762a83", "-"),
}


def draw_boundaries(ax, ds, *, labels: bool = True) -> list:
    """Draw the curves of a boundaries dataset on ``ax`` (solid where they separate stable
    from unstable, dotted where only the kind of instability changes), each tongue's label
    at its widest crossing, and the tips. Returns the legend handles."""
    import matplotlib.pyplot as plt

    x, y = ds["x"].values, ds["y"].values
    curve = ds["curve_index"].values
    stab = ds["stability_boundary"].values.astype(bool)
    kinds = [str(k) for k in ds["kind"].values]
    seen = {}
    for i, kind in enumerate(kinds):
        sel = curve == i
        colour, ls = KIND_STYLES.get(kind, ("k", "-"))
        xs, ys, st = x[sel], y[sel], stab[sel]
        ax.plot(xs, np.where(st, ys, np.nan), color=colour, linewidth=1.3, linestyle=ls)
        ax.plot(xs, np.where(st, np.nan, ys), color=colour, linewidth=0.8, linestyle=":")
        seen.setdefault(kind, colour)
    summary = json.loads(ds.attrs.get("summary", "{}"))
    xname, yname = ds.attrs.get("x_name"), ds.attrs.get("y_name")
    if labels:
        for tg in summary.get("tongues", []):
            widths = [w for w in tg.get("widths", []) if w.get("width")]
            if not widths:
                continue
            w = max(widths, key=lambda item: item["width"])
            if w["along"] == yname:
                px, py = w["at"][xname], 0.5 * (w["from"] + w["to"])
            else:
                px, py = 0.5 * (w["from"] + w["to"]), w["at"][yname]
            ax.annotate(tg["label"], (px, py), fontsize="x-small", ha="right", va="center",
                        xytext=(-4, 0), textcoords="offset points",
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "alpha": 0.7,
                              "lw": 0})  # fmt: skip
    for tg in summary.get("tongues", []):
        if tg.get("tip"):
            ax.plot(tg["tip"][xname], tg["tip"][yname], marker="o", color="k", markersize=3)
    handles = [plt.Line2D([], [], color=c, label=f"boundary: {k}") for k, c in seen.items()]
    touches = summary.get("touches", [])
    if touches:
        ax.plot([t[xname] for t in touches], [t[yname] for t in touches], linestyle="none",
                marker="x", color="0.35", markersize=4)  # fmt: skip
        handles.append(plt.Line2D([], [], linestyle="none", marker="x", color="0.35",
                                  label="resonance, no measurable tongue"))  # fmt: skip
    if summary.get("tongues"):
        handles.append(plt.Line2D([], [], linestyle="none", marker="o", color="k",
                                  markersize=3, label="tongue tip (resonance)"))  # fmt: skip
    return handles


def plot_boundaries(ds, *, ax=None, title: str | None = None, labels: bool = True):
    """A figure of the traced boundaries (from :meth:`BoundarySet.to_xarray` or the NetCDF
    file of ``gyrodyn boundaries``). Returns ``(fig, ax)``."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 5.5), constrained_layout=True)
    else:
        fig = ax.figure
    handles = draw_boundaries(ax, ds, labels=labels)
    summary = json.loads(ds.attrs.get("summary", "{}"))
    plane = summary.get("plane", {})
    if plane:
        ax.set_xlim(plane["x"]["start"], plane["x"]["stop"])
        ax.set_ylim(plane["y"]["start"], plane["y"]["stop"])
    xu, yu = ds.attrs.get("x_unit", ""), ds.attrs.get("y_unit", "")
    ax.set_xlabel(f"{ds.attrs.get('x_name', 'x')}" + (f" [{xu}]" if xu else ""))
    ax.set_ylabel(f"{ds.attrs.get('y_name', 'y')}" + (f" [{yu}]" if yu else ""))
    ax.legend(handles=handles, loc="upper right", fontsize="small", framealpha=0.9)
    ax.set_title(title or ds.attrs.get("title", "stability boundaries"), fontsize="medium")
    return fig, ax
