"""A(t) of the two-rotor gyrocompass on any manoeuvre (Koshlyakov 1959).

:func:`two_rotor_coefficients` builds the coefficients of the perturbed-motion equations of
any form (:class:`TwoRotorCoefficients`) along any manoeuvre, periodic or not;
:func:`two_rotor_system` wraps them for Floquet analysis of a periodic one. The forms are
described in :mod:`gyrodyn.models.two_rotor_gyrocompass`.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.errors import ApproximationWarning, InputError, TuningWarning
from gyrodyn.models.two_rotor_gyrocompass.compass import (
    _MU_LIMIT,
    _TUNING_TOLERANCE,
    Form,
    TwoRotorGyrocompass,
    _check_transformable_latitude,
)
from gyrodyn.models.two_rotor_gyrocompass.equations import (
    full_matrix,
    symplectic_form_full,
    symplectic_form_tuned,
    tuned_matrix,
)
from gyrodyn.models.two_rotor_gyrocompass.formulas import (
    NUMPY_MATH,
    absolute_speed,
    cos_eps0_tuned,
    darboux_rate,
    high_latitude_sin2_eps0,
    simplified_darboux_rate,
    sin2_eps0,
    sin2_eps0_tuned,
    tuned_kinematics,
)
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.floquet import LinearPeriodicSystem

__all__ = ["TwoRotorCoefficients", "two_rotor_coefficients", "two_rotor_system"]


def _period_of(motion: Maneuver) -> NDArray:
    period = motion.period_s
    if period is None or np.any(~np.isfinite(np.asarray(period))):
        raise InputError(
            "manoeuvre",
            "the velocity history is not periodic",
            "a periodic manoeuvre (a circulation, or Maneuver.sequence(..., repeat=True))",
            "Floquet theory needs periodic coefficients; for constant coefficients use the "
            "characteristic equation (2.5)",
        )
    return np.asarray(period, dtype=float)


def _speed_limits(
    compass: TwoRotorGyrocompass, motion: Maneuver, tuned: bool
) -> tuple[NDArray, NDArray]:
    """sin^2(eps0) at the initial latitude's largest absolute speed, and the largest ship
    speed, per point (:meth:`Maneuver.speed_maxima`).

    Raises if cos(eps0) of (1.1) reaches 1 anywhere: the compass then has no equilibrium.
    """
    e = compass.earth
    ship_speed, V = motion.speed_maxima()
    cos_e = cos_eps0_tuned(V, e.rate_rad_s, e.radius_m) if tuned else compass.cos_eps0(V)
    worst = float(np.max(cos_e))
    if worst >= 1.0:
        ceiling = (
            np.asarray(e.equatorial_speed_m_s) if tuned
            else np.asarray(compass.spin_momentum_N_m_s) * e.gravity_m_s2
            / np.asarray(compass.pendulous_moment_N_m)
        )  # fmt: skip
        ceiling_m_s = float(np.min(ceiling))
        limit = "V < R u (eq. (1.1) with (2.2))" if tuned else f"V < 2Bg/Pl = {ceiling_m_s:.6g} m/s"
        raise InputError(
            "ship speed",
            f"cos(eps0) = Pl V/(2Bg) reaches {worst:.6g} > 1 in (1.1) (absolute speed V up to "
            f"{float(np.max(V)):.6g} m/s): the rotors cannot settle, the compass has no equilibrium",
            limit,
            _speed_advice(float(np.max(V)), float(np.max(ship_speed)), ceiling_m_s, tuned),
        )
    return sin2_eps0(cos_e), ship_speed


def _speed_advice(V_m_s: float, ship_m_s: float, ceiling_m_s: float, tuned: bool) -> str:
    """What to change when V = |v_ship + R u cos(phi) East| passes the ceiling of (1.1).

    The advice fits the term that dominates V: where the Earth's own part R u cos(phi) (near
    the equator) leaves no room below the ceiling, no ship speed helps.
    """
    earth = max(V_m_s - ship_m_s, 0.0)  # V's part that the Earth's rotation gives
    room = ceiling_m_s - earth
    compass = "a higher latitude" if tuned else "increase 2B / decrease Pl, or a higher latitude"
    if room <= 0.0:
        return (
            f"V is the Earth's rotation R u cos(phi) = {earth:.6g} m/s here, alone beyond the "
            f"limit: no ship speed helps; {compass}"
        )
    slower = f"a ship speed below {room:.4g} m/s ({room * 3600 / 1852:.4g} kn)"
    if earth >= ship_m_s:
        return (
            f"V is dominated by the Earth's rotation R u cos(phi) = {earth:.6g} m/s, which "
            f"leaves room for {slower}; or {compass}"
        )
    return f"Reduce the ship speed (to {slower}), or increase 2B / decrease Pl"


def _check_form(form: str) -> None:
    if form not in ("simplified", "exact", "full"):
        raise InputError("form", f"got {form!r}", "simplified, exact or full")


@dataclass(frozen=True)
class TwoRotorCoefficients:
    """The coefficients of the perturbed-motion equations along any manoeuvre.

    Built by :func:`two_rotor_coefficients`; the manoeuvre need not be periodic. The system is
    ``x' = A(t) x`` in the state of the chosen form (package docstring): ``x`` of (2.1) for
    "exact" and "simplified", the equivalent scaling ``z`` of (1.2) for "full".

    Attributes
    ----------
    compass : TwoRotorGyrocompass
    form : {"simplified", "exact", "full"}
    latitude0_rad : ndarray
        The latitude phi0 at t = 0 at which (2.1) scales the state (rad).
    matrix : callable
        ``t -> A(t)`` (t in s), shape ``(*batch_shape, 4, 4)``.
    darboux_rate_rad_s : callable
        ``t -> Omega(t)`` (rad/s) as it enters A(t): (1.3) for "full" and "exact", its
        leading term (4.3) for "simplified".
    sin2_eps0 : callable
        ``t -> sin^2(eps0(t))``: (1.1) for "full", (1.1) with (2.2) for "exact",
        sin^2(phi0) (4.4) for "simplified".
    absolute_speed_m_s : callable
        ``t -> V(t)`` (m/s) of (1.1) as the form uses it (R u cos(phi0) for "simplified").
    symplectic_form : ndarray, shape (..., 4, 4)
        J with ``A^T J + J A = 0``.
    name : str
    harmonics : int or None
        See :attr:`LinearPeriodicSystem.harmonics`.
    fourier : callable or None
        See :attr:`LinearPeriodicSystem.fourier` ("simplified", where A is affine in Omega).
    """

    compass: TwoRotorGyrocompass
    form: str
    latitude0_rad: NDArray
    matrix: Callable[[ArrayLike], NDArray]
    darboux_rate_rad_s: Callable[[ArrayLike], NDArray]
    sin2_eps0: Callable[[ArrayLike], NDArray]
    absolute_speed_m_s: Callable[[ArrayLike], NDArray]
    symplectic_form: NDArray
    name: str
    harmonics: int | None = None
    fourier: Callable[[], tuple[NDArray, NDArray, NDArray]] | None = None

    @property
    def nu2(self) -> float:
        """nu^2 = g/R (s^-2), eq. (2.4)."""
        return self.compass.earth.schuler_frequency_sq

    def p2(self, t: ArrayLike) -> NDArray:
        """p^2(t) = Pl s / (2B sin eps0(t))^2 (s^-2), eq. (2.4)."""
        return self.compass.p2(self.sin2_eps0(t))

    def state_scaling(self, t: ArrayLike) -> NDArray:
        """``x = scaling * (alpha, beta, gamma, delta)``, shape ``(*shape, 4)``, eq. (2.1).

        ``(V / (R u cos phi0), 1, 1, sin(eps0) / sin(phi0))``; identically 1 for "simplified"
        (V = R u cos(phi), sin(eps0) = sin(phi), (4.4)).
        """
        e = self.compass.earth
        phi0 = self.latitude0_rad
        if self.form == "simplified":
            first = last = np.ones(np.broadcast_shapes(np.shape(t), phi0.shape))
        else:
            first = self.absolute_speed_m_s(t) / (e.equatorial_speed_m_s * np.cos(phi0))
            # eps0 lies in (0, pi/2) by (1.1); sin(phi0) carries the hemisphere, as in (2.1)
            last = np.sqrt(self.sin2_eps0(t)) / np.sin(phi0)
        return np.stack(np.broadcast_arrays(first, 1.0, 1.0, last), axis=-1)


def _coefficients(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form,
    track_latitude: bool,
    stacklevel: int,
) -> TwoRotorCoefficients:
    """:func:`two_rotor_coefficients`; ``stacklevel`` makes the warnings name the user's line."""
    _check_form(form)
    if form == "full":
        return _full(compass, motion, track_latitude)
    _check_transformable_latitude(motion.latitude0_rad)
    kappa = np.asarray(compass.tuning_ratio).ravel()
    worst = float(kappa[np.argmax(np.abs(kappa - 1))])
    if abs(worst - 1) > _TUNING_TOLERANCE:
        warnings.warn(
            f"the tuning condition (2.2) 2Bg = Pl R u does not hold: 2Bg/(Pl R u) = {worst:.6g}; "
            f"the transformed {form} form ((2.3)/(4.5)) is then only approximate, to "
            f"O(|2Bg/(Pl R u) - 1|); the full form integrates the exact equations (1.2)",
            TuningWarning,
            stacklevel=stacklevel,
        )
    if form == "simplified":
        return _simplified(compass, motion, stacklevel + 1)
    return _exact(compass, motion)


