"""Throughput of the plugin's in-kernel glossy BSDF ``eval`` (first LLVM RGB variant), against
Mitsuba's own ``blendbsdf`` of ``diffuse`` and ``roughconductor`` (the flat wall) and, with
``--baseline``, against an earlier version of the plugin, all in one process, interleaved.

    python bench/bench_glossy_eval.py [--n 1000000] [--repeat 7] [--baseline OLD_MITSUBA_PY]
                                      [--roughness 0.3] [--json out.json]

``--baseline`` is the path of another ``pitted/mitsuba.py`` (e.g. ``git show
main:crates/pitted-py/python/pitted/mitsuba.py > /tmp/old_mitsuba.py``), loaded as a module of the
installed package (it uses the installed ``_pitted``). Each BSDF is evaluated at ``--n`` random
pairs of directions (θ ≤ 89°, Δφ ∈ [0°, 360°)), once to compile, then ``--repeat`` times; the best
time of each is printed, with the ratios. Wall: Ψ = 60°, ρ = 0.6, coverage 0.8, s = 0.4, α = 0.3
(``--roughness`` changes it), η = 1.5.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import time

import numpy as np

WALL = {"aperture": 60.0, "albedo": 0.6, "coverage": 0.8, "specular": 0.4, "roughness": 0.3,
        "ior": 1.5}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--baseline")
    ap.add_argument("--roughness", type=float, default=WALL["roughness"],
                    help="α of the wall (the glossy grid's shape follows it)")
    ap.add_argument("--json")
    args = ap.parse_args()

    WALL["roughness"] = args.roughness
    import drjit as dr
    import mitsuba as mi

    mi.set_variant("llvm_ad_rgb")
    import pitted.mitsuba

    bsdfs = {}
    if args.baseline:
        spec = importlib.util.spec_from_file_location("pitted._baseline_mitsuba", args.baseline)
        old = importlib.util.module_from_spec(spec)
        old.__package__ = "pitted"
        spec.loader.exec_module(old)
        old.register()
        bsdfs["baseline plugin"] = mi.load_dict({"type": "pitted", **WALL})
    pitted.mitsuba.register()
    bsdfs["plugin"] = mi.load_dict({"type": "pitted", **WALL})
    bsdfs["blendbsdf (flat wall)"] = mi.load_dict(
        {"type": "blendbsdf", "weight": WALL["specular"],
         "diffuse": {"type": "diffuse", "reflectance": WALL["albedo"]},
         "lobe": {"type": "roughconductor", "distribution": "ggx", "alpha": WALL["roughness"],
                  "eta": WALL["ior"], "k": 0.0}})

    rng = np.random.default_rng(3)
    n = args.n

    def vectors(theta, phi):
        t, p = np.radians(theta), np.radians(phi)
        return mi.Vector3f(*(mi.Float(np.ascontiguousarray(c, dtype=np.float32))
                             for c in (np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t))))

    si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = vectors(rng.uniform(0, 89, n), rng.uniform(0, 360, n))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    wo = vectors(rng.uniform(0, 89, n), rng.uniform(0, 360, n))
    dr.eval(si, wo)
    ctx = mi.BSDFContext()

    def run(bsdf):
        t = time.perf_counter()
        value = bsdf.eval(ctx, si, wo)
        dr.eval(value)
        dr.sync_thread()
        return time.perf_counter() - t

    for bsdf in bsdfs.values():
        run(bsdf)  # compile
    times = {name: [] for name in bsdfs}
    for _ in range(args.repeat):
        for name, bsdf in bsdfs.items():
            times[name].append(run(bsdf))
    rates = {name: n / min(t) for name, t in times.items()}
    for name, rate in rates.items():
        print(f"{name:24s} {rate / 1e6:8.2f} M evaluations/s (best of {args.repeat})")
    flat = rates["blendbsdf (flat wall)"]
    print(f"plugin / blendbsdf: {rates['plugin'] / flat:.3f}")
    if args.baseline:
        print(f"baseline / blendbsdf: {rates['baseline plugin'] / flat:.3f}; "
              f"plugin / baseline: {rates['plugin'] / rates['baseline plugin']:.3f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"n": n, "roughness": args.roughness, "cpus": os.cpu_count(),
                       "evals_per_s": rates}, fh, indent=2)


if __name__ == "__main__":
    main()
