"""What the peer studies share (bench/peer_convergence.py, bench/peer_glossy.py): the options of
Mitsuba's cavity renders and the JSON output of the rows."""

from __future__ import annotations

import argparse
import json
from typing import Any, Dict, List, Optional


def peer_arguments(doc: str) -> argparse.ArgumentParser:
    """An argument parser described by the first line of ``doc``, with the render options of
    ``pitted.mitsuba.cavity_brdf``: ``--res`` (film pixels a side), ``--spp`` (samples per pixel),
    ``--renders`` (independent renders, for the standard error) and ``--json`` (output file)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--res", type=int, default=96)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--renders", type=int, default=8)
    ap.add_argument("--json")
    return ap


def write_rows(rows: List[Dict[str, Any]], path: Optional[str]) -> None:
    """Writes the rows as a JSON list to ``path`` (nothing when ``path`` is None)."""
    if path:
        with open(path, "w") as fh:
            json.dump(rows, fh, indent=1)
