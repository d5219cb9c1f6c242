"""Textons, radiance histograms and textures (MATH.md §5; paper §4.2, figs. 13–14) as numpy
arrays in frozen dataclasses. The rendering is the Rust library's (``pitted::imaging``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _pitted

AlbedoLike = Union[float, Sequence[float]]
Window = Tuple[int, int, int, int]

CLASSES = ("plane", "lit", "shadowed")


@dataclass(frozen=True)
class Histogram:
    """An area-weighted radiance histogram (luminance for colour images), per unit normal
    irradiance. ``counts[k, c]`` is the number of samples of class ``c`` (0 plane, 1 lit cavity,
    2 shadowed cavity) in bin ``k`` of ``edges``; ``below`` / ``above`` count the samples out of
    range per class. ``fraction`` and ``density`` are over all counted samples (in and out of
    range); plane samples are counted only when ``include_plane``."""

    edges: np.ndarray = field(repr=False)
    counts: np.ndarray = field(repr=False)
    below: Tuple[int, int, int]
    above: Tuple[int, int, int]
    include_plane: bool
    excluded_plane_samples: int

    @property
    def bins(self) -> int:
        return len(self.edges) - 1

    @property
    def range(self) -> Tuple[float, float]:
        return float(self.edges[0]), float(self.edges[-1])

    @property
    def centres(self) -> np.ndarray:
        return np.asarray(0.5 * (self.edges[1:] + self.edges[:-1]), dtype=np.float64)

    @property
    def total(self) -> int:
        return int(self.counts.sum()) + sum(self.below) + sum(self.above)

    @property
    def fraction(self) -> np.ndarray:
        """Fraction of the samples per bin (all classes)."""
        return np.asarray(self.counts.sum(axis=1) / max(self.total, 1), dtype=np.float64)

    @property
    def class_fractions(self) -> np.ndarray:
        """``(bins, 3)``: fraction of the samples per bin and class."""
        return np.asarray(self.counts / max(self.total, 1), dtype=np.float64)

    @property
    def density(self) -> np.ndarray:
        """Fraction per unit radiance (integrates to the in-range fraction)."""
        return self.fraction / np.diff(self.edges)

    @classmethod
    def _from_dict(cls, d: Dict[str, Any]) -> "Histogram":
        return cls(edges=d["edges"], counts=d["counts"], below=tuple(d["below"]),
                   above=tuple(d["above"]), include_plane=d["include_plane"],
                   excluded_plane_samples=d["excluded_plane_samples"])


@dataclass(frozen=True)
class Texton:
    """The image of one pit (unit sphere radius) with a margin of plane, per unit normal
    irradiance: ``radiance``, its ``single`` and ``multiple`` scattered parts (float32,
    ``(height, width)`` grey or ``(height, width, 3)`` linear sRGB; row 0 is the far side from the
    viewer) and ``classes`` ``(height, width, 3)``: the fractions of each pixel's samples showing
    the plane, the lit and the shadowed cavity. The mean radiance over the orifice,
    ``orifice_mean_radiance``, is the pit's BRDF times cos θi (per channel)."""

    radiance: np.ndarray = field(repr=False)
    single: np.ndarray = field(repr=False)
    multiple: np.ndarray = field(repr=False)
    classes: np.ndarray = field(repr=False)
    samples_per_pixel: int
    pixel_size: float
    plane_radiance: Tuple[float, ...]
    mean_radiance: Tuple[float, ...]
    orifice_mean_radiance: Optional[Tuple[float, ...]]
    orifice_single_radiance: Optional[Tuple[float, ...]]
    orifice_multiple_radiance: Optional[Tuple[float, ...]]
    orifice_fraction: float
    sampled_orifice_fraction: float
    class_samples: Tuple[int, int, int]
    max_pixel: float

    @property
    def shape(self) -> Tuple[int, ...]:
        return tuple(self.radiance.shape)

    @classmethod
    def _from_dict(cls, d: Dict[str, Any]) -> "Texton":
        parts = d["orifice_mean_parts"]
        def tup(v: Any) -> Optional[Tuple[float, ...]]:
            return None if v is None else tuple(v)

        return cls(radiance=d["radiance"], single=d["single"], multiple=d["multiple"],
                   classes=d["classes"], samples_per_pixel=d["samples_per_pixel"],
                   pixel_size=d["pixel_size"], plane_radiance=tuple(d["plane_radiance"]),
                   mean_radiance=tuple(d["mean_radiance"]),
                   orifice_mean_radiance=tup(d["orifice_mean_radiance"]),
                   orifice_single_radiance=None if parts is None else tuple(parts[0]),
                   orifice_multiple_radiance=None if parts is None else tuple(parts[1]),
                   orifice_fraction=d["orifice_fraction"],
                   sampled_orifice_fraction=d["sampled_orifice_fraction"],
                   class_samples=tuple(d["class_samples"]), max_pixel=d["max_pixel"])


