"""Glossy walls from Python (issue 15): ``specular``, ``roughness`` and ``ior`` of ``brdf``,
``brdf_parts`` and ``albedo``, checked against identities and the path tracer (in units of its
standard error, estimated here from independent seeds), not against the CLI."""

from __future__ import annotations

import numpy as np
import pytest

import pitted

GEOMETRIES = [(30.0, 0.0, 50.0, 180.0), (60.0, 0.0, 40.0, 90.0), (10.0, 0.0, 75.0, 0.0)]


def test_specular_zero_is_matte_whatever_the_lobe():
    ti, pi, to, po = np.array(GEOMETRIES).T
    matte = pitted.brdf(ti, pi, to, po, aperture=70, albedo=0.6, coverage=0.8)
    for roughness, ior in [(0.0, 1.1), (0.5, 2.0), (1.0, 3.0)]:
        zero = pitted.brdf(
            ti, pi, to, po, aperture=70, albedo=0.6, coverage=0.8,
            specular=0.0, roughness=roughness, ior=ior,
        )
        np.testing.assert_allclose(zero, matte, rtol=1e-12, atol=0)
    assert pitted.albedo(aperture=70, albedo=0.6, specular=0.0, roughness=0.7) == pytest.approx(
        pitted.albedo(aperture=70, albedo=0.6), rel=1e-12
    )


def test_parts_sum_to_the_total_and_reciprocity():
    ti, pi, to, po = np.array(GEOMETRIES).T
    kw = dict(aperture=60, albedo=0.5, specular=0.4, roughness=0.3, ior=1.5)
    total = pitted.brdf(ti, pi, to, po, **kw)
    single, multiple = pitted.brdf_parts(ti, pi, to, po, **kw)
    np.testing.assert_allclose(single + multiple, total, rtol=1e-14)
    assert np.all(single > 0) and np.all(multiple > 0)
    swapped = pitted.brdf(to, po, ti, pi, **kw)
    # reciprocity holds to the lobe cubature's tolerance
    np.testing.assert_allclose(swapped, total, rtol=1e-6)
    # the glossy walls differ from the matte ones (the keywords reach the model)
    matte = pitted.brdf(ti, pi, to, po, aperture=60, albedo=0.5)
    assert np.all(np.abs(total - matte) > 1e-4 * matte)


def test_exact_glossy_agrees_with_the_path_tracer_in_standard_errors():
    # single scattering is exact: within 4.5 standard errors of the path tracer's (estimated from
    # 16 independent seeds); multiple scattering is the effective-albedo approximation of MATH.md
    # §8, within ~2 % of the total where the body dominates (s ≤ 0.5, bright walls)
    kw = dict(aperture=60, albedo=0.8, specular=0.5, roughness=0.3, ior=1.5)
    for ti, pi, to, po in GEOMETRIES:
        single, multiple = (float(x) for x in pitted.brdf_parts(ti, pi, to, po, **kw))
        runs = np.array([
            [float(x) for x in pitted.brdf_parts(
                ti, pi, to, po, method="pathtrace", samples=20000, seed=s, **kw)]
            for s in range(1, 17)
        ])
        se = runs.std(axis=0, ddof=1) / np.sqrt(len(runs))
        mean = runs.mean(axis=0)
        assert abs(mean[0] - single) < 4.5 * se[0], (ti, to, po, single, mean[0], se[0])
        total = single + multiple
        assert abs(mean.sum() - total) < 0.02 * total + 4.5 * np.hypot(*se), (ti, to, po)


def test_glossy_albedo_integrates_and_stays_below_one():
    a = pitted.albedo(30.0, aperture=60, albedo=0.5, specular=0.5, roughness=0.3,
                      integrate=True, tolerance=1e-6)
    matte = pitted.albedo(30.0, aperture=60, albedo=0.5)
    assert 0.0 < a < 1.0 and a != pytest.approx(matte, rel=1e-3)
    with pytest.raises(ValueError, match="integrate must be True"):
        pitted.albedo(aperture=60, specular=0.5)


