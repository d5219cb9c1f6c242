"""Mitsuba 3 BSDF plugin ``"pitted"``: a thoroughly pitted surface (spherical pits in a Lambertian
plane) as a material.

>>> import mitsuba as mi
>>> mi.set_variant("llvm_ad_rgb")
>>> import pitted.mitsuba
>>> pitted.mitsuba.register()
>>> bsdf = mi.load_dict({"type": "pitted", "aperture": 90.0, "albedo": 0.8})

Parameters of the plugin:

- ``aperture``: pit aperture Ψ in degrees, (0, 90] (default 90, hemispherical pits);
- ``albedo``: micro-scale albedo ρ in [0, 1], a float or any Mitsuba texture (default 0.8);
  evaluated per colour channel (per wavelength in spectral variants), since the BRDF is not
  linear in ρ;
- ``coverage``: fraction of the surface covered by pit orifices, [0, 1] (default 1);
- ``evaluation``: ``"table"`` (default) or ``"exact"``;
- ``interpolation`` of the table: ``"cubic"`` (default) or ``"linear"`` (faster, less accurate);
- ``sampling``: ``"physical"`` (default with the table) or ``"cosine"``;
- ``differentiable_aperture``: makes ``aperture`` a differentiable parameter (default false);
- ``specular`` s ∈ [0, 1] (default 0), ``roughness`` α ∈ (0, 1] (default 0.1), ``ior`` η ∈ (1, 3]
  (default 1.5): glossy walls (MATH.md §8), the wall ``(1 − s) ρ/π + s · GGX`` of Mitsuba's
  ``blendbsdf`` of ``diffuse`` and ``roughconductor`` (ggx, eta η, k 0); s = 0 is the matte
  model, unchanged. Every α in (0, 1] is served and the BSDF is never negative; the lobe table's
  grid is refined below α = 0.1 (:func:`glossy_shape`, up to 3× per axis at α ≤ 0.033, which
  takes up to ~1–2 min to fill once), its nodes gather at the lobe's edges (:func:`_glossy_r_of_node`,
  :func:`_rim_unwarp`) and its spline is limited (:func:`lobe_bounds`). Against the Rust core the
  medians are 1e-6–2e-4 of the BRDF and the maxima ≤ 7e-3 in hemispherical pits at every α
  measured (0.02–0.5); in shallow pits (Ψ = 30°) ≤ 3e-2 for α ≥ 0.05 and 8e-2 at α = 0.02 (forward
  grazing), with up to 7 % just past θ = 90° − Ψ/2 near the mirror direction (the README's table
  per α). At α = 0.01 the grazing maxima are 6e-2 (Ψ 30°) and 4.5e-2 (Ψ 90°); below it the grid
  stops following the lobe and they grow to 0.32 (α = 0.005) and 0.29 (α = 0.001), within ~1e-2
  elsewhere: loading such walls warns (:func:`sharp_lobe_warning`).

**Evaluation.** The single-scattering part of the pit BRDF is ρ times a purely geometric factor
G(θi, θo, Δφ; Ψ) and the interreflection part is a closed form in ρ (MATH.md §2), so the BSDF is
``coverage · (ρ G + ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))) + (1 − coverage) ρ/π``. With ``"table"``
G comes from a 3-D table filled once per aperture by the Rust core (exact) and interpolated by
tricubic B-splines (Dr.Jit ``Texture3f.eval_cubic`` on prefiltered coefficients) inside the
renderer's kernels, so JIT variants trace the BSDF into their symbolic loops with no callback
and ``register()`` changes no Dr.Jit flag. ρ and the
coverage enter exactly and are differentiable (albedo textures, constant albedo and coverage are
parameters of ``mi.traverse``). Table coordinates (evenly spaced nodes t, maps ``_*_of_node``):
θmax = (π/2)(1 − t²), ``θmin / θmax`` dense towards 0 and 1 (θmax, θmin the larger and smaller of
θi, θo: reciprocity folds the table, and the ridge θi = θo of retro-reflection lies on its edge)
and Δφ (denser at 0° and 180°); the first two warped so that nodes are dense across the kink of G
where the two shadow caps touch, near θi + θo = 180° − Ψ (:func:`_kink_warp`); the table holds
``G cos θmax``, finite up to the horizon. Accuracy against the Rust core:
see ``table_accuracy`` and the README.

**Glossy walls** (s > 0): ``coverage · ((1 − s) ρ G + s f_lobe + f_multiple) + (1 − coverage) ·
((1 − s) ρ/π + s f_GGX)`` with the lobe's exact single scattering ``f_lobe`` from a second table
(:func:`lobe_table`), the interreflection ``f_multiple`` of the Rust core's patterned closure
(the core's default, the two-lobe closure, adds its exact word L→L→e, ~8 ms per evaluation,
and its exact three-bounce words with a body bounce: too slow for a render; README, "Glossy pits"): the hybrid closure (lobe factors from :func:`lobe_albedos`) plus ``(1 − s) ρ s C``, C the
one-body-bounce correction from a third table (:func:`correction_table`, the same grid; one cubic
lookup serves both), and Mitsuba's ``roughconductor`` for the flat part. The lobe's cubic spline
is confined to bounds from the neighbouring nodes (:func:`lobe_bounds`), so that it does not ring
across the sharp edges of a narrow lobe and is never negative; the glossy grid's shape follows α
(:func:`glossy_shape`), its θmax nodes are dense about 90° − Ψ/2 and its Δφ nodes about the rim
crossing θh = Ψ of each (θi, θo) (:func:`_rim_unwarp`). Sampling:
the lobe with probability s (Mitsuba's GGX sampler), the matte physical pit sampler otherwise;
``pdf`` is that mixture's density.

``"exact"`` calls the Rust core on numpy views of evaluated arrays (float64, exact): it needs
Dr.Jit's wavefront mode in JIT variants (switch ``dr.JitFlag.SymbolicLoops``, ``SymbolicCalls``,
``SymbolicConditionals`` off yourself, or call ``register(wavefront=True)``, which does) and does
not propagate gradients.

**Sampling.** ``"physical"`` follows light into the pit, conditioned on escape and without a
bounce loop (orifice entry, first wall hit, then the single-scattering exit towards a uniform point
of the sphere above the orifice or the cosine-distributed multiple-scattering exit, see
``_sample_pit``) and ``pdf`` returns
``f cos θo / a`` with ``a`` the closed-form directional albedo (MATH.md §4), so every sample's
weight is ``a`` for a grey albedo; with a coloured albedo one density (that of the channel mean)
serves all channels. ``"cosine"`` draws cosine-weighted directions (``pdf`` = cos θ / π, weight
π · BRDF); ``"exact"`` evaluation always samples that way.
"""

from __future__ import annotations

import math
import os
import random
import re
import struct
import tempfile
import warnings
from typing import Any, Dict, List, Tuple

import numpy as np

from . import _pitted

__all__ = ["register", "PLUGIN_NAME", "geometric_table", "lobe_table", "correction_table",
           "glossy_shape", "lobe_bounds", "lobe_albedos", "table_accuracy", "cavity_mesh", "cavity_shapes", "cavity_brdf", "wall_bsdf"]

PLUGIN_NAME = "pitted"

#: Table resolution: nodes in θmax, θmin/θmax and Δφ (the maps ``_*_of_node`` below).
TABLE_SHAPE = (257, 193, 65)

_classes: Dict[str, Any] = {}
_tables: Dict[Tuple[float, Tuple[int, int, int], str], np.ndarray] = {}


def register(wavefront: bool = False) -> None:
    """Registers the BSDF plugin ``"pitted"`` for the current Mitsuba variant (call
    ``mi.set_variant`` first; call again after switching variants). Dr.Jit's flags are left as
    they are unless ``wavefront=True``, which switches symbolic loops, calls and conditionals off
    for JIT variants (only ``"evaluation": "exact"`` needs that)."""
    import drjit as dr
    import mitsuba as mi

    variant = mi.variant()
    if variant is None:
        raise RuntimeError("set a Mitsuba variant first (mitsuba.set_variant)")
    if _is_jit(variant) and wavefront:
        for flag in ("SymbolicLoops", "SymbolicCalls", "SymbolicConditionals"):
            if hasattr(dr.JitFlag, flag):
                dr.set_flag(getattr(dr.JitFlag, flag), False)
    cls = _classes.get(variant)
    if cls is None:
        cls = _make_class(mi, dr)
        _classes[variant] = cls
    mi.register_bsdf(PLUGIN_NAME, lambda props: cls(props))


def _is_jit(variant: str) -> bool:
    return not variant.startswith("scalar")


# Table coordinates: each axis has evenly spaced nodes t ∈ [0, 1] and a map from t to the
# geometry (numpy, for filling) with its inverse (Dr.Jit, for the lookup).


def _cos_of_node(t: np.ndarray) -> np.ndarray:
    """cos θmax at node coordinate t: θmax = (π/2)(1 − t²) (nodes dense towards the horizon,
    where cos θmax ≈ (π/2) t², and evenly spaced in θ towards the normal)."""
    return np.sin(0.5 * math.pi * t * t)


def _node_of_theta(dr: Any, theta: Any) -> Any:
    return dr.sqrt(dr.maximum(1.0 - theta * (2.0 / math.pi), 0.0))


def _ratio_of_node(t: np.ndarray) -> np.ndarray:
    """θmin/θmax at node coordinate t: ``2t²`` for t ≤ ½, ``1 − 2(1 − t)²`` above (dense towards
    θmin = 0 and towards the ridge θmin = θmax of retro-reflection; one square root to invert)."""
    return np.where(t <= 0.5, 2.0 * t * t, 1.0 - 2.0 * (1.0 - t) ** 2)


def _node_of_ratio(dr: Any, y: Any) -> Any:
    y = dr.clip(y, 0.0, 1.0)
    low = y <= 0.5
    return dr.select(low, 0.0, 1.0) + dr.sqrt(0.5 * dr.select(low, y, 1.0 - y)) \
        * dr.select(low, 1.0, -1.0)


#: The kink warp of the ratio axis (matte table): strength A and half-width w (in θmin/θmax) of
#: the band of dense nodes around the kink line, see :func:`_kink_warp`.
KINK_STRENGTH = 2.5
KINK_WIDTH = 0.04


def _kink_ratio(xp: Any, theta_max: Any, kink: float) -> Any:
    """θmin/θmax on the kink line θi + θo = ``kink`` (= π − Ψ) at this θmax, clipped to [−1, 2]
    (the warp is flat outside the table there)."""
    return xp.clip((kink - theta_max) / xp.maximum(theta_max, 1e-6), -1.0, 2.0)


