"""The package's architecture: import layers, a light ``import gyrodyn``, a resolvable API.

Layers, lowest first (a module may import its own layer and the layers below it):

    constants, errors, units, parameters, plotting -> symbolic, stability, bounds -> scenarios
    -> models
    -> analysis -> sweep, boundaries -> reproduce -> report -> cli

``plotting`` draws from data (xarray datasets, arrays, duck-typed results) and imports nothing
of gyrodyn, so a result's ``.plot()`` hook imports downwards. Imports inside functions may
reach a higher layer only in ``cli`` (the top, which imports its commands' dependencies
lazily to keep ``gyrodyn --help`` fast).
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import gyrodyn

SRC = Path(__file__).resolve().parents[1] / "src" / "gyrodyn"

LAYERS = (
    ("_lazy", "constants", "errors", "units", "parameters", "plotting", "fields"),
    ("symbolic", "stability", "bounds"),
    ("scenarios",),
    ("models",),
    ("analysis", "standards"),
    ("sweep", "boundaries"),
    ("reproduce",),
    ("report",),
    ("cli",),
)
RANK = {name: rank for rank, group in enumerate(LAYERS) for name in group}

#: Function-level imports of a higher layer that are fine, beyond the cli:
#: (importing module, function, imported module) -> why. None were found when this test was
#: written; add one only with its reason.
ALLOWED_LAZY_UPWARD: dict[tuple[str, str, str], str] = {}

HEAVY = ("sympy", "matplotlib", "xarray", "numba")


@dataclass(frozen=True)
class Import:
    module: str  # the importing module, dotted
    target: str  # the imported gyrodyn module, dotted
    function: str | None  # innermost enclosing function, None at module level (incl. classes)
    line: int


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, node.module] if node.module else base)


def _imports(path: Path) -> list[Import]:
    module = _module_name(path)
    is_package = path.name == "__init__.py"
    found: list[Import] = []

    def visit(node: ast.AST, function: str | None) -> None:
        for child in ast.iter_child_nodes(node):
            inner = function
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
                inner = getattr(child, "name", "<lambda>")
            if isinstance(child, ast.Import):
                targets = [alias.name for alias in child.names]
            elif isinstance(child, ast.ImportFrom):
                base = _resolve(child, module, is_package)
                # "from gyrodyn import errors" imports the module gyrodyn.errors
                targets = [f"{base}.{a.name}" for a in child.names] if base == "gyrodyn" else [base]
            else:
                targets = []
            for target in targets:
                if target == "gyrodyn" or target.startswith("gyrodyn."):
                    found.append(Import(module, target, inner, child.lineno))
            visit(child, inner)

    visit(ast.parse(path.read_text(encoding="utf-8"), filename=str(path)), None)
    return found


def _layer(module: str) -> str:
    return module.split(".")[1]


def _all_imports() -> list[Import]:
    return [imp for path in sorted(SRC.rglob("*.py")) for imp in _imports(path)]


def test_every_subpackage_has_a_layer():
    names = {_module_name(p).split(".")[1] for p in SRC.rglob("*.py") if p.parent != SRC}
    names |= {p.stem for p in SRC.glob("*.py") if p.name != "__init__.py"}
    assert names - set(RANK) == set(), "give the new subpackage a layer in LAYERS (and docs)"


def test_module_level_imports_go_downwards():
    bad = []
    for imp in _all_imports():
        if imp.function is not None or imp.module == "gyrodyn":
            continue
        if imp.target == "gyrodyn":
            bad.append(f"{imp.module}:{imp.line} imports the top-level package (a cycle)")
            continue
        if RANK[_layer(imp.target)] > RANK[_layer(imp.module)]:
            bad.append(f"{imp.module}:{imp.line} -> {imp.target}")
    assert bad == [], "module-level imports of a higher layer:\n" + "\n".join(bad)


def test_function_level_upward_imports_are_sanctioned():
    bad = []
    used = set()
    for imp in _all_imports():
        if imp.function is None or imp.module == "gyrodyn" or imp.target == "gyrodyn":
            continue
        if RANK[_layer(imp.target)] <= RANK[_layer(imp.module)]:
            continue
        key = (imp.module, imp.function, imp.target)
        if key in ALLOWED_LAZY_UPWARD:
            used.add(key)
            continue
        bad.append(f"{imp.module}:{imp.line} in {imp.function}() -> {imp.target}")
    assert bad == [], "function-level imports of a higher layer:\n" + "\n".join(bad)
    assert set(ALLOWED_LAZY_UPWARD) - used == set(), "stale entries in ALLOWED_LAZY_UPWARD"


def test_top_level_package_imports_nothing_of_gyrodyn_eagerly():
    eager = [imp.target for imp in _imports(SRC / "__init__.py") if imp.function is None]
    assert eager == ["gyrodyn._lazy"]  # the PEP 562 machinery, no model or numerics


def _fresh_modules(statement: str) -> set[str]:
    code = f"import sys\n{statement}\nprint('\\n'.join(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout
    return set(out.split())


def _heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY)


def test_import_gyrodyn_is_light():
    modules = _fresh_modules("import gyrodyn")
    assert _heavy(modules) == []
    # nothing of the package beyond its __init__ (and the PEP 562 helper) until a name is used
    assert sorted(m for m in modules if m.startswith("gyrodyn.")) == ["gyrodyn._lazy"]


def test_importing_one_model_does_not_import_the_others():
    modules = _fresh_modules("import gyrodyn.models.gyroframe")
    assert _heavy(modules) == []
    assert "gyrodyn.models.two_rotor_gyrocompass" not in modules
    assert "gyrodyn.models.gimbal_gyroscope" not in modules


def test_the_command_line_builds_its_options_without_the_numerics():
    """Every command's options come from the models' parameter spaces, which import neither
    the integrators nor pint: ``gyrodyn --help`` stays fast."""
    modules = _fresh_modules("import gyrodyn.cli.main")
    assert _heavy(modules) == []
    slow = ("pint", "scipy", "numba", "flint")
    assert sorted(m for m in modules if m.split(".")[0] in slow) == []


def _public_modules() -> list[str]:
    names = ["gyrodyn"]
    for info in pkgutil.walk_packages([str(SRC)], prefix="gyrodyn."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return names


def _subpackages() -> list[str]:
    return sorted(f"gyrodyn.{p.parent.name}" for p in SRC.glob("*/__init__.py"))


def test_top_level_all_resolves():
    assert gyrodyn.__all__ == sorted(set(gyrodyn.__all__))
    for name in gyrodyn.__all__:
        assert getattr(gyrodyn, name) is not None, name
    assert set(gyrodyn.__all__) <= set(dir(gyrodyn))
    assert isinstance(gyrodyn.__version__, str) and gyrodyn.__version__


def test_from_gyrodyn_import_each_name():
    code = "\n".join(f"from gyrodyn import {name}" for name in gyrodyn.__all__)
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("module", _public_modules())
def test_all_of_every_module_resolves(module):
    mod = importlib.import_module(module)
    names = getattr(mod, "__all__", ())  # a module without __all__ has nothing to check
    missing = [name for name in names if not hasattr(mod, name)]
    assert missing == []


def test_models_exports_what_its_modules_export():
    import gyrodyn.models as models

    modules = ("gimbal_gyroscope", "gyroframe", "gyroframe_derivation", "two_rotor_gyrocompass")
    expected = set(modules)  # the modules themselves are attributes too
    for name in modules:
        expected |= set(importlib.import_module(f"gyrodyn.models.{name}").__all__)
    assert set(models.__all__) == expected


def test_no_public_name_is_defined_by_two_model_modules():
    """``gyrodyn.models`` flattens its modules: one name must mean one thing."""
    seen: dict[str, str] = {}
    clashes = []
    for name in ("gimbal_gyroscope", "gyroframe", "gyroframe_derivation", "two_rotor_gyrocompass"):
        for public in importlib.import_module(f"gyrodyn.models.{name}").__all__:
            if public in seen:
                clashes.append(f"{public}: {seen[public]} and {name}")
            seen[public] = name
    assert clashes == []


#: The two-rotor compass's package, lowest first: each of these imports only those before it.
TWO_ROTOR_ORDER = (
    "formulas",
    "compass",
    "equations",
    "high_latitude",
    "coefficients",
    "balls",
    "space",
    "simulation",
)


def test_two_rotor_submodules_import_downwards_only():
    package = "gyrodyn.models.two_rotor_gyrocompass"
    rank = {f"{package}.{name}": k for k, name in enumerate(TWO_ROTOR_ORDER)}
    bad = [f"{i.module}:{i.line} -> {i.target}" for i in _all_imports()
           if i.module in rank and i.target.startswith(package)
           and rank.get(i.target, len(rank)) >= rank[i.module]]  # fmt: skip
    assert bad == []


#: The generic core: it knows parameter spaces and linear periodic systems, no instrument.
GENERIC = ("gyrodyn.sweep", "gyrodyn.boundaries", "gyrodyn.stability", "gyrodyn.bounds")
INSTRUMENTS = ("gyrodyn.models", "gyrodyn.analysis", "gyrodyn.scenarios")


def test_the_generic_core_imports_no_instrument():
    """sweep, boundaries, stability and bounds import no model, analysis or scenario, not even
    inside a function: any periodic model plugs in through gyrodyn.stability.model.PeriodicModel.
    """
    found = [i for i in _all_imports() if i.module.startswith(GENERIC)]
    assert {i.module for i in found} >= {"gyrodyn.sweep.chart", "gyrodyn.stability.solve"}
    bad = [f"{i.module}:{i.line} -> {i.target}" for i in found
           if i.target.startswith(INSTRUMENTS)]  # fmt: skip
    assert bad == []


@pytest.mark.parametrize("package", ["gyrodyn", "gyrodyn.models"])
def test_unknown_name_is_a_helpful_attribute_error(package):
    mod = importlib.import_module(package)
    with pytest.raises(AttributeError, match="__all__"):
        mod.no_such_name  # noqa: B018


@pytest.mark.parametrize("package", _subpackages())
def test_subpackage_has_a_docstring(package):
    path = SRC / package.split(".")[1] / "__init__.py"
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    assert doc and doc.strip(), f"{path} has no docstring"


def test_package_has_a_docstring():
    assert gyrodyn.__doc__ and "solve_floquet" in gyrodyn.__doc__


def test_plotting_imports_nothing_of_gyrodyn():
    """The drawing layer depends on matplotlib and the data only: no import of another
    gyrodyn subpackage, at any level, and so no circle with the results that it draws."""
    bad = [f"{i.module}:{i.line} -> {i.target}" for i in _all_imports()
           if i.module.startswith("gyrodyn.plotting")
           and not i.target.startswith("gyrodyn.plotting")]  # fmt: skip
    assert bad == []


def test_chart_colours_name_every_verdict():
    """plotting imports nothing of gyrodyn, so its colour table names the verdicts of both
    enums by hand: every member of each has its colour, and nothing else does."""
    from gyrodyn.plotting.chart import VERDICT_COLOURS
    from gyrodyn.stability.lyapunov import ReciprocalVerdict
    from gyrodyn.stability.verdict import FloquetVerdict

    names = ["FAILED", *[v.name for v in ReciprocalVerdict]]
    names += [v.name for v in FloquetVerdict if v.name not in names]
    assert list(VERDICT_COLOURS) == names
