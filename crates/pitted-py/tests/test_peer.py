"""Peer check: Mitsuba path-traces an explicit spherical cavity and its mean radiance over the
orifice agrees with ``pitted.brdf`` within 3 standard errors.

Set-up (:func:`pitted.mitsuba.cavity_brdf`, ``scalar_rgb``, no pitted code involved in the
rendering): one pit of unit sphere radius as
a triangle mesh (:func:`pitted.mitsuba.cavity_mesh`: vertices on the sphere, flat faces, 512
vertices per ring, 128 rings) with a diffuse BSDF of reflectance ρ, surrounded by a black annulus
of the plane z = 0; a directional light of unit irradiance from i; an orthographic camera along e
whose square film (box filter) covers the orifice's projection, an ellipse of area A cos θo with A
the area of the rim polygon. The path integrator has unlimited depth (Russian roulette from depth
10, unbiased). Then

    f = mean over the film · A_film / (A cos θo cos θi).

Standard error: K renders with different seeds; every pixel is an independent estimate, so
SE² = Σ_pixels var_K(pixel) / (K M²) for M pixels (per-pixel variance across the renders, with
K·M − M degrees of freedom, so the 3σ bound is a Gaussian one).

Mesh discretisation bias: it falls as n_phi⁻² (flat facets and the polygonal rim).
``bench/peer_convergence.py`` measures it where it is large enough to see: for the hemisphere
(first geometry) −0.52 %, −0.10 %, −0.016 % at n_phi = 16, 32, 64 (± 0.025 %, the same seeds at
every n), a factor 4–5 per doubling, so about 5e-6 relative at the test's n_phi = 512; shallow pits
are less sensitive (Ψ = 30°: +0.04 % at n_phi = 16). That is far below the tolerance, 3 SE =
3e-4 to 1.2e-3 relative here. The rim polygon's exact area is used, so the orifice's own discretisation
does not bias the estimate at all. (At n_phi = 16 the bias is about 15 SE: the check would catch
an error of that size.)
"""

from __future__ import annotations

import json
import os

import pytest

import pitted

mi = pytest.importorskip("mitsuba")

# (aperture Ψ, albedo ρ, θi, θo, Δφ) in degrees
GEOMETRIES = [
    (90.0, 0.8, 30.0, 20.0, 0.0),  # hemisphere, backscatter side (MATH.md table)
    (90.0, 0.8, 30.0, 20.0, 180.0),  # hemisphere, forward
    (60.0, 0.9, 45.0, 30.0, 90.0),  # off the plane of incidence
    (30.0, 1.0, 50.0, 50.0, 30.0),  # shallow pit, off-plane, white
    (15.0, 0.7, 70.0, 10.0, 135.0),  # very shallow pit, grazing source
]

N_PHI, N_THETA = 512, 128
RES, SPP, RENDERS = 96, 32, 8


@pytest.mark.parametrize("geometry", GEOMETRIES, ids=[f"psi{g[0]:g}-dphi{g[4]:g}" for g in GEOMETRIES])
def test_cavity_path_tracing_agrees_with_exact_brdf(geometry):
    aperture, albedo, ti, to, dphi = geometry
    from pitted.mitsuba import cavity_brdf

    f, se = cavity_brdf(aperture, albedo, ti, to, dphi, n_phi=N_PHI, n_theta=N_THETA, res=RES,
                        spp=SPP, renders=RENDERS)
    ref = float(pitted.brdf(ti, 0.0, to, dphi, aperture=aperture, albedo=albedo))
    record = dict(aperture=aperture, albedo=albedo, theta_i=ti, theta_o=to, dphi=dphi,
                  mitsuba=f, stderr=se, pitted=ref, z=(f - ref) / se)
    out = os.environ.get("PITTED_PEER_JSON")
    if out:
        with open(out, "a") as fh:
            fh.write(json.dumps(record) + "\n")
    assert se < 2e-3 * ref, record  # the check is sharp
    assert abs(f - ref) < 3 * se, record


# -- glossy walls (issue 15): the cavity with Mitsuba's blendbsdf wall --------------------------
#
# The wall of MATH.md §8 is exactly Mitsuba's ``blendbsdf`` (weight s) of ``diffuse`` (ρ) and
# ``roughconductor`` (GGX α, eta η, k 0): :func:`pitted.mitsuba.wall_bsdf`. The cavity mesh has the
# sphere's exact normals at its vertices (shading normals; flat facets would tilt the lobe by up to
# half the polar step). Every order (unlimited depth) is compared with the core's glossy path
# tracer, and single scattering (max_depth 2: camera → wall → light) with the core's exact
# single-scattering cubature, each within 3.5 combined standard errors.

