"""Fixed-layout CDR encoders of the high-rate simulator messages: numbers straight into bytes. Pure.

Once a run's names and sample counts are known, every message of a topic has the same byte
layout: the CDR (XCDR1, little endian, encapsulation header ``00 01 00 00``) walk of its ``.msg``
fields puts each number at a fixed offset. :class:`FixedLayout` walks the typestore's field
definitions once for those strings and lengths, keeps the bytes with every number zero as a
template and the offset of every numeric field; an encode is then one copy of the template, one
``struct.pack_into`` per scalar and one ``tobytes`` per array (issue 13: about 10x faster than
building a rosbags message object and serializing it). The bytes are those rosbags'
``serialize_cdr`` writes for the same values (``tests/bag/test_encoders.py`` compares them for
every shipped scenario), and rclpy publishes them as they are (``Publisher.publish(bytes)``).

CDR rules used (OMG DDS-XTypes 1.3, 7.4.3.5 XCDR1; what rosbags and Fast CDR write): a primitive
is aligned to its size counted from the end of the encapsulation header; a string is a uint32
length including the NUL, the bytes and the NUL; a sequence is a uint32 count and its elements;
an empty sequence of primitives has no alignment padding after its count.

The per-topic encoders below (:class:`DrivelineStateEncoder`, ...) take the fields that change
per step, with the argument names of :mod:`transmission_sim.bag.builders`; a layout is built per
distinct set of strings and lengths and cached, so a message whose lengths change is still right.
"""

from __future__ import annotations

import struct
import sys
from collections.abc import Sequence
from typing import Any, Final

import numpy as np
from rosbags.typesys.store import Nodetype

from transmission_sim.bag.builders import time_parts
from transmission_sim.bag.errors import BagError
from transmission_sim.bag.typestore import TOPICS, typestore

__all__ = [
    "BearingForcesEncoder",
    "ClockEncoder",
    "DrivelineStateEncoder",
    "EngineExcitationEncoder",
    "FixedLayout",
    "HousingAccelerationEncoder",
    "TcuCommandEncoder",
]

if sys.byteorder != "little":  # pragma: no cover - every platform this runs on is little endian
    raise ImportError("transmission_sim.bag.encoders writes little-endian CDR from native float64 arrays")

_ENCAPSULATION: Final = b"\x00\x01\x00\x00"  # CDR_LE
_PRIMITIVES: Final = {"float64": "d", "uint64": "Q", "int64": "q", "uint32": "I", "int32": "i"}
_TIME: Final = struct.Struct("<iI")


def _align(buf: bytearray, size: int) -> None:
    buf.extend(bytes(-(len(buf) - 4) % size))


def _string(buf: bytearray, text: str) -> None:
    raw = text.encode()
    _align(buf, 4)
    buf.extend(struct.pack("<I", len(raw) + 1))
    buf.extend(raw)
    buf.append(0)