def _kink_warp(xp: Any, y: Any, y_kink: Any) -> Any:
    """The warped coordinate z ∈ [0, 1] of y ∈ [0, 1] (the ratio θmin/θmax; also r of the θmax
    axis, :func:`_ridge_kink`): ``φ(y) = y + A w tanh((y − y_k)/w)``
    normalised by its values at 0 and 1, so that the nodes, even in z, are about (1 + A)/(1 + 2Aw)
    times denser across the line y = y_k. Why: G is not smooth there. Its second derivative
    diverges like η^(−1/2), where η = 2Ψ − γ and γ is the angle between the centres of the two
    shadow caps (cos γ = u_i·u_e, u = the mirror of the normal about the direction, MATH.md §2).
    The caps touch at γ = 2Ψ; where the touching point lies in K (cos²θi + cos²θo ≤ sin²Ψ), the
    shadows then overlap in a lens K∩S_i∩S_e of area ∝ η^(3/2), which Ω gains back (MATH.md §3). Near forward scattering this locus is close to
    θi + θo = π − Ψ, exactly that line at Δφ = π. For Ψ = 90° it is the line (θi + θo = 90°,
    Δφ = π), where three great circles meet and G has a conical kink. A cubic spline's error
    there falls only like the node spacing, so the nodes are made dense across the kink.
    ``xp`` is numpy or drjit."""
    a, w = KINK_STRENGTH, KINK_WIDTH

    def sigmoid(x: Any) -> Any:  # x / √(1 + x²): smooth, cheaper than tanh in the lookup
        return x / xp.sqrt(1.0 + x * x)

    lo = a * w * sigmoid(-y_kink * (1.0 / w))
    hi = 1.0 + a * w * sigmoid((1.0 - y_kink) * (1.0 / w))
    return (y + a * w * sigmoid((y - y_kink) * (1.0 / w)) - lo) / (hi - lo)


def _kink(aperture: float) -> float:
    """The kink line's θi + θo = π − Ψ (radians) of ``aperture`` degrees."""
    return math.pi - math.radians(aperture)


def _ridge_kink(aperture: float) -> float:
    """``r = √(1 − 2θ/π)`` (the θmax axis's unwarped node coordinate) at θ = (π − Ψ)/2, where the
    kink line θi + θo = π − Ψ crosses the ridge θi = θo: the θmax axis is dense about it (with
    Ψ = 90° both shadow circles coincide there, at Δφ = 180°, with the cone of :func:`_kink_warp`)."""
    return math.sqrt(1.0 - _kink(aperture) / math.pi)


def _rim(aperture: float) -> Any:
    """cos²Ψ for the glossy tables' rim warp (:func:`_rim_unwarp`), None at Ψ = 90°."""
    return None if aperture >= 90.0 else math.cos(math.radians(aperture)) ** 2


def _unwarp(z: np.ndarray, y_kink: np.ndarray) -> np.ndarray:
    """The inverse of :func:`_kink_warp` (numpy, float64): bisection, 60 halvings (to rounding)."""
    lo = np.zeros(np.broadcast(z, y_kink).shape)
    hi = np.ones_like(lo)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = _kink_warp(np, mid, y_kink) < z
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


#: Node density of the matte table's Δφ axis at Δφ = 0 and 180° is ``1 + 2 DPHI_ENDS``, and
#: ``1 − DPHI_ENDS`` at 90° (:func:`_node_of_dphi_matte`).
DPHI_ENDS = 0.5

#: The same for the glossy tables (:func:`lobe_table`, :func:`correction_table`) at roughness α ≥
#: :data:`GLOSSY_FINE_ALPHA`: twice the mean node density at Δφ = 0° and 180°, half of it at 90°.
GLOSSY_DPHI_ENDS = 0.5

#: ... and below it (the refined grids of :func:`glossy_shape`): 2.6 times the mean density at the
#: ends, 0.2 times at 90°. A sharp lobe's single scattering has its narrow peaks and edges near
#: Δφ = 180° (the mirror direction; forward grazing, where the half vector crosses the rim of the
#: pit's normals, MATH.md §8). Measured (``bench/glossy_table_accuracy.py --sweep``, Ψ = 30°): at
#: α = 0.02 and 0.05 this warp has 2–3 times smaller maxima at grazing than 0.5 and 10 times
#: larger errors at random geometries (still ≤ 3e-3); at α ≥ 0.1 it made the random ones 10–30
#: times worse for little gain.
GLOSSY_DPHI_ENDS_FINE = 0.8


def glossy_dphi_ends(roughness: float) -> float:
    """The glossy tables' Δφ warp (:func:`_node_of_dphi_matte`) at roughness α."""
    return GLOSSY_DPHI_ENDS if roughness >= GLOSSY_FINE_ALPHA else GLOSSY_DPHI_ENDS_FINE


def _node_of_dphi_matte(xp: Any, d: Any, ends: float = DPHI_ENDS) -> Any:
    """The Δφ node coordinate ``t = (1 − e) u + (e/2) ((2u − 1)³ + 1)``, u = Δφ/π, e = ``ends``
    (the matte table's :data:`DPHI_ENDS`, the glossy tables' :data:`GLOSSY_DPHI_ENDS`): denser at
    Δφ = 180°, where the conical kink of Ψ = 90°, the grazing forward peak of shallow pits and the
    mirror direction lie, and at the backscatter ridge Δφ = 0 (a cubic: cheap in the lookup,
    inverted by bisection for filling). ``xp`` is numpy or drjit."""
    u = d * (1.0 / math.pi)
    v = 2.0 * u - 1.0
    return (1.0 - ends) * u + (0.5 * ends) * (v * v * v + 1.0)


def _dphi_of_node_matte(t: np.ndarray, ends: float = DPHI_ENDS) -> np.ndarray:
    """The inverse of :func:`_node_of_dphi_matte` (numpy, float64, bisection to rounding)."""
    lo, hi = np.zeros_like(t), np.full_like(t, math.pi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = _node_of_dphi_matte(np, mid, ends) < t
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def _dphi_of_node(t: np.ndarray, ends: float) -> np.ndarray:
    """Δφ (radians) at node coordinate t of the glossy tables (warp ``ends``,
    :func:`glossy_dphi_ends`)."""
    return _dphi_of_node_matte(t, ends)


def _node_of_dphi(xp: Any, d: Any, ends: float) -> Any:
    """The glossy tables' Δφ node coordinate of Δφ (radians); ``xp`` is numpy or drjit."""
    return _node_of_dphi_matte(xp, d, ends)


#: Bumped whenever the content of a table changes (coordinates, the core's values), so that stale
#: files in the disk cache are never read. 6: the glossy tables' Δφ axis is warped
#: (:func:`glossy_dphi_ends`) and their shape follows the roughness (:func:`glossy_shape`). 7: the
#: core's one-body-bounce words are at least 0 (the glossy tables' values moved by ≤ 2.5e-3). 8: the
#: core's landing ramp is in units of the pit's depth and τ̄ a landed fraction (shallow pits).
TABLE_VERSION = 8


def _cache_dir() -> str | None:
    """Where filled tables are kept between processes: ``$PITTED_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/pitted`` or ``~/.cache/pitted``; ``PITTED_CACHE_DIR=""`` switches it off."""
    env = os.environ.get("PITTED_CACHE_DIR")
    if env is not None:
        return env or None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "pitted")


#: The disk cache's default size limit, MB (``$PITTED_CACHE_MAX_MB`` overrides it): a matte table is
#: 26 MB, a glossy lobe table and its one-body-bounce correction table 0.84 MB each at roughness
#: α ≥ 0.1 (6.5 MB at α = 0.05, 21.7 MB at α ≤ 0.033: :func:`glossy_shape`), so this keeps ~40
#: apertures.
CACHE_MAX_MB = 1024.0


def _cache_limit_bytes() -> float:
    """The size limit of the disk cache in bytes, from ``$PITTED_CACHE_MAX_MB`` (a number ≥ 0) or
    :data:`CACHE_MAX_MB`."""
    text = os.environ.get("PITTED_CACHE_MAX_MB")
    if text is None or text == "":
        return CACHE_MAX_MB * 1e6
    try:
        mb = float(text)
    except ValueError:
        mb = math.nan
    if not (math.isfinite(mb) and mb >= 0.0):
        raise ValueError(f"PITTED_CACHE_MAX_MB must be a number of megabytes >= 0, got {text!r}")
    return mb * 1e6


#: The cache's file names: ``<table name>-v<version>.npy``.
_CACHE_FILE = re.compile(r"-v(\d+)\.npy$")


def _prune_cache(folder: str, keep: str) -> None:
    """Removes tables of another :data:`TABLE_VERSION` (never read again), then the least recently
    used tables until the cache fits its limit (:func:`_cache_limit_bytes`); ``keep`` (the file
    just written) stays. Only this cache's own ``*-v<N>.npy`` files are touched; files that vanish
    meanwhile (another process pruning) are skipped."""
    entries = []
    for entry in os.scandir(folder):
        match = _CACHE_FILE.search(entry.name)
        if match is None or not entry.is_file(follow_symlinks=False):
            continue
        try:
            if int(match.group(1)) != TABLE_VERSION:
                os.remove(entry.path)
                continue
            if entry.path != keep:
                stat = entry.stat(follow_symlinks=False)
                entries.append((stat.st_mtime, stat.st_size, entry.path))
        except OSError:
            continue
    limit = _cache_limit_bytes()
    try:
        total = os.path.getsize(keep) + sum(size for _, size, _ in entries)
    except OSError:
        return
    for _, size, path in sorted(entries):
        if total <= limit:
            break
        try:
            os.remove(path)
        except OSError:
            continue
        total -= size


def _disk_cached(name: str, fill: Any) -> np.ndarray:
    """``fill()`` (a float64 array) through the disk cache under ``name``: read when present (which
    marks it recently used), else computed and written atomically (a temporary file renamed into
    place; a cache that cannot be written is skipped), after which the cache is pruned to its size
    limit, least recently used first (:func:`_prune_cache`)."""
    folder = _cache_dir()
    path = None if folder is None else os.path.join(folder, f"{name}-v{TABLE_VERSION}.npy")
    if path is not None and os.path.isfile(path):
        try:
            table = np.load(path)
        except (OSError, ValueError):
            pass  # unreadable or truncated by another process: fill it again
        else:
            try:
                os.utime(path)  # the eviction order is by modification time
            except OSError:
                pass
            return table
    limit = _cache_limit_bytes()  # a malformed limit is an error before the long fill
    table = fill()
    if path is not None and limit > 0.0:
        tmp = None
        try:
            os.makedirs(folder, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=folder, suffix=".npy.tmp")
            with os.fdopen(fd, "wb") as fh:
                np.save(fh, table)
            os.replace(tmp, path)
            tmp = None
            _prune_cache(folder, path)
        except OSError:
            if tmp is not None:
                try:
                    os.remove(tmp)  # a full disk leaves no partial file behind
                except OSError:
                    pass
    return table


def geometric_table(aperture: float, shape: Tuple[int, int, int] = TABLE_SHAPE) -> np.ndarray:
    """The table of ``G cos θmax`` (float64, shape ``shape``) for pits of ``aperture`` degrees,
    G = f_single/ρ of one pit (sr⁻¹) from the Rust core. Each axis has evenly spaced nodes
    t ∈ [0, 1], ends included: axis 0 θmax = (π/2)(1 − r²) with r warped by :func:`_kink_warp`
    about :func:`_ridge_kink` (t = 0 at the horizon); axis 1 θmin/θmax warped by
    :func:`_kink_warp` about the kink line, the warped value as :func:`_ratio_of_node`; axis 2 Δφ
    as :func:`_node_of_dphi_matte`. Cached per aperture, in the process and on disk
    (:func:`_disk_cached`)."""
    # the warps' parameters name the table too: one filled with other coordinates is never read
    warps = f"{KINK_STRENGTH!r}-{KINK_WIDTH!r}-{DPHI_ENDS!r}"
    key = (float(aperture), tuple(shape), warps)
    table = _tables.get(key)
    if table is None:
        table = _disk_cached(f"matte-{float(aperture)!r}-{'x'.join(map(str, shape))}-{warps}",
                             lambda: _fill_geometric_table(aperture, shape))
        _tables[key] = table
    return table


