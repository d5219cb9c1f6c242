"""Type stubs of the ``pitted`` package (its native functions live in ``pitted._pitted``)."""

from ._fitting import ALL_MODELS as ALL_MODELS
from ._fitting import FitResult as FitResult
from ._fitting import best_fit as best_fit
from ._fitting import fit as fit
from ._fitting import fit_many as fit_many
from ._imaging import Histogram as Histogram
from ._imaging import Texton as Texton
from ._imaging import Texture as Texture
from ._imaging import texton as texton
from ._imaging import texton_histogram as texton_histogram
from ._imaging import texture as texture
from ._imaging import texture_histogram as texture_histogram
from ._pitted import CuretDatabase as CuretDatabase
from ._pitted import Layout as Layout
from ._pitted import Measurements as Measurements
from ._pitted import __version__ as __version__
from ._pitted import albedo as albedo
from ._pitted import brdf as brdf
from ._pitted import brdf_local as brdf_local
from ._pitted import brdf_parts as brdf_parts
from ._pitted import lambert as lambert
from ._pitted import layout as layout
from ._pitted import load_csv as load_csv
from ._pitted import load_curet as load_curet
from ._pitted import load_nist as load_nist
from ._pitted import oren_nayar as oren_nayar
from ._pitted import texture_domain as texture_domain

__all__: list[str]