class FixedLayout:
    """The CDR bytes of ``msgtype`` for fixed strings and sequence lengths, and where its numbers go.

    Args:
        msgtype: e.g. ``transmission_sim_msgs/msg/DrivelineState``.
        strings: field path (``frf_set``, ``body_names``, ``header.frame_id``) -> its string or
            sequence of strings; strings not named are empty.
        lengths: field path -> length of each numeric sequence (required for every one).

    Raises:
        BagError: a numeric sequence without a length, or a field type this encoder does not
            write (nested sequences of messages: the diagnostics, which are not high-rate).
    """

    def __init__(self, msgtype: str, strings: dict[str, Any], lengths: dict[str, int]) -> None:
        self.msgtype = msgtype
        self._buf = bytearray(_ENCAPSULATION)
        self.slots: dict[str, tuple[int, int, struct.Struct | None]] = {}
        """field path -> (byte offset, element count, struct of a scalar or None for a sequence)."""
        self._walk(msgtype, "", strings, lengths)
        self.template: bytes = bytes(self._buf)
        """The message with every number zero."""
        del self._buf
        numbers = sorted((offset, offset + (8 * n if st is None else st.size)) for offset, n, st in self.slots.values())
        starts = [0] + [end for _, end in numbers]
        ends = [begin for begin, _ in numbers] + [len(self.template)]
        self._fixed_spans = [(a, b) for a, b in zip(starts, ends) if b > a]
        """Byte ranges no number is written into: the encapsulation, strings, counts, padding."""

    def matches(self, data: bytes) -> bool:
        """Whether ``data`` is a message of this layout: the same length and the same bytes outside the
        numbers (names, counts), so that :meth:`read` reads what it names."""
        template = self.template
        return len(data) == len(template) and all(data[a:b] == template[a:b] for a, b in self._fixed_spans)

    def read(self, data: bytes, path: str) -> Any:
        """The value at ``path`` of a message of this layout (:meth:`matches`): a number, or a
        read-only float64 array over ``data``."""
        offset, n, st = self.slots[path]
        if st is not None:
            return st.unpack_from(data, offset)[0]
        return np.frombuffer(data, dtype=np.float64, count=n, offset=offset)

    def _walk(self, msgtype: str, prefix: str, strings: dict[str, Any], lengths: dict[str, int]) -> None:
        for name, (nodetype, desc) in typestore().fielddefs[msgtype][1]:
            path = prefix + name
            buf = self._buf
            if nodetype == Nodetype.NAME:
                self._walk(desc, path + ".", strings, lengths)
            elif nodetype == Nodetype.BASE and desc[0] == "string":
                _string(buf, str(strings.get(path, "")))
            elif nodetype == Nodetype.BASE and desc[0] in _PRIMITIVES:
                st = struct.Struct("<" + _PRIMITIVES[desc[0]])
                _align(buf, st.size)
                self.slots[path] = (len(buf), 1, st)
                buf.extend(bytes(st.size))
            elif nodetype == Nodetype.SEQUENCE and desc[0][0] == Nodetype.BASE and desc[0][1][0] == "string":
                names = [str(s) for s in strings.get(path, ())]
                _align(buf, 4)
                buf.extend(struct.pack("<I", len(names)))
                for s in names:
                    _string(buf, s)
            elif nodetype == Nodetype.SEQUENCE and desc[0][0] == Nodetype.BASE and desc[0][1][0] == "float64":
                if path not in lengths:
                    raise BagError(f"encoder {msgtype}: no length given for {path!r}")
                n = int(lengths[path])
                _align(buf, 4)
                buf.extend(struct.pack("<I", n))
                if n:
                    _align(buf, 8)
                self.slots[path] = (len(buf), n, None)
                buf.extend(bytes(8 * n))
            else:
                raise BagError(f"encoder {msgtype}: field {path!r} of type {desc!r} is not supported")

    def fill(self, buf: bytearray, path: str, value: Any) -> None:
        """Write ``value`` (a number, or an array of the layout's length) into ``buf`` at ``path``."""
        self.packer((path,))(buf, (value,))

    def packer(self, paths: Sequence[str]) -> _Packer:
        """A function ``(buf, values)`` that writes ``values[i]`` at ``paths[i]``."""
        return _Packer(self.msgtype, [(p, *self.slots[p]) for p in paths])


class _Packer:
    """Writes the values of some fields of one layout, in a fixed order."""

    def __init__(self, msgtype: str, slots: list[tuple[str, int, int, struct.Struct | None]]) -> None:
        self._msgtype = msgtype
        self._slots = slots

    def __call__(self, buf: bytearray, values: Sequence[Any]) -> None:
        for (path, offset, n, st), value in zip(self._slots, values):
            if st is not None:
                st.pack_into(buf, offset, value)
                continue
            raw = np.ascontiguousarray(value, dtype=np.float64).tobytes()
            if len(raw) != 8 * n:
                raise BagError(f"encoder {self._msgtype}: {path} has {len(raw) // 8} elements, expected {n}")
            buf[offset : offset + 8 * n] = raw


def _stamp(buf: bytearray, offset: int, time_ns: int) -> None:
    _TIME.pack_into(buf, offset, *time_parts(time_ns))


