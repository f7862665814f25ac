"""A published value beside the computed one."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Check:
    """One comparison of a computed value with a published one (or with a second method).

    ``ok`` is decided by ``tolerance``, which states its own basis (printed digits, a
    method's error), never tuned to the result.
    """

    name: str
    equation: str
    published: float | str | None
    computed: float | str
    ok: bool
    tolerance: str
    rel_diff: float | None = None
    note: str = ""

    def to_dict(self) -> dict:
        return asdict(self)


def rel_diff(computed: float, published: float) -> float:
    return abs(computed - published) / abs(published)


def compare_rel(
    name: str,
    equation: str,
    published: float,
    computed: float,
    rtol: float,
    basis: str,
    note: str = "",
) -> Check:
    """Relative comparison: ``|computed - published| <= rtol |published|``."""
    d = rel_diff(computed, published)
    return Check(
        name, equation, published, computed, bool(d <= rtol), f"rel <= {rtol:g} ({basis})", d, note
    )


def compare_digits(
    name: str, equation: str, published: float, computed: float, decimals: int, note: str = ""
) -> Check:
    """Agreement to all printed digits: ``|computed - published| <= 0.5 * 10^-decimals``."""
    half = 0.5 * 10.0**-decimals
    ok = abs(computed - published) <= half * (1 + 1e-9)
    return Check(
        name,
        equation,
        published,
        computed,
        bool(ok),
        f"abs <= {half:g} (all {decimals} printed decimals)",
        rel_diff(computed, published),
        note,
    )


@dataclass(frozen=True)
class SectionResult:
    """What one section of a reproduction returns: its checks, in the order they are reported.

    Each paper module subclasses it once per section of the paper, adding the section's
    named values as typed fields; the paper's top-level function calls the sections in order
    and assembles the JSON from their fields (:func:`check_dicts` for the checks).
    """

    checks: tuple[Check, ...]


def check_dicts(*sections: SectionResult) -> list[dict]:
    """The checks of ``sections``, in order, as JSON-ready dicts."""
    return [c.to_dict() for s in sections for c in s.checks]
