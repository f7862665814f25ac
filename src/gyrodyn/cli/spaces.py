"""Command-line options generated from parameter spaces.

A command that works on a model declares no option of the model by hand: :func:`space_options`
adds ``--NAME`` for every parameter of the model's space (its default, unit, range and doc
shown in the help) and ``--CHOICE`` for every discrete choice, and hands the command the texts
the user typed. Adding a parameter to a model's space therefore adds its option to every
command of that model, its chart axis and its JSON key, with no other edit.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Iterable, Mapping
from typing import Annotated

import typer

from gyrodyn.errors import InputError
from gyrodyn.parameters import ParameterSpace

__all__ = ["option_names", "parse_settings", "parse_values", "space_options"]


def _identifier(name: str) -> str:
    return "p_" + "".join(ch if ch.isalnum() else "_" for ch in name)


def space_options(
    space: ParameterSpace,
    *,
    ranges: Iterable[str] = (),
    exclude: Iterable[str] = (),
    help_prefix: str = "",
    with_choices: bool = True,
) -> Callable:
    """Decorator: one option per parameter (and choice) of ``space``.

    The decorated command takes, besides its own options, ``values: dict[str, str]`` (the
    text of every parameter option, by parameter name), ``choices: dict[str, str]`` and, if
    ``ranges`` names parameters, ``ranges: dict[str, str | None]`` (``--NAME-range LO:HI``).

    Parameters
    ----------
    space : ParameterSpace
    ranges : iterable of str
        Parameters that also take a ``--NAME-range LO:HI`` option (certification boxes).
    exclude : iterable of str
        Parameters the command does not take (e.g. those a voyage file gives).
    help_prefix : str
        Put before every parameter's help text (``"Fixed "``).
    with_choices : bool
        Also the space's discrete choices (a command with a choice of its own sets False).
    """
    exclude = set(exclude)
    params = [p for p in space if p.name not in exclude]
    ranged = [space[name] for name in ranges]

    def decorate(command: Callable) -> Callable:
        sig = inspect.signature(command, eval_str=True)
        own = [q for n, q in sig.parameters.items() if n not in ("values", "choices", "ranges")]
        generated: list[inspect.Parameter] = []
        names: dict[str, tuple[str, str]] = {}  # identifier -> (group, model name)
        for p in params:
            ident = _identifier(p.name)
            # no square brackets: rich reads them as markup
            text = f"{help_prefix}{p.long_name}, in {p.unit or 'pure numbers'}; {p.allowed}"
            text += f" (real instruments: {p.scope_text})." if p.scope_text else "."
            if p.source:
                text += f" Default: {p.source}."
            ann = Annotated[str, typer.Option(p.option, help=text, show_default=True)]
            generated.append(
                inspect.Parameter(
                    ident, inspect.Parameter.KEYWORD_ONLY, default=p.default_text, annotation=ann
                )
            )
            names[ident] = ("values", p.name)
        for c in space.choices if with_choices else ():
            ident = _identifier(c.name)
            ann = Annotated[str, typer.Option(c.option, help=f"{c.doc} ({' | '.join(c.values)}).")]
            generated.append(
                inspect.Parameter(
                    ident, inspect.Parameter.KEYWORD_ONLY, default=c.default, annotation=ann
                )
            )
            names[ident] = ("choices", c.name)
        for p in ranged:
            ident = _identifier(p.name) + "_range"
            ann = Annotated[
                str | None,
                typer.Option(f"{p.option}-range", help=f"A box of {p.name} instead: LO:HI."),
            ]
            generated.append(
                inspect.Parameter(
                    ident, inspect.Parameter.KEYWORD_ONLY, default=None, annotation=ann
                )
            )
            names[ident] = ("ranges", p.name)

        @functools.wraps(command)
        def wrapper(**kwargs):
            groups: dict[str, dict] = {"values": {}, "choices": {}}
            if ranged:
                groups["ranges"] = {}
            for ident, (group, name) in names.items():
                groups[group][name] = kwargs.pop(ident)
            return command(**kwargs, **groups)

        # the model's options after the command's own ones (typer reads the signature)
        own_kw = [q.replace(kind=inspect.Parameter.KEYWORD_ONLY) for q in own]
        wrapper.__signature__ = sig.replace(parameters=[*generated, *own_kw])
        wrapper.__annotations__ = {q.name: q.annotation for q in [*generated, *own_kw]}
        del wrapper.__wrapped__  # typer must see the generated signature, not the command's
        return wrapper

    return decorate


def option_names(space: ParameterSpace) -> dict[str, str]:
    """Parameter and choice names -> their options (``--NAME``), for error messages."""
    return {p.name: p.option for p in space} | {c.name: c.option for c in space.choices}


def parse_settings(settings: Iterable[str], option: str = "--set") -> dict[str, str]:
    """``NAME=VALUE`` texts (``--set a=1.2 --set q=0.5``) -> {name: value text}."""
    out: dict[str, str] = {}
    for text in settings:
        name, sep, value = text.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise InputError(option, f"cannot read {text!r}", "NAME=VALUE, e.g. a=1.2")
        out[name.strip()] = value.strip()
    return out


def parse_values(
    space: ParameterSpace, texts: Mapping[str, str], labels: Mapping[str, str] | None = None
) -> dict[str, float]:
    """Every text read with its parameter's unit and checked: {name: SI float}.

    ``labels`` names the option each text came from (``--latitude``, ``--set a``), for
    messages; by default ``--NAME``.
    """
    labels = labels or {}
    out = {}
    for name, text in texts.items():
        if name not in space:
            raise InputError(
                labels.get(name, "--set"),
                f"unknown parameter {name!r}",
                ", ".join(space.names),
            )
        p = space[name]
        out[name] = p.parse(text, labels.get(name, p.option))
    return out
