"""Guaranteed (ball-arithmetic) enclosures of the drift of a gimbaled gyroscope (Kuzmina 1985).

Two quantities of :func:`gyrodyn.analysis.gimbal_drift.analyze_gimbal_drift`, now enclosed
rigorously with python-flint balls:

* ``drift_over_T_enclosure``: ``(alpha(T) - alpha0)/T`` at ``T = 2 pi sqrt(I(beta0) B0) /
  (H |cos beta0|)``, the period of the first approximation (Kuzmina 1985, sect. 3). Equations
  (2.1) are integrated by the validated interval Taylor method
  :func:`gyrodyn.bounds.validated.ode.enclose_flow` in the time ``sigma = t / T``, with the
  scaled rates ``u = T alpha'``, ``v = T beta'``::

      alpha_sigma = u,   beta_sigma = v,
      u_sigma = -(T H cos(beta) v + D sin(2 beta) u v) / I(beta),
      v_sigma = (T H cos(beta) u + (D/2) sin(2 beta) u^2) / B0.

  T is a ball computed from the parameters and enters as a *parameter* of this system, the
  end time being exactly ``sigma = 1``: the flow enclosure holds for every parameter in its
  ball, hence ``alpha(T)`` is enclosed for every T in T's ball (no separate step over
  ``[T.lower(), T.upper()]`` is needed).

* ``mean_drift_enclosure``: ``Delta alpha / P`` over the true nutation period P. With
  ``s = sin(beta)`` the energy equation ``B0 beta'^2 / 2 = E - (p - H s)^2 / (2 I)`` becomes
  ``B0 I(s) cos^2(beta) beta'^2 = A (s - s1)(s2 - s)``, where ``I(s) = I0 - D + D s^2``,
  ``A = H^2 - 2 E D`` and ``s1 < s2`` are the sines of the turning points, the two roots of
  the quadratic ``q(s) = 2 E I(s) - (p - H s)^2``. The substitution ``s = sm - sh cos(pi u)``
  (``sm``, ``sh`` the centre and half-width of ``[s1, s2]``; u from 0 to 1 is half a period)
  turns ``sqrt((s - s1)(s2 - s))`` into ``sh sin(pi u)`` identically, so the integrands::

      P       = 2 pi int_0^1 sqrt(B0 I(s) / (A (1 - s^2))) du
      Delta a = 2 pi int_0^1 (p - H s) sqrt(B0 / (A I(s) (1 - s^2))) du

  are analytic with exact end points, and ``acb.integral`` encloses them; ``sm``, ``sh`` enter
  as balls, so no division by the (uncertain) distance to a turning point ever occurs. The
  turning points are proved by the interval Newton method on the energy equation in beta,
  ``f(beta) = 2 E I(beta) - (p - H sin beta)^2 = 0``: ``0 not in f'(X)`` and
  ``N(X) = m - f(m)/f'(X)`` inside X prove a unique root in X; two disjoint such balls in
  (-90, 90) deg carry both roots of the quadratic q, hence the whole well. (This is the
  substitution of :meth:`GimbalGyroscope.nutation` with the singular factor taken out
  algebraically, which ball arithmetic needs: its ``beta = mid + half sin(theta)`` divides
  ``E - U(beta)`` by a vanishing quantity at the end points.)

With ``beta0_rad = (lo, hi)`` the mean drift is enclosed for every beta0 of the box, by
adaptive bisection into pieces, each evaluated with beta0 as a ball.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field

from flint import acb, arb, ctx

from gyrodyn.bounds.validated.decimals import decimal_interval
from gyrodyn.bounds.validated.ode import EnclosureError, EnclosureStatus, enclose_flow
from gyrodyn.errors import InputError
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope

__all__ = [
    "MAX_FLOW_STEPS",
    "MeanDriftPiece",
    "ValidatedGimbalDrift",
    "validated_gimbal_drift",
]


#: Most steps of one validated Taylor integration over T (Kuzmina's example takes 8; 754 at
#: beta0 = 89 deg, alpha'0 = -8/s, about 5 s at 106 bits): bounds the time near gimbal lock.
#: More steps than this do not come from the precision, so the ladder stops there; the whole
#: ladder of precisions gets twice this many steps.
MAX_FLOW_STEPS = 1000


def _hull(balls) -> arb:
    out = balls[0]
    for b in balls[1:]:
        out = out.union(b)
    return out


def _width(x: arb | None) -> float:
    """Upper bound of the width of x (nan where x is None or not finite)."""
    if x is None or not x.is_finite():
        return math.nan
    # 2 rad, independent of the working precision (rad is a short float; nudged up)
    return math.nextafter(2 * float(x.rad()), math.inf)


# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MeanDriftPiece:
    """The mean drift enclosed for every beta0 of one piece of the box.

    Attributes
    ----------
    beta0_rad : tuple of float
        The piece ``[lo, hi]`` (rad); ``lo == hi`` for a point.
    mean_drift : arb
        Enclosure of ``Delta alpha / P`` (rad/s), for every beta0 of the piece; non-finite
        where the turning points could not be proved.
    period : arb
        Enclosure of the true nutation period P (s).
    advance : arb
        Enclosure of the change of alpha over P (rad).
    beta_min, beta_max : arb
        Enclosures of the turning points (rad).
    """

    beta0_rad: tuple[float, float]
    mean_drift: arb
    period: arb
    advance: arb
    beta_min: arb
    beta_max: arb


@dataclass(frozen=True)
class ValidatedGimbalDrift:
    """Results of :func:`validated_gimbal_drift` (SI units; rates in rad/s = the paper's 1/s).

    Attributes
    ----------
    beta0_rad : tuple of float
        ``(lo, hi)`` of the initial inner-ring angle (rad); equal for a point.
    alpha_rate0, beta_rate0 : float
        Initial rates (rad/s).
    T : arb or None
        Ball of the period of the first approximation (s); None for a box.
    drift_over_T_enclosure : arb or None
        Guaranteed enclosure of ``(alpha(T) - alpha0)/T`` (rad/s); None for a box or where the
        flow could not be enclosed (see ``drift_over_T_note``).
    drift_over_T_note : str
        How the drift over T was obtained, or why it is missing.
    flow_steps : int or None
        Steps of the validated Taylor integrator.
    mean_drift_enclosure : arb
        Guaranteed enclosure of the mean drift over the true nutation period (rad/s), for
        every beta0 of the box (the hull of ``pieces``).
    true_period_enclosure, alpha_advance_enclosure : arb
        Hulls of the true period (s) and of the advance of alpha over it (rad).
    beta_min_enclosure, beta_max_enclosure : arb
        Hulls of the turning points (rad).
    pieces : tuple of MeanDriftPiece
        The box's pieces (one for a point).
    precision_bits : int
        Working precision that produced the enclosures (bits).
    target_width : float
        Requested width of ``drift_over_T_enclosure`` (rad/s).
    seconds : float
        Wall time of the computation (s).
    """

    beta0_rad: tuple[float, float]
    alpha_rate0: float
    beta_rate0: float
    T: arb | None
    drift_over_T_enclosure: arb | None
    drift_over_T_note: str
    flow_steps: int | None
    mean_drift_enclosure: arb
    true_period_enclosure: arb
    alpha_advance_enclosure: arb
    beta_min_enclosure: arb
    beta_max_enclosure: arb
    pieces: tuple[MeanDriftPiece, ...] = field(repr=False)
    precision_bits: int
    target_width: float
    seconds: float

    @property
    def is_box(self) -> bool:
        """True when beta0 is an interval of positive width."""
        return self.beta0_rad[0] != self.beta0_rad[1]

    @property
    def drift_over_T_width(self) -> float:
        """Width of the drift-over-T enclosure (rad/s; nan if absent)."""
        return _width(self.drift_over_T_enclosure)

    @property
    def mean_drift_width(self) -> float:
        """Width of the mean-drift enclosure (rad/s; nan if not finite)."""
        return _width(self.mean_drift_enclosure)

    @property
    def status(self) -> str:
        """``"proved"``: every enclosure is finite and the drift over T meets the target width;
        ``"proved (wider than target)"``: finite but wider; ``"undecided"``: an enclosure is
        missing or not finite (the integrator or the turning-point proof failed)."""
        if not self.mean_drift_enclosure.is_finite():
            return "undecided"
        if self.is_box:
            return "proved"
        if self.drift_over_T_enclosure is None or not self.drift_over_T_enclosure.is_finite():
            return "undecided"
        if self.drift_over_T_width <= self.target_width:
            return "proved"
        return "proved (wider than target)"

    def to_dict(self) -> dict:
        """JSON-ready: enclosures as ``[lo, hi]`` decimal strings rounded outward."""
        lo, hi = self.beta0_rad
        return {
            "beta0_deg": [math.degrees(lo), math.degrees(hi)] if self.is_box else math.degrees(lo),
            "alpha_rate0": self.alpha_rate0,
            "beta_rate0": self.beta_rate0,
            "T_enclosure": None if self.T is None else decimal_interval(self.T),
            "drift_over_T_enclosure": (
                None
                if self.drift_over_T_enclosure is None
                else decimal_interval(self.drift_over_T_enclosure)
            ),
            "drift_over_T_width": _none_if_nan(self.drift_over_T_width),
            "drift_over_T_note": self.drift_over_T_note,
            "flow_steps": self.flow_steps,
            "mean_drift_enclosure": decimal_interval(self.mean_drift_enclosure),
            "mean_drift_width": _none_if_nan(self.mean_drift_width),
            "true_period_enclosure": decimal_interval(self.true_period_enclosure),
            "alpha_advance_enclosure": decimal_interval(self.alpha_advance_enclosure),
            "beta_min_enclosure": decimal_interval(self.beta_min_enclosure),
            "beta_max_enclosure": decimal_interval(self.beta_max_enclosure),
            "pieces": len(self.pieces),
            "precision_bits": self.precision_bits,
            "target_width": self.target_width,
            "seconds": self.seconds,
            "status": self.status,
            "units": "rad/s (1/s) for drifts, s for periods, rad for angles",
        }

    def __repr__(self) -> str:
        lo, hi = self.beta0_rad
        where = (
            f"beta0 in [{math.degrees(lo):.6g}, {math.degrees(hi):.6g}] deg"
            if self.is_box
            else f"beta0 = {math.degrees(lo):.6g} deg"
        )

        def show(x):
            d = None if x is None else decimal_interval(x, 13)
            return "none" if d is None else f"[{d[0]}, {d[1]}]"

        lines = [
            f"ValidatedGimbalDrift({where}, alpha'0 = {self.alpha_rate0:.6g} rad/s, "
            f"beta'0 = {self.beta_rate0:.6g} rad/s): {self.status}",
        ]
        if not self.is_box:
            lines.append(
                f"  (alpha(T) - alpha0)/T in {show(self.drift_over_T_enclosure)} rad/s "
                f"(width {self.drift_over_T_width:.3g}, {self.flow_steps} steps)"
            )
        lines += [
            f"  mean drift           in {show(self.mean_drift_enclosure)} rad/s "
            f"(width {self.mean_drift_width:.3g}, {len(self.pieces)} piece(s))",
            f"  true period          in {show(self.true_period_enclosure)} s",
            f"  {self.precision_bits} bits, {self.seconds:.3g} s",
        ]
        return "\n".join(lines)


def _none_if_nan(x: float) -> float | None:
    return None if math.isnan(x) else x


# ---------------------------------------------------------------------------------------------
# Ball versions of the model's formulas
@dataclass(frozen=True)
class _Balls:
    H: arb
    I0: arb
    B0: arb
    D: arb

    @classmethod
    def of(cls, gyro: GimbalGyroscope) -> _Balls:
        return cls(arb(gyro.H_N_m_s), arb(gyro.I0_kg_m2), arb(gyro.B0_kg_m2), arb(gyro.D_kg_m2))

    def inertia(self, beta):
        c = beta.cos()
        return self.I0 - self.D * c * c


def _first_approximation_period(g: _Balls, beta0: arb) -> arb:
    """T = 2 pi sqrt(I(beta0) B0) / (H |cos beta0|) (s), in balls."""
    return 2 * arb.pi() * (g.inertia(beta0) * g.B0).sqrt() / (g.H * abs(beta0.cos()))


def _rhs_scaled(t, x, p):
    """(2.1) in sigma = t/T for ``x = (alpha, beta, T alpha', T beta')``, params (T, H, I0,
    B0, D); arb_series in and out (the API of ``enclose_flow``)."""
    T, H, I0, B0, D = p
    _, beta, u, v = x
    c = beta.cos()
    TH = T * H
    if D.is_zero():  # exact zero (Kuzmina's example): skip the sin(2 beta) terms
        return [u, v, -(TH * c * v) / I0, (TH * c * u) / B0]
    s2 = (2 * beta).sin()
    inertia = I0 - D * c * c
    return [
        u,
        v,
        -(TH * c * v + D * s2 * u * v) / inertia,
        (TH * c * u + D / 2 * s2 * u * u) / B0,
    ]


# ---------------------------------------------------------------------------------------------
# Turning points: interval Newton on the energy equation in w = sin(beta) - sin(beta0)
def _energy_quadratic(g: _Balls, b0: arb, ad0: float, bd0: float):
    """Coefficients of ``q(w) = 2 E I - (p - H s)^2 = c0 + 2 b1 w - A w^2``, s = sin(beta0) + w.

    q is the energy equation ``B0 beta'^2 / 2 = E - (p - H s)^2 / (2 I)`` times ``2 I > 0``.
    In the offset w the coefficients have no cancellation (``2 E I(beta0) - (I(beta0)
    alpha'0)^2 = I(beta0) B0 beta'0^2`` exactly), and for a ball of beta0 they stay tight:
    ``c0 = I(beta0) B0 beta'0^2``, ``b1 = 2 E D sin(beta0) + H I(beta0) alpha'0``,
    ``A = H^2 - 2 E D``. Returns ``(c0, b1, A, E, P0 = I(beta0) alpha'0, sin beta0)``.
    """
    inertia0 = g.inertia(b0)
    ad, bd = arb(ad0), arb(bd0)
    E = inertia0 * ad * ad / 2 + g.B0 * bd * bd / 2
    P0 = inertia0 * ad
    sb = b0.sin()
    c0 = inertia0 * g.B0 * bd * bd
    b1 = 2 * E * g.D * sb + g.H * P0
    A = g.H * g.H - 2 * E * g.D
    return c0, b1, A, E, P0, sb


def _newton_root(f, df, guess: float, radius: float, iterations: int = 12) -> arb | None:
    """Ball X around the guess holding the unique root of f, proved by interval Newton.

    ``0 not in f'(X)`` and ``N(X) = m - f(m)/f'(X)`` inside X imply exactly one root in X
    (mean value theorem), for every value of the balls f depends on. The ball is inflated
    (x4, up to 8 times) until the test passes, then contracted by iterating ``N(X) & X``
    (each again contains the root); None where no radius works.
    """
    r = radius
    for _ in range(9):
        X = arb(guess, r)
        d = df(X)
        if d.is_finite() and not d.contains(0):
            m = arb(X.mid())
            N = m - f(m) / d
            if X.contains(N):
                for _ in range(iterations):
                    X = N
                    d = df(X)
                    if not d.is_finite() or d.contains(0):
                        break
                    m = arb(X.mid())
                    N = (m - f(m) / d).intersection(X)
                    if not _width(N) < 0.99 * _width(X):
                        X = N
                        break
                return X
        r *= 4
    return None


def _float_turning_points(gyro: GimbalGyroscope, beta0_rad: float, ad0: float, bd0: float):
    """Float guesses ``(w1, w2)`` of the roots of q (see :func:`_energy_quadratic`);
    InputError where the well does not close inside (-90, 90) deg."""
    H, I0, B0, D = gyro.H_N_m_s, gyro.I0_kg_m2, gyro.B0_kg_m2, gyro.D_kg_m2
    if ad0 == 0.0 and bd0 == 0.0:
        raise InputError("initial rates", "both are zero", "a non-zero initial rate")
    inertia = I0 - D * math.cos(beta0_rad) ** 2
    E = 0.5 * inertia * ad0**2 + 0.5 * B0 * bd0**2
    sb = math.sin(beta0_rad)
    c0 = inertia * B0 * bd0**2
    b1 = 2 * E * D * sb + H * inertia * ad0
    A = H * H - 2 * E * D
    ok = A > 0
    if ok:
        wm = b1 / A
        wh = math.sqrt(wm * wm + c0 / A)
        ok = wh > 0 and -1 < sb + wm - wh and sb + wm + wh < 1
    if not ok:
        raise InputError(
            "initial rates",
            "the nutation reaches gimbal lock (beta = +-90 deg) or does not close",
            "rates small enough that beta stays within (-90, 90) deg",
        )
    return wm - wh, wm + wh


def _mean_drift_piece(
    gyro: GimbalGyroscope, g: _Balls, beta0: tuple[float, float], ad0: float, bd0: float
) -> MeanDriftPiece:
    """Enclosures over the true period for every beta0 in the piece (taken as one ball)."""
    lo_f, hi_f = beta0
    b0 = arb(lo_f) if lo_f == hi_f else arb(lo_f).union(arb(hi_f))
    nan = arb.nan()
    c0, b1, A, E, P0, sb = _energy_quadratic(g, b0, ad0, bd0)

    def q(w):
        return c0 + 2 * b1 * w - A * w * w

    def dq(w):
        return 2 * (b1 - A * w)

    guess1, guess2 = _float_turning_points(gyro, 0.5 * (lo_f + hi_f), ad0, bd0)
    wh_f = 0.5 * (guess2 - guess1)
    # the roots move with beta0 only through D and beta'0: start near the float accuracy
    r0 = wh_f * (1e-12 + 0.1 * (hi_f - lo_f))
    w1 = _newton_root(q, dq, guess1, r0)
    w2 = _newton_root(q, dq, guess2, r0)
    proved = w1 is not None and w2 is not None and w1 < w2  # disjoint: both roots of q
    if proved:
        s1, s2 = sb + w1, sb + w2
        proved = -1 < s1 and s2 < 1  # the whole well inside (-90, 90) deg
    if not proved:
        return MeanDriftPiece(beta0, nan, nan, nan, nan, nan)
    beta_min, beta_max = s1.asin(), s2.asin()
    # centre and half-width of [w1, w2]: Newton's balls meet Vieta's closed form (both hold)
    wm = ((w1 + w2) / 2).intersection(b1 / A)
    wh = ((w2 - w1) / 2).intersection((wm * wm + c0 / A).sqrt())
    inertia0 = g.inertia(b0)
    # R(w) = A I(w) cos^2(beta) / B0, I(w) = i0 + 2 D sb w + D w^2, cos^2 = cb2 - 2 sb w - w^2
    k = A / g.B0
    c_k, c_i0, c_d, c_sb, c_cb2 = acb(k), acb(inertia0), acb(g.D), acb(sb), acb(b0.cos() ** 2)
    c_wm, c_wh = acb(wm), acb(wh)

    def inertia_w(w):
        return c_i0 + c_d * w * (w + 2 * c_sb)

    def cos2_w(w):
        return c_cb2 - w * (2 * c_sb + w)

    sqrt_r_m = k * (inertia0 + g.D * wm * (wm + 2 * sb)) * (b0.cos() ** 2 - wm * (2 * sb + wm))
    if not sqrt_r_m > 0:
        return MeanDriftPiece(beta0, nan, nan, nan, beta_min, beta_max)
    c_sqrt_r_m = acb(sqrt_r_m.sqrt())
    c_i_m = inertia_w(c_wm)

    def period_integrand(u, analytic):  # dt/du / (2 pi) per half period: sqrt(I / R) * I
        w = c_wm - c_wh * u.cos_pi()
        inertia = inertia_w(w)
        return inertia / (c_k * inertia * cos2_w(w)).sqrt(analytic=analytic)

    def g_integrand(u, analytic):  # G(w) = 1 / sqrt(R(w))
        w = c_wm - c_wh * u.cos_pi()
        return 1 / (c_k * inertia_w(w) * cos2_w(w)).sqrt(analytic=analytic)

    def dd_integrand(u, analytic):  # cos^2(pi u) G[w, wm], the divided difference, exactly
        cu = u.cos_pi()
        w = c_wm - c_wh * cu
        inertia, cos2 = inertia_w(w), cos2_w(w)
        sqrt_r = (c_k * inertia * cos2).sqrt(analytic=analytic)
        ws = w + c_wm
        # R[w, m] = k (I[w, m] cos2(w) + I(m) cos2[w, m]): divided differences of quadratics
        r_dd = c_k * ((2 * c_d * c_sb + c_d * ws) * cos2 - c_i_m * (2 * c_sb + ws))
        return -cu * cu * r_dd / (sqrt_r * c_sqrt_r_m * (sqrt_r + c_sqrt_r_m))

    two_pi = 2 * arb.pi()
    period = two_pi * acb.integral(period_integrand, 0, 1).real
    # Delta alpha = 2 pi int (P0 - H w) G du with P0 - H w = (P0 - H wm) + H wh cos(pi u):
    # int cos(pi u) G(wm) du = 0, so the first-order part cancels analytically and
    # Delta alpha = 2 pi [(P0 - H wm) int G du - H wh^2 int cos^2(pi u) G[w, wm] du],
    # with P0 - H wm = -2 E D p / A (Vieta), zero for D = 0
    lead = -2 * E * g.D * (P0 + g.H * sb) / A
    advance = -g.H * wh * wh * acb.integral(dd_integrand, 0, 1).real
    if not g.D.is_zero():
        advance += lead * acb.integral(g_integrand, 0, 1).real
    advance *= two_pi
    if not (period.is_finite() and advance.is_finite() and period > 0):
        return MeanDriftPiece(beta0, nan, nan, nan, beta_min, beta_max)
    return MeanDriftPiece(beta0, advance / period, period, advance, beta_min, beta_max)


def _mean_drift_box(gyro, g, lo_rad, hi_rad, ad0, bd0, max_pieces, box_rtol):
    """Adaptive bisection of ``[lo, hi]``: refine pieces whose enclosure is non-finite or
    pokes out of the hull of the point enclosures at the piece ends (a lower estimate of the
    true range), until the hull exceeds that estimate by at most ``box_rtol`` of its width or
    ``max_pieces`` is reached."""
    if lo_rad == hi_rad:
        return [_mean_drift_piece(gyro, g, (lo_rad, lo_rad), ad0, bd0)]
    cache: dict[tuple[float, float], MeanDriftPiece] = {}

    def piece(a, b):
        if (a, b) not in cache:
            cache[(a, b)] = _mean_drift_piece(gyro, g, (a, b), ad0, bd0)
        return cache[(a, b)]

    bounds = [lo_rad, hi_rad]
    while True:
        pieces = [piece(a, b) for a, b in itertools.pairwise(bounds)]
        points = [piece(b, b).mean_drift for b in bounds]
        bad = [i for i, pc in enumerate(pieces) if not pc.mean_drift.is_finite()]
        if not bad:
            hull = _hull([pc.mean_drift for pc in pieces])
            if not all(x.is_finite() for x in points):
                inner = None
            else:
                inner = _hull(points)
            if inner is not None:
                excess = _width(hull) - _width(inner)
                if excess <= box_rtol * _width(hull):
                    return pieces
                lo_in, hi_in = inner.lower(), inner.upper()
                bad = [
                    i
                    for i, pc in enumerate(pieces)
                    if pc.mean_drift.lower() < lo_in or pc.mean_drift.upper() > hi_in
                ]
            else:
                bad = list(range(len(pieces)))
        room = max_pieces - len(pieces)
        if room <= 0 or not bad:
            return pieces
        # refine the worst first: the widest enclosures among the offending pieces
        bad.sort(key=lambda i: -_width(pieces[i].mean_drift) if pieces[i].mean_drift.is_finite()
                 else -math.inf)  # fmt: skip
        new = set(bounds)
        for i in bad[:room]:
            new.add(0.5 * (bounds[i] + bounds[i + 1]))
        if len(new) == len(bounds):  # pieces too small to split in floating point
            return pieces
        bounds = sorted(new)


# ---------------------------------------------------------------------------------------------
def _drift_over_T(
    g: _Balls, beta0_rad, ad0, bd0, prec, target_width, order, max_prec, max_steps, progress
):
    """Enclosure of (alpha(T) - alpha0)/T; precision doubled until the width meets the
    target. Returns (enclosure or None, steps, bits, note)."""
    bits, note, last = prec, "", None
    budget = 2 * max_steps  # steps over the whole precision ladder
    while True:
        steps_now = min(max_steps, budget)
        if steps_now < 1:
            note += f"; step budget ({2 * max_steps} over the precision ladder) spent"
            break
        progress(f"flow over T at {bits} bits")
        ctx.prec = bits
        Tb = _first_approximation_period(g, arb(beta0_rad))
        x0 = [arb(0), arb(beta0_rad), Tb * arb(ad0), Tb * arb(bd0)]
        params = (Tb, g.H, g.I0, g.B0, g.D)
        # no target_width for enclose_flow: it applies to every component (beta ~ 0.5 rad,
        # alpha ~ 1e-4 rad) and buys it with longer steps; its default step tolerance
        # 2^-prec gives the drift a width of ~1e-13 1/s at 53 bits, checked below
        try:
            flow = enclose_flow(
                _rhs_scaled,
                x0,
                0.0,
                1.0,  # sigma = t/T: the end time is exact, T's ball is a parameter
                params=params,
                order=order,
                prec=bits,
                max_steps=steps_now,
            )
        except EnclosureError as exc:
            budget -= steps_now
            note = f"enclose_flow failed at {bits} bits: {exc}"
            if exc.status is EnclosureStatus.MAX_STEPS:
                note += (
                    f" (the nutation near gimbal lock needs more than {max_steps} steps over T; "
                    "more bits do not help: try beta0 farther from 90 deg or smaller rates)"
                )
                break
        else:
            budget -= flow.steps
            drift = flow.x[0] / Tb
            last = (drift, flow.steps, int(flow.precision_bits))
            if _width(drift) <= target_width:
                return (*last, "validated Taylor flow of (2.1) in t/T with T as a parameter ball")
            note = f"width {_width(drift):.3g} > target {target_width:.3g} at {bits} bits"
        if 2 * bits > max_prec:
            break
        bits *= 2
    if last is not None:
        return (*last, note)
    return None, None, bits, note


def validated_gimbal_drift(
    gyro: GimbalGyroscope,
    beta0_rad: float | tuple[float, float],
    alpha_rate0: float,
    beta_rate0: float,
    *,
    prec: int = 53,
    target_width: float = 1e-10,
    order: int = 20,
    max_prec: int = 424,
    max_pieces: int = 128,
    box_rtol: float = 0.005,
    max_steps: int = MAX_FLOW_STEPS,
    progress=None,
) -> ValidatedGimbalDrift:
    """Guaranteed enclosures of the drift over T and of the mean drift (Kuzmina 1985).

    Parameters
    ----------
    gyro : GimbalGyroscope
        The gyroscope; its float parameters are taken as exact.
    beta0_rad : float or (float, float)
        Initial inner-ring angle (rad), or a box ``(lo, hi)`` (then only the mean drift is
        enclosed, for every beta0 in the box). Within (-90, 90) deg.
    alpha_rate0, beta_rate0 : float
        Initial rates (rad/s), exact.
    prec : int
        Starting working precision (bits); doubled (up to ``max_prec``) until the drift over
        T meets ``target_width``.
    target_width : float
        Wanted width of the drift-over-T enclosure (rad/s).
    order : int
        Taylor order of the validated integrator.
    max_prec : int
        Largest precision tried (bits).
    max_pieces : int
        Most pieces of the box.
    box_rtol : float
        The box's hull may exceed the hull of the point enclosures at the piece ends by this
        fraction of its width before refinement stops.
    max_steps : int
        Most steps of one validated integration over T (:data:`MAX_FLOW_STEPS`); beyond it the
        drift over T is left out (``None``, with a note) and the precision is not raised.
    progress : callable, optional
        Called with a short text before each stage (a precision of the ladder, the box).

    Returns
    -------
    ValidatedGimbalDrift

    Raises
    ------
    InputError
        Gimbal lock or |beta0| >= 90 deg, a reversed box, zero rates, a nutation that does not
        close inside (-90, 90) deg, or bad numerical options.
    """
    start = time.perf_counter()
    if isinstance(beta0_rad, tuple | list):
        if len(beta0_rad) != 2:
            raise InputError("beta0", f"got {beta0_rad!r}", "a number or a pair (lo, hi)")
        lo, hi = (float(v) for v in beta0_rad)
    else:
        lo = hi = float(beta0_rad)
    for v in (lo, hi):
        GimbalGyroscope.check_beta(v)
    progress = progress or (lambda text: None)
    if not lo <= hi:
        raise InputError(
            "beta0 range",
            f"[{math.degrees(lo):.6g}, {math.degrees(hi):.6g}] deg is reversed",
            "lo <= hi",
        )
    if not (-math.pi / 2 < lo and hi < math.pi / 2):
        raise InputError(
            "beta0",
            f"[{math.degrees(lo):.6g}, {math.degrees(hi):.6g}] deg",
            "within (-90, 90) deg (the box must not cross gimbal lock)",
        )
    for name, value in (("alpha_rate0", alpha_rate0), ("beta_rate0", beta_rate0)):
        if not math.isfinite(value):
            raise InputError(name, f"got {value!r} rad/s", "a finite rate")
    if not (isinstance(prec, int) and 16 <= prec <= max(max_prec, 16) <= 4096):
        raise InputError("prec", f"got {prec!r} bits", "16 <= prec <= max_prec <= 4096")
    if not (math.isfinite(target_width) and target_width > 0):
        raise InputError("target_width", f"got {target_width!r} rad/s", "a number > 0")
    if not (isinstance(max_pieces, int) and 1 <= max_pieces <= 100_000):
        raise InputError("max_pieces", f"got {max_pieces!r}", "1 to 100000")
    # both ends of the box must give a closed well, away from gimbal lock
    for v in {lo, hi}:
        gyro.check_initial_conditions(v, alpha_rate0, beta_rate0)
        _float_turning_points(gyro, v, alpha_rate0, beta_rate0)

    saved = ctx.prec
    try:
        ctx.prec = prec
        g = _Balls.of(gyro)
        progress(f"mean drift at {prec} bits")
        pieces = _mean_drift_box(gyro, g, lo, hi, alpha_rate0, beta_rate0, max_pieces, box_rtol)
        bits_mean = prec
        # a point's mean drift is as tight as the precision allows: double it if needed
        while lo == hi and not _width(pieces[0].mean_drift) <= target_width:
            if 2 * bits_mean > max_prec:
                break
            bits_mean *= 2
            ctx.prec = bits_mean
            progress(f"mean drift at {bits_mean} bits")
            pieces = [_mean_drift_piece(gyro, g, (lo, lo), alpha_rate0, beta_rate0)]
        T = drift = steps = None
        bits = bits_mean
        if lo == hi:
            drift, steps, bits, note = _drift_over_T(
                g, lo, alpha_rate0, beta_rate0, prec, target_width, order, max_prec,
                max_steps, progress,
            )  # fmt: skip
            ctx.prec = bits
            T = _first_approximation_period(g, arb(lo))
            bits = max(bits, bits_mean)
        else:
            note = "not computed for a box of beta0 (mean drift only)"
    finally:
        ctx.prec = saved
    return ValidatedGimbalDrift(
        beta0_rad=(lo, hi),
        alpha_rate0=float(alpha_rate0),
        beta_rate0=float(beta_rate0),
        T=T,
        drift_over_T_enclosure=drift,
        drift_over_T_note=note,
        flow_steps=steps,
        mean_drift_enclosure=_hull([pc.mean_drift for pc in pieces]),
        true_period_enclosure=_hull([pc.period for pc in pieces]),
        alpha_advance_enclosure=_hull([pc.advance for pc in pieces]),
        beta_min_enclosure=_hull([pc.beta_min for pc in pieces]),
        beta_max_enclosure=_hull([pc.beta_max for pc in pieces]),
        pieces=tuple(pieces),
        precision_bits=bits,
        target_width=target_width,
        seconds=time.perf_counter() - start,
    )
