"""The Python face of the fitter: a frozen dataclass around the native result."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Dict, List, Optional, Sequence, Tuple, Union, cast

import numpy as np

from . import _pitted


@dataclass(frozen=True)
class FitResult:
    """The outcome of a fit (``pitted.fit``). Angles (``aperture``, ``sigma``) in degrees unless
    the fit was asked for radians.

    - ``model``: pitted, pitted-mixture, oren-nayar or lambert;
    - ``params`` / ``stderr``: parameter values and standard errors by name, in the model's order
      (pitted: albedo, aperture, coverage; mixture: albedo, coverage, ``weight_<deg>`` per grid
      aperture; Oren–Nayar: sigma, albedo; Lambert: albedo). A standard error is ``inf`` for a
      parameter the data cannot determine, NaN where it is undefined;
    - ``at_bound``: parameters that ended on a bound of their range;
    - ``rms`` (sr⁻¹, weighted), ``rel_rms`` (over the weighted mean measured value), ``n``
      (measurements used), ``free_parameters``, ``bic`` (Schwarz's criterion, lower is better);
    - ``residuals``: model − measured, sr⁻¹, per input measurement; ``converged``.

    ``predict(theta_i, phi_i, theta_o, phi_o)`` evaluates the fitted model (broadcasting).
    """

    model: str
    params: Dict[str, float]
    stderr: Dict[str, float]
    at_bound: Tuple[str, ...]
    rms: float
    rel_rms: float
    n: int
    free_parameters: int
    bic: float
    residuals: np.ndarray = field(repr=False)
    converged: bool
    degrees: bool = True
    # the native result (set per instance by pitted.fit; not a dataclass field)
    _native: ClassVar[Any] = None

    @classmethod
    def _from_native(cls, native: Any, degrees: bool) -> "FitResult":
        result = cls(
            model=native.model,
            params=dict(native.params(degrees=degrees)),
            stderr=dict(native.stderr(degrees=degrees)),
            at_bound=tuple(native.at_bound),
            rms=native.rms,
            rel_rms=native.rel_rms,
            n=native.n,
            free_parameters=native.free_parameters,
            bic=native.bic,
            residuals=native.residuals,
            converged=native.converged,
            degrees=degrees,
        )
        # the native result (for predict and best_fit) is not a dataclass field, so that
        # dataclasses.asdict/replace work on the plain values
        object.__setattr__(result, "_native", native)
        return result

    def predict(self, theta_i: Any, phi_i: Any, theta_o: Any, phi_o: Any, *,
                degrees: Optional[bool] = None) -> Any:
        """The fitted model's BRDF (sr⁻¹) at these directions, broadcast like ``pitted.brdf``;
        angles in the fit's units unless ``degrees`` is given."""
        d = self.degrees if degrees is None else degrees
        native = getattr(self, "_native", None)
        if native is None:
            raise ValueError("this FitResult was not made by pitted.fit: nothing to predict with")
        return native.predict(theta_i, phi_i, theta_o, phi_o, degrees=d)


def fit(data: Any, model: str = "pitted", *, use_weights: bool = True,
        max_iterations: Optional[int] = None, starts: Optional[int] = None,
        mixture_apertures: Optional[Sequence[float]] = None, qualitative: bool = False,
        degrees: bool = True) -> FitResult:
    """Fits a reflectance model to measurements by weighted least squares (bounded
    Levenberg–Marquardt from a grid of starts; non-negative least squares for the mixture).
    `model`: "pitted" (albedo, aperture, coverage), "pitted-mixture" (albedo, coverage, one
    orifice-area weight per grid aperture), "oren-nayar" (sigma, albedo; `qualitative=True` for
    the qualitative model) or "lambert" (albedo). Returns a `FitResult`. Angles in degrees unless
    `degrees=False` (`mixture_apertures` too, default 5°, 10°, ..., 90°). `max_iterations` (per
    start) and `starts` (Levenberg–Marquardt starts from the best grid candidates) default to the
    library's settings; `use_weights=False` weighs every measurement equally."""
    # one data set, one model: the core's fit_many runs exactly the core's fit for it, and
    # raises its error (return_exceptions=False)
    rows = fit_many([data], [model], use_weights=use_weights, max_iterations=max_iterations,
                    starts=starts, mixture_apertures=mixture_apertures, qualitative=qualitative,
                    degrees=degrees)
    return cast(FitResult, rows[0][0])


ALL_MODELS = ("pitted", "pitted-mixture", "oren-nayar", "lambert")


def fit_many(datasets: Sequence[Any], models: Sequence[str] = ALL_MODELS, *,
             return_exceptions: bool = False, use_weights: bool = True,
             max_iterations: Optional[int] = None, starts: Optional[int] = None,
             mixture_apertures: Optional[Sequence[float]] = None, qualitative: bool = False,
             degrees: bool = True) -> List[List[Union[FitResult, ValueError]]]:
    """Fits every model to every data set in parallel (the GIL released): one list per data set,
    one ``FitResult`` per model. A failing fit raises its ``ValueError``, or with
    ``return_exceptions=True`` stands in the list in place of its result. Options as ``fit``."""
    rows = _pitted.fit_many_native(
        list(datasets), list(models), use_weights=use_weights, max_iterations=max_iterations,
        starts=starts,
        mixture_apertures=None if mixture_apertures is None else list(mixture_apertures),
        qualitative=qualitative, degrees=degrees)
    out: List[List[Union[FitResult, ValueError]]] = []
    for row in rows:
        converted: List[Union[FitResult, ValueError]] = []
        for r in row:
            if isinstance(r, BaseException):
                if not return_exceptions:
                    raise r
                converted.append(r)
            else:
                converted.append(FitResult._from_native(r, degrees))
        out.append(converted)
    return out


def best_fit(fits: Sequence[FitResult], tolerance: float = 0.01) -> Optional[FitResult]:
    """The best of several fits to the same data: models from simple to complex (Lambert,
    Oren–Nayar, pitted, mixture); a more complex one replaces the current best only when its
    ``rel_rms`` is lower by more than the fraction ``tolerance``. None for no fits."""
    fits = [f for f in fits if isinstance(f, FitResult) and getattr(f, "_native", None)]
    k = _pitted.best_fit_index([f._native for f in fits], tolerance)
    return None if k is None else fits[k]
