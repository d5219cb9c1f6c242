"""The ``"pitted"`` plugin with glossy walls (issue 15, MATH.md §8: ``specular`` s, ``roughness``
α, ``ior`` η): s = 0 is the matte path, the in-kernel BRDF against the Rust core's glossy
model with the patterned closure (the hybrid closure plus the one-body-bounce correction table;
the core's default adds the exact two-lobe word), colour albedo, gradients, and Mitsuba's χ² test
of the mixture sampler against ``pdf``."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

mi = pytest.importorskip("mitsuba")
dr = pytest.importorskip("drjit")

from mitsuba_helpers import assert_chi2_at_incidences, sph  # noqa: E402
from pitted import _pitted  # noqa: E402

# (aperture Ψ°, albedo ρ, coverage, s, α, η): one lobe table each (a few seconds to fill) and one
# correction table (under a second)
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


def _core(surface, ti, to, dphi):
    """The core's glossy model with the patterned closure the plugin evaluates (exact single
    scattering by adaptive cubature), sr⁻¹, at arrays of (θi, θo, Δφ) in degrees."""
    ap, rho, cov, s, alpha, eta = surface
    return np.array([_pitted.glossy_brdf(*np.radians([a, 0.0, b, c]), aperture=math.radians(ap),
                                         albedo=rho, coverage=cov, specular=s, roughness=alpha,
                                         ior=eta)[0] for a, b, c in zip(ti, to, dphi)])


def _geometry_groups(rng):
    """``{group: (θi, θo, Δφ)}`` in degrees: random (θ ≤ 80°, mostly off the plane of incidence),
    near the mirror direction (θo = θi ± 3°, Δφ = 180° − [0°, 6°]) and grazing (one direction
    at 80°–89.5°)."""
    ti = rng.uniform(5, 75, 40)
    a, b = rng.uniform(80, 89.5, 40), rng.uniform(0, 89.5, 40)
    swap = rng.random(40) < 0.5
    return {"random": (rng.uniform(0, 80, 100), rng.uniform(0, 80, 100), rng.uniform(0, 180, 100)),
            "mirror": (ti, np.clip(ti + rng.uniform(-3, 3, 40), 0, 89), 180 - rng.uniform(0, 6, 40)),
            "grazing": (np.where(swap, b, a), np.where(swap, a, b), rng.uniform(0, 180, 40))}


# Per group: (median, max) bounds of the relative error against the core's patterned model, a few
# times the measured values (README, bench/glossy_table_accuracy.py: at the second surface the
# maxima near the mirror direction and at grazing are the lobe table's, at the conical kink of
# hemispherical pits and at the horizon). The hybrid closure (the plugin before the correction
# table) misses these medians by 4 to 100 times.
BOUNDS = {"random": (2e-4, 2e-2), "mirror": (5e-4, 1.5e-1), "grazing": (1e-3, 1.5e-1)}


@pytest.mark.parametrize("surface", SURFACES, ids=[f"psi{s[0]:g}-s{s[3]:g}" for s in SURFACES])
def test_glossy_eval_matches_the_rust_core(llvm_variant, surface):
    """The in-kernel glossy BRDF (matte, lobe and correction tables, lobe-albedo table, Mitsuba's
    roughconductor for the flat part) against the core's glossy model with the patterned closure (exact
    single scattering by adaptive cubature, patterned-closure interreflection) at 180 geometries:
    random off the plane of incidence, near the mirror direction, grazing."""
    for group, rel in _group_errors(llvm_variant, surface).items():
        median, most = BOUNDS[group]
        assert np.median(rel) < median and rel.max() < most, (group, np.median(rel), rel.max())


def _group_errors(llvm_variant, surface):
    """|plugin / core − 1| per group of :func:`_geometry_groups` (seed 7) for one surface."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        bsdf = _plugin(surface)
        out = {}
        for group, (ti, to, dphi) in _geometry_groups(np.random.default_rng(7)).items():
            ref = _core(surface, ti, to, dphi)
            out[group] = np.abs(_eval(bsdf, ti, to, dphi) - ref) / ref
        return out
    finally:
        mi.set_variant("scalar_rgb")


