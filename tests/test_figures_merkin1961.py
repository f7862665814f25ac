"""The two figures of Merkin 1961's reproduction page: their data checked independently.

Figure ``first_integral``: V of (3.2), (6.4) along an undamped trajectory (sect. 6).
Figure ``damped_response``: the damped frame of sect. 7 at omega below and above nu, (6.6).
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from gyrodyn.models.gyroframe import Gyroframe
from gyrodyn.models.gyroframe_derivation import SYMBOLS
from gyrodyn.reproduce import FIGURES
from gyrodyn.reproduce.merkin1961 import (
    damped_response_dataset,
    first_integral_dataset,
    printed_formulas,
)

matplotlib.use("Agg")

ANGLES = ("alpha", "beta", "gamma", "epsilon_minus_epsilon0")


@pytest.fixture(scope="module")
def undamped():
    return first_integral_dataset()


@pytest.fixture(scope="module")
def damped():
    return damped_response_dataset()


def _frame(ds) -> Gyroframe:
    # rebuilt from the file's attrs alone
    a = ds.attrs
    return Gyroframe(a["H_N_m_s"], a["mass_kg"], a["arm_m"]).with_damping(a["damping_N_m_s"])


def _offsets_rad(ds) -> np.ndarray:
    """(..., 4) offsets (alpha, beta, gamma, delta) from the equilibrium (rad)."""
    return np.radians(np.stack([ds[k].values for k in ANGLES], axis=-1))


def _n_periods(ds) -> float:
    return float(ds["t"][-1]) * ds.attrs["nu_rad_s"] / (2 * math.pi)


def _until_first_false(mask: np.ndarray) -> np.ndarray:
    """``mask`` up to (excluding) its first False: the initial stretch where it holds."""
    out = mask.copy()
    if not out.all():
        out[np.argmin(out) :] = False
    return out


def _rtol_bound(ds) -> float:
    # DOP853 holds each step's error below rtol |y|; on a conservative oscillation the
    # global error (and W's error, first order in it) grows about linearly, so allow 10 rtol
    # per Schuler period of the run.
    return 10.0 * math.ceil(_n_periods(ds)) * ds.attrs["rtol"]


def test_registered_on_the_page():
    keys = [f.key for f in FIGURES["merkin1961"]]
    assert keys == ["first_integral", "damped_response"]


@pytest.mark.parametrize("name", ["undamped", "damped"])
def test_every_variable_has_units_and_the_file_round_trips(name, request, tmp_path):
    ds = request.getfixturevalue(name)
    for key in (*ds.data_vars, *ds.coords):
        assert ds[key].attrs.get("units") is not None, key
        assert ds[key].attrs.get("long_name"), key
    assert ds.attrs["title"]
    assert ds.attrs["source"].startswith("Merkin 1961, ")
    # what report.figures writes: NetCDF (netcdf4) and CSV
    ds.to_netcdf(tmp_path / "f.nc", engine="netcdf4")
    ds.to_dataframe().to_csv(tmp_path / "f.csv")
    assert np.all(np.isfinite(ds["deviation" if name == "damped" else "W"].values))


# Figure 1: first integral --------------------------------------------------------------------


def test_undamped_run_is_complete_and_steady(undamped):
    ds = undamped
    assert ds.attrs["status"] == "COMPLETED"
    assert ds.attrs["damping_N_m_s"] == [0.0, 0.0, 0.0, 0.0]
    # omega < nu: the stable side of (6.6)-(6.7); and the run is genuinely non-linear
    assert ds.attrs["omega_over_nu"] < 1
    assert float(np.max(np.abs(ds["alpha"]))) > 10.0


def test_first_integral_conserved_to_integration_tolerance(undamped):
    """Merkin 1961, (3.2): V = const when v and omega are constant."""
    rel = np.abs(undamped["V_relative_variation"].values)
    assert rel.max() <= _rtol_bound(undamped)
    W = undamped["W"].values
    np.testing.assert_allclose(undamped["V_minus_V0"].values, W - W[0], rtol=0, atol=1e-20)


def test_printed_first_integral_64_is_conserved_along_the_same_trajectory(undamped):
    """The paper's own V, (6.4) as printed (misprint repaired), evaluated on the data.

    Independent of the generated model code; its constant -m v^2/2 is dropped (it cancels in
    V(t) - V(0) and would cost eight digits).
    """
    s = SYMBOLS
    ds = undamped
    frame = _frame(ds)
    v, omega = ds.attrs["v_m_s"], ds.attrs["omega_rad_s"]
    V = printed_formulas()["(6.4)"] + s.m * s.v**2 / 2
    args = (s.alpha, s.beta, s.gamma, s.delta, s.H, s.m, s.l, s.F, s.R, s.v, s.omega, s.eps0)
    assert V.free_symbols <= set(args)
    fn = sp.lambdify(args, V, "numpy")
    params = (frame.H_N_m_s, frame.mass_kg, frame.arm_m, frame.attraction_N)
    rest = (frame.earth.radius_m, v, omega, float(frame.eps0_rad(v)))
    x = _offsets_rad(ds)
    V_t = fn(*x.T, *params, *rest)
    W_printed = V_t - fn(0.0, 0.0, 0.0, 0.0, *params, *rest)
    # the same Lyapunov function W = V - V(eq) as the model's, (3.3)
    np.testing.assert_allclose(W_printed[0], ds["W"].values[0], rtol=1e-9)
    assert np.max(np.abs(V_t - V_t[0])) / W_printed[0] <= _rtol_bound(ds)


def test_second_integrator_reproduces_the_trajectory(undamped):
    """LSODA (Adams/BDF) on the model's velocities from the same initial state."""
    ds = undamped
    frame = _frame(ds)
    v, omega = ds.attrs["v_m_s"], ds.attrs["omega_rad_s"]
    y = _offsets_rad(ds) + np.array([0.0, 0.0, 0.0, float(frame.eps0_rad(v))])
    t = ds["t"].values
    sol = solve_ivp(
        lambda _, q: frame.velocities(q, v, 0.0, omega),
        (t[0], t[-1]),
        y[0],
        method="LSODA",
        t_eval=t,
        rtol=ds.attrs["rtol"] / 10,
        atol=ds.attrs["atol"] / 10,
    )
    assert sol.success
    # both global errors are bounded like W's (see _rtol_bound), relative to |y| <= 1.2 rad
    assert np.max(np.abs(sol.y.T - y)) <= _rtol_bound(ds) * np.max(np.abs(y))


