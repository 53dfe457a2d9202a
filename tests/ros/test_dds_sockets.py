"""With the default LOCALHOST discovery every DDS socket a node receives on is bound to 127.0.0.1,
and every datagram a node sends goes to loopback (issue 17 row 10).

The run's sockets are listed from /proc (each node's fds -> socket inodes -> /proc/net/udp*,
tcp*). rmw_fastrtps 8.4.3 adds, in LOCALHOST mode, a UDPv4 transport of its own without an
allowlist (nodes/dds_profile.py): it opens send-only sockets on an ephemeral port, which are the
only sockets allowed off loopback, at most 2 per process; where strace is installed, the
destinations of every send are checked too.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

from transmission_sim.launcher import child_env, stepping_started
from transmission_sim.nodes.dds_profile import LOCALHOST_PROFILE, PROFILE_ENV, apply_localhost_profile

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
EPHEMERAL_LOW = int(Path("/proc/sys/net/ipv4/ip_local_port_range").read_text().split()[0])


def _sockets(pid: int) -> list[tuple[str, str, int]]:
    """(protocol, bound address, bound port) of every IP socket process ``pid`` holds."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    out = []
    for proto in ("udp", "tcp", "udp6", "tcp6"):
        for line in Path(f"/proc/net/{proto}").read_text().splitlines()[1:]:
            f = line.split()
            if f[9] not in inodes:
                continue
            addr, port = f[1].split(":")
            if proto.endswith("6"):
                ip = socket.inet_ntop(socket.AF_INET6, b"".join(struct.pack("<I", int(addr[i:i + 8], 16))
                                                                for i in range(0, 32, 8)))  # fmt: skip
            else:
                ip = socket.inet_ntoa(struct.pack("<I", int(addr, 16)))
            out.append((proto, ip, int(port, 16)))
    return out


def _node_pids(launcher_pid: int) -> dict[str, int]:
    kids = Path(f"/proc/{launcher_pid}/task/{launcher_pid}/children").read_text().split()
    out = {}
    for pid in map(int, kids):
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        for part in cmd:
            if part.startswith(b"transmission_sim.nodes."):
                out[part.decode().rsplit(".", 1)[1]] = pid
    return out


def test_the_profile_is_applied_only_to_localhost_and_never_over_a_users_own():
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    apply_localhost_profile(env)
    assert Path(env[PROFILE_ENV]).read_text() == LOCALHOST_PROFILE
    for env in ({"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}, {},
                {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", PROFILE_ENV: "/mine.xml"}):  # fmt: skip
        before = dict(env)
        apply_localhost_profile(env)
        assert env == before


def test_a_subnet_run_keeps_fast_dds_defaults_and_a_localhost_run_gets_the_profile(monkeypatch):
    monkeypatch.delenv(PROFILE_ENV, raising=False)
    monkeypatch.delenv("FASTDDS_DEFAULT_PROFILES_FILE", raising=False)
    assert PROFILE_ENV not in child_env(5, "subnet")  # a real HIL network: nothing restricted
    assert Path(child_env(5, "localhost")[PROFILE_ENV]).read_text() == LOCALHOST_PROFILE


def test_every_receive_socket_of_every_node_is_on_loopback(tmp_path):
    bag = tmp_path / "bag"
    proc = subprocess.Popen([sys.executable, "-m", "transmission_sim.cli", "run", str(SCENARIO), "--out", str(bag),
                             "--duration", "600"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    try:
        log = tmp_path / "bag.logs" / "driveline_integrator.log"
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and not stepping_started(log) and proc.poll() is None:
            time.sleep(0.1)
        assert stepping_started(log), "the run did not start stepping"
        time.sleep(1.0)
        nodes = _node_pids(proc.pid)
        assert {"recorder", "driveline_integrator", "engine_excitation", "tcu_replay", "housing_estimator"} <= set(nodes)
        for name, pid in nodes.items():
            socks = _sockets(pid)
            assert socks, f"{name}: no sockets found"
            off_loopback = [s for s in socks if s[1] not in ("127.0.0.1", "::1")]
            # only rmw's own send-only sockets: UDP, an ephemeral port, at most two per process
            assert all(p == "udp" and port >= EPHEMERAL_LOW for p, _, port in off_loopback), (name, off_loopback)
            assert len(off_loopback) <= 2, (name, off_loopback)
            on_loopback = [s for s in socks if s[1] == "127.0.0.1"]
            assert len(on_loopback) >= 2, (name, socks)  # the DDS receive ports: metatraffic and user unicast
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=60)


@pytest.mark.skipif(shutil.which("strace") is None, reason="strace is not installed")
def test_every_datagram_a_node_sends_goes_to_loopback(tmp_path):
    trace = tmp_path / "sends"
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_DOMAIN_ID=str(150 + os.getpid() % 50))
    code = ("import time, rclpy; from std_msgs.msg import String; rclpy.init(); n = rclpy.create_node('probe');"
            "p = n.create_publisher(String, '/probe', 10); s = n.create_subscription(String, '/probe', print, 10);"
            "t = time.monotonic()\nwhile time.monotonic() - t < 3: p.publish(String(data='x')); "
            "rclpy.spin_once(n, timeout_sec=0.05)")  # fmt: skip
    apply_localhost_profile(env)
    other = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL)
    subprocess.run(["strace", "-f", "-qq", "-e", "trace=sendto,sendmsg,sendmmsg", "-o", str(trace),
                    sys.executable, "-c", code], env=env, check=True, timeout=120, stdout=subprocess.DEVNULL)  # fmt: skip
    other.wait(timeout=60)
    text = trace.read_text()
    destinations = {part.split('")')[0] for part in text.split('inet_addr("')[1:]}
    assert destinations == {"127.0.0.1"}, destinations
    assert "sin6_addr" not in text  # no IPv6 traffic either
