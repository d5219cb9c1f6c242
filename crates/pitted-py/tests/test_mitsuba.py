"""The Mitsuba 3 plugin ``"pitted"``: eval / pdf / sample against the library, a flat plane under a
directional light (every pixel is BRDF · cos θi · E), textures, the JIT variant, the example."""

from __future__ import annotations

import math
import re
import sys

import numpy as np
import pytest

import pitted

mi = pytest.importorskip("mitsuba")
dr = pytest.importorskip("drjit")

from conftest import CRATE  # noqa: E402
from mitsuba_helpers import assert_chi2_at_incidences, sph  # noqa: E402


def use(variant: str):
    mi.set_variant(variant)
    import pitted.mitsuba

    pitted.mitsuba.register()


def interaction(wi):
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.wi = mi.Vector3f(wi)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    return si


GEOMETRIES = [  # θi, φi, θo, φo, aperture, albedo, coverage
    (30.0, 0.0, 20.0, 0.0, 90.0, 0.8, 1.0),
    (40.0, 10.0, 30.0, 100.0, 60.0, 0.7, 0.9),
    (0.0, 0.0, 55.0, 200.0, 30.0, 1.0, 1.0),
    (65.0, 0.0, 65.0, 0.0, 75.0, 0.5, 1.0),  # backscatter i = e
]


def flat_plane(ti, pi, to, po, bsdf, res=16, spp=4):
    """Orthographic view of a flat plane (z = 0) with ``bsdf`` under a directional light of unit
    irradiance (normal to the beam) from (ti, pi), viewed from (to, po). Returns the image."""
    i, e = sph(ti, pi), sph(to, po)
    T = mi.ScalarTransform4f
    up = [0, 0, 1] if to > 1e-6 else [0, 1, 0]
    scene = mi.load_dict({
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 3},
        "sensor": {"type": "orthographic",
                   "to_world": T().look_at(origin=[3 * x for x in e], target=[0, 0, 0], up=up)
                   @ T().scale([0.5, 0.5, 1]),
                   "film": {"type": "hdrfilm", "width": res, "height": res,
                            "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "plane": {"type": "rectangle", "to_world": T().scale([4, 4, 1]), "bsdf": bsdf},
        "light": {"type": "directional", "direction": [-x for x in i], "irradiance": 1.0},
    })
    return np.array(mi.render(scene), dtype=np.float64)


def assert_flat_plane_is_brdf(g, rtol, res=16, spp=4, **plugin):
    """Renders the flat plane with the plugin at the GEOMETRIES row ``g`` (``plugin``: further
    plugin parameters) and checks every pixel against the library's BRDF · cos θi."""
    ti, pi, to, po, ap, rho, cov = g
    img = flat_plane(ti, pi, to, po, {"type": "pitted", "aperture": ap, "albedo": rho,
                                      "coverage": cov, **plugin}, res=res, spp=spp)
    expected = pitted.brdf(ti, pi, to, po, aperture=ap, albedo=rho, coverage=cov)
    np.testing.assert_allclose(img, expected * math.cos(math.radians(ti)), rtol=rtol)


# -- scalar_rgb -----------------------------------------------------------------------------------


# Relative tolerance of each evaluation against the Rust core at these geometries: float32 for
# "exact"; the table's trilinear interpolation error for "table" (measured accuracy: README).
RTOL = {"exact": 2e-6, "table": 2e-3}


@pytest.mark.parametrize("evaluation", ["exact", "table"])
@pytest.mark.parametrize("g", GEOMETRIES)
def test_eval_pdf_sample_scalar(g, evaluation):
    use("scalar_rgb")
    ti, pi, to, po, ap, rho, cov = g
    rtol = RTOL[evaluation]
    bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho, "coverage": cov,
                         "evaluation": evaluation})
    ctx = mi.BSDFContext()
    si = interaction(sph(ti, pi))
    wo = mi.Vector3f(sph(to, po))
    f = pitted.brdf(ti, pi, to, po, aperture=ap, albedo=rho, coverage=cov)
    cos_o = math.cos(math.radians(to))
    value = np.array(bsdf.eval(ctx, si, wo))
    np.testing.assert_allclose(value, f * cos_o, rtol=rtol)
    # cosine sampling with "exact"; the physical sampler's f cos / a with "table"
    a = float(pitted.albedo(aperture=ap, albedo=rho, coverage=cov))
    pdf = cos_o / math.pi if evaluation == "exact" else f * cos_o / a
    assert bsdf.pdf(ctx, si, wo) == pytest.approx(pdf, rel=max(1e-6, rtol))
    v2, p2 = bsdf.eval_pdf(ctx, si, wo)
    np.testing.assert_allclose(np.array(v2), value, rtol=1e-7)
    assert p2 == pytest.approx(pdf, rel=max(1e-6, rtol))
    # reciprocity through the plugin
    back = np.array(bsdf.eval(ctx, interaction(sph(to, po)), mi.Vector3f(sph(ti, pi))))
    np.testing.assert_allclose(back / max(math.cos(math.radians(ti)), 1e-30),
                               value / cos_o, rtol=2e-6 if evaluation == "exact" else 1e-5)
    # below the horizon: zero
    assert np.all(np.array(bsdf.eval(ctx, si, mi.Vector3f(0.0, 0.6, -0.8))) == 0)
    assert bsdf.pdf(ctx, si, mi.Vector3f(0.0, 0.6, -0.8)) == 0


