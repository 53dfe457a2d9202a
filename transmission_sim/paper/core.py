"""Records of a paper page: one comparison per reproduced result, one entry per result left out."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

__all__ = ["Basis", "Comparison", "NotReproduced", "PaperError", "SeedPage", "relative_difference"]

Basis = Literal["calibrated", "predicted", "chosen"]
"""How the model's number relates to the paper's: ``calibrated`` (a parameter was fitted so that
this result matches), ``predicted`` (nothing was fitted on it), ``chosen`` (an input the paper
does not give, so no comparison of numbers is possible, only of direction or shape)."""


class PaperError(RuntimeError):
    """A seed page could not be built (unknown seed, output exists, a run failed)."""


@dataclass(frozen=True)
class Comparison:
    """One reproduced result.

    Attributes:
        item: where in the paper, e.g. ``"Table 4, overdrive gear"`` or ``"Figure 15"``.
        quantity: what is compared, with its unit, e.g. ``"rattle index RI (W)"``.
        paper: the paper's value or description as printed (text).
        model: the model's value (text, formatted with its unit).
        difference: model against paper, e.g. ``"-12 %"``, ``"same direction"``; ``""`` if none.
        basis: calibrated / predicted / chosen (:data:`Basis`).
        note: how the model's number was obtained (scenario, study, window) and caveats.
    """

    item: str
    quantity: str
    paper: str
    model: str
    difference: str
    basis: Basis
    note: str = ""


@dataclass(frozen=True)
class NotReproduced:
    """A result of the paper that the project does not reproduce, and why."""

    item: str
    reason: str


@dataclass(frozen=True)
class SeedPage:
    """What one seed's ``build`` returns.

    Attributes:
        seed: ``"000"`` .. ``"004"``.
        title: the paper (short).
        comparisons: the reproduced results.
        not_reproduced: the results left out.
        commands: the commands that reproduce the runs by hand (scenarios, studies).
        figures: (file name in the page directory, caption) of figures the build wrote.
        notes: free paragraphs shown under the table.
    """

    seed: str
    title: str
    comparisons: tuple[Comparison, ...]
    not_reproduced: tuple[NotReproduced, ...]
    commands: tuple[str, ...] = ()
    figures: tuple[tuple[str, str], ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)


def relative_difference(model: float, paper: float) -> str:
    """``"+x %"`` of ``model`` against ``paper`` (``"-"`` when undefined)."""
    if not (math.isfinite(model) and math.isfinite(paper)) or paper == 0.0:
        return "-"
    d = 100.0 * (model - paper) / abs(paper)
    return f"{d:+.1f} %" if abs(d) < 10.0 else f"{d:+.0f} %"


def figure_path(work: Path, name: str) -> Path:
    """Where a build writes figure ``name`` (the page directory itself)."""
    return work / name
