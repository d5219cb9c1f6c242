"""Measured data (CUReT, NIST, CSV) and the fitter: readers against the raw files, fits that
recover known parameters, the dataclass result, errors, and the CLI's `fit` where it has one."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

import pitted
from conftest import REPO

DATA = Path(os.environ.get("PITTED_DATA_DIR", REPO.parent / "shared" / "data"))
CURET = DATA / "curet-brdf"
NIST = DATA / "nist-ptfe-brdf" / "PTFE.data.csv"

needs_curet = pytest.mark.skipif(not (CURET / "abrdf.dat").exists(),
                                 reason=f"CUReT data not found in {CURET}")


@pytest.fixture(scope="module")
def curet():
    return pitted.load_curet(CURET)


# -- readers --------------------------------------------------------------------------------------


@needs_curet
def test_curet_matches_raw_files(curet):
    table = np.loadtxt(CURET / "table.txt")
    rows = np.loadtxt(CURET / "abrdf.dat")
    assert len(curet) == rows.shape[0] == 61 and table.shape == (205, 5)
    assert curet.sample_numbers() == [int(x) for x in rows[:, 0]]
    ti, pi, to, po = curet.geometries(degrees=False)
    # table.txt: index θv φv θi φi (radians)
    np.testing.assert_array_equal(ti, table[:, 3])
    np.testing.assert_array_equal(to, table[:, 1])
    np.testing.assert_allclose(np.cos(pi), np.cos(table[:, 4]), atol=1e-15)
    np.testing.assert_allclose(np.cos(po), np.cos(table[:, 2]), atol=1e-15)
    np.testing.assert_allclose(curet.geometries()[0], np.degrees(table[:, 3]), rtol=1e-15)
    for number in (11, 1, 61):
        raw = rows[rows[:, 0] == number, 1:][0]
        np.testing.assert_array_equal(curet.raw_values(number), raw)
        missing = np.signbit(raw)  # negative, including -0.000
        assert curet.missing_count(number) == missing.sum()
        d = curet.sample(number)
        assert len(d) == (~missing).sum()
        np.testing.assert_array_equal(d.brdf, raw[~missing])
        np.testing.assert_array_equal(d.weight, 1.0)
        np.testing.assert_array_equal(d.angles(degrees=False)[0], table[~missing, 3])
    assert pitted.CuretDatabase.sample_name(11) == "rough plaster"
    assert pitted.CuretDatabase.sample_name(12) is None


@needs_curet
def test_curet_missing_values_are_left_out(curet):
    counts = {n: curet.missing_count(n) for n in curet.sample_numbers()}
    n, count = max(counts.items(), key=lambda kv: kv[1])
    assert count > 0, "CUReT has negative (missing) values in some samples"
    assert len(curet.sample(n)) == 205 - count
    assert np.all(curet.sample(n).brdf >= 0)


def test_curet_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        pitted.load_curet(tmp_path / "nowhere")
    (tmp_path / "abrdf.dat").write_text("1 0.1 0.2\n")
    (tmp_path / "table.txt").write_text("1 0.1 0.0 0.2 0.0\n2 0.3 x 0.2 0.0\n")
    with pytest.raises(ValueError, match=r"table\.txt line 2, column 7: φv 'x' is not a number"):
        pitted.load_curet(tmp_path)


@needs_curet
def test_curet_unknown_sample(curet):
    with pytest.raises(ValueError, match="99"):
        curet.sample(99)


def test_measurements_constructor_and_csv(tmp_path):
    ti, to = np.array([10.0, 20.0, 30.0]), np.array([5.0, 15.0, 25.0])
    m = pitted.Measurements(ti, 0.0, to, 180.0, [0.1, 0.2, 0.3], weight=[1, 2, 0])
    assert len(m) == 3 and repr(m) == "Measurements(n=3)"
    np.testing.assert_allclose(m.theta_i, ti, rtol=1e-15)
    np.testing.assert_allclose(m.phi_o, 180.0, rtol=1e-15)
    np.testing.assert_array_equal(m.weight, [1.0, 2.0, 0.0])
    np.testing.assert_array_equal(m.angles(degrees=False)[2], np.array([math.radians(x) for x in to]))
    assert m.weighted_mean() == pytest.approx((0.1 + 0.4) / 3)
    # specular angle: mirror of (θi, 0) is (θi, 180°); here Δφ = 180°, so |θo − θi|
    np.testing.assert_allclose(m.specular_angle(), np.abs(to - ti), rtol=1e-9)
    assert len(m.without_specular(4.9)) == 3 and len(m.without_specular(5.1)) == 0
    path = tmp_path / "m.csv"
    path.write_text("theta_i,phi_i,theta_o,phi_o,brdf,weight\n"
                    + "".join(f"{a},0,{b},180,{f},{w}\n" for a, b, f, w in
                              zip(ti, to, [0.1, 0.2, 0.3], [1, 2, 0])))
    c = pitted.load_csv(path)
    for attr in ("theta_i", "phi_i", "theta_o", "phi_o", "brdf", "weight"):
        np.testing.assert_array_equal(getattr(c, attr), getattr(m, attr))
    path.write_text("theta_i,phi_i,theta_o,phi_o,brdf\n10,0,5,0,abc\n")
    with pytest.raises(ValueError, match=r"m\.csv line 2, column 10: brdf 'abc' is not a number"):
        pitted.load_csv(path)
    with pytest.raises(FileNotFoundError):
        pitted.load_csv(tmp_path / "none.csv")


def test_measurements_validation_messages():
    with pytest.raises(ValueError) as ref:
        pitted.brdf(95, 0, 10, 0)
    with pytest.raises(ValueError) as err:
        pitted.Measurements([10, 95], 0, 10, 0, 0.1)
    assert str(err.value) == str(ref.value)
    with pytest.raises(ValueError, match=r"weight must be in \[0, ∞\) \(finite\), got -1"):
        pitted.Measurements(10, 0, 10, 0, 0.1, weight=-1)
    with pytest.raises(ValueError, match="brdf must be a finite number"):
        pitted.Measurements(10, 0, 10, 0, float("nan"))


@pytest.mark.skipif(not NIST.exists(), reason=f"NIST data not found at {NIST}")
def test_nist_reader():
    d = pitted.load_nist(NIST)
    assert len(d) > 100
    assert np.all((d.theta_i >= 0) & (d.theta_i <= 90))
    one = pitted.load_nist(NIST, wavelength=0.532)
    assert len(one) <= len(d)
    with pytest.raises(ValueError, match="wavelength"):
        pitted.load_nist(NIST, wavelength=0.777)
    f = pitted.fit(d, "lambert")
    assert 0.9 < f.params["albedo"] <= 1.0  # PTFE is nearly a white Lambertian diffuser


# -- fits -----------------------------------------------------------------------------------------


def synthetic(params, model="pitted"):
    """Noise-free data from a model at CUReT-like geometries."""
    rng = np.random.default_rng(42)
    n = 300
    ti, to = rng.uniform(0, 80, n), rng.uniform(0, 80, n)
    pi, po = rng.uniform(0, 360, n), rng.uniform(0, 360, n)
    if model == "pitted":
        f = pitted.brdf(ti, pi, to, po, **params)
    elif model == "oren-nayar":
        f = pitted.oren_nayar(ti, pi, to, po, **params)
    else:
        f = pitted.lambert(ti, pi, to, po, **params)
    return pitted.Measurements(ti, pi, to, po, f)


def test_fit_recovers_pitted_parameters():
    data = synthetic(dict(albedo=0.7, aperture=50.0, coverage=0.8))
    r = pitted.fit(data, "pitted")
    assert r.model == "pitted" and r.converged
    assert list(r.params) == ["albedo", "aperture", "coverage"]
    assert r.params["albedo"] == pytest.approx(0.7, rel=1e-6)
    assert r.params["aperture"] == pytest.approx(50.0, rel=1e-6)  # degrees
    assert r.params["coverage"] == pytest.approx(0.8, rel=1e-6)
    assert r.rms < 1e-8 and r.n == 300 and r.free_parameters == 3
    rad = pitted.fit(data, "pitted", degrees=False)
    assert rad.params["aperture"] == pytest.approx(math.radians(50.0), rel=1e-6)
    # predict reproduces measured + residuals
    np.testing.assert_allclose(r.predict(data.theta_i, data.phi_i, data.theta_o, data.phi_o),
                               data.brdf + r.residuals, rtol=1e-12)


def test_fit_recovers_oren_nayar_and_lambert():
    r = pitted.fit(synthetic(dict(albedo=0.6, sigma=25.0), "oren-nayar"), "oren-nayar")
    assert r.params["sigma"] == pytest.approx(25.0, rel=1e-5)
    assert r.params["albedo"] == pytest.approx(0.6, rel=1e-6)
    r = pitted.fit(synthetic(dict(albedo=0.45), "lambert"), "lambert")
    assert r.params == {"albedo": pytest.approx(0.45, rel=1e-12)}


def test_fit_result_is_a_dataclass():
    r = pitted.fit(synthetic(dict(albedo=0.5, aperture=70.0)), "pitted")
    assert dataclasses.is_dataclass(r)
    d = dataclasses.asdict(r)
    assert set(d) >= {"model", "params", "stderr", "at_bound", "rms", "rel_rms", "n",
                      "free_parameters", "bic", "residuals", "converged"}
    assert isinstance(r.residuals, np.ndarray) and r.residuals.shape == (300,)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.rms = 0.0
    assert "FitResult(model='pitted'" in repr(r)


def test_mixture_and_options():
    data = synthetic(dict(albedo=0.8, apertures=[(30.0, 1.0), (60.0, 1.0)], coverage=0.6))
    r = pitted.fit(data, "pitted-mixture", mixture_apertures=[30.0, 60.0, 90.0])
    assert r.params["albedo"] == pytest.approx(0.8, rel=1e-4)
    weights = {k: v for k, v in r.params.items() if k.startswith("weight_")}
    assert len(weights) == 3
    assert sum(weights.values()) == pytest.approx(0.6, rel=1e-4)
    with pytest.raises(ValueError, match="model"):
        pitted.fit(data, "nonsense")
    with pytest.raises(ValueError):
        pitted.fit(data, "pitted-mixture", mixture_apertures=[60.0, 30.0])


def test_fit_many_and_best_fit():
    sets = [synthetic(dict(albedo=0.7, aperture=50.0, coverage=0.8)),
            synthetic(dict(albedo=0.45), "lambert")]
    rows = pitted.fit_many(sets)
    assert [[f.model for f in row] for row in rows] == [list(pitted.ALL_MODELS)] * 2
    single = pitted.fit(sets[0], "pitted")
    assert rows[0][0].params == single.params and rows[0][0].rms == single.rms
    assert pitted.best_fit(rows[0]).model in ("pitted", "pitted-mixture")
    assert pitted.best_fit(rows[1]).model == "lambert"
    assert pitted.best_fit([]) is None
    empty = pitted.Measurements([], [], [], [], [])
    with pytest.raises(ValueError):
        pitted.fit(empty, "pitted")
    mixed = pitted.fit_many([empty, sets[1]], ["lambert"], return_exceptions=True)
    assert isinstance(mixed[0][0], ValueError) and mixed[1][0].model == "lambert"
    with pytest.raises(ValueError):
        pitted.fit_many([empty], ["lambert"])


@needs_curet
def test_rough_plaster_fit_equals_cli(pitted_cli, curet):
    """CUReT sample 11 (the paper's rough plaster), against `pitted fit` where the CLI has it."""
    r = pitted_cli.run("fit", "--curet-dir", str(CURET), "--sample", "11", "--model", "pitted",
                       "--json")
    if r.returncode != 0 and ("unrecognized" in r.stderr or "invalid" in r.stderr):
        pytest.skip(f"the CLI has no `fit --json` here: {r.stderr.strip()[:200]}")
    assert r.returncode == 0, r.stderr
    ref = json.loads(r.stdout)
    ref = ref[0] if isinstance(ref, list) else ref
    got = pitted.fit(curet.sample(11), "pitted")
    # the same deterministic fit; parameters to the optimiser's tolerance (a CLI built at another
    # optimisation level may stop an iteration apart), the RMS (flat at the optimum) closer
    for name, value in ref["params"].items():
        key = name[:-4] if name.endswith("_deg") else name
        assert got.params[key] == pytest.approx(value, rel=1e-6, abs=1e-9), name
    assert got.rms == pytest.approx(ref["rms"], rel=1e-9)
    assert got.rel_rms == pytest.approx(ref["rel_rms"], rel=1e-9)
    assert got.n == ref["n"]
