"""Textons, histograms, layouts and textures: numpy arrays in dataclasses, the identities of
MATH.md §5 (orifice mean = BRDF · cos θi, texture mean = model), and equality with the CLI's
`texton --stats` / `texture --stats`."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import pitted

GEOMETRIES = [  # θi, φi, θo, φo, aperture, albedo
    (30.0, 0.0, 20.0, 0.0, 90.0, 0.8),
    (45.0, 0.0, 30.0, 90.0, 60.0, 0.9),
    (50.0, 10.0, 50.0, 40.0, 30.0, 1.0),
    (0.0, 0.0, 0.0, 0.0, 90.0, 0.8),
]


@pytest.mark.parametrize("g", GEOMETRIES)
def test_texton_orifice_mean_is_brdf_times_cos(g):
    ti, pi, to, po, ap, rho = g
    t = pitted.texton(ti, pi, to, po, aperture=ap, albedo=rho, width=128, height=128)
    cos_i = math.cos(math.radians(ti))
    single, multiple = pitted.brdf_parts(ti, pi, to, po, aperture=ap, albedo=rho)
    assert t.orifice_mean_radiance[0] == pytest.approx((single + multiple) * cos_i, rel=2e-3)
    assert t.orifice_single_radiance[0] == pytest.approx(single * cos_i, rel=3e-3)
    assert t.orifice_multiple_radiance[0] == pytest.approx(multiple * cos_i, rel=1e-9)
    assert t.plane_radiance[0] == pytest.approx(rho / math.pi * cos_i, rel=1e-12)


def test_texton_arrays():
    t = pitted.texton(30, 0, 40, 180, aperture=70, albedo=0.6, width=96, height=64)
    assert dataclasses.is_dataclass(t)
    assert t.radiance.shape == (64, 96) and t.radiance.dtype == np.float32
    assert t.single.shape == t.multiple.shape == (64, 96)
    np.testing.assert_allclose(t.single + t.multiple, t.radiance, rtol=1e-6, atol=1e-7)
    assert t.classes.shape == (64, 96, 3)
    np.testing.assert_allclose(t.classes.sum(axis=-1), 1.0, rtol=1e-6)
    # the mean of the pixels is the mean radiance (every pixel has the same number of samples)
    assert t.radiance.astype(np.float64).mean() == pytest.approx(t.mean_radiance[0], rel=1e-6)
    # far from the pit: plane radiance
    assert t.radiance[0, 0] == pytest.approx(t.plane_radiance[0], rel=1e-6)
    rgb = pitted.texton(30, 0, 40, 180, aperture=70, albedo=(0.2, 0.5, 0.9), width=32, height=32)
    assert rgb.radiance.shape == (32, 32, 3)
    f = pitted.brdf(30, 0, 40, 180, aperture=70, albedo=np.array([0.2, 0.5, 0.9]))
    np.testing.assert_allclose(rgb.orifice_mean_radiance, f * math.cos(math.radians(30)), rtol=5e-3)
    spectral = pitted.texton(30, 0, 40, 180, aperture=70, spectrum=[(450, 0.2), (650, 0.9)],
                             width=16, height=16)
    assert spectral.radiance.shape == (16, 16, 3)


def test_texton_histogram():
    ti, to, ap, rho = 45.0, 30.0, 90.0, 0.8
    h = pitted.texton_histogram(ti, 0, to, 180, aperture=ap, albedo=rho, bins=40, width=128,
                                height=128, include_plane=True)
    t = pitted.texton(ti, 0, to, 180, aperture=ap, albedo=rho, width=128, height=128)
    assert dataclasses.is_dataclass(h) and h.bins == 40 and h.counts.shape == (40, 3)
    assert h.total == 128 * 128 * 16 and h.fraction.sum() == pytest.approx(1.0)
    np.testing.assert_array_equal(h.counts.sum(axis=0) + np.array(h.below) + np.array(h.above),
                                  np.array(t.class_samples))
    # the shadowed cavity is one narrow mode at the diffuse radiance (ρ/π) H_diff
    psi = math.radians(ap)
    h_diff = rho * math.sin(psi) ** 2 / (4 * (1 - rho * math.sin(psi / 2) ** 2)) * math.cos(
        math.radians(ti))
    k = int(np.argmax(h.counts[:, 2]))
    assert h.edges[k] <= rho / math.pi * h_diff <= h.edges[k + 1]
    assert np.count_nonzero(h.counts[:, 2]) == 1
    no_plane = pitted.texton_histogram(ti, 0, to, 180, aperture=ap, albedo=rho, bins=40,
                                       width=128, height=128, include_plane=False,
                                       range=(0.0, 0.5))
    assert no_plane.counts[:, 0].sum() == 0 and no_plane.excluded_plane_samples == t.class_samples[0]
    assert no_plane.range == (0.0, 0.5)


def test_texton_equals_cli(pitted_cli):
    args = ["texton", "--theta-i=40", "--theta-o=25", "--phi-o=120", "--aperture=75",
            "--albedo=0.7", "--size=64x48", "--stats"]
    r = pitted_cli.run(*args)
    if r.returncode != 0 and "unrecognized" in r.stderr:
        pytest.skip("the CLI has no texton command here")
    assert r.returncode == 0, r.stderr
    ref = json.loads(r.stdout)
    t = pitted.texton(40, 0, 25, 120, aperture=75, albedo=0.7, width=64, height=48)
    assert t.mean_radiance[0] == pytest.approx(ref["mean_radiance"], rel=1e-12)
    assert t.orifice_mean_radiance[0] == pytest.approx(ref["orifice_mean_radiance"], rel=1e-12)
    assert t.orifice_fraction == pytest.approx(ref["coverage"], rel=1e-12)
    assert t.max_pixel == pytest.approx(ref["max_radiance"], rel=1e-6)
    h = pitted.texton_histogram(40, 0, 25, 120, aperture=75, albedo=0.7, width=64, height=48,
                                bins=ref["histogram"]["bins"])
    np.testing.assert_allclose(h.edges, ref["histogram"]["edges"], rtol=1e-12)
    np.testing.assert_allclose(h.fraction, ref["histogram"]["fraction"], rtol=1e-12, atol=0)
    np.testing.assert_allclose(h.class_fractions[:, 2], ref["histogram"]["shadowed"], rtol=1e-12)


def test_layouts():
    lay = pitted.layout(300, 200, coverage=0.4, diameter=20, seed=3)
    assert isinstance(lay, pitted.Layout) and len(lay) > 10
    assert lay.coverage == pytest.approx(0.4, abs=0.02)
    np.testing.assert_allclose(lay.diameter, 20.0)
    np.testing.assert_allclose(lay.aperture, 90.0)
    assert np.all((lay.x >= 0) & (lay.x < 300) & (lay.y >= 0) & (lay.y < 200))
    same = pitted.layout(300, 200, coverage=0.4, diameter=20, seed=3)
    np.testing.assert_array_equal(same.x, lay.x)
    mixed = pitted.layout(300, 300, coverage=0.3, diameter_range=(8, 24),
                          apertures=[(30, 1), (90, 1)], kind="poisson", seed=2)
    assert set(np.round(mixed.aperture, 9)) <= {30.0, 90.0}
    assert sum(w for _, w in mixed.aperture_weights()) == pytest.approx(1.0)
    hexl = pitted.layout(256, 256, coverage=0.8, diameter=16, kind="hex")
    assert hexl.coverage > 0.7
    explicit = pitted.Layout(100, 100, [25, 75], [50, 50], 30, aperture=[60, 90])
    assert len(explicit) == 2 and explicit.coverage == pytest.approx(2 * math.pi * 15**2 / 1e4)
    with pytest.raises(ValueError):
        pitted.Layout(100, 100, [25, 40], [50, 50], 30)  # overlapping
    with pytest.raises(ValueError, match="coverage"):
        pitted.layout(100, 100, coverage=1.5, diameter=10)
    with pytest.raises(ValueError, match="exactly one of"):
        pitted.layout(100, 100, coverage=0.3)
    with pytest.raises(ValueError, match="kind"):
        pitted.layout(100, 100, coverage=0.3, diameter=10, kind="square")


@pytest.mark.parametrize("albedo", [0.7, (0.9, 0.5, 0.2)])
def test_texture_mean_equals_model(albedo):
    w, h = 192, 160
    dom = pitted.texture_domain(w, h, 40.0, 30.0)
    assert dom[0] == w and dom[1] == pytest.approx(h / math.cos(math.radians(40.0)))
    lay = pitted.layout(*dom, coverage=0.45, diameter=18, aperture_range=(40, 90), seed=5)
    tex = pitted.texture(lay, 35, 0, 40, 30, albedo=albedo, width=w, height=h,
                         samples_per_pixel=4)
    nc = 1 if isinstance(albedo, float) else 3
    assert tex.radiance.shape == ((h, w) if nc == 1 else (h, w, 3))
    assert tex.radiance.dtype == np.float32
    np.testing.assert_allclose(tex.mean_radiance, tex.model_radiance, rtol=1e-2)
    means = tex.radiance.reshape(h * w, nc).astype(np.float64).mean(axis=0)
    np.testing.assert_allclose(means, tex.mean_radiance, rtol=1e-5)
    # model = realised surface's BRDF · cos θi
    rho = np.atleast_1d(np.array(albedo, dtype=float))
    weights = lay.aperture_weights()
    f = pitted.brdf(35, 0, 40, 30, apertures=weights, albedo=rho, coverage=lay.coverage)
    np.testing.assert_allclose(tex.model_radiance, f * math.cos(math.radians(35)), rtol=1e-9)


def test_texture_windows_stats_and_histogram():
    lay = pitted.layout(128, 128, coverage=0.4, diameter=16, seed=9)
    full = pitted.texture(lay, 30, 0, 0, 0, albedo=0.8, width=128, height=128)
    part = pitted.texture(lay, 30, 0, 0, 0, albedo=0.8, width=128, height=128,
                          window=(10, 20, 50, 30))
    np.testing.assert_array_equal(part.radiance, full.radiance[20:50, 10:60])
    stats = pitted.texture(lay, 30, 0, 0, 0, albedo=0.8, width=128, height=128,
                           keep_pixels=False)
    assert stats.radiance is None and stats.mean_radiance == full.mean_radiance
    h = pitted.texture_histogram(lay, 30, 0, 0, 0, albedo=0.8, width=128, height=128, bins=32)
    assert h.total == 128 * 128 * 4
    assert (h.counts[:, 1] + h.counts[:, 2]).sum() / h.total == pytest.approx(
        full.cavity_fraction, rel=1e-12)


def test_texture_equals_cli(pitted_cli):
    args = ["texture", "--theta-i=30", "--theta-o=35", "--phi-o=60", "--albedo=0.75",
            "--coverage=0.35", "--diameter=12", "--seed=4", "--size=96x80", "--stats"]
    r = pitted_cli.run(*args)
    if r.returncode != 0 and "unrecognized" in r.stderr:
        pytest.skip("the CLI has no texture command here")
    assert r.returncode == 0, r.stderr
    ref = json.loads(r.stdout)
    lay = pitted.layout(*pitted.texture_domain(96, 80, 35, 60), coverage=0.35, diameter=12, seed=4)
    assert len(lay) == ref["pits"]
    assert lay.coverage == pytest.approx(ref["coverage"], rel=1e-12)
    tex = pitted.texture(lay, 30, 0, 35, 60, albedo=0.75, width=96, height=80, jitter_seed=4)
    assert tex.mean_radiance[0] == pytest.approx(ref["mean_radiance"], rel=1e-12)
    assert tex.model_radiance[0] == pytest.approx(ref["model_radiance"], rel=1e-12)


def test_imaging_errors():
    with pytest.raises(ValueError) as ref:
        pitted.brdf(95, 0, 0, 0)
    with pytest.raises(ValueError) as err:
        pitted.texton(95, 0, 0, 0)
    assert str(err.value) == str(ref.value)
    with pytest.raises(ValueError, match="perfect square|samples"):
        pitted.texton(30, 0, 0, 0, samples_per_pixel=3)
    with pytest.raises(ValueError, match="projection"):
        pitted.texton(30, 0, 0, 0, projection="side")
    with pytest.raises(ValueError, match="three"):
        pitted.texton(30, 0, 0, 0, albedo=(0.1, 0.2))
    with pytest.raises(ValueError, match=r"albedo \(green\) must be in \[0, 1\]"):
        pitted.texton(30, 0, 0, 0, albedo=(0.1, 1.2, 0.3))
    with pytest.raises(ValueError, match="texton width"):
        pitted.texton(30, 0, 0, 0, width=0)
    lay = pitted.layout(64, 64, coverage=0.3, diameter=8)
    with pytest.raises(ValueError, match="region"):
        pitted.texture(lay, 30, 0, 0, 0, width=64, height=64, window=(60, 0, 10, 10))
    with pytest.raises(ValueError, match="histogram bins"):
        pitted.texture_histogram(lay, 30, 0, 0, 0, width=64, height=64, bins=0)
