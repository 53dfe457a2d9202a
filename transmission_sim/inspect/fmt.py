"""Decoded messages -> YAML-ish text; field paths; summaries of long arrays. Pure, no ROS import.

Works on rclpy message objects (``get_fields_and_field_types()``) and on rosbags message
dataclasses alike. The text is the block style of ``ros2 topic echo`` (``key: value``, nested
messages indented by two spaces, lists of messages as ``- `` items), except that arrays of
scalars are written inline as flow lists, and an array longer than ``max_items`` is summarized::

    mesh_force_n: [-12.5, -12.4, -12.3, -12.1, ..., 3.2, 3.3]  # 60 values, min -12.5, max 3.3

Field paths (``--field``) are dotted names with optional indices: ``speed_rad_s``,
``header.stamp.sec``, ``status[0].values``, ``status[0].values[1].value``, ``mesh_force_n[-1]``.
"""

from __future__ import annotations

import array
import dataclasses
import math
import re
from collections.abc import Sequence
from typing import Any

from transmission_sim.inspect.errors import InspectError

__all__ = ["DEFAULT_MAX_ITEMS", "field_names", "format_value", "parse_path", "select"]

DEFAULT_MAX_ITEMS = 16
"""Arrays with more elements than this are summarized unless ``--full``."""

_HEAD = 6  # elements shown at the start of a summarized array
_TAIL = 2  # ... and at its end

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(-?\d+)\]|(\.)")


def field_names(msg: Any) -> list[str]:
    """Field names of a message object in definition order; [] for a non-message."""
    getter = getattr(msg, "get_fields_and_field_types", None)
    if getter is not None:
        return list(getter())
    if dataclasses.is_dataclass(msg) and not isinstance(msg, type):
        return [f.name for f in dataclasses.fields(msg) if not f.name.startswith("_")]
    return []


def is_message(value: Any) -> bool:
    return bool(field_names(value))


def parse_path(path: str) -> list[str | int]:
    """``"status[0].values"`` -> ``["status", 0, "values"]``.

    Raises:
        InspectError: The path is empty or malformed.
    """
    tokens: list[str | int] = []
    pos = 0
    expect_name = True
    text = path.strip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise InspectError(f"--field {path!r}: cannot parse at {text[pos:]!r} (expected name, [index] or '.')")
        name, index, dot = m.groups()
        if name is not None:
            if not expect_name:
                raise InspectError(f"--field {path!r}: missing '.' before {name!r}")
            tokens.append(name)
            expect_name = False
        elif index is not None:
            if not tokens:
                raise InspectError(f"--field {path!r}: an index needs a field before it")
            tokens.append(int(index))
        else:
            if expect_name:
                raise InspectError(f"--field {path!r}: unexpected '.'")
            expect_name = True
        pos = m.end()
    if not tokens or expect_name:
        raise InspectError(f"--field {path!r}: empty or ends with '.'")
    return tokens


def select(msg: Any, path: str, what: str = "message") -> Any:
    """The value at field path ``path`` of ``msg``; ``what`` names the topic in errors.

    Raises:
        InspectError: A name is not a field, or an index is out of range / not on an array.
    """
    value = msg
    walked = ""
    for token in parse_path(path):
        if isinstance(token, str):
            names = field_names(value)
            if token not in names:
                kind = type(value).__name__
                known = ", ".join(names) if names else "none: not a message"
                raise InspectError(f"{what}: --field {path!r}: {kind} has no field {token!r} (fields: {known})")
            value = getattr(value, token)
            walked = f"{walked}.{token}" if walked else token
        else:
            if not _is_sequence(value):
                raise InspectError(f"{what}: --field {path!r}: {walked} is not an array")
            n = len(value)
            if not -n <= token < n:
                raise InspectError(f"{what}: --field {path!r}: index {token} out of range ({walked} has {n} elements)")
            value = value[token]
            walked = f"{walked}[{token}]"
    return value


