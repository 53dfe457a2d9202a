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


@pytest.mark.skipif(__import__("platform").machine() != "x86_64", reason="the x86-64 vector widths")
def test_the_digests_do_not_depend_on_the_cpus_vector_width(tmp_path):
    """The same bags with numba compiling for plain x86-64 (SSE2) and numpy's AVX2 / AVX-512 code off:
    what a machine without those extensions writes. An AVX-512 EPYC once wrote other housing
    accelerations than an AVX2 one (fastmath reductions, numpy's SIMD trigonometry; session 12)."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, NUMBA_CPU_NAME="x86-64", NUMBA_CPU_FEATURES="+64bit,+cx8,+fxsr,+mmx,+sse,+sse2",
               NPY_DISABLE_CPU_FEATURES="X86_V3 X86_V4 AVX512_ICL AVX512_SPR", NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    res = subprocess.run([sys.executable, str(ROOT / "tools" / "simulate_digests.py"), "--check",
                          str(Path(__file__).parent / "data" / "simulate_digests.json"),
                          "dct_upshift_1_to_4", "spur_pair_dte"], capture_output=True, text=True, env=env, cwd=ROOT)
    assert res.returncode == 0, res.stdout + res.stderr
