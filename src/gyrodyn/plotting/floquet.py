"""Floquet multipliers in the complex plane, against the unit circle."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_multipliers"]


def plot_multipliers(multipliers, *, labels=None, ax=None, title: str | None = None):
    """Multipliers rho (eigenvalues of the monodromy matrix) and the unit circle |rho| = 1.

    Parameters
    ----------
    multipliers : array_like of complex, shape (n,) or (k, n)
        One row of n multipliers per case.
    labels : sequence of str, optional
        One legend label per row.
    ax : matplotlib Axes, optional
        Draw into this axes instead of a new figure.

    Returns
    -------
    fig, ax
    """
    import matplotlib.pyplot as plt

    rho = np.atleast_2d(np.asarray(multipliers, dtype=complex))
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.0, 5.0), constrained_layout=True)
    else:
        fig = ax.figure
    theta = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(theta), np.sin(theta), color="0.5", lw=0.8, label="|rho| = 1")
    markers = "oxs^vD"
    for k, row in enumerate(rho):
        label = None if labels is None else labels[k]
        ax.plot(row.real, row.imag, linestyle="none", marker=markers[k % len(markers)],
                markersize=7, fillstyle="none", label=label)  # fmt: skip
    r = max(1.2, 1.1 * float(np.max(np.abs(rho)))) if rho.size else 1.2
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.8", lw=0.5)
    ax.axvline(0.0, color="0.8", lw=0.5)
    ax.set_xlabel("Re rho")
    ax.set_ylabel("Im rho")
    ax.legend(loc="upper right", fontsize="small")
    if title:
        ax.set_title(title, fontsize="medium")
    return fig, ax