def _simplified(
    compass: TwoRotorGyrocompass, motion: Maneuver, stacklevel: int
) -> TwoRotorCoefficients:
    """(4.5): p from sin(eps0) = sin(phi0) (4.4), Omega = a_N / (R u cos(phi0)) (4.3)."""
    e = compass.earth
    phi0 = motion.latitude0_rad
    u, R = e.rate_rad_s, e.radius_m
    nu2 = e.schuler_frequency_sq
    sin2 = high_latitude_sin2_eps0(phi0, NUMPY_MATH)
    _, ship_speed = _speed_limits(compass, motion, tuned=True)
    p2 = compass.p2(sin2)
    mu = float(np.max(ship_speed / (e.equatorial_speed_m_s * np.cos(phi0))))
    if mu > _MU_LIMIT:
        warnings.warn(
            f"mu = v/(R u cos(phi)) reaches {mu:.3g} > {_MU_LIMIT}: the simplified form "
            "(4.5) drops O(mu^2) terms; the exact form (2.3) keeps them",
            ApproximationWarning,
            stacklevel=stacklevel,
        )

    def Omega_of(t):
        a_n, _ = motion.acceleration(t)
        return simplified_darboux_rate(phi0, a_n, u, R, NUMPY_MATH)

    def A(t):
        return tuned_matrix(phi0, u, nu2, p2, Omega_of(t))

    def sin2_of(t):
        return np.broadcast_to(sin2, np.broadcast_shapes(np.shape(t), np.shape(sin2)))

    def V_of(t):
        V0 = e.equatorial_speed_m_s * np.cos(phi0)
        return np.broadcast_to(V0, np.broadcast_shapes(np.shape(t), np.shape(V0)))

    def fourier():  # A(t) is affine in Omega(t)
        from gyrodyn.stability.taylor import affine_fourier

        zero = 0.0 * np.asarray(_period_of(motion))
        base = tuned_matrix(phi0, u, nu2, p2, zero)
        direction = tuned_matrix(phi0, u, nu2, p2, zero + 1.0) - base
        return affine_fourier(base, direction, Omega_of, _period_of(motion), motion.harmonics)

    return TwoRotorCoefficients(
        compass, "simplified", np.asarray(phi0, dtype=float), A, Omega_of, sin2_of, V_of,
        symplectic_form_tuned(phi0), "Koshlyakov 1959 (4.5), simplified",
        # A(t) is affine in a_N(t): as many harmonics as the manoeuvre's velocity
        motion.harmonics, fourier if motion.harmonics is not None else None,
    )  # fmt: skip


