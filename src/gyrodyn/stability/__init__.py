"""Stability of linear systems: constant coefficients, Floquet theory, Lyapunov's criterion.

Generic numerics: nothing here knows about a particular instrument.
"""

from gyrodyn._lazy import lazy_exports

#: Public name -> its module, imported on first access (the Taylor path pulls Numba).
_EXPORTS = {
    "FLOQUET_METHODS": "gyrodyn.stability.solve",
    "FloquetSolution": "gyrodyn.stability.solve",
    "FloquetVerdict": "gyrodyn.stability.verdict",
    "LinearPeriodicSystem": "gyrodyn.stability.floquet",
    "MonodromyResult": "gyrodyn.stability.floquet",
    "MonodromyStatus": "gyrodyn.stability.floquet",
    "Propagation": "gyrodyn.stability.floquet",
    "RK_METHODS": "gyrodyn.stability.floquet",
    "ReciprocalVerdict": "gyrodyn.stability.lyapunov",
    "TrigPolynomialSystem": "gyrodyn.stability.taylor",
    "VERDICT_LABELS": "gyrodyn.stability.solve",
    "amplification_history": "gyrodyn.stability.solve",
    "biquadratic_expm": "gyrodyn.stability.linear",
    "biquadratic_roots": "gyrodyn.stability.linear",
    "biquadratic_stable": "gyrodyn.stability.linear",
    "boundary_distance": "gyrodyn.stability.lyapunov",
    "boundary_margins": "gyrodyn.stability.lyapunov",
    "characteristic_coefficients": "gyrodyn.stability.lyapunov",
    "classify_reciprocal": "gyrodyn.stability.lyapunov",
    "floquet_monodromy": "gyrodyn.stability.solve",
    "floquet_verdict": "gyrodyn.stability.verdict",
    "krein_signatures": "gyrodyn.stability.verdict",
    "lyapunov_region": "gyrodyn.stability.lyapunov",
    "max_amplification": "gyrodyn.stability.solve",
    "monodromy": "gyrodyn.stability.floquet",
    "monodromy_trig": "gyrodyn.stability.taylor",
    "propagate": "gyrodyn.stability.floquet",
    "reciprocal_invariants": "gyrodyn.stability.lyapunov",
    "reciprocal_multipliers": "gyrodyn.stability.lyapunov",
    "reciprocity_residual": "gyrodyn.stability.lyapunov",
    "solve_floquet": "gyrodyn.stability.solve",
    "symplecticity_residual": "gyrodyn.stability.lyapunov",
    "verdicts": "gyrodyn.stability.lyapunov",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
