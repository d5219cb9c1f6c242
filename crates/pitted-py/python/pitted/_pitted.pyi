"""Type stubs of the native extension ``pitted._pitted``."""

from os import PathLike
from typing import Any, Dict, List, Literal, Optional, Protocol, Sequence, Tuple, TypeVar, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Float64Array = npt.NDArray[np.float64]
# A numpy float64 scalar for scalar inputs, else an array of the broadcast shape.
Result = Union[np.float64, Float64Array]
Method = Literal["exact", "closed", "montecarlo", "pathtrace"]

_R = TypeVar("_R", covariant=True)

class _SurfaceFunction(Protocol[_R]):
    """The signature ``brdf`` and ``brdf_parts`` share; they differ in what they return."""

    def __call__(
        self,
        theta_i: ArrayLike,
        phi_i: ArrayLike,
        theta_o: ArrayLike,
        phi_o: ArrayLike,
        *,
        aperture: Optional[ArrayLike] = 90.0,
        albedo: Optional[ArrayLike] = 1.0,
        coverage: Optional[ArrayLike] = 1.0,
        method: Method = "exact",
        degrees: bool = True,
        apertures: Optional[Sequence[Tuple[float, float]]] = None,
        aperture_range: Optional[Tuple[float, float]] = None,
        interreflection: bool = True,
        cast_shadow: bool = True,
        interposition: bool = True,
        samples: int = 100000,
        seed: int = 1,
        specular: float = 0.0,
        roughness: float = 0.2,
        ior: float = 1.5,
    ) -> _R: ...

# The total; the (single, multiple) scattering parts.
brdf: _SurfaceFunction[Result]
brdf_parts: _SurfaceFunction[Tuple[Result, Result]]

def brdf_local(
    wi: ArrayLike,
    wo: ArrayLike,
    *,
    aperture: Optional[ArrayLike] = 1.5707963267948966,
    albedo: Optional[ArrayLike] = 1.0,
    coverage: Optional[ArrayLike] = 1.0,
) -> Result: ...
def oren_nayar(
    theta_i: ArrayLike,
    phi_i: ArrayLike,
    theta_o: ArrayLike,
    phi_o: ArrayLike,
    *,
    albedo: Optional[ArrayLike] = 1.0,
    sigma: Optional[ArrayLike] = 30.0,
    qualitative: bool = False,
    degrees: bool = True,
) -> Result: ...
def lambert(
    theta_i: ArrayLike,
    phi_i: ArrayLike,
    theta_o: ArrayLike,
    phi_o: ArrayLike,
    *,
    albedo: Optional[ArrayLike] = 1.0,
    degrees: bool = True,
) -> Result: ...
def albedo(
    theta_i: Optional[ArrayLike] = 0.0,
    *,
    aperture: Optional[ArrayLike] = 90.0,
    albedo: Optional[ArrayLike] = 1.0,
    coverage: Optional[ArrayLike] = 1.0,
    apertures: Optional[Sequence[Tuple[float, float]]] = None,
    aperture_range: Optional[Tuple[float, float]] = None,
    integrate: bool = False,
    tolerance: Optional[float] = None,
    degrees: bool = True,
    specular: float = 0.0,
    roughness: float = 0.2,
    ior: float = 1.5,
) -> Result: ...

Angles4 = Tuple[Float64Array, Float64Array, Float64Array, Float64Array]
StrPath = Union[str, "PathLike[str]"]

class Measurements:
    def __init__(
        self,
        theta_i: ArrayLike,
        phi_i: ArrayLike,
        theta_o: ArrayLike,
        phi_o: ArrayLike,
        brdf: ArrayLike,
        weight: Optional[ArrayLike] = 1.0,
        *,
        degrees: bool = True,
    ) -> None: ...
    def __len__(self) -> int: ...
    def angles(self, *, degrees: bool = True) -> Angles4: ...
    @property
    def theta_i(self) -> Float64Array: ...
    @property
    def phi_i(self) -> Float64Array: ...
    @property
    def theta_o(self) -> Float64Array: ...
    @property
    def phi_o(self) -> Float64Array: ...
    @property
    def brdf(self) -> Float64Array: ...
    @property
    def weight(self) -> Float64Array: ...
    def weighted_mean(self) -> Optional[float]: ...
    def specular_angle(self, *, degrees: bool = True) -> Float64Array: ...
    def without_specular(self, min_angle: float, *, degrees: bool = True) -> "Measurements": ...

class CuretDatabase:
    def sample_numbers(self) -> List[int]: ...
    def sample(self, number: int) -> Measurements: ...
    def missing_count(self, number: int) -> int: ...
    def raw_values(self, number: int) -> Float64Array: ...
    def geometries(self, *, degrees: bool = True) -> Angles4: ...
    @staticmethod
    def sample_name(number: int) -> Optional[str]: ...
    def __len__(self) -> int: ...

def load_curet(directory: Optional[StrPath] = None) -> CuretDatabase: ...
def load_nist(path: Optional[StrPath] = None, *, wavelength: Optional[float] = None) -> Measurements: ...
def load_csv(path: StrPath) -> Measurements: ...

