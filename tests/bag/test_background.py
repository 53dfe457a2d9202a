"""The writer thread of ``simulate`` (bag/background.py): the bag is byte-for-byte the one written
inline, in order; an error in the thread stops the writing where inline writing would have
stopped, reaches the producer with its own type and names its step; a housing estimator that
fails in the thread ends the offline bag at that step and says so, as it did when it ran inline."""

from __future__ import annotations

from pathlib import Path

import pytest

import transmission_sim.simulate as simulate_module
from transmission_sim.bag import TOPICS, BagReader, BagWriter, builders
from transmission_sim.bag.background import BackgroundWriter
from transmission_sim.bag.run_end import RUN_END_KEY, STEPS_RECORDED_KEY
from transmission_sim.model import load_scenario
from transmission_sim.model.housing import HousingError

ROOT = Path(__file__).resolve().parents[2]


def _raw(path: Path) -> list[tuple[str, int, bytes]]:
    with BagReader(path) as r:
        return [(t, ns, bytes(raw)) for t, ns, _, raw in r.raw_messages()]


def _write(path: Path, background: bool, fail_at: int | None = None) -> tuple[BackgroundWriter | None, bool]:
    """200 steps of two topics, inline or through the thread; the clock builder of step ``fail_at``
    raises. Returns the background writer and whether its error reached the producer."""

    def clock(k: int) -> object:
        if k == fail_at:
            raise ValueError(f"no clock for step {k}")
        return builders.clock_msg(k * 1000)

    surfaced = False
    with BagWriter(path) as w:
        for topic in ("/clock", "/engine/excitation"):
            w.add_topic(topic, TOPICS[topic])
        bg = BackgroundWriter(w, max_queued=4) if background else None
        try:
            for k in range(200):
                ex = (k, k * 1000, 1.0 + k, [3.0], [float(k)], [0.5])
                if bg is None:
                    w.write_message("/engine/excitation", k * 1000, builders.engine_excitation_msg(*ex))
                    w.write_message("/clock", k * 1000, clock(k))
                else:
                    bg.submit(k, "/engine/excitation", k * 1000, builders.engine_excitation_msg, *ex)
                    bg.submit(k, "/clock", k * 1000, clock, k)
        except ValueError:
            surfaced = True
        finally:
            if bg is not None:
                try:
                    bg.close()
                except ValueError:
                    surfaced = True
    return bg, surfaced


def test_background_bag_is_the_inline_bag(tmp_path):
    _write(tmp_path / "inline" / "bag", background=False)
    _write(tmp_path / "thread" / "bag", background=True)
    inline, thread = _raw(tmp_path / "inline" / "bag"), _raw(tmp_path / "thread" / "bag")
    assert len(inline) == 400 and inline == thread
    mcap = [(tmp_path / d / "bag" / "bag.mcap").read_bytes() for d in ("inline", "thread")]
    assert mcap[0] == mcap[1]  # the same records in the same chunks: the file itself is equal


def test_an_error_in_the_thread_stops_the_writing_there_and_reaches_the_producer(tmp_path):
    bg, surfaced = _write(tmp_path / "thread", background=True, fail_at=57)
    assert surfaced and bg is not None and bg.failed_step == 57
    msgs = _raw(tmp_path / "thread")
    # everything before the failing message, nothing after it: step 57's excitation, not its clock
    assert [t for t, _, _ in msgs].count("/clock") == 57
    assert [t for t, _, _ in msgs].count("/engine/excitation") == 58
    assert msgs[-1][0] == "/engine/excitation" and msgs[-1][1] == 57 * 1000


def test_housing_failure_in_the_thread_ends_the_bag_at_that_step(tmp_path, monkeypatch):
    real = simulate_module.build_housing

    def failing_housing(scenario, model):
        channel = real(scenario, model)
        process, calls = channel.process, [0]

        def process_or_fail(forces, bearing):
            calls[0] += 1
            if calls[0] == 31:  # step 30
                raise HousingError(Path("frf.yaml"), "forces", "non-finite force on input 'headset'")
            return process(forces, bearing)

        object.__setattr__(channel, "process", process_or_fail)
        return channel

    monkeypatch.setattr(simulate_module, "build_housing", failing_housing)
    scn = load_scenario(ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml", overrides={"run.duration_s": 0.2})
    with pytest.raises(HousingError, match="non-finite force"):
        simulate_module.simulate(scn, tmp_path / "bag")
    with BagReader(tmp_path / "bag") as r:
        custom = r.custom_data
        counts = {t: 0 for t in r.topics()}
        for t, _, _, _ in r.raw_messages():
            counts[t] += 1
    assert custom[RUN_END_KEY].startswith("failed at step 30") and custom[STEPS_RECORDED_KEY] == "30"
    assert counts["/housing/acceleration"] == 30 and counts["/driveline/state"] == 31  # as written inline
