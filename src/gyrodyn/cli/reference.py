"""The CLI reference (``docs/cli.md``), generated from the CLI itself.

Every command's ``--help`` page, in command order, as one Markdown document:
``gyrodyn reference --out docs/cli.md`` (``make docs``) writes it.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import typer
from typer.testing import CliRunner

__all__ = ["cli_reference", "command_paths", "guide_tables", "update_guide"]

_WIDTH = 100


def command_paths(app: typer.Typer) -> Iterator[tuple[tuple[str, ...], object]]:
    """Every visible command of ``app``, groups first, depth first, as (path, command)."""
    root = typer.main.get_command(app)

    def walk(path, cmd):
        yield path, cmd
        # duck-typed: newer Typer releases carry their own copy of click's classes
        for name, sub in getattr(cmd, "commands", {}).items():
            if not sub.hidden:
                yield from walk((*path, name), sub)

    yield from walk((), root)


def cli_reference(app: typer.Typer, prog: str = "gyrodyn") -> str:
    """The Markdown text of the CLI reference.

    Parameters
    ----------
    app : typer.Typer
        The application (``gyrodyn.cli.main.app``).
    prog : str
        The program name shown in the usage lines.
    """
    runner = CliRunner()
    env = {"NO_COLOR": "1", "TERM": "dumb", "COLUMNS": str(_WIDTH)}
    parts = [
        f"# `{prog}` command-line reference",
        "",
        f"Generated from the CLI itself by `{prog} reference --out docs/cli.md` (`make docs`);",
        "do not edit by hand. Every command prints a table by default and one JSON object with",
        "`--json`; bad input exits with code 2 and one line naming the parameter.",
        "",
    ]
    for path, cmd in command_paths(app):
        res = runner.invoke(app, [*path, "--help"], prog_name=prog, env=env, terminal_width=_WIDTH)
        if res.exit_code != 0:
            raise RuntimeError(f"{prog} {' '.join(path)} --help failed: {res.output}")
        title = " ".join((prog, *path))
        summary = (cmd.help or "").strip().split("\n\n")[0].replace("\n", " ")
        parts += [f"{'#' * min(2 + len(path), 4)} `{title}`", ""]
        if summary:
            parts += [summary, ""]
        parts += [
            "```text",
            *(line.rstrip() for line in res.output.strip().splitlines()),
            "```",
            "",
        ]
    parts += [
        "## Models and their parameters",
        "",
        "Generated from each model's parameter space (`gyrodyn models --json`).",
        "",
    ]
    from gyrodyn.models.catalog import parameter_spaces

    for name, (title, space) in parameter_spaces().items():
        parts += [f"### `{name}`: {title}", "", space.markdown_table()]
    return "\n".join(parts)


def _block(name: str) -> re.Pattern:
    return re.compile(
        rf"(<!-- BEGIN parameters {re.escape(name)} [^>]*-->\n)(.*?)(<!-- END parameters "
        rf"{re.escape(name)} -->)",
        flags=re.S,
    )


def guide_tables() -> dict[str, str]:
    """The parameter table of every built-in model, by model name (Markdown)."""
    from gyrodyn.models.catalog import parameter_spaces

    return {name: space.markdown_table() for name, (_, space) in parameter_spaces().items()}


def update_guide(directory: Path) -> list[Path]:
    """Rewrite the generated parameter tables of the guide pages under ``directory``.

    A page holds a model's table between ``<!-- BEGIN parameters NAME (generated ...) -->``
    and ``<!-- END parameters NAME -->``; returns the pages changed.
    """
    changed = []
    tables = guide_tables()
    for page in sorted(Path(directory).glob("*.md")):
        text = page.read_text(encoding="utf-8")
        new = text
        for name, table in tables.items():
            new = _block(name).sub(lambda m, t=table: m.group(1) + t + m.group(3), new)
        if new != text:
            page.write_text(new, encoding="utf-8")
            changed.append(page)
    return changed
