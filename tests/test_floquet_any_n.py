"""solve_floquet for any dimension n, each case against a closed form.

n = 1 (M = exp(int a)), constant coefficients (M = expm(A T)), a rotating-frame ("Mathieu-
type", parametric excitation at 2 w) 2x2 system (M = R(T) expm(C T) = -expm(C T)), a block-
triangular 6x6 (multipliers of the diagonal blocks), a damped Hill equation (Liouville:
det M = exp(-c T)), on the Taylor fast path and the Runge-Kutta engine; the verdict labels;
batches; 4x4 systems on both sides of the reciprocal/general divide; one meaning of "auto".
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest
import scipy.linalg as sl

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from gyrodyn.errors import InputError
from gyrodyn.stability import (
    FLOQUET_METHODS,
    RK_METHODS,
    VERDICT_LABELS,
    FloquetVerdict,
    LinearPeriodicSystem,
    ReciprocalVerdict,
    floquet_monodromy,
    monodromy,
    propagate,
    solve_floquet,
)

METHODS = ("auto", "dopri5")  # the Taylor fast path (here: always taken), the RK engine
LABELS = {
    "stable",
    "undecided",
    "unstable",
    "unstable: real positive multiplier",
    "unstable: real negative multiplier",
    "unstable: complex multipliers",
}
K = np.array([[0.0, 1.0], [-1.0, 0.0]])  # rotation generator; the symplectic form of n = 2


def _constant(A, T, J=None, name="constant", **kw) -> LinearPeriodicSystem:
    A = np.asarray(A, dtype=float)
    n = A.shape[-1]

    def matrix(t):
        return np.broadcast_to(A, (*np.broadcast_shapes(np.shape(t), A.shape[:-2]), n, n))

    return LinearPeriodicSystem(matrix, T, n, J, name, harmonics=0, **kw)


def _rel(M, ref) -> float:
    """Max-norm distance relative to ||ref||."""
    return float(np.max(np.abs(M - ref)) / np.max(np.abs(ref)))


def _bound(sol) -> float:
    """What the method's error implies for M (relative): 100 x its estimate, with a floor."""
    return 100 * float(np.max(sol.monodromy.error_estimate)) + 1e-12


def _same_multipliers(got, want, tol):
    """Each multiplier of ``want`` has one of ``got`` within ``tol`` (relative), and back."""
    got, want = np.asarray(got), np.asarray(want)
    d = np.abs(got[:, None] - want[None, :]) / np.maximum(np.abs(want[None, :]), 1e-300)
    assert np.max(np.min(d, axis=0)) < tol and np.max(np.min(d, axis=1)) < tol


# ------------------------------------------------------------------------------ n = 1
@pytest.mark.parametrize("method", METHODS)
def test_scalar_equation_multiplier_is_exp_of_the_mean(method):
    """x' = a(t) x with a = a0 + 0.3 cos t + 0.2 sin 2t: M = exp(int_0^T a) = exp(2 pi a0)
    (the harmonics integrate to zero). a0 < 0, = 0, > 0: asymptotically stable, neutral,
    unstable through a real positive multiplier."""
    a0 = np.array([-0.1, 0.0, 0.2])
    T = 2 * math.pi

    def A(t):
        t = np.asarray(t, dtype=float)
        return (a0 + 0.3 * np.cos(t) + 0.2 * np.sin(2 * t))[..., None, None]

    sol = solve_floquet(LinearPeriodicSystem(A, T, 1, name="scalar"), method=method)
    assert sol.batch_shape == (3,) and sol.dimension == 1 and not sol.reciprocal
    want = np.exp(a0 * T)
    assert np.max(np.abs(sol.multipliers[:, 0] - want) / want) < _bound(sol)
    np.testing.assert_allclose(sol.characteristic_exponents[:, 0].real, a0, atol=1e-9)
    np.testing.assert_allclose(sol.growth_rate, [0.0, 0.0, 0.2], rtol=1e-9)
    assert np.all(sol.liouville_residual < _bound(sol))
    V = FloquetVerdict
    assert sol.general_verdict.tolist() == [
        V.ASYMPTOTICALLY_STABLE.code,
        V.NEUTRAL_SIMPLE.code,
        V.UNSTABLE.code,
    ]
    assert sol.verdict_labels().tolist() == [
        "stable",
        "stable",
        "unstable: real positive multiplier",
    ]
    assert sol.stable.tolist() == [True, True, False]
    # Lyapunov's (3.8) does not apply: its fields say so
    assert np.all(np.isnan(sol.A1)) and np.all(np.isnan(sol.A2)) and np.all(sol.verdict == -1)
    assert np.all(np.isnan(sol.boundary_distance)) and np.all(np.isnan(sol.reciprocity_residual))


