"""Parameter boxes and subdivision: prove a property for every point of a box.

A box is a mapping ``name -> (lo, hi)`` of floats (SI). A check receives the box as balls
(``arb`` enclosing each interval) and returns a :class:`~gyrodyn.bounds.validated.
certificates.Certificate`. Where the answer is undecided, the box is bisected along its
relatively widest side, up to ``max_depth`` times; the whole box is proved only when every
piece is proved (and disproved only when every piece is disproved).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from flint import arb

from gyrodyn.bounds.validated.certificates import Certificate, Verdict
from gyrodyn.errors import InputError

__all__ = ["BoxResult", "ball", "prove_over_box"]

Box = dict[str, tuple[float, float]]


def ball(lo: float, hi: float) -> arb:
    """The smallest ball (to rounding) that contains [lo, hi]; exact for lo == hi."""
    if lo == hi:
        return arb(lo)
    return arb(lo).union(arb(hi))


@dataclass(frozen=True)
class BoxResult:
    """The verdict over a whole box, with the pieces it took.

    Attributes
    ----------
    verdict : Verdict
    pieces : list of (Box, Certificate)
        Each leaf of the subdivision with its certificate.
    """

    verdict: Verdict
    pieces: list[tuple[Box, Certificate]]

    @property
    def undecided(self) -> list[Box]:
        return [b for b, c in self.pieces if c.verdict is Verdict.UNDECIDED]


def _split(box: Box) -> tuple[Box, Box]:
    def rel(item):
        lo, hi = item[1]
        return (hi - lo) / max(abs(lo), abs(hi), 1e-300)

    name, (lo, hi) = max(box.items(), key=rel)
    mid = 0.5 * (lo + hi)
    return {**box, name: (lo, mid)}, {**box, name: (mid, hi)}


def prove_over_box(
    check: Callable[[Mapping[str, arb]], Certificate],
    box: Mapping[str, tuple[float, float]],
    *,
    max_depth: int = 6,
    max_pieces: int = 256,
) -> BoxResult:
    """Run ``check`` on ``box``, bisecting undecided pieces.

    Parameters
    ----------
    check : callable
        ``check({name: arb})`` -> Certificate, valid for every point of the balls.
    box : mapping name -> (lo, hi)
    max_depth : int
        Bisections along one path at most.
    max_pieces : int
        Total pieces at most (the rest stay undecided).
    """
    box = {k: (float(lo), float(hi)) for k, (lo, hi) in box.items()}
    for k, (lo, hi) in box.items():
        if not lo <= hi:
            raise InputError(k, f"range {lo}..{hi}", "lo <= hi")
    pieces: list[tuple[Box, Certificate]] = []
    todo = [(box, 0)]
    evaluated = 0
    while todo:
        b, depth = todo.pop()
        cert = check({k: ball(lo, hi) for k, (lo, hi) in b.items()})
        evaluated += 1
        wide = any(hi > lo for lo, hi in b.values())
        if (cert.verdict is Verdict.UNDECIDED and wide and depth < max_depth
                and evaluated + len(todo) + 2 <= max_pieces):  # fmt: skip
            left, right = _split(b)
            todo += [(right, depth + 1), (left, depth + 1)]
        else:
            pieces.append((b, cert))
    verdicts = {c.verdict for _, c in pieces}
    verdict = verdicts.pop() if len(verdicts) == 1 else Verdict.UNDECIDED
    return BoxResult(verdict, pieces)