# Figure 2: damped response -------------------------------------------------------------------


def _modal_amplitudes(ds, case):
    """|z_k(t)| of the simulated state in the eigenvectors of the linearization, and lambda."""
    frame = _frame(ds)
    c = ds.sel(case=case)
    lam, modes = np.linalg.eig(frame.linearization(ds.attrs["v_m_s"], float(c["omega"])))
    z = np.linalg.solve(modes, _offsets_rad(c).T).T
    return np.abs(z), lam


def test_damped_cases_and_stability_margin_66(damped):
    """Merkin 1961, (6.6)-(6.7): F - m v^2/R - m R omega^2 > 0 iff omega < nu."""
    ds = damped
    frame = _frame(ds)
    v, nu = ds.attrs["v_m_s"], ds.attrs["nu_rad_s"]
    assert list(ds["case"].values) == ["below", "above"]
    np.testing.assert_allclose(ds["omega_over_nu"], ds["omega"] / nu, rtol=1e-14)
    assert (
        float(ds["omega_over_nu"].sel(case="below"))
        < 1
        < float(ds["omega_over_nu"].sel(case="above"))
    )
    margin = frame.stability_margin_N(v, ds["omega"].values)
    np.testing.assert_allclose(ds["stability_margin"], margin, rtol=1e-12)
    assert margin[0] > 0 > margin[1]
    # sect. 7: with damping, the sign of (6.6) is the sign of -max Re lambda
    growth = [float(frame.eigenvalues(v, w).real.max()) for w in ds["omega"].values]
    np.testing.assert_allclose(ds["max_real_eigenvalue"], growth, rtol=1e-9)
    assert np.all(np.sign(ds["max_real_eigenvalue"]) == -np.sign(margin))
    for case in ("below", "above"):
        assert ds.attrs[f"status_{case}"] == "integrated to the end"
        assert np.all(np.isfinite(ds["alpha"].sel(case=case)))


