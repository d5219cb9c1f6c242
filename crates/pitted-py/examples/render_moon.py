"""Full moon: two spheres lit from behind the camera, the left one with the ``pitted`` BSDF
(hemispherical pits), the right one Lambertian with the same directional albedo. The Lambertian
sphere darkens towards its limb like cos θ; the pitted one stays flat almost to the edge, as the
full moon does (the paper's motivation).

    python examples/render_moon.py [-o moon.png] [--width 512] [--spp 16] [--variant scalar_rgb]
                                   [--lighting sun|area] [--sampling physical|cosine]

Writes an sRGB PNG and prints the brightness profile along each sphere's equator (relative to the
centre). ``--variant llvm_ad_rgb`` is much faster where Dr.Jit's LLVM backend works (set
``DRJIT_LIBLLVM_PATH`` to a libLLVM ≥ 16 if the default one fails).
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def render(width: int = 512, spp: int = 16, variant: str = "scalar_rgb", albedo: float = 0.9,
           aperture: float = 90.0, lighting: str = "sun", sampling: str = "physical",
           seed: int = 0, emitter_samples: int = 1):
    """Renders the two spheres; returns ``(image (H, W, 3) float32 linear, profile dict)``.

    ``lighting="sun"``: a directional light from behind the camera, emitter sampling only.
    ``lighting="area"``: a spherical area light behind the camera (half-angle 11.3°) and a dim
    sky, direct illumination with ``emitter_samples`` emitter samples (0: BSDF sampling only) and
    one BSDF sample per pixel sample (MIS), where the BSDF's ``sampling`` ("physical" or
    "cosine") matters."""
    import mitsuba as mi

    mi.set_variant(variant)
    import pitted
    import pitted.mitsuba

    pitted.mitsuba.register()
    lambert = float(pitted.albedo(aperture=aperture, albedo=albedo))  # same directional albedo
    height = width // 2
    T = mi.ScalarTransform4f
    if lighting == "sun":
        integrator = {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0}
        # from behind the camera: light travels along the view direction (−z)
        lights = {"sun": {"type": "directional", "direction": [0, 0, -1], "irradiance": 2.0}}
    elif lighting == "area":
        integrator = {"type": "direct", "emitter_samples": emitter_samples, "bsdf_samples": 1}
        lights = {"lamp": {"type": "sphere", "center": [0, 0, 30], "radius": 6.0,
                           "emitter": {"type": "area", "radiance": 5.0}},
                  "sky": {"type": "constant", "radiance": 0.05}}
    else:
        raise ValueError(f"lighting must be 'sun' or 'area', got {lighting!r}")
    scene = mi.load_dict({
        "type": "scene",
        "integrator": integrator,
        "sensor": {
            "type": "orthographic",
            # looking down −z at the origin; the film spans x ∈ [−2.5, 2.5], y ∈ [−1.25, 1.25]
            "to_world": T().look_at(origin=[0, 0, 10], target=[0, 0, 0], up=[0, 1, 0])
            @ T().scale([2.5, 2.5, 1]),
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": spp},
        },
        "pitted_sphere": {"type": "sphere", "center": [-1.2, 0, 0], "radius": 1.0,
                          "bsdf": {"type": "pitted", "aperture": aperture, "albedo": albedo,
                                   "sampling": sampling}},
        "lambert_sphere": {"type": "sphere", "center": [1.2, 0, 0], "radius": 1.0,
                           "bsdf": {"type": "diffuse",
                                    "reflectance": {"type": "rgb", "value": [lambert] * 3}}},
        **lights,
    })
    image = np.array(mi.render(scene, seed=seed), dtype=np.float32)
    # brightness along each equator, at fractions of the radius from the centre
    row = image[height // 2, :, 0]
    xs = (np.arange(width) + 0.5) / width * 5.0 - 2.5
    profile = {}
    for name, cx in (("pitted", -1.2), ("lambert", 1.2)):
        centre = row[np.argmin(np.abs(xs - cx))]
        profile[name] = {f"{r:.2f}": float(row[np.argmin(np.abs(xs - (cx + r)))] / centre)
                         for r in (0.0, 0.5, 0.8, 0.9, 0.95)}
    return image, profile


def write_png(image: np.ndarray, path: str) -> None:
    import mitsuba as mi

    bmp = mi.Bitmap(np.ascontiguousarray(image[..., :3]))
    bmp = bmp.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
    bmp.write(path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default="moon.png")
    ap.add_argument("--width", type=int, default=512)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--albedo", type=float, default=0.9)
    ap.add_argument("--aperture", type=float, default=90.0)
    ap.add_argument("--lighting", choices=["sun", "area"], default="sun")
    ap.add_argument("--sampling", choices=["physical", "cosine"], default="physical")
    args = ap.parse_args()
    image, profile = render(args.width, args.spp, args.variant, args.albedo, args.aperture,
                            args.lighting, args.sampling)
    write_png(image, args.output)
    print(f"wrote {args.output}")
    print("brightness along the equator relative to the centre, at r/R =")
    print(json.dumps(profile, indent=1))


if __name__ == "__main__":
    main()
