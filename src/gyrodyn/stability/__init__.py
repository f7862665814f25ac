"""Stability of linear systems: constant coefficients, Floquet theory, Lyapunov's criterion.

Generic numerics: nothing here knows about a particular instrument.
"""

from gyrodyn.stability.floquet import (
    LinearPeriodicSystem,
    MonodromyResult,
    MonodromyStatus,
    Propagation,
    monodromy,
    propagate,
)
from gyrodyn.stability.linear import biquadratic_expm, biquadratic_roots, biquadratic_stable
from gyrodyn.stability.lyapunov import (
    ReciprocalVerdict,
    boundary_margins,
    characteristic_coefficients,
    classify_reciprocal,
    lyapunov_region,
    reciprocal_invariants,
    reciprocal_multipliers,
    reciprocity_residual,
    symplecticity_residual,
    verdicts,
)
from gyrodyn.stability.solve import FloquetSolution, max_amplification, solve_floquet

__all__ = [
    "FloquetSolution",
    "LinearPeriodicSystem",
    "MonodromyResult",
    "MonodromyStatus",
    "Propagation",
    "ReciprocalVerdict",
    "biquadratic_expm",
    "biquadratic_roots",
    "biquadratic_stable",
    "boundary_margins",
    "characteristic_coefficients",
    "classify_reciprocal",
    "lyapunov_region",
    "max_amplification",
    "monodromy",
    "propagate",
    "reciprocal_invariants",
    "reciprocal_multipliers",
    "reciprocity_residual",
    "solve_floquet",
    "symplecticity_residual",
    "verdicts",
]
