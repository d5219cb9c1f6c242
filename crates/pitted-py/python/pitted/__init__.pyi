"""Type stubs of the ``pitted`` package (its native functions live in ``pitted._pitted``)."""

from ._fitting import ALL_MODELS as ALL_MODELS
from ._fitting import FitResult as FitResult
from ._fitting import best_fit as best_fit
from ._fitting import fit as fit
from ._fitting import fit_many as fit_many
from ._pitted import CuretDatabase as CuretDatabase
from ._pitted import Measurements as Measurements
from ._pitted import __version__ as __version__
from ._pitted import albedo as albedo
from ._pitted import brdf as brdf
from ._pitted import brdf_local as brdf_local
from ._pitted import brdf_parts as brdf_parts
from ._pitted import lambert as lambert
from ._pitted import load_csv as load_csv
from ._pitted import load_curet as load_curet
from ._pitted import load_nist as load_nist
from ._pitted import oren_nayar as oren_nayar

__all__: list[str]
