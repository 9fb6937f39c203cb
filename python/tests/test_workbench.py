"""The measured-data workbench: cross-spectra, coherence and H1 against
scipy.signal, densities on shared bins against numpy, and the FRF estimated
from a simulated quarter car on a random road against the model's frf."""

import numpy as np
import pytest

import roughride

signal = pytest.importorskip("scipy.signal")


def _fir_pair(n=256 * 200, noise=0.5, seed=3):
    rng = np.random.default_rng(seed)
    x = rng.standard_normal(n)
    y = signal.lfilter([0.5, 1.0, -0.3], [1.0], x) + noise * rng.standard_normal(n)
    return x, y


def test_cross_spectra_equal_scipy():
    x, y = _fir_pair()
    fs = 200.0
    r = roughride.cross_spectra(x, y, fs=fs, segment=256)
    kw = dict(fs=fs, window="hann", nperseg=256, noverlap=128, detrend="constant")
    f, pxy = signal.csd(x, y, **kw)
    _, pxx = signal.welch(x, **kw)
    _, pyy = signal.welch(y, **kw)
    _, coh = signal.coherence(x, y, **kw)
    np.testing.assert_allclose(r["frequency_hz"], f, rtol=1e-12)
    np.testing.assert_allclose(r["csd"], pxy, rtol=1e-9, atol=1e-12 * np.abs(pxy).max())
    np.testing.assert_allclose(r["pxx"], pxx, rtol=1e-9)
    np.testing.assert_allclose(r["pyy"], pyy, rtol=1e-9)
    np.testing.assert_allclose(r["coherence"], coh, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r["h1"], pxy / pxx, rtol=1e-9)
    assert r["segments"] == (len(x) - 256) // 128 + 1


def test_frf_cli_equals_python(cli, tmp_path):
    x, y = _fir_pair(n=256 * 40)
    path = tmp_path / "pair.csv"
    t = np.arange(len(x)) / 200.0
    np.savetxt(path, np.column_stack([t, x, y]), delimiter=",", header="t,u,y", comments="", fmt="%.17g")
    j = cli.json("signal", path, "frf", "--input", "u", "--column", "y", "--segment", "256")
    r = roughride.cross_spectra(x, y, fs=200.0, segment=256)
    np.testing.assert_allclose(j["magnitude"], np.abs(r["h1"]), rtol=1e-9)
    np.testing.assert_allclose(j["magnitude_upper"], r["magnitude_upper"], rtol=1e-9)
    np.testing.assert_allclose(j["coherence"], r["coherence"], rtol=1e-9, atol=1e-14)
    assert j["equivalent_averages"] == pytest.approx(r["equivalent_averages"], rel=1e-12)


def test_densities_share_bins_and_match_numpy():
    rng = np.random.default_rng(1)
    a, b = rng.normal(0, 1, 50000), rng.normal(0.5, 2, 50000)
    d = roughride.densities([a, b], bins=30, range=(-3.0, 3.0))
    edges = np.linspace(-3, 3, 31)
    for s, v in zip(d["series"], (a, b)):
        counts, _ = np.histogram(v, bins=edges)
        np.testing.assert_allclose(s["density"], counts / (len(v) * 0.2), rtol=1e-12)
        assert s["outside"] == pytest.approx(np.mean((v < -3) | (v > 3)), abs=1e-12)
    np.testing.assert_allclose(d["x"], 0.5 * (edges[1:] + edges[:-1]), rtol=1e-12, atol=1e-15)


def test_quarter_car_frf_estimated_from_a_random_road_matches_the_model():
    """Simulate on a random road; estimate H from the road under the tyre to
    body.az (Welch H1, 95 % bounds); compare with roughride.frf."""
    model = roughride.load_model("quarter-car")
    speed_kmh = 72.0
    v = speed_kmh / 3.6
    road = roughride.load_road("iso8608:C", length=3000.0, dx=0.05, seed=7)
    run = roughride.simulate(model, road, speed_kmh, rate=200.0)
    t, x = run["t"], run["x"]
    u = np.interp(x, road.x, road[0])  # road elevation under the tyre, m
    fs = 1.0 / (t[1] - t[0])
    est = roughride.cross_spectra(u, run["body.az"], fs=fs, segment="10s")
    model_frf = roughride.frf(model, "body.az", "tire", band="0.05:100", points=4000)
    f = est["frequency_hz"]
    band = (f >= 0.5) & (f <= 20.0) & (est["coherence"] >= 0.9)
    assert band.sum() > 100
    mag_model = np.interp(np.log(f[band]), np.log(model_frf["frequency_hz"]), model_frf["magnitude"])
    inside = (mag_model >= est["magnitude_lower"][band]) & (mag_model <= est["magnitude_upper"][band])
    assert inside.mean() > 0.85
    err_db = 20 * np.log10(np.abs(est["h1"][band]) / mag_model)
    assert np.sqrt(np.mean(err_db ** 2)) < 0.5


def test_resample_onto_and_record_lag_are_the_cli_operations():
    """resample_onto interpolates linearly (exact on a line) and refuses to
    extrapolate unless crop; record_lag finds a known sub-sample delay."""
    import numpy as np
    import roughride
    axis = np.linspace(0.0, 10.0, 101)
    onto = np.array([-1.0, 0.05, 3.33, 9.99, 12.0])
    r = roughride.resample_onto(axis, [2.0 * axis + 1.0], onto, crop=True)
    assert (r["first"], r["last"]) == (1, 4)
    np.testing.assert_allclose(r["columns"][0], 2.0 * onto[1:4] + 1.0, rtol=1e-14)
    with pytest.raises(roughride.InputError):
        roughride.resample_onto(axis, [axis], onto)
    t = np.arange(4000) / 200.0
    rng = np.random.default_rng(3)
    f, ph = rng.uniform(0.3, 30.0, 40), rng.uniform(0, 2 * np.pi, 40)
    sig = lambda u: (np.sin(2 * np.pi * f[:, None] * u + ph[:, None]) / np.sqrt(f[:, None])).sum(axis=0)
    lag = roughride.record_lag(sig(t), sig(t - 0.2113), 200)
    assert lag["lag"] == pytest.approx(0.2113 * 200, abs=0.05)
    assert lag["correlation"] > 0.99 and not lag["at_limit"]
