"""transmission_sim benchmarks: ``make bench`` = ``tools/ros_env.sh python benchmarks/run.py --out benchmarks/results``.

Benchmarks (see each module's docstring and docs/benchmarks.md):

  kernel   RK4 substeps/s through Simulator.step, both contact forms, dt 1e-5 / 1e-6 s
  lsoda    speed-up against scipy LSODA (plain-Python rhs of the same model) at matched accuracy
  ros      lockstep steps/s and real-time factor, every node its own process, recording on
  startup  numba start-up, cold (empty cache) and warm (filled cache), in subprocesses
  contact  exact vs smoothed contact: per-mesh indices against sigma_1 and dt (own table)
  sweep    parameter-sweep throughput, 2 workers against 1
  shifting dct_upshift_1_to_4 real-time factor (integrator alone, all nodes); seed 003 sweep time
  latency  external-TCU latency (command published -> first /driveline/state reflecting it), DCT
  housing  housing estimator cost per 1 ms step, 16 bearings x 3 directions -> 3 outputs, 8192 taps
  fmu      FMU communication step (FMPy's FMI 2 binding) against Simulator.step, default and DCT upshift

Every benchmark warms its kernels up before timing. Prints one aligned table (name, value, unit,
floor, pass/fail) and writes ``<out>/bench.json``. Floors are reported, never asserted: the exit
code is 0 whenever every benchmark ran (1 if one raised).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import traceback
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import BenchResult, Row, jsonable, loadavg, machine_info, utc_now  # noqa: E402

NAMES = ("kernel", "lsoda", "ros", "realtime", "latency", "startup", "contact", "sweep", "shifting", "housing", "fmu",
         "pipeline")


def _runner(name: str, args: argparse.Namespace):
    if name == "kernel":
        import bench_kernel

        return lambda: bench_kernel.run(args.quick)
    if name == "lsoda":
        import bench_lsoda

        return lambda: bench_lsoda.run(args.quick)
    if name == "ros":
        import bench_ros

        return lambda: bench_ros.run(args.quick, args.domain_id)
    if name == "startup":
        import bench_startup

        return lambda: bench_startup.run(args.quick)
    if name == "realtime":
        import bench_realtime

        return lambda: bench_realtime.run(args.quick, args.domain_id)
    if name == "latency":
        import bench_latency

        return lambda: bench_latency.run(args.quick, args.domain_id)
    if name == "housing":
        import bench_housing

        return lambda: bench_housing.run(args.quick)
    if name == "shifting":
        import bench_shifting

        return lambda: bench_shifting.run(args.quick, args.domain_id)
    if name == "pipeline":
        import bench_pipeline

        return lambda: bench_pipeline.run(args.quick, args.domain_id)
    if name == "fmu":
        import bench_fmu

        return lambda: bench_fmu.run(args.quick)
    if name == "sweep":
        import bench_sweep

        return lambda: bench_sweep.run(args.quick)
    import bench_contact

    return lambda: bench_contact.run(args.quick)


def _fmt_value(x: float) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    ax = abs(x)
    if ax >= 1e5:
        return f"{x:,.0f}"
    if ax >= 100:
        return f"{x:.1f}"
    if ax >= 0.01 or ax == 0:
        return f"{x:.3f}"
    return f"{x:.3g}"


def table(rows: list[Row]) -> str:
    head = ["benchmark", "value", "unit", "floor", "pass/fail"]
    cells = [[r.name, _fmt_value(r.value), r.unit, "-" if r.floor is None else _fmt_value(r.floor),
              "-" if r.passed is None else ("pass" if r.passed else "FAIL")] for r in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells)) if cells else len(h) for i, h in enumerate(head)]

    def line(c: list[str]) -> str:
        return "  ".join(x.rjust(w) if i in (1, 3) else x.ljust(w) for i, (x, w) in enumerate(zip(c, widths))).rstrip()

    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(c) for c in cells])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results",
                    help="directory for bench.json (default benchmarks/results)")
    ap.add_argument("--only", default="", help=f"comma-separated subset of: {', '.join(NAMES)}")
    ap.add_argument("--quick", action="store_true", help="shorter durations (smoke test, < 2 min)")
    ap.add_argument("--domain-id", type=int, default=None,
                    help="ROS_DOMAIN_ID of the ros benchmark (default $ROS_DOMAIN_ID, else the launcher's)")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.only.split(",") if n.strip()] or list(NAMES)
    unknown = [n for n in names if n not in NAMES]
    if unknown:
        print(f"run.py: --only: unknown benchmark(s) {', '.join(unknown)} (choices: {', '.join(NAMES)})",
              file=sys.stderr)
        return 2

    report = {"started": utc_now(), "quick": args.quick, "only": names, "machine": machine_info(),
              "loadavg_start": loadavg(), "benchmarks": {}, "errors": {}}
    t_all = time.monotonic()
    rows: list[Row] = []
    texts: list[str] = []
    for name in names:
        print(f"[bench] {name} ...", flush=True)
        t0 = time.monotonic()
        try:
            res: BenchResult = _runner(name, args)()
        except Exception as err:  # noqa: BLE001 - report and go on with the others
            traceback.print_exc()
            report["errors"][name] = f"{type(err).__name__}: {err}"
            rows.append(Row(f"{name}: ERROR ({type(err).__name__})", float("nan"), "-"))
            continue
        elapsed = time.monotonic() - t0
        print(f"[bench] {name} done in {elapsed:.1f} s", flush=True)
        rows += res.rows
        if res.text:
            texts.append(res.text)
        report["benchmarks"][name] = {"elapsed_s": elapsed, "rows": [r.to_dict() for r in res.rows], **res.data}
    report["loadavg_end"] = loadavg()
    report["total_s"] = time.monotonic() - t_all
    report["table"] = [r.to_dict() for r in rows]

    m = report["machine"]
    print()
    print(f"machine: {m['nproc']} CPUs ({m['cpu_model']}), python {m['python']}, numba {m['numba']}; "
          f"load average start {report['loadavg_start']}, end {report['loadavg_end']}; "
          f"{'quick' if args.quick else 'full'} run, {report['total_s']:.0f} s")
    print(table(rows))
    for t in texts:
        print()
        print(t)
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "bench.json"
    path.write_text(json.dumps(jsonable(report), indent=2, allow_nan=False) + "\n")
    print(f"\nwrote {path}")
    return 1 if report["errors"] else 0


if __name__ == "__main__":
    sys.exit(main())