def _exact(compass: TwoRotorGyrocompass, motion: Maneuver) -> TwoRotorCoefficients:
    """(2.3) with (3.4)/(3.5): sin^2(eps0) by (1.1) with (2.2), Omega of (1.3)/(3.3)."""
    e = compass.earth
    phi0 = motion.latitude0_rad
    u, R = e.rate_rad_s, e.radius_m
    nu2 = e.schuler_frequency_sq
    _speed_limits(compass, motion, tuned=True)

    def A(t):  # sin^2(eps0), Omega: one state evaluation
        sin2, Omega = tuned_kinematics(phi0, *motion.kinematics(t), u, R, NUMPY_MATH)
        return tuned_matrix(phi0, u, nu2, compass.p2(sin2), Omega)

    def V_of(t):
        v_n, v_e, _, _ = motion.kinematics(t)
        return absolute_speed(phi0, v_n, v_e, u, R, NUMPY_MATH)

    def sin2_of(t):
        v_n, v_e, _, _ = motion.kinematics(t)
        return sin2_eps0_tuned(phi0, v_n, v_e, u, R, NUMPY_MATH)

    def Omega_of(t):
        return darboux_rate(phi0, *motion.kinematics(t), u, R, NUMPY_MATH)

    return TwoRotorCoefficients(
        compass, "exact", np.asarray(phi0, dtype=float), A, Omega_of, sin2_of, V_of,
        symplectic_form_tuned(phi0), "Koshlyakov 1959 (2.3) with (3.4)/(3.5)",
    )  # fmt: skip


