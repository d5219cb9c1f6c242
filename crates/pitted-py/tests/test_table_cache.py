"""The Mitsuba plugin's disk cache of filled tables: stale versions removed, a size limit kept by
evicting the least recently used tables, reads that refresh a table's place, and a malformed limit
named in the error. Pure Python (no Mitsuba needed): the cache is exercised with small arrays."""

from __future__ import annotations

import os

import numpy as np
import pytest

from pitted import mitsuba as pm


def _files(folder):
    return sorted(os.listdir(folder))


def _table(value, mb):
    return np.full(int(mb * 1e6 / 8), float(value))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("PITTED_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("PITTED_CACHE_MAX_MB", raising=False)
    return tmp_path


def test_a_filled_table_is_read_back_without_filling_again(cache):
    calls = []
    first = pm._disk_cached("t", lambda: calls.append(1) or _table(1.0, 0.01))
    second = pm._disk_cached("t", lambda: calls.append(1) or _table(2.0, 0.01))
    assert calls == [1]
    np.testing.assert_array_equal(first, second)
    assert _files(cache) == [f"t-v{pm.TABLE_VERSION}.npy"]


def test_tables_of_other_versions_are_removed_and_foreign_files_kept(cache):
    stale = [f"matte-15.0-257x193x65-v{pm.TABLE_VERSION - 2}.npy", f"t-v{pm.TABLE_VERSION + 1}.npy"]
    for name in stale + ["notes.txt", "t-v2.npy.tmp"]:
        (cache / name).write_bytes(b"x")
    pm._disk_cached("t", lambda: _table(1.0, 0.01))
    assert _files(cache) == sorted(["notes.txt", "t-v2.npy.tmp", f"t-v{pm.TABLE_VERSION}.npy"])


def test_the_limit_evicts_the_least_recently_used_tables(cache, monkeypatch):
    monkeypatch.setenv("PITTED_CACHE_MAX_MB", "0.35")
    for k, name in enumerate(["a", "b", "c"]):
        pm._disk_cached(name, lambda: _table(k, 0.1))
        os.utime(cache / f"{name}-v{pm.TABLE_VERSION}.npy", (1000.0 + k, 1000.0 + k))
    # reading "a" makes it the most recently used: "b" is now the oldest
    pm._disk_cached("a", lambda: pytest.fail("a is cached"))
    pm._disk_cached("d", lambda: _table(3.0, 0.1))
    names = _files(cache)
    assert names == sorted(f"{n}-v{pm.TABLE_VERSION}.npy" for n in ["a", "c", "d"])
    assert sum(os.path.getsize(cache / n) for n in names) <= 0.35e6


def test_the_new_table_stays_even_above_the_limit(cache, monkeypatch):
    pm._disk_cached("old", lambda: _table(0.0, 0.05))
    monkeypatch.setenv("PITTED_CACHE_MAX_MB", "0.01")
    pm._disk_cached("big", lambda: _table(1.0, 0.05))
    assert _files(cache) == [f"big-v{pm.TABLE_VERSION}.npy"]


def test_a_zero_limit_writes_nothing(cache, monkeypatch):
    monkeypatch.setenv("PITTED_CACHE_MAX_MB", "0")
    table = pm._disk_cached("t", lambda: _table(1.0, 0.01))
    assert table.size > 0 and _files(cache) == []


@pytest.mark.parametrize("text", ["-1", "nan", "inf", "lots"])
def test_a_malformed_limit_is_named_before_any_fill(cache, monkeypatch, text):
    monkeypatch.setenv("PITTED_CACHE_MAX_MB", text)
    with pytest.raises(ValueError, match=r"PITTED_CACHE_MAX_MB must be a number of megabytes >= 0"):
        pm._disk_cached("t", lambda: pytest.fail("filled before the limit was checked"))


def test_the_correction_table_goes_through_the_cache(cache, monkeypatch):
    """The glossy one-body-bounce correction table (a small grid) is written under its parameters
    and this version, and read back by a fresh process (the in-process cache emptied) without
    filling again."""
    first = pm.correction_table(60.0, 0.3, 1.5, shape=(9, 7, 5))
    assert _files(cache) == [f"correction-60.0-0.3-1.5-9x7x5-{pm.KINK_STRENGTH!r}-"
                             f"{pm.KINK_WIDTH!r}-{pm.glossy_dphi_ends(0.3)!r}-rim"
                             f"-v{pm.TABLE_VERSION}.npy"]
    monkeypatch.setattr(pm, "_glossy_tables", {})
    monkeypatch.setattr(pm, "_fill_correction_table",
                        lambda *a: pytest.fail("the cached correction table was filled again"))
    np.testing.assert_array_equal(pm.correction_table(60.0, 0.3, 1.5, shape=(9, 7, 5)), first)
