"""How a run ended, kept in its bag: ``custom_data`` keys of ``metadata.yaml``.

Written by the recorder node (``transmission-sim run``) and by ``simulate`` when they finalize a
bag; read by ``indices`` and ``report`` (one line on stderr for a run that did not complete) and by
the launcher (a recorder that ended early fails the run). Bags written before these keys existed
have none: :func:`incomplete_note` says nothing about them.
"""

from __future__ import annotations

from typing import Final

__all__ = ["COMPLETE", "RUN_END_KEY", "STEPS_PLANNED_KEY", "STEPS_RECORDED_KEY", "incomplete_note", "run_end_data"]

RUN_END_KEY: Final = "transmission_sim.run_end"
"""``complete``, or what ended the run early (``stopped by SIGTERM``, ``failed: ...``)."""
STEPS_RECORDED_KEY: Final = "transmission_sim.steps_recorded"
"""Exchange steps recorded whole (every step topic up to that step), decimal."""
STEPS_PLANNED_KEY: Final = "transmission_sim.steps_planned"
"""Exchange steps the run was to make (``run.duration_s / run.exchange_step_s``); -1 = open-ended."""
COMPLETE: Final = "complete"


def run_end_data(end: str, recorded: int, planned: int) -> dict[str, str]:
    """The three ``custom_data`` entries of a run that ended as ``end`` after ``recorded`` of
    ``planned`` steps."""
    return {RUN_END_KEY: end, STEPS_RECORDED_KEY: str(int(recorded)), STEPS_PLANNED_KEY: str(int(planned))}


def incomplete_note(custom: dict[str, str]) -> str | None:
    """One line when the bag's run did not complete (how it ended, steps recorded of planned);
    None for a complete run (an open-ended recording stopped on purpose is complete) or a bag
    without these keys."""
    end = custom.get(RUN_END_KEY)
    if end is None or end == COMPLETE:
        return None
    recorded = custom.get(STEPS_RECORDED_KEY, "?")
    planned = custom.get(STEPS_PLANNED_KEY, "?")
    of = "" if planned == "-1" else f" of {planned}"
    return f"the run did not complete ({end}): {recorded}{of} steps recorded"
