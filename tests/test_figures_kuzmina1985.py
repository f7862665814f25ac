"""The figures of Kuzmina 1985's reproduction page, and the GimbalDrift result object."""

import math

import matplotlib
import numpy as np
import pytest

from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift
from gyrodyn.bounds.successive import successive_approximations
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
from gyrodyn.reproduce import kuzmina1985 as k85

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def datasets():
    return {f.key: f.compute() for f in k85.FIGURES}


@pytest.fixture(scope="module")
def drift():
    return k85._analysis()


def test_figure_keys():
    assert [f.key for f in k85.FIGURES] == ["alpha_approximations", "bound_band", "drift_rates"]


def test_units_and_metadata(datasets):
    """Contract of gyrodyn.reproduce.figures: units and long_name on every variable."""
    for key, ds in datasets.items():
        assert ds.attrs["title"] and "Kuzmina 1985" in ds.attrs["source"], key
        for name, var in {**ds.data_vars, **ds.coords}.items():
            assert var.attrs.get("units"), (key, name)
            assert var.attrs.get("long_name"), (key, name)


def test_exact_inside_band(datasets):
    """Kuzmina 1985, eq. (2.8): alpha(t) - alpha0 lies in the rigorous enclosure at every
    time where it was evaluated (16 times, the last at T)."""
    ds = datasets["bound_band"]
    lo, hi = ds["alpha_lower"].values, ds["alpha_upper"].values
    node = np.isfinite(lo)
    assert node.sum() == 16 and node[-1]
    exact = ds["alpha_exact"].values[node]
    # the integration error of the exact solution (rtol 1e-13 on ~1e-2 rad) is ~1e-15 rad:
    # far below the smallest margin, so no tolerance is added
    assert np.all(lo[node] <= exact) and np.all(exact <= hi[node])
    # the band is centred on X_2 (the hierarchy vs the ball integrals, rtol 1e-12)
    centre = (lo[node] + hi[node]) / 2
    x2 = ds["alpha_X2"].values[node]
    assert np.allclose(centre, x2, rtol=0, atol=1e-12 + 1e-9 * np.abs(x2).max())
    # at T it is the enclosure of reproduce_kuzmina1985(), times T
    T = ds.attrs["T_s"]
    ours = k85.reproduce_kuzmina1985()["drift_bound"]
    assert lo[-1] / T == pytest.approx(ours[0], rel=1e-12)
    assert hi[-1] / T == pytest.approx(ours[1], rel=1e-12)


def test_published_enclosure_at_T(datasets):
    """Kuzmina 1985, eq. (3.2): -0.204 <= (alpha(T) - alpha0)/T <= 0.076 1/s, drawn at T only,
    and it contains ours."""
    ds = datasets["bound_band"]
    plo, phi = ds["alpha_published_lower"].values, ds["alpha_published_upper"].values
    assert np.isfinite(plo).sum() == 1 and np.isfinite(plo[-1])
    T = ds.attrs["T_s"]
    assert plo[-1] / T == pytest.approx(-0.204) and phi[-1] / T == pytest.approx(0.076)
    assert plo[-1] <= ds["alpha_lower"].values[-1] < ds["alpha_upper"].values[-1] <= phi[-1]


def test_second_approximation_is_closer(datasets, drift):
    """Kuzmina 1985, eq. (1.3): alpha - X_1 is second order in eps, alpha - X_2 third order,
    so their ratio is O(eps) with the secular growth over tau_T = T/t* (about 7.7)."""
    ds = datasets["alpha_approximations"]
    exact = ds["alpha_exact"].values
    err1 = np.abs(exact - ds["alpha_X1"].values).max()
    err2 = np.abs(exact - ds["alpha_X2"].values).max()
    tau_T = float(ds["tau"].values[-1])
    assert err2 < err1
    assert err2 / err1 <= drift.eps * tau_T  # 0.026 vs 0.047
    # and the error of X_2 is the third-order term x_3, up to fourth order (relative O(eps tau))
    x3 = ds["alpha_x3"].values
    residual = np.abs(exact - ds["alpha_X2"].values - x3).max()
    assert residual <= drift.eps * tau_T * np.abs(x3).max()


def test_error_orders_by_scaling():
    """Kuzmina 1985, eq. (1.3): x_k is homogeneous of degree k in x0, so halving alpha'0
    divides alpha(T) - X_1(T) by about 4 and alpha(T) - X_2(T) by about 8 (the next order
    changes the ratios by O(eps tau_T) ~ 5 %, hence the 15 % tolerance)."""
    gyro = GimbalGyroscope.kuzmina1985()
    beta0 = math.radians(30.0)
    T, ts = gyro.nutation_period_s(beta0), gyro.time_scale_s(beta0)
    problem = gyro.scaled_problem(beta0)
    errors = []
    for rate in (8.0, 4.0):
        exact = float(gyro.simulate(beta0, rate, 0.0, T).sol(T)[0])
        approx = successive_approximations(problem, [0, 0, ts * rate, 0], [0.0, T / ts], 2)
        X = np.cumsum(approx.terms[:, -1, 0])
        errors.append((exact - X[0], exact - X[1]))
    (e1, e2), (h1, h2) = errors
    assert e1 / h1 == pytest.approx(4.0, rel=0.15)
    assert e2 / h2 == pytest.approx(8.0, rel=0.15)


