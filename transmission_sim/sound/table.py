"""Sound metrics of a recorded run: per shift-event window and for the run (``indices --sound``).

The pressure at one microphone (:func:`~transmission_sim.sound.transfer.pressure_at`) is analysed
(:mod:`~transmission_sim.sound.metrics`):

- **per event window**: the windows of the clunk table (seed 000 shift events,
  :func:`transmission_sim.analysis.clunk.windows_from_events`, 10 ms before to 50 ms after an
  event), so that loudness sits beside the peak-to-peak and RMS acceleration of the same window;
- **for the run**: from the run's ``indices.skip_s`` to the end (the second half of a run shorter
  than twice its skip).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from transmission_sim.analysis.clunk import EventWindow, housing_series_from_bag, windows_from_events
from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.series import stored_skip_s
from transmission_sim.bag import BagError, BagReader
from transmission_sim.sound.metrics import METRICS_RATE_HZ, SoundMetrics, loudness_series, window_metrics
from transmission_sim.sound.transfer import Pressure, load_sound_transfer, pressure_at

__all__ = ["SoundRow", "SoundTable", "event_windows", "format_sound", "sound_from_bag", "sound_table", "sound_to_json"]


@dataclass(frozen=True)
class SoundRow:
    """The metrics of one event window.

    Attributes:
        number: 1-based, in time order (``listen --event N``).
        kind, element: The window's event (000 kinds, ``cross_shift``) and its clutch / gear.
        event_s: The event's time (s).
        metrics: The window's :class:`~transmission_sim.sound.metrics.SoundMetrics`.
    """

    number: int
    kind: str
    element: str
    event_s: float
    metrics: SoundMetrics


@dataclass(frozen=True)
class SoundTable:
    """Sound metrics of a run (module docstring).

    Attributes:
        bag: The bag read.
        transfer: The sound-transfer set's name; ``synthetic...`` = not measured.
        transfer_file: Its file.
        microphone: The microphone (the set's output).
        channels: The housing channels used.
        frf_set: The housing FRF set that produced the accelerations.
        run: The run's metrics after ``skip_s``.
        skip_s: Transient left out of ``run`` (s), as used.
        rows: One per event window, time order.
    """

    bag: str
    transfer: str
    transfer_file: str
    microphone: str
    channels: tuple[str, ...]
    frf_set: str
    run: SoundMetrics
    skip_s: float
    rows: tuple[SoundRow, ...]

    @property
    def synthetic(self) -> bool:
        return self.transfer.startswith("synthetic") or self.frf_set.startswith("synthetic")


def event_windows(bag: Path | str, model: Any = None) -> list[EventWindow]:
    """The clunk table's event windows of a bag (time order); ``[]`` for a run without events."""
    from transmission_sim.analysis.shift_events import shift_events_from_bag

    return windows_from_events(shift_events_from_bag(bag, model))


def sound_from_bag(bag: Path | str, transfer_file: Path | str, microphone: str | None = None,
                   model: Any = None, skip_s: float | None = None,
                   windows: list[EventWindow] | None = None) -> SoundTable:
    """:class:`SoundTable` of a bag through the sound-transfer set ``transfer_file``.

    Raises:
        AnalysisError: unreadable bag or set, a channel or microphone missing (named).
    """
    series = housing_series_from_bag(bag)
    transfer = load_sound_transfer(transfer_file)
    p = pressure_at(series, transfer, microphone, METRICS_RATE_HZ)
    return sound_table(bag, p, str(transfer_file), series.frf_set,
                       _bag_skip_s(Path(bag)) if skip_s is None else skip_s,
                       event_windows(bag, model) if windows is None else windows)


def sound_table(bag: Path | str, p: Pressure, transfer_file: str, frf_set: str, skip_s: float,
                windows: list[EventWindow]) -> SoundTable:
    """:class:`SoundTable` of a pressure already computed (``report --sound`` writes its WAVs
    from the same ``p``)."""
    end_s = p.t0_s + p.pressure_pa.size / p.rate_hz
    loudness = loudness_series(p.pressure_pa, p.rate_hz, p.t0_s)  # N(t) once, for the run and every window
    skip = min(skip_s, 0.5 * (end_s - p.t0_s))  # a run shorter than twice its skip keeps its second half
    run = window_metrics(p.pressure_pa, p.rate_hz, p.t0_s + skip, end_s, t0_s=p.t0_s, loudness=loudness)
    rows = tuple(SoundRow(j + 1, w.kind, w.element, w.event_s, _clipped(p, w, loudness)) for j, w in enumerate(windows))
    return SoundTable(str(bag), p.transfer, transfer_file, p.microphone, p.channels, frf_set, run, skip, rows)


def _bag_skip_s(bag: Path) -> float:

    try:
        with BagReader(bag) as reader:
            return stored_skip_s(bag, reader.custom_data)
    except BagError as err:
        raise AnalysisError(str(err)) from err


def _clipped(p: Pressure, w: EventWindow, loudness: tuple[Any, Any]) -> SoundMetrics:
    """The metrics of ``w`` cut to the record (at least 10 ms)."""
    end_s = p.t0_s + p.pressure_pa.size / p.rate_hz
    start = min(max(w.start_s, p.t0_s), end_s - 0.01)
    stop = min(max(w.end_s, start + 0.01), end_s)
    return window_metrics(p.pressure_pa, p.rate_hz, start, stop, t0_s=p.t0_s, loudness=loudness)


_COLUMNS = (("spl_db", "L_p dB", 7, ".1f"), ("loudness_sone", "N sone", 8, ".3g"),
            ("loudness_max_sone", "Nmax", 8, ".3g"), ("loudness_n5_sone", "N5", 8, ".3g"),
            ("sharpness_acum", "S acum", 7, ".3g"), ("roughness_asper", "R asper", 8, ".3g"))


def _cells(m: SoundMetrics) -> str:
    return " ".join(f"{'-' if not math.isfinite(getattr(m, f)) else format(getattr(m, f), spec):>{w}}"
                    for f, _, w, spec in _COLUMNS)


def format_sound(table: SoundTable) -> str:
    """Plain-text table: the run, then one row per event window."""
    note = " (SYNTHETIC: not measured)" if table.synthetic else ""
    lines = [f"# microphone {table.microphone} through {table.transfer} ({', '.join(table.channels)}), "
             f"housing FRF set {table.frf_set}{note}",
             f"{'#':>3} {'kind':<22} {'element':<12} {'start_s':>8} {'end_s':>8} "
             + " ".join(f"{label:>{w}}" for _, label, w, _ in _COLUMNS)]
    r = table.run
    lines.append(f"{'run':>3} {'after skip':<22} {'':<12} {r.start_s:8.4f} {r.end_s:8.4f} " + _cells(r))
    for row in table.rows:
        m = row.metrics
        lines.append(f"{row.number:>3} {row.kind:<22} {row.element:<12} {m.start_s:8.4f} {m.end_s:8.4f} " + _cells(m))
    return "\n".join(lines)


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def sound_to_json(table: SoundTable) -> dict[str, Any]:
    """The table as a JSON-ready dict; NaN becomes null."""
    doc = asdict(table)
    doc["synthetic"] = table.synthetic
    return _clean(doc)
