"""Parameter sweeps: any scenario or model value by dotted path, offline physics per point,
on all local cores or a Dask cluster, resumable, with tables and plots.

- :mod:`.values`: :func:`parse_values` (``a,b,c`` | ``start:stop:num`` | ``log:start:stop:num``).
- :mod:`.plan`: :class:`Axis`, :class:`SweepPlan` (grid / Latin hypercube), :func:`point_id`,
  :func:`load_study` (study files under ``config/studies/``).
- :mod:`.worker`: :func:`run_point` (simulate + indices of one point; never raises).
- :mod:`.runner`: :func:`run_sweep` (process pool or Dask, resume, progress).
- :mod:`.results`: per-point ``result.json``, ``results.json`` / ``results.csv``.
- :mod:`.plots`: bar charts, colour maps (error bars for ensembles).
- :mod:`.ensemble`: N perturbed members per point (``engine.mean_torque_nm * (1 + k * eps)``),
  their aggregation and trend lines; :mod:`.ensemble_command`: ``transmission-sim ensemble``.
- :mod:`.errors`: :class:`SweepError`.
"""

from transmission_sim.sweep.errors import SweepError
from transmission_sim.sweep.plan import Axis, Point, SweepPlan, axes_from_cli, load_study, point_id
from transmission_sim.sweep.runner import SweepOutcome, run_sweep
from transmission_sim.sweep.values import ValueSpec, parse_values
from transmission_sim.sweep.worker import metrics_of, run_point

__all__ = [
    "Axis",
    "Point",
    "SweepError",
    "SweepOutcome",
    "SweepPlan",
    "ValueSpec",
    "axes_from_cli",
    "load_study",
    "metrics_of",
    "parse_values",
    "point_id",
    "run_point",
    "run_sweep",
]