def test_below_nu_the_envelope_shrinks_at_the_slowest_eigenvalue(damped):
    """sect. 7, omega < nu: every mode decays; the slowest as exp(max Re lambda t)."""
    ds = damped
    dev = ds["deviation"].sel(case="below")
    period_s = 2 * math.pi / ds.attrs["nu_rad_s"]
    first = float(dev.where(ds["t"] <= period_s).max())
    last = float(dev.where(ds["t"] >= ds["t"][-1] - period_s).max())
    assert last < first / 10
    z, lam = _modal_amplitudes(ds, "below")
    k = int(np.argmax(lam.real))
    t = ds["t"].values
    ratio = z[:, k] / (z[0, k] * np.exp(lam[k].real * t))
    # quadratic terms are of the relative order of the peak amplitude, 2e-3 rad
    np.testing.assert_allclose(ratio, 1.0, rtol=1e-2)
    assert float(ds["max_real_eigenvalue"].sel(case="below")) < 0


def test_above_nu_the_growing_mode_grows_at_its_eigenvalue(damped):
    """sect. 7, omega > nu: one mode grows as exp(max Re lambda t) (unstable by (6.6))."""
    ds = damped
    dev = ds["deviation"].sel(case="above").values
    t = ds["t"].values
    assert dev[-1] > 100 * dev[0]
    z, lam = _modal_amplitudes(ds, "above")
    k = int(np.argmax(lam.real))
    assert lam[k].real > 0
    # the quadratic terms are of the relative order of the amplitude: within 3 deg (0.052 rad)
    # allow 1.5 times that
    small = _until_first_false(dev < 3.0)
    assert t[small][-1] > 0.5 * t[-1]
    ratio = z[small, k] / (z[0, k] * np.exp(lam[k].real * t[small]))
    np.testing.assert_allclose(ratio, 1.0, rtol=1.5 * math.radians(3.0))


def test_linearized_deviation_matches_while_small(damped):
    """The dataset's linear solution exp(A t) x0 against the simulation, within 0.3 deg."""
    ds = damped
    for case in ("below", "above"):
        c = ds.sel(case=case)
        dev, lin = c["deviation"].values, c["deviation_linear"].values
        small = _until_first_false(lin < 0.3)  # deg
        assert small.sum() > 100
        # relative to the largest deviation there: quadratic terms ~ 0.3 deg = 5e-3 rad
        err = np.max(np.abs(dev - lin)[small]) / np.max(lin[small])
        assert err < 2 * math.radians(0.3)


# Plots ---------------------------------------------------------------------------------------


def test_plots_have_the_expected_axes(undamped, damped):
    import matplotlib.pyplot as plt

    figures = {f.key: f for f in FIGURES["merkin1961"]}
    fig, axes = figures["first_integral"].plot(undamped)
    try:
        assert len(axes) == 3
        assert all("(deg)" in ax.get_ylabel() for ax in axes[:2])
        assert "(1)" in axes[2].get_ylabel()
        assert axes[2].get_xlabel() == "time (h)"
        assert "(3.2)" in fig.get_suptitle()
    finally:
        plt.close(fig)
    fig, axes = figures["damped_response"].plot(damped)
    try:
        assert len(axes) == 3
        assert all("(deg)" in ax.get_ylabel() for ax in axes)
        assert axes[2].get_yscale() == "log"
        assert axes[2].get_xlabel() == "time (h)"
        assert "(6.6)" in fig.get_suptitle()
        assert "below" in axes[0].get_title() and "above" in axes[1].get_title()
    finally:
        plt.close(fig)
