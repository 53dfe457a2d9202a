"""Paper pages: each seed's reproduced tables and figures beside the paper's values.

``transmission-sim paper SEED --out DIR`` runs what the project reproduces of one seed paper
(``seed000`` .. ``seed004``: one module each, with a ``build(work, quick)`` function) and writes
one page (``summary.md``, ``summary.html``, ``comparisons.json``, figures) with, per result, the
paper's value, the model's, the difference and whether the model's number was calibrated on that
result or predicted; results the project does not reproduce are listed with the reason.
"""

from transmission_sim.paper.core import Comparison, NotReproduced, PaperError, SeedPage
from transmission_sim.paper.page import SEEDS, write_paper

__all__ = ["SEEDS", "Comparison", "NotReproduced", "PaperError", "SeedPage", "write_paper"]