# ------------------------------------------------------------------- constant coefficients
@pytest.mark.parametrize("method", METHODS)
def test_constant_coefficients_2x2_and_3x3_against_expm(method):
    """M = expm(A T): a harmonic oscillator (multipliers e^{+-i w T}: neutral), a damped one
    (asymptotically stable), and a random 3x3 with eigenvalues moved to real parts -0.3, 0.1,
    0.1 (a complex pair outside: unstable, complex multipliers) and to -0.2, -0.1, 0.25 with
    a real leading eigenvalue (real positive)."""
    T = 1.7
    osc = np.array([[0.0, 1.0], [-4.0, 0.0]])
    damped = np.array([[0.0, 1.0], [-4.0, -0.3]])
    rng = np.random.default_rng(7)
    P = rng.normal(size=(3, 3)) + 3 * np.eye(3)
    Pi = np.linalg.inv(P)
    spiral = P @ np.array([[-0.3, 0, 0], [0, 0.1, 0.8], [0, -0.8, 0.1]]) @ Pi
    node = P @ np.diag([-0.2, -0.1, 0.25]) @ Pi
    cases = [
        (osc, "stable", FloquetVerdict.NEUTRAL_SIMPLE),
        (damped, "stable", FloquetVerdict.ASYMPTOTICALLY_STABLE),
        (spiral, "unstable: complex multipliers", FloquetVerdict.UNSTABLE),
        (node, "unstable: real positive multiplier", FloquetVerdict.UNSTABLE),
    ]
    for A, label, verdict in cases:
        sol = solve_floquet(_constant(A, T), method=method)
        ref = sl.expm(A * T)
        assert _rel(sol.monodromy.matrix, ref) < _bound(sol)
        want = np.linalg.eigvals(ref)
        _same_multipliers(sol.multipliers, want, _bound(sol))
        assert np.all(np.diff(np.abs(sol.multipliers)) <= 1e-15)  # by decreasing modulus
        assert sol.verdict_labels().item() == label
        assert sol.verdicts().item() is verdict
        assert float(sol.growth_rate) == pytest.approx(
            max(0.0, float(np.max(np.linalg.eigvals(A).real))) if label != "stable" else 0.0,
            rel=1e-8,
        )
        assert float(sol.liouville_residual) < _bound(sol)


def test_double_multiplier_on_the_circle_is_undecided():
    """x'' = 0: M = [[1, T], [0, 1]], a Jordan block at rho = 1 (x grows linearly): neither
    stable nor exponentially unstable; the general verdict leaves it undecided, with and
    without the symplectic form (its Krein form is degenerate there)."""
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    for J in (None, K):
        sol = solve_floquet(_constant(A, 2.0, J))
        np.testing.assert_allclose(sol.monodromy.matrix, [[1.0, 2.0], [0.0, 1.0]], atol=1e-13)
        assert sol.verdicts().item() is FloquetVerdict.UNDECIDED
        assert sol.verdict_labels().item() == "undecided"
        assert not bool(sol.stable)


# ------------------------------------------------------------- rotating frame ("Mathieu")
def _rotating(C, w):
    """A(t) = w K + R(wt) C R(wt)^T, R = expm(K theta): coefficients in cos 2wt, sin 2wt
    (period pi / w), and X(t) = R(wt) expm(C t), so M = R(pi) expm(C T) = -expm(C T)."""
    C = np.asarray(C, dtype=float)

    def A(t):
        th = w * np.asarray(t, dtype=float)
        c, s = np.cos(th), np.sin(th)
        R = np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)  # expm(K th)
        return w * K + R @ C @ np.swapaxes(R, -1, -2)

    return A


