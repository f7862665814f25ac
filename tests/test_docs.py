"""The documentation is true to the code: README, CLI reference, design notes, user guide."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from gyrodyn.cli.main import app
from gyrodyn.cli.reference import command_paths

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _code_blocks(text: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_quick_start_is_two_make_targets_and_ci_runs_the_test_one():
    """The Quick start has exactly two commands (main job, tests); both are Makefile targets,
    and .ci/run calls the test command."""
    section = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    (block,) = _code_blocks(section, "sh")
    commands = [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
    assert commands == ["make reproduce", "make test"]
    makefile = (ROOT / "Makefile").read_text()
    for cmd in commands:
        assert re.search(rf"^{cmd.split()[1]}:", makefile, flags=re.M), cmd
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    # the main job is `gyrodyn reproduce all` into the directory the README names
    assert re.search(r"^\s+\$\(BIN\)/gyrodyn reproduce all --out reproduction$", makefile, re.M)


def test_cli_reference_lists_every_command_and_option():
    """docs/cli.md (``gyrodyn reference``) has a section for every command and names every
    option; regenerate it with ``make docs`` after changing the CLI."""
    text = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    for path, cmd in command_paths(app):
        title = " ".join(("gyrodyn", *path))
        assert f"`{title}`" in text, f"docs/cli.md lacks {title!r}: run `make docs`"
        for param in cmd.params:
            for opt in (*param.opts, *param.secondary_opts):
                if opt.startswith("-"):
                    assert opt in text, f"docs/cli.md lacks {title} {opt}: run `make docs`"


def test_guide_parameter_tables_are_generated_from_the_spaces():
    """Each built-in model's guide page holds its parameter table as generated from its space
    (``make docs`` rewrites it); no table of parameters is typed by hand."""
    from gyrodyn.cli.reference import _block, guide_tables

    pages = {p: p.read_text(encoding="utf-8") for p in (ROOT / "docs" / "guide").glob("*.md")}
    for name, table in guide_tables().items():
        found = [m.group(2) for text in pages.values() if (m := _block(name).search(text))]
        assert found, f"no guide page holds the parameter table of {name!r}"
        assert found == [table] * len(found), f"the table of {name!r} is stale: run `make docs`"


def _modules() -> list[str]:
    src = ROOT / "src"
    names = []
    for path in sorted((src / "gyrodyn").rglob("*.py")):
        if path.name == "__init__.py":
            continue
        names.append(".".join(path.relative_to(src).with_suffix("").parts))
    return names


def test_design_notes_name_every_module():
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    missing = [m for m in _modules() if f"`{m}`" not in text and not m.endswith("__main__")]
    assert not missing, f"docs/design.md does not describe: {missing}"


def test_relative_links_and_images_resolve():
    """Every relative link and image in README.md and docs/*.md points to a file."""
    for md in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", md.read_text(encoding="utf-8")):
            if re.match(r"^[a-z]+:", target):
                continue
            assert (md.parent / target).exists(), f"{md.name}: broken link {target}"


def test_readme_shows_a_chart_picture():
    images = re.findall(r"!\[[^\]]*\]\(([^)]+\.(?:png|svg))\)", README)
    assert images, "README has no picture"
    for image in images:
        assert (ROOT / image).stat().st_size > 5_000


@pytest.mark.parametrize("block", _code_blocks(README, "python"))
def test_readme_python_examples_run(block):
    """Each Python example of the README runs as printed (and is at most ~10 lines)."""
    assert len(block.strip().splitlines()) <= 12
    exec(compile(block, "README.md", "exec"), {})


def test_readme_cli_lines_parse():
    """Each `gyrodyn ...` line of the README's command-line section names real commands and
    options."""
    known = {" ".join(path): cmd for path, cmd in command_paths(app)}
    section = README.split("## Command line", 1)[1].split("\n## ", 1)[0]
    text = "\n".join(_code_blocks(section, "sh")).replace("\\\n", " ")
    for line in text.splitlines():
        if not line.startswith("gyrodyn "):
            continue
        words = shlex.split(re.sub(r"\[|\]|\|", " ", line))[1:]
        path = []
        while words and " ".join([*path, words[0]]) in known:
            path.append(words.pop(0))
        cmd = known[" ".join(path)]
        options = {o for p in cmd.params for o in (*p.opts, *p.secondary_opts)}
        for w in words:
            if w.startswith("--"):
                assert w.split("=")[0] in options, f"{line!r}: unknown option {w}"
