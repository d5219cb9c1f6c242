"""The glossy-cavity peer check of tests/test_peer.py at full film resolution: Mitsuba path-traces
the explicit cavity mesh with the ``blendbsdf`` wall of MATH.md §8 (every order, and single
scattering with ``max_depth`` 2) and the results are compared with the Rust core's glossy path
tracer and its exact single-scattering cubature, in units of the combined standard error.

    python bench/peer_glossy.py [--res 96] [--spp 64] [--renders 8] [--samples 4000000] [--json F]

Prints one line per geometry: Mitsuba ± s.e., the core ± s.e., z; the same for single scattering.
"""

from __future__ import annotations

import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

from peer_common import peer_arguments, write_rows  # noqa: E402
from pitted import _pitted  # noqa: E402
from pitted.mitsuba import cavity_brdf  # noqa: E402
from test_peer import GLOSSY_GEOMETRIES, N_PHI, N_THETA  # noqa: E402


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
        row = dict(aperture=aperture, albedo=albedo, specular=s, roughness=alpha, theta_i=ti,
                   theta_o=to, dphi=dphi, mitsuba=f, stderr=se, pathtrace=ref,
                   pathtrace_stderr=ref_se, z=(f - ref) / math.hypot(se, ref_se),
                   mitsuba_single=f1, single_stderr=se1, single=single,
                   z_single=(f1 - single) / se1, model=total, seconds=time.perf_counter() - t0)
        rows.append(row)
        print(f"Ψ={aperture:g}° ρ={albedo} s={s} α={alpha} ({ti:g}°, {to:g}°, {dphi:g}°): "
              f"all orders {f:.6f} ± {se:.1e} vs path tracer {ref:.6f} ± {ref_se:.1e} "
              f"(z = {row['z']:+.2f}); single {f1:.6f} ± {se1:.1e} vs exact {single:.6f} "
              f"(z = {row['z_single']:+.2f}); core model {total:.6f} "
              f"({(total - ref) / ref:+.2%} vs path tracing); {row['seconds']:.0f} s", flush=True)
    write_rows(rows, args.json)


if __name__ == "__main__":
    main()
