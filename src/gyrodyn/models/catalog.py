"""The built-in periodic models, by their command-line names (``gyrodyn models``)."""

from __future__ import annotations

from gyrodyn.stability.model import PeriodicModel

__all__ = ["periodic_models"]


def periodic_models() -> dict[str, PeriodicModel]:
    """Every built-in model that ``chart`` and ``floquet`` accept, by name, in CLI order."""
    from gyrodyn.models.gyroframe_circulation import GYROFRAME
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR

    models = [TWO_ROTOR, GYROFRAME]
    return {m.name: m for m in models}
