"""The driveline as an FMI 2.0 co-simulation FMU (issue 18): ``transmission-sim fmu``.

- :mod:`.variables`: the FMU's inputs, outputs and parameters of a scenario (pure, no pythonfmu);
- :mod:`.slave`: the pythonfmu slave that steps ``model.Simulator`` at the exchange step;
- :mod:`.build`: packaging (pythonfmu's builder), :func:`build_fmu`.
"""

from transmission_sim.fmu.build import build_fmu

__all__ = ["build_fmu"]
