"""The README's Python example (run from the repository root; tests/test_examples.py runs it)."""
import numpy as np
import pitted

theta = np.linspace(0, 89, 90)                                    # viewing angles, degrees
f = pitted.brdf(30, 0, theta, 0, aperture=90, albedo=0.8)         # sr⁻¹, broadcasts like a ufunc
single, multiple = pitted.brdf_parts(30, 0, theta, 180, aperture=60, albedo=0.9)
on = pitted.oren_nayar(30, 0, theta, 0, albedo=1.0, sigma=40)     # the reference model
print(pitted.albedo(aperture=[30, 60, 90], albedo=0.8))           # directional albedo
fit = pitted.fit(pitted.load_curet().sample(11), "pitted")        # CUReT rough plaster
print(fit.params, f"rel. RMS {fit.rel_rms:.3f}")
t = pitted.texton(30, 0, 20, 0, aperture=90, albedo=0.8)          # t.radiance: (256, 256) float32
print(t.orifice_mean_radiance[0], f[20] * np.cos(np.radians(30)))  # = BRDF · cos θi
