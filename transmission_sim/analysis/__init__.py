"""Offline analysis of recorded runs: reads bags only, pure numpy.

- :mod:`.series`: :func:`read_mesh_series` -> :class:`DrivelineSeries` of ``/driveline/state``.
- :mod:`.indices`: gear-rattle indices per mesh (seed 004 Tables 2, 4, 5; seed 002 eq. 22-24),
  :class:`IndexTable`, :func:`indices_from_bag`.
- :mod:`.errors`: :class:`AnalysisError`.
"""

from transmission_sim.analysis.errors import AnalysisError
from transmission_sim.analysis.indices import (
    ImpactCondition,
    ImpactSummary,
    IndexTable,
    MeshIndices,
    classify_impacts,
    contact_state,
    indices_from_bag,
    indices_of_mesh,
    mesh_indices,
    overall_rattle_index,
    peak_to_peak,
    rattle_index,
)
from transmission_sim.analysis.series import (
    SKIP_KEY,
    DrivelineSeries,
    MeshSeries,
    read_mesh_series,
)

__all__ = [
    "SKIP_KEY",
    "AnalysisError",
    "DrivelineSeries",
    "ImpactCondition",
    "ImpactSummary",
    "IndexTable",
    "MeshIndices",
    "MeshSeries",
    "classify_impacts",
    "contact_state",
    "indices_from_bag",
    "indices_of_mesh",
    "mesh_indices",
    "overall_rattle_index",
    "peak_to_peak",
    "rattle_index",
    "read_mesh_series",
]
