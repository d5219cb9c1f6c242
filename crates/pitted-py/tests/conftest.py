"""Shared fixtures: the Rust CLI (reference values and messages) and the Mitsuba variants.

The CLI is found at ``$PITTED_CLI``; otherwise ``cargo build -p pitted-cli`` is run in the repository
root (a no-op when it is fresh) and ``target/debug/pitted`` is used. ``.ci/python.sh`` builds it and
sets ``PITTED_CLI``.

Mitsuba's LLVM variants need a libLLVM that Dr.Jit can use (LLVM 14/15 abort with "Cannot select:
fmaximum" on Dr.Jit 1.x): unless ``DRJIT_LIBLLVM_PATH`` is set, the newest ``libLLVM-NN.so`` found is
used, and the variant is probed in a subprocess (an LLVM error aborts the process). Tests of
``llvm_ad_rgb`` are skipped, with the reason, when it is unusable.
"""

from __future__ import annotations

import glob
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
CRATE = HERE.parent
REPO = CRATE.parent.parent


def _newest_libllvm() -> str | None:
    found = []
    for d in ("/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64", "/usr/lib",
              "/usr/local/lib"):
        for path in glob.glob(os.path.join(d, "libLLVM-*.so*")) + glob.glob(
            os.path.join(d, "libLLVM.so.*")
        ):
            m = re.search(r"libLLVM(?:-|\.so\.)(\d+)", os.path.basename(path))
            if m:
                found.append((int(m.group(1)), path))
    if not found:
        return None
    return max(found)[1]


if "DRJIT_LIBLLVM_PATH" not in os.environ:
    _lib = _newest_libllvm()
    if _lib is not None:
        os.environ["DRJIT_LIBLLVM_PATH"] = _lib


@pytest.fixture(scope="session")
def llvm_variant():
    """Skips unless Mitsuba's llvm_ad_rgb variant works here."""
    pytest.importorskip("mitsuba")
    try:
        r = subprocess.run([sys.executable, str(HERE / "llvm_probe.py")], capture_output=True,
                           text=True, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.skip("llvm_ad_rgb probe timed out")
    if r.returncode != 0:
        tail = (r.stderr.strip().splitlines() or ["?"])[-1]
        pytest.skip(f"Mitsuba llvm_ad_rgb unusable here (libLLVM "
                    f"{os.environ.get('DRJIT_LIBLLVM_PATH', 'default')}): {tail}")
    return "llvm_ad_rgb"


@pytest.fixture(scope="session")
def cli() -> Path:
    """Path of the ``pitted`` CLI binary."""
    env = os.environ.get("PITTED_CLI")
    if env:
        path = Path(env)
        if not path.is_file():
            pytest.fail(f"PITTED_CLI={env} is not a file")
        return path
    r = subprocess.run(["cargo", "build", "-q", "-p", "pitted-cli"], cwd=REPO, capture_output=True,
                       text=True, timeout=900)
    if r.returncode != 0:
        pytest.fail(f"cargo build -p pitted-cli failed:\n{r.stderr[-3000:]}")
    return REPO / "target" / "debug" / "pitted"


class Cli:
    def __init__(self, path: Path):
        self.path = path

    def run(self, *args: str):
        return subprocess.run([str(self.path), *args], capture_output=True, text=True, timeout=120)

    def json(self, *args: str) -> dict:
        r = self.run(*args, "--json")
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    def error(self, *args: str) -> str:
        """The CLI's message for rejected arguments, without the ``error: `` prefix."""
        r = self.run(*args)
        assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
        line = r.stderr.strip()
        assert line.startswith("error: "), line
        return line[len("error: "):]


@pytest.fixture(scope="session")
def pitted_cli(cli) -> Cli:
    return Cli(cli)
