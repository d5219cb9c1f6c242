"""Mesh-convergence study of the peer check (tests/test_peer.py): the bias of Mitsuba's
path-traced cavity against the exact BRDF as the cavity mesh is refined (n_phi vertices per ring,
n_theta = n_phi / 4 rings). The bias of a faceted cavity falls as n_phi⁻²; this script measures it
where it is large enough to see and so bounds it at the test's n_phi = 512.

    python bench/peer_convergence.py [--spp 64] [--renders 8] [--json out.json]
"""

from __future__ import annotations

import time

import pitted
from peer_common import peer_arguments, write_rows
from pitted.mitsuba import cavity_brdf

GEOMETRIES = [
    (90.0, 0.8, 30.0, 20.0, 0.0),
    (30.0, 1.0, 50.0, 50.0, 30.0),
]


def main() -> None:
    ap = peer_arguments(__doc__)
    ap.add_argument("--n-phi", type=int, nargs="+", default=[16, 32, 64, 128, 512])
    args = ap.parse_args()
    rows = []
    for g in GEOMETRIES:
        aperture, albedo, ti, to, dphi = g
        ref = float(pitted.brdf(ti, 0, to, dphi, aperture=aperture, albedo=albedo))
        for n in args.n_phi:
            t = time.perf_counter()
            f, se = cavity_brdf(aperture, albedo, ti, to, dphi, n_phi=n, n_theta=max(n // 4, 2),
                                res=args.res, spp=args.spp, renders=args.renders)
            row = dict(aperture=aperture, albedo=albedo, theta_i=ti, theta_o=to, dphi=dphi,
                       n_phi=n, mitsuba=f, stderr=se, pitted=ref, rel_bias=(f - ref) / ref,
                       rel_stderr=se / ref, seconds=time.perf_counter() - t)
            rows.append(row)
            print(f"Ψ={aperture:g} ρ={albedo:g} θi={ti:g} θo={to:g} Δφ={dphi:g} n_phi={n:4d}: "
                  f"{f:.6f} ± {se:.6f} vs {ref:.6f}  bias {row['rel_bias']:+.4%} "
                  f"± {row['rel_stderr']:.4%}  ({row['seconds']:.1f} s)", flush=True)
    write_rows(rows, args.json)


if __name__ == "__main__":
    main()
