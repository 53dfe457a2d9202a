"""CSV of recorded TCU variables -> a rosbag2 MCAP bag of /tcu/command that ``tcu: {kind: bag}`` replays.

``transmission-sim tcu-import CSV --map MAP.yaml --out BAG [--step S] [--resample linear|zoh]``

A TCU recording in the form of seed 000 (DCT clunk paper: "the input torques and actuators
positions time histories were collected ... when the TCU variables were stored") holds a time
column, the engine torque, the transmissible torque of each clutch, the shift-fork (actuator
piston) positions and the brake master-cylinder pressure, each in the logger's units. The map
says which column feeds which TcuCommand field and how to convert it to SI::

    time: {column: time_ms, unit: ms}       # origin: first_row (default: t = 0 at the first row) | zero
    step_s: 1.0e-3                          # exchange step of the bag (--step overrides); default 1 ms
    resample: linear                        # linear (default) | zoh; a field may override it
    delimiter: ","                          # optional
    ignore_columns: [gear_actual]           # CSV columns deliberately not imported ("*" = every unmapped one)
    fields:                                 # keys are TcuCommand fields
      engine_torque_request_nm: {column: eng_trq, unit: N m, delay_s: 0.2}
      throttle: {value: 0.2}                # a constant instead of a column
      brake_pressure_pa: {column: brake_p, unit: bar}
      clutch_capacity_nm:                   # clutch name (as in the model file) -> column
        K1: {column: k1_trq, offset: 2.0}   # seed 000: +2 N m kiss-point tuning
      sleeve_position_m:                    # sleeve / fork name -> column
        S13: {column: fork_a, unit: mm}

Conversion: ``value = raw * unit_factor * scale + offset`` (``scale`` default 1, ``offset`` in the
field's SI unit, default 0); ``delay_s`` shifts the signal later in time (value at t = recorded
value at t - delay_s; before the first row the first row holds). Unmapped scalar fields take the
TcuCommand defaults (engine torque NaN = "not used", throttle 0, brake 0).

Resampling to the exchange step: message k has stamp ``k * step`` (ns, integer) and ``step = k``,
for k = 0 .. floor(t_last / step). ``linear`` (default) interpolates between rows; a TCU log
sampled at 10-100 ms and held as a staircase would put steps into the clutch torques at the log
rate, which excites the driveline like a real torque step would. ``zoh`` holds the last row at or
before t (the rule of the CSV schedules and of :class:`~transmission_sim.bag.tcu_replay.TcuBagSchedule`);
use it for discrete signals (a gear number, a flag). Times are compared in integer nanoseconds,
so a row that falls on a step is taken exactly.

Errors (:class:`TcuImportError`, a ``ValueError``: exit code 2) are one line
``<file>: <where>: <what>``, where ``<where>`` is ``row N`` (the line in the CSV file, the header
being line 1), ``column 'x'``, both, or the map key. Checked: the map's keys, fields (a TcuCommand
field that does not exist or is set by the importer), units; the CSV header (a column the map names
but the CSV lacks; a CSV column the map neither uses nor ignores; duplicates); every mapped cell
(empty, not a number, NaN / inf); strictly increasing time; throttle within 0..1 and brake
pressure >= 0 after conversion. Nothing is written unless every check passes.
"""

from __future__ import annotations

import argparse
import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from transmission_sim.bag import builders
from transmission_sim.bag.errors import BagError
from transmission_sim.bag.typestore import MSG_PACKAGE, typestore
from transmission_sim.bag.writer import BagWriter

__all__ = ["ColumnSpec", "ImportSummary", "TcuImportError", "TcuMap", "add_arguments", "import_csv",
           "load_map", "read_csv", "run"]

TOPIC = "/tcu/command"
MSGTYPE = f"{MSG_PACKAGE}/msg/TcuCommand"
_NS = 1_000_000_000

Resample = Literal["linear", "zoh"]
RESAMPLE_MODES: tuple[str, ...] = ("linear", "zoh")

