"""Shared helpers of the sweep tests: the shipped scenario, tiny run settings."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "config" / "scenarios" / "mt_rattle_3rd_overdrive.yaml"
MODEL = ROOT / "config" / "models" / "mt_3rd_overdrive.yaml"
FRF = ROOT / "config" / "frf" / "synthetic_mt_housing.yaml"

# 0.05 s per point (50 exchange steps), indices over the last 0.03 s: physics is not the point here.
TINY = {"run.duration_s": 0.05, "indices.skip_s": 0.02}


@pytest.fixture
def tiny() -> dict[str, float]:
    return dict(TINY)


TESTS_DIR = str(ROOT / "tests")


def clean_sys_path() -> list[str]:
    """``sys.path`` without the ``tests`` directory that pytest's rootdir insertion prepends.

    Spawned worker processes (process pool, Dask LocalCluster) inherit ``sys.path``; with
    ``tests/`` on it, a test package named like a stdlib module (there was a ``tests/inspect``) shadows the
    stdlib in the workers (``inspect.cleandoc`` missing).
    """
    return [p for p in sys.path if Path(p or ".").resolve() != Path(TESTS_DIR).resolve()]


@pytest.fixture(autouse=True)
def _workers_without_tests_on_path(monkeypatch):
    monkeypatch.setattr(sys, "path", clean_sys_path())