# Sharp lobes (Ψ = 30°, ρ = 0.7, coverage 1, s = 0.5, η = 1.5; the finer glossy grids of
# pitted.mitsuba.glossy_shape, filled once and disk-cached): α = 0.05 and 0.02.
SHARP = [(30.0, 0.7, 1.0, 0.5, 0.05, 1.5), (30.0, 0.7, 1.0, 0.5, 0.02, 1.5)]
#: Where the 65 × 49 × 33 cubic table of α = 0.05 rang worst: negative at the first, 2.3× the core
#: near the mirror direction at the second, 3.7× forward grazing at the third.
RINGING = [(76.0, 86.0, 159.0), (74.4, 75.8, 178.6), (87.9, 74.5, 167.1)]
#: Bounds of |f / f_core − 1| there, 2–15 times the measured (α = 0.05: 7e-5, 4.2e-2, 2.0e-3;
#: α = 0.02: 3e-5, 7.9e-2, 1.2e-3: the second, just past θ = 90° − Ψ/2 near the mirror direction,
#: is where the finest grid is still weakest, README).
RINGING_BOUNDS = {0.05: [1e-3, 0.1, 1e-2], 0.02: [1e-3, 0.2, 1e-2]}
# Per α and group: (median, p99) bounds of the relative error against the core, a few times the
# values measured at these geometries (α = 0.05: median 3.0e-6 / 1.6e-6 / 1.6e-5, p99 2.9e-3 /
# 4.4e-2 / 6.0e-4; α = 0.02: 2.2e-6 / 1.6e-6 / 1.8e-5, p99 9.8e-4 / 4.4e-2 / 2.3e-4; the table
# before the limiter and the finer, warped grids missed the p99 near the mirror and at grazing
# by 10–50 times).
SHARP_BOUNDS = {0.05: {"random": (1e-5, 1e-2), "mirror": (1e-5, 0.15), "grazing": (1e-4, 3e-3)},
                0.02: {"random": (1e-5, 3e-3), "mirror": (1e-5, 0.15), "grazing": (1e-4, 1e-3)}}


