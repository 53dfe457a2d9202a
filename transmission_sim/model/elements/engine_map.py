"""Engine map: engine torque over engine speed and throttle, bilinear in a table (001).

001 ("Calculation of input torque") defines the engine output torque as a function of engine
speed and throttle opening, ``T_e = f(n_e, alpha)``, without giving the function; here it is a
measured-style full-load / part-load table, interpolated bilinearly. With the speed axis
``s_0 < ... < s_{m-1}`` (rad/s), the throttle axis ``a_0 < ... < a_{n-1}`` (-, 0..1) and the
table ``T[i][j]`` (N m, row i = speed s_i, column j = throttle a_j), for ``s_i <= w <= s_{i+1}``
and ``a_j <= x <= a_{j+1}``::

    t_s = (w - s_i) / (s_{i+1} - s_i),   t_a = (x - a_j) / (a_{j+1} - a_j)
    T_e = (1-t_s)(1-t_a) T[i][j] + t_s (1-t_a) T[i+1][j] + (1-t_s) t_a T[i][j+1] + t_s t_a T[i+1][j+1]

``w = omega_a - omega_b`` is the engine speed relative to the housing (``body_b`` = ``ground``,
the default) and ``x = u[0]`` the throttle (pedal position) of the step. Outside the table the
speed and the throttle are **clamped** to the end points of their axes (the torque is held
constant beyond the table; no extrapolation), so an engine below idle or above the rated speed
keeps the edge value of the table: give the axes the full speed range the run can reach.

Sign: the engine drives ``body_a`` (the crank / flywheel): ``tau_a = +T_e``, i.e. the nl-slot
torque is ``T = -T_e`` (transmitted from body_a to body_b, docs/shifting_elements.md).
Negative table entries (throttle 0: friction and pumping drag) brake the engine.
Reported "loss" power ``T * w = -T_e * w`` (W): negative while the engine delivers power.

YAML keys: ``name``, ``body_a``, ``body_b`` (default ``ground``), exactly one of
``speed_axis_rpm`` (rpm) or ``speed_axis_rad_s`` (rad/s), ``throttle_axis`` (-), and
``torque_table_nm`` (N m, one row per speed point, one column per throttle point).
Limits: at least 2 points per axis, both axes strictly increasing, speeds >= 0, throttle
within [0, 1], every table entry finite, and ``2 + m + n + m*n <= 64`` floats in the kernel row
(e.g. 7 speeds x 6 throttle points).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from ..fields import Fields
from .base import NL_WIDTH, NlElement, body_or_ground, body_ref

__all__ = ["EngineMap", "engine_map_torque"]

"""Floats in one nl kernel row (docs/shifting_elements.md)."""

_RPM = math.pi / 30.0  # rad/s per rpm


def _axis(f: Fields, key: str, scale: float) -> tuple[float, ...]:
    """A strictly increasing list of >= 2 finite numbers at ``key``, times ``scale``."""
    raw = f.sequence(key)
    if len(raw) < 2:
        raise f.error(key, f"needs at least 2 points, got {len(raw)}")
    vals = []
    for i, v in enumerate(raw):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise f.error(f"{key}[{i}]", f"expected a finite number, got {v!r}")
        if i and not v > raw[i - 1]:
            raise f.error(f"{key}[{i}]", f"axis must increase strictly ({raw[i - 1]!r} -> {v!r})")
        vals.append(float(v) * scale)
    return tuple(vals)


@dataclass(frozen=True)
class EngineMap(NlElement):
    """Engine torque table on ``body_a`` (crank) against ``body_b`` (housing)."""

    TYPE: ClassVar[str] = "engine_map"
    KERNEL_ID: ClassVar[int] = 6

    name: str
    body_a: str
    speed_axis_rad_s: tuple[float, ...]
    throttle_axis: tuple[float, ...]
    torque_table_nm: tuple[tuple[float, ...], ...]  # [speed][throttle]
    body_b: str = "ground"

    @classmethod
    def from_fields(cls, f: Fields, bodies: Sequence[str]) -> EngineMap:
        name = f.string("name")
        body_a = body_ref(f, "body_a", bodies)
        body_b = body_or_ground(f, "body_b", bodies, default="ground")
        if body_a == body_b:
            raise f.error("body_b", f"needs two different bodies, got {body_b!r} twice")
        has_rpm, has_rad = f.has("speed_axis_rpm"), f.has("speed_axis_rad_s")
        if has_rpm == has_rad:
            what = "both given" if has_rpm else "required key is missing"
            raise f.error("speed_axis_rpm", f"give exactly one of speed_axis_rpm or speed_axis_rad_s ({what})")
        speed_key = "speed_axis_rpm" if has_rpm else "speed_axis_rad_s"
        speeds = _axis(f, speed_key, _RPM if has_rpm else 1.0)
        if speeds[0] < 0.0:
            raise f.error(f"{speed_key}[0]", f"engine speed must be >= 0, got {f.raw[speed_key][0]!r}")
        throttle = _axis(f, "throttle_axis", 1.0)
        if throttle[0] < 0.0 or throttle[-1] > 1.0:
            raise f.error("throttle_axis", f"throttle must lie within [0, 1], got {throttle[0]:g} .. {throttle[-1]:g}")
        raw_table = f.sequence("torque_table_nm")
        if len(raw_table) != len(speeds):
            raise f.error(
                "torque_table_nm", f"expected {len(speeds)} rows (one per {speed_key} point), got {len(raw_table)}"
            )
        table = []
        for i, row in enumerate(raw_table):
            key = f"torque_table_nm[{i}]"
            if not isinstance(row, list) or len(row) != len(throttle):
                got = f"{len(row)} values" if isinstance(row, list) else repr(row)
                want = f"a list of {len(throttle)} values (one per throttle_axis point)"
                raise f.error(key, f"expected {want}, got {got}")
            for j, v in enumerate(row):
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise f.error(f"{key}[{j}]", f"expected a finite torque (N m), got {v!r}")
            table.append(tuple(float(v) for v in row))
        n_floats = 2 + len(speeds) + len(throttle) + len(speeds) * len(throttle)
        if n_floats > NL_WIDTH:
            raise f.error(
                "torque_table_nm",
                f"{len(speeds)} x {len(throttle)} table needs {n_floats} kernel floats (at most {NL_WIDTH})",
            )
        f.done()
        return cls(
            name=name,
            body_a=body_a,
            body_b=body_b,
            speed_axis_rad_s=speeds,
            throttle_axis=throttle,
            torque_table_nm=tuple(table),
        )

    def kernel_row(self) -> tuple[float, ...]:
        """(m, n, s_0..s_{m-1} rad/s, a_0..a_{n-1}, T[0][0..n-1], ..., T[m-1][..]) - the ``p`` of
        :func:`engine_map_torque` (table row-major, speed-major)."""
        flat = tuple(v for row in self.torque_table_nm for v in row)
        head = (float(len(self.speed_axis_rad_s)), float(len(self.throttle_axis)))
        return (*head, *self.speed_axis_rad_s, *self.throttle_axis, *flat)

    def named_speeds_rad_s(self) -> tuple[float, ...]:
        return (self.speed_axis_rad_s[-1],)  # the top of the axis: the map covers the speeds the run reaches

    def torque_nm(self, speed_rad_s: float, throttle: float) -> float:
        """Engine torque T_e (N m) at ``speed_rad_s`` and ``throttle``, plain Python (tests, setup)."""
        p = np.array(self.kernel_row())
        u = np.array([throttle, 0.0, math.nan])
        return -float(engine_map_torque(0.0, speed_rad_s, 0.0, p, u)[0])


@njit(cache=True, _nrt=False)
def _segment(x: float, p: np.ndarray, i0: int, n: int) -> tuple[int, float]:
    """(k, t): x clamped to axis p[i0:i0+n] lies at p[i0+k] + t*(p[i0+k+1] - p[i0+k]), 0 <= t <= 1."""
    if x <= p[i0]:
        return 0, 0.0
    if x >= p[i0 + n - 1]:
        return n - 2, 1.0
    k = 0
    while x > p[i0 + k + 1]:
        k += 1
    return k, (x - p[i0 + k]) / (p[i0 + k + 1] - p[i0 + k])


@njit(cache=True, _nrt=False)
def engine_map_torque(d, wa, wb, p, u):  # noqa: ARG001 - nl slot signature (d unused)
    """(T, loss_w): T = -T_e (N m, the engine drives body_a) and T * w (W, negative when driving).

    p = :meth:`EngineMap.kernel_row`; w = wa - wb (rad/s); throttle = u[0], both clamped to the axes.
    """
    m = int(p[0])
    n = int(p[1])
    w = wa - wb
    i, ts = _segment(w, p, 2, m)  # speed cell, clamped
    j, ta = _segment(u[0], p, 2 + m, n)  # throttle cell, clamped
    t0 = 2 + m + n  # table start, T[i][j] = p[t0 + i*n + j]
    t_e = (
        (1.0 - ts) * (1.0 - ta) * p[t0 + i * n + j]
        + ts * (1.0 - ta) * p[t0 + (i + 1) * n + j]
        + (1.0 - ts) * ta * p[t0 + i * n + j + 1]
        + ts * ta * p[t0 + (i + 1) * n + j + 1]
    )  # 001 "Calculation of input torque": T_e = f(n_e, throttle), bilinear in the table
    return -t_e, -t_e * w


# the compiled law of each element class above (NlElement.LAW)
EngineMap.LAW = staticmethod(engine_map_torque)
