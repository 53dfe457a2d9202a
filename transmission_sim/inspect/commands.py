"""``transmission-sim topics | echo | hz | diag``: live inspection without ros2cli.

Each command joins the graph with its own node (:class:`~transmission_sim.inspect.graph.GraphSession`:
``$ROS_DOMAIN_ID`` or ``--domain-id``, loopback discovery unless set), waits up to
``--discovery-timeout`` (default 3 s) for its topic, resolves the message type from the graph and
imports its rclpy class, and subscribes BEST_EFFORT (``--reliable`` for every sample).

Exit codes: 0 done; 1 the topic exists but nothing arrived within ``--timeout``; 2 unknown topic,
type or field (raised as :class:`InspectError`, a ``ValueError``, which ``transmission-sim`` maps
to 2); 130 interrupted.

``add_arguments(name, parser)`` declares each command's options; ``run(name, args)`` runs it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

from transmission_sim.inspect.errors import InspectError, NoMessageError
from transmission_sim.inspect.fmt import DEFAULT_MAX_ITEMS, format_value, select
from transmission_sim.inspect.graph import (DISCOVERY_TIMEOUT_S, HIDDEN_TOPICS, GraphSession,
                                            import_message, inspector_qos)
from transmission_sim.inspect.stats import RateMeter, cdr_stamp_ns

__all__ = ["COMMANDS", "add_arguments", "diag", "echo", "hz", "run", "topics"]

COMMANDS = {
    "topics": "list the live topics: type, publishers, subscribers, measured rate",
    "echo": "print decoded messages of a live topic (YAML-ish)",
    "hz": "measure the rate of a live topic (inter-arrival min / max / std, sim-time rate)",
    "diag": "print the live /diagnostics key/values",
    "foxglove": "forward the simulator topics to a Foxglove WebSocket server on 127.0.0.1",
}
"""Command name -> one-line help."""

_LEVELS = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--domain-id", type=int, default=None, metavar="N",
                   help="ROS_DOMAIN_ID to join (default: $ROS_DOMAIN_ID)")
    p.add_argument("--discovery-timeout", type=float, default=DISCOVERY_TIMEOUT_S, metavar="S",
                   help=f"wait this long for the topic to be discovered (default {DISCOVERY_TIMEOUT_S:g} s)")
    p.add_argument("--reliable", action="store_true",
                   help="subscribe RELIABLE (every sample) instead of BEST_EFFORT")


def add_arguments(name: str, p: argparse.ArgumentParser) -> None:
    """Declare the options of inspection command ``name`` on ``p``."""
    if name == "foxglove":
        from transmission_sim.inspect.foxglove_bridge import add_arguments as add_bridge

        add_bridge(p)
        return
    _common(p)
    if name == "topics":
        p.add_argument("--duration", type=float, default=1.0, metavar="S",
                       help="measure each rate over this long (default 1 s; 0 = no rates)")
        p.add_argument("--all", action="store_true", help="also list /rosout and /parameter_events")
        p.add_argument("--json", action="store_true", help="one JSON object per topic, one per line")
    elif name == "echo":
        p.add_argument("topic", help="topic name, e.g. /driveline/state")
        p.add_argument("--field", metavar="PATH",
                       help="print only this field: speed_rad_s, header.stamp.sec, status[0].values ...")
        p.add_argument("--once", action="store_true", help="print one message and exit")
        p.add_argument("--count", type=int, default=None, metavar="N", help="print N messages and exit")
        p.add_argument("--full", action="store_true",
                       help=f"print long arrays in full (default: summarize past {DEFAULT_MAX_ITEMS} elements)")
        p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                       help="with --once/--count: give up (exit 1) when nothing arrives for this long (default 10 s)")
    elif name == "hz":
        p.add_argument("topic", help="topic name, e.g. /clock")
        p.add_argument("--window", type=int, default=10_000, metavar="N",
                       help="statistics over the last N intervals (default 10000)")
        p.add_argument("--duration", type=float, default=None, metavar="S",
                       help="measure for S seconds, print the result and exit (default: until Ctrl-C)")
        p.add_argument("--json", action="store_true", help="print the final statistics as JSON")
        p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                       help="give up (exit 1) when no first message arrives within this long (default 10 s)")
    elif name == "diag":
        p.add_argument("--once", action="store_true", help="print one DiagnosticArray and exit")
        p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                       help="with --once: give up (exit 1) when nothing arrives for this long (default 10 s)")
    else:
        raise KeyError(name)


def run(name: str, args: argparse.Namespace) -> int:
    """Run inspection command ``name``; return its exit code (see the module docstring)."""
    if name == "foxglove":
        from transmission_sim.inspect.foxglove_bridge import run_bridge

        return run_bridge(args)
    func = {"topics": topics, "echo": echo, "hz": hz, "diag": diag}[name]
    try:
        return func(args)
    except NoMessageError as err:
        print(f"transmission-sim {name}: {err}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # `... | head`
        return 0


def _now_ns() -> int:
    return time.monotonic_ns()


def _topic(name: str) -> str:
    return name if name.startswith("/") else "/" + name


# -- topics ---------------------------------------------------------------------------------


def topics(args: argparse.Namespace) -> int:
    """List topics with type, publisher / subscriber counts and the rate measured over ``--duration``."""
    with GraphSession(args.domain_id) as g:
        found, stable = g.wait_for_topics(args.discovery_timeout)
        names = sorted(t for t in found if args.all or t not in HIDDEN_TOPICS)
        if not names:
            print(f"(no topics on ROS_DOMAIN_ID {g.domain} after {args.discovery_timeout:g} s of discovery)",
                  file=sys.stderr)
            return 0
        if not stable:
            print(f"transmission-sim topics: warning: the graph was still changing after {args.discovery_timeout:g} s"
                  " of discovery: the list may be incomplete (--discovery-timeout S to wait longer)", file=sys.stderr)
        meters: dict[str, RateMeter] = {}
        subs = []
        if args.duration > 0:
            qos = inspector_qos(depth=1000, reliable=args.reliable)
            for name in names:
                try:
                    cls = import_message(found[name][0], name)
                except InspectError:
                    continue  # listed with rate "?"
                meter = meters[name] = RateMeter(window=100_000)

                def on_raw(data: bytes, meter: RateMeter = meter) -> None:
                    meter.add(_now_ns())
                subs.append(g.node.create_subscription(cls, name, on_raw, qos, raw=True))
            # Measure for --duration from the first arrival (matching a new reader can take a
            # moment on a loaded machine), at most 3 s longer; rates come from the arrival spread.
            first: list[float] = []

            def measured() -> bool:
                if not first and any(m.count for m in meters.values()):
                    first.append(time.monotonic())
                return bool(first) and time.monotonic() - first[0] >= args.duration
            g.spin_until(measured, args.duration + 3.0)
        rows = []
        for name in names:
            pubs, subs_n = g.endpoint_counts(name)
            meter = meters.get(name)
            stats = meter.stats() if meter is not None else None
            rate: float | None = stats.rate_hz if stats is not None else None
            rows.append({"topic": name, "type": ", ".join(found[name]), "publishers": pubs,
                         "subscribers": subs_n, "rate_hz": rate,
                         "received": meter.count if meter is not None else None})
    if args.json:
        for row in rows:
            print(json.dumps(row))
        return 0
    wt = max(len("topic"), *(len(r["topic"]) for r in rows))
    wy = max(len("type"), *(len(r["type"]) for r in rows))
    print(f"{'topic':<{wt}}  {'type':<{wy}}  {'pubs':>4}  {'subs':>4}  {'rate (Hz)':>10}")
    for r in rows:
        if r["rate_hz"] is not None:
            rate_text = f"{r['rate_hz']:.1f}"
        elif args.duration <= 0:
            rate_text = "-"
        elif r["received"] is None:
            rate_text = "?"  # type not importable
        else:
            rate_text = f"({r['received']} msg)"
        print(f"{r['topic']:<{wt}}  {r['type']:<{wy}}  {r['publishers']:>4}  {r['subscribers']:>4}  {rate_text:>10}")
    return 0


# -- echo -----------------------------------------------------------------------------------


def echo(args: argparse.Namespace) -> int:
    """Print decoded messages of one topic (``---`` between messages)."""
    topic = _topic(args.topic)
    count = 1 if args.once else args.count
    if count is not None and count < 1:
        raise InspectError(f"--count {count}: must be >= 1")
    max_items = None if args.full else DEFAULT_MAX_ITEMS
    with GraphSession(args.domain_id) as g:
        msgtype = g.wait_for_topic(topic, args.discovery_timeout)
        cls = import_message(msgtype, topic)
        if args.field:  # check the path on an empty message first: a typo fails before any wait
            _check_field(cls(), args.field, f"topic {topic} ({msgtype})")
        state = {"printed": 0, "last": time.monotonic(), "error": None}

        def on_message(msg: Any) -> None:
            if count is not None and state["printed"] >= count:
                return
            try:
                value = select(msg, args.field, f"topic {topic}") if args.field else msg
            except InspectError as err:  # e.g. an index beyond this message's array
                state["error"] = err
                return
            if state["printed"]:
                print("---")
            print(format_value(value, max_items), flush=True)
            state["printed"] += 1
            state["last"] = time.monotonic()

        g.node.create_subscription(cls, topic, on_message, inspector_qos(depth=100, reliable=args.reliable))
        state["last"] = time.monotonic()
        while count is None or state["printed"] < count:
            g.spin_once(0.1)
            if state["error"] is not None:
                raise state["error"]  # type: ignore[misc]
            if count is not None and time.monotonic() - state["last"] > args.timeout:
                raise NoMessageError(f"topic {topic}: no message within {args.timeout:g} s "
                                     f"({state['printed']} of {count} printed)")
    return 0


def _check_field(empty_msg: Any, path: str, what: str) -> None:
    """Fail early on a field name that the type does not have (indices are checked per message)."""
    from transmission_sim.inspect.fmt import parse_path

    tokens = parse_path(path)
    prefix = ""
    for token in tokens:
        if isinstance(token, int):
            return  # array contents are only known per message
        prefix = f"{prefix}.{token}" if prefix else token
        select(empty_msg, prefix, what)


# -- hz -------------------------------------------------------------------------------------


def hz(args: argparse.Namespace) -> int:
    """Print the rate of one topic every second; with ``--duration`` once at the end."""
    topic = _topic(args.topic)
    meter = RateMeter(window=args.window)
    with GraphSession(args.domain_id) as g:
        msgtype = g.wait_for_topic(topic, args.discovery_timeout)
        cls = import_message(msgtype, topic)
        stamped = _first_field_is_stamp(cls)

        def on_raw(data: bytes) -> None:
            meter.add(_now_ns(), cdr_stamp_ns(data) if stamped else None)

        g.node.create_subscription(cls, topic, on_raw, inspector_qos(depth=10_000, reliable=args.reliable), raw=True)
        # --duration counts from the first message: matching a new reader can take a moment
        if not g.spin_until(lambda: meter.count > 0, args.timeout, poll_s=0.05):
            raise NoMessageError(f"topic {topic}: no message within {args.timeout:g} s")
        start = time.monotonic()
        next_print = start + 1.0
        while args.duration is None or time.monotonic() - start < args.duration:
            g.spin_once(0.05)
            if args.duration is None and time.monotonic() >= next_print:
                next_print += 1.0
                stats = meter.stats()
                print(stats.to_text() if stats else f"{topic}: {meter.count} message(s) so far", flush=True)
    stats = meter.stats()
    if stats is None:
        raise NoMessageError(f"topic {topic}: {meter.count} message(s), need 2 for a rate")
    print(json.dumps({"topic": topic, **stats.to_dict()}) if args.json else stats.to_text())
    return 0


def _first_field_is_stamp(cls: type) -> bool:
    fields = list(getattr(cls, "get_fields_and_field_types")().values())
    return bool(fields) and fields[0] in ("std_msgs/Header", "builtin_interfaces/Time")


# -- diag -----------------------------------------------------------------------------------


def format_diagnostics(msg: Any) -> str:
    """Text of a DiagnosticArray: one line per status, then its key/values indented."""
    stamp = msg.header.stamp
    t = int(stamp.sec) + int(stamp.nanosec) * 1e-9
    lines = []
    for st in msg.status:
        level = st.level[0] if isinstance(st.level, (bytes, bytearray)) else int(st.level)
        head = f"[sim {t:.3f} s] {st.name}: {_LEVELS.get(level, str(level))}"
        if st.message:
            head += f" {st.message}"
        if st.hardware_id:
            head += f" ({st.hardware_id})"
        lines.append(head)
        width = max((len(kv.key) for kv in st.values), default=0)
        lines += [f"    {kv.key:<{width}}  {kv.value}" for kv in st.values]
    return "\n".join(lines) if lines else f"[sim {t:.3f} s] (no status)"


def diag(args: argparse.Namespace) -> int:
    """Print each /diagnostics array as key/values."""
    topic = "/diagnostics"
    with GraphSession(args.domain_id) as g:
        msgtype = g.wait_for_topic(topic, args.discovery_timeout)
        cls = import_message(msgtype, topic)
        state = {"printed": 0}

        def on_message(msg: Any) -> None:
            if args.once and state["printed"]:
                return
            print(format_diagnostics(msg), flush=True)
            state["printed"] += 1

        g.node.create_subscription(cls, topic, on_message, inspector_qos(depth=100, reliable=args.reliable))
        if args.once:
            if not g.spin_until(lambda: state["printed"] > 0, args.timeout, poll_s=0.1):
                raise NoMessageError(f"topic {topic}: no message within {args.timeout:g} s")
        else:
            g.spin_until(lambda: False, None, poll_s=0.1)
    return 0