def test_sample_weights_are_eval_over_pdf_and_integrate_to_albedo():
    use("scalar_rgb")
    ap, rho = 70.0, 0.8
    bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho, "sampling": "cosine"})
    ctx = mi.BSDFContext()
    si = interaction(sph(35.0, 20.0))
    rng = np.random.default_rng(7)
    weights = []
    for k in range(3000):
        u = rng.random(3)
        bs, w = bsdf.sample(ctx, si, float(u[0]), mi.Point2f(float(u[1]), float(u[2])))
        w = np.array(w)
        weights.append(w[0])
        if k < 20:
            value = np.array(bsdf.eval(ctx, si, bs.wo))
            assert bs.pdf == pytest.approx(bsdf.pdf(ctx, si, bs.wo), rel=1e-6)
            np.testing.assert_allclose(w, value / bs.pdf, rtol=1e-5)
            assert bs.wo[2] > 0 and bs.sampled_type == int(mi.BSDFFlags.DiffuseReflection)
    weights = np.array(weights)
    estimate, se = weights.mean(), weights.std(ddof=1) / math.sqrt(len(weights))
    expected = float(pitted.albedo(aperture=ap, albedo=rho))
    assert abs(estimate - expected) < 4 * se, (estimate, se, expected)


@pytest.mark.parametrize("evaluation", ["exact", "table"])
@pytest.mark.parametrize("g", GEOMETRIES)
def test_flat_plane_render_scalar(g, evaluation):
    """Every pixel of the plane equals BRDF · cos θi (unit irradiance normal to the beam): the
    light is a delta, so there is no noise beyond float32 rounding."""
    use("scalar_rgb")
    assert_flat_plane_is_brdf(g, max(2e-5, RTOL[evaluation]), evaluation=evaluation)


def test_rgb_texture_albedo_is_per_channel():
    use("scalar_rgb")
    ti, pi, to, po = 35.0, 0.0, 50.0, 140.0
    rgb = [0.2, 0.5, 0.9]
    img = flat_plane(ti, pi, to, po, {"type": "pitted", "aperture": 80.0,
                                      "albedo": {"type": "rgb", "value": rgb}}, res=8, spp=2)
    expected = pitted.brdf(ti, pi, to, po, aperture=80.0, albedo=np.array(rgb))
    expected = expected * math.cos(math.radians(ti))
    np.testing.assert_allclose(img.reshape(-1, 3), np.broadcast_to(expected, (64, 3)),
                               rtol=RTOL["table"])
    # the BRDF is not linear in ρ: per-channel evaluation differs from scaling a grey one
    grey = pitted.brdf(ti, pi, to, po, aperture=80.0, albedo=0.9)
    assert not np.allclose(expected[0] / expected[2], grey * 0.2 / 0.9 / grey, rtol=1e-3)


