"""Reports from recorded runs: PNG figures and a summary page (Markdown + HTML), from a bag only.

- :mod:`.data`: :func:`read_run` -> :class:`RunData` (driveline series, housing acceleration,
  TCU command, event windows) from a bag.
- :mod:`.figures`: one function per figure, fixed size (:data:`FIGSIZE_IN` at :data:`DPI`).
- :mod:`.summary`: the summary page (index table, run facts, figure list).
- :mod:`.build`: :func:`make_report`, what ``transmission-sim report BAG_DIR --out DIR`` runs.
- :mod:`.errors`: :class:`ReportError`.
"""

from transmission_sim.report.build import ReportResult, make_report
from transmission_sim.report.data import EventWindow, HousingSeries, RunData, TcuSeries, read_run
from transmission_sim.report.errors import ReportError
from transmission_sim.report.figures import DPI, FIGSIZE_IN, FIGURE_PIXELS

__all__ = [
    "DPI",
    "FIGSIZE_IN",
    "FIGURE_PIXELS",
    "EventWindow",
    "HousingSeries",
    "ReportError",
    "ReportResult",
    "RunData",
    "TcuSeries",
    "make_report",
    "read_run",
]
