"""Stability of linear systems: constant coefficients, Floquet theory, Lyapunov's criterion.

Generic numerics: nothing here knows about a particular instrument.
"""

from gyrodyn.stability.floquet import (
    RK_METHODS,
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
    boundary_distance,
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
from gyrodyn.stability.solve import (
    FLOQUET_METHODS,
    VERDICT_LABELS,
    FloquetSolution,
    amplification_history,
    floquet_monodromy,
    max_amplification,
    solve_floquet,
)
from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig
from gyrodyn.stability.verdict import FloquetVerdict, floquet_verdict, krein_signatures

__all__ = [
    "FLOQUET_METHODS",
    "RK_METHODS",
    "VERDICT_LABELS",
    "FloquetSolution",
    "FloquetVerdict",
    "LinearPeriodicSystem",
    "MonodromyResult",
    "MonodromyStatus",
    "Propagation",
    "ReciprocalVerdict",
    "TrigPolynomialSystem",
    "amplification_history",
    "biquadratic_expm",
    "biquadratic_roots",
    "biquadratic_stable",
    "boundary_distance",
    "boundary_margins",
    "characteristic_coefficients",
    "classify_reciprocal",
    "floquet_monodromy",
    "floquet_verdict",
    "krein_signatures",
    "lyapunov_region",
    "max_amplification",
    "monodromy",
    "monodromy_trig",
    "propagate",
    "reciprocal_invariants",
    "reciprocal_multipliers",
    "reciprocity_residual",
    "solve_floquet",
    "symplecticity_residual",
    "verdicts",
]
