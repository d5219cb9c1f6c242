"""Probe: does Mitsuba's llvm_ad_rgb variant work here? (Run in a subprocess: an LLVM error
aborts the process.) Exit status 0 and the mean of a tiny render on stdout when it does."""

import mitsuba as mi
import numpy as np

mi.set_variant("llvm_ad_rgb")
scene = mi.load_dict({
    "type": "scene",
    "integrator": {"type": "path", "max_depth": 2},
    "sensor": {"type": "orthographic", "film": {"type": "hdrfilm", "width": 4, "height": 4},
               "sampler": {"type": "independent", "sample_count": 1}},
    "plane": {"type": "rectangle", "to_world": mi.ScalarTransform4f().translate([0, 0, -1])},
    "light": {"type": "directional", "direction": [0, 0, 1]},
})
img = np.asarray(mi.render(scene))
print(float(np.maximum(img, 0.0).mean()))
