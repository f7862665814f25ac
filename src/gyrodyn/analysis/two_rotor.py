"""One Floquet analysis of the two-rotor gyrocompass on a circulation (Koshlyakov 1959)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

from gyrodyn.errors import InputError
from gyrodyn.fields import Quantity, repr_lines, variables
from gyrodyn.models.two_rotor_gyrocompass import (
    Form,
    HighLatitudeCompass,
    TwoRotorGyrocompass,
    two_rotor_system,
)
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.solve import FloquetSolution, max_amplification, solve_floquet

__all__ = ["TwoRotorFloquet", "analyze_two_rotor"]


@dataclass(frozen=True)
class TwoRotorFloquet:
    """Result of :func:`analyze_two_rotor` for one parameter point."""

    compass: TwoRotorGyrocompass
    latitude_rad: float
    speed_m_s: float
    period_s: float
    initial_course_rad: float
    form: str
    high_latitude: HighLatitudeCompass
    solution: FloquetSolution
    half_circulation_amplification: float
    warnings: list[str] = field(default_factory=list)

    def __repr__(self) -> str:
        sol, hl = self.solution, self.high_latitude
        v = sol.verdicts().item()
        nu2, p2, Om0_sq = float(hl.nu2), float(hl.p2), float(hl.Omega0) ** 2
        inside = bool(hl.first_approximation().in_band)
        lines = [
            f"TwoRotorFloquet(form {self.form!r}: latitude {math.degrees(self.latitude_rad):.6g}"
            f" deg, speed {self.speed_m_s:.6g} m/s, T = {self.period_s:.6g} s,"
            f" course {math.degrees(self.initial_course_rad):.6g} deg)",
            f"  verdict: {v.name} ({v.value})",
            "  multipliers: " + ", ".join(f"{r:.6g}" for r in sol.multipliers),
            "  |rho|: " + ", ".join(f"{abs(r):.6g}" for r in sol.multipliers),
            f"  A1 = {float(sol.A1):.10g}, A2 = {float(sol.A2):.10g}; boundary distance "
            f"{float(sol.boundary_distance):.4g}; growth rate {float(sol.growth_rate):.6g} 1/s",
            f"  band (4.11): nu^2 = {nu2:.6g}, Omega0^2 = {Om0_sq:.6g}, p^2 = {p2:.6g} 1/s^2 "
            f"({'inside' if inside else 'outside'}); mu = {float(hl.mu):.6g}",
            *repr_lines(self, _EXTRA_QUANTITIES),
        ]
        if self.warnings:
            lines.append(f"  warnings: {len(self.warnings)} (see .warnings)")
        return "\n".join(lines)

    def to_xarray(self):
        """The analysis as an ``xarray.Dataset`` (scalars, and the dim ``multiplier``).

        The variables of :meth:`FloquetSolution.to_xarray` plus the circulation, the
        parameters of (4.5) (``nu2``, ``p2``, ``Omega0``, ``mu``, ``omega``) and the
        half-circulation amplification; every variable has ``units`` and ``long_name``.
        """
        ds = self.solution.to_xarray(())
        for name, variable in variables(self, _EXTRA_QUANTITIES).items():
            ds[name] = variable
        ds.attrs.update(
            model="two-rotor gyrocompass, Koshlyakov 1959",
            form=self.form,
            warnings="; ".join(self.warnings),
        )
        return ds

    def plot(self, *, ax=None, title: str | None = None):
        """The multipliers against the unit circle (:func:`gyrodyn.plotting.floquet.plot_multipliers`).

        Returns ``(fig, ax)``.
        """
        # plotting is a higher layer: imported here, so that analysis never needs matplotlib
        from gyrodyn.plotting.floquet import plot_multipliers

        if title is None:
            title = (
                f"two-rotor gyrocompass ({self.form}): phi = "
                f"{math.degrees(self.latitude_rad):.4g} deg, v = {self.speed_m_s:.4g} m/s, "
                f"T = {self.period_s:.4g} s"
            )
        label = self.solution.verdicts().item().name
        return plot_multipliers(self.solution.multipliers, labels=[label], ax=ax, title=title)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (the contract of ``gyrodyn floquet two-rotor --json``)."""
        sol, hl, e = self.solution, self.high_latitude, self.compass.earth
        fa = hl.first_approximation()
        nu2, p2, Om0 = float(hl.nu2), float(hl.p2), float(hl.Omega0)
        return {
            "model": "two-rotor gyrocompass, Koshlyakov 1959",
            "form": self.form,
            "system": sol.system.name,
            "latitude_rad": self.latitude_rad,
            "latitude_deg": math.degrees(self.latitude_rad),
            "speed_m_s": self.speed_m_s,
            "circulation_period_s": self.period_s,
            "initial_course_rad": self.initial_course_rad,
            "earth_rate": e.rate_rad_s,
            "earth_radius_m": e.radius_m,
            "gravity_m_s2": e.gravity_m_s2,
            "Pl_N_m": float(self.compass.pendulous_moment_N_m),
            "s_N_m": float(self.compass.spring_stiffness_N_m),
            "2B_N_m_s": float(self.compass.spin_momentum_N_m_s),
            "tuning_ratio_2Bg_over_PlRu": float(self.compass.tuning_ratio),
            "p2": p2,
            "nu2": nu2,
            "mu": float(hl.mu),
            "omega": float(hl.omega_rad_s),
            "Omega0": Om0,
            "Omega0_sq": Om0**2,
            "instability_band": {
                "lower_nu2": nu2,
                "upper_p2": p2,
                "Omega0_sq": Om0**2,
                "inside": bool(fa.in_band),
                "condition": "nu^2 < Omega0^2 < p^2 (4.11): the frozen system (4.10) has a positive root",
                "m": None if not fa.in_band else float(fa.m),
            },
            "monodromy": sol.monodromy.matrix.tolist(),
            "multipliers": [[float(r.real), float(r.imag)] for r in sol.multipliers],
            "multiplier_moduli": [float(abs(r)) for r in sol.multipliers],
            "A1": float(sol.A1),
            "A2": float(sol.A2),
            "boundary_distance": float(sol.boundary_distance),
            "characteristic_exponents": [
                [float(z.real), float(z.imag)] for z in sol.characteristic_exponents
            ],
            "stable": bool(sol.stable),
            "verdict": sol.verdicts().item().name,
            "verdict_message": sol.verdicts().item().value,
            "growth_rate_per_s": float(sol.growth_rate),
            "half_circulation_amplification": self.half_circulation_amplification,
            "checks": {
                "monodromy_status": sol.monodromy.statuses().item().name,
                "error_estimate": float(sol.monodromy.error_estimate),
                "det_minus_exp_int_trace": float(sol.monodromy.liouville_residual),
                "reciprocity_residual": float(sol.reciprocity_residual),
                "symplecticity_residual": float(sol.symplecticity_residual),
                "integrator_steps": sol.monodromy.steps,
            },
            "warnings": self.warnings,
        }