def test_drift_rates_agree(datasets, drift):
    """Kuzmina 1985, sect. 3: the figure's numbers are those of reproduce_kuzmina1985()."""
    ds = datasets["drift_rates"]
    row = {str(e): i for i, e in enumerate(ds["estimate"].values)}
    v, lo, hi = ds["drift"].values, ds["drift_lower"].values, ds["drift_upper"].values
    side = k85.reproduce_kuzmina1985()["side_by_side"]

    def at(prefix):
        (i,) = [i for label, i in row.items() if label.startswith(prefix)]
        return i

    assert v[at("exact")] == side["drift_over_T_exact"] == drift.drift_over_T
    i = at("rigorous enclosure")
    assert [lo[i], hi[i]] == side["drift_bound_ours"]
    assert lo[i] <= v[at("exact")] <= hi[i]  # (2.8): the enclosure contains the exact drift
    i = at("enclosure, published")
    assert [lo[i], hi[i]] == side["drift_bound_published"]
    assert v[at("second approximation")] == pytest.approx(side["second_approximation_drift"])
    assert v[at("mean drift")] == side["mean_drift_true_period"]
    assert v[at("Magnus (averaging), ours")] == side["magnus_drift"]
    assert v[at("Magnus, published")] == side["magnus_drift_published"] == -0.021
    assert list(ds["published"].values).count(1) == 2


def test_repr(drift):
    text = repr(drift)
    assert len(text.splitlines()) <= 10 and "array" not in text
    lo, hi = drift.drift_bound
    for value in (drift.drift_over_T, lo, hi, drift.alpha2_T / drift.T, drift.mean_drift,
                  drift.magnus_drift):  # fmt: skip
        assert f"{value:.6f}" in text
    # the paper's numbers behind them: T |cos beta0| = 5.130e-3 s (sect. 3), alpha2(T)/T
    # = -0.064 1/s (sect. 3)
    assert drift.T * math.cos(math.radians(30.0)) == pytest.approx(5.130e-3, abs=5e-7)
    assert drift.alpha2_T / drift.T == pytest.approx(-0.064, abs=5e-4)
    assert f"{drift.T * 1e3:.6g} ms" in text and "rad/s" in text


def test_to_xarray_round_trips_to_dict(drift):
    d, ds = drift.to_dict(), drift.to_xarray()
    for var in ds.data_vars.values():
        assert var.attrs["units"] and var.attrs["long_name"]
    flat = {k: v for k, v in d.items() if isinstance(v, int | float) and not isinstance(v, bool)}
    flat.update({f"bound_{k}": v for k, v in d["bound_terms"].items() if k != "units"})
    flat.update(d["cross_checks"])
    flat["drift_bound_lower"], flat["drift_bound_upper"] = d["drift_bound"]
    flat["alpha2_T_enclosure_lower"], flat["alpha2_T_enclosure_upper"] = d["alpha2_T_enclosure"]
    for name, value in flat.items():
        assert float(ds[name].values) == value, name
    assert int(ds["drift_bound_applies"].values) == int(d["drift_bound_applies"])
    assert ds["T"].attrs["units"] == "s" and ds["drift_over_T"].attrs["units"] == "rad/s"


def test_to_xarray_without_bound():
    """Where (2.7) fails the enclosure is NaN and the plot leaves it out."""
    import matplotlib.pyplot as plt

    r = analyze_gimbal_drift(GimbalGyroscope.kuzmina1985(), math.radians(30.0), 40.0, 0.0,
                             pieces=16)  # fmt: skip
    assert r.drift_bound is None
    ds = r.to_xarray()
    assert math.isnan(float(ds["drift_bound_lower"].values))
    assert "none" in repr(r)
    fig, _ = r.plot()
    plt.close(fig)


def test_plots_return_figures(datasets, drift):
    import matplotlib.pyplot as plt

    for f in k85.FIGURES:
        fig, axes = f.plot(datasets[f.key])
        assert isinstance(fig, matplotlib.figure.Figure) and len(axes) >= 1
        axes = np.ravel(axes)
        assert all(ax.get_xlabel() or ax.get_ylabel() for ax in axes)  # labelled
        assert "s)" in axes[-1].get_xlabel()  # with units: time (ms) or rate (1/s)
        plt.close(fig)
    fig, axes = drift.plot()
    assert isinstance(fig, matplotlib.figure.Figure) and "rad/s" in axes[0].get_xlabel()
    plt.close(fig)
