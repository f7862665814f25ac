"""Validated Taylor integrator: enclosures contain exact solutions (gyrodyn.bounds.validated.ode).

Exact values are computed at 256 bits in ball arithmetic (closed forms, ``arb_mat.exp``), so a
check ``enclosure.contains(exact)`` is itself rigorous.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from flint import arb, arb_mat, ctx

from gyrodyn.bounds.validated.ode import (
    EnclosureError,
    EnclosureStatus,
    FlowEnclosure,
    enclose_flow,
)
from gyrodyn.errors import InputError, NumericalError

RNG = np.random.default_rng(20240611)
HI = 256  # bits for the reference values


def exact(fn):
    """Evaluate ``fn()`` (arb arithmetic) at HI bits."""
    with ctx.workprec(HI):
        return fn()


def contains_all(enc, ref) -> bool:
    return all(e.contains(r) for e, r in zip(enc, ref, strict=True))


def oscillator(t, x, p):
    return [x[1], -x[0]]


def pendulum(t, x, p):
    return [x[1], -x[0].sin()]


def energy(th, om):
    return om * om / 2 - th.cos()


# --------------------------------------------------------------------------- scalar closed forms


def test_exponential_growth_random_points():
    for _ in range(5):
        a, x0, t1 = RNG.uniform(-2, 2), RNG.uniform(-3, 3), RNG.uniform(0.1, 3)
        enc = enclose_flow(lambda t, x, p, a=a: [a * x[0]], [x0], 0.0, t1)
        ref = exact(lambda a=a, x0=x0, t1=t1: arb(x0) * (arb(a) * arb(t1)).exp())
        assert enc.x[0].contains(ref), (a, x0, t1, enc.x[0])
        assert enc.status is EnclosureStatus.PROVED
        assert enc.max_width < 1e-12 * max(1.0, abs(float(ref)))


def test_logistic_closed_form():
    for _ in range(5):
        x0, t1 = RNG.uniform(0.05, 0.95), RNG.uniform(0.5, 5)
        enc = enclose_flow(lambda t, x, p: [x[0] * (1 - x[0])], [x0], 0.0, t1)

        def ref(x0=x0, t1=t1):
            e = arb(t1).exp()
            return arb(x0) * e / (1 - arb(x0) + arb(x0) * e)

        assert enc.x[0].contains(exact(ref)), (x0, t1, enc.x[0])
        assert enc.max_width < 1e-13


@pytest.mark.parametrize(
    ("rhs", "x0", "t1", "ref"),
    [
        # x' = sqrt(x): x = (sqrt(x0) + t/2)^2
        (lambda t, x, p: [x[0].sqrt()], 2.0, 1.5, lambda: (arb(2).sqrt() + arb(1.5) / 2) ** 2),
        # x' = exp(-x): x = log(exp(x0) + t)
        (lambda t, x, p: [(-x[0]).exp()], 0.5, 2.0, lambda: (arb(0.5).exp() + 2).log()),
        # x' = 1 / x: x = sqrt(x0^2 + 2 t)
        (lambda t, x, p: [1 / x[0]], 1.0, 1.0, lambda: arb(3).sqrt()),
        # x' = cos t (non-autonomous): x = x0 + sin t
        (lambda t, x, p: [t.cos()], 0.25, 4.0, lambda: arb(0.25) + arb(4).sin()),
    ],
)
def test_elementary_functions_in_rhs(rhs, x0, t1, ref):
    enc = enclose_flow(rhs, [x0], 0.0, t1)
    assert enc.x[0].contains(exact(ref)), enc.x[0]
    assert enc.max_width < 1e-12


# --------------------------------------------------------------------------- harmonic oscillator


def test_harmonic_oscillator_random_points():
    for _ in range(5):
        c0, s0, t1 = RNG.uniform(-1, 1), RNG.uniform(-1, 1), RNG.uniform(0.5, 8)

        def ref(c0=c0, s0=s0, t1=t1):
            c, s = arb(t1).cos(), arb(t1).sin()
            return [arb(c0) * c + arb(s0) * s, -arb(c0) * s + arb(s0) * c]

        enc = enclose_flow(oscillator, [c0, s0], 0.0, t1)
        assert contains_all(enc.x, exact(ref)), (c0, s0, t1, enc.x)


def test_harmonic_oscillator_one_period_width():
    """Widths only: times are measured in benchmarks/bench_validated.py, not in tests."""
    t1 = 2 * math.pi
    rows = []
    for prec in (53, 128):
        enc = enclose_flow(oscillator, [1.0, 0.0], 0.0, t1, prec=prec, order=20)
        rows.append((prec, enc.max_width, enc.steps))
        ref = exact(lambda: [arb(t1).cos(), -arb(t1).sin()])
        assert contains_all(enc.x, ref)
    (_, w53, _), (_, w128, _) = rows
    assert w53 < 1e-13
    assert w128 < 1e-33
    assert w128 / w53 < 1e-15  # higher precision: a much narrower enclosure


def test_harmonic_oscillator_ten_periods_no_wrapping_blowup():
    """Lohner's QR control: widths grow about linearly, not exponentially, with periods."""
    widths = []
    for periods in (1, 10):
        t1 = 2 * math.pi * periods
        enc = enclose_flow(oscillator, [1.0, 0.0], 0.0, t1)
        ref = exact(lambda t1=t1: [arb(t1).cos(), -arb(t1).sin()])
        assert contains_all(enc.x, ref)
        widths.append(enc.max_width)
    print("\noscillator point widths after 1 and 10 periods:", widths)
    assert widths[1] < 1e-12
    assert widths[1] < 30 * widths[0]

    # an initial box of diameter 2e-6 stays of that size (a rotation): no wrapping growth
    box = [arb(1, 1e-6), arb(0, 1e-6)]
    enc = enclose_flow(oscillator, box, 0.0, 20 * math.pi)
    print("oscillator box width after 10 periods:", enc.max_width)
    assert 2e-6 <= enc.max_width < 2.01e-6


