"""The glossy-cavity peer check of tests/test_peer.py at full film resolution: Mitsuba path-traces
the explicit cavity mesh with the ``blendbsdf`` wall of MATH.md §8 (every order, and single
scattering with ``max_depth`` 2) and the results are compared with the Rust core's glossy path
tracer and its exact single-scattering cubature, in units of the combined standard error.

    python bench/peer_glossy.py [--res 96] [--spp 64] [--renders 8] [--samples 4000000] [--json F]

Prints one line per geometry: Mitsuba ± s.e., the core ± s.e., z; the same for single scattering;
then the deterministic models against the Mitsuba cavity render, in units of its s.e.: the core's
patterned closure (the plugin's; the core's default two-lobe closure is `pitted.brdf`), the hybrid closure (the patterned one less its one-body-bounce
correction, ``coverage (1 − s) ρ s C``), and the plugin's in-kernel table BSDF (first LLVM RGB
variant; the plugin evaluated the hybrid closure before the correction table).
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

from peer_common import peer_arguments, write_rows  # noqa: E402
from pitted import _pitted  # noqa: E402
from pitted.mitsuba import _direction, cavity_brdf  # noqa: E402
from test_peer import GLOSSY_GEOMETRIES, N_PHI, N_THETA  # noqa: E402


def _plugin_value(aperture, albedo, s, alpha, ti, to, dphi):
    """The plugin's in-kernel BRDF (sr⁻¹) at one geometry (degrees), first LLVM RGB variant."""
    import drjit as dr
    import mitsuba as mi

    import pitted.mitsuba

    mi.set_variant("llvm_ad_rgb")
    pitted.mitsuba.register()
    bsdf = mi.load_dict({"type": "pitted", "aperture": aperture, "albedo": albedo,
                         "specular": s, "roughness": alpha, "ior": 1.5})
    si = dr.zeros(mi.SurfaceInteraction3f, 1)
    si.wi = mi.Vector3f(*[mi.Float(c) for c in _direction(ti, 0.0)])
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    wo = mi.Vector3f(*[mi.Float(c) for c in _direction(to, dphi)])
    value = bsdf.eval(mi.BSDFContext(), si, wo)
    return float(value[0][0]) / math.cos(math.radians(to))


def main() -> None:
    ap = peer_arguments(__doc__)
    ap.add_argument("--samples", type=int, default=4_000_000)
    args = ap.parse_args()
    rows = []
    for aperture, albedo, s, alpha, ti, to, dphi in GLOSSY_GEOMETRIES:
        t0 = time.perf_counter()
        wall = dict(aperture=math.radians(aperture), albedo=albedo, coverage=1.0, specular=s,
                    roughness=alpha, ior=1.5)
        angles = [math.radians(x) for x in (ti, 0.0, to, dphi)]
        common = dict(n_phi=N_PHI, n_theta=N_THETA, res=args.res, spp=args.spp,
                      renders=args.renders, specular=s, roughness=alpha, ior=1.5)
        f, se = cavity_brdf(aperture, albedo, ti, to, dphi, **common)
        f1, se1 = cavity_brdf(aperture, albedo, ti, to, dphi, max_depth=2, **common)
        ref, _, _, ref_se = _pitted.glossy_brdf(*angles, **wall, samples=args.samples, seed=11)
        total, single, _, _ = _pitted.glossy_brdf(*angles, **wall)
        correction = float(_pitted.glossy_one_body_correction(
            np.array([angles[0]]), np.array([angles[2]]), np.array([angles[3]]),
            aperture=wall["aperture"], roughness=alpha, ior=1.5)[0])
        hybrid = total - (1 - s) * albedo * s * correction
        plugin = _plugin_value(aperture, albedo, s, alpha, ti, to, dphi)
        row = dict(aperture=aperture, albedo=albedo, specular=s, roughness=alpha, theta_i=ti,
                   theta_o=to, dphi=dphi, mitsuba=f, stderr=se, pathtrace=ref,
                   pathtrace_stderr=ref_se, z=(f - ref) / math.hypot(se, ref_se),
                   mitsuba_single=f1, single_stderr=se1, single=single,
                   z_single=(f1 - single) / se1, model=total, hybrid=hybrid, plugin=plugin,
                   z_model=(total - f) / se, z_hybrid=(hybrid - f) / se,
                   z_plugin=(plugin - f) / se, seconds=time.perf_counter() - t0)
        rows.append(row)
        print(f"Ψ={aperture:g}° ρ={albedo} s={s} α={alpha} ({ti:g}°, {to:g}°, {dphi:g}°): "
              f"all orders {f:.6f} ± {se:.1e} vs path tracer {ref:.6f} ± {ref_se:.1e} "
              f"(z = {row['z']:+.2f}); single {f1:.6f} ± {se1:.1e} vs exact {single:.6f} "
              f"(z = {row['z_single']:+.2f}); core model {total:.6f} "
              f"({(total - ref) / ref:+.2%} vs path tracing); against the cavity render: "
              f"patterned z = {row['z_model']:+.2f}, hybrid z = {row['z_hybrid']:+.2f}, "
              f"plugin {plugin:.6f} z = {row['z_plugin']:+.2f}; {row['seconds']:.0f} s", flush=True)
    write_rows(rows, args.json)


if __name__ == "__main__":
    main()
