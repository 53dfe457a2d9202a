"""The one error class of :mod:`transmission_sim.model`."""

from __future__ import annotations

__all__ = ["ModelError"]


class ModelError(Exception):
    """Any invalid model, scenario, schedule or simulator argument.

    ``str(err)`` is ``"<file>: <key path>: <what is wrong>"``, e.g.
    ``"config/models/x.yaml: couplings[2].body_b: unknown body 'foo' (bodies: flywheel, hub)"``.
    The three parts are also kept as attributes so callers can re-format them.
    """

    def __init__(self, file: object, key: str, what: str) -> None:
        self.file = str(file)
        self.key = key
        self.what = what
        super().__init__(f"{self.file}: {key}: {what}")
