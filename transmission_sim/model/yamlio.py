"""YAML reading with YAML 1.2 floats (``1e-5`` is a float, not a string as in PyYAML's 1.1).

Refused, each with one line naming the file (and line and column where there is one): a file that
is not UTF-8, larger than ``MAX_YAML_BYTES``, a syntax error, a duplicate key in a mapping (PyYAML
lets the last one win silently), and aliases that expand to more than ``MAX_YAML_NODES`` nodes (a
"billion laughs" document) or refer to themselves.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .errors import ModelError

__all__ = ["MAX_YAML_BYTES", "MAX_YAML_NODES", "read_yaml", "parse_scalar"]

MAX_YAML_BYTES = 4 * 1024 * 1024
"""Largest model / scenario / map file read (the shipped ones are 1-20 kB)."""
MAX_YAML_NODES = 200_000
"""Most nodes a document may have once its aliases are expanded (the shipped ones: < 2,000)."""


class _Loader(yaml.SafeLoader):
    """SafeLoader whose float resolver follows YAML 1.2 (exponent without dot or sign) and that
    refuses duplicate keys."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        first: dict[object, int] = {}
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.tag != "tag:yaml.org,2002:merge":
                line = key_node.start_mark.line + 1
                if key_node.value in first:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key_node.value!r} (first on line {first[key_node.value]})",
                        key_node.start_mark)
                first[key_node.value] = line
        return super().construct_mapping(node, deep)


_FLOAT_RE = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_RE, list("-+0123456789."))


def read_yaml(path: Path) -> Any:
    """Parse one YAML file; a missing, oversized or non-UTF-8 file, a syntax error, a duplicate
    key or an alias bomb is a :class:`ModelError` of one line (``FILE:LINE:COL`` where known)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise ModelError(path, "<file>", f"{size} bytes: larger than the {MAX_YAML_BYTES} bytes a YAML "
                             "input may have")
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise ModelError(path, "<file>", f"cannot read: {err.strerror or err}") from err
    except UnicodeDecodeError as err:
        line = err.object[: err.start].count(b"\n") + 1
        raise ModelError(f"{path}:{line}", "<file>", f"not UTF-8 text (byte 0x{err.object[err.start]:02x} "
                         f"at offset {err.start})") from None
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is not None:
            _check_expansion(path, node)
        return loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        what = " ".join(str(p) for p in (err.context, err.problem) if p)
        raise ModelError(where, "invalid YAML", " ".join(what.split())) from None
    except yaml.YAMLError as err:
        raise ModelError(path, "invalid YAML", " ".join(str(err).split())) from None
    except RecursionError:
        raise ModelError(path, "invalid YAML", "nested too deeply") from None
    finally:
        loader.dispose()


def _check_expansion(path: Path, root: yaml.Node) -> None:
    """Refuse a document whose aliases expand past MAX_YAML_NODES nodes or refer to themselves
    (counted on the node graph, each shared node once per reference, without expanding it)."""
    size: dict[int, int] = {}
    open_: set[int] = set()

    def count(node: yaml.Node) -> int:
        key = id(node)
        if key in size:
            return size[key]
        if key in open_:
            mark = node.start_mark
            raise ModelError(f"{path}:{mark.line + 1}:{mark.column + 1}", "invalid YAML", "an alias refers to itself")
        open_.add(key)
        n = 1
        if isinstance(node, yaml.SequenceNode):
            n += sum(count(c) for c in node.value)
        elif isinstance(node, yaml.MappingNode):
            n += sum(count(k) + count(v) for k, v in node.value)
        open_.discard(key)
        size[key] = n
        if n > MAX_YAML_NODES:
            mark = node.start_mark
            raise ModelError(f"{path}:{mark.line + 1}:{mark.column + 1}", "invalid YAML",
                             f"expands to more than {MAX_YAML_NODES} nodes (aliases)")
        return n

    count(root)


def parse_scalar(text: str) -> Any:
    """Turn a command-line override value into a YAML value (``"1e-3"`` -> 0.001)."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506
    except yaml.YAMLError:
        return text
