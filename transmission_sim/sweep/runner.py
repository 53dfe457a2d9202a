"""Run a sweep: validate, skip what is finished, run the rest in parallel, write tables and plots.

Order of :func:`run_sweep`::

    points = plan.points()
    finished = points with a result.json (ok or failed; failed ones rerun with retry_failed)
    validate every other point in this process (load_scenario: cheap, no simulation);
        every point invalid and none finished -> SweepError, nothing written
    DIR/sweep.json: written; an existing one for another scenario -> SweepError
    invalid points -> result.json with status "failed" (the validation error)
    valid pending points -> executor: worker.run_point(scenario, overrides, DIR/points/<id>/bag)
        each result -> DIR/points/<id>/result.json (atomic) as soon as it arrives
    finally (also on Ctrl-C): results.json, results.csv, plots from what is finished

With ``plan.ensemble`` N, each point is first expanded into its N members (:mod:`.ensemble`; a
point whose scenario does not load stays one failed run); the members are then what is
finished, validated (one load per point: the members differ only in the torque) and run, and
the tables aggregate them per point.

Executors (same tasks, same results, so the same files):

- local (default): ``concurrent.futures.ProcessPoolExecutor`` (spawn context) with ``workers``
  processes (default ``os.cpu_count()``), each ignoring SIGINT; on Ctrl-C the parent cancels
  what has not started and terminates the workers; points they were running stay pending and
  their partial bags are replaced on the next run. ``workers=0`` runs the points in this process
  one after the other (debugging).
- Dask: ``scheduler="tcp://HOST:PORT"``: ``distributed.Client(scheduler)``, one task per point.
  Workers write the bags to the paths given (share the sweep directory between the machines,
  e.g. NFS, to keep the bags); the results travel back to this process, which writes them.
  The client connects before anything is written: an unreachable scheduler writes nothing.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from transmission_sim.sweep.errors import SweepError
from transmission_sim.sweep.plan import Point, SweepPlan
from transmission_sim.sweep.results import (
    atomic_write_text,
    point_dir,
    read_result,
    result_record,
    write_result,
    write_tables,
)
from transmission_sim.sweep.worker import init_worker, run_point

if TYPE_CHECKING:
    from transmission_sim.sweep.ensemble import Groups

__all__ = ["Progress", "SweepOutcome", "run_sweep", "validate_point"]

DASK_CONNECT_TIMEOUT_S = 20.0


@dataclass(frozen=True)
class SweepOutcome:
    """What :func:`run_sweep` did.

    Attributes:
        out: Sweep directory.
        total: Points in the plan.
        ok, failed, pending: Point counts after this run.
        computed: Points simulated (or found invalid) in this run.
        reused: Points finished by an earlier run (not recomputed).
        wall_time_s: Time of the whole call (s).
        compute_time_s: Time from the first submission to the last result (s).
        results_json, results_csv: The tables.
        plots: PNG files written.
        plot_note: Why plots are missing ("" if none).
        interrupted: Ctrl-C stopped it (the tables hold what finished).
        workers: Local processes used (0 in-process), or the scheduler address.
        members: Ensemble members per point (0: none; then computed / reused count member runs).
        trend: Ensemble trend lines (:func:`~.ensemble.trend_lines`), heading first.
    """

    out: Path
    total: int
    ok: int
    failed: int
    pending: int
    computed: int
    reused: int
    wall_time_s: float
    compute_time_s: float
    results_json: Path
    results_csv: Path
    plots: tuple[Path, ...]
    plot_note: str
    interrupted: bool
    workers: int | str
    members: int = 0
    trend: tuple[str, ...] = ()

    def to_text(self) -> str:
        """Short human summary."""
        unit = "runs" if self.members else "points"
        rate = (f", {self.computed / self.compute_time_s * 60.0:.1f} {unit}/min"
                if self.computed and self.compute_time_s > 0 else "")
        each = f", {self.members} ensemble members each" if self.members else ""
        lines = [
            f"points           {self.total} ({self.ok} ok, {self.failed} failed, {self.pending} pending){each}",
            f"computed         {self.computed}{' runs' if self.members else ''} in {self.compute_time_s:.1f} s on "
            f"{self.workers} worker(s){rate}; {self.reused} reused from an earlier run",
            f"results          {self.results_csv}\n                 {self.results_json}",
        ]
        if self.plots:
            lines.append(f"plots            {self.plots[0].parent} ({len(self.plots)} PNG)")
        elif self.plot_note:
            lines.append(f"plots            none: {self.plot_note}")
        lines += [("trend            " if i == 0 else " " * 17) + t for i, t in enumerate(self.trend)]
        if self.interrupted:
            lines.append("interrupted      run the same command again to resume")
        return "\n".join(lines)


class Progress:
    """Plain-text progress bar on a stream (stderr): ``\\r`` updates on a terminal, lines otherwise."""

    def __init__(self, total: int, stream: TextIO | None, label: str = "sweep") -> None:
        self.total, self.stream, self.label = total, stream, label
        self.done = self.failed = 0
        self.t0 = time.monotonic()
        self.tty = bool(stream is not None and getattr(stream, "isatty", lambda: False)())

    def update(self, done: int, failed: int) -> None:
        self.done, self.failed = done, failed
        if self.stream is None:
            return
        elapsed = time.monotonic() - self.t0
        eta = elapsed / done * (self.total - done) if done else math.nan
        width = 30
        fill = int(width * done / self.total) if self.total else width
        bar = "#" * fill + "-" * (width - fill)
        text = (f"{self.label}: [{bar}] {done}/{self.total} points, {failed} failed, "
                f"{elapsed:.0f} s elapsed" + (f", ETA {eta:.0f} s" if math.isfinite(eta) else ""))
        if self.tty:
            self.stream.write("\r" + text + ("\n" if done >= self.total else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.stream is not None and self.tty and self.done < self.total:
            self.stream.write("\n")
            self.stream.flush()


def validate_point(scenario: Path, overrides: dict[str, Any]) -> str | None:
    """``None`` if the point's scenario loads, else the error text."""
    from transmission_sim.model import ModelError, load_scenario

    try:
        load_scenario(scenario, overrides=overrides)
    except (ModelError, OSError, ValueError, TypeError, KeyError) as err:
        return f"{type(err).__name__}: {err}"
    return None


