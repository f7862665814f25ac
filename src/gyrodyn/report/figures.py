"""Render a paper's figures for the reproduction page and write the data behind them.

For each :class:`gyrodyn.reproduce.figures.Figure`: compute its dataset, write it to
``DIR/data/<paper>/<key>.nc`` (NetCDF) and ``.csv``, draw it, and keep the drawing as SVG
text for :func:`gyrodyn.report.html.reproduction_page`.
"""

from __future__ import annotations

import io
import time
from dataclasses import dataclass
from pathlib import Path

from gyrodyn.reproduce.figures import Figure

__all__ = ["RenderedFigure", "render_figures"]


@dataclass(frozen=True)
class RenderedFigure:
    """A figure ready for the page.

    Attributes
    ----------
    key, caption : str
    svg : str
        The drawing as a standalone SVG document.
    files : tuple of str
        The data files, relative to the output directory (``data/<paper>/<key>.nc``, ``.csv``).
    seconds : float
        Wall time of computing and drawing it.
    """

    key: str
    caption: str
    svg: str
    files: tuple[str, ...]
    seconds: float


def _svg(fig) -> str:
    buf = io.StringIO()
    # fixed metadata: the same data give the same file
    fig.savefig(buf, format="svg", metadata={"Date": None}, bbox_inches="tight")
    return buf.getvalue()


def render_figures(paper: str, figures: tuple[Figure, ...], out: Path) -> list[RenderedFigure]:
    """Compute, save and draw ``figures`` of ``paper`` under ``out``.

    Parameters
    ----------
    paper : str
        The paper's key (``"koshlyakov1959"``): the data go to ``out/data/<paper>/``.
    figures : tuple of Figure
    out : Path
        The report's directory.

    Returns
    -------
    list of RenderedFigure
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data_dir = out / "data" / paper
    data_dir.mkdir(parents=True, exist_ok=True)
    rendered = []
    for f in figures:
        t0 = time.perf_counter()
        ds = f.compute()
        nc, csv = data_dir / f"{f.key}.nc", data_dir / f"{f.key}.csv"
        ds.to_netcdf(nc, engine="netcdf4")
        ds.to_dataframe().to_csv(csv)
        fig, _ = f.plot(ds)
        try:
            svg = _svg(fig)
        finally:
            plt.close(fig)
        files = tuple(str(p.relative_to(out)) for p in (nc, csv))
        caption = f.caption_for(ds)
        rendered.append(RenderedFigure(f.key, caption, svg, files, time.perf_counter() - t0))
    return rendered
