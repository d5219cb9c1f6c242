"""The numpy API: values against the Rust CLI (MATH.md's value table is checked once, by the
core's unit test in crates/pitted/src/brdf/exact.rs), broadcasting and dtypes, errors (the
CLI's messages), the GIL, the version."""

from __future__ import annotations

import csv
import importlib.metadata
import io
import math
import re
import threading
import time

import numpy as np
import pytest

import pitted
from conftest import CRATE, REPO

# The CLI and the extension are the same library compiled with different optimisation levels
# (debug CLI: opt-level 1; extension: 3): the values agree to rounding.
RTOL = 1e-12


# -- version and documentation --------------------------------------------------------------------


def test_version_matches_core_and_metadata():
    root = (REPO / "Cargo.toml").read_text()
    m = re.search(r"\[workspace\.package\][^\[]*?\bversion\s*=\s*\"([^\"]+)\"", root, re.S)
    assert m, "no [workspace.package] version in the root Cargo.toml"
    core = m.group(1)
    own = re.search(r'^version\s*=\s*"([^"]+)"', (CRATE / "Cargo.toml").read_text(), re.M).group(1)
    assert own == core, f"crates/pitted-py/Cargo.toml version {own} != core {core}: keep them equal"
    assert pitted.__version__ == core
    assert importlib.metadata.version("pitted") == core


def test_docstrings_and_signatures_come_from_rust():
    import inspect

    for f in (pitted.brdf, pitted.brdf_parts, pitted.oren_nayar, pitted.lambert, pitted.albedo,
              pitted.brdf_local):
        assert f.__doc__ and len(f.__doc__) > 80, f
        inspect.signature(f)
    sig = inspect.signature(pitted.brdf)
    assert list(sig.parameters)[:4] == ["theta_i", "phi_i", "theta_o", "phi_o"]
    assert sig.parameters["aperture"].default == 90.0
    assert sig.parameters["albedo"].default == 1.0
    assert sig.parameters["method"].default == "exact"
    assert sig.parameters["degrees"].default is True
    assert sig.parameters["aperture"].kind is inspect.Parameter.KEYWORD_ONLY


def test_stubs_and_marker_ship_and_cover_the_api():
    import pitted as pkg
    import pitted._pitted as native
    from pathlib import Path

    d = Path(pkg.__file__).parent
    assert (d / "py.typed").exists()
    package_stub = (d / "__init__.pyi").read_text()
    native_stub = (d / "_pitted.pyi").read_text()
    for name in pkg.__all__:
        assert re.search(rf"\b{re.escape(name)} as {re.escape(name)}\b", package_stub), name
    for name in dir(native):
        if not name.startswith("_"):
            # a function, a class, or a function typed by a shared signature (`brdf: ...`)
            assert re.search(rf"^((def|class) {name}\b|{name}: )", native_stub, re.M), name


# -- reference values -----------------------------------------------------------------------------

# (python kwargs, CLI arguments); the angles are the first four CLI values
CLI_CASES = [
    ((30, 0, 20, 0), dict(aperture=90, albedo=0.8)),
    ((30, 0, 20, 180), dict(aperture=90, albedo=0.8)),
    ((0, 0, 0, 0), dict(aperture=90, albedo=0.8)),  # normal incidence and view, Ψ = 90°
    ((40, 15, 40, 15), dict(aperture=70, albedo=0.6)),  # i = e
    ((90, 0, 35, 120), dict(aperture=90, albedo=0.9)),  # grazing source
    ((89.999, 10, 89.99, 190), dict(aperture=45, albedo=1.0)),  # near grazing both
    ((45, 0, 30, 90), dict(aperture=60, albedo=0.9)),
    ((50, 0, 50, 30), dict(aperture=30, albedo=1.0)),
    ((70, -20, 10, 400), dict(aperture=5, albedo=0.3, coverage=0.4)),
    ((25, 33, 65, 211), dict(aperture=88, albedo=0.0)),
    ((60, 0, 60, 180), dict(aperture=90, albedo=1.0, coverage=0.0)),
    ((12, 0, 80, 45), dict(apertures=[(30, 1), (60, 2), (90, 1)], albedo=0.7)),
    ((33, 0, 44, 100), dict(aperture_range=(20, 80), albedo=0.5, coverage=0.7)),
    ((30, 0, 20, 0), dict(aperture=90, albedo=0.8, method="closed")),
    ((50, 0, 20, 180), dict(aperture=90, albedo=0.6, method="closed")),
    ((30, 0, 50, 60), dict(aperture=50, albedo=0.8, method="montecarlo", samples=2000, seed=3)),
    ((30, 0, 50, 60), dict(aperture=50, albedo=0.8, method="pathtrace", samples=300, seed=5)),
    ((30, 0, 50, 60), dict(aperture=70, albedo=0.8, interreflection=False)),
    ((30, 0, 50, 60), dict(aperture=70, albedo=0.8, cast_shadow=False)),
    ((30, 0, 50, 60), dict(aperture=70, albedo=0.8, interposition=False)),
]


