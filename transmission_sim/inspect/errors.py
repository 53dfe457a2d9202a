"""The error classes of the inspection tools."""

from __future__ import annotations

__all__ = ["InspectError", "NoMessageError"]


class InspectError(ValueError):
    """Bad input to an inspection command: unknown topic, type or field path.

    A ``ValueError``, so ``transmission-sim`` turns it into exit code 2; the message names the
    topic (and the field or type) and fits on one line.
    """


class NoMessageError(RuntimeError):
    """The topic exists but no message arrived within the wait (exit code 1)."""
