"""The one error class of the sweep layer."""

from __future__ import annotations

__all__ = ["SweepError"]


class SweepError(ValueError):
    """A sweep cannot be set up or run; the message names the argument, file, key or point.

    A ``ValueError`` so that the command line turns it into exit code 2 (bad input). Errors of
    single points are not raised: they are recorded in the point's result and the sweep goes on.
    """
