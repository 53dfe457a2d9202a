"""A/B of the kernel against another commit, in one process: ``Simulator.step`` substeps per second
of the working tree and of ``REV`` (default ``HEAD``), interleaved in bursts so both see the same
machine load. Machines of this kind differ about 3x in speed and are noisy within a run; only the
ratio of one run means something.

Usage: tools/ros_env.sh python benchmarks/ab_kernel.py [REV] [--bursts N] [--json FILE]

``REV``'s ``transmission_sim`` is checked out into a temporary git worktree and imported as the
package ``ab_base`` (``model/`` uses relative imports only). Cases: the seed 004 default scenario
with smoothed contact (the plain RK4 path) and ``dct_upshift_1_to_4`` (event-located path).

Limit: both kernels must not pass the same kind of named-tuple records. Against ``HEAD~1`` of
the records layout (both trees with ``model/arrays.py``) the working tree measured 0.11 of its
own speed in the same process (alone it runs at full speed): numba's dispatch mixes the two
packages' record types. Such a ``REV`` is refused (exit 2); compare those in separate processes.
"""

from __future__ import annotations

import argparse
import importlib
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import machine_info  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = (("mt_rattle_3rd_overdrive", {"run.contact": "smoothed"}), ("dct_upshift_1_to_4", {}))
STEPS_PER_BURST = 200


def _sim(mod, name: str, overrides: dict):
    scn = mod.load_scenario(ROOT / "config" / "scenarios" / f"{name}.yaml", overrides=overrides)
    return scn, mod.build_simulator(scn, mod.compile_scenario(scn))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", nargs="?", default="HEAD")
    ap.add_argument("--bursts", type=int, default=10)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / "wt"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(wt), a.rev], check=True)
        try:
            if (wt / "transmission_sim" / "model" / "arrays.py").exists():
                print(f"ab_kernel: {a.rev} already has model/arrays.py: one process cannot hold both record "
                      f"layouts (module docstring); compare in separate processes", file=sys.stderr)
                return 2
            (Path(tmp) / "pkg").mkdir()
            (Path(tmp) / "pkg" / "ab_base").symlink_to(wt / "transmission_sim")
            sys.path.insert(0, str(Path(tmp) / "pkg"))
            base = importlib.import_module("ab_base.model")
            new = importlib.import_module("transmission_sim.model")
            rows = []
            cpu = machine_info().get("cpu_model") or "unknown CPU"
            print(f"CPU: {cpu}; absolute figures compare only within this run, the ratio is the result")
            for name, ov in CASES:
                sims = {"base": _sim(base, name, ov), "new": _sim(new, name, ov)}
                best = dict.fromkeys(sims, 0.0)
                k0 = dict.fromkeys(sims, 0)
                for burst in range(a.bursts):
                    for who in ("base", "new") if burst % 2 == 0 else ("new", "base"):
                        scn, sim = sims[who]
                        t0 = time.perf_counter()
                        for k in range(k0[who], k0[who] + STEPS_PER_BURST):
                            sim.step(scn.engine_input(k, k * sim.exchange_step_s), None)
                        dt = time.perf_counter() - t0
                        k0[who] += STEPS_PER_BURST
                        best[who] = max(best[who], STEPS_PER_BURST * sim.substeps_per_step / dt)
                rows.append({"case": name, "base_substeps_s": best["base"], "new_substeps_s": best["new"],
                             "ratio": best["new"] / best["base"]})
                print(f"{name:28s} {a.rev}: {best['base']:>10,.0f}  working tree: {best['new']:>10,.0f} substeps/s"
                      f"  ratio {best['new'] / best['base']:.3f}  (best of {a.bursts} interleaved bursts)")
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], check=False)
    if a.json:
        a.json.write_text(json.dumps({"rev": a.rev, "cpu": cpu, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
