"""Astatic gyroscope in a gimbal suspension: nutation and drift (Kuzmina 1985).

Equations of motion (Kuzmina 1985, eq. (2.1); Ishlinsky, Borzov, Stepanenko 1983)::

    I(beta) alpha'' + H cos(beta) beta' + D alpha' beta' sin(2 beta) = 0
    B0 beta''       - H cos(beta) alpha' - (D/2) alpha'^2 sin(2 beta) = 0

with ``I(beta) = A2 + (A + A1) cos^2(beta) + C1 sin^2(beta) = I0 - D cos^2(beta)``,
``I0 = A2 + C1``, ``B0 = B1 + A``, ``D = C1 - A - A1``; alpha, beta are the angles of the outer
and inner rings, H the rotor's angular momentum. They are the Lagrange equations of
``L = I(beta) alpha'^2/2 + B0 beta'^2/2 + H alpha' sin(beta)`` (the gyroscopic term up to a gauge),
so they conserve the energy ``E = I alpha'^2/2 + B0 beta'^2/2`` and the momentum
``p = I(beta) alpha' + H sin(beta)`` of the cyclic coordinate alpha. Units: SI (N m s, kg m^2, rad,
s); the paper's gram-force units are converted at the boundary.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from gyrodyn.bounds.successive import CauchyProblem
from gyrodyn.errors import InputError, NumericalError
from gyrodyn.models.gimbal_space import (
    _LOCK,
    GIMBAL_PARAMETERS,
    GRAM_FORCE_CM,
    INITIAL_CONDITIONS,
    LOCK_MARGIN_DEG,
)

# the parameter declarations are gimbal_space's (importable from here too)
__all__ = [
    "GRAM_FORCE_CM",
    "GimbalGyroscope",
    "NutationSolution",
]

_H, _I0, _B0, _D = GIMBAL_PARAMETERS
_BETA0, _ALPHA_RATE0, _BETA_RATE0 = INITIAL_CONDITIONS


@dataclass(frozen=True)
class GimbalGyroscope:
    """A gimbaled astatic gyroscope.

    Parameters
    ----------
    H_N_m_s : float
        Angular momentum of the rotor H (N m s), > 0.
    I0_kg_m2 : float
        ``A2 + C1`` (kg m^2): the moment of inertia about the outer axis at beta = 90 deg.
    B0_kg_m2 : float
        ``B1 + A`` (kg m^2): the moment of inertia about the inner axis.
    D_kg_m2 : float
        ``C1 - A - A1`` (kg m^2): ``I(beta) = I0 - D cos^2(beta)``; 0 for Kuzmina's example.
    """

    H_N_m_s: float
    I0_kg_m2: float
    B0_kg_m2: float
    D_kg_m2: float = 0.0

    def __post_init__(self) -> None:
        for p, value in zip(GIMBAL_PARAMETERS, (self.H_N_m_s, self.I0_kg_m2, self.B0_kg_m2,
                                                 self.D_kg_m2), strict=True):  # fmt: skip
            if not isinstance(value, int | float):
                raise InputError(p.name, f"got {value!r}", f"a number: {p.allowed}", p.reason)
            p.check(value)
        if self.I0_kg_m2 - self.D_kg_m2 <= 0:
            raise InputError(
                "D",
                f"{_D.display_text(self.D_kg_m2)} with I = {_I0.display_text(self.I0_kg_m2)}",
                "D < I0, so that I(beta) = I0 - D cos^2(beta) > 0 at beta = 0",
                "D = C1 - A - A1: negative moments of inertia are not physical",
            )

    @classmethod
    def from_moments(
        cls, H_N_m_s: float, A: float, A1: float, A2: float, B1: float, C1: float
    ) -> GimbalGyroscope:
        """From the rings' and rotor's moments of inertia (kg m^2), eq. (2.1) notation."""
        for name, value in (("A", A), ("A1", A1), ("A2", A2), ("B1", B1), ("C1", C1)):
            if not (math.isfinite(value) and value >= 0):
                raise InputError(name, f"got {value!r} kg m^2", "a moment of inertia >= 0")
        return cls(H_N_m_s, A2 + C1, B1 + A, C1 - A - A1)

    @classmethod
    def kuzmina1985(cls) -> GimbalGyroscope:
        """Sect. 3's gyroscope: H = 6e3 g cm s, A2 + C1 = 6, B0 = 4 g cm s^2, D = 0."""
        return cls(6e3 * GRAM_FORCE_CM, 6.0 * GRAM_FORCE_CM, 4.0 * GRAM_FORCE_CM, 0.0)

    @classmethod
    def from_space(cls, values: dict) -> GimbalGyroscope:
        """From SI values named as in :data:`GIMBAL_SPACE` (``H``, ``I``, ``B0``, ``D``)."""
        return cls(*(float(values.get(p.name, p.default)) for p in GIMBAL_PARAMETERS))

    # ------------------------------------------------------------------------------------
    def inertia(self, beta_rad: ArrayLike) -> NDArray:
        """I(beta) = I0 - D cos^2(beta) (kg m^2)."""
        return self.I0_kg_m2 - self.D_kg_m2 * np.cos(beta_rad) ** 2

    @staticmethod
    def check_beta(beta_rad: float) -> None:
        """Refuse gimbal lock: ``|beta0| <= 90 deg - LOCK_MARGIN_DEG`` (:data:`INITIAL_CONDITIONS`)."""
        _BETA0.check(beta_rad)

    # ------------------------------------------------------------------ the nutation's well
    def well(self, beta0_rad: float, alpha_rate0: float, beta_rate0: float):
        """``(s1, s2)``, the sines of the turning points of the nutation, or None where the
        well does not close (closed form, no integration).

        With s = sin(beta) the energy equation times 2 I(beta) is the quadratic
        ``q(s) = 2 E I(s) - (p - H s)^2`` (``I(s) = I0 - D + D s^2``); beta'0 = 0 makes the
        start a root. The well closes where q has two real roots and ``A = H^2 - 2 E D > 0``.
        """
        H, I0, B0, D = self.H_N_m_s, self.I0_kg_m2, self.B0_kg_m2, self.D_kg_m2
        inertia = I0 - D * math.cos(beta0_rad) ** 2
        E = 0.5 * inertia * alpha_rate0**2 + 0.5 * B0 * beta_rate0**2
        sb = math.sin(beta0_rad)
        c0 = inertia * B0 * beta_rate0**2
        b1 = 2 * E * D * sb + H * inertia * alpha_rate0
        A = H * H - 2 * E * D
        if not (math.isfinite(A) and A > 0):
            return None
        wm = b1 / A
        wh = math.sqrt(wm * wm + c0 / A)
        if not math.isfinite(wh):
            return None
        return sb + wm - wh, sb + wm + wh

    def check_initial_conditions(
        self, beta0_rad: float, alpha_rate0: float, beta_rate0: float
    ) -> None:
        """Every initial condition in its range, and the nutation closing before gimbal lock.

        The joint condition (the rates' binding bound): both turning points within
        ``|beta| <= 90 deg - LOCK_MARGIN_DEG``. It bounds the nutation energy, hence the
        rates, by about ``H^2 / I``; the message gives the allowed interval of the rate that
        dominates the energy, the other one held.

        Raises
        ------
        InputError
            Naming ``beta0``, ``alpha-rate0`` or ``beta-rate0``.
        """
        _BETA0.check(beta0_rad)
        _ALPHA_RATE0.check(alpha_rate0)
        _BETA_RATE0.check(beta_rate0)
        if alpha_rate0 == 0.0 and beta_rate0 == 0.0:
            raise InputError(
                "alpha-rate0", "both initial rates are zero (no nutation, no drift)",
                "a non-zero alpha-rate0 or beta-rate0",
            )  # fmt: skip
        if self._closes(beta0_rad, alpha_rate0, beta_rate0):
            return
        inertia = float(self.inertia(beta0_rad))
        alpha_dominates = inertia * alpha_rate0**2 >= self.B0_kg_m2 * beta_rate0**2
        p = _ALPHA_RATE0 if alpha_dominates else _BETA_RATE0
        value = alpha_rate0 if alpha_dominates else beta_rate0

        def ok(x: float) -> bool:
            ad, bd = (x, beta_rate0) if alpha_dominates else (alpha_rate0, x)
            return self._closes(beta0_rad, ad, bd)

        lo, hi = self._rate_interval(ok, p.upper)
        allowed = (
            f"{p.display_text(lo)} < {p.name} < {p.display_text(hi)} at these beta0, H, I, B0, "
            "D and the other rate"
            if lo is not None
            else f"no {p.name} at these beta0, H, I, B0, D and the other rate"
        )
        raise InputError(
            p.name,
            f"{p.display_text(value)}: the nutation reaches gimbal lock "
            f"(|beta| > {90 - LOCK_MARGIN_DEG:g} deg) or does not close",
            allowed,
            "The turning points of beta must stay inside (-90, 90) deg",
        )

    def _closes(self, beta0_rad: float, alpha_rate0: float, beta_rate0: float) -> bool:
        w = self.well(beta0_rad, alpha_rate0, beta_rate0)
        limit = math.sin(_LOCK)
        return w is not None and -limit <= w[0] and w[1] <= limit

    @staticmethod
    def _rate_interval(ok, cap: float) -> tuple[float | None, float | None]:
        """The interval of rates around 0 where ``ok`` holds (bisection on each side)."""
        if not ok(0.0):
            return None, None
        ends = []
        for sign in (-1.0, 1.0):
            good, bad = 0.0, sign * cap
            if ok(bad):
                ends.append(bad)
                continue
            for _ in range(60):
                mid = 0.5 * (good + bad)
                good, bad = (mid, bad) if ok(mid) else (good, mid)
            ends.append(good)
        return ends[0], ends[1]

    def nutation_frequency_rad_s(self, beta0_rad: float) -> float:
        """omega = H |cos(beta0)| / sqrt(I(beta0) B0) (rad/s), of the linearization (2.3)."""
        self.check_beta(beta0_rad)
        return (
            self.H_N_m_s
            * abs(math.cos(beta0_rad))
            / math.sqrt(float(self.inertia(beta0_rad)) * self.B0_kg_m2)
        )

    def nutation_period_s(self, beta0_rad: float) -> float:
        """T = 2 pi sqrt(I(beta0) B0) / (H |cos(beta0)|) (s), Kuzmina 1985, sect. 3."""
        return 2 * math.pi / self.nutation_frequency_rad_s(beta0_rad)

    def time_scale_s(self, beta0_rad: float) -> float:
        """t* = min(I(beta0), B0) / (H |cos(beta0)|) (s), Kuzmina 1985, sect. 3."""
        self.check_beta(beta0_rad)
        return min(float(self.inertia(beta0_rad)), self.B0_kg_m2) / (
            self.H_N_m_s * abs(math.cos(beta0_rad))
        )

    def rhs(self, t: float, y: NDArray) -> NDArray:
        """d/dt of ``(alpha, beta, alpha', beta')``, eq. (2.1) solved for the accelerations."""
        _, b, ad, bd = y
        H, D = self.H_N_m_s, self.D_kg_m2
        c, s2 = np.cos(b), np.sin(2 * b)
        add = -(H * c * bd + D * s2 * ad * bd) / self.inertia(b)
        bdd = (H * c * ad + 0.5 * D * s2 * ad**2) / self.B0_kg_m2
        return np.array([ad, bd, add, bdd])

    def energy_J(self, y: ArrayLike) -> NDArray:
        """E = I(beta) alpha'^2/2 + B0 beta'^2/2 (J), conserved."""
        y = np.asarray(y, dtype=float)
        return 0.5 * self.inertia(y[..., 1]) * y[..., 2] ** 2 + 0.5 * self.B0_kg_m2 * y[..., 3] ** 2

    def momentum_N_m_s(self, y: ArrayLike) -> NDArray:
        """p = I(beta) alpha' + H sin(beta) (N m s), conserved (alpha is cyclic)."""
        y = np.asarray(y, dtype=float)
        return self.inertia(y[..., 1]) * y[..., 2] + self.H_N_m_s * np.sin(y[..., 1])

    def nutation_amplitude_rad(
        self, beta0_rad: float, alpha_rate0: float, beta_rate0: float
    ) -> float:
        """Amplitude a of beta's nutation to first order (rad).

        ``a^2 = I (I alpha'0^2 + B0 beta'0^2) / (H cos beta0)^2``, from x^(1) of sect. 2.
        """
        self.check_beta(beta0_rad)
        inertia = float(self.inertia(beta0_rad))
        energy2 = inertia * alpha_rate0**2 + self.B0_kg_m2 * beta_rate0**2
        return math.sqrt(inertia * energy2) / (self.H_N_m_s * abs(math.cos(beta0_rad)))

    def magnus_drift_rad_s(self, beta0_rad: float, alpha_rate0: float, beta_rate0: float) -> float:
        """Mean drift rate of alpha caused by nutation, to second order in the rates (rad/s).

        Averaging (derived in docs/kuzmina1985.md; for D = 0 the classical Magnus formula)::

            <alpha'> = -sin(beta0) (I alpha'0^2 + B0 beta'0^2) / (2 H cos^2 beta0)
                       * (1 + D cos^2(beta0) / I),      I = I(beta0)

        (the last factor is I0 / I(beta0))

        i.e. minus the nutation energy times tan(beta0) / (H cos(beta0)).
        """
        self.check_beta(beta0_rad)
        inertia = float(self.inertia(beta0_rad))
        s, c2 = math.sin(beta0_rad), math.cos(beta0_rad) ** 2
        energy2 = inertia * alpha_rate0**2 + self.B0_kg_m2 * beta_rate0**2
        return -s * energy2 / (2 * self.H_N_m_s * c2) * (1 + self.D_kg_m2 * c2 / inertia)

    def scaled_problem(self, beta0_rad: float, time_scale_s: float | None = None) -> CauchyProblem:
        """System (2.2) in tau = t / t*: x = (alpha - alpha0, beta - beta0, t* alpha', t* beta').

        ``x1' = x3, x2' = x4,
        x3' = -x4 [t* H cos(b) + D sin(2b) x3] / I(b),
        x4' = x3 [t* H cos(b) + (D/2) sin(2b) x3] / B0``, b = beta0 + x2 (prime: d/dtau).
        """
        self.check_beta(beta0_rad)
        ts = self.time_scale_s(beta0_rad) if time_scale_s is None else time_scale_s
        x1, x2, x3, x4 = sp.symbols("x1:5")
        b = sp.Float(beta0_rad, 30) + x2
        H, I0, B0, D = (sp.Float(v, 30) for v in (self.H_N_m_s, self.I0_kg_m2, self.B0_kg_m2,
                                                   self.D_kg_m2))  # fmt: skip
        inertia = I0 - D * sp.cos(b) ** 2
        tH = sp.Float(ts, 30) * H
        rhs = sp.Matrix(
            [
                x3,
                x4,
                -x4 * (tH * sp.cos(b) + D * sp.sin(2 * b) * x3) / inertia,
                x3 * (tH * sp.cos(b) + D / 2 * sp.sin(2 * b) * x3) / B0,
            ]
        )
        return CauchyProblem((x1, x2, x3, x4), rhs, name="Kuzmina 1985, (2.2)")

    def linear_parameters(self, beta0_rad: float) -> tuple[float, float, float]:
        """``(t*, omega, k)`` of the Cauchy matrix (2.4): omega = t* H cos(beta0)/sqrt(I B0),
        k = sqrt(I/B0) (omega is the nutation frequency in units of 1/t*)."""
        ts = self.time_scale_s(beta0_rad)
        inertia = float(self.inertia(beta0_rad))
        omega = ts * self.H_N_m_s * math.cos(beta0_rad) / math.sqrt(inertia * self.B0_kg_m2)
        return ts, omega, math.sqrt(inertia / self.B0_kg_m2)

    def cauchy_matrix(self, beta0_rad: float, sigma, *, balls: bool = False):
        """Cauchy matrix U(tau, s) = Phi(tau - s) of the linearization (2.3), closed form (2.4).

        ``sigma = tau - s`` in units of t*; with ``balls=True`` sigma is an arb/acb ball and the
        entries are balls (rigorous), else NumPy (broadcast over sigma, shape (..., 4, 4)).
        """
        _, omega, k = self.linear_parameters(beta0_rad)
        if balls:
            from flint import arb

            w, kk = arb(omega), arb(k)
            c, s = (w * sigma).cos(), (w * sigma).sin()
            zero, one = arb(0) * sigma, arb(1) + arb(0) * sigma
        else:
            w, kk = omega, k
            sigma = np.asarray(sigma, dtype=float)
            c, s = np.cos(w * sigma), np.sin(w * sigma)
            zero, one = np.zeros_like(sigma), np.ones_like(sigma)
        rows = [
            [one, zero, s / w, -(1 - c) / (w * kk)],
            [zero, one, kk * (1 - c) / w, s / w],
            [zero, zero, c, -s / kk],
            [zero, zero, kk * s, c],
        ]
        if balls:
            return rows
        return np.moveaxis(np.array(rows), (0, 1), (-2, -1))

    def simulate(
        self,
        beta0_rad: float,
        alpha_rate0: float,
        beta_rate0: float,
        t_end_s: float,
        *,
        alpha0_rad: float = 0.0,
        rtol: float = 1e-13,
        atol: float = 1e-16,
        method: str = "DOP853",
        t_eval: ArrayLike | None = None,
        max_evaluations: int | None = None,
        events=None,
    ):
        """Integrate (2.1) from the given initial state; returns SciPy's solution object.

        Parameters
        ----------
        max_evaluations : int, optional
            Most evaluations of the right side: bounds the time of the integration;
            :class:`~gyrodyn.errors.NumericalError` beyond it.
        events : callable, optional
            Passed to :func:`scipy.integrate.solve_ivp`.
        """
        self.check_beta(beta0_rad)
        y0 = np.array([alpha0_rad, beta0_rad, alpha_rate0, beta_rate0], dtype=float)
        fun = self.rhs
        if max_evaluations is not None:
            count = [0]

            def fun(t, y):
                count[0] += 1
                if count[0] > max_evaluations:
                    raise NumericalError(
                        f"integrating (2.1) over {t_end_s:.6g} s with {method} needed more than "
                        f"{max_evaluations} evaluations (stopped at t = {t:.6g} s)",
                        "The nutation spends long near gimbal lock: try beta0 farther from "
                        "90 deg or smaller rates",
                    )
                return self.rhs(t, y)

        return solve_ivp(
            fun, (0.0, t_end_s), y0, method=method, rtol=rtol, atol=atol,
            t_eval=t_eval, dense_output=t_eval is None, events=events,
        )  # fmt: skip

    def nutation(self, beta0_rad: float, alpha_rate0: float, beta_rate0: float):
        """The true (nonlinear) nutation: period, turning points and drift per period.

        By the two first integrals, beta moves in the effective potential
        ``U(beta) = (p - H sin beta)^2 / (2 I(beta))``: ``B0 beta'^2/2 = E - U(beta)``, between the
        turning points ``beta_min < beta_max``. Period and the advance of alpha per period are
        quadratures, ``P = 2 int dbeta / beta'`` and ``Delta alpha = 2 int alpha'(beta) dbeta /
        beta'``, evaluated with beta = mid + half sin(theta), which removes the endpoint
        singularities.
        """
        self.check_beta(beta0_rad)
        y0 = np.array([0.0, beta0_rad, alpha_rate0, beta_rate0])
        E, p = float(self.energy_J(y0)), float(self.momentum_N_m_s(y0))
        H, B0 = self.H_N_m_s, self.B0_kg_m2
        if E == 0.0:
            raise InputError("initial rates", "both are zero", "a non-zero initial rate")

        def kinetic(b):  # B0 beta'^2 / 2 as a function of beta
            return E - (p - H * math.sin(b)) ** 2 / (2 * float(self.inertia(b)))

        # beta_c (alpha' = 0) lies inside the well; search outwards for the turning points.
        beta_c = math.asin(max(-1.0, min(1.0, p / H)))
        width = math.sqrt(2 * E * float(self.inertia(beta_c))) / (H * abs(math.cos(beta_c)))
        lo = hi = None
        for scale in (1.5, 3.0, 6.0, 12.0):
            a_try, b_try = beta_c - scale * width - 1e-12, beta_c + scale * width + 1e-12
            if kinetic(a_try) < 0 and kinetic(b_try) < 0:
                lo = brentq(kinetic, a_try, beta_c, xtol=1e-15, rtol=1e-15)
                hi = brentq(kinetic, beta_c, b_try, xtol=1e-15, rtol=1e-15)
                break
        if lo is None or abs(math.cos(lo)) < 1e-6 or abs(math.cos(hi)) < 1e-6:
            raise InputError(
                "initial rates",
                "the nutation reaches gimbal lock (beta = +-90 deg) or does not close",
                "rates small enough that beta stays within (-90, 90) deg",
            )
        mid, half = (lo + hi) / 2, (hi - lo) / 2

        def rate(theta):
            b = mid + half * math.sin(theta)
            return b, math.sqrt(max(2 * kinetic(b) / B0, 0.0))

        def dt(theta):
            _, bd = rate(theta)
            return half * math.cos(theta) / bd if bd > 0 else 0.0

        def dalpha(theta):
            b, bd = rate(theta)
            ad = (p - H * math.sin(b)) / float(self.inertia(b))
            return ad * half * math.cos(theta) / bd if bd > 0 else 0.0

        # Near the turning points E - U(beta) is a difference of nearly equal numbers: the
        # integrands carry a relative noise ~1e-16 / (pi/2 - |theta|)^2, hence 1e-10.
        lim = math.pi / 2
        period = 2 * quad(dt, -lim, lim, epsabs=0, epsrel=1e-10, limit=200)[0]
        scale = abs(alpha_rate0) * period + abs(beta_rate0) * period
        advance = 2 * quad(dalpha, -lim, lim, epsabs=1e-10 * scale, epsrel=1e-10, limit=200)[0]
        return NutationSolution(period, advance, lo, hi, beta_c, E, p)


@dataclass(frozen=True)
class NutationSolution:
    """The nonlinear nutation found by quadrature (:meth:`GimbalGyroscope.nutation`).

    Attributes
    ----------
    period_s : float
        True nutation period (s).
    alpha_advance_rad : float
        Change of alpha over one period (rad); the mean drift rate is the ratio.
    beta_min_rad, beta_max_rad, beta_center_rad : float
        Turning points, and the angle where alpha' = 0.
    energy_J, momentum_N_m_s : float
        The first integrals.
    """

    period_s: float
    alpha_advance_rad: float
    beta_min_rad: float
    beta_max_rad: float
    beta_center_rad: float
    energy_J: float
    momentum_N_m_s: float

    @property
    def mean_drift_rad_s(self) -> float:
        """Mean rate of alpha over one true nutation period (rad/s)."""
        return self.alpha_advance_rad / self.period_s