_UNITS: dict[str, dict[str, float]] = {
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0},
    "torque": {"N m": 1.0, "Nm": 1.0, "N*m": 1.0, "N.m": 1.0, "kN m": 1e3, "kNm": 1e3},
    "pressure": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "bar": 1e5, "mbar": 1e2, "psi": 6894.757293168361},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6},
    "ratio": {"-": 1.0, "1": 1.0, "%": 1e-2},
}
_SCALAR_FIELDS = {"engine_torque_request_nm": "torque", "throttle": "ratio", "brake_pressure_pa": "pressure"}
_NAMED_FIELDS = {"clutch_capacity_nm": ("torque", "clutch"), "sleeve_position_m": ("length", "sleeve")}
_IMPORTER_FIELDS = {"header": "the exchange-step stamp", "step": "the exchange-step index",
                    "clutch_names": "the keys under fields.clutch_capacity_nm",
                    "sleeve_names": "the keys under fields.sleeve_position_m"}
MAX_IMPORT_STEPS = 20_000_000
"""Most /tcu/command messages one import writes (5.6 h at 1 ms; each is resampled in memory)."""
_MAP_KEYS = ("time", "step_s", "resample", "delimiter", "ignore_columns", "fields")
_SPEC_KEYS = ("column", "value", "unit", "scale", "offset", "delay_s", "resample")


class TcuImportError(ValueError):
    """A bad CSV or map; ``str()`` is one line ``<file>: <where>: <what>``."""

    def __init__(self, file: object, where: str, what: str) -> None:
        self.file = str(file)
        self.where = where
        self.what = what
        super().__init__(f"{self.file}: {where}: {what}".replace("\n", " "))


@dataclass(frozen=True)
class ColumnSpec:
    """Where one TcuCommand value comes from: a CSV column (converted) or a constant."""

    target: str                  # "engine_torque_request_nm", "clutch_capacity_nm.K1", ...
    key: str                     # map key path, for errors: "fields.clutch_capacity_nm.K1"
    column: str | None = None
    value: float | None = None   # constant (SI), when no column
    factor: float = 1.0          # unit factor * scale
    offset: float = 0.0          # SI
    delay_s: float = 0.0
    resample: Resample | None = None  # None = the map's mode

    def convert(self, raw: np.ndarray) -> np.ndarray:
        return raw * self.factor + self.offset


@dataclass(frozen=True)
class TcuMap:
    """A loaded, validated map file."""

    path: Path
    time: ColumnSpec             # target "time"; factor/offset to seconds
    time_origin: Literal["first_row", "zero"]
    step_s: float
    resample: Resample
    delimiter: str
    ignore_columns: tuple[str, ...] | Literal["*"]
    scalars: dict[str, ColumnSpec]   # field -> spec
    clutches: dict[str, ColumnSpec]  # clutch name -> spec
    sleeves: dict[str, ColumnSpec]   # sleeve name -> spec

    def specs(self) -> list[ColumnSpec]:
        return [*self.scalars.values(), *self.clutches.values(), *self.sleeves.values()]

    def columns(self) -> dict[str, str]:
        """CSV column -> the map key that names it (time first)."""
        out = {self.time.column: "time.column"} if self.time.column else {}
        for spec in self.specs():
            if spec.column is not None:
                out.setdefault(spec.column, f"{spec.key}.column")
        return out


# -- map ------------------------------------------------------------------------------------


