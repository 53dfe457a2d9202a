"""Streaming multiple-input multiple-output FIR convolution by non-uniformly partitioned overlap-save.

Pure numpy + numba; no ROS import. The core of :class:`~transmission_sim.model.housing.HousingEstimator`
(000 eq. 4 and 6 as a sum): with taps ``h[k, o, i]`` (``taps`` lags, ``n_out`` outputs, ``n_in``
inputs) and inputs ``F_i[n]`` (zero before the first sample)::

    y_o[n] = sum_i sum_{k=0}^{taps-1} h[k, o, i] F_i[n - k]
           = head (k < H0, direct)  +  sum_s stage_s (k in [a_s, a_s + P_s L_s))

- **head**: the first ``H0 = L_1 - 1`` taps by direct convolution, so any batch (even one sample)
  gets its outputs at once, with no latency;
- **stage s**: block ``L_s`` (FFT size ``2 L_s``), ``P_s`` partitions of ``L_s`` taps, tap offset
  ``a_s >= L_s - 1``. When input block ``m`` is complete, ``X_m = rfft(F[(m-1)L .. (m+1)L))`` enters a
  frequency-domain delay line and ``Y_m = sum_p G_p X_{m-p}`` (``G_p`` = rfft of partition ``p``
  zero-padded to ``2 L``); the last ``L`` samples of ``irfft(Y_m)`` (overlap-save: the first ``L``
  are circular-wrap garbage) are added to the outputs ``[mL + a_s, (m+1)L + a_s)``. Because
  ``a_s >= L_s - 1`` the first of them is due no earlier than the block's last sample.
- the products of the older partitions ``p >= 1`` only need spectra already in the delay line, so
  for blocks of at least ``spread_min_block`` samples they are accumulated a slice of bins per call
  during the block; a block's end then costs one rfft, the ``p = 0`` product and one irfft (bounded
  worst step instead of one very slow step every ``L_max`` samples).

Plan (:func:`partition_plan`): blocks grow by ``ratio`` from ``first_block`` (the samples of one
exchange step) up to ``max_block``; each stage is just long enough that the next stage's offset is
at least its block - 1; the last stage covers the rest of the taps. For 8,192 taps and 20-sample
steps: head 19 taps, stages (20 x 3, 80 x 3, 320 x 3, 1280 x 6). Cost per output sample ~
``n_out n_in (H0 + sum_s 4 P_s)`` real multiply-adds plus ``n_in`` rffts amortized over the blocks,
instead of ``n_out n_in taps`` for the direct sum (``benchmarks/bench_housing.py``: 48 x 3 paths,
8,192 taps, 20 kHz, ~0.16 ms per 1 ms step).

The result equals the direct sum to round-off (relative ~1e-15; ``tests/model/test_convolution.py``),
whatever the batch sizes. The two compiled loops keep IEEE order (no ``fastmath``): with
reassociated sums the compiler vectorized the bin sums as wide as the CPU allows, so an AVX-512
machine (AMD EPYC Zen 4) and an AVX2 one wrote different housing accelerations for the same run
(the ``simulate`` digests of the DCT scenarios, session 12). In order, they are the same on every
x86-64 machine; fastmath had made the loops about 20 % faster. Everything is allocated at construction except the rfft/irfft results of
a completed block (numpy's FFT allocates).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["PartitionedConvolver", "partition_plan"]


@njit(cache=True, nogil=True)
def _direct_head(x, base, count, head, out):  # pragma: no cover - numba
    """out[o, j] = sum_i sum_k head[o, i, k] x[i, base + j - k], j < count (the first taps, direct)."""
    n_out, n_in, n_taps = head.shape
    for o in range(n_out):
        for j in range(count):
            out[o, j] = 0.0
        for i in range(n_in):
            for k in range(n_taps):
                c = head[o, i, k]
                for j in range(count):
                    out[o, j] += c * x[i, base + j - k]


@njit(cache=True, nogil=True)
def _mac(fdl, base, kern, p0, p1, k0, k1, acc):  # pragma: no cover - numba
    """acc[k, o] += sum_{p0 <= p < p1} sum_i fdl[k, base + p, i] kern[k, o, p, i] for k0 <= k < k1.

    Bins outermost: a slice of bins is one contiguous piece of the kernel and of the delay line."""
    _, n_out, _, n_in = kern.shape
    for k in range(k0, k1):
        for o in range(n_out):
            s = 0j
            for p in range(p0, p1):
                for i in range(n_in):
                    s += fdl[k, base + p, i] * kern[k, o, p, i]
            acc[k, o] += s


def _rfft(x: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``np.fft.rfft(x, axis=1, out=out)`` for an even length (``2 L``): numpy's own pocketfft
    ufunc, called as ``np.fft.rfft`` calls it (factor 1), without its per-call Python (about
    10 us of a 12 us call on these blocks, issue 13); the same bits."""
    return _RFFT_EVEN(x, 1, axes=[(1,), (), (1,)], out=out)