def cli_args(angles, kw):
    ti, pi, to, po = angles
    args = ["brdf", f"--theta-i={ti}", f"--phi-i={pi}", f"--theta-o={to}", f"--phi-o={po}"]
    for key, value in kw.items():
        if key == "apertures":
            args.append("--apertures=" + ",".join(f"{a}:{w}" for a, w in value))
        elif key == "aperture_range":
            args.append(f"--aperture-range={value[0]}:{value[1]}")
        elif key in ("interreflection", "cast_shadow", "interposition"):
            if not value:
                args.append("--no-" + key.replace("_", "-"))
        else:
            args.append(f"--{key.replace('_', '-')}={value}")
    return args


@pytest.mark.parametrize("angles,kw", CLI_CASES, ids=[str(i) for i in range(len(CLI_CASES))])
def test_values_equal_cli(pitted_cli, angles, kw):
    ref = pitted_cli.json(*cli_args(angles, kw))
    single, multiple = pitted.brdf_parts(*angles, **kw)
    total = pitted.brdf(*angles, **kw)
    assert total == pytest.approx(ref["brdf"], rel=RTOL, abs=1e-300)
    assert single == pytest.approx(ref["single"], rel=RTOL, abs=1e-300)
    assert multiple == pytest.approx(ref["multiple"], rel=RTOL, abs=1e-300)


def test_batch_equals_cli(pitted_cli, tmp_path):
    """300 random rows with per-row surface parameters: one broadcast call against the CLI's
    batch mode."""
    rng = np.random.default_rng(11)
    n = 300
    cols = {
        "theta_i": rng.uniform(0, 90, n), "phi_i": rng.uniform(-180, 360, n),
        "theta_o": rng.uniform(0, 90, n), "phi_o": rng.uniform(0, 720, n),
        "aperture": rng.uniform(1, 90, n), "albedo": rng.uniform(0, 1, n),
        "coverage": rng.uniform(0, 1, n),
    }
    cols["theta_o"][:20] = cols["theta_i"][:20]  # i = e
    cols["phi_o"][:20] = cols["phi_i"][:20]
    cols["aperture"][20:40] = 90.0
    cols["theta_i"][40:50] = 0.0
    path = tmp_path / "in.csv"
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for k in range(n):
            w.writerow([repr(float(cols[c][k])) for c in cols])
    r = pitted_cli.run("brdf", "--input", str(path))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    ref = {key: np.array([float(row[key]) for row in rows]) for key in ("brdf", "single", "multiple")}
    # the CLI reads the CSV text back: use the same parsed values
    p = {c: np.array([float(repr(float(v))) for v in cols[c]]) for c in cols}
    angles = (p["theta_i"], p["phi_i"], p["theta_o"], p["phi_o"])
    surface = dict(aperture=p["aperture"], albedo=p["albedo"], coverage=p["coverage"])
    single, multiple = pitted.brdf_parts(*angles, **surface)
    total = pitted.brdf(*angles, **surface)
    np.testing.assert_array_equal(total, single + multiple)
    np.testing.assert_allclose(total, ref["brdf"], rtol=RTOL, atol=1e-300)
    np.testing.assert_allclose(single, ref["single"], rtol=RTOL, atol=1e-300)
    np.testing.assert_allclose(multiple, ref["multiple"], rtol=RTOL, atol=1e-300)