def _fill_geometric_table(aperture: float, shape: Tuple[int, int, int]) -> np.ndarray:
    """The values of :func:`geometric_table`, computed by the Rust core."""
    nx, ny, nphi = shape
    # axis 0: nodes even in the warped r = √(1 − 2θmax/π) (:func:`_kink_warp` about the kink
    # line's crossing of the ridge θi = θo, :func:`_ridge_kink`)
    r = _unwarp(np.linspace(0.0, 1.0, nx), np.float64(_ridge_kink(aperture)))
    # axis 1: nodes even in the warped ratio z (:func:`_kink_warp` about the kink line at each
    # θmax: the lookup warps with its own θmax)
    y_kink = _kink_ratio(np, 0.5 * math.pi * (1.0 - r * r), _kink(aperture))
    ratio = _unwarp(_ratio_of_node(np.linspace(0.0, 1.0, ny))[None, :], y_kink[:, None])
    X, _, D = np.meshgrid(_cos_of_node(r), np.zeros(ny),
                          _dphi_of_node_matte(np.linspace(0.0, 1.0, nphi)), indexing="ij")
    Y = np.broadcast_to(ratio[:, :, None], X.shape)
    # The row cos θmax = 0 holds the limit of G cos θmax: 0 off the ridge, finite on it, where
    # G itself diverges (both directions at the horizon, Δφ < 180°: the core raises there);
    # cos θmax = 1e-9 gives that limit to O(1e-9).
    X = np.maximum(X, 1e-9)
    theta_max = np.arccos(X)
    theta_min = Y * theta_max
    single, _ = _pitted.brdf_parts(theta_max.ravel(), np.zeros(X.size), theta_min.ravel(),
                                   D.ravel(), aperture=math.radians(aperture), albedo=1.0,
                                   coverage=1.0, degrees=False)
    return np.asarray(single).reshape(X.shape) * X


#: The glossy tables' coarsest resolution (:func:`lobe_table`, :func:`correction_table`; unwarped
#: θ coordinates, Δφ warped by :func:`glossy_dphi_ends`), for roughness α ≥
#: :data:`GLOSSY_FINE_ALPHA`: the core's cubature costs far more per value than the matte closed
#: form. Sharper lobes get finer grids, :func:`glossy_shape`.
GLOSSY_SHAPE = (65, 49, 33)

#: Below this roughness the glossy grid is refined (:func:`glossy_shape`).
GLOSSY_FINE_ALPHA = 0.1

#: The sharpest lobe the glossy tables resolve as measured: their refinement stops at
#: :data:`GLOSSY_MAX_REFINE`, and below α = 0.01 the lobe's edges fall between the nodes (README,
#: the plugin's *Sharp lobes*: at grazing up to 32 % of the BRDF at α = 0.005, 29 % at 0.001).
GLOSSY_RESOLVED_ALPHA = 0.01


def sharp_lobe_warning(roughness: float) -> str | None:
    """The warning the plugin gives for glossy walls sharper than :data:`GLOSSY_RESOLVED_ALPHA`
    (``None`` for α ≥ it)."""
    if roughness >= GLOSSY_RESOLVED_ALPHA:
        return None
    return (f"pitted: roughness {roughness} is below {GLOSSY_RESOLVED_ALPHA}, the sharpest lobe "
            "the plugin's tables resolve: against the core they are within ~1e-2 of the BRDF "
            "away from grazing but up to ~30 % at θ > 80° (measured at α = 0.005 and 0.001); "
            "pitted.brdf(..., specular=, roughness=) evaluates the exact model")

#: The most the glossy grid is refined, per axis (at α ≤ GLOSSY_FINE_ALPHA / GLOSSY_MAX_REFINE).
GLOSSY_MAX_REFINE = 3.0


def glossy_shape(roughness: float) -> Tuple[int, int, int]:
    """The glossy tables' shape for roughness α: :data:`GLOSSY_SHAPE` for α ≥
    :data:`GLOSSY_FINE_ALPHA`, below it every axis's node spacing shrinks like α (a lobe's edges,
    where the half vector crosses the boundary of the pit's region Ω of normals, have a width ∝ α,
    MATH.md §8), by at most :data:`GLOSSY_MAX_REFINE` (so that the two tables' fill stays under
    ~80 s on 2 loaded cores and their size at 43 MB in float64, 2.7·10⁶ nodes; the renderer holds
    the spline coefficients and the limiter's bounds, as much again in float32).
    ``(65, 49, 33)`` at α ≥ 0.1, ``(129, 97, 65)`` at α = 0.05, ``(193, 145, 97)`` at
    α ≤ 0.033."""
    if not (math.isfinite(roughness) and 0.0 < roughness <= 1.0):
        raise ValueError(f"roughness must be in (0, 1], got {roughness}")
    k = min(max(GLOSSY_FINE_ALPHA / roughness, 1.0), GLOSSY_MAX_REFINE)
    return tuple(int(round((n - 1) * k)) + 1 for n in GLOSSY_SHAPE)  # type: ignore[return-value]


#: Nodes of the lobe-albedo table A(θ), evenly spaced in θ on [0°, ``GLOSSY_THETA_MAX``].
GLOSSY_ALBEDO_NODES = 181
GLOSSY_THETA_MAX = 89.9

_glossy_tables: Dict[Tuple[Any, ...], np.ndarray] = {}
_glossy_albedos: Dict[Tuple[float, float, float],
                      Tuple[np.ndarray, float, np.ndarray, float]] = {}


def _glossy_r_of_node(t: np.ndarray, aperture: float) -> np.ndarray:
    """The glossy tables' θmax axis: ``r = √(1 − 2θmax/π)`` at node coordinate t, warped by
    :func:`_kink_warp` about :func:`_ridge_kink` as the matte table's, dense across θmax =
    90° − Ψ/2. Why: there the pit's bottom (normals about the vertical) passes into the shadow of
    the rim, and near the mirror direction a sharp lobe's single scattering falls by an order of
    magnitude within a degree of θ (MATH.md §8: h leaves Ω)."""
    return _unwarp(t, np.float64(_ridge_kink(aperture)))


def _rim_u(xp: Any, cos_i: Any, sin_i: Any, cos_o: Any, sin_o: Any, cos2_psi: float) -> Any:
    """Δφ/π ∈ [0, 1] where the half vector of (θi, θo, Δφ) crosses the rim of the pit's normals,
    θh = Ψ (``cos2_psi`` = cos²Ψ > 0): from ``cos θh = (cos θi + cos θo) / |i + e|``,
    ``cos Δφ = ((cos θi + cos θo)² / (2 cos²Ψ) − 1 − cos θi cos θo) / (sin θi sin θo)``, clipped to
    [0, 1] where there is no crossing (θh decreases with Δφ). ``xp`` is numpy or drjit."""
    c = cos_i + cos_o
    num = c * c * (0.5 / cos2_psi) - 1.0 - cos_i * cos_o
    den = xp.maximum(sin_i * sin_o, 1e-12)
    acos = getattr(xp, "acos", None) or xp.arccos  # drjit, numpy ≥ 2; numpy 1.x's arccos
    return acos(xp.clip(num / den, -1.0, 1.0)) * (1.0 / math.pi)


def _rim_unwarp(dphi: np.ndarray, theta_max: np.ndarray, theta_min: np.ndarray,
                aperture: float) -> np.ndarray:
    """The glossy nodes' Δφ after the rim warp (:func:`_kink_warp` about :func:`_rim_u`): the
    lookup warps u = Δφ/π about the rim crossing of its own (θi, θo), so nodes even in the warped
    coordinate are dense across it. None for Ψ = 90° (θh < 90° always)."""
    if aperture >= 90.0:
        return dphi
    c2 = math.cos(math.radians(aperture)) ** 2
    u_rim = _rim_u(np, np.cos(theta_max), np.sin(theta_max), np.cos(theta_min),
                   np.sin(theta_min), c2)
    # :func:`_unwarp` with the warp's normalisation taken out of the loop (it does not depend on
    # the unknown) and 45 halvings (3e-14, far below float32): the fill's grids have 10⁵–3·10⁶ nodes
    a, w = KINK_STRENGTH, KINK_WIDTH

    def sigmoid(x: np.ndarray) -> np.ndarray:  # as in :func:`_kink_warp`
        return x / np.sqrt(1.0 + x * x)

    low = a * w * sigmoid(-u_rim * (1.0 / w))
    high = 1.0 + a * w * sigmoid((1.0 - u_rim) * (1.0 / w))
    target = dphi / math.pi * (high - low) + low
    lo, hi = np.zeros_like(target), np.ones_like(target)
    for _ in range(45):
        mid = 0.5 * (lo + hi)
        below = mid + a * w * sigmoid((mid - u_rim) * (1.0 / w)) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return math.pi * 0.5 * (lo + hi)


def _glossy_name(kind: str, aperture: float, roughness: float, ior: float,
                 shape: Tuple[int, int, int]) -> str:
    """The disk cache's name of a glossy table (``kind`` "lobe" or "correction")."""
    return (f"{kind}-{float(aperture)!r}-{float(roughness)!r}-{float(ior)!r}-"
            f"{'x'.join(map(str, shape))}-{KINK_STRENGTH!r}-{KINK_WIDTH!r}-"
            f"{glossy_dphi_ends(roughness)!r}-rim")


def _glossy_cached(kind: str, aperture: float, roughness: float, ior: float,
                   shape: Tuple[int, int, int] | None, fill: Any) -> np.ndarray:
    """A glossy table of ``kind`` ("lobe" or "correction") from memory, the disk cache or
    ``fill(aperture, roughness, ior, shape)``; ``shape`` by default :func:`glossy_shape`."""
    shape = glossy_shape(roughness) if shape is None else tuple(shape)
    key = (kind, float(aperture), float(roughness), float(ior), shape, KINK_STRENGTH, KINK_WIDTH)
    table = _glossy_tables.get(key)
    if table is None:
        name = _glossy_name(kind, aperture, roughness, ior, shape)
        table = _disk_cached(name, lambda: fill(aperture, roughness, ior, shape))
        _glossy_tables[key] = table
    return table