@dataclass(frozen=True)
class Texture:
    """A rendered texture of a layout of pits, per unit normal irradiance: ``radiance`` float32
    ``(height, width)`` or ``(height, width, 3)``, with ``mean_radiance`` (per channel) beside
    ``model_radiance``, the realised surface's exact BRDF times cos θi, which the mean of a
    texture showing the layout's patch once equals (to sampling); ``cavity_fraction`` is the
    fraction of samples inside orifices."""

    radiance: Optional[np.ndarray] = field(repr=False)
    mean_radiance: Tuple[float, ...]
    model_radiance: Tuple[float, ...]
    plane_radiance: Tuple[float, ...]
    coverage: float
    cavity_fraction: float
    class_samples: Tuple[int, int, int]
    samples: int
    samples_per_pixel: int
    max_channel: float

    @classmethod
    def _from_dict(cls, d: Dict[str, Any]) -> "Texture":
        return cls(radiance=d.get("radiance"), mean_radiance=tuple(d["mean_radiance"]),
                   model_radiance=tuple(d["model_radiance"]),
                   plane_radiance=tuple(d["plane_radiance"]), coverage=d["coverage"],
                   cavity_fraction=d["cavity_fraction"], class_samples=tuple(d["class_samples"]),
                   samples=d["samples"], samples_per_pixel=d["samples_per_pixel"],
                   max_channel=d["max_channel"])


def _image_setup(theta_i: float, phi_i: float, theta_o: float, phi_o: float,
                 albedo: AlbedoLike, spectrum: Any, width: int, height: int,
                 samples_per_pixel: int, projection: str, jitter_seed: Optional[int],
                 degrees: bool) -> Any:
    """The validated arguments textons and textures share (the native ``ImageSetup``)."""
    return _pitted.image_setup(theta_i, phi_i, theta_o, phi_o, albedo=albedo, spectrum=spectrum,
                               width=width, height=height, samples_per_pixel=samples_per_pixel,
                               projection=projection, jitter_seed=jitter_seed, degrees=degrees)


def texton(theta_i: float, phi_i: float, theta_o: float, phi_o: float, *,
           aperture: float = 90.0, albedo: AlbedoLike = 1.0,
           spectrum: Optional[Sequence[Tuple[float, float]]] = None, width: int = 256,
           height: int = 256, samples_per_pixel: int = 16, margin: float = 0.25,
           projection: str = "view", jitter_seed: Optional[int] = None,
           degrees: bool = True) -> Texton:
    """The texton of a pit: its image, and the plane around it, seen from (theta_o, phi_o) under a
    source at (theta_i, phi_i) (MATH.md §5, paper fig. 13). ``albedo``: a float (grey image) or
    linear-sRGB ``(r, g, b)``; ``spectrum=[(nm, albedo), ...]`` renders spectrally under D65.
    The image spans the orifice diameter plus ``margin`` orifice radii on each side;
    ``samples_per_pixel`` is a perfect square (stratified, at the strata centres unless
    ``jitter_seed``); ``projection`` "view" (as seen, pits as ellipses) or "plane" (rectified).
    Returns a ``Texton``."""
    setup = _image_setup(theta_i, phi_i, theta_o, phi_o, albedo, spectrum, width, height,
                         samples_per_pixel, projection, jitter_seed, degrees)
    r = _pitted.texton_renderer(setup, aperture=aperture, margin=margin)
    return Texton._from_dict(r.render())