@pytest.mark.parametrize("qualitative", [False, True])
def test_reference_models_equal_cli(pitted_cli, qualitative):
    method = "oren-nayar-qualitative" if qualitative else "oren-nayar"
    for angles, sigma, rho in [((30, 0, 20, 0), 20, 0.8), ((60, 10, 45, 200), 40, 1.0),
                               ((0, 0, 75, 90), 0, 0.5), ((80, 0, 80, 0), 90, 0.3)]:
        ref = pitted_cli.json(*cli_args(angles, dict(method=method, sigma=sigma, albedo=rho)))
        got = pitted.oren_nayar(*angles, albedo=rho, sigma=sigma, qualitative=qualitative)
        assert got == pytest.approx(ref["brdf"], rel=RTOL)
    ref = pitted_cli.json(*cli_args((30, 0, 20, 0), dict(method="lambert", albedo=0.8)))
    assert pitted.lambert(30, 0, 20, 0, albedo=0.8) == pytest.approx(ref["brdf"], rel=RTOL)
    assert pitted.lambert(30, 0, 20, 0, albedo=0.8) == pytest.approx(0.8 / math.pi, rel=1e-15)


def test_oren_nayar_sigma_zero_is_lambert():
    th = np.linspace(0, 89, 7)
    np.testing.assert_allclose(pitted.oren_nayar(th, 0, th[::-1], 33, albedo=0.6, sigma=0),
                               0.6 / math.pi, rtol=1e-15)


@pytest.mark.parametrize("kw", [dict(aperture=90, albedo=0.8), dict(aperture=40, albedo=1.0),
                                dict(aperture=60, albedo=0.5, coverage=0.3)])
def test_albedo_equals_cli(pitted_cli, kw):
    args = ["albedo", "--theta-i=35"] + [f"--{k}={v}" for k, v in kw.items()]
    ref = pitted_cli.json(*args)
    assert pitted.albedo(35, **kw) == pytest.approx(ref["closed_form"], rel=RTOL)
    assert pitted.albedo(35, integrate=True, **kw) == pytest.approx(ref["integrated"], rel=1e-10)


def test_albedo_closed_form_and_broadcast():
    psi = np.array([10.0, 45.0, 90.0])
    rho = np.array([[0.2], [1.0]])
    h2 = np.sin(np.radians(psi) / 2) ** 2
    expected = rho * (1 - h2) / (1 - rho * h2)
    got = pitted.albedo(aperture=psi, albedo=rho)
    assert got.shape == (2, 3)
    np.testing.assert_allclose(got, expected, rtol=1e-14)
    assert pitted.albedo(aperture=90, albedo=1.0) == pytest.approx(1.0, rel=1e-15)  # white pit
    integrated = pitted.albedo([0.0, 60.0], aperture=60, albedo=0.7, integrate=True,
                               tolerance=1e-8)
    np.testing.assert_allclose(integrated, pitted.albedo(aperture=60, albedo=0.7), rtol=1e-7)


# -- broadcasting and dtypes ----------------------------------------------------------------------


def test_scalars_give_numpy_float64():
    v = pitted.brdf(30, 0, 20, 0, albedo=0.8)
    assert isinstance(v, np.float64)
    v0 = pitted.brdf(np.array(30.0), np.float32(0), 20, np.int64(0), albedo=np.array(0.8))
    assert isinstance(v0, np.float64) and v0 == v
    s, m = pitted.brdf_parts(30, 0, 20, 0, albedo=0.8)
    assert isinstance(s, np.float64) and isinstance(m, np.float64)
    assert isinstance(pitted.albedo(), np.float64)


def test_broadcasting_like_ufuncs():
    ti = np.linspace(0, 80, 5).reshape(5, 1)
    to = np.array([0.0, 10, 45, 89])
    ap = np.array([30.0, 60.0, 90.0]).reshape(3, 1, 1)
    got = pitted.brdf(ti, 0.0, to, [0, 90, 180, 270], aperture=ap, albedo=0.7)
    assert got.shape == np.broadcast_shapes(ti.shape, to.shape, ap.shape) == (3, 5, 4)
    assert got.dtype == np.float64
    A, T, O = np.broadcast_arrays(ap, ti, to)
    P = np.broadcast_to(np.array([0, 90, 180, 270.0]), got.shape)
    for idx in [(0, 0, 0), (1, 2, 3), (2, 4, 1), (0, 3, 2)]:
        ref = pitted.brdf(T[idx], 0.0, O[idx], P[idx], aperture=A[idx], albedo=0.7)
        assert got[idx] == ref


