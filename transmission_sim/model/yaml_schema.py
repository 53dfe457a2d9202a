"""JSON Schemas of the model and scenario YAML, and the element reference page, built from the
readers themselves.

Every key a loader accepts is read through :class:`~transmission_sim.model.fields.Fields`, which
can log what it asks for (kind, required or default, bounds, choices). Loading the shipped models
and scenarios, and each element type's ``EXAMPLE`` (its module, for types no shipped model uses),
with a log gives the keys; the registry (``elements.COUPLING_TYPES``) gives the coupling types and
their modules' docstrings the equations. So the schema and ``docs/elements.md`` follow the code:
``tools/gen_schema.py --write`` regenerates them and ``tests/model/test_yaml_schema.py`` fails when
the shipped files differ from a fresh generation.

Limits: a key read only on a branch that no shipped file or example takes is not in the schema
(``additionalProperties: false`` then flags it in an editor although the loader accepts it); the
``geometry`` block is read by ``geometry.py`` and left open; scenario files may inherit from a
``base``, so no scenario key is marked required.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from .elements import COUPLING_TYPES, ELEMENT_TYPES
from .fields import Asked
from .scenario import load_scenario
from .schema import model_from_dict
from .yamlio import read_yaml

__all__ = ["UNIT_SUFFIXES", "element_reference", "model_schema", "record_models", "record_scenarios", "scenario_schema"]

# key suffix -> unit, longest first (the project's naming rule: SI units in field names)
UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_nms_rad", "N m s/rad"), ("_nm_s2", "N m s^2"), ("_1_m", "1/m"), ("_pa_s", "Pa s"), ("_nm_rad", "N m/rad"), ("_nm_pa", "N m/Pa"), ("_ns_m", "N s/m"), ("_n_m", "N/m"),
    ("_kg_m2", "kg m^2"), ("_m2_s", "m^2/s"), ("_rad_s", "rad/s"), ("_s_rad", "s/rad"), ("_m_s", "m/s"),
    ("_nm", "N m"), ("_rpm", "rpm"), ("_rad", "rad"), ("_hz", "Hz"), ("_pa", "Pa"), ("_kg", "kg"), ("_mm", "mm"),
    ("_m", "m"), ("_s", "s"), ("_n", "N"), ("_w", "W"), ("_k", "K"), ("_c", "degC"),
)  # fmt: skip
_SEGMENT = re.compile(r"([^.\[\]]+)((?:\[\d+\])*)")


def unit_of(key: str) -> str:
    """The unit a key's suffix names ("" if none)."""
    for suffix, unit in UNIT_SUFFIXES:
        if key.endswith(suffix):
            return unit
    return ""


def _parts(path: str, name: str) -> list[str]:
    """``couplings[3].oil_film`` + ``a`` -> ``["couplings", "[]", "oil_film", "a"]``."""
    out: list[str] = []
    for seg in path.split(".") if path else []:
        m = _SEGMENT.fullmatch(seg)
        if m is None:  # pragma: no cover - Fields paths are dotted keys with indices
            raise ValueError(f"unexpected key path {path!r}")
        out.append(m.group(1))
        out += ["[]"] * m.group(2).count("[")
    return out + [name]


Ask = tuple[tuple[str, str], Asked]  # ((file, path of the mapping read), what was asked there)


def record_models(models: Iterable[tuple[object, str]]) -> dict[str, list[Ask]]:
    """Load each ``(raw model mapping, file)`` with a log; returns the asks by owner: ``""`` for the
    model's own keys (bodies included), the coupling ``type`` for a coupling's keys (paths relative
    to the coupling)."""
    by_owner: dict[str, list[Ask]] = {}
    for raw, file in models:
        log: list[Asked] = []
        model_from_dict(raw, file, log)
        types = [c.get("type") for c in raw.get("couplings", []) or []]  # type: ignore[union-attr]
        for a in log:
            m = re.match(r"couplings\[(\d+)\]\.?(.*)", a.path)
            if m is None:
                by_owner.setdefault("", []).append(((file, a.path), a))
            else:
                by_owner.setdefault(str(types[int(m.group(1))]), []).append(
                    ((file, a.path), Asked(m.group(2), a.name, a.kind, a.required, a.default, a.bounds)))
    return by_owner


def record_scenarios(paths: Iterable[Path]) -> list[Ask]:
    out: list[Ask] = []
    for p in paths:
        log: list[Asked] = []
        load_scenario(p, log=log)
        out += [((str(p), a.path), a) for a in log]
    return out