#: The quantities :meth:`TwoRotorFloquet.to_xarray` adds to those of the solution (scalars),
#: declared once; the one with a ``label`` is also a line of the repr.
_EXTRA_QUANTITIES = (
    Quantity("latitude", "deg", "latitude phi", getter=lambda r: math.degrees(r.latitude_rad)),
    Quantity("speed", "m/s", "ship speed v", getter=lambda r: r.speed_m_s),
    Quantity("circulation_period", "s", "circulation period T", getter=lambda r: r.period_s),
    Quantity("initial_course", "deg", "initial course",
             getter=lambda r: math.degrees(r.initial_course_rad)),
    Quantity("nu2", "1/s^2", "nu^2 = g/R", getter=lambda r: float(r.high_latitude.nu2)),
    Quantity("p2", "1/s^2", "p^2 = Pl s / (2B sin phi)^2",
             getter=lambda r: float(r.high_latitude.p2)),
    Quantity("Omega0", "rad/s", "Omega0 of (4.5)", getter=lambda r: float(r.high_latitude.Omega0)),
    Quantity("mu", "1", "mu = v / (R u cos phi)", getter=lambda r: float(r.high_latitude.mu)),
    Quantity("omega", "rad/s", "circulation frequency 2 pi / T",
             getter=lambda r: float(r.high_latitude.omega_rad_s)),
    Quantity(
        "half_circulation_amplification", "1",
        "max over [0, T/2] of the amplification in the energy norm (sect. 5)",
        label="half-circulation amplification",
    ),
)  # fmt: skip


def analyze_two_rotor(
    compass: TwoRotorGyrocompass,
    latitude_rad: float,
    speed_m_s: float,
    period_s: float,
    *,
    form: Form = "simplified",
    initial_course_rad: float = 0.0,
    rtol: float = 1e-10,
) -> TwoRotorFloquet:
    """Floquet analysis of the compass on successive circulations (turns to port).

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    latitude_rad, speed_m_s, period_s : float
        Latitude, ship speed and circulation period T.
    form : {"simplified", "exact", "full"}
        Which equations: (4.5), (2.3) with (3.4)/(3.5), or (1.2).
    initial_course_rad : float
        0 starts North (sect. 4), pi/2 East (3.1); the invariants do not depend on it.
    rtol : float
        Integration tolerance.

    Returns
    -------
    TwoRotorFloquet
        Warnings raised by the model (tuning (2.2), size of mu) are collected in
        ``warnings`` as well as emitted.
    """
    if not 0.0 < abs(latitude_rad) < math.pi / 2:
        raise InputError(
            "latitude", f"got {math.degrees(latitude_rad):.6g} deg",
            "0 < |latitude| < 90 deg for this analysis",
            "It sets each form beside Koshlyakov's first approximation (4.11) and measures the "
            "energy in the variables (2.1), both singular at the equator; the full form (1.2) "
            "itself holds there, and its stability chart covers the equator",
        )  # fmt: skip
    motion = Maneuver.circulation(
        latitude_rad, speed_m_s, period_s, initial_course_rad, "port", compass.earth
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        system = two_rotor_system(compass, motion, form)
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    hl = HighLatitudeCompass.from_physical(compass, motion)
    solution = solve_floquet(system, rtol=rtol)
    # every form is integrated in the coordinates x of (2.1), so the same energy norm applies
    amp, _ = max_amplification(system, period_s / 2, weights=hl.energy_weights(), rtol=rtol)
    return TwoRotorFloquet(
        compass,
        latitude_rad,
        speed_m_s,
        period_s,
        initial_course_rad,
        form,
        hl,
        solution,
        float(amp),
        [str(w.message) for w in caught],
    )
