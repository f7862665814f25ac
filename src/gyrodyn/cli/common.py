"""What every command shares: bad input is one line on stderr and exit code 2."""

from __future__ import annotations

import typer
from rich.console import Console
from rich.markup import escape

from gyrodyn.errors import InputError

__all__ = ["fail"]


def fail(exc: InputError) -> None:
    """Print ``exc`` as one line on stderr and exit with code 2 (no traceback)."""
    # escaped: messages name TOML tables like [rolling], which rich would take for markup
    Console(stderr=True, soft_wrap=True).print(
        f"[red]error:[/] {escape(str(exc))}", highlight=False
    )
    raise typer.Exit(code=2)