def _check_sweep_json(out: Path, plan: SweepPlan) -> None:
    path = out / "sweep.json"
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except json.JSONDecodeError:
            old = {}
        old_scn = old.get("scenario_resolved")
        if old_scn and old_scn != str(plan.scenario.resolve()):
            raise SweepError(f"{out}: this sweep directory belongs to scenario {old_scn}, not "
                             f"{plan.scenario.resolve()}; choose another --out")
        old_metrics = old.get("metric_kinds", ["rattle"])
        if old_metrics != list(plan.metrics):
            raise SweepError(f"{out}: this sweep directory holds metrics {', '.join(old_metrics)}, not "
                             f"{', '.join(plan.metrics)}; choose another --out")
    doc = {**plan.to_dict(), "scenario_resolved": str(plan.scenario.resolve())}
    atomic_write_text(path, json.dumps(doc, indent=2, allow_nan=False) + "\n")


Task = tuple[Point, str]  # the point and its bag directory
OnResult = Callable[[Point, dict[str, Any]], None]


def _run_inline(scenario: str, tasks: Sequence[Task], metrics: tuple[str, ...], on_result: OnResult,
                sound: str | None = None) -> None:
    for point, bag in tasks:
        on_result(point, run_point(scenario, point.overrides, bag, metrics, sound))