def _is_sequence(value: Any) -> bool:
    if isinstance(value, (str, bytes, bytearray)):
        return isinstance(value, (bytes, bytearray)) and len(value) != 1
    if isinstance(value, (list, tuple, array.array)):
        return True
    return hasattr(value, "shape") and hasattr(value, "__len__") and getattr(value, "ndim", 0) >= 1


def _scalar(value: Any) -> str:
    """One scalar as YAML-ish text: ints, floats (shortest round trip), bools, quoted strings."""
    if isinstance(value, (bytes, bytearray)) and len(value) == 1:
        return str(value[0])  # rclpy gives `byte` / `octet` fields as 1-byte bytes
    if isinstance(value, bool):
        return "true" if value else "false"
    if hasattr(value, "item") and not isinstance(value, (list, tuple)):
        value = value.item()  # numpy scalar
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        if value == "" or re.search(r"[:#\[\]{},'\"\s]|^[-?&*!|>%@`]", value) or _looks_like_scalar(value):
            return "'" + value.replace("'", "''") + "'"
        return value
    return repr(value)


def _looks_like_scalar(text: str) -> bool:
    if text.lower() in ("true", "false", "null", "yes", "no", "on", "off", "~"):
        return True
    try:
        float(text)
    except ValueError:
        return False
    return True


def _summary(values: Sequence[Any]) -> str:
    nums = []
    for v in values:
        v = v.item() if hasattr(v, "item") else v
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            nums.append(float(v))
    note = f"  # {len(values)} values"
    finite = [x for x in nums if math.isfinite(x)]
    if finite and len(nums) == len(values):
        note += f", min {_scalar(min(finite))}, max {_scalar(max(finite))}"
    return note


def _flow(values: Any, max_items: int | None) -> str:
    """Inline list of scalars; summarized past ``max_items`` (None = never)."""
    if isinstance(values, (bytes, bytearray)):
        values = list(values)
    seq = list(values) if not isinstance(values, list) else values
    if max_items is not None and len(seq) > max_items:
        shown = [_scalar(v) for v in seq[:_HEAD]] + ["..."] + [_scalar(v) for v in seq[-_TAIL:]]
        return "[" + ", ".join(shown) + "]" + _summary(seq)
    return "[" + ", ".join(_scalar(v) for v in seq) + "]"


def format_value(value: Any, max_items: int | None = DEFAULT_MAX_ITEMS, indent: int = 0) -> str:
    """YAML-ish text of a message, an array or a scalar (no trailing newline).

    Args:
        value: A message object, a sequence, or a scalar.
        max_items: Arrays longer than this are summarized; ``None`` prints them in full.
        indent: Spaces before every line of a nested block.
    """
    pad = " " * indent
    if is_message(value):
        lines = []
        for name in field_names(value):
            lines.append(_field_line(name, getattr(value, name), max_items, indent))
        return "\n".join(lines) if lines else pad + "{}"
    if _is_sequence(value):
        seq = list(value)
        if seq and is_message(seq[0]):
            return _message_list(seq, max_items, indent)
        return pad + _flow(value, max_items)
    return pad + _scalar(value)


def _message_list(seq: list[Any], max_items: int | None, indent: int) -> str:
    pad = " " * indent
    if not seq:
        return pad + "[]"
    shown = seq if max_items is None or len(seq) <= max_items else seq[:max_items]
    lines = []
    for item in shown:
        block = format_value(item, max_items, indent + 2)
        lines.append(pad + "- " + block[indent + 2:])
    if len(shown) < len(seq):
        lines.append(f"{pad}# ... {len(seq) - len(shown)} more of {len(seq)} (--full shows all)")
    return "\n".join(lines)


def _field_line(name: str, value: Any, max_items: int | None, indent: int) -> str:
    pad = " " * indent
    if is_message(value):
        return f"{pad}{name}:\n" + format_value(value, max_items, indent + 2)
    if _is_sequence(value):
        seq = list(value)
        if seq and is_message(seq[0]):
            return f"{pad}{name}:\n" + _message_list(seq, max_items, indent)
        return f"{pad}{name}: " + _flow(value, max_items)
    return f"{pad}{name}: " + _scalar(value)