def _leaf(asks: list[Asked]) -> dict[str, Any]:
    typed = [a for a in asks if a.kind != "any"] or asks
    a = typed[0]
    node: dict[str, Any] = {}
    if a.kind == "number":
        node["type"] = "number"
        for b, k in (("gt", "exclusiveMinimum"), ("ge", "minimum"), ("le", "maximum")):
            if b in a.bounds:
                node[k] = a.bounds[b]
    elif a.kind == "integer":
        node["type"] = "integer"
        if "ge" in a.bounds:
            node["minimum"] = a.bounds["ge"]
    elif a.kind == "string":
        node.update(type="string", minLength=1)
    elif a.kind == "boolean":
        node["type"] = "boolean"
    elif a.kind == "choice":
        node["enum"] = list(a.bounds["choices"])
    elif a.kind == "sequence":
        node["type"] = ["array", "null"]
    elif a.kind == "mapping":
        node["type"] = ["object", "null"]
    defaults = [x.default for x in typed if not x.required and x.default is not None]
    if defaults and isinstance(defaults[0], (int, float, str, bool)):
        node["default"] = defaults[0]
    unit = unit_of(a.name)
    if unit:
        node["description"] = f"unit: {unit}"
    return node


def _object(asks: list[Ask], depth: int = 0, strict: bool = True, required: bool = True) -> dict[str, Any]:
    """The schema of one mapping from the asks below it (paths as parts lists, ``depth`` consumed).
    A key is required if every instance of the mapping that was read asked for it as required (a
    key read only on one branch, e.g. a brake's ``torque_per_pressure_nm_pa``, is not)."""
    groups: dict[str, list[tuple[list[str], Ask]]] = {}
    instances: set[tuple[str, str]] = set()
    for parts, ask in ((_parts(ask[1].path, ask[1].name), ask) for ask in asks):
        groups.setdefault(parts[depth], []).append((parts, ask))
        if len(parts) == depth + 1:
            instances.add(ask[0])
    props: dict[str, Any] = {}
    req: list[str] = []
    for key, entries in groups.items():
        here = [ask[1] for parts, ask in entries if len(parts) == depth + 1]
        below = [ask for parts, ask in entries if len(parts) > depth + 1]
        asked_required = {ask[0] for parts, ask in entries if len(parts) == depth + 1 and ask[1].required}
        optional_somewhere = any(not a.required for a in here)
        node = _leaf(here) if here else {}
        if below:
            nxt = [p for p, _ in entries if len(p) > depth + 1]
            if nxt[0][depth + 1] == "[]":
                node["items"] = _object(below, depth + 2, strict, required)
            else:
                sub = _object(below, depth + 1, strict, required)
                node.update({k: v for k, v in sub.items() if k != "type"})
                node["type"] = ["object", "null"] if here else "object"
        props[key] = node
        if required and here and not optional_somewhere and asked_required == instances:
            req.append(key)
    out: dict[str, Any] = {"type": "object", "properties": dict(sorted(props.items()))}
    if req:
        out["required"] = sorted(req)
    if strict:
        out["additionalProperties"] = False
    return out


def _examples() -> list[tuple[object, str]]:
    """A two-body model around each type's ``EXAMPLE`` (types that no shipped model uses)."""
    out = []
    for cls in COUPLING_TYPES:
        example = getattr(cls, "EXAMPLE", None)
        if example is not None:
            raw = {"name": f"example_{cls.TYPE}", "bodies": [{"name": "a", "inertia_kg_m2": 0.1},
                                                             {"name": "b", "inertia_kg_m2": 0.1}],
                   "couplings": [{"type": cls.TYPE, "name": "e", **example}]}  # fmt: skip
            out.append((raw, f"<{cls.__module__}.EXAMPLE>"))
    return out


def shipped_models(config: Path) -> list[tuple[object, str]]:
    raws = [(read_yaml(p), str(p)) for p in sorted((config / "models").glob("*.yaml"))]
    return [(raw, p) for raw, p in raws if isinstance(raw, dict) and "bodies" in raw] + _examples()  # not geometry files


