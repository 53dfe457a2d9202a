"""Building /diagnostics messages (diagnostic_msgs/DiagnosticArray) from plain key/values."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from transmission_sim.nodes.convert import header


def diagnostic_array(time_ns: int, name: str, message: str, values: Mapping[str, Any],
                     level: bytes = DiagnosticStatus.OK) -> DiagnosticArray:
    """One-status DiagnosticArray; ``values`` are formatted with ``str``."""
    status = DiagnosticStatus(level=level, name=name, message=message, hardware_id="transmission_sim")
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
    return DiagnosticArray(header=header(time_ns), status=[status])
