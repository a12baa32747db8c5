"""wedgecontact.kernel_cache: one per process, bounded, clearable; operator_bytes."""

import numpy as np
import pytest

import wedgecontact as wc


def clamped() -> wc.Scene:
    # a general-route wedge: its K_* table is computed and cached
    return wc.Scene(face="clamped", alpha=1.4)


def test_solves_fill_and_reuse_the_process_cache():
    cache = wc.kernel_cache
    old = cache.limit
    try:
        cache.clear()
        assert (len(cache), cache.nbytes) == (0, 0)
        first = wc.solve(clamped(), h=0.125)
        full = cache.nbytes
        assert len(cache) >= 2 and full > 0
        again = wc.solve(clamped(), h=0.125)  # from the cache: same bits
        assert np.array_equal(first.pressure, again.pressure)
        assert cache.nbytes == full
        cache.limit = full // 2  # evicts, then keeps within the limit
        assert cache.limit == full // 2 and cache.nbytes <= full // 2
        cache.clear()
        fresh = wc.solve(clamped(), h=0.125)
        assert cache.nbytes <= full // 2
        assert np.array_equal(first.pressure, fresh.pressure)
        assert "KernelCache(" in repr(cache)
    finally:
        cache.limit = old


def test_negative_limit_is_a_value_error():
    with pytest.raises(ValueError, match="limit"):
        wc.kernel_cache.limit = -1


def test_operator_bytes_is_the_estimate_behind_the_budget():
    # Table 1's rectangle |x| <= 1/2, |y| <= 1: (k + 1) x (2 k + 1) nodes at h = 1/k;
    # operator_bytes(nx, ny) is the least a grid needs (C_R and the iteration).
    ks = [2**i for i in range(3, 13)]
    sizes = [wc.operator_bytes(k + 1, 2 * k + 1) for k in ks]
    assert all(a < b for a, b in zip(sizes, sizes[1:]))
    assert sizes[ks.index(2048)] <= wc.MEMORY_BUDGET  # h = 1/2048 may be solvable
    # the first grid beyond the budget is refused before anything is built
    k = next(k for k, b in zip(ks, sizes) if b > wc.MEMORY_BUDGET)
    assert k == 4096
    with pytest.raises(ValueError, match="memory budget"):
        wc.solve(wc.Scene(), h=1 / k)
    assert wc.MEMORY_BUDGET == 4 * 2**30