@pytest.mark.parametrize("method", METHODS)
def test_rotating_frame_2x2_against_its_closed_form(method):
    """Parametric excitation at twice the frame rate: C = [[0, 1], [-q, 0]] with q > 0 gives
    multipliers -e^{+-i sqrt(q) T} (neutral, stable), q < 0 gives -e^{+-sqrt(-q) T} (unstable
    through a real negative multiplier). tr A = 0: Hamiltonian with J = K, and the
    symplecticity of M is checked too."""
    w = 1.3
    T = math.pi / w
    for q, label in ((0.7, "stable"), (-0.4, "unstable: real negative multiplier")):
        C = np.array([[0.0, 1.0], [-q, 0.0]])
        sol = solve_floquet(
            LinearPeriodicSystem(_rotating(C, w), T, 2, K, "rotating", harmonics=1),
            method=method,
        )
        ref = -sl.expm(C * T)
        assert _rel(sol.monodromy.matrix, ref) < _bound(sol)
        _same_multipliers(sol.multipliers, np.linalg.eigvals(ref), _bound(sol))
        assert sol.verdict_labels().item() == label
        assert float(sol.symplecticity_residual) < _bound(sol)
        assert np.isnan(sol.reciprocity_residual)  # defined for n = 4 only
        if q < 0:
            assert float(sol.growth_rate) == pytest.approx(math.sqrt(-q), rel=1e-9)


# ---------------------------------------------------------------------- block-triangular 6x6
@pytest.mark.parametrize("method", METHODS)
def test_block_triangular_6x6_has_the_multipliers_of_its_blocks(method):
    """A(t) upper block-triangular with periodic coupling above the diagonal blocks: the
    multipliers are those of the blocks, each in closed form: the rotating 2x2 (-expm(C T),
    on the circle), the scalar a(t) (exp(a0 T) < 1) and a constant 3x3 with eigenvalues
    -0.3, 0.2, -0.1 (expm(A3 T)): unstable through the real positive e^{0.2 T}."""
    w = 1.1
    T = math.pi / w
    C = np.array([[0.0, 1.0], [-0.5, 0.0]])
    a0 = -0.15
    rng = np.random.default_rng(11)
    P = rng.normal(size=(3, 3)) + 3 * np.eye(3)
    A3 = P @ np.diag([-0.3, 0.2, -0.1]) @ np.linalg.inv(P)
    B = rng.normal(scale=0.3, size=(6, 6))
    rot = _rotating(C, w)

    def A(t):
        t = np.asarray(t, dtype=float)
        c2 = np.cos(2 * w * t)[..., None, None]
        s2 = np.sin(2 * w * t)[..., None]
        out = np.zeros((*np.shape(t), 6, 6))
        out[..., :2, :2] = rot(t)
        out[..., :2, 2:] = B[:2, 2:] * (1 + c2)
        out[..., 2, 2] = a0 + 0.4 * np.cos(2 * w * t)
        out[..., 2, 3:] = B[2, 3:] * s2
        out[..., 3:, 3:] = A3
        return out

    sol = solve_floquet(LinearPeriodicSystem(A, T, 6, name="block 6x6"), method=method)
    M = sol.monodromy.matrix
    assert np.all(M[2, :2] == 0) and np.all(M[3:, :3] == 0)  # still block-triangular
    blocks = [
        np.linalg.eigvals(-sl.expm(C * T)),
        [math.exp(a0 * T)],
        np.exp([-0.3 * T, 0.2 * T, -0.1 * T]),
    ]
    want = np.concatenate(blocks)
    _same_multipliers(sol.multipliers, want, 1e-8)
    assert float(sol.liouville_residual) < _bound(sol)
    assert sol.multipliers[0] == pytest.approx(math.exp(0.2 * T), rel=1e-9)
    assert float(sol.growth_rate) == pytest.approx(0.2, rel=1e-8)
    assert sol.verdict_labels().item() == "unstable: real positive multiplier"
    assert len(repr(sol).splitlines()) < 15