@pytest.mark.parametrize("surface", SHARP, ids=[f"alpha{s[4]:g}" for s in SHARP])
def test_sharp_lobe_is_never_negative(llvm_variant, surface):
    """The plugin's BSDF is ≥ 0 on a dense scan (θi, θo every 0.5° up to 89.5°, Δφ every 2°,
    3·10⁶ geometries) and at the points where the unlimited cubic table rang below zero or far
    above the core; there it is within ``RINGING_BOUNDS`` of the core (the unlimited spline of the
    coarse grid was off by 2.3–3.7 times and negative)."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        bsdf = _plugin(surface)
        grid = np.arange(0.0, 89.75, 0.5)
        ti, to, dphi = (x.ravel() for x in np.meshgrid(grid, grid, np.arange(0.0, 180.5, 2.0),
                                                      indexing="ij"))
        f = _eval(bsdf, ti, to, dphi)
        assert np.all(np.isfinite(f)) and f.min() >= 0.0, f.min()
        ti, to, dphi = np.array(RINGING).T
        ref = _core(surface, ti, to, dphi)
        f = _eval(bsdf, ti, to, dphi)
        assert np.all(f >= 0.0)
        assert np.all(np.abs(f / ref - 1.0) < RINGING_BOUNDS[surface[4]]), f / ref - 1.0
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("surface", SHARP, ids=[f"alpha{s[4]:g}" for s in SHARP])
def test_sharp_lobe_matches_the_rust_core(llvm_variant, surface):
    """The plugin against the core's glossy model at sharp lobes, 180 geometries in the three
    groups of :func:`_geometry_groups`, within the measured bounds of ``SHARP_BOUNDS``."""
    for group, rel in _group_errors(llvm_variant, surface).items():
        median, p99 = SHARP_BOUNDS[surface[4]][group]
        assert np.median(rel) < median and np.percentile(rel, 99) < p99, \
            (group, np.median(rel), np.percentile(rel, 99))


def test_glossy_shape_follows_the_roughness():
    import pitted.mitsuba as pm

    assert pm.glossy_shape(0.3) == pm.glossy_shape(0.1) == pm.GLOSSY_SHAPE == (65, 49, 33)
    assert pm.glossy_shape(0.05) == (129, 97, 65)
    assert pm.glossy_shape(0.02) == pm.glossy_shape(1e-4) == (193, 145, 97)
    for bad in (0.0, -0.1, 1.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="roughness"):
            pm.glossy_shape(bad)


def test_regression_lobes_sharper_than_the_tables_resolve_warn():
    # issue 15: the plugin claimed to serve every α ∈ (0, 1]; its refinement stops at α = 0.033
    # and below α = 0.01 its grazing errors grow to ~30 % of the BRDF (measured at 0.005, 0.001)
    import pitted.mitsuba as pm

    assert pm.sharp_lobe_warning(pm.GLOSSY_RESOLVED_ALPHA) is None
    assert pm.sharp_lobe_warning(0.3) is None
    message = pm.sharp_lobe_warning(0.005)
    assert message is not None and "roughness 0.005 is below 0.01" in message


def test_regression_the_plugin_warns_of_a_lobe_sharper_than_its_tables(llvm_variant):
    # the warning comes before the tables' fill: an evaluation without tables shows it at once
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        wall = {"type": "pitted", "aperture": 60.0, "albedo": 0.5, "specular": 0.5,
                "evaluation": "exact"}
        with pytest.warns(UserWarning, match="roughness 0.005 is below 0.01"):
            with pytest.raises(Exception, match="needs evaluation"):
                mi.load_dict({**wall, "roughness": 0.005})
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(Exception, match="needs evaluation"):
                mi.load_dict({**wall, "roughness": 0.05})
    finally:
        mi.set_variant("scalar_rgb")


def test_rim_warp_sits_where_the_half_vector_reaches_the_rim():
    """The Δφ of the rim warp: there the half vector of (θi, θo, Δφ), built from the vectors, is at
    θh = Ψ (where a crossing exists), and the fill's inverse warp goes back to the nodes."""
    import pitted.mitsuba as pm

    rng = np.random.default_rng(4)
    ap = 30.0
    ti, to = np.radians(rng.uniform(1, 89, 4000)), np.radians(rng.uniform(1, 89, 4000))
    u = pm._rim_u(np, np.cos(ti), np.sin(ti), np.cos(to), np.sin(to),
                  math.cos(math.radians(ap)) ** 2)
    d = math.pi * u
    i = np.stack([np.sin(ti), 0 * ti, np.cos(ti)])
    e = np.stack([np.sin(to) * np.cos(d), np.sin(to) * np.sin(d), np.cos(to)])
    h = (i + e) / np.linalg.norm(i + e, axis=0)
    inside = (u > 1e-6) & (u < 1 - 1e-6)
    assert inside.mean() > 0.2
    np.testing.assert_allclose(np.degrees(np.arccos(h[2][inside])), ap, atol=1e-6)
    # no crossing: θh stays on one side of Ψ over all Δφ (it falls with Δφ)
    half_sum, half_diff = np.degrees(ti + to) / 2, np.degrees(np.abs(ti - to)) / 2
    assert np.all(half_sum[u <= 1e-6] <= ap + 1e-6)  # θh(Δφ = 0) = (θi + θo)/2 below Ψ
    assert np.all(half_diff[u >= 1 - 1e-6] >= ap - 1e-6)  # θh(Δφ = π) = |θi − θo|/2 above Ψ
    dphi = rng.uniform(0, math.pi, 4000)
    warped = pm._rim_unwarp(dphi, np.maximum(ti, to), np.minimum(ti, to), ap)
    back = math.pi * pm._kink_warp(np, warped / math.pi, u)
    np.testing.assert_allclose(back, dphi, rtol=0, atol=1e-12)


def test_lobe_bounds_enclose_each_cell():
    """The limiter's bounds against a brute-force reading: at each node the min and max of the
    table over the 3 × 3 × 3 nodes about it (edge-padded); so the trilinear bounds enclose every
    cell's 8 node values, and the lower one is ≥ 0 for a table ≥ 0."""
    import pitted.mitsuba as pm

    rng = np.random.default_rng(2)
    table = rng.random((6, 5, 4)) ** 4
    bounds = pm.lobe_bounds(table)
    padded = np.pad(table, 1, mode="edge")
    windows = np.stack([padded[a:a + 6, b:b + 5, c:c + 4]
                        for a in range(3) for b in range(3) for c in range(3)])
    np.testing.assert_array_equal(bounds[..., 0], windows.min(axis=0))
    np.testing.assert_array_equal(bounds[..., 1], windows.max(axis=0))
    assert bounds.min() >= 0.0
    cells = np.stack([table[a:a + 5, b:b + 4, c:c + 3]
                      for a in range(2) for b in range(2) for c in range(2)])
    for a in range(2):
        for b in range(2):
            for c in range(2):
                corner = (slice(a, a + 5), slice(b, b + 4), slice(c, c + 3))
                assert np.all(bounds[corner][..., 0] <= cells.min(axis=0))
                assert np.all(bounds[corner][..., 1] >= cells.max(axis=0))


