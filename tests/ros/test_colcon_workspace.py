"""A plain ``colcon build`` in a ROS 2 workspace builds both packages (issue 12).

The repository is copied into ``ws/src/transmission_sim`` of a temporary workspace and built there
with the pip-installed colcon and ament of this venv, with no ``--base-paths``: colcon stops at the
root package.xml, whose CMakeLists.txt adds msg_defs/ (TRANSMISSION_SIM_MSGS, default ON). The
installed tree is then used from outside the repository, as a user who sourced it would: the
interface package imports and serializes, the command line and the node executables are where
``ros2 run transmission_sim ...`` looks for them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.executable).parent.parent
SKIP = {".git", ".venv", "build", "install", "log", "out", "node_modules", "__pycache__", ".pytest_cache"}


def _clean_env() -> dict[str, str]:
    """This venv's tools, none of this checkout's install/: what a fresh shell with ROS would have."""
    keep = {k: v for k, v in os.environ.items() if k.startswith(("ROS_", "RMW_", "NUMBA_", "OPENBLAS", "OMP_", "MKL_"))}
    return {**keep, "HOME": os.environ.get("HOME", "/root"), "PATH": f"{VENV / 'bin'}:/usr/bin:/bin",
            "VIRTUAL_ENV": str(VENV), "AMENT_PREFIX_PATH": str(VENV), "CMAKE_PREFIX_PATH": str(VENV)}


def test_a_plain_colcon_build_of_a_workspace_builds_both_packages(tmp_path):
    src = tmp_path / "ws" / "src" / "transmission_sim"
    shutil.copytree(ROOT, src, ignore=lambda d, names: [n for n in names if n in SKIP])
    ws = tmp_path / "ws"
    env = _clean_env()
    build = subprocess.run(["colcon", "build", "--event-handlers", "console_direct-", "--cmake-args",
                            "-DBUILD_TESTING=OFF", f"-DPython3_EXECUTABLE={VENV / 'bin' / 'python'}"],
                           cwd=ws, env=env, capture_output=True, text=True, timeout=900)  # fmt: skip
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    assert "1 package finished" in build.stdout, build.stdout[-2000:]
    prefix = ws / "install" / "transmission_sim"
    index = prefix / "share" / "ament_index" / "resource_index" / "packages"
    assert {p.name for p in index.iterdir()} >= {"transmission_sim", "transmission_sim_msgs"}
    executables = {p.name for p in (prefix / "lib" / "transmission_sim").iterdir() if os.access(p, os.X_OK)}
    assert executables == {"transmission-sim", "driveline_integrator", "engine_excitation", "housing_estimator",
                           "recorder", "tcu_controller", "tcu_replay"}
    check = (
        "import rclpy.serialization, transmission_sim, transmission_sim_msgs\n"
        "from transmission_sim_msgs.msg import EngineExcitation\n"
        "from transmission_sim.bag import typestore\n"
        "m = EngineExcitation(step=7, mean_torque_nm=81.5, order=[3.0], amplitude_nm=[40.0], phase_rad=[0.5])\n"
        "raw = bytes(rclpy.serialization.serialize_message(m))\n"
        "back = typestore().deserialize_cdr(raw, 'transmission_sim_msgs/msg/EngineExcitation')\n"
        "assert back.step == 7 and back.mean_torque_nm == 81.5 and list(back.amplitude_nm) == [40.0]\n"
        "print(transmission_sim.__file__); print(transmission_sim_msgs.__file__)\n"
    )
    used = subprocess.run(["bash", "-c", f". {ws / 'install' / 'setup.sh'} && python -c \"$CHECK\" && "
                           f"{prefix / 'lib' / 'transmission_sim' / 'transmission-sim'} --version"],
                          cwd=tmp_path, env={**env, "CHECK": check}, capture_output=True, text=True, timeout=300)  # fmt: skip
    assert used.returncode == 0, used.stderr
    lines = used.stdout.splitlines()
    assert all(line.startswith(str(prefix)) for line in lines[:2]), lines  # both from the workspace's install
    assert lines[2].startswith("transmission-sim ")
