"""Packages whose public names are imported on first access (PEP 562).

``import gyrodyn`` must stay cheap: the gyrocompass pulls Numba, the derivations SymPy, the
reports xarray and Matplotlib. A package lists its names and their modules; this module makes
the ``__getattr__`` and ``__dir__`` that import them when first used and cache them.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Iterable, Mapping

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, exports: Mapping[str, str], submodules: Iterable[str] = ()
) -> tuple[Callable[[str], object], Callable[[], list[str]], list[str]]:
    """``__getattr__``, ``__dir__`` and ``__all__`` for ``package``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping
        Public name -> the dotted module that defines it.
    submodules : iterable of str
        Subpackages or modules reachable as attributes (``gyrodyn.stability``).
    """
    subs = tuple(submodules)
    public = sorted({*exports, *subs})

    def getattr_(name: str):
        if name in exports:
            value = getattr(importlib.import_module(exports[name]), name)
        elif name in subs:
            value = importlib.import_module(f"{package}.{name}")
        else:
            raise AttributeError(
                f"module {package!r} has no attribute {name!r}; its public names are listed "
                f"in {package}.__all__"
            )
        vars(sys.modules[package])[name] = value  # cache: later lookups skip __getattr__
        return value

    def dir_() -> list[str]:
        return sorted({*vars(sys.modules[package]), *public})

    return getattr_, dir_, public
