"""Test-wide settings: DDS stays on loopback and in a domain of this test session's own; the
Foxglove decoders (tests/foxglove_decoders.py) installed once per session."""

import os
from pathlib import Path

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
os.environ.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")


@pytest.fixture(scope="session")
def foxglove_decoder() -> Path:
    """``tools/foxglove_decode/decode.mjs`` with its pinned npm packages installed (``npm ci``)."""
    from foxglove_decoders import npm_ci

    return npm_ci()