# (aperture Ψ, albedo ρ, s, α, θi, θo, Δφ) in degrees
GLOSSY_GEOMETRIES = [
    (60.0, 0.6, 0.5, 0.3, 30.0, 30.0, 180.0),  # the mirror direction
    (60.0, 0.6, 0.5, 0.3, 30.0, 38.0, 165.0),  # near it, off the plane of incidence
    (90.0, 0.8, 0.3, 0.2, 45.0, 30.0, 90.0),  # hemisphere, off the plane
    (45.0, 0.5, 0.8, 0.4, 60.0, 20.0, 0.0),  # backscatter, mostly lobe
    (30.0, 0.7, 0.5, 0.3, 50.0, 50.0, 150.0),  # shallow pit, forward, off the plane
]
GLOSSY_PT_SAMPLES = 2_000_000
# a quarter of the matte checks' film samples (each geometry renders twice) and a quarter of their
# mesh (its bias, ~n_phi⁻², stays far below these standard errors of 2e-4 to 8e-4 relative); the
# heavier version is bench/peer_glossy.py
GLOSSY_RES, GLOSSY_SPP = 48, 32
GLOSSY_N_PHI, GLOSSY_N_THETA = 256, 64


def _glossy_id(g):
    return f"psi{g[0]:g}-s{g[2]:g}-ti{g[4]:g}-to{g[5]:g}-dphi{g[6]:g}"


@pytest.mark.parametrize("geometry", GLOSSY_GEOMETRIES, ids=[_glossy_id(g) for g in GLOSSY_GEOMETRIES])
def test_glossy_cavity_path_tracing_agrees_with_the_core(geometry):
    import math

    from pitted import _pitted
    from pitted.mitsuba import cavity_brdf

    aperture, albedo, s, alpha, ti, to, dphi = geometry
    wall = dict(aperture=math.radians(aperture), albedo=albedo, coverage=1.0, specular=s,
                roughness=alpha, ior=1.5)
    angles = [math.radians(x) for x in (ti, 0.0, to, dphi)]
    f, se = cavity_brdf(aperture, albedo, ti, to, dphi, n_phi=GLOSSY_N_PHI,
                        n_theta=GLOSSY_N_THETA, res=GLOSSY_RES, spp=GLOSSY_SPP, renders=RENDERS, specular=s,
                        roughness=alpha, ior=1.5)
    ref, _, _, ref_se = _pitted.glossy_brdf(*angles, **wall, samples=GLOSSY_PT_SAMPLES, seed=11)
    f1, se1 = cavity_brdf(aperture, albedo, ti, to, dphi, n_phi=GLOSSY_N_PHI,
                          n_theta=GLOSSY_N_THETA, res=GLOSSY_RES, spp=GLOSSY_SPP, renders=RENDERS, specular=s,
                          roughness=alpha, ior=1.5, max_depth=2)
    _, single, _, _ = _pitted.glossy_brdf(*angles, **wall)
    # the core's default model (exact single scattering, the two-lobe closure)
    model = float(pitted.brdf(ti, 0.0, to, dphi, aperture=aperture, albedo=albedo, specular=s,
                              roughness=alpha, ior=1.5))
    z = (f - ref) / math.hypot(se, ref_se)
    z1 = (f1 - single) / se1
    record = dict(aperture=aperture, albedo=albedo, specular=s, roughness=alpha, theta_i=ti,
                  theta_o=to, dphi=dphi, mitsuba=f, stderr=se, pathtrace=ref,
                  pathtrace_stderr=ref_se, z=z, mitsuba_single=f1, single_stderr=se1,
                  single=single, z_single=z1, model=model, z_model=(model - f) / se)
    out = os.environ.get("PITTED_PEER_JSON")
    if out:
        with open(out, "a") as fh:
            fh.write(json.dumps(record) + "\n")
    assert se < 5e-3 * ref and se1 < 5e-3 * single, record  # the check is sharp
    assert abs(z) < 3.5 and abs(z1) < 3.5, record
    # the deterministic model within the render's noise and 5e-4 (the closure's longer words)
    assert abs(model - f) < 3.5 * se + 5e-4 * f, record