def _glossy_nodes(aperture: float, roughness: float, shape: Tuple[int, int, int],
                  cos_floor: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The glossy tables' nodes ``(cos θmax, θmax, θmin, Δφ)`` (radians, arrays of ``shape``):
    the node maps of :func:`lobe_table` with cos θmax raised to at least ``cos_floor``."""
    nx, ny, nphi = shape
    X, Y, D = np.meshgrid(_cos_of_node(_glossy_r_of_node(np.linspace(0.0, 1.0, nx), aperture)),
                          _ratio_of_node(np.linspace(0.0, 1.0, ny)),
                          _dphi_of_node(np.linspace(0.0, 1.0, nphi), glossy_dphi_ends(roughness)),
                          indexing="ij")
    X = np.clip(X, cos_floor, 1.0)
    theta_max = np.arccos(X)
    theta_min = Y * theta_max
    return X, theta_max, theta_min, _rim_unwarp(D, theta_max, theta_min, aperture)


def lobe_table(aperture: float, roughness: float, ior: float,
               shape: Tuple[int, int, int] | None = None) -> np.ndarray:
    """The table of ``f_lobe cos θmax`` (float64, ≥ 0, shape ``shape``, by default
    :func:`glossy_shape` of the roughness; axis 0 θmax = (π/2)(1 − r²) with r warped as the
    matte table's, :func:`_glossy_r_of_node`; axis 1 θmin/θmax as :func:`_ratio_of_node`, not
    warped; axis 2 Δφ as :func:`_node_of_dphi` with the warp :func:`glossy_dphi_ends` of the
    roughness) for pits of ``aperture`` degrees whose walls are the GGX lobe alone (MATH.md §8 at
    s = 1: roughness α, index η), f_lobe the single scattering (sr⁻¹) from the Rust core's fixed
    Gauss–Legendre cubature (the fits' rule, about 3e-4 relative). Cached per parameters."""
    return _glossy_cached("lobe", aperture, roughness, ior, shape, _fill_lobe_table)


def _fill_lobe_table(aperture: float, roughness: float, ior: float,
                     shape: Tuple[int, int, int]) -> np.ndarray:
    """The values of :func:`lobe_table`, computed by the Rust core."""
    # the horizon row: the limit of f cos θmax
    X, theta_max, theta_min, D = _glossy_nodes(aperture, roughness, shape, 1e-6)
    f = _pitted.glossy_lobe_single(np.ascontiguousarray(theta_max.ravel()),
                                   np.ascontiguousarray(theta_min.ravel()),
                                   np.ascontiguousarray(D.ravel()),
                                   aperture=math.radians(aperture), roughness=roughness, ior=ior)
    table = np.asarray(f).reshape(X.shape) * X
    # the cubature of a nonnegative integrand with positive weights: never negative (which the
    # limiter's nonnegativity, :func:`lobe_bounds`, relies on)
    if not (np.all(np.isfinite(table)) and np.all(table >= 0.0)):
        raise ValueError(f"the glossy lobe table has non-finite or negative values (aperture "
                         f"{aperture}°, roughness {roughness}, ior {ior})")
    return table


def lobe_bounds(table: np.ndarray) -> np.ndarray:
    """The limiter's bounds of a lobe table (float64, shape ``table.shape + (2,)``): at each node
    the smallest and the largest value of the table over the 3 × 3 × 3 nodes about it (clipped at
    the table's ends). The plugin confines the cubic B-spline of the lobe to the trilinear
    interpolation of these two (:meth:`_glossy_brdf`). Why: a sharp lobe's single scattering has
    edges of width ~α where the half vector crosses the boundary of Ω (MATH.md §8), and an
    interpolating cubic spline rings across an edge the grid hardly resolves (below zero at its
    foot, above the plateau at its top). Every node of a cell's 8 corners lies in each corner's
    neighbourhood, so the bounds enclose the cell's node values (where the data are smooth the
    limiter is inactive, the spline lies within them); they are continuous (trilinear), so the
    confined value is continuous; the lower one is ≥ 0 (the table is), so the lobe is never
    negative."""
    lo = hi = np.asarray(table, dtype=np.float64)
    for axis in range(lo.ndim):
        n = lo.shape[axis]
        prev, succ = np.maximum(np.arange(n) - 1, 0), np.minimum(np.arange(n) + 1, n - 1)
        lo = np.minimum(np.minimum(lo.take(prev, axis), lo), lo.take(succ, axis))
        hi = np.maximum(np.maximum(hi.take(prev, axis), hi), hi.take(succ, axis))
    return np.stack([lo, hi], axis=-1)


def correction_table(aperture: float, roughness: float, ior: float,
                     shape: Tuple[int, int, int] | None = None) -> np.ndarray:
    """The table of the patterned closure's one-body-bounce correction per unit of ``b·s``
    (float64, sr⁻¹, shape ``shape``, by default :func:`glossy_shape` of the roughness, the
    coordinates of :func:`lobe_table`) for pits of
    ``aperture`` degrees with the GGX lobe of roughness α and index η (MATH.md §8): the exact
    one-body-bounce words L→B→e and B→L→e less what the landing closure puts in them, from the
    Rust core (``_pitted.glossy_one_body_correction``, the core's own landing table). A pit's
    interreflection in the core's patterned closure is the hybrid one plus ``b s`` times
    this, b = (1 − s)ρ: linear in ρ, so the plugin keeps ρ exact and tabulates only this factor.
    It stays finite up to the horizon (the core evaluates it at θ = 90° itself), so the table holds
    it as it is, where the lobe table holds ``f_lobe cos θmax``. Cached per parameters."""
    return _glossy_cached("correction", aperture, roughness, ior, shape, _fill_correction_table)


def _fill_correction_table(aperture: float, roughness: float, ior: float,
                           shape: Tuple[int, int, int]) -> np.ndarray:
    """The values of :func:`correction_table`, computed by the Rust core."""
    # the horizon row at θmax = 90° itself
    X, theta_max, theta_min, D = _glossy_nodes(aperture, roughness, shape, 0.0)
    c = _pitted.glossy_one_body_correction(np.ascontiguousarray(theta_max.ravel()),
                                           np.ascontiguousarray(theta_min.ravel()),
                                           np.ascontiguousarray(D.ravel()),
                                           aperture=math.radians(aperture), roughness=roughness,
                                           ior=ior)
    table = np.asarray(c).reshape(X.shape)
    if not np.all(np.isfinite(table)):
        raise ValueError(f"the one-body-bounce correction table has non-finite values (aperture "
                         f"{aperture}°, roughness {roughness}, ior {ior})")
    return table


def lobe_albedos(aperture: float, roughness: float,
                 ior: float) -> Tuple[np.ndarray, float, np.ndarray, float]:
    """``(a, ā, l, Ā)`` with ``a`` and ``l`` at the nodes
    θ_k = k · GLOSSY_THETA_MAX / (GLOSSY_ALBEDO_NODES − 1): the lobe factors of the core's hybrid
    closure (MATH.md §8, ``glossy_lobe_albedos``): the landed fractions T(θ) and τ̄ over
    sin²(Ψ/2), the lobe's reflected power ⟨A⟩_lit(θ) and its hemispherical albedo Ā. The hybrid
    closure is the base of the core's patterned closure (which the plugin evaluates), which adds the
    one-body-bounce correction of :func:`correction_table` (ρ-linear, ``b s`` times it). Cached."""
    key = (float(aperture), float(roughness), float(ior))
    out = _glossy_albedos.get(key)
    if out is None:
        theta = np.radians(np.linspace(0.0, GLOSSY_THETA_MAX, GLOSSY_ALBEDO_NODES))
        a, intermediate, lit, hemispherical = _pitted.glossy_lobe_albedos(
            theta, aperture=math.radians(aperture), roughness=roughness, ior=ior)
        out = (np.asarray(a), float(intermediate), np.asarray(lit), float(hemispherical))
        _glossy_albedos[key] = out
    return out


def _table_position(mi: Any, dr: Any, shape: Tuple[int, int, int], wi: Any, wo: Any,
                    kink: Any = None, ends: float = GLOSSY_DPHI_ENDS, ridge: Any = None,
                    rim: Any = None) -> Any:
    """The texture coordinates of (wi, wo) in :func:`geometric_table` (``kink`` = π − Ψ, the
    ratio axis warped by :func:`_kink_warp`) or in :func:`lobe_table` (``kink=None``, the Δφ
    warp ``ends`` of :func:`glossy_dphi_ends`, the θmax axis warped about ``ridge``,
    :func:`_glossy_r_of_node`, when given), and ``cos θmax``; both directions in the local frame
    with z > 0."""
    nx, ny, nphi = shape
    rho_i = dr.sqrt(dr.fma(wi.x, wi.x, wi.y * wi.y))
    rho_o = dr.sqrt(dr.fma(wo.x, wo.x, wo.y * wo.y))
    theta_i = dr.atan2(rho_i, wi.z)
    theta_o = dr.atan2(rho_o, wo.z)
    theta_max = dr.maximum(theta_i, theta_o)
    theta_min = dr.minimum(theta_i, theta_o)
    cos_max = dr.minimum(wi.z, wo.z)
    y = dr.select(theta_max > 0, theta_min / theta_max, 1.0)
    if kink is not None:
        y = _kink_warp(dr, y, _kink_ratio(dr, theta_max, kink))
    cross = wi.x * wo.y - wi.y * wo.x
    dot = wi.x * wo.x + wi.y * wo.y
    dphi = dr.select((rho_i > 0) & (rho_o > 0), dr.atan2(dr.abs(cross), dot), 0.0)
    # texel centres of Dr.Jit's linear filter sit at (k + ½)/n
    if kink is None:
        if rim is not None:  # the rim warp (:func:`_rim_unwarp`), rim = cos²Ψ
            u = dphi * (1.0 / math.pi)
            u_rim = _rim_u(dr, wi.z, rho_i, wo.z, rho_o, rim)
            dphi = math.pi * _kink_warp(dr, u, u_rim)
        t_dphi = _node_of_dphi(dr, dphi, ends)
    else:
        t_dphi = _node_of_dphi_matte(dr, dphi)
    t_theta = _node_of_theta(dr, theta_max)
    if kink is not None:
        t_theta = _kink_warp(dr, t_theta, math.sqrt(1.0 - kink / math.pi))
    elif ridge is not None:
        t_theta = _kink_warp(dr, t_theta, ridge)
    pos = mi.Point3f((t_dphi * (nphi - 1) + 0.5) / nphi,
                     (_node_of_ratio(dr, y) * (ny - 1) + 0.5) / ny,
                     (t_theta * (nx - 1) + 0.5) / nx)
    return pos, dr.maximum(cos_max, 1e-7)


def _lookup(mi: Any, dr: Any, texture: Any, shape: Tuple[int, int, int], wi: Any, wo: Any,
            cubic: bool = True, kink: Any = None) -> Any:
    """G(wi, wo) from :func:`geometric_table` (Dr.Jit, any variant): tricubic B-spline
    interpolation (``texture`` holds the coefficients, :func:`bspline_coefficients`) or, with
    ``cubic=False``, trilinear (``texture`` holds the table)."""
    pos, cos_max = _table_position(mi, dr, shape, wi, wo, kink)
    value = texture.eval_cubic(pos)[0] if cubic else texture.eval(pos)[0]
    return value / cos_max


def bspline_coefficients(table: np.ndarray) -> np.ndarray:
    """Coefficients of the cubic B-spline that interpolates ``table`` at its nodes, with the
    clamped ends of Dr.Jit's ``Texture.eval_cubic`` (``WrapMode.Clamp``): along each axis the
    samples are ``(c[k−1] + 4 c[k] + c[k+1]) / 6`` with ``c[−1] = c[0]``, ``c[n] = c[n−1]``,
    solved exactly (float64)."""
    out = np.asarray(table, dtype=np.float64)
    for axis in range(out.ndim):
        n = out.shape[axis]
        m = np.zeros((n, n))
        k = np.arange(n)
        m[k, k] = 4.0 / 6.0
        np.add.at(m, (k, np.maximum(k - 1, 0)), 1.0 / 6.0)
        np.add.at(m, (k, np.minimum(k + 1, n - 1)), 1.0 / 6.0)
        inv = np.linalg.inv(m)
        out = np.moveaxis(np.tensordot(inv, np.moveaxis(out, axis, 0), axes=(1, 0)), 0, axis)
    return out


#: Aperture step (degrees) of the tables a differentiable aperture interpolates between.
APERTURE_STEP = 2.0


def _make_class(mi: Any, dr: Any) -> type:
    """The BSDF class for the current variant (its base class is that variant's ``mi.BSDF``)."""
    jit = _is_jit(mi.variant())

    def to_numpy_vectors(v: Any) -> np.ndarray:
        """A Mitsuba 3-vector (scalar or JIT array) as float64 numpy of shape (N, 3)."""
        if jit:
            dr.eval(v)
            if dr.flag(dr.JitFlag.SymbolicScope):
                raise RuntimeError(
                    "the pitted BSDF with \"evaluation\": \"exact\" needs Dr.Jit's wavefront "
                    "mode in JIT variants: call pitted.mitsuba.register(wavefront=True) or switch "
                    "dr.JitFlag.SymbolicLoops/SymbolicCalls/SymbolicConditionals off"
                )
            return np.stack([np.asarray(c.numpy(), dtype=np.float64) for c in (v.x, v.y, v.z)], axis=-1)
        return np.array([[v[0], v[1], v[2]]], dtype=np.float64)

    def spectrum_to_numpy(s: Any, n: int) -> np.ndarray:
        """A spectrum (scalar/JIT, 1 or more channels) as numpy of shape (N, channels)."""
        if jit:
            dr.eval(s)
            if dr.is_array_v(s) and dr.depth_v(s) > 1:
                cols = [np.asarray(s[k].numpy(), dtype=np.float64) for k in range(len(s))]
            else:
                cols = [np.asarray(s.numpy(), dtype=np.float64)]
            cols = [np.broadcast_to(c, (n,)) for c in cols]
            return np.stack(cols, axis=-1)
        if dr.is_array_v(s):
            return np.array([[float(s[k]) for k in range(len(s))]], dtype=np.float64)
        return np.array([[float(s)]], dtype=np.float64)

    def numpy_to_spectrum(a: np.ndarray) -> Any:
        """numpy (N, channels) back to ``mi.Spectrum``."""
        channels = a.shape[-1]
        if jit:
            cols = [mi.Float(np.ascontiguousarray(a[:, k], dtype=np.float32)) for k in range(channels)]
        else:
            cols = [float(a[0, k]) for k in range(channels)]
        if mi.is_monochromatic or channels == 1:
            return mi.Spectrum(cols[0])
        return mi.Spectrum(*cols)

    textures: Dict[Tuple[float, Tuple[int, int, int]], Any] = {}

    def negate(x: Any) -> Any:
        """Logical not of a mask (a JIT Bool array or a Python bool)."""
        return ~x if jit else not x

    def bits(x: Any) -> Any:
        """The bits of a float32 as an unsigned integer (seeds the sampler's random stream)."""
        if jit:
            return dr.reinterpret_array(mi.UInt32, mi.Float(x))
        return struct.unpack("<I", struct.pack("<f", float(x)))[0]

    def texture_for(aperture: float, cubic: bool = True) -> Any:
        key = (aperture, TABLE_SHAPE, cubic)
        tex = textures.get(key)
        if tex is None:
            table = geometric_table(aperture)
            table = (bspline_coefficients(table) if cubic else table).astype(np.float32)
            tex = mi.Texture3f(mi.TensorXf(table[..., None]), use_accel=False,
                               filter_mode=dr.FilterMode.Linear, wrap_mode=dr.WrapMode.Clamp)
            textures[key] = tex
        return tex

    def lobe_texture_for(aperture: float, roughness: float, ior: float) -> Tuple[Any, Any]:
        """The glossy grid's two textures (shape :func:`glossy_shape`): the cubic B-spline
        coefficients of two channels, one cubic lookup for both, ``f_lobe cos θmax``
        (:func:`lobe_table`) and the one-body-bounce correction (:func:`correction_table`); and the
        limiter's bounds of the lobe (:func:`lobe_bounds`, two channels, trilinear lookup)."""
        key = ("lobe", aperture, roughness, ior, glossy_shape(roughness))
        tex = textures.get(key)
        if tex is None:
            lobe = lobe_table(aperture, roughness, ior)
            table = np.stack([bspline_coefficients(lobe),
                              bspline_coefficients(correction_table(aperture, roughness, ior))],
                             axis=-1).astype(np.float32)
            tex = (mi.Texture3f(mi.TensorXf(table), use_accel=False,
                                filter_mode=dr.FilterMode.Linear, wrap_mode=dr.WrapMode.Clamp),
                   mi.Texture3f(mi.TensorXf(lobe_bounds(lobe).astype(np.float32)),
                                use_accel=False, filter_mode=dr.FilterMode.Linear,
                                wrap_mode=dr.WrapMode.Clamp))
            textures[key] = tex
        return tex

    def lobe_albedo_texture_for(aperture: float, roughness: float, ior: float) -> Any:
        key = ("albedo", aperture, roughness, ior)
        tex = textures.get(key)
        if tex is None:
            a, intermediate, lit, hemispherical = lobe_albedos(aperture, roughness, ior)
            # two channels: the landed fraction a(θ) and the reflected power l(θ)
            data = np.stack([a, lit], axis=1).astype(np.float32)
            tex = (mi.Texture1f(mi.TensorXf(data), use_accel=False,
                                filter_mode=dr.FilterMode.Linear, wrap_mode=dr.WrapMode.Clamp),
                   intermediate, hemispherical)
            textures[key] = tex
        return tex

    class PittedBSDF(mi.BSDF):  # type: ignore[misc]
        """A thoroughly pitted surface (exact BRDF, Koenderink et al. 1999)."""

        def __init__(self, props: Any) -> None:
            mi.BSDF.__init__(self, props)
            aperture = float(props.get("aperture", 90.0))
            coverage = float(props.get("coverage", 1.0))
            evaluation = str(props.get("evaluation", "table"))
            if evaluation not in ("table", "exact"):
                raise ValueError(f"evaluation must be \"table\" or \"exact\", got {evaluation!r}")
            self.evaluation = evaluation
            sampling = str(props.get("sampling", "physical" if evaluation == "table" else "cosine"))
            if sampling not in ("physical", "cosine"):
                raise ValueError(f"sampling must be \"physical\" or \"cosine\", got {sampling!r}")
            if sampling == "physical" and evaluation != "table":
                raise ValueError("sampling \"physical\" needs evaluation \"table\"")
            self.sampling = sampling
            self.albedo_value = None  # a float when constant
            self.albedo = None  # a texture otherwise
            has = (lambda k: k in props) if hasattr(type(props), "__contains__") \
                else props.has_property
            if has("albedo"):
                raw = props.get("albedo")
                if isinstance(raw, (int, float)):
                    self.albedo_value = float(raw)
                else:
                    self.albedo = props.get_texture("albedo")
            else:
                self.albedo_value = 0.8
            # validate with the library's messages (raises ValueError)
            _pitted.brdf(0.0, 0.0, 0.0, 0.0, aperture=aperture, coverage=coverage,
                         albedo=0.5 if self.albedo_value is None else self.albedo_value)
            self.coverage_value = coverage
            # differentiable copies (mi.traverse): constant albedo and coverage
            self.rho = mi.Float(0.5 if self.albedo_value is None else self.albedo_value)
            self.coverage = mi.Float(coverage)
            self.differentiable_aperture = bool(props.get("differentiable_aperture", False))
            if self.differentiable_aperture and evaluation != "table":
                raise ValueError("differentiable_aperture needs evaluation \"table\"")
            interpolation = str(props.get("interpolation", "cubic"))
            if interpolation not in ("cubic", "linear"):
                raise ValueError(f"interpolation must be \"cubic\" or \"linear\", got {interpolation!r}")
            self.cubic = interpolation == "cubic"
            self.psi = mi.Float(aperture)  # degrees; a parameter when differentiable
            self.texture = texture_for(aperture, self.cubic) if evaluation == "table" else None
            self._set_aperture(aperture)
            self._init_wall(props, aperture, coverage)
            flags = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
            self.m_components = [flags]
            if self.glossy:
                self.m_components.append(mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide)
                flags = flags | mi.BSDFFlags.GlossyReflection
            self.m_flags = flags

        def _init_wall(self, props: Any, aperture: float, coverage: float) -> None:
            """The glossy wall of MATH.md §8 (``specular`` s, ``roughness`` α, ``ior`` η): with
            s = 0 (the default) nothing is set up and the matte path is untouched."""
            specular = float(props.get("specular", 0.0))
            roughness = float(props.get("roughness", 0.1))
            ior = float(props.get("ior", 1.5))
            # the library's messages for s ∈ [0, 1], α ∈ [0, 1], η ∈ (1, 3] (raises ValueError);
            # off retro-reflection, where a mirror wall (α = 0) focuses and the value diverges
            _pitted.glossy_brdf(0.1, 0.0, 0.2, 1.0, aperture=math.radians(aperture), albedo=0.5,
                                coverage=coverage, specular=specular, roughness=roughness,
                                ior=ior)
            self.glossy = specular > 0.0
            self.specular_value, self.roughness, self.ior = specular, roughness, ior
            self.specular = mi.Float(specular)
            if not self.glossy:
                return
            if roughness <= 0.0:
                raise ValueError("roughness must be in (0, 1] for glossy walls in Mitsuba "
                                 "(α = 0, the mirror, has no microfacet lobe to sample)")
            message = sharp_lobe_warning(roughness)
            if message is not None:
                warnings.warn(message, UserWarning, stacklevel=3)
            if self.texture is None:
                raise ValueError("specular > 0 needs evaluation \"table\"")
            if self.differentiable_aperture:
                raise ValueError("specular > 0 cannot be combined with differentiable_aperture")
            if self.sampling == "cosine":
                raise ValueError("specular > 0 samples the pit and the lobe: use sampling "
                                 "\"physical\"")
            self.glossy_shape = glossy_shape(roughness)
            self.glossy_dphi_ends = glossy_dphi_ends(roughness)
            self.lobe_texture, self.lobe_bounds = lobe_texture_for(aperture, roughness, ior)
            self.lobe_albedo, self.lobe_intermediate, self.lobe_hemispherical = \
                lobe_albedo_texture_for(aperture, roughness, ior)
            # the flat wall's lobe (and the lobe sampler): Mitsuba's own roughconductor, k = 0
            self.flat_lobe = mi.load_dict({"type": "roughconductor", "distribution": "ggx",
                                           "alpha": roughness, "eta": ior, "k": 0.0})

        # -- the aperture ---------------------------------------------------------------------
        def _set_aperture(self, aperture: float) -> None:
            """Trigonometric constants of the aperture (degrees); with a differentiable aperture,
            the three tables at the nearest nodes of ``APERTURE_STEP`` for quadratic
            interpolation in Ψ."""
            if not 0.0 < aperture <= 90.0:
                raise ValueError(f"aperture must be in (0°, 90°], got {aperture}°")
            self.aperture = aperture
            psi = math.radians(aperture)
            self.sin_psi = math.sin(psi)
            self.cos_psi = 0.0 if aperture == 90.0 else math.cos(psi)
            if self.differentiable_aperture:
                step = APERTURE_STEP
                centre = min(max(round(aperture / step) * step, 2 * step), 90.0 - step)
                self.nodes = (centre - step, centre, centre + step)
                self.node_textures = [texture_for(a, self.cubic) for a in self.nodes]
            self._sin2 = math.sin(psi) ** 2
            self._half_sin2 = math.sin(0.5 * psi) ** 2

        # sin²Ψ and sin²(Ψ/2): Dr.Jit expressions of the aperture parameter when it is
        # differentiable (built at each use, so that every AD pass sees them)
        @property
        def sin2(self) -> Any:
            if self.differentiable_aperture:
                return dr.square(dr.sin(self.psi * (math.pi / 180.0)))
            return self._sin2

        @property
        def half_sin2(self) -> Any:
            if self.differentiable_aperture:
                return dr.square(dr.sin(self.psi * (math.pi / 360.0)))
            return self._half_sin2

        def _g(self, wi: Any, wo: Any) -> Any:
            """The pit's geometric factor G = f_single / ρ (sr⁻¹)."""
            if not self.differentiable_aperture:
                return _lookup(mi, dr, self.texture, TABLE_SHAPE, wi, wo, self.cubic,
                               _kink(self.aperture))
            # each node's table has its own kink warp: one position per node
            lo, mid, hi = (_lookup(mi, dr, t, TABLE_SHAPE, wi, wo, self.cubic, _kink(a))
                           for t, a in zip(self.node_textures, self.nodes))
            # Lagrange quadratic through the three nodes, in t = (Ψ − Ψ_mid) / step
            t = (self.psi - self.nodes[1]) * (1.0 / APERTURE_STEP)
            return 0.5 * t * (t - 1.0) * lo + (1.0 - t) * (1.0 + t) * mid + 0.5 * t * (t + 1.0) * hi

        # -- the BRDF -------------------------------------------------------------------------
        def _albedo(self, si: Any, active: Any) -> Any:
            if self.albedo is None:
                return mi.Spectrum(self.rho)
            return dr.clip(self.albedo.eval(si, active), 0.0, 1.0)

        def _brdf_table(self, si: Any, wo: Any, active: Any, g: Any = None) -> Any:
            """The BRDF (no cosine) from the table, in Dr.Jit: ρ and coverage exact; ``g`` the
            geometric factor when the caller has it already."""
            if g is None:
                g = self._g(si.wi, wo)
            rho = self._albedo(si, active)
            if self.glossy:
                return self._glossy_brdf(si, wo, rho, g, active)
            multiple = rho * rho * (self.sin2 / (4.0 * math.pi)) / (1.0 - rho * self.half_sin2)
            pit = rho * g + multiple
            return self.coverage * pit + (1.0 - self.coverage) * rho * (1.0 / math.pi)

        def _lobe_albedo_at(self, w: Any) -> Any:
            """``(a(θ), l(θ))`` of the lobe-albedo table at the polar angle of ``w`` (linear in
            θ): the landed fraction over sin²(Ψ/2) and the reflected power."""
            theta = dr.atan2(dr.sqrt(dr.fma(w.x, w.x, w.y * w.y)), w.z)
            t = theta * (180.0 / math.pi / GLOSSY_THETA_MAX)
            n = GLOSSY_ALBEDO_NODES
            v = self.lobe_albedo.eval(mi.Point1f((t * (n - 1) + 0.5) / n))
            return v[0], v[1]

        def _flat_lobe(self, si: Any, wo: Any, active: Any) -> Any:
            """The GGX lobe of the flat wall (no cosine), from Mitsuba's roughconductor."""
            ctx = mi.BSDFContext()
            value = self.flat_lobe.eval(ctx, si, wo, active)
            return value / dr.maximum(mi.Frame3f.cos_theta(wo), 1e-30)

        def _glossy_brdf(self, si: Any, wo: Any, rho: Any, g: Any, active: Any) -> Any:
            """The BRDF (no cosine) with glossy walls (MATH.md §8): exact single scattering
            ``(1 − s) ρ G + s f_lobe`` (two tables), the interreflection of the core's default,
            the patterned closure: the hybrid closure
            ``sin²Ψ/(4π) [(b + s a_i)(b + s a_o)/(1 − (b + s ā) h) − s² a_i a_o/(1 − s ā h)
            + s² l_i l_o/(1 − s Ā h)]`` (the landing closure for paths with a body bounce, the
            effective-albedo form for the pure-lobe chains) with b = (1 − s) ρ, h = sin²(Ψ/2),
            a = T / h, ā = τ̄ / h, l = ⟨A⟩_lit, plus ``b s C`` with C the one-body-bounce
            correction (:func:`correction_table`: the words L→B→e, B→L→e made exact), and the flat
            part ``(1 − s) ρ/π + s f_GGX``."""
            s = self.specular
            body = (1.0 - s) * rho
            pos, cos_max = _table_position(mi, dr, self.glossy_shape, si.wi, wo,
                                           ends=self.glossy_dphi_ends,
                                           ridge=_ridge_kink(self.aperture),
                                           rim=_rim(self.aperture))
            lobe_and_correction = self.lobe_texture.eval_cubic(pos)
            # the lobe's spline confined to the limiter's bounds (:func:`lobe_bounds`): no
            # ringing across the lobe's edges, never negative
            low, high = self.lobe_bounds.eval(pos)
            lobe = dr.clip(lobe_and_correction[0], low, high) / cos_max
            correction = lobe_and_correction[1]
            a_i, l_i = self._lobe_albedo_at(si.wi)
            a_o, l_o = self._lobe_albedo_at(wo)
            h = self.half_sin2
            landing = (body + s * a_i) * (body + s * a_o) \
                / (1.0 - (body + s * self.lobe_intermediate) * h)
            # the landing closure's pure-lobe term out (≥ 0 in exact arithmetic; float32 rounding)
            mixed = dr.maximum(landing - s * a_i * s * a_o / (1.0 - s * self.lobe_intermediate * h),
                               0.0)
            pure = s * l_i * s * l_o / (1.0 - s * self.lobe_hemispherical * h)
            multiple = (mixed + pure) * (self.sin2 / (4.0 * math.pi)) + body * (s * correction)
            pit = body * g + s * lobe + multiple
            flat = body * (1.0 / math.pi) + s * self._flat_lobe(si, wo, active)
            return self.coverage * pit + (1.0 - self.coverage) * flat

        def _brdf_exact(self, si: Any, wo: Any) -> Any:
            """The BRDF (no cosine) from the Rust core, as ``mi.Spectrum``."""
            wi_np = to_numpy_vectors(si.wi)
            wo_np = to_numpy_vectors(wo)
            n = max(wi_np.shape[0], wo_np.shape[0])  # Dr.Jit broadcasts width-1 arrays
            wi_np = np.broadcast_to(wi_np, (n, 3))
            wo_np = np.broadcast_to(wo_np, (n, 3))
            aperture = math.radians(self.aperture)
            coverage = self.coverage_value
            if self.albedo is None:
                f = _pitted.brdf_local(wi_np, wo_np, aperture=aperture, albedo=self.albedo_value,
                                       coverage=coverage)
                channels = 1 if mi.is_monochromatic else (4 if mi.is_spectral else 3)
                f = np.repeat(np.asarray(f).reshape(n, 1), channels, axis=1)
            else:
                rho = spectrum_to_numpy(self.albedo.eval(si, True), n)
                rho = np.clip(rho, 0.0, 1.0)
                if rho.shape[1] > 1 and np.all(rho == rho[:, :1]):
                    f = _pitted.brdf_local(wi_np, wo_np, aperture=aperture, albedo=rho[:, 0],
                                           coverage=coverage)
                    f = np.repeat(np.asarray(f).reshape(n, 1), rho.shape[1], axis=1)
                else:
                    f = _pitted.brdf_local(wi_np[:, None, :], wo_np[:, None, :], aperture=aperture,
                                           albedo=rho, coverage=coverage)
            return numpy_to_spectrum(np.asarray(f).reshape(n, -1))

        def _brdf(self, si: Any, wo: Any, active: Any) -> Any:
            if self.texture is not None:
                return self._brdf_table(si, wo, active)
            return self._brdf_exact(si, wo)

        def eval(self, ctx: Any, si: Any, wo: Any, active: Any = True) -> Any:
            cos_o = mi.Frame3f.cos_theta(wo)
            cos_i = mi.Frame3f.cos_theta(si.wi)
            ok = active & (cos_i > 0) & (cos_o > 0) & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection)
            value = self._brdf(si, wo, ok) * dr.maximum(cos_o, 0.0)
            return dr.select(ok, value, 0.0)

        # -- sampling -------------------------------------------------------------------------
        def _grey(self, si: Any, active: Any) -> Any:
            """The albedo that drives the one sampling density: the mean over channels."""
            rho = self._albedo(si, active)
            total = rho[0]
            for k in range(1, len(rho)):
                total = total + rho[k]
            return total / len(rho)

        def _albedos(self, rho: Any) -> Tuple[Any, Any]:
            """(pit directional albedo, surface directional albedo) for albedo ``rho`` (MATH.md §4)."""
            pit = rho * (1.0 - self.half_sin2) / (1.0 - rho * self.half_sin2)
            return pit, self.coverage * pit + (1.0 - self.coverage) * rho

        def _grey_brdf(self, si: Any, wo: Any, rho: Any, g: Any = None) -> Any:
            if g is None:
                g = self._g(si.wi, wo)
            multiple = rho * rho * (self.sin2 / (4.0 * math.pi)) / (1.0 - rho * self.half_sin2)
            return self.coverage * (rho * g + multiple) + (1.0 - self.coverage) * rho / math.pi

        def pdf(self, ctx: Any, si: Any, wo: Any, active: Any = True) -> Any:
            cos_o = mi.Frame3f.cos_theta(wo)
            cos_i = mi.Frame3f.cos_theta(si.wi)
            ok = active & (cos_i > 0) & (cos_o > 0) & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection)
            if self.sampling == "cosine":
                return dr.select(ok, mi.warp.square_to_cosine_hemisphere_pdf(wo), 0.0)
            return self._density(si, wo, self._g(si.wi, wo), ok, cos_o)

        def _density(self, si: Any, wo: Any, g: Any, ok: Any, cos_o: Any) -> Any:
            """The density of :meth:`sample` (solid angle) at ``wo``: the physical sampler's
            ``f_matte cos θo / a`` (a: the matte directional albedo, MATH.md §4) for matte walls;
            with glossy walls the mixture ``(1 − s) · that + s · p_GGX`` of :meth:`sample`."""
            rho = self._grey(si, ok)
            _, total = self._albedos(rho)
            matte = dr.select(total > 0, self._grey_brdf(si, wo, rho, g) * cos_o
                              / dr.maximum(total, 1e-30), 0.0)
            if not self.glossy:
                return dr.select(ok, matte, 0.0)
            s = self.specular
            lobe = self.flat_lobe.pdf(mi.BSDFContext(), si, wo, ok)
            return dr.select(ok, (1.0 - s) * matte + s * lobe, 0.0)

        def eval_pdf(self, ctx: Any, si: Any, wo: Any, active: Any = True) -> Any:
            if self.texture is None or self.sampling == "cosine":
                return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)
            # one table lookup serves the value and the density
            cos_o = mi.Frame3f.cos_theta(wo)
            cos_i = mi.Frame3f.cos_theta(si.wi)
            ok = active & (cos_i > 0) & (cos_o > 0) & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection)
            g = self._g(si.wi, wo)
            value = dr.select(ok, self._brdf_table(si, wo, ok, g) * dr.maximum(cos_o, 0.0), 0.0)
            return value, self._density(si, wo, g, ok, cos_o)

        def _sample_pit(self, wi: Any, rho: Any, sample2: Any, rng: Any) -> Tuple[Any, Any]:
            """The exit direction of light entering the pit from ``wi``, conditioned on escape
            (MATH.md §2, R = 1, centre c = (0, 0, cos Ψ)), drawn without a loop. The light
            enters at a uniform point of the orifice (``sample2``) and first hits the wall at q1
            (along −wi). Why no bounce loop is needed: from a point of a sphere, a
            cosine-distributed direction hits the sphere again at a uniformly distributed point.
            Each bounce thus escapes with probability s = cos²(Ψ/2) (the area of the sphere
            above the orifice plane), whatever the point, and the later hit points are uniform,
            independent of q1. Given escape, the path escapes at its first reflection with
            probability 1 − ρ sin²(Ψ/2) (single scattering: the direction from q1 to a uniform
            point of the sphere's part above the orifice plane). Otherwise it escapes from a
            later, uniform wall point, and that exit is cosine-distributed (f_multiple is the
            same for every direction, MATH.md §2). The exit density is f_pit(ρ) cos θo / a_pit(ρ),
            as with the bounce-by-bounce walk it replaces. Returns (direction, valid)."""
            c = mi.Vector3f(0.0, 0.0, self.cos_psi)
            d = mi.warp.square_to_uniform_disk_concentric(sample2) * self.sin_psi
            oc = mi.Vector3f(d.x, d.y, -self.cos_psi)  # entry point p = (d, 0) minus c
            b = -dr.dot(wi, oc)
            t = -b + dr.safe_sqrt(b * b - (dr.squared_norm(oc) - 1.0))
            q1 = mi.Vector3f(d.x, d.y, 0.0) - wi * t
            u = mi.Point2f(rng.next_float32(), rng.next_float32())
            multiple = rng.next_float32() < rho * self.half_sin2
            # single scattering: a uniform point of the cap above the orifice plane (its height
            # uniform in [−cos Ψ, 1] about c, Archimedes), seen from q1
            z = dr.fma(u.x, 1.0 + self.cos_psi, -self.cos_psi)
            rad = dr.safe_sqrt(dr.fma(-z, z, 1.0))
            sin_phi, cos_phi = dr.sincos(2.0 * math.pi * u.y)
            single = dr.normalize(c + mi.Vector3f(rad * cos_phi, rad * sin_phi, z) - q1)
            wo = dr.select(multiple, mi.warp.square_to_cosine_hemisphere(u), single)
            return wo, wo.z > 0.0

        def _sample_pit_scalar(self, wi: Any, rho: float, sample2: Any,
                               seed: int) -> Tuple[Any, bool]:
            """:meth:`_sample_pit` in plain Python floats for the scalar variants (the same
            construction, another random stream: Python's ``random`` seeded from the sample)."""
            rnd = random.Random(seed)
            c, r = self.cos_psi, self.sin_psi
            wx, wy, wz = float(wi[0]), float(wi[1]), float(wi[2])
            radius, phi = r * math.sqrt(float(sample2[0])), 2.0 * math.pi * float(sample2[1])
            px, py = radius * math.cos(phi), radius * math.sin(phi)
            b = -(wx * px + wy * py - wz * c)
            t = -b + math.sqrt(max(b * b - (px * px + py * py + c * c - 1.0), 0.0))
            qx, qy, qz = px - wx * t, py - wy * t, -wz * t
            u1, u2 = rnd.random(), rnd.random()
            if rnd.random() < rho * self._half_sin2:
                radius, phi = math.sqrt(u1), 2.0 * math.pi * u2
                v = (radius * math.cos(phi), radius * math.sin(phi), math.sqrt(max(1.0 - u1, 0.0)))
            else:
                z = -c + (1.0 + c) * u1
                rad, phi = math.sqrt(max(1.0 - z * z, 0.0)), 2.0 * math.pi * u2
                v = (rad * math.cos(phi) - qx, rad * math.sin(phi) - qy, c + z - qz)
            n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            if not (n > 0.0 and v[2] > 0.0):
                return mi.Vector3f(0.0, 0.0, 1.0), False
            return mi.Vector3f(v[0] / n, v[1] / n, v[2] / n), True

        def sample(self, ctx: Any, si: Any, sample1: Any, sample2: Any, active: Any = True) -> Any:
            cos_i = mi.Frame3f.cos_theta(si.wi)
            ok = active & (cos_i > 0) & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.eta = 1.0
            bs.sampled_type = mi.UInt32(+mi.BSDFFlags.DiffuseReflection)
            bs.sampled_component = mi.UInt32(0)
            if self.sampling == "cosine":
                bs.wo = mi.warp.square_to_cosine_hemisphere(sample2)
                bs.pdf = mi.warp.square_to_cosine_hemisphere_pdf(bs.wo)
                ok = ok & (bs.pdf > 0)
                # weight = f cos / pdf = π f for cosine-weighted sampling
                weight = self._brdf(si, bs.wo, ok) * math.pi
                bs.pdf = dr.select(ok, bs.pdf, 0.0)
                return bs, dr.select(ok, weight, 0.0)
            if self.glossy:
                # the lobe with probability s, the matte walls' physical sampler otherwise
                s = self.specular
                lobe_chosen = sample1 < s
                sample1 = dr.select(lobe_chosen, sample1 / dr.maximum(s, 1e-30),
                                    (sample1 - s) / dr.maximum(1.0 - s, 1e-30))
            rho = self._grey(si, ok)
            pit, total = self._albedos(rho)
            # pit or flat part in proportion to their albedos
            p_pit = dr.select(total > 0, self.coverage * pit / dr.maximum(total, 1e-30), 0.0)
            in_pit = sample1 < p_pit
            # a random stream for the bounces, seeded from the three sample numbers
            seed = (mi.UInt64(bits(sample2.x)) << 32) | mi.UInt64(bits(sample2.y))
            if jit:
                rng = mi.PCG32(dr.width(sample1), seed, mi.UInt64(bits(sample1)))
                wo_pit, escaped = self._sample_pit(si.wi, rho, sample2, rng)
            else:
                wo_pit, escaped = self._sample_pit_scalar(si.wi, float(rho), sample2,
                                                          (int(seed) << 32) | bits(sample1))
            wo_flat = mi.warp.square_to_cosine_hemisphere(sample2)
            bs.wo = dr.select(in_pit, wo_pit, wo_flat)
            ok_matte = (total > 0) & (negate(in_pit) | escaped)
            if self.glossy:
                lobe_bs, _ = self.flat_lobe.sample(mi.BSDFContext(), si, sample1, sample2, ok)
                bs.wo = dr.select(lobe_chosen, lobe_bs.wo, bs.wo)
                ok = ok & dr.select(lobe_chosen, lobe_bs.pdf > 0, ok_matte) \
                    & (mi.Frame3f.cos_theta(bs.wo) > 0)
                bs.sampled_type = dr.select(lobe_chosen, mi.UInt32(+mi.BSDFFlags.GlossyReflection),
                                            bs.sampled_type)
                bs.sampled_component = dr.select(lobe_chosen, mi.UInt32(1), mi.UInt32(0))
                cos_o = mi.Frame3f.cos_theta(bs.wo)
                g = self._g(si.wi, bs.wo)
                f = self._brdf_table(si, bs.wo, ok, g)
                bs.pdf = self._density(si, bs.wo, g, ok, cos_o)
                weight = f * (cos_o / dr.maximum(bs.pdf, 1e-30))
                return bs, dr.select(ok & (bs.pdf > 0), weight, 0.0)
            ok = ok & ok_matte & (mi.Frame3f.cos_theta(bs.wo) > 0)
            g = self._g(si.wi, bs.wo)  # one lookup for the value and the density
            f = self._brdf_table(si, bs.wo, ok, g)
            f_grey = self._grey_brdf(si, bs.wo, rho, g)
            cos_o = mi.Frame3f.cos_theta(bs.wo)
            bs.pdf = dr.select(ok, f_grey * cos_o / dr.maximum(total, 1e-30), 0.0)
            # weight f cos / pdf = a · f / f_grey: exactly a for grey albedo
            weight = f * (total / dr.maximum(f_grey, 1e-30))
            return bs, dr.select(ok & (bs.pdf > 0), weight, 0.0)

        def traverse(self, callback: Any) -> None:
            if self.albedo is not None:
                callback.put("albedo", self.albedo, mi.ParamFlags.Differentiable)
            elif self.texture is not None:
                callback.put("albedo_value", self.rho, mi.ParamFlags.Differentiable)
            if self.texture is not None:
                callback.put("coverage", self.coverage, mi.ParamFlags.Differentiable)
            if self.glossy:
                callback.put("specular", self.specular, mi.ParamFlags.Differentiable)
            if self.differentiable_aperture:
                callback.put("aperture", self.psi, mi.ParamFlags.Differentiable)

        def parameters_changed(self, keys: Any = None) -> None:
            if self.differentiable_aperture:
                value = float(dr.detach(self.psi)[0]) if jit else float(self.psi)
                self._set_aperture(min(max(value, 1e-3), 90.0))

        def to_string(self) -> str:
            albedo = self.albedo_value if self.albedo is None else str(self.albedo)
            return (f"PittedBSDF[aperture={self.aperture}°, albedo={albedo}, "
                    f"coverage={self.coverage_value}, specular={self.specular_value}, "
                    f"roughness={self.roughness}, ior={self.ior}, evaluation={self.evaluation}]")

    PittedBSDF.__name__ = "PittedBSDF"
    return PittedBSDF


