"""Offline analysis of recorded runs: reads bags only, pure numpy.

- :mod:`.series`: :func:`read_mesh_series` -> :class:`DrivelineSeries` of ``/driveline/state``.
- :mod:`.indices`: gear-rattle indices per mesh (seed 004 Tables 2, 4, 5; seed 002 eq. 22-24),
  :class:`IndexTable`, :func:`indices_from_bag`.
- :mod:`.ensemble`: mean, sample std and Student-t interval of the indices over N runs,
  impact-condition counts, :func:`intervals_separate` (issue 19).
- :mod:`.order_tracking`: the indices per window of engine cycles against engine speed, and the
  run-up table in speed bins: :class:`OrderTrackTable`, :func:`order_track_from_bag`.
- :mod:`.run_scenario`: the scenario a bag was run from, loaded back from its metadata.
- :mod:`.errors`: :class:`AnalysisError`.
"""

from transmission_sim.analysis.ensemble import (
    ConditionCounts,
    EnsembleStats,
    MetricStats,
    ensemble_stats,
    intervals_separate,
    stats_of_tables,
)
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
from transmission_sim.analysis.order_tracking import OrderTrackTable, order_track, order_track_from_bag
from transmission_sim.analysis.series import (
    SKIP_KEY,
    DrivelineSeries,
    MeshSeries,
    read_mesh_series,
)

__all__ = [
    "SKIP_KEY",
    "AnalysisError",
    "ConditionCounts",
    "DrivelineSeries",
    "EnsembleStats",
    "ImpactCondition",
    "ImpactSummary",
    "IndexTable",
    "MeshIndices",
    "MeshSeries",
    "MetricStats",
    "OrderTrackTable",
    "classify_impacts",
    "contact_state",
    "ensemble_stats",
    "indices_from_bag",
    "indices_of_mesh",
    "intervals_separate",
    "mesh_indices",
    "order_track",
    "order_track_from_bag",
    "overall_rattle_index",
    "peak_to_peak",
    "rattle_index",
    "read_mesh_series",
    "stats_of_tables",
]
