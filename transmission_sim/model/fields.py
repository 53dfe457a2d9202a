"""Typed, bounds-checked reading of one YAML mapping (shared by the schema and scenario loaders).

A :class:`Fields` wraps one mapping plus where it came from (file and key path), hands out typed
values and, in :meth:`Fields.done`, rejects every key that nobody asked for.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .errors import ModelError

__all__ = ["Asked", "Fields", "MISSING"]


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()


@dataclass(frozen=True)
class Asked:
    """One key a :class:`Fields` reader asked for: where (``path``, ``name``), what (``kind``:
    number, integer, string, boolean, choice, sequence, mapping, any), whether it is required, its
    default and its bounds / choices (``gt``, ``ge``, ``le``, ``choices``)."""

    path: str
    name: str
    kind: str
    required: bool
    default: Any
    bounds: dict[str, Any]


class Fields:
    """Reader over one mapping at ``file`` / ``path`` (e.g. ``couplings[2]``).

    ``log``, if given, receives one :class:`Asked` per key read (the reader's own description of
    the keys it accepts; ``model/yaml_schema.py`` builds the JSON Schema from it). Nested readers
    (``sub``, ``item``) share the log."""

    def __init__(self, raw: object, file: object, path: str, log: list[Asked] | None = None) -> None:
        if not isinstance(raw, Mapping):
            raise ModelError(file, path or "<root>", f"expected a mapping, got {type(raw).__name__}")
        self.raw: Mapping[str, Any] = raw
        self.file = file
        self.path = path
        self.log = log
        self._used: set[str] = set()

    def _ask(self, name: str, kind: str, default: Any, **bounds: Any) -> None:
        if self.log is not None:
            given = {k: v for k, v in bounds.items() if v is not None}
            self.log.append(Asked(self.path, name, kind, default is MISSING, None if default is MISSING else default, given))

    def key(self, name: str) -> str:
        """Full key path of ``name``."""
        return f"{self.path}.{name}" if self.path else name

    def error(self, name: str, what: str) -> ModelError:
        """A :class:`ModelError` about key ``name`` of this mapping."""
        return ModelError(self.file, self.key(name), what)

    def has(self, name: str) -> bool:
        self._ask(name, "any", None)  # asked whether it is there: optional
        return name in self.raw

    def get(self, name: str, default: Any = MISSING) -> Any:
        """Raw value of ``name``; a missing required key (no default) is an error."""
        self._ask(name, "any", default)
        return self._get(name, default)

    def _get(self, name: str, default: Any = MISSING) -> Any:
        self._used.add(name)
        if name not in self.raw:
            if default is MISSING:
                raise self.error(name, "required key is missing")
            return default
        return self.raw[name]

    def number(
        self,
        name: str,
        default: Any = MISSING,
        *,
        gt: float | None = None,
        ge: float | None = None,
        le: float | None = None,
        finite: bool = True,
    ) -> float:
        """A float with optional bounds; ints are accepted, bools and strings are not."""
        self._ask(name, "number", default, gt=gt, ge=ge, le=le)
        value = self._get(name, default)
        if value is default and default is not MISSING:
            return value  # type: ignore[no-any-return]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"expected a number, got {value!r}")
        value = float(value)
        if finite and not math.isfinite(value):
            raise self.error(name, f"must be finite, got {value!r}")
        if gt is not None and not value > gt:
            raise self.error(name, f"must be > {gt:g}, got {value:g}")
        if ge is not None and not value >= ge:
            raise self.error(name, f"must be >= {ge:g}, got {value:g}")
        if le is not None and not value <= le:
            raise self.error(name, f"must be <= {le:g}, got {value:g}")
        return value

    def integer(self, name: str, default: Any = MISSING, *, ge: int | None = None) -> int:
        self._ask(name, "integer", default, ge=ge)
        value = self._get(name, default)
        if value is default and default is not MISSING:
            return value  # type: ignore[no-any-return]
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise self.error(name, f"expected an integer, got {value!r}")
        if ge is not None and value < ge:
            raise self.error(name, f"must be >= {ge}, got {value}")
        return int(value)

    def string(self, name: str, default: Any = MISSING) -> str:
        self._ask(name, "string", default)
        value = self._get(name, default)
        if value is default and default is not MISSING:
            return value  # type: ignore[no-any-return]
        if not isinstance(value, str) or not value:
            raise self.error(name, f"expected a non-empty string, got {value!r}")
        return value

    def boolean(self, name: str, default: Any = MISSING) -> bool:
        self._ask(name, "boolean", default)
        value = self._get(name, default)
        if not isinstance(value, bool):
            raise self.error(name, f"expected true or false, got {value!r}")
        return value

    def choice(self, name: str, choices: Sequence[str], default: Any = MISSING) -> str:
        self._ask(name, "choice", default, choices=tuple(choices))
        value = self._get(name, default)
        if value is default and default is not MISSING:
            return value  # type: ignore[no-any-return]
        if value not in choices:
            raise self.error(name, f"unknown value {value!r} (choices: {', '.join(choices)})")
        return str(value)

    def sequence(self, name: str, default: Any = MISSING) -> list[Any]:
        self._ask(name, "sequence", default)
        value = self._get(name, default)
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.error(name, f"expected a list, got {type(value).__name__}")
        return value

    def sub(self, name: str, default: Any = MISSING) -> Fields:
        """A :class:`Fields` over the nested mapping ``name``."""
        self._ask(name, "mapping", default)
        value = self._get(name, default)
        if value is None:
            value = {}
        return Fields(value, self.file, self.key(name), self.log)

    def item(self, name: str, index: int, raw: object) -> Fields:
        """A :class:`Fields` over item ``index`` (``raw``) of the list at key ``name``."""
        return Fields(raw, self.file, f"{self.key(name)}[{index}]", self.log)

    def done(self) -> None:
        """Reject every key that was not read."""
        unknown = [k for k in self.raw if k not in self._used]
        if unknown:
            known = ", ".join(sorted(self._used))
            raise self.error(str(unknown[0]), f"unknown key (known keys: {known})")
