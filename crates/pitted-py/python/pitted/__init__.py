"""Reflectance of thoroughly pitted surfaces (Koenderink, van Doorn, Dana & Nayar, IJCV 1999).

A Lambertian plane covered with spherical pits: its exact BRDF for every aperture and pair of
directions, the paper's closed forms and Monte Carlo estimators, and the reference models
(Oren–Nayar, Lambert). numpy in, numpy out: every function broadcasts like a ufunc, releases the
GIL and evaluates large arrays in parallel. Angles are in degrees unless ``degrees=False``.

>>> import pitted
>>> round(float(pitted.brdf(30, 0, 20, 0, aperture=90, albedo=0.8)), 8)
0.27847463

Images: ``texton`` / ``texton_histogram`` (one pit), ``layout`` (pits on a periodic patch) and
``texture`` / ``texture_histogram`` render with the Rust library, returning numpy arrays in the
``Texton``, ``Texture`` and ``Histogram`` dataclasses.

Measured data: ``load_curet`` (the CUReT database), ``load_nist``, ``load_csv`` give
``Measurements``; ``fit`` / ``fit_many`` fit the pitted surface, its aperture mixture,
Oren–Nayar and Lambert and return ``FitResult`` dataclasses.

``pitted.mitsuba.register()`` registers the Mitsuba 3 BSDF plugin ``"pitted"`` (needs the
``mitsuba`` package).
"""

from ._pitted import (
    CuretDatabase,
    Layout,
    Measurements,
    __version__,
    albedo,
    brdf,
    brdf_local,
    brdf_parts,
    lambert,
    load_csv,
    load_curet,
    layout,
    load_nist,
    oren_nayar,
    texture_domain,
)
from ._fitting import ALL_MODELS, FitResult, best_fit, fit, fit_many
from ._imaging import Histogram, Texton, Texture, texton, texton_histogram, texture, texture_histogram

__all__ = [
    "ALL_MODELS",
    "CuretDatabase",
    "FitResult",
    "Histogram",
    "Layout",
    "Measurements",
    "Texton",
    "Texture",
    "__version__",
    "albedo",
    "best_fit",
    "brdf",
    "brdf_local",
    "brdf_parts",
    "fit",
    "fit_many",
    "lambert",
    "layout",
    "load_csv",
    "load_curet",
    "load_nist",
    "oren_nayar",
    "texton",
    "texton_histogram",
    "texture",
    "texture_domain",
    "texture_histogram",
]
