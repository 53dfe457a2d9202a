"""The fixed-layout encoders write the bytes rosbags' serializer writes for the same message."""

from __future__ import annotations

import numpy as np
import pytest

from transmission_sim.bag import BagError, builders, encoders
from transmission_sim.bag.typestore import TOPICS, typestore

RNG = np.random.default_rng(7)


def _ros(msg, topic: str) -> bytes:
    return bytes(typestore().serialize_cdr(msg, TOPICS[topic]))


# names of every length mod 4 (string padding), an empty one and a non-ASCII one (UTF-8 bytes, not characters)
NAMES = ["a", "ab", "abc", "abcd", "", "Zahnrad_ü", "mesh_5"]


@pytest.mark.parametrize("n_bodies,n_couplings,n_meshes,samples", [(1, 1, 0, 1), (6, 9, 3, 20), (13, 25, 7, 10)])
def test_driveline_state_equals_rosbags(n_bodies: int, n_couplings: int, n_meshes: int, samples: int) -> None:
    bodies = [NAMES[i % len(NAMES)] + str(i) for i in range(n_bodies)]
    couplings = [NAMES[(i + 3) % len(NAMES)] for i in range(n_couplings)]
    meshes = [NAMES[(i + 1) % len(NAMES)] for i in range(n_meshes)]
    backlash, radius = RNG.random(n_meshes), RNG.random(n_meshes)
    enc = encoders.DrivelineStateEncoder(bodies, couplings, meshes, backlash, radius, 5e-5, samples)
    for step in (0, 1, 2**40 + 3):
        stamp = step * 1_000_000 + 17
        a, w = RNG.standard_normal(n_bodies), RNG.standard_normal(n_bodies)
        t, p = RNG.standard_normal(n_couplings), RNG.standard_normal(n_couplings)
        batch = [RNG.standard_normal((samples, n_meshes)) for _ in range(4)]
        got = enc(step, stamp, 0.125 * step, a, w, t, p, *batch)
        want = _ros(builders.driveline_state_msg(step, stamp, 0.125 * step, bodies, a, w, couplings, t, p, meshes,
                                                 backlash, radius, 5e-5, samples, *batch), "/driveline/state")
        assert got == want


@pytest.mark.parametrize("n_clutches,n_sleeves", [(0, 0), (2, 0), (0, 3), (4, 4)])
def test_tcu_command_equals_rosbags_also_with_empty_sequences(n_clutches: int, n_sleeves: int) -> None:
    clutches = tuple(NAMES[i] for i in range(n_clutches))
    sleeves = tuple(NAMES[-1 - i] + "s" for i in range(n_sleeves))
    enc = encoders.TcuCommandEncoder()
    for step, request in ((3, float("nan")), (4, -12.5)):
        cap, pos = RNG.random(n_clutches) * 500, RNG.random(n_sleeves) * 0.01
        got = enc(step, 10**9 * step + 1, request, 0.25, 3e5, clutches, cap, sleeves, pos)
        want = _ros(builders.tcu_command_msg(step, 10**9 * step + 1, request, 0.25, 3e5, dict(zip(clutches, cap)),
                                             dict(zip(sleeves, pos))), "/tcu/command")
        assert got == want


def test_engine_excitation_clock_bearings_housing_equal_rosbags() -> None:
    enc = encoders.EngineExcitationEncoder()
    for n in (0, 1, 3, 24, 1):  # a changed harmonic count gets its own layout
        o, a, p = RNG.random(n), RNG.random(n), RNG.random(n)
        assert enc(n, 5000 + n, 321.5, o, a, p) == _ros(builders.engine_excitation_msg(n, 5000 + n, 321.5, o, a, p),
                                                         "/engine/excitation")
    clock = encoders.ClockEncoder()
    for t in (0, 999_999_999, 1_000_000_000, 7_123_456_789):
        assert clock(t) == _ros(builders.clock_msg(t), "/clock")
    names = ["b1", "brg_two", "c"]
    f = RNG.standard_normal((10, 3, 3))
    assert encoders.BearingForcesEncoder(names, 1e-4, 10)(9, 77, f) == _ros(
        builders.bearing_forces_msg(9, 77, 1e-4, 10, names, f), "/driveline/bearing_forces")
    ch = ["p1_x", "p1_y", "p2_z"]
    acc = RNG.standard_normal((20, 3))
    for frf in ("", "synthetic_dct", "abcd"):
        assert encoders.HousingAccelerationEncoder(ch, 5e-5, 20, frf)(2, 78, acc) == _ros(
            builders.housing_acceleration_msg(2, 78, 5e-5, 20, ch, acc, frf), "/housing/acceleration")


def test_wrong_lengths_and_times_are_refused() -> None:
    enc = encoders.DrivelineStateEncoder(["a", "b"], ["c"], ["m"], [1e-4], [0.05], 1e-4, 2)
    ok = (np.zeros(2), np.zeros(2), np.zeros(1), np.zeros(1), np.zeros((2, 1)), np.zeros((2, 1)), np.zeros((2, 1)))
    enc(0, 0, 0.0, *ok, np.zeros((2, 1)))
    with pytest.raises(BagError, match="mesh_force_n has 3 elements, expected 2"):
        enc(0, 0, 0.0, *ok, np.zeros(3))
    with pytest.raises(BagError, match="angle_rad has 3 elements, expected 2"):
        enc(0, 0, 0.0, np.zeros(3), *ok[1:], np.zeros(2))
    with pytest.raises(BagError, match="negative time"):
        encoders.ClockEncoder()(-1)
    with pytest.raises(BagError, match="does not fit"):
        encoders.ClockEncoder()(2**31 * 10**9)
    with pytest.raises(BagError, match="not supported"):
        encoders.FixedLayout(TOPICS["/diagnostics"], {}, {})


def test_fixed_layouts_read_back_what_they_wrote_and_refuse_another_layout() -> None:
    enc = encoders.DrivelineStateEncoder(["a", "bb"], ["c"], ["m1", "m2"], [1e-4, 2e-4], [0.05, 0.06], 1e-4, 3)
    force = RNG.standard_normal((3, 2))
    data = enc(41, 7_000_000, 0.007, np.ones(2), np.ones(2), np.ones(1), np.ones(1), *[force] * 3, force * 2)
    step, got = enc.decode(data, "step", "mesh_force_n")
    assert step == 41 and np.array_equal(got.reshape(3, 2), force * 2)
    other = encoders.DrivelineStateEncoder(["a", "bc"], ["c"], ["m1", "m2"], [1e-4, 2e-4], [0.05, 0.06], 1e-4, 3)
    renamed = other(41, 7_000_000, 0.007, np.ones(2), np.ones(2), np.ones(1), np.ones(1), *[force] * 4)
    assert len(renamed) == len(data)  # same length, another body name: refused all the same
    with pytest.raises(BagError, match="does not match this run's layout"):
        enc.decode(renamed, "mesh_force_n")
    bearings = encoders.BearingForcesEncoder(["b1", "b2"], 1e-4, 3)
    f = RNG.standard_normal((3, 2, 3))
    step, got = bearings.decode(bearings(5, 10, f), "step", "force_n")
    assert step == 5 and np.array_equal(got.reshape(3, 2, 3), f)
