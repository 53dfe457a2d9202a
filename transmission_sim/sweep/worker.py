"""The work of one sweep point, run in a worker process (process pool or Dask worker).

:func:`run_point` = ``load_scenario(scenario, overrides)`` -> ``simulate(scenario, bag_dir)`` ->
``indices_from_bag(bag_dir)`` (skip = the point's ``indices.skip_s``) -> :func:`metrics_of`, with
the ``indices`` metrics every index (:func:`~transmission_sim.analysis.ensemble.index_metrics`, a
superset of :func:`metrics_of` under the same keys), and with the ``clunk`` metrics
``clunk_from_bag(bag_dir, the point's model)`` -> :func:`clunk_metrics_of`.
It never raises for a bad point: it returns ``{"status": "failed", "error": "<Type>: <message>"}``
and the sweep goes on. A run cut short by Ctrl-C inside the worker returns
``{"status": "interrupted"}``, which the sweep does not record (the point stays pending).

Imports of numpy / numba happen inside the function, after :func:`init_worker` has set one BLAS
thread per process and made the worker ignore SIGINT (the parent alone handles Ctrl-C and stops
the pool; otherwise a Ctrl-C in the terminal would also hit idle workers and break the pool).
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import time
from pathlib import Path
from typing import Any

__all__ = ["CLUNK_FIELDS", "METRIC_FIELDS", "clunk_metrics_of", "init_worker", "metrics_of", "run_point"]

METRIC_FIELDS = ("rattle_index_w", "impact_count", "impact_condition", "rel_acceleration_ptp_m_s2",
                 "power_loss_w")
"""Per-mesh fields of MeshIndices kept as sweep metrics, as ``<mesh>.<field>``."""

CLUNK_FIELDS = ("peak_to_peak_m_s2", "rms_m_s2")
"""Per-window, per-channel fields of ClunkRow kept as sweep metrics (``clunk.<window>.<channel>.<field>``)."""

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def init_worker() -> None:
    """Process-pool initializer: ignore SIGINT, one BLAS / numba thread per worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for var in _THREAD_VARS:
        os.environ.setdefault(var, "1")
    os.environ.setdefault("MPLBACKEND", "Agg")


