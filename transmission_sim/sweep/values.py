"""Parameter value specifications: ``a,b,c``, ``start:stop:num``, ``log:start:stop:num``.

- ``a,b,c``: the listed values, each read as a YAML 1.2 scalar (``1e-3`` -> 0.001, ``exact`` ->
  the string ``"exact"``); one value alone is a list of one.
- ``start:stop:num``: ``num`` values evenly spaced from ``start`` to ``stop`` inclusive
  (``numpy.linspace``); ``num`` >= 1 (1 gives ``[start]``).
- ``log:start:stop:num``: ``num`` values evenly spaced in log10 from ``start`` to ``stop``
  inclusive (``numpy.geomspace``); ``start``, ``stop`` > 0.

Range values are rounded to 12 significant digits, so ``0:1:5`` is exactly
``[0.0, 0.25, 0.5, 0.75, 1.0]`` and ``log:1e-3:1e-1:3`` exactly ``[0.001, 0.01, 0.1]``; the
point ids (hashes of the values) then do not depend on floating-point noise.

For Latin-hypercube sampling a range is the continuous interval [start, stop] (log-uniform for
``log:``) and ``num`` only sets the grid used for linked values; a list is sampled by item.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from transmission_sim.sweep.errors import SweepError

__all__ = ["ValueSpec", "clean_float", "parse_values", "spec_from_yaml"]

SpecKind = Literal["list", "linear", "log"]


def clean_float(x: float) -> float:
    """``x`` rounded to 12 significant digits (removes linspace / logspace noise)."""
    return float(f"{float(x):.12g}")


@dataclass(frozen=True)
class ValueSpec:
    """A parsed value specification.

    Attributes:
        kind: ``"list"``, ``"linear"`` or ``"log"``.
        values: The grid values (for ranges: the ``num`` values of the range).
        text: The specification as written (for error messages and results).
        start, stop: Range ends (NaN for lists).
    """

    kind: SpecKind
    values: tuple[Any, ...]
    text: str
    start: float = math.nan
    stop: float = math.nan

    @property
    def numeric(self) -> bool:
        """True when every value is a number (not bool)."""
        return all(isinstance(v, int | float) and not isinstance(v, bool) for v in self.values)


def _number(text: str, what: str, arg: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise SweepError(f"{arg}: {what} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise SweepError(f"{arg}: {what} {text!r} is not finite")
    return value


def _count(text: str, arg: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise SweepError(f"{arg}: num {text!r} is not an integer") from None
    if n < 1:
        raise SweepError(f"{arg}: num must be >= 1, got {n}")
    return n


def parse_values(text: str, arg: str = "VALUES") -> ValueSpec:
    """Parse a value specification (module docstring).

    Args:
        text: ``a,b,c`` | ``start:stop:num`` | ``log:start:stop:num``.
        arg: What to name in errors, e.g. ``"--set run.duration_s=..."``.

    Raises:
        SweepError: Naming ``arg`` and the bad part.
    """
    import numpy as np

    from transmission_sim.model.yamlio import parse_scalar

    spec = str(text).strip()
    if not spec:
        raise SweepError(f"{arg}: empty value list")
    if ":" in spec:
        parts = [p.strip() for p in spec.split(":")]
        if parts[0].lower() == "log":
            if len(parts) != 4:
                raise SweepError(f"{arg}: bad log range {spec!r}: expected log:start:stop:num")
            start = _number(parts[1], "start", arg)
            stop = _number(parts[2], "stop", arg)
            num = _count(parts[3], arg)
            if not (start > 0.0 and stop > 0.0):
                raise SweepError(f"{arg}: log range {spec!r} needs start > 0 and stop > 0")
            grid = np.geomspace(start, stop, num)
            values = tuple(clean_float(v) for v in grid)
            return ValueSpec("log", values, spec, start, stop)
        if len(parts) != 3:
            raise SweepError(f"{arg}: bad range {spec!r}: expected start:stop:num or log:start:stop:num")
        start = _number(parts[0], "start", arg)
        stop = _number(parts[1], "stop", arg)
        num = _count(parts[2], arg)
        grid = np.linspace(start, stop, num)
        values = tuple(clean_float(v) for v in grid)
        return ValueSpec("linear", values, spec, start, stop)
    items = [p.strip() for p in spec.split(",")]
    if any(not p for p in items):
        raise SweepError(f"{arg}: empty item in value list {spec!r}")
    values = tuple(parse_scalar(p) for p in items)
    for p, v in zip(items, values, strict=True):
        if isinstance(v, float) and not math.isfinite(v):
            raise SweepError(f"{arg}: value {p!r} is not finite")
        if isinstance(v, dict | list):
            raise SweepError(f"{arg}: value {p!r} is not a scalar")
    return ValueSpec("list", values, spec)


def spec_from_yaml(raw: Any, arg: str) -> ValueSpec:
    """A study file's ``values``: a list of scalars, or a specification string / number."""
    if isinstance(raw, list):
        if not raw:
            raise SweepError(f"{arg}: empty value list")
        for v in raw:
            if isinstance(v, dict | list) or v is None:
                raise SweepError(f"{arg}: value {v!r} is not a scalar")
        return ValueSpec("list", tuple(raw), ",".join(str(v) for v in raw))
    if isinstance(raw, int | float) and not isinstance(raw, bool):
        return ValueSpec("list", (raw,), str(raw))
    if isinstance(raw, str):
        return parse_values(raw, arg)
    raise SweepError(f"{arg}: expected a list or a value specification string, got {raw!r}")
