"""Throughput of ``pitted.brdf`` (exact BRDF, Rust, parallel) against a numpy implementation of the
full Oren–Nayar model (MATH.md §6) on the same 10⁶ random directions (degrees in, float64 out).

    python bench/bench_brdf.py [--n 1000000] [--repeat 5] [--json out.json]

Prints evaluations per second of each and their ratio (target: pitted ≥ 0.5 × numpy Oren–Nayar).
Both are timed in the same process, interleaved, best of ``--repeat``; the ratio is what matters on
a shared machine.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

import pitted


def oren_nayar_numpy(theta_i, phi_i, theta_o, phi_o, albedo=1.0, sigma=30.0):
    """Oren–Nayar, full model (MATH.md §6), vectorised with numpy; angles in degrees."""
    ti = np.radians(theta_i)
    to = np.radians(theta_o)
    cos_dphi = np.cos(np.radians(phi_o) - np.radians(phi_i))
    s2 = np.radians(sigma) ** 2
    alpha = np.maximum(ti, to)
    beta = np.minimum(ti, to)
    two_beta_pi = 2.0 * beta / np.pi
    c1 = 1.0 - 0.5 * s2 / (s2 + 0.33)
    k = 0.45 * s2 / (s2 + 0.09)
    sin_alpha = np.sin(alpha)
    c2 = np.where(cos_dphi >= 0.0, k * sin_alpha, k * (sin_alpha - two_beta_pi**3))
    c3 = 0.125 * s2 / (s2 + 0.09) * (4.0 * alpha * beta / np.pi**2) ** 2
    f1 = albedo / np.pi * (
        c1
        + cos_dphi * c2 * np.tan(beta)
        + (1.0 - np.abs(cos_dphi)) * c3 * np.tan(0.5 * (alpha + beta))
    )
    f2 = 0.17 * albedo**2 / np.pi * s2 / (s2 + 0.13) * (1.0 - cos_dphi * two_beta_pi**2)
    return f1 + f2


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--aperture", type=float, default=90.0)
    ap.add_argument("--json", help="write the figures to this file")
    args = ap.parse_args()

    rng = np.random.default_rng(2024)
    n = args.n
    ti = rng.uniform(0.0, 89.0, n)
    to = rng.uniform(0.0, 89.0, n)
    pi = rng.uniform(0.0, 360.0, n)
    po = rng.uniform(0.0, 360.0, n)

    # sanity: the numpy Oren–Nayar equals the library's
    ref = pitted.oren_nayar(ti[:1000], pi[:1000], to[:1000], po[:1000], albedo=0.8, sigma=30.0)
    mine = oren_nayar_numpy(ti[:1000], pi[:1000], to[:1000], po[:1000], 0.8, 30.0)
    assert np.allclose(ref, mine, rtol=1e-12, atol=0), "numpy Oren–Nayar differs from pitted's"

    def run_pitted():
        return pitted.brdf(ti, pi, to, po, aperture=args.aperture, albedo=0.8)

    def run_numpy():
        return oren_nayar_numpy(ti, pi, to, po, 0.8, 30.0)

    run_pitted()
    run_numpy()  # warm up
    t_p, t_n = [], []
    for _ in range(args.repeat):  # interleaved, so that load changes hit both
        t_p.append(best_time(run_pitted, 1))
        t_n.append(best_time(run_numpy, 1))
    rate_p = n / min(t_p)
    rate_n = n / min(t_n)
    figures = {
        "n": n,
        "aperture_deg": args.aperture,
        "cpus": os.cpu_count(),
        "pitted_brdf_evals_per_s": rate_p,
        "numpy_oren_nayar_evals_per_s": rate_n,
        "ratio": rate_p / rate_n,
    }
    print(f"pitted.brdf (exact, aperture {args.aperture:g}°): {rate_p / 1e6:8.2f} M evaluations/s")
    print(f"numpy Oren–Nayar (full model):       {rate_n / 1e6:8.2f} M evaluations/s")
    print(f"ratio pitted / numpy: {rate_p / rate_n:.2f} (target ≥ 0.5), {os.cpu_count()} CPUs")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(figures, fh, indent=2)


if __name__ == "__main__":
    main()