def _fresnel(c, eta):
    g = np.sqrt(eta * eta - 1.0 + c * c)
    x, y = (g - c) / (g + c), (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return 0.5 * x * x * (1.0 + y * y)


def test_regression_glossy_albedo_finishes_and_keeps_the_planes_reflection():
    # issue 15: the default tolerance (1e-9) took minutes, a mirror plane's reflection (a Dirac)
    # was missing and α = 1e-12 never returned; now 1e-5 by default, the plane's lobe over its
    # half vectors, and α ∈ (0, 1e-10) refused
    a = pitted.albedo(30.0, specular=0.5, integrate=True)
    assert 0.3 < a < 0.5
    for roughness in (0.0, 1e-10):
        a = pitted.albedo(45.0, albedo=0.6, coverage=0.0, specular=0.5, roughness=roughness,
                          integrate=True)
        expected = 0.5 * 0.6 + 0.5 * _fresnel(np.cos(np.radians(45.0)), 1.5)
        assert a == pytest.approx(expected, rel=1e-9)
    with pytest.raises(ValueError, match=r"roughness must be in \{0\} ∪ \[1e-10, 1\]"):
        pitted.albedo(30.0, specular=0.5, roughness=1e-12, integrate=True)
    with pytest.raises(ValueError, match=r"tolerance must be in \[1e-8, 1\) with glossy walls"):
        pitted.albedo(30.0, specular=0.5, integrate=True, tolerance=1e-9)


def test_regression_glossy_walls_diverge_at_the_horizon_as_matte_ones_do():
    # issue 15: the glossy model returned 2.2e15 where the matte one raises (θi = θo = 90°, Δφ < 180°)
    for kw in (dict(), dict(specular=0.5), dict(specular=1e-12)):
        with pytest.raises(ValueError, match="the BRDF diverges"):
            pitted.brdf(90, 0, 90, 0, **kw)


def test_regression_shallow_glossy_pits_are_refused():
    # issue 15: below ~1e-8 rad the glossy pit's lobe was lost to rounding (the body's value alone)
    with pytest.raises(ValueError, match="aperture must be in"):
        pitted.brdf(30, 0, 20, 0, aperture=1e-6, specular=0.5)
    assert np.isfinite(pitted.brdf(30, 0, 20, 0, aperture=1e-6))


def test_regression_the_sharpest_lobe_gives_a_finite_brdf():
    # issue 15: GGX's peak rounded to ∞ for α ≲ 1e-8 and the BRDF was NaN at normal incidence
    v = pitted.brdf(0.0, 0.0, 0.0, 0.0, aperture=70, albedo=0.8, specular=0.5, roughness=1e-10)
    assert np.isfinite(v) and v > 0


@pytest.mark.parametrize(
    "kw, needle",
    [
        (dict(specular=1.5), "specular must be in [0, 1], got 1.5"),
        (dict(specular=float("nan")), "specular must be a finite number"),
        (dict(specular=0.5, roughness=-0.1), "roughness must be in [0, 1]"),
        (dict(specular=0.5, ior=1.0), "ior must be in (1, 3], got 1"),
        (dict(specular=0.5, method="closed"), "must be exact or pathtrace for glossy walls"),
        (dict(specular=0.5, cast_shadow=False), "cannot be switched off with glossy walls"),
        # issue 15: the tracer missed a sharp lobe's peak with a small standard error (α 1e-6,
        # 10⁵ paths: 17 standard errors low); it takes a lobe only with ≥ 10/α² paths now
        (
            dict(specular=0.5, roughness=1e-6, method="pathtrace"),
            "roughness must be in [0.0001, 1] for path tracing",
        ),
        (
            dict(specular=0.5, roughness=1e-3, method="pathtrace"),
            "samples must be in [10000000, 1000000000] for path tracing at roughness 0.001",
        ),
        # one evaluation's work is bounded, matte or glossy (10¹¹ paths ran for hours)
        (dict(method="pathtrace", samples=10**11), "samples must be in [2, 1000000000]"),
        (dict(specular=0.5, method="pathtrace", samples=10**11), "samples must be in [2, 1000000000]"),
    ],
)
def test_bad_wall_arguments_raise_naming_them(kw, needle):
    with pytest.raises(ValueError) as e:
        pitted.brdf(30, 0, 20, 0, **kw)
    assert needle in str(e.value)