# --------------------------------------------------------------------------- linear systems

A3 = [[-0.5, 1.0, 0.25], [-1.0, -0.25, 0.5], [0.125, -0.75, -0.375]]


def linear(A):
    def rhs(t, x, p):
        return [sum((A[i][k] * x[k] for k in range(len(A))), 0 * x[0]) for i in range(len(A))]

    return rhs


def test_linear_3x3_against_expm_and_jacobian():
    t1 = 1.75
    x0 = [RNG.uniform(-1, 1) for _ in range(3)]
    enc = enclose_flow(linear(A3), x0, 0.0, t1, variational=True)
    with ctx.workprec(HI):
        E = (arb_mat(A3) * arb(t1)).exp()  # rigorous matrix exponential
        ref = (E * arb_mat([[v] for v in x0])).entries()
        det_ref = (arb(sum(A3[i][i] for i in range(3))) * arb(t1)).exp()  # exact trace
    assert contains_all(enc.x, ref)
    # scipy's float expm agrees within its own error (a few ulps)
    E_np = scipy.linalg.expm(np.array(A3) * t1)
    for i in range(3):
        for k in range(3):
            assert enc.jacobian[i, k].contains(E[i, k])
            assert enc.jacobian[i, k].overlaps(arb(E_np[i, k], 1e-14))
    # Liouville: det Phi = exp(int tr A)
    assert enc.jacobian.det().contains(det_ref)
    assert max(float(e.rad()) for e in enc.jacobian.entries()) < 1e-12


def test_monodromy_of_periodic_linear_system_liouville():
    """x' = A(t) x with A periodic in t: det(monodromy) = exp(int_0^T tr A dt)."""
    tenth = arb(1) / 10

    def rhs(t, x, p):
        c = t.cos()
        return [
            (-tenth + 2 * tenth * c) * x[0] + x[1],
            -(1 + 3 * tenth * c) * x[0] - 2 * tenth * x[1],
        ]

    T = 2 * math.pi
    enc = enclose_flow(rhs, [1.0, 0.0], 0.0, T, variational=True)
    ref = exact(lambda: (-3 * (arb(1) / 10) * arb(T) + (arb(2) / 10) * arb(T).sin()).exp())
    assert enc.jacobian.det().contains(ref)
    # first column of the monodromy matrix is the solution from (1, 0)
    assert enc.jacobian[0, 0].overlaps(enc.x[0]) and enc.jacobian[1, 0].overlaps(enc.x[1])


# --------------------------------------------------------------------------- nonlinear, boxes


def test_pendulum_energy_is_contained():
    for _ in range(3):
        th0, om0, t1 = RNG.uniform(-2, 2), RNG.uniform(-1, 1), RNG.uniform(1, 10)
        enc = enclose_flow(pendulum, [th0, om0], 0.0, t1)
        E0 = exact(lambda th0=th0, om0=om0: energy(arb(th0), arb(om0)))
        E1 = energy(*enc.x)
        assert E1.contains(E0), (th0, om0, t1, E1, E0)
        assert enc.max_width < 1e-10