def _number(path: Path, key: str, value: Any, *, gt: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TcuImportError(path, key, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise TcuImportError(path, key, f"must be finite, got {value!r}")
    if gt is not None and not v > gt:
        raise TcuImportError(path, key, f"must be > {gt:g}, got {value!r}")
    return v


def _mapping(path: Path, key: str, value: Any) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise TcuImportError(path, key, f"expected a mapping, got {value!r}")
    return value


def _unknown_keys(path: Path, key: str, raw: dict[str, Any], known: tuple[str, ...]) -> None:
    for k in raw:
        if k not in known:
            raise TcuImportError(path, f"{key}.{k}" if key else str(k), f"unknown key (known: {', '.join(known)})")


def _spec(path: Path, key: str, raw: Any, target: str, dimension: str, allow_value: bool = True) -> ColumnSpec:
    raw = _mapping(path, key, raw)
    _unknown_keys(path, key, raw, _SPEC_KEYS if allow_value else tuple(k for k in _SPEC_KEYS if k != "value"))
    column, value = raw.get("column"), raw.get("value")
    if (column is None) == (value is None):
        raise TcuImportError(path, key, "give exactly one of column: (a CSV column) or value: (a constant)")
    if column is not None and (not isinstance(column, str) or not column.strip()):
        raise TcuImportError(path, f"{key}.column", f"expected a column name, got {column!r}")
    unit = raw.get("unit")
    factor = 1.0
    if unit is not None:
        units = _UNITS[dimension]
        if str(unit) not in units:
            raise TcuImportError(path, f"{key}.unit", f"{unit!r} is not a {dimension} unit (known: {', '.join(units)})")
        factor = units[str(unit)]
    factor *= _number(path, f"{key}.scale", raw.get("scale", 1.0))
    offset = _number(path, f"{key}.offset", raw.get("offset", 0.0))
    delay = _number(path, f"{key}.delay_s", raw.get("delay_s", 0.0))
    resample = raw.get("resample")
    if resample is not None and resample not in RESAMPLE_MODES:
        raise TcuImportError(path, f"{key}.resample", f"{resample!r} is not one of {', '.join(RESAMPLE_MODES)}")
    const = None
    if value is not None:
        const = _number(path, f"{key}.value", value)
        if unit is not None or "scale" in raw or "offset" in raw or "delay_s" in raw or resample is not None:
            raise TcuImportError(path, key, "a constant value: takes no unit, scale, offset, delay_s or resample (give it in SI)")
    return ColumnSpec(target=target, key=key, column=column.strip() if column else None, value=const,
                      factor=factor, offset=offset, delay_s=delay, resample=resample)


def _command_fields() -> list[str]:
    """Field names of TcuCommand, from the message definition (the .msg file)."""
    _, fields = typestore().fielddefs[MSGTYPE]
    return [name for name, _ in fields]


def load_map(path: Path | str) -> TcuMap:
    """Read and validate a map file (see the module docstring).

    Raises:
        TcuImportError: naming the map file and the key.
    """
    from transmission_sim.model import ModelError
    from transmission_sim.model.yamlio import read_yaml

    path = Path(path)
    try:
        raw = read_yaml(path)
    except ModelError as err:
        raise TcuImportError(path, err.key, err.what) from err
    raw = _mapping(path, "<root>", raw)
    _unknown_keys(path, "", raw, _MAP_KEYS)
    if "time" not in raw:
        raise TcuImportError(path, "time", "missing (time: {column: ..., unit: s|ms|us})")
    t_raw = dict(_mapping(path, "time", raw["time"]))
    origin = t_raw.pop("origin", "first_row")
    if origin not in ("first_row", "zero"):
        raise TcuImportError(path, "time.origin", f"{origin!r} is not one of first_row, zero")
    for k in ("value", "delay_s", "resample"):
        if k in t_raw:
            raise TcuImportError(path, f"time.{k}", "not allowed for the time column")
    time_spec = _spec(path, "time", t_raw, "time", "time", allow_value=False)
    step_s = _number(path, "step_s", raw.get("step_s", 1.0e-3), gt=0.0)
    resample = raw.get("resample", "linear")
    if resample not in RESAMPLE_MODES:
        raise TcuImportError(path, "resample", f"{resample!r} is not one of {', '.join(RESAMPLE_MODES)}")
    delimiter = raw.get("delimiter", ",")
    if not isinstance(delimiter, str) or len(delimiter) != 1:
        raise TcuImportError(path, "delimiter", f"expected one character, got {delimiter!r}")
    ignore = raw.get("ignore_columns", [])
    if ignore != "*":
        if not isinstance(ignore, list) or not all(isinstance(c, str) for c in ignore):
            raise TcuImportError(path, "ignore_columns", f"expected a list of column names or '*', got {ignore!r}")
        ignore = tuple(c.strip() for c in ignore)
    fields = _mapping(path, "fields", raw.get("fields", {}))
    known = _command_fields()
    scalars: dict[str, ColumnSpec] = {}
    named: dict[str, dict[str, ColumnSpec]] = {"clutch_capacity_nm": {}, "sleeve_position_m": {}}
    for name, value in fields.items():
        key = f"fields.{name}"
        if name not in known:
            raise TcuImportError(path, key, f"TcuCommand has no field {name!r} (mappable: "
                                 f"{', '.join([*_SCALAR_FIELDS, *_NAMED_FIELDS])})")
        if name in _IMPORTER_FIELDS:
            raise TcuImportError(path, key, f"TcuCommand.{name} is set by the importer ({_IMPORTER_FIELDS[name]}), not mapped")
        if name in _SCALAR_FIELDS:
            scalars[name] = _spec(path, key, value, name, _SCALAR_FIELDS[name])
        elif name in _NAMED_FIELDS:
            dimension, what = _NAMED_FIELDS[name]
            for elem, spec in _mapping(path, key, value).items():
                if not isinstance(elem, str) or not elem.strip():
                    raise TcuImportError(path, key, f"expected {what} names as keys, got {elem!r}")
                named[name][elem] = _spec(path, f"{key}.{elem}", spec, f"{name}.{elem}", dimension)
        else:  # a field added to TcuCommand.msg that this importer does not know yet
            raise TcuImportError(path, key, f"TcuCommand.{name} is not supported by tcu-import")
    return TcuMap(path=path, time=time_spec, time_origin=origin, step_s=step_s, resample=resample,
                  delimiter=delimiter, ignore_columns=ignore, scalars=scalars,
                  clutches=named["clutch_capacity_nm"], sleeves=named["sleeve_position_m"])


# -- CSV ------------------------------------------------------------------------------------


def _cell(csv_path: Path, line: int, column: str, text: str) -> float:
    cell = text.strip()
    where = f"row {line}, column {column!r}"
    if not cell:
        raise TcuImportError(csv_path, where, "empty cell")
    try:
        v = float(cell)
    except ValueError:
        raise TcuImportError(csv_path, where, f"not a number: {cell!r}") from None
    if math.isnan(v):
        raise TcuImportError(csv_path, where, f"NaN ({cell!r})")
    if math.isinf(v):
        raise TcuImportError(csv_path, where, f"not finite ({cell!r})")
    return v


def read_csv(csv_path: Path | str, tcu_map: TcuMap) -> tuple[np.ndarray, list[int], dict[str, np.ndarray]]:
    """Read the mapped columns of ``csv_path``.

    Returns:
        (time_s per row, converted and with the origin applied; the file line of each row;
        {column: raw values per row}).

    Raises:
        TcuImportError: naming the CSV file and the row and/or column.
    """
    csv_path = Path(csv_path)
    try:
        with open(csv_path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.reader(fh, delimiter=tcu_map.delimiter)
            rows: list[tuple[int, list[str]]] = []
            for r in reader:
                if not r or (len(r) == 1 and not r[0].strip()) or r[0].lstrip().startswith("#"):
                    continue
                rows.append((reader.line_num, r))
    except OSError as err:
        raise TcuImportError(csv_path, "<file>", f"cannot read: {err.strerror or err}") from err
    except (csv.Error, UnicodeDecodeError) as err:
        raise TcuImportError(csv_path, "<file>", f"not a readable CSV: {err}") from err
    if not rows:
        raise TcuImportError(csv_path, "row 1", "empty file (need a header row)")
    header_line, header_cells = rows[0]
    header = [h.strip() for h in header_cells]
    seen: set[str] = set()
    for h in header:
        if h in seen:
            raise TcuImportError(csv_path, f"column {h!r}", f"appears twice in the header (row {header_line})")
        seen.add(h)
    wanted = tcu_map.columns()
    for column, key in wanted.items():
        if column not in seen:
            raise TcuImportError(csv_path, f"column {column!r}",
                                 f"missing from the CSV header (named by {tcu_map.path.name} {key}; "
                                 f"columns: {', '.join(header)})")
    if tcu_map.ignore_columns != "*":
        for h in header:
            if h not in wanted and h not in tcu_map.ignore_columns:
                raise TcuImportError(csv_path, f"column {h!r}",
                                     f"not in the map {tcu_map.path.name} (map it under fields:, or list it "
                                     f"under ignore_columns:)")
    index = {h: i for i, h in enumerate(header)}
    data_rows = rows[1:]
    if not data_rows:
        raise TcuImportError(csv_path, f"row {header_line + 1}", "no data rows after the header")
    values = {c: np.empty(len(data_rows)) for c in wanted}
    lines = []
    for n, (line, cells) in enumerate(data_rows):
        if len(cells) != len(header):
            raise TcuImportError(csv_path, f"row {line}", f"expected {len(header)} cells, got {len(cells)}")
        for column in wanted:
            values[column][n] = _cell(csv_path, line, column, cells[index[column]])
        lines.append(line)
    tcol = tcu_map.time.column
    assert tcol is not None
    raw_t = values[tcol]
    bad = np.nonzero(np.diff(raw_t) <= 0)[0]
    if bad.size:
        i = int(bad[0])
        raise TcuImportError(csv_path, f"row {lines[i + 1]}, column {tcol!r}",
                             f"time must increase strictly ({raw_t[i]:g} at row {lines[i]}, then {raw_t[i + 1]:g})")
    t = tcu_map.time.convert(raw_t)
    if tcu_map.time_origin == "first_row":
        t = t - t[0]
    elif t[0] < 0:
        raise TcuImportError(csv_path, f"row {lines[0]}, column {tcol!r}",
                             f"negative time {t[0]:g} s with time.origin: zero")
    for spec in tcu_map.specs():  # a finite cell can overflow in the unit conversion (1e308 kN m)
        if spec.column is None or spec.target == "time":
            continue
        with np.errstate(over="ignore", invalid="ignore"):
            conv = spec.convert(values[spec.column])
        bad = np.nonzero(~np.isfinite(conv))[0]
        if bad.size:
            i = int(bad[0])
            raise TcuImportError(csv_path, f"row {lines[i]}, column {spec.column!r}",
                                 f"{values[spec.column][i]:g} is not finite after the unit conversion to SI ({spec.key})")
    if not math.isfinite(t[-1]):
        raise TcuImportError(csv_path, f"row {lines[-1]}, column {tcol!r}", f"time {raw_t[-1]:g} is not finite in s")
    for field, lo, hi in (("throttle", 0.0, 1.0), ("brake_pressure_pa", 0.0, math.inf)):
        spec = tcu_map.scalars.get(field)
        if spec is None:
            continue
        if spec.column is None:
            v = spec.value
            if v is not None and not lo <= v <= hi:
                raise TcuImportError(tcu_map.path, f"{spec.key}.value", f"{field} must be within [{lo:g}, {hi:g}], got {v:g}")
            continue
        conv = spec.convert(values[spec.column])
        out = np.nonzero((conv < lo) | (conv > hi))[0]
        if out.size:
            i = int(out[0])
            raise TcuImportError(csv_path, f"row {lines[i]}, column {spec.column!r}",
                                 f"{field} = {conv[i]:g} after conversion, outside [{lo:g}, {hi:g}]")
    return t, lines, values


# -- resampling and writing -----------------------------------------------------------------


def _resampled(spec: ColumnSpec, row_ns: np.ndarray, raw: dict[str, np.ndarray], step_ns_k: np.ndarray,
               mode: Resample) -> np.ndarray:
    """Values of ``spec`` at the step stamps (ns)."""
    if spec.column is None:
        assert spec.value is not None
        return np.full(step_ns_k.shape, spec.value)
    y = spec.convert(raw[spec.column])
    t = step_ns_k - int(round(spec.delay_s * _NS))
    if (spec.resample or mode) == "zoh":
        idx = np.searchsorted(row_ns, t, side="right") - 1
        return y[np.clip(idx, 0, len(y) - 1)]
    return np.interp(t.astype(np.float64), row_ns.astype(np.float64), y)  # holds the ends


@dataclass(frozen=True)
class ImportSummary:
    bag_path: Path
    messages: int
    step_s: float
    duration_s: float
    resample: str
    clutch_names: tuple[str, ...]
    sleeve_names: tuple[str, ...]

    def to_text(self) -> str:
        return (f"bag              {self.bag_path}\n"
                f"/tcu/command     {self.messages} messages, step {self.step_s:g} s, "
                f"{self.duration_s:g} s, resample {self.resample}\n"
                f"clutches         {', '.join(self.clutch_names) or '-'}\n"
                f"sleeves          {', '.join(self.sleeve_names) or '-'}")


def import_csv(csv_path: Path | str, map_path: Path | str, out: Path | str, step_s: float | None = None,
               resample: Resample | None = None) -> ImportSummary:
    """Convert a TCU CSV to a bag of /tcu/command at the exchange step (see the module docstring).

    Args:
        csv_path: The recording.
        map_path: The map file.
        out: Bag directory to create (must not exist).
        step_s: Exchange step (s); default the map's ``step_s`` (default 1 ms).
        resample: ``linear`` or ``zoh``; default the map's ``resample`` (default linear).

    Raises:
        TcuImportError: Bad map or CSV (nothing written).
        BagError: ``out`` exists or the bag cannot be written.
    """
    csv_path, out = Path(csv_path), Path(out)
    if out.exists():
        raise BagError(f"{out}: exists already, not overwriting; choose a new --out")
    tcu_map = load_map(map_path)
    step = tcu_map.step_s if step_s is None else float(step_s)
    if not (math.isfinite(step) and step > 0):
        raise TcuImportError("--step", "value", f"must be > 0, got {step_s!r}")
    step_ns = int(round(step * _NS))
    if step_ns < 1 or abs(step_ns - step * _NS) > 1e-3:
        raise TcuImportError("--step" if step_s is not None else tcu_map.path, "step_s",
                             f"{step:g} s is not a whole number of nanoseconds")
    mode: Resample = tcu_map.resample if resample is None else resample
    if mode not in RESAMPLE_MODES:
        raise TcuImportError("--resample", "value", f"{mode!r} is not one of {', '.join(RESAMPLE_MODES)}")
    t, lines, raw = read_csv(csv_path, tcu_map)
    if t[-1] / step >= MAX_IMPORT_STEPS:
        where = "--step" if step_s is not None else f"{csv_path}: row {lines[-1]}, column {tcu_map.time.column!r}"
        raise TcuImportError(where, "time span",
                             f"the recording spans {t[-1]:g} s from its time origin: {t[-1] / step:.3g} steps of "
                             f"{step:g} s, more than the {MAX_IMPORT_STEPS:g} one import may have")
    row_ns = np.round(t * _NS).astype(np.int64)
    n_steps = int(row_ns[-1] // step_ns) + 1
    stamps = np.arange(n_steps, dtype=np.int64) * step_ns
    scalars = {f: _resampled(s, row_ns, raw, stamps, mode) for f, s in tcu_map.scalars.items()}
    clutches = {c: _resampled(s, row_ns, raw, stamps, mode) for c, s in tcu_map.clutches.items()}
    sleeves = {c: _resampled(s, row_ns, raw, stamps, mode) for c, s in tcu_map.sleeves.items()}
    defaults = {"engine_torque_request_nm": math.nan, "throttle": 0.0, "brake_pressure_pa": 0.0}
    with BagWriter(out) as writer:
        writer.set_custom_data("tcu_import", str(csv_path.resolve()))
        writer.set_custom_data("tcu_import_map", str(Path(map_path).resolve()))
        writer.set_custom_data("tcu_import_resample", mode)
        writer.set_custom_data("tcu_import_step_s", repr(step))
        writer.add_topic(TOPIC, MSGTYPE)
        for k in range(n_steps):
            values = {f: float(scalars[f][k]) if f in scalars else d for f, d in defaults.items()}
            msg = builders.tcu_command_msg(
                k, int(stamps[k]), **values,
                clutches={c: float(v[k]) for c, v in clutches.items()},
                sleeves={s: float(v[k]) for s, v in sleeves.items()})
            writer.write_message(TOPIC, int(stamps[k]), msg)
    return ImportSummary(bag_path=out, messages=n_steps, step_s=step, duration_s=n_steps * step, resample=mode,
                         clutch_names=tuple(clutches), sleeve_names=tuple(sleeves))


# -- command line ---------------------------------------------------------------------------


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Options of ``transmission-sim tcu-import``."""
    p.add_argument("csv", help="CSV of recorded TCU variables (header row, one row per sample)")
    p.add_argument("--map", required=True, metavar="MAP.yaml",
                   help="column mapping, units and resampling (see config/tcu_maps/)")
    p.add_argument("--out", required=True, metavar="DIR", help="output bag directory (must not exist)")
    p.add_argument("--step", type=float, default=None, metavar="S",
                   help="exchange step of the bag (s; default: the map's step_s, else 1e-3)")
    p.add_argument("--resample", choices=RESAMPLE_MODES, default=None,
                   help="linear interpolation (default) or zero-order hold; overrides the map's resample")


def run(args: argparse.Namespace) -> int:
    """``transmission-sim tcu-import``: import, print the summary; errors propagate (exit 2)."""
    summary = import_csv(args.csv, args.map, args.out, step_s=args.step, resample=args.resample)
    print(summary.to_text())
    return 0
