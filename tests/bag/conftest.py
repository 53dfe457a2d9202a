"""Fixtures for the bag tests: one message of known values per topic, and a bag holding them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from transmission_sim.bag import TOPICS, BagWriter, builders, typestore

STEP_NS = 1_000_000


def sample_messages(k: int) -> dict[str, Any]:
    """Return {topic: rosbags message} for exchange step k, with values that depend on k."""
    t0 = k * STEP_NS
    return {
        "/clock": builders.clock_msg(t0),
        "/engine/excitation": builders.engine_excitation_msg(
            k, t0, 120.0 + k, [3.0, 6.0], [40.0, 10.0 + k], [0.0, 0.5]
        ),
        "/tcu/command": builders.tcu_command_msg(
            k, t0, float("nan"), 0.2, 1.5e5, clutches={"c1": 300.0 + k}, sleeves={"s1": 0.004}
        ),
        "/driveline/state": builders.driveline_state_msg(
            k,
            t0,
            (k + 1) * 1e-3,
            ["flywheel", "hub", "output"],
            [0.1 * k, 0.2, 0.3],
            [99.0, 98.5, 30.25],
            ["clutch", "headset"],
            [150.0, -3.5],
            [1.25, 0.0],
            ["headset"],
            [5.0e-5],
            [0.0375],
            5.0e-4,
            2,
            np.array([[1e-5 * k], [2e-5]]),
            [0.01, -0.02],
            [3.0, 4.0],
            [500.0, 0.0],
        ),
        "/driveline/bearing_forces": builders.bearing_forces_msg(
            k, t0, 5.0e-4, 2, ["b1"], np.arange(6.0).reshape(2, 1, 3) + k
        ),
        "/housing/acceleration": builders.housing_acceleration_msg(
            k, t0, 5.0e-4, 2, ["p1_x", "p1_y"], np.array([[0.1, 0.2], [0.3, 0.4 + k]]),
            "synthetic_mt_housing",
        ),
        "/diagnostics": builders.diagnostic_array_msg(
            t0,
            [builders.diagnostic_status("driveline", 1, "late inputs", "sim", {"late": str(k)})],
        ),
    }


N_STEPS = 3


@pytest.fixture
def samples() -> Any:
    """The :func:`sample_messages` function (test modules do not import each other)."""
    return sample_messages


@pytest.fixture
def bag_path(tmp_path: Path) -> Path:
    """A bag with N_STEPS steps of every topic: even steps via write_message, odd via write()."""
    path = tmp_path / "run"
    store = typestore()
    with BagWriter(path) as w:
        for topic in TOPICS:
            w.add_topic(topic)
        w.set_custom_data("scenario", "unit_test")
        for k in range(N_STEPS):
            for topic, msg in sample_messages(k).items():
                if k % 2 == 0:
                    w.write_message(topic, k * STEP_NS, msg)
                else:
                    w.write(topic, k * STEP_NS, bytes(store.serialize_cdr(msg, TOPICS[topic])))
    return path
