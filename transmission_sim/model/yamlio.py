"""YAML reading with YAML 1.2 floats (``1e-5`` is a float, not a string as in PyYAML's 1.1)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .errors import ModelError

__all__ = ["read_yaml", "parse_scalar"]


class _Loader(yaml.SafeLoader):
    """SafeLoader whose float resolver follows YAML 1.2 (exponent without dot or sign)."""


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
    """Parse one YAML file; a missing file or a syntax error is a :class:`ModelError`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as err:
        raise ModelError(path, "<file>", f"cannot read: {err.strerror or err}") from err
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - SafeLoader subclass
    except yaml.YAMLError as err:
        raise ModelError(path, "<file>", f"invalid YAML: {err}") from err


def parse_scalar(text: str) -> Any:
    """Turn a command-line override value into a YAML value (``"1e-3"`` -> 0.001)."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506
    except yaml.YAMLError:
        return text
