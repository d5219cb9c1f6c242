"""Accuracy of the Mitsuba plugin's glossy tables against the Rust core's patterned-closure
glossy model (the plugin's; the core's default adds the exact two-lobe word), and of its one-body-bounce correction table alone.

    python bench/glossy_table_accuracy.py [--n 400] [--n-correction 20000] [--json out.json]
    python bench/glossy_table_accuracy.py --sweep [--alphas 0.02 0.05] [--n 400] [--json out.json]

``--sweep`` measures the walls of ``SWEEP`` instead (the roughness α ∈ {0.02, 0.05, 0.1, 0.2} at
Ψ = 30° and 90°, the sharp lobes whose table needs the most nodes) and, per wall, scans the plugin
densely for negative values (``SCAN``: θi, θo every 0.5° up to 89.5°, Δφ every 1°, the worst
points of the sharp lobe ``WORST`` included): the count of negative values, the smallest value, and
the lobe table's shape, size and fill time.

For each wall (Ψ, ρ, coverage, s, α, η) of ``WALLS`` (first LLVM RGB variant, float32):

- **plugin**: the in-kernel BRDF against ``_pitted.glossy_brdf`` (adaptive cubature + the patterned
  closure) at ``--n`` geometries in three groups: random (θi, θo ≤ 80°, Δφ ∈ [0°, 180°], mostly off
  the plane of incidence), near the mirror direction (θo = θi ± 3°, Δφ = 180° ± 6°) and grazing
  (θi or θo ∈ [80°, 89.5°]; "grazing_to_87" its part with θi, θo ≤ 87°); median, p99, max of
  |f − f_core| / f_core per group. Beside it
  "hybrid": the same plugin without its correction term (the plugin before it), against the same
  reference.
- **correction**: the correction table's own interpolation error, ``coverage (1 − s) ρ s
  |C_table − C_core|`` relative to the plugin's total BRDF, at ``--n-correction`` random points
  (θ ≤ 89.5°; C_core from ``_pitted.glossy_one_body_correction`` at the same points, off the nodes),
  for θi, θo ≤ 80° and for all; "correction_share": the correction term itself relative to the
  total (what the hybrid plugin missed).

Also prints the fill time of the correction table at ``GLOSSY_SHAPE`` (disk cache off).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

import numpy as np

# (aperture Ψ°, albedo ρ, coverage, s, α, η)
WALLS = [(60.0, 0.6, 0.8, 0.4, 0.3, 1.5), (90.0, 0.9, 1.0, 0.8, 0.2, 1.8),
         (30.0, 0.7, 1.0, 0.5, 0.05, 1.5), (45.0, 0.5, 1.0, 0.5, 0.5, 1.5),
         (90.0, 0.8, 1.0, 0.4, 0.1, 1.5)]
SWEEP = [(ap, 0.7, 1.0, 0.5, alpha, 1.5) for ap in (30.0, 90.0) for alpha in (0.02, 0.05, 0.1, 0.2)]
#: Geometries (θi, θo, Δφ) in degrees where the 65 × 49 × 33 cubic lobe table of α = 0.05 rang
#: worst (negative at the first, 2.3× near the mirror direction at the second, 3.7× forward grazing).
WORST = [(76.0, 86.0, 159.0), (75.0, 76.0, 178.0), (86.0, 88.0, 175.0), (88.0, 86.0, 170.0)]


def _scan(mi, dr, bsdf, chunk=2_000_000):
    """(count of negative values, smallest value, count of values) of the plugin's f cos θo on the
    dense grid θi, θo ∈ {0°, 0.5°, …, 89.5°}, Δφ ∈ {0°, 1°, …, 180°} (in chunks), plus ``WORST``."""
    grid = np.arange(0.0, 89.75, 0.5)
    ti, to, dphi = (x.ravel() for x in np.meshgrid(grid, grid, np.arange(0.0, 180.5, 1.0),
                                                  indexing="ij"))
    worst = np.array(WORST).T
    ti, to, dphi = (np.concatenate([w, x]) for w, x in zip(worst, (ti, to, dphi)))
    negative, smallest = 0, math.inf
    for k in range(0, len(ti), chunk):
        sl = slice(k, k + chunk)
        n = len(ti[sl])
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = _vectors(mi, ti[sl], 0.0 * ti[sl])
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        f = np.asarray(bsdf.eval(mi.BSDFContext(), si, _vectors(mi, to[sl], dphi[sl]))[0])
        negative += int((f < 0).sum())
        smallest = min(smallest, float(f.min()))
    return negative, smallest, len(ti)


def _vectors(mi, theta, phi):
    t, p = np.radians(theta), np.radians(phi)
    return mi.Vector3f(*(mi.Float(np.ascontiguousarray(c, dtype=np.float32))
                         for c in (np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t))))


def _geometries(rng, n):
    """``{group: (θi, θo, Δφ)}`` in degrees."""
    k = n // 3
    random = (rng.uniform(0, 80, n - 2 * k), rng.uniform(0, 80, n - 2 * k),
              rng.uniform(0, 180, n - 2 * k))
    ti = rng.uniform(5, 75, k)
    mirror = (ti, np.clip(ti + rng.uniform(-3, 3, k), 0, 89), 180 - rng.uniform(0, 6, k))
    a, b = rng.uniform(80, 89.5, k), rng.uniform(0, 89.5, k)
    swap = rng.random(k) < 0.5
    grazing = (np.where(swap, b, a), np.where(swap, a, b), rng.uniform(0, 180, k))
    return {"random": random, "mirror": mirror, "grazing": grazing}


def _stats(rel):
    return {"median": float(np.median(rel)), "p99": float(np.percentile(rel, 99)),
            "max": float(rel.max())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--n-correction", type=int, default=20000)
    ap.add_argument("--sweep", action="store_true")
    ap.add_argument("--alphas", type=float, nargs="*",
                    help="with --sweep: its two apertures at these roughnesses instead")
    ap.add_argument("--json")
    args = ap.parse_args()

    import drjit as dr
    import mitsuba as mi

    import pitted.mitsuba as pm
    from pitted import _pitted

    mi.set_variant("llvm_ad_rgb")
    pm.register()
    rows = []
    walls = SWEEP if args.sweep else WALLS
    if args.sweep and args.alphas:
        # SWEEP's walls at these roughnesses (any α, not only SWEEP's)
        walls = [(ap_, 0.7, 1.0, 0.5, a, 1.5) for ap_ in (30.0, 90.0) for a in args.alphas]
    for wall in walls:
        ap_, rho, cov, s, alpha, eta = wall
        # the plugin's glossy grid for this roughness (one shape for all before it chose by α)
        shape = tuple(pm.glossy_shape(alpha)) if hasattr(pm, "glossy_shape") else pm.GLOSSY_SHAPE
        t0 = time.perf_counter()
        correction = pm._fill_correction_table(ap_, alpha, eta, shape)
        fill = time.perf_counter() - t0
        lobe_fill = math.nan
        if args.sweep:
            t0 = time.perf_counter()
            lobe = pm._fill_lobe_table(ap_, alpha, eta, shape)
            lobe_fill = time.perf_counter() - t0
            if hasattr(pm, "_glossy_name"):  # the plugin reads these from the disk cache
                pm._disk_cached(pm._glossy_name("lobe", ap_, alpha, eta, shape), lambda: lobe)
                pm._disk_cached(pm._glossy_name("correction", ap_, alpha, eta, shape),
                                lambda: correction)
        bsdf = mi.load_dict({"type": "pitted", "aperture": ap_, "albedo": rho, "coverage": cov,
                             "specular": s, "roughness": alpha, "ior": eta})

        def plugin(ti, to, dphi):
            """(total, correction term coverage·b·s·C_table) of the plugin, sr⁻¹."""
            n = len(ti)
            si = dr.zeros(mi.SurfaceInteraction3f, n)
            si.wi = _vectors(mi, ti, 0.0 * ti)
            si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
            wo = _vectors(mi, to, dphi)
            f = np.asarray(bsdf.eval(mi.BSDFContext(), si, wo)[0], dtype=np.float64) \
                / np.cos(np.radians(to))
            ends = getattr(bsdf, "glossy_dphi_ends", None)
            pos, _ = (pm._table_position(mi, dr, shape, si.wi, wo) if ends is None else
                      pm._table_position(mi, dr, shape, si.wi, wo, ends=ends,
                                         ridge=pm._ridge_kink(ap_), rim=pm._rim(ap_)))
            c = np.asarray(bsdf.lobe_texture.eval_cubic(pos)[1], dtype=np.float64)
            return f, cov * (1 - s) * rho * s * c

        row = {"wall": dict(zip(["aperture", "albedo", "coverage", "specular", "roughness", "ior"],
                                wall)), "correction_fill_s": fill, "shape": shape,
               "lobe_fill_s": lobe_fill, "table_mb": 8 * math.prod(shape) / 1e6}
        rng = np.random.default_rng(17)
        for group, (ti, to, dphi) in _geometries(rng, args.n).items():
            f, term = plugin(ti, to, dphi)
            ref = np.array([_pitted.glossy_brdf(*np.radians([a, 0.0, b, c]),
                                                aperture=math.radians(ap_), albedo=rho,
                                                coverage=cov, specular=s, roughness=alpha,
                                                ior=eta)[0] for a, b, c in zip(ti, to, dphi)])
            row[group] = _stats(np.abs(f - ref) / ref)
            if group == "grazing":  # the part with both directions up to 87°
                inner = np.maximum(ti, to) <= 87.0
                row["grazing_to_87"] = _stats(np.abs(f - ref)[inner] / ref[inner])
            row[group + "_hybrid"] = _stats(np.abs(f - term - ref) / ref)
        m = args.n_correction
        ti, to, dphi = rng.uniform(0, 89.5, m), rng.uniform(0, 89.5, m), rng.uniform(0, 180, m)
        f, term = plugin(ti, to, dphi)
        exact = np.asarray(_pitted.glossy_one_body_correction(
            np.radians(ti), np.radians(to), np.radians(dphi), aperture=math.radians(ap_),
            roughness=alpha, ior=eta))
        err = np.abs(term - cov * (1 - s) * rho * s * exact) / f
        inner = np.maximum(ti, to) <= 80.0
        row["correction"] = _stats(err[inner])
        row["correction_to_89.5"] = _stats(err)
        row["correction_share"] = _stats(np.abs(cov * (1 - s) * rho * s * exact) / f)
        if args.sweep:
            row["negative"], row["smallest"], row["scanned"] = _scan(mi, dr, bsdf)
        rows.append(row)
        print(f"Ψ={ap_:g}° ρ={rho} cov={cov} s={s} α={alpha} η={eta}: shape {shape}, "
              f"{row['table_mb']:.2f} MB per table, fill: correction {fill:.2f} s, "
              f"lobe {lobe_fill:.2f} s", flush=True)
        if args.sweep:
            print(f"  scan: {row['negative']} negative of {row['scanned']}, smallest "
                  f"{row['smallest']:.3e}", flush=True)
        for key in ["random", "mirror", "grazing", "grazing_to_87", "correction", "correction_to_89.5",
                    "correction_share"]:
            st = row[key]
            extra = ""
            if key + "_hybrid" in row:
                h = row[key + "_hybrid"]
                extra = f"   (hybrid: {h['median']:.1e}, {h['p99']:.1e}, {h['max']:.1e})"
            print(f"  {key:17s} median {st['median']:.1e}  p99 {st['p99']:.1e}  "
                  f"max {st['max']:.1e}{extra}", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "cpus": os.cpu_count()}, fh,
                      indent=2)


if __name__ == "__main__":
    main()
