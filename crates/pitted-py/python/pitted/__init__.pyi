"""Type stubs of the ``pitted`` package (the native functions live in ``pitted._pitted``)."""

from typing import Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Float64Array = npt.NDArray[np.float64]
# A numpy float64 scalar for scalar inputs, else an array of the broadcast shape.
Result = Union[np.float64, Float64Array]
Method = Literal["exact", "closed", "montecarlo", "pathtrace"]

def brdf(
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
) -> Result: ...
def brdf_parts(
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
) -> Tuple[Result, Result]: ...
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
    tolerance: float = 1e-9,
    degrees: bool = True,
) -> Result: ...