def test_checkerboard_texture_albedo():
    use("scalar_rgb")
    ti, pi, to, po = 20.0, 0.0, 10.0, 180.0
    img = flat_plane(ti, pi, to, po, {"type": "pitted", "aperture": 90.0, "albedo": {
        "type": "checkerboard", "color0": 0.3, "color1": 0.9,
        "to_uv": mi.ScalarTransform4f().scale([4, 4, 1])}}, res=32, spp=1)
    cos_i = math.cos(math.radians(ti))
    lo = pitted.brdf(ti, pi, to, po, albedo=0.3) * cos_i
    hi = pitted.brdf(ti, pi, to, po, albedo=0.9) * cos_i
    values = img[..., 0].ravel()
    near_lo = np.isclose(values, lo, rtol=RTOL["table"])
    near_hi = np.isclose(values, hi, rtol=RTOL["table"])
    assert np.all(near_lo | near_hi)
    assert near_lo.sum() > 100 and near_hi.sum() > 100


def test_invalid_parameters_raise_library_messages():
    use("scalar_rgb")
    for params, kw in [({"aperture": 120.0}, dict(aperture=120.0)),
                       ({"coverage": 2.0}, dict(coverage=2.0)),
                       ({"albedo": -0.5}, dict(albedo=-0.5))]:
        with pytest.raises(ValueError) as expected:
            pitted.brdf(0, 0, 0, 0, **kw)
        with pytest.raises(Exception, match=re.escape(str(expected.value))):
            mi.load_dict({"type": "pitted", **params})


def test_cavity_mesh_geometry():
    from pitted.mitsuba import cavity_mesh

    for ap in (20.0, 60.0, 90.0):
        v, f, n_cav = cavity_mesh(ap, n_phi=64, n_theta=16)
        psi = math.radians(ap)
        c = np.array([0.0, 0.0, math.cos(psi)])
        cav = np.unique(f[:n_cav])
        np.testing.assert_allclose(np.linalg.norm(v[cav] - c, axis=1), 1.0, rtol=1e-12)
        assert v[cav][:, 2].max() <= 1e-15
        p0, p1, p2 = (v[f[:, j]] for j in range(3))
        n = np.cross(p1 - p0, p2 - p0)
        centroid = (p0 + p1 + p2) / 3
        assert np.all(np.einsum("ij,ij->i", n[:n_cav], c - centroid[:n_cav]) > 0)
        assert np.all(n[n_cav:, 2] > 0)
        # watertight: every edge is shared by exactly two faces except the outer boundary
        edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        assert set(counts.tolist()) <= {1, 2} and (counts == 1).sum() == 64


# -- llvm_ad_rgb ----------------------------------------------------------------------------------


@pytest.mark.parametrize("g", GEOMETRIES[:3])
def test_flat_plane_render_llvm(llvm_variant, g):
    use(llvm_variant)
    try:
        assert_flat_plane_is_brdf(g, RTOL["table"], res=32)
    finally:
        mi.set_variant("scalar_rgb")


def test_vectorised_sampling_llvm(llvm_variant):
    use(llvm_variant)
    try:
        ap, rho = 45.0, 0.9
        bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho})
        n = 200_000
        rng = np.random.default_rng(1)
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = mi.Vector3f(*[mi.Float(x) for x in sph(60.0, 0.0)])
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        u = rng.random((3, n)).astype(np.float32)
        bs, w = bsdf.sample(mi.BSDFContext(), si, mi.Float(u[0]), mi.Point2f(u[1], u[2]))
        w = np.array(w[0])
        estimate, se = w.mean(), w.std(ddof=1) / math.sqrt(n)
        expected = float(pitted.albedo(aperture=ap, albedo=rho))
        # the physical sampler's weights are all the albedo (se ≈ 0): float32 rounding
        assert abs(estimate - expected) < 4 * se + 1e-5 * expected, (estimate, se, expected)
        # eval on the sampled directions equals weight · pdf
        value = np.array(bsdf.eval(mi.BSDFContext(), si, bs.wo)[0])
        np.testing.assert_allclose(value, w * np.array(bs.pdf), rtol=1e-4, atol=1e-7)
    finally:
        mi.set_variant("scalar_rgb")


