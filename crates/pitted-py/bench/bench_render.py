"""Render time of the ``pitted`` BSDF against Mitsuba's built-in ``diffuse``, side by side in one
process: a sphere on a plane, both with the material, a constant environment plus a directional
sun, the ``path`` integrator (max_depth 4), 128×128 pixels, 16 spp (issue 13's scene).

    python bench/bench_render.py [--variant llvm_ad_rgb] [--repeat 3] [--res 128] [--spp 16]
                                 [--specular S] [--json out.json]

For each material the scene is loaded once, rendered once to compile (JIT variants), then timed
``--repeat`` times (best and all runs printed). ``--sampling cosine`` times the cosine-weighted
sampler instead of the physical one; ``--evaluation exact`` the Rust core per wavefront (the plugin
before issue 13: symbolic loops, calls and conditionals switched off). The ratio pitted / diffuse is what matters on a
shared machine; the process CPU time (all threads) is printed too, a steadier ratio under load. Also prints whether any Dr.Jit flag changed across ``register()``.
"""

from __future__ import annotations

import argparse
import json
import time


def scene_dict(mi, bsdf):
    T = mi.ScalarTransform4f
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 4},
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": T().look_at(origin=[0, -4.5, 2.2], target=[0, 0, 0.6], up=[0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": 128, "height": 128,
                            "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": 16}},
        "sphere": {"type": "sphere", "center": [0, 0, 1], "radius": 1.0, "bsdf": bsdf},
        "plane": {"type": "rectangle", "to_world": T().scale([6, 6, 1]), "bsdf": bsdf},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [0.3, 0.4, 0.6]}},
        "sun": {"type": "directional", "direction": [-0.4, 0.6, -0.7], "irradiance": 3.0},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--sampling", choices=["physical", "cosine"], default="physical")
    ap.add_argument("--evaluation", choices=["table", "exact"], default="table",
                    help="exact: the Rust core per wavefront (switches symbolic modes off)")
    ap.add_argument("--interpolation", choices=["cubic", "linear"], default="cubic")
    ap.add_argument("--specular", type=float, default=0.0,
                    help="glossy walls: s (with roughness 0.3, ior 1.5)")
    ap.add_argument("--threads", type=int, default=0,
                    help="Dr.Jit worker threads (0: its default); 1 makes the CPU time a steady "
                         "measure of the work on a loaded machine")
    ap.add_argument("--json")
    args = ap.parse_args()

    import drjit as dr
    import mitsuba as mi

    mi.set_variant(args.variant)
    if args.threads > 0:
        dr.set_thread_count(args.threads)
    def jit_flags():
        return {f.name: dr.flag(f) for f in dr.JitFlag if f.name not in ("Default",)}

    flags_before = jit_flags()
    import pitted.mitsuba

    pitted.mitsuba.register(wavefront=args.evaluation == "exact")
    flags_unchanged = jit_flags() == flags_before
    materials = {
        "diffuse": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.6, 0.5, 0.4]}},
        "pitted": {"type": "pitted", "aperture": 60.0, "evaluation": args.evaluation,
                   "interpolation": args.interpolation,
                   "sampling": args.sampling if args.evaluation == "table" else "cosine",
                   "albedo": {"type": "rgb", "value": [0.6, 0.5, 0.4]}},
    }
    if args.specular > 0:
        materials["pitted"].update(specular=args.specular, roughness=0.3, ior=1.5)
    scenes = {}
    for name, bsdf in materials.items():
        d = scene_dict(mi, bsdf)
        d["sensor"]["film"]["width"] = d["sensor"]["film"]["height"] = args.res
        d["sensor"]["sampler"]["sample_count"] = args.spp
        scenes[name] = mi.load_dict(d)
    times = {name: [] for name in scenes}
    cpu = {name: [] for name in scenes}
    for name, scene in scenes.items():  # warm-up (kernel compilation)
        dr.eval(mi.render(scene, seed=0))
        dr.sync_thread()
    for k in range(args.repeat):
        for name, scene in scenes.items():  # interleaved
            t0, c0 = time.perf_counter(), time.process_time()
            img = mi.render(scene, seed=k + 1)
            dr.eval(img)
            dr.sync_thread()
            times[name].append(time.perf_counter() - t0)
            cpu[name].append(time.process_time() - c0)
    best = {name: min(t) for name, t in times.items()}
    best_cpu = {name: min(t) for name, t in cpu.items()}
    result = {"variant": args.variant, "evaluation": args.evaluation, "sampling": args.sampling, "res": args.res, "spp": args.spp, "times_s": times,
              "best_s": best, "ratio": best["pitted"] / best["diffuse"], "cpu_s": cpu,
              "cpu_ratio": best_cpu["pitted"] / best_cpu["diffuse"],
              "flags_unchanged": flags_unchanged}
    for name in scenes:
        print(f"{name:8s} best {best[name]:.3f} s  runs " + " ".join(f"{t:.3f}" for t in times[name]))
    print(f"pitted / diffuse = {result['ratio']:.2f}  ({args.variant}, {args.res}², {args.spp} spp, "
          f"{args.evaluation}, {args.interpolation}, specular {args.specular}, "
          f"{args.sampling if args.evaluation == 'table' else 'cosine'});"
          f" Dr.Jit flags unchanged by register(): {flags_unchanged}")
    print(f"CPU time (all threads, best): diffuse {best_cpu['diffuse']:.3f} s, pitted "
          f"{best_cpu['pitted']:.3f} s, ratio {result['cpu_ratio']:.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
