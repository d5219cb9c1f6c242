"""The ``"pitted"`` plugin with glossy walls (issue 15, MATH.md §8: ``specular`` s, ``roughness``
α, ``ior`` η): s = 0 is the matte path, the in-kernel BRDF against the Rust core's glossy model,
and Mitsuba's χ² test of the mixture sampler against ``pdf``."""

from __future__ import annotations

import math

import numpy as np
import pytest

mi = pytest.importorskip("mitsuba")
dr = pytest.importorskip("drjit")

from mitsuba_helpers import assert_chi2_at_incidences, sph  # noqa: E402
from pitted import _pitted  # noqa: E402

# (aperture Ψ°, albedo ρ, coverage, s, α, η): one lobe table each (a few seconds to fill)
SURFACES = [(60.0, 0.6, 0.8, 0.4, 0.3, 1.5), (90.0, 0.9, 1.0, 0.8, 0.2, 1.8)]


def _vectors(theta: np.ndarray, phi: np.ndarray):
    t, p = np.radians(theta), np.radians(phi)
    return mi.Vector3f(*(mi.Float(np.ascontiguousarray(c, dtype=np.float32))
                         for c in (np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t))))


def _eval(bsdf, ti, to, dphi):
    """f (sr⁻¹, first channel) of a loaded BSDF at arrays of (θi, θo, Δφ) in degrees."""
    n = len(ti)
    si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = _vectors(ti, 0.0 * ti)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    value = bsdf.eval(mi.BSDFContext(), si, _vectors(to, dphi))
    return np.asarray(value[0], dtype=np.float64) / np.cos(np.radians(to))


def _plugin(surface, **extra):
    ap, rho, cov, s, alpha, eta = surface
    return mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho, "coverage": cov,
                         "specular": s, "roughness": alpha, "ior": eta, **extra})


def test_zero_specular_is_the_matte_plugin(llvm_variant):
    """s = 0 builds no glossy table and gives the matte values bit for bit."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        rng = np.random.default_rng(3)
        ti, to, dphi = rng.uniform(0, 85, 500), rng.uniform(0, 85, 500), rng.uniform(0, 180, 500)
        matte = mi.load_dict({"type": "pitted", "aperture": 60.0, "albedo": 0.7})
        zero = mi.load_dict({"type": "pitted", "aperture": 60.0, "albedo": 0.7, "specular": 0.0,
                             "roughness": 0.3, "ior": 2.0})
        assert not zero.glossy
        np.testing.assert_array_equal(_eval(zero, ti, to, dphi), _eval(matte, ti, to, dphi))
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("surface", SURFACES, ids=[f"psi{s[0]:g}-s{s[3]:g}" for s in SURFACES])
def test_glossy_eval_matches_the_rust_core(llvm_variant, surface):
    """The in-kernel glossy BRDF (lobe and matte tables, lobe-albedo table, Mitsuba's
    roughconductor for the flat part) against the core's glossy model (exact single scattering
    by adaptive cubature, hybrid-closure interreflection) at 150 random geometries, θ ≤ 80°.
    Measured (README): median ≈ 1e-5 relative; the maximum, a few 1e-3, sits where the lobe's
    coarse table meets a shadow kink."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ap, rho, cov, s, alpha, eta = surface
        bsdf = _plugin(surface)
        rng = np.random.default_rng(7)
        n = 150
        ti, to, dphi = rng.uniform(0, 80, n), rng.uniform(0, 80, n), rng.uniform(0, 180, n)
        f = _eval(bsdf, ti, to, dphi)
        ref = np.array([_pitted.glossy_brdf(*np.radians([a, 0.0, b, c]), aperture=math.radians(ap),
                                            albedo=rho, coverage=cov, specular=s,
                                            roughness=alpha, ior=eta)[0]
                        for a, b, c in zip(ti, to, dphi)])
        rel = np.abs(f - ref) / ref
        assert np.median(rel) < 2e-4 and rel.max() < 2e-2, (np.median(rel), rel.max())
    finally:
        mi.set_variant("scalar_rgb")


def test_glossy_parameters_are_validated(llvm_variant):
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        base = {"type": "pitted", "aperture": 60.0, "albedo": 0.5}
        for bad, word in [({"specular": 1.5}, "specular"), ({"specular": 0.3, "ior": 0.9}, "ior"),
                          ({"specular": 0.3, "roughness": -1.0}, "roughness"),
                          ({"specular": 0.3, "roughness": 0.0}, "roughness"),
                          ({"specular": 0.3, "differentiable_aperture": True}, "differentiable")]:
            with pytest.raises(Exception, match=word):
                mi.load_dict({**base, **bad})
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("surface", SURFACES, ids=[f"psi{s[0]:g}-s{s[3]:g}" for s in SURFACES])
def test_glossy_sampler_passes_mitsuba_chi2(llvm_variant, surface):
    """Mitsuba's χ² test of ``sample`` (lobe with probability s, the matte pit sampler
    otherwise) against ``pdf`` (the mixture density), at θi ∈ {0°, 45°, 80°}."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ap, rho, cov, s, alpha, eta = surface
        xml = (f'<float name="aperture" value="{ap}"/><float name="albedo" value="{rho}"/>'
               f'<float name="coverage" value="{cov}"/><float name="specular" value="{s}"/>'
               f'<float name="roughness" value="{alpha}"/><float name="ior" value="{eta}"/>')
        assert_chi2_at_incidences(xml, surface)
    finally:
        mi.set_variant("scalar_rgb")


def test_glossy_sample_weight_is_eval_over_pdf(llvm_variant):
    """Every sampled weight equals eval / pdf at the sampled direction."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        bsdf = _plugin(SURFACES[0])
        n = 4096
        rng = np.random.default_rng(5)
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = mi.Vector3f(*[mi.Float(x) for x in sph(50.0, 0.0)])
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        ctx = mi.BSDFContext()
        bs, w = bsdf.sample(ctx, si, mi.Float(rng.random(n).astype(np.float32)),
                            mi.Point2f(*(mi.Float(rng.random(n).astype(np.float32))
                                         for _ in range(2))))
        value, pdf = bsdf.eval_pdf(ctx, si, bs.wo)
        w, value, pdf = (np.asarray(x, dtype=np.float64) for x in (w[0], value[0], pdf))
        ok = pdf > 0
        assert ok.mean() > 0.95
        np.testing.assert_allclose(w[ok], value[ok] / pdf[ok], rtol=2e-4)
        np.testing.assert_allclose(np.asarray(bs.pdf)[ok], pdf[ok], rtol=2e-4)
    finally:
        mi.set_variant("scalar_rgb")
