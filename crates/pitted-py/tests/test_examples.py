"""The examples run (the README's quickstart from the repository root)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from conftest import CRATE, REPO


def test_quickstart_runs():
    if not (REPO.parent / "shared" / "data" / "curet-brdf" / "abrdf.dat").exists() and \
            "PITTED_CURET_DIR" not in os.environ:
        pytest.skip("CUReT data not found")
    r = subprocess.run([sys.executable, str(CRATE / "examples" / "quickstart.py")], cwd=REPO,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 3
    assert "'aperture'" in lines[1] and "rel. RMS" in lines[1]
    a, b = (float(x) for x in lines[2].split())
    assert a == pytest.approx(b, rel=2e-3)
