"""gyrodyn: dynamics, stability and drift of gyroscopic instruments on moving bases.

Gyrocompasses on manoeuvring ships (Koshlyakov 1959), gyro-horizon-compasses (Merkin 1961)
and gimbaled gyroscopes (Kuzmina 1985), with the stability of their linear periodic
equations by Floquet theory. Every quantity is in SI units, and every model is batched over
arrays of parameter points.

Main entry points
-----------------
Ship motion (:mod:`gyrodyn.scenarios`)
    :class:`Maneuver` (``Maneuver.circulation``, ``Maneuver.sequence`` of :class:`Leg`),
    :func:`load_scenario` for a TOML voyage; the Earth is :data:`EARTH` (:class:`Earth`).
Instruments (:mod:`gyrodyn.models`)
    :class:`TwoRotorGyrocompass` and :func:`two_rotor_system` (its linear periodic
    equations); :class:`Gyroframe` and :func:`simulate_gyroframe`; :class:`GimbalGyroscope`.
Stability (:mod:`gyrodyn.stability`)
    :class:`LinearPeriodicSystem`, :func:`solve_floquet` (multipliers, Lyapunov's invariants
    and verdict: a :class:`FloquetSolution`), :func:`floquet_monodromy`.
Analyses (:mod:`gyrodyn.analysis`)
    :func:`analyze_two_rotor`, :func:`analyze_gimbal_drift`, :func:`turn_rate_limits`.
Parameter spaces and periodic models (:mod:`gyrodyn.parameters`, :mod:`gyrodyn.stability.model`)
    :class:`Parameter`, :class:`ParameterSpace`: each model's parameters declared once;
    :class:`PeriodicModel`, the contract of every chartable model (:data:`TWO_ROTOR`,
    :func:`load_system` for a user's own system in TOML), :func:`periodic_models`.
Charts (:mod:`gyrodyn.sweep`)
    :class:`Chart`, :class:`Axis` and :func:`run_chart`: stability charts of any periodic
    model over two of its parameters.

Results print a short summary, and offer ``.to_xarray()`` (named, unit-annotated
variables) and ``.plot()``. Bad input raises :class:`InputError`, naming the parameter and
its allowed range; a numerical method that fails raises :class:`NumericalError`; both are
:class:`GyrodynError`.

Example
-------
>>> import math
>>> from gyrodyn import Maneuver, TwoRotorGyrocompass, solve_floquet, two_rotor_system
>>> compass = TwoRotorGyrocompass.koshlyakov1959()
>>> ship = Maneuver.circulation(math.radians(80), 15.4, 240.0, initial_course_rad=0.0)
>>> sol = solve_floquet(two_rotor_system(compass, ship, form="full"))
>>> bool(sol.stable)
True

Everything here is imported on first use (PEP 562), so ``import gyrodyn`` stays fast and
loads none of SymPy, xarray, Matplotlib or Numba.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from gyrodyn._lazy import lazy_exports

try:
    __version__ = version("gyrodyn")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

#: The subpackages (and the two top-level modules), importable as ``gyrodyn.<name>``.
_SUBMODULES = (
    "analysis",
    "bounds",
    "constants",
    "errors",
    "models",
    "parameters",
    "plotting",
    "report",
    "reproduce",
    "scenarios",
    "stability",
    "sweep",
    "symbolic",
    "units",
)

#: Public name -> the module that defines it (imported on first access).
_EXPORTS = {
    # constants, errors
    "EARTH": "gyrodyn.constants.earth",
    "Earth": "gyrodyn.constants.earth",
    "KNOT_M_S": "gyrodyn.constants.earth",
    "ApproximationWarning": "gyrodyn.errors",
    "GyrodynError": "gyrodyn.errors",
    "GyrodynWarning": "gyrodyn.errors",
    "InputError": "gyrodyn.errors",
    "NumericalError": "gyrodyn.errors",
    # parameter spaces
    "Choice": "gyrodyn.parameters",
    "Parameter": "gyrodyn.parameters",
    "ParameterSpace": "gyrodyn.parameters",
    "TuningWarning": "gyrodyn.errors",
    # stability
    "FloquetSolution": "gyrodyn.stability.solve",
    "FloquetVerdict": "gyrodyn.stability.verdict",
    "LinearPeriodicSystem": "gyrodyn.stability.floquet",
    "MonodromyResult": "gyrodyn.stability.floquet",
    "MonodromyStatus": "gyrodyn.stability.floquet",
    "PeriodicModel": "gyrodyn.stability.model",
    "ReciprocalVerdict": "gyrodyn.stability.lyapunov",
    "floquet_monodromy": "gyrodyn.stability.solve",
    "max_amplification": "gyrodyn.stability.solve",
    "solve_floquet": "gyrodyn.stability.solve",
    # scenarios
    "Leg": "gyrodyn.scenarios.ship",
    "LegSequence": "gyrodyn.scenarios.ship",
    "Maneuver": "gyrodyn.scenarios.ship",
    "Scenario": "gyrodyn.scenarios.file",
    "ScenarioError": "gyrodyn.scenarios.file",
    "Oscillation": "gyrodyn.scenarios.ship",
    "ShipOscillation": "gyrodyn.scenarios.ship",
    "SteadyTurn": "gyrodyn.scenarios.ship",
    "load_scenario": "gyrodyn.scenarios.file",
    # models
    "GimbalGyroscope": "gyrodyn.models.gimbal_gyroscope",
    "Gyroframe": "gyrodyn.models.gyroframe",
    "GyroframeTrajectory": "gyrodyn.models.gyroframe",
    "HighLatitudeCompass": "gyrodyn.models.two_rotor_gyrocompass",
    "TrihedronMotion": "gyrodyn.models.gyroframe",
    "TWO_ROTOR": "gyrodyn.models.two_rotor_gyrocompass.space",
    "TwoRotorGyrocompass": "gyrodyn.models.two_rotor_gyrocompass",
    "TwoRotorTrajectory": "gyrodyn.models.two_rotor_gyrocompass",
    "load_system": "gyrodyn.models.periodic_system",
    "periodic_models": "gyrodyn.models.catalog",
    "simulate_gyroframe": "gyrodyn.models.gyroframe",
    "simulate_two_rotor": "gyrodyn.models.two_rotor_gyrocompass",
    "two_rotor_system": "gyrodyn.models.two_rotor_gyrocompass",
    # analysis
    "GimbalDrift": "gyrodyn.analysis.gimbal_drift",
    "TurnRateLimits": "gyrodyn.models.gyroframe_turns",
    "TwoRotorFloquet": "gyrodyn.analysis.two_rotor",
    "analyze_gimbal_drift": "gyrodyn.analysis.gimbal_drift",
    "analyze_two_rotor": "gyrodyn.analysis.two_rotor",
    "turn_rate_limits": "gyrodyn.models.gyroframe_turns",
    # sweep
    "Axis": "gyrodyn.sweep.grid",
    "Chart": "gyrodyn.sweep.chart",
    "run_adaptive": "gyrodyn.sweep.adaptive",
    "run_chart": "gyrodyn.sweep.chart",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES)
