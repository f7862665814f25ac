"""The three figures of Koshlyakov 1959's reproduction page: data checked independently.

Each dataset is computed once (module-scoped fixtures); the checks use a second integrator
(SciPy's DOP853), the structure of the equations (Liouville, reciprocity) and the
definitions of the plotted quantities.
"""

import math
import warnings

import matplotlib
import numpy as np
import pytest

from conftest import scipy_monodromy
from gyrodyn.constants.earth import KNOT_M_S
from gyrodyn.errors import GyrodynWarning
from gyrodyn.models.two_rotor_gyrocompass import (
    HighLatitudeCompass,
    TwoRotorGyrocompass,
    two_rotor_system,
)
from gyrodyn.reproduce import FIGURES
from gyrodyn.reproduce.koshlyakov1959 import (
    PUBLISHED,
    compute_multipliers,
    compute_stability_chart,
    compute_swing_up,
)
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.lyapunov import ReciprocalVerdict, reciprocal_invariants
from gyrodyn.stability.solve import max_amplification

matplotlib.use("Agg")

STABLE = ReciprocalVerdict.STABLE.code
LAT_RAD = math.radians(80.0)


@pytest.fixture(scope="module")
def multipliers():
    return compute_multipliers()


@pytest.fixture(scope="module")
def chart():
    return compute_stability_chart()


@pytest.fixture(scope="module")
def swing_up():
    return compute_swing_up()


@pytest.fixture(scope="module")
def datasets(multipliers, chart, swing_up):
    return {"multipliers": multipliers, "stability_chart": chart, "swing_up": swing_up}


def _system(form, speed_kn, period_min):
    """The sect. 4 compass on circulations to port started North, built here (not by the
    module under test)."""
    motion = Maneuver.circulation(LAT_RAD, speed_kn * KNOT_M_S, period_min * 60.0, 0.0, "port")
    with warnings.catch_warnings():
        # (2.2) fails by 2.5 % for the printed compass: the transformed forms warn
        warnings.simplefilter("ignore", GyrodynWarning)
        return two_rotor_system(TwoRotorGyrocompass.koshlyakov1959(), motion, form)


# --- the registry and the dataset contract --------------------------------------------------


def test_three_figures_registered():
    keys = [f.key for f in FIGURES["koshlyakov1959"]]
    assert keys == ["multipliers", "stability_chart", "swing_up"]


@pytest.mark.parametrize("key", ["multipliers", "stability_chart", "swing_up"])
def test_every_variable_has_units_and_names(datasets, key, tmp_path):
    ds = datasets[key]
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "units" in var.attrs, f"{key}: {name} has no units"
        assert var.attrs.get("long_name"), f"{key}: {name} has no long_name"
        assert isinstance(var.data, np.ndarray), f"{key}: {name} is not numpy-backed"
    assert ds.attrs["title"]
    assert ds.attrs["source"].startswith("Koshlyakov 1959")
    # what the report does with it: NetCDF (netcdf4) and CSV
    ds.to_netcdf(tmp_path / f"{key}.nc", engine="netcdf4")
    assert len(ds.to_dataframe()) > 0


# --- figure 1: multipliers --------------------------------------------------------------------


def test_multipliers_reciprocal_pairs_and_liouville(multipliers):
    """Koshlyakov 1959, (3.8) ff.: rho and 1/rho together; det M = exp(int tr A) = 1."""
    rho = multipliers["rho_real"].values + 1j * multipliers["rho_imag"].values
    for row, det in zip(rho, multipliers["det_monodromy"].values, strict=True):
        mods = np.sort(np.abs(row))
        np.testing.assert_allclose(mods * mods[::-1], 1.0, atol=1e-9)
        assert abs(np.prod(row) - 1.0) < 1e-9
        # det of the integrated M: its error is the integration error (rtol 1e-10)
        assert abs(det - 1.0) < 1e-8
    np.testing.assert_allclose(multipliers["abs_rho"].values, np.abs(rho), rtol=1e-15)


def test_multipliers_on_circle_at_paper_point_off_in_band(multipliers):
    """Koshlyakov 1959, sect. 4 and (3.8): stable at 30 kn, 4 min; the band point is not."""
    v = multipliers["verdict"].sel(case=["paper_simplified", "paper_full"]).values
    assert np.all(v == STABLE)
    on = multipliers["abs_rho"].sel(case=["paper_simplified", "paper_full"]).values
    np.testing.assert_allclose(on, 1.0, atol=1e-9)
    band = multipliers.sel(case="band_simplified")
    assert int(band["verdict"]) != STABLE
    assert float(band["abs_rho"].max()) > 1.1  # far beyond the integration error