def _run_pool(scenario: str, tasks: Sequence[Task], metrics: tuple[str, ...], workers: int,
              on_result: OnResult, sound: str | None = None) -> None:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                             initializer=init_worker)
    futures = {ex.submit(run_point, scenario, p.overrides, bag, metrics, sound): p for p, bag in tasks}
    try:
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except BrokenProcessPool as err:
                raise SweepError(f"a sweep worker process died ({err}); finished points are kept, "
                                 "run the sweep again to resume") from err
            on_result(futures[fut], res)
    except BaseException:
        for fut in futures:
            fut.cancel()
        for proc in list(getattr(ex, "_processes", {}).values()):  # no public API before 3.14
            proc.terminate()
        ex.shutdown(wait=True, cancel_futures=True)
        raise
    ex.shutdown(wait=True)


def _connect_dask(address: str) -> Any:
    """``distributed.Client(address)``; SweepError naming the address when it cannot connect."""
    try:
        from distributed import Client
    except ImportError as err:
        raise SweepError(f"--scheduler {address}: dask.distributed is not installed") from err
    try:
        return Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as err:
        raise SweepError(f"--scheduler {address}: cannot connect: {err}") from err


def _run_dask(scenario: str, tasks: Sequence[Task], metrics: tuple[str, ...], client: Any,
              on_result: OnResult, sound: str | None = None) -> None:
    from distributed import as_completed

    run = uuid.uuid4().hex[:8]
    futures = {}
    for p, bag in tasks:
        f = client.submit(run_point, scenario, p.overrides, bag, metrics, sound,
                          key=f"sweep-point-{p.id}-{run}", pure=False)
        futures[f] = p
    try:
        for fut in as_completed(list(futures)):
            try:
                res = fut.result()
            except Exception as err:  # lost or killed workers: this point failed
                res = {"status": "failed", "error": f"{type(err).__name__}: {err}"}
            on_result(futures[fut], res)
    except BaseException:
        client.cancel(list(futures))
        raise


def _close(client: Any) -> None:
    if client is not None:
        client.close()