# ---------------------------------------------------------------------- damped Hill, batched
def _hill(a, b, c) -> LinearPeriodicSystem:
    """x'' + c x' + (a + b cos t) x = 0 as a first-order system, batched over (a, b, c)."""
    a, b, c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, b, c)))

    def A(t):
        t = np.asarray(t, dtype=float)
        out = np.zeros((*np.broadcast_shapes(np.shape(t), a.shape), 2, 2))
        out[..., 0, 1] = 1.0
        out[..., 1, 0] = -(a + b * np.cos(t))
        out[..., 1, 1] = -c
        return out

    return LinearPeriodicSystem(A, 2 * math.pi, 2, name="damped Hill", harmonics=1)


def test_damped_hill_liouville_and_paths_agree():
    """det M = exp(-c T) exactly (Liouville: tr A = -c), per point of a (3, 2) batch, on both
    paths; the Taylor and Runge-Kutta matrices agree within what their error estimates imply.
    Verdicts: the first resonance tongue (a = 1/4) is unstable through rho < 0 when the
    damping is weak, and damping pulls it back inside (asymptotically stable); off the tongues
    a damped point is asymptotically stable."""
    a = np.array([[0.25], [0.3], [0.6]])
    c = np.array([[0.01, 0.3]])
    b = 0.2
    sols = {m: solve_floquet(_hill(a, b, c), method=m) for m in METHODS}
    T = 2 * math.pi
    for sol in sols.values():
        assert sol.batch_shape == (3, 2) and sol.multipliers.shape == (3, 2, 2)
        det = np.linalg.det(sol.monodromy.matrix)
        np.testing.assert_allclose(det, np.broadcast_to(np.exp(-c * T), (3, 2)), rtol=_bound(sol))
        assert np.all(sol.liouville_residual < _bound(sol))
        logs = sol.log_multipliers
        np.testing.assert_allclose(
            np.sum(logs.real, -1), np.broadcast_to(-c * T, (3, 2)), atol=1e-8
        )
        assert sol.verdict_labels().shape == (3, 2)
        assert sol.verdict_labels().tolist() == [
            ["unstable: real negative multiplier", "stable"],
            ["unstable: real negative multiplier", "stable"],
            ["stable", "stable"],
        ]
        V = FloquetVerdict
        assert np.all(sol.general_verdict[:, 1] == V.ASYMPTOTICALLY_STABLE.code)
    taylor, rk = sols["auto"], sols["dopri5"]
    assert taylor.monodromy.steps < rk.monodromy.steps  # the fast path was taken
    tol = 100 * (taylor.monodromy.error_estimate + rk.monodromy.error_estimate) + 1e-12
    diff = np.max(np.abs(taylor.monodromy.matrix - rk.monodromy.matrix), axis=(-2, -1))
    assert np.all(diff / np.max(np.abs(rk.monodromy.matrix), axis=(-2, -1)) < tol)
    # a point of the batch is the point alone (the Taylor path integrates each on its own)
    one = solve_floquet(_hill(0.25, b, 0.01))
    np.testing.assert_array_equal(one.monodromy.matrix, taylor.monodromy.matrix[0, 0])
    assert one.verdict_labels().item() == taylor.verdict_labels()[0, 0]


def test_batched_general_solution_summary_dataset_and_plot():
    """A (3, 2) batch of the n = 2 general path: short repr, a dataset with general_verdict
    and without (3.8)'s variables, a plot."""
    sol = solve_floquet(_hill(np.array([[0.25], [0.3], [0.6]]), 0.2, np.array([[0.01, 0.3]])))
    text = repr(sol)
    lines = text.splitlines()
    assert 1 < len(lines) < 15 and max(map(len, lines)) < 160
    assert "n = 2, batch shape (3, 2), 6 points" in lines[0] and "ASYMPTOTICALLY_STABLE" in text
    ds = sol.to_xarray(["a", "c"])
    assert ds.attrs["reciprocal"] == 0
    assert "A1" not in ds and "verdict" not in ds and "boundary_distance" not in ds
    assert ds["general_verdict"].dims == ("a", "c")
    np.testing.assert_array_equal(ds["general_verdict"].values, sol.general_verdict)
    assert ds["general_verdict"].attrs["flag_meanings"].split() == [v.name for v in FloquetVerdict]
    assert ds["multiplier_real"].dims == ("a", "c", "multiplier") and ds.sizes["multiplier"] == 2
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "units" in var.attrs and var.attrs.get("long_name"), name
    fig, ax = sol.plot()
    try:
        assert ax.get_xlabel() == "Re rho"
    finally:
        plt.close(fig)
    single = solve_floquet(_hill(0.6, 0.2, 0.3))
    lines = repr(single).splitlines()
    assert "single point" in lines[0] and "ASYMPTOTICALLY_STABLE" in lines[2]
    assert "Liouville" in repr(single)


