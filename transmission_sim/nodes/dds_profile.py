"""The Fast DDS profile that keeps a node's DDS sockets on loopback with LOCALHOST discovery.

``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` alone makes rmw_fastrtps discover through 127.0.0.1
only, but its UDPv4 transport has no interface allowlist: every receive socket is bound to 0.0.0.0,
so anything on the network can reach the nodes' DDS ports. This profile gives the participant a
UDPv4 transport restricted to 127.0.0.1 (``interfaceWhiteList``), so the receive sockets and the
locators a participant announces are loopback ones.

What it cannot change (rmw_fastrtps_shared_cpp 8.4.3, the newest Jazzy wheel): in LOCALHOST mode
the rmw appends a second UDPv4 transport of its own, without an allowlist, after the profile's.
That transport opens send-only sockets (ephemeral port, one on 0.0.0.0 and one per non-loopback
interface) and sends through them only to the loopback locators it has learnt; no data is read
from them. Later rmw_fastrtps reuses the profile's UDPv4 transport instead (upstream
``test_localhost_transports``), which removes them.

The profile is applied only with LOCALHOST discovery and only when the caller has not named a
profile of their own (``FASTRTPS_DEFAULT_PROFILES_FILE`` / ``FASTDDS_DEFAULT_PROFILES_FILE``); a
SUBNET run (``--discovery subnet``, a real HIL network) keeps Fast DDS's defaults.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import MutableMapping
from pathlib import Path
from typing import Final

__all__ = ["LOCALHOST_PROFILE", "PROFILE_ENV", "apply_localhost_profile", "localhost_profile_path"]

PROFILE_ENV: Final = "FASTRTPS_DEFAULT_PROFILES_FILE"
"""The variable Fast DDS 2.14 reads its default XML profile from."""
_USER_PROFILE_ENVS: Final = (PROFILE_ENV, "FASTDDS_DEFAULT_PROFILES_FILE")

LOCALHOST_PROFILE: Final = """<?xml version="1.0" encoding="UTF-8" ?>
<!-- transmission_sim: DDS on loopback only (transmission_sim/nodes/dds_profile.py) -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>transmission_sim_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="transmission_sim_loopback" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>transmission_sim_loopback_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def localhost_profile_path() -> Path:
    """The profile written (atomically, once per content) to a directory of this user's."""
    folder = Path(tempfile.gettempdir()) / f"transmission_sim-{os.getuid()}"
    folder.mkdir(mode=0o700, exist_ok=True)
    path = folder / "fastdds_localhost.xml"
    if not path.exists() or path.read_text() != LOCALHOST_PROFILE:
        tmp = folder / f".fastdds_localhost.{os.getpid()}.xml"
        tmp.write_text(LOCALHOST_PROFILE)
        os.replace(tmp, path)
    return path


def apply_localhost_profile(env: MutableMapping[str, str]) -> None:
    """Point ``env`` at the loopback profile when its discovery range is LOCALHOST and it names no
    profile of its own (``os.environ`` before ``rclpy.init``, or a child's environment)."""
    if env.get("ROS_AUTOMATIC_DISCOVERY_RANGE") != "LOCALHOST":  # unset is SUBNET in Jazzy: left alone
        return
    if any(env.get(name) for name in _USER_PROFILE_ENVS):
        return
    env[PROFILE_ENV] = str(localhost_profile_path())