def test_register_leaves_jit_flags(llvm_variant):
    mi.set_variant(llvm_variant)
    try:
        before = {f.name: dr.flag(f) for f in dr.JitFlag}
        import pitted.mitsuba

        pitted.mitsuba.register()
        assert {f.name: dr.flag(f) for f in dr.JitFlag} == before
        assert dr.flag(dr.JitFlag.SymbolicLoops) and dr.flag(dr.JitFlag.SymbolicCalls)
    finally:
        mi.set_variant("scalar_rgb")


def test_table_accuracy_against_rust_core(llvm_variant):
    """10⁵ random geometries (θ ≤ 89°), float32, against the Rust core: the issue's targets,
    max ≤ 1e-3 (held here at 8e-4) and median ≤ 1e-5, with cubic interpolation (measured, README: max 1.7e-4 to
    5.5e-4, median 3e-7). The worst cases lie along the kink where the two shadow circles touch
    (near θi + θo = 180° − Ψ, forward scattering), across which the table's nodes are dense."""
    mi.set_variant(llvm_variant)
    try:
        from pitted.mitsuba import table_accuracy

        for ap in (5.0, 15.0, 45.0, 90.0):
            acc = table_accuracy(ap, albedo=0.8, n=100_000, max_theta=89.0)
            assert acc["median"] < 1e-6 and acc["p99"] < 2e-5 and acc["max"] < 8e-4, (ap, acc)
            acc = table_accuracy(ap, albedo=0.8, n=100_000, max_theta=80.0, seed=1)
            assert acc["max"] < 5e-4, (ap, acc)
        acc = table_accuracy(90.0, albedo=0.8, n=100_000, interpolation="linear")
        # trilinear: the nodes the kink warps take away elsewhere cost it (measured 7.4e-5,
        # 1.9e-3, 5.4e-3)
        assert acc["median"] < 1e-4 and acc["p99"] < 3e-3 and acc["max"] < 1e-2, acc
    finally:
        mi.set_variant("scalar_rgb")


def _eval_local(bsdf, wi, wo, n=1):
    si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = mi.Vector3f(*[mi.Float(x) for x in wi])
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    return bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*[mi.Float(x) for x in wo]))


@pytest.mark.parametrize("key", ["albedo_value", "coverage", "albedo.value", "aperture"])
@pytest.mark.parametrize("g", [(40.0, 0.0, 25.0, 130.0, 60.0, 0.7, 0.8),
                               (70.0, 10.0, 50.0, 20.0, 33.0, 0.9, 0.6)])