def model_schema(config: Path) -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of a model file."""
    by_owner = record_models(shipped_models(config))
    missing = sorted(set(ELEMENT_TYPES) - set(by_owner))
    if missing:
        raise ValueError(f"no shipped model or EXAMPLE uses coupling types {missing}: give each module an EXAMPLE")
    top = _object([a for a in by_owner[""] if a[1].path != "" or a[1].name != "couplings"])
    variants = []
    for t in sorted(ELEMENT_TYPES):
        obj = _object(by_owner[t])
        obj["properties"]["type"] = {"const": t}
        obj["description"] = _summary(ELEMENT_TYPES[t])
        variants.append({"if": {"properties": {"type": {"const": t}}, "required": ["type"]}, "then": obj})
    top["properties"]["couplings"] = {
        "type": ["array", "null"],
        "items": {"type": "object", "required": ["type", "name"],
                  "properties": {"type": {"enum": sorted(ELEMENT_TYPES)}}, "allOf": variants},
    }  # fmt: skip
    top["properties"]["geometry"] = {"type": ["object", "string"], "description": "shafts, gears, bearings (docs/bearings.md)"}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": "transmission_sim/model.schema.json",
            "title": "transmission_sim model (config/models/*.yaml)", **top}  # fmt: skip


def scenario_schema(config: Path) -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of a scenario file (no key required: a scenario may have a base)."""
    log = record_scenarios(sorted((config / "scenarios").glob("*.yaml")))
    top = _object(log, required=False)
    top["properties"]["model"] = {"oneOf": [{"type": "string", "description": "model file, relative to the scenario"},
                                            {"$ref": "model.schema.json"}]}  # fmt: skip
    top["properties"]["base"] = {"type": "string", "description": "scenario file this one inherits from (scenario.py)"}
    top["properties"]["overrides"] = {"type": "object", "description": "dotted model paths -> values (scenario.py)"}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": "transmission_sim/scenario.schema.json",
            "title": "transmission_sim scenario (config/scenarios/*.yaml)", **dict(sorted(top.items()))}  # fmt: skip


def _summary(cls: type) -> str:
    doc = inspect.getmodule(cls).__doc__ or ""  # type: ignore[union-attr]
    return doc.strip().split("\n")[0]


def _equation(cls: type) -> str:
    """The first literal block (``::``) of the element module's docstring."""
    doc = inspect.getmodule(cls).__doc__ or ""  # type: ignore[union-attr]
    m = re.search(r"::\n\n((?:    .*\n|\n)+)", doc)
    return "\n".join(line[4:] for line in m.group(1).rstrip().split("\n")) if m else ""


def element_reference(config: Path) -> str:
    """``docs/elements.md``: one section per coupling type (module, equation, keys with units)."""
    schema = model_schema(config)
    variants = {v["then"]["properties"]["type"]["const"]: v["then"] for v in schema["properties"]["couplings"]["items"]["allOf"]}
    lines = ["# Coupling element reference", "",
             "Generated by `tools/gen_schema.py --write` from the element registry and the loaders (do not edit;",
             "`tests/model/test_yaml_schema.py` fails when this page differs from the code). Editors: point the",
             "YAML language server at `schema/model.schema.json` / `schema/scenario.schema.json` (README).", ""]  # fmt: skip
    for t in sorted(variants):
        cls = ELEMENT_TYPES[t]
        v = variants[t]
        module = cls.__module__.replace(".", "/") + ".py"
        kernel = f", kernel id {cls.KERNEL_ID} (nl slot)" if hasattr(cls, "KERNEL_ID") else ""
        lines += [f"## `{t}`", "", f"{_summary(cls)} (`{module}`, class `{cls.__name__}`{kernel})", ""]
        eq = _equation(cls)
        if eq:
            lines += ["```", eq, "```", ""]
        lines += ["| key | type | unit | required / default | bounds |", "|---|---|---|---|---|"]
        for key, node in v["properties"].items():
            if key == "type":
                continue
            lines.append("| " + " | ".join(_row(key, node, key in v.get("required", ()))) + " |")
        lines.append("")
    return "\n".join(lines)


def _row(key: str, node: dict[str, Any], required: bool) -> list[str]:
    kind = node.get("type", "enum" if "enum" in node else "any")
    kind = "/".join(kind) if isinstance(kind, list) else kind
    if "enum" in node:
        kind = " \\| ".join(f"`{x}`" for x in node["enum"])
    bounds = ", ".join(f"{op} {node[k]:g}" for k, op in (("exclusiveMinimum", ">"), ("minimum", ">="), ("maximum", "<="))
                       if k in node)  # fmt: skip
    need = "required" if required else (f"`{node['default']}`" if "default" in node else "optional")
    return [f"`{key}`", kind, unit_of(key), need, bounds]
