"""The physical sampler of the ``pitted`` BSDF against cosine-weighted sampling.

    python bench/bench_sampling.py [--variant llvm_ad_rgb] [--n 200000] [--out DIR] [--json F]

1. Sample weights f cos / pdf at θi ∈ {0°, 45°, 80°}, Ψ ∈ {45°, 90°}, grey ρ ∈ {0.1 … 1} and one
   RGB albedo (0.8, 0.5, 0.2): their coefficient of variation (CV) for three strategies —
   ``escape``: the plugin's sampler, light conditioned on escaping the pit (pdf = f_ρ cos / a_ρ);
   ``white``: the ρ = 1 sampler, weighted by f_ρ / f_1 (pdf = f_1 cos); ``cosine``. Also the time
   per 10⁵ samples of ``escape`` at each ρ (absorbed paths restart).
2. The moon scene (``examples/render_moon.py``, ``lighting="area"``: a spherical lamp and a sky,
   MIS with one BSDF sample) at 16 spp against a 4096-spp reference (physical sampler): RMSE over
   the pitted sphere's pixels for each sampler, and their ratio, with MIS (one emitter and one
   BSDF sample) and with BSDF sampling only. Writes the images to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--n", type=int, default=200_000)
    ap.add_argument("--width", type=int, default=128)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--ref-spp", type=int, default=4096)
    ap.add_argument("--out", default="bench_sampling_out")
    ap.add_argument("--moon-only", action="store_true", help="skip the weight statistics")
    ap.add_argument("--json")
    args = ap.parse_args()

    import drjit as dr
    import mitsuba as mi

    mi.set_variant(args.variant)
    import pitted
    import pitted.mitsuba

    pitted.mitsuba.register()
    rng = np.random.default_rng(1)
    u = rng.random((3, args.n)).astype(np.float32)
    ctx = mi.BSDFContext()

    def draw(bsdf, ti):
        t = math.radians(ti)
        si = dr.zeros(mi.SurfaceInteraction3f, args.n)
        si.wi = mi.Vector3f(math.sin(t), 0.0, math.cos(t))
        si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
        t0 = time.perf_counter()
        bs, w = bsdf.sample(ctx, si, mi.Float(u[0]), mi.Point2f(u[1], u[2]))
        dr.eval(bs, w)
        dt = time.perf_counter() - t0
        wo = np.array(bs.wo).reshape(3, -1).T.astype(np.float64)
        return wo, np.array(w).reshape(-1, args.n).T, dt

    def cv(w):
        return float(w.std() / w.mean()) if w.mean() > 0 else float("nan")

    rows = []
    if not args.moon_only:
        weight_statistics(mi, args, draw, cv, rows)
    moon_scene(args, rows)


def weight_statistics(mi, args, draw, cv, rows) -> None:
    """Part 1 of the module docs: the sample-weight CVs."""
    import pitted

    print("Ψ    θi   albedo           escape  white   cosine  (CV of f cos / pdf)  escape µs/sample")
    for psi in (45.0, 90.0):
        for ti in (0.0, 45.0, 80.0):
            wi = np.array([[math.sin(math.radians(ti)), 0.0, math.cos(math.radians(ti))]])
            white = mi.load_dict({"type": "pitted", "aperture": psi, "albedo": 1.0})
            wo_white, _, _ = draw(white, ti)
            f1 = np.asarray(pitted.brdf_local(wi, wo_white, aperture=math.radians(psi), albedo=1.0))
            for rho in (0.1, 0.3, 0.5, 0.8, 1.0, (0.8, 0.5, 0.2)):
                rgb = isinstance(rho, tuple)
                albedo = {"type": "rgb", "value": list(rho)} if rgb else rho
                res = {}
                for sampling in ("physical", "cosine"):
                    bsdf = mi.load_dict({"type": "pitted", "aperture": psi, "albedo": albedo,
                                         "sampling": sampling})
                    _, w, dt = draw(bsdf, ti)
                    res[sampling] = ([cv(w[:, k]) for k in range(3)], dt)
                # ρ = 1 sampler weighted by f_ρ / f_1 (a_1 = 1)
                chans = rho if rgb else (rho,)
                ww = [np.asarray(pitted.brdf_local(wi, wo_white, aperture=math.radians(psi),
                                                   albedo=r)) / f1 for r in chans]
                white_cv = [cv(x) for x in ww]
                row = {"aperture": psi, "theta_i": ti, "albedo": rho,
                       "escape_cv": res["physical"][0] if rgb else res["physical"][0][0],
                       "white_cv": white_cv if rgb else white_cv[0],
                       "cosine_cv": res["cosine"][0] if rgb else res["cosine"][0][0],
                       "escape_us_per_sample": res["physical"][1] / args.n * 1e6}
                rows.append(row)
                fmt = (lambda v: "/".join(f"{x:.3f}" for x in v)) if rgb else (lambda v: f"{v:.4f}")
                print(f"{psi:4.0f} {ti:4.0f}  {str(rho):15s}  {fmt(row['escape_cv'])}  "
                      f"{fmt(row['white_cv'])}  {fmt(row['cosine_cv'])}  "
                      f"{row['escape_us_per_sample']:.2f}")



def moon_scene(args, rows) -> None:
    """Part 2 of the module docs: the moon scene's RMSE against the reference."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples"))
    import render_moon

    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    ref, _ = render_moon.render(args.width, args.ref_spp, args.variant, lighting="area",
                                sampling="physical", seed=12345)
    t_ref = time.perf_counter() - t0
    render_moon.write_png(ref, os.path.join(args.out, "moon_reference.png"))
    h, w = ref.shape[:2]
    xs = (np.arange(w) + 0.5) / w * 5.0 - 2.5
    ys = (np.arange(h) + 0.5) / h * 2.5 - 1.25
    X, Y = np.meshgrid(xs, ys)
    mask = (X + 1.2) ** 2 + Y ** 2 < 0.97 ** 2  # the pitted sphere, off its rim
    moon = {}
    for emitter_samples in (1, 0):
        mode = "mis" if emitter_samples else "bsdf_only"
        for sampling in ("physical", "cosine"):
            errs = []
            for seed in range(4):
                img, _ = render_moon.render(args.width, args.spp, args.variant, lighting="area",
                                            sampling=sampling, seed=seed,
                                            emitter_samples=emitter_samples)
                errs.append(float(np.sqrt(np.mean((img[mask] - ref[mask]) ** 2))))
            render_moon.write_png(img, os.path.join(args.out,
                                                    f"moon_{mode}_{sampling}_{args.spp}spp.png"))
            moon[f"{mode}_{sampling}"] = float(np.mean(errs))
        ratio = moon[f"{mode}_cosine"] / moon[f"{mode}_physical"]
        moon[f"{mode}_ratio"] = ratio
        print(f"moon scene, {mode} ({args.width}×{args.width // 2}, {args.spp} spp vs "
              f"{args.ref_spp} spp reference in {t_ref:.1f} s): RMSE physical "
              f"{moon[f'{mode}_physical']:.5f}, cosine {moon[f'{mode}_cosine']:.5f}: "
              f"{ratio:.2f}× lower error with the physical sampler")
    print(f"images in {args.out}/")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"weights": rows, "moon_rmse": moon}, f, indent=1)


if __name__ == "__main__":
    main()