def test_gradients_match_finite_differences(llvm_variant, key, g):
    """d eval, d pdf and d(sample weight) / d(albedo, coverage, aperture) by Dr.Jit's AD against
    central differences of the Rust core (float64: BRDF and closed-form albedo), ≤ 1e-3
    relative. The aperture's derivative comes from quadratic interpolation between tables."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ti, pi, to, po, ap, rho, cov = g
        albedo = rho if key != "albedo.value" else {"type": "rgb", "value": [rho] * 3}
        bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": albedo, "coverage": cov,
                             "differentiable_aperture": key == "aperture"})
        params = mi.traverse(bsdf)
        x = params[key]
        dr.enable_grad(x)
        params.update()
        si = dr.zeros(mi.SurfaceInteraction3f, 1)
        si.wi = mi.Vector3f(*[mi.Float(c) for c in sph(ti, pi)])
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        wo = mi.Vector3f(*[mi.Float(c) for c in sph(to, po)])
        ctx = mi.BSDFContext()
        name = {"coverage": "coverage", "aperture": "aperture"}.get(key, "albedo")
        base = dict(aperture=ap, albedo=rho, coverage=cov)
        h = 1e-3 if key == "aperture" else 1e-5
        up, down = {**base, name: base[name] + h}, {**base, name: base[name] - h}
        cos_o = math.cos(math.radians(to))

        def fd(fun):
            return (fun(up) - fun(down)) / (2 * h)

        def brdf(kw):
            return float(pitted.brdf(ti, pi, to, po, **kw))

        def alb(kw):
            return float(pitted.albedo(**kw))

        def grad_of(value):
            dr.backward(value)
            gr = dr.grad(x)
            dr.clear_grad(x)
            # an RGB albedo: the derivative along grey (all channels), as the differences
            return sum(float(c[0]) for c in gr) if key == "albedo.value" else float(gr[0])

        value = bsdf.eval(ctx, si, wo)
        assert grad_of(value[0]) == pytest.approx(fd(brdf) * cos_o, rel=1e-3), "eval"
        pdf = bsdf.pdf(ctx, si, wo)
        expected = fd(lambda kw: brdf(kw) * cos_o / alb(kw))
        assert grad_of(pdf) == pytest.approx(expected, rel=1e-3), "pdf"
        bs, w = bsdf.sample(ctx, si, mi.Float(0.3), mi.Point2f(0.4, 0.7))
        assert grad_of(w[0]) == pytest.approx(fd(alb), rel=1e-3), "sample weight"
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("ap", [15.0, 45.0, 90.0])
def test_physical_sampler_passes_mitsuba_chi2(llvm_variant, ap):
    """Mitsuba's own χ² test of sample() against pdf() at θi ∈ {0°, 45°, 80°}."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        xml = f'<float name="aperture" value="{ap}"/><float name="albedo" value="0.7"/>'
        assert_chi2_at_incidences(xml, ap)
    finally:
        mi.set_variant("scalar_rgb")


@pytest.mark.parametrize("g", [(90.0, 0.8, 1.0, 80.0), (45.0, 0.5, 0.7, 30.0),
                               (20.0, 0.95, 0.4, 60.0)])
def test_physical_sampler_weight_is_the_albedo(llvm_variant, g):
    """Grey albedo: every weight f cos / pdf equals the closed-form directional albedo, the
    weights average to it, pdf() agrees with the sampled pdf, and no sample is lost."""
    mi.set_variant(llvm_variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ap, rho, cov, ti = g
        bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho, "coverage": cov})
        n = 50_000
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = mi.Vector3f(*[mi.Float(x) for x in sph(ti, 0.0)])
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        u = np.random.default_rng(3).random((3, n)).astype(np.float32)
        bs, w = bsdf.sample(mi.BSDFContext(), si, mi.Float(u[0]), mi.Point2f(u[1], u[2]))
        w = np.array(w[0])
        a = float(pitted.albedo(aperture=ap, albedo=rho, coverage=cov))
        np.testing.assert_allclose(w, a, rtol=1e-5)
        pdf = np.array(bsdf.pdf(mi.BSDFContext(), si, bs.wo))
        np.testing.assert_allclose(np.array(bs.pdf), pdf, rtol=1e-6)
        # the sampled directions follow f cos / a: the mean of cos θo matches its integral
        # against the exact BRDF (independent: Rust core, midpoint quadrature here)
        wo = np.array(bs.wo).reshape(3, -1).T
        t = (np.arange(90) + 0.5) * math.pi / 180
        p = (np.arange(180) + 0.5) * math.pi / 180
        T, P = np.meshgrid(t, p, indexing="ij")
        f = pitted.brdf(ti, 0.0, np.degrees(T), np.degrees(P), aperture=ap, albedo=rho,
                        coverage=cov)
        dw = (math.pi / 180) ** 2 * np.sin(T) * 2  # both halves of Δφ
        expected = float(np.sum(f * np.cos(T) ** 2 * dw)) / a
        se = wo[:, 2].std() / math.sqrt(n)
        assert abs(wo[:, 2].mean() - expected) < 5 * se + 2e-4, (wo[:, 2].mean(), expected, se)
    finally:
        mi.set_variant("scalar_rgb")


