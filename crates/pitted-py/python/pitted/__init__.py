"""Reflectance of thoroughly pitted surfaces (Koenderink, van Doorn, Dana & Nayar, IJCV 1999).

A Lambertian plane covered with spherical pits: its exact BRDF for every aperture and pair of
directions, the paper's closed forms and Monte Carlo estimators, and the reference models
(Oren–Nayar, Lambert). numpy in, numpy out: every function broadcasts like a ufunc, releases the
GIL and evaluates large arrays in parallel. Angles are in degrees unless ``degrees=False``.

>>> import pitted
>>> round(float(pitted.brdf(30, 0, 20, 0, aperture=90, albedo=0.8)), 8)
0.27847463

``pitted.mitsuba.register()`` registers the Mitsuba 3 BSDF plugin ``"pitted"`` (needs the
``mitsuba`` package).
"""

from ._pitted import (
    __version__,
    albedo,
    brdf,
    brdf_local,
    brdf_parts,
    lambert,
    oren_nayar,
)

__all__ = [
    "__version__",
    "albedo",
    "brdf",
    "brdf_local",
    "brdf_parts",
    "lambert",
    "oren_nayar",
]
