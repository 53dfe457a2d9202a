"""Cost of HousingEstimator.process per exchange step (not a test; run it directly).

    tools/ros_env.sh python benchmarks/housing_process.py [samples_per_step] [taps]

Shipped FRF set (3 meshes x 3 channels), 20 kHz; warms up first, reports the best of 7 repeats.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from transmission_sim.model.housing import HousingEstimator, load_frf_set  # noqa: E402

SHIPPED = Path(__file__).resolve().parents[1] / "config" / "frf" / "synthetic_mt_housing.yaml"


def main() -> None:
    batch = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    taps = int(sys.argv[2]) if len(sys.argv) > 2 else 2048
    frf = load_frf_set(SHIPPED)
    est = HousingEstimator(frf, frf.inputs, 5e-5, taps=taps)
    forces = 3000.0 + 100.0 * np.random.default_rng(0).standard_normal((batch, 3))
    out = np.empty((batch, 3))
    for _ in range(200):  # warm-up
        est.process(forces, out=out)
    number = 2000
    best = min(timeit.repeat(lambda: est.process(forces, out=out), number=number, repeat=7)) / number
    best_alloc = min(timeit.repeat(lambda: est.process(forces), number=number, repeat=7)) / number
    print(f"process(): batch {batch} x 3 inputs -> 3 outputs, taps {taps}: "
          f"{best * 1e6:.1f} us/call with out=, {best_alloc * 1e6:.1f} us/call allocating "
          f"({best / (batch * 5e-5) * 100:.1f} % of real time at 20 kHz)")


if __name__ == "__main__":
    main()