def table_accuracy(aperture: float = 90.0, albedo: float = 0.8, n: int = 100_000,
                   max_theta: float = 89.0, seed: int = 0,
                   interpolation: str = "cubic") -> Dict[str, float]:
    """Relative error of the table BSDF (current Mitsuba variant, its float precision) against the
    Rust core on ``n`` random geometries (θi, θo uniform on [0°, ``max_theta``], Δφ on [0°, 180°],
    coverage 1): ``{"max", "median", "p99"}`` of |f_table − f| / f."""
    import drjit as dr
    import mitsuba as mi

    rng = np.random.default_rng(seed)
    ti = rng.uniform(0.0, max_theta, n)
    to = rng.uniform(0.0, max_theta, n)
    dphi = rng.uniform(0.0, 180.0, n)
    exact = np.asarray(_pitted.brdf(ti, 0.0 * ti, to, dphi, aperture=aperture, albedo=albedo))

    def vec(theta: np.ndarray, phi: np.ndarray) -> Any:
        t, p = np.radians(theta), np.radians(phi)
        return mi.Vector3f(*(mi.Float(np.ascontiguousarray(c, dtype=np.float32))
                             for c in (np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t))))

    cubic = interpolation == "cubic"
    table = geometric_table(aperture)
    table = (bspline_coefficients(table) if cubic else table).astype(np.float32)
    tex = mi.Texture3f(mi.TensorXf(table[..., None]), use_accel=False,
                       filter_mode=dr.FilterMode.Linear, wrap_mode=dr.WrapMode.Clamp)
    g = np.asarray(_lookup(mi, dr, tex, TABLE_SHAPE, vec(ti, 0.0 * ti), vec(to, dphi), cubic,
                           _kink(aperture)), dtype=np.float64)
    psi = math.radians(aperture)
    multiple = albedo ** 2 * math.sin(psi) ** 2 / (4 * math.pi * (1 - albedo * math.sin(psi / 2) ** 2))
    rel = np.abs(albedo * g + multiple - exact) / exact
    return {"max": float(rel.max()), "median": float(np.median(rel)),
            "p99": float(np.percentile(rel, 99))}


