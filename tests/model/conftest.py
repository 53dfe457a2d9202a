"""Fixtures of the model tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from transmission_sim.model import load_model

DATA = Path(__file__).parent / "data"


@pytest.fixture()
def six_dof():
    return load_model(DATA / "six_dof.yaml")