def test_physical_sampler_scalar_matches_llvm_distribution():
    """The scalar variant runs the same sampler (a Python loop): weights equal the albedo."""
    use("scalar_rgb")
    ap, rho, ti = 60.0, 0.6, 50.0
    bsdf = mi.load_dict({"type": "pitted", "aperture": ap, "albedo": rho})
    si = interaction(sph(ti, 0.0))
    a = float(pitted.albedo(aperture=ap, albedo=rho))
    rng = np.random.default_rng(5)
    cosines = []
    for k in range(4000):
        u = rng.random(3)
        bs, w = bsdf.sample(mi.BSDFContext(), si, float(u[0]), mi.Point2f(float(u[1]), float(u[2])))
        cosines.append(bs.wo[2])
        if k < 50:
            assert bs.wo[2] > 0
            assert np.array(w)[0] == pytest.approx(a, rel=1e-5)
            assert bs.pdf == pytest.approx(bsdf.pdf(mi.BSDFContext(), si, bs.wo), rel=1e-5)
    # the mean of cos θo against its integral over f cos / a (Rust core, midpoint quadrature)
    t = (np.arange(90) + 0.5) * math.pi / 180
    p = (np.arange(180) + 0.5) * math.pi / 180
    T, P = np.meshgrid(t, p, indexing="ij")
    f = pitted.brdf(ti, 0.0, np.degrees(T), np.degrees(P), aperture=ap, albedo=rho)
    expected = float(np.sum(f * np.cos(T) ** 2 * np.sin(T) * 2 * (math.pi / 180) ** 2)) / a
    cosines = np.array(cosines)
    se = cosines.std() / math.sqrt(len(cosines))
    assert abs(cosines.mean() - expected) < 5 * se + 2e-4, (cosines.mean(), expected, se)


@pytest.mark.parametrize("variant", ["llvm_ad_mono", "llvm_ad_spectral", "scalar_spectral"])
def test_mono_and_spectral_variants(llvm_variant, variant):
    """The table BSDF in monochrome and spectral variants: the plane's image over that of a
    built-in diffuse plane (ρ = 0.5) equals f / (0.5/π), whatever the colour conversion."""
    if variant not in mi.variants():
        pytest.skip(f"{variant} not in this Mitsuba build")
    mi.set_variant(variant)
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        ti, pi, to, po, ap, rho, cov = GEOMETRIES[1]
        img = flat_plane(ti, pi, to, po, {"type": "pitted", "aperture": ap, "albedo": rho,
                                          "coverage": cov}, res=8, spp=2)
        ref = flat_plane(ti, pi, to, po, {"type": "diffuse", "reflectance": 0.5}, res=8, spp=2)
        expected = pitted.brdf(ti, pi, to, po, aperture=ap, albedo=rho, coverage=cov)
        np.testing.assert_allclose(img / ref, expected / (0.5 / math.pi), rtol=RTOL["table"])
    finally:
        mi.set_variant("scalar_rgb")


def test_cuda_variant_renders_the_table():
    """CUDA: the same in-kernel table and sampler (skipped where no GPU exists)."""
    variant = "cuda_ad_rgb"
    if variant not in mi.variants():
        pytest.skip(f"{variant} not in this Mitsuba build")
    try:
        mi.set_variant(variant)
        dr.sync_thread()
    except Exception as e:  # no driver / no device
        mi.set_variant("scalar_rgb")
        pytest.skip(f"no CUDA device: {e}")
    try:
        import pitted.mitsuba

        pitted.mitsuba.register()
        assert_flat_plane_is_brdf(GEOMETRIES[1], RTOL["table"])
    finally:
        mi.set_variant("scalar_rgb")


# -- the example ----------------------------------------------------------------------------------


def test_moon_example(tmp_path):
    sys.path.insert(0, str(CRATE / "examples"))
    try:
        import render_moon
    finally:
        sys.path.pop(0)
    image, profile = render_moon.render(width=160, spp=2, variant="scalar_rgb")
    out = tmp_path / "moon.png"
    render_moon.write_png(image, str(out))
    assert out.stat().st_size > 1000
    # Lambert darkens like cos θ towards the limb; the pitted sphere stays flat (full moon)
    assert profile["lambert"]["0.80"] == pytest.approx(0.6, abs=0.06)
    assert profile["pitted"]["0.80"] > 0.9
    assert profile["pitted"]["0.50"] == pytest.approx(1.0, abs=0.03)