def test_torque_free_rigid_body_first_integrals():
    """Euler's equations (I1, I2, I3) = (1, 2, 3): energy and |L|^2 are contained."""
    inertia = [arb(1), arb(2), arb(3)]
    i1, i2, i3 = inertia

    def euler(t, w, p):
        return [
            (i2 - i3) / i1 * w[1] * w[2],
            (i3 - i1) / i2 * w[2] * w[0],
            (i1 - i2) / i3 * w[0] * w[1],
        ]

    w0 = [0.1, 1.0, 0.2]
    enc = enclose_flow(euler, w0, 0.0, 30.0)

    def energy_and_momentum(w):
        return (
            sum(i * v * v for i, v in zip(inertia, w, strict=True)),
            sum(i * i * v * v for i, v in zip(inertia, w, strict=True)),
        )

    want = exact(lambda: energy_and_momentum([arb(v) for v in w0]))
    assert contains_all(energy_and_momentum(enc.x), want)
    assert enc.max_width < 1e-10


def test_forward_then_backward_contains_initial_box():
    box = [arb(0.75, 1e-5), arb(-0.25, 2e-5)]
    fwd = enclose_flow(pendulum, box, 0.0, 3.0)
    back = enclose_flow(pendulum, list(fwd.x), 3.0, 0.0)
    assert back.t1 == 0.0
    assert contains_all(back.x, box)
    assert back.max_width < 1e-3  # wider than the box, but not wildly


def test_initial_box_encloses_point_solutions():
    # logistic, closed form, points of the box
    lo, hi, t1 = 0.2, 0.3, 2.5
    enc = enclose_flow(lambda t, x, p: [x[0] * (1 - x[0])], [arb(0.25, 0.05)], 0.0, t1)
    for y in np.concatenate([[lo, hi], RNG.uniform(lo, hi, 8)]):

        def ref(y=y):
            e = arb(t1).exp()
            return arb(y) * e / (1 - arb(y) + arb(y) * e)

        assert enc.x[0].contains(exact(ref)), (y, enc.x[0])
    # pendulum: point enclosures (at 128 bits) of points of the box lie inside the box's one
    box = [arb(1.0, 1e-3), arb(0.5, 1e-3)]
    enc = enclose_flow(pendulum, box, 0.0, 4.0)
    for _ in range(4):
        pt = [float(b.mid()) + RNG.uniform(-1e-3, 1e-3) for b in box]
        point = enclose_flow(pendulum, pt, 0.0, 4.0, prec=128)
        assert contains_all(enc.x, point.x)


def test_interval_parameter():
    p = arb(0.5, 0.01)
    x0, t1 = 1.5, 2.0
    enc = enclose_flow(lambda t, x, q: [q[0] * x[0]], [x0], 0.0, t1, params=(p,))
    for pv in [0.49, 0.51, *RNG.uniform(0.49, 0.51, 6)]:
        assert enc.x[0].contains(exact(lambda pv=pv: arb(x0) * (arb(pv) * arb(t1)).exp()))
    assert enc.max_width > 0.05  # the parameter's width, not rounding, dominates


# --------------------------------------------------------------------------- failure, precision


def test_blow_up_raises_and_before_pole_encloses():
    with pytest.raises(EnclosureError, match="blow up") as info:
        enclose_flow(lambda t, x, p: [x[0] ** 2], [1.0], 0.0, 2.0)
    err = info.value
    # a numerical failure, not bad input: the CLI exits with its own code (4), not 2
    assert isinstance(err, NumericalError) and not isinstance(err, InputError)
    assert err.exit_code == 4
    assert err.status is EnclosureStatus.BLOW_UP
    assert 0.99 < err.t_reached < 1.0
    assert "t = 0.99" in str(err) and "Reduce the interval" in str(err)
    assert isinstance(err.reached, FlowEnclosure) and err.reached.t1 == err.t_reached

    enc = enclose_flow(lambda t, x, p: [x[0] ** 2], [1.0], 0.0, 0.9)
    assert enc.x[0].contains(exact(lambda: 1 / (1 - arb(0.9))))


def test_target_width_raises_precision():
    enc = enclose_flow(oscillator, [1.0, 0.0], 0.0, 3.0, target_width=1e-25)
    assert enc.precision_bits > 53
    assert enc.max_width <= 1e-25
    assert contains_all(enc.x, exact(lambda: [arb(3).cos(), -arb(3).sin()]))


def test_bad_input_is_reported():
    with pytest.raises(InputError, match="order"):
        enclose_flow(oscillator, [1.0, 0.0], 0.0, 1.0, order=0)
    with pytest.raises(ValueError, match="components"):
        enclose_flow(lambda t, x, p: [x[0]], [1.0, 0.0], 0.0, 1.0)
