"""Write the SYNTHETIC sound-transfer sets config/sound/synthetic_sound_*.csv (docs/sound.md).

Each housing face radiates as a rigid baffled piston in its low-frequency limit (ka << 1), heard at
a microphone r = 1 m away in front of the three faces whose normal accelerations are the channels
(Kinsler et al., Fundamentals of Acoustics, 4th ed., eq. 7.4.17 at ka -> 0: a baffled piston of
area S with normal acceleration a radiates p = rho0 S a / (2 pi r), delayed by r / c)::

    H_i(f) = p / a_i = rho0 S_i / (2 pi r)                           (Pa per m/s^2, real)

The propagation delay r / c = 2.9 ms is left out: it shifts every path alike, and the event
windows then keep their sim times at the microphone. (A delay tabulated on a 10 Hz grid also puts
2 % of the impulse response's energy into interpolation images 100 ms away.)

rho0 = 1.204 kg/m^3 (air at 20 C), r = 1 m; faces of a 0.4 x 0.3 x 0.3 m housing:
S_x = 0.09 m^2, S_y = S_z = 0.12 m^2; for the single radial channel p1_r, S = 0.12 m^2. The limit
ka < 1 holds below about 550 Hz for these faces (a = sqrt(S / pi)); above it a real housing is
directive and has its own panel modes. NOT MEASURED: for listening to and ranking variants only.
Grid 0 .. 20 kHz in 100 Hz steps.

    tools/ros_env.sh python tools/synthetic_sound_transfer.py   # refuses to overwrite a file
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from transmission_sim.model.frf_io import FrfTable, write_frf_csv

RHO0_KG_M3 = 1.204
R_M = 1.0
SETS = {
    "synthetic_sound_p1": {"p1_x": 0.09, "p1_y": 0.12, "p1_z": 0.12},
    "synthetic_sound_p1_r": {"p1_r": 0.12},
}
OUT = Path(__file__).resolve().parents[1] / "config" / "sound"


def transfer(area_m2: float, f_hz: np.ndarray) -> np.ndarray:
    """Baffled piston, low-frequency limit, at R_M: rho0 S / (2 pi r) (Pa per m/s^2), no delay."""
    return np.full(f_hz.shape, RHO0_KG_M3 * area_m2 / (2.0 * math.pi * R_M), dtype=complex)


def main() -> None:
    f = np.arange(0.0, 20000.0 + 50.0, 100.0)
    for name, faces in SETS.items():
        h = np.stack([transfer(s, f) for s in faces.values()], axis=1)[:, None, :]
        table = FrfTable(
            name=name,
            description=(f"SYNTHETIC, NOT MEASURED: housing faces {', '.join(faces)} as baffled pistons "
                         f"(S = {', '.join(f'{s:g}' for s in faces.values())} m^2, low-frequency limit) heard at "
                         f"mic_1m, {R_M:g} m away; Pa per m/s^2"),
            source="tools/synthetic_sound_transfer.py (Kinsler et al. eq. 7.4.17, ka -> 0)",
            file=str(OUT / f"{name}.csv"), inputs=tuple(faces), outputs=("mic_1m",), frequency_hz=f,
            inertance_m_s2_n=h)
        write_frf_csv(table, OUT / f"{name}.csv")
        print(OUT / f"{name}.csv")


if __name__ == "__main__":
    main()
