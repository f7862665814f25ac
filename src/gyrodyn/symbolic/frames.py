"""Frames and rotations for the symbolic derivations (SymPy).

Conventions (Merkin 1961, table (4.7)): a frame is described by the components of its unit
vectors in another frame; the direction-cosine matrix ``C`` of the body with respect to the
trihedron has the body axes as rows, so that body components are ``b = C a`` for trihedron
components ``a``. A rotation sequence turns the trihedron into the body through successive
elementary rotations about an axis of the current, already rotated frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = ["AXES", "RotationSequence", "cross", "dot", "elementary_rotation"]

AXES = {"x": 0, "y": 1, "z": 2}


def elementary_rotation(axis: str, angle: sp.Expr) -> sp.Matrix:
    """Direction cosines of a frame turned by ``angle`` about its ``axis`` (passive form).

    Rows are the new axes in the old frame's components; a positive angle turns the frame
    anticlockwise when seen from the tip of ``axis``.
    """
    c, s = sp.cos(angle), sp.sin(angle)
    i = AXES[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    m = sp.eye(3)
    m[j, j], m[j, k], m[k, j], m[k, k] = c, s, -s, c
    return m


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """Vector product of two 3-component column matrices (same frame)."""
    return sp.Matrix(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def dot(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    """Scalar product of two 3-component column matrices (same frame)."""
    return sum((a[i] * b[i] for i in range(3)), sp.Integer(0))


@dataclass(frozen=True)
class RotationSequence:
    """Successive elementary rotations from a reference frame to the body.

    Parameters
    ----------
    steps : tuple of (axis, angle)
        ``axis`` is ``"x"``, ``"y"`` or ``"z"`` of the frame reached so far; ``angle`` a SymPy
        symbol (a generalized coordinate). Merkin 1961, Fig. 3: ``(("z", alpha), ("x", beta),
        ("y", gamma))``: alpha about z0, beta about the node x', gamma about the body's y.
    """

    steps: tuple[tuple[str, sp.Symbol], ...]

    @property
    def matrix(self) -> sp.Matrix:
        """Direction cosines ``C`` (rows: body axes in reference components), table (4.7)."""
        c = sp.eye(3)
        for axis, angle in self.steps:
            c = elementary_rotation(axis, angle) * c
        return c

    def relative_rate(self, rates: dict[sp.Symbol, sp.Expr]) -> sp.Matrix:
        """Angular velocity of the body relative to the reference frame, body components.

        Each elementary rate acts about an axis fixed in the frame reached after that step;
        it is carried to the body through the remaining rotations (eq. (4.9)).

        Parameters
        ----------
        rates : dict
            ``angle -> d(angle)/dt`` (SymPy symbols for the generalized velocities).
        """
        omega = sp.zeros(3, 1)
        for n, (axis, angle) in enumerate(self.steps):
            e = sp.zeros(3, 1)
            e[AXES[axis]] = 1
            after = sp.eye(3)
            for later_axis, later_angle in self.steps[n + 1 :]:
                after = elementary_rotation(later_axis, later_angle) * after
            omega += rates[angle] * (after * e)
        return omega