def texton_histogram(theta_i: float, phi_i: float, theta_o: float, phi_o: float, *,
                     bins: int = 64, range: Optional[Tuple[float, float]] = None,
                     include_plane: bool = False, aperture: float = 90.0,
                     albedo: AlbedoLike = 1.0,
                     spectrum: Optional[Sequence[Tuple[float, float]]] = None, width: int = 256,
                     height: int = 256, samples_per_pixel: int = 16, margin: float = 0.25,
                     projection: str = "view", jitter_seed: Optional[int] = None,
                     degrees: bool = True) -> Histogram:
    """The area-weighted radiance histogram of a texton (paper fig. 14): ``bins`` equal bins over
    ``range`` (default ``[0, largest sample]``); the plane around the pit is left out unless
    ``include_plane`` (as the CLI's ``pitted texton``). Other arguments as ``texton``. Returns a
    ``Histogram``."""
    setup = _image_setup(theta_i, phi_i, theta_o, phi_o, albedo, spectrum, width, height,
                         samples_per_pixel, projection, jitter_seed, degrees)
    r = _pitted.texton_renderer(setup, aperture=aperture, margin=margin)
    return Histogram._from_dict(_pitted.histogram(r, bins, range, include_plane))


def texture(layout: Any, theta_i: float, phi_i: float, theta_o: float, phi_o: float, *,
            albedo: AlbedoLike = 1.0, spectrum: Optional[Sequence[Tuple[float, float]]] = None,
            width: int = 512, height: int = 512, samples_per_pixel: int = 4,
            projection: str = "view", jitter_seed: Optional[int] = 1,
            window: Optional[Window] = None, keep_pixels: bool = True,
            degrees: bool = True) -> Texture:
    """Renders the texture of a ``Layout`` (``pitted.layout``): ``width × height`` pixels, one plane
    unit per pixel horizontally (vertically ``1/cos θo`` in the view projection), the layout's
    periodic patch repeated; in parallel with the GIL released. ``window=(x, y, w, h)`` renders a
    part; ``keep_pixels=False`` returns the statistics only (any image size, bounded memory).
    Returns a ``Texture``."""
    setup = _image_setup(theta_i, phi_i, theta_o, phi_o, albedo, spectrum, width, height,
                         samples_per_pixel, projection, jitter_seed, degrees)
    r = _pitted.texture_renderer(layout, setup)
    return Texture._from_dict(r.render(window, keep_pixels))


def texture_histogram(layout: Any, theta_i: float, phi_i: float, theta_o: float, phi_o: float, *,
                      bins: int = 64, range: Optional[Tuple[float, float]] = None,
                      include_plane: bool = True, albedo: AlbedoLike = 1.0,
                      spectrum: Optional[Sequence[Tuple[float, float]]] = None, width: int = 512,
                      height: int = 512, samples_per_pixel: int = 4, projection: str = "view",
                      jitter_seed: Optional[int] = 1, window: Optional[Window] = None,
                      degrees: bool = True) -> Histogram:
    """The area-weighted radiance histogram of a texture (or of its ``window``), the plane between
    the pits included unless ``include_plane=False``. Arguments as ``texture`` and
    ``texton_histogram``."""
    setup = _image_setup(theta_i, phi_i, theta_o, phi_o, albedo, spectrum, width, height,
                         samples_per_pixel, projection, jitter_seed, degrees)
    r = _pitted.texture_renderer(layout, setup)
    return Histogram._from_dict(_pitted.histogram(r, bins, range, include_plane, window))
