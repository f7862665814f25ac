"""Analyses that combine a model, a manoeuvre and the stability numerics into one result.

The names are imported on first access (PEP 562): the drift analysis needs SymPy and
python-flint, the two-rotor analysis Numba.
"""

from gyrodyn._lazy import lazy_exports

_EXPORTS = {
    "GimbalDrift": "gyrodyn.analysis.gimbal_drift",
    "analyze_gimbal_drift": "gyrodyn.analysis.gimbal_drift",
    "TwoRotorFloquet": "gyrodyn.analysis.two_rotor",
    "analyze_two_rotor": "gyrodyn.analysis.two_rotor",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
