"""Inverse rendering: recover the aperture Ψ and the albedo ρ of a pitted sphere from an image.

    python examples/inverse_pitted.py [--steps 80] [--variant llvm_ad_rgb] [--res 64]

The target is rendered with the plugin's fixed-aperture table at Ψ = 52°, ρ = 0.62 (256 spp);
the optimisation starts from Ψ = 30°, ρ = 0.4 and runs Adam on the mean squared image error,
differentiating through the BSDF (``"differentiable_aperture": True``: dG/dΨ from quadratic
interpolation between tables 2° apart; ρ enters in closed form). The optimised BSDF uses the
trilinear table (``--interpolation linear``, the default here: 8 texel fetches per lookup
against 64 for the tricubic one the target is rendered with). The sphere is seen from +z and
lit by a directional light 50° off the view axis, so the shading across the disk (limb brightening
of the pits, the dark terminator) carries Ψ and the overall level carries ρ. Prints the
parameters per step, the final errors and the time.
"""

from __future__ import annotations

import argparse
import math
import time


def scene_dict(mi, bsdf, res, spp):
    T = mi.ScalarTransform4f
    light = [math.sin(math.radians(50.0)), 0.0, math.cos(math.radians(50.0))]
    return {
        "type": "scene",
        "integrator": {"type": "prb", "max_depth": 2},
        "sensor": {"type": "orthographic",
                   "to_world": T().look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0])
                   @ T().scale([1.05, 1.05, 1]),
                   "film": {"type": "hdrfilm", "width": res, "height": res,
                            "rfilter": {"type": "box"}, "pixel_format": "rgb"},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "sphere": {"type": "sphere", "center": [0, 0, 0], "radius": 1.0, "bsdf": bsdf},
        "sun": {"type": "directional", "direction": [-x for x in light], "irradiance": 3.0},
    }


def recover(steps: int = 80, variant: str = "llvm_ad_rgb", res: int = 64, spp: int = 8,
            true_aperture: float = 52.0, true_albedo: float = 0.62, start_aperture: float = 30.0,
            start_albedo: float = 0.4, lr: float = 0.03, verbose: bool = True,
            interpolation: str = "linear"):
    """Runs the optimisation; returns ``(aperture, albedo, seconds, history)``."""
    import drjit as dr
    import mitsuba as mi

    mi.set_variant(variant)
    import pitted.mitsuba

    pitted.mitsuba.register()
    target_scene = mi.load_dict(scene_dict(
        mi, {"type": "pitted", "aperture": true_aperture, "albedo": true_albedo}, res, 256))
    target = mi.render(target_scene, seed=999)
    scene = mi.load_dict(scene_dict(
        mi, {"type": "pitted", "aperture": start_aperture, "albedo": start_albedo,
             "differentiable_aperture": True, "interpolation": interpolation}, res, spp))
    params = mi.traverse(scene)
    k_psi, k_rho = "sphere.bsdf.aperture", "sphere.bsdf.albedo_value"
    opt = mi.ad.Adam(lr=lr)
    # latent variables of similar scale: Ψ / 90°, ρ
    opt["psi"] = mi.Float(start_aperture / 90.0)
    opt["rho"] = mi.Float(start_albedo)
    history = []
    t0 = time.perf_counter()
    for it in range(steps):
        opt["psi"] = dr.clip(opt["psi"], 2.0 / 90.0, 1.0)
        opt["rho"] = dr.clip(opt["rho"], 0.0, 1.0)
        params[k_psi] = opt["psi"] * 90.0
        params[k_rho] = opt["rho"]
        params.update()
        image = mi.render(scene, params, spp=spp, seed=it)
        loss = dr.mean(dr.square(image - target), axis=None)
        dr.backward(loss)
        opt.step()
        psi = float(opt["psi"][0]) * 90.0
        rho = float(opt["rho"][0])
        history.append((psi, rho, float(loss.array[0])))
        if verbose and (it % 10 == 0 or it == steps - 1):
            print(f"step {it:3d}  Ψ = {psi:6.2f}°  ρ = {rho:.4f}  loss = {float(loss.array[0]):.3e}")
    seconds = time.perf_counter() - t0
    # average the last steps (Adam with noisy gradients jitters around the optimum)
    tail = history[-10:]
    psi = sum(h[0] for h in tail) / len(tail)
    rho = sum(h[1] for h in tail) / len(tail)
    return psi, rho, seconds, history


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=80)
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--res", type=int, default=64)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--interpolation", choices=["linear", "cubic"], default="linear")
    args = ap.parse_args()
    psi, rho, seconds, _ = recover(args.steps, args.variant, args.res, args.spp,
                                   interpolation=args.interpolation)
    print(f"recovered Ψ = {psi:.2f}° (true 52°, error {abs(psi - 52.0):.2f}°), "
          f"ρ = {rho:.4f} (true 0.62, error {abs(rho - 0.62):.4f}) in {args.steps} steps, "
          f"{seconds:.1f} s")


if __name__ == "__main__":
    main()