# ------------------------------------------------------------------------------------------------
# An explicit spherical cavity, for peer checks of the BRDF by path tracing


def cavity_mesh(aperture: float = 90.0, *, n_phi: int = 512, n_theta: int = 128,
                outer_radius: float = 4.0,
                n_outer: int = 8) -> Tuple[np.ndarray, np.ndarray, int]:
    """Triangle mesh of one spherical pit of unit sphere radius in the plane z = 0 (MATH.md §2):
    the sphere cap below z = 0 (centre ``(0, 0, cos Ψ)``, ``aperture`` Ψ in degrees) and a flat
    annulus around its orifice out to ``outer_radius``. Vertices of the cap lie on the sphere
    (``n_theta`` rings of equal polar step, ``n_phi`` vertices per ring; the rim ring is shared with
    the annulus, so the mesh is watertight). Cavity faces are wound so that their normals point
    into the cavity (towards the sphere's centre), annulus faces point up (+z).

    Returns ``(vertices (V, 3) float64, faces (F, 3) int64, n_cavity)``: the first ``n_cavity``
    faces are the cavity, the rest the annulus. The rim is a regular ``n_phi``-gon of radius
    ``sin Ψ`` with area ``n_phi/2 · sin²Ψ · sin(2π/n_phi)``."""
    psi = math.radians(aperture)
    if not (0.0 < psi <= math.pi / 2 * (1 + 1e-12)):
        raise ValueError(f"aperture must be in (0°, 90°], got {aperture}°")
    if n_phi < 3 or n_theta < 1 or n_outer < 1:
        raise ValueError("need n_phi ≥ 3, n_theta ≥ 1, n_outer ≥ 1")
    c = math.cos(psi)
    rim = math.sin(psi)
    if not outer_radius > rim:
        raise ValueError("outer_radius must exceed the orifice radius sin Ψ")
    beta = 2.0 * np.pi * np.arange(n_phi) / n_phi
    cb, sb = np.cos(beta), np.sin(beta)
    rings = []
    for k in range(1, n_theta + 1):
        polar = psi * k / n_theta
        z = 0.0 if k == n_theta else c - math.cos(polar)
        # p = c − m, m = (sin a cos β, sin a sin β, cos a) with a the polar angle of m
        s = math.sin(polar)
        rings.append(np.stack([-s * cb, -s * sb, np.full(n_phi, z)], 1))
    radii = rim * (outer_radius / rim) ** (np.arange(1, n_outer + 1) / n_outer)
    for r in radii:
        rings.append(np.stack([-r * cb, -r * sb, np.zeros(n_phi)], 1))
    vertices: np.ndarray = np.concatenate([np.array([[0.0, 0.0, c - 1.0]])] + rings)

    def ring(k: int) -> np.ndarray:
        return 1 + (k - 1) * n_phi + np.arange(n_phi)

    pieces = [np.stack([np.zeros(n_phi, dtype=np.int64), ring(1), np.roll(ring(1), -1)], 1)]
    for k in range(1, n_theta + n_outer):
        a, b = ring(k), ring(k + 1)
        an, bn = np.roll(a, -1), np.roll(b, -1)
        pieces.append(np.stack([a, b, bn], 1))
        pieces.append(np.stack([a, bn, an], 1))
    faces = np.concatenate(pieces).astype(np.int64)
    n_cavity = n_phi + 2 * n_phi * (n_theta - 1)
    p0, p1, p2 = (vertices[faces[:, j]] for j in range(3))
    normal = np.cross(p1 - p0, p2 - p0)
    centroid = (p0 + p1 + p2) / 3.0
    want = np.where((np.arange(len(faces)) < n_cavity)[:, None],
                    np.array([0.0, 0.0, c]) - centroid, np.array([0.0, 0.0, 1.0]))
    flip = np.einsum("ij,ij->i", normal, want) < 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return vertices, faces, n_cavity


