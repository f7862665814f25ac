"""The built-in models, by their command-line names (``gyrodyn models``).

:func:`periodic_models` lists the models that ``chart`` and ``floquet`` take;
:func:`heading_models` the gyrocompasses that ``errors`` and ``type-test`` take;
:func:`parameter_spaces` every model's parameter space, the gimbaled gyroscope's included
(:func:`model_entries` with the commands that take each).
Both import only the light modules that declare the spaces, not the numerics.
"""

from __future__ import annotations

from gyrodyn.parameters import ParameterSpace
from gyrodyn.stability.model import PeriodicModel

__all__ = ["heading_models", "model_entries", "parameter_spaces", "periodic_models"]


def periodic_models() -> dict[str, PeriodicModel]:
    """Every built-in model that ``chart`` and ``floquet`` accept, by name, in CLI order."""
    from gyrodyn.models.gyroframe_circulation import GYROFRAME
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR

    models = [TWO_ROTOR, GYROFRAME]
    return {m.name: m for m in models}


def heading_models() -> dict[str, type]:
    """Every built-in gyrocompass model of the heading contract (:mod:`gyrodyn.models.heading`)
    that ``errors`` and ``type-test`` take, by name: classes with ``title``, ``space``,
    ``from_point(**point)`` and ``default()``."""
    from gyrodyn.models.single_rotor_compass.compass import SingleRotorCompass
    from gyrodyn.models.two_rotor_gyrocompass.heading_model import TwoRotorHeadingModel

    models = [TwoRotorHeadingModel, SingleRotorCompass]
    return {m.name: m for m in models}


def model_entries() -> list[tuple[str, str, ParameterSpace, tuple[str, ...]]]:
    """Every built-in model as (command-line name, title, parameter space, the commands that
    take it). A name may stand twice: the two-rotor compass is a periodic model (its
    circulation and compass) and a heading model (its compass and damper)."""
    from gyrodyn.models.gimbal_space import GIMBAL_SPACE

    out = [(name, m.title, m.space, ("floquet", "chart", "boundaries"))
           for name, m in periodic_models().items()]  # fmt: skip
    out.append(("gimbal", "gimbaled astatic gyroscope, Kuzmina 1985 (drift gimbal)",
                GIMBAL_SPACE, ("drift",)))  # fmt: skip
    out += [(name, m.title, m.space, ("errors", "type-test"))
            for name, m in heading_models().items()]  # fmt: skip
    return out


def parameter_spaces() -> dict[str, tuple[str, ParameterSpace]]:
    """Every built-in model's (title, parameter space), by its command-line name, or by
    ``NAME (commands)`` where a name stands for two models (:func:`model_entries`)."""
    entries = model_entries()
    names = [e[0] for e in entries]
    spaces = {}
    for name, title, space, commands in entries:
        key = name if names.count(name) == 1 or name not in spaces else (
            f"{name} ({', '.join(commands)})")  # fmt: skip
        spaces[key] = (title, space)
    return spaces