# ------------------------------------------------------------------------ past overflow
def test_general_solution_past_overflow():
    """diag(1, 0.5, -1) over T = 800: rho = e^800 overflows; the Taylor path stores
    M exp(-log_scale), and the log multipliers stay exact (800, 400), the growth rate is 1,
    the label 'unstable: real positive multiplier', and no residual is claimed."""
    sol = solve_floquet(_constant(np.diag([1.0, 0.5, -1.0]), 800.0))
    assert float(sol.monodromy.log_scale) > 0
    logs = sol.log_multipliers
    assert logs[0].real == pytest.approx(800.0, rel=1e-12)
    assert logs[1].real == pytest.approx(400.0, rel=1e-12)
    assert np.isinf(sol.multipliers[0].real)
    assert float(sol.growth_rate) == pytest.approx(1.0, rel=1e-12)
    assert sol.verdict_labels().item() == "unstable: real positive multiplier"
    assert np.isnan(sol.reciprocity_residual) and np.isnan(sol.symplecticity_residual)
    assert "inf" in repr(sol)
    fig, _ = sol.plot()  # the overflowed multiplier is left out of the axes' limits
    plt.close(fig)


# ------------------------------------------------------------- 4x4: reciprocal or general
def _block4(first, second):
    A = np.zeros((4, 4))
    A[:2, :2], A[2:, 2:] = first, second
    return A


J4 = _block4(K, K)
HYPERBOLIC = np.array([[0.0, 1.0], [1.0, 0.0]])  # Hamiltonian for K: S K + K S = 0


def test_4x4_hamiltonian_takes_lyapunov_and_labels_from_it():
    """Two rotations (distinct frequencies): (3.8) STABLE, 'stable'; a hyperbolic pair and a
    rotation: UNSTABLE_REAL_POSITIVE; declared reciprocal without a form: the same verdict;
    refused (reciprocal=False): the general verdict, with the same label."""
    T = 1.0
    cases = [
        (_block4(0.7 * K, 1.9 * K), ReciprocalVerdict.STABLE, "stable"),
        (
            _block4(0.4 * HYPERBOLIC, 1.3 * K),
            ReciprocalVerdict.UNSTABLE_REAL_POSITIVE,
            "unstable: real positive multiplier",
        ),
    ]
    for A, verdict, label in cases:
        sol = solve_floquet(_constant(A, T, J4, "hamiltonian"))
        assert sol.reciprocal and sol.verdicts().item() is verdict
        assert sol.verdict_labels().item() == label == VERDICT_LABELS[verdict]
        ds = sol.to_xarray()
        assert ds.attrs["reciprocal"] == 1 and "A1" in ds and "general_verdict" in ds
        declared = solve_floquet(_constant(A, T, None, reciprocal=True))
        assert declared.reciprocal and declared.verdicts().item() is verdict
        assert float(declared.A1) == float(sol.A1)
        general = solve_floquet(_constant(A, T, J4, reciprocal=False))
        assert not general.reciprocal and general.verdict.item() == -1
        assert general.verdict_labels().item() == label
        _same_multipliers(general.multipliers, np.linalg.eigvals(sl.expm(A * T)), 1e-9)


