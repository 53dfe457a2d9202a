"""Dotted-path overrides of a parsed YAML tree.

A path is dot-separated; list items are addressed by ``[i]`` / ``.i`` or, for lists of mappings
with a ``name`` key (bodies, couplings), by name::

    run.duration_s
    engine.harmonics[0].amplitude_nm
    model.couplings.drag_od.coefficient_nms_rad

String values (as given on a command line) are parsed as YAML scalars (``"1e-3"`` -> 0.001).
Setting a mapping key that does not exist yet is allowed (the schema rejects misspelt keys later).
A last segment ending in ``+`` appends to a list instead of setting it: ``model.bodies+`` with a
list value adds those bodies (a scenario that adds elements to its base's model, e.g. the mesh
supports of ``at8_d2_to_d3_dte.yaml``).
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from typing import Any

from .errors import ModelError
from .yamlio import parse_scalar

__all__ = ["apply_overrides", "parse_set_items", "run_overrides", "split_path"]

_SEGMENT = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def run_overrides(base: Mapping[str, Any], set_items: list[str], duration_s: float, exchange_step_s: float,
                  source: str) -> dict[str, Any]:
    """The overrides a node's typed parameters (or the launch file's arguments) select: ``base``,
    then the ``PATH=VALUE`` items, then ``run.duration_s`` / ``run.exchange_step_s`` where > 0 s.

    Raises:
        ModelError: A malformed item (:func:`parse_set_items`), naming ``source``.
    """
    overrides = dict(base)
    overrides.update(parse_set_items(set_items, source=source))
    for value, key in ((duration_s, "run.duration_s"), (exchange_step_s, "run.exchange_step_s")):
        if float(value) > 0.0:
            overrides[key] = float(value)
    return overrides


def parse_set_items(items: list[str], source: str = "--set") -> dict[str, Any]:
    """``PATH=VALUE`` items (the CLI's ``--set``, the nodes' ``set`` parameter) -> overrides; VALUE
    is read as YAML (numbers, lists, strings).

    Raises:
        ModelError: An item without ``=`` or with an empty path, naming ``source`` and the item.
    """
    import yaml

    overrides: dict[str, Any] = {}
    for item in items:
        key, sep, value = str(item).partition("=")
        if not sep or not key.strip():
            raise ModelError(source, repr(item), "expected PATH=VALUE, e.g. run.duration_s=5")
        try:
            overrides[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError as err:
            raise ModelError(source, key.strip(), f"value {value!r} is not YAML: {' '.join(str(err).split())}") from err
    return overrides


def split_path(path: str) -> list[str | int]:
    """``"a.b[2].c"`` -> ``["a", "b", 2, "c"]``."""
    parts: list[str | int] = []
    for token in path.split("."):
        if not token:
            raise ValueError(f"empty segment in {path!r}")
        pos = 0
        for m in _SEGMENT.finditer(token):
            if m.start() != pos:
                raise ValueError(f"bad segment {token!r} in {path!r}")
            parts.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
            pos = m.end()
        if pos != len(token):
            raise ValueError(f"bad segment {token!r} in {path!r}")
    return parts


def _child(node: Any, seg: str | int, file: object, key: str, create: bool) -> Any:
    if isinstance(node, Mapping):
        if seg not in node:
            if create:
                node[seg] = {}  # type: ignore[index]
            else:
                raise ModelError(file, key, f"no key {seg!r} (keys: {', '.join(map(str, node))})")
        return node[seg]  # type: ignore[index]
    if isinstance(node, list):
        return node[_list_index(node, seg, file, key)]
    raise ModelError(file, key, f"cannot descend into a {type(node).__name__} at {seg!r}")


def _list_index(node: list[Any], seg: str | int, file: object, key: str) -> int:
    if isinstance(seg, int) or (isinstance(seg, str) and seg.isdigit()):
        i = int(seg)
        if not 0 <= i < len(node):
            raise ModelError(file, key, f"index {i} out of range (list has {len(node)} items)")
        return i
    names = [item.get("name") for item in node if isinstance(item, Mapping)]
    for i, item in enumerate(node):
        if isinstance(item, Mapping) and item.get("name") == seg:
            return i
    raise ModelError(file, key, f"no item named {seg!r} (names: {', '.join(str(n) for n in names)})")


def apply_overrides(raw: Any, overrides: Mapping[str, Any], *, file: object, prefix: str = "overrides") -> Any:
    """Return a deep copy of ``raw`` with every ``path: value`` of ``overrides`` set.

    Args:
        raw: parsed YAML tree (not modified).
        overrides: dotted path -> value; str values are parsed as YAML scalars.
        file: named in errors.
        prefix: key prefix in errors (``overrides`` -> ``overrides.run.duration_s``).
    """
    out = copy.deepcopy(raw)
    for path, value in overrides.items():
        key = f"{prefix}.{path}" if prefix else str(path)
        try:
            parts = split_path(str(path))
        except ValueError as err:
            raise ModelError(file, key, f"invalid override path: {err}") from err
        if isinstance(value, str):
            value = parse_scalar(value)
        node = out
        for seg in parts[:-1]:
            node = _child(node, seg, file, key, create=True)
        last = parts[-1]
        if isinstance(last, str) and last.endswith("+"):
            target = node.get(last[:-1]) if isinstance(node, Mapping) else None
            if not isinstance(target, list) or not isinstance(value, list):
                raise ModelError(file, key, f"appending with '+' needs a list at {last[:-1]!r} and a list value, "
                                            f"got {type(target).__name__} and {type(value).__name__}")
            target.extend(copy.deepcopy(value))
        elif isinstance(node, Mapping):
            node[last] = copy.deepcopy(value)  # type: ignore[index]
        elif isinstance(node, list):
            node[_list_index(node, last, file, key)] = copy.deepcopy(value)
        else:
            raise ModelError(file, key, f"cannot set {last!r} inside a {type(node).__name__}")
    return out
