"""The one error class of the analysis layer."""

from __future__ import annotations

__all__ = ["AnalysisError"]


class AnalysisError(Exception):
    """A bag cannot be analysed; the message names the bag path and what is wrong."""
