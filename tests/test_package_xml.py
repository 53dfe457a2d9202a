"""package.xml declares every third-party module transmission_sim imports (issue 12).

Each import in ``transmission_sim/`` (read with ``ast``, function-level imports included) that is
neither the standard library nor the package itself must map to a rosdep key that package.xml
declares as ``exec_depend``; keys rosdistro lacks must be defined in ``tools/rosdep.yaml``. And no
key is declared that nothing imports (the ROS runtime packages named below aside).
"""

from __future__ import annotations

import ast
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]

ROSDEP_KEY = {  # import name -> rosdep key
    "numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib", "numba": "python3-numba", "rosbags": "python3-rosbags-pip",
    "mcap": "mcap-ros2-support", "mcap_ros2": "mcap-ros2-support",
    "distributed": "python3-dask-distributed-pip", "dask": "python3-dask-distributed-pip",
    "foxglove": "python3-foxglove-sdk-pip", "backports": "python3-backports-zstd-pip",
    "mosqito": "python3-mosqito-pip", "pythonfmu": "python3-pythonfmu-pip", "pythonfmu3": "python3-pythonfmu3-pip",
    "rclpy": "rclpy", "rcl_interfaces": "rcl_interfaces", "builtin_interfaces": "builtin_interfaces", "std_msgs": "std_msgs",
    "rosgraph_msgs": "rosgraph_msgs", "diagnostic_msgs": "diagnostic_msgs",
    "transmission_sim_msgs": "transmission_sim_msgs",
}  # fmt: skip
RUNTIME_ONLY = {"launch_ros", "rosidl_default_runtime"}  # launch/*.py; the interface libraries this package installs
NOT_INSTALLED_HERE = {"compression"}  # Python >= 3.14's standard library (bag/reader.py falls back to it)
CUSTOM_KEYS_FILE = ROOT / "tools" / "rosdep.yaml"
OFFICIAL_KEYS = {  # present in ros/rosdistro rosdep/python.yaml or as Jazzy packages (checked 2026-12)
    "python3-numpy", "python3-scipy", "python3-yaml", "python3-matplotlib", "python3-numba",
    "python3-rosbags-pip", "mcap-ros2-support", "python3-websockets", "python3-pytest", "rclpy", "rcl_interfaces",
    "builtin_interfaces", "std_msgs", "rosgraph_msgs", "diagnostic_msgs", "launch_ros", "rosidl_default_runtime",
    "ament_cmake", "ament_cmake_python", "rosidl_default_generators",
}  # fmt: skip


def imported_modules() -> set[str]:
    names: set[str] = set()
    for path in (ROOT / "transmission_sim").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                names.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"transmission_sim", "__future__"} - NOT_INSTALLED_HERE


def declared(kind: str) -> set[str]:
    return {e.text for e in ET.parse(ROOT / "package.xml").getroot().iter(kind)}


def test_every_import_is_declared_in_package_xml():
    imports = imported_modules()
    unmapped = imports - set(ROSDEP_KEY)
    assert not unmapped, f"imports with no rosdep key in this test's table: {sorted(unmapped)}"
    missing = {m: ROSDEP_KEY[m] for m in imports if ROSDEP_KEY[m] not in declared("exec_depend")}
    assert not missing, f"package.xml lacks exec_depend for {missing}"


def test_no_exec_depend_is_unused():
    used = {ROSDEP_KEY[m] for m in imported_modules()} | RUNTIME_ONLY
    assert declared("exec_depend") - used == set()


def test_every_key_is_official_or_defined_in_tools_rosdep_yaml():
    custom = yaml.safe_load(CUSTOM_KEYS_FILE.read_text())
    for key, rule in custom.items():  # each custom key installs a pip package on Debian and Ubuntu
        assert {"debian", "ubuntu"} <= set(rule) and all(rule[os]["pip"]["packages"] for os in ("debian", "ubuntu"))
    keys = declared("exec_depend") | declared("test_depend") | declared("buildtool_depend")
    unknown = keys - OFFICIAL_KEYS - set(custom) - {"transmission_sim_msgs"}  # msg_defs/, this repository
    assert not unknown, f"rosdep keys neither in rosdistro nor in {CUSTOM_KEYS_FILE.name}: {sorted(unknown)}"
    assert not (set(custom) & OFFICIAL_KEYS)