class _Encoder:
    """Layouts of one message type, each with the template and the packer of the fields that
    change per message (``FIELDS``, after the stamp), cached per key of strings and lengths."""

    MSGTYPE = ""
    STAMP = "header.stamp.sec"
    FIELDS: tuple[str, ...] = ()

    def __init__(self) -> None:
        self._layouts: dict[tuple[Any, ...], tuple[bytes, int, _Packer, FixedLayout]] = {}

    def _layout(self, key: tuple[Any, ...], strings: dict[str, Any], lengths: dict[str, int],
                fixed: dict[str, Any] | None = None) -> tuple[bytes, int, _Packer, FixedLayout]:
        entry = self._layouts.get(key)
        if entry is None:
            layout = FixedLayout(self.MSGTYPE, strings, lengths)
            buf = bytearray(layout.template)
            for path, value in (fixed or {}).items():
                layout.fill(buf, path, value)
            layout.template = bytes(buf)  # with the fixed numbers: what matches() compares
            entry = self._layouts[key] = (layout.template, layout.slots[self.STAMP][0], layout.packer(self.FIELDS),
                                          layout)
        return entry

    @staticmethod
    def _encode(entry: tuple[bytes, int, _Packer, FixedLayout], stamp_ns: int, values: Sequence[Any]) -> bytes:
        template, stamp_at, pack, _ = entry
        buf = bytearray(template)
        _stamp(buf, stamp_at, stamp_ns)
        pack(buf, values)
        return bytes(buf)


class ClockEncoder(_Encoder):
    """rosgraph_msgs/Clock."""

    MSGTYPE = TOPICS["/clock"]
    STAMP = "clock.sec"

    def __call__(self, time_ns: int) -> bytes:
        return self._encode(self._layout((), {}, {}), time_ns, ())


class EngineExcitationEncoder(_Encoder):
    """transmission_sim_msgs/EngineExcitation (arguments as ``builders.engine_excitation_msg``)."""

    MSGTYPE = TOPICS["/engine/excitation"]
    FIELDS = ("step", "mean_torque_nm", "order", "amplitude_nm", "phase_rad")

    def __call__(self, step: int, stamp_ns: int, mean_torque_nm: float, order: Any, amplitude_nm: Any,
                 phase_rad: Any) -> bytes:
        n = len(order)
        entry = self._layout((n,), {}, {"order": n, "amplitude_nm": n, "phase_rad": n})
        return self._encode(entry, stamp_ns, (int(step), float(mean_torque_nm), order, amplitude_nm, phase_rad))


class TcuCommandEncoder(_Encoder):
    """transmission_sim_msgs/TcuCommand; clutch and sleeve names with their values in the same order."""

    MSGTYPE = TOPICS["/tcu/command"]
    FIELDS = ("step", "engine_torque_request_nm", "throttle", "brake_pressure_pa", "clutch_capacity_nm",
              "sleeve_position_m")

    def __call__(self, step: int, stamp_ns: int, engine_torque_request_nm: float, throttle: float,
                 brake_pressure_pa: float, clutch_names: Sequence[str], clutch_capacity_nm: Any,
                 sleeve_names: Sequence[str], sleeve_position_m: Any) -> bytes:
        key = (tuple(clutch_names), tuple(sleeve_names))
        entry = self._layout(key, {"clutch_names": key[0], "sleeve_names": key[1]},
                             {"clutch_capacity_nm": len(key[0]), "sleeve_position_m": len(key[1])})
        return self._encode(entry, stamp_ns, (int(step), float(engine_torque_request_nm), float(throttle),
                                              float(brake_pressure_pa), clutch_capacity_nm, sleeve_position_m))


class _FixedEncoder(_Encoder):
    """An encoder of one layout (fixed names and lengths), which also reads its messages back."""

    _entry: tuple[bytes, int, _Packer, FixedLayout]
    TOPIC = ""

    def decode(self, data: bytes, *paths: str) -> list[Any]:
        """The values at ``paths`` of the serialized message ``data`` (arrays are read-only views).

        Raises:
            BagError: ``data`` is not a message of this layout (other names or sample counts).
        """
        layout = self._entry[3]
        if not layout.matches(data):
            raise BagError(f"{self.TOPIC}: a message of {len(data)} bytes does not match this run's layout "
                           f"({len(layout.template)} bytes: names, counts and samples per step of the scenario)")
        return [layout.read(data, p) for p in paths]