def test_4x4_real_negative_kind_is_the_same_both_ways():
    """The rotating 2x2 with q < 0 (M block -expm(C T)) next to a rotation, as a 4x4: the
    reciprocal verdict UNSTABLE_REAL_NEGATIVE and the general UNSTABLE refined by the
    leading multiplier give one label."""
    w = 1.3
    T = math.pi / w
    C = np.array([[0.0, 1.0], [0.4, 0.0]])
    rot = _rotating(C, w)

    def A(t):
        out = np.zeros((*np.shape(t), 4, 4))
        out[..., :2, :2] = rot(t)
        out[..., 2:, 2:] = 0.9 * K
        return out

    labels = set()
    for recip in (None, False):
        sol = solve_floquet(LinearPeriodicSystem(A, T, 4, J4, "rotating + rotation", 1, recip))
        assert sol.reciprocal is (recip is None)
        labels.add(sol.verdict_labels().item())
    assert labels == {"unstable: real negative multiplier"}


def test_damped_4x4_without_form_is_general():
    """Two damped oscillators (no symplectic form, det M = e^{-(c1 + c2) T} != 1): the
    characteristic equation is not reciprocal, so (3.8) does not apply: A1, A2 nan, verdict
    -1, and the general verdict says asymptotically stable."""
    A = _block4([[0.0, 1.0], [-1.0, -0.2]], [[0.0, 1.0], [-3.0, -0.1]])
    sol = solve_floquet(_constant(A, 2.0))
    assert not sol.reciprocal and np.isnan(sol.A1) and sol.verdict.item() == -1
    assert sol.verdicts().item() is FloquetVerdict.ASYMPTOTICALLY_STABLE
    assert sol.verdict_labels().item() == "stable" and bool(sol.stable)
    assert float(sol.reciprocity_residual) > 0.1  # measured: far from reciprocal
    _same_multipliers(sol.multipliers, np.linalg.eigvals(sl.expm(A * 2.0)), 1e-9)
    assert "not reciprocal" in repr(sol)


def test_labels_table_covers_both_enums_with_the_json_vocabulary():
    """Every member of both verdict enums has a label; each is 'stable', 'unstable' or
    'undecided', with an optional ': kind'."""
    assert set(VERDICT_LABELS) == set(ReciprocalVerdict) | set(FloquetVerdict)
    assert set(VERDICT_LABELS.values()) <= LABELS
    for label in VERDICT_LABELS.values():
        head, _, kind = label.partition(": ")
        assert head in ("stable", "unstable", "undecided") and (not kind or head == "unstable")


# ---------------------------------------------------------------- one meaning of "auto"
def test_auto_belongs_to_floquet_monodromy_and_the_rk_engine_names_its_tableau():
    """monodromy/propagate (the Runge-Kutta engine) default to 'dopri5' and refuse 'auto',
    pointing to floquet_monodromy/solve_floquet; floquet_monodromy takes 'auto', 'taylor'
    and the RK names, and its 'auto' is the Taylor path where that meets rtol."""
    assert "dopri5" in RK_METHODS and "auto" not in RK_METHODS
    assert FLOQUET_METHODS == ("auto", "taylor", *RK_METHODS)
    A = np.array([[0.0, 1.0], [-2.0, -0.1]])
    system = _constant(A, 1.5)
    default = monodromy(system.matrix, 1.5)
    named = monodromy(system.matrix, 1.5, method="dopri5")
    np.testing.assert_array_equal(default.matrix, named.matrix)
    for engine in (monodromy, propagate):
        with pytest.raises(InputError, match="floquet_monodromy"):
            engine(system.matrix, 1.5, method="auto")
    with pytest.raises(InputError, match="'dopri5'"):
        monodromy(system.matrix, 1.5, method="rk4")
    with pytest.raises(InputError, match="'auto', 'taylor', 'dopri5'"):
        floquet_monodromy(system, method="rk4")
    rk = floquet_monodromy(system, method="dopri5")
    np.testing.assert_array_equal(rk.matrix, named.matrix)
    fast = floquet_monodromy(system)  # harmonics = 0: the Taylor path
    assert fast.log_scale is not None and rk.log_scale is None
    assert _rel(fast.matrix, sl.expm(A * 1.5)) < 1e-10
