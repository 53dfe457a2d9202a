"""Every shipped scenario's ``simulate`` bag is bitwise what the code gave before the kernel
refactoring of issue 20 (digests written by ``tools/simulate_digests.py`` from that code, in
``data/simulate_digests.json``). A change meant to be a pure restructuring must keep every digest;
a change of the physics must rewrite the file on purpose and say why in its commit. The
``@smoothed`` variants (smoothed contact: the plain-RK4 kernel) were recorded from the same old
commit, eefdcb3, in a worktree."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REF = json.loads((Path(__file__).parent / "data" / "simulate_digests.json").read_text())

_spec = importlib.util.spec_from_file_location("simulate_digests", ROOT / "tools" / "simulate_digests.py")
digests = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(digests)

pytestmark = [pytest.mark.ros, pytest.mark.slow]  # the bag writer needs the built msg_defs


def test_every_shipped_scenario_has_a_reference():
    shipped = sorted(f.stem for f in (ROOT / "config" / "scenarios").glob("*.yaml"))
    assert shipped == sorted(digests.RUNS)
    assert sorted(REF["digests"]) == sorted([*digests.RUNS, *digests.VARIANTS])
    assert REF["runs_s"] == {**digests.RUNS, **{n: v[1] for n, v in digests.VARIANTS.items()}}


@pytest.mark.parametrize("name", sorted(REF["digests"]))
def test_simulate_bag_is_bitwise_the_reference(name, tmp_path):
    got = digests.scenario_digest(name, tmp_path)
    assert got == REF["digests"][name]
