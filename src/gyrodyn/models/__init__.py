"""Instrument models, one module per instrument.

- :mod:`~gyrodyn.models.two_rotor_gyrocompass`: the two-rotor gyrocompass on a manoeuvring
  ship (Koshlyakov 1959): :class:`TwoRotorGyrocompass`, :func:`two_rotor_system`.
- :mod:`~gyrodyn.models.gyroframe`: the gyroframe / gyro-horizon-compass (Merkin 1961):
  :class:`Gyroframe`, :func:`simulate_gyroframe`.
- :mod:`~gyrodyn.models.gyroframe_derivation`: its symbolic derivation (SymPy).
- :mod:`~gyrodyn.models.gimbal_gyroscope`: the gimbaled gyroscope (Kuzmina 1985):
  :class:`GimbalGyroscope`.

The names are imported on first access (PEP 562): importing one model does not import the
others (the gyrocompass pulls Numba, the derivation SymPy).
"""

from __future__ import annotations

import importlib

_MODULES = ("gimbal_gyroscope", "gyroframe", "gyroframe_derivation", "two_rotor_gyrocompass")

#: Public name -> its module, for the modules whose ``__all__`` is settled (the test suite
#: checks these lists against the modules' ``__all__``).
_EXPORTS = {
    **dict.fromkeys(("GRAM_FORCE_CM", "GimbalGyroscope", "NutationSolution"), "gimbal_gyroscope"),
    **dict.fromkeys(
        (
            "STATE_NAMES",
            "Gyroframe",
            "GyroframeTrajectory",
            "SimulationStatus",
            "TrihedronMotion",
            "simulate_gyroframe",
        ),
        "gyroframe",
    ),
    **dict.fromkeys(
        (
            "GENERATED_MODULE",
            "SYMBOLS",
            "GyroframeSymbols",
            "QuadraticForm",
            "SylvesterMinor",
            "generated_source",
            "gyroframe_equations",
            "gyroframe_system",
            "latex_equations",
            "quadratic_form",
            "sylvester_conditions",
        ),
        "gyroframe_derivation",
    ),
}
#: Exported with whatever its ``__all__`` lists (it is still growing).
_OPEN_MODULE = "two_rotor_gyrocompass"


def _open_names() -> list[str]:
    return list(importlib.import_module(f"{__name__}.{_OPEN_MODULE}").__all__)


def __getattr__(name: str):
    """Import a model's public name on first access (PEP 562)."""
    if name == "__all__":
        value = sorted({*_EXPORTS, *_open_names()})
    elif name in _EXPORTS:
        value = getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    elif name in _MODULES:
        value = importlib.import_module(f"{__name__}.{name}")
    elif not name.startswith("__") and name in _open_names():
        value = getattr(importlib.import_module(f"{__name__}.{_OPEN_MODULE}"), name)
    else:
        raise AttributeError(
            f"module 'gyrodyn.models' has no attribute {name!r}; its public names are in "
            "gyrodyn.models.__all__"
        )
    globals()[name] = value  # cache: later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_MODULES, *__getattr__("__all__")})
