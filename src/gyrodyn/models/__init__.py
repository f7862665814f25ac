"""Instrument models, one module per instrument.

- :mod:`~gyrodyn.models.two_rotor_gyrocompass`: the two-rotor gyrocompass on a manoeuvring
  ship (Koshlyakov 1959): :class:`TwoRotorGyrocompass`, :func:`two_rotor_system`.
- :mod:`~gyrodyn.models.gyroframe`: the gyroframe / gyro-horizon-compass (Merkin 1961):
  :class:`Gyroframe`, :func:`simulate_gyroframe`.
- :mod:`~gyrodyn.models.gyroframe_derivation`: its symbolic derivation (SymPy).
- :mod:`~gyrodyn.models.gyroframe_circulation`: the gyroframe on successive circulations as a
  periodic model (``GYROFRAME``).
- :mod:`~gyrodyn.models.gimbal_gyroscope`: the gimbaled gyroscope (Kuzmina 1985):
  :class:`GimbalGyroscope`.
- :mod:`~gyrodyn.models.periodic_system`: a user's own linear periodic system from a TOML
  file (:func:`~gyrodyn.models.periodic_system.load_system`).
- :mod:`~gyrodyn.models.catalog`: the built-in periodic models by command-line name.

The names are imported on first access (PEP 562): importing one model does not import the
others (the gyrocompass pulls Numba, the derivation SymPy).
"""

from __future__ import annotations

from gyrodyn._lazy import lazy_exports

_MODULES = ("gimbal_gyroscope", "gyroframe", "gyroframe_derivation", "two_rotor_gyrocompass")

#: Public name -> its module (the test suite checks these lists against the modules'
#: ``__all__``).
_EXPORTS = {
    **dict.fromkeys(("GRAM_FORCE_CM", "GimbalGyroscope", "NutationSolution"), "gimbal_gyroscope"),
    **dict.fromkeys(
        (
            "STATE_NAMES",
            "Gyroframe",
            "GyroframeTrajectory",
            "SimulationStatus",
            "TrihedronMotion",
            "simulate_gyroframe",
        ),
        "gyroframe",
    ),
    **dict.fromkeys(
        (
            "GENERATED_MODULE",
            "SYMBOLS",
            "GyroframeSymbols",
            "QuadraticForm",
            "SylvesterMinor",
            "generated_source",
            "gyroframe_equations",
            "gyroframe_system",
            "latex_equations",
            "quadratic_form",
            "sylvester_conditions",
        ),
        "gyroframe_derivation",
    ),
    **dict.fromkeys(
        (
            "DEVIATION_NAMES",
            "FirstApproximation",
            "Form",
            "HighLatitudeCompass",
            "PAPER_POINT",
            "TwoRotorCoefficients",
            "TwoRotorGyrocompass",
            "TwoRotorStatus",
            "TwoRotorTrajectory",
            "characteristic_coefficients_constant",
            "critical_speed_m_s",
            "energy_weights",
            "full_matrix",
            "simulate_two_rotor",
            "symplectic_form_full",
            "symplectic_form_tuned",
            "tuned_matrix",
            "two_rotor_coefficients",
            "two_rotor_system",
        ),
        "two_rotor_gyrocompass",
    ),
}
_EXPORTS = {name: f"{__name__}.{module}" for name, module in _EXPORTS.items()}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS, _MODULES)