def wall_bsdf(reflectance: float, specular: float = 0.0, roughness: float = 0.1,
              ior: float = 1.5) -> Dict[str, Any]:
    """The wall material of MATH.md §8 as a Mitsuba scene dictionary: ``diffuse`` of
    ``reflectance`` for s = 0, else Mitsuba's ``blendbsdf`` (weight s) of that ``diffuse`` and a
    ``roughconductor`` (GGX, α = ``roughness``, eta η = ``ior``, k = 0)."""
    diffuse = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [reflectance] * 3}}
    if specular == 0.0:
        return diffuse
    return {"type": "blendbsdf", "weight": specular, "diffuse": diffuse,
            "lobe": {"type": "roughconductor", "distribution": "ggx", "alpha": roughness,
                     "eta": ior, "k": 0.0}}


def cavity_shapes(aperture: float = 90.0, reflectance: float = 0.8, *,
                  rim_reflectance: float = 0.0, specular: float = 0.0, roughness: float = 0.1,
                  ior: float = 1.5, **mesh_args: Any) -> Dict[str, Any]:
    """The cavity of :func:`cavity_mesh` as two Mitsuba meshes (current variant), ``"cavity"``
    with the wall of :func:`wall_bsdf` (diffuse ``reflectance``; glossy for ``specular`` > 0)
    and ``"annulus"`` with a diffuse BSDF of ``rim_reflectance`` (black by default: then the
    image outside the orifice is zero), ready to be put into a ``mi.load_dict`` scene
    dictionary. Flat face normals for matte walls; with glossy walls the cavity has the sphere's
    exact normals at its vertices (shading normals: a faceted mirror-like wall would otherwise
    scatter its lobe by the facets' tilt)."""
    import mitsuba as mi

    vertices, faces, n_cavity = cavity_mesh(aperture, **mesh_args)
    centre = np.array([0.0, 0.0, math.cos(math.radians(aperture))])

    def mesh(name: str, f: np.ndarray, bsdf: Dict[str, Any], normals: bool) -> Any:
        m = mi.Mesh(name, vertex_count=len(vertices), face_count=len(f),
                    has_vertex_normals=normals, has_vertex_texcoords=False)
        params = mi.traverse(m)
        positions = params["vertex_positions"]
        indices = params["faces"]
        params["vertex_positions"] = type(positions)(vertices.astype(np.float32).ravel())
        params["faces"] = type(indices)(f.astype(np.uint32).ravel())
        if normals:
            n = centre - vertices
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            params["vertex_normals"] = type(positions)(n.astype(np.float32).ravel())
        params.update()
        m.set_bsdf(mi.load_dict(bsdf))
        return m

    return {"cavity": mesh("cavity", faces[:n_cavity],
                           wall_bsdf(reflectance, specular, roughness, ior), specular > 0.0),
            "annulus": mesh("annulus", faces[n_cavity:], wall_bsdf(rim_reflectance), False)}