def test_the_reference_is_the_public_model_less_its_two_lobe_word():
    """``_pitted.glossy_brdf`` without samples is the patterned closure the plugin evaluates;
    ``pitted.brdf`` evaluates the core's default, which replaces the closure's pure-lobe word
    L→L→e and its three-bounce words with a body bounce by the exact ones (README, "Glossy
    pits"): a change of a few 1e-4 here, not zero."""
    import pitted

    ap, rho, cov, s, alpha, eta = SURFACES[0]
    ti, to, dphi = np.array([10.0, 45.0, 70.0, 85.0]), np.array([60.0, 44.0, 20.0, 88.0]), \
        np.array([30.0, 178.0, 0.0, 120.0])
    public = pitted.brdf(ti, 0.0 * ti, to, dphi, aperture=ap, albedo=rho, coverage=cov,
                         specular=s, roughness=alpha, ior=eta)
    reference = _core(SURFACES[0], ti, to, dphi)
    np.testing.assert_allclose(reference, public, rtol=2e-3)
    assert np.all(np.abs(reference - public) > 1e-7 * public), (reference, public)


def test_correction_is_symmetric_and_tabulated_off_the_nodes():
    """The one-body-bounce correction per unit b·s is symmetric in the two directions (to
    rounding); the table's cubic B-spline, read back in float64 at random points off its nodes,
    agrees with the core there to 12 % of the correction's largest value for θ ≤ 80° (its
    visibility arcs, a few kinks along lines of constant θ, are what limits it)."""
    import pitted.mitsuba as pm

    ap, _, _, _, alpha, eta = SURFACES[0]
    rng = np.random.default_rng(11)
    ti, to, dphi = (rng.uniform(0, 1.5, 2000), rng.uniform(0, 1.5, 2000),
                    rng.uniform(0, math.pi, 2000))
    kw = dict(aperture=math.radians(ap), roughness=alpha, ior=eta)
    c = np.asarray(_pitted.glossy_one_body_correction(ti, to, dphi, **kw))
    swapped = np.asarray(_pitted.glossy_one_body_correction(to, ti, dphi, **kw))
    scale = np.abs(c).max()
    assert scale > 0
    np.testing.assert_allclose(swapped, c, rtol=0, atol=1e-12 * scale)
    # the table at off-node points, by the B-spline in float64 (numpy), in its own coordinates
    table = pm.correction_table(ap, alpha, eta)
    nx, ny, nphi = table.shape
    coeff = pm.bspline_coefficients(table)
    t = np.radians(rng.uniform(0, 80, (2, 300)))
    d = rng.uniform(0, math.pi, 300)
    tmax, tmin = t.max(axis=0), t.min(axis=0)
    u = pm._kink_warp(np, np.sqrt(1 - 2 * tmax / math.pi), pm._ridge_kink(ap)) * (nx - 1)
    y = tmin / tmax
    v = np.where(y <= 0.5, np.sqrt(0.5 * y), 1 - np.sqrt(0.5 * (1 - y))) * (ny - 1)
    rim = pm._rim_u(np, np.cos(tmax), np.sin(tmax), np.cos(tmin), np.sin(tmin), pm._rim(ap))
    d_warped = math.pi * pm._kink_warp(np, d / math.pi, rim)  # the rim warp, then the ends'
    w = pm._node_of_dphi(np, d_warped, pm.glossy_dphi_ends(alpha)) * (nphi - 1)

    def basis(x, n):
        k0 = np.floor(x).astype(int)
        f = x - k0
        weights = [(1 - f) ** 3 / 6, (3 * f ** 3 - 6 * f ** 2 + 4) / 6,
                   (-3 * f ** 3 + 3 * f ** 2 + 3 * f + 1) / 6, f ** 3 / 6]
        return [(np.clip(k0 + j - 1, 0, n - 1), weights[j]) for j in range(4)]

    spline = np.zeros(300)
    for i, wi in basis(u, nx):
        for j, wj in basis(v, ny):
            for k, wk in basis(w, nphi):
                spline += wi * wj * wk * coeff[i, j, k]
    exact = np.asarray(_pitted.glossy_one_body_correction(tmax, tmin, d, **kw))
    # 7.9 % measured at (77.5°, 43.1°, 45.8°), below 2 % before the lobe's rim warp thinned the Δφ
    # nodes away from θh = Ψ where C has a kink; relative to the total BRDF it is ≤ 7e-4
    # (bench/glossy_table_accuracy.py, README)
    assert np.abs(spline - exact).max() < 0.12 * scale, np.abs(spline - exact).max() / scale