def test_multipliers_agree_with_scipy(multipliers):
    """A1, A2 (3.9)-(3.10) and the eigenvalues of M by SciPy's DOP853 (rtol 1e-12)."""
    for case in multipliers["case"].values:
        c = multipliers.sel(case=case)
        system = _system(str(c["form"].values), float(c["speed_kn"]), float(c["period_min"]))
        M = scipy_monodromy(system.matrix, float(system.period_s))
        A1, A2 = (float(a) for a in reciprocal_invariants(M))
        # both integrators at rtol <= 1e-10 on an M of norm ~30
        assert abs(A1 - float(c["A1"])) < 1e-7
        assert abs(A2 - float(c["A2"])) < 1e-7
        eig = np.linalg.eigvals(M)
        rho = c["rho_real"].values + 1j * c["rho_imag"].values
        # simple eigenvalues: error ~ cond * 1e-10; match each to its nearest
        dist = np.abs(eig[:, None] - rho[None, :]).min(axis=1)
        assert np.max(dist) < 1e-6


def test_simplified_and_full_forms_close(multipliers):
    """(4.5) drops O(mu^2) ~ 0.04 and assumes (2.2), here 2.5 % off: A1, A2 of (1.2) differ
    from those of (4.5) by at most a few 1e-2."""
    s, f = multipliers.sel(case="paper_simplified"), multipliers.sel(case="paper_full")
    assert abs(float(s["A1"] - f["A1"])) < 0.05
    assert abs(float(s["A2"] - f["A2"])) < 0.05


# --- figure 2: the chart ----------------------------------------------------------------------


def test_chart_at_paper_point_agrees_with_scipy(chart, multipliers):
    """The grid point (30 kn, 4 min) of the chart vs an independent SciPy monodromy of (4.5)."""
    p = chart.sel(x=PUBLISHED["speed_kn"], y=PUBLISHED["period_min"], method="nearest")
    assert abs(float(p["x"]) - 30.0) < 1e-9 and abs(float(p["y"]) - 4.0) < 1e-9
    system = _system("simplified", 30.0, 4.0)
    A1, A2 = (float(a) for a in reciprocal_invariants(scipy_monodromy(system.matrix, 240.0)))
    assert abs(float(p["A1"]) - A1) < 1e-7
    assert abs(float(p["A2"]) - A2) < 1e-7
    assert int(p["verdict"]) == STABLE
    # the same point of figure 1, by the same engine
    s = multipliers.sel(case="paper_simplified")
    assert abs(float(p["A1"] - s["A1"])) < 1e-9


def test_chart_band_point_unstable_as_in_figure_1(chart, multipliers):
    band = multipliers.sel(case="band_simplified")
    p = chart.sel(x=float(band["speed_kn"]), y=float(band["period_min"]), method="nearest")
    assert int(p["verdict"]) == int(band["verdict"]) != STABLE
    assert abs(float(p["max_abs_rho"]) - float(band["abs_rho"].max())) < 1e-8


def test_chart_at_rest_is_stable(chart):
    """At speed 0, Omega = 0: constant coefficients with Omega^2 outside (nu^2, p^2),
    stable by (2.6)-(2.7); only points of coinciding multipliers may stay undecided."""
    v = chart["verdict"].isel(x=0).values
    assert np.isin(v, [STABLE, ReciprocalVerdict.UNDECIDED.code]).all()
    assert np.mean(v == STABLE) > 0.95


def test_chart_shows_an_instability_band(chart):
    assert np.any(chart["verdict"].values != STABLE)
    assert chart["verdict"].shape == (117, 101)


# --- figure 3: swing-up -----------------------------------------------------------------------


def _paper_system():
    P = PUBLISHED
    return HighLatitudeCompass.from_paper(P["p2"], P["Omega0_sq"], P["nu2"], LAT_RAD, 240.0)


