"""The scenario a bag was run from, loaded back from its metadata.yaml ``custom_data``.

``simulate`` and the recorder of ``run`` store the scenario file and the command-line overrides
(``simulate.run_metadata``); what the series of a bag do not carry (the engine body, the model's
synchronizers) comes from loading that file again with those overrides. The file is read as it
is now: a scenario edited or moved since the run gives what it says now, or an error.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Final

from transmission_sim.analysis.errors import AnalysisError

__all__ = ["OVERRIDES_KEY", "SCENARIO_PATH_KEY", "scenario_of_bag"]

SCENARIO_PATH_KEY: Final = "transmission_sim.scenario_path"
"""``custom_data`` key: the scenario YAML the run was made from (absolute path)."""
OVERRIDES_KEY: Final = "transmission_sim.overrides"
"""``custom_data`` key: the run's overrides as a JSON object (dotted path -> value)."""


def scenario_of_bag(path: Path, custom: Mapping[str, str], needed_for: str) -> Any:
    """Load the scenario named in a bag's ``custom_data``, with the run's overrides.

    Args:
        path: The bag (named in the messages).
        custom: Its metadata.yaml ``custom_data``.
        needed_for: What the scenario is read for, e.g. ``"no model given"`` (in the message).

    Raises:
        AnalysisError: No scenario is named, the overrides are not JSON, or the scenario does not
            load (moved, changed, invalid).
    """
    scn = custom.get(SCENARIO_PATH_KEY)
    if not scn:
        raise AnalysisError(f"{path}: {needed_for} and metadata.yaml names no scenario "
                            f"(custom_data {SCENARIO_PATH_KEY})")
    from transmission_sim.model.scenario import load_scenario

    try:
        overrides = json.loads(custom.get(OVERRIDES_KEY, "{}") or "{}")
        return load_scenario(scn, overrides or None)
    except Exception as err:  # ModelError, OSError, ValueError: the scenario moved or changed
        raise AnalysisError(f"{path}: cannot load the scenario {scn!r} it was run from: {err}") from err