def test_correction_validates_its_arguments():
    f = _pitted.glossy_one_body_correction
    one = np.array([0.3])
    kw = dict(aperture=1.0, roughness=0.3, ior=1.5)
    for bad, word in [(dict(kw, aperture=2.0), "aperture"), (dict(kw, roughness=1.5), "roughness"),
                      (dict(kw, ior=0.5), "ior"), (dict(kw, aperture=float("nan")), "aperture")]:
        with pytest.raises(ValueError, match=word):
            f(one, one, one, **bad)
    with pytest.raises(ValueError, match="theta_o"):
        f(one, np.array([2.0]), one, **kw)
    with pytest.raises(ValueError, match="dphi"):
        f(one, one, np.array([float("inf")]), **kw)
    with pytest.raises(ValueError, match="same length"):
        f(one, np.array([0.3, 0.4]), one, **kw)


def test_colour_albedo_is_per_channel(llvm_variant):
    """An RGB albedo: each channel is the core's patterned model at that channel's ρ (the body
    b = (1 − s)ρ enters the correction per channel)."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ap, _, cov, s, alpha, eta = SURFACES[0]
        rgb = [0.2, 0.55, 0.95]
        bsdf = _plugin((ap, 0.5, cov, s, alpha, eta),
                       albedo={"type": "rgb", "value": rgb})
        ti, to, dphi = np.array([20.0, 50.0, 75.0]), np.array([40.0, 52.0, 84.0]), \
            np.array([100.0, 178.0, 30.0])
        n = len(ti)
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = _vectors(ti, 0.0 * ti)
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        value = bsdf.eval(mi.BSDFContext(), si, _vectors(to, dphi))
        for k, rho in enumerate(rgb):
            f = np.asarray(value[k], dtype=np.float64) / np.cos(np.radians(to))
            ref = _core((ap, rho, cov, s, alpha, eta), ti, to, dphi)
            np.testing.assert_allclose(f, ref, rtol=2e-3)
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("key", ["albedo_value", "specular"])
def test_glossy_gradients_match_finite_differences(llvm_variant, key):
    """d eval / d(ρ, s) by Dr.Jit's AD (through the correction term too) against central
    differences of the core's patterned model (``pitted.brdf``, float64), ≤ 2e-3 relative."""
    mi.set_variant(llvm_variant)
    try:
        import pitted
        import pitted.mitsuba

        pitted.mitsuba.register()
        ap, rho, cov, s, alpha, eta = SURFACES[0]
        bsdf = _plugin(SURFACES[0])
        params = mi.traverse(bsdf)
        x = params[key]
        dr.enable_grad(x)
        params.update()
        ti, to, dphi = 35.0, 50.0, 140.0
        si = dr.zeros(mi.SurfaceInteraction3f, 1)
        si.wi = _vectors(np.array([ti]), np.array([0.0]))
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        value = bsdf.eval(mi.BSDFContext(), si, _vectors(np.array([to]), np.array([dphi])))
        dr.backward(value[0])
        grad = float(dr.grad(x)[0])
        base = dict(aperture=ap, albedo=rho, coverage=cov, specular=s, roughness=alpha, ior=eta)
        name = "albedo" if key == "albedo_value" else "specular"
        h = 1e-4

        def brdf(delta):
            return float(pitted.brdf(ti, 0.0, to, dphi, **{**base, name: base[name] + delta}))

        expected = (brdf(h) - brdf(-h)) / (2 * h) * math.cos(math.radians(to))
        assert grad == pytest.approx(expected, rel=2e-3)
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