def _full(
    compass: TwoRotorGyrocompass, motion: Maneuver, track_latitude: bool
) -> TwoRotorCoefficients:
    """(1.2), scaled to z = D y: sin^2(eps0) by (1.1), Omega of (1.3), at the ship's current
    latitude if ``track_latitude``."""
    e = compass.earth
    phi0 = motion.latitude0_rad
    u, R = e.rate_rad_s, e.radius_m
    _speed_limits(compass, motion, tuned=False)

    # z = D y with the constant scaling of (2.1) at the initial point: the state is then
    # comparable with x of the other forms and the error control sees balanced entries. The
    # scaling is a similarity (no multiplier depends on it); at the equator, where (2.1) is
    # singular but (1.2) is not, sin(phi0) = 0 gives way to 1.
    sin_phi0 = np.sin(phi0)
    sin_phi0 = np.where(sin_phi0 == 0.0, 1.0, sin_phi0)
    d = np.stack(
        np.broadcast_arrays(
            1.0 / (e.equatorial_speed_m_s * np.cos(phi0)),
            1.0,
            1.0,
            1.0 / (np.asarray(compass.spin_momentum_N_m_s) * sin_phi0),
        ),
        axis=-1,
    )
    d_ratio = d[..., :, None] / d[..., None, :]

    last = [(None, None)]  # (t, kin(t)) of the last scalar time
    last_array = [(None, None)]  # (a copy of t, kin(t)) of the last array of times

    def kin(t):  # V (1.1), sin^2(eps0), Omega (1.3): one state evaluation per call
        # an integrator asks A(t), V(t) and Omega(t) at the same t: evaluate it once
        if np.ndim(t) == 0:
            key = float(t)
            if last[0][0] == key:
                return last[0][1]
        else:  # a batch of times (a batched integration): compared by value, not identity
            key = np.array(t, dtype=float)
            seen = last_array[0][0]
            if seen is not None and seen.shape == key.shape and np.array_equal(seen, key):
                return last_array[0][1]
        v_n, v_e, a_n, a_e, lat_t = motion.kinematics_and_latitude(t)
        lat = lat_t if track_latitude else phi0
        V = absolute_speed(lat, v_n, v_e, u, R, NUMPY_MATH)
        sin2 = sin2_eps0(compass.cos_eps0(V))
        out = V, sin2, darboux_rate(lat, v_n, v_e, a_n, a_e, u, R, NUMPY_MATH)
        (last if np.ndim(t) == 0 else last_array)[0] = (key, out)
        return out

    def A(t):
        _, sin2, Omega = kin(t)
        return full_matrix(compass, sin2, Omega) * d_ratio

    def V_of(t):
        return kin(t)[0]

    def sin2_of(t):
        return kin(t)[1]

    def Omega_of(t):
        return kin(t)[2]

    J = symplectic_form_full(compass) / (d[..., :, None] * d[..., None, :])
    return TwoRotorCoefficients(
        compass, "full", np.asarray(phi0, dtype=float), A, Omega_of, sin2_of, V_of, J,
        "Koshlyakov 1959 (1.2), full",
    )  # fmt: skip


def two_rotor_coefficients(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form = "exact",
    *,
    track_latitude: bool = False,
) -> TwoRotorCoefficients:
    """A(t) of the perturbed-motion equations on any manoeuvre, periodic or not.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    motion : Maneuver
    form : {"simplified", "exact", "full"}
        (4.5), (2.3) with (3.4)/(3.5), or (1.2); see the package docstring.
    track_latitude : bool
        For ``form="full"`` only: evaluate Omega(t) and V(t) at the ship's current latitude
        instead of its initial one.

    Raises
    ------
    InputError
        Unknown form; latitude 0 or +-90 deg for the transformed forms; a ship so fast that
        cos(eps0) of (1.1) reaches 1 (the compass has no equilibrium).

    Warns
    -----
    TuningWarning
        ``form`` is "simplified" or "exact" and (2.2) does not hold to 1e-6.
    ApproximationWarning
        ``form="simplified"`` with mu > 0.3.
    """
    return _coefficients(compass, motion, form, track_latitude, stacklevel=3)


def two_rotor_system(
    compass: TwoRotorGyrocompass,
    motion: Maneuver,
    form: Form = "exact",
    *,
    track_latitude: bool = False,
) -> LinearPeriodicSystem:
    """The perturbed-motion equations of the two-rotor gyrocompass on a periodic manoeuvre.

    Parameters
    ----------
    compass : TwoRotorGyrocompass
    motion : Maneuver
        A periodic manoeuvre (``period_s`` finite).
    form : {"simplified", "exact", "full"}
        (4.5), (2.3) with (3.4)/(3.5), or (1.2); see the package docstring.
    track_latitude : bool
        For ``form="full"`` only: evaluate Omega(t) at the ship's current latitude instead of
        its initial one.

    Warns
    -----
    TuningWarning
        ``form`` is "simplified" or "exact" and (2.2) does not hold to 1e-6.
    ApproximationWarning
        ``form="simplified"`` with mu > 0.3.

    See Also
    --------
    two_rotor_coefficients : the same A(t) on any manoeuvre.
    simulate_two_rotor : integrate it along a voyage.
    """
    _check_form(form)
    period = _period_of(motion)
    c = _coefficients(compass, motion, form, track_latitude, stacklevel=3)
    return LinearPeriodicSystem(
        c.matrix, period, 4, c.symplectic_form, c.name, c.harmonics, fourier=c.fourier
    )