def _irfft(a: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``np.fft.irfft(a, out.shape[0], axis=0, out=out)``: the ufunc with numpy's backward
    normalisation 1 / n, as numpy computes it."""
    return _IRFFT(a, np.reciprocal(out.shape[0], dtype=np.float64), axes=[(0,), (), (0,)], out=out)


try:  # numpy >= 2.0 (requirements.txt pins 2.4.6)
    from numpy.fft import _pocketfft_umath

    _RFFT_EVEN, _IRFFT = _pocketfft_umath.rfft_n_even, _pocketfft_umath.irfft
except (ImportError, AttributeError):  # pragma: no cover - another numpy: its public functions
    def _RFFT_EVEN(x, fct, axes, out):  # noqa: N802, ARG001 - the ufunc's signature
        return np.fft.rfft(x, axis=1, out=out)

    def _IRFFT(a, fct, axes, out):  # noqa: N802, ARG001
        return np.fft.irfft(a, out.shape[0], axis=0, out=out)


def partition_plan(taps: int, first_block: int, ratio: int = 4, max_block: int = 1280) -> list[tuple[int, int]]:
    """Stages ``[(block L_s, partitions P_s), ...]`` covering taps ``first_block - 1 .. taps - 1``.

    Blocks grow by ``ratio`` up to ``max_block``; each stage is just long enough that the next
    stage's tap offset is >= its block - 1; the last stage covers the rest. Empty if
    ``taps <= first_block - 1`` (the head alone covers every tap).
    """
    if first_block < 1 or ratio < 2 or max_block < first_block:
        raise ValueError(f"partition_plan: need first_block >= 1, ratio >= 2, max_block >= first_block, "
                         f"got {first_block}, {ratio}, {max_block}")
    plan: list[tuple[int, int]] = []
    offset, block = first_block - 1, first_block
    while offset < taps:
        nxt = block * ratio
        if nxt > max_block:
            plan.append((block, -(-(taps - offset) // block)))
            break
        parts = min(max(1, -(-(nxt - 1 - offset) // block)), -(-(taps - offset) // block))
        plan.append((block, parts))
        offset += block * parts
        block = nxt
    return plan


class _Stage:
    """One uniformly partitioned overlap-save stage: kernel spectra, delay line, accumulator."""

    def __init__(self, h: np.ndarray, block: int, offset: int, parts: int) -> None:
        taps, n_out, n_in = h.shape
        self.block, self.offset, self.parts = block, offset, parts
        seg = np.zeros((parts * block, n_out, n_in))
        end = min(taps, offset + parts * block)
        seg[: end - offset] = h[offset:end]
        padded = np.zeros((n_out, parts, n_in, 2 * block))
        padded[..., :block] = seg.reshape(parts, block, n_out, n_in).transpose(2, 0, 3, 1)
        # G_p: (L+1 bins, n_out, P, n_in)
        self.kern = np.ascontiguousarray(np.fft.rfft(padded, axis=-1).transpose(3, 0, 1, 2))
        self.fdl = np.zeros((block + 1, 2 * parts, n_in), dtype=complex)  # delay line, each X written twice
        self.pos = 0  # fdl[:, pos + p] = X_{m-p}
        self.acc = np.zeros((block + 1, n_out), dtype=complex)  # Y of the block in progress
        self.done_bins = 0  # bins of the p >= 1 products already in acc
        self.spec = np.empty((n_in, block + 1), dtype=complex)  # rfft output of a completed block
        self.block_out = np.empty((2 * block, n_out))  # irfft output

    def reset(self) -> None:
        self.fdl[:] = 0.0
        self.acc[:] = 0.0
        self.pos = 0
        self.done_bins = 0


class PartitionedConvolver:
    """Streaming MIMO convolution with ``h`` of shape (taps, n_out, n_in) (module docstring).

    :meth:`process` takes batches of any size (including 0 and 1) and returns the outputs at the
    same sample instants; zero history after construction or :meth:`reset`.
    """

    def __init__(self, h: np.ndarray, first_block: int = 20, ratio: int = 4, max_block: int = 1280,
                 spread_min_block: int = 256) -> None:
        """Args:
            h: (taps, n_out, n_in) finite taps (any unit; the output is in that unit times F's).
            first_block: samples of the first stage's block = the usual batch (one exchange step).
            ratio, max_block: block growth and the largest block (:func:`partition_plan`).
            spread_min_block: blocks at least this long spread their older-partition products over
                the block (bounded worst call); shorter ones do them at the block's end.
        """
        h = np.asarray(h, dtype=float)
        if h.ndim != 3 or h.shape[0] < 1 or not np.isfinite(h).all():
            raise ValueError(f"PartitionedConvolver: h must be finite (taps, n_out, n_in), got shape {h.shape}")
        taps, self.n_out, self.n_in = h.shape
        self.first_block = int(first_block)
        self.spread_min_block = int(spread_min_block)
        n_head = min(self.first_block - 1, taps)
        self.head = np.ascontiguousarray(h[:n_head].transpose(1, 2, 0))  # (n_out, n_in, H0)
        self.plan = partition_plan(taps, self.first_block, ratio, max_block) if taps > n_head else []
        self.stages: list[_Stage] = []
        offset = n_head
        for block, parts in self.plan:
            self.stages.append(_Stage(h, block, offset, parts))
            offset += block * parts
        l_max = max([s.block for s in self.stages] + [self.first_block])
        self._r_in = 2 * l_max  # input ring; a multiple of first_block, so a chunk never wraps
        self._x = np.zeros((self.n_in, 2 * self._r_in))  # sample n at n % r_in and n % r_in + r_in
        span = max([s.offset + s.block for s in self.stages] + [0]) + self.first_block
        self._r_out = self.first_block * -(-span // self.first_block)
        self._y = np.zeros((self._r_out, self.n_out))  # stage contributions to future outputs
        self._head_out = np.zeros((self.n_out, self.first_block))
        self.n = 0  # samples consumed so far

    def reset(self) -> None:
        """Forget the input history (as after construction)."""
        self._x[:] = 0.0
        self._y[:] = 0.0
        for s in self.stages:
            s.reset()
        self.n = 0

    def process(self, x: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Write the outputs of the next ``x.shape[0]`` input samples into ``out`` and return it.

        Args:
            x: (samples, n_in) inputs, finite (not checked here).
            out: (samples, n_out) float64 array to write into.
        """
        first = self.n
        n_end = first + x.shape[0]
        r = self._r_in
        while self.n < n_end:
            n0 = self.n
            n1 = min(n_end, (n0 // self.first_block + 1) * self.first_block)
            count = n1 - n0
            i0 = n0 % r
            chunk = x[n0 - first : n1 - first].T
            self._x[:, i0 : i0 + count] = chunk
            self._x[:, i0 + r : i0 + r + count] = chunk
            for s in self.stages:
                self._advance(s, n1)
            _direct_head(self._x, i0 + r, count, self.head, self._head_out)
            j0 = n0 % self._r_out
            out[n0 - first : n1 - first] = self._head_out[:, :count].T + self._y[j0 : j0 + count]
            self._y[j0 : j0 + count] = 0.0
            self.n = n1
        return out

    def _advance(self, s: _Stage, n1: int) -> None:
        """Spread the p >= 1 products over the block; at the block's end add its output block."""
        L = s.block
        phase = n1 % L or L
        if phase != L and (L < self.spread_min_block or s.parts == 1):
            return
        nxt = (s.pos - 1) % s.parts  # delay-line position of X_m once block m is complete
        target = -(-(L + 1) * phase // L)
        if target > s.done_bins and s.parts > 1:
            _mac(s.fdl, nxt, s.kern, 1, s.parts, s.done_bins, target, s.acc)
        s.done_bins = target
        if phase != L:
            return
        r = self._r_in
        start = (n1 - 2 * L) % r
        spec = _rfft(self._x[:, start : start + 2 * L], s.spec)  # X_m: (n_in, L+1)
        s.pos = nxt
        s.fdl[:, nxt] = spec.T
        s.fdl[:, nxt + s.parts] = spec.T
        _mac(s.fdl, nxt, s.kern, 0, 1, 0, L + 1, s.acc)
        block_out = _irfft(s.acc, s.block_out)[L:]  # (L, n_out): outputs n1 - L + a_s ...
        s.acc[:] = 0.0
        s.done_bins = 0
        j = (n1 - L + s.offset) % self._r_out
        k = min(L, self._r_out - j)
        self._y[j : j + k] += block_out[:k]
        if k < L:
            self._y[: L - k] += block_out[k:]