def run_sweep(plan: SweepPlan, out: Path | str, workers: int | None = None, scheduler: str | None = None,
              progress: TextIO | None = sys.stderr, retry_failed: bool = False) -> SweepOutcome:
    """Run (or resume) ``plan`` into the directory ``out`` (module docstring).

    Args:
        plan: What to run.
        out: Sweep directory; created, or resumed when it exists.
        workers: Local worker processes (default ``os.cpu_count()``; 0 = in this process).
        scheduler: ``tcp://HOST:PORT`` of a Dask scheduler instead of the local pool.
        progress: Stream of the progress bar (``None``: silent).
        retry_failed: Also rerun points whose stored result is "failed".

    Raises:
        SweepError: Bad plan or directory, every point invalid, a worker process died, or the
            Dask scheduler cannot be reached.
        KeyboardInterrupt: After writing the tables of what finished.
    """
    t_start = time.monotonic()
    out = Path(out)
    scenario = Path(plan.scenario)
    if not scenario.is_file():
        raise SweepError(f"{scenario}: scenario file does not exist")
    if out.exists() and not out.is_dir():
        raise SweepError(f"{out}: exists and is not a sweep directory")
    if workers is not None and workers < 0:
        raise SweepError(f"--workers must be >= 0, got {workers}")
    if scheduler is not None and not scheduler.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        raise SweepError(f"--scheduler {scheduler!r}: expected tcp://HOST:PORT")
    points = plan.points()
    groups: Groups | None = None
    if plan.ensemble:
        from transmission_sim.sweep.ensemble import ensemble_groups

        groups, load_errors = ensemble_groups(plan, points)
    runs = points if groups is None else [m for p in points for m in groups[p.id]]
    stored = {p.id: read_result(out, p.id) for p in runs} if out.exists() else {}
    finished = {i for i, r in stored.items()
                if r is not None and (r["status"] == "ok" or not retry_failed)}
    pending: list[Point] = []
    queued: set[str] = set()
    for p in runs:  # a configuration listed twice (repeated values) runs once
        if p.id not in finished and p.id not in queued:
            pending.append(p)
            queued.add(p.id)
    if groups is None:
        invalid = {p.id: err for p in pending if (err := validate_point(scenario, p.overrides)) is not None}
    else:  # the points were loaded by ensemble_groups
        invalid = {p.id: load_errors[p.id] for p in pending if p.id in load_errors}
    if pending and not finished and len(invalid) == len(pending):
        first = pending[0]
        raise SweepError(f"every point of the sweep is invalid; point {first.id} "
                         f"{json.dumps(first.overrides)}: {invalid[first.id]}")
    tasks_exist = any(p.id not in invalid for p in pending)
    client = _connect_dask(scheduler) if scheduler is not None and tasks_exist else None
    try:
        out.mkdir(parents=True, exist_ok=True)
        _check_sweep_json(out, plan)
    except BaseException:
        _close(client)
        raise

    n_workers = (os.cpu_count() or 1) if workers is None else workers
    bar = Progress(len(set(p.id for p in runs)), progress)
    counts = {"done": len(finished), "failed": sum(1 for i in finished if stored[i]["status"] == "failed"),
              "computed": 0}

    def on_result(point: Point, res: dict[str, Any]) -> None:
        status = res.get("status")
        if status not in ("ok", "failed"):
            return  # interrupted inside the worker: stays pending
        record = result_record(point, status, res.get("metrics"), res.get("error"))
        timing = {k: res[k] for k in ("wall_time_s", "cpu_time_s", "worker") if k in res}
        write_result(out, record, timing)
        counts["done"] += 1
        counts["computed"] += 1
        counts["failed"] += status == "failed"
        bar.update(counts["done"], counts["failed"])

    tasks = [(p, str((point_dir(out, p.id) / "bag").resolve())) for p in pending if p.id not in invalid]
    used: int | str = scheduler if scheduler is not None else min(n_workers, max(len(tasks), 1))
    interrupted = False
    t_compute = time.monotonic()
    try:
        for p in pending:
            if p.id in invalid:
                write_result(out, result_record(p, "failed", error=invalid[p.id], bag=False))
                counts["done"] += 1
                counts["computed"] += 1
                counts["failed"] += 1
        bar.update(counts["done"], counts["failed"])
        if tasks:
            scen = str(scenario.resolve())
            sound = str(plan.sound_transfer.resolve()) if plan.sound_transfer is not None else None
            if client is not None:
                _run_dask(scen, tasks, plan.metrics, client, on_result, sound)
            elif n_workers == 0:
                _run_inline(scen, tasks, plan.metrics, on_result, sound)
            else:
                _run_pool(scen, tasks, plan.metrics, int(used), on_result, sound)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        _close(client)
        compute_s = time.monotonic() - t_compute
        bar.close()
        json_path, csv_path, rows, trend = write_tables(plan, points, out, groups)
    plots: list[Path] = []
    note = ""
    try:
        from transmission_sim.sweep.plots import plot_metrics

        coords = {p.id: p.coords for p in points}
        plots, note = plot_metrics(plan, [{**r, "coords": coords[r["id"]]} for r in rows], out / "plots")
    except Exception as err:  # plots are a convenience; the tables are the result
        note = f"plotting failed: {type(err).__name__}: {err}"
    status = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "failed", "pending")}
    outcome = SweepOutcome(
        out=out, total=len(points), ok=status["ok"], failed=status["failed"], pending=status["pending"],
        computed=counts["computed"], reused=len(finished), wall_time_s=time.monotonic() - t_start,
        compute_time_s=compute_s, results_json=json_path, results_csv=csv_path, plots=tuple(plots),
        plot_note=note, interrupted=interrupted, workers=used, members=plan.ensemble, trend=tuple(trend),
    )
    if interrupted:
        if progress is not None:
            progress.write(outcome.to_text() + "\n")
        raise KeyboardInterrupt
    return outcome