def _finite(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def metrics_of(table: Any) -> dict[str, Any]:
    """Sweep metrics of an :class:`~transmission_sim.analysis.IndexTable` (NaN -> None).

    Keys: ``overall_rattle_index_sqrt_w``, ``total_power_loss_w``, then per mesh (model order)
    ``<mesh>.<field>`` for each of :data:`METRIC_FIELDS`
    (:func:`~transmission_sim.analysis.ensemble.index_metrics` with these fields).
    """
    from transmission_sim.analysis.ensemble import index_metrics

    return index_metrics(table, METRIC_FIELDS)


def clunk_metrics_of(table: Any) -> dict[str, Any]:
    """Sweep metrics of a :class:`~transmission_sim.analysis.clunk.ClunkTable` (NaN -> None).

    Key ``clunk.<kind>:<element>.<channel>.<field>`` per window, channel (``p1_x`` ..., ``p1_mag``)
    and :data:`CLUNK_FIELDS`; the n-th window (n >= 2, in time order) of the same kind and element
    gets ``#n`` after the element, so the same shift has the same key in every point of a sweep.
    """
    out: dict[str, Any] = {}
    seen: dict[str, int] = {}
    window_of: dict[tuple[str, str, float], str] = {}
    for row in table.rows:
        w = (row.kind, row.element, row.start_s)
        if w not in window_of:
            base = f"{row.kind}:{row.element}" if row.element else row.kind
            seen[base] = seen.get(base, 0) + 1
            window_of[w] = base if seen[base] == 1 else f"{base}#{seen[base]}"
        for f in CLUNK_FIELDS:
            out[f"clunk.{window_of[w]}.{row.channel}.{f}"] = _finite(float(getattr(row, f)))
    return out


SOUND_FIELDS = ("spl_db", "loudness_sone", "loudness_max_sone", "loudness_n5_sone", "sharpness_acum",
                "roughness_asper")
"""Fields of :class:`~transmission_sim.sound.metrics.SoundMetrics` a sweep reports."""


def sound_metrics_of(table: Any) -> dict[str, Any]:
    """Sweep metrics of a :class:`~transmission_sim.sound.table.SoundTable` (NaN -> None).

    Key ``sound.<kind>:<element>.<field>`` per event window, named as :func:`clunk_metrics_of`
    names them (``#n`` for the n-th window of a kind and element), and ``sound.run.<field>``.
    """
    out: dict[str, Any] = {f"sound.run.{f}": _finite(float(getattr(table.run, f))) for f in SOUND_FIELDS}
    seen: dict[str, int] = {}
    for row in table.rows:
        base = f"{row.kind}:{row.element}" if row.element else row.kind
        seen[base] = seen.get(base, 0) + 1
        name = base if seen[base] == 1 else f"{base}#{seen[base]}"
        for f in SOUND_FIELDS:
            out[f"sound.{name}.{f}"] = _finite(float(getattr(row.metrics, f)))
    return out


def run_point(scenario_path: str, overrides: dict[str, Any], bag_dir: str,
              metrics: tuple[str, ...] = ("rattle",), sound_transfer: str | None = None) -> dict[str, Any]:
    """Simulate one point into ``bag_dir`` and return its metrics (module docstring).

    Args:
        scenario_path: Scenario YAML (absolute, so the worker's cwd does not matter).
        overrides: The point's dotted-path overrides.
        bag_dir: Bag directory of the point; a leftover of an interrupted run is removed first.
        metrics: ``rattle``, ``indices``, ``clunk`` and/or ``sound`` (``SweepPlan.metrics``).
        sound_transfer: The sound-transfer set of ``sound`` (``SweepPlan.sound_transfer``).

    Returns:
        ``{"status": "ok", "metrics": {...}, "wall_time_s": s, "cpu_time_s": s, "worker": "host:pid"}`` or
        ``{"status": "failed", "error": ..., ...}`` or ``{"status": "interrupted", ...}``.
    """
    import socket

    t0 = time.monotonic()
    c0 = time.process_time()
    info = {"worker": f"{socket.gethostname()}:{os.getpid()}"}
    try:
        from transmission_sim.analysis import indices_from_bag
        from transmission_sim.model import load_scenario
        from transmission_sim.simulate import simulate

        bag = Path(bag_dir)
        if bag.exists():
            shutil.rmtree(bag)
        bag.parent.mkdir(parents=True, exist_ok=True)
        scenario = load_scenario(scenario_path, overrides=overrides)
        summary = simulate(scenario, bag, overrides=overrides)
        if summary.interrupted:
            return {"status": "interrupted", "wall_time_s": time.monotonic() - t0, **info}
        values: dict[str, Any] = {}
        if "rattle" in metrics or "indices" in metrics:
            table = indices_from_bag(bag)
            if "rattle" in metrics:
                values.update(metrics_of(table))
            if "indices" in metrics:
                from transmission_sim.analysis.ensemble import index_metrics

                values.update(index_metrics(table))
        if "clunk" in metrics:
            from transmission_sim.analysis.clunk import clunk_from_bag

            values.update(clunk_metrics_of(clunk_from_bag(bag, scenario.model)))
        if "sound" in metrics:
            from transmission_sim.sound.table import sound_from_bag

            values.update(sound_metrics_of(sound_from_bag(bag, str(sound_transfer), model=scenario.model)))
        return {"status": "ok", "metrics": values, "wall_time_s": time.monotonic() - t0,
                "cpu_time_s": time.process_time() - c0, **info}
    except Exception as err:  # a bad point is a result, not a crash of the sweep
        return {"status": "failed", "error": f"{type(err).__name__}: {err}",
                "wall_time_s": time.monotonic() - t0, **info}
