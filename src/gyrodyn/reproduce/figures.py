"""Figures of a reproduction: what each paper's page shows, as data plus a plot function.

A :class:`Figure` separates the computation (``compute``: no arguments, returns an
:class:`xarray.Dataset` with named, unit-annotated variables) from the drawing (``plot``:
takes that dataset, returns ``(fig, axes)``). The report writes the dataset next to the page
(NetCDF and CSV), so every figure can be redrawn, or checked, from its file alone.

Contract of ``compute``:

1. It takes no arguments and uses the paper's own parameters (built-in defaults).
2. Every data variable and coordinate carries ``units`` and ``long_name`` attributes; the
   dataset's ``title`` attribute says what it shows, ``source`` which equation of which paper.
3. It is deterministic and finishes in seconds (the whole ``gyrodyn reproduce all`` has a
   budget of two minutes on a 2-core machine).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["Figure"]


@dataclass(frozen=True)
class Figure:
    """One figure of a paper's reproduction page.

    Attributes
    ----------
    key : str
        File stem of the figure's data (``data/<paper>/<key>.nc``); letters, digits, ``_``.
    caption : str or callable (xarray.Dataset) -> str
        One or two sentences under the figure: what is shown and which equation. A caption
        that quotes computed numbers is a function of the dataset, so it cannot go stale.
    compute : callable () -> xarray.Dataset
        The data behind the figure (see the module's contract).
    plot : callable (xarray.Dataset) -> (fig, axes)
        Draws the figure from that dataset only.
    """

    key: str
    caption: str | Callable[[Any], str]
    compute: Callable[[], Any]
    plot: Callable[[Any], tuple[Any, Any]]

    def __post_init__(self) -> None:
        if not self.key or not all(c.isalnum() or c == "_" for c in self.key):
            raise ValueError(f"figure key {self.key!r}: use letters, digits and '_' only")

    def caption_for(self, ds) -> str:
        """The caption of the figure drawn from ``ds``."""
        return self.caption(ds) if callable(self.caption) else self.caption
