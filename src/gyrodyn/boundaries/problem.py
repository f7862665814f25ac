"""The boundary problem: a periodic model, a rectangle of two of its parameters, and the
boundary functions evaluated anywhere in it, batched.

Continuation and seeding work in the scaled coordinates ``u = (x - x0) / (x1 - x0)``,
``v = (y - y0) / (y1 - y0)`` of the unit square, so that step sizes and tolerances do not
depend on the parameters' units. Every evaluation is one batched Floquet problem
(:func:`~gyrodyn.stability.solve.floquet_monodromy`) of all the points asked for at once.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from gyrodyn.boundaries.functions import BoundaryKind, Structure, boundary_values, structure_of
from gyrodyn.errors import GyrodynWarning, InputError
from gyrodyn.parameters import Parameter
from gyrodyn.stability.floquet import MonodromyStatus
from gyrodyn.stability.model import PeriodicModel
from gyrodyn.stability.solve import floquet_monodromy
from gyrodyn.sweep.chart import Chart
from gyrodyn.sweep.grid import Axis

__all__ = ["BoundaryProblem", "Evaluation"]


@dataclass(frozen=True)
class Evaluation:
    """Boundary functions at a batch of points.

    Attributes
    ----------
    values : ndarray, shape (m, K)
        The functions of :attr:`Structure.kinds` (``nan`` where the integration failed).
    error : ndarray, shape (m, K)
        Their uncertainty from the monodromy's error estimate (absolute).
    ok : ndarray of bool, shape (m,)
    M : ndarray, shape (m, n, n)
    """

    values: NDArray
    error: NDArray
    ok: NDArray
    M: NDArray


@dataclass(frozen=True)
class BoundaryProblem:
    """The stability boundaries of ``model`` in the rectangle ``x`` x ``y``.

    Parameters
    ----------
    model : PeriodicModel
    x, y : (name, start_si, stop_si)
        The plane's two parameters of ``model.space`` and their ranges (SI).
    fixed : dict
        SI values of other parameters (the rest take their defaults).
    choices : dict
        The model's discrete choices.
    rtol : float
        Of the monodromy matrices (the boundary points' accuracy follows from it).
    """

    model: PeriodicModel
    x: tuple[str, float, float]
    y: tuple[str, float, float]
    fixed: dict = field(default_factory=dict)
    choices: dict = field(default_factory=dict)
    rtol: float = 1e-12

    def __post_init__(self) -> None:
        space = self.model.space
        for axis in (self.x, self.y):
            if axis[0] not in space:
                raise InputError(axis[0], "not a parameter of this model", ", ".join(space.names))
        # the chart's checks: ranges, fixed values, choices, cross-parameter conditions
        chart = Chart(
            self.model,
            Axis.linspace(space[self.x[0]], self.x[1], self.x[2], 3),
            Axis.linspace(space[self.y[0]], self.y[1], self.y[2], 3),
            dict(self.fixed),
            dict(self.choices),
            rtol=max(self.rtol, 1e-15),
        )
        if not (0 < self.rtol < 1e-6):
            raise InputError("rtol", f"got {self.rtol!r}", "0 < rtol < 1e-6")
        object.__setattr__(self, "choices", dict(chart.choices))
        object.__setattr__(self, "fixed", dict(chart.fixed))
        object.__setattr__(self, "_chart", chart)

    # --- the plane -----------------------------------------------------------------------
    @property
    def x_parameter(self) -> Parameter:
        return self.model.space[self.x[0]]

    @property
    def y_parameter(self) -> Parameter:
        return self.model.space[self.y[0]]

    def to_si(self, u: NDArray, v: NDArray) -> tuple[NDArray, NDArray]:
        """Scaled coordinates -> SI parameter values."""
        (_, x0, x1), (_, y0, y1) = self.x, self.y
        return x0 + np.asarray(u) * (x1 - x0), y0 + np.asarray(v) * (y1 - y0)

    def from_si(self, x: NDArray, y: NDArray) -> tuple[NDArray, NDArray]:
        (_, x0, x1), (_, y0, y1) = self.x, self.y
        return (np.asarray(x) - x0) / (x1 - x0), (np.asarray(y) - y0) / (y1 - y0)

    def to_display(self, u: NDArray, v: NDArray) -> tuple[NDArray, NDArray]:
        x, y = self.to_si(u, v)
        return self.x_parameter.to_display(x), self.y_parameter.to_display(y)

    def parameters(self, u: NDArray, v: NDArray) -> dict[str, NDArray]:
        """Every parameter of the model (SI arrays) at the scaled points (u, v)."""
        x, y = self.to_si(np.ravel(u), np.ravel(v))
        return self._chart.parameters(x, y)

    def fixed_value(self, name: str) -> float:
        return self._chart.fixed_value(name)

    # --- the functions -------------------------------------------------------------------
    @cached_property
    def structure(self) -> Structure:
        system = self.system(np.array([0.5]), np.array([0.5]))
        hamiltonian = system.symplectic_form is not None
        return structure_of(system.dimension, system.is_reciprocal or hamiltonian)

    @property
    def kinds(self) -> tuple[BoundaryKind, ...]:
        return self.structure.kinds

    def system(self, u: NDArray, v: NDArray):
        """The model's batched system at the scaled points (the caller reports warnings)."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GyrodynWarning)  # reported once by the caller
            return self.model.system(self.parameters(u, v), **self.choices)

    def evaluate(self, u: NDArray, v: NDArray) -> Evaluation:
        """The boundary functions at the scaled points ``(u, v)`` (flat arrays), one batch."""
        u, v = np.ravel(np.asarray(u, dtype=float)), np.ravel(np.asarray(v, dtype=float))
        if u.size == 0:
            K, n = len(self.kinds), self.structure.n
            return Evaluation(np.zeros((0, K)), np.zeros((0, K)), np.zeros(0, bool),
                              np.zeros((0, n, n)))  # fmt: skip
        res = floquet_monodromy(self.system(u, v), rtol=self.rtol)
        M = np.broadcast_to(res.matrix, (u.size, *res.matrix.shape[-2:]))
        ok = res.status == MonodromyStatus.OK.code
        if res.log_scale is not None:  # stored rescaled: violently unstable, no boundary here
            ok = ok & (res.log_scale == 0)
        ok = np.broadcast_to(ok, (u.size,))
        with np.errstate(all="ignore"):
            vals = boundary_values(M, self.structure)
            # a polynomial of degree d in entries known to e relative: about d terms' worth
            scale = np.maximum(np.max(np.abs(M), axis=(-2, -1)), 1.0)[:, None]
            e = np.maximum(np.broadcast_to(res.error_estimate, (u.size,)), self.rtol)[:, None]
            deg = np.asarray(self.structure.degrees, dtype=float)
            err = 12.0 * deg * e * scale**deg
        vals = np.where(ok[:, None], vals, np.nan)
        return Evaluation(vals, err, ok.copy(), np.array(M))

    def values(self, u: NDArray, v: NDArray, kind_index: int) -> NDArray:
        """One boundary function at the scaled points."""
        return self.evaluate(u, v).values[:, kind_index]

    def describe(self) -> dict:
        out = {
            "model": self.model.name,
            "title": self.model.title,
            **self.choices,
            "rtol": self.rtol,
        }
        for key, (name, lo, hi) in (("x", self.x), ("y", self.y)):
            p = self.model.space[name]
            out[key] = {
                "name": name,
                "unit": p.unit,
                "start": float(p.to_display(lo)),
                "stop": float(p.to_display(hi)),
            }
        out["fixed"] = {
            p.name: float(p.to_display(self.fixed_value(p.name)))
            for p in self.model.space
            if p.name not in (self.x[0], self.y[0])
        }
        return out