class NativeFit:
    model: str
    at_bound: List[str]
    rms: float
    rel_rms: float
    n: int
    free_parameters: int
    bic: float
    converged: bool
    residuals: Float64Array
    def params(self, *, degrees: bool = True) -> List[Tuple[str, float]]: ...
    def stderr(self, *, degrees: bool = True) -> List[Tuple[str, float]]: ...
    def predict(
        self, theta_i: ArrayLike, phi_i: ArrayLike, theta_o: ArrayLike, phi_o: ArrayLike, *,
        degrees: bool = True,
    ) -> Result: ...

ModelName = Literal["pitted", "pitted-mixture", "oren-nayar", "lambert"]

def fit_many_native(
    datasets: Sequence[Measurements],
    models: Sequence[str],
    *,
    use_weights: bool = True,
    max_iterations: Optional[int] = None,
    starts: Optional[int] = None,
    mixture_apertures: Optional[Sequence[float]] = None,
    qualitative: bool = False,
    degrees: bool = True,
) -> List[List[Union[NativeFit, ValueError]]]: ...
def best_fit_index(fits: Sequence[NativeFit], tolerance: float = 0.01) -> Optional[int]: ...

AlbedoLike = Union[float, Sequence[float]]
Spectrum = Optional[Sequence[Tuple[float, float]]]
Window = Optional[Tuple[int, int, int, int]]

class TextonRenderer:
    def render(self) -> Dict[str, Any]: ...

class ImageSetup:
    """The validated scene and image settings textons and textures share."""

def image_setup(
    theta_i: float,
    phi_i: float,
    theta_o: float,
    phi_o: float,
    *,
    albedo: Optional[AlbedoLike] = 1.0,
    spectrum: Spectrum = None,
    width: int,
    height: int,
    samples_per_pixel: int,
    projection: str = "view",
    jitter_seed: Optional[int],
    degrees: bool = True,
) -> ImageSetup: ...
def texton_renderer(
    setup: ImageSetup, *, aperture: float = 90.0, margin: float = 0.25
) -> TextonRenderer: ...

class Layout:
    def __init__(
        self,
        width: float,
        height: float,
        x: ArrayLike,
        y: ArrayLike,
        diameter: ArrayLike,
        aperture: Optional[ArrayLike] = 90.0,
        *,
        degrees: bool = True,
    ) -> None: ...
    @property
    def width(self) -> float: ...
    @property
    def height(self) -> float: ...
    @property
    def coverage(self) -> float: ...
    @property
    def x(self) -> Float64Array: ...
    @property
    def y(self) -> Float64Array: ...
    @property
    def diameter(self) -> Float64Array: ...
    @property
    def aperture(self) -> Float64Array: ...
    def aperture_weights(self) -> List[Tuple[float, float]]: ...
    def __len__(self) -> int: ...

def layout(
    width: float,
    height: float,
    *,
    coverage: float,
    diameter: Optional[float] = None,
    diameter_range: Optional[Tuple[float, float]] = None,
    diameter_lognormal: Optional[Tuple[float, float]] = None,
    aperture: Optional[float] = None,
    apertures: Optional[Sequence[Tuple[float, float]]] = None,
    aperture_range: Optional[Tuple[float, float]] = None,
    kind: Literal["rsa", "hex", "poisson"] = "rsa",
    seed: int = 1,
    degrees: bool = True,
) -> Layout: ...
def texture_domain(
    width: int,
    height: int,
    theta_o: float,
    phi_o: float = 0.0,
    *,
    projection: str = "view",
    degrees: bool = True,
) -> Tuple[float, float]: ...

class TextureRenderer:
    def render(self, window: Window = None, keep_pixels: bool = True) -> Dict[str, Any]: ...

def texture_renderer(layout: Layout, setup: ImageSetup) -> TextureRenderer: ...
def histogram(
    renderer: Union[TextonRenderer, TextureRenderer],
    bins: int = 64,
    range: Optional[Tuple[float, float]] = None,
    include_plane: bool = True,
    window: Window = None,
) -> Dict[str, Any]: ...

# Glossy walls for the Mitsuba plugin and its peer tests (src/mitsuba_tables.rs); radians.
def glossy_lobe_single(
    theta_i: Float64Array,
    theta_o: Float64Array,
    dphi: Float64Array,
    *,
    aperture: float,
    roughness: float,
    ior: float,
    tol: Optional[float] = None,
) -> Float64Array: ...
def glossy_lobe_albedos(
    theta: Float64Array, *, aperture: float, roughness: float, ior: float
) -> Tuple[Float64Array, float, Float64Array, float]: ...
def glossy_one_body_correction(
    theta_i: Float64Array,
    theta_o: Float64Array,
    dphi: Float64Array,
    *,
    aperture: float,
    roughness: float,
    ior: float,
) -> Float64Array: ...

# without samples: the core's patterned closure (the plugin's model); with samples: the glossy path tracer
def glossy_brdf(
    theta_i: float,
    phi_i: float,
    theta_o: float,
    phi_o: float,
    *,
    aperture: float,
    albedo: float,
    coverage: float,
    specular: float,
    roughness: float,
    ior: float,
    samples: Optional[int] = None,
    seed: int = 0,
) -> Tuple[float, float, float, float]: ...
