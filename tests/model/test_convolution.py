"""PartitionedConvolver against the direct MISO sum (numpy.convolve per path), any batch sizes."""

from __future__ import annotations

import numpy as np
import pytest

from transmission_sim.model.convolution import PartitionedConvolver, partition_plan


def direct(h: np.ndarray, x: np.ndarray) -> np.ndarray:
    """y[n, o] = sum_i sum_k h[k, o, i] x[n - k, i], zero history (independent reference)."""
    taps, n_out, n_in = h.shape
    n = x.shape[0]
    y = np.zeros((n, n_out))
    for o in range(n_out):
        for i in range(n_in):
            y[:, o] += np.convolve(x[:, i], h[:, o, i])[:n]
    return y


def stream(conv: PartitionedConvolver, x: np.ndarray, sizes: list[int]) -> np.ndarray:
    parts, k = [], 0
    for b in sizes:
        b = min(b, x.shape[0] - k)
        out = np.empty((b, conv.n_out))
        parts.append(conv.process(x[k : k + b], out).copy())
        k += b
    assert k == x.shape[0]
    return np.concatenate(parts)


@pytest.mark.parametrize("taps, first_block", [(1, 20), (7, 20), (19, 20), (20, 20), (300, 20), (5000, 20),
                                               (2048, 10), (999, 1), (4096, 64)])
def test_equals_direct_sum_for_uneven_batches(taps: int, first_block: int) -> None:
    rng = np.random.default_rng(taps + first_block)
    h = rng.standard_normal((taps, 2, 3)) * np.exp(-np.arange(taps) / (taps / 3 + 1))[:, None, None]
    x = 1000.0 + rng.standard_normal((12_000, 3)) * 50.0
    sizes = [first_block, 1, 0, 57, 300, 3, 2500, 19, 21] + [first_block] * 600 + [10**6]
    y = stream(PartitionedConvolver(h, first_block=first_block), x, sizes)
    ref = direct(h, x)
    assert np.max(np.abs(y - ref)) <= 1e-11 * np.max(np.abs(ref))


def test_one_sample_batches_and_reset() -> None:
    rng = np.random.default_rng(3)
    h = rng.standard_normal((700, 1, 2))
    x = rng.standard_normal((1500, 2))
    conv = PartitionedConvolver(h, first_block=8, max_block=128)
    y1 = stream(conv, x, [1] * 1500)
    conv.reset()
    y2 = stream(conv, x, [1500])
    ref = direct(h, x)
    assert np.max(np.abs(y1 - ref)) <= 1e-11 * np.max(np.abs(ref))
    assert np.max(np.abs(y2 - ref)) <= 1e-11 * np.max(np.abs(ref))


def test_unit_impulse_reproduces_taps() -> None:
    """An impulse on input i returns column (., o, i) of h, sample by sample (definition of the sum)."""
    rng = np.random.default_rng(5)
    h = rng.standard_normal((3000, 3, 2))
    x = np.zeros((3200, 2))
    x[0, 1] = 1.0
    y = stream(PartitionedConvolver(h), x, [20] * 160)
    np.testing.assert_allclose(y[:3000], h[:, :, 1], rtol=0, atol=1e-12)
    assert np.max(np.abs(y[3000:])) < 1e-12


@pytest.mark.parametrize("taps", [20, 500, 8192, 100_000])
def test_plan_covers_the_taps_with_causal_offsets(taps: int) -> None:
    plan = partition_plan(taps, 20)
    offset = 19
    for block, parts in plan:
        assert offset >= block - 1  # the block's first output is due no earlier than its last input
        offset += block * parts
    assert offset >= taps and offset - plan[-1][0] < taps  # the last partition is needed


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="finite"):
        PartitionedConvolver(np.full((10, 1, 1), np.nan))
    with pytest.raises(ValueError, match="first_block"):
        partition_plan(100, 0)
