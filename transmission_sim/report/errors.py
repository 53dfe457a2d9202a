"""The one error class of the report layer."""

from __future__ import annotations

__all__ = ["ReportError"]


class ReportError(ValueError):
    """A report cannot be made; the message names the bag or output path and what is wrong.

    A ``ValueError`` so that the command line turns it into exit code 2 (bad input).
    """