class DrivelineStateEncoder(_FixedEncoder):
    """transmission_sim_msgs/DrivelineState of one model: the names, the mesh constants, the sample
    period and the samples per step are fixed at construction; the call takes the step's values
    (batched arrays [sample][mesh], flattened row-major)."""

    TOPIC = "/driveline/state"
    MSGTYPE = TOPICS[TOPIC]
    FIELDS = ("step", "time_s", "angle_rad", "speed_rad_s", "coupling_torque_nm", "coupling_loss_power_w",
              "mesh_displacement_m", "mesh_velocity_m_s", "mesh_acceleration_m_s2", "mesh_force_n")

    def __init__(self, body_names: Sequence[str], coupling_names: Sequence[str], mesh_names: Sequence[str],
                 mesh_half_backlash_m: Any, mesh_output_base_radius_m: Any, sample_period_s: float,
                 samples_per_step: int) -> None:
        super().__init__()
        nb, nc, nm, ns = len(body_names), len(coupling_names), len(mesh_names), int(samples_per_step)
        strings = {"body_names": list(body_names), "coupling_names": list(coupling_names), "mesh_names": list(mesh_names)}
        lengths = {"angle_rad": nb, "speed_rad_s": nb, "coupling_torque_nm": nc, "coupling_loss_power_w": nc,
                   "mesh_half_backlash_m": nm, "mesh_output_base_radius_m": nm}
        lengths |= dict.fromkeys(self.FIELDS[6:], ns * nm)
        self._entry = self._layout((), strings, lengths, {
            "mesh_half_backlash_m": mesh_half_backlash_m, "mesh_output_base_radius_m": mesh_output_base_radius_m,
            "sample_period_s": float(sample_period_s), "samples_per_step": ns})

    @classmethod
    def of_model(cls, model: Any, sample_period_s: float, samples_per_step: int) -> DrivelineStateEncoder:
        """The encoder of a compiled model's states (its body, coupling and mesh names, the mesh
        backlash and base radii): what the integrator publishes and ``simulate`` records."""
        return cls(model.body_names, model.coupling_names, model.mesh_names, model.mesh_half_backlash_m,
                   model.mesh_output_base_radius_m, sample_period_s, samples_per_step)

    def __call__(self, step: int, stamp_ns: int, time_s: float, angle_rad: Any, speed_rad_s: Any,
                 coupling_torque_nm: Any, coupling_loss_power_w: Any, mesh_displacement_m: Any,
                 mesh_velocity_m_s: Any, mesh_acceleration_m_s2: Any, mesh_force_n: Any) -> bytes:
        return self._encode(self._entry, stamp_ns, (
            int(step), float(time_s), angle_rad, speed_rad_s, coupling_torque_nm, coupling_loss_power_w,
            mesh_displacement_m, mesh_velocity_m_s, mesh_acceleration_m_s2, mesh_force_n))


class _BatchEncoder(_FixedEncoder):
    """A batched message of fixed names, sample period and samples per step: BearingForces and
    HousingAcceleration."""

    VALUES = ""
    NAMES = ""
    PER_NAME = 1

    def __init__(self, names: Sequence[str], sample_period_s: float, samples_per_step: int,
                 strings: dict[str, str] | None = None) -> None:
        super().__init__()
        ns = int(samples_per_step)
        self._entry = self._layout((), {self.NAMES: list(names), **(strings or {})},
                                   {self.VALUES: ns * len(names) * self.PER_NAME},
                                   {"sample_period_s": float(sample_period_s), "samples_per_step": ns})

    def __call__(self, step: int, stamp_ns: int, values: Any) -> bytes:
        return self._encode(self._entry, stamp_ns, (int(step), values))


class BearingForcesEncoder(_BatchEncoder):
    """transmission_sim_msgs/BearingForces: ``values`` [sample][bearing][xyz] (N)."""

    TOPIC = "/driveline/bearing_forces"
    MSGTYPE = TOPICS[TOPIC]
    FIELDS = ("step", "force_n")
    NAMES, VALUES, PER_NAME = "bearing_names", "force_n", 3


class HousingAccelerationEncoder(_BatchEncoder):
    """transmission_sim_msgs/HousingAcceleration: ``values`` [sample][channel] (m/s^2)."""

    TOPIC = "/housing/acceleration"
    MSGTYPE = TOPICS[TOPIC]
    FIELDS = ("step", "acceleration_m_s2")
    NAMES, VALUES = "channel_names", "acceleration_m_s2"

    def __init__(self, names: Sequence[str], sample_period_s: float, samples_per_step: int, frf_set: str) -> None:
        super().__init__(names, sample_period_s, samples_per_step, {"frf_set": str(frf_set)})