def test_swing_up_starts_at_one_and_never_below(swing_up):
    """X(0) = I; det X(t) = 1 (tr A = 0 in (4.5)) makes the largest singular value >= 1."""
    amp = swing_up["amplification"].values
    assert float(swing_up["t"][0]) == 0.0
    assert abs(amp[0] - 1.0) < 1e-14
    assert np.all(amp >= 1.0 - 1e-12)
    # the worst case over x(0) bounds the response from x(0) = e1
    assert np.all(swing_up["response_energy_norm"].values <= amp + 1e-12)
    np.testing.assert_allclose(swing_up["t"][-1], 120.0, rtol=1e-15)  # pi / omega


def test_swing_up_agrees_with_max_amplification(swing_up):
    """Koshlyakov 1959, sect. 5: the history at t = T/2, and its maximum over [0, T/2]."""
    hl = _paper_system()
    w = hl.energy_weights()
    at_end, _ = max_amplification(hl.system(), 120.0, weights=w, samples=1)
    assert abs(float(swing_up["amplification"][-1]) - float(at_end)) < 1e-8
    amp, t_max = max_amplification(hl.system(), 120.0, weights=w, samples=240)
    # the figure samples every 0.25 s, max_amplification every 0.5 s: same grid points
    assert abs(float(swing_up["running_max_amplification"][-1]) - float(amp)) < 1e-8
    assert abs(swing_up.attrs["t_at_max_s"] - float(t_max)) <= 0.5
    assert float(amp) > 1.0  # (4.11) holds: a positive root m, a genuine swing-up


def test_swing_up_agrees_with_scipy(swing_up):
    """The response to x(0) = e1 and ||W X(t) W^-1||_2 by SciPy's DOP853 at 7 times."""
    from scipy.integrate import solve_ivp

    hl = _paper_system()
    idx = np.arange(0, swing_up["t"].size, 80)
    t_eval = swing_up["t"].values[idx]
    sol = solve_ivp(
        lambda t, y: (hl.matrix(t) @ y.reshape(4, 4)).ravel(),
        (0.0, 120.0),
        np.eye(4).ravel(),
        method="DOP853",
        t_eval=t_eval,
        rtol=1e-12,
        atol=1e-14,
    )
    X = sol.y.T.reshape(-1, 4, 4)
    w = hl.energy_weights()
    amp = np.linalg.norm(w[:, None] * X / w[None, :], ord=2, axis=(-2, -1))
    np.testing.assert_allclose(swing_up["amplification"].values[idx], amp, atol=1e-8)
    for k in range(4):
        got = swing_up[f"response_x{k + 1}"].values[idx]
        np.testing.assert_allclose(got, X[:, k, 0], atol=1e-9)


def test_swing_up_first_approximation(swing_up):
    """exp(m t) with m of (4.13) (printed 1.405799e-3 1/s)."""
    m = swing_up.attrs["m_per_s"]
    assert abs(m / PUBLISHED["m"] - 1) < 1e-5
    np.testing.assert_allclose(
        swing_up["first_approximation_growth"].values[-1], math.exp(m * 120.0), rtol=1e-14
    )


# --- the drawings -----------------------------------------------------------------------------


def _close(fig):
    import matplotlib.pyplot as plt

    plt.close(fig)


def _labels(ax):
    return ax.get_xlabel(), ax.get_ylabel(), ax.get_title()


def test_plot_multipliers(multipliers):
    f = FIGURES["koshlyakov1959"][0]
    fig, ax = f.plot(multipliers)
    try:
        x, y, title = _labels(ax)
        assert "Re rho" in x and "Im rho" in y and "(3.8)" in title
        assert len(ax.get_legend().get_texts()) == 1 + multipliers["case"].size
    finally:
        _close(fig)


def test_plot_chart(chart):
    f = FIGURES["koshlyakov1959"][1]
    fig, ax = f.plot(chart)
    try:
        x, y, title = _labels(ax)
        assert x == "ship speed (kn)" and y == "circulation period T (min)"
        assert "(3.8)" in title and "(4.5)" in title
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert "Koshlyakov's point (sect. 4)" in texts
    finally:
        _close(fig)


def test_plot_swing_up(swing_up):
    f = FIGURES["koshlyakov1959"][2]
    fig, axes = f.plot(swing_up)
    try:
        assert len(axes) == 3
        assert axes[-1].get_xlabel() == "time t (s)"
        assert "sect. 5" in axes[0].get_title()
        assert all("dimensionless" in a.get_ylabel() for a in axes)
    finally:
        _close(fig)