def test_lists_ints_float32_bool_and_layouts():
    base = pitted.brdf([10.0, 20.0, 30.0], 0.0, [5.0, 15.0, 25.0], 0.0, albedo=0.9)
    assert pitted.brdf([10, 20, 30], 0, [5, 15, 25], 0, albedo=0.9).tolist() == base.tolist()
    assert pitted.brdf((10, 20, 30), 0, (5, 15, 25), 0, albedo=0.9).tolist() == base.tolist()
    f32 = np.array([10, 20, 30], dtype=np.float32)
    got = pitted.brdf(f32, 0, [5, 15, 25], 0, albedo=0.9)
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, base)  # these float32 values are exact in float64
    assert pitted.brdf(True, 0, 0, 0) == pitted.brdf(1.0, 0, 0, 0)
    big = np.linspace(0, 89, 60).reshape(6, 10)
    ref = pitted.brdf(np.ascontiguousarray(big), 0, 20, 0)
    np.testing.assert_array_equal(pitted.brdf(np.asfortranarray(big), 0, 20, 0), ref)
    np.testing.assert_array_equal(pitted.brdf(big.T, 0, 20, 0), ref.T)
    np.testing.assert_array_equal(pitted.brdf(big[:, ::-2], 0, 20, 0), ref[:, ::-2])
    np.testing.assert_array_equal(pitted.brdf(big[::2, 1::3], 0, 20, 0), ref[::2, 1::3])


def test_empty_and_zero_size():
    out = pitted.brdf(np.zeros((0, 3)), 0, 0, 0)
    assert out.shape == (0, 3) and out.dtype == np.float64
    s, m = pitted.brdf_parts([], 0, [], 0)
    assert s.shape == (0,) and m.shape == (0,)


def test_radians():
    ti, to, dphi = 0.5, 0.3, 1.2
    r = pitted.brdf(ti, 0, to, dphi, aperture=1.0, albedo=0.8, degrees=False)
    d = pitted.brdf(math.degrees(ti), 0, math.degrees(to), math.degrees(dphi),
                    aperture=math.degrees(1.0), albedo=0.8)
    assert r == pytest.approx(d, rel=1e-13)
    assert pitted.brdf(0.5, 0, 0.3, 0, degrees=False) == pytest.approx(
        pitted.brdf(0.5, 0, 0.3, 0, aperture=math.pi / 2, degrees=False), rel=1e-15)
    assert pitted.oren_nayar(0.5, 0, 0.3, 0, sigma=0.4, degrees=False) == pytest.approx(
        pitted.oren_nayar(math.degrees(0.5), 0, math.degrees(0.3), 0, sigma=math.degrees(0.4)),
        rel=1e-13)


def test_large_arrays_parallel_equal_small():
    """The parallel path (≥ 4096 elements, chunks of 1024) gives what element-wise calls give."""
    rng = np.random.default_rng(3)
    n = 20_001
    ti, to = rng.uniform(0, 90, n), rng.uniform(0, 90, n)
    pi, po = rng.uniform(0, 360, n), rng.uniform(0, 360, n)
    ap = rng.uniform(1, 90, n)
    big = pitted.brdf(ti, pi, to, po, aperture=ap, albedo=0.75)
    idx = rng.choice(n, 50, replace=False).tolist() + [0, 1023, 1024, 4095, 4096, n - 1]
    for k in idx:
        assert big[k] == pitted.brdf(ti[k], pi[k], to[k], po[k], aperture=ap[k], albedo=0.75)
    small = np.concatenate([pitted.brdf(ti[a:a + 1000], pi[a:a + 1000], to[a:a + 1000],
                                        po[a:a + 1000], aperture=ap[a:a + 1000], albedo=0.75)
                            for a in range(0, n, 1000)])
    np.testing.assert_array_equal(big, small)


def test_brdf_local_matches_angles():
    rng = np.random.default_rng(5)
    ti, to = rng.uniform(0, 89, 100), rng.uniform(0, 89, 100)
    pi, po = rng.uniform(0, 360, 100), rng.uniform(0, 360, 100)

    def vec(t, p):
        t, p = np.radians(t), np.radians(p)
        return np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1)

    wi, wo = vec(ti, pi), vec(to, po)
    got = pitted.brdf_local(wi * 3.0, wo, aperture=math.radians(50), albedo=0.6, coverage=0.8)
    ref = pitted.brdf(ti, pi, to, po, aperture=50, albedo=0.6, coverage=0.8)
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    below = pitted.brdf_local([[0.0, 0.3, -0.1], [0, 0, 1]], [[0.0, 0.0, 1.0], [1, 0, 0]])
    np.testing.assert_array_equal(below, [0.0, 0.0])
    rgb = pitted.brdf_local(wi[:, None, :], wo[:, None, :], albedo=[0.2, 0.5, 0.9])
    assert rgb.shape == (100, 3)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        pitted.brdf_local([1.0, 2.0], [0, 0, 1])