def _direction(theta: float, phi: float) -> List[float]:
    t, p = math.radians(theta), math.radians(phi)
    return [math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)]


def cavity_brdf(aperture: float, albedo: float, theta_i: float, theta_o: float, dphi: float, *,
                n_phi: int = 512, n_theta: int = 128, res: int = 96, spp: int = 32,
                renders: int = 8, seed: int = 0, variant: str = "scalar_rgb",
                specular: float = 0.0, roughness: float = 0.1, ior: float = 1.5,
                max_depth: int = -1) -> Tuple[float, float]:
    """A peer estimate of the pit BRDF (sr⁻¹, angles in degrees) by Mitsuba path tracing an
    explicit cavity: :func:`cavity_shapes` (diffuse reflectance ``albedo``, black annulus), a
    directional light of unit irradiance from (θi, 0), an orthographic camera from (θo, Δφ) whose
    square film (box filter, ``res``² pixels, ``spp`` samples each) covers the orifice, the path
    integrator with unlimited depth (Russian roulette from depth 10; ``max_depth`` 2 keeps single
    scattering only). Walls glossy for ``specular`` > 0 (:func:`wall_bsdf`). The BRDF is
    ``mean over the film · film area / (rim polygon area · cos θo · cos θi)``.

    Returns ``(estimate, standard error)``. The standard error comes from ``renders`` independent
    renders (seeds ``seed``, ``seed + 1``, ...): every pixel is an independent estimate, so
    ``SE² = Σ_pixels var_renders(pixel) / (renders · pixels²)``. Sets ``variant``."""
    import mitsuba as mi

    mi.set_variant(variant)
    shapes = cavity_shapes(aperture, albedo, n_phi=n_phi, n_theta=n_theta, specular=specular,
                           roughness=roughness, ior=ior)
    i, e = _direction(theta_i, 0.0), _direction(theta_o, dphi)
    rim = math.sin(math.radians(aperture))
    half = 1.02 * rim
    up = [0, 0, 1] if theta_o > 1e-6 else [0, 1, 0]
    T = mi.ScalarTransform4f
    images = []
    for k in range(renders):
        scene = mi.load_dict({
            "type": "scene",
            "integrator": {"type": "path", "max_depth": max_depth, "rr_depth": 10},
            "sensor": {"type": "orthographic",
                       "to_world": T().look_at(origin=[4 * x for x in e], target=[0, 0, 0],
                                               up=up) @ T().scale([half, half, 1]),
                       "film": {"type": "hdrfilm", "width": res, "height": res,
                                "rfilter": {"type": "box"}},
                       "sampler": {"type": "independent", "sample_count": spp}},
            **shapes,
            "light": {"type": "directional", "direction": [-x for x in i], "irradiance": 1.0},
        })
        image = mi.render(scene, seed=seed + k)  # type: ignore[arg-type]
        images.append(np.array(image, dtype=np.float64)[..., 0])
    stack = np.stack(images)
    pixels = stack[0].size
    mean = stack.mean()
    se = math.sqrt(stack.var(axis=0, ddof=1).sum() / renders) / pixels if renders > 1 else math.nan
    area_film = (2 * half) ** 2
    area_rim = 0.5 * n_phi * rim * rim * math.sin(2 * math.pi / n_phi)
    scale = area_film / (area_rim * math.cos(math.radians(theta_o))
                         * math.cos(math.radians(theta_i)))
    return mean * scale, se * scale
