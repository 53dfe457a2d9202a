"""Realtime pacing: deadlines, jitter, overruns and the two late-step policies, on a fake clock.

Expected values are worked out by hand from the definitions in nodes/pacing.py.
"""

import pytest

from transmission_sim.nodes.pacing import RealtimePacer


def test_on_time_steps_have_no_jitter_and_real_time_factor_one():
    p = RealtimePacer(period_s=0.001, n_steps=4)
    p.start(10.0)
    for k in range(4):
        p.begin_step(k, 10.0 + k * 0.001)
        p.end_step(k, 10.0 + k * 0.001 + 0.0004)   # 0.4 ms of work in a 1 ms period
    s = p.summary()
    assert (s.steps, s.overruns, s.dropped_deadlines) == (4, 0, 0)
    assert s.jitter_max_ms == pytest.approx(0.0, abs=1e-9)
    # 4 ms of sim time over the wall span from 10.0 to the end of the last step, 10.0034 s
    assert s.real_time_factor == pytest.approx(0.004 / 0.0034)


def test_catch_up_keeps_absolute_deadlines():
    p = RealtimePacer(period_s=0.001, n_steps=3, policy="catch_up")
    p.start(0.0)
    p.begin_step(0, 0.0)
    p.end_step(0, 0.0035)          # 3.5 ms: ends after deadlines 1, 2 and 3 -> one overrun
    p.begin_step(1, 0.0035)        # 2.5 ms late
    p.end_step(1, 0.0036)          # still after deadline 2 (2 ms) -> overrun
    assert p.deadline(2) == pytest.approx(0.002)
    p.begin_step(2, 0.0036)        # 1.6 ms late
    p.end_step(2, 0.0037)          # after deadline 3 (3 ms) -> overrun
    s = p.summary()
    assert s.overruns == 3 and s.dropped_deadlines == 0
    assert s.jitter_max_ms == pytest.approx(2.5)


def test_drop_re_anchors_after_more_than_one_period_late():
    p = RealtimePacer(period_s=0.001, n_steps=3, policy="drop")
    p.start(0.0)
    p.begin_step(0, 0.0)
    p.end_step(0, 0.0035)
    p.begin_step(1, 0.0035)        # 2.5 ms late: two whole periods missed -> dropped, 0.5 ms late left
    assert p.dropped_deadlines == 2
    assert p.deadline(1) == pytest.approx(0.003)
    assert p.deadline(2) == pytest.approx(0.004)
    p.end_step(1, 0.0036)          # before the new deadline 2 (4 ms): no overrun
    s = p.summary()
    assert s.overruns == 1 and s.jitter_max_ms == pytest.approx(0.5)


def test_unknown_policy_is_refused():
    with pytest.raises(ValueError, match="late-step policy"):
        RealtimePacer(0.001, 1, policy="skip")  # type: ignore[arg-type]


def test_step_time_is_begin_to_end_of_each_step():
    p = RealtimePacer(period_s=0.001, n_steps=100)
    p.start(0.0)
    for k in range(100):
        work = 0.0009 if k == 50 else 0.0002   # one slow step among 99 of 0.2 ms
        p.begin_step(k, k * 0.001)
        p.end_step(k, k * 0.001 + work)
    s = p.summary()
    assert s.step_max_ms == pytest.approx(0.9)
    # numpy's linear percentile: the 99th of 99 x 0.2 and one 0.9 lies 0.01 of the way up to 0.9
    assert s.step_p99_ms == pytest.approx(0.2 + 0.01 * 0.7)


def test_scheduled_input_of_step_k_is_taken_at_step_k():
    from transmission_sim.nodes.pacing import take_input

    queue = {3: "m3", 4: "m4", 5: "m5", 7: "m7"}   # published ahead of the clock
    assert take_input(queue, 4, any_step=False) == "m4"
    assert queue == {5: "m5", 7: "m7"}             # 3 and 4 consumed, the future kept
    assert take_input(queue, 4, any_step=False) is None   # nothing new for step 4: hold
    assert take_input(queue, 6, any_step=False) == "m5"   # 6 missing: the newest before it (late)
    assert queue == {7: "m7"}


def test_external_command_is_the_newest_whatever_its_step():
    from transmission_sim.nodes.pacing import take_input

    queue = {10: "a", 900: "b"}
    assert take_input(queue, 3, any_step=True) == "b" and queue == {}
    assert take_input(queue, 4, any_step=True) is None


def test_sources_publish_ahead_without_repeats_and_stop_at_the_last_step():
    from transmission_sim.nodes.pacing import steps_to_publish

    assert list(steps_to_publish(-1, 0, 3, 100)) == [0, 1, 2, 3]
    assert list(steps_to_publish(3, 1, 3, 100)) == [4]            # /clock 1: only step 4 is new
    assert list(steps_to_publish(4, 10, 3, 100)) == [10, 11, 12, 13]   # a gap in /clock: from its step
    assert list(steps_to_publish(97, 97, 3, 100)) == [98, 99]
    assert list(steps_to_publish(-1, 5, 0, 100)) == [5]           # no lead: the clock's own step