# -- errors ---------------------------------------------------------------------------------------

# (python call kwargs on top of the angles, CLI extra arguments, angles)
ERROR_CASES = [
    ((95, 0, 20, 0), dict()),
    ((30, 0, -1, 0), dict()),
    ((30, 0, 90.5, 0), dict()),
    ((30, 0, 20, 0), dict(aperture=0)),
    ((30, 0, 20, 0), dict(aperture=91)),
    ((30, 0, 20, 0), dict(aperture=-5)),
    ((30, 0, 20, 0), dict(albedo=1.5)),
    ((30, 0, 20, 0), dict(albedo=-0.1)),
    ((30, 0, 20, 0), dict(coverage=1.01)),
    ((30, 0, 20, 0), dict(apertures=[(30, -1), (60, 1)])),
    ((30, 0, 20, 0), dict(apertures=[(30, 0), (60, 0)])),
    ((30, 0, 20, 0), dict(apertures=[(30, 1), (100, 1)])),
    ((30, 0, 20, 0), dict(aperture_range=(70, 20))),
    ((30, 0, 20, 0), dict(aperture=60, method="closed")),
    ((30, 0, 20, 45), dict(aperture=90, method="closed")),
    ((30, 0, 20, 0), dict(method="montecarlo", samples=0)),
]


@pytest.mark.parametrize("angles,kw", ERROR_CASES, ids=[str(i) for i in range(len(ERROR_CASES))])
def test_errors_are_value_errors_with_cli_messages(pitted_cli, angles, kw):
    expected = pitted_cli.error(*cli_args(angles, kw))
    with pytest.raises(ValueError) as err:
        pitted.brdf(*angles, **kw)
    assert str(err.value) == expected
    with pytest.raises(ValueError) as err:
        pitted.brdf_parts(*angles, **kw)
    assert str(err.value) == expected


def test_nan_and_infinite_messages(pitted_cli):
    for angles in [(float("nan"), 0, 20, 0), (30, float("inf"), 20, 0), (30, 0, 20, float("nan"))]:
        expected = pitted_cli.error(*cli_args(angles, {}))
        with pytest.raises(ValueError) as err:
            pitted.brdf(*angles)
        assert str(err.value) == expected
    expected = pitted_cli.error(*cli_args((30, 0, 20, 0), dict(albedo=float("nan"))))
    with pytest.raises(ValueError, match=re.escape(expected)):
        pitted.brdf(30, 0, 20, 0, albedo=float("nan"))


def test_reference_model_errors_match_cli(pitted_cli):
    expected = pitted_cli.error(*cli_args((30, 0, 20, 0), dict(method="oren-nayar", sigma=100)))
    with pytest.raises(ValueError) as err:
        pitted.oren_nayar(30, 0, 20, 0, sigma=100)
    assert str(err.value) == expected
    expected = pitted_cli.error(*cli_args((30, 0, 20, 0), dict(method="lambert", albedo=2)))
    with pytest.raises(ValueError) as err:
        pitted.lambert(30, 0, 20, 0, albedo=2)
    assert str(err.value) == expected
    expected = pitted_cli.error("albedo", "--theta-i=100")
    with pytest.raises(ValueError) as err:
        pitted.albedo(100)
    assert str(err.value) == expected
    expected = pitted_cli.error("albedo", "--tolerance=2")
    with pytest.raises(ValueError) as err:
        pitted.albedo(tolerance=2)
    assert str(err.value) == expected


def test_first_invalid_element_is_reported_whatever_the_scheduling(pitted_cli):
    ti = np.full(100_000, 30.0)
    ti[77_777] = 120.0
    ti[5_000] = 95.0
    ti[60_000] = -3.0
    expected = pitted_cli.error(*cli_args((95, 0, 20, 0), {}))
    for _ in range(3):
        with pytest.raises(ValueError) as err:
            pitted.brdf(ti, 0, 20, 0)
        assert str(err.value) == expected
    albedo = np.full(10, 0.5)
    albedo[7] = 3.0
    with pytest.raises(ValueError, match=r"^albedo must be in \[0, 1\], got 3$"):
        pitted.brdf(30, 0, 20, 0, albedo=albedo)


