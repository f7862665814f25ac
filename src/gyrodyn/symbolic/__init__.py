"""Symbolic derivations (SymPy): precession equations by the Routh-function method.

Describe a gyroscopic system as data (:class:`PrecessionSystem`), :func:`derive` its Routh terms,
precession equations and first integral, and generate NumPy code from them
(:func:`python_module`). Merkin 1961, sects. 1-3.
"""

from gyrodyn.symbolic.codegen import NumericFunction, python_module
from gyrodyn.symbolic.frames import RotationSequence, cross, dot, elementary_rotation
from gyrodyn.symbolic.precession import Gyro, PrecessionEquations, PrecessionSystem, derive
from gyrodyn.symbolic.simplify import trig_canonical, trig_equal

__all__ = [
    "Gyro",
    "NumericFunction",
    "PrecessionEquations",
    "PrecessionSystem",
    "RotationSequence",
    "cross",
    "derive",
    "dot",
    "elementary_rotation",
    "python_module",
    "trig_canonical",
    "trig_equal",
]
