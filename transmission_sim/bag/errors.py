"""The one error class of the bag layer."""

from __future__ import annotations

__all__ = ["BagError"]


class BagError(Exception):
    """Any failure to locate message definitions, write, or read a bag.

    The message names the path (and topic, where one is involved) and what is wrong.
    """