def test_other_argument_errors():
    with pytest.raises(ValueError, match="broadcast"):
        pitted.brdf([1, 2, 3], 0, [1, 2], 0)
    with pytest.raises(ValueError, match="method must be one of"):
        pitted.brdf(30, 0, 20, 0, method="nonsense")
    with pytest.raises(ValueError, match="at most one of"):
        pitted.brdf(30, 0, 20, 0, aperture=40, apertures=[(30, 1)])
    with pytest.raises(ValueError, match="need method exact or montecarlo"):
        pitted.brdf(30, 0, 20, 0, method="closed", interreflection=False)
    with pytest.raises((ValueError, TypeError)):
        pitted.brdf("abc", 0, 20, 0)
    with pytest.raises(TypeError):
        pitted.brdf(30, 0, 20)  # missing phi_o
    with pytest.raises(TypeError):
        pitted.brdf(30, 0, 20, 0, 90)  # surface parameters are keyword-only


# -- the GIL --------------------------------------------------------------------------------------


def test_gil_is_released():
    """While a long evaluation runs in a thread, the main thread keeps running Python code."""
    n = 1_500_000
    rng = np.random.default_rng(0)
    args = (rng.uniform(0, 89, n), 0.0, rng.uniform(0, 89, n), rng.uniform(0, 360, n))
    started = threading.Event()
    box = {}

    def work():
        started.set()
        t = time.perf_counter()
        box["out"] = pitted.brdf(*args, aperture=70, albedo=0.8)
        box["dt"] = time.perf_counter() - t

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    stamps = [time.perf_counter()]
    while th.is_alive():
        stamps.append(time.perf_counter())
    th.join()
    gaps = np.diff(stamps)
    assert box["out"].shape == (n,)
    # Holding the GIL would block this loop for the whole call.
    assert box["dt"] > 0.05
    assert len(stamps) > 1000
    assert gaps.max() < 0.6 * box["dt"], (gaps.max(), box["dt"])


def _interrupted_after(call: str, wait: float = 1.5) -> float:
    """Runs ``pitted.<call>`` in a child interpreter, sends SIGINT ``wait`` s in, and returns how
    long the child took to raise KeyboardInterrupt and exit (failing if it did otherwise)."""
    import signal
    import subprocess
    import sys
    import time

    script = (
        "import sys, numpy as np, pitted, pitted.mitsuba\n"
        "lay = pitted.layout(256, 256, coverage=0.5, diameter=16, seed=1)\n"
        "print('ready', flush=True)\n"
        "try:\n"
        f"    pitted.{call}\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    sys.exit(3)\n"
        "print('finished', flush=True)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(wait)  # well inside the call
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
        waited = time.monotonic() - sent
    finally:
        proc.kill()
    assert proc.returncode == 3 and out.strip() == "interrupted", (call, proc.returncode, out)
    return waited


def test_regression_ctrl_c_interrupts_a_long_evaluation():
    # a path-traced array (10¹⁰ paths: hours), a texture (4096² pixels × 64 samples) and a table's
    # fill ran to their end whatever the user pressed: the work ran without the GIL and nothing
    # looked for signals. Now they stop between elements (10⁵ paths here, a few ms), bands of
    # rows or table entries.
    waited = _interrupted_after(
        "brdf(np.full(100000, 30.0), 0, 20, 0, method='pathtrace', specular=0.5)")
    assert waited < 5.0, waited
    waited = _interrupted_after(
        "texture(lay, 30, 0, 0, 0, width=4096, height=4096, samples_per_pixel=64, "
        "keep_pixels=False)")
    assert waited < 5.0, waited
    # a texton (one thread, row by row; 2048² pixels × 256 samples: minutes)
    waited = _interrupted_after(
        "texton(30, 0, 0, 0, width=2048, height=2048, samples_per_pixel=256)")
    assert waited < 5.0, waited
    # the histograms (two renderings each with an automatic range)
    for call in ("texton_histogram(30, 0, 0, 0, width=2048, height=2048, samples_per_pixel=256)",
                 "texture_histogram(lay, 30, 0, 0, 0, width=4096, height=4096, "
                 "samples_per_pixel=64)"):
        waited = _interrupted_after(call)
        assert waited < 5.0, (call, waited)
    # a Mitsuba glossy lobe table's fill at the sharpest grid (20–50 s)
    waited = _interrupted_after("mitsuba._fill_lobe_table(30.0, 0.02, 1.5, (193, 145, 97))")
    assert waited < 5.0, waited
