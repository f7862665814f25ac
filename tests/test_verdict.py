"""The general Floquet verdict (any n) with Krein signatures."""

import numpy as np

from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig
from gyrodyn.stability.verdict import FloquetVerdict, floquet_verdict, krein_signatures

V = FloquetVerdict
J2 = np.array([[0.0, 1.0], [-1.0, 0.0]])


def rotation(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def test_basic_cases():
    assert floquet_verdict(0.5 * np.eye(3)) == V.ASYMPTOTICALLY_STABLE.code
    assert floquet_verdict(np.diag([2.0, 0.5])) == V.UNSTABLE.code
    assert floquet_verdict(rotation(0.7)) == V.NEUTRAL_SIMPLE.code
    # a Jordan block at rho = 1 (secular growth): multiple, no J -> undecided
    assert floquet_verdict(np.array([[1.0, 1.0], [0.0, 1.0]])) == V.UNDECIDED.code
    assert floquet_verdict(np.full((2, 2), np.nan)) == V.UNDECIDED.code


def test_krein_definite_vs_mixed():
    """Two oscillators with the same frequency: the double multiplier e^{i w T} is Krein
    definite when both have the same orientation (stable under Hamiltonian perturbation),
    mixed when one is reversed (the classical route to a Krein collision)."""
    J4 = np.block([[J2, np.zeros((2, 2))], [np.zeros((2, 2)), J2]])
    R = rotation(0.9)
    same = np.block([[R, np.zeros((2, 2))], [np.zeros((2, 2)), R]])
    opposite = np.block([[R, np.zeros((2, 2))], [np.zeros((2, 2)), R.T]])
    for M in (same, opposite):
        assert np.allclose(M.T @ J4 @ M, J4)  # both symplectic
    assert floquet_verdict(same, symplectic_form=J4) == V.NEUTRAL_KREIN_DEFINITE.code
    assert floquet_verdict(opposite, symplectic_form=J4) == V.UNDECIDED.code
    _, sig = krein_signatures(same, J4)
    assert set(sig.tolist()) == {-1.0, 1.0}  # rho and conj(rho) carry opposite signs


def test_mathieu_chart_batch():
    """Mathieu equation (period pi), batched: the tongues start at a = 1, 4, ... (n^2); at
    small q, a = 1 and a = 4 lie inside them (widths ~q and ~q^2), a = 0.5 and 2.5 outside."""
    a = np.array([0.5, 1.0, 2.5, 4.0])
    q = np.array([0.1, 0.2, 0.1, 0.1])
    A0 = np.zeros((4, 2, 2))
    A0[:, 0, 1] = 1.0
    A0[:, 1, 0] = -a
    C = np.zeros((4, 1, 2, 2))
    C[:, 0, 1, 0] = 2 * q
    res = monodromy_trig(TrigPolynomialSystem.from_coefficients(A0, C, 0 * C, np.pi), rtol=1e-12)
    got = floquet_verdict(res.matrix, tol=1e-8, symplectic_form=J2).tolist()
    assert got == [V.NEUTRAL_SIMPLE.code, V.UNSTABLE.code, V.NEUTRAL_SIMPLE.code,
                   V.UNSTABLE.code]  # fmt: skip


def test_chart_verdicts_agree(tmp_path):
    """On a chart of the two-rotor compass (4x4, Hamiltonian), the general verdict agrees with
    Lyapunov's reciprocal criterion (3.8) wherever that one is decided: STABLE <-> neutral,
    any UNSTABLE_* <-> UNSTABLE (two independent routes: invariants vs eigenvalues)."""
    from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
    from gyrodyn.stability.lyapunov import ReciprocalVerdict as R
    from gyrodyn.sweep import Axis, Chart, run_chart

    SPACE = TWO_ROTOR.space

    chart = Chart(
        TWO_ROTOR,
        Axis.parse("speed=0kn:90kn:16", SPACE),
        Axis.parse("circulation-period=8min:28min:16", SPACE, "--y"),
    )
    ds = run_chart(chart, tmp_path / "parts")
    rec, gen = ds["verdict"].values, ds["general_verdict"].values
    neutral = {V.NEUTRAL_SIMPLE.code, V.NEUTRAL_KREIN_DEFINITE.code}
    stable = rec == R.STABLE.code
    unstable = np.isin(rec, [R.UNSTABLE_REAL_POSITIVE.code, R.UNSTABLE_REAL_NEGATIVE.code,
                             R.UNSTABLE_COMPLEX.code])  # fmt: skip
    assert stable.any() and unstable.any()
    assert np.all(np.isin(gen[stable], list(neutral)))
    assert np.all(gen[unstable] == V.UNSTABLE.code)
