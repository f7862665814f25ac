"""A published value beside the computed one."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

#: The verdicts of a check (``Check.status``).
STATUSES = ("ok", "failed", "misprint")


@dataclass(frozen=True)
class Check:
    """One comparison of a computed value with a published one (or with a second method).

    ``ok`` is decided by ``tolerance``, which states its own basis (printed digits, a
    method's error), never tuned to the result.

    ``status`` refines ``ok``: ``"ok"`` (the published value is reproduced), ``"failed"``
    (it is not, and nothing explains why: the run fails) or ``"misprint"`` (the value as
    printed differs from the computed one because the print is wrong; ``note`` gives the
    evidence: what is printed, what is derived, how it was decided). A misprint is not a
    failure of the run (``ok`` stays true, for the callers that only read ``ok``) and is not
    counted among the reproduced values. Left empty, it follows ``ok``.
    """

    name: str
    equation: str
    published: float | str | None
    computed: float | str
    ok: bool
    tolerance: str
    rel_diff: float | None = None
    note: str = ""
    status: str = ""

    def __post_init__(self):
        status = self.status or ("ok" if self.ok else "failed")
        if status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, not {status!r}")
        if status == "misprint" and not self.note:
            raise ValueError(f"misprint {self.name!r} needs its evidence in the note")
        if (status == "failed") == bool(self.ok):
            raise ValueError(f"status {status!r} contradicts ok={self.ok} in {self.name!r}")
        object.__setattr__(self, "status", status)

    def to_dict(self) -> dict:
        return asdict(self)

    def as_misprint(self) -> Check:
        """This check with status ``"misprint"`` where it holds (a failed check stays failed:
        the misprint's evidence must hold for the reading to count)."""
        return replace(self, status="misprint") if self.ok else self


def status_of(check: dict) -> str:
    """The status of a check's dict (``results.json``), also for dicts written before
    ``status`` existed (then it follows ``ok``)."""
    return check.get("status") or ("ok" if check.get("ok") else "failed")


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
